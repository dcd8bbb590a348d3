"""Tangential wheel–rail contact: creep forces by a law chosen by name.

Laws (``LAWS``), all with creepages ξ_x, ξ_y [-] and spin φ [1/m] defined as the slip velocity
of the wheel relative to the rail over the rolling speed, and forces acting on the wheel:

``kalker-linear``
    Kalker's linear theory (:mod:`railregen.contact.kalker`), no friction limit.
``shen-hedrick-elkins``
    The linear forces saturated by the cubic of Shen, Hedrick & Elkins (1983, "A comparison of
    alternative creep force models for rail vehicle dynamic analysis", VSD 12, 79–83), in the
    form of reference.md §3a::

        F′ = √(F_x² + F_y²),  x = F′/(μN)
        F″ = μN·(x − x²/3 + x³/27)  for x ≤ 3,   F″ = μN  above
        (F_x, F_y, M_z) ← (F″/F′)·(F_x, F_y, M_z)

    The cubic is the Johnson–Vermeulen law written in the linear force; it meets μN with zero
    slope at x = 3 (C¹). Scaling M_z with the same factor follows the source code of §3a [S].
``fastsim``
    Kalker's FASTSIM (:mod:`railregen.contact.fastsim`), flexibilities from the linear theory.
``polach``
    Polach's method with spin (:mod:`railregen.contact.polach`); M_z = 0.

:func:`creep_forces` validates its inputs and evaluates arrays; :func:`creep_forces_nb` is the
compiled kernel behind it for use inside a right-hand side (integer law code ``LAW_CODES``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from railregen.contact._checks import check_choice, check_range
from railregen.contact.fastsim import DEFAULT_MESH, PRESSURES, fastsim_nb
from railregen.contact.kalker import (
    check_axis_ratio,
    check_poisson,
    coefficient_cell_nb,
    coefficient_nb,
    fastsim_flexibilities_nb,
    kalker_linear_nb,
)
from railregen.contact.polach import polach_nb
from railregen.errors import RailregenInputError

LAWS = ("kalker-linear", "shen-hedrick-elkins", "fastsim", "polach")
LAW_CODES = {name: code for code, name in enumerate(LAWS)}
KALKER_LINEAR, SHEN_HEDRICK_ELKINS, FASTSIM, POLACH = range(4)
#: Largest FASTSIM mesh dimension accepted.
MAX_MESH = 400


@njit(cache=True, inline="always")
def shen_hedrick_elkins_nb(fx, fy, mz, normal_force, mu):
    """Saturate linear creep forces with the Shen–Hedrick–Elkins cubic (module equations)."""
    mun = mu * normal_force
    if mun <= 0.0:
        return 0.0, 0.0, 0.0
    f = np.sqrt(fx * fx + fy * fy)
    if f == 0.0:
        return fx, fy, mz
    x = f / mun
    fs = mun * (x - x * x / 3.0 + x**3 / 27.0) if x <= 3.0 else mun
    s = fs / f
    return fx * s, fy * s, mz * s


@njit(cache=True, inline="always")
def creep_forces_nb(law, xi_x, xi_y, phi, a, b, normal_force, mu, shear_modulus,
                    poisson_ratio, nx, ny, pressure_code, k_a, k_s, spin):
    """Creep forces ``(F_x [N], F_y [N], M_z [N·m], adhesion [-])`` by law code (compiled).

    The adhesion-area fraction comes from FASTSIM only (NaN for the other laws). Inputs are
    not checked here; see :func:`creep_forces` for their meaning and ranges.
    """
    i, t, h = coefficient_cell_nb(a / b)
    c11 = coefficient_nb(0, i, t, h, poisson_ratio)
    c22 = coefficient_nb(1, i, t, h, poisson_ratio)
    c23 = coefficient_nb(2, i, t, h, poisson_ratio)
    if law == FASTSIM:
        l1, l2, l3 = fastsim_flexibilities_nb(a, b, shear_modulus, c11, c22, c23)
        return fastsim_nb(a, b, normal_force, mu, xi_x, xi_y, phi, l1, l2, l3, nx, ny,
                          pressure_code)
    if law == POLACH:
        fx, fy, mz = polach_nb(a, b, normal_force, mu, xi_x, xi_y, phi, shear_modulus,
                               c11, c22, c23, k_a, k_s, spin)
        return fx, fy, mz, np.nan
    c33 = coefficient_nb(3, i, t, h, poisson_ratio)    # the linear theory's spin moment only
    fx, fy, mz = kalker_linear_nb(a, b, shear_modulus, c11, c22, c23, c33, xi_x, xi_y, phi)
    if law == SHEN_HEDRICK_ELKINS:
        fx, fy, mz = shen_hedrick_elkins_nb(fx, fy, mz, normal_force, mu)
    return fx, fy, mz, np.nan


@njit(cache=True)
def _creep_many(law, xi_x, xi_y, phi, a, b, normal_force, mu, shear_modulus, poisson_ratio,
                nx, ny, pressure_code, k_a, k_s, spin, out):
    for j in range(xi_x.shape[0]):
        r = creep_forces_nb(law, xi_x[j], xi_y[j], phi[j], a[j], b[j], normal_force[j], mu[j],
                            shear_modulus[j], poisson_ratio[j], nx, ny, pressure_code, k_a[j],
                            k_s[j], spin)
        for k in range(4):
            out[k, j] = r[k]


class CreepForces(NamedTuple):
    """Creep forces on the wheel in the contact frame (x rolling, y lateral, z normal)."""

    fx: np.ndarray        #: longitudinal force [N]
    fy: np.ndarray        #: lateral force [N]
    mz: np.ndarray        #: spin moment about the contact normal [N·m]
    adhesion: np.ndarray  #: adhesion-area fraction [-] (FASTSIM; NaN for the other laws)


def _check_mesh(mesh):
    try:
        nx, ny = (int(v) for v in mesh)
        ok = (nx, ny) == tuple(mesh)
    except (TypeError, ValueError):
        ok = False
    if not ok or not (2 <= nx <= MAX_MESH and 2 <= ny <= MAX_MESH):
        raise RailregenInputError(
            f"mesh = {mesh!r}: expected two integers (nx, ny) in [2, {MAX_MESH}]")
    return nx, ny


def creep_forces(law, xi_x, xi_y, phi, a, b, normal_force, *, mu, shear_modulus,
                 poisson_ratio, mesh=DEFAULT_MESH, pressure="parabolic", k_a=1.0, k_s=1.0,
                 spin=True) -> CreepForces:
    """Creep forces and spin moment of one or many contacts by the law named ``law``.

    Parameters
    ----------
    law : str
        One of ``LAWS``: "kalker-linear", "shen-hedrick-elkins", "fastsim", "polach".
    xi_x, xi_y : array_like
        Longitudinal and lateral creepage [-].
    phi : array_like
        Spin creepage [1/m].
    a, b : array_like
        Contact semi-axes [m], ``a`` in the rolling direction; 0.1 ≤ a/b ≤ 10 (Kalker's table).
    normal_force : array_like
        N [N], ≥ 0 (zero gives zero forces except for the linear law, which ignores N).
    mu : array_like
        Friction coefficient [-], > 0.
    shear_modulus, poisson_ratio : array_like
        Combined G [Pa] (> 0) and ν [-] (0…0.5) of wheel and rail.
    mesh : (int, int)
        FASTSIM elements per strip and strips, ``(nx, ny)``, each in [2, 400]; default 20 × 20.
    pressure : str
        FASTSIM normal pressure, "parabolic" (Kalker's) or "hertz".
    k_a, k_s : array_like
        Polach (2005) stiffness reduction in the adhesion and slip areas, in (0, 1]; 1, 1 is
        Polach (1999).
    spin : bool
        Polach: include the spin contribution to F_y.

    Returns
    -------
    CreepForces
        Arrays of the broadcast input shape (floats for scalar input).
    """
    code = LAW_CODES[check_choice("law", law, LAWS)]
    nx, ny = _check_mesh(mesh)
    pressure_code = PRESSURES[check_choice("pressure", pressure, tuple(PRESSURES))]
    xs = check_range("xi_x", xi_x)
    ys = check_range("xi_y", xi_y)
    ps = check_range("phi", phi, unit="1/m")
    aa = check_range("a", a, 0.0, lo_open=True, unit="m")
    bb = check_range("b", b, 0.0, lo_open=True, unit="m")
    check_axis_ratio(aa / bb)
    nn = check_range("normal_force", normal_force, 0.0, unit="N")
    mus = check_range("mu", mu, 0.0, lo_open=True)
    gs = check_range("shear_modulus", shear_modulus, 0.0, lo_open=True, unit="Pa")
    nus = check_poisson(poisson_ratio)
    kas = check_range("k_a", k_a, 0.0, 1.0, lo_open=True)
    kss = check_range("k_s", k_s, 0.0, 1.0, lo_open=True)
    arrays = np.broadcast_arrays(xs, ys, ps, aa, bb, nn, mus, gs, nus, kas, kss)
    shp = arrays[0].shape
    flat = [np.ascontiguousarray(v, dtype=float).ravel() for v in arrays]
    out = np.empty((4, flat[0].size))
    _creep_many(code, *flat[:9], nx, ny, pressure_code, flat[9], flat[10], bool(spin), out)
    if len(shp) == 0:
        return CreepForces(*(float(v[0]) for v in out))
    return CreepForces(*(v.reshape(shp) for v in out))
