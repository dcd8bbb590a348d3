"""Lumped track layer: presets against their sources, statics, modes, Jacobian, bad input.

External values: the per-rail-seat data of Zhai, Wang & Lin (JSV 270, 2004) and of Hindawi
Shock and Vibration 2014/304219 Table 2 (the presets' sources); a finite-element Euler–Bernoulli
rail on discrete spring supports (the static deflection the lump must reproduce); the 2×2
eigenproblem of one lump, worked by hand (closed form of the quadratic in ω²); a chain of three
masses (half wheelset, rail, sleeper) for the P2 resonance.
"""

import dataclasses
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from railregen.cli import app
from railregen.config.scenario import scenario_from_dict
from railregen.config.track_layer import load_track_layer
from railregen.config.vehicle import load_vehicle
from railregen.errors import RailregenInputError
from railregen.vehicle.linear_analysis import modal_analysis
from railregen.vehicle.modes import vehicle_modes
from railregen.vehicle.run import build_system
from railregen.vehicle.track_layer import (
    discrete_support_lump,
    lump_frequencies,
    static_deflection,
)
from railregen.vehicle.vertical import (
    GRAVITY,
    NDOF,
    build_geometry,
    linearise,
    output_layout,
    vertical_eval,
    vertical_jacobian,
)

ZHAI_2004 = dict(rail_mass_per_length=60.64, rail_bending_stiffness=2.059e11 * 3.217e-5,
                 support_spacing=0.6, pad_stiffness=6.5e7, pad_damping=7.5e4,
                 sleeper_mass=125.5, foundation_stiffness=137.75e6,
                 foundation_damping=5.88e4, ballast_mass=531.4, subgrade_stiffness=77.5e6,
                 subgrade_damping=3.115e4)
SV_2014 = dict(rail_mass_per_length=60.64, rail_bending_stiffness=2.06e11 * 3.217e-5,
               support_spacing=0.65, pad_stiffness=5.0e7, pad_damping=3.625e4,
               sleeper_mass=600.0 * 0.65, foundation_stiffness=1.5e9 * 0.65,
               foundation_damping=8.3e4 * 0.65)
FIELDS = ("rail_mass", "pad_stiffness", "pad_damping", "sleeper_mass", "ballast_stiffness",
          "ballast_damping")
V = load_vehicle("crh380a")
N0 = GRAVITY * (V.carbody_mass + 2 * V.bogie_mass + 4 * V.wheelset_mass) / 8  # by hand
K_H = 1.5 * N0 ** (1 / 3) / V.contact_constant
GOOD = {f: getattr(load_track_layer("ballasted"), f) for f in FIELDS}


def _rail_on_discrete_supports(ei, a, k_support, load, n_bays=60, per_bay=6, mid_bay=False):
    """Static deflection under the load of a Hermite-cubic rail FE model on discrete springs."""
    le = a / per_bay
    n = n_bays * per_bay + 1
    K = np.zeros((2 * n, 2 * n))
    ke = ei / le**3 * np.array([[12, 6 * le, -12, 6 * le], [6 * le, 4 * le**2, -6 * le, 2 * le**2],
                                [-12, -6 * le, 12, -6 * le], [6 * le, 2 * le**2, -6 * le,
                                                              4 * le**2]])
    for e in range(n - 1):
        K[2 * e:2 * e + 4, 2 * e:2 * e + 4] += ke
    for b in range(n_bays + 1):
        K[2 * b * per_bay, 2 * b * per_bay] += k_support
    node = n_bays // 2 * per_bay + (per_bay // 2 if mid_bay else 0)
    F = np.zeros(2 * n)
    F[2 * node] = load
    return np.linalg.solve(K, F)[2 * node]


@pytest.mark.parametrize(("preset", "source"), [("ballasted", ZHAI_2004), ("slab", SV_2014)])
def test_presets_are_the_lumps_of_their_published_per_seat_data(preset, source):
    track = load_track_layer(preset)
    lump = discrete_support_lump(**source)
    for f in FIELDS:
        assert getattr(track, f) == pytest.approx(lump[f], rel=5e-4), f
        assert track.provenance[f]
    assert track.provenance["lumping"].startswith("assumed")


@pytest.mark.parametrize(("preset", "source"), [("ballasted", ZHAI_2004), ("slab", SV_2014)])
def test_static_rail_deflection_matches_a_rail_on_discrete_supports(preset, source):
    # the wheel load on a FE rail over sleepers (on a sleeper / mid-bay) vs N0/k_p + N0/k_b
    track = load_track_layer(preset)
    defl = static_deflection(track, N0)
    assert defl["pad"] == pytest.approx(N0 / track.pad_stiffness, rel=1e-12)
    assert defl["ballast"] == pytest.approx(N0 / track.ballast_stiffness, rel=1e-12)
    k_f = source["foundation_stiffness"]
    if "subgrade_stiffness" in source:
        k_f = 1 / (1 / k_f + 1 / source["subgrade_stiffness"])
    k_s = 1 / (1 / source["pad_stiffness"] + 1 / k_f)
    fe = [_rail_on_discrete_supports(source["rail_bending_stiffness"],
                                     source["support_spacing"], k_s, N0, mid_bay=m)
          for m in (False, True)]
    assert min(fe) * 0.99 < defl["rail"] < max(fe) * 1.01
    assert defl["rail"] == pytest.approx(np.mean(fe), rel=0.01)


