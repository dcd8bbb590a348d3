"""The line node's stage solve (``regenerative.solve_line_node``) against a bracketed root.

The stage equation ``W(s) − base − coef·Q(s) = 0`` with the bridge open is rebuilt here from the
damper's storage and the open bridge's inflow as solve_line_node documents it, ``Q = A·|v| −
g_leak·(2·p_line + 2·P_crack) − Q_motor`` (the closed valves' leakage at cracking; the motor's
flow of seed 002 eq. 6 with its leakage's sign smoothed over ``p_s``), and solved by brentq to
rounding. The solve ends either on a Newton step below ``NODE_TOL_PA`` or, where the line pressure
is linear in the node state, on a single step whose error bound is below ``NODE_FINAL_TOL_PA``
(issue 12); both must land on the root. (The whole bridge, with its port solves, differs from
that closed form by the closed valves' drops beyond cracking, ~1e-6 of the flow: 0.04–0.8 Pa on
the line here, the same before and after issue 12's changes.)
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from railregen.config.damper import load_damper, to_params
from railregen.damper import layout as L
from railregen.damper.regenerative import (
    NODE_FINAL_TOL_PA,
    NODE_TOL_PA,
    node_storage,
    solve_line_node,
)

COEF = 0.5e-3 * 0.4358665  # h·γ of ARS(3,4,3) at 0.5 ms


def _open_bridge_inflow(p, p_line, v, omega):
    area = p[L.A_ROD] if v > 0 else p[L.A_CAP]
    q_ideal = p[L.DISPLACEMENT] * omega / (2 * np.pi)
    q_motor = q_ideal + (1 / p[L.ETA_VOL] - 1) * abs(q_ideal) * np.tanh(p_line / p[L.P_LEAK_SCALE])
    return area * abs(v) - p[L.CV_LEAK] * (2 * p_line + 2 * p[L.CV_CRACK]) - q_motor


def _stage(p, s_root, v, omega):
    """``base`` that makes ``s_root`` the root, and the bracketed root itself."""
    w, _, pl, _ = node_storage(p, s_root)
    base = w - COEF * _open_bridge_inflow(p, pl, v, omega)

    def r(s):
        w, _, pl, _ = node_storage(p, s)
        return w - base - COEF * _open_bridge_inflow(p, pl, v, omega)

    k = node_storage(p, s_root)[3]
    span = 2e5 / k
    return base, brentq(r, s_root - span, s_root + span, xtol=1e-300, rtol=1e-15)


@pytest.mark.parametrize("name", ("psrd", "herd", "herd-secondary"))
@pytest.mark.parametrize("v", (-0.08, -0.01, 0.004, 0.05))
@pytest.mark.parametrize("offset_pa", (-3e4, -500.0, -20.0, 5.0, 800.0, 2e4))
def test_node_solve_lands_on_the_bracketed_root(name, v, offset_pa):
    p = to_params(load_damper(name))
    p_target = 1.5e5 if name == "psrd" else 2.6e6
    if int(p[L.ACC_KIND]) == L.ACC_NONE:
        s_root, omega = p_target, 40.0
    else:
        # the accumulator volume at the target pressure (its law is increasing)
        s_root = brentq(lambda s: node_storage(p, s)[2] - p_target, 0.0, p[L.ACC_CAPACITY])
        omega = 40.0
    base, root = _stage(p, s_root, v, omega)
    k = node_storage(p, root)[3]
    s, w, iterations, ok = solve_line_node(p, base, COEF, root + offset_pa / k, v, omega)
    assert ok
    err_pa = abs(node_storage(p, s)[2] - node_storage(p, root)[2])
    # a final Newton step below NODE_TOL_PA leaves an error of its square's order; the
    # single-step exit at most NODE_FINAL_TOL_PA: both far below the node tolerance
    assert err_pa < 2 * max(NODE_FINAL_TOL_PA, 1e-3 * NODE_TOL_PA)
    # the stored oil returned is that of the returned state, to first order from the last
    # iterate (W''·dx²/2): in line pressure, W's error times dp/dW, within the root's error
    w_s, dw_s, _, k_s = node_storage(p, s)
    assert abs(w - w_s) * k_s / dw_s < 2 * max(NODE_FINAL_TOL_PA, 1e-3 * NODE_TOL_PA)


def test_linear_line_pressure_ends_in_one_iterate():
    # a PSRD clear of its stop: the line pressure is linear in the volume, the only bend is the
    # motor leakage's tanh, and one Newton step from a guess 800 Pa off is final
    p = to_params(load_damper("psrd"))
    s_root = brentq(lambda s: node_storage(p, s)[2] - 1.5e5, 0.0, p[L.ACC_CAPACITY])
    base, root = _stage(p, s_root, 0.05, 40.0)
    k = node_storage(p, root)[3]
    s, _, iterations, ok = solve_line_node(p, base, COEF, root + 800.0 / k, 0.05, 40.0)
    assert ok and iterations == 1
    # on the empty stop's blend the same guess takes the step-size test (two iterates)
    s_stop = -1.2 * p[L.ACC_WIDTH]
    base, root = _stage(p, s_stop, 0.05, 40.0)
    k = node_storage(p, root)[3]
    _, _, iterations, ok = solve_line_node(p, base, COEF, root + 800.0 / k, 0.05, 40.0)
    assert ok and iterations >= 2
    assert np.isfinite(root)


@pytest.mark.parametrize("widths", (-1.0, 0.0, 2.0, 5.0, 10.0, 20.0, 39.0))
@pytest.mark.parametrize("offset_pa", (-2e3, 2e3, 2e4))
@pytest.mark.parametrize("v", (-0.05, 0.05))
def test_node_solve_on_the_accumulators_stop_blend(widths, offset_pa, v):
    # the PSRD's accumulator within a few stop-blend widths of its empty stop, where the line
    # pressure bends sharply with the volume: one Newton step is not final there, the solve
    # iterates to its step-size test (guesses that stay in the open-bridge regime, where the
    # solve iterates on the closed form this test rebuilds)
    p = to_params(load_damper("psrd"))
    s_root = widths * p[L.ACC_WIDTH]
    assert node_storage(p, s_root)[2] > -p[L.CV_CRACK]  # the bridge is open there
    base, root = _stage(p, s_root, v, 40.0)
    k = node_storage(p, root)[3]
    s, _, _, ok = solve_line_node(p, base, COEF, root + offset_pa / k, v, 40.0)
    assert ok
    assert abs(node_storage(p, s)[2] - node_storage(p, root)[2]) < 2 * NODE_FINAL_TOL_PA


@pytest.mark.parametrize("name", ("psrd", "herd"))
def test_accumulator_curvature_is_the_stiffness_derivative(name):
    # d²P/dV² of the one-pass law (the node's single-step test uses it) against a central
    # difference of its dP/dV, over the empty stop, its blend and the law
    from railregen.damper.regenerative import accumulator_pressure_stiffness_curvature

    p = to_params(load_damper(name))
    width = p[L.ACC_WIDTH]
    vols = np.concatenate([np.linspace(-30.0, 45.0, 151) * width,
                           np.linspace(0.05, 0.9, 18) * p[L.ACC_CAPACITY]])
    for vol in vols:
        _, k, k2 = accumulator_pressure_stiffness_curvature(p, vol)
        dv = 1e-4 * min(width, p[L.ACC_CAPACITY] - vol)
        fd = (accumulator_pressure_stiffness_curvature(p, vol + dv)[1]
              - accumulator_pressure_stiffness_curvature(p, vol - dv)[1]) / (2 * dv)
        assert k2 == pytest.approx(fd, rel=1e-5, abs=1e-6 * abs(k) / width)


def _stage_whole_bridge(p, s_root, v, omega):
    """As _stage, with the whole bridge's inflow (port solves, ``line_node_flow``): the
    equation the solve iterates on where the bridge is not open (the line in suction)."""
    from railregen.damper.regenerative import line_node_flow

    w, _, _, _ = node_storage(p, s_root)
    base = w - COEF * line_node_flow(p, s_root, v, omega)[0]

    def r(s):
        return node_storage(p, s)[0] - base - COEF * line_node_flow(p, s, v, omega)[0]

    k = node_storage(p, s_root)[3]
    return base, brentq(r, s_root - 3e4 / k, s_root + 3e4 / k, xtol=1e-300, rtol=1e-15)


@pytest.mark.parametrize("name", ("psrd", "herd"))
@pytest.mark.parametrize("p_target", (-2.4e4, -2.1e4, -1.5e4, -1.1e4))
@pytest.mark.parametrize("v", (-0.02, -2e-4, 3e-4, 0.03))
@pytest.mark.parametrize("offset_pa", (-2e3, -100.0, 50.0, 1e3))
def test_node_solve_in_suction_lands_on_the_whole_bridges_root(name, p_target, v, offset_pa):
    # the line below −P_crack: both valves of a port may conduct, the solve takes the whole
    # bridge (its port solves) at every iterate and ends on its step-size test
    p = to_params(load_damper(name))
    s_root = brentq(lambda s: node_storage(p, s)[2] - p_target, -1e-5, 0.0, xtol=1e-300)
    omega = 60.0
    base, root = _stage_whole_bridge(p, s_root, v, omega)
    k = node_storage(p, root)[3]
    s, _, _, ok = solve_line_node(p, base, COEF, root + offset_pa / k, v, omega)
    assert ok
    assert abs(node_storage(p, s)[2] - node_storage(p, root)[2]) < 2 * NODE_FINAL_TOL_PA
