"""Linear analysis (railregen.vehicle.linear_analysis) against values from outside the code.

Outside values: closed-form roots and transmissibilities of single- and two-DoF oscillators
(textbook, computed here from their own formulas), the wheelbase filter |1 + e^{−jω·2a/V}|, the
band RMS table of docs/track.md §2.4, and time-domain simulations with scipy.signal.lsim of a
state-space model and a track synthesis both written in this file (no railregen code on the
time route).
"""

import math

import numpy as np
import pytest
from scipy import signal

from railregen.track.irregularity import spectrum_set
from railregen.vehicle import linear_analysis as la

TWO_PI = 2 * math.pi

# Quarter car (sprung/unsprung mass, suspension spring + damper, tyre spring); assumed values.
MS, MU, KS, CS, KT = 400.0, 40.0, 20e3, 1500.0, 200e3


def quarter_car():
    M = np.diag([MS, MU])
    K = np.array([[KS, -KS], [-KS, KS + KT]])
    C = np.array([[CS, -CS], [-CS, CS]])
    K_r = np.array([[0.0], [KT]])
    return M, C, K, K_r


# ----------------------------------------------------------------------------------------------
# Modes
# ----------------------------------------------------------------------------------------------


def test_quarter_car_modes_match_roots_of_characteristic_quartic():
    # det(λ²M + λC + K) = m_s m_u λ⁴ + c(m_s + m_u) λ³ + (m_s(k_s + k_t) + m_u k_s) λ²
    #                     + c k_t λ + k_s k_t   (expanded by hand)
    roots = np.roots([MS * MU, CS * (MS + MU), MS * (KS + KT) + MU * KS, CS * KT, KS * KT])
    upper = np.sort_complex(roots[roots.imag > 0])
    wn = np.abs(upper)
    order = np.argsort(wn)
    wn, upper = wn[order], upper[order]
    M, C, K, _ = quarter_car()
    res = la.modal_analysis(M, C, K, ["carbody_bounce", "wheelset1_bounce"])
    # eig vs roots of a polynomial: both double precision; 1e-9 is far above their rounding.
    np.testing.assert_allclose(res.natural_frequency_hz, wn / TWO_PI, rtol=1e-9)
    np.testing.assert_allclose(res.damping_ratio, -upper.real / wn, rtol=1e-9)
    np.testing.assert_allclose(res.damped_frequency_hz, upper.imag / TWO_PI, rtol=1e-9)
    assert res.names == ("carbody bounce", "wheelset 1 bounce")


def test_quarter_car_undamped_modes_match_quadratic_formula():
    # m_s m_u ω⁴ − (m_s(k_s + k_t) + m_u k_s) ω² + k_s k_t = 0
    a, b, c = MS * MU, -(MS * (KS + KT) + MU * KS), KS * KT
    w2 = np.array([(-b - math.sqrt(b * b - 4 * a * c)) / (2 * a),
                   (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)])
    M, C, K, _ = quarter_car()
    res = la.modal_analysis(M, C, K, ["carbody_bounce", "wheelset1_bounce"], undamped=True)
    np.testing.assert_allclose(res.natural_frequency_hz, np.sqrt(w2) / TWO_PI, rtol=1e-12)
    np.testing.assert_array_equal(res.damping_ratio, 0.0)


@pytest.mark.parametrize("m, k, c", [(1.0, 1.0, 0.0), (3120.0, 4.7e6, 2 * 19.6e3),
                                     (34934.0, 1.04e6, 4e4)])
def test_single_dof_frequency_and_damping_ratio(m, k, c):
    res = la.modal_analysis([[m]], [[c]], [[k]], ["carbody_bounce"])
    fn = math.sqrt(k / m) / TWO_PI
    zeta = c / (2 * math.sqrt(k * m))
    assert len(res) == 1
    assert res.natural_frequency_hz[0] == pytest.approx(fn, rel=1e-12)
    assert res.damping_ratio[0] == pytest.approx(zeta, rel=1e-12, abs=1e-15)
    assert res.damped_frequency_hz[0] == pytest.approx(fn * math.sqrt(1 - zeta**2), rel=1e-12)
    und = la.modal_analysis([[m]], [[c]], [[k]], ["carbody_bounce"], undamped=True)
    assert und.natural_frequency_hz[0] == pytest.approx(fn, rel=1e-12)


