"""Study ``psrd`` at smoke size: physics from outside the code, the seed's values in the report,
resume, and the CLI."""

import html as htmllib
import json
import re

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from railregen.cli import app
from railregen.errors import RailregenInputError
from railregen.studies import run_study


def test_power_grows_with_speed(smoke):
    r = smoke("psrd")
    ps, lin = r.figures["psrd"], r.figures["linear"]
    lo, hi = min(ps), max(ps)
    # the rail's temporal PSD at a frequency grows with speed: more damper velocity, more power
    assert ps[hi]["mean_output_power_W"] > 2 * ps[lo]["mean_output_power_W"] > 0
    assert lin[hi]["mean_input_power_W"] > 2 * lin[lo]["mean_input_power_W"] > 0
    for v, d in ps.items():
        # output below input, and below the ideal conversion (valves and friction lose more)
        assert 0 < d["efficiency"] < 0.45125, v
        assert lin[v]["mean_output_power_W"] == 0.0
        assert d["travel"]["max_abs_m"] < 0.075          # inside half the 0.15 m stroke


def test_fast_path_agrees_with_time_domain_for_linear_dampers(smoke):
    checks = smoke("psrd").figures["fast_path_check"]
    assert len(checks) == 2
    for c in checks:
        # tolerance 3ε + 2 %: ε the mean-square scatter of the record (docs/vehicle.md)
        assert c["agree"], c
        assert abs(c["time_domain_W"] / c["fast_path_W"] - 1) <= c["tolerance"]


def test_report_is_self_contained_and_states_the_seed(smoke):
    r = smoke("psrd")
    text = r.report.read_text()
    srcs = re.findall(r'<img src="([^"]*)"', text)
    assert srcs and all(s.startswith("data:image/png;base64,") for s in srcs)
    for seed_value in ("45.27", "21.6", "1.96620", "≈ 996 / 450"):
        assert seed_value in text
    # seed 001 Table 7 of the smoke's tracks 1 and 7 (conventional centre and pivot 1 of
    # track 1, PSRD pivot 1 of track 1 and pivot 2 of track 7), and Table 8 track 1
    for seed_value in ("1.96648", "1.98116", "1.98039", "2.00861", "45.28"):
        assert seed_value in text
    for section in ("Seed 001 Table 7: N_MV on tracks 1–7 (3-D model)",
                    "Wear index (seed 001 Figs 21–23)",
                    "Power per damper on tracks 1–7 (seed 001 Table 8 / Fig. 26)"):
        assert f"<h2>{htmllib.escape(section)}</h2>" in text
    # what the 3-D model made available is no longer listed as missing
    na = text.split("<h2>Not yet available</h2>")[1].split("<h2>")[0]
    for available in ("curved tracks", "full N_MV", "Figs 21–23", "acceleration"):
        assert available not in na
    assert "not yet available" not in text.split("<h2>Not yet available</h2>")[0].lower()
    section = "Wear index in the speed phases (seed 001 Figs 21–23)"
    assert f"<h2>{htmllib.escape(section)}</h2>" in text
    phases = text.split(f"<h2>{htmllib.escape(section)}</h2>")[1].split("<h2>")[0]
    for phase in ("free-rolling (Fig. 21)", "constant (Fig. 21)", "accelerating (Fig. 22)",
                  "decelerating (Fig. 23)"):
        assert phase in phases
    assert phases.count('<img src="data:image/png;base64,') == 2


def test_second_run_executes_nothing_new(smoke):
    first = smoke("psrd")
    again = run_study("psrd", first.out, "smoke", workers=0, progress=False)
    assert (again.executed, again.skipped, again.fast_path_computed) == (0, 14, 0)
    assert again.figures["psrd"][350.0]["mean_output_power_W"] == \
        first.figures["psrd"][350.0]["mean_output_power_W"]


