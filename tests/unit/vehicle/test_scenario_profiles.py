"""Wheel and rail profiles of the full model from the scenario (issue #5: "user profiles from
a two-column file"): the standard S1002 / 60E1 written to two-column files (mm, z down, the
SIMPACK convention) and read back must give the same contact element as the named profiles;
an inclination of 1:20 against 1:40 must shift the centred contact as the closed form says;
bad input names the field."""

import numpy as np
import pytest

from railregen.config.scenario import scenario_from_dict
from railregen.contact.profiles import standard_profile
from railregen.errors import RailregenInputError
from railregen.vehicle import wheel_rail as wr


def _write(path, profile):
    lines = ["y_mm z_mm"] + [f"{1e3 * y:.6f} {-1e3 * z:.6f}" for y, z in zip(profile.y, profile.z,
                                                                               strict=True)]
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("profiles")
    return (_write(d / "s1002.txt", standard_profile("s1002", "wheel")),
            _write(d / "60e1.txt", standard_profile("60e1", "rail")))


def _col(tab, c):
    """Column c of a contact table, (roll node, branch, row) whatever the element's layout
    (columns last, or before the rows)."""
    return tab[..., c] if tab.shape[-1] == wr.N_COLS else tab[:, :, c, :]


def _centred(**kw):
    """Rolling radius, contact angle and lateral position of the right tread contact of a
    centred wheelset (y = 0, no roll), from the element's tables."""
    args = wr.wheel_rail_args(**kw)
    return wr.nominal_rolling_radius(args), args


def test_files_give_the_standard_contact(files):
    wheel, rail = files
    base = {"model": "full", "length": 300, "run_in": 20}
    named = scenario_from_dict(base)
    from_files = scenario_from_dict({**base, "wheel_profile": str(wheel),
                                     "rail_profile": str(rail)})
    kw_named = named.contact_profiles(0.43)
    kw_files = from_files.contact_profiles(0.43)
    assert set(kw_named) == {"wheel", "rail", "inclination", "gauge"}
    assert kw_named["inclination"] == pytest.approx(1 / 40)
    assert set(kw_files) == {"pair"}
    r_named, a_named = _centred(**kw_named)
    r_files, a_files = _centred(**kw_files)
    # same profiles, sampled at 0.02 mm and written with 1e-6 mm: the same rolling radius
    assert r_files == pytest.approx(r_named, abs=1e-6)
    tab_n, tab_f = a_named[0], a_files[0]
    assert tab_n.shape == tab_f.shape
    valid = _col(tab_n, wr.C_VALID) > 0.5
    np.testing.assert_array_equal(valid, _col(tab_f, wr.C_VALID) > 0.5)
    # the geometry of every tread and flange point: gap, slope, arm, height, radius, angle
    for col, tol in ((wr.C_GAP, 1e-8), (wr.C_SLOPE, 5e-3), (wr.C_ARM, 1e-4),
                     (wr.C_ZREL, 5e-5), (wr.C_RADIUS, 5e-5), (wr.C_ANGLE, 5e-3)):
        assert np.max(np.abs(_col(tab_f, col)[valid] - _col(tab_n, col)[valid])) < tol, col
    # the Hertz constant from the curvatures: the file's (mean over ±0.5 mm of the slope's
    # rate, FILE_CURVATURE_WINDOW) against the definition's exact second derivative; the
    # interpolating spline's z'' of the same file is 30 % off at the median
    tread = valid[:, 0]
    dev = np.abs(_col(tab_f, wr.C_G)[:, 0][tread] / _col(tab_n, wr.C_G)[:, 0][tread] - 1)
    assert np.median(dev) < 0.005 and np.percentile(dev, 99) < 0.05


def test_inclination_moves_the_contact(files):
    """A steeper rail cant (1:20) turns the rail head outward by Δθ = 1/20 − 1/40 about a point
    below its crown: the centred S1002 contact moves towards the field side, and the rolling
    radius at the centred position changes; 0 (upright) moves it the other way."""
    r = {}
    for cant in ("1/40", "1/20", "0"):
        sc = scenario_from_dict({"model": "full", "rail_inclination": cant})
        r[cant] = _centred(**sc.contact_profiles(0.43))[0]
    assert r["1/20"] != pytest.approx(r["1/40"], abs=1e-6)
    assert r["0"] != pytest.approx(r["1/40"], abs=1e-6)
    # the rolling radius at the tape circle is 0.43 m; the offsets stay below a millimetre
    assert all(abs(x - 0.43) < 1e-3 for x in r.values())
    assert np.sign(r["1/20"] - r["1/40"]) == -np.sign(r["0"] - r["1/40"])


def test_bad_profiles_name_the_field(tmp_path):
    with pytest.raises(RailregenInputError, match=r"wheel_profile = .*does not exist"):
        scenario_from_dict({"model": "full", "wheel_profile": str(tmp_path / "none.prw")})
    bad = tmp_path / "bad.txt"
    bad.write_text("0 0\n1 1\nabc 2\n")
    with pytest.raises(RailregenInputError, match=r"rail_profile = .*bad\.txt"):
        scenario_from_dict({"model": "full", "rail_profile": str(bad)})
    # issue #5 acceptance 7: a profile file that is not monotone, named with its row
    y = np.linspace(-60.0, 60.0, 41)
    zig = tmp_path / "zigzag.txt"
    zig.write_text("\n".join(f"{v:.3f} {0.01 * v * v:.4f}" for v in np.r_[y[:20], y[18], y[20:]]))
    with pytest.raises(RailregenInputError,
                       match=r"wheel_profile = .*zigzag\.txt.*not monotone at row 21"):
        scenario_from_dict({"model": "full", "wheel_profile": str(zig)})
    with pytest.raises(RailregenInputError, match=r"rail_inclination = '1/5'.*out of range"):
        scenario_from_dict({"model": "full", "rail_inclination": "1/5"})
    with pytest.raises(RailregenInputError, match=r"gauge"):
        scenario_from_dict({"model": "full", "gauge": 2.0})
