"""Ctrl-C at every moment of a command, and SIGKILL while writing (issue 13, acceptance 3).

The moments: start and compute of ``run`` (real processes of the ``railregen`` script), writing
(``run`` in process, the NetCDF writer interrupted), a sweep and a study (real processes, after
at least one run has finished), and SIGKILL while ``run`` writes its results. A real process
gets SIGINT to its process group, as a terminal sends it, once it shows (in a file it writes,
or a line on stderr) that it has reached the moment: no fixed wait, whatever the machine's
speed. What must hold: one line on stderr, exit status 130, no traceback, and no folder that
looks like a finished result: a staged command leaves nothing (or, after SIGKILL, only its
hidden ``.NAME.*.partial`` staging folder, which the next run of the same command removes); a
sweep or study keeps its finished runs, has no table or report, and the rerun resumes from them.
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from railregen.cli import app
from railregen.io import STAGE_OWNER

runner = CliRunner()
ROOT = Path(__file__).resolve().parents[3]
SWEEP_SPEC = ROOT / "examples" / "sweep_speed_track.yaml"
INTERRUPTED = 130


def _start(args, cwd, console_script=False, **popen):
    """The CLI in a new process group of its own (so that the group can be signalled): the
    ``railregen`` console script (whose early Ctrl-C handler covers its imports), or
    ``python -c``; stdout and stderr piped unless ``popen`` says otherwise."""
    if console_script:
        exe = Path(sys.executable).with_name("railregen")
        if not exe.exists():
            pytest.skip("the railregen console script is not installed next to this Python")
        cmd = [str(exe)]
    else:
        cmd = [sys.executable, "-c", "from railregen.cli import app; app()"]
    popen = {"stdout": subprocess.PIPE, "stderr": subprocess.PIPE, **popen}
    return subprocess.Popen([*cmd, *args], cwd=cwd, text=True, start_new_session=True,
                            preexec_fn=default_sigint, **popen)


def default_sigint():
    """In the child before it runs: SIGINT to its default action. A test run started in the
    background of a non-interactive shell inherits SIGINT ignored (POSIX job control), which
    Python then keeps ignoring: the command would finish instead of being interrupted
    (measured: all four Ctrl-C tests of a clean clone run by ``nohup … &``)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _finished_runs(out: Path) -> list[Path]:
    return sorted(p for p in out.rglob("runs/*.json") if not p.name.endswith(".error.json"))


def _wait_for(condition, proc, what, timeout=180.0):
    deadline = time.monotonic() + timeout
    while not condition():
        if proc.poll() is not None:
            out, err = proc.communicate()
            pytest.fail(f"the command ended (exit {proc.returncode}) before {what}: "
                        f"{(err or '')[-2000:]!r}")
        if time.monotonic() > deadline:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
            pytest.fail(f"no {what} within {timeout:.0f} s")
        time.sleep(0.005)


def _interrupt(proc):
    """SIGINT to the whole process group, as Ctrl-C in a terminal; the output after it."""
    os.killpg(proc.pid, signal.SIGINT)
    try:
        out, err = proc.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        pytest.fail("the command did not end within 120 s of Ctrl-C")
    return out, err


# 20 km with PSRDs (≈ 206 s simulated, several seconds even at real-time factor 50): still
# running when the signal comes, on any machine
LONG_RUN = ["run", "--damper", "psrd", "--length", "20000", "--out", "run-sigint"]
IMPORT_TIME = "import time:"


def _assert_interrupted_with_nothing_written(proc, out, err, cwd):
    assert proc.returncode == INTERRUPTED, (out, err)
    assert err.strip() == "interrupted; nothing written", err
    assert "Traceback" not in out + err
    assert os.listdir(cwd) == []


def _importing_numpy(stderr: str) -> bool:
    """Whether the import-time profile (``PYTHONPROFILEIMPORTTIME``: one stderr line per
    finished import) shows a module of numpy, the first import after the CLI's early Ctrl-C
    handler is in place."""
    modules = (ln.rsplit("|", 1)[-1].strip() for ln in stderr.splitlines()
               if ln.startswith(IMPORT_TIME))
    return any(m.split(".")[0] == "numpy" for m in modules)


