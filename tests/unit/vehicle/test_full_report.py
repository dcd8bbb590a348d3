"""``railregen run --model full --compare linear``: the vehicle report of the 3-D model.

The report's numbers are checked against the summary, and the summary's wear and lateral
figures against a recomputation from the run's Dataset (results.nc) with numpy: RMS and mean
of Tγ per wheel, max |Y/Q| from Y and Q, carbody lateral RMS.
"""

import html as htmllib
import json
import re

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from railregen.cli import app
from railregen.report.html import _fmt

runner = CliRunner()


@pytest.fixture(scope="module")
def full_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("full_report")
    scenario = tmp / "scenario.yaml"
    # conventional dampers (explicit solver, cheap); 430 m at 300 km/h: one 5 s N_MV window;
    # c1's first 500 m are straight
    scenario.write_text("run_in: 20\nlength: 430\nspeed_kmh: 300\nprimary_damper: bilinear\n")
    out = tmp / "out"
    res = runner.invoke(app, ["run", str(scenario), "--model", "full", "--curve", "c1",
                              "--compare", "linear", "--out", str(out)])
    assert res.exit_code == 0, res.output
    return out


def _sections(text):
    return re.findall(r"<h2>(.*?)</h2>", text)


def _cells(text):
    return set(re.findall(r"<td>(.*?)</td>", text))


def _num(v):
    """A summary number (JSON null for NaN) as the report writes it."""
    return _fmt(float("nan") if v is None else float(v))


def test_sections_and_figures(full_run):
    text = (full_run / "report.html").read_text()
    sections = [htmllib.unescape(s) for s in _sections(text)]
    for name in ("Scenario", "Ride and safety", "Wear (Elkins wear number Tγ)",
                 "Safety (Y/Q, ΔQ/Q)", "Comfort, three axes (seed 001 Table 7 positions)",
                 "Lateral accelerations", "Full-model figures"):
        assert name in sections, name
    # the scenario names the 3-D vehicle preset, the track, the creep law
    assert "Full 3-D model" in text and "crh380a-full" in text and "c1" in text
    assert "shen-hedrick-elkins" in text
    for png in ("wear_t_gamma.png", "lateral_accelerations.png", "accelerations.png"):
        assert f'src="{png}"' in text and (full_run / png).stat().st_size > 1000
    # both runs in every full-model table
    for label in ("bilinear", "linear (compare)"):
        assert text.count(f"<td>{htmllib.escape(label)}</td>") >= 8 + 8 + 3 + 1


def test_numbers_equal_the_summary(full_run):
    text = (full_run / "report.html").read_text()
    cells = _cells(text)
    s = json.loads((full_run / "summary.json").read_text())
    for run in (s, s["compare"]):
        assert run["model"] == "full"
        for key in ("mean_N", "rms_N"):
            for v in run["wear"]["t_gamma"][key]:
                assert _fmt(v) in cells
        sf = run["safety"]
        for v in sf["max_abs_Y_over_Q"] + sf["max_wheel_unloading_dQ_over_Q"]:
            assert _fmt(v) in cells
        for pos in ("centre", "pivot1", "pivot2"):
            c = run["comfort"]["positions"][pos]
            assert c["nmv_windows"] == 1 and 0.1 < c["nmv"] < 4.5
            for key in ("nmv", "nmv_vertical", "sperling_y", "sperling_z"):
                assert _num(c[key]) in cells, (pos, key)
        assert _fmt(run["carbody_rms_acceleration_y_m_s2"]) in cells
        assert _fmt(run["max_abs_uncompensated_lateral_acceleration_m_s2"]) in cells


def test_summary_against_the_dataset(full_run):
    """Second method: the figures recomputed from results.nc with numpy."""
    s = json.loads((full_run / "summary.json").read_text())
    with xr.open_dataset(full_run / "results.nc", engine="h5netcdf") as ds:
        t = ds["time"].values
        w = t >= ds.attrs["evaluation_start_s"] - 1e-12
        # Tγ of a wheel = Σ over its contact points (tread, flange) of T_x·γ_x + T_y·γ_y
        tg = ds["wheel_t_gamma"].values[w]
        y = ds["wheel_lateral_force"].values[w]
        q = ds["wheel_load"].values[w]
        ay = ds["carbody_acceleration_y_centre"].values[w]
    np.testing.assert_allclose(s["wear"]["t_gamma"]["rms_N"], np.sqrt((tg**2).mean(axis=0)),
                               rtol=1e-12)
    np.testing.assert_allclose(s["wear"]["t_gamma"]["mean_N"], tg.mean(axis=0), rtol=1e-12)
    # the wear number is a dissipated power per metre: non-negative at every instant
    assert tg.min() >= -1e-9
    np.testing.assert_allclose(s["safety"]["max_abs_Y_over_Q"],
                               np.max(np.abs(y / q), axis=0), rtol=1e-9)
    np.testing.assert_allclose(s["carbody_rms_acceleration_y_m_s2"], ay.std(), rtol=1e-12)
    # on the straight (the first 500 m of c1) the uncompensated acceleration is zero
    assert s["max_abs_uncompensated_lateral_acceleration_m_s2"] < 1e-9
