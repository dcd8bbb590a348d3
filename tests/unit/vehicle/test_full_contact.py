"""The full 3-D vehicle with the wheel–rail element: issue 5 acceptance 1–3 and 5 (bad input).

Numbers from outside the code: the weights of the bodies (static wheel loads of the vertical
model), the quasi-static balance of a steady curve by hand (m·(V²κ·cos θ − g·sin θ)), and the
decay of a free disturbance below the critical speed.
"""

import numpy as np
import pytest

from railregen.config.scenario import scenario_from_dict
from railregen.errors import RailregenInputError
from railregen.vehicle import full
from railregen.vehicle.full_run import build_full_system, integrate_full, simulate_full
from railregen.vehicle.vertical import build_geometry


def scenario(**kw):
    base = {"model": "full", "irregularity_scale": 0.0, "speed_kmh": 200.0, "length": 100.0,
            "run_in": 0.0}
    base.update(kw)
    return scenario_from_dict(base)


@pytest.fixture(scope="module")
def straight200():
    sc = scenario()
    return sc, build_full_system(sc)


def test_straight_track_stays_centred_and_still(straight200):
    """Acceptance 1: accelerations < 1e-6 m/s² after settling, wheel loads = the vertical
    model's static loads (weights shared over 8 wheels)."""
    sc, sysd = straight200
    t = np.arange(0, 501) / 500.0
    Z, Y, E, st = integrate_full(sc, sysd, t)
    a0, _ = sysd["layout"]["acceleration"]
    assert np.max(np.abs(Y[-250:, a0:a0 + full.NDOF])) < 1e-6
    not_spin = [i for i, n in enumerate(full.DOF_NAMES) if not n.endswith("_spin")]
    assert np.max(np.abs(Z[:, not_spin])) < 1e-9
    ds_q = _wheel_loads(sysd, Y)
    np.testing.assert_allclose(ds_q[-1], build_geometry(sysd["vehicle"]).contact_static,
                               rtol=1e-9)


def _wheel_loads(sysd, Y):
    from railregen.vehicle.full_run import wheel_forces

    c0, nc = sysd["layout"]["contact"]
    names = sysd["contact_outputs"]
    return wheel_forces(Y[:, c0:c0 + nc].reshape(-1, 4, 4, len(names)), names)[0]


def test_lateral_disturbance_decays_at_200(straight200):
    """Acceptance 2: 3 mm lateral offset of all wheelsets at 200 km/h: the envelope of the
    wheelset lateral motion decreases window by window and falls below 1 % in 3 s."""
    sc, sysd = straight200
    z0 = sysd["z0"].copy()
    for j in range(4):
        z0[full.dof(f"wheelset{j + 1}_lateral")] = 0.003
    t = np.arange(0, 1501) / 500.0
    Z, Y, E, st = integrate_full(sc, sysd, t, z0=z0)
    y = Z[:, [full.dof(f"wheelset{j + 1}_lateral") for j in range(4)]]
    env = [np.max(np.abs(y[k:k + 250])) for k in range(0, 1500, 250)]
    assert all(b < a for a, b in zip(env, env[1:], strict=False)), env
    assert env[-1] < 0.01 * 0.003


def test_steady_curve_quasi_static_balance():
    """Acceptance 3: in the circular part of c1 (R 3000 m, cant 180 mm) at 250 km/h the rails'
    lateral forces on the four wheelsets balance the track-plane inertial force of the whole
    car, ΣF_y = m_total·(V²/R·cos θ − g·sin θ) (hand calculation, 0.4187 m/s² × 48.18 t), and
    the wheelsets shift towards the outer rail."""
    sc = scenario(curve="c1", speed_kmh=250.0, length=1600.0)
    sysd = build_full_system(sc)
    track = sysd["track"]
    # lead straight + transition + 700 m (10 s) of curve: the carbody's lateral mode excited
    # by the transition (0.59 Hz, decay rate 0.52 1/s) has died out to < 1 %
    s_now = 500.0 + 380.0 + 700.0
    t_end = (s_now - sysd["s_start"]) / sysd["speed"]
    t = np.arange(0.0, t_end, 0.002)
    Z, Y, E, st = integrate_full(sc, sysd, t)
    f0, _ = sysd["layout"]["wheelset_force"]
    forces = Y[-1, f0:f0 + 24].reshape(4, 6)
    v = sysd["vehicle"]
    m_total = v.carbody_mass + 2 * v.bogie_mass + 4 * v.wheelset_mass
    radius = 1.0 / float(track.curvature(s_now))
    theta = float(np.arcsin(track.cant(s_now) / 1.5))
    assert radius == pytest.approx(3000.0)
    expected = m_total * (sysd["speed"] ** 2 / radius * np.cos(theta) - 9.81 * np.sin(theta))
    assert expected == pytest.approx(m_total * 0.4187, rel=1e-3)   # hand value
    # Newton for the whole car at the last instant: rails' forces − Σ m·ÿ = track-plane force
    a0, _ = sysd["layout"]["acceleration"]
    g = sysd["geometry"]
    inertia = sum(g.body_mass[b] * Y[-1, a0 + full.body_dof(b, "lateral")] for b in range(7))
    assert forces[:, 1].sum() - inertia == pytest.approx(expected, rel=1e-9)
    # quasi-static: over the last 2 s the rails' lateral forces alone balance it within 1 %
    fy = Y[-1000:, f0:f0 + 24].reshape(-1, 4, 6)[:, :, 1].sum(axis=1)
    assert fy.mean() == pytest.approx(expected, rel=0.01)
    assert np.ptp(fy) < 0.05 * abs(expected)
    y_ws = Z[-1, [full.dof(f"wheelset{j + 1}_lateral") for j in range(4)]]
    assert np.all(y_ws < 0.0)            # left-hand curve: towards the outer (right) rail


