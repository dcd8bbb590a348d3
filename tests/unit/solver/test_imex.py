"""ARS(3,4,3) and ARS(2,3,2) IMEX integrators: the tableaux' order conditions (Butcher theory,
from outside the code), the explicit parts' observed order on a closed-form oscillator, the
energy quadrature, and the imaginary-axis stability limits quoted in the docs."""

import numpy as np
from numba import njit

from railregen.solver import imex


def test_tableaux_meet_the_order_conditions_of_a_third_order_imex_pair():
    # Ascher, Ruuth & Spiteri (1997) §2: both tableaux third order, the coupling conditions
    # too (Kennedy & Carpenter 2003, Table 3): b·c = 1/2, b·c² = 1/3, b·A·c = 1/6 for every
    # combination of A_E and A_I in the last condition
    ae, ai, b, c = imex.A_EXPLICIT, imex.A_IMPLICIT, imex.B, imex.C
    tol = 1e-9  # the paper prints the explicit coefficients to 10 digits
    for a in (ae, ai):
        np.testing.assert_allclose(a.sum(axis=1), c, atol=tol)
    assert abs(b.sum() - 1.0) < 1e-15
    assert abs(b @ c - 0.5) < tol
    assert abs(b @ c**2 - 1 / 3) < tol
    for a1 in (ae, ai):
        for a2 in (ae, ai):
            assert abs(b @ a1 @ a2.sum(axis=1) - 1 / 6) < tol
    # stiffly accurate, L-stable implicit part: its last row is b; R(∞) = 0
    np.testing.assert_allclose(ai[-1], b)
    sub = ai[1:, 1:]
    r_inf = 1.0 - b[1:] @ np.linalg.solve(sub, np.ones(3))
    assert abs(r_inf) < 1e-12
    # γ is the root of 6γ³ − 18γ² + 9γ − 1 in (1/6, 1/2)
    g = imex.GAMMA
    assert abs(6 * g**3 - 18 * g**2 + 9 * g - 1) < 1e-14


@njit
def _oscillator(t, z, args, dz, y):
    m, c, k = args
    dz[0] = z[1]
    dz[1] = -(c * z[1] + k * z[0]) / m
    y[0] = c * z[1] * z[1]  # dissipated power


@njit
def _no_dampers(t, z, args, x, v):
    pass


def test_ars232_meets_the_order_conditions_of_a_second_order_imex_pair():
    # Ascher, Ruuth & Spiteri (1997) §2.5: both tableaux second order (b·1 = 1, b·c = 1/2 with
    # the rows of each summing to c), stiffly accurate L-stable SDIRK with γ = 1 − 1/√2
    ae, ai, b, c = imex.SCHEMES["ars232"]
    for a in (ae, ai):
        np.testing.assert_allclose(a.sum(axis=1), c, atol=1e-15)
    assert abs(b.sum() - 1.0) < 1e-15
    assert abs(b @ c - 0.5) < 1e-15
    np.testing.assert_allclose(ai[-1], b)
    r_inf = 1.0 - b[1:] @ np.linalg.solve(ai[1:, 1:], np.ones(2))
    assert abs(r_inf) < 1e-15
    # the explicit polynomial is RK3's: b·A²·1 = γ²(1 − δ) = 1/6 (δ = −2√2/3)
    assert abs(b @ ae @ ae @ np.ones(3) - 1 / 6) < 1e-15
    # and the third-order condition b·c² = 1/3 is not met (a second-order pair)
    assert abs(b @ c**2 - 1 / 3) > 0.01


def _run(h_per_out, t_end=0.02, out=1e-3, scheme="ars343"):
    m, k = 1751.8, 2.6e9            # a wheelset on its Hertz contact, 1 218 rad/s
    c = 0.04 * np.sqrt(k * m)
    t_out = np.arange(0.0, t_end + out / 2, out)
    e = np.zeros(0, dtype=np.int64)
    Z, Y, E, st = imex.integrate_imex(_oscillator, _no_dampers, (m, c, k),
                                      np.array([1e-4, 0.0]), t_out, 1, 0, 0, h_per_out, e, e,
                                      e, np.zeros((1, 52)), 10, imex.SCHEMES[scheme])
    wn = np.sqrt(k / m)
    zeta = c / (2 * np.sqrt(k * m))
    wd = wn * np.sqrt(1 - zeta**2)
    x = 1e-4 * np.exp(-zeta * wn * t_out) * (np.cos(wd * t_out)
                                            + zeta * wn / wd * np.sin(wd * t_out))
    stored = 0.5 * m * Z[:, 1] ** 2 + 0.5 * k * Z[:, 0] ** 2
    return Z, E, st, x, stored, 0.5 * k * 1e-8


