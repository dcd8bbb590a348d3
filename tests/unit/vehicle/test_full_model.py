"""Assembly of the 3-D vehicle model (bodies, suspension, curve terms, static equilibrium).

The wheel–rail element is replaced here by a linear stand-in (Kalker-linear creep with
constant coefficients, Hertz normal contact, a linear contact-angle law), so that these tests
check the bodies, the suspension and the track-frame terms independently of the real contact
element (tests/unit/vehicle/test_full_contact.py covers the model with it).
"""

import numpy as np
import pytest
from numba import njit

from railregen.config.scenario import scenario_from_dict
from railregen.vehicle import full
from railregen.vehicle.full_run import build_full_system, integrate_full, wheel_forces
from railregen.vehicle.vertical import build_geometry

NAMES = ("normal_force", "creepage_long", "creepage_lat", "creepage_spin", "creep_force_long",
         "creep_force_lat", "spin_moment", "contact_angle", "rolling_radius", "semi_axis_a",
         "semi_axis_b", "t_gamma", "t_gamma_spin", "contact_y")
F11 = 9.0e6     # N, Kalker f11 of a CRH-size contact (order of magnitude only)
F22 = 8.0e6
LAMBDA = 0.05   # conicity of the stand-in
GAMMA_SLOPE = 20.0   # rad/m: contact-angle change with lateral shift (gravitational stiffness)
G_HERTZ = 5.182e-8
B0 = 0.7465
R0 = 0.43


@njit
def standin_contact(args, speed, y, z, roll, yaw, yd, zd, rolld, yawd, spin_dev, rail_lat_l,
                    rail_lat_r, rail_vert_l, rail_vert_r, rail_lat_rate_l, rail_lat_rate_r,
                    rail_vert_rate_l, rail_vert_rate_r, curvature, cant, forces, out):
    """Linear wheelset contact with the interface of wheel_rail.wheelset_contact."""
    for i in range(6):
        forces[i] = 0.0
    for p in range(out.shape[0]):
        for c in range(out.shape[1]):
            out[p, c] = 0.0
    for w in range(2):
        sg = 1.0 if w == 0 else -1.0
        y_rail = rail_lat_l if w == 0 else rail_lat_r
        z_rail = rail_vert_l if w == 0 else rail_vert_r
        yr = y - y_rail
        delta = -(z + sg * B0 * roll - z_rail)
        n = (delta / G_HERTZ) ** 1.5 if delta > 0.0 else 0.0
        gam = args[0] + sg * GAMMA_SLOPE * yr
        r = R0 + sg * LAMBDA * yr
        om = speed / R0 + spin_dev
        xi_x = (speed - speed * curvature * sg * B0 - yawd * sg * B0 - om * r) / speed
        xi_y = (yd - om * r * yaw) / speed
        fx = -F11 * xi_x
        fy = -F22 * xi_y
        fz_p = n * np.cos(gam) + fy * sg * np.sin(gam)
        fy_p = -sg * n * np.sin(gam) + fy * np.cos(gam)
        forces[0] += fx
        forces[1] += fy_p
        forces[2] += fz_p
        forces[3] += sg * B0 * fz_p + R0 * fy_p
        forces[4] += -R0 * fx
        forces[5] += -sg * B0 * fx
        out[w, 0] = n
        out[w, 1] = xi_x
        out[w, 2] = xi_y
        out[w, 4] = fx
        out[w, 5] = fy
        out[w, 7] = gam
        out[w, 8] = r
        out[w, 11] = abs(fx * xi_x) + abs(fy * xi_y)
        out[w, 12] = out[w, 11]
        out[w, 13] = sg * B0


STANDIN = (standin_contact, np.array([0.03]), len(NAMES), NAMES)


def scenario(**kw):
    base = {"model": "full", "irregularity_scale": 0.0, "speed_kmh": 200.0, "length": 100.0,
            "run_in": 0.0}
    base.update(kw)
    return scenario_from_dict(base)


@pytest.fixture(scope="module")
def straight():
    return build_full_system(scenario(), contact=STANDIN)


def test_dof_list():
    assert full.NDOF == 35
    assert full.DOF_NAMES[:5] == ("carbody_lateral", "carbody_bounce", "carbody_roll",
                                  "carbody_pitch", "carbody_yaw")
    assert full.DOF_NAMES[-5:] == ("wheelset4_lateral", "wheelset4_bounce", "wheelset4_roll",
                                   "wheelset4_yaw", "wheelset4_spin")


