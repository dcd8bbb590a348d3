"""Hydraulic component laws of the regenerative damper (pure functions, SI units).

All pressures are gauge pressures relative to the oil tank [Pa] unless a name ends in ``_abs``.
Every function is ``numba.njit`` compiled so that it can be called from the compiled right-hand
side of the rig and of the vehicle model; the same functions are callable from Python.

The small laws that the regenerative kernel and its line-node solve evaluate at every stage
(valve law, its inverse, softplus, the accumulators' pressure and stiffness) are compiled inline
into their callers (``inline="always"``): as separate functions LLVM kept them out of line, and
the calls took a fifth of the vertical model's time with 8 PSRDs (``perf``, issue 12). Inlined,
16.8 → 14.9 µs per IMEX step on one core, results unchanged to rounding; the first run of a fresh
install compiles 3 s longer (19.5 against 16.6 s for ``railregen run --damper psrd``; inlining
the regenerative kernel's own helpers as well cost 6 s more for no further gain).
"""

import math

import numpy as np
from numba import njit

from railregen.damper.elementary import _float_bits, cbrt_fast


@njit(inline="always")
def regularised_sqrt(dp, p_transition):
    """Signed square-root law with a laminar (linear) core.

    ``g(dp) = dp / (dp**2 + p_t**2)**(1/4)`` tends to ``sign(dp)·sqrt(|dp|)`` for
    ``|dp| >> p_t`` and is linear with slope ``1/sqrt(p_t)`` at ``dp = 0``. It is strictly
    increasing, so flow networks built from it have a unique solution; this removes the infinite
    slope of the turbulent orifice law at zero flow (the numerical-stiffness trap named in
    design.md §3).

    Parameters
    ----------
    dp : float
        Pressure difference [Pa].
    p_transition : float
        Transition pressure of the laminar core [Pa], > 0.

    Returns
    -------
    float
        ``g`` [Pa^0.5].
    """
    return dp / math.sqrt(math.sqrt(dp * dp + p_transition * p_transition))


# above this y/width the softplus is y itself, exactly (below its negative, width·e^{y/width})
SOFTPLUS_LINEAR_ABOVE = 40.0
# beyond this |y/width| the softplus takes ln(1 + e) for e = exp(−|y/width|) < 1.01e-4 from its
# series to e⁴ (truncation e⁵/5: below 2e-17 of the result), saving the library's log1p
_SOFTPLUS_SERIES = 9.2


@njit(inline="always")
def _log1p_small(e):
    """``ln(1 + e)`` for ``0 <= e < 1.01e-4`` from its series to ``e⁴`` (relative error < 2e-17)."""
    return e * (1.0 - e * (0.5 - e * (1.0 / 3.0 - 0.25 * e)))


@njit(inline="always")
def softplus(y, width):
    """Smooth ``max(y, 0)``: ``width·ln(1 + exp(y/width))`` and its derivative.

    For ``r = y/width > 0`` evaluated as ``y + width·ln(1 + exp(−r))`` (the same function); with
    ``|r| > 9.2`` the logarithm from its series (:func:`_log1p_small`), within rounding of the
    library's ``log1p`` and without its call (the PSRD's accumulator sits this close to its empty
    stop for much of a vehicle run, where every line-node iteration evaluates this).
    """
    return softplus_scaled(y, width, 1.0 / width)


@njit(inline="always")
def softplus_scaled(y, width, inv_width):
    """:func:`softplus` with the reciprocal of the width given (``inv_width = 1/width``): a
    product where the hot path would divide."""
    r = y * inv_width
    if r > SOFTPLUS_LINEAR_ABOVE:
        return y, 1.0
    if r < -SOFTPLUS_LINEAR_ABOVE:
        e = math.exp(r)
        return width * e, e
    if r > _SOFTPLUS_SERIES:
        e = math.exp(-r)
        return y + width * _log1p_small(e), 1.0 / (1.0 + e)
    e = math.exp(r)
    if r < -_SOFTPLUS_SERIES:
        return width * _log1p_small(e), e / (1.0 + e)
    return width * math.log1p(e), e / (1.0 + e)


