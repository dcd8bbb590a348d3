"""FASTSIM: Kalker's algorithm for the simplified theory of rolling contact (Kalker 1982).

Kalker, J. J. (1982), "A fast algorithm for the simplified theory of rolling contact", Vehicle
System Dynamics 11(1), 1–13; reference.md §3c.

The simplified theory replaces the elastic half-space by independent springs: the surface
displacement difference is ``u = L·p`` with one flexibility per creepage (L1 for ξ_x, L2 for
ξ_y, L3 for φ, :func:`railregen.contact.kalker.fastsim_flexibilities_nb`). In steady rolling the
contact patch moves in +x, material enters at the leading edge ``x = a(y) = a·√(1 − y²/b²)``
traction-free and, while it sticks, accumulates traction along ``∂p/∂x = w/L``, the rigid slip
scaled by the flexibilities::

    w_x = ξ_x/L1 − φ·y/L3,    w_y = ξ_y/L2 + φ·x/L3

The traction is bounded by ``μ·p_z(x, y)``; where the trial traction exceeds it, the element
slides and the traction is scaled back onto the bound (same direction). Forces and spin moment::

    F_x = ΣΣ p_x ΔxΔy,   F_y = ΣΣ p_y ΔxΔy,   M_z = ΣΣ (x·p_y − y·p_x) ΔxΔy

Discretisation (ours, chosen so the linear limit is exact): ``ny`` strips of equal width, each
with ``nx`` elements of equal length; tractions live at element centres and the slip is
integrated between centres by the midpoint rule, which is exact for the linear rigid slip. At
vanishing creepage the forces of ξ_x and ξ_y are then integrated exactly along x, and only the
strip (y) midpoint rule errs (+0.13 % at ny = 20). The pressure is normalised so that its
discrete sum is N exactly, which makes the full-slip limit ``|F| = μN`` exact.

Normal pressure: ``parabolic`` (default), ``p_z = (2N/(πab))(1 − x²/a² − y²/b²)``, the one
consistent with the simplified theory and Kalker's FASTSIM; ``hertz``, the semi-ellipsoid
``p_z = (3N/(2πab))·√(1 − x²/a² − y²/b²)``, with which pure-creepage results coincide with
Polach's closed form (see :mod:`railregen.contact.polach`).
"""

from __future__ import annotations

import numpy as np
from numba import njit

#: Names of the normal-pressure shapes and their integer codes in the kernel.
PRESSURES = {"parabolic": 0, "hertz": 1}
DEFAULT_MESH = (20, 20)


@njit(cache=True, inline="always")
def _pressure_sum(nx, ny, pressure_code):
    """Discrete ΣΣ of the dimensionless pressure shape over the mesh (area unit ab)."""
    deta = 2.0 / ny
    total = 0.0
    if pressure_code == 0:
        # midpoint sum of ∫(ā² − ξ²)dξ over [−ā, ā] with nx elements: ā³(4/3 + 2/(3nx²))
        for j in range(ny):
            eta = -1.0 + (j + 0.5) * deta
            abar2 = 1.0 - eta * eta
            ab3 = abar2 * np.sqrt(abar2)
            total += ab3 * (4.0 / 3.0 + 2.0 / (3.0 * nx * nx)) * deta
    else:
        # √(ā² − ξ²) = ā·√(1 − u²): the same u-sum on every strip, times ā²
        su = 0.0
        du = 2.0 / nx
        for i in range(nx):
            u = 1.0 - (i + 0.5) * du
            su += np.sqrt(1.0 - u * u) * du
        for j in range(ny):
            eta = -1.0 + (j + 0.5) * deta
            total += (1.0 - eta * eta) * su * deta
    return total


