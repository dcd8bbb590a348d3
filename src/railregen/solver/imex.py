"""Compiled fixed-step partitioned IMEX integrator for vehicles with regenerative dampers.

Why: with the check-valve rectifier's force jump at every velocity reversal (≈ 1.1 kN over a few
µm/s of leakage, hundreds of reversals per second in a vehicle) and the high-pressure line on the
accumulator's empty stop, the adaptive implicit TR-BDF2 of :mod:`railregen.solver.integrators`
needs ~7 000 steps per simulated second (``docs/model.md``, "Solvers"). Only one state per damper
is stiff: the line node. This integrator treats exactly that state implicitly.

Partition (issue 12, docs/model.md):

* **explicit**: the mechanical DoFs ``q, q̇``, and per regenerative damper the shaft speed ``ω``
  and the generator current ``I`` (and any conventional damper's Maxwell state);
* **implicit**: one scalar per regenerative damper, the line node ``s`` (the accumulator's oil
  volume, or the line pressure without accumulator), solved at each stage by the damper's own
  scalar solve (:func:`railregen.damper.kernel.damper_node_solve`). The implicit tableau acts
  on the node's conserved quantity, its stored oil ``W(s)`` with ``dW/dt = Q`` the net inflow
  (:func:`railregen.damper.regenerative.node_storage`): in that form each stage equation has
  one root, which in terms of ``s`` it need not have (measured: three roots where a gas
  accumulator leaves its empty stop while filling at 0.17 m/s, and the wrong one taken blew the
  run up). The node's inflow depends on the explicit states only through the damper's rate
  ``v`` and shaft speed ``ω``, which the stage has already fixed, so the implicit stages
  decouple into independent scalar equations;
* the damper force is algebraic in ``(v, p_line)``; the switch at ``v = 0`` is a stick band of
  half-width ∝ ``h`` (:func:`railregen.damper.regenerative.stick_band_half_width`, set through
  ``p[STICK_BAND]`` by the vehicle models).

Method: ARS(3,4,3) of Ascher, Ruuth & Spiteri, "Implicit-explicit Runge–Kutta methods for
time-dependent partial differential equations", Appl. Numer. Math. 25 (1997) 151–167, §2.7: a
third-order pair of a four-stage explicit and a three-stage L-stable, stiffly accurate SDIRK
tableau (γ ≈ 0.4359) with the same weights ``b`` and abscissae ``c``. Stiffly accurate: the new
implicit state is the last stage's. Fixed step ``h``, an integer number of steps per output
interval (the vehicle models shorten the requested step to the largest that divides it); the
outputs at the output times are those of the right-hand-side call that starts the next step.
The power channels are integrated to energies with the weights ``b``, as the states, so that the
energy balance closes to the step error.

The system is a compiled ``sys_eval(t, z, args, dz, y)`` (the model's right-hand side, the same
one the other integrators use) and ``motion(t, z, args, x, v)``, which writes every damper's
extension and extension rate. Both are passed as arguments: call this from a per-model
``@njit(cache=True)`` wrapper that names them as globals, which numba caches on disk
(``railregen.vehicle.vertical.integrate_vertical``).
"""

import math

import numpy as np
from numba import njit

from railregen.damper.kernel import damper_node_solve, damper_node_storage
from railregen.solver.integrators import (
    N_STATS,
    STAT_FAILED,
    STAT_FEVALS,
    STAT_JACOBIANS,
    STAT_NEWTON_FAILURES,
    STAT_STEPS,
)
from railregen.solver.unmanaged import keep_alive, unmanaged

# ARS(3,4,3), Ascher, Ruuth & Spiteri (1997) §2.7. γ is the root of 6γ³ − 18γ² + 9γ − 1 = 0 in
# (1/6, 1/2) that makes the SDIRK part L-stable; the explicit coefficients are the paper's
# (10 digits; their sums meet the abscissae to 1e-10).
GAMMA = 0.43586652150845899
B1 = -1.5 * GAMMA * GAMMA + 4.0 * GAMMA - 0.25
B2 = 1.5 * GAMMA * GAMMA - 5.0 * GAMMA + 1.25
C = np.array([0.0, GAMMA, 0.5 * (1.0 + GAMMA), 1.0])
A_EXPLICIT = np.array([
    [0.0, 0.0, 0.0, 0.0],
    [GAMMA, 0.0, 0.0, 0.0],
    [0.3212788860, 0.3966543747, 0.0, 0.0],
    [-0.105858296, 0.5529291479, 0.5529291479, 0.0],
])
A_IMPLICIT = np.array([
    [0.0, 0.0, 0.0, 0.0],
    [0.0, GAMMA, 0.0, 0.0],
    [0.0, 0.5 * (1.0 - GAMMA), GAMMA, 0.0],
    [0.0, B1, B2, GAMMA],
])
B = np.array([0.0, B1, B2, GAMMA])
N_STAGES = 4
ORDER = 3

