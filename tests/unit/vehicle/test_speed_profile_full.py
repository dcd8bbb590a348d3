"""Speed profiles in the full 3-D model (issue #5): traction and braking torques, the creep
forces that carry them (hand calculation m·a + R), Kalker's linear creepage, the bogie frame's
reaction, Tγ per phase and USFD wear, against closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from railregen.config.scenario import scenario_from_dict
from railregen.contact.kalker import kalker_coefficients
from railregen.track.geometry import Curve, Straight, TrackGeometry, Transition
from railregen.track.speed import SpeedProfile
from railregen.vehicle import full
from railregen.vehicle.full_run import build_full_system as full_run_system
from railregen.vehicle.full_run import simulate_full
from railregen.vehicle.summary import run_summary

# CRH380A motor car (crh380a-full preset): carbody + 2 bogie frames + 4 wheelsets
M_TOTAL = 34934.0 + 2 * 3120.0 + 4 * 1751.8            # 48 181.2 kg
J_SPIN, R0 = 76.0, 0.43                                 # wheelset spin inertia, radius
K_PRIMARY, HALF_WHEELBASE = 1.176e6, 1.25
SHEAR = 2.1e11 / (2 * (1 + 0.28))                       # steel, wheel_rail defaults


def davis(v):
    """The preset's running resistance per car (assumed coefficients), N."""
    return 1000.0 + 15.0 * v + 1.0 * v * v


# accelerate 40 → 40.5 m/s over 40.25 m (a = +0.5 m/s², 1 s), brake back to 40 m/s over
# 40.25 m (a = −0.5 m/s², 1 s), then hold 40 m/s for the remaining 39.5 m (0.9875 s)
PROFILE = {"kind": "table", "distance": [0.0, 40.25, 80.5], "speed": [40.0, 40.5, 40.0]}
BASE = {"model": "full", "curve": "straight", "irregularity_scale": 0.0,
        "creep_law": "kalker-linear", "length": 120.0, "run_in": 0.0,
        "solver": {"sample_rate": 200.0}, "speed_profile": PROFILE}
FS = 200.0


@pytest.fixture(scope="module")
def run():
    ds = simulate_full(scenario_from_dict(BASE))
    return ds, run_summary(ds)


def _at(ds, t):
    return int(round(t * FS))


def test_profile_channels_and_phases(run):
    ds, s = run
    t = ds["time"].values
    assert t[-1] == pytest.approx(2.9875, abs=1 / FS)
    v = ds["speed"].values
    np.testing.assert_allclose(v, np.where(t < 1, 40 + 0.5 * t, np.where(
        t < 2, 40.5 - 0.5 * (t - 1), 40.0)), rtol=1e-12)
    ph = s["speed_profile"]["phases"]
    assert ph["accelerating"]["duration_s"] == pytest.approx(1.0, abs=1 / FS)
    assert ph["decelerating"]["duration_s"] == pytest.approx(1.0, abs=1 / FS)
    assert ph["constant"]["duration_s"] == pytest.approx(0.9875, abs=1 / FS)
    assert ph["accelerating"]["distance_m"] == pytest.approx(40.25, abs=0.25)


@pytest.mark.parametrize("t, a", [(0.5, 0.5), (0.9, 0.5), (1.5, -0.5), (1.9, -0.5),
                                  (2.5, 0.0), (2.95, 0.0)])
def test_creep_forces_carry_m_a_plus_resistance(run, t, a):
    """Σ F_x of the rails on the four wheelsets = m_total·a + A + B·V + C·V² (hand values:
    at 40.25 m/s, a = +0.5: 24 090.6 + 3 223.8 = 27 314.4 N), and the axle torques are
    r0·F/4 + J·a/r0 on every axle (motor car; braking on all axles). The spin moments'
    component about the axle (M_z·n_y on both treads, conicity spin) takes about 8 N more,
    the allowance ``abs``."""
    ds, _ = run
    k = _at(ds, t)
    v = float(ds["speed"].values[k])
    expected = M_TOTAL * a + davis(v)
    if t == 0.5:
        assert expected == pytest.approx(27314.4, abs=0.1)
    fx = ds["wheelset_contact_force"].values[k, :, 0]
    assert fx.sum() == pytest.approx(expected, rel=1e-3, abs=12.0)
    torque = ds["axle_torque"].values[k]
    np.testing.assert_allclose(torque, R0 * expected / 4 + J_SPIN * a / R0, rtol=2e-3)
    assert float(ds["tractive_force"].values[k]) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("t, sign", [(0.9, -1.0), (1.9, 1.0)])