@njit(inline="always")
def valve_opening(y, width):
    """Smooth one-sided opening ``y³/(y² + a²)`` for ``y > 0``, exactly 0 for ``y <= 0``.

    C² at ``y = 0``, strictly increasing for ``y > 0`` and ``→ y − a²/y`` (no offset) far above.
    Returns the value and its derivative.
    """
    if y <= 0.0:
        return 0.0, 0.0
    a2 = width * width
    r = y * y + a2
    return y * y * y / r, (y**4 + 3.0 * a2 * y * y) / (r * r)


@njit(inline="always")
def check_valve_flow(dp, flow_coefficient, cracking_pressure, p_transition, leakage_conductance):
    """Flow through a check valve (seed 001 §2.1(2): ``Q_cv = C_cv·sqrt(ΔP_cv)`` above cracking).

    Seed 001 writes ``Q_cv = C_cv·sqrt(ΔP_cv/ρ)`` with ``C_cv = K·A_cv``; seed 002 Table 2 gives
    the lumped check-valve constant ``D_C = 2.533e-6``. railregen uses one lumped coefficient
    ``C_cv`` [m³/(s·Pa^0.5)] (``= K·A_cv/sqrt(ρ)`` in seed 001's notation, ``= D_C`` in seed 002's).
    The opening above the cracking pressure is smoothed over ``p_transition``
    (:func:`valve_opening` of ``ΔP − P_crack``, then the regularised square root), so that the
    flow is a C², increasing function of ``ΔP``; below cracking the valve passes only a small
    laminar leakage (never forward flow against the pressure),
    which keeps the rectifier-bridge network well posed with the piston at rest.

    Parameters
    ----------
    dp : float
        Inlet minus outlet pressure [Pa].
    flow_coefficient : float
        ``C_cv`` [m³/(s·Pa^0.5)].
    cracking_pressure : float
        Opening pressure [Pa], >= 0.
    p_transition : float
        Smoothing pressure of the opening law [Pa].
    leakage_conductance : float
        Leakage conductance of the closed valve [m³/(s·Pa)].

    Returns
    -------
    float
        Volume flow from inlet to outlet [m³/s].
    """
    if dp <= cracking_pressure:  # closed: the leakage alone (the opening is exactly 0)
        return leakage_conductance * dp
    y, _ = valve_opening(dp - cracking_pressure, p_transition)
    return leakage_conductance * dp + flow_coefficient * regularised_sqrt(y, p_transition)


@njit(cache=True)
def check_valve_flow_slope(dp, flow_coefficient, cracking_pressure, p_transition,
                           leakage_conductance):
    """Derivative ``dQ/d(dp)`` of :func:`check_valve_flow` [m³/(s·Pa)]."""
    if dp <= cracking_pressure:
        return leakage_conductance
    y, dy = valve_opening(dp - cracking_pressure, p_transition)
    a2 = p_transition * p_transition
    r = y * y + a2
    return leakage_conductance + flow_coefficient * dy * (0.5 * y * y + a2) / (
        r * math.sqrt(math.sqrt(r)))


@njit(inline="always")
def check_valve_flow_and_slope(dp, flow_coefficient, cracking_pressure, p_transition,
                               leakage_conductance):
    """:func:`check_valve_flow` and :func:`check_valve_flow_slope` in one pass (one opening and
    one fourth root): the port and node solves of the regenerative damper need both."""
    if dp <= cracking_pressure:
        return leakage_conductance * dp, leakage_conductance
    y, dy = valve_opening(dp - cracking_pressure, p_transition)
    a2 = p_transition * p_transition
    r = y * y + a2
    root4 = math.sqrt(math.sqrt(r))
    return (leakage_conductance * dp + flow_coefficient * y / root4,
            leakage_conductance + flow_coefficient * dy * (0.5 * y * y + a2) / (r * root4))