def test_preloads_carry_the_wheel_load_and_the_lumps_weight_and_rest_is_exact():
    track = load_track_layer("ballasted")
    geom = build_geometry(V, track)
    assert geom.n_q == NDOF + 16 and geom.contact_static == pytest.approx(np.full(8, N0))
    pad = -geom.spring_static[12:20]
    ballast = -geom.spring_static[20:28]
    assert pad == pytest.approx(np.full(8, N0 + track.rail_mass * GRAVITY))
    assert ballast == pytest.approx(np.full(8, N0 + (track.rail_mass + track.sleeper_mass)
                                            * GRAVITY))
    # at z = 0 nothing moves: no start-up jolt
    sysd = build_system(scenario_from_dict({"length": 100, "run_in": 0,
                                            "track_model": "ballasted"}))
    args = (*sysd["args"][:12], np.zeros((8, 10)), np.zeros((8, 10)), 0.01, 0.0, *sysd["args"][16:])
    dz = np.empty(sysd["z0"].size)
    y = np.empty(output_layout(12, 8)["_total"][1])
    vertical_eval(0.05, sysd["z0"], args, dz, y)
    nq = geom.n_q
    assert np.max(np.abs(dz[nq:2 * nq])) < 1e-9
    p0, n_p = output_layout(12, 8)["track_power"]
    assert n_p == 16 and np.all(y[p0:p0 + n_p] == 0.0)


def test_lump_frequencies_by_hand_and_with_the_vehicle_held():
    track = load_track_layer("ballasted")
    m_r, m_s = track.rail_mass, track.sleeper_mass
    k_p, k_b = track.pad_stiffness, track.ballast_stiffness
    # free rail: det([[k_p − ω²m_r, −k_p], [−k_p, k_p + k_b − ω²m_s]]) = 0
    a, b, c = m_r * m_s, -(k_p * m_s + (k_p + k_b) * m_r), k_p * k_b
    w2 = sorted(((-b - s * math.sqrt(b * b - 4 * a * c)) / (2 * a)) for s in (1, -1))
    assert lump_frequencies(track) == pytest.approx(np.sqrt(w2) / (2 * math.pi), rel=1e-12)
    # model with every vehicle mass 1e6 times larger: the wheels stand still, so each rail sits
    # on the linearised Hertz spring k_H and the 16 track modes are 8 copies of the 2×2 pair
    geom = build_geometry(V, track)
    huge = geom.mass.copy()
    huge[:NDOF] *= 1e6
    M, _, K, _, _, _ = linearise(dataclasses.replace(geom, mass=huge), V.contact_constant,
                                 np.zeros(12))
    modes = modal_analysis(M, None, K, list(geom.dof_names), undamped=True)
    f = np.sort(modes.natural_frequency_hz)[-16:]
    lo, hi = lump_frequencies(track, K_H)
    assert f[:8] == pytest.approx(np.full(8, lo), rel=1e-4)
    assert f[8:] == pytest.approx(np.full(8, hi), rel=1e-4)


def _chain_frequency(track):
    """Lowest mode of half a wheelset on the primary spring (bogie held) over k_H, rail, pad,
    sleeper, ballast: the P2 resonance of one wheel."""
    import scipy.linalg

    m = np.diag([V.wheelset_mass / 2, track.rail_mass, track.sleeper_mass])
    k_p, k_b = track.pad_stiffness, track.ballast_stiffness
    k = np.array([[K_H + V.primary_stiffness, -K_H, 0.0], [-K_H, K_H + k_p, -k_p],
                  [0.0, -k_p, k_p + k_b]])
    return math.sqrt(scipy.linalg.eigh(k, m, eigvals_only=True)[0]) / (2 * math.pi)


@pytest.mark.parametrize("preset", ["ballasted", "slab"])
def test_p2_resonance_and_mode_names(preset):
    track = load_track_layer(preset)
    modes = vehicle_modes(scenario_from_dict({"track_model": preset}), undamped=True)
    rows = {r["name"]: r["natural_frequency_hz"] for r in modes.table()}
    p2 = rows["wheelset on track (P2): wheelset 1+2+3+4 bounce (in phase)"]
    # decoupled three-mass chain (bogie held): within 0.5 %
    assert p2 == pytest.approx(_chain_frequency(track), rel=0.005)
    # the unsprung mass on the series contact + pad + ballast stiffness, track mass neglected,
    # is an upper bound (the track lumps add mass)
    k_series = 1 / (1 / K_H + 1 / track.pad_stiffness + 1 / track.ballast_stiffness)
    f_massless = math.sqrt(k_series / (V.wheelset_mass / 2)) / (2 * math.pi)
    assert p2 < f_massless < 1.25 * p2
    names = [r["name"] for r in modes.table()]
    assert sum(n.startswith("rail on pad") for n in names) == 8
    assert sum(n.startswith("sleeper on ballast") for n in names) == 8
    assert len(modes) == NDOF + 16
    # vehicle body modes barely move: carbody bounce within 0.1 % of the rigid-track value
    rigid = {r["name"]: r["natural_frequency_hz"]
             for r in vehicle_modes(scenario_from_dict({}), undamped=True).table()}
    assert rows["carbody bounce"] == pytest.approx(rigid["carbody bounce"], rel=1e-3)


