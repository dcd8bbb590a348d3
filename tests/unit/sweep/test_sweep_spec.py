"""Sweep spec: validation (one line naming the field, before any run), expansion, hashes."""

import pytest

from railregen.errors import RailregenInputError
from railregen.sweep.spec import config_hash, expand, grid, load_sweep, sweep_from_dict


def _err(data) -> str:
    with pytest.raises(RailregenInputError) as exc:
        expand(sweep_from_dict(data))
    msg = str(exc.value)
    assert "\n" not in msg
    return msg


@pytest.mark.parametrize(("data", "expected"), [
    ({"axes": {"speed_kmh": [300]}, "axis": {}}, "sweep.axis: unknown field"),
    ({"axes": {"solver.rtl": [1e-4]}}, "sweep.axes.solver.rtl: 'rtl' is not a field of solver"),
    ({"axes": {"speed": [300]}}, "sweep.axes.speed: 'speed' is not a field of scenario"),
    ({"axes": {"speed_kmh.x": [300]}}, "sweep.axes.speed_kmh.x: speed_kmh has no sub-fields"),
    ({"axes": {"speed_kmh": []}}, "sweep.axes.speed_kmh: empty"),
    ({"axes": {"speed_kmh": {"start": 200, "stop": 300}}}, "give exactly one of num or step"),
    ({"axes": {"speed_kmh": [200, 300], "track": ["fra-6"]}, "zip": [["speed_kmh", "track"]]},
     "sweep.zip[0]: zipped axes need equal lengths, got speed_kmh 2, track 1"),
    ({"axes": {"speed_kmh": [200], "track": ["fra-6"]}, "zip": [["speed_kmh", "load"]]},
     "sweep.zip[0]: 'load' is not an axis"),
    ({"axes": {"speed_kmh": [200]}, "combine": "cross"}, "sweep.combine = 'cross'"),
    ({"axes": {"speed_kmh": [200]}, "seed_axes": ["track"]}, "sweep.seed_axes: 'track'"),
    ({"base": {"speed_kmh": 900}, "axes": {"track": ["fra-6"]}}, "sweep.base.speed_kmh = 900"),
    ({"base": {"lenght": 100}, "axes": {"track": ["fra-6"]}}, "sweep.base.lenght: unknown field"),
    ({"axes": {"speed_kmh": [600, 700]}}, "no grid point is a valid scenario"),
])
def test_bad_spec_is_one_line_naming_the_field(data, expected):
    assert expected in _err(data)


def test_product_zip_and_ranges(short):
    spec = sweep_from_dict({"base": short, "axes": {
        "primary_damper": ["linear", "bilinear"],
        "speed_kmh": {"start": 200, "stop": 300, "step": 50},
        "track": ["china-hsr", "fra-6", "fra-5"]}, "zip": [["speed_kmh", "track"]]})
    g = grid(spec)
    assert len(g) == 6
    assert g[:3] == [{"primary_damper": "linear", "speed_kmh": v, "track": t}
                     for v, t in zip([200, 250, 300], ["china-hsr", "fra-6", "fra-5"],
                                     strict=True)]
    z = sweep_from_dict({"base": short, "combine": "zip", "axes": {
        "speed_kmh": {"start": 0.1, "stop": 0.3, "num": 3}, "solver.rtol": [1e-4, 1e-5, 1e-6]}})
    assert [p["speed_kmh"] for p in grid(z)] == [0.1, 0.2, 0.3]
    assert [p.scenario.solver.rtol for p in expand(z)] == [1e-4, 1e-5, 1e-6]


def test_invalid_point_is_recorded_not_raised(short):
    pts = expand(sweep_from_dict({"base": short, "axes": {
        "speed_kmh": [300, 600], "primary_damper": ["linear", "nosuch"]},
        "combine": "zip"}))
    assert pts[0].valid and not pts[1].valid
    assert pts[1].error.startswith("speed_kmh = 600")


def test_dotted_path_into_a_damper_preset():
    pts = expand(sweep_from_dict({"base": {"primary_damper": "psrd"},
                                  "axes": {"primary_damper.generator.load_resistance": [10, 20]}}))
    assert [p.scenario.primary_damper.generator.load_resistance for p in pts] == [10, 20]
    assert pts[0].scenario.primary_damper.name == "psrd"
    assert pts[0].run_hash != pts[1].run_hash