def test_cli(smoke):
    out = smoke("psrd").out
    runner = CliRunner()
    res = runner.invoke(app, ["study", "psrd", "--size", "smoke", "--workers", "0",
                              "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert "ran 0 time-domain runs, skipped 14" in res.output
    res = runner.invoke(app, ["study", "wear", "--out", str(out)])
    assert res.exit_code == 2
    assert "unknown study" in res.output and "load-design" in res.output
    res = runner.invoke(app, ["study", "psrd", "--quick", "--size", "smoke", "--out", str(out)])
    assert res.exit_code == 2
    res = runner.invoke(app, ["study", "herd", "--workers", "-1", "--out", str(out)])
    assert res.exit_code == 2 and "--workers" in res.output


def test_bad_size_and_name(tmp_path):
    with pytest.raises(RailregenInputError, match="size = 'huge'.*quick"):
        run_study("psrd", tmp_path, "huge")
    with pytest.raises(RailregenInputError, match="unknown study.*herd"):
        run_study("comfort", tmp_path)
    assert not any(tmp_path.iterdir())      # nothing written


def test_tracks_part_3d_model(smoke):
    """The 3-D part: both dampers on tracks 1 and 7 (smoke: 30 m after 5 m)."""
    r = smoke("psrd")
    tracks = r.figures["tracks"]
    assert set(tracks) == {"linear", "psrd"}
    for damper in ("linear", "psrd"):
        assert set(tracks[damper]) == {"c1", "straight"}
        a, b = tracks[damper]["c1"], tracks[damper]["straight"]
        # seed 001 Table 5 track 1 (preset c1) starts with 500 m of straight: at smoke size the
        # whole run is on it, so it must equal track 7 (the same rails) to round-off
        np.testing.assert_allclose(a["t_gamma_rms_N"], b["t_gamma_rms_N"], rtol=1e-9)
        assert abs(a["mean_input_power_W"] / b["mean_input_power_W"] - 1) < 1e-9
        assert a["max_uncompensated_m_s2"] < 1e-9
        assert len(a["t_gamma_rms_N"]) == 8
        # the wear number is a dissipated power per metre: positive, and a few N on a straight
        assert all(0.05 < x < 100 for x in a["t_gamma_rms_N"])
        assert 0 < a["max_Y_over_Q"] < 0.8            # EN 14363 limit 0.8 (flange climb)
    for curve, d in tracks["psrd"].items():
        # regenerated below input and below the ideal conversion η_V·η_M·R_B/(R_in+R_B)
        assert 0 < d["efficiency"] < 0.45125, curve
        assert len(d["dampers"]) == 8
        assert tracks["linear"][curve]["mean_output_power_W"] == 0.0
        assert tracks["linear"][curve]["mean_input_power_W"] > 0


def test_tracks_wear_from_the_dataset(smoke):
    """Second method: Tγ RMS per wheel recomputed with numpy from the runs' NetCDF files."""
    r = smoke("psrd")
    folder = r.out / "tracks"
    from railregen.sweep.store import read_table

    t = read_table(folder)
    assert (t["status"] == "ok").all() and len(t) == 4
    for _, row in t.iterrows():
        with xr.open_dataset(folder / "runs" / f"{row['run']}.nc", engine="h5netcdf") as ds:
            w = ds["time"].values >= ds.attrs["evaluation_start_s"] - 1e-12
            tg = ds["wheel_t_gamma"].values[w]
        expected = np.sqrt((tg**2).mean(axis=0))
        got = r.figures["tracks"][row["primary_damper"]][row["curve"]]["t_gamma_rms_N"]
        np.testing.assert_allclose(got, expected, rtol=1e-12)
        # the sweep's KPI column: mean over the 8 wheels
        np.testing.assert_allclose(row["t_gamma_rms_N"], expected.mean(), rtol=1e-12)
        s = json.loads((folder / "runs" / f"{row['run']}.json").read_text())
        assert s["model"] == "full" and s["speed_kmh"] == pytest.approx(350.0)


# crh380a-full preset: m_c + 2·m_b + 4·m_w and the Davis coefficients (docs/full_model.md)
TOTAL_MASS = 48181.2
DAVIS = (1000.0, 15.0, 1.0)


def test_speed_phases_carry_the_tractive_effort(smoke):
    """Seed 001 Figs 21–23: the phase runs. Hand calculation: the rails' longitudinal creep
    forces on the car sum to F = m·a + R(V) (Newton, prescribed longitudinal motion; Davis R),
    zero without a profile; the wear number grows with |F| (Tγ ∝ creep force × creepage)."""
    r = smoke("psrd")
    ph = r.figures["phases"]
    assert set(ph) == {"free-rolling", "constant", "accelerating", "decelerating"}
    rate = 0.3
    for phase, a_expected in (("constant", 0.0), ("accelerating", rate),
                              ("decelerating", -rate)):
        for damper in ("linear", "psrd"):
            d = ph[phase][damper]
            v = np.mean(d["speed_range_kmh"]) / 3.6
            force = TOTAL_MASS * a_expected + DAVIS[0] + DAVIS[1] * v + DAVIS[2] * v**2
            assert d["mean_acceleration_m_s2"] == pytest.approx(a_expected, abs=1e-9)
            assert d["mean_tractive_force_N"] == pytest.approx(force, rel=1e-3)
            # the creep forces carry F; the irregularity adds a few hundred N over 30 m
            assert abs(sum(d["mean_creep_force_long_N"]) - force) < 500.0, (phase, damper)
            lo, hi = d["speed_range_kmh"]
            assert 340.0 < lo <= hi <= 350.0 + 1e-9
    for damper in ("linear", "psrd"):
        free = ph["free-rolling"][damper]
        assert abs(sum(free["mean_creep_force_long_N"])) < 500.0
        tg = {k: ph[k][damper]["t_gamma_rms_mean_N"] for k in ph}
        # |F|: accelerating 26 kN > constant 12 kN > decelerating 2.6 kN > free rolling 0
        assert tg["accelerating"] > tg["constant"] > tg["decelerating"] > tg["free-rolling"]
    # second method for the Tγ history: xarray's coarsen over the evaluated part of the NetCDF
    from railregen.sweep.store import read_table

    folder = r.out / "wear_accelerating"
    for _, row in read_table(folder).iterrows():
        with xr.open_dataset(folder / "runs" / f"{row['run']}.nc", engine="h5netcdf") as ds:
            ev = ds.sel(time=ds["time"] >= ds.attrs["evaluation_start_s"] - 1e-12)
            n = int(round(0.1 * (ev["time"].size - 1) / float(ev["time"][-1] - ev["time"][0])))
            expected = ev["wheel_t_gamma"].coarsen(time=n, boundary="trim").mean().values.T
        hist = np.array(ph["accelerating"][row["primary_damper"]]["history"]["t_gamma_N"])
        assert hist.shape == expected.shape and hist.shape[0] == 8
        np.testing.assert_allclose(hist, expected, rtol=1e-12)