def test_overdamped_single_dof_gives_the_two_real_roots():
    m, k, zeta = 2.0, 50.0, 2.5
    wn = math.sqrt(k / m)
    c = 2 * zeta * math.sqrt(k * m)
    res = la.modal_analysis([[m]], [[c]], [[k]], ["bogie1_bounce"])
    expected = wn * np.array([zeta - math.sqrt(zeta**2 - 1), zeta + math.sqrt(zeta**2 - 1)])
    np.testing.assert_allclose(res.natural_frequency_hz, expected / TWO_PI, rtol=1e-12)
    assert not res.oscillatory.any()
    np.testing.assert_array_equal(res.damping_ratio, 1.0)
    np.testing.assert_array_equal(res.damped_frequency_hz, 0.0)


# ----------------------------------------------------------------------------------------------
# FRF
# ----------------------------------------------------------------------------------------------


def test_single_dof_base_excitation_matches_closed_form_transmissibility():
    m, k, c = 1000.0, 4e4, 2400.0
    wn = math.sqrt(k / m)
    zeta = c / (2 * math.sqrt(k * m))
    f = np.linspace(0.0, 10.0, 501)
    ratio = TWO_PI * f / wn
    # m ẍ + c(ẋ − ṙ) + k(x − r) = 0; outputs x, ẍ, x − r
    H = la.frequency_response([[m]], [[c]], [[k]], [[k]], [[c]],
                              D_q=[[1.0], [0.0], [1.0]], D_v=None, D_a=[[0.0], [1.0], [0.0]],
                              f=f, E_r=[[0.0], [0.0], [-1.0]])
    assert H.shape == (f.size, 3, 1)
    den = (1 - ratio**2) ** 2 + (2 * zeta * ratio) ** 2
    mag = np.sqrt((1 + (2 * zeta * ratio) ** 2) / den)
    lag = np.arctan2(2 * zeta * ratio**3, 1 - ratio**2 + (2 * zeta * ratio) ** 2)
    np.testing.assert_allclose(np.abs(H[:, 0, 0]), mag, rtol=1e-12)
    np.testing.assert_allclose(np.angle(H[:, 0, 0]), -lag, atol=1e-12)
    np.testing.assert_allclose(np.abs(H[:, 1, 0]), (TWO_PI * f) ** 2 * mag, rtol=1e-12)
    np.testing.assert_allclose(np.abs(H[:, 2, 0]), ratio**2 / np.sqrt(den), rtol=1e-11,
                               atol=1e-15)


def test_quarter_car_frf_matches_cramers_rule():
    M, C, K, K_r = quarter_car()
    f = np.geomspace(0.05, 60.0, 400)
    w = TWO_PI * f
    # outputs: body acceleration, suspension deflection, tyre force k_t (r − z_u)
    H = la.frequency_response(M, C, K, K_r, None,
                              D_q=[[0, 0], [1, -1], [0, -KT]], D_v=None, D_a=[[1, 0], [0, 0],
                                                                               [0, 0]],
                              f=f, E_r=[[0.0], [0.0], [KT]])
    a11 = KS - MS * w**2 + 1j * w * CS
    a12 = -(KS + 1j * w * CS)
    a22 = KS + KT - MU * w**2 + 1j * w * CS
    det = a11 * a22 - a12 * a12
    zs = -a12 * KT / det
    zu = a11 * KT / det
    np.testing.assert_allclose(H[:, 0, 0], -(w**2) * zs, rtol=1e-10)
    np.testing.assert_allclose(H[:, 1, 0], zs - zu, rtol=1e-10)
    np.testing.assert_allclose(H[:, 2, 0], KT * (1 - zu), rtol=1e-10)


