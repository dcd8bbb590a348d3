"""``railregen predict``: the frequency-domain prediction from the command line.

Checks: the JSON carries the same numbers as the Python call ``linear_prediction`` (API vs
CLI), and the primary dampers' mean power and the bogie RMS acceleration agree with an
independent time-domain run of the same scenario within its statistical scatter (tolerances
of the random-track reference test, tests/reference/test_vehicle_reference.py).
"""

import json

import pytest
from typer.testing import CliRunner

from railregen.cli import app
from railregen.config.scenario import scenario_from_dict
from railregen.vehicle.frequency_domain import linear_prediction
from railregen.vehicle.run import simulate
from railregen.vehicle.summary import run_summary

runner = CliRunner()


def test_predict_writes_json_equal_to_the_python_call(tmp_path):
    res = runner.invoke(app, ["predict", "--damper", "herd", "--speed", "300", "--track",
                                 "fra-6", "--load", "laden", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    assert "equivalent linear coefficient" in res.output
    p = json.loads((tmp_path / "prediction.json").read_text())
    ref = linear_prediction(scenario_from_dict({"primary_damper": "herd", "speed_kmh": 300,
                                                "track": "fra-6", "load": "laden"}))
    assert [d["name"] for d in p["dampers"]] == ref["damper"]
    for i, d in enumerate(p["dampers"]):
        assert d["rms_velocity_m_s"] == pytest.approx(ref["damper_rms_velocity_m_s"][i],
                                                      rel=1e-12)
        assert d["mean_power_W"] == pytest.approx(ref["damper_mean_power_W"][i], rel=1e-12)
        assert d["equivalent_damping_N_s_m"] == ref["equivalent_damping_N_s_m"][i]
    for key in ("carbody_centre", "carbody_pivot1", "carbody_pivot2", "bogie1", "bogie2"):
        assert p["rms_acceleration_z_m_s2"][key] == pytest.approx(
            ref["rms_acceleration_z_m_s2"][key], rel=1e-12)
    assert p["carbody_rms_acceleration_z_m_s2"] == p["rms_acceleration_z_m_s2"]["carbody_centre"]
    assert "equivalent linear coefficient" in p["note"]
    assert p["config"]["load"] == "laden" and p["railregen_version"]


def test_predict_agrees_with_a_time_domain_run(tmp_path):
    scenario = tmp_path / "s.yaml"
    scenario.write_text("primary_damper: linear\nlength: 1500\nrun_in: 200\nseed: 3\n")
    res = runner.invoke(app, ["predict", str(scenario), "--speed", "350", "--out",
                                 str(tmp_path / "out")])
    assert res.exit_code == 0, res.output
    p = json.loads((tmp_path / "out" / "prediction.json").read_text())
    sc = scenario_from_dict({"primary_damper": "linear", "length": 1500, "run_in": 200,
                             "seed": 3, "speed_kmh": 350})
    duration = 1500 / (350 / 3.6)
    eps = linear_prediction(sc, duration=duration)
    s = run_summary(simulate(sc))
    for i in range(8):  # primary dampers: 3 eps + 2 % on mean power
        assert s["dampers"][i]["mean_input_power_W"] == pytest.approx(
            p["dampers"][i]["mean_power_W"], rel=3 * eps["mean_square_scatter"][i] + 0.02)
    e_b = eps["acceleration_mean_square_scatter"]["bogie1"]
    assert s["bogie_rms_acceleration_z_m_s2"][0] == pytest.approx(
        p["rms_acceleration_z_m_s2"]["bogie1"], rel=1.5 * e_b + 0.01)


def test_predict_without_out_prints_only(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    res = runner.invoke(app, ["predict"])
    assert res.exit_code == 0, res.output
    assert "primary.bogie1.axle1.left" in res.output and not list(tmp_path.iterdir())


@pytest.mark.parametrize(("args", "needle"), [
    (["--speed", "0"], "speed_kmh"),
    (["--track", "nosuch"], "track"),
    (["--damper", "nosuch"], "damper"),
])
def test_predict_bad_input_one_line(args, needle):
    res = runner.invoke(app, ["predict", *args])
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.strip().splitlines() if ln]
    assert len(lines) == 1 and needle in lines[0]


def test_predict_refuses_a_measured_track(tmp_path):
    f = tmp_path / "m.csv"
    f.write_text("distance_m,left_vertical_mm\n0,0\n0.1,0.1\n")
    res = runner.invoke(app, ["predict", "--track", str(f)])
    assert res.exit_code == 2
    assert "needs a track spectrum" in res.output and len(res.output.strip().splitlines()) == 1

