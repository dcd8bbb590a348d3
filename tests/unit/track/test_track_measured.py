"""Unit tests of railregen.track.measured: CSV import, validation, band-pass, resampling."""

import numpy as np
import pytest

from railregen.errors import RailregenInputError
from railregen.track import measured as ms


def write_csv(path, header, rows):
    lines = [",".join(header)] + [",".join(str(v) for v in r) for r in rows]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def sine_rows(n=2001, dx=0.2, wavelength=20.0, amp_mm=2.0):
    x = np.arange(n) * dx
    z = amp_mm * np.sin(2 * np.pi * x / wavelength)
    return x, z, [(f"{a:.6f}", f"{b:.9f}") for a, b in zip(x, z, strict=True)]


def test_units_in_header_mm(tmp_path):
    x, z, rows = sine_rows()
    p = write_csv(tmp_path / "m.csv", ["distance_m", "left_vertical_mm"], rows)
    m = ms.read_irregularity_csv(p)
    assert m.measured == ("left_vertical",)
    assert np.allclose(m.signals["left_vertical"], z * 1e-3)
    assert np.all(m.signals["right_lateral"] == 0)


def test_units_in_brackets_and_flag(tmp_path):
    x, z, rows = sine_rows()
    p = write_csv(tmp_path / "b.csv", ["distance [m]", "right_vertical"], rows)
    m = ms.read_irregularity_csv(p, signal_unit="mm")
    assert np.allclose(m.signals["right_vertical"], z * 1e-3)
    with pytest.raises(RailregenInputError, match="no unit"):
        ms.read_irregularity_csv(p)
    p2 = write_csv(tmp_path / "c.csv", ["distance_m", "right_vertical (cm)"], rows)
    with pytest.raises(RailregenInputError, match="unit flag"):
        ms.read_irregularity_csv(p2, signal_unit="mm")


def test_decreasing_distance_rejected(tmp_path):
    rows = [(0.0, 1.0), (0.1, 1.0), (0.05, 1.0), (0.2, 1.0)]
    p = write_csv(tmp_path / "d.csv", ["distance_m", "left_vertical_mm"], rows)
    with pytest.raises(RailregenInputError) as exc:
        ms.read_irregularity_csv(p)
    msg = str(exc.value)
    assert "distance=0.05" in msg and "row 3" in msg and "strictly increasing" in msg
    assert "\n" not in msg


def test_nan_rejected(tmp_path):
    rows = [(0.0, 1.0), (0.1, "nan"), (0.2, 1.0)]
    p = write_csv(tmp_path / "n.csv", ["distance_m", "left_lateral_mm"], rows)
    with pytest.raises(RailregenInputError, match=r"left_lateral=nan at data row 2.*finite"):
        ms.read_irregularity_csv(p)
    rows = [(0.0, 1.0), (0.1, ""), (0.2, 1.0)]
    p = write_csv(tmp_path / "e.csv", ["distance_m", "left_lateral_mm"], rows)
    with pytest.raises(RailregenInputError, match="left_lateral=nan"):
        ms.read_irregularity_csv(p)


def test_coarse_sampling_rejected(tmp_path):
    rows = [(0.0, 1.0), (0.2, 1.0), (0.5, 1.0)]
    p = write_csv(tmp_path / "s.csv", ["distance_m", "left_vertical_mm"], rows)
    with pytest.raises(RailregenInputError, match=r"distance step=0.3 m.*≤ 0.25 m"):
        ms.read_irregularity_csv(p)


def test_bad_header_and_files(tmp_path):
    p = write_csv(tmp_path / "h.csv", ["distance_m", "twist_mm"], [(0, 1)])
    with pytest.raises(RailregenInputError, match="column='twist_mm'"):
        ms.read_irregularity_csv(p)
    p = write_csv(tmp_path / "k.csv", ["left_vertical_mm"], [(1,)])
    with pytest.raises(RailregenInputError, match="distance column count=0"):
        ms.read_irregularity_csv(p)
    with pytest.raises(RailregenInputError, match="does not exist"):
        ms.read_irregularity_csv(tmp_path / "missing.csv")
    p = write_csv(tmp_path / "r.csv", ["distance_m", "left_vertical_mm"], [(0, 1), (0.1, 1, 3)])
    with pytest.raises(RailregenInputError, match="column count"):
        ms.read_irregularity_csv(p)


