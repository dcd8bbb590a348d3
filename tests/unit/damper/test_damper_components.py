"""Component laws of the regenerative damper against closed forms and independent quadrature."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from railregen.damper.conventional import bilinear_force, bilinear_velocity
from railregen.damper.electrics import motor_torque
from railregen.damper.hydraulics import (
    check_valve_flow,
    check_valve_flow_slope,
    check_valve_inverse,
    gas_accumulator_state,
    laminar_pipe_resistance,
    regularised_sqrt,
    spring_accumulator_state,
)


def test_laminar_pipe_is_hagen_poiseuille():
    # seed 001 §2.1(3): dP = 32 mu L v / D^2 with v the mean velocity
    mu, length, d, q = 0.04, 0.5, 0.016, 6.3e-4
    v = q / (math.pi * d * d / 4)
    assert laminar_pipe_resistance(length, d, mu) * q == pytest.approx(32 * mu * length * v / d**2,
                                                                       rel=1e-12)


def test_regularised_sqrt_limits():
    a = 1e3
    assert regularised_sqrt(1e7, a) == pytest.approx(math.sqrt(1e7), rel=1e-7)
    assert regularised_sqrt(-1e7, a) == pytest.approx(-math.sqrt(1e7), rel=1e-7)
    assert regularised_sqrt(1e-3, a) == pytest.approx(1e-3 / math.sqrt(a), rel=1e-9)


def test_check_valve_turbulent_law_above_cracking():
    c, crack = 2.533e-6, 1e4
    dp = 1e5 + crack
    # Q = C sqrt(dP - P_crack) far above cracking (seed 002 Table 2 D_C law)
    assert check_valve_flow(dp, c, crack, 1e3, 0.0) == pytest.approx(c * math.sqrt(1e5),
                                                                       rel=1e-4)
    # closed valve: only leakage, and reverse flow is leakage only
    assert check_valve_flow(-5e5, c, crack, 1e3, 1e-13) == pytest.approx(-5e-8, rel=1e-6)


def test_check_valve_slope_matches_finite_difference():
    c, crack, ptr, leak = 2.5e-6, 1e4, 1e3, 1e-13
    for dp in (-1e4, 9e3, 1e4, 1.2e4, 3e5):
        h = 1e-3
        fd = (check_valve_flow(dp + h, c, crack, ptr, leak)
              - check_valve_flow(dp - h, c, crack, ptr, leak)) / (2 * h)
        assert check_valve_flow_slope(dp, c, crack, ptr, leak) == pytest.approx(fd, rel=1e-5,
                                                                                 abs=1e-18)


def test_gas_accumulator_matches_seed002_eq4():
    # seed 002 eq. 4: V = V_ac (1 - (P_pc/P)^(1/k)), absolute pressures
    cap, pre, k, atm, stop = 5e-4, 2e6, 1.4, 101325.0, 2e6 / (1e-5 * 5e-4)
    for p_gauge in (2.5e6, 5e6, 1e7):
        v = cap * (1 - ((pre + atm) / (p_gauge + atm)) ** (1 / k))
        p, _ = gas_accumulator_state(v, cap, pre, k, atm, stop)
        assert p == pytest.approx(p_gauge, rel=1e-9)


def test_gas_accumulator_energy_is_integral_of_pressure():
    cap, pre, k, atm, stop = 5e-4, 2e6, 1.4, 101325.0, 2e6 / (1e-5 * 5e-4)
    e0 = gas_accumulator_state(0.0, cap, pre, k, atm, stop)[1]
    for v in (-1e-8, 1e-6, 1e-4, 3e-4):
        # the stop/gas blend is only ~1e-8 m³ wide: split the quadrature there
        knots = [0.0, *[b for b in (1e-7, 1e-6) if b < v], v] if v > 0 else [0.0, v]
        pieces = zip(knots[:-1], knots[1:], strict=True)
        ref = sum(quad(lambda u: gas_accumulator_state(u, cap, pre, k, atm, stop)[0], a, b,
                       limit=200, epsrel=1e-12)[0] for a, b in pieces)
        e = gas_accumulator_state(v, cap, pre, k, atm, stop)[1] - e0
        assert e == pytest.approx(ref, rel=1e-6)


def test_spring_accumulator_linear_law_and_energy():
    cap, pre, comp = 5e-4, 1e5, 2.964e-11
    stop = pre / (1e-5 * cap)
    v = 1e-4
    p, e = spring_accumulator_state(v, cap, pre, comp, stop)
    assert p == pytest.approx(pre + v / comp, rel=1e-9)
    assert e == pytest.approx(pre * v + 0.5 * v * v / comp, rel=1e-9)


def test_accumulator_pressure_increases_with_volume():
    cap, pre, k, atm = 5e-4, 2e6, 1.4, 101325.0
    stop = pre / (1e-5 * cap)
    vols = np.linspace(-5e-8, 5e-8, 2001)
    p = np.array([gas_accumulator_state(v, cap, pre, k, atm, stop)[0] for v in vols])
    assert np.all(np.diff(p) > 0)


def test_bilinear_damper_characteristic_and_inverse():
    # reference.md §7a: 19.6 kN s/m to 0.1 m/s, then 14.7 kN s/m
    assert bilinear_force(0.05, 19.6e3, 14.7e3, 0.1) == pytest.approx(980.0)
    assert bilinear_force(-0.3, 19.6e3, 14.7e3, 0.1) == pytest.approx(-(1960.0 + 0.2 * 14.7e3))
    for v in (-0.4, -0.05, 0.0, 0.08, 0.3):
        f = bilinear_force(v, 19.6e3, 14.7e3, 0.1)
        assert bilinear_velocity(f, 19.6e3, 14.7e3, 0.1) == pytest.approx(v, abs=1e-12)


def test_motor_torque_never_creates_power():
    for t_i, w in ((2.0, 10.0), (-2.0, 10.0), (2.0, -10.0), (-2.0, -10.0)):
        t_m = motor_torque(t_i, w, 0.95)
        assert (t_i - t_m) * w >= 0.0


@pytest.mark.parametrize("flow", [1e-12, 1e-9, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2])
def test_check_valve_inverse_passes_the_requested_flow(flow):
    c, crack, ptr = 2.298e-6, 1e4, 1e3
    dp = check_valve_inverse(flow, c, crack, ptr)
    assert dp > crack
    assert check_valve_flow(dp, c, crack, ptr, 0.0) == pytest.approx(flow, rel=1e-10)


@pytest.mark.parametrize("flow", [1e-12, 1e-9, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2])
def test_check_valve_inverse_slope_is_the_law_and_its_derivative(flow):
    # the one-pass inverse with its slope against the forward law and a central difference of
    # it (step 1e-6 of the opening y: truncation ~1e-12 relative, rounding ~1e-10)
    from railregen.damper.hydraulics import check_valve_inverse_slope

    c, crack, ptr = 2.298e-6, 1e4, 1e3
    dp, slope = check_valve_inverse_slope(flow, c, crack, ptr)
    assert dp == pytest.approx(check_valve_inverse(flow, c, crack, ptr), rel=1e-14)
    assert check_valve_flow(dp, c, crack, ptr, 0.0) == pytest.approx(flow, rel=1e-10)
    d = 1e-6 * (dp - crack)
    fd = (check_valve_flow(dp + d, c, crack, ptr, 0.0)
          - check_valve_flow(dp - d, c, crack, ptr, 0.0)) / (2 * d)
    assert slope == pytest.approx(fd, rel=1e-6)


@pytest.mark.parametrize("dp", [-2e4, 0.0, 1e4, 1.02e4, 1.5e4, 3e5])
def test_valve_flow_and_slope_in_one_pass(dp):
    from railregen.damper.hydraulics import check_valve_flow_and_slope, check_valve_flow_slope

    args = (2.298e-6, 1e4, 1e3, 1e-13)
    q, g = check_valve_flow_and_slope(dp, *args)
    assert q == pytest.approx(check_valve_flow(dp, *args), rel=1e-14)
    assert g == pytest.approx(check_valve_flow_slope(dp, *args), rel=1e-14)


def test_check_valve_inverse_is_the_orifice_law_far_above_cracking():
    # turbulent orifice Q = C·sqrt(ΔP − P_crack) inverted by hand: ΔP = P_crack + (Q/C)²
    c, crack, ptr = 2.298e-6, 1e4, 1e3
    q = 1e-3
    # the smoothing over p_transition shifts ΔP by O(p_t²/ΔP) ≈ 10 Pa here
    assert check_valve_inverse(q, c, crack, ptr) == pytest.approx(crack + (q / c) ** 2, rel=1e-4)


@pytest.mark.parametrize("p_line", [-1e4, -5e3, 0.0, 2e4, 3e5, 5e6])  # down to −P_crack
@pytest.mark.parametrize("q", [-3e-3, -2.5e-4, -1e-6, -1e-7, -2e-9, 2e-9, 5e-8, 1e-7, 1e-6,
                               2.5e-4, 3e-3])
def test_open_port_closed_form_equals_bracketed_newton(q, p_line):
    # the closed-form path (one valve open) against a bracketed root of the port flow balance
    from scipy.optimize import brentq

    from railregen.damper.regenerative import _port_residual, solve_port_pressure

    c, crack, ptr, leak = 2.298e-6, 1e4, 1e3, 1e-13
    p = solve_port_pressure(q, 0.0, 0.0, p_line, c, crack, ptr, leak)
    root = brentq(lambda x: _port_residual(x, q, 0.0, 0.0, p_line, c, crack, ptr, leak)[0],
                  -1e8, 1e8, xtol=1e-9, rtol=1e-15)
    # the closed form stops once its next leakage step would move p by < 1e-3 Pa (a force of
    # ~5 µN); 1e-10 of p: the bracketed path's tolerance
    assert p == pytest.approx(root, rel=1e-10, abs=1e-3)


@pytest.mark.parametrize("p_line", [-5e4, -2.5e4, -2.05e4, -1.5e4, -1.0001e4, 1e5])
@pytest.mark.parametrize("q", [-3e-4, -2.5e-5, -1e-6, -1e-9, 0.0, 1e-9, 1e-6, 2.5e-5, 3e-4])
@pytest.mark.parametrize("offset", [None, -50.0, -1.0, 0.3, 40.0])
def test_port_root_ends_within_its_tolerance_of_a_bracketed_root(q, p_line, offset):
    # the Newton iterations of a port, in the line's suction (both valves of a port may
    # conduct) and above it, from the closed-form start (offset None) and from warm starts
    # near the root (what a node solve hands it): they end without a confirming evaluation
    # once the step's quadratic error bound is below PORT_TOL_PA, and the root must still be
    # within that tolerance of a bracketed one
    from scipy.optimize import brentq

    from railregen.damper.regenerative import (
        PORT_TOL_PA,
        _port_residual,
        _port_root,
        solve_port_pressure,
    )

    c, crack, ptr, leak = 2.298e-6, 1e4, 1e3, 1e-13
    root = brentq(lambda x: _port_residual(x, q, 0.0, 0.0, p_line, c, crack, ptr, leak)[0],
                  -1e8, 1e8, xtol=1e-9, rtol=1e-15)
    if offset is None:
        p = solve_port_pressure(q, 0.0, 0.0, p_line, c, crack, ptr, leak)
    else:
        p = _port_root(root + offset, q, 0.0, 0.0, p_line, c, crack, ptr, leak)[0]
    assert abs(p - root) <= max(PORT_TOL_PA, 1e-10 * abs(root))


@pytest.mark.parametrize("preset", ["psrd", "herd"])
@pytest.mark.parametrize("preload", [0.0, 1e3, 4.9e3, 2e6])
def test_rest_state_for_any_allowed_preload(preset, preload):
    """Issue 17: a preload below ~5 kPa (0 included, allowed range [0, 5e7] Pa) crashed the
    rest-state root search (no sign change in its bracket). The rest state is where the
    accumulator's gauge pressure is zero, and a rig run from it works."""
    from railregen.config.damper import load_damper, to_params
    from railregen.config.rig import RigConfig, SineExcitation
    from railregen.damper.kernel import initial_state
    from railregen.damper.regenerative import accumulator_state
    from railregen.rig import rig_summary, simulate_rig

    base = load_damper(preset)
    damper = base.model_copy(update={"accumulator": base.accumulator.model_copy(
        update={"preload": preload})})
    p = to_params(damper)
    z0 = initial_state(p, 0.0)
    assert abs(accumulator_state(p, z0[0])[0]) < 1e-6
    ds = simulate_rig(RigConfig(damper=damper, excitation=SineExcitation(
        frequency=2.0, amplitude=0.01, cycles=3)))
    s = rig_summary(ds)
    assert np.isfinite(s["mean_output_power_W"]) and s["mean_output_power_W"] > 0