# ARS(2,3,2), Ascher, Ruuth & Spiteri (1997) §2.5: a second-order pair on the L-stable, stiffly
# accurate two-stage SDIRK with γ = 1 − 1/√2 and a three-stage explicit tableau (δ = −2√2/3)
# with the same weights: three right-hand sides and two node solves per step against four and
# three, its explicit polynomial that of RK3 (b·Aᵏ·1 = 1/(k+1)!, k ≤ 2, and b·A²·1 = γ²(1 − δ)
# = 1/6), stable on the imaginary axis up to |hλ| = √3. (ARS(2,2,2), with two right-hand sides
# per step, was measured too: its explicit part is RK2, unstable on the imaginary axis, and
# the wheelsets' RMS acceleration came out 128 % high on china-hsr at 0.4 ms; not offered.)
GAMMA2 = 1.0 - 1.0 / math.sqrt(2.0)
DELTA2 = -2.0 * math.sqrt(2.0) / 3.0
A_EXPLICIT_232 = np.array([[0.0, 0.0, 0.0], [GAMMA2, 0.0, 0.0], [DELTA2, 1.0 - DELTA2, 0.0]])
A_IMPLICIT_232 = np.array([[0.0, 0.0, 0.0], [0.0, GAMMA2, 0.0], [0.0, 1.0 - GAMMA2, GAMMA2]])
B_232 = np.array([0.0, 1.0 - GAMMA2, GAMMA2])
C_232 = np.array([0.0, GAMMA2, 1.0])
SCHEMES = {"ars343": (A_EXPLICIT, A_IMPLICIT, B, C),
           "ars232": (A_EXPLICIT_232, A_IMPLICIT_232, B_232, C_232)}
"""IMEX pairs by name: ``(A_explicit, A_implicit, b, c)`` (:func:`integrate_imex`)."""
# slot of the stats vector that counts the line-node iterations (no Jacobians here)
STAT_NODE_ITERATIONS = STAT_JACOBIANS


@njit(cache=True)
def explicit_stability_limit(a, b, c_imag):
    """|R(iy)| of the explicit tableau ``(a, b)`` at ``z = i·y`` (for the docs' stability check).

    ``R(z) = 1 + z·bᵀ(I − z·A)⁻¹·1`` evaluated by forward substitution (A strictly lower).
    """
    n = b.shape[0]
    z = 1j * c_imag
    k = np.zeros(n, dtype=np.complex128)
    for i in range(n):
        acc = 1.0 + 0.0j
        for j in range(i):
            acc += z * a[i, j] * k[j]
        k[i] = acc
    r = 1.0 + 0.0j
    for i in range(n):
        r += z * b[i] * k[i]
    return abs(r)


