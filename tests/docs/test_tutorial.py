"""docs/tutorial.md runs as written (issue 13, "runnable code in the docs"), and its prose
quotes what the code prints; the documentation site builds without warnings.

The ```bash lines run through typer's CliRunner with the README test's size rules
(tests/docs/doc_commands.py: runs of at most 100 m, a sine of 3 cycles, a sweep cut to its
corners, in one process); ``make demo`` is not run (CI runs the install itself). The ```python
blocks run in order in one namespace, in the same temporary folder. The figures the prose
quotes (rig: ≈ 222 W in, 70 W out, 31 %; train: ≈ 18 W in, 4.7 W out per damper) are checked
against what the blocks print, within the spread a different machine's rounding could give
(these are deterministic runs: 2 %).
"""

from __future__ import annotations

import contextlib
import io
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from doc_commands import code_blocks, command_lines, run_command, work_folder

# the commands build on each other's outputs in one folder: under pytest-xdist they run on one
# worker, in this file's order (the Makefile's --dist loadgroup)
pytestmark = pytest.mark.xdist_group("tutorial")

ROOT = Path(__file__).resolve().parents[2]
TUTORIAL = ROOT / "docs" / "tutorial.md"


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    """A folder standing for the repository root: ``examples/`` linked in."""
    return work_folder(tmp_path_factory, "tutorial")


def test_tutorial_commands_run(work, monkeypatch):
    monkeypatch.chdir(work)
    lines = command_lines(TUTORIAL)
    assert [a for a in lines if a[0] != "railregen"] == [["make", "demo"]]
    for line in (a for a in lines if a[0] == "railregen"):
        run_command(line, work)
    assert (work / "tutorial-rig" / "power.png").is_file()
    assert (work / "tutorial-run" / "summary.json").is_file()
    assert (work / "tutorial-sweep" / "report.html").is_file()
    assert "load_resistance" in (work / "my_damper.yaml").read_text()


def test_tutorial_python_runs_and_prints_what_the_text_says(work, monkeypatch):
    monkeypatch.chdir(work)
    namespace = {"__name__": "tutorial"}
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        for i, block in enumerate(code_blocks(TUTORIAL, "python")):
            exec(compile(block, f"docs/tutorial.md python block {i}", "exec"), namespace)
    text = printed.getvalue()
    rig = re.search(r"rig: (\d+) W in, (\d+) W out, efficiency ([\d.]+) %", text)
    assert rig is not None, text
    assert abs(float(rig.group(1)) / 222 - 1) < 0.02 and abs(float(rig.group(2)) / 70 - 1) < 0.02
    assert abs(float(rig.group(3)) - 31.4) < 0.6
    train = re.search(r": ([\d.]+) W in, ([\d.]+) W out, efficiency ([\d.]+) %", text.split(
        "\n", 1)[1])
    assert train is not None, text
    assert abs(float(train.group(1)) / 18 - 1) < 0.05
    assert abs(float(train.group(2)) / 4.7 - 1) < 0.05
    balance = float(re.search(r"energy balance (\S+),", text).group(1))
    assert abs(balance) < 5e-3
    loads = [float(m) for m in re.findall(r"R_load\s+\d+ ohm:\s+([\d.]+) W out", text)]
    forces = [float(m) for m in re.findall(r"peak force (\d+) N\n", text)][-3:]
    # the prose: the output power has a maximum between 5 and 80 ohm; a lower load stiffens
    assert len(loads) == 3 and loads[1] > max(loads[0], loads[2]), loads
    assert forces[0] > forces[1] > forces[2], forces


def test_documentation_site_builds_without_warnings(tmp_path):
    pytest.importorskip("mkdocs")
    pytest.importorskip("mkdocstrings")
    shutil.copy(ROOT / "mkdocs.yml", tmp_path / "mkdocs.yml")
    # the configuration's paths are relative to it: the sources and pages of this checkout
    cfg = (tmp_path / "mkdocs.yml").read_text()
    cfg = cfg.replace("docs_dir: docs", f"docs_dir: {ROOT / 'docs'}")
    cfg = cfg.replace("paths: [src]", f"paths: [{ROOT / 'src'}]")
    (tmp_path / "mkdocs.yml").write_text(cfg)
    res = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-f",
                          str(tmp_path / "mkdocs.yml"), "-d", str(tmp_path / "site")],
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-3000:]
    assert "WARNING" not in res.stderr, res.stderr[-3000:]
    api = (tmp_path / "site" / "api" / "index.html").read_text()
    for name in ("simulate_rig", "simulate", "run_sweep", "check_valve_flow",
                 "regenerative_eval", "nmv_simplified", "Scenario"):
        assert name in api, name
    assert (tmp_path / "site" / "tutorial" / "index.html").is_file()
