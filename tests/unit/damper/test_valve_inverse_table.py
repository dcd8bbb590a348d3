"""The tabulated check-valve inverse (``hydraulics.check_valve_inverse_slope_tabulated``).

One table of the unit valve serves every valve (``y = a·Y(Q/(C_cv·√a))``, ``a`` the transition
pressure). Checked against the forward valve law (an independent evaluation: the flow it passes
at the tabulated drop), against the closed-form inverse, at the table's edges and beyond them
(the closed form takes over), and for the presets' valves.
"""

import math

import numpy as np
import pytest
from numba import njit

from railregen.config.damper import load_damper, to_params
from railregen.damper import layout as L
from railregen.damper.hydraulics import (
    _INV_SIGMA_HI,
    _INV_SIGMA_LO,
    check_valve_flow,
    check_valve_flow_slope,
    check_valve_inverse_slope,
    check_valve_inverse_slope_tabulated,
    unit_valve_inverse_tabulated,
)

Y_RTOL = 4e-10   # the stated accuracy of the drop beyond cracking
# the flow's error is the drop's times the law's elasticity: at most 3/2 (the opening's cubic
# start, Q ∝ y^{3/2}); 1/2 on the square root
Q_RTOL = 1.5 * Y_RTOL
SLOPE_RTOL = 1e-7


@njit
def _worst_against_the_forward_law(sigmas):
    # unit valve (C = 1, a = 1, no cracking, no leakage): the flow at the tabulated drop
    # must be σ
    worst = 0.0
    for s in sigmas:
        y, _ = unit_valve_inverse_tabulated(s)
        worst = max(worst, abs(check_valve_flow(y, 1.0, 0.0, 1.0, 0.0) - s) / s)
    return worst


def test_the_table_passes_the_flow_it_was_asked_for():
    rng = np.random.default_rng(21)
    sig = np.exp(rng.uniform(math.log(_INV_SIGMA_LO), math.log(_INV_SIGMA_HI), 300_000))
    sig = sig[sig < _INV_SIGMA_HI]
    assert _worst_against_the_forward_law(sig) < Q_RTOL


def test_the_table_equals_the_closed_form_and_its_slope():
    rng = np.random.default_rng(22)
    sig = np.exp(rng.uniform(math.log(_INV_SIGMA_LO), math.log(_INV_SIGMA_HI), 20_000))
    sig = np.concatenate([sig[sig < _INV_SIGMA_HI], [_INV_SIGMA_LO, 1.0, 1.0 + 1e-12,
                                                     np.nextafter(_INV_SIGMA_HI, 0.0)]])
    for s in sig:
        y, dy = unit_valve_inverse_tabulated(s)
        y_ref, g_ref = check_valve_inverse_slope(s, 1.0, 0.0, 1.0)
        assert y == pytest.approx(y_ref, rel=Y_RTOL)
        # dQ/dΔP = 1/(dΔP/dσ) for the unit valve
        assert 1.0 / dy == pytest.approx(g_ref, rel=SLOPE_RTOL)


@pytest.mark.parametrize("name", ("psrd", "herd", "herd-secondary"))
def test_presets_valves_from_the_table_and_beyond_it(name):
    p = to_params(load_damper(name))
    c, crack, ptr = p[L.CV_COEFF], p[L.CV_CRACK], p[L.CV_PTRANS]
    spf = p[L.CV_SIGMA_PER_FLOW]
    assert spf == pytest.approx(1.0 / (c * math.sqrt(ptr)), rel=1e-15)
    # flows from far below the table (a closed valve's leakage level) to far above it
    flows = np.geomspace(1e-3 * _INV_SIGMA_LO / spf, 1e3 * _INV_SIGMA_HI / spf, 2_001)
    used = 0
    for q in flows:
        dp, g = check_valve_inverse_slope_tabulated(q, c, crack, ptr, spf)
        dp_ref, g_ref = check_valve_inverse_slope(q, c, crack, ptr)
        assert dp - crack == pytest.approx(dp_ref - crack, rel=Y_RTOL)
        assert g == pytest.approx(g_ref, rel=SLOPE_RTOL)
        # and the valve law at that drop passes the flow (leakage 0)
        assert check_valve_flow(dp, c, crack, ptr, 0.0) == pytest.approx(q, rel=Q_RTOL)
        assert g == pytest.approx(check_valve_flow_slope(dp, c, crack, ptr, 0.0),
                                  rel=SLOPE_RTOL)
        used += _INV_SIGMA_LO <= q * spf < _INV_SIGMA_HI
    assert 0 < used < flows.size  # both the table and the closed form were exercised