def test_vertical_rows_match_vertical_model(straight):
    """The 8 primary + 4 secondary vertical springs and dampers are the vertical model's rows
    (an independent assembly, vehicle/vertical.py), mapped onto the 3-D DoFs."""
    v = straight["vehicle"]
    g3 = straight["geometry"]
    gv = build_geometry(v)
    cols = [full.dof(n) for n in
            ("carbody_bounce", "carbody_roll", "carbody_pitch", "bogie1_bounce", "bogie1_roll",
             "bogie1_pitch", "bogie2_bounce", "bogie2_roll", "bogie2_pitch",
             "wheelset1_bounce", "wheelset1_roll", "wheelset2_bounce", "wheelset2_roll",
             "wheelset3_bounce", "wheelset3_roll", "wheelset4_bounce", "wheelset4_roll")]
    np.testing.assert_allclose(g3.spring_G[:12][:, cols], gv.spring_G, atol=1e-15)
    np.testing.assert_allclose(g3.damper_G[:12][:, cols], gv.damper_G, atol=1e-15)
    np.testing.assert_allclose(g3.spring_static[:12], gv.spring_static, rtol=1e-15)
    np.testing.assert_allclose(g3.wheel_load_static, gv.contact_static, rtol=1e-15)
    assert g3.damper_names[:12] == gv.damper_names
    # the vertical rows touch no lateral, yaw or spin DoF
    other = [i for i in range(full.NDOF) if i not in cols]
    assert not np.any(g3.spring_G[:12][:, other])


def test_secondary_yaw_stiffness_from_air_spring_spacing(straight):
    """Bogie yaw relative to the carbody: the air springs' longitudinal stiffness at ±b2 gives
    k_ψ = 2·k_sx·b2² per bogie (hand calculation), the yaw dampers' series springs add
    2·k_s·b_y² (infinitely slow dampers excluded here: only spring rows)."""
    v = straight["vehicle"]
    g = straight["geometry"]
    k = (g.spring_G.T * g.spring_k) @ g.spring_G
    i = full.dof("bogie1_yaw")
    expected = 2 * v.secondary_longitudinal_stiffness * v.secondary_spring_half_span**2 \
        + 4 * v.primary_longitudinal_stiffness * v.primary_spring_half_span**2 \
        + 4 * v.primary_lateral_stiffness * v.half_wheelbase**2
    assert k[i, i] == pytest.approx(expected, rel=1e-12)
    # carbody–bogie yaw coupling only through the air springs
    assert k[i, full.dof("carbody_yaw")] == pytest.approx(
        -2 * v.secondary_longitudinal_stiffness * v.secondary_spring_half_span**2, rel=1e-12)


def test_static_equilibrium_holds(straight):
    """Straight smooth track: q = 0 (with the static contact approach) is the equilibrium, the
    wheel loads are the vertical model's static loads, and it stays still for 1 s."""
    sysd = straight
    dz = full_rhs_derivative(sysd, sysd["z0"])
    assert np.max(np.abs(dz[35:70])) < 1e-6
    sc = scenario()
    t = np.arange(0, 501) / 500.0
    Z, Y, E, st = integrate_full(sc, sysd, t)
    a0, _ = sysd["layout"]["acceleration"]
    assert np.max(np.abs(Y[-100:, a0:a0 + 35])) < 1e-6
    not_spin = [i for i in range(35) if not full.DOF_NAMES[i].endswith("_spin")]
    assert np.max(np.abs(Z[:, not_spin])) < 1e-9
    c0, nc = sysd["layout"]["contact"]
    q, y = wheel_forces(Y[:, c0:c0 + nc].reshape(-1, 4, 4, len(NAMES)), NAMES)
    q0 = build_geometry(sysd["vehicle"]).contact_static
    np.testing.assert_allclose(q[-1], q0, rtol=1e-9)
    # the contact-angle components of the normal forces cancel over each wheelset
    np.testing.assert_allclose(y[-1, 0::2] + y[-1, 1::2], 0.0, atol=1e-6)


def full_rhs_derivative(sysd, z):
    dz = np.zeros(z.size)
    y = np.zeros(sysd["ny"])
    sysd["eval"](0.0, z, sysd["args"], dz, y)
    return dz


