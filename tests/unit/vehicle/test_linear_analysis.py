"""Unit tests of railregen.vehicle.linear_analysis: result objects, conventions, bad input."""

import math

import numpy as np
import pytest

from railregen.errors import RailregenInputError
from railregen.vehicle import linear_analysis as la

TWO_PI = 2 * math.pi


def carbody_two_bogies():
    """Carbody on two identical bogies (bounce only), CRH380A-like values (issue 4 table)."""
    mc, mb = 34934.0, 3120.0
    ks, cs = 2 * 260e3, 2 * 20e3  # per bogie (two air springs / dampers)
    kp, cp = 4 * 1.176e6, 4 * 19.6e3  # per bogie, primary to rigid track
    M = np.diag([mc, mb, mb])
    K = np.array([[2 * ks, -ks, -ks], [-ks, ks + kp, 0], [-ks, 0, ks + kp]])
    C = np.array([[2 * cs, -cs, -cs], [-cs, cs + cp, 0], [-cs, 0, cs + cp]])
    K_r = np.array([[0, 0], [kp, 0], [0, kp]])
    C_r = np.array([[0, 0], [cp, 0], [0, cp]])
    return M, C, K, K_r, C_r


DOFS = ["carbody_bounce", "bogie1_bounce", "bogie2_bounce"]


# ----------------------------------------------------------------------------------------------
# Modes
# ----------------------------------------------------------------------------------------------


def test_modes_sorted_named_and_normalised():
    M, C, K, _, _ = carbody_two_bogies()
    res = la.modal_analysis(M, C, K, DOFS)
    assert len(res) == 3
    assert np.all(np.diff(res.natural_frequency_hz) >= 0)
    # in phase the carbody stiffens the secondary slightly less than in anti-phase (fixed)
    assert res.names == ("carbody bounce", "bogie 1+2 bounce (in phase)",
                         "bogie 1+2 bounce (anti-phase)")
    np.testing.assert_allclose(res.participation.sum(axis=1), 1.0, rtol=1e-12)
    for i, dof in enumerate(res.dominant_dof):
        assert res.mode_shape[DOFS.index(dof), i] == pytest.approx(1.0)
    # massless-bogie limit: carbody on 2 × (secondary in series with primary); the bogie mass
    # (9 % of the carbody) shifts it by 0.4 %
    ks, kp = 2 * 260e3, 4 * 1.176e6
    und = la.modal_analysis(M, C, K, DOFS, undamped=True)
    assert und.natural_frequency_hz[0] == pytest.approx(
        math.sqrt(2 * ks * kp / (ks + kp) / 34934.0) / TWO_PI, rel=0.01)


def test_table_text_and_pandas():
    M, C, K, _, _ = carbody_two_bogies()
    res = la.modal_analysis(M, C, K, DOFS)
    rows = res.table()
    assert [r["mode"] for r in rows] == [1, 2, 3]
    assert set(rows[0]) == {"mode", "name", "natural_frequency_hz", "damped_frequency_hz",
                            "damping_ratio", "oscillatory", "dominant_dof", "dominant_share"}
    assert rows[0]["name"] == "carbody bounce"
    assert "carbody bounce" in res.to_text()
    pd = pytest.importorskip("pandas")
    df = res.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.index) == [1, 2, 3]


def test_undamped_option_ignores_c_and_matches_zero_damping():
    M, C, K, _, _ = carbody_two_bogies()
    und = la.modal_analysis(M, C, K, DOFS, undamped=True)
    zero = la.modal_analysis(M, np.zeros_like(C), K, DOFS)
    np.testing.assert_allclose(und.natural_frequency_hz, zero.natural_frequency_hz, rtol=1e-10)
    np.testing.assert_array_equal(und.damping_ratio, 0.0)
    np.testing.assert_allclose(zero.damping_ratio, 0.0, atol=1e-12)
    assert und.undamped and not zero.undamped
    assert la.modal_analysis(M, None, K, DOFS).names == zero.names


