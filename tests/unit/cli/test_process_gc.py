"""The garbage collector's tuning for short processes (issue 12, acceptance 5): paused while
numba compiles, and in the console script paused during the imports, then the imported
modules frozen out of every later collection. In-process callers (the API, CliRunner) keep
the collector as they set it."""

import gc
import subprocess
import sys

import pytest

import railregen.cli as cli
from railregen.vehicle.solve import gc_paused


@pytest.mark.parametrize("enabled", [True, False])
def test_gc_paused_restores_the_collectors_state(enabled):
    was = gc.isenabled()
    try:
        (gc.enable if enabled else gc.disable)()
        with gc_paused():
            assert not gc.isenabled()
        assert gc.isenabled() is enabled
        with pytest.raises(RuntimeError), gc_paused():
            raise RuntimeError("inside the block")
        assert gc.isenabled() is enabled
        with gc_paused():      # nested: the inner block leaves re-enabling to the outer one
            with gc_paused():
                pass
            assert not gc.isenabled()
        assert gc.isenabled() is enabled
    finally:
        (gc.enable if was else gc.disable)()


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