def test_curve_terms_balance_by_hand():
    """Circular curve with the stand-in contact: the rails' lateral forces minus the bodies'
    lateral inertia equal the track-plane force Σm·(V²κ·cos θ − g·sin θ) of the hand
    calculation at every instant (the suspension forces are internal), and on average over
    the last 2 s (quasi-static) the rails' forces alone carry it."""
    sc = scenario(curve="c6", speed_kmh=300.0, length=2000.0)
    sysd = build_full_system(sc, contact=STANDIN)
    track = sysd["track"]
    s_curve = 500.0 + 370.0 + 600.0          # 7 s into the circular part
    t = (s_curve - sysd["s_start"]) / sysd["speed"]
    t_out = np.arange(0.0, t + 1e-9, 0.002)
    Z, Y, E, st = integrate_full(sc, sysd, t_out)
    f0, _ = sysd["layout"]["wheelset_force"]
    a0, _ = sysd["layout"]["acceleration"]
    g = sysd["geometry"]
    fy = Y[:, f0:f0 + 24].reshape(-1, 4, 6)[:, :, 1].sum(axis=1)
    inertia = sum(g.body_mass[b] * Y[:, a0 + full.body_dof(b, "lateral")] for b in range(7))
    v = sysd["vehicle"]
    m_total = v.carbody_mass + 2 * v.bogie_mass + 4 * v.wheelset_mass
    kap = float(track.curvature(s_curve))
    th = float(full.cant_angle(track.cant(s_curve)))
    expected = m_total * (sysd["speed"] ** 2 * kap * np.cos(th) - 9.81 * np.sin(th))
    assert abs(expected) > 5e3
    assert fy[-1] - inertia[-1] == pytest.approx(expected, rel=1e-9)
    assert fy[-1000:].mean() == pytest.approx(expected, rel=0.01)


def test_track_frame_offsets_closed_forms():
    """Station frames on a circle: heading κ·x, lateral offset (1 − cos κx)/κ (exact versine);
    on a clothoid from its start: x³/(6·R·L) (Iwnicki 2006 ch. 3); cant roll −Δθ_t."""
    from railregen.track.geometry import Curve, Straight, TrackGeometry, Transition

    track = TrackGeometry([Straight(100.0), Transition(200.0), Curve(500.0, 1000.0, 0.15),
                           Transition(200.0), Straight(100.0)])
    x = np.array([0.0, 8.75, -8.75, 10.0, -10.0])
    dy, dpsi, droll = full.track_frame_offsets(track, np.array([550.0]), x)
    kap = 1e-3
    np.testing.assert_allclose(dpsi[0], kap * x, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(dy[0], (1 - np.cos(kap * x)) / kap, rtol=1e-6, atol=1e-15)
    np.testing.assert_allclose(droll[0], 0.0, atol=1e-15)
    # reference at the start of the transition: stations ahead follow the clothoid
    dy, dpsi, droll = full.track_frame_offsets(track, np.array([100.0]), np.array([10.0]))
    assert dy[0, 0] == pytest.approx(10.0**3 / (6 * 1000.0 * 200.0), rel=1e-3)
    assert dpsi[0, 0] == pytest.approx(10.0**2 / (2 * 1000.0 * 200.0), rel=1e-9)
    theta = np.arcsin(0.15 * 10.0 / 200.0 / 1.5)
    assert droll[0, 0] == pytest.approx(-theta, rel=1e-9)


def test_cross_level_with_smooth_contact_matches_vertical_model(tmp_path):
    """Vertical irregularity with cross-level (china-hsr, seed 3, 350 km/h, 300 m) through the
    stand-in contact (same Hertz G and contact span as the vertical model, smooth in roll):
    the wheelsets' and primary dampers' figures agree with the vertical model within 1 %
    (measured −0.00 %, −0.6 %); the secondary dampers, which see the carbody roll that the
    3-D model couples with its lateral sway, within 6 % (measured −3.5 %)."""
    from railregen.track.irregularity import synthesise_irregularity
    from railregen.vehicle.full_run import simulate_full
    from railregen.vehicle.run import simulate

    irr = synthesise_irregularity("china-hsr", 440.0, seed=3)
    path = tmp_path / "vertical.csv"
    rows = ["distance_m,left_vertical_m,right_vertical_m"] + [
        f"{x:.3f},{a:.9e},{b:.9e}"
        for x, a, b in zip(irr.distance, irr.left_vertical, irr.right_vertical, strict=True)]
    path.write_text("\n".join(rows) + "\n")
    base = {"speed_kmh": 350.0, "track": str(path), "length": 300.0, "run_in": 100.0}
    dv = simulate(scenario_from_dict(base))
    df = simulate_full(scenario_from_dict({**base, "model": "full"}), contact=STANDIN)

    def stats(ds):
        w = ds["time"].values >= ds.attrs["evaluation_start_s"]
        t = ds["time"].values[w]
        e = ds["damper_energy_power_in"].values[w]
        p = (e[-1] - e[0]) / (t[-1] - t[0])
        return (np.std(ds["qddot"].sel(dof="wheelset1_bounce").values[w]),
                np.std(ds["carbody_acceleration_centre"].values[w]), p[:8].mean(),
                p[8:12].mean())

    v, f = stats(dv), stats(df)
    assert f[0] == pytest.approx(v[0], rel=0.01)
    assert f[1] == pytest.approx(v[1], rel=0.01)
    assert f[2] == pytest.approx(v[2], rel=0.01)
    assert f[3] == pytest.approx(v[3], rel=0.06)
