"""Polach's closed-form creep forces with spin (Polach 1999, 2005; reference.md §3d).

Polach, O. (1999), "A fast wheel–rail forces calculation computer code", Vehicle System
Dynamics 33 (Suppl.), 728–739; Polach, O. (2005), "Creep forces in simulations of traction
vehicles running on adhesion limit", Wear 258, 992–1000.

Without spin, with ``ξ = √(ξ_x² + ξ_y²)`` and Kalker's coefficients::

    c_jj = √((C11·ξ_x/ξ)² + (C22·ξ_y/ξ)²)
    ε    = π·G·a·b·c_jj·ξ/(4·Q·μ)       (gradient of tangential stress in the adhesion area)
    F    = (2·Q·μ/π)·[k_A·ε/(1 + (k_A·ε)²) + arctan(k_S·ε)]
    F_x  = −F·ξ_x/ξ_C,   F_y = −F·ξ_y/ξ_C

``k_A = k_S = 1`` is the 1999 form; Polach (2005) reduces the stiffness in the adhesion (k_A)
and slip (k_S ≤ k_A ≤ 1) areas to fit measured traction curves. For pure creepage in one
direction the 1999 form is *exactly* Kalker's simplified theory with the Hertzian
(semi-ellipsoidal) pressure: the adhesion zone is the same fraction ``1/(1 + ε²)`` of every
strip, and integrating traction over the strips gives the bracket above (derivation in
docs/contact.md). FASTSIM with ``pressure="hertz"`` therefore reproduces it up to its mesh error.

Spin (Polach 1999; the sign arrangement checked against the linear limit, see below)::

    ξ_yC = ξ_y + φ·a  if |ξ_y + φ·a| > |ξ_y|,  else ξ_y;     ξ_C = √(ξ_x² + ξ_yC²)
    K_M  = 1 + 6.3·(1 − exp(−a/b))
    ε_M  = (8/3)·G·b·√(ab)·C23·|ξ_yC|/(Q·μ·K_M),   δ = (ε_M² − 1)/(ε_M² + 1)
    F_yS = −(9/16)·a·Q·μ·K_M·[ε_M·(−δ³/3 + δ²/2 − 1/6) + (1/3)·(1 − δ²)^{3/2}]·φ/ξ_C

and ``F_y`` gains ``F_yS``; ε above uses ξ_C in place of ξ (as the 1999 FORTRAN listing).
reference.md §3d drops the factor ε_M and has the last term's sign open; with the arrangement
here the pure-spin limit is Kalker's ``F_y = −G·(ab)^{3/2}·C23·φ`` exactly, and the bracket stays
positive (the other sign turns negative at ε_M ≈ 0.6). Polach gives no spin moment: ``M_z = 0``.

Friction falling with slip velocity w (Polach 2005 eq. 9): ``μ = μ₀·[(1 − A)·e^{−B·w} + A]``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from railregen.contact._checks import check_range

#: Polach (2005) parameters for a locomotive on dry and wet rail, reference.md §3d. They are
#: quoted there from memory [M] and are unverified; use them as a starting point only.
POLACH_2005_PARAMETERS = {
    "dry": {"mu0": 0.55, "A": 0.40, "B": 0.60, "k_a": 1.00, "k_s": 0.40},
    "wet": {"mu0": 0.30, "A": 0.40, "B": 0.20, "k_a": 0.30, "k_s": 0.10},
}


@njit(cache=True, inline="always")
def polach_nb(a, b, normal_force, mu, xi_x, xi_y, phi, shear_modulus, c11, c22, c23,
              k_a, k_s, spin):
    """Polach creep forces ``(F_x [N], F_y [N], M_z = 0)`` (module equations, compiled).

    ``spin`` False ignores φ (the 1999 "without spin" form).
    """
    if normal_force <= 0.0:
        return 0.0, 0.0, 0.0
    if not spin:
        phi = 0.0
    xi_yc = xi_y
    if abs(xi_y + phi * a) > abs(xi_y):
        xi_yc = xi_y + phi * a
    xi = np.sqrt(xi_x * xi_x + xi_y * xi_y)
    xi_c = np.sqrt(xi_x * xi_x + xi_yc * xi_yc)
    if xi_c == 0.0:
        return 0.0, 0.0, 0.0
    qmu = normal_force * mu
    g = shear_modulus
    fx = fy = 0.0
    if xi > 0.0:
        cjj = np.sqrt((c11 * xi_x / xi) ** 2 + (c22 * xi_y / xi) ** 2)
        eps = np.pi * g * a * b * cjj * xi_c / (4.0 * qmu)
        kae = k_a * eps
        f = 2.0 * qmu / np.pi * (kae / (1.0 + kae * kae) + np.arctan(k_s * eps))
        fx = -f * xi_x / xi_c
        fy = -f * xi_y / xi_c
    if phi != 0.0:
        km = 1.0 + 6.3 * (1.0 - np.exp(-a / b))
        em = 8.0 / 3.0 * g * b * np.sqrt(a * b) * c23 * abs(xi_yc) / (qmu * km)
        d = (em * em - 1.0) / (em * em + 1.0)
        bracket = em * (-d**3 / 3.0 + d * d / 2.0 - 1.0 / 6.0) + (1.0 - d * d) ** 1.5 / 3.0
        fy -= 9.0 / 16.0 * a * qmu * km * bracket * phi / xi_c
    return fx, fy, 0.0


def polach_friction(mu0, slip_velocity, a_ratio=0.4, b_decay=0.6):
    """Friction coefficient falling with slip velocity (Polach 2005 eq. 9) [-].

    ``μ = μ₀·[(1 − A)·exp(−B·w) + A]`` with ``w`` the slip velocity [m/s] (creepage magnitude
    times rolling speed), ``A = μ∞/μ₀`` [-] and ``B`` [s/m]; defaults are the dry-rail values of
    ``POLACH_2005_PARAMETERS`` ([M], unverified).
    """
    mu0 = check_range("mu0", mu0, 0.0, lo_open=True)
    w = check_range("slip_velocity", slip_velocity, 0.0, unit="m/s")
    a_ratio = check_range("a_ratio", a_ratio, 0.0, 1.0)
    b_decay = check_range("b_decay", b_decay, 0.0, unit="s/m")
    out = mu0 * ((1.0 - a_ratio) * np.exp(-b_decay * w) + a_ratio)
    return float(out) if np.ndim(out) == 0 else out