def test_mode_names_from_dof_names():
    eye = np.eye(1)
    for dof, name in [("wheelset3_roll", "wheelset 3 roll"), ("carbody_pitch", "carbody pitch"),
                      ("bogie12_pitch", "bogie 12 pitch"), ("x", "x"),
                      ("primary_damper_2", "primary damper 2")]:
        assert la.modal_analysis(eye, None, eye, [dof]).names == (name,)


def test_mode_name_sign_pattern_of_four_wheelsets():
    shape = np.array([1.0, -0.9, -0.95, 1.0])
    part = np.full(4, 0.25)
    dofs = [f"wheelset{i}_bounce" for i in range(1, 5)]
    assert la.mode_name(shape, part, dofs) == "wheelset 1+2+3+4 bounce (+ − − +)"
    part = np.array([0.7, 0.1, 0.1, 0.1])
    assert la.mode_name(shape, part, dofs) == "wheelset 1 bounce"


def test_rigid_body_mode_has_zero_frequency_and_nan_damping_ratio():
    res = la.modal_analysis([[2.0]], [[0.0]], [[0.0]], ["carbody_bounce"])
    np.testing.assert_array_equal(res.natural_frequency_hz, 0.0)
    assert np.all(np.isnan(res.damping_ratio))


# ----------------------------------------------------------------------------------------------
# FRF and combination
# ----------------------------------------------------------------------------------------------


def test_frf_shape_and_static_limit():
    M, C, K, K_r, C_r = carbody_two_bogies()
    f = np.array([0.0, 1.0, 5.0])
    H = la.frequency_response(M, C, K, K_r, C_r, np.eye(3), None, None, f)
    assert H.shape == (3, 3, 2)
    np.testing.assert_allclose(H[0], np.linalg.solve(K, K_r), atol=1e-12)
    # static: a rail lift under bogie 1 alone lifts bogie 1 nearly fully and the carbody half
    assert H[0, 0, 0].real == pytest.approx(0.5, rel=1e-12)
    H1 = la.frequency_response(M, C, K, K_r, C_r, None, None, np.eye(3), 2.0)
    assert H1.shape == (1, 3, 2)


def test_frf_in_chunks_equals_one_solve():
    M, C, K, K_r, C_r = carbody_two_bogies()
    f = np.linspace(0.0, 30.0, 2 * la._CHUNK + 17)
    H = la.frequency_response(M, C, K, K_r, C_r, np.eye(3), None, None, f)
    i = la._CHUNK + 5
    direct = np.linalg.solve(K - (TWO_PI * f[i]) ** 2 * M + 1j * TWO_PI * f[i] * C,
                             K_r + 1j * TWO_PI * f[i] * C_r)
    np.testing.assert_allclose(H[i], direct, rtol=1e-12)


def test_left_right_combination():
    H = np.zeros((2, 2, 2), complex)
    H[:, 0, 0] = 2.0  # output 0 sees only the left contact
    H[:, 1, 1] = 3.0  # output 1 sees only the right contact
    f = np.array([0.0, 4.0])
    H_z, H_c = la.rail_input_response(H, f, 10.0, offset=[0.0, 0.0], side=[1, -1])
    np.testing.assert_allclose(H_z, [[2, 3], [2, 3]])
    np.testing.assert_allclose(H_c, [[1.0, -1.5], [1.0, -1.5]])


def test_reference_point_shift_is_a_common_phase():
    rng = np.random.default_rng(1)
    H = rng.standard_normal((5, 3, 4)) + 1j * rng.standard_normal((5, 3, 4))
    f = np.linspace(0.5, 20.0, 5)
    off = np.array([10.0, 7.5, -7.5, -10.0])
    side = [1, -1, 1, -1]
    a = la.rail_input_response(H, f, 83.3, off, side)
    b = la.rail_input_response(H, f, 83.3, off + 3.7, side)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_allclose(np.abs(x), np.abs(y), rtol=1e-12)


# ----------------------------------------------------------------------------------------------
# Spectra
# ----------------------------------------------------------------------------------------------