def test_longitudinal_creepage_from_kalker_linear_theory(run, t, sign):
    """Kalker's linear theory, F_x = −G·a·b·C11·ξ_x on each tread: in traction the creepage
    is negative (the wheel turns faster than it rolls), in braking positive, of size
    (F/8)/(G·a·b·C11) ≈ 2.7e-4 (C11 from Kalker's table at the contact's a/b, ν = 0.28)."""
    ds, _ = run
    k = _at(ds, t)
    force = M_TOTAL * (-sign) * 0.5 + davis(float(ds["speed"].values[k]))
    for j in range(4):
        for p in range(2):                          # left, right tread
            a = float(ds["contact_semi_axis_a"].values[k, j, p])
            b = float(ds["contact_semi_axis_b"].values[k, j, p])
            c11 = float(kalker_coefficients(a / b, 0.28).c11)
            f_w = float(ds["contact_creep_force_long"].values[k, j, p])
            assert f_w == pytest.approx(force / 8, rel=0.03)    # shared by 8 wheels
            xi = float(ds["contact_creepage_long"].values[k, j, p])
            assert np.sign(xi) == sign
            assert xi == pytest.approx(-f_w / (SHEAR * a * b * c11), rel=0.02)
            assert 1.5e-4 < abs(xi) < 4e-4


def test_bogie_frame_takes_the_reaction_torque(run):
    """The motors' reaction 2·T on each bogie frame pitches it nose up in traction against
    the primary vertical springs: β = 2T / (4·k_p·l_t²) (hand value 8.2e-4 rad), nose down
    in braking."""
    ds, _ = run
    k = _at(ds, 0.9)
    torque = float(ds["axle_torque"].values[k, 0])
    expected = 2 * torque / (4 * K_PRIMARY * HALF_WHEELBASE**2)
    assert expected == pytest.approx(8.2e-4, rel=0.02)
    for b in (1, 2):
        beta = float(ds["q"].sel(dof=f"bogie{b}_pitch").values[k])
        assert beta == pytest.approx(expected, rel=0.02)
        assert float(ds["q"].sel(dof=f"bogie{b}_pitch").values[_at(ds, 1.9)]) < -0.5 * expected


def test_t_gamma_per_phase_and_usfd_wear(run):
    """Tγ ≈ |F_x·ξ_x| per wheel (straight centred track: no lateral creep), i.e.
    (F/8)²/(G·a·b·C11) in acceleration and braking, far less at constant speed (F = R only);
    USFD wear in the mild regime K = 5.3·Tγ/A, A = π·a·b in mm²."""
    ds, s = run
    ph = s["wear"]["phases"]
    acc = np.array(ph["accelerating"]["t_gamma"]["mean_N"])
    dec = np.array(ph["decelerating"]["t_gamma"]["mean_N"])
    const = np.array(ph["constant"]["t_gamma"]["mean_N"])
    k = _at(ds, 0.5)
    a = ds["contact_semi_axis_a"].values[k, :, :2].ravel()
    b = ds["contact_semi_axis_b"].values[k, :, :2].ravel()
    c11 = kalker_coefficients(a / b, 0.28).c11
    f_w = (M_TOTAL * 0.5 + davis(40.25)) / 8
    hand = f_w**2 / (SHEAR * a * b * c11)
    assert hand == pytest.approx(np.full(8, 0.9), rel=0.1)          # ~0.9 N per wheel
    np.testing.assert_allclose(acc, hand, rtol=0.05)
    # braking: F = −24 090.6 + R = −20 867 N at 40.25 m/s, Tγ ∝ F² (same contacts, ±1 %)
    f_b = (-M_TOTAL * 0.5 + davis(40.25)) / 8
    np.testing.assert_allclose(dec, f_b**2 / (SHEAR * a * b * c11), rtol=0.05)
    assert np.all(const < 0.05 * acc)
    rms = np.array(ph["accelerating"]["t_gamma"]["rms_N"])
    assert np.all(rms >= acc)
    usfd = s["wear"]["usfd"]
    tg = ds["wheel_t_gamma"].values[k]
    area_mm2 = np.pi * a * b * 1e6
    assert np.all(tg / area_mm2 < 10.4)                              # mild regime
    np.testing.assert_allclose(ds["wheel_wear_rate"].values[k], 5.3 * tg / area_mm2, rtol=1e-9)
    np.testing.assert_allclose(ds["wheel_wear_mass_rate"].values[k], 5.3 * tg, rtol=1e-9)
    assert len(usfd["mean_wear_rate_ug_per_m_mm2"]) == 8
    assert all(x > 0 for x in usfd["mass_loss_ug"])


def test_trailer_car_is_spun_up_by_its_creep_forces():
    """No motored axle: in acceleration the axles get no torque and each wheelset's creep force
    only spins it up, r0·F_x = −J·a/r0: the rail pulls the wheel back, F_x = −J·a/r0²
    (hand value −205.5 N per wheelset; the spin moments add ~2 N)."""
    from railregen.config.full_vehicle import load_full_vehicle

    v = load_full_vehicle("crh380a-full").model_copy(
        update={"motored_wheelsets": [False] * 4})
    sc = scenario_from_dict({**BASE, "length": 30.0}).model_copy(update={"vehicle": v})
    ds = simulate_full(sc)
    k = _at(ds, 0.5)
    assert np.all(ds["axle_torque"].values[k] == 0.0)
    fx = ds["wheelset_contact_force"].values[k, :, 0]
    hand = J_SPIN * 0.5 / R0**2
    assert hand == pytest.approx(205.5, abs=0.1)
    np.testing.assert_allclose(fx, -hand, rtol=0.02)


