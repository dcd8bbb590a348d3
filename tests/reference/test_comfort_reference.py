"""Ride comfort (railregen.analysis.comfort) against values from outside the code.

Sources: shared/reference.md §2 (tags [V]/[S]/[M]/[C]), the ISO 2631-1 Table 3 transcription
that reference.md §2d cites (index id 70254740123), seed 001 Table 6, and closed forms.
"""

import numpy as np
import pytest
from scipy import signal

from railregen.analysis import comfort

TEST_FREQUENCIES = np.array([0.5, 1, 2, 4, 6.3, 8, 10, 16, 20, 31.5, 50, 80])

# reference.md §2d "Weighting test vectors [C]" (|W|, printed to 4 decimals).
REFERENCE_VECTORS = {
    "Wb": [0.3354, 0.3911, 0.4367, 0.8218, 1.0309, 1.0559, 1.0484, 0.9183, 0.7979, 0.5309,
           0.3239, 0.1740],
    "Wb_bs6841": [0.3342, 0.3853, 0.4173, 0.8891, 1.0546, 1.0251, 0.9745, 0.8103, 0.7076,
                  0.4923, 0.3126, 0.1715],
    "Wc": [0.8431, 0.9910, 1.0117, 1.0238, 0.9743, 0.8909, 0.7762, 0.5118, 0.4088, 0.2560,
           0.1561, 0.0844],
    "Wd": [0.8528, 1.0110, 0.8902, 0.5119, 0.3231, 0.2531, 0.2017, 0.1254, 0.1002, 0.0632,
           0.0388, 0.0211],
    "Wk": [0.4182, 0.4825, 0.5314, 0.9672, 1.0544, 1.0364, 0.9884, 0.7687, 0.6359, 0.4048,
           0.2458, 0.1324],
}


@pytest.mark.parametrize("weighting", sorted(REFERENCE_VECTORS))
def test_weighting_matches_reference_test_vectors(weighting):
    # Vectors are printed to 4 decimals: rounding allows 5e-5; 6e-5 leaves float slack.
    # They were computed by reference.md's author from the §2a parameters, so this checks
    # our block cascade reproduces an independent computation of the same formulas.
    got = comfort.weighting_response(TEST_FREQUENCIES, weighting)
    np.testing.assert_allclose(got, REFERENCE_VECTORS[weighting], rtol=0, atol=6e-5)


# ISO 2631-1 Table 3 third-octave values as transcribed in index id 70254740123
# ("transcription, not authoritative"); an independent source for the formulas themselves.
ISO_FREQUENCIES = np.array([0.5, 0.63, 0.8, 1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8, 10,
                            12.5, 16, 20, 25, 31.5, 40, 50])
ISO_WK = np.array([0.418, 0.459, 0.477, 0.482, 0.484, 0.494, 0.531, 0.631, 0.804, 0.967,
                   1.039, 1.054, 1.036, 0.988, 0.902, 0.768, 0.636, 0.513, 0.405, 0.314, 0.246])
ISO_WD = np.array([0.853, 0.944, 0.992, 1.011, 1.008, 0.968, 0.890, 0.776, 0.642, 0.512,
                   0.409, 0.323, 0.253, 0.201, 0.160, 0.125, 0.099, 0.079, 0.062, 0.048, 0.037])


def test_wk_matches_iso_2631_table_transcription():
    # 3-decimal table: rounding 5e-4, plus 5e-4 for the transcription. Observed max 7e-4.
    got = comfort.weighting_response(ISO_FREQUENCIES, "Wk")
    np.testing.assert_allclose(got, ISO_WK, rtol=0, atol=1e-3)


def test_wd_matches_iso_2631_table_transcription_up_to_16_hz():
    # Same tolerance as Wk. Above 16 Hz the transcribed Wd runs 0.001-0.002 below the
    # filter (e.g. 50 Hz: 0.037 vs 0.0388); the file itself warns its tail is least
    # trustworthy and reference.md §2d found its 63/80 Hz entries wrong, so it is not used.
    band = ISO_FREQUENCIES <= 16.0
    got = comfort.weighting_response(ISO_FREQUENCIES[band], "Wd")
    np.testing.assert_allclose(got, ISO_WD[band], rtol=0, atol=1e-3)


def test_wb_upward_step_limits():
    # reference.md §2a: the step gain is K = 0.4 at DC and K (f6/f5)^2 = 1.024 at HF.
    # The band limits are removed by evaluating the step parameters on their own.
    par = comfort.weighting_parameters("Wb")
    assert par.k == pytest.approx(0.4)
    assert par.k * (par.f6 / par.f5) ** 2 == pytest.approx(1.024)


