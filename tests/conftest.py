"""Shared test fixtures: headless plotting; a disk cache of the session's own; the error bound
of a finite-difference Jacobian."""

import atexit
import os
import shutil
import tempfile

import numpy as np
import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

if "RAILREGEN_CACHE_DIR" not in os.environ:
    # the disk cache (railregen.diskcache) of this test session only, subprocesses included:
    # tests build what they test rather than read what an earlier session stored
    _SESSION_CACHE = tempfile.mkdtemp(prefix="railregen-test-cache-")
    os.environ["RAILREGEN_CACHE_DIR"] = _SESSION_CACHE
    atexit.register(shutil.rmtree, _SESSION_CACHE, ignore_errors=True)

ROUNDINGS_PER_TERM = 10
"""Bound κ on the rounding error of one right-hand-side component, in units of u·S_i (a sum of
a few products per force element, each rounded once or twice: γ_n ≈ n·u with n ≲ 10)."""

REL_TRUNCATION = 1e-7
"""Truncation error of the difference quotients relative to |J_ij|: forward h/(2L), central
h²/(6L²), with h ≤ 1.5e-8·max(|z|, 1e-3) (structured, dense) or u^(1/3)·scale (reference) and a
curvature length L of the force laws far above h (Hertz δ^(3/2): L ≈ 2δ ≈ 0.1 mm)."""


def fd_error_bound(step, term_scale, jac):
    """Error bound of finite-difference Jacobian entries J_ij with steps h_j.

    Rounding: each evaluation of f_i carries an absolute error ≤ κ·u·S_i (S_i the sum of the
    magnitudes of the terms added into f_i), so a difference quotient carries ≤ 2κ·u·S_i/h_j;
    plus the truncation :data:`REL_TRUNCATION`·|J_ij|.
    """
    u = np.finfo(float).eps / 2
    return (2 * ROUNDINGS_PER_TERM * u * np.asarray(term_scale)[:, None]
            / np.asarray(step)[None, :] + REL_TRUNCATION * np.abs(jac))


def check_structured_jacobian(rhs, structured_jacobian, sysd, z, n_q, ny, t=0.5):
    """Structured vs dense Jacobian of the vertical model, each within its own FD error.

    The dense Jacobian of the integrator (``solver.integrators._jacobian``) is a forward
    difference with h_j = 1.5e-8·max(|z_j|, atol_j): for a damper state at 0 with atol = 1e-7
    that is h = 1.5e-15, whose rounding error 2κ·u·S_i/h_j reaches ~1e-3 of the entry. A single
    tolerance relative to max|J| then holds on one machine and not the next (1.49e-5·max|J| with
    numpy 2.4 / numba 0.68 against a limit of 1e-5), so each entry gets the bound of the method
    that produced it (:func:`fd_error_bound`). S_i, the magnitude of the terms summed into f_i,
    is |f_i| + Σ_k |J_ik·z_k| + twice the total weight over the DoF's mass (the static spring
    and contact forces that balance gravity). The structured Jacobian is analytic but for the
    damper kernels: forward differences with h = 1.5e-8·max(|x|, 1e-3) ≥ 1.5e-11 on a damper's
    x and v (mechanical columns) and h_j as above on the damper states. Both are also compared
    against central differences with h_j = u^(1/3)·max(|z_j|, atol_scale_j), and that
    tolerance is asserted to be below 1 % of every significant mechanical entry, so a wrong
    stiffness, damping or contact term cannot pass.
    """
    from railregen.solver.integrators import _jacobian

    u = np.finfo(float).eps / 2
    n = z.size
    args = sysd["args"]
    f0, y = np.empty(n), np.empty(ny)
    rhs(t, z, args, f0, y)
    atol = sysd["atol_scale"] * 1e-4
    dense, structured = np.zeros((n, n)), np.zeros((n, n))
    stats = np.zeros(6, dtype=np.int64)
    _jacobian(rhs, t, z, args, f0, atol, dense, y.copy(), stats)
    structured_jacobian(rhs, t, z, args, f0, atol, structured, y.copy(), stats)

    h_ref = u ** (1 / 3) * np.maximum(np.abs(z), sysd["atol_scale"])
    ref = np.empty((n, n))
    fp, fm = np.empty(n), np.empty(n)
    for j in range(n):
        zp, zm = z.copy(), z.copy()
        zp[j] += h_ref[j]
        zm[j] -= h_ref[j]
        rhs(t, zp, args, fp, y)
        rhs(t, zm, args, fm, y)
        ref[:, j] = (fp - fm) / (2 * h_ref[j])

    mass, grav = args[0], args[1]
    weight = np.zeros(n)
    weight[n_q:2 * n_q] = 2 * np.sum(np.abs(grav)) / mass
    term_scale = np.abs(f0) + np.abs(ref) @ np.abs(z) + weight
    h_dense = 1.5e-8 * np.maximum(np.abs(z), atol)
    damper_state = np.arange(n) >= 2 * n_q
    tol_dense = fd_error_bound(h_dense, term_scale, ref)
    tol_structured = fd_error_bound(np.where(damper_state, h_dense, 1.5e-11), term_scale, ref)
    tol_ref = fd_error_bound(h_ref, term_scale, ref)

    assert np.all(np.abs(dense - structured) <= tol_dense + tol_structured)
    assert np.all(np.abs(structured - ref) <= tol_structured + tol_ref)
    significant = np.abs(ref) > 1e-6 * np.max(np.abs(ref))
    significant[:, damper_state] = False
    assert np.all((tol_structured + tol_ref)[significant] < 1e-2 * np.abs(ref[significant]))


@pytest.fixture
def structured_jacobian_check():
    """:func:`check_structured_jacobian` (shared by the rigid and track-layer tests)."""
    return check_structured_jacobian
