"""Unit tests of railregen.track.speed: profiles and the time ↔ distance mapping."""

import numpy as np
import pytest

from railregen.errors import RailregenInputError
from railregen.track.speed import SpeedProfile


def test_constant():
    p = SpeedProfile.constant(50.0)
    t = np.array([0.0, 1.0, 10.0])
    assert np.allclose(p.distance(t), [0, 50, 500])
    assert np.allclose(p.speed(t), 50) and np.allclose(p.acceleration(t), 0)
    assert np.allclose(p.time_at([0, 50, 500]), [0, 1, 10])


def test_ramp_then_hold():
    p = SpeedProfile.ramp(10.0, 30.0, 0.5)  # 40 s, 800 m
    assert p.speed(20.0) == pytest.approx(20.0)
    assert p.distance(40.0) == pytest.approx(800.0)
    assert p.speed(100.0) == pytest.approx(30.0)
    assert p.distance(50.0) == pytest.approx(1100.0)
    assert p.acceleration(39.0) == 0.5 and p.acceleration(41.0) == 0.0


def test_braking_to_a_stop():
    p = SpeedProfile.ramp(20.0, 0.0, 1.0)  # 20 s, 200 m
    assert p.distance(30.0) == pytest.approx(200.0)
    assert p.speed(30.0) == 0.0
    assert p.time_at(100.0) == pytest.approx(20 - np.sqrt(20**2 - 200) / 1.0)
    assert np.isinf(p.time_at(250.0))


def test_table_constant_acceleration_segments():
    p = SpeedProfile.from_table([0, 1000, 3000], [10, 30, 30])
    t1 = 2 * 1000 / 40
    assert p.time_at(1000) == pytest.approx(t1)
    assert p.speed(t1) == pytest.approx(30)
    assert p.acceleration(1.0) == pytest.approx((30**2 - 10**2) / 2000)
    assert p.time_at(3000) == pytest.approx(t1 + 2000 / 30)


def test_seed002_profile():
    p = SpeedProfile.seed002()
    t_end = p.time_at(5000.0)
    assert p.speed(0.0) * 3.6 == pytest.approx(25.0)
    assert p.speed(t_end) * 3.6 == pytest.approx(350.0)
    a = ((350 / 3.6) ** 2 - (25 / 3.6) ** 2) / (2 * 5000)
    assert p.acceleration(1.0) == pytest.approx(a)
    assert t_end == pytest.approx((350 - 25) / 3.6 / a)


@pytest.mark.parametrize("profile", [
    SpeedProfile.constant(97.2), SpeedProfile.ramp(0.0, 80.0, 0.8),
    SpeedProfile.from_table([0, 500, 1500, 2500], [0, 40, 60, 10]), SpeedProfile.seed002()])
def test_time_distance_round_trip(profile):
    t = np.linspace(0, 150, 301)
    s = profile.distance(t)
    moving = profile.speed(t) > 0
    assert np.allclose(profile.time_at(s[moving]), t[moving], atol=1e-9, rtol=1e-10)
    assert np.all(np.diff(s) >= 0)
    h = 1e-4
    tt = t[1:-1]
    assert np.allclose((profile.distance(tt + h) - profile.distance(tt - h)) / (2 * h),
                       profile.speed(tt), atol=1e-6)


@pytest.mark.parametrize(("call", "field"), [
    (lambda: SpeedProfile.constant(0.0), "speed=0.0"),
    (lambda: SpeedProfile.constant(200.0), "speed=200.0"),
    (lambda: SpeedProfile.ramp(10.0, 20.0, 0.0), "rate=0.0"),
    (lambda: SpeedProfile.ramp(-1.0, 20.0, 1.0), "initial_speed=-1.0"),
    (lambda: SpeedProfile.from_table([0, 100, 50], [10, 10, 10]), "distance[2]=50"),
    (lambda: SpeedProfile.from_table([5, 100], [10, 10]), "distance[0]=5"),
    (lambda: SpeedProfile.from_table([0, 100, 200], [10, 0, 0]), "two consecutive zeros"),
    (lambda: SpeedProfile.from_table([0, 100], [10, float("nan")]), "speed[1]=nan"),
])
def test_bad_profiles(call, field):
    with pytest.raises(RailregenInputError) as exc:
        call()
    assert field in str(exc.value)