# ----------------------------------------------------------------------------------------------
# Delays and left/right
# ----------------------------------------------------------------------------------------------


def sdof_pair(m=500.0, k=2e4, c=1e3):
    """Two independent base-excited masses, one on each contact; outputs their displacements."""
    eye = np.eye(2)
    return m * eye, c * eye, k * eye, k * eye, c * eye


def test_wheelbase_filter_of_two_contacts_on_one_rail():
    a, v = 1.25, 97.2
    lam0 = 4 * a  # 2a = λ/2 → zero
    f0 = v / lam0
    f = np.sort(np.concatenate([np.linspace(0.0, 60.0, 601), [f0, 3 * f0]]))
    M, C, K, K_r, C_r = sdof_pair()
    H = la.frequency_response(M, C, K, K_r, C_r, D_q=[[1.0, 1.0]], D_v=None, D_a=None, f=f)
    H_z, H_c = la.rail_input_response(H, f, v, offset=[a, -a], side=[1, 1])
    T = H[:, 0, 0]  # one mass per unit rail input (closed form tested above)
    filt = np.abs(1 + np.exp(-1j * TWO_PI * f * 2 * a / v))
    np.testing.assert_allclose(np.abs(H_z[:, 0]), np.abs(T) * filt, rtol=1e-12, atol=1e-15)
    i0 = np.searchsorted(f, f0)
    assert abs(H_z[i0, 0]) < 1e-12 * abs(T[i0])
    assert abs(H_z[np.searchsorted(f, 3 * f0), 0]) < 1e-12
    np.testing.assert_allclose(H_c[:, 0], 0.5 * H_z[:, 0], rtol=1e-12, atol=1e-15)


def test_leading_contact_meets_a_cosine_track_first():
    """Steady state Re(H e^{jωt}) equals the closed-form response to η(x) = cos(Ωx)."""
    a, v, lam = 1.25, 50.0, 7.0
    omega = TWO_PI / lam
    f = np.array([v / lam])
    M, C, K, K_r, C_r = sdof_pair()
    H = la.frequency_response(M, C, K, K_r, C_r, D_q=np.eye(2), D_v=None, D_a=None, f=f)
    H_z, _ = la.rail_input_response(H, f, v, offset=[a, -a], side=[1, 1])
    t = np.linspace(0.0, 1.0, 201)
    T = H[0, 0, 0]
    for i, off in enumerate((a, -a)):
        # the mass on contact i sees r_i(t) = cos(Ω(Vt + offset_i)) and answers |T| cos(… + ∠T)
        closed = abs(T) * np.cos(omega * (v * t + off) + np.angle(T))
        np.testing.assert_allclose(np.real(H_z[0, i] * np.exp(1j * omega * v * t)), closed,
                                   atol=1e-12)
    # leading output leads the trailing one by 2a/V
    assert np.angle(H_z[0, 0] / H_z[0, 1]) == pytest.approx(omega * 2 * a, abs=1e-12)


