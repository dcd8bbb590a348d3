"""Vehicle on the lumped track layer: time domain against the FRF, energy balance, rigid limit.

External references: the FRF of the linearised vehicle–track model (complex solve of
``K − ω²M + jωC``, an independent route through the same matrices); conservation of energy
(rail work = damper + track dissipation + change of stored energy); the rigid-track model as the
limit of a very stiff, very light track.
"""

import math

import numpy as np
import pytest

from railregen.config.scenario import scenario_from_dict
from railregen.solver.integrators import integrate_blocks
from railregen.vehicle.linear_analysis import frequency_response
from railregen.vehicle.run import build_system, simulate, solver_method
from railregen.vehicle.summary import run_summary
from railregen.vehicle.vertical import (
    N_POW,
    linearise,
    output_layout,
    vertical_eval,
    vertical_jacobian,
)


@pytest.mark.parametrize(("preset", "wavelength"), [("ballasted", 2.5), ("slab", 2.0)])
def test_sine_track_contact_force_and_rail_motion_match_the_frf(preset, wavelength):
    # 350 km/h over a 2.5 m (2.0 m) sine: 38.9 Hz (48.6 Hz), next to the P2 resonance (40.4 Hz,
    # 53.1 Hz), where the track matters most. 5 µm keeps the dynamic wheel load at a few % of
    # the static one, so the Hertz contact stays linear to well below 1 %.
    sc = scenario_from_dict({"length": 100, "run_in": 0, "speed_kmh": 350,
                             "track_model": preset})
    sysd = build_system(sc)
    geom = sysd["geometry"]
    speed = sysd["speed"]
    amp = 5e-6
    omega = 2 * math.pi * speed / wavelength
    dt = 1 / 8000.0
    t = np.arange(int(2.5 / dt) + 1) * dt
    phase = omega * geom.contact_offsets / speed
    r = amp * np.sin(omega * t[None, :] + phase[:, None])
    rd = amp * omega * np.cos(omega * t[None, :] + phase[:, None])
    args = (*sysd["args"][:12], r, rd, dt, 0.5, *sysd["args"][16:])
    t_out = np.arange(0, 2.5, 1 / 4000.0)
    lay = output_layout(12, 8)
    ny = lay["_total"][1]
    Z, Y, E, st = integrate_blocks(
        vertical_eval, vertical_jacobian, args, sysd["z0"], t_out, ny, 0, 12 * N_POW + 16,
        1e-7, sysd["atol_scale"] * 1e-7, 5e-4, 0, 10_000_000, sysd["n_head"],
        sysd["damper_offsets"], sysd["damper_sizes"])
    assert st[5] == 0
    nq = geom.n_q
    M, C, K, K_r, C_r, k_h = linearise(geom, sc.resolved_vehicle().contact_constant,
                                       [19600.0] * 8 + [20000.0] * 4)
    # outputs: contact force at wheelset 1 left and wheelset 4 right, rail under them
    D_q = np.zeros((4, nq))
    E_r = np.zeros((4, 8))
    for row, c in enumerate((0, 7)):
        D_q[row] = -k_h[c] * geom.contact_G[c]
        E_r[row, c] = k_h[c]
        D_q[2 + row, 17 + c] = 1.0
    H = frequency_response(M, C, K, K_r, C_r, D_q, None, None, np.array([omega / 2 / math.pi]),
                           E_r=E_r)
    expect = np.abs(H[0] @ (amp * np.exp(1j * phase)))
    k = t_out > 1.2
    tk = t_out[k]
    basis = np.column_stack([np.sin(omega * tk), np.cos(omega * tk), np.ones_like(tk), tk])
    c0 = lay["contact_force"][0]
    got = []
    for c in (0, 7):
        coef, *_ = np.linalg.lstsq(basis, Y[k, c0 + c], rcond=None)
        got.append(math.hypot(*coef[:2]))
    for c in (0, 7):
        coef, *_ = np.linalg.lstsq(basis, Z[k, 17 + c], rcond=None)
        got.append(math.hypot(*coef[:2]))
    assert np.array(got) == pytest.approx(expect, rel=0.01)
    # sanity: the dynamic load is a few % of the static one, the rail moves µm
    assert 0.005 < expect[0] / geom.contact_static[0] < 0.1
    assert 1e-6 < expect[2] < 2e-5