def split_oscillator_step(tableau, y, implicit_share, kinematics_implicit=True):
    """One step's amplification matrix of an IMEX pair on the undamped oscillator
    ``ẍ = −ω²x`` split between its parts (for the docs' analysis of moving the wheelset's
    contact stiffness into the implicit part, docs/validation.md §5).

    ``y = h·ω``; the share ``implicit_share`` (θ) of the stiffness ``ω²`` is taken by the
    implicit tableau, the rest by the explicit one; ``kinematics_implicit``: the kinematic row
    ``ẋ = v`` in the implicit part (else explicit). Stages ``Yᵢ = u + h·Σⱼ a_E,ij·A_E·Yⱼ +
    h·Σⱼ a_I,ij·A_I·Yⱼ``, ``u_{n+1} = u + h·Σⱼ bⱼ·(A_E + A_I)·Yⱼ`` (Ascher, Ruuth & Spiteri
    1997, eq. 2.2), with time in units of ``1/ω``. Returns the 2×2 matrix ``R`` with
    ``[x, v/ω]_{n+1} = R·[x, v/ω]_n``; its eigenvalues ``|λ|·e^{±iφ}`` give the numerical
    damping ratio ``−ln|λ|/y`` and the relative frequency error ``φ/y − 1``.
    """
    a_exp, a_imp, b, _ = tableau
    kin = np.array([[0.0, 1.0], [0.0, 0.0]])
    stiff = np.array([[0.0, 0.0], [-1.0, 0.0]])
    a_i = implicit_share * stiff + (kin if kinematics_implicit else 0.0)
    a_e = (1.0 - implicit_share) * stiff + (0.0 if kinematics_implicit else kin)
    eye = np.eye(2)
    stages = []
    for i in range(b.shape[0]):
        rhs = eye.copy()
        for j in range(i):
            rhs += y * (a_exp[i, j] * a_e + a_imp[i, j] * a_i) @ stages[j]
        stages.append(np.linalg.solve(eye - y * a_imp[i, i] * a_i, rhs))
    r = eye.copy()
    for j in range(b.shape[0]):
        r += y * b[j] * (a_e + a_i) @ stages[j]
    return r


def oscillator_errors(r):
    """``(−ln|λ|, φ)`` of the eigenvalue ``λ = |λ|·e^{iφ}``, ``φ > 0``, of a step matrix ``R``
    of :func:`split_oscillator_step` at ``y = h·ω``: the numerical damping ratio is
    ``−ln|λ|/y``, the relative frequency error ``φ/y − 1``."""
    lam = np.linalg.eigvals(r)
    lam = lam[np.argmax(lam.imag)]
    return -math.log(abs(lam)), float(np.angle(lam))


