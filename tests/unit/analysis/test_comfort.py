"""Unit tests of railregen.analysis.comfort: behaviour, variants by name, bad input."""

import json

import numpy as np
import pytest

from railregen.analysis import comfort
from railregen.errors import RailregenInputError

FS = 500.0


def _sine(amplitude=0.5, frequency=4.0, fs=FS, duration=12.0):
    t = np.arange(int(round(duration * fs))) / fs
    return amplitude * np.sin(2 * np.pi * frequency * t)


# --- weightings by name ----------------------------------------------------------------------


def test_unknown_weighting_lists_valid_names():
    with pytest.raises(RailregenInputError, match="weighting = 'Wz'.*Wb, Wb_bs6841, Wc, Wd, Wk"):
        comfort.weighting_response(1.0, "Wz")


def test_wp_is_refused_with_the_reason():
    with pytest.raises(RailregenInputError, match="'Wp' is not available.*valid names"):
        comfort.weighting_sos("Wp", FS)


@pytest.mark.parametrize("weighting", sorted(comfort.WEIGHTINGS))
def test_digital_filter_is_stable_and_second_order_sections(weighting):
    sos = comfort.weighting_sos(weighting, 1000.0)
    assert sos.shape[1] == 6
    poles = np.concatenate([np.roots(section[3:]) for section in sos])
    assert np.all(np.abs(poles) < 1.0)


def test_apply_weighting_is_single_pass_causal():
    # A forward-backward (filtfilt) filter would respond before the impulse arrives.
    x = np.zeros(4000)
    x[2000] = 1.0
    y = comfort.apply_weighting(x, FS, "Wb")
    assert np.all(y[:2000] == 0.0)
    assert np.any(y[2000:] != 0.0)


def test_weighting_response_keeps_shape_and_is_zero_at_dc():
    f = np.array([[0.0, 1.0], [10.0, 100.0]])
    h = comfort.weighting_response(f, "Wd")
    assert h.shape == (2, 2)
    assert h[0, 0] == 0.0


def test_prewarped_design_equals_nominal_in_the_high_fs_limit():
    f = np.array([1.0, 8.0, 50.0])
    np.testing.assert_allclose(
        comfort.weighting_response(f, "Wb", fs=20000.0), comfort.weighting_response(f, "Wb"),
        rtol=1e-4,
    )


# --- sampling rate and record checks -----------------------------------------------------------


@pytest.mark.parametrize("fs", [0.0, -500.0, float("nan"), float("inf")])
def test_invalid_fs_is_rejected(fs):
    with pytest.raises(RailregenInputError, match="fs = .*allowed: finite fs > 0 Hz"):
        comfort.apply_weighting(np.zeros(10), fs)


def test_fs_below_band_limit_minimum_says_what_is_needed():
    with pytest.raises(RailregenInputError, match=r"fs = 200 Hz .*100 Hz band limit.*fs >= 400"):
        comfort.weighting_sos("Wd", 200.0)
    comfort.weighting_sos("Wd", comfort.MIN_SAMPLING_RATE_HZ)  # the minimum itself is fine


def test_non_finite_sample_is_named():
    x = np.zeros(100)
    x[7] = np.nan
    with pytest.raises(RailregenInputError, match=r"acceleration\[7\] = nan is not finite"):
        comfort.apply_weighting(x, FS)


def test_two_dimensional_record_is_rejected():
    with pytest.raises(RailregenInputError, match=r"shape \(2, 5\)"):
        comfort.apply_weighting(np.zeros((2, 5)), FS)


def test_record_shorter_than_5_s_window_is_rejected():
    with pytest.raises(
        RailregenInputError, match=r"acceleration_z lasts 4 s .*allowed: >= 5 s \(2500 samples"
    ):
        comfort.nmv_simplified(FS, acceleration_z=np.zeros(2000))


def test_run_in_counts_towards_the_needed_length():
    with pytest.raises(RailregenInputError, match="run_in 5 s"):
        comfort.nmv_simplified(FS, acceleration_z=np.zeros(3000), run_in=5.0)


def test_nmv_needs_an_axis_and_equal_lengths():
    with pytest.raises(RailregenInputError, match="all None"):
        comfort.nmv_simplified(FS)
    with pytest.raises(RailregenInputError, match="lengths differ"):
        comfort.nmv_simplified(FS, acceleration_y=np.zeros(3000), acceleration_z=np.zeros(2600))
    with pytest.raises(RailregenInputError, match="run_in = -1.0"):
        comfort.nmv_simplified(FS, acceleration_z=np.zeros(3000), run_in=-1.0)


@pytest.mark.parametrize("bad", [-0.1, float("nan")])
def test_nmv_from_percentiles_rejects_bad_values(bad):
    with pytest.raises(RailregenInputError, match="a_yp95"):
        comfort.nmv_from_percentiles(0.1, bad, 0.1)


def test_nmv_from_percentiles_formula():
    assert comfort.nmv_from_percentiles(0.3, 0.4, 0.0) == pytest.approx(3.0)
    assert comfort.nmv_from_percentiles(a_zp95=0.25) == pytest.approx(1.5)


# --- r.m.s. helpers ---------------------------------------------------------------------------


def test_window_rms_of_piecewise_levels_and_dropped_tail():
    fs, n = 100.0, 500
    levels = np.array([0.1, 0.4, 0.2])
    x = np.concatenate([lvl * np.where(np.arange(n) % 2, 1.0, -1.0) for lvl in levels])
    x = np.concatenate([x, np.full(123, 9.0)])  # incomplete last window is ignored
    np.testing.assert_allclose(comfort.window_rms(x, fs, 5.0), levels, rtol=1e-12)


