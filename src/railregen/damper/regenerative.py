"""Hydraulic–electric regenerative damper: PSRD (seed 001 §2.1) and HERD (seed 002 §2.2).

Circuit: cylinder (chambers A rod-free, B rod side) → laminar line per chamber → rectifier bridge of
four check valves (tank → chamber, chamber → high-pressure line) → high-pressure line with an
accumulator (gas-charged, spring-loaded or none) → hydraulic motor → tank; the motor drives a DC
permanent-magnet generator feeding the external load resistor.

Formulation (design.md §3, "choose formulations that are well posed"):

* incompressible chambers (default, as both seeds): each chamber's outflow is ``A·|v|`` and the
  bridge-port pressure is the unique root of a strictly monotone flow balance (check valves carry a
  tiny leakage, so the root exists also at rest). Optional compressible chambers make ``p_A``,
  ``p_B`` states with ``dp/dt = β/V·(Q_in − dV/dt)``;
* the high-pressure line has a physical compliance ``C_line`` (line volume / effective bulk
  modulus). Without accumulator (seed 002's secondary HERD) the line pressure is a state, which
  keeps the circuit well posed. Behind an accumulator port the line relaxes onto the accumulator
  in ``C_line/g_port`` ≈ 1 ns (an eigenvalue of −1.2e9 1/s) with a drop of a few Pa, so by default
  it is the quasi-steady node of the accumulator: ``p_line = P_acc(V)`` and
  ``dV/dt = (Q_bridge − Q_motor)/(1 + C_line·dP_acc/dV)`` (singular-perturbation limit; the
  line is not a state, the later state slots shift down by one, :func:`state_shift`).
  ``p[LINE_MODEL] = LINE_COMPLIANT`` keeps the line as a state behind the port, for checks
  (identical to 1e-6 in mean power on the rig). The stiff stages (valves, accumulator stop, line
  on the empty stop) call for the implicit integrator of :mod:`railregen.solver.integrators`;
* shaft speed and current are states (``J_t > 0``, ``L_G > 0``); ``L_G = 0`` makes the current
  algebraic and ``J_t = L_G = 0`` the whole motor–generator algebraic (the quasi-static limit of
  seed 002 eq. 8).
"""

import math

from numba import njit

from railregen.damper import layout as L
from railregen.damper.electrics import (
    friction_torque,
    motor_ideal_flow,
    motor_leakage_flow,
    motor_torque,
)
from railregen.damper.elementary import tanh
from railregen.damper.hydraulics import (
    SOFTPLUS_LINEAR_ABOVE,
    check_valve_flow,
    check_valve_flow_and_slope,
    check_valve_inverse,
    check_valve_inverse_slope_tabulated,
    gas_accumulator_pressure_stiffness_curvature,
    gas_accumulator_state,
    gas_accumulator_stiffness,
    regularised_sqrt,
    spring_accumulator_pressure_stiffness_curvature,
    spring_accumulator_state,
    spring_accumulator_stiffness,
)


@njit(cache=True)
def _port_residual(p, q_fixed, p_chamber, r_pipe, p_line, c, crack, ptr, leak):
    """Flow balance at a bridge port (pipe inflow + tank valve − line valve) and its slope, with
    the line valve's flow and the slopes of the line and the tank valve."""
    q_tank, g_tank = check_valve_flow_and_slope(-p, c, crack, ptr, leak)
    q_line, g_line = check_valve_flow_and_slope(p - p_line, c, crack, ptr, leak)
    slope = -g_tank - g_line
    if q_fixed == q_fixed:  # incompressible: pipe carries the prescribed chamber outflow
        g = q_fixed + q_tank - q_line
    else:  # compressible: pipe flow driven by chamber pressure
        g = (p_chamber - p) / r_pipe + q_tank - q_line
        slope -= 1.0 / r_pipe
    return g, slope, q_line, g_line, g_tank


# a port flow this many times the leakage at line pressure is carried by one open valve (the
# closed form below then converges: its contraction factor 2·g_leak/(∂Q/∂ΔP) is below 1e-4)
OPEN_FLOW_FACTOR = 10.0


@njit(inline="always")
def _open_port_pressure(q_fixed, p_line, c, crack, ptr, leak, sigma_per_flow):
    """Port pressure when one valve clearly conducts the prescribed flow ``q_fixed``.

    With ``q > 0`` the line valve carries it (the tank valve is closed, ``p > 0``), with ``q < 0``
    the tank valve; in both cases the balance of the conducting valve's law with the two valves'
    leakage is ``h(ΔP) = C_cv·R(O(ΔP − P_crack)) + g_leak·(p_line + 2ΔP) − |q| = 0`` for its
    pressure drop ``ΔP`` (``ΔP = p − p_line``, resp. ``−p``). The valve law's inverse, from
    the unit valve's table (:func:`check_valve_inverse_slope_tabulated`, within 4e-10 of the
    closed form's drop, 1e-4 Pa at 3 bar; ``sigma_per_flow = 1/(C_cv·√P_trans)``), with the
    law's slope there, solves it without the leakage; Newton steps on ``h`` add the leakage (the
    first needs only that slope: the valve part of ``h`` vanishes at the inverse). The leakage
    shifts ``ΔP`` by ``δ = g_leak·(p_line + 2ΔP)/h'`` (up to a few hundred Pa where a wide open
    valve is soft);
    each step squares the relative error ``δ·h''/h'``: the second step is taken where the first
    leaves more than 1e-3 Pa (tested against a bracketed root). This replaced three closed-form
    inversions (two fixed-point passes): the same root at 40 % of the cost, and the one-pass
    slope and the skipped second step save another 30 % (issue 12).
    """
    qa = abs(q_fixed)
    dp, g_open = check_valve_inverse_slope_tabulated(qa, c, crack, ptr, sigma_per_flow)
    # h' = slope of the open valve (with its leakage) + the closed valve's leakage
    step = leak * (p_line + 2.0 * dp) / (g_open + 2.0 * leak)
    dp -= step
    # the second step moves dp by about step²·|h''/h'|/2, where |h''/h'| ≤ 2/y for the valve
    # law (2/y in its cubic opening, 1/(2y) on the square root; y = ΔP − P_crack): skipped
    # where that is below 1e-3 Pa, a force of ~5 µN (on a vehicle run with PSRDs the first
    # step is ~0.6 Pa at y ~ 4 kPa, so the second would move dp by ~1e-4 Pa)
    if step * step > 1e-3 * (dp - crack):
        q_valve, g_valve = check_valve_flow_and_slope(dp, c, crack, ptr, leak)
        dp -= (q_valve + leak * (p_line + dp) - qa) / (g_valve + leak)
    return p_line + dp if q_fixed > 0.0 else -dp


