"""Track excitation against values from outside the code (issue 3, acceptance 1–3).

Sources: reference.md §1a–§1c test values (computed there from the published coefficients) and
band RMS; closed-form integrals of the rational FRA/German spectra worked out here by partial
fractions; seed 002 Table 3 / seed 001 Table 5 for the curve presets.
"""

import math

import numpy as np
import pytest
from scipy import signal

from railregen.track import geometry as geo
from railregen.track import irregularity as ir

# ---------------------------------------------------------------------------------------------
# Acceptance 1: spectra reproduce reference.md §1 test values to 3 significant figures
# ---------------------------------------------------------------------------------------------

# reference.md §1a, S in cm²/(rad/m)
FRA_TABLE = [  # Ω, S_v class 6, S_v class 5, S_c class 6
    (0.1, 0.83521, 5.1616, 0.16552),
    (0.5, 0.024785, 0.15317, 0.056095),
    (1.0, 0.0034298, 0.021196, 0.011511),
    (2.0, 0.00030778, 0.0019020, 0.0011748),
]

# reference.md §1b, S_v in m²/(rad/m), S_c in rad²/(rad/m)
GERMAN_TABLE = [  # Ω, S_v low, S_v high, S_c low
    (0.1, 3.8118e-5, 1.0210e-4, 3.3573e-6),
    (0.5, 1.1772e-6, 3.1533e-6, 1.1842e-6),
    (1.0, 1.6313e-7, 4.3694e-7, 2.4332e-7),
    (2.0, 1.4644e-8, 3.9225e-8, 2.4842e-8),
]

# reference.md §1c, S in mm²/(1/m) at f = 0.01 and 0.1 1/m
CHINA_TABLE = {
    "vertical": (63.27, 0.4577),
    "alignment": (21.42, 0.3790),
    "cross_level": (10.32, 0.4858),
    "gauge": (2.492, 0.3702),
}

# reference.md §1c, RMS over 2–200 m [mm]
CHINA_RMS_MM = {"vertical": 1.220, "alignment": 0.668, "cross_level": 0.524, "gauge": 0.344}

def same3(value, expected):
    """Equal when both are rounded to 3 significant figures."""
    return float(f"{value:.3g}") == float(f"{expected:.3g}")


@pytest.mark.parametrize(("omega", "sv6", "sv5", "sc6"), FRA_TABLE)
def test_fra_test_values(omega, sv6, sv5, sc6):
    c5, c6 = ir.FRA_CLASSES[5], ir.FRA_CLASSES[6]
    assert same3(float(ir.fra_vertical_psd(omega, c6.a_v)), sv6)
    assert same3(float(ir.fra_vertical_psd(omega, c5.a_v)), sv5)
    assert same3(float(ir.fra_cross_level_psd(omega, c6.a_v, c6.omega_s)), sc6)
    # SI wrapper: cm² → m²
    assert same3(float(ir.fra_psd(omega, "vertical", 6)), sv6 * 1e-4)


@pytest.mark.parametrize(("omega", "svl", "svh", "scl"), GERMAN_TABLE)
def test_german_test_values(omega, svl, svh, scl):
    low, high = ir.GERMAN_LEVELS["low"], ir.GERMAN_LEVELS["high"]
    assert same3(float(ir.german_vertical_psd(omega, low.a_v)), svl)
    assert same3(float(ir.german_vertical_psd(omega, high.a_v)), svh)
    assert same3(float(ir.german_cross_level_psd(omega, low.a_v)), scl)
    # SI wrapper turns the angle into a height difference: × (2b)² = 2.25 m²
    assert same3(float(ir.german_psd(omega, "cross_level", "low")), scl * 2.25)


@pytest.mark.parametrize("component", list(CHINA_TABLE))
def test_china_test_values(component):
    s01, s1 = CHINA_TABLE[component]
    assert same3(float(ir.china_hsr_psd(0.01, component)), s01)
    assert same3(float(ir.china_hsr_psd(0.1, component)), s1)
    # SI wrapper at the same wavelength: per rad/m = per (1/m) / 2π, mm² → m²
    si = float(ir.china_hsr_psd_si(2 * np.pi * 0.1, component))
    assert si == pytest.approx(float(ir.china_hsr_psd(0.1, component)) * 1e-6 / (2 * np.pi),
                               rel=1e-12)
    assert si == pytest.approx(s1 * 1e-6 / (2 * np.pi), rel=1e-3)


@pytest.mark.parametrize("component", list(CHINA_RMS_MM))
def test_china_band_rms(component):
    s = ir.spectrum_set("china-hsr")
    assert (s.wavelength_min, s.wavelength_max) == (2.0, 200.0)
    assert same3(s.rms(component) * 1e3, CHINA_RMS_MM[component])


