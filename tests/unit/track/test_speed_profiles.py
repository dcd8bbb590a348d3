"""Named speed profiles and speed-profile CSV files (closed-form kinematics of the table)."""

import numpy as np
import pytest

from railregen.errors import RailregenInputError
from railregen.track.speed import load_speed_profile


def test_seed002_profile_reaches_350_kmh_after_5_km():
    p = load_speed_profile("seed002")
    t5 = float(p.time_at(5000.0))
    # constant acceleration: a = (v1² − v0²)/(2 s), t = 2 s/(v0 + v1)
    v0, v1 = 25 / 3.6, 350 / 3.6
    assert t5 == pytest.approx(2 * 5000 / (v0 + v1), rel=1e-12)
    assert float(p.acceleration(1.0)) == pytest.approx((v1**2 - v0**2) / 1e4, rel=1e-12)
    assert float(p.speed(t5 + 3.0)) == pytest.approx(v1, rel=1e-12)


def test_csv_profile_in_km_and_kmh(tmp_path):
    f = tmp_path / "p.csv"
    f.write_text("# a run diagram\ndistance [km], speed [km/h]\n0, 300\n2, 350\n3, 350\n")
    p = load_speed_profile(str(f))
    ref = load_speed_profile("seed002-300-350")
    t = np.linspace(0, 40, 9)
    np.testing.assert_allclose(p.distance(t), ref.distance(t), rtol=1e-12)
    # 300 → 350 km/h over 2 km: a = (97.2² − 83.3²)/4000
    assert float(p.acceleration(0.0)) == pytest.approx(((350 / 3.6) ** 2 - (300 / 3.6) ** 2)
                                                      / 4000, rel=1e-12)


def test_mapping_profile():
    p = load_speed_profile({"kind": "ramp", "initial_speed": 50.0, "final_speed": 80.0,
                            "rate": 0.5})
    assert float(p.time_at(p.breakpoints[1][1])) == pytest.approx(60.0)


@pytest.mark.parametrize("text, match", [
    ("distance, speed [km/h]\n0, 1\n5, 2\n", "no unit"),
    ("distance [m], speed [mph]\n0, 1\n5, 2\n", "unit 'mph'"),
    ("distance [m], speed [km/h]\n0, 100\n", "at least 2 rows"),
    ("distance [m], speed [km/h]\n0, 100\n0, 120\n", "strictly increasing"),
    ("distance [m], speed [km/h]\n0, 100\n10, fast\n", "line 3"),
    ("distance [m], speed [km/h]\n0, 100\n10, 900\n", "out of range"),
])
def test_bad_csv(tmp_path, text, match):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(RailregenInputError, match=match):
        load_speed_profile(str(f))


def test_unknown_name_and_bad_mapping():
    with pytest.raises(RailregenInputError, match="speed_profile = 'fast'.*seed002"):
        load_speed_profile("fast")
    with pytest.raises(RailregenInputError, match="speed_profile.ramp.rate"):
        load_speed_profile({"kind": "ramp", "initial_speed": 50.0, "final_speed": 80.0,
                            "rate": 50.0})
