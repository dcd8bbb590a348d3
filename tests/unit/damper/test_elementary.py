"""The damper kernels' own tanh, cube root and softplus series against the C library.

The library's ``math.tanh``, ``np.cbrt`` and ``math.log1p`` are correctly rounded or within an ulp
on the platforms numpy supports; the kernels' versions (railregen.damper.elementary,
hydraulics.softplus) must agree within a few ulps over the whole range the models use and at the
edges of their branches, and keep the library's special values.
"""

import math

import numpy as np
import pytest
from numba import njit

from railregen.damper.elementary import (
    CBRT_FAST_RTOL,
    TANH_LIBRARY_BELOW,
    TANH_SATURATION,
    cbrt,
    cbrt_fast,
    tanh,
)
from railregen.damper.hydraulics import _SOFTPLUS_SERIES, softplus

ULP_BOUND = 4 * np.finfo(float).eps  # a few ulps, relative


@njit
def _max_rel_cube_root(cube_root, xs):
    # the largest relative deviation of a compiled cube root from the library's
    worst = 0.0
    for x in xs:
        r = np.cbrt(x)
        worst = max(worst, abs(cube_root(x) - r) / abs(r))
    return worst


@njit
def _max_rel_tanh(xs):
    worst = 0.0
    for x in xs:
        r = math.tanh(x)
        if r != 0.0:
            worst = max(worst, abs(tanh(x) - r) / abs(r))
    return worst


def test_cbrt_agrees_with_the_library_over_the_double_range():
    rng = np.random.default_rng(12)
    xs = np.exp(rng.uniform(math.log(1e-300), math.log(1e307), 400_000))
    edges = np.array([1e-290, 1.0000001e-290, 0.99e300, 1e300, 1.01e300, 1.0, 8.0, 27.0,
                      1 - 1e-16, 1 + 2e-16])
    assert _max_rel_cube_root(cbrt, np.concatenate([xs, edges])) < ULP_BOUND
    assert cbrt(8.0) == 2.0 and cbrt(27.0) == 3.0 and cbrt(1e-300) == np.cbrt(1e-300)


def test_cbrt_fast_is_within_its_stated_accuracy_and_two_steps_are_needed():
    # two Halley steps from Kahan's start: each step cubes the relative error (~3 % -> ~3e-5
    # -> ~3e-14), so the bound holds and is not loose by orders (one step would give ~1e-5)
    rng = np.random.default_rng(14)
    xs = np.concatenate([np.exp(rng.uniform(math.log(1e-290), math.log(1e300), 400_000)),
                         rng.uniform(0.5, 8.0, 400_000)])
    worst = _max_rel_cube_root(cbrt_fast, xs)
    assert worst < CBRT_FAST_RTOL
    assert worst > ULP_BOUND  # it is the two-step variant, not the full cbrt
    assert cbrt_fast(0.0) == 0.0 and math.isnan(cbrt_fast(math.nan))


def test_cbrt_keeps_the_library_special_values():
    assert cbrt(0.0) == 0.0
    assert cbrt(-8.0) == -2.0
    assert cbrt(math.inf) == math.inf
    assert math.isnan(cbrt(math.nan))
    assert cbrt(5e-324) == pytest.approx(np.cbrt(5e-324), rel=ULP_BOUND)  # subnormal


def test_tanh_agrees_with_the_library_and_saturates_exactly():
    rng = np.random.default_rng(13)
    xs = np.concatenate([rng.uniform(-25.0, 25.0, 400_000), rng.uniform(-1.0, 1.0, 100_000),
                         np.array([TANH_LIBRARY_BELOW, np.nextafter(TANH_LIBRARY_BELOW, 0.0),
                                   -TANH_LIBRARY_BELOW, TANH_SATURATION, -TANH_SATURATION,
                                   np.nextafter(TANH_SATURATION, 0.0), 1e-300, -1e-12])])
    assert _max_rel_tanh(xs) < ULP_BOUND
    # beyond the saturation the library rounds to ±1 too: the switch is invisible
    assert math.tanh(TANH_SATURATION) == 1.0
    assert tanh(19.2) == 1.0 and tanh(-1e300) == -1.0 and tanh(math.inf) == 1.0
    assert tanh(0.0) == 0.0 and math.isnan(tanh(math.nan))


@pytest.mark.parametrize("r", [-45.0, -40.0, -30.0, -10.0, -9.21, -9.19, -3.0, -1e-3, 0.0, 0.5,
                               9.19, 9.21, 15.0, 39.9, 40.1])
def test_softplus_equals_the_log1p_form(r):
    """``width·ln(1 + e^r)`` and ``e^r/(1 + e^r)`` in the library's log1p/exp, evaluated with
    extended care: for r > 0 as ``y + width·log1p(e^{-r})`` (the identity the kernel uses too,
    checked here against the direct form where that does not overflow)."""
    width = 3.7e-9
    y = r * width
    r = y * (1.0 / width)  # the ratio the function sees, rounded (it multiplies by 1/width)
    s, ds = softplus(y, width)
    if r > 0:
        ref = y + width * math.log1p(math.exp(-r))
        assert abs(width * math.log1p(math.exp(r)) - ref) <= 8 * np.finfo(float).eps * ref
    else:
        ref = width * math.log1p(math.exp(r))
    ref_ds = 1.0 / (1.0 + math.exp(-r))
    assert abs(s - ref) <= ULP_BOUND * ref
    assert abs(ds - ref_ds) <= ULP_BOUND * ref_ds
    assert _SOFTPLUS_SERIES == pytest.approx(9.2)
