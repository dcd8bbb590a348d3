"""Unit tests of railregen.track.geometry: segments, derivatives, cant, presets."""

import math

import numpy as np
import pytest

from railregen.errors import RailregenInputError
from railregen.track import geometry as geo


def simple_track():
    return geo.TrackGeometry([geo.Straight(100), geo.Transition(200),
                              geo.Curve(300, radius=2000, cant=0.12, direction="right"),
                              geo.Transition(200), geo.Straight(100)])


def test_values_along_a_right_hand_curve():
    g = simple_track()
    assert g.length == 900
    s = np.array([50, 200, 300, 450, 700, 850])
    k = g.curvature(s)
    assert np.allclose(k, [0, -0.5 / 2000, -1 / 2000, -1 / 2000, -0.5 / 2000, 0])
    assert np.allclose(g.cant(s), [0, -0.06, -0.12, -0.12, -0.06, 0])
    assert np.allclose(g.curvature_rate(s), [0, -1 / 2000 / 200, 0, 0, 1 / 2000 / 200, 0])
    assert np.allclose(g.cant_rate(s), [0, -0.12 / 200, 0, 0, 0.12 / 200, 0])


def test_derivatives_match_finite_differences():
    g = simple_track()
    s = np.linspace(1, 899, 777)
    h = 1e-3
    assert np.allclose((g.curvature(s + h) - g.curvature(s - h)) / (2 * h),
                       g.curvature_rate(s), atol=1e-9)
    assert np.allclose((g.cant(s + h) - g.cant(s - h)) / (2 * h), g.cant_rate(s), atol=1e-6)
    assert np.allclose((g.heading(s + h) - g.heading(s - h)) / (2 * h), g.curvature(s),
                       atol=1e-9)


def test_heading_and_plan_of_an_arc():
    """Full circle (no transitions): heading 2π, back to the start point."""
    r = 500.0
    g = geo.TrackGeometry([geo.Curve(2 * math.pi * r, radius=r)])
    assert g.heading(g.length) == pytest.approx(2 * math.pi)
    s, x, y = g.plan_coordinates(spacing=0.5)
    assert abs(x[-1]) < 1e-3 and abs(y[-1]) < 1e-3
    assert np.max(y) == pytest.approx(2 * r, rel=1e-6)  # centre at +y for a left curve


def test_transition_between_two_curves():
    g = geo.TrackGeometry([geo.Curve(100, 1000, 0.1), geo.Transition(50),
                           geo.Curve(100, 2000, 0.05)])
    assert g.curvature(125.0) == pytest.approx(0.5 * (1e-3 + 5e-4))
    assert g.cant(125.0) == pytest.approx(0.075)


def test_equilibrium_cant_railway_form():
    """h_eq = 11.8·V²/R [mm, km/h] for G = 1.5 m."""
    v_kmh, r = 300.0, 6000.0
    h = geo.equilibrium_cant(v_kmh / 3.6, r) * 1e3
    assert h == pytest.approx(11.8 * v_kmh**2 / r, rel=2e-3)


def test_applied_cant_capped_and_floored():
    assert geo.applied_cant(350 / 3.6, 3000, 0.150, 0.180) == 0.180
    assert geo.applied_cant(100 / 3.6, 12000, 0.100) == 0.0
    assert geo.applied_cant(350 / 3.6, 7000, 0.150) == pytest.approx(
        geo.equilibrium_cant(350 / 3.6, 7000) - 0.150)


def test_preset_capped_when_design_speed_forced():
    t = geo.preset_track("c1", design_speed=350 / 3.6)
    assert t.cant_capped and t.applied_cant == 0.180
    assert t.cant_deficiency > 0.150
    assert t.lateral_acceleration == pytest.approx(9.81 * t.cant_deficiency / 1.5)


def test_preset_default_design_speeds():
    assert geo.preset_track("c1").design_speed * 3.6 == pytest.approx(289.7, abs=0.1)
    for name in ("c2", "c3", "c4", "c5", "c6"):
        assert geo.preset_track(name).design_speed == pytest.approx(350 / 3.6)


def test_preset_layout_and_direction():
    t = geo.preset_track("c4", direction="right")
    segs = t.geometry.segments
    assert [type(s).__name__ for s in segs] == [
        "Straight", "Transition", "Curve", "Transition", "Straight"]
    assert t.geometry.length == pytest.approx(5000)
    assert segs[1].length == 490 and segs[2].radius == 9000
    assert t.geometry.curvature(2500.0) < 0 and t.geometry.cant(2500.0) < 0
    s = geo.preset_track("straight")
    assert s.geometry.length == 5000 and s.lateral_acceleration == 0


def test_track_plane_acceleration_close_to_linearised():
    a_lin = geo.uncompensated_lateral_acceleration(80.0, 1 / 3000, 0.18)
    a_ex = geo.track_plane_lateral_acceleration(80.0, 1 / 3000, 0.18)
    assert a_ex == pytest.approx(a_lin, rel=0.03)
    assert geo.track_plane_lateral_acceleration(0.0, 0.0, 0.0) == 0


@pytest.mark.parametrize(("segments", "field"), [
    ([], "segments=[]"),
    ([geo.Straight(-1)], "segments[0].length=-1"),
    ([geo.Curve(100, radius=10)], "segments[0].radius=10"),
    ([geo.Curve(100, radius=1000, cant=0.5)], "segments[0].cant=0.5"),
    ([geo.Curve(100, radius=1000, direction="up")], "segments[0].direction='up'"),
    ([geo.Transition(10), geo.Transition(10)], "segments[1] follows another transition"),
    (["curve"], "segments[0]='curve'"),
])
def test_bad_segments(segments, field):
    with pytest.raises(RailregenInputError) as exc:
        geo.TrackGeometry(segments)
    assert field in str(exc.value)


def test_bad_preset_input():
    with pytest.raises(RailregenInputError, match="preset='c9'.*c1, c2"):
        geo.preset_track("c9")
    with pytest.raises(RailregenInputError, match="max_cant=0.5"):
        geo.preset_track("c1", max_cant=0.5)
    with pytest.raises(RailregenInputError, match="design_speed=-1"):
        geo.preset_track("c1", design_speed=-1.0)
    with pytest.raises(RailregenInputError, match="total_length=1000"):
        geo.preset_track("c2", total_length=1000.0)