@njit(cache=True)
def check_valve_inverse(flow, flow_coefficient, cracking_pressure, p_transition):
    """Pressure drop ``ΔP`` that passes ``flow > 0`` through an open check valve, leakage ignored.

    Closed-form inverse of :func:`check_valve_flow` without leakage: the regularised square
    root ``s = u/(u² + a²)^{1/4}`` (``s = Q/C_cv``) inverts to ``u² = s²·(s² + sqrt(s⁴ + 4a²))/2``,
    and the opening ``u = y³/(y² + a²)`` is the cubic ``y³ − u·y² − u·a² = 0`` with one real root
    (positive discriminant), taken by Cardano's formula in the form ``y = u/3 + A + u²/(9A)``
    that avoids cancellation. ``ΔP = P_crack + y``. Used as the starting point of the port-pressure
    solve, where it is exact up to the leakage term.
    """
    if flow <= 0.0:
        return cracking_pressure
    _, _, y = _valve_law_inverse(flow, flow_coefficient, p_transition)
    return cracking_pressure + y


_ONE_THIRD = 1.0 / 3.0
_ONE_27TH = 1.0 / 27.0


@njit(inline="always")
def _valve_law_inverse(flow, flow_coefficient, p_transition):
    """``s = Q/C_cv``, the opening ``u`` and ``y = ΔP − P_crack`` that pass ``flow > 0``
    (:func:`check_valve_inverse`)."""
    a2 = p_transition * p_transition
    s = flow / flow_coefficient
    s2 = s * s
    u = math.sqrt(0.5 * s2 * (s2 + math.sqrt(s2 * s2 + 4.0 * a2)))
    # depressed cubic w³ + p·w + q = 0 with y = w + u/3, p = −u²/3, q = −2u³/27 − u·a²
    # (the divisions by 3 and 27 as products with the rounded reciprocals: within an ulp, and
    # a scalar division costs several multiplications' throughput on this latency-bound path)
    u2_27 = u * u * _ONE_27TH
    half_q = u * (u2_27 + 0.5 * a2)  # = −q/2 > 0
    # (q/2)² + (p/3)³ with the u⁶/729 terms cancelled analytically
    disc = u * u * a2 * (u2_27 + 0.25 * a2)
    big = cbrt_fast(half_q + math.sqrt(disc))
    return s, u, u * _ONE_THIRD + big + u * u / (9.0 * big)


@njit(inline="always")
def check_valve_inverse_slope(flow, flow_coefficient, cracking_pressure, p_transition):
    """:func:`check_valve_inverse` and the valve law's slope ``dQ/dΔP`` there (leakage ignored).

    The slope follows from the inverse's own intermediates without another root: with
    ``s = Q/C_cv``, the opening ``u`` and ``y = ΔP − P_crack``,
    ``dQ/dΔP = C_cv·R'(u)·O'(y)`` where ``R'(u) = (u²/2 + a²)·s/((u² + a²)·u)`` (since
    ``(u² + a²)^{1/4} = u/s``) and ``O'(y) = (y⁴ + 3a²y²)/(y² + a²)²``: the same value as
    :func:`check_valve_flow_slope` at the returned drop, less its leakage term. ``flow > 0``.
    """
    a2 = p_transition * p_transition
    s, u, y = _valve_law_inverse(flow, flow_coefficient, p_transition)
    y2 = y * y
    r_y = y2 + a2
    # one division for the product of the two factors' quotients
    slope = flow_coefficient * (0.5 * u * u + a2) * s * (y2 * y2 + 3.0 * a2 * y2) / (
        (u * u + a2) * u * r_y * r_y)
    return cracking_pressure + y, slope