@njit(cache=True)
def solve_port_pressure(q_fixed, p_chamber, r_pipe, p_line, c, crack, ptr, leak):
    """Pressure at a rectifier-bridge port from its flow balance (safeguarded Newton).

    Solves ``q_pipe + Q_cv(0 − p) − Q_cv(p − p_line) = 0`` for ``p`` where ``q_pipe`` is the
    chamber outflow (incompressible: ``q_fixed``; compressible: pass ``q_fixed = NaN`` and the pipe
    flow is ``(p_chamber − p)/r_pipe``). The residual is strictly decreasing, so the root is unique.
    Newton starts from :func:`port_guess` (the inverted law of the conducting valve); a step
    that leaves the bracket of known residual signs is replaced by a false-position step on the
    bracket (Illinois variant: superlinear where bisection is linear), or by an outward step
    before a bracket exists. Converged when a Newton step moves ``p`` by less than 1e-10 of
    it; that test comes before the bracket test, since a step below the rounding of ``p``
    lands on the bracket's end. (With the test after it, converged solves went on bisecting
    to the tolerance: with the line in suction, ``p_line < −P_crack``, where both valves of a
    port work in their smoothed opening, one port solve in ten took 30–40 residual
    evaluations, 8 on average; now 4 on average, 6 in 99 % of the same sample.)
    """
    if (q_fixed == q_fixed and p_line >= -crack
            and abs(q_fixed) > OPEN_FLOW_FACTOR * leak * (abs(p_line) + 2.0 * (crack + ptr))):
        # one valve carries the flow; the port's other valve stays shut for p_line ≥ −P_crack
        # (its drop is −p_line minus the open valve's, at most 0 below cracking)
        return _open_port_pressure(q_fixed, p_line, c, crack, ptr, leak,
                                   1.0 / (c * math.sqrt(ptr)))
    # initial guess: the law of the valve that carries the flow, inverted in closed form (exact
    # but for the leakage), so that Newton converges in one or two steps
    if q_fixed == q_fixed:
        p = port_guess(q_fixed, p_line, c, crack, ptr)
    else:
        # compressible: the pipe (resistance r) in series with the conducting valve taken as a
        # plain orifice from its cracking pressure, (Δ − u)/r = C·sqrt(u) with Δ the chamber
        # pressure beyond cracking: a quadratic in sqrt(u)
        d_line = p_chamber - p_line - crack
        d_tank = -p_chamber - crack
        rc = r_pipe * c
        if d_line > 0.0:
            s = 2.0 * d_line / (rc + math.sqrt(rc * rc + 4.0 * d_line))
            p = p_line + crack + s * s
        elif d_tank > 0.0:
            s = 2.0 * d_tank / (rc + math.sqrt(rc * rc + 4.0 * d_tank))
            p = -crack - s * s
        else:
            p = p_chamber
    return _port_root(p, q_fixed, p_chamber, r_pipe, p_line, c, crack, ptr, leak)[0]


@njit(cache=True)
def port_guess(q_fixed, p_line, c, crack, ptr):
    """Starting point of an incompressible port's solve (:func:`solve_port_pressure`).

    The law of the valve that carries the chamber flow, inverted in closed form (exact but for
    the leakage). With the line in suction beyond both valves' cracking
    (``p_line < −2·P_crack``) both valves of a port may conduct at once, oil passing from the
    tank through the port to the line; taken as plain orifices from cracking,
    ``√b − √a = q/C`` with ``a + b = D = −p_line − 2·P_crack`` (the two drops beyond cracking),
    which gives ``√a = (−u + √(2D − u²))/2`` (``u = q/C``) where both are open,
    ``u² ≤ D`` (measured on the suction states of a vehicle run with PSRDs: 3.6 residual
    evaluations per port solve on average, against 4.0 from the one-valve inverse).
    """
    if p_line < -2.0 * crack:
        d = -p_line - 2.0 * crack
        u = q_fixed / c
        if u * u <= d:
            x = 0.5 * (-u + math.sqrt(2.0 * d - u * u))
            return -crack - x * x
    if q_fixed > 0.0:
        return p_line + check_valve_inverse(q_fixed, c, crack, ptr)
    if q_fixed < 0.0:
        return -check_valve_inverse(-q_fixed, c, crack, ptr)
    return 0.5 * p_line


@njit(cache=True)
def illinois_step(lo, hi, f_lo, f_hi, moved_lo, side):
    """False position on the bracket ``[lo, hi]`` with residuals ``f_lo``, ``f_hi`` of opposite
    signs, Illinois variant: when the same end has moved twice running (``moved_lo``: the end
    just replaced is ``lo``; ``side`` remembers the last one, 0 after a Newton step), the stale
    end's residual is halved, which keeps the convergence superlinear where plain false
    position stalls. Bisection if the chord's root falls outside the bracket (rounding).
    Returns ``(x, f_lo, f_hi, side)``."""
    if moved_lo:
        if side == 1:
            f_hi *= 0.5
        side = 1
    else:
        if side == -1:
            f_lo *= 0.5
        side = -1
    x = lo - f_lo * (hi - lo) / (f_hi - f_lo)
    if not (lo < x < hi):
        x = 0.5 * (lo + hi)
    return x, f_lo, f_hi, side


# a port solve has converged when a Newton step moves the port pressure by less than this or
# 1e-10 of it [Pa]: the step's own error is of its square (below 1e-6 Pa), a force of 5e-9 N
PORT_TOL_PA = 1e-3


@njit(inline="always")
def _newton_step_final(step, p, p_line, crack):
    """Whether the Newton step ``step`` from ``p`` lands within :data:`PORT_TOL_PA` of a
    port's root, so that no residual need be evaluated after it (:func:`_port_root`).

    The port's residual is ``g(p) = q + Q(−p) − Q(p − p_line)``; where a valve is open with
    ``y`` its drop beyond cracking, ``|Q''| ≤ (2/y)·Q'`` (:func:`_open_port_pressure`), and a
    closed valve's leakage is linear, so ``|g''/g'| ≤ 2/y_open`` (the smaller open drop) and
    Newton leaves an error of at most ``|g''/(2g')|·step² ≤ step²/y_open`` (with both shut the
    residual is linear and the step exact). That bound holds while the step stays clear of both
    valves' cracking points (within half the distance to the nearer one). Skipping the
    confirming evaluation saves one port residual of about three in the line's suction regime:
    suction node solves 972 → 841 ns, evaluations 389 → 336 ns (issue 12).
    """
    y_tank = -p - crack
    y_line = p - p_line - crack
    if abs(step) >= 0.5 * min(abs(y_tank), abs(y_line)):
        return False
    if y_tank > 0.0 and y_line > 0.0:
        y_open = min(y_tank, y_line)
    elif y_tank > 0.0:
        y_open = y_tank
    elif y_line > 0.0:
        y_open = y_line
    else:
        return True  # both shut: the residual is linear (leakage, pipe) and Newton exact
    return step * step <= PORT_TOL_PA * y_open


