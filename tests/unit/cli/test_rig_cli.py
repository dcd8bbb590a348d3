"""The rig command end to end: outputs, load sweep, and one-line errors on bad input."""

import json

import pytest
import xarray as xr
import yaml
from typer.testing import CliRunner

from railregen.cli import app
from railregen.config.damper import load_damper

runner = CliRunner()


def test_rig_writes_summary_dataset_and_plots(tmp_path):
    res = runner.invoke(app, ["rig", "--damper", "herd", "--frequency", "2", "--amplitude",
                              "0.01", "--cycles", "4", "--load-resistance", "30", "--out",
                              str(tmp_path)])
    assert res.exit_code == 0, res.output
    s = json.loads((tmp_path / "summary.json").read_text())
    for key in ("peak_force_N", "mean_input_power_W", "mean_output_power_W",
                "peak_output_power_W", "efficiency", "energy_balance_error", "config"):
        assert key in s
    assert s["config"]["damper"]["generator"]["load_resistance"] == 30.0
    assert abs(s["energy_balance_error"]) < 0.01
    ds = xr.open_dataset(tmp_path / "rig.nc", engine="h5netcdf")
    assert ds["force"].attrs["units"] == "N" and "railregen_version" in ds.attrs
    for png in ("force_displacement", "force_velocity", "power", "pressures"):
        assert (tmp_path / f"{png}.png").stat().st_size > 1000


def test_load_sweep_peaks_near_matched_load(tmp_path):
    # displacement-driven: P_out = K_E^2 w^2 R_B/(R_in + R_B)^2 is largest at R_B = R_in = 20 ohm
    res = runner.invoke(app, ["rig", "--damper", "herd", "--cycles", "3", "--sweep-load",
                              "5:45:5", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    s = json.loads((tmp_path / "load_sweep.json").read_text())
    assert s["best_load_resistance_ohm"] == pytest.approx(25.0, abs=10.0)
    eff = s["sweep"]["efficiency"]
    assert eff == sorted(eff)  # more of the generator EMF reaches a larger load
    assert (tmp_path / "load_sweep.png").exists()


def test_multisine_and_measured_file(tmp_path):
    res = runner.invoke(app, ["rig", "--damper", "psrd", "--multisine",
                              "0.01:1.0,0.004:3.0:0.5", "--duration", "3", "--transient", "1",
                              "--out", str(tmp_path / "ms")])
    assert res.exit_code == 0, res.output
    csv = tmp_path / "x.csv"
    import numpy as np

    t = np.linspace(0, 3, 601)
    csv.write_text("time_s,displacement_mm\n" + "\n".join(
        f"{a:.5f},{10 * np.sin(2 * np.pi * a):.6f}" for a in t))
    res = runner.invoke(app, ["rig", "--damper", "herd", "--displacement-file", str(csv),
                              "--transient", "1", "--out", str(tmp_path / "file")])
    assert res.exit_code == 0, res.output


def _bad(args, tmp_path):
    res = runner.invoke(app, ["rig", *args, "--out", str(tmp_path)])
    assert res.exit_code == 2
    lines = [ln for ln in res.output.strip().splitlines() if ln]
    assert len(lines) == 1 and "Traceback" not in res.output
    return lines[0]


def test_bad_input_exits_with_one_line(tmp_path):
    d = load_damper("herd").model_dump()
    d["cylinder"]["piston_area"] = -0.005
    neg = tmp_path / "neg.yaml"
    neg.write_text(yaml.safe_dump(d))
    assert "cylinder.piston_area" in _bad(["--config", str(neg)], tmp_path)
    assert "load_resistance" in _bad(["--load-resistance", "0"], tmp_path)
    msg = _bad(["--amplitude", "0.1"], tmp_path)
    assert "excitation.amplitude" in msg and "half the stroke" in msg
    assert "herd-secondary" in _bad(["--damper", "nosuchdamper"], tmp_path)
    d = load_damper("herd").model_dump()
    d["generator"]["inductence"] = 0.03
    typo = tmp_path / "typo.yaml"
    typo.write_text(yaml.safe_dump(d))
    assert "generator.inductence: unknown field" in _bad(["--config", str(typo)], tmp_path)
    assert "frequency" in _bad(["--frequency", "-1"], tmp_path)


def test_presets_command_prints_provenance():
    res = runner.invoke(app, ["presets", "herd"])
    assert res.exit_code == 0 and "seed 002 Table 2" in res.output
