"""Unit tests of railregen.track.config: pydantic models and their build()."""

import numpy as np
import pytest

from railregen.errors import RailregenInputError
from railregen.track.config import TrackConfig, parse_track_config
from railregen.track.speed import SpeedProfile

BASE = {
    "length": 800.0,
    "irregularity": {"kind": "spectrum", "spectrum": "german-low", "seed": 4, "spacing": 0.2},
    "geometry": {"preset": "c2"},
    "speed": {"kind": "seed002"},
}


def test_round_trip_and_build():
    cfg = parse_track_config(BASE)
    again = TrackConfig.model_validate_json(cfg.model_dump_json())
    assert again == cfg
    irr = cfg.irregularity.build(cfg.length)
    assert irr.spacing == 0.2 and irr.n_samples == 4001
    assert cfg.geometry.build().length == pytest.approx(5000)
    p = cfg.speed.build()
    assert isinstance(p, SpeedProfile) and p.final_speed == pytest.approx(350 / 3.6)


def test_segments_and_speed_kinds():
    data = {**BASE, "geometry": {"segments": [
        {"kind": "straight", "length": 100}, {"kind": "transition", "length": 50},
        {"kind": "curve", "length": 200, "radius": 1500, "cant": 0.1, "direction": "right"},
        {"kind": "transition", "length": 50}]},
        "speed": {"kind": "table", "distance": [0, 500], "speed": [20, 40]}}
    cfg = parse_track_config(data)
    g = cfg.geometry.build()
    assert g.curvature(250.0) == pytest.approx(-1 / 1500)
    for spec in ({"kind": "constant", "speed": 50}, {"kind": "ramp", "initial_speed": 0,
                                                     "final_speed": 50, "rate": 0.5}):
        assert parse_track_config({**BASE, "speed": spec}).speed.build().final_speed == 50


def test_measured_config(tmp_path):
    x = np.arange(0, 100, 0.1)
    p = tmp_path / "m.csv"
    np.savetxt(p, np.column_stack([x, np.sin(x)]), delimiter=",",
               header="distance_m,left_vertical_mm", comments="")
    cfg = parse_track_config({**BASE, "irregularity": {"kind": "measured", "path": str(p)}})
    irr = cfg.irregularity.build(50.0)
    assert irr.end == pytest.approx(50.0)
    assert np.allclose(irr.left_vertical, 1e-3 * np.sin(irr.distance), atol=1e-6)


@pytest.mark.parametrize(("patch", "field"), [
    ({"length": -1.0}, "track.length=-1.0"),
    ({"irregularity": {"kind": "spectrum", "spectrum": "fra-0"}},
     "track.irregularity.spectrum.spectrum='fra-0'"),
    ({"irregularity": {"kind": "spectrum", "spectrum": "fra-1", "wavelength_min": 9,
                       "wavelength_max": 3}}, "wavelength_min=9"),
    ({"irregularity": {"kind": "spectrum", "spectrum": "fra-1", "spacing": 1.0}},
     "track.irregularity.spectrum.spacing=1.0"),
    ({"geometry": {"preset": "c1", "segments": []}}, "exactly one of 'preset' or 'segments'"),
    ({"speed": {"kind": "constant", "speed": 500}}, "track.speed.constant.speed=500"),
    ({"colour": "red"}, "track.colour='red'"),
])
def test_bad_config(patch, field):
    with pytest.raises(RailregenInputError) as exc:
        parse_track_config({**BASE, **patch})
    assert field in str(exc.value) and "\n" not in str(exc.value)
