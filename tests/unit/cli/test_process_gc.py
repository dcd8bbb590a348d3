"""The garbage collector's tuning for short processes (issue 12, acceptance 5): fewer full
collections while numba compiles (railregen.gctuning), and in the console script no collection
during the imports, then the imported modules frozen out of every later collection. In-process
callers (the API, CliRunner) keep the collector as they set it."""

import gc
import subprocess
import sys

import numba
from numba.core import event

import railregen.cli as cli
from railregen.gctuning import COMPILE_FULL_COLLECTION_EVERY, install_compile_policy


class ThresholdRecorder(event.Listener):
    """Registered after railregen's policy: sees the thresholds it set."""

    def __init__(self):
        self.seen = []

    def on_start(self, ev):
        self.seen.append(("start", gc.get_threshold()))

    def on_end(self, ev):
        self.seen.append(("end", gc.get_threshold()))


def test_full_collections_are_rarer_while_numba_compiles_then_restored():
    assert install_compile_policy() is install_compile_policy()     # once per process
    before = gc.get_threshold()
    recorder = ThresholdRecorder()

    def callee(x):
        return x + 1.0

    inner = numba.njit(callee)

    def caller(x):
        return inner(x) * 2.0       # compiles inner within caller's compile: nested events

    outer = numba.njit(caller)
    with event.install_listener("numba:compile", recorder):
        assert outer(1.0) == 4.0
    assert gc.get_threshold() == before
    starts = [th for kind, th in recorder.seen if kind == "start"]
    assert len(starts) == 2, recorder.seen                          # outer, then inner
    for th in starts:
        assert th[:2] == before[:2]
        assert th[2] == max(before[2], COMPILE_FULL_COLLECTION_EVERY)
    # the inner compile's end leaves the raised threshold to the outer one
    ends = [th for kind, th in recorder.seen if kind == "end"]
    assert ends[0][2] == max(before[2], COMPILE_FULL_COLLECTION_EVERY)


def test_the_solver_package_installs_the_policy_and_railregen_imports_no_numba():
    import railregen.solver  # noqa: F401
    from railregen import gctuning

    assert gctuning._POLICY is not None
    assert gctuning._POLICY in event._registered["numba:compile"]
    # the console script's Ctrl-C handler is installed by railregen.cli, after the package:
    # the package itself must not import numba (or numpy)
    code = "import sys, railregen; print(sorted({'numba', 'numpy'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


def test_the_app_called_in_process_leaves_the_collector_alone():
    from typer.testing import CliRunner

    assert cli.CONSOLE_SCRIPT is False
    frozen = gc.get_freeze_count()
    result = CliRunner().invoke(cli.app, ["--version"])
    assert result.exit_code == 0, result.output
    assert gc.isenabled()
    assert gc.get_freeze_count() == frozen


def test_the_console_script_freezes_its_imports_and_collects_after():
    code = (
        "import gc, sys\n"
        "sys.argv[0] = 'railregen'\n"
        "import railregen.cli as cli\n"
        "assert cli.CONSOLE_SCRIPT and not gc.isenabled(), 'collector runs during imports'\n"
        "try:\n"
        "    cli.app(['--version'])\n"
        "except SystemExit as exc:\n"
        "    assert exc.code in (0, None), exc.code\n"
        "assert gc.isenabled(), 'collector left off'\n"
        # numpy, numba, typer, pydantic: far more than 10^5 tracked objects
        "assert gc.get_freeze_count() > 100_000, gc.get_freeze_count()\n"
        "print('ok')\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().endswith("ok")