# ----------------------------------------------------------------------------------------------
# Spatial → temporal PSD
# ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("speed", [10.0, 55.6, 97.2])
def test_white_band_conversion_conserves_variance(speed):
    s0, om1, om2 = 3.0e-7, 0.05, 3.0  # [m²/(rad/m)], [rad/m]
    f1, f2 = speed * om1 / TWO_PI, speed * om2 / TWO_PI
    f = np.linspace(0.0, 1.5 * f2, 30001)
    s_t = la.spatial_to_temporal_psd(lambda om: np.full_like(om, s0), f, speed,
                                     wavelength_min=TWO_PI / om2, wavelength_max=TWO_PI / om1)
    np.testing.assert_allclose(s_t[(f > f1) & (f < f2)], s0 * TWO_PI / speed, rtol=1e-14)
    assert np.all(s_t[(f < f1 * (1 - 1e-12)) | (f > f2 * (1 + 1e-12))] == 0)
    # trapezoid over the whole grid: each band edge costs at most one step, Δf·S_t (≤ 4e-5)
    var = la.response_rms(s_t, f) ** 2
    assert var == pytest.approx(s0 * (om2 - om1), rel=1e-4)
    # inside the band (edges exactly at f1, f2) the integral of the constant is exact
    inner = np.linspace(f1, f2, 7)
    s_in = la.spatial_to_temporal_psd(lambda om: np.full_like(om, s0), inner[1:-1], speed)
    assert la.response_rms(np.r_[s_in[0], s_in, s_in[0]], inner) ** 2 == pytest.approx(
        s0 * (om2 - om1), rel=1e-12)


@pytest.mark.parametrize("component, rms_mm", [("vertical", 1.220), ("cross_level", 0.524)])
def test_china_hsr_band_rms_in_the_time_domain_matches_docs_table(component, rms_mm):
    v = 350 / 3.6
    f = np.geomspace(v / 200.0, v / 2.0, 20001)
    ss = spectrum_set("china-hsr")
    s_t = la.spatial_to_temporal_psd(ss.psd[component], f, v, 2.0, 200.0)
    rms = la.response_rms(s_t, f)
    # docs/track.md §2.4 prints 3 decimals [mm]
    assert rms * 1e3 == pytest.approx(rms_mm, abs=5.1e-4)
    # and the spatial quad integral of the track module: log-grid trapezoid error 4e-8 measured
    assert rms == pytest.approx(ss.rms(component), rel=1e-6)


# ----------------------------------------------------------------------------------------------
# Frequency route vs time route (scipy.signal.lsim)
# ----------------------------------------------------------------------------------------------

# Rigid body (bounce z, pitch β front-up, roll α left-up) on four spring–damper corners that stand
# on the rails: corner i at x_i ahead of the centre, y_i to the left. Assumed values; asymmetric
# front/rear so that the sign of the delays matters for the response.
BODY_M, BODY_JP, BODY_JR = 8000.0, 1.8e4, 6.0e3
CORNER_X = np.array([1.6, 1.6, -1.2, -1.2])
CORNER_Y = np.array([1.0, -1.0, 1.0, -1.0])
CORNER_SIDE = np.array([1, -1, 1, -1])
CORNER_K = np.array([1.0e5, 1.0e5, 1.4e5, 1.4e5])
CORNER_C = np.array([8e3, 8e3, 6e3, 6e3])
SPEED = 40.0  # [m/s]; time steps 2.5 and 5 ms → Δx = 0.1, 0.2 m: corner offsets on the grid


def body_model():
    T = np.stack([np.ones(4), CORNER_X, CORNER_Y], axis=1)  # (4 corners, 3 DoF)
    M = np.diag([BODY_M, BODY_JP, BODY_JR])
    K = T.T @ np.diag(CORNER_K) @ T
    C = T.T @ np.diag(CORNER_C) @ T
    K_r = T.T * CORNER_K
    C_r = T.T * CORNER_C
    n, m = 3, 4
    # outputs: bounce acceleration, pitch, roll, deflection of corner 0 (u_0 − r_0),
    # damper velocity of corner 3 (u̇_3 − ṙ_3)
    D_q, D_v, D_a = np.zeros((5, n)), np.zeros((5, n)), np.zeros((5, n))
    E_r, E_rv = np.zeros((5, m)), np.zeros((5, m))
    D_a[0, 0] = 1.0
    D_q[1, 1] = 1.0
    D_q[2, 2] = 1.0
    D_q[3], E_r[3, 0] = T[0], -1.0
    D_v[4], E_rv[4, 3] = T[3], -1.0
    return M, C, K, K_r, C_r, D_q, D_v, D_a, E_r, E_rv


