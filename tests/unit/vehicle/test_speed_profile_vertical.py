"""Speed profiles in the vertical model (issue #5): the same samples at constant speed, the
time ↔ distance mapping of the wheel inputs against closed forms, the per-band and per-phase
summary against hand calculations, and one-line errors on bad profiles."""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from railregen.cli import app
from railregen.config.scenario import scenario_from_dict
from railregen.errors import RailregenInputError
from railregen.vehicle.run import build_system, simulate
from railregen.vehicle.summary import run_summary

BASE = {"length": 60.0, "run_in": 20.0, "solver": {"sample_rate": 500.0}}


def test_constant_profile_gives_the_constant_speed_samples(tmp_path):
    """A profile that holds one speed (a mapping, or a CSV table with equal speeds) runs the
    very same samples as ``speed_kmh`` (bit for bit)."""
    kmh = 180.0
    ref = simulate(scenario_from_dict({**BASE, "speed_kmh": kmh}))
    csv = tmp_path / "flat.csv"
    csv.write_text(f"distance [m], speed [km/h]\n0, {kmh}\n1000, {kmh}\n")
    for prof in ({"kind": "constant", "speed": kmh / 3.6}, str(csv)):
        ds = simulate(scenario_from_dict({**BASE, "speed_kmh": 300.0, "speed_profile": prof}))
        assert ds.sizes["time"] == ref.sizes["time"]
        np.testing.assert_array_equal(ds["q"].values, ref["q"].values)
        np.testing.assert_array_equal(ds["damper_force"].values, ref["damper_force"].values)
        np.testing.assert_array_equal(ds["distance"].values, ref["distance"].values)
        np.testing.assert_array_equal(ds["speed"].values, np.full(ds.sizes["time"], kmh / 3.6))
        assert ds.attrs["speed_m_s"] == ref.attrs["speed_m_s"]
        assert ds.attrs["evaluation_start_s"] == ref.attrs["evaluation_start_s"]


def _sine_track(tmp_path, wavelength=7.0, amp_mm=2.0, length=400.0):
    x = np.arange(0.0, length + 1e-9, 0.05)
    left = amp_mm * np.sin(2 * np.pi * x / wavelength)
    right = amp_mm * np.cos(2 * np.pi * x / wavelength)
    f = tmp_path / "sine.csv"
    np.savetxt(f, np.column_stack([x, left, right]), delimiter=",",
               header="distance_m,left_vertical_mm,right_vertical_mm", comments="", fmt="%.10g")
    return f


def test_wheel_inputs_follow_the_profile_in_closed_form(tmp_path):
    """Constant acceleration a from v0: wheelset j at track distance
    x_j(t) = x_first − min(offset) + v0·t + a·t²/2 + offset_j, so its rail input is
    η(x_j(t)) and its rate η'(x_j)·(v0 + a·t), for a sinusoid η (closed forms)."""
    lam, amp = 7.0, 2e-3
    f = _sine_track(tmp_path, lam, amp * 1e3)
    v0, a = 20.0, 1.5
    sc = scenario_from_dict({"length": 150.0, "run_in": 30.0, "track": str(f),
                             "speed_profile": {"kind": "ramp", "initial_speed": v0,
                                               "final_speed": 60.0, "rate": a}})
    sysd = build_system(sc)
    r, rd = sysd["args"][12], sysd["args"][13]
    dt = 1.0 / sc.solver.excitation_rate
    t = np.arange(r.shape[1]) * dt
    # total 180 m: the ramp (to 60 m/s over 1067 m) covers it; closed-form duration
    assert sysd["duration"] == pytest.approx((-v0 + np.sqrt(v0**2 + 2 * a * 180.0)) / a,
                                             rel=1e-12)
    assert sysd["run_in_time"] == pytest.approx((-v0 + np.sqrt(v0**2 + 2 * a * 30.0)) / a,
                                                rel=1e-12)
    off = sysd["geometry"].wheelset_offsets
    k = 2.0 * np.pi / lam
    # the measured file starts under the rearmost wheel and is cut at run_in + length + wheel
    # span: leave the cubic spline's first and last metre (end conditions)
    keep = (t > 1.0 / v0) & (t < sysd["duration"] - 1.0 / (v0 + a * sysd["duration"]))
    t, r, rd = t[keep], r[:, keep], rd[:, keep]
    for j in range(4):
        x = -off.min() + v0 * t + 0.5 * a * t**2 + off[j]
        np.testing.assert_allclose(r[2 * j], amp * np.sin(k * x), atol=2e-8)
        np.testing.assert_allclose(r[2 * j + 1], amp * np.cos(k * x), atol=2e-8)
        np.testing.assert_allclose(rd[2 * j], amp * k * np.cos(k * x) * (v0 + a * t), atol=1e-6)