def test_regenerative_primary_dampers_run_in_full_model():
    """A PSRD in the 8 primary positions (IMEX integrator): finite, positive regenerated
    power of the order of the vertical model's (tens of watts at 350 km/h)."""
    sc = scenario_from_dict({"model": "full", "primary_damper": "psrd", "speed_kmh": 350.0,
                             "length": 60.0, "run_in": 40.0})
    ds = simulate_full(sc)
    assert ds.attrs["solver_method"] == "imex"
    prim = [i for i, n in enumerate(ds["damper"].values) if str(n).startswith("primary")]
    w = ds["time"].values >= ds.attrs["evaluation_start_s"]
    t = ds["time"].values[w]
    e_out = ds["damper_energy_power_out"].values[w][:, prim]
    p_out = (e_out[-1] - e_out[0]) / (t[-1] - t[0])
    e_in = ds["damper_energy_power_in"].values[w][:, prim]
    p_in = (e_in[-1] - e_in[0]) / (t[-1] - t[0])
    assert np.all(np.isfinite(p_out)) and np.all(p_out > 0.0)
    assert np.all(p_out < p_in)
    assert 1.0 < p_in.mean() < 1000.0


@pytest.mark.parametrize(
    ("data", "needle"),
    [
        ({"model": "full", "creep_law": "coulomb"}, "creep_law"),
        ({"model": "full", "curve": "c9"}, "curve"),
        ({"model": "full", "friction": 0.0}, "friction"),
        ({"model": "full", "irregularity_scale": -1}, "irregularity_scale"),
        ({"model": "3d"}, "model"),
    ],
)
def test_bad_input_one_line_errors(data, needle):
    with pytest.raises(RailregenInputError) as err:
        scenario_from_dict(data)
    msg = str(err.value)
    assert needle in msg and "\n" not in msg


def test_curve_file_radius_below_150_m_is_refused(tmp_path):
    path = tmp_path / "tight.yaml"
    path.write_text("segments:\n  - {type: straight, length: 100}\n"
                    "  - {type: transition, length: 50}\n"
                    "  - {type: curve, length: 200, radius: 120, cant: 0.1}\n")
    with pytest.raises(RailregenInputError) as err:
        scenario_from_dict({"model": "full", "curve": str(path)})
    msg = str(err.value)
    assert "curve.segments[2].radius" in msg and "150" in msg and "\n" not in msg
    path.write_text("segments:\n  - {type: straight, length: 100}\n"
                    "  - {type: curve, length: 200, radius: 1500, cant: 0.1}\n")
    sc = scenario_from_dict({"model": "full", "curve": str(path)})
    assert float(sc.resolved_curve().curvature(150.0)) == pytest.approx(1 / 1500)


def test_measured_alignment_moves_the_wheelsets(tmp_path):
    """A measured CSV with lateral columns drives the wheelsets laterally: with a 1 mm, 40 m
    alignment sine at 200 km/h (1.4 Hz, far below the wheelset modes) the leading wheelset
    follows the rails to within 30 % in amplitude; zero vertical rails keep it from bouncing."""
    x = np.arange(0.0, 260.0, 0.1)
    lat = 1e-3 * np.sin(2 * np.pi * x / 40.0)
    rows = ["distance_m,left_vertical_m,right_vertical_m,left_lateral_m,right_lateral_m"]
    rows += [f"{a:.2f},0,0,{b:.9e},{b:.9e}" for a, b in zip(x, lat, strict=True)]
    path = tmp_path / "alignment.csv"
    path.write_text("\n".join(rows) + "\n")
    ds = simulate_full(scenario_from_dict({"model": "full", "track": str(path),
                                           "speed_kmh": 200.0, "length": 200.0,
                                           "run_in": 30.0}))
    w = ds["time"].values >= ds.attrs["evaluation_start_s"] + 1.0
    y = ds["q"].sel(dof="wheelset1_lateral").values[w]
    assert 0.7e-3 < 0.5 * np.ptp(y) < 1.3e-3
    assert np.max(np.abs(ds["q"].sel(dof="wheelset1_bounce").values[w])) < 1e-5