def test_explicit_part_converges_at_its_linear_order_and_energies_close():
    # on a linear problem the explicit part's stability polynomial is that of exp(z) to z⁴
    # (b·Aᵏ·1 = 1/(k+1)!, k ≤ 3, checked here), so the observed order is 4, not the
    # method's nonlinear order 3
    one = np.ones(4)
    for k, want in enumerate((1.0, 0.5, 1 / 6, 1 / 24)):
        assert abs(imex.B @ np.linalg.matrix_power(imex.A_EXPLICIT, k) @ one - want) < 1e-9
    errs, balances = [], []
    for n_sub in (4, 8, 16):            # h = 0.25, 0.125, 0.0625 ms (hω = 0.30 … 0.08)
        Z, E, st, x, stored, e0 = _run(n_sub)
        assert st[imex.STAT_FAILED] == 0 and st[imex.STAT_STEPS] == 20 * n_sub
        errs.append(np.max(np.abs(Z[:, 0] - x)))
        # the integrated dissipation equals the loss of stored energy up to the step error
        balances.append(np.max(np.abs(e0 - stored - E[:, 0])) / e0)
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders > 3.7) and np.all(orders < 4.3), orders
    b_orders = np.log2(np.array(balances[:-1]) / np.array(balances[1:]))
    assert np.all(b_orders > 2.5), b_orders
    assert balances[-1] < 1e-5


def test_explicit_stability_limit_on_the_imaginary_axis():
    # its polynomial being RK4's (test above), the explicit part is stable on the imaginary
    # axis up to |hλ| = 2√2 ≈ 2.83 (docs/model.md)
    y = np.linspace(0.01, 3.0, 300)
    r = np.array([imex.explicit_stability_limit(imex.A_EXPLICIT, imex.B, v) for v in y])
    limit = y[np.argmax(r > 1.0 + 1e-9)]
    assert abs(limit - 2 * np.sqrt(2)) < 0.02, limit
    # the classical RK4 tableau as an outside check of the function: its limit is 2√2
    a4 = np.array([[0, 0, 0, 0], [0.5, 0, 0, 0], [0, 0.5, 0, 0], [0, 0, 1.0, 0]])
    b4 = np.array([1, 2, 2, 1]) / 6
    r4 = np.array([imex.explicit_stability_limit(a4, b4, v) for v in y])
    assert abs(y[np.argmax(r4 > 1.0 + 1e-12)] - 2 * np.sqrt(2)) < 0.02


def test_ars232_explicit_part_converges_at_order_three_on_the_oscillator():
    # RK3's polynomial: third order on a linear problem, and one right-hand side fewer per
    # step than ARS(3,4,3) (3 against 4, counted). Its numerical dissipation, |R(iy)| ≈
    # 1 − y⁴/24 per step, takes 3 % of the oscillator's energy in 20 ms at hω = 0.30 (ARS(3,4,3):
    # 1.5e-4): the energy balance closes at order 3 too, with a 200× larger constant. This is
    # what leaves the vehicle's wheelset accelerations 1.7–2.5 % low (docs/validation.md §5)
    errs, balances = [], []
    for n_sub in (4, 8, 16):
        Z, E, st, x, stored, e0 = _run(n_sub, scheme="ars232")
        assert st[imex.STAT_FAILED] == 0
        assert st[imex.STAT_FEVALS] == 1 + 3 * 20 * n_sub
        errs.append(np.max(np.abs(Z[:, 0] - x)))
        balances.append(np.max(np.abs(e0 - stored - E[:, 0])) / e0)
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders > 2.7) and np.all(orders < 3.3), orders
    b_orders = np.log2(np.array(balances[:-1]) / np.array(balances[1:]))
    assert np.all(b_orders > 2.7), b_orders
    assert 0.01 < balances[0] < 0.1 and balances[-1] < 1e-3, balances
    _, _, st4, _, _, _ = _run(4)
    assert st4[imex.STAT_FEVALS] == 1 + 4 * 20 * 4