# --- the valve inverse from a table ---------------------------------------------------------------
# The check-valve law without leakage has one shape for every valve: with ``a = p_transition``,
# ``y = a·Y(σ)`` for ``σ = Q/(C_cv·√a)``, where ``Y`` inverts ``σ = U/(U² + 1)^{1/4}``,
# ``U = Y³/(Y² + 1)`` (the regularised square root and the opening of check_valve_flow scaled by
# ``a``). So one table of ``Y`` serves all valves: cubic Hermite segments between knots
# ``σ_k = 2^e·(1 + j/64)``, found from the float's bits (exponent and top 6 mantissa bits, no
# logarithm), values and slopes at the knots from the closed form. Relative error of ``Y``
# below 4e-10 (measured: 2.5e-10; of ``dY/dσ`` 9e-8), tested; outside ``[2^-12, 2^12)`` the
# closed form.
_INV_TABLE_BITS = 6
_INV_TABLE_OCTAVES = (-12, 12)
_INV_SHIFT = 52 - _INV_TABLE_BITS
_INV_MASK = (1 << _INV_SHIFT) - 1
_INV_FRACTION = 2.0 ** -_INV_SHIFT
_INV_SIGMA_LO = 2.0 ** _INV_TABLE_OCTAVES[0]
_INV_SIGMA_HI = 2.0 ** _INV_TABLE_OCTAVES[1]
_INV_BITS_LO = int(np.array(_INV_SIGMA_LO).view(np.int64))


def _unit_valve_inverse(sigma):
    """``Y(σ)`` and ``dY/dσ`` of the unit valve (a = 1), closed form (_valve_law_inverse)."""
    s2 = sigma * sigma
    u = np.sqrt(0.5 * s2 * (s2 + np.sqrt(s2 * s2 + 4.0)))
    half_q = u * (u * u / 27.0 + 0.5)
    disc = u * u * (u * u / 27.0 + 0.25)
    big = np.cbrt(half_q + np.sqrt(disc))
    y = u / 3.0 + big + u * u / (9.0 * big)
    dsigma_du = (0.5 * u * u + 1.0) / (u * u + 1.0) ** 1.25
    du_dy = (y**4 + 3.0 * y * y) / (y * y + 1.0) ** 2
    return y, 1.0 / (dsigma_du * du_dy)


def _valve_inverse_table():
    """Rows ``[Y_k, Y_k+1, w·Y'_k, w·Y'_k+1]`` per segment of width ``w``, and ``1/w``."""
    lo, hi = _INV_TABLE_OCTAVES
    n = (hi - lo) << _INV_TABLE_BITS
    k = np.arange(n + 1)
    knots = np.ldexp(1.0 + (k % (1 << _INV_TABLE_BITS)) / float(1 << _INV_TABLE_BITS),
                     lo + (k >> _INV_TABLE_BITS))
    y, dy = _unit_valve_inverse(knots)
    w = np.diff(knots)
    table = np.column_stack([y[:-1], y[1:], w * dy[:-1], w * dy[1:]])
    return np.ascontiguousarray(table), 1.0 / w


_INV_TABLE, _INV_TABLE_INV_WIDTH = _valve_inverse_table()


@njit(inline="always")
def unit_valve_inverse_tabulated(sigma):
    """``Y(σ)`` and ``dY/dσ`` of the unit valve from the table, for ``2^-12 ≤ σ < 2^12``
    (module notes above :func:`check_valve_inverse_slope_tabulated`)."""
    bits = _float_bits(sigma)
    k = (bits - _INV_BITS_LO) >> _INV_SHIFT
    t = (bits & _INV_MASK) * _INV_FRACTION  # position within the segment, exact
    y0 = _INV_TABLE[k, 0]
    y1 = _INV_TABLE[k, 1]
    d0 = _INV_TABLE[k, 2]
    d1 = _INV_TABLE[k, 3]
    t2 = t * t
    t3 = t2 * t
    dy = y1 - y0
    y = y0 + t * d0 + t2 * (3.0 * dy - 2.0 * d0 - d1) + t3 * (d0 + d1 - 2.0 * dy)
    slope = (d0 + 2.0 * t * (3.0 * dy - 2.0 * d0 - d1) + 3.0 * t2 * (d0 + d1 - 2.0 * dy)) * \
        _INV_TABLE_INV_WIDTH[k]
    return y, slope