def simulate(track_z, track_c, n_skip, dt):
    """lsim of the body on periodic rails built from profile z and cross-level c (own code)."""
    M, C, K, K_r, C_r, D_q, D_v, D_a, E_r, E_rv = body_model()
    Mi = np.linalg.inv(M)
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ K, -Mi @ C]])
    B = np.block([[np.zeros((n, 8))], [Mi @ K_r, Mi @ C_r]])
    Cy = np.hstack([D_q - D_a @ Mi @ K, D_v - D_a @ Mi @ C])
    Dy = np.hstack([E_r + D_a @ Mi @ K_r, E_rv + D_a @ Mi @ C_r])
    (z, dz), (c, dc) = track_z, track_c
    n_per = z.size
    idx = np.arange(n_per + n_skip)
    u = []
    for deriv in (False, True):
        for off, side in zip(CORNER_X, CORNER_SIDE, strict=True):
            s = int(round(off / (SPEED * dt)))
            base = (dz + side * dc / 2) * SPEED if deriv else z + side * c / 2
            u.append(base[(idx + s) % n_per])  # η(x + offset), periodic
    t = idx * dt
    _, y, _ = signal.lsim((A, B, Cy, Dy), np.stack(u, axis=1), t)
    return y[n_skip:]


BAND = (TWO_PI / 120.0, TWO_PI / 3.0)  # track band [rad/m]: wavelengths 3–120 m