def test_structured_jacobian_with_the_track_layer_matches_dense_finite_differences(
        structured_jacobian_check):
    """Each Jacobian within the error of its finite differences (tests/conftest.py)."""
    sysd = build_system(scenario_from_dict({"primary_damper": "bilinear", "length": 100,
                                            "run_in": 20, "track_model": "ballasted"}))
    nq = sysd["geometry"].n_q
    z = sysd["z0"].copy()
    rng = np.random.default_rng(1)
    z[:nq] += rng.normal(0, 1e-5, nq)
    z[nq:2 * nq] += rng.normal(0, 2e-2, nq)
    structured_jacobian_check(vertical_eval, vertical_jacobian, sysd, z, nq,
                              output_layout(12, 8)["_total"][1])


def test_rigid_default_is_unchanged():
    sc = scenario_from_dict({})
    assert sc.track_model == "rigid" and sc.resolved_track_layer() is None
    geom = build_geometry(V)
    assert geom.n_q == NDOF and geom.n_track_lumps == 0
    lay = output_layout(12)
    assert lay == output_layout(12, 0) and lay["track_power"][1] == 0
    # the rigid layout keeps the positions it always had: rail power right after the dampers'
    assert lay["rail_power"] == (12 * 14, 1) and lay["damper_outputs"][0] == 12 * 14 + 1
    assert lay["acceleration"][1] == NDOF


@pytest.mark.parametrize(("value", "needle"), [
    ("gravel", "track_model: 'gravel' is not a track model (allowed: rigid, ballasted, slab"),
    ({"rail_mass": -1.0}, "track_model.rail_mass = -1.0: Input should be greater than 0 "
                          "(allowed range (0, 10000] kg)"),
    ({**GOOD, "pad_damping": -5.0},
     "track_model.pad_damping = -5.0: Input should be greater than or equal to 0 "
     "(allowed range [0, 1e+08] N*s/m)"),
    ({**GOOD, "pad_stiffness": 1e14},
     "track_model.pad_stiffness = 100000000000000.0: Input should be less than or equal to "
     "10000000000000 (allowed range (100000, 1e+13] N/m)"),
    ({**GOOD, "stiffnes": 1.0}, "track_model.stiffnes: unknown field"),
    (3, "track_model: 3: expected a name (rigid, ballasted, slab)"),
])
def test_bad_track_model_gives_one_line_errors(value, needle):
    with pytest.raises(RailregenInputError) as err:
        scenario_from_dict({"track_model": value})
    msg = str(err.value)
    assert needle in msg and "\n" not in msg


def test_cli_run_rejects_an_unknown_track_model(tmp_path):
    res = CliRunner().invoke(app, ["run", "--track-model", "gravel", "--length", "50",
                                   "--out", str(tmp_path)])
    assert res.exit_code != 0
    assert "track_model: 'gravel' is not a track model" in res.output


def test_track_model_from_a_yaml_file_beside_the_scenario(tmp_path):
    from railregen.config.scenario import load_scenario
    from railregen.config.track_layer import track_layer_preset_yaml

    (tmp_path / "mytrack.yaml").write_text(track_layer_preset_yaml("ballasted"))
    (tmp_path / "sc.yaml").write_text("track_model: mytrack.yaml\nlength: 100\n")
    sc = load_scenario(tmp_path / "sc.yaml")
    assert sc.resolved_track_layer() == load_track_layer("ballasted")


def test_cli_run_with_the_ballasted_track_writes_the_track_figures(tmp_path):
    import json

    import xarray as xr

    res = CliRunner().invoke(app, ["run", "--track-model", "ballasted", "--length", "40",
                                   "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["config"]["track_model"] == "ballasted" and s["track"]["model"] == "ballasted"
    assert s["track"]["mean_dissipated_power_W"] > 0 and abs(s["energy_balance_error"]) < 0.01
    assert s["track"]["static_deflection_m"]["rail"] == pytest.approx(
        N0 / GOOD["pad_stiffness"] + N0 / GOOD["ballast_stiffness"], rel=1e-9)
    with xr.open_dataset(tmp_path / "results.nc", engine="h5netcdf") as ds:
        assert ds["rail_displacement"].dims == ("time", "contact")
        assert ds["track_energy"].dims == ("time", "contact", "track_element")
        assert list(ds["track_element"].values) == ["pad", "ballast"]