@njit(inline="always")
def check_valve_inverse_slope_tabulated(flow, flow_coefficient, cracking_pressure,
                                        p_transition, sigma_per_flow):
    """:func:`check_valve_inverse_slope` from the unit valve's table: the drop
    ``P_crack + a·Y(σ)`` with ``σ = Q·sigma_per_flow`` (``sigma_per_flow = 1/(C_cv·√a)``,
    ``a = p_transition``) and the law's slope ``dQ/dΔP = 1/(sigma_per_flow·a·Y'(σ))``;
    the closed form outside the table. Within 4e-10 of the closed form's drop beyond
    cracking (1e-4 Pa at 3 bar), at a fraction of its cost: the closed form is a chain of
    three square roots, a cube root and four divisions (≈ 50 ns), the table a lookup and a
    cubic (issue 12). ``flow > 0``.
    """
    sigma = flow * sigma_per_flow
    if not (_INV_SIGMA_LO <= sigma < _INV_SIGMA_HI):
        return check_valve_inverse_slope(flow, flow_coefficient, cracking_pressure,
                                         p_transition)
    y, dy = unit_valve_inverse_tabulated(sigma)
    return cracking_pressure + p_transition * y, 1.0 / (sigma_per_flow * p_transition * dy)


@njit(cache=True)
def laminar_pipe_resistance(length, diameter, viscosity):
    """Laminar Darcy–Weisbach pipe resistance ``ΔP/Q`` [Pa·s/m³].

    Seed 001 §2.1(3): ``ΔP_pl = λ·ρv²/2`` with ``λ = f·L/D`` and ``f = 64/Re`` gives
    ``ΔP_pl = 32·μ·L·v/D²``; with ``v = 4Q/(πD²)`` this is ``ΔP_pl = 128·μ·L·Q/(π·D⁴)``
    (Hagen–Poiseuille). Seed 001 prints ``32·σ·ρ·v·L/D²`` with σ the kinematic viscosity, which is
    the same since ``μ = σ·ρ``.

    Parameters
    ----------
    length, diameter : float
        Pipe length and inner diameter [m].
    viscosity : float
        Dynamic viscosity μ [Pa·s].
    """
    if length <= 0.0:
        return 0.0
    return 128.0 * viscosity * length / (math.pi * diameter**4)


@njit(cache=True)
def pipe_reynolds(flow, diameter, density, viscosity):
    """Reynolds number ``Re = ρ·v·D/μ`` of a pipe flow (seed 001 §2.1(3)) [-]."""
    if diameter <= 0.0:
        return 0.0
    v = 4.0 * abs(flow) / (math.pi * diameter * diameter)
    return density * v * diameter / viscosity


# --- accumulators ------------------------------------------------------------------------------
# Accumulator state: oil volume V [m³] held in the accumulator. V < 0 is the piston or bladder
# pressed against its empty stop, modelled as a very stiff linear compliance ``P_pre + K_stop·V``.
# The corner between stop and gas (or spring) law is smoothed over the stop travel
# ``δ = P_pre/K_stop`` with a softplus ``s(V)`` of the volume, built from the stored energy
# ``E(V) = E_law(s) + P_pre·(V − s) + K_stop·(V − s)²/2`` so that pressure ``P = dE/dV`` and energy
# stay exactly consistent (the energy balance closes) and ``P(V)`` is smooth and increasing; an
# exact corner makes the solution slide along a kink when the line sits at the preload, which
# stalls any integrator.