def synthesise(psd, n, dx, parity, rng, gaussian):
    """Periodic profile and its x-derivative, Σ a_k cos(Ω_k x + φ_k), on n samples of dx.

    Bin k stands for [k − h, k + h]·ΔΩ clipped to BAND, a_k² = 2·S(Ω_k)·width. With ``parity``
    0 or 1 only the even or odd bins are used (h = 1): profile and cross-level on interleaved
    bins never share a frequency, so over one period their cross terms vanish exactly (but the
    signals then repeat, or change sign, after half a period). With ``parity=None`` every bin is
    used (h = ½).
    """
    k = np.arange(n // 2 + 1)
    d_om = TWO_PI / (n * dx)
    om = k * d_om
    h = 0.5 if parity is None else 1.0
    width = np.clip(np.minimum((k + h) * d_om, BAND[1]) - np.maximum((k - h) * d_om, BAND[0]),
                    0.0, None)
    width[(k == 0) | (om < BAND[0]) | (om > BAND[1])] = 0.0
    if parity is not None:
        width[k % 2 != parity] = 0.0
    use = width > 0
    amp = np.zeros(k.size)
    amp[use] = np.sqrt(2 * psd(om[use]) * width[use])
    if gaussian:  # complex Gaussian coefficients: E|a_k|² as above, a Gaussian process
        coef = amp / math.sqrt(2) * (rng.standard_normal(k.size) + 1j * rng.standard_normal(k.size))
    else:  # random phase, fixed amplitude
        coef = amp * np.exp(1j * rng.uniform(0, TWO_PI, k.size))
    spec = 0.5 * n * coef
    return np.fft.irfft(spec, n), np.fft.irfft(spec * 1j * om, n)


def track(n, dx, seed, gaussian, interleave):
    ss = spectrum_set("german-low")
    rng = np.random.default_rng(seed)
    z = synthesise(ss.psd["vertical"], n, dx, 0 if interleave else None, rng, gaussian)
    c = synthesise(ss.psd["cross_level"], n, dx, 1 if interleave else None, rng, gaussian)
    return z, c


def frequency_route(duration):
    lmin, lmax = TWO_PI / BAND[1], TWO_PI / BAND[0]
    M, C, K, K_r, C_r, D_q, D_v, D_a, E_r, E_rv = body_model()
    modes = la.modal_analysis(M, C, K, ["carbody_bounce", "carbody_pitch", "carbody_roll"])
    f = la.frequency_grid(SPEED, lmin, lmax, n=4000, modes=modes)
    H = la.frequency_response(M, C, K, K_r, C_r, D_q, D_v, D_a, f, E_r=E_r, E_rv=E_rv)
    H_z, H_c = la.rail_input_response(H, f, SPEED, CORNER_X, CORNER_SIDE)
    ss = spectrum_set("german-low")
    S_y = la.response_psd(H_z, H_c, f, SPEED, ss.psd["vertical"], ss.psd["cross_level"],
                          wavelength_min=lmin, wavelength_max=lmax)
    return (la.response_rms(S_y, f), la.mean_power_linear_damper(CORNER_C[3], S_y[:, 4], f),
            la.mean_square_scatter(S_y, f, duration))


def test_psd_route_matches_lsim_over_one_period_of_a_random_phase_track():
    """Deterministic: over a whole period the mean square of a random-phase signal is exact.

    Over one period the time route's mean square is Σ_k a_k²/2·|H(f_k)|² whatever the phases
    (profile and cross-level on interleaved bins, so no shared frequency), so the differences
    left are the bin quadrature (bins 0.02 Hz wide, 27 across the bounce peak) and lsim's linear
    interpolation of the input between 5 ms samples. Measured: ≤ 0.12 % (roll, quadrature;
    the others ≤ 0.02 %), the same for any seed. Tolerance 0.5 %.
    """
    dt, n = 0.005, 20000  # 100 s, 4 km
    dx = SPEED * dt
    z, c = track(n, dx, seed=7, gaussian=False, interleave=True)
    y = simulate(z, c, n_skip=4000, dt=dt)  # 20 s ≈ 35 decay time constants of slowest mode
    rms_fd, power_fd, _ = frequency_route(n * dt)
    rms_td = np.sqrt(np.mean(y**2, axis=0))
    np.testing.assert_allclose(rms_td, rms_fd, rtol=0.005)
    assert CORNER_C[3] * np.mean(y[:, 4] ** 2) == pytest.approx(power_fd, rel=0.005)


def test_psd_route_matches_lsim_within_statistical_scatter_of_a_gaussian_track():
    """Gaussian track, eight 100 s windows: RMS within the Bendat–Piersol scatter.

    Each window's mean square has relative standard deviation ε = 1/√(B_e T)
    (``mean_square_scatter``, B_e the statistical bandwidth of the response PSD): ε = 0.04–0.10
    here for T = 100 s, largest for pitch (long waves), smallest for the damper velocity.
    Tolerances: every window within 4ε of the PSD route, the 800 s mean within 4ε/√8, and the
    observed spread of the eight windows within [0.3, 2.1]·ε, the 99.99 % range of the sample
    standard deviation of 8 Gaussian values. Over 40 seeds (320 windows, not run here) the
    observed spread was 0.92–1.05·ε and the mean within 0.4 % of the PSD route. The lsim
    interpolation error at 5 ms (≤ 0.02 %) is negligible against these.
    """
    dt, n_win, n = 0.005, 8, 160000  # 8 × 100 s, 32 km
    dx = SPEED * dt
    z, c = track(n, dx, seed=2024, gaussian=True, interleave=False)
    y = simulate(z, c, n_skip=4000, dt=dt)
    rms_fd, power_fd, eps = frequency_route(n * dt / n_win)
    ms_win = np.mean(y.reshape(n_win, n // n_win, -1) ** 2, axis=1) / rms_fd**2  # (8, 5)
    assert np.all(np.abs(ms_win - 1) < 4 * eps)
    np.testing.assert_array_less(np.abs(ms_win.mean(axis=0) - 1), 4 * eps / math.sqrt(n_win))
    spread = ms_win.std(axis=0, ddof=1) / eps
    assert np.all((spread > 0.3) & (spread < 2.1)), spread
    power_td = CORNER_C[3] * np.mean(y[:, 4] ** 2)
    assert abs(power_td / power_fd - 1) < 4 * eps[4] / math.sqrt(n_win)