def _steady_state_gain(weighting, fs, frequency, settle=10.0, measure=10.0):
    """Amplitude ratio of a sine through the single-pass filter, after settling."""
    t = np.arange(int(round((settle + measure) * fs))) / fs
    phase = 2 * np.pi * frequency * t
    y = comfort.apply_weighting(np.sin(phase), fs, weighting)
    keep = t >= settle  # `measure` holds a whole number of periods for all test frequencies
    s, c = np.sin(phase[keep]), np.cos(phase[keep])
    a, b = 2 * np.mean(y[keep] * s), 2 * np.mean(y[keep] * c)
    return np.hypot(a, b)


# (fs [Hz], tolerance up to 20 Hz, tolerance 31.5-80 Hz): relative. The bilinear transform
# compresses the frequency axis towards fs/2; with pre-warped corners the error measured
# for Wb/Wd/Wc is < 0.5 % up to 20 Hz at 500 Hz and grows to 5.6 % at 80 Hz (1.4 % at 1 kHz).
SINE_CASES = [(500.0, 6e-3, 6e-2), (1000.0, 2e-3, 1.5e-2)]


@pytest.mark.parametrize("weighting", ["Wb", "Wc", "Wd", "Wb_bs6841"])
@pytest.mark.parametrize(("fs", "tol_low", "tol_high"), SINE_CASES)
def test_single_pass_filter_gain_on_sines_matches_analogue_weighting(
    weighting, fs, tol_low, tol_high
):
    analogue = comfort.weighting_response(TEST_FREQUENCIES, weighting)
    measured = np.array([_steady_state_gain(weighting, fs, f) for f in TEST_FREQUENCIES])
    error = np.abs(measured / analogue - 1)
    low = TEST_FREQUENCIES <= 20
    assert error[low].max() < tol_low
    assert error[~low].max() < tol_high
    # The time-domain measurement itself agrees with the digital filter's own response.
    digital = comfort.weighting_response(TEST_FREQUENCIES, weighting, fs=fs)
    np.testing.assert_allclose(measured, digital, rtol=1e-5)


def _sine(amplitude, frequency, fs, duration):
    t = np.arange(int(round(duration * fs))) / fs
    return amplitude * np.sin(2 * np.pi * frequency * t)


def test_nmv_of_sines_equals_closed_form():
    # Weighted r.m.s. of A sin(2πft) is A |W(f)| / sqrt(2) in every 5 s window (whole
    # periods), so N_MV = 6 sqrt(sum over axes). Tolerance 0.1 %: digital filter error at
    # <= 4 Hz is < 0.03 % and the start-up transient is excluded by a 5 s run-in.
    fs, duration = 500.0, 65.0
    cases = {"x": (0.3, 1.0, "Wd"), "y": (0.2, 2.0, "Wd"), "z": (0.5, 4.0, "Wb")}
    signals = {f"acceleration_{ax}": _sine(a, f, fs, duration) for ax, (a, f, _) in cases.items()}
    expected_p95 = {
        ax: a * float(comfort.weighting_response(f, w)) / np.sqrt(2)
        for ax, (a, f, w) in cases.items()
    }
    result = comfort.nmv_simplified(fs, run_in=5.0, **signals)
    expected = 6 * np.sqrt(sum(v**2 for v in expected_p95.values()))
    assert result.nmv == pytest.approx(expected, rel=1e-3)
    for ax, value in expected_p95.items():
        assert result.a_p95[ax] == pytest.approx(value, rel=1e-3)
    assert result.n_windows == 12
    assert not result.vertical_only


def test_nmv_vertical_part_and_95th_percentile_of_varying_windows():
    # 20 windows with amplitudes 0.05, 0.10, ..., 1.00 m/s^2 at 8 Hz: the 95th percentile
    # (linear interpolation, numpy default) of A_k |Wb(8 Hz)| / sqrt(2), times 6.
    fs = 500.0
    amplitudes = 0.05 * np.arange(1, 21)
    z = np.concatenate([np.zeros(int(5 * fs))] + [_sine(a, 8.0, fs, 5.0) for a in amplitudes])
    result = comfort.nmv_simplified(fs, acceleration_z=z, run_in=5.0)
    wb8 = float(comfort.weighting_response(8.0, "Wb"))
    expected = 6 * np.percentile(amplitudes * wb8 / np.sqrt(2), 95)
    # 0.2 %: filter transients at the amplitude changes (observed 0.015 %).
    assert result.nmv == pytest.approx(expected, rel=2e-3)
    assert result.vertical_only and result.axes == ("z",)
    assert any("vertical part only" in note for note in result.notes)


def test_continuous_comfort_of_sine_equals_weighted_rms():
    fs, a, f = 500.0, 0.4, 2.5
    time, c_c = comfort.continuous_comfort(_sine(a, f, fs, 30.0), fs, axis="y")
    settled = time >= 10.0  # 5 s window wholly after a 5 s settling time
    expected = a * float(comfort.weighting_response(f, "Wd")) / np.sqrt(2)
    # 5 s holds 12.5 periods: a half period adds up to 1/(2π·12.5·2) ≈ 0.6 % ripple.
    np.testing.assert_allclose(c_c[settled], expected, rtol=8e-3)


