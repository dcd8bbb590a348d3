"""Vertical vehicle model against closed forms, the frequency-domain route and energy balance."""

import math

import numpy as np
import pytest

from railregen.config.scenario import scenario_from_dict
from railregen.config.vehicle import load_vehicle
from railregen.damper import layout as L
from railregen.solver.integrators import integrate
from railregen.vehicle.linear_analysis import frequency_response
from railregen.vehicle.modes import vehicle_modes
from railregen.vehicle.run import build_system, simulate
from railregen.vehicle.summary import run_summary
from railregen.vehicle.vertical import (
    N_POW,
    NDOF,
    linearise,
    output_layout,
    vertical_eval,
)


def _with_rails(args, r, rd, dt, ramp):
    return (*args[:12], r, rd, dt, ramp, *args[16:])


def test_structured_jacobian_matches_dense_finite_differences(structured_jacobian_check):
    """Each Jacobian within the error of its finite differences (tests/conftest.py)."""
    from railregen.vehicle.vertical import vertical_jacobian

    for primary in ("linear", "bilinear"):
        sysd = build_system(scenario_from_dict({"primary_damper": primary, "length": 100,
                                                "run_in": 20}))
        z = sysd["z0"].copy()
        rng = np.random.default_rng(0)
        z[:NDOF] += rng.normal(0, 1e-4, NDOF)
        z[NDOF:2 * NDOF] += rng.normal(0, 2e-2, NDOF)
        structured_jacobian_check(vertical_eval, vertical_jacobian, sysd, z, NDOF,
                                  output_layout(12)["_total"][1])


def test_static_equilibrium_is_exact():
    sysd = build_system(scenario_from_dict({"length": 100, "run_in": 0}))
    n_t = 10
    args = _with_rails(sysd["args"], np.zeros((8, n_t)), np.zeros((8, n_t)), 0.01, 0.0)
    dz = np.empty(sysd["z0"].size)
    y = np.empty(output_layout(12)["_total"][1])
    vertical_eval(0.05, sysd["z0"], args, dz, y)
    assert np.max(np.abs(dz[NDOF:2 * NDOF])) < 1e-9


def _freq(modes, name):
    return next(m for m in modes.table() if m["name"] == name)["natural_frequency_hz"]


def test_modes_match_decoupled_closed_forms():
    v = load_vehicle("crh380a")
    modes = vehicle_modes(scenario_from_dict({}), undamped=True)
    # carbody bounce on air springs in series with the primary springs (bogie mass neglected)
    k_cb = 4.0 / (1.0 / v.secondary_stiffness + 1.0 / (2.0 * v.primary_stiffness))
    assert _freq(modes, "carbody bounce") == pytest.approx(
        math.sqrt(k_cb / v.carbody_mass) / (2 * math.pi), rel=0.01)
    # rigid-bogie limit sqrt(4 k_sz / m_c)/2pi is an upper bound
    assert _freq(modes, "carbody bounce") < math.sqrt(4 * v.secondary_stiffness
                                                      / v.carbody_mass) / (2 * math.pi)
    # bogie bounce with carbody and wheelsets held: 4 k_p + 2 k_s
    f_b = math.sqrt((4 * v.primary_stiffness + 2 * v.secondary_stiffness) / v.bogie_mass) / (
        2 * math.pi)
    assert _freq(modes, "bogie 1+2 bounce (in phase)") == pytest.approx(f_b, rel=0.01)
    # wheelset bounce on two linearised Hertz contacts and two primary springs
    n0 = 9.81 * (v.carbody_mass + 2 * v.bogie_mass + 4 * v.wheelset_mass) / 8
    k_h = 1.5 * n0 ** (1 / 3) / v.contact_constant
    f_w = math.sqrt((2 * k_h + 2 * v.primary_stiffness) / v.wheelset_mass) / (2 * math.pi)
    assert _freq(modes, "wheelset 1+2+3+4 bounce (in phase)") == pytest.approx(f_w, rel=0.01)


