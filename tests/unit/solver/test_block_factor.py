"""Block-elimination solve of the iteration matrix against a dense LAPACK solve."""

import numpy as np
import pytest

from railregen.solver.integrators import _factor, _solve, new_factors


def _block_matrix(rng, n_head, sizes, hd):
    n = n_head + sum(sizes)
    jac = np.zeros((n, n))
    jac[:n_head, :n_head] = rng.normal(size=(n_head, n_head))
    o = n_head
    for m in sizes:
        jac[o:o + m, o:o + m] = rng.normal(size=(m, m)) * 1e4  # stiff internal states
        jac[o:o + m, :n_head] = rng.normal(size=(m, n_head))
        rows = rng.choice(n_head, size=min(4, n_head), replace=False)  # sparse force coupling
        jac[np.ix_(rows, range(o, o + m))] = rng.normal(size=(rows.size, m))
        o += m
    return np.eye(n) - hd * jac


@pytest.mark.parametrize("sizes", [[], [0, 0, 3], [4] * 8, [1, 6, 0, 2]])
def test_block_solve_equals_dense_solve(sizes):
    rng = np.random.default_rng(3)
    n_head = 34
    mat = _block_matrix(rng, n_head, sizes, 1e-4)
    off = np.array(n_head + np.concatenate([[0], np.cumsum(sizes)[:-1]]) if sizes else [],
                   dtype=np.int64)
    size = np.array(sizes, dtype=np.int64)
    work = new_factors(mat.shape[0], n_head, off, size)
    _factor(mat, n_head, off, size, *work)
    fac = (n_head, off, size, *work)
    r = rng.normal(size=mat.shape[0])
    x = _solve(fac, r)
    np.testing.assert_allclose(x, np.linalg.solve(mat, r), rtol=1e-9, atol=1e-12)