@pytest.mark.parametrize(("preset", "primary", "length", "method"), [
    ("ballasted", "linear", 200, "auto"), ("ballasted", "linear", 200, "tr-bdf2"),
    ("slab", "linear", 200, "auto"), ("ballasted", "psrd", 40, "auto")])
def test_energy_balance_closes_with_the_track_layer(preset, primary, length, method):
    sc = scenario_from_dict({
        "primary_damper": primary, "length": length, "run_in": 40, "track_model": preset,
        "seed": 4, "solver": {"method": method}})
    # "auto": the explicit method for conventional dampers on the presets' track layer, the
    # IMEX integrator with regenerative ones
    expect = {"linear": "dopri5", "psrd": "imex"}[primary] if method == "auto" else "tr-bdf2"
    assert solver_method(sc, build_system(sc)) == expect
    s = run_summary(simulate(sc))
    assert abs(s["energy_balance_error"]) < 0.01
    tr = s["track"]
    assert tr["model"] == preset and tr["mean_dissipated_power_W"] > 0
    assert tr["mean_dissipated_power_W"] == pytest.approx(
        sum(tr["mean_dissipated_power_by_element_W"].values()), rel=1e-12)
    assert tr["mean_dissipated_power_W"] == pytest.approx(
        sum(tr["mean_dissipated_power_per_wheel_W"]), rel=1e-12)


def test_stiff_light_track_reproduces_the_rigid_track():
    # pads and ballast 1e12 N/m (1000x the Hertz contact), 1 kg lumps: the rigid limit
    stiff = {"rail_mass": 1.0, "pad_stiffness": 1e12, "pad_damping": 1e3, "sleeper_mass": 1.0,
             "ballast_stiffness": 1e12, "ballast_damping": 1e3}
    base = {"length": 300, "run_in": 40, "seed": 2}
    rigid = run_summary(simulate(scenario_from_dict(base)))
    sc = scenario_from_dict({**base, "track_model": stiff})
    # |λ| ≈ 1.6e6 rad/s: "auto" leaves the explicit method for the implicit one
    assert solver_method(sc, build_system(sc)) == "tr-bdf2"
    limit = run_summary(simulate(sc))
    for i in (0, 5, 8, 11):
        assert limit["dampers"][i]["mean_input_power_W"] == pytest.approx(
            rigid["dampers"][i]["mean_input_power_W"], rel=0.005)
    assert limit["carbody_rms_acceleration_z_m_s2"] == pytest.approx(
        rigid["carbody_rms_acceleration_z_m_s2"], rel=0.005)
    assert limit["max_wheel_unloading_dQ_over_Q"] == pytest.approx(
        rigid["max_wheel_unloading_dQ_over_Q"], rel=0.01)
    assert abs(limit["energy_balance_error"]) < 0.01


@pytest.mark.parametrize("preset", ["ballasted", "slab"])
def test_random_track_dissipation_matches_frf_times_psd(preset):
    # china-hsr at 350 km/h, 1.5 km (15.4 s, seed 3): the pads' and ballast's mean dissipated
    # power from the time domain against Σ c·∫S_Δ̇ df of the linearised vehicle–track model,
    # within 3ε (ε: scatter of a mean square over the record) + 2 % (one realisation's profile
    # and cross-level cross term, Hertz non-linearity)
    from railregen.vehicle.frequency_domain import linear_prediction

    sc = scenario_from_dict({"length": 1500, "run_in": 100, "seed": 3, "track_model": preset})
    fd = linear_prediction(sc, duration=1500 / (350 / 3.6))
    td = run_summary(simulate(sc))["track"]
    eps = fd["track_mean_square_scatter"]
    assert td["mean_dissipated_power_W"] == pytest.approx(fd["track_mean_dissipated_power_W"],
                                                          rel=3 * eps + 0.02)
    for element in ("pad", "ballast"):
        assert td["mean_dissipated_power_by_element_W"][element] == pytest.approx(
            fd["track_mean_dissipated_power_by_element_W"][element], rel=3 * eps + 0.02)