def test_ars232_stability_limit_on_the_imaginary_axis_is_rk3s():
    # |R(iy)|² = 1 − y⁴/12 + y⁶/36 for RK3: stable up to y = √3
    ae, _, b, _ = imex.SCHEMES["ars232"]
    y = np.linspace(0.01, 2.5, 250)
    r = np.array([imex.explicit_stability_limit(ae, b, v) for v in y])
    assert abs(y[np.argmax(r > 1.0 + 1e-12)] - np.sqrt(3.0)) < 0.02
    np.testing.assert_allclose(r, np.sqrt(1 - y**4 / 12 + y**6 / 36), rtol=1e-12)


def _sdirk_stability(scheme, z):
    # the implicit parts' stability functions in closed form (Hairer & Wanner, Solving ODEs II,
    # §IV.6: an s-stage SDIRK of order s has R(z) = P(z)/(1 − γz)^s, P the truncation of
    # (1 − γz)^s·e^z; L-stable: P of degree s − 1). Two stages, γ = 1 − 1/√2:
    # (1 + (1 − 2γ)z)/(1 − γz)²; three, γ the root of 6γ³ − 18γ² + 9γ − 1:
    # (1 + (1 − 3γ)z + (3γ² − 3γ + 1/2)z²)/(1 − γz)³
    if scheme == "ars232":
        g = imex.GAMMA2
        return (1 + (1 - 2 * g) * z) / (1 - g * z) ** 2
    g = imex.GAMMA
    return (1 + (1 - 3 * g) * z + (3 * g * g - 3 * g + 0.5) * z * z) / (1 - g * z) ** 3


def test_split_oscillator_step_reproduces_each_parts_closed_form_stability_function():
    # all of the oscillator in the explicit part: the explicit polynomial at z = iy (RK4's for
    # ARS(3,4,3), RK3's for ARS(2,3,2)); all in the implicit part: the SDIRK's
    # closed form. The eigenvalue with positive phase is R(iy). (ARS(3,4,3)'s explicit
    # coefficients are printed to 10 digits: its polynomial is RK4's to ~1e-10)
    polys = {"ars343": ((1, 1, 1 / 2, 1 / 6, 1 / 24), 1e-9),
             "ars232": ((1, 1, 1 / 2, 1 / 6), 1e-13)}
    for scheme, (coef, tol) in polys.items():
        tab = imex.SCHEMES[scheme]
        for y in (0.1, 0.3, 0.57, 0.9):
            z = 1j * y
            lam = np.linalg.eigvals(imex.split_oscillator_step(tab, y, 0.0, False))
            expect = sum(c * z**k for k, c in enumerate(coef))
            assert np.min(np.abs(lam - expect)) < tol
            lam = np.linalg.eigvals(imex.split_oscillator_step(tab, y, 1.0, True))
            assert np.min(np.abs(lam - _sdirk_stability(scheme, z))) < 1e-13


def test_contact_stiffness_in_the_implicit_part_trades_damping_for_a_frequency_error():
    # the figures docs/validation.md §5 quotes at the wheelset mode, hω = 0.57 (0.5 ms):
    # explicit ARS(2,3,2) damps (ζ_num 6.9e-3) and shifts little (+0.34 %); with the contact
    # stiffness and the kinematics implicit, ζ_num 6.5e-4 but −1.28 % (the SDIRK2's
    # z³ error constant 3γ² − 2γ³ − 1/6 times y²); ARS(3,4,3) explicit: 4.0e-4 and −0.08 %
    y = 0.57

    def errors(scheme, share, kin):
        d, phi = imex.oscillator_errors(imex.split_oscillator_step(imex.SCHEMES[scheme], y,
                                                                   share, kin))
        return d / y, phi / y - 1.0

    zeta, freq = errors("ars232", 0.0, False)
    assert abs(zeta - 6.9e-3) < 0.05e-3 and abs(freq - 0.0034) < 0.00005
    zeta, freq = errors("ars232", 1.0, True)
    assert abs(zeta - 6.5e-4) < 0.05e-4 and abs(freq + 0.0128) < 0.00005
    g = imex.GAMMA2
    assert abs(freq + (3 * g * g - 2 * g**3 - 1 / 6) * y * y) < 0.1 * abs(freq)
    zeta, freq = errors("ars343", 0.0, False)
    assert abs(zeta - 4.0e-4) < 0.05e-4 and abs(freq + 0.0008) < 0.00005