def test_response_psd_band_and_components():
    f = np.linspace(0.0, 10.0, 101)
    H_z = np.ones((f.size, 2))
    H_c = 2 * np.ones((f.size, 2))
    v = 20.0
    s_z = lambda om: np.full_like(om, 1e-6)  # noqa: E731
    s_c = lambda om: np.full_like(om, 4e-6)  # noqa: E731
    only_z = la.response_psd(H_z, None, f, v, s_z)
    both = la.response_psd(H_z, H_c, f, v, s_z, s_c, wavelength_min=4.0, wavelength_max=20.0)
    inside = (f >= v / 20.0) & (f <= v / 4.0)
    np.testing.assert_allclose(both[inside], (1e-6 + 4 * 4e-6) * TWO_PI / v)
    assert np.all(both[~inside] == 0)
    assert only_z[0, 0] == 0  # f = 0 carries no variance
    np.testing.assert_allclose(only_z[1:], 1e-6 * TWO_PI / v)


def test_rms_power_and_scatter_of_band_limited_white_noise():
    f = np.linspace(0.0, 20.0, 2001)
    s = np.where((f >= 2.0) & (f <= 12.0), 0.5, 0.0)
    S = np.stack([s, 4 * s], axis=1)
    np.testing.assert_allclose(la.response_rms(S, f, 2.0, 12.0), [math.sqrt(5), math.sqrt(20)])
    assert la.response_rms(S[:, 0], f, 4.0, 6.5) == pytest.approx(math.sqrt(1.25))
    np.testing.assert_allclose(la.mean_power_linear_damper([10.0, 1.0], S, f, 2.0, 12.0),
                               [50.0, 20.0])
    assert la.mean_power_linear_damper(10.0, S[:, 0], f, 2.0, 12.0) == pytest.approx(50.0)
    # ε = 1/√(B T) for band-limited white noise of bandwidth B (Bendat & Piersol)
    np.testing.assert_allclose(la.mean_square_scatter(S, f, 40.0, 2.0, 12.0),
                               1 / math.sqrt(10 * 40), rtol=1e-12)


def test_frequency_grid_covers_band_and_refines_modes():
    M, C, K, _, _ = carbody_two_bogies()
    modes = la.modal_analysis(M, C, K, DOFS)
    v = 97.2
    f = la.frequency_grid(v, 2.0, 200.0, n=200, modes=modes)
    assert f[0] == pytest.approx(v / 200.0) and f[-1] == pytest.approx(v / 2.0)
    assert np.all(np.diff(f) > 0)
    fn, z = modes.natural_frequency_hz[0], modes.damping_ratio[0]
    near = (f > fn * (1 - 5 * z)) & (f < fn * (1 + 5 * z))
    assert near.sum() >= 40


# ----------------------------------------------------------------------------------------------
# Bad input
# ----------------------------------------------------------------------------------------------

_M, _C, _K, _KR, _CR = carbody_two_bogies()
_F = np.array([0.5, 1.0, 2.0])
_H = np.ones((3, 1, 2), complex)


def _frf(**kw):
    args = dict(M=_M, C=_C, K=_K, K_r=_KR, C_r=_CR, D_q=np.eye(3), D_v=None, D_a=None, f=_F)
    args.update(kw)
    return lambda: la.frequency_response(**args)