@njit(cache=True)
def _port_root(p, q_fixed, p_chamber, r_pipe, p_line, c, crack, ptr, leak):
    """The iterations of :func:`solve_port_pressure` from the start ``p``: returns the root, the
    line valve's flow there and the slopes of the line and the tank valve (from the last
    residual evaluation, the flow carried to the root to first order; the slopes are those of
    a point within the convergence tolerance, 1e-10 of the pressure)."""
    lo = -math.inf
    hi = math.inf
    g_lo = math.nan
    g_hi = math.nan
    side = 0  # which end the last false-position step moved (Illinois halving)
    q_line = g_line = g_tank = 0.0
    for _ in range(200):
        g, slope, q_line, g_line, g_tank = _port_residual(p, q_fixed, p_chamber, r_pipe, p_line,
                                                         c, crack, ptr, leak)
        if g > 0.0:
            lo = p
            g_lo = g
        elif g < 0.0:
            hi = p
            g_hi = g
        else:
            return p, q_line, g_line, g_tank
        p_new = p - g / slope
        step = p_new - p
        if abs(step) <= max(1e-10 * (1.0 + abs(p)), PORT_TOL_PA) or _newton_step_final(
                step, p, p_line, crack):
            # converged (tested before the bracket: a Newton step below the rounding of p
            # lands on the bracket's end, which must not count as leaving it)
            return p_new, q_line + g_line * step, g_line, g_tank
        if not (lo < p_new < hi):
            if lo > -math.inf and hi < math.inf:
                p_new, g_lo, g_hi, side = illinois_step(lo, hi, g_lo, g_hi, g > 0.0, side)
            else:  # no bracket yet: step out geometrically on the side the sign points to
                span = crack + ptr + abs(p_line) + 1.0
                p_new = p + span if g > 0.0 else p - span
        else:
            side = 0
        if abs(p_new - p) <= 1e-10 * (1.0 + abs(p)) or hi - lo <= 1e-10 * (1.0 + abs(p)):
            return p_new, q_line + g_line * (p_new - p), g_line, g_tank
        p = p_new
    return p, q_line, g_line, g_tank


@njit(cache=True)
def _shaft_residual(omega, p, p_line, current_fixed):
    """Torque balance of a massless shaft (J_t = 0); current algebraic when L_G = 0."""
    q_i = motor_ideal_flow(omega, p[L.DISPLACEMENT])
    p_eff = p_line - p[L.F_HM] * q_i
    t_i = p[L.DISPLACEMENT] * p_eff / (2.0 * math.pi)
    t_m = motor_torque(t_i, omega, p[L.ETA_MECH])
    if current_fixed == current_fixed:
        current = current_fixed
    else:
        current = p[L.K_EMF] * omega / (p[L.R_INTERNAL] + p[L.R_LOAD])
    return t_m - p[L.K_TORQUE] * current - friction_torque(
        omega, p[L.T_FRICTION], p[L.W_FRICTION], p[L.B_VISCOUS])


@njit(cache=True)
def solve_quasistatic_speed(p, p_line, current_fixed):
    """Shaft speed of a massless motor–generator shaft (bisection on a decreasing residual)."""
    r = p[L.R_INTERNAL] + p[L.R_LOAD]
    w_scale = abs(p_line) * p[L.DISPLACEMENT] / (2.0 * math.pi) * r / (
        p[L.K_TORQUE] * p[L.K_EMF]) + 1.0
    lo = -w_scale
    hi = w_scale
    while _shaft_residual(lo, p, p_line, current_fixed) < 0.0:
        lo *= 2.0
    while _shaft_residual(hi, p, p_line, current_fixed) > 0.0:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if _shaft_residual(mid, p, p_line, current_fixed) > 0.0:
            lo = mid
        else:
            hi = mid
        if hi - lo <= 1e-13 * (1.0 + abs(mid)):
            break
    return 0.5 * (lo + hi)


@njit(cache=True)
def accumulator_state(p, volume):
    """Oil-side gauge pressure [Pa] and stored energy [J] of the configured accumulator."""
    kind = int(p[L.ACC_KIND])
    if kind == L.ACC_GAS:
        return gas_accumulator_state(volume, p[L.ACC_CAPACITY], p[L.ACC_PRELOAD],
                                     p[L.ACC_EXPONENT], p[L.P_ATM], p[L.ACC_STOP])
    if kind == L.ACC_SPRING:
        return spring_accumulator_state(volume, p[L.ACC_CAPACITY], p[L.ACC_PRELOAD],
                                        p[L.ACC_COMPLIANCE], p[L.ACC_STOP])
    return 0.0, 0.0


@njit(cache=True)
def accumulator_stiffness(p, volume):
    """``dP/dV`` [Pa/m³] of the configured accumulator's pressure (0 without accumulator)."""
    kind = int(p[L.ACC_KIND])
    if kind == L.ACC_GAS:
        return gas_accumulator_stiffness(volume, p[L.ACC_CAPACITY], p[L.ACC_PRELOAD],
                                         p[L.ACC_EXPONENT], p[L.P_ATM], p[L.ACC_STOP])
    if kind == L.ACC_SPRING:
        return spring_accumulator_stiffness(volume, p[L.ACC_CAPACITY], p[L.ACC_PRELOAD],
                                            p[L.ACC_COMPLIANCE], p[L.ACC_STOP])
    return 0.0


@njit(cache=True)
def accumulator_pressure_stiffness(p, volume):
    """:func:`accumulator_state`'s pressure and :func:`accumulator_stiffness` in one pass (with
    the derived reciprocals of the parameter vector, :func:`railregen.damper.layout.derive`)."""
    pressure, stiffness, _ = accumulator_pressure_stiffness_curvature(p, volume)
    return pressure, stiffness


@njit(inline="always")
def accumulator_pressure_stiffness_curvature(p, volume):
    """:func:`accumulator_pressure_stiffness` and ``d²P/dV²`` [Pa/m⁶] of the configured
    accumulator (0, 0, 0 without one). Inlined: where the curvature is dropped it is not
    computed."""
    kind = int(p[L.ACC_KIND])
    if kind == L.ACC_GAS:
        return gas_accumulator_pressure_stiffness_curvature(
            volume, p[L.ACC_CAPACITY], p[L.ACC_PRELOAD], p[L.ACC_EXPONENT], p[L.P_ATM],
            p[L.ACC_STOP], p[L.ACC_WIDTH], p[L.INV_ACC_WIDTH])
    if kind == L.ACC_SPRING:
        return spring_accumulator_pressure_stiffness_curvature(
            volume, p[L.ACC_CAPACITY], p[L.ACC_PRELOAD], p[L.INV_ACC_COMPLIANCE],
            p[L.ACC_STOP], p[L.ACC_WIDTH], p[L.INV_ACC_WIDTH])
    return 0.0, 0.0, 0.0


@njit(cache=True)
def line_is_quasi_steady(p):
    """Whether the high-pressure line is the quasi-steady node of the accumulator (see module)."""
    return int(p[L.ACC_KIND]) != L.ACC_NONE and int(p[L.LINE_MODEL]) != L.LINE_COMPLIANT


@njit(cache=True)
def state_shift(p):
    """1 when ``p_line`` is not a state (quasi-steady line node): the later slots move down."""
    return 1 if line_is_quasi_steady(p) else 0


