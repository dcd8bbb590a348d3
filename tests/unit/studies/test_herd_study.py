"""Study ``herd`` at smoke size: power grows with speed (both routes), the conversion stays
below its ideal bound, the fast path and the time domain are compared, the report lists what is
not yet available."""

import numpy as np
import pytest

from railregen.config.damper import load_damper
from railregen.studies.fastpath import ideal_efficiency


def test_power_grows_with_speed(smoke):
    r = smoke("herd")
    speed = r.figures["lines"]["speed"]
    assert [x["speed_kmh"] for x in speed] == [200.0, 350.0]
    for pos in ("primary", "secondary"):
        assert speed[1][pos]["mean_output_power_W"] > 1.5 * speed[0][pos]["mean_output_power_W"]
    fd = r.figures["fast_path"]
    for (track, load), g in fd.groupby(["track", "load"]):
        g = g.sort_values("speed_kmh")
        for pos in ("primary", "secondary"):
            assert np.all(np.diff(g[f"{pos}_absorbed_W"].to_numpy()) > 0), (track, load, pos)


def test_regenerated_below_the_ideal_conversion(smoke):
    # energy: no HERD can return more than eta_V * eta_M * R_B / (R_in + R_B) of its input
    bound = {"primary": ideal_efficiency(load_damper("herd")),
             "secondary": ideal_efficiency(load_damper("herd-secondary"))}
    for rec in smoke("herd").figures["time_domain"]:
        for pos, eta in bound.items():
            p = rec[pos]
            assert 0 < p["mean_output_power_W"] < eta * p["mean_input_power_W"], (rec, pos)
            assert p["fd_estimate_W"] == pytest.approx(p["fd_absorbed_W"] * eta, rel=1e-12)
        assert abs(rec["energy_balance_error"]) < 0.01


def test_report(smoke):
    text = smoke("herd").report.read_text()
    assert "equivalent linear coefficient" in text
    for item in ("Curves C1–C6", "Speed profile", "WG line"):
        assert item in text
    for seed_value in ("291.4 / 18.5", "45.06 %–45.89 %", "0.0466 / 0.0248"):
        assert seed_value in text
    assert "Fast path against time domain" in text


# --------------------------------------------------------------------------- 3-D part

def test_3d_part_runs_both_herd_positions(smoke):
    from railregen.studies.herd import HERD_AT

    f = smoke("herd").figures
    bound = {"primary": ideal_efficiency(load_damper("herd")),
             "secondary": ideal_efficiency(load_damper("herd-secondary"))}
    for pos in HERD_AT:
        cur = f["curves"][pos]
        assert set(cur) == {"c1", "c6", "straight"}
        # smoke window 10-50 m: on the presets' 500 m lead straight, so C1 = C6 = straight
        for c in ("c1", "c6"):
            for key in ("mean_input_power_W", "mean_output_power_W", "rms_velocity_m_s"):
                assert cur[c][key] == pytest.approx(cur["straight"][key], rel=1e-9)
            assert cur[c]["max_uncompensated_m_s2"] == pytest.approx(0.0, abs=1e-9)
        n = 8 if pos == "primary" else 4          # secondary_lateral.* are not counted
        for rec in (*cur.values(), f["vertical"][pos], f["profile"][pos]):
            assert len(rec["dampers"]) == n
            assert rec["type"] == ("herd" if pos == "primary" else "herd-secondary")
            assert 0 < rec["mean_output_power_W"] < bound[pos] * rec["mean_input_power_W"]
        assert 0 < cur["c1"]["max_Y_over_Q"] < 0.8          # EN 14363 limit


def test_3d_straight_against_the_vertical_model(smoke):
    # The same rails (seed, length, run-in) in two independent vehicle models. Their vertical
    # dampers see the same vertical rail input; the 3-D model adds the lateral irregularity and
    # the roll of independent rails, which docs/full_model.md finds adds 6.0 % (primary) and
    # 20.6 % (secondary) to the vertical dampers' power (vertical irregularity alone, linear
    # dampers, 300 m). Expected here: 3-D power at or above the vertical model's, within 40 %
    # (found +9 % / +30 % on the 40 m smoke record, +15 % / +39 % on the full size's 500 m),
    # and the HERD's conversion efficiency, a property of the damper at a given velocity
    # level, within 1.5 points (found 0.3 / 0.1 here, 0.3 / 0.6 on the full size).
    f = smoke("herd").figures
    for pos in ("primary", "secondary"):
        td, vt = f["curves"][pos]["straight"], f["vertical"][pos]
        ratio = td["mean_input_power_W"] / vt["mean_input_power_W"]
        assert 1.0 <= ratio < 1.4, (pos, ratio)
        assert abs(td["efficiency"] - vt["efficiency"]) < 0.015, pos


def test_profile_bands_follow_the_kinematics(smoke):
    from railregen.studies.herd import SIZES

    size = SIZES["smoke"]
    f = smoke("herd").figures
    # seed002: 25 -> 350 km/h over 5000 m at constant acceleration, v(s) = sqrt(v0^2 + 2 a s)
    v0, v1 = 25 / 3.6, 350 / 3.6
    a = (v1**2 - v0**2) / (2 * 5000.0)
    lo = 3.6 * np.sqrt(v0**2 + 2 * a * size.profile_run_in_m)
    hi = 3.6 * np.sqrt(v0**2 + 2 * a * (size.profile_run_in_m + size.profile_length_m))
    t = (hi - lo) / 3.6 / a
    for pos in ("primary", "secondary"):
        pr = f["profile"][pos]
        assert pr["speed_range_kmh"][0] == pytest.approx(lo, abs=0.1)
        assert pr["speed_range_kmh"][1] == pytest.approx(hi, abs=0.1)
        assert list(pr["phases"]) == ["accelerating"]
        bands = pr["bands"]
        assert sum(b["duration_s"] for b in bands) == pytest.approx(t, rel=1e-3)
        assert sum(b["distance_m"] for b in bands) == pytest.approx(size.profile_length_m,
                                                                    rel=1e-3)
        # the bands partition the window: their time-weighted powers are the run's means
        for key in ("mean_input_power_W", "mean_output_power_W"):
            mean = sum(b[key] * b["duration_s"] for b in bands) / sum(b["duration_s"]
                                                                       for b in bands)
            assert mean == pytest.approx(pr[key], rel=1e-9)


def test_table3_is_the_curve_presets():
    from railregen.studies.herd import SEED002_TABLE3
    from railregen.track.geometry import CURVE_PRESETS

    for c, (radius, deficiency_mm, transition) in SEED002_TABLE3.items():
        p = CURVE_PRESETS[c]
        assert (p.radius, 1e3 * p.cant_deficiency, p.transition_length) == pytest.approx(
            (radius, deficiency_mm, transition), rel=1e-12)


def test_report_3d_part(smoke):
    text = smoke("herd").report.read_text()
    assert "Curves C1–C6 (3-D model" in text and "Speed profile seed002" in text
    for seed_value in ("45.62 % / 47.89 %", "≈45.38 %", "48.68 %–48.77 %", "1.75",
                       "3000 / 150 / 380", "no significant effect of the radius"):
        assert seed_value in text, seed_value
    na = text[text.index("Not yet available"):text.index("Runtime")]
    assert "WG line" in na and "Fig. 11" in na
    assert "Curves C1–C6" not in na and "Speed profile 25–350 km/h and traction" not in na