def test_sine_track_steady_state_matches_frf():
    sc = scenario_from_dict({"length": 200, "run_in": 0, "speed_kmh": 300})
    sysd = build_system(sc)
    geom = sysd["geometry"]
    speed = sysd["speed"]
    wavelength, amp = 25.0, 1e-3
    omega = 2 * math.pi * speed / wavelength
    dt = 1 / 4000.0
    t = np.arange(int(6.0 / dt) + 1) * dt
    phase = omega * geom.contact_offsets / speed  # leading wheel meets the track first
    r = amp * np.sin(omega * t[None, :] + phase[:, None])
    rd = amp * omega * np.cos(omega * t[None, :] + phase[:, None])
    args = _with_rails(sysd["args"], r, rd, dt, 1.0)
    t_out = np.arange(0, 6.0, 1 / 500.0)
    ny = output_layout(12)["_total"][1]
    Z, Y, E, st = integrate(vertical_eval, args, sysd["z0"], t_out, ny, 0, 12 * N_POW, 1e-6,
                            sysd["atol_scale"] * 1e-6, 2e-3, 0, 10_000_000)
    a0 = output_layout(12)["acceleration"][0]
    k = t_out > 3.5
    basis = np.column_stack([np.sin(omega * t_out[k]), np.cos(omega * t_out[k])])
    # FRF route (helper-independent assembly: linearised matrices and complex solve)
    M, C, K, K_r, C_r, _ = linearise(geom, sc.resolved_vehicle().contact_constant,
                                     [19600.0] * 8 + [20000.0] * 4)
    D_a = np.zeros((2, NDOF))
    D_a[0, 0] = 1.0          # carbody bounce acceleration
    D_a[1, 3] = 1.0          # bogie 1 bounce acceleration
    f = np.array([omega / (2 * math.pi)])
    H = frequency_response(M, C, K, K_r, C_r, np.zeros((2, NDOF)), np.zeros((2, NDOF)), D_a, f)
    resp = H[0] @ (amp * np.exp(1j * phase))  # complex amplitude of each output
    for out, dof in ((0, 0), (1, 3)):
        coef, *_ = np.linalg.lstsq(basis, Y[k, a0 + dof], rcond=None)
        assert math.hypot(*coef) == pytest.approx(abs(resp[out]), rel=0.01)


@pytest.mark.parametrize("primary", ["linear", "psrd"])
def test_whole_vehicle_energy_balance(primary):
    sc = scenario_from_dict({"primary_damper": primary, "length": 60 if primary == "psrd" else 200,
                             "run_in": 40})
    s = run_summary(simulate(sc))
    assert abs(s["energy_balance_error"]) < 0.01
    assert s["dampers"][0]["mean_input_power_W"] > 0


def test_regenerative_primary_dampers_produce_power():
    sc = scenario_from_dict({"primary_damper": "herd", "length": 60, "run_in": 40})
    s = run_summary(simulate(sc))
    prim = [d for d in s["dampers"] if d["name"].startswith("primary")]
    assert all(d["mean_output_power_W"] > 0 for d in prim)
    assert all(0.05 < d["efficiency"] < 0.4513 for d in prim)
    assert L.NY > 0


def test_random_track_time_domain_matches_frequency_domain():
    # issue 4 acceptance 2: linear dampers, china-hsr at 350 km/h, 5 km (51 s); each time-domain
    # mean square must agree with FRF x PSD within its statistical scatter eps (relative scatter
    # of a mean square over the record, linear_analysis.mean_square_scatter): 3 eps, plus 2 %
    # for the profile/cross-level cross term of one realisation and the Hertz non-linearity
    from railregen.vehicle.frequency_domain import linear_prediction

    sc = scenario_from_dict({"primary_damper": "linear", "length": 5000, "run_in": 200,
                             "seed": 3})
    duration = 5000 / (350 / 3.6)
    fd = linear_prediction(sc, duration=duration)
    s = run_summary(simulate(sc))
    for i, d in enumerate(s["dampers"]):
        eps = fd["mean_square_scatter"][i]
        assert d["mean_input_power_W"] == pytest.approx(fd["damper_mean_power_W"][i],
                                                        rel=3 * eps + 0.02)
        assert d["rms_velocity_m_s"] == pytest.approx(fd["damper_rms_velocity_m_s"][i],
                                                      rel=1.5 * eps + 0.01)
    assert s["carbody_rms_acceleration_z_m_s2"] == pytest.approx(
        fd["carbody_rms_acceleration_z_m_s2"], rel=1.5 * fd["mean_square_scatter"][-1] + 0.01)