def test_dataset_and_summary_along_a_ramp():
    """10 → 30 m/s at 2 m/s² (200 m, 10 s), then 30 m/s for 150 m (5 s): distance and speed
    in closed form; the evaluation starts after 50 m, at t_s = −5 + √75 s, v_s = 10 + 2·t_s;
    the summary's speed bands and phases take the hand-calculated times (a band of speeds
    [v1, v2) lasts (v2 − v1)/a) and their energies add up to the whole run."""
    sc = scenario_from_dict({"length": 300.0, "run_in": 50.0, "speed_kmh": 100.0,
                             "speed_profile": {"kind": "ramp", "initial_speed": 10.0,
                                               "final_speed": 30.0, "rate": 2.0},
                             "solver": {"sample_rate": 500.0}})
    ds = simulate(sc)
    t = ds["time"].values
    ramp = t <= 10.0
    np.testing.assert_allclose(ds["distance"].values[ramp], 10 * t[ramp] + t[ramp] ** 2,
                               rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(ds["distance"].values[~ramp], 200.0 + 30.0 * (t[~ramp] - 10.0),
                               rtol=1e-12)
    np.testing.assert_allclose(ds["speed"].values, np.minimum(10.0 + 2.0 * t, 30.0), rtol=1e-12)
    assert t[-1] == pytest.approx(15.0, abs=2e-3)
    t_s = -5.0 + np.sqrt(75.0)
    assert ds.attrs["evaluation_start_s"] == pytest.approx(t_s, rel=1e-12)
    v_s = 10.0 + 2.0 * t_s
    s = run_summary(ds)
    sp = s["speed_profile"]
    bands = {tuple(b["range_kmh"]): b for b in sp["bands"]}
    assert set(bands) == {(50.0, 100.0), (100.0, 150.0)}
    step = 2.0 / 500.0        # the window starts on the first sample after t_s
    assert bands[(50.0, 100.0)]["duration_s"] == pytest.approx((100 / 3.6 - v_s) / 2, abs=step)
    assert bands[(100.0, 150.0)]["duration_s"] == pytest.approx((30 - 100 / 3.6) / 2 + 5.0,
                                                                abs=step)
    assert sp["phases"]["accelerating"]["duration_s"] == pytest.approx(10.0 - t_s, abs=step)
    assert sp["phases"]["accelerating"]["distance_m"] == pytest.approx(150.0, abs=0.1)
    assert sp["phases"]["constant"]["duration_s"] == pytest.approx(5.0, abs=step)
    assert sp["phases"]["constant"]["distance_m"] == pytest.approx(150.0, abs=0.1)
    assert "decelerating" not in sp["phases"]
    # the groups partition the run: duration-weighted band powers give the whole-run mean
    w = t >= t_s - 1e-12
    total = t[w][-1] - t[w][0]
    for i, d in enumerate(s["dampers"]):
        for group in (sp["bands"], list(sp["phases"].values())):
            e_in = sum(b["dampers"][i]["mean_input_power_W"] * b["duration_s"] for b in group)
            assert e_in / total == pytest.approx(d["mean_input_power_W"], rel=1e-9)
    # faster is rougher: the top band's primary dampers take more power than the lower one's
    assert (bands[(100.0, 150.0)]["dampers"][0]["mean_input_power_W"]
            > bands[(50.0, 100.0)]["dampers"][0]["mean_input_power_W"])
    assert ds.attrs["speed_profile_a_m_s2"] == [2.0, 0.0]


@pytest.mark.parametrize("prof, needle", [
    ({"kind": "ramp", "initial_speed": 10.0, "final_speed": 145.0, "rate": 1.0}, "500"),
    ({"kind": "table", "distance": [0.0, 100.0], "speed": [-1.0, 20.0]}, "speed"),
    ("nosuch", "unknown"),
    # 200 → 300 km/h over 150 m: a = 12.9 m/s²
    ({"kind": "table", "distance": [0.0, 150.0], "speed": [200 / 3.6, 300 / 3.6]}, "m/s²"),
])
def test_bad_profiles_name_the_field(prof, needle):
    with pytest.raises(RailregenInputError) as err:
        scenario_from_dict({"speed_profile": prof})
    msg = str(err.value)
    assert msg.startswith("speed_profile") and needle in msg and "\n" not in msg


def test_non_monotone_file_and_stopping_train(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("distance [m], speed [km/h]\n0, 100\n500, 200\n400, 250\n")
    with pytest.raises(RailregenInputError, match=r"^speed_profile.*strictly increasing"):
        scenario_from_dict({"speed_profile": str(bad)})
    # 20 m/s braking to rest at 1 m/s² stops after 200 m < run_in + length = 300 m
    sc = scenario_from_dict({"length": 200.0, "run_in": 100.0,
                             "speed_profile": {"kind": "ramp", "initial_speed": 20.0,
                                               "final_speed": 0.0, "rate": 1.0}})
    with pytest.raises(RailregenInputError, match=r"^speed_profile.*stops after 200 m"):
        build_system(sc)


def test_cli_speed_profile_option(tmp_path):
    runner = CliRunner()
    res = runner.invoke(app, ["run", "--speed-profile", "fast.txt", "--out", str(tmp_path)])
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.strip().splitlines() if ln]
    assert len(lines) == 1 and "speed_profile" in lines[0]