@njit(cache=True, inline="always")
def _strip_nb(j, ny, a, b, xi_x, phi, l1, l3, nx, wy0, wy_x):
    """Strip j: its centre y, ā² = 1 − η², leading edge a(y), element length Δx and the
    rigid slip over one element, ``Δx·w_x``, ``Δx·ξ_y/L2`` and ``Δx·φ/L3`` (module
    equations)."""
    eta = -1.0 + (j + 0.5) * 2.0 / ny
    y = b * eta
    abar2 = 1.0 - eta * eta
    ay = a * np.sqrt(abar2)
    dx = 2.0 * ay / nx
    return y, abar2, ay, dx, dx * (xi_x / l1 - phi * y / l3), dx * wy0, dx * wy_x


@njit(cache=True, inline="always")
def _element_nb(x, px, py, sx, sy, smx, n_adh, h, sx_w, sy_w0, sy_wx, abar2, inv_a2,
                bound_scale, pressure_code):
    """One element of a strip's march (module equations): the traction carried in from the
    previous centre plus the rigid slip over the step to the centre x (midpoint rule; ``h``
    half the step, ``sx_w`` … the step times the slip rates), scaled back onto the bound
    μ·p_z where it would exceed it. Returns the strip's updated state (traction, its sums,
    Σ x·p_y, elements in adhesion)."""
    tx = px - sx_w
    ty = py - (sy_w0 + sy_wx * (x + h))
    q = abar2 - x * x * inv_a2
    bound = bound_scale * (q if pressure_code == 0 else np.sqrt(max(q, 0.0)))
    mag2 = tx * tx + ty * ty
    if mag2 > bound * bound:
        f = bound / np.sqrt(mag2)
        tx *= f
        ty *= f
    else:
        n_adh += 1
    return tx, ty, sx + tx, sy + ty, smx + x * ty, n_adh


@njit(cache=True, inline="always")
def _first_nb(ay, dx, s_w, s_w0, s_wx, abar2, inv_a2, bound_scale, pressure_code):
    """The element at the leading edge of a strip (half a step from it, no traction carried
    in): its state as :func:`_element_nb`."""
    return _element_nb(ay - 0.5 * dx, 0.0, 0.0, 0.0, 0.0, 0.0, 0, 0.25 * dx, 0.5 * s_w,
                       0.5 * s_w0, 0.5 * s_wx, abar2, inv_a2, bound_scale, pressure_code)


