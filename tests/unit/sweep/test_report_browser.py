"""The sweep report rendered by a real browser: headless Chromium, no network.

Issue #6 acceptance 5. Chromium (Debian's ``chromium`` package) is installed by ``.ci/run``,
which sets ``RAILREGEN_REQUIRE_BROWSER=1`` so that a missing browser fails there; elsewhere the
test is skipped without one. Every host name resolves to nothing (``--host-resolver-rules``), so
whatever the page shows came from the file itself.
"""

import base64
import os
import re
import shutil
import subprocess

import numpy as np
import pytest
from matplotlib.image import imread
from test_sweep_report import _folder

from railregen.sweep.report import write_sweep_report

BROWSER = shutil.which("chromium") or shutil.which("chromium-browser")
if BROWSER is None and os.environ.get("RAILREGEN_REQUIRE_BROWSER") != "1":
    pytest.skip("headless Chromium not installed (.ci/run installs Debian's chromium)",
                allow_module_level=True)

FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--hide-scrollbars", "--host-resolver-rules=MAP * ~NOTFOUND")
WIDTH, HEIGHT = 1280, 4000


def _chromium(tmp_path, *args):
    assert BROWSER is not None, "chromium is required here (RAILREGEN_REQUIRE_BROWSER=1)"
    cmd = [BROWSER, *FLAGS, f"--user-data-dir={tmp_path / 'profile'}", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=True).stdout


def _colour_fraction(png):
    """Share of the page's pixels that are coloured (not white, grey or black text).

    The report's text and table rules are achromatic; only the embedded plots (viridis maps,
    coloured trend lines) put chroma on the page.
    """
    rgb = imread(png)[..., :3]
    chroma = rgb.max(axis=-1) - rgb.min(axis=-1)
    return float(np.mean(chroma > 0.25))


def _screenshot(tmp_path, page, name):
    png = tmp_path / name
    _chromium(tmp_path, f"--window-size={WIDTH},{HEIGHT}", f"--screenshot={png}",
              page.as_uri())
    return png


def test_report_renders_in_headless_chromium_with_plots_and_tables(tmp_path):
    (tmp_path / "sweep").mkdir()
    folder = _folder(tmp_path / "sweep")
    report = write_sweep_report(folder)
    text = report.read_text()
    # self-contained: no reference leaves the file
    assert not re.findall(r'(?:src|href)="(?!data:|#)[^"]*"', text)

    dom = _chromium(tmp_path, "--dump-dom", report.as_uri())
    # every table of the file reached the DOM: status, axes, efficiency, comfort, failed runs
    assert dom.count("<table") == text.count("<table") == 5
    assert len(re.findall(r'<img src="data:image/png;base64,', dom)) == 5
    for heading in ("Power maps, speed × track", "Efficiency", "Ride comfort", "Trends",
                    "Failed, invalid and pending runs"):
        assert f"<h2>{heading}</h2>" in dom
    assert "RuntimeError: solver gave up" in dom
    assert dom.count("<td>psrd</td>") >= 5    # the efficiency table's rows, parsed

    shown = _colour_fraction(_screenshot(tmp_path, report, "report.png"))

    # the same page with every image's data broken: the browser shows no plot, so the
    # colour measure must collapse (the check above can fail)
    broken = tmp_path / "broken.html"
    broken.write_text(re.sub(r"base64,[A-Za-z0-9+/=]+", "base64," +
                             base64.b64encode(b"not a png").decode(), text))
    missing = _colour_fraction(_screenshot(tmp_path, broken, "broken.png"))
    assert shown > 0.005, shown   # about 0.02: two maps and three trend figures
    assert missing < 0.1 * shown, (missing, shown)