@njit(cache=True)
def chamber_volumes(p, x):
    """Volumes of chambers A and B [m³] at extension ``x`` measured from mid-stroke."""
    half = 0.5 * p[L.STROKE]
    v_a = p[L.V_DEAD] + p[L.A_CAP] * (half + x)
    v_b = p[L.V_DEAD] + p[L.A_ROD] * (half - x)
    return max(v_a, p[L.V_DEAD] * 1e-3), max(v_b, p[L.V_DEAD] * 1e-3)


@njit(cache=True)
def incompressible_bridge(p, v, p_line):
    """Chamber outflows and bridge-port pressures of incompressible chambers.

    Chamber A delivers ``q_A = −A_A·v`` and chamber B ``q_B = A_B·v`` (compression, ``v < 0``,
    pushes oil out of A); each port pressure is the root of its flow balance
    (:func:`solve_port_pressure`). Returns ``(q_A, q_B, p_port_A, p_port_B)``.
    """
    c = p[L.CV_COEFF]
    crack = p[L.CV_CRACK]
    ptr = p[L.CV_PTRANS]
    leak = p[L.CV_LEAK]
    r_pipe = p[L.R_PIPE]
    qa = -p[L.A_CAP] * v
    qb = p[L.A_ROD] * v
    if _bridge_is_open(p, v, p_line):
        # both ports through one open valve (the usual case): the two closed forms inline, side
        # by side, so that the processor overlaps their chains of roots and divisions (as
        # separate calls they ran one after the other: 2 × 55 ns, issue 12)
        spf = p[L.CV_SIGMA_PER_FLOW]
        port_a = _open_port_pressure(qa, p_line, c, crack, ptr, leak, spf)
        port_b = _open_port_pressure(qb, p_line, c, crack, ptr, leak, spf)
    else:
        port_a = solve_port_pressure(qa, 0.0, r_pipe, p_line, c, crack, ptr, leak)
        port_b = solve_port_pressure(qb, 0.0, r_pipe, p_line, c, crack, ptr, leak)
    return qa, qb, port_a, port_b


@njit(cache=True)
def port_valve_flows(q_fixed, port, p_line, c, crack, ptr, leak):
    """Flows of a port's line valve (port → line) and tank valve (tank → port) at its pressure
    ``port``, the root of the port's balance ``q_fixed + q_tank − q_line = 0`` for the chamber
    outflow ``q_fixed`` (incompressible chambers, :func:`solve_port_pressure`).

    A valve below its cracking pressure passes exactly its leakage; the other valve's flow then
    follows from the balance, so only where both conduct (the line in suction) is a valve law
    evaluated. Equal to the two laws at the root within the port solve's tolerance (1e-10 of
    the pressure), and the port's mass balance holds exactly.
    """
    d_line = port - p_line
    if d_line <= crack:
        q_line = leak * d_line
        return q_line, q_line - q_fixed
    q_tank = check_valve_flow(-port, c, crack, ptr, leak)
    return q_fixed + q_tank, q_tank


@njit(cache=True)
def hydraulic_force(p, v, p_line):
    """Chamber-pressure force ``p_B·A_B − p_A·A_A`` of incompressible chambers [N] (no seal).

    Seed 001 eq. F_D without the friction term: the chamber pressures are the port pressures
    plus the line drops ``R_pipe·q`` (:func:`incompressible_bridge`).
    """
    r_pipe = p[L.R_PIPE]
    qa, qb, port_a, port_b = incompressible_bridge(p, v, p_line)
    return (port_b + r_pipe * qb) * p[L.A_ROD] - (port_a + r_pipe * qa) * p[L.A_CAP]


@njit(cache=True)
def stick_band_half_width(p, p_line):
    """Half-width ``v_b`` [m/s] of the stick band of the partitioned (IMEX) formulation.

    At a velocity reversal the rectifier's force jumps by
    ``ΔF = (A_A + A_B)·(p_line + 2·P_crack)`` (the delivering chamber changes from A to B)
    across a width of a few µm/s set by the closed valves' leakage: a dashpot of ~1e8 N·s/m that
    no explicit step resolves. Within ``|v| < v_b = ΔF·h·g_dd/κ`` (``h`` the step, ``g_dd`` the
    damper's mobility ``G·M⁻¹·Gᵀ``, ``κ`` the band factor, all in ``p[STICK_BAND] = h·g_dd/κ``)
    the force is interpolated between the two slip forces (:func:`stick_band_force`): a slope
    ``ΔF/(2·v_b) = κ/(2·h·g_dd)`` that the explicit mechanics take stably, converging to the
    switch as ``h → 0``. It is the numerical counterpart of what smooths the switch physically,
    the chambers' compressibility (≈ 6 µm of stroke per bar). 0 without a jump (suction).
    """
    jump = (p[L.A_CAP] + p[L.A_ROD]) * (p_line + 2.0 * p[L.CV_CRACK])
    if jump <= 0.0:
        return 0.0
    return p[L.STICK_BAND] * jump


@njit(cache=True)
def stick_band_force(p, v, vb, p_line):
    """Hydraulic force inside the stick band ``|v| < v_b`` [N]: linear between the slip forces
    :func:`hydraulic_force` at ``−v_b`` and ``+v_b`` (:func:`stick_band_half_width`)."""
    f_minus = hydraulic_force(p, -vb, p_line)
    f_plus = hydraulic_force(p, vb, p_line)
    return f_minus + (v + vb) / (2.0 * vb) * (f_plus - f_minus)


@njit(cache=True)
def node_storage(p, s):
    """Oil stored in the high-pressure node ``W`` [m³], ``dW/ds``, ``p_line`` [Pa], ``dp_line/ds``.

    The node is the accumulator and the line: ``W = V + C_line·p_line`` with the accumulator's
    oil volume ``s = V`` and ``p_line = P_acc(V)`` (quasi-steady line node), or ``W = C_line·s``
    with ``s = p_line`` without accumulator. ``dW/dt = Q_bridge − Q_motor`` is the node's volume
    balance (:func:`line_node_flow`), the form in which the IMEX integrator takes its implicit
    stages: ``W`` increases with ``s`` and the net flow decreases with ``p_line``, so each stage
    equation has one root. (In terms of ``V`` it need not: ``dV/dt = Q/(1 + C_line·dP/dV)``
    grows with ``V`` where the accumulator leaves its empty stop while filling.)
    """
    w, dw, p_line, k, _ = node_storage_curvature(p, s)
    return w, dw, p_line, k


@njit(cache=True)
def node_storage_curvature(p, s):
    """:func:`node_storage` and ``d²p_line/ds²``: ``(W, dW/ds, p_line, dp_line/ds,
    d²p_line/ds²)`` (the accumulator's curvature, 0 where the state is the line pressure)."""
    c_line = p[L.C_LINE]
    if line_is_quasi_steady(p):
        p_line, k, k2 = accumulator_pressure_stiffness_curvature(p, s)
        return s + c_line * p_line, 1.0 + c_line * k, p_line, k, k2
    return c_line * s, c_line, s, 1.0, 0.0


