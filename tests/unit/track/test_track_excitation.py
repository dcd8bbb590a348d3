"""Unit tests of railregen.track.excitation: per-wheel signals on a fixed time grid."""

import numpy as np
import pytest

from railregen.errors import RailregenInputError
from railregen.track import geometry as geo
from railregen.track.excitation import wheel_excitation
from railregen.track.irregularity import RAIL_SIGNALS, RailIrregularity, synthesise_irregularity
from railregen.track.speed import SpeedProfile

OFFSETS = [10.0, 7.5, -7.5, -10.0]  # CRH380A-like: ±8.75 m pivots, 2.5 m wheelbase


def sine_track(length=2000.0, dx=0.1, wavelength=25.0, amp=1e-3):
    x = np.arange(0, length + dx / 2, dx)
    z = amp * np.sin(2 * np.pi * x / wavelength)
    return RailIrregularity(spacing=dx, left_vertical=z, right_vertical=-z,
                            left_lateral=0.5 * z, right_lateral=0 * z)


def test_shapes_and_time_grid():
    irr = synthesise_irregularity("china-hsr", 1000.0, 0.1, seed=1)
    e = wheel_excitation(irr, SpeedProfile.constant(50.0), OFFSETS, 200.0)
    n_t = e.time.size
    assert np.allclose(np.diff(e.time), 1 / 200.0)
    assert e.distance.shape == (4, n_t)
    for kind in ("displacement", "velocity", "acceleration"):
        d = getattr(e, kind)
        assert set(d) == set(RAIL_SIGNALS)
        assert all(v.shape == (4, n_t) for v in d.values())
        assert e.stacked(kind).shape == (4, 4, n_t)
    # default window: rear wheel starts on the first sample, lead wheel ends on the last
    assert e.distance[3, 0] == pytest.approx(0.0)
    assert e.distance[0, -1] <= irr.end + 1e-9
    assert irr.end - e.distance[0, -1] < 50.0 / 200.0 + 1e-9


def test_rear_wheels_see_the_same_track_later():
    irr = synthesise_irregularity("fra-5", 1000.0, 0.1, seed=7)
    v = 80.0
    fs = 400.0  # 20 m between the wheels at 80 m/s → 0.25 s = 100 samples
    e = wheel_excitation(irr, SpeedProfile.constant(v), [10.0, -10.0], fs)
    lag = int(round(20.0 / v * fs))
    for name in RAIL_SIGNALS:
        lead, rear = e.displacement[name]
        assert np.allclose(rear[lag:], lead[:-lag], atol=1e-12)


def test_values_and_derivatives_of_a_sine_at_constant_speed():
    irr = sine_track()
    v, lam, amp = 40.0, 25.0, 1e-3
    e = wheel_excitation(irr, SpeedProfile.constant(v), [0.0], 1000.0, duration=10.0)
    x = e.distance[0]
    w = 2 * np.pi / lam
    assert np.allclose(e.displacement["left_vertical"][0], amp * np.sin(w * x), atol=1e-8)
    assert np.allclose(e.velocity["left_vertical"][0], amp * w * v * np.cos(w * x),
                       rtol=0, atol=1e-3 * amp * w * v)
    assert np.allclose(e.acceleration["right_vertical"][0], amp * (w * v) ** 2 * np.sin(w * x),
                       rtol=0, atol=5e-3 * amp * (w * v) ** 2)


def test_time_derivative_under_acceleration():
    """dη/dt and d²η/dt² against finite differences of η(t) on a ramp."""
    irr = sine_track(length=3000.0)
    e = wheel_excitation(irr, SpeedProfile.ramp(10.0, 60.0, 1.0), [0.0], 2000.0, duration=40.0)
    eta = e.displacement["left_lateral"][0]
    dt = 1 / 2000.0
    fd1 = np.gradient(eta, dt)
    fd2 = np.gradient(fd1, dt)
    inner = slice(5, -5)
    scale1 = np.max(np.abs(e.velocity["left_lateral"][0]))
    scale2 = np.max(np.abs(e.acceleration["left_lateral"][0]))
    assert np.max(np.abs(fd1 - e.velocity["left_lateral"][0])[inner]) < 1e-3 * scale1
    assert np.max(np.abs(fd2 - e.acceleration["left_lateral"][0])[inner]) < 2e-2 * scale2


def test_geometry_at_the_wheels():
    g = geo.preset_track("c3").geometry
    irr = synthesise_irregularity("china-hsr", 5000.0, 0.25, seed=2)
    v = 350 / 3.6
    e = wheel_excitation(irr, SpeedProfile.constant(v), OFFSETS, 100.0, geometry=g)
    k = e.geometry["curvature"]
    assert np.allclose(k, g.curvature(e.distance))
    assert np.allclose(e.geometry["cant_rate"], g.cant_rate(e.distance) * v)
    assert k.max() == pytest.approx(1 / 8000)
    # rear wheel enters the transition later than the lead wheel
    first = [np.flatnonzero(k[i] > 0)[0] for i in range(4)]
    assert first == sorted(first)


@pytest.mark.parametrize(("kwargs", "field"), [
    ({"wheel_offsets": []}, "wheel_offsets"),
    ({"sample_rate": 0.0}, "sample_rate=0.0"),
    ({"duration": 1e4}, "duration=10000.0"),
    ({"start_distance": -50.0}, "start_distance=-50"),
])
def test_bad_excitation_input(kwargs, field):
    irr = sine_track(length=200.0)
    args = {"wheel_offsets": OFFSETS, "sample_rate": 100.0, **kwargs}
    with pytest.raises(RailregenInputError, match=field.replace("[", r"\[")):
        wheel_excitation(irr, SpeedProfile.constant(30.0), **args)


def test_track_shorter_than_vehicle():
    irr = sine_track(length=15.0)
    with pytest.raises(RailregenInputError, match="shorter than the wheel span"):
        wheel_excitation(irr, SpeedProfile.constant(30.0), OFFSETS, 100.0)


def test_stopping_train_needs_duration():
    irr = sine_track(length=1000.0)
    with pytest.raises(RailregenInputError, match="duration=None"):
        wheel_excitation(irr, SpeedProfile.ramp(20.0, 0.0, 1.0), [0.0], 100.0)
    e = wheel_excitation(irr, SpeedProfile.ramp(20.0, 0.0, 1.0), [0.0], 100.0, duration=25.0)
    assert e.vehicle_speed[-1] == 0 and np.all(e.velocity["left_vertical"][0, -400:] == 0)