@njit(cache=True)
def _gas_law(volume, capacity, preload_gauge, exponent, atmospheric):
    """Polytropic gas pressure (gauge) and stored energy for ``0 <= V < V_ac``."""
    v_gas = max(capacity - volume, 1e-6 * capacity)
    p0 = preload_gauge + atmospheric
    p_abs = p0 * (capacity / v_gas) ** exponent
    if abs(exponent - 1.0) < 1e-12:
        e_abs = p0 * capacity * math.log(capacity / v_gas)
    else:
        e_abs = p0 * capacity**exponent * (v_gas ** (1.0 - exponent)
                                           - capacity ** (1.0 - exponent)) / (exponent - 1.0)
    return p_abs - atmospheric, e_abs - atmospheric * volume


@njit(cache=True)
def _spring_law(volume, capacity, preload_gauge, compliance, stop_stiffness):
    """Spring accumulator pressure and energy for ``V >= 0`` (stiff full stop beyond capacity)."""
    if volume <= capacity:
        return preload_gauge + volume / compliance, preload_gauge * volume + 0.5 * volume**2 / \
            compliance
    dv = volume - capacity
    p_full = preload_gauge + capacity / compliance
    e_full = preload_gauge * capacity + 0.5 * capacity**2 / compliance
    return p_full + stop_stiffness * dv, e_full + p_full * dv + 0.5 * stop_stiffness * dv * dv


@njit(cache=True)
def _with_empty_stop(volume, law_p, law_e, s, ds, preload_gauge, stop_stiffness):
    """Blend a law evaluated at ``s = softplus(V)`` with the empty stop (see module notes)."""
    gap = volume - s
    p = law_p * ds + (1.0 - ds) * (preload_gauge + stop_stiffness * gap)
    e = law_e + preload_gauge * gap + 0.5 * stop_stiffness * gap * gap
    return p, e


@njit(cache=True)
def gas_accumulator_state(volume, capacity, preload_gauge, polytropic_exponent, atmospheric,
                          stop_stiffness):
    """Oil-side gauge pressure [Pa] and stored energy [J] of a gas-charged accumulator.

    Seed 002 eq. 4: for ``P > P_pc`` the stored oil volume is
    ``V_acf = V_ac·(1 − (P_pc/P)^{1/k})``, i.e. the polytropic law ``P·(V_ac − V)^k =
    P_pc·V_ac^k``, inverted here for P. The polytropic law holds for absolute pressures; the seed's
    preload of 20 bar is read as gauge and converted with the atmospheric pressure.
    Differentiating gives seed 002 eq. 3, ``dP/dt = k·P·Q_ac/(V_ac − V_acf)``, which is what
    integrating ``dV/dt = Q_ac`` reproduces. The energy is ``E(V) = ∫_0^V P_gauge dV'``:
    ``P_pc,abs·V_ac^k·[(V_ac−V)^{1−k} − V_ac^{1−k}]/(k−1) − P_atm·V`` (``k = 1``: logarithm).

    Parameters
    ----------
    volume : float
        Oil volume in the accumulator [m³]; negative means empty and pressed on its stop.
    capacity : float
        Gas capacity ``V_ac`` [m³].
    preload_gauge : float
        Precharge ``P_pc`` [Pa gauge].
    polytropic_exponent : float
        ``k_ac`` [-] (1.4 adiabatic nitrogen, 1.0 isothermal).
    atmospheric : float
        Atmospheric pressure [Pa].
    stop_stiffness : float
        Pressure per oil volume of the empty-stop compliance [Pa/m³].
    """
    width = max(preload_gauge, 1e4) / stop_stiffness
    s, ds = softplus(volume, width)
    lp, le = _gas_law(s, capacity, preload_gauge, polytropic_exponent, atmospheric)
    return _with_empty_stop(volume, lp, le, s, ds, preload_gauge, stop_stiffness)