@njit(cache=True)
def bridge_node_flow(p, p_line, v, omega, guess_a, guess_b):
    """Net flow into the high-pressure node ``Q_bridge − Q_motor`` [m³/s] at line pressure
    ``p_line`` and its slope ``∂Q/∂p_line``, from port-pressure starts ``guess_a``, ``guess_b``.

    Returns ``(Q, ∂Q/∂p_line, p_port_A, p_port_B, ∂p_port_A/∂p_line, ∂p_port_B/∂p_line)``. The
    port sensitivities (implicit differentiation of a port's balance: ``g_l/(g_l + g_t)``, the
    line valve's share of the port's two conductances) carry a port solution to the next line
    pressure of a node solve to first order, so that its port solves start within the square of
    the step (:func:`_node_newton`).
    """
    c = p[L.CV_COEFF]
    crack = p[L.CV_CRACK]
    ptr = p[L.CV_PTRANS]
    leak = p[L.CV_LEAK]
    qa = -p[L.A_CAP] * v
    qb = p[L.A_ROD] * v
    port_a, ql_a, gl_a, gt_a = _port_root(guess_a, qa, 0.0, 0.0, p_line, c, crack, ptr, leak)
    port_b, ql_b, gl_b, gt_b = _port_root(guess_b, qb, 0.0, 0.0, p_line, c, crack, ptr, leak)
    q_ideal = motor_ideal_flow(omega, p[L.DISPLACEMENT])
    q_motor = q_ideal + motor_leakage_flow(q_ideal, p_line, p[L.ETA_VOL], p[L.P_LEAK_SCALE])
    th = tanh(p_line * p[L.INV_P_LEAK_SCALE])
    sa = gl_a / (gl_a + gt_a)
    sb = gl_b / (gl_b + gt_b)
    dq_dp = -(gt_a * sa + gt_b * sb) - (
        1.0 / p[L.ETA_VOL] - 1.0) * abs(q_ideal) * (1.0 - th * th) * p[L.INV_P_LEAK_SCALE]
    return ql_a + ql_b - q_motor, dq_dp, port_a, port_b, sa, sb


@njit(cache=True)
def line_node_flow(p, s, v, omega):
    """Net flow into the high-pressure node ``Q_bridge − Q_motor`` [m³/s] at node state ``s``,
    with ``p_line`` [Pa] and the Newton slope ``∂Q/∂p_line``.

    ``Q_bridge`` is the flow the rectifier delivers at the piston rate ``v`` (incompressible
    chambers), ``Q_motor`` the motor's flow with leakage at shaft speed ``omega`` (seed 002 eqs
    3–4, 6): the same expressions as :func:`regenerative_eval`. The slope is exact: with each
    port pressure the root of its flow balance, a port delivers
    ``∂q/∂p_line = −g_l·g_t/(g_l + g_t)``, the series conductance of its line valve and its tank
    valve (``g = ∂Q_cv/∂ΔP`` at the port's drops; implicit differentiation of the balance). With
    one valve of a port shut that is its leakage, so an open bridge gives ``−2·g_leak``; with the
    line in suction (``p_line < −P_crack``) both valves of a port conduct and the slope is that
    of the two in series, without which the node's Newton iterations crawl (measured: 5.3
    iterations there, against 1.8 on the open bridge). (:func:`bridge_node_flow` from the ports'
    closed-form starts, :func:`port_guess`.)
    """
    _, _, p_line, _ = node_storage(p, s)
    c = p[L.CV_COEFF]
    crack = p[L.CV_CRACK]
    ptr = p[L.CV_PTRANS]
    ga = port_guess(-p[L.A_CAP] * v, p_line, c, crack, ptr)
    gb = port_guess(p[L.A_ROD] * v, p_line, c, crack, ptr)
    q, dq_dp, _, _, _, _ = bridge_node_flow(p, p_line, v, omega, ga, gb)
    return q, p_line, dq_dp


# node-solve tolerance: converged when a step moves the line pressure by less than this [Pa]
# (1e-5 of a 1 MPa line). Newton's error after such a step is of its square, but a looser test
# is not safe: measured (issue 12, 8 HERDs, german-high 300 km/h, 200 m), 30 Pa moved the
# dampers' input energy by 0.07 % and 100 Pa by +40 % (a loss channel grew fivefold: the node
# and the shaft fell into a limit cycle), while 8 PSRDs on china-hsr were unchanged at 100 Pa
NODE_TOL_PA = 10.0
# iterations of a node solve (Newton/secant with bisection: 60 halve any bracket to rounding)
NODE_MAXIT = 100


@njit(cache=True)
def _bridge_is_open(p, v, p_line):
    """Whether both ports conduct through one clearly open valve at ``(v, p_line)``: then the
    delivered flow is the displacement flow less the closed valves' leakage
    (:func:`solve_port_pressure`'s closed-form branch)."""
    q_small = min(p[L.A_CAP], p[L.A_ROD]) * abs(v)
    return p_line >= -p[L.CV_CRACK] and q_small > OPEN_FLOW_FACTOR * p[L.CV_LEAK] * (
        abs(p_line) + 2.0 * (p[L.CV_CRACK] + p[L.CV_PTRANS]))


@njit(cache=True)
def solve_line_node(p, base, coef, guess, v, omega):
    """Implicit stage equation of the line node in volume form, ``W(s) = base + coef·Q(s)``.

    ``W`` is the node's stored oil and ``Q`` its net inflow (:func:`node_storage`,
    :func:`line_node_flow`): the stage of the diagonally implicit part of the IMEX method
    (solver.imex) for the node's volume balance. ``r(s) = W(s) − base − coef·Q(s)`` is
    increasing in ``s``, so the root is unique. Newton steps with the exact slope (motor
    leakage, bridge by implicit differentiation of its ports, accumulator with its smoothed
    stop), safeguarded by false position once the root is bracketed; with the bridge solved in full,
    each iterate's port solves start from the last iterate's ports carried to the new line
    pressure (:func:`bridge_node_flow`); converged when a step moves the line pressure by less than
    :data:`NODE_TOL_PA`. The node's storage is then evaluated once at the returned ``s``: its
    ``W`` is returned, from which the integrator takes the stage's inflow
    ``Q = (W − base)/coef`` (the stage derivative from the stage value, consistent with ``s``
    by construction, as in DIRK codes), and its pressure confirms the bridge regime.

    Where both bridge ports conduct through one open valve (:func:`_bridge_is_open` at the
    guess, the usual case), the delivered flow is the displacement flow less the closed valves'
    leakage, in closed form (no port solve), so the iterations only evaluate the accumulator and
    the motor: ``Q = A·|v| − g_leak·(2·p_line + 2·P_crack) − Q_motor`` (tank valve of the
    delivering port, line valve of the sucking one, their valve drops taken at cracking: ~1 % of
    the leakage, ~1e-6 of the flow; the stage's right-hand side then evaluates the bridge
    exactly). The root is checked to lie in that regime, else the full solve runs with the whole
    bridge at every iterate. Returns ``(s, W(s), iterations, converged)``.

    ``W(s)`` and the line pressure at the returned ``s`` come from the last iterate's storage
    and its slopes, ``W + W'·Δs`` (:func:`_node_newton`): the error ``W''·Δs²/2``, with the
    last step ``|Δs|·dP/ds`` below :data:`NODE_TOL_PA`, is of the order of the root's own
    Newton error, and the storage is not evaluated once more at the root (one accumulator law
    fewer per solve: 186 → 150 ns with the bridge open, issue 12).
    """
    s, w, pl, n_iter, converged, fast = _node_newton(p, base, coef, guess, v, omega, True)
    if fast and not _bridge_is_open(p, v, pl):
        # the root left the open-bridge regime: solve again with the whole bridge
        s, w, pl, n_full, converged, _ = _node_newton(p, base, coef, guess, v, omega, False)
        n_iter += n_full
    return s, w, n_iter, converged