def test_ctrl_c_at_start_is_one_line_and_exit_130(tmp_path):
    """SIGINT while the console script imports numpy, numba and scipy: as soon as its
    import-time profile, written to a file, shows numpy (the profile lines aside, stderr is
    the one line)."""
    cwd, log = tmp_path / "cwd", tmp_path / "stderr.txt"
    cwd.mkdir()
    env = {**os.environ, "PYTHONPROFILEIMPORTTIME": "1"}
    with log.open("w") as stderr:
        proc = _start(LONG_RUN, cwd, console_script=True, stderr=stderr, env=env)
    _wait_for(lambda: _importing_numpy(log.read_text()), proc, "the import of numpy")
    out, _ = _interrupt(proc)
    err = "\n".join(ln for ln in log.read_text().splitlines() if not ln.startswith(IMPORT_TIME))
    _assert_interrupted_with_nothing_written(proc, out, err, cwd)


def test_ctrl_c_while_run_computes_is_one_line_and_exit_130(tmp_path):
    """SIGINT once the run's staging folder records its owner: past the checks, inside the
    staged block (the compile or the integration)."""
    proc = _start(LONG_RUN, tmp_path, console_script=True)
    stage = f".{LONG_RUN[-1]}.*.partial/{STAGE_OWNER}"
    _wait_for(lambda: any(tmp_path.glob(stage)), proc, "the run's staging folder")
    out, err = _interrupt(proc)
    _assert_interrupted_with_nothing_written(proc, out, err, tmp_path)


def test_ctrl_c_while_run_writes_leaves_nothing(tmp_path, monkeypatch):
    import railregen.vehicle.report as vreport

    real = vreport.write_netcdf
    calls = []

    def interrupted(ds, path):
        calls.append(Path(path).name)
        if len(calls) == 2:  # the first file written, the second being written
            raise KeyboardInterrupt
        return real(ds, path)

    monkeypatch.setattr(vreport, "write_netcdf", interrupted)
    monkeypatch.chdir(tmp_path)
    res = runner.invoke(app, ["run", "--length", "300", "--out", "run"])
    assert res.exit_code == INTERRUPTED, res.output
    assert res.output.strip() == "interrupted; nothing written"
    assert len(calls) == 2, calls
    assert os.listdir(tmp_path) == []


@pytest.mark.slow
def test_ctrl_c_during_a_sweep_keeps_the_finished_runs_and_the_rerun_resumes(tmp_path):
    out = tmp_path / "sweep"
    proc = _start(["sweep", str(SWEEP_SPEC), "--out", str(out), "--workers", "1"], tmp_path)
    _wait_for(lambda: _finished_runs(out), proc, "a finished run")
    out_text, err = _interrupt(proc)
    assert proc.returncode == INTERRUPTED, (out_text, err)
    assert "Traceback" not in out_text + err
    last = err.strip().splitlines()[-1]
    kept = len(_finished_runs(out))
    assert last == f"interrupted; {kept} finished runs kept", err
    assert kept >= 1
    # nothing that looks like a finished sweep: no report, and the KPI table (refreshed while
    # a sweep runs, and on its way out) marks the runs not done as pending
    assert not (out / "report.html").exists()
    table = pd.read_parquet(out / "kpis.parquet")
    assert (table["status"] == "ok").sum() == kept
    assert (table["status"] == "pending").sum() == len(table) - kept > 0
    # every kept run is whole (its results beside its summary)
    assert all(p.with_suffix(".nc").is_file() for p in _finished_runs(out))
    rerun = runner.invoke(app, ["sweep", str(SWEEP_SPEC), "--out", str(out), "--workers", "0"])
    assert rerun.exit_code == 0, rerun.output
    assert (pd.read_parquet(out / "kpis.parquet")["status"] == "ok").all()
    assert f"skipped {kept} already on disk" in rerun.output, rerun.output