# seed 001 Table 6 (BS EN 12299:2009): bounds 1.5 / 2.5 / 3.5 / 4.5.
@pytest.mark.parametrize(
    ("nmv", "label"),
    [
        (0.0, "very comfortable"),
        (1.4999, "very comfortable"),
        (1.5, "comfortable"),
        (1.97, "comfortable"),  # seed 001 Table 7 values (1.96-2.01) are rated comfortable
        (2.4999, "comfortable"),
        (2.5, "medium"),
        (3.4999, "medium"),
        (3.5, "uncomfortable"),
        (4.4999, "uncomfortable"),
        (4.5, "very uncomfortable"),
        (9.0, "very uncomfortable"),
    ],
)
def test_comfort_scale_seed001_table6(nmv, label):
    assert comfort.comfort_scale(nmv) == label


def test_sperling_gb5599_reference_test_vector():
    # reference.md §2c(i) [C]: vertical sine 0.1 m/s^2 at 2 Hz gives W = 1.7138 (4 decimals).
    w = comfort.sperling_index(_sine(0.1, 2.0, 200.0, 20.0), 200.0, method="gb5599")
    assert w == pytest.approx(1.7138, abs=1e-4)


@pytest.mark.parametrize("direction", ["vertical", "lateral"])
@pytest.mark.parametrize(("amplitude", "frequency"), [(0.2, 1.0), (0.5, 4.0), (0.3, 8.0),
                                                      (1.0, 16.0), (0.1, 30.0)])
def test_sperling_of_sine_equals_closed_forms(direction, amplitude, frequency):
    fs = 200.0
    a = _sine(amplitude, frequency, fs, 20.0)
    factor = float(comfort.sperling_frequency_factor(frequency, direction))
    gb_closed = 3.57 * (amplitude**3 * factor / frequency) ** 0.1
    # Sine on an FFT line, rectangular window: exact amplitude, so only rounding remains.
    gb = comfort.sperling_index(a, fs, direction=direction, method="gb5599")
    assert gb == pytest.approx(gb_closed, rel=1e-9)
    b = float(comfort.sperling_weighting(frequency, direction))
    uic_closed = (100 * amplitude * b) ** 0.3
    # Welch/Hann spreads the line over 3 bins (±0.2 Hz) where B varies: 0.1 % on Wz.
    uic = comfort.sperling_index(a, fs, direction=direction, method="uic513")
    assert uic == pytest.approx(uic_closed, rel=1e-3)


def test_sperling_bz_reference_values():
    # reference.md §2c(ii) [C], printed to 4 decimals.
    f = [0.5, 1, 2, 4, 6, 10, 20]
    expected = [0.3366, 0.4891, 0.6101, 0.7728, 0.7921, 0.4930, 0.2140]
    np.testing.assert_allclose(comfort.sperling_weighting(f), expected, rtol=0, atol=6e-5)
    np.testing.assert_allclose(
        comfort.sperling_weighting(f, "lateral"), 1.25 * np.array(expected), rtol=0, atol=1e-4
    )


def test_sperling_gb5599_and_uic513_forms_agree_from_1_to_10_hz():
    # Two published approximations of Sperling's curve; for sines their closed forms agree
    # within 1.2 % from 1 to 10 Hz (3.5 % at 0.5 Hz, where Welch leakage across the band
    # edge also cuts the 'uic513' value) and part above 20 Hz (GB's F = 1 is flat).
    fs = 200.0
    for frequency in [1.0, 2.0, 4.0, 8.0, 10.0]:
        a = _sine(0.5, frequency, fs, 20.0)
        gb = comfort.sperling_index(a, fs, method="gb5599")
        uic = comfort.sperling_index(a, fs, method="uic513")
        assert uic == pytest.approx(gb, rel=0.015)


@pytest.mark.parametrize("weighting", ["Wb", "Wc", "Wd", "Wb_bs6841"])
def test_time_domain_weighted_rms_equals_psd_integral(weighting):
    # Third method (Parseval): r.m.s. of the single-pass filtered random record against
    # sqrt(∫|W|² G_a df) with G_a the Welch PSD of the same unweighted record. Noise is
    # low-passed at 30 Hz, where the digital filter is within 0.5 % of the analogue one;
    # Welch leakage and resolution (0.05 Hz) add a little. Observed <= 0.32 %; tolerance 1 %.
    fs = 500.0
    rng = np.random.default_rng(12299)
    x = signal.sosfilt(signal.butter(8, 30.0, fs=fs, output="sos"), rng.standard_normal(100_000))
    settle = int(10 * fs)
    time_domain = comfort.rms(comfort.apply_weighting(x, fs, weighting)[settle:])
    f, g = signal.welch(x[settle:], fs=fs, nperseg=int(20 * fs))
    assert time_domain == pytest.approx(comfort.weighted_rms_from_psd(f, g, weighting), rel=1e-2)