# a node's Newton step whose error bound is below this [Pa] ends the solve (_node_step_is_final):
# a force of 1e-4 N on the PSRD's piston, 1/100 of NODE_TOL_PA and 1/300 of the 30 Pa node
# tolerance that was measured harmless (the HERD's limit cycle needed 100 Pa); 8 HERDs on
# german-high at 300 km/h give the same powers to 9 digits as without the single-step exit
NODE_FINAL_TOL_PA = 0.1


@njit(inline="always")
def _node_step_is_final(p, s, s_new, dx, k, k2, slope, coef, dq, eps, th, inv_ps):
    """Whether the open-bridge Newton step ``dx`` from ``s`` to ``s_new`` leaves the node
    within :data:`NODE_FINAL_TOL_PA` of its root, so that the solve ends without another
    iterate (:func:`_node_newton`).

    The stage residual is ``r = W − base − coef·Q`` with ``W = s + C_line·p_line(s)`` and the
    open bridge's inflow ``Q = q_disp − 2·g_leak·p_line − q_ideal − ε·tanh(p_line/p_s)``, so
    ``r'' = p''·(C_line − coef·Q') − coef·Q''·k²`` (``k = dp_line/ds``, ``p'' = k2`` its
    derivative, :func:`node_storage_curvature`; ``Q' = −2·g_leak − ε·(1 − tanh²)/p_s``,
    ``Q'' = 2ε·tanh·(1 − tanh²)/p_s²``), and Newton leaves an error of ``|r''|·dx²/(2r')``, in
    pressure times ``k``. ``p''`` is taken at ``s`` and doubled for the step: the step must be
    short against the scale on which ``p''`` changes, a tenth of the empty stop's blend width
    near the stop (within :data:`railregen.damper.hydraulics.SOFTPLUS_LINEAR_ABOVE` widths) and
    of the gas volume ``V_ac − V`` for the polytropic law, and must not cross the spring's full
    stop (a kink). Because ``W ≈ s`` dominates ``r``, one step is final in most open-bridge
    solves where the stage's guess is close: measured with 8 PSRDs, 2.04 → 1.24 iterates per
    open-bridge solve (node solves 149 → 125 ns); 8 HERDs, whose guesses miss by ~2.5 kPa on
    the accumulator's stiff empty stop, 2.08 → 1.97 (issue 12).
    """
    curvature = 2.0 * coef * eps * abs(th) * (1.0 - th * th) * inv_ps * inv_ps * k * k
    if line_is_quasi_steady(p):
        cap = p[L.ACC_CAPACITY]
        if (s <= cap) != (s_new <= cap):
            return False
        scale = math.inf
        if min(s, s_new) * p[L.INV_ACC_WIDTH] <= SOFTPLUS_LINEAR_ABOVE:
            scale = p[L.ACC_WIDTH]
        if int(p[L.ACC_KIND]) == L.ACC_GAS:
            scale = min(scale, cap - max(s, s_new))
        if not abs(dx) <= 0.1 * scale:
            return False
        curvature += 2.0 * abs(k2) * (p[L.C_LINE] + coef * abs(dq))
    return 0.5 * curvature * dx * dx * k < NODE_FINAL_TOL_PA * slope


@njit(cache=True)
def _node_newton(p, base, coef, guess, v, omega, try_open_bridge):
    """The iterations of :func:`solve_line_node`. With ``try_open_bridge`` the bridge regime
    is decided at the guess (its pressure from the first iterate's storage): the net inflow
    from the closed-form open bridge where it is open, else from the whole bridge at every
    iterate (any regime). Returns ``(s, W, p_line, iterations, converged, open_bridge_used)``,
    ``W`` and ``p_line`` at ``s`` to first order from the last iterate (:func:`solve_line_node`)."""
    leak = p[L.CV_LEAK]
    q_ideal = motor_ideal_flow(omega, p[L.DISPLACEMENT])
    eps = (1.0 / p[L.ETA_VOL] - 1.0) * abs(q_ideal)
    inv_ps = p[L.INV_P_LEAK_SCALE]
    q_disp = (p[L.A_ROD] if v > 0.0 else p[L.A_CAP]) * abs(v) - 2.0 * leak * p[L.CV_CRACK]
    c = p[L.CV_COEFF]
    crack = p[L.CV_CRACK]
    ptr = p[L.CV_PTRANS]
    qa = -p[L.A_CAP] * v
    qb = p[L.A_ROD] * v
    ga = gb = sa = sb = 0.0
    pl_ports = math.nan  # the line pressure of the last port solution
    s = guess
    lo = -math.inf
    hi = math.inf
    r_lo = r_hi = 0.0
    r_prev = math.inf
    dx_last = dx_before_last = math.inf  # the last two steps
    side = 0  # the bracket's end the last false-position step moved (Illinois halving)
    s_prev = math.nan
    open_bridge = False
    for n_iter in range(1, NODE_MAXIT + 1):
        w, dw, pl, k, k2 = node_storage_curvature(p, s)
        if n_iter == 1 and try_open_bridge:
            open_bridge = _bridge_is_open(p, v, pl)
        if open_bridge:
            th = tanh(pl * inv_ps)
            q = q_disp - 2.0 * leak * pl - q_ideal - eps * th
            dq = -2.0 * leak - eps * (1.0 - th * th) * inv_ps
        else:
            if pl_ports == pl_ports:
                # the last iterate's port solution carried to this line pressure
                ga += sa * (pl - pl_ports)
                gb += sb * (pl - pl_ports)
            else:
                ga = port_guess(qa, pl, c, crack, ptr)
                gb = port_guess(qb, pl, c, crack, ptr)
            q, dq, ga, gb, sa, sb = bridge_node_flow(p, pl, v, omega, ga, gb)
            pl_ports = pl
        r = w - base - coef * q
        if r > 0.0:
            hi = s
            r_hi = r
        elif r < 0.0:
            lo = s
            r_lo = r
        else:
            return s, w, pl, n_iter, True, open_bridge
        # Newton with the exact slope (the bridge's by implicit differentiation, the
        # accumulator's of its smoothed stop; secants instead, tried earlier, cycled in
        # suction: 6.6 iterations there against 4.3, measured on vehicle states). Where it
        # leaves the bracket, or fails to halve the residual (it can cycle across the kink
        # where the line enters suction, between the soft open-bridge branch and the stiff
        # suction branch), or takes a step longer than half the one before last (Newton
        # bouncing across that kink, each step shrinking little: 30–76 iterations measured on
        # full-bridge solves, now at most 16), false position on the bracket instead, the
        # Illinois variant
        slope = dw - coef * dq * k
        dx = -r / slope
        s_new = s + dx
        if open_bridge and _node_step_is_final(p, s, s_new, dx, k, k2, slope, coef, dq, eps,
                                               th, inv_ps):
            # the step's own error is below NODE_FINAL_TOL_PA: no iterate after it
            return s_new, w + dw * dx, pl + k * dx, n_iter, True, True
        bracketed = lo > -math.inf and hi < math.inf
        if bracketed and (not (lo < s_new < hi) or abs(r) > 0.5 * abs(r_prev)
                          or abs(dx) > 0.5 * abs(dx_before_last)):
            s_new, r_lo, r_hi, side = illinois_step(lo, hi, r_lo, r_hi, r < 0.0, side)
        else:
            side = 0
            if not (lo < s_new < hi):
                # no bracket yet: step out, twice as far as Newton pointed
                step = max(2.0 * abs(s_new - s), 1e-12 * (1.0 + abs(s)))
                s_new = s + step if s_new > s else s - step
        ds = s_new - s
        move = abs(ds) * k
        dx_before_last = dx_last
        dx_last = ds
        s_prev = s
        r_prev = r
        s = s_new
        # the storage at the new iterate to first order (the root's: solve_line_node)
        w += dw * ds
        pl += k * ds
        if move < NODE_TOL_PA or abs(s - s_prev) <= 1e-15 * abs(s):
            return s, w, pl, n_iter, True, open_bridge
    return s, w, pl, NODE_MAXIT, False, open_bridge


