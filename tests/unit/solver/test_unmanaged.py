"""Uncounted array views (railregen.solver.unmanaged): same memory, same values, nested tuples,
and the owner kept alive by ``keep_alive`` — without it numba frees the owner after its last
named use and the next allocation takes its memory (shown below: the view then reads the new
array's values), so this test fails if ``keep_alive`` stops pinning its argument."""

import numpy as np
from numba import njit

from railregen.solver.unmanaged import keep_alive, unmanaged


@njit
def _write_through(a):
    v = unmanaged(a)
    v[0] = 5.0
    return v.sum()


@njit
def _nested(args):
    (x, (y, k), z) = unmanaged(args)
    y[1] = x[0] + z[0] + k
    return y[1]


@njit
def _fill_then_allocate(view, n):
    # ones through the uncounted view, then fresh arrays that would take the owner's memory,
    # were the owner freed; the view's sum afterwards
    for i in range(n):
        view[i] = 1.0
    for _ in range(50):
        other = np.full(n, 7.0)
        other[0] = 7.0
    return view.sum()


@njit
def _owner_pinned(n):
    own = np.zeros(n)
    total = _fill_then_allocate(unmanaged(own), n)
    keep_alive(own)
    return total


@njit
def _owner_released(n):
    own = np.zeros(n)
    return _fill_then_allocate(unmanaged(own), n)


def test_view_shares_the_memory():
    a = np.arange(4.0)
    assert _write_through(a) == 5.0 + 1.0 + 2.0 + 3.0
    assert a[0] == 5.0


def test_nested_tuples_and_scalars_pass_through():
    y = np.zeros(3)
    assert _nested((np.array([1.0]), (y, 2), np.array([4.0]))) == 7.0
    assert y[1] == 7.0


def test_keep_alive_pins_the_owner():
    assert _owner_pinned(1000) == 1000.0
    # the hazard it guards against (where the allocator reuses the block, as glibc's does):
    # not asserted, the reuse is the allocator's choice
    _owner_released(1000)
