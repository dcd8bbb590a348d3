"""Coloured finite-difference Jacobians: pattern, colour count and values against closed forms.

The test system is a chain of N masses on nearest-neighbour springs with a cubic damper at each
mass: ``ẋ = v``, ``m·v̇_j = k(x_{j−1} − 2x_j + x_{j+1}) − c·v_j³``. Its Jacobian is known in
closed form: row ``N + j`` holds columns ``x_{j−1}, x_j, x_{j+1}, v_j``, so at least 4 colours are
needed (those four columns share a row) and the CPR colouring of the band needs no more than 5.
"""

import numpy as np
from numba import njit

from railregen.solver.colouring import (
    coloured_jacobian,
    colouring_arrays,
    greedy_colouring,
    sparsity_pattern,
)
from railregen.solver.integrators import integrate_jac

N = 40
MASS, K, C = 2.0, 1.0e4, 30.0


@njit(cache=True)
def chain_eval(t, z, args, dz, y):
    p = args[0]
    n = z.shape[0] // 2
    for j in range(n):
        dz[j] = z[n + j]
        left = z[j - 1] if j > 0 else 0.0
        right = z[j + 1] if j < n - 1 else 0.0
        f = p[1] * (left - 2.0 * z[j] + right) - p[2] * z[n + j] ** 3
        if j == 0:
            f += p[1] * 1e-3 * np.sin(20.0 * t)   # a forced end, so that the chain moves
        dz[n + j] = f / p[0]
    y[0] = 0.0


@njit
def chain_jacobian(sys_eval, t, z, args, f0, atol, jac, ytmp, stats):
    coloured_jacobian(sys_eval, t, z, args, f0, atol, jac, ytmp, stats, args[1])


def analytic(z):
    n = z.size // 2
    j = np.zeros((2 * n, 2 * n))
    j[:n, n:] = np.eye(n)
    for i in range(n):
        j[n + i, i] = -2 * K / MASS
        if i > 0:
            j[n + i, i - 1] = K / MASS
        if i < n - 1:
            j[n + i, i + 1] = K / MASS
        j[n + i, n + i] = -3 * C * z[n + i] ** 2 / MASS
    return j


def test_pattern_colours_and_values_match_the_closed_form():
    rng = np.random.default_rng(3)
    z = rng.normal(0, 1e-3, 2 * N)
    z[N:] = rng.normal(0, 0.1, N)
    args = (np.array([MASS, K, C]),)
    scale = np.full(2 * N, 1e-2)
    pattern = sparsity_pattern(chain_eval, args, z, 1, scale)
    exact = analytic(z) != 0
    np.testing.assert_array_equal(pattern, exact | np.eye(2 * N, dtype=bool))
    colour = greedy_colouring(pattern)
    for c in range(colour.max() + 1):    # no two columns of a colour share a row
        assert pattern[:, colour == c].sum(axis=1).max() == 1
    assert 4 <= colour.max() + 1 <= 5           # against 2N = 80 dense columns
    cols = colouring_arrays(pattern, colour)
    f0 = np.empty(2 * N)
    y = np.empty(1)
    chain_eval(0.1, z, args, f0, y)
    jac = np.empty((2 * N, 2 * N))
    stats = np.zeros(6, dtype=np.int64)
    atol = np.full(2 * N, 1e-9)
    coloured_jacobian(chain_eval, 0.1, z, args, f0, atol, jac, y, stats, cols)
    assert stats[2] == colour.max() + 1
    ref = analytic(z)
    np.testing.assert_allclose(jac, ref, rtol=2e-5, atol=1e-3 * np.abs(ref).max() * 1e-3)


def test_integration_with_the_coloured_jacobian_matches_the_dense_one():
    z0 = np.zeros(2 * N)
    base = (np.array([MASS, K, C]),)
    pattern = sparsity_pattern(chain_eval, base, z0 + 1e-3, 1, np.full(2 * N, 1e-2))
    args = (base[0], colouring_arrays(pattern))
    t_out = np.linspace(0.0, 0.5, 51)
    atol = np.full(2 * N, 1e-10)
    out = {}
    for name, jac in (("coloured", chain_jacobian), ("dense", None)):
        if jac is None:
            from railregen.solver.integrators import _jacobian as jac
        Z, _, _, st = integrate_jac(chain_eval, jac, args, z0, t_out, 1, 0, 0, 1e-6, atol,
                                    5e-3, 0, 1_000_000)
        assert st[5] == 0
        out[name] = (Z, st)
    zc, sc = out["coloured"]
    zd, sd = out["dense"]
    # the same solution (Newton converges to it with either matrix) ...
    np.testing.assert_allclose(zc, zd, atol=1e-6 * np.abs(zd).max())
    # ... for far fewer right-hand-side calls: each Jacobian costs one call per colour (at
    # most 5) instead of one per column (80); the other calls (stages, Newton) are alike
    n_colours = int(greedy_colouring(pattern).max()) + 1
    other_c = sc[2] - sc[3] * n_colours
    other_d = sd[2] - sd[3] * 2 * N
    assert abs(other_c - other_d) <= 0.1 * other_d, (sc, sd)
    assert sd[2] - sc[2] >= 0.9 * sd[3] * (2 * N - n_colours), (sc, sd)