@njit(cache=True)
def regenerative_eval(p, z, x, v, dz, y):
    """Right-hand side and outputs of the regenerative damper.

    Parameters
    ----------
    p : ndarray
        Parameter vector (layout :mod:`railregen.damper.layout`).
    z : ndarray
        The damper's states ``[p_line, V_acc, ω, I, p_A, p_B]`` [Pa, m³, rad/s, A, Pa, Pa]:
        without ``p_line`` for the quasi-steady line node (an accumulator), without ``p_A, p_B``
        for incompressible chambers (:func:`railregen.damper.kernel.state_names`).
    x, v : float
        Extension from mid-stroke [m] and extension rate [m/s] across the damper.
    dz : ndarray
        Output: state derivatives.
    y : ndarray
        Output: the channels of :data:`railregen.damper.layout.OUTPUTS`.

    Notes
    -----
    Damping force (seed 001 eq. F_D, seed 002 §2.2.2): ``F = p_B·A_B − p_A·A_A + F_seal`` with the
    chamber pressures produced by the whole circuit — check-valve drops (seed 001 §2.1(2)), line
    drops (§2.1(3)), motor pressure (seed 002 eq. 8 without its quasi-static approximation),
    accumulator (eqs 3–4). In the quasi-static limit this reduces to seed 002 eq. 12 with the
    piston area squared, ``F = 4π²·η_V·K_T·K_E·A_i²·v/(D_M²·η_M·(R_in + R_B))`` (the printed eq. 12
    has ``A_i`` to the first power and is dimensionally a pressure, not a force).
    """
    # every output is written below; these three only in some branches
    y[L.Y_LOSS_CONVENTIONAL] = 0.0
    y[L.Y_COMPRESSIBILITY_RESIDUAL] = 0.0
    y[L.Y_REYNOLDS] = 0.0
    a_a = p[L.A_CAP]
    a_b = p[L.A_ROD]
    c = p[L.CV_COEFF]
    crack = p[L.CV_CRACK]
    ptr = p[L.CV_PTRANS]
    leak = p[L.CV_LEAK]
    r_pipe = p[L.R_PIPE]
    nan = math.nan
    qs = line_is_quasi_steady(p)
    sh = 1 if qs else 0
    i_v = L.S_V_ACC - sh
    i_w = L.S_OMEGA - sh
    i_i = L.S_CURRENT - sh
    i_pa = L.S_P_CAP - sh
    i_pb = L.S_P_ROD - sh
    k_acc = 0.0
    if qs:
        # quasi-steady line node: the line sits at the accumulator pressure
        p_line, k_acc = accumulator_pressure_stiffness(p, z[i_v])
    else:
        p_line = z[L.S_P_LINE]

    # --- cylinder and rectifier bridge -------------------------------------------------------
    v_a, v_b = chamber_volumes(p, x)
    if p[L.COMPRESSIBLE] > 0.5:
        pa = z[i_pa]
        pb = z[i_pb]
        if r_pipe > 0.0:
            port_a = solve_port_pressure(nan, pa, r_pipe, p_line, c, crack, ptr, leak)
            port_b = solve_port_pressure(nan, pb, r_pipe, p_line, c, crack, ptr, leak)
            qa = (pa - port_a) / r_pipe
            qb = (pb - port_b) / r_pipe
        else:
            port_a = pa
            port_b = pb
            qa = check_valve_flow(pa - p_line, c, crack, ptr, leak) - check_valve_flow(
                -pa, c, crack, ptr, leak)
            qb = check_valve_flow(pb - p_line, c, crack, ptr, leak) - check_valve_flow(
                -pb, c, crack, ptr, leak)
        q1 = check_valve_flow(port_a - p_line, c, crack, ptr, leak)  # A -> line
        q2 = check_valve_flow(-port_a, c, crack, ptr, leak)  # tank -> A
        q3 = check_valve_flow(port_b - p_line, c, crack, ptr, leak)  # B -> line
        q4 = check_valve_flow(-port_b, c, crack, ptr, leak)  # tank -> B
        beta = p[L.BULK_MODULUS]
        dz[i_pa] = beta / v_a * (-qa - a_a * v)
        dz[i_pb] = beta / v_b * (-qb + a_b * v)
        # linear bulk-modulus law with varying volume is not exactly conservative
        y[L.Y_COMPRESSIBILITY_RESIDUAL] = -0.5 * (pa * pa * a_a * v - pb * pb * a_b * v) / beta
    else:
        # incompressible chambers carry no pressure states
        qa, qb, port_a, port_b = incompressible_bridge(p, v, p_line)
        pa = port_a + r_pipe * qa
        pb = port_b + r_pipe * qb
        # A -> line, tank -> A; B -> line, tank -> B
        q1, q2 = port_valve_flows(qa, port_a, p_line, c, crack, ptr, leak)
        q3, q4 = port_valve_flows(qb, port_b, p_line, c, crack, ptr, leak)
    q_delivered = q1 + q3
    loss_cv = q1 * (port_a - p_line) + q2 * (-port_a) + q3 * (port_b - p_line) + q4 * (-port_b)
    loss_pipe = r_pipe * (qa * qa + qb * qb)

    # --- motor, shaft, generator -----------------------------------------------------------------
    r_total = p[L.R_INTERNAL] + p[L.R_LOAD]
    if p[L.INERTIA] > 0.0:
        omega = z[i_w]
    else:
        current_fixed = z[i_i] if p[L.INDUCTANCE] > 0.0 else nan
        omega = solve_quasistatic_speed(p, p_line, current_fixed)
    if p[L.INDUCTANCE] > 0.0:
        current = z[i_i]
        dz[i_i] = (p[L.K_EMF] * omega - current * r_total) * p[L.INV_INDUCTANCE]
    else:
        current = p[L.K_EMF] * omega / r_total
        dz[i_i] = 0.0
    q_ideal = motor_ideal_flow(omega, p[L.DISPLACEMENT])
    q_leak = motor_leakage_flow(q_ideal, p_line, p[L.ETA_VOL], p[L.P_LEAK_SCALE])
    q_motor = q_ideal + q_leak
    p_eff = p_line - p[L.F_HM] * q_ideal
    t_ideal = p[L.DISPLACEMENT] * p_eff * (0.5 / math.pi)
    t_motor = motor_torque(t_ideal, omega, p[L.ETA_MECH])
    t_fric = friction_torque(omega, p[L.T_FRICTION], p[L.W_FRICTION], p[L.B_VISCOUS])
    if p[L.INERTIA] > 0.0:
        dz[i_w] = (t_motor - p[L.K_TORQUE] * current - t_fric) * p[L.INV_INERTIA]
    else:
        dz[i_w] = 0.0

    # --- high-pressure line and accumulator ----------------------------------------------------
    c_line = p[L.C_LINE]
    q_acc = 0.0
    p_acc = 0.0
    loss_port = 0.0
    if qs:
        # one node of compliance C_line + dV/dP: the accumulator takes the net flow less what
        # compresses the line oil, (C_line·dP/dV)·dV/dt
        p_acc = p_line
        q_acc = (q_delivered - q_motor) / (1.0 + c_line * k_acc)
        dz[i_v] = q_acc
    else:
        if int(p[L.ACC_KIND]) != L.ACC_NONE:
            p_acc, _ = accumulator_state(p, z[L.S_V_ACC])
            q_acc = p[L.ACC_PORT] * regularised_sqrt(p_line - p_acc, p[L.ACC_PTRANS])
            loss_port = (p_line - p_acc) * q_acc
        dz[L.S_V_ACC] = q_acc
        dz[L.S_P_LINE] = (q_delivered - q_motor - q_acc) / c_line

    # --- force and power accounting -------------------------------------------------------------
    f_seal = p[L.F_SEAL] * tanh(v * p[L.INV_V_SEAL])
    force = pb * a_b - pa * a_a + f_seal
    if p[L.STICK_BAND] > 0.0:
        # partitioned (IMEX) formulation: the force jump at the velocity reversal becomes the
        # stick band (stick_band_force); the band's power F_band·v − F·v is booked with the
        # chamber compliance it stands for, so that the damper's energy balance stays exact
        vb = stick_band_half_width(p, p_line)
        if abs(v) < vb:
            f_band = stick_band_force(p, v, vb, p_line) + f_seal
            y[L.Y_COMPRESSIBILITY_RESIDUAL] = (f_band - force) * v
            force = f_band
    y[L.Y_FORCE] = force
    y[L.Y_P_CAP] = pa
    y[L.Y_P_ROD] = pb
    y[L.Y_P_LINE] = p_line
    y[L.Y_P_ACCUMULATOR] = p_acc
    y[L.Y_Q_DELIVERED] = q_delivered
    y[L.Y_Q_MOTOR] = q_motor
    y[L.Y_Q_ACCUMULATOR] = q_acc
    y[L.Y_OMEGA] = omega
    y[L.Y_CURRENT] = current
    y[L.Y_VOLTAGE_LOAD] = current * p[L.R_LOAD]
    y[L.Y_MOTOR_TORQUE] = t_motor
    y[L.Y_P_MIN_ABS] = min(pa, pb) + p[L.P_ATM]
    if p[L.PIPE_D] > 0.0:
        y[L.Y_REYNOLDS] = p[L.DENSITY] * 4.0 * max(abs(qa), abs(qb)) / (
            math.pi * p[L.PIPE_D] * p[L.VISCOSITY])
    y[L.Y_POWER_IN] = force * v
    y[L.Y_LOSS_CHECK_VALVES] = loss_cv
    y[L.Y_LOSS_PIPES] = loss_pipe
    y[L.Y_LOSS_MOTOR_VOLUMETRIC] = p_line * q_leak
    y[L.Y_LOSS_MOTOR_HYDRAULIC] = p[L.F_HM] * q_ideal * q_ideal
    y[L.Y_LOSS_MOTOR_MECHANICAL] = (t_ideal - t_motor) * omega
    y[L.Y_LOSS_SHAFT_FRICTION] = t_fric * omega
    y[L.Y_LOSS_SEAL_FRICTION] = f_seal * v
    y[L.Y_LOSS_ACCUMULATOR_PORT] = loss_port
    y[L.Y_LOSS_GENERATOR_COPPER] = current * current * p[L.R_INTERNAL]
    y[L.Y_LOSS_GENERATOR_CONVERSION] = (p[L.K_TORQUE] - p[L.K_EMF]) * current * omega
    y[L.Y_POWER_OUT] = current * current * p[L.R_LOAD]