@pytest.mark.slow
def test_ctrl_c_during_a_study_keeps_the_finished_runs(tmp_path):
    out = tmp_path / "study"
    proc = _start(["study", "psrd", "--size", "smoke", "--out", str(out), "--workers", "1"],
                  tmp_path)
    _wait_for(lambda: _finished_runs(out), proc, "a finished run")
    out_text, err = _interrupt(proc)
    assert proc.returncode == INTERRUPTED, (out_text, err)
    assert "Traceback" not in out_text + err
    kept = len(_finished_runs(out))
    assert err.strip().splitlines()[-1] == f"interrupted; {kept} finished runs kept", err
    assert kept >= 1
    assert not (out / "report.html").exists()
    assert all(p.with_suffix(".nc").is_file() for p in _finished_runs(out))


@pytest.mark.slow
def test_sigkill_while_run_writes_leaves_only_its_staging_folder(tmp_path):
    # 3 km with PSRDs: ≈ 57 MB of results, written for long enough to be caught
    args = ["run", "--damper", "psrd", "--length", "3000", "--out", "killed"]
    proc = _start(args, tmp_path)

    def writing():
        return any(p.is_dir() and any(p.iterdir())
                   for p in tmp_path.glob(".killed.*.partial"))

    _wait_for(writing, proc, "the results being written")
    os.killpg(proc.pid, signal.SIGKILL)
    proc.communicate()
    assert not (tmp_path / "killed").exists()
    left = [p.name for p in tmp_path.iterdir()]
    assert len(left) == 1 and left[0].startswith(".killed.") and left[0].endswith(".partial")
    # the next run of the same command removes the dead run's staging folder and finishes
    res = runner.invoke(app, [*args[:-3], "300", "--out", str(tmp_path / "killed")])
    assert res.exit_code == 0, res.output
    assert (tmp_path / "killed" / "summary.json").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["killed"]


def test_only_dead_runs_staging_folders_are_removed(tmp_path):
    import socket

    from railregen.io import STAGE_OWNER, remove_dead_stages

    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True).stdout.strip()
    owners = {"alive": f"{socket.gethostname()} {os.getpid()}",
              "dead": f"{socket.gethostname()} {dead}",
              "elsewhere": f"another-host {dead}", "unknown": None}
    for name, owner in owners.items():
        stage = tmp_path / f".out.{name}.partial"
        stage.mkdir()
        (stage / "results.nc").write_bytes(b"x")
        if owner is not None:
            (stage / STAGE_OWNER).write_text(owner)
    (tmp_path / ".other.x.partial").mkdir()  # another output's staging folder
    removed = remove_dead_stages(tmp_path / "out")
    assert [p.name for p in removed] == [".out.dead.partial"]
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        ".other.x.partial", ".out.alive.partial", ".out.elsewhere.partial",
        ".out.unknown.partial"]


def test_after_ctrl_c_unraisable_exceptions_are_not_reported(monkeypatch):
    # an object that Ctrl-C interrupted halfway through its construction is finalised with
    # its attributes missing (h5netcdf's writer: AttributeError in close): Python's report of
    # it, "Exception ignored in: … Traceback", must not follow the command's one line
    import types

    from railregen import clitools

    seen = []
    hook = clitools.QuietAfterInterrupt(seen.append)
    late = types.SimpleNamespace(exc_value=AttributeError("'File' object has no attribute"))
    hook(late)
    assert seen == [late]  # before any Ctrl-C: reported as before
    hook(types.SimpleNamespace(exc_value=KeyboardInterrupt()))
    assert seen == [late]
    monkeypatch.setattr(clitools, "_SIGINT_SEEN", True)
    hook(late)
    assert seen == [late]
    # installed once in front of whatever hook is there
    monkeypatch.setattr(sys, "unraisablehook", seen.append)
    clitools.install_quiet_unraisable_hook()
    clitools.install_quiet_unraisable_hook()
    assert isinstance(sys.unraisablehook, clitools.QuietAfterInterrupt)
    assert sys.unraisablehook.previous == seen.append
