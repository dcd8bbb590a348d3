"""Whole-process timing of the CLI (issue 12, acceptance 5): cold (an empty numba cache) and
warm (a fresh process after an earlier run) ``railregen run --damper psrd --length 300``, and
the same with ``--model full``.

Each command runs as the user runs it, the ``railregen`` console script in a new process, and
the process's wall time is measured from outside. In the same run, two baselines:

- the import floor, ``python -c "import railregen.cli"`` (numpy, numba, scipy, typer …);
- the same command called in-process from ``python -c`` (``railregen.cli.app()``), where the
  console script's tuning of the garbage collector (paused during the imports, the imported
  modules frozen out of later collections, ``railregen.cli.CONSOLE_SCRIPT``) is off; the
  collector's policy while numba compiles (``railregen.gctuning``) holds in both.

For the 3-D command a third: the console script with ``RAILREGEN_CACHE_DIR=off``, the contact
tables built in the process as before they were cached on disk (``railregen.diskcache``).

The summary's ``compile_time_s`` and ``wall_time_s`` (the integration) are printed beside, and
what is left of the process (imports, model set-up, figures, NetCDF). Every warm figure is the
best and the median of ``--repeat`` processes, interleaved with its baseline, since a shared
machine's speed drifts. Prints figures, asserts nothing. Run: ``python benchmarks/startup.py``
(``--warm-only``: skip the cold runs; ``--repeat 5``).
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

COMMANDS = (
    ("vertical, 8 PSRDs", ["run", "--damper", "psrd", "--length", "300"]),
    ("3-D, 8 PSRDs", ["run", "--model", "full", "--damper", "psrd", "--length", "300"]),
)
TABLES_CACHED = {"3-D, 8 PSRDs"}
"""Commands whose runs read the disk cache of railregen.diskcache (timed with it off too)."""
SCRIPT = Path(sys.executable).with_name("railregen")
IN_PROCESS = ("import sys; sys.argv = ['railregen-in-process'] + sys.argv[1:]; "
              "from railregen.cli import app; app()")


def timed(argv: list[str], env: dict, cwd: Path) -> float:
    """Wall seconds of one process; raises on failure."""
    start = time.perf_counter()
    out = subprocess.run(argv, env=env, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if out.returncode != 0:
        raise RuntimeError(f"{' '.join(argv)} failed:\n{out.stderr[-2000:]}")
    return wall


def command_run(kind: str, args: list[str], env: dict, cwd: Path) -> tuple[float, dict]:
    """One run of ``args`` (``kind``: "script" or "in-process") into a fresh folder: wall
    seconds and the summary."""
    out = cwd / f"out-{kind}"
    shutil.rmtree(out, ignore_errors=True)
    if kind == "script":
        argv = [str(SCRIPT), *args, "--out", str(out)]
    else:
        argv = [sys.executable, "-c", IN_PROCESS, *args, "--out", str(out)]
    wall = timed(argv, env, cwd)
    return wall, json.loads((out / "summary.json").read_text())


def describe(walls: list[float]) -> str:
    return f"best {min(walls):6.2f} s, median {statistics.median(walls):6.2f} s"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--warm-only", action="store_true")
    a = ap.parse_args()
    if not SCRIPT.exists():
        sys.exit(f"no console script at {SCRIPT}: install railregen into this environment")
    work = Path(tempfile.mkdtemp(prefix="railregen-startup-"))
    env = {**os.environ, "NUMBA_CACHE_DIR": str(work / "numba-cache")}
    print(f"python {sys.version.split()[0]}, {os.cpu_count()} cores; {SCRIPT.name} console "
          f"script; numba cache {'shared' if a.warm_only else 'fresh'}")
    if a.warm_only:
        env.pop("NUMBA_CACHE_DIR")
    floor = [timed([sys.executable, "-c", "import railregen.cli"], env, work)
             for _ in range(a.repeat)]
    print(f"import floor (python -c 'import railregen.cli'): {describe(floor)}")
    try:
        for label, args in COMMANDS:
            print(f"\n{label}: railregen {' '.join(args)}")
            if not a.warm_only:
                wall, s = command_run("script", args, env, work)
                print(f"  cold: {wall:6.2f} s (compile {s['compile_time_s']:.2f} s, "
                      f"integration {s['wall_time_s']:.2f} s)")
            script, untuned, uncached, summaries = [], [], [], []
            for _ in range(a.repeat):
                wall, s = command_run("script", args, env, work)
                script.append(wall)
                summaries.append(s)
                untuned.append(command_run("in-process", args, env, work)[0])
                if label in TABLES_CACHED:
                    off = {**env, "RAILREGEN_CACHE_DIR": "off"}
                    uncached.append(command_run("script", args, off, work)[0])
            s = min(summaries, key=lambda s: s["wall_time_s"])
            rest = min(script) - s["wall_time_s"] - s["compile_time_s"]
            print(f"  warm, console script:                 {describe(script)}")
            print(f"  warm, in-process (collector untuned): {describe(untuned)}")
            print(f"  ratio untuned / console script (medians): "
                  f"{statistics.median(untuned) / statistics.median(script):.2f}")
            if uncached:
                print(f"  warm, console script, disk cache off: {describe(uncached)}; ratio "
                      f"{statistics.median(uncached) / statistics.median(script):.2f}")
            print(f"  of the best: integration {s['wall_time_s']:.2f} s, cache load "
                  f"{s['compile_time_s']:.2f} s, the rest (imports {min(floor):.2f} s, set-up, "
                  f"figures, NetCDF) {rest:.2f} s; RTF {s['real_time_factor']:.1f}")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