def test_config_hash_is_of_the_validated_config(short):
    a = expand(sweep_from_dict({"base": short, "axes": {"speed_kmh": [300]}}))[0]
    b = expand(sweep_from_dict({"base": {**short, "track": "china-hsr"},
                                "axes": {"speed_kmh": [300.0]}}))[0]
    assert a.run_hash == b.run_hash == config_hash(a.scenario)
    c = expand(sweep_from_dict({"base": {**short, "outputs": "full"},
                                "axes": {"speed_kmh": [300]}}))[0]
    assert c.run_hash != a.run_hash and len(a.run_hash) == 16


def test_example_sweep_is_valid():
    from pathlib import Path

    spec = load_sweep(Path(__file__).parents[3] / "examples" / "sweep_speed_track.yaml")
    pts = expand(spec)
    assert all(p.valid for p in pts)
    assert {p.scenario.primary_damper for p in pts} == {"linear", "psrd"}


def _load_err(tmp_path, text: str) -> str:
    path = tmp_path / "sweep.yaml"
    path.write_text(text)
    with pytest.raises(RailregenInputError) as exc:
        load_sweep(path)
    msg = str(exc.value)
    assert "\n" not in msg
    return msg


@pytest.mark.parametrize(("axes", "expected"), [
    # PyYAML (YAML 1.1) reads 2.0e2 as the string '2.0e2'
    ("speed_kmh: [200, 200.0, 2.0e2]", "sweep.axes.speed_kmh: duplicate values 200 at [0] and "
                                       "200.0 at [1]"),
    ("speed_kmh: [200, 2.0e2]", "sweep.axes.speed_kmh: duplicate values 200 at [0] and 200.0 "
                                "at [1]"),
    ("primary_damper: [linear, psrd, linear]", "sweep.axes.primary_damper: duplicate values "
                                               "'linear' at [0] and 'linear' at [2]"),
    ("speed_kmh: [200, .nan]", "sweep.axes.speed_kmh[1] = nan: not a value"),
    ("solver.rtol: [1.0e-4, nan]", "sweep.axes.solver.rtol[1] = nan: not a value"),
    ("speed_kmh: [200, fast]", "sweep.axes.speed_kmh[1] = 'fast': not a number (speed_kmh is "
                               "numeric)"),
])
def test_duplicate_nan_and_text_axis_values_are_spec_errors(tmp_path, axes, expected):
    # before: 2.0e2 ran as a point of its own, NaN and 'fast' became invalid points
    assert expected in _load_err(tmp_path, f"base: {{length: 100}}\naxes:\n  {axes}\n")


def test_duplicate_combination_in_a_zip_group(tmp_path):
    msg = _load_err(tmp_path, "axes:\n  speed_kmh: [300, 300, 300.0]\n  length: [100, 50, 100]\n"
                              "zip: [[speed_kmh, length]]\n")
    assert msg.startswith("sweep.axes (speed_kmh, length zipped): [0] and [2] are the same "
                          "combination")
    # a value may repeat on a zipped axis when the combinations differ
    spec = sweep_from_dict({"axes": {"speed_kmh": [300, 300], "length": [100, 50]},
                            "combine": "zip"})
    assert len(expand(spec)) == 2


def test_numeric_strings_on_numeric_axes_are_numbers(tmp_path):
    # YAML 1.1 reads 1e-4 and 2.0e2 as text; they are the numbers they spell (one identity,
    # one seed, one run with the spec that writes them as numbers)
    path = tmp_path / "sweep.yaml"
    path.write_text("base: {length: 100}\naxes:\n  solver.rtol: [1e-4, 1.0e-5]\n"
                    "  speed_kmh: [2.0e2, '250']\n  seed: ['7']\n")
    spec = load_sweep(path)
    assert spec.axes == {"solver.rtol": [1e-4, 1e-5], "speed_kmh": [200.0, 250.0], "seed": [7]}
    as_numbers = sweep_from_dict({"base": {"length": 100}, "axes": {
        "solver.rtol": [1e-4, 1e-5], "speed_kmh": [200, 250], "seed": [7]}})
    assert [(p.seed, p.run_hash) for p in expand(spec)] == \
        [(p.seed, p.run_hash) for p in expand(as_numbers)]
    text = sweep_from_dict({"base": {"length": 100}, "axes": {"track": ["fra-6", "fra-5"]}})
    assert text.axes["track"] == ["fra-6", "fra-5"]  # text fields keep their text