@njit(cache=True)
def regenerative_stored_energy(p, z, x):
    """Energy stored in the damper [J]: line/chamber compliance, accumulator, shaft, inductor.

    With the quasi-steady line node the line oil is compressed to the accumulator pressure.
    """
    sh = state_shift(p)
    c_line = p[L.V_LINE] / p[L.BULK_LINE]
    if sh:
        p_acc, e = accumulator_state(p, z[L.S_V_ACC - 1])
        e += 0.5 * c_line * p_acc * p_acc
    else:
        e = 0.5 * c_line * z[L.S_P_LINE] ** 2
        if int(p[L.ACC_KIND]) != L.ACC_NONE:
            e += accumulator_state(p, z[L.S_V_ACC])[1]
    if p[L.INERTIA] > 0.0:
        e += 0.5 * p[L.INERTIA] * z[L.S_OMEGA - sh] ** 2
    if p[L.INDUCTANCE] > 0.0:
        e += 0.5 * p[L.INDUCTANCE] * z[L.S_CURRENT - sh] ** 2
    if p[L.COMPRESSIBLE] > 0.5:
        v_a, v_b = chamber_volumes(p, x)
        e += 0.5 * (v_a * z[L.S_P_CAP - sh] ** 2 + v_b * z[L.S_P_ROD - sh] ** 2) / \
            p[L.BULK_MODULUS]
    return e