def test_moving_rms_times_and_values():
    fs = 10.0
    x = np.zeros(100)
    x[50] = 1.0  # one sample at t = 5.0 s
    time, value = comfort.moving_rms(x, fs, window=1.0, step=0.5)
    assert time[0] == pytest.approx(1.0) and np.diff(time) == pytest.approx(0.5)
    hit = value > 0
    # the sample at index 50 lies in windows ending at indices 51..60 -> t = 5.5 and 6.0
    np.testing.assert_allclose(time[hit], [5.5, 6.0])
    np.testing.assert_allclose(value[hit], np.sqrt(1 / 10))


def test_rms_of_constant():
    assert comfort.rms(np.full(10, -2.0)) == pytest.approx(2.0)


# --- N_MV result ---------------------------------------------------------------------------------


def test_vertical_only_result_says_so_and_serialises():
    result = comfort.nmv_simplified(FS, acceleration_z=_sine(), run_in=2.0)
    assert result.vertical_only and result.axes == ("z",)
    assert result.n_windows == 2
    assert any("vertical part only" in note for note in result.notes)
    assert any("fewer than the 60" in note for note in result.notes)
    summary = json.loads(json.dumps(result.to_dict()))
    assert summary["vertical_only"] is True and set(summary["a_p95_m_s2"]) == {"z"}
    assert summary["label"] == comfort.comfort_scale(result.nmv)


def test_full_result_is_not_vertical_only():
    a = _sine(duration=6.0)
    result = comfort.nmv_simplified(FS, acceleration_x=a, acceleration_y=a, acceleration_z=a)
    assert not result.vertical_only and result.axes == ("x", "y", "z")
    assert not any("partial" in note for note in result.notes)


def test_partial_axes_are_noted():
    a = _sine(duration=6.0)
    result = comfort.nmv_simplified(FS, acceleration_y=a, acceleration_z=a)
    assert any("partial N_MV over axes y, z" in note for note in result.notes)


def test_continuous_comfort_rejects_unknown_axis():
    with pytest.raises(RailregenInputError, match="axis = 'v'.*x, y, z"):
        comfort.continuous_comfort(_sine(), FS, axis="v")


def test_continuous_comfort_output_grid():
    time, c_c = comfort.continuous_comfort(_sine(duration=7.0), FS, axis="z", step=0.5)
    np.testing.assert_allclose(time, [5.0, 5.5, 6.0, 6.5, 7.0])
    assert c_c.shape == time.shape


# --- scales --------------------------------------------------------------------------------------


def test_uic513_scale_variant_and_errors():
    assert comfort.comfort_scale(1.5, "uic513") == "comfortable"
    assert comfort.comfort_scale(4.0, "uic513") == "uncomfortable"
    with pytest.raises(RailregenInputError, match="scale = 'iso'.*en12299, uic513"):
        comfort.comfort_scale(1.0, "iso")
    with pytest.raises(RailregenInputError, match="nmv = -1.0"):
        comfort.comfort_scale(-1.0)


@pytest.mark.parametrize(
    ("w", "label"),
    [(2.49, "excellent"), (2.5, "good"), (2.75, "acceptable"), (3.0, "not acceptable")],
)
def test_sperling_rating_bounds(w, label):
    assert comfort.sperling_rating(w) == label


# --- Sperling input -----------------------------------------------------------------------------


def test_sperling_rejects_unknown_method_direction_and_low_fs():
    a = _sine(fs=200.0, duration=10.0)
    with pytest.raises(RailregenInputError, match="method = 'iso'.*gb5599, uic513"):
        comfort.sperling_index(a, 200.0, method="iso")
    with pytest.raises(RailregenInputError, match="direction = 'z'.*vertical, lateral"):
        comfort.sperling_index(a, 200.0, direction="z")
    with pytest.raises(RailregenInputError, match="fs = 60 Hz .*allowed: fs > 80 Hz"):
        comfort.sperling_index(a, 60.0)
    with pytest.raises(RailregenInputError, match="band = .*0.5 <= low < high <= 40"):
        comfort.sperling_index(a, 200.0, band=(0.2, 40.0))


def test_sperling_factor_outside_table_is_rejected():
    with pytest.raises(RailregenInputError, match="0.5 Hz <= f <= 40 Hz"):
        comfort.sperling_frequency_factor([0.2, 1.0])


def test_sperling_factor_is_nearly_continuous_at_band_joins():
    # GB 5599 bands join at 5.9 and 20 Hz (vertical), 5.4 and 26 Hz (lateral) within 5 %.
    for direction, joins in (("vertical", (5.9, 20.0)), ("lateral", (5.4, 26.0))):
        for f in joins:
            below, above = comfort.sperling_frequency_factor([f - 1e-9, f], direction)
            assert above == pytest.approx(below, rel=0.05)


def test_weighted_rms_from_psd_of_flat_band_and_bad_input():
    f = np.linspace(0.0, 100.0, 10001)
    flat = np.full_like(f, 0.01)
    integrand = comfort.weighting_response(f, "Wd") ** 2 * 0.01
    expected = np.sqrt(np.sum(0.5 * (integrand[1:] + integrand[:-1])) * (f[1] - f[0]))
    assert comfort.weighted_rms_from_psd(f, flat, "Wd") == pytest.approx(expected, rel=1e-12)
    with pytest.raises(RailregenInputError, match="increasing"):
        comfort.weighted_rms_from_psd(f[::-1], flat)
    with pytest.raises(RailregenInputError, match="psd has shape"):
        comfort.weighted_rms_from_psd(f, -flat)