def test_china_breakpoints_continuous():
    """reference.md §1c: adjacent segments agree to ≤ 0.4 % at every breakpoint."""
    for comp, (breaks, segs) in ir.CHINA_HSR_SEGMENTS.items():
        for b, (a1, n1), (a2, n2) in zip(breaks, segs[:-1], segs[1:], strict=True):
            assert abs((a1 / b**n1) / (a2 / b**n2) - 1) < 0.004, comp


# Closed-form band integrals (partial fractions), independent of the code's quadrature.

def fra_vertical_variance(a, wc, lo, hi, k=0.25):
    """∫ kAΩc²/(Ω²(Ω²+Ωc²)) = kA[−1/Ω − atan(Ω/Ωc)/Ωc]  [cm²]."""
    prim = lambda w: -1 / w - math.atan(w / wc) / wc  # noqa: E731
    return k * a * (prim(hi) - prim(lo))


def fra_cross_variance(a, wc, ws, lo, hi, k=0.25):
    """4kAΩc²/((Ω²+Ωc²)(Ω²+Ωs²)) = 4kAΩc²/(Ωs²−Ωc²)·[1/(Ω²+Ωc²) − 1/(Ω²+Ωs²)]  [cm²]."""
    prim = lambda w: math.atan(w / wc) / wc - math.atan(w / ws) / ws  # noqa: E731
    return 4 * k * a * wc**2 / (ws**2 - wc**2) * (prim(hi) - prim(lo))


def german_vertical_variance(a, wc, wr, lo, hi):
    """AΩc²/((Ω²+Ωr²)(Ω²+Ωc²)) = AΩc²/(Ωc²−Ωr²)·[1/(Ω²+Ωr²) − 1/(Ω²+Ωc²)]  [m²]."""
    prim = lambda w: math.atan(w / wr) / wr - math.atan(w / wc) / wc  # noqa: E731
    return a * wc**2 / (wc**2 - wr**2) * (prim(hi) - prim(lo))


@pytest.mark.parametrize("cls", range(1, 7))
def test_fra_band_rms_closed_form(cls):
    p = ir.FRA_CLASSES[cls]
    s = ir.spectrum_set(f"fra-{cls}")
    lo, hi = 2 * math.pi / 304.8, 2 * math.pi / 1.524
    assert s.band() == pytest.approx((lo, hi))
    var_v = fra_vertical_variance(p.a_v, p.omega_c, lo, hi) * 1e-4
    var_a = fra_vertical_variance(p.a_a, p.omega_c, lo, hi) * 1e-4
    var_c = fra_cross_variance(p.a_v, p.omega_c, p.omega_s, lo, hi) * 1e-4
    assert s.rms("vertical") == pytest.approx(math.sqrt(var_v), rel=1e-6)
    assert s.rms("alignment") == pytest.approx(math.sqrt(var_a), rel=1e-6)
    assert s.rms("cross_level") == pytest.approx(math.sqrt(var_c), rel=1e-5)
    assert s.rms("gauge") == pytest.approx(math.sqrt(var_c), rel=1e-5)


@pytest.mark.parametrize("level", ["low", "high"])
def test_german_band_rms_closed_form(level):
    p = ir.GERMAN_LEVELS[level]
    s = ir.spectrum_set(f"german-{level}")
    lo, hi = 2 * math.pi / 150.0, 2 * math.pi / 1.0
    var = german_vertical_variance(p.a_v, p.omega_c, p.omega_r, lo, hi)
    assert s.rms("vertical") == pytest.approx(math.sqrt(var), rel=1e-6)
    var_a = german_vertical_variance(p.a_a, p.omega_c, p.omega_r, lo, hi)
    assert s.rms("alignment") == pytest.approx(math.sqrt(var_a), rel=1e-6)


# ---------------------------------------------------------------------------------------------
# Acceptance 2: statistics of a synthesised 20 km profile
# ---------------------------------------------------------------------------------------------

SYN_LENGTH = 20_000.0
SYN_SPACING = 0.25
WELCH_SEGMENT = 8192  # 2048 m Hann segments, 50 % overlap → 18 averages
WELCH_EDGE_BINS = 2   # Hann main lobe half-width: the bins next to the band edges leak outside
BANDS_PER_DECADE = 6
MIN_BINS_PER_BAND = 8  # frequency averaging of the Welch estimate ("after averaging")


