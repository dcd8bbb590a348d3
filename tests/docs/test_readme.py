"""Every command and code block of README.md runs (issue 13 "The README is tested"), and so does
the usage sketch of docs/frequency_domain.md.

How: the ```bash blocks of README.md are read line by line; each ``railregen …`` line runs
shortened, by the rules of tests/docs/doc_commands.py (only sizes change; every option the
README names is kept), through typer's CliRunner, in README order, in one temporary folder that
stands for the repository root (``examples/`` linked into it), so the outputs land there and
later commands find earlier outputs (``railregen report sweep/``, the damper YAML written by
``railregen presets psrd > my_damper.yaml``). Each must exit 0, and a command with ``--out``
must fill that folder with records that carry their provenance. The ```python blocks run with
``exec`` in the same folder.

``make demo`` and ``make test`` are not run here: CI runs ``make test`` itself (.ci/run), and
``make demo`` is ``railregen demo --out demo-output`` after the install, whose command
tests/unit/cli/test_demo_cli.py runs; this test only checks that the Makefile has both targets
and that they install with the constraints file.

Time: 231 s for the whole file with warm kernel caches on a 2-core machine at load average 5
(other work running beside it), most of it the three studies (39, 33 and 14 s), the reference
TR-BDF2 run (18 s) and the 3-D runs (8–15 s each); ``pytest --durations=0`` lists each command.
A fresh checkout compiles the numba kernels first (7 min in all, once).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from doc_commands import code_blocks, command_lines, option_index, run_command, work_folder
from typer.testing import CliRunner

from railregen.cli import app

# the commands build on each other's outputs in one folder: under pytest-xdist they run on one
# worker, in this file's order (the Makefile's --dist loadgroup)
pytestmark = pytest.mark.xdist_group("readme")

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
runner = CliRunner()

COMMANDS = [a for a in command_lines(README) if a[0] == "railregen"]


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    """A folder standing for the repository root: ``examples/`` linked in."""
    return work_folder(tmp_path_factory, "readme")


def test_readme_has_the_commands_this_test_runs():
    names = {a[1] for a in COMMANDS if len(a) > 1}
    assert {"rig", "run", "track", "modes", "predict", "sweep", "report", "study", "contact",
            "stability", "presets"} <= names
    others = [a for a in command_lines(README) if a[0] != "railregen"]
    assert others == [["make", "demo"], ["make", "test"]], others


def test_make_targets_exist_and_use_the_constraints():
    makefile = (ROOT / "Makefile").read_text()
    for target in ("demo", "test", "test-newest"):
        assert re.search(rf"^{target}:", makefile, flags=re.M), target
    assert "railregen demo --out demo-output" in makefile
    assert makefile.count("-c constraints.txt") >= 2
    assert "make test" in (ROOT / ".ci" / "run").read_text()


@pytest.mark.parametrize("line", COMMANDS, ids=lambda a: " ".join(a[1:3]))
def test_readme_command_runs(line, work, monkeypatch):
    monkeypatch.chdir(work)
    args = run_command(line, work)
    out = option_index(args, "--out")
    if out is not None and args[out + 1].endswith(".fmu"):   # railregen fmu writes a file
        import json
        import zipfile

        with zipfile.ZipFile(work / args[out + 1]) as fmu:
            assert "modelDescription.xml" in fmu.namelist()
            record = json.loads(fmu.read("resources/provenance.json"))
        assert {"railregen_version", "created_utc"} <= set(record)
    elif out is not None:
        folder = work / args[out + 1]
        assert folder.is_dir() and any(folder.iterdir())
        _check_provenance(folder)


RECORDS = ("summary.json", "load_sweep.json", "prediction.json", "critical_speed.json",
           "sweep.json", "study.json")
"""JSON records that carry the provenance keys (data caches such as a study's extras do not)."""


def _check_provenance(folder: Path) -> None:
    """Every record and NetCDF file of a command's output names version and UTC time."""
    import json

    import xarray as xr

    records = [p for p in folder.rglob("*.json") if p.name in RECORDS
               or p.name.endswith(".key.json") or p.parent.name == "runs"]
    for path in records:
        record = json.loads(path.read_text())
        assert {"railregen_version", "created_utc"} <= set(record), path
    for path in sorted(folder.rglob("*.nc"))[:5]:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            assert {"railregen_version", "created_utc"} <= set(ds.attrs), path


@pytest.mark.parametrize("index", range(len(code_blocks(README, "python"))))
def test_readme_python_block_runs(index, work, monkeypatch):
    monkeypatch.chdir(work)
    exec(compile(code_blocks(README, "python")[index], f"README.md python block {index}",
                 "exec"), {"__name__": "readme"})


def test_frequency_domain_usage_sketch_runs(capsys):
    blocks = code_blocks(ROOT / "docs" / "frequency_domain.md", "python")
    sketch = [b for b in blocks if "modal_analysis" in b]
    assert len(sketch) == 1
    exec(compile(sketch[0], "docs/frequency_domain.md §6", "exec"), {"__name__": "docs"})
    printed = capsys.readouterr().out
    # the numbers the page quotes beside the sketch: carbody 0.050 m/s2 RMS, 16-18 W per damper
    m = re.search(r"carbody RMS a_z ([\d.]+) m/s2, primary damper 1: ([\d.]+) W", printed)
    assert m is not None, printed
    assert abs(float(m.group(1)) - 0.050) < 0.005 and 14.0 < float(m.group(2)) < 19.0


def test_examples_are_what_make_examples_writes(tmp_path):
    """The shipped synthetic inputs are those the script regenerates (byte for byte), and the
    damper YAML is ``railregen presets psrd``."""
    import runpy

    mod = runpy.run_path(str(ROOT / "examples" / "make_examples.py"), run_name="examples")
    for f in mod["main"](tmp_path):
        assert f.read_bytes() == (ROOT / "examples" / f.name).read_bytes(), f.name
    res = runner.invoke(app, ["presets", "psrd"])
    assert res.exit_code == 0
    assert (ROOT / "examples" / "psrd_damper.yaml").read_text() == res.stdout

