"""What runs on a worker: thread pinning and one sweep run.

This module imports only the standard library at the top, so that a process-pool worker can
import it (for its initializer) and pin the thread pools before numpy or numba are loaded.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
import traceback

THREAD_ENV = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
"""Thread-count variables set to 1 in every worker: runs are parallel across workers, so each
worker's numba, OpenMP and BLAS pools get one thread (no oversubscription)."""

WARM_UP_SCENARIO = {"length": 25.0, "run_in": 0.0, "speed_kmh": 200.0}
"""A run of about 0.5 s simulated that loads the solver's numba kernels from the disk cache (or,
the first time after an install, compiles them) before the worker's first sweep run; the runs'
``wall_time_s`` excludes the compile anyway (``compile_time_s``)."""

PARENT_POLL_S = 0.5
"""How often a local pool worker checks that the sweep process that started it still lives."""

_pinned = False
_warm = False


def pin_threads() -> None:
    """One thread per worker for numba, OpenMP and BLAS (idempotent).

    Sets :data:`THREAD_ENV` to 1, which those libraries read when they load, and limits the
    BLAS/OpenMP pools already loaded in this process at run time (``threadpoolctl``). Used as
    the process pool's initializer (before this worker imports numba or numpy) and as a Dask
    worker plugin. Where numba is already imported, ``NUMBA_NUM_THREADS`` is left alone: numba
    re-reads it at every compilation and refuses a new value once its thread pool runs.
    railregen's kernels are serial (no ``prange``), so numba's pool is never used anyway.
    """
    global _pinned
    if _pinned:
        return
    for name in THREAD_ENV:
        if name == "NUMBA_NUM_THREADS" and "numba" in sys.modules:
            continue
        os.environ[name] = "1"
    try:
        from threadpoolctl import threadpool_limits

        threadpool_limits(1)
    except ImportError:  # pragma: no cover - threadpoolctl is a dependency
        pass
    _pinned = True


def watch_parent(parent_pid: int, interval: float = PARENT_POLL_S) -> None:
    """Exit this process soon after ``parent_pid`` (the sweep process) has died.

    A daemon thread compares :func:`os.getppid` with ``parent_pid`` every ``interval``
    seconds: when the parent dies the worker is re-parented (to init or a subreaper) and exits
    at once (``os._exit``, status 70), its run abandoned. Portable, and independent of the
    thread that started the worker (Linux's ``PR_SET_PDEATHSIG`` follows the parent *thread*).
    The thread needs the GIL, which the compiled integrator holds for one chunk of
    simulated time (``railregen.vehicle.run.CHUNK_S``): an orphan exits within a chunk's
    wall time plus ``interval``.
    """
    def watch():
        while os.getppid() == parent_pid:
            time.sleep(interval)
        os._exit(70)

    threading.Thread(target=watch, name="railregen-watch-parent", daemon=True).start()


def init_local_worker(parent_pid: int) -> None:
    """Initializer of a local pool worker: :func:`pin_threads`, :func:`watch_parent`, and
    Ctrl-C ignored.

    A terminal's Ctrl-C reaches the whole process group, the workers too. It is the sweep
    process's to handle: it ends the sweep and kills the workers
    (:meth:`railregen.sweep.executors.LocalPool.abort`), whose runs are unfinished and kept
    nowhere. A worker that took the KeyboardInterrupt itself printed tracebacks of its own on
    the shared stderr. One was the half-built NetCDF writer of the run it was encoding, which
    Python reports from the object's finaliser (``Exception ignored in: <h5netcdf …>``; seen in
    CI, ``test_ctrl_c_during_a_study_keeps_the_finished_runs``). An idle worker, interrupted
    while it waited for its next call, printed its process's traceback.
    """
    pin_threads()
    watch_parent(parent_pid)
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def warm_up() -> None:
    """Compile the vehicle solver in this process (once; see :data:`WARM_UP_SCENARIO`)."""
    global _warm
    if _warm:
        return
    from railregen.config.scenario import scenario_from_dict
    from railregen.vehicle.run import simulate

    simulate(scenario_from_dict(WARM_UP_SCENARIO))
    _warm = True


def execute_run(config_json: str) -> dict:
    """Simulate one validated scenario (its ``model_dump_json``) and summarise it.

    Returns ``{"status": "ok", "summary": dict, "netcdf": bytes}`` (the Dataset encoded by
    :func:`railregen.io.netcdf_bytes`, as :func:`railregen.io.write_netcdf` would write it,
    with no lock across processes: encoding here keeps that cost in the parallel workers, and
    the sweep process only writes the bytes), or, when the simulation raised,
    ``{"status": "failed", "error_type", "error", "traceback"}``: a run's own error is data,
    so the executor reports only failures of the infrastructure.
    """
    import json

    warm_up()
    start = time.perf_counter()
    try:
        from railregen.config.scenario import scenario_from_dict
        from railregen.io import netcdf_bytes
        from railregen.vehicle.run import simulate
        from railregen.vehicle.summary import run_summary

        sc = scenario_from_dict(json.loads(config_json))
        ds = simulate(sc)
        summary = run_summary(ds)
        netcdf = netcdf_bytes(ds)
    except Exception as exc:  # noqa: BLE001 - recorded as the run's error
        return {"status": "failed", "error_type": type(exc).__name__,
                "error": f"{type(exc).__name__}: {exc}".splitlines()[0],
                "traceback": traceback.format_exc(),
                "worker_wall_time_s": time.perf_counter() - start}
    return {"status": "ok", "summary": summary, "netcdf": netcdf,
            "worker_wall_time_s": time.perf_counter() - start}
