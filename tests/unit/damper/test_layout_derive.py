"""The derived slots of the damper parameter vector (``railregen.damper.layout.derive``).

The compiled hot paths multiply by reciprocals that ``to_params`` stores beside the physical
fields (issue 12); these tests check each against the field it stands for, that ``derive``
follows a changed field, and that the laws evaluated through the derived slots equal the
plain-division forms of the same laws.
"""

import numpy as np
import pytest

from railregen.config.damper import load_damper, to_params
from railregen.damper import layout as L
from railregen.damper.hydraulics import gas_accumulator_state, spring_accumulator_state
from railregen.damper.regenerative import accumulator_pressure_stiffness, node_storage

PRESETS = ("psrd", "herd", "herd-secondary")


@pytest.mark.parametrize("name", PRESETS)
def test_reciprocals_equal_their_fields(name):
    p = to_params(load_damper(name))
    assert p.shape == (L.NP,)
    width = max(p[L.ACC_PRELOAD], 1e4) / p[L.ACC_STOP]
    assert p[L.ACC_WIDTH] == pytest.approx(width, rel=1e-15)
    assert p[L.INV_ACC_WIDTH] * width == pytest.approx(1.0, rel=1e-15)
    assert p[L.C_LINE] == pytest.approx(p[L.V_LINE] / p[L.BULK_LINE], rel=1e-15)
    for field, inverse in ((L.P_LEAK_SCALE, L.INV_P_LEAK_SCALE), (L.V_SEAL, L.INV_V_SEAL),
                           (L.INERTIA, L.INV_INERTIA), (L.INDUCTANCE, L.INV_INDUCTANCE),
                           (L.ACC_COMPLIANCE, L.INV_ACC_COMPLIANCE)):
        if p[field] == 0.0:
            assert p[inverse] == 0.0
        else:
            assert p[inverse] * p[field] == pytest.approx(1.0, rel=1e-15)


def test_derive_follows_a_changed_field_and_leaves_conventional_dampers_alone():
    p = to_params(load_damper("psrd"))
    p[L.INDUCTANCE] *= 4.0
    assert p[L.INV_INDUCTANCE] * p[L.INDUCTANCE] == pytest.approx(4.0)
    L.derive(p)
    assert p[L.INV_INDUCTANCE] * p[L.INDUCTANCE] == pytest.approx(1.0, rel=1e-15)
    q = to_params(load_damper("linear"))
    before = q.copy()
    assert np.array_equal(L.derive(q), before)


@pytest.mark.parametrize("name", ("psrd", "herd"))
def test_accumulator_through_the_derived_slots_equals_the_dividing_law(name):
    # accumulator_pressure_stiffness (reciprocals from the vector) against the state law, which
    # divides by the width and compliance itself, and its slope against a central difference,
    # over the empty stop, the blend and the law
    p = to_params(load_damper(name))
    width = p[L.ACC_WIDTH]
    for vol in np.concatenate([np.linspace(-30.0, 30.0, 61) * width,
                               np.linspace(0.05, 0.9, 18) * p[L.ACC_CAPACITY]]):
        pr, k = accumulator_pressure_stiffness(p, vol)
        if int(p[L.ACC_KIND]) == L.ACC_GAS:
            ref, _ = gas_accumulator_state(vol, p[L.ACC_CAPACITY], p[L.ACC_PRELOAD],
                                           p[L.ACC_EXPONENT], p[L.P_ATM], p[L.ACC_STOP])
        else:
            ref, _ = spring_accumulator_state(vol, p[L.ACC_CAPACITY], p[L.ACC_PRELOAD],
                                              p[L.ACC_COMPLIANCE], p[L.ACC_STOP])
        assert pr == pytest.approx(ref, rel=1e-12, abs=1e-9)
        dv = 1e-4 * width
        fd = (accumulator_pressure_stiffness(p, vol + dv)[0]
              - accumulator_pressure_stiffness(p, vol - dv)[0]) / (2 * dv)
        assert k == pytest.approx(fd, rel=1e-5, abs=1e-3 * p[L.ACC_PRELOAD] / width)
    w, dw, pl, k = node_storage(p, 0.3 * p[L.ACC_CAPACITY])
    assert w == pytest.approx(0.3 * p[L.ACC_CAPACITY] + p[L.V_LINE] / p[L.BULK_LINE] * pl,
                              rel=1e-14)