def test_traction_torques_split():
    """Traction on the motored axles only, braking on the braked ones (hand values)."""
    torque = full.traction_torques([4000.0, -4000.0], [0.1, -0.1], [True, True, False, False],
                                   [True] * 4, 0.5, 80.0)
    np.testing.assert_allclose(torque[0], [0.5 * 2000 + 16.0, 0.5 * 2000 + 16.0, 0.0, 0.0])
    np.testing.assert_allclose(torque[1], [0.5 * -1000 - 16.0] * 4)
    assert full.running_resistance(97.2222, 1000.0, 15.0, 1.0) == pytest.approx(
        1000 + 1458.333 + 9452.16, abs=0.01)


def test_curvature_rate_follows_the_profile():
    """On a transition of length L to radius R the track frame's dκ/dt = V(t)/(R·L) at every
    body in it (profile speed, not a constant one)."""
    track = TrackGeometry([Straight(100.0), Transition(200.0), Curve(500.0, 2000.0, 0.1)])
    sc = scenario_from_dict({"model": "full"})
    geom = full.build_full_geometry(sc.resolved_full_vehicle())
    prof = SpeedProfile.ramp(20.0, 60.0, 2.0)
    q, rate, station = full.track_tables(geom, track, 20.0, 8.0, 0.01, 150.0, prof)
    t = np.arange(station.shape[0]) * 0.01
    s = 150.0 + 20.0 * t + t**2
    inside = (s + geom.body_offsets[0] > 105.0) & (s + geom.body_offsets[0] < 295.0)
    np.testing.assert_allclose(station[inside, 0, 2], (20.0 + 2.0 * t[inside]) / (2000 * 200),
                               rtol=1e-9)


def test_speed_and_acceleration_enter_the_track_frame_terms():
    """The right-hand side with V(t), a(t) from the longitudinal table, in the circular part of
    c1 (R 3000 m, cant 180 mm): changing V changes the carbody's lateral acceleration by
    −(V₂² − V₁²)·κ·cos θ_t (centrifugal term), changing a changes its yaw acceleration by
    −a·κ (d(Vκ)/dt = V·dκ/dt + a·κ, dκ/dt = 0 there) and each wheelset's spin acceleration
    by −a/r0 (nominal spin-up) — closed forms; the carbody has no contact."""
    sc = scenario_from_dict({"model": "full", "curve": "c1", "irregularity_scale": 0.0,
                             "speed_kmh": 250.0, "length": 1600.0, "run_in": 0.0})
    sysd = full_run_system(sc)
    track = sysd["track"]
    v1 = sysd["speed"]
    t = (1200.0 - sysd["s_start"]) / v1
    kappa = float(track.curvature(1200.0))
    theta = float(np.arcsin(track.cant(1200.0) / 1.5))
    assert 1 / kappa == pytest.approx(3000.0)
    z = sysd["z0"].copy()
    args = list(sysd["args"])
    lon_pos = [i for i, x in enumerate(args) if isinstance(x, np.ndarray) and x.ndim == 2
               and x.shape[1] == 10]
    assert len(lon_pos) == 1

    def accel(speed, a):
        lon = np.zeros((2, 10))
        lon[:, 0] = speed
        lon[:, 1] = a
        lon[:, 6:10] = -J_SPIN * a / R0          # net spin torque with T = 0
        args[lon_pos[0]] = lon
        dz = np.zeros(z.size)
        y = np.zeros(sysd["ny"])
        sysd["eval"](t, z, tuple(args), dz, y)
        return dz[full.NDOF:2 * full.NDOF]

    base = accel(v1, 0.0)
    faster = accel(v1 + 5.0, 0.0)
    lat = full.dof("carbody_lateral")
    yaw = full.dof("carbody_yaw")
    assert faster[lat] - base[lat] == pytest.approx(
        -((v1 + 5.0) ** 2 - v1**2) * kappa * np.cos(theta), rel=1e-9)
    braking = accel(v1, -0.8)
    assert braking[yaw] - base[yaw] == pytest.approx(0.8 * kappa, rel=1e-9)
    for j in range(4):
        spin = full.dof(f"wheelset{j + 1}_spin")
        assert braking[spin] - base[spin] == pytest.approx(0.8 / R0, rel=1e-9)


def test_profile_beyond_adhesion_is_refused():
    """4 m/s² needs m·a + R ≈ 194.7 kN > μ·4·W_ws = 0.3 × 472.7 kN = 141.8 kN (hand values):
    one-line error naming speed_profile, before any integration."""
    from railregen.errors import RailregenInputError

    sc = scenario_from_dict({**BASE, "length": 30.0, "speed_profile": {
        "kind": "ramp", "initial_speed": 20.0, "final_speed": 40.0, "rate": 4.0}})
    with pytest.raises(RailregenInputError, match=r"^speed_profile.*141.8 kN") as err:
        full_run_system(sc)
    assert "\n" not in str(err.value)
