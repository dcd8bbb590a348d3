"""``railregen run`` and ``railregen modes``: outputs and one-line errors on bad input."""

import json

import pytest
from typer.testing import CliRunner

from railregen.cli import app

runner = CliRunner()


def test_run_writes_summary_results_and_report(tmp_path):
    res = runner.invoke(app, ["run", "--damper", "linear", "--length", "300", "--speed", "300",
                              "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    s = json.loads((tmp_path / "summary.json").read_text())
    assert len(s["dampers"]) == 12
    d = s["dampers"][0]
    for key in ("name", "type", "rms_velocity_m_s", "mean_input_power_W", "mean_output_power_W",
                "efficiency", "peak_force_N"):
        assert key in d
    assert d["name"] == "primary.bogie1.axle1.left"
    for key in ("carbody_rms_acceleration_z_m_s2", "bogie_rms_acceleration_z_m_s2", "comfort",
                "simulated_time_s", "wall_time_s"):
        assert key in s
    assert "nmv_vertical" in s["comfort"] and "sperling_z" in s["comfort"]
    assert abs(s["energy_balance_error"]) < 0.01
    assert (tmp_path / "results.nc").exists() and (tmp_path / "report.html").exists()
    # seed 001 §3.1 plausibility: carbody well below 1 m/s^2 RMS
    assert 0.005 < s["carbody_rms_acceleration_z_m_s2"] < 1.0


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--speed", "0"], "speed_kmh"),
        (["--speed", "600"], "speed_kmh"),
        (["--damper", "nosuch"], "damper"),
        (["--track", "nosuch"], "nosuch"),
        (["--length", "10"], "length"),
        (["--load", "heavy"], "load"),
    ],
)
def test_run_bad_input_one_line(tmp_path, args, needle):
    res = runner.invoke(app, ["run", *args, "--out", str(tmp_path)])
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.strip().splitlines() if ln]
    assert len(lines) == 1 and needle in lines[0]


def test_scenario_typo_is_rejected(tmp_path):
    f = tmp_path / "s.yaml"
    f.write_text("speed_kmh: 300\nprimary_dampr: psrd\n")
    res = runner.invoke(app, ["run", str(f), "--out", str(tmp_path)])
    assert res.exit_code == 2 and "primary_dampr: unknown field" in res.output


def test_modes_lists_named_modes():
    res = runner.invoke(app, ["modes"])
    assert res.exit_code == 0
    assert "carbody bounce" in res.output and "bogie" in res.output
