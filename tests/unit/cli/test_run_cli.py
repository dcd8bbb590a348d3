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


@pytest.mark.parametrize(("solver", "method"), [(None, "imex"), ("reference", "tr-bdf2")])
def test_run_solver_option_and_compile_time_apart(tmp_path, solver, method):
    """README: ``railregen run --damper psrd ... --solver reference``; the default with
    regenerative dampers is the IMEX integrator. The summary gives the compile time apart and
    the real-time factor over the integration alone."""
    out = tmp_path / "run"
    args = ["run", "--damper", "psrd", "--length", "60", "--out", str(out)]
    res = runner.invoke(app, args + (["--solver", solver] if solver else []))
    assert res.exit_code == 0, res.output
    s = json.loads((out / "summary.json").read_text())
    assert s["solver"]["method"] == method
    assert s["compile_time_s"] >= 0.0
    assert s["real_time_factor"] == pytest.approx(s["simulated_time_s"] / s["wall_time_s"])
    assert f"({method};" in res.output


def test_run_solver_imex_refused_for_compressible_chambers(tmp_path):
    """``solver.method: imex`` with a damper it cannot take is a one-line input error before
    any compute; ``auto`` takes the reference solver for it."""
    import yaml

    from railregen.config.damper import load_damper

    d = load_damper("psrd").model_dump(mode="json")
    d["cylinder"]["compressible"] = True
    path = tmp_path / "compressible.yaml"
    path.write_text(yaml.safe_dump(d))
    res = runner.invoke(app, ["run", "--damper", str(path), "--length", "40", "--solver",
                              "imex", "--out", str(tmp_path / "x")])
    assert res.exit_code == 2
    assert "solver.method = 'imex'" in res.output and "compressible chambers" in res.output
    assert len(res.output.strip().splitlines()) == 1