@pytest.mark.parametrize("preset", ["psrd", "herd"])
def test_one_pass_accumulator_pressure_and_stiffness_equal_the_separate_laws(preset):
    """The solver's one-pass law (no energy) against the state and stiffness functions, and
    the stiffness against a central difference of the pressure, across the empty stop."""
    from railregen.config.damper import load_damper, to_params
    from railregen.damper import layout as L
    from railregen.damper.regenerative import (
        accumulator_pressure_stiffness,
        accumulator_state,
        accumulator_stiffness,
    )

    p = to_params(load_damper(preset))
    width = max(p[L.ACC_PRELOAD], 1e4) / p[L.ACC_STOP]
    for vol in np.concatenate([np.linspace(-20, 20, 81) * width,
                               np.linspace(0, 0.99, 23) * p[L.ACC_CAPACITY]]):
        pr, k = accumulator_pressure_stiffness(p, vol)
        assert pr == pytest.approx(accumulator_state(p, vol)[0], rel=1e-13, abs=1e-6)
        assert k == pytest.approx(accumulator_stiffness(p, vol), rel=1e-13)
        h = 1e-4 * width
        fd = (accumulator_state(p, vol + h)[0] - accumulator_state(p, vol - h)[0]) / (2 * h)
        assert k == pytest.approx(fd, rel=1e-4)