@njit(cache=True)
def fastsim_nb(a, b, normal_force, mu, xi_x, xi_y, phi, l1, l2, l3, nx, ny, pressure_code):
    """FASTSIM on an ``nx × ny`` mesh (compiled; no input checks).

    Parameters
    ----------
    a, b : float
        Semi-axes [m], ``a`` in the rolling direction.
    normal_force, mu : float
        N [N] and the friction coefficient [-].
    xi_x, xi_y, phi : float
        Longitudinal and lateral creepage [-], spin creepage [1/m].
    l1, l2, l3 : float
        Flexibilities [m/Pa].
    nx, ny : int
        Elements per strip and number of strips.
    pressure_code : int
        Normal pressure: 0 parabolic, 1 Hertzian (``PRESSURES``).

    Returns
    -------
    fx, fy, mz, adhesion : float
        Forces on the wheel [N], spin moment [N·m], adhesion-area fraction [-].
    """
    if normal_force <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    bound_scale = mu * normal_force / (a * b * _pressure_sum(nx, ny, pressure_code))
    dy = 2.0 * b / ny
    inv_a2 = 1.0 / (a * a)
    wy0 = xi_y / l2
    wy_x = phi / l3
    fx = fy = mz = adh = area = 0.0
    # four strips march together, their state in registers: the element loop runs outside
    # the strip loop so that the strips' independent marches interleave; the strips' sums
    # are added in strip order. Per strip M_z = Σ x·p_y − y·Σ p_x.
    for j in range(0, ny - ny % 4, 4):
        y0, ab0, ay0, dx0, w0, v0, u0 = _strip_nb(j, ny, a, b, xi_x, phi, l1, l3, nx, wy0, wy_x)
        y1, ab1, ay1, dx1, w1, v1, u1 = _strip_nb(j + 1, ny, a, b, xi_x, phi, l1, l3, nx, wy0,
                                                  wy_x)
        y2, ab2, ay2, dx2, w2, v2, u2 = _strip_nb(j + 2, ny, a, b, xi_x, phi, l1, l3, nx, wy0,
                                                  wy_x)
        y3, ab3, ay3, dx3, w3, v3, u3 = _strip_nb(j + 3, ny, a, b, xi_x, phi, l1, l3, nx, wy0,
                                                  wy_x)
        px0, py0, sx0, sy0, sm0, n0 = _first_nb(ay0, dx0, w0, v0, u0, ab0, inv_a2, bound_scale,
                                                pressure_code)
        px1, py1, sx1, sy1, sm1, n1 = _first_nb(ay1, dx1, w1, v1, u1, ab1, inv_a2, bound_scale,
                                                pressure_code)
        px2, py2, sx2, sy2, sm2, n2 = _first_nb(ay2, dx2, w2, v2, u2, ab2, inv_a2, bound_scale,
                                                pressure_code)
        px3, py3, sx3, sy3, sm3, n3 = _first_nb(ay3, dx3, w3, v3, u3, ab3, inv_a2, bound_scale,
                                                pressure_code)
        h0, h1, h2, h3 = 0.5 * dx0, 0.5 * dx1, 0.5 * dx2, 0.5 * dx3
        for i in range(1, nx):
            c = i + 0.5
            px0, py0, sx0, sy0, sm0, n0 = _element_nb(ay0 - c * dx0, px0, py0, sx0, sy0, sm0,
                                                      n0, h0, w0, v0, u0, ab0, inv_a2,
                                                      bound_scale, pressure_code)
            px1, py1, sx1, sy1, sm1, n1 = _element_nb(ay1 - c * dx1, px1, py1, sx1, sy1, sm1,
                                                      n1, h1, w1, v1, u1, ab1, inv_a2,
                                                      bound_scale, pressure_code)
            px2, py2, sx2, sy2, sm2, n2 = _element_nb(ay2 - c * dx2, px2, py2, sx2, sy2, sm2,
                                                      n2, h2, w2, v2, u2, ab2, inv_a2,
                                                      bound_scale, pressure_code)
            px3, py3, sx3, sy3, sm3, n3 = _element_nb(ay3 - c * dx3, px3, py3, sx3, sy3, sm3,
                                                      n3, h3, w3, v3, u3, ab3, inv_a2,
                                                      bound_scale, pressure_code)
        for sx, sy, sm, n, dx, y in ((sx0, sy0, sm0, n0, dx0, y0), (sx1, sy1, sm1, n1, dx1, y1),
                                     (sx2, sy2, sm2, n2, dx2, y2), (sx3, sy3, sm3, n3, dx3, y3)):
            da = dx * dy
            fx += sx * da
            fy += sy * da
            mz += (sm - y * sx) * da
            adh += n * da
            area += nx * da
    for j in range(ny - ny % 4, ny):
        y0, ab0, ay0, dx0, w0, v0, u0 = _strip_nb(j, ny, a, b, xi_x, phi, l1, l3, nx, wy0, wy_x)
        px0, py0, sx0, sy0, sm0, n0 = _first_nb(ay0, dx0, w0, v0, u0, ab0, inv_a2, bound_scale,
                                                pressure_code)
        for i in range(1, nx):
            px0, py0, sx0, sy0, sm0, n0 = _element_nb(ay0 - (i + 0.5) * dx0, px0, py0, sx0, sy0,
                                                      sm0, n0, 0.5 * dx0, w0, v0, u0, ab0,
                                                      inv_a2, bound_scale, pressure_code)
        da = dx0 * dy
        fx += sx0 * da
        fy += sy0 * da
        mz += (sm0 - y0 * sx0) * da
        adh += n0 * da
        area += nx * da
    return fx, fy, mz, adh / area