@njit(inline="always")
def integrate_imex(sys_eval, motion, args, z0, t_out, ny, power_first, power_last, n_sub,
                   imp_state, imp_omega, imp_damper, dP, max_node_failures, tableau):
    """Integrate on the output grid ``t_out`` with ``n_sub`` IMEX steps per interval.

    Parameters
    ----------
    sys_eval, motion : compiled functions
        The model's right-hand side ``sys_eval(t, z, args, dz, y)`` and damper kinematics
        ``motion(t, z, args, x, v)`` (module notes).
    args : tuple
        The model's right-hand-side arguments.
    z0 : ndarray
        Initial state.
    t_out : ndarray
        Output times [s], increasing.
    ny : int
        Length of the output vector.
    power_first, power_last : int
        Outputs ``power_first … power_last`` are integrated to energies.
    n_sub : int
        Steps per output interval (``h = Δt_out / n_sub``).
    imp_state, imp_omega, imp_damper : ndarray of int
        For each regenerative damper: the global index of its line-node state, of its shaft
        speed, and its index in ``dP`` and the damper kinematics.
    dP : ndarray
        The dampers' parameter vectors (:mod:`railregen.damper.layout`).
    max_node_failures : int
        Give up (``stats[STAT_FAILED] = 1``) after this many node solves without convergence.
    tableau : tuple of ndarray
        ``(A_explicit, A_implicit, b, c)`` of an ARS-type pair (:data:`SCHEMES`): the explicit
        tableau's first stage at the step's start, the implicit one's first column zero and
        stiffly accurate (its last row ``b``), the same weights ``b`` for both.

    Returns
    -------
    Z, Y, E, stats
        States, outputs and integrated outputs at ``t_out`` (as far as integrated), and the
        counters (:data:`railregen.solver.integrators.N_STATS` slots: steps, 0 rejected,
        right-hand-side calls, node iterations, node solves not converged (the last iterate is
        used), failed flag).
    """
    a_exp, a_imp, b_exp, c_st = tableau
    n_st = b_exp.shape[0]
    n = z0.shape[0]
    n_out = t_out.shape[0]
    npw = power_last - power_first + 1
    nd = dP.shape[0]
    ni = imp_state.shape[0]
    Z = np.zeros((n_out, n))
    Y = np.zeros((n_out, ny))
    E = np.zeros((n_out, npw))
    stats = np.zeros(N_STATS, dtype=np.int64)
    # the arrays the right-hand side and the node solves see, as uncounted views (their owners
    # are kept alive to the end: solver.unmanaged)
    args = unmanaged(args)
    dP = unmanaged(dP)
    own = (np.zeros((n_st, n)), np.zeros(ny), z0.copy(), np.empty(n), np.empty(nd),
           np.empty(nd))
    K, y, z, zs, xs, vs = unmanaged(own)
    P = np.zeros((n_st, npw))
    e = np.zeros(npw)
    is_imp = np.zeros(n, dtype=np.bool_)
    for m in range(ni):
        is_imp[imp_state[m]] = True
    w_n = np.zeros(ni)                  # the nodes' stored oil at the step's start
    Q = np.zeros((n_st, ni))            # their net inflow dW/dt at each stage
    t = t_out[0]
    sys_eval(t, z, args, K[0], y)
    stats[STAT_FEVALS] += 1
    for m in range(ni):
        w_n[m], _ = damper_node_storage(dP[imp_damper[m]], z[imp_state[m]])
    for k in range(n_out):
        for i in range(n):
            Z[k, i] = z[i]
        for i in range(ny):
            Y[k, i] = y[i]
        for i in range(npw):
            E[k, i] = e[i]
        if k == n_out - 1:
            break
        t0 = t_out[k]
        h = (t_out[k + 1] - t0) / n_sub
        for s in range(n_sub):
            t = t0 + s * h
            for st in range(1, n_st):
                # explicit stage values (the implicit states are overwritten below)
                for i in range(n):
                    acc = 0.0
                    for j in range(st):
                        acc += a_exp[st, j] * K[j, i]
                    zs[i] = z[i] + h * acc
                ts = t + c_st[st] * h
                if ni > 0:
                    motion(ts, zs, args, xs, vs)
                for m in range(ni):
                    i = imp_state[m]
                    acc = 0.0
                    acc_s = 0.0
                    for j in range(1, st):
                        acc += a_imp[st, j] * Q[j, m]
                        acc_s += a_imp[st, j] * K[j, i]
                    base = w_n[m] + h * acc
                    coef = h * a_imp[st, st]
                    guess = z[i] + h * (acc_s + a_imp[st, st] * K[st - 1, i])
                    d = imp_damper[m]
                    val, w_s, it, ok = damper_node_solve(dP[d], base, coef, guess, vs[d],
                                                         zs[imp_omega[m]])
                    zs[i] = val
                    # the stage's net inflow from its stage value (W = base + coef·Q)
                    Q[st, m] = (w_s - base) / coef
                    stats[STAT_NODE_ITERATIONS] += it
                    if not ok:
                        stats[STAT_NEWTON_FAILURES] += 1
                sys_eval(ts, zs, args, K[st], y)
                stats[STAT_FEVALS] += 1
                for i in range(npw):
                    P[st, i] = y[power_first + i]
            # new state: explicit part with the weights b, implicit part the last stage's
            # (stiffly accurate)
            finite = True
            for i in range(n):
                if is_imp[i]:
                    z[i] = zs[i]
                else:
                    acc = 0.0
                    for j in range(1, n_st):
                        acc += b_exp[j] * K[j, i]
                    z[i] += h * acc
                if not math.isfinite(z[i]):
                    finite = False
            for i in range(npw):
                acc = 0.0
                for j in range(1, n_st):
                    acc += b_exp[j] * P[j, i]
                e[i] += h * acc
            # the stored oil at the new state, evaluated: the node solve returns it to first
            # order from its last iterate (solve_line_node), the stiffly accurate step's value
            # to that order; evaluated here once per step and damper, a run restarted from any
            # state (the chunks of a long run) continues exactly as the unbroken run
            for m in range(ni):
                w_n[m], _ = damper_node_storage(dP[imp_damper[m]], z[imp_state[m]])
            stats[STAT_STEPS] += 1
            if s == n_sub - 1:
                sys_eval(t_out[k + 1], z, args, K[0], y)
            else:
                sys_eval(t + h, z, args, K[0], y)
            stats[STAT_FEVALS] += 1
            if not finite or stats[STAT_NEWTON_FAILURES] > max_node_failures:
                stats[STAT_FAILED] = 1
                keep_alive(own)
                return Z[:k + 1], Y[:k + 1], E[:k + 1], stats
    keep_alive(own)
    return Z, Y, E, stats
