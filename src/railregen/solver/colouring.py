"""Coloured finite-difference Jacobians for sparse right-hand sides.

A column of ``∂f/∂z`` by forward differences costs one right-hand-side call. Columns whose
non-zero rows do not overlap can be perturbed together and still be told apart: one call per
*colour* (Curtis, Powell & Reid, "On the estimation of sparse Jacobian matrices", J. Inst. Maths
Applics 13, 1974). A vehicle is sparse in this sense: a wheelset's states act on its own rows,
its bogie's and its primary dampers', so wheelsets of different bogies share colours.

:func:`sparsity_pattern` finds the structure by probing (a column's rows are those whose value
changes at all when the state moves), :func:`greedy_colouring` groups the columns (the CPR
greedy order), :func:`colouring_arrays` packs both for :func:`coloured_jacobian`, the compiled
Jacobian with the signature the implicit integrators take.
"""

from __future__ import annotations

import numpy as np
from numba import njit


def sparsity_pattern(sys_eval, args, z, ny: int, scale, t: float = 0.0, probes: int = 3,
                     seed: int = 0, skip=()) -> np.ndarray:
    """Structural non-zeros of ``∂f/∂z`` (boolean ``n × n``), found by probing.

    At ``z`` and at ``probes − 1`` states moved randomly by about ``scale`` (per state), each
    column ``j`` is perturbed by a relative ``1e-6·max(|z_j|, scale_j)``; row ``i`` belongs to
    the column where ``f_i`` changes at all (a row that does not depend on ``z_j`` returns the
    same bits). The union over the probes, plus the diagonal, is returned. Columns in ``skip``
    (states nothing depends on) get the diagonal only. A coupling that is exactly zero at every
    probe (a closed valve, an open gap) is missed; the Jacobian is then approximate, which costs
    Newton iterations, not accuracy.
    """
    z = np.asarray(z, float)
    scale = np.asarray(scale, float)
    n = z.size
    rng = np.random.default_rng(seed)
    pattern = np.eye(n, dtype=bool)
    f0 = np.empty(n)
    fp = np.empty(n)
    y = np.empty(ny)
    skip = set(int(j) for j in skip)
    for p in range(probes):
        zb = z if p == 0 else z + scale * rng.uniform(-1.0, 1.0, n)
        sys_eval(t, zb, args, f0, y)
        for j in range(n):
            if j in skip:
                continue
            zp = zb.copy()
            zp[j] += 1e-6 * max(abs(zb[j]), scale[j])
            sys_eval(t, zp, args, fp, y)
            pattern[:, j] |= fp != f0
    return pattern


def greedy_colouring(pattern: np.ndarray) -> np.ndarray:
    """Colour of each column: columns of one colour have no row in common (CPR greedy).

    Columns are taken in order of decreasing row count (the largest-first heuristic); each gets
    the lowest colour none of whose columns shares a row with it.
    """
    pattern = np.asarray(pattern, bool)
    n = pattern.shape[1]
    order = np.argsort(-pattern.sum(axis=0), kind="stable")
    colour = np.full(n, -1, dtype=np.int64)
    used_rows: list[np.ndarray] = []
    for j in order:
        rows = pattern[:, j]
        for c, taken in enumerate(used_rows):
            if not np.any(taken & rows):
                taken |= rows
                colour[j] = c
                break
        else:
            colour[j] = len(used_rows)
            used_rows.append(rows.copy())
    return colour


def colouring_arrays(pattern: np.ndarray, colour: np.ndarray | None = None):
    """``(col_ptr, cols, row_ptr, rows)``: columns grouped by colour and each column's rows.

    ``cols[col_ptr[c]:col_ptr[c + 1]]`` are the columns of colour ``c``;
    ``rows[row_ptr[j]:row_ptr[j + 1]]`` the non-zero rows of column ``j``.
    """
    pattern = np.asarray(pattern, bool)
    if colour is None:
        colour = greedy_colouring(pattern)
    n_col = int(colour.max()) + 1 if colour.size else 0
    cols = np.argsort(colour, kind="stable").astype(np.int64)
    col_ptr = np.searchsorted(colour[cols], np.arange(n_col + 1)).astype(np.int64)
    counts = pattern.sum(axis=0)
    row_ptr = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    rows = np.concatenate([np.flatnonzero(pattern[:, j]) for j in range(pattern.shape[1])]
                          ).astype(np.int64) if pattern.size else np.zeros(0, np.int64)
    return col_ptr, cols, row_ptr, rows


@njit(inline="always")  # inlined: its function argument is never materialised, so callers cache
def coloured_jacobian(sys_eval, t, z, args, f0, atol, jac, ytmp, stats, colouring):
    """Forward-difference ``∂f/∂z`` with one right-hand-side call per colour.

    ``colouring`` is :func:`colouring_arrays`; ``f0 = f(t, z)``; the step of column ``j`` is
    ``1.5e-8·max(|z_j|, atol_j)`` (as the dense forward difference of
    :mod:`railregen.solver.integrators`). Entries outside the pattern are zero. ``stats[2]``
    counts the calls, ``stats[3]`` the Jacobian. Inlined into its callers (function argument),
which numba can then cache.
    """
    col_ptr, cols, row_ptr, rows = colouring
    n = z.shape[0]
    for i in range(n):
        for j in range(n):
            jac[i, j] = 0.0
    zp = z.copy()
    fp = np.empty(n)
    h = np.empty(n)
    for c in range(col_ptr.shape[0] - 1):
        for k in range(col_ptr[c], col_ptr[c + 1]):
            j = cols[k]
            h[j] = 1.5e-8 * max(abs(z[j]), atol[j])
            zp[j] = z[j] + h[j]
        sys_eval(t, zp, args, fp, ytmp)
        stats[2] += 1
        for k in range(col_ptr[c], col_ptr[c + 1]):
            j = cols[k]
            zp[j] = z[j]
            for r in range(row_ptr[j], row_ptr[j + 1]):
                i = rows[r]
                jac[i, j] = (fp[i] - f0[i]) / h[j]
    stats[3] += 1