BAD = {
    "M non-square": (lambda: la.modal_analysis(np.ones((2, 3)), None, np.eye(2), ["a", "b"]),
                     "M"),
    "M not positive definite": (lambda: la.modal_analysis(-np.eye(2), None, np.eye(2),
                                                          ["a", "b"]), "M"),
    "M not symmetric": (lambda: la.modal_analysis([[1, 0.5], [0, 1]], None, np.eye(2),
                                                  ["a", "b"]), "M"),
    "C shape": (lambda: la.modal_analysis(_M, np.eye(2), _K, DOFS), "C"),
    "K shape": (lambda: la.modal_analysis(_M, _C, np.eye(4), DOFS), "K"),
    "K non-finite": (lambda: la.modal_analysis(_M, _C, _K * np.nan, DOFS), "K"),
    "dof_names length": (lambda: la.modal_analysis(_M, _C, _K, DOFS[:2]), "dof_names"),
    "dof_names duplicate": (lambda: la.modal_analysis(_M, _C, _K, ["a", "a", "b"]),
                            "dof_names"),
    "K asymmetric undamped": (lambda: la.modal_analysis(np.eye(2), None, [[1, 1], [0, 1]],
                                                        ["a", "b"], undamped=True), "K"),
    "K_r rows": (_frf(K_r=np.ones((2, 2))), "K_r"),
    "C_r shape": (_frf(C_r=np.ones((3, 3))), "C_r"),
    "D_q columns": (_frf(D_q=np.ones((2, 2))), "D_q"),
    "D_a rows": (_frf(D_a=np.ones((2, 3))), "D_a"),
    "no output": (_frf(D_q=None), "D_q"),
    "E_r shape": (_frf(E_r=np.ones((3, 3))), "E_r"),
    "E_rv shape": (_frf(E_rv=np.ones((1, 2))), "E_rv"),
    "negative f": (_frf(f=[-1.0, 2.0]), "f"),
    "singular at f": (lambda: la.frequency_response([[1.0]], None, [[0.0]], [[1.0]], None,
                                                    [[1.0]], None, None, [0.0]), "f"),
    "nan f": (_frf(f=[np.nan]), "f"),
    "speed zero": (lambda: la.rail_input_response(_H, _F, 0.0, [1, -1], [1, 1]), "speed"),
    "speed negative": (lambda: la.rail_input_response(_H, _F, -5, [1, -1], [1, 1]), "speed"),
    "speed nan": (lambda: la.rail_input_response(_H, _F, np.nan, [1, -1], [1, 1]), "speed"),
    "offset length": (lambda: la.rail_input_response(_H, _F, 5, [1, 0, -1], [1, 1]), "offset"),
    "side value": (lambda: la.rail_input_response(_H, _F, 5, [1, -1], [1, 0]), "side"),
    "side length": (lambda: la.rail_input_response(_H, _F, 5, [1, -1], [1]), "side"),
    "H shape": (lambda: la.rail_input_response(_H[:, 0], _F, 5, [1, -1], [1, 1]), "H"),
    "f length vs H": (lambda: la.rail_input_response(_H, _F[:2], 5, [1, -1], [1, 1]), "f"),
    "rail f negative": (lambda: la.rail_input_response(_H, -_F, 5, [1, -1], [1, 1]), "f"),
    "psd speed": (lambda: la.response_psd(np.ones(3), None, _F, 0, np.ones_like), "speed"),
    "psd H_z rows": (lambda: la.response_psd(np.ones(2), None, _F, 5, np.ones_like), "H_z"),
    "psd H_c missing": (lambda: la.response_psd(np.ones(3), None, _F, 5, np.ones_like,
                                                np.ones_like), "H_c"),
    "psd not callable": (lambda: la.response_psd(np.ones(3), None, _F, 5, 1e-6), "PSD"),
    "psd band": (lambda: la.response_psd(np.ones(3), None, _F, 5, np.ones_like,
                                         wavelength_min=10.0, wavelength_max=2.0), "wavelength"),
    "rms f decreasing": (lambda: la.response_rms(np.ones(3), _F[::-1]), "f"),
    "rms shape": (lambda: la.response_rms(np.ones(4), _F), "PSD"),
    "rms band": (lambda: la.response_rms(np.ones(3), _F, 2.0, 1.0), "f_min"),
    "power c negative": (lambda: la.mean_power_linear_damper(-1.0, np.ones(3), _F), "c="),
    "scatter duration": (lambda: la.mean_square_scatter(np.ones(3), _F, 0.0), "duration"),
    "grid band": (lambda: la.frequency_grid(50.0, 5.0, 1.0), "wavelength"),
    "grid speed": (lambda: la.frequency_grid(0.0, 1.0, 5.0), "speed"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_raises_one_line_message_naming_the_argument(case):
    call, name = BAD[case]
    with pytest.raises(RailregenInputError) as err:
        call()
    msg = str(err.value)
    assert name in msg
    assert "\n" not in msg