def test_resample_to_finer_grid_keeps_sine(tmp_path):
    x, z, rows = sine_rows(dx=0.2)
    p = write_csv(tmp_path / "m.csv", ["distance_m", "left_vertical_mm"], rows)
    r = ms.load_measured_irregularity(p, spacing=0.1)
    assert r.spacing == 0.1 and r.start == 0.0
    truth = 2e-3 * np.sin(2 * np.pi * r.distance / 20.0)
    assert np.max(np.abs(r.left_vertical - truth)) < 2e-3 * 1e-3


def test_bandpass_removes_out_of_band_wave(tmp_path):
    dx = 0.1
    x = np.arange(0, 3000, dx)
    keep = 1e-3 * np.sin(2 * np.pi * x / 20.0)
    long = 5e-3 * np.sin(2 * np.pi * x / 600.0)
    short = 1e-3 * np.sin(2 * np.pi * x / 0.6)
    rows = [(f"{a:.4f}", f"{b:.9e}") for a, b in zip(x, keep + long + short, strict=True)]
    p = write_csv(tmp_path / "bp.csv", ["distance_m", "left_vertical_m"], rows)
    r = ms.load_measured_irregularity(p, spacing=dx, wavelength_min=2.0, wavelength_max=200.0)
    mid = slice(5000, -5000)  # away from the filter's edge transients
    err = r.left_vertical[mid] - keep[mid]
    assert np.sqrt(np.mean(err**2)) < 0.05 * np.sqrt(np.mean(keep[mid] ** 2))


def test_resample_to_coarser_grid_anti_aliased():
    dx = 0.05
    x = np.arange(0, 400, dx)
    z = 1e-3 * np.sin(2 * np.pi * x / 10.0) + 1e-3 * np.sin(2 * np.pi * x / 0.3)
    m = ms.MeasuredIrregularity(x, {"left_vertical": z, "right_vertical": 0 * z,
                                    "left_lateral": 0 * z, "right_lateral": 0 * z},
                                ("left_vertical",))
    r = ms.resample_irregularity(m, spacing=0.25)
    truth = 1e-3 * np.sin(2 * np.pi * r.distance / 10.0)
    inner = slice(200, -200)
    assert np.max(np.abs(r.left_vertical[inner] - truth[inner])) < 0.1e-3


def test_resample_window_validation():
    x = np.arange(0, 10, 0.1)
    m = ms.MeasuredIrregularity(x, {n: 0 * x for n in ("left_vertical", "right_vertical",
                                                         "left_lateral", "right_lateral")}, ())
    with pytest.raises(RailregenInputError, match="length=20"):
        ms.resample_irregularity(m, length=20.0)
    with pytest.raises(RailregenInputError, match="start=-1"):
        ms.resample_irregularity(m, start=-1.0)
    with pytest.raises(RailregenInputError, match="spacing=0.3"):
        ms.resample_irregularity(m, spacing=0.3)
    with pytest.raises(RailregenInputError, match="wavelength_min=5"):
        ms.resample_irregularity(m, wavelength_min=5.0, wavelength_max=1.0)


def test_read_psd_csv(tmp_path):
    f = np.geomspace(0.005, 0.5, 50)
    from railregen.track.irregularity import china_hsr_psd, spectrum_set
    s = china_hsr_psd(f, "vertical")
    rows = [(f"{a:.8e}", f"{b:.8e}") for a, b in zip(f, s, strict=True)]
    p = write_csv(tmp_path / "psd.csv", ["frequency", "vertical"], rows)
    spec = ms.read_psd_csv(p, 2.0, 200.0, frequency_unit="1/m", length_unit="mm")
    ref = spectrum_set("china-hsr").rms("vertical")
    assert spec.rms("vertical") == pytest.approx(ref, rel=0.01)
    p = write_csv(tmp_path / "bad.csv", ["freq", "vertical"], rows)
    with pytest.raises(RailregenInputError, match="header"):
        ms.read_psd_csv(p, 2.0, 200.0)