def band_averaged_ratio(x, psd, lo, hi):
    """Welch estimate / target, averaged in log bands of ≥ 8 Welch bins across [lo, hi]."""
    f, p = signal.welch(x, fs=1 / SYN_SPACING, window="hann", nperseg=WELCH_SEGMENT)
    w, p = 2 * np.pi * f, p / (2 * np.pi)  # per cycle/m → per rad/m (one-sided)
    dw = w[1]
    keep = (w >= lo + WELCH_EDGE_BINS * dw) & (w <= hi - WELCH_EDGE_BINS * dw)
    w, p = w[keep], p[keep]
    target = psd(w)
    n_edges = int(BANDS_PER_DECADE * math.log10(w[-1] / w[0])) + 1
    idx = np.digitize(w, np.geomspace(w[0], w[-1] * 1.0001, n_edges)) - 1
    groups, cur = [], []
    for b in range(n_edges - 1):
        cur += list(np.flatnonzero(idx == b))
        if len(cur) >= MIN_BINS_PER_BAND:
            groups.append(cur)
            cur = []
    if cur:
        groups[-1] += cur
    covered = sum(len(g) for g in groups)
    assert covered == w.size
    return np.array([p[g].mean() / target[g].mean() for g in groups])


@pytest.fixture(scope="module", params=ir.SPECTRUM_NAMES)
def synthesised(request):
    s = ir.spectrum_set(request.param)
    return s, ir.synthesise_irregularity(s, SYN_LENGTH, SYN_SPACING, seed=20240)


def test_synthesis_rms_within_3_percent(synthesised):
    s, irr = synthesised
    theory = ir.theoretical_rms(s)
    comps = irr.components()
    for name in ir.COMPONENTS:
        assert np.std(comps[name]) == pytest.approx(theory[name], rel=0.03), name
    for name, x in irr.signals().items():
        assert np.std(x) == pytest.approx(theory[name], rel=0.03), name


def test_synthesis_welch_within_25_percent(synthesised):
    s, irr = synthesised
    lo, hi = s.band()
    comps = irr.components()
    for name in ir.COMPONENTS:  # cross_level here *is* left − right (components())
        ratio = band_averaged_ratio(comps[name], s.psd[name], lo, hi)
        assert np.all(np.abs(ratio - 1) <= 0.25), (name, ratio)


def test_cross_level_from_left_minus_right(synthesised):
    s, irr = synthesised
    lo, hi = s.band()
    c = irr.left_vertical - irr.right_vertical
    ratio = band_averaged_ratio(c, s.psd["cross_level"], lo, hi)
    assert np.all(np.abs(ratio - 1) <= 0.25), ratio
    gauge = irr.left_lateral - irr.right_lateral
    ratio = band_averaged_ratio(gauge, s.psd["gauge"], lo, hi)
    assert np.all(np.abs(ratio - 1) <= 0.25), ratio


# ---------------------------------------------------------------------------------------------
# Acceptance 3: geometry of the presets (seed 002 Table 3 = seed 001 Table 5)
# ---------------------------------------------------------------------------------------------

SEED_TABLE = {  # radius [m], cant deficiency [mm], transition length [m]
    "c1": (3000, 150, 380), "c2": (7000, 150, 540), "c3": (8000, 135, 500),
    "c4": (9000, 125, 490), "c5": (10000, 115, 430), "c6": (12000, 100, 370),
}


@pytest.mark.parametrize("name", list(SEED_TABLE))
def test_preset_matches_seed_table(name):
    radius, hd_mm, lt = SEED_TABLE[name]
    p = geo.CURVE_PRESETS[name]
    assert (p.radius, round(p.cant_deficiency * 1e3), p.transition_length) == (radius, hd_mm, lt)


@pytest.mark.parametrize("name", list(SEED_TABLE))
def test_preset_lateral_acceleration_equals_cant_deficiency(name):
    radius, hd_mm, _ = SEED_TABLE[name]
    t = geo.preset_track(name)
    g = t.geometry
    mid = g.length / 2
    kappa, cant = g.curvature(mid), g.cant(mid)
    assert float(kappa) == pytest.approx(1 / radius)
    a = float(geo.uncompensated_lateral_acceleration(t.design_speed, kappa, cant))
    expected = 9.81 * (hd_mm / 1000) / 1.5  # g·h_d / 1.5 m
    assert a == pytest.approx(expected, rel=0.01)
    assert t.lateral_acceleration == pytest.approx(expected, rel=0.01)
    assert 0 <= t.applied_cant <= 0.180 + 1e-12


@pytest.mark.parametrize("name", list(SEED_TABLE))
def test_preset_curvature_and_cant_continuous(name):
    g = geo.preset_track(name).geometry
    ds = 0.05
    s = np.arange(0, g.length + ds / 2, ds)
    for arr, rate in ((g.curvature(s), g.curvature_rate(s)), (g.cant(s), g.cant_rate(s))):
        jump = np.max(np.abs(np.diff(arr)))
        assert jump <= np.max(np.abs(rate)) * ds * (1 + 1e-9)
        assert arr[0] == 0 and arr[-1] == pytest.approx(0, abs=1e-15)
