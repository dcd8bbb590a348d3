"""Presets, provenance and validation of damper configurations."""

import math

import pytest
import yaml

from railregen.config.damper import (
    PRESETS,
    RegenerativeDamper,
    damper_from_dict,
    load_damper,
    preset_yaml,
    quasi_static_damping,
)
from railregen.errors import RailregenInputError


def _leaves(d, prefix=""):
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            yield from _leaves(v, key + ".")
        else:
            yield key


@pytest.mark.parametrize("name", PRESETS)
def test_every_preset_value_has_provenance(name):
    data = yaml.safe_load(preset_yaml(name))
    prov = data.pop("provenance")
    for field in ("type", "name", "description"):
        data.pop(field)
    missing = [k for k in _leaves(data) if k not in prov]
    assert not missing, f"{name}: no provenance for {missing}"
    unknown = [k for k in prov if k not in set(_leaves(data))]
    assert not unknown, f"{name}: provenance for unknown fields {unknown}"


def test_herd_values_are_seed002_table2_with_unit_fixes():
    d = load_damper("herd")
    assert isinstance(d, RegenerativeDamper)
    assert d.cylinder.piston_area == 0.005 and d.cylinder.rod_side_area == 0.0041
    assert d.motor.displacement == pytest.approx(30e-6)  # "30 m3/rev" is 30 cm3/rev
    assert d.generator.internal_resistance == d.generator.load_resistance == 20.0
    sd = load_damper("herd-secondary")
    assert sd.accumulator.kind == "none" and sd.motor.displacement == pytest.approx(18e-6)


def test_quasi_static_damping_eq12_with_area_squared():
    # seed 002 eq. 12 corrected: c = 4 pi^2 eta_V K_T K_E A^2 / (D^2 eta_M (R_in + R_B))
    c_comp, c_ext = quasi_static_damping(load_damper("herd"))
    expected = 4 * math.pi**2 * 0.95 * 0.93 * 0.93 * 0.005**2 / ((30e-6) ** 2 * 0.95 * 40)
    assert c_comp == pytest.approx(expected, rel=1e-12)
    assert c_comp == pytest.approx(23.71e3, rel=1e-3)  # close to the 19.6 kN s/m it replaces
    assert c_ext / c_comp == pytest.approx((0.0041 / 0.005) ** 2)


def _herd_dict():
    return load_damper("herd").model_dump()


@pytest.mark.parametrize(
    ("path", "value", "needle"),
    [
        (("cylinder", "piston_area"), -0.001, "cylinder.piston_area = -0.001"),
        (("generator", "load_resistance"), 0.0, "generator.load_resistance = 0.0"),
        (("motor", "volumetric_efficiency"), 1.2, "motor.volumetric_efficiency = 1.2"),
        (("cylinder", "rod_side_area"), 0.006, "cylinder"),
    ],
)
def test_bad_values_name_the_field_and_range(path, value, needle):
    d = _herd_dict()
    d[path[0]][path[1]] = value
    with pytest.raises(RailregenInputError) as err:
        damper_from_dict(d)
    msg = str(err.value)
    assert needle in msg and "\n" not in msg
    if path[1] != "rod_side_area":
        assert "allowed range" in msg


def test_unknown_key_is_rejected_with_allowed_fields():
    d = _herd_dict()
    d["motor"]["displacment"] = 1e-5
    with pytest.raises(RailregenInputError, match=r"motor\.displacment: unknown field"):
        damper_from_dict(d)


def test_kt_below_ke_is_rejected():
    d = _herd_dict()
    d["generator"]["torque_constant"] = 0.5
    with pytest.raises(RailregenInputError, match="create energy"):
        damper_from_dict(d)


def test_unknown_preset_lists_valid_names():
    with pytest.raises(RailregenInputError, match="herd-secondary"):
        load_damper("herd2")