@njit(cache=True)
def spring_accumulator_state(volume, capacity, preload_gauge, compliance, stop_stiffness):
    """Oil-side gauge pressure [Pa] and stored energy [J] of a spring-loaded accumulator.

    Seed 001 §2.1(5) writes the volume change ``V_slac = A_change·(x + β·ΔP)``: the oil volume is
    the accumulator piston area times its travel, and the travel grows linearly with pressure
    through the spring. railregen uses the equivalent linear law ``V = C_s·(P − P_pre)`` with the
    compliance ``C_s = A_change·β`` [m³/Pa] (β read as travel per pressure), between an empty stop
    (V = 0) and a full stop (V = capacity).
    """
    width = max(preload_gauge, 1e4) / stop_stiffness
    s, ds = softplus(volume, width)
    lp, le = _spring_law(s, capacity, preload_gauge, compliance, stop_stiffness)
    return _with_empty_stop(volume, lp, le, s, ds, preload_gauge, stop_stiffness)


@njit(cache=True)
def _stop_blend_stiffness(volume, law_p, law_k, s, ds, inv_width, preload_gauge,
                          stop_stiffness):
    """``dP/dV`` of :func:`_with_empty_stop` (``law_k = dP_law/ds``, ``ds/dV = ds·(1 − ds)/w``,
    ``inv_width = 1/w``)."""
    dds = ds * (1.0 - ds) * inv_width
    gap = volume - s
    return (law_k * ds * ds + law_p * dds - dds * (preload_gauge + stop_stiffness * gap)
            + (1.0 - ds) * (1.0 - ds) * stop_stiffness)


@njit(cache=True)
def gas_accumulator_stiffness(volume, capacity, preload_gauge, polytropic_exponent, atmospheric,
                              stop_stiffness):
    """``dP/dV`` [Pa/m³] of :func:`gas_accumulator_state` (same arguments).

    The polytropic law gives ``dP/dV = k·P_abs/(V_ac − V)`` (seed 002 eq. 3 divided by the flow);
    the empty-stop blend is differentiated exactly, so that this is the slope of the pressure that
    :func:`gas_accumulator_state` returns.
    """
    width = max(preload_gauge, 1e4) / stop_stiffness
    s, ds = softplus(volume, width)
    lp, _ = _gas_law(s, capacity, preload_gauge, polytropic_exponent, atmospheric)
    v_gas = capacity - s
    if v_gas > 1e-6 * capacity:
        lk = polytropic_exponent * (lp + atmospheric) / v_gas
    else:
        lk = 0.0  # clamped gas volume (see _gas_law)
    return _stop_blend_stiffness(volume, lp, lk, s, ds, 1.0 / width, preload_gauge,
                                 stop_stiffness)


@njit(cache=True)
def spring_accumulator_stiffness(volume, capacity, preload_gauge, compliance, stop_stiffness):
    """``dP/dV`` [Pa/m³] of :func:`spring_accumulator_state` (same arguments)."""
    width = max(preload_gauge, 1e4) / stop_stiffness
    s, ds = softplus(volume, width)
    lp, _ = _spring_law(s, capacity, preload_gauge, compliance, stop_stiffness)
    lk = 1.0 / compliance if s <= capacity else stop_stiffness
    return _stop_blend_stiffness(volume, lp, lk, s, ds, 1.0 / width, preload_gauge,
                                 stop_stiffness)


