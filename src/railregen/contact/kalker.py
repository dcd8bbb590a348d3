"""Kalker's linear theory of rolling contact: creep coefficients and linear creep forces.

Creep coefficients C11, C22, C23, C33 of elliptic contact (Kalker 1990, *Three-dimensional
elastic bodies in rolling contact*, Table E.3), as copied in reference.md §3a from
eve70a/CONTACT ``m_hertz.f90`` ``linrol`` (C11, C22, C23, [V]). C33 is not in CONTACT:

* a < b: the ν = 0 / 0.25 / 0.5 columns of reference.md (0.25 and 0.5 cross-checked [C] against
  a Chinese code; the ν = 0 column is unverified, [M]);
* a > b: only ν = 0.3 is available [S]. We give it the ν-dependence of the circle (g = 1):
  ``C33(g, ν) = C33₀.₃(g)·C33(1, ν)/C33(1, 0.3)``, which keeps C33 continuous at a = b and
  reproduces the ν = 0.3 column to 0.1 %. This is an assumption (reference.md §7 item 3).

Interpolation, all in :func:`kalker_coefficients_nb` (compiled, for right-hand sides):

1. in the ellipticity, a shape-preserving cubic (PCHIP, Fritsch & Carlson 1980, the scheme of
   ``scipy.interpolate.PchipInterpolator``) in ``ln(a/b)`` through the 19 table rows
   a/b = 0.1 … 1 … 10: it passes through every entry, is C¹, and is monotone wherever the table
   is (CONTACT interpolates linearly in g within each half-table);
2. in Poisson's ratio, the parabola in 1/C through ν = 0, 0.25, 0.5 that CONTACT ``linrol`` uses.

The table covers ``0.1 ≤ a/b ≤ 10`` and ``0 ≤ ν ≤ 0.5``; the public functions refuse values
outside (CONTACT's asymptotes for g < 0.1 are listed in reference.md §3a).

Linear creep forces (Kalker 1967/1990; reference.md §3a), ``c = √(ab)``, G shear modulus,
creepages ξ_x (longitudinal), ξ_y (lateral) [-] and spin φ [1/m]::

    F_x = −G·c²·C11·ξ_x
    F_y = −G·c²·C22·ξ_y − G·c³·C23·φ
    M_z =  G·c³·C23·ξ_y − G·c⁴·C33·φ

Signs: creepage is the slip velocity of the wheel relative to the rail divided by the rolling
speed; the forces act on the wheel, opposing the slip.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from railregen.contact._checks import check_range

#: Range of the table: a/b and Poisson's ratio.
MIN_AXIS_RATIO, MAX_AXIS_RATIO = 0.1, 10.0
MIN_POISSON, MAX_POISSON = 0.0, 0.5

TABLE_NU = np.array([0.0, 0.25, 0.5])
#: Table rows g = min(a/b, b/a) = 0.1 … 1.0.
TABLE_G = np.round(np.arange(1, 11) * 0.1, 10)

# Kalker 1990 Table E.3, case a < b (g = a/b), rows g = 0.1 … 1.0, columns ν = 0 / 0.25 / 0.5.
_C11_AB = [[2.51, 3.31, 4.85], [2.59, 3.37, 4.81], [2.68, 3.44, 4.80], [2.78, 3.53, 4.82],
           [2.88, 3.62, 4.83], [2.98, 3.72, 4.91], [3.09, 3.81, 4.97], [3.19, 3.91, 5.05],
           [3.29, 4.01, 5.12], [3.40, 4.12, 5.20]]
_C22_AB = [[2.51, 2.52, 2.53], [2.59, 2.63, 2.66], [2.68, 2.75, 2.81], [2.78, 2.88, 2.98],
           [2.88, 3.01, 3.14], [2.98, 3.14, 3.31], [3.09, 3.28, 3.48], [3.19, 3.41, 3.65],
           [3.29, 3.54, 3.82], [3.40, 3.67, 3.98]]
_C23_AB = [[0.334, 0.473, 0.731], [0.483, 0.603, 0.809], [0.607, 0.715, 0.889],
           [0.720, 0.823, 0.977], [0.827, 0.929, 1.07], [0.930, 1.03, 1.18], [1.03, 1.14, 1.29],
           [1.13, 1.25, 1.40], [1.23, 1.36, 1.51], [1.33, 1.47, 1.63]]
_C33_AB = [[6.42, 8.28, 11.7], [3.46, 4.27, 5.66], [2.49, 2.96, 3.72], [2.02, 2.32, 2.77],
           [1.74, 1.93, 2.22], [1.56, 1.68, 1.86], [1.43, 1.50, 1.60], [1.34, 1.37, 1.42],
           [1.27, 1.27, 1.27], [1.21, 1.19, 1.16]]
# Case a > b (g = b/a), rows g = 0.1 … 1.0 (reference.md lists them from g = 1 down).
_C11_BA = [[10.7, 11.7, 12.9], [6.96, 7.78, 8.82], [5.57, 6.34, 7.34], [4.84, 5.57, 6.57],
           [4.37, 5.10, 6.11], [4.06, 4.78, 5.80], [3.82, 4.54, 5.58], [3.65, 4.36, 5.42],
           [3.51, 4.22, 5.30], [3.40, 4.12, 5.20]]
_C22_BA = [[10.7, 12.8, 16.0], [6.96, 8.14, 9.79], [5.57, 6.40, 7.51], [4.84, 5.48, 6.31],
           [4.37, 4.90, 5.56], [4.06, 4.50, 5.04], [3.82, 4.21, 4.67], [3.65, 3.99, 4.39],
           [3.51, 3.81, 4.16], [3.40, 3.67, 3.98]]
_C23_BA = [[12.2, 14.6, 18.0], [5.72, 6.63, 7.89], [3.79, 4.32, 5.01], [2.88, 3.24, 3.70],
           [2.35, 2.62, 2.96], [2.01, 2.23, 2.50], [1.76, 1.95, 2.18], [1.58, 1.75, 1.94],
           [1.44, 1.59, 1.77], [1.33, 1.47, 1.63]]
#: C33 for a > b at ν = 0.3 only, rows g = b/a = 0.1 … 1.0 (reference.md §3a, [S]).
C33_BA_NU03 = np.array([0.4664, 0.5490, 0.6284, 0.7074, 0.7852, 0.8638, 0.9424, 1.0228, 1.100,
                        1.184])

#: Table E.3 as published: ``TABLE[case][coefficient]`` with case "a<b" / "a>b", rows g = 0.1…1,
#: columns ν = 0, 0.25, 0.5 (C33 for "a>b" holds the derived columns, see the module notes).
TABLE: dict[str, dict[str, np.ndarray]] = {
    "a<b": {"C11": np.array(_C11_AB), "C22": np.array(_C22_AB), "C23": np.array(_C23_AB),
            "C33": np.array(_C33_AB)},
    "a>b": {"C11": np.array(_C11_BA), "C22": np.array(_C22_BA), "C23": np.array(_C23_BA)},
}


_C33_CIRCLE = np.array(_C33_AB[-1])
_C33_CIRCLE_03 = 0.8 * _C33_CIRCLE[1] + 0.2 * _C33_CIRCLE[2]   # 1.184, the source's own rule
TABLE["a>b"]["C33"] = C33_BA_NU03[:, None] * (_C33_CIRCLE / _C33_CIRCLE_03)[None, :]


def _merge(coef):
    """Both half-tables on one axis a/b = 0.1 … 1 … 10: shape (19, 3)."""
    ab, ba = TABLE["a<b"][coef], TABLE["a>b"][coef]
    return np.vstack([ab, ba[-2::-1]])


#: Interpolation nodes ln(a/b) and values VALUES[coef, node, ν-column], coef = C11, C22, C23, C33.
NODES = np.log(np.concatenate([TABLE_G, 1.0 / TABLE_G[-2::-1]]))
VALUES = np.stack([_merge(c) for c in ("C11", "C22", "C23", "C33")])


def pchip_slopes(x, y):
    """Node slopes of the monotone cubic (Fritsch & Carlson 1980, as scipy's PCHIP).

    Interior: weighted harmonic mean of the adjacent secants, zero at a local extremum; ends: the
    one-sided three-point formula, limited to keep the shape.
    """
    h = np.diff(x)
    d = np.diff(y) / h
    m = np.zeros_like(y)
    w1 = 2.0 * h[1:] + h[:-1]
    w2 = h[1:] + 2.0 * h[:-1]
    same = d[:-1] * d[1:] > 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        harm = (w1 + w2) / (w1 / d[:-1] + w2 / d[1:])
    m[1:-1] = np.where(same, harm, 0.0)
    for end, (h0, h1, d0, d1) in ((0, (h[0], h[1], d[0], d[1])),
                                  (-1, (h[-1], h[-2], d[-1], d[-2]))):
        s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1)
        if np.sign(s) != np.sign(d0):
            s = 0.0
        elif np.sign(d0) != np.sign(d1) and abs(s) > abs(3.0 * d0):
            s = 3.0 * d0
        m[end] = s
    return m


SLOPES = np.stack([np.stack([pchip_slopes(NODES, VALUES[c, :, k]) for k in range(3)], axis=1)
                   for c in range(4)])


@njit(cache=True, inline="always")
def coefficient_nb(c, i, t, h, nu):
    """Coefficient c (0: C11, 1: C22, 2: C23, 3: C33) on the cell ``(i, t, h)`` of
    :func:`coefficient_cell_nb` at Poisson's ratio ν (compiled): the cubic Hermite c_k of each
    ν column (value and PCHIP slope at both ends), then CONTACT ``linrol``'s parabola in 1/C
    through ν = 0, 0.25, 0.5, ``1/C = L₀/c₀ + L₁/c₁ + L₂/c₂`` with the Lagrange weights L_k(ν),
    on one denominator (one division instead of four)."""
    h00 = (1.0 + 2.0 * t) * (1.0 - t) ** 2
    h10 = t * (1.0 - t) ** 2
    h01 = t * t * (3.0 - 2.0 * t)
    h11 = t * t * (t - 1.0)
    c0 = (h00 * VALUES[c, i, 0] + h10 * h * SLOPES[c, i, 0]
          + h01 * VALUES[c, i + 1, 0] + h11 * h * SLOPES[c, i + 1, 0])
    c1 = (h00 * VALUES[c, i, 1] + h10 * h * SLOPES[c, i, 1]
          + h01 * VALUES[c, i + 1, 1] + h11 * h * SLOPES[c, i + 1, 1])
    c2 = (h00 * VALUES[c, i, 2] + h10 * h * SLOPES[c, i, 2]
          + h01 * VALUES[c, i + 1, 2] + h11 * h * SLOPES[c, i + 1, 2])
    l0 = (nu - 0.25) * (nu - 0.5) * 8.0
    l1 = -(nu - 0.5) * nu * 16.0
    l2 = nu * (nu - 0.25) * 8.0
    return c0 * c1 * c2 / (l0 * c1 * c2 + l1 * c0 * c2 + l2 * c0 * c1)


@njit(cache=True, inline="always")
def coefficient_cell_nb(a_over_b):
    """Interval i of the table nodes in ln(a/b), the fraction t in it and its width h (end
    intervals beyond the table)."""
    x = np.log(a_over_b)
    i = 0
    while i < NODES.shape[0] - 2 and x > NODES[i + 1]:
        i += 1
    h = NODES[i + 1] - NODES[i]
    return i, (x - NODES[i]) / h, h


@njit(cache=True, inline="always")
def kalker_coefficients_nb(a_over_b, nu):
    """``(C11, C22, C23, C33)`` at ellipticity ``a/b`` and Poisson's ratio ``ν`` (compiled).

    No range check here (callers validate): outside the table the end cubics extrapolate.
    """
    i, t, h = coefficient_cell_nb(a_over_b)
    return (coefficient_nb(0, i, t, h, nu), coefficient_nb(1, i, t, h, nu),
            coefficient_nb(2, i, t, h, nu), coefficient_nb(3, i, t, h, nu))


class CreepCoefficients(NamedTuple):
    """Kalker's creep coefficients [-]."""

    c11: np.ndarray
    c22: np.ndarray
    c23: np.ndarray
    c33: np.ndarray


@njit(cache=True)
def _coefficients_many(ab, nu, out):
    for j in range(ab.shape[0]):
        c = kalker_coefficients_nb(ab[j], nu[j])
        for k in range(4):
            out[k, j] = c[k]


def check_axis_ratio(a_over_b):
    """Validate the ellipticity against the table's range (rounding at its ends forgiven)."""
    return check_range("a/b", a_over_b, MIN_AXIS_RATIO * (1 - 1e-9), MAX_AXIS_RATIO * (1 + 1e-9))


def check_poisson(nu):
    """Validate Poisson's ratio against the table's range."""
    return check_range("poisson_ratio", nu, MIN_POISSON, MAX_POISSON)


def kalker_coefficients(a_over_b, poisson_ratio) -> CreepCoefficients:
    """Kalker's creep coefficients C11, C22, C23, C33 (Kalker 1990 Table E.3, interpolated).

    Parameters
    ----------
    a_over_b : array_like
        Ellipticity a/b [-], a the semi-axis in the rolling direction, 0.1 ≤ a/b ≤ 10.
    poisson_ratio : array_like
        ν [-], 0 ≤ ν ≤ 0.5.
    """
    ab = check_axis_ratio(a_over_b)
    nu = check_poisson(poisson_ratio)
    ab, nu = np.broadcast_arrays(ab, nu)
    out = np.empty((4, ab.size))
    _coefficients_many(np.ascontiguousarray(ab, dtype=float).ravel(),
                       np.ascontiguousarray(nu, dtype=float).ravel(), out)
    if ab.ndim == 0:
        return CreepCoefficients(*(float(v[0]) for v in out))
    return CreepCoefficients(*(v.reshape(ab.shape) for v in out))


@njit(cache=True, inline="always")
def kalker_linear_nb(a, b, shear_modulus, c11, c22, c23, c33, xi_x, xi_y, phi):
    """Kalker linear creep forces ``(F_x [N], F_y [N], M_z [N·m])`` (module equations)."""
    c2 = a * b
    c3 = c2 * np.sqrt(c2)
    g = shear_modulus
    fx = -g * c2 * c11 * xi_x
    fy = -g * c2 * c22 * xi_y - g * c3 * c23 * phi
    mz = g * c3 * c23 * xi_y - g * c2 * c2 * c33 * phi
    return fx, fy, mz


@njit(cache=True, inline="always")
def fastsim_flexibilities_nb(a, b, shear_modulus, c11, c22, c23):
    """Flexibilities ``(L1, L2, L3)`` [m/Pa] of Kalker's simplified theory from the linear theory.

    ``L1 = 8a/(3·C11·G)``, ``L2 = 8a/(3·C22·G)``, ``L3 = π·a·√(a/b)/(4·C23·G)`` (Kalker 1982;
    CONTACT ``simpflex``; reference.md §3c): FASTSIM then reproduces F_x, F_y of the linear theory
    at vanishing creepage. Vollebregt's blending towards one flexibility at large creepage is not
    applied.
    """
    g = shear_modulus
    return (8.0 * a / (3.0 * c11 * g), 8.0 * a / (3.0 * c22 * g),
            np.pi * a * np.sqrt(a / b) / (4.0 * c23 * g))