@njit(inline="always")
def _stop_blend_curvature(volume, law_p, law_k, law_k2, s, ds, inv_width, preload_gauge,
                          stop_stiffness):
    """``d²P/dV²`` of :func:`_with_empty_stop`: with ``σ = ds``, ``σ' = σ(1 − σ)/w``,
    ``σ'' = σ'(1 − 2σ)/w`` and the law's ``L, L', L''`` at ``s``,
    ``P'' = L''σ³ + 3L'σσ' + σ''·(L − P_pre − K_stop·(V − s)) − 3K_stop·σ'(1 − σ)`` (the
    derivative of :func:`_stop_blend_stiffness`)."""
    d1 = ds * (1.0 - ds) * inv_width
    d2 = d1 * (1.0 - 2.0 * ds) * inv_width
    return (law_k2 * ds * ds * ds + 3.0 * law_k * ds * d1
            + d2 * (law_p - preload_gauge - stop_stiffness * (volume - s))
            - 3.0 * stop_stiffness * d1 * (1.0 - ds))


@njit(inline="always")
def gas_accumulator_pressure_stiffness_curvature(volume, capacity, preload_gauge,
                                                 polytropic_exponent, atmospheric,
                                                 stop_stiffness, width, inv_width):
    """Pressure [Pa], ``dP/dV`` [Pa/m³] and ``d²P/dV²`` [Pa/m⁶] of :func:`gas_accumulator_state`
    in one pass.

    The same formulas as :func:`gas_accumulator_state` and :func:`gas_accumulator_stiffness`
    (one softplus and one power instead of two and four, no energy), and the polytropic law's
    ``L'' = (n + 1)·L'/(V_ac − s)`` blended with the stop (:func:`_stop_blend_curvature`): the
    line node's pressure on the IMEX integrator's hot path, which passes the stop blend's width
    ``w = max(P_pre, 1e4 Pa)/K_stop`` and ``1/w`` (:data:`railregen.damper.layout.ACC_WIDTH`).
    Inlined, a caller that drops the curvature does not compute it.
    """
    s, ds = softplus_scaled(volume, width, inv_width)
    v_gas = max(capacity - s, 1e-6 * capacity)
    p_abs = (preload_gauge + atmospheric) * (capacity / v_gas) ** polytropic_exponent
    lp = p_abs - atmospheric
    if capacity - s > 1e-6 * capacity:
        lk = polytropic_exponent * p_abs / (capacity - s)
        lk2 = (polytropic_exponent + 1.0) * lk / (capacity - s)
    else:
        lk = lk2 = 0.0
    gap = volume - s
    p = lp * ds + (1.0 - ds) * (preload_gauge + stop_stiffness * gap)
    return (p, _stop_blend_stiffness(volume, lp, lk, s, ds, inv_width, preload_gauge,
                                     stop_stiffness),
            _stop_blend_curvature(volume, lp, lk, lk2, s, ds, inv_width, preload_gauge,
                                  stop_stiffness))


@njit(inline="always")
def spring_accumulator_pressure_stiffness_curvature(volume, capacity, preload_gauge,
                                                    inv_compliance, stop_stiffness, width,
                                                    inv_width):
    """Pressure [Pa], ``dP/dV`` [Pa/m³] and ``d²P/dV²`` [Pa/m⁶] of
    :func:`spring_accumulator_state` in one pass (its formulas and those of
    :func:`spring_accumulator_stiffness`; the linear law's ``L'' = 0`` on either side of the
    full stop, blended with the empty stop), with the reciprocal of the compliance ``1/C_s`` and
    the stop blend's width and its reciprocal given
    (:func:`gas_accumulator_pressure_stiffness_curvature`)."""
    s, ds = softplus_scaled(volume, width, inv_width)
    if s <= capacity:
        lp = preload_gauge + s * inv_compliance
        lk = inv_compliance
    else:
        lp = preload_gauge + capacity * inv_compliance + stop_stiffness * (s - capacity)
        lk = stop_stiffness
    gap = volume - s
    p = lp * ds + (1.0 - ds) * (preload_gauge + stop_stiffness * gap)
    return (p, _stop_blend_stiffness(volume, lp, lk, s, ds, inv_width, preload_gauge,
                                     stop_stiffness),
            _stop_blend_curvature(volume, lp, lk, 0.0, s, ds, inv_width, preload_gauge,
                                  stop_stiffness))
