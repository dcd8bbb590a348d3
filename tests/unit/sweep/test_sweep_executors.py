"""Acceptance 1: the same 2 × 2 sweep on the local process pool and on Dask (in-process
LocalCluster, multi-process LocalCluster, and a scheduler + 2 workers started from the ``dask``
CLI on loopback) writes the same run files and KPI table; a Dask worker SIGKILLed mid-sweep
costs only its own run.

Runs are 150 m with linear dampers (a fraction of a second each); each fresh worker process
compiles the solver once (about 10 s), which is most of these tests' time.
"""

import json
import os
import signal
import subprocess
import sys
import threading
import time

import pytest
import yaml

from railregen.sweep.engine import run_sweep
from railregen.sweep.executors import open_executor
from railregen.sweep.worker import THREAD_ENV

SPEC = {"name": "2x2", "base": {"length": 100.0, "run_in": 50.0}, "master_seed": 3,
        "axes": {"speed_kmh": [250, 300], "track": ["china-hsr", "fra-6"]}}


@pytest.fixture(scope="module")
def spec(tmp_path_factory):
    path = tmp_path_factory.mktemp("spec") / "sweep.yaml"
    path.write_text(yaml.safe_dump(SPEC, sort_keys=False))
    return path


@pytest.fixture(scope="module")
def pool(spec, tmp_path_factory):
    """The reference: the sweep on a local pool of 2 workers."""
    out = tmp_path_factory.mktemp("pool")
    result = run_sweep(spec, out, workers=2, progress=False)
    assert (result.table["status"] == "ok").all() and len(result.executed) == 4
    return out, result


@pytest.fixture
def agrees(pool, same_table, same_runs):
    """Assert a sweep into ``out`` ran every point ok, as the local pool's reference did."""
    def check(out, result):
        assert (result.table["status"] == "ok").all(), result.table["error"].tolist()
        assert len(result.executed) == 4
        same_table(pool[1].table, result.table)
        same_runs(pool[0], out)
    return check


def test_dask_in_process_cluster_agrees(spec, agrees, tmp_path, monkeypatch):
    distributed = pytest.importorskip("distributed")
    for name in THREAD_ENV[1:]:  # the pinning plugin runs in this process (processes=False)
        monkeypatch.setenv(name, "1")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  dashboard_address=":0") as cluster:
        result = run_sweep(spec, tmp_path, scheduler=cluster.scheduler_address, progress=False)
    agrees(tmp_path, result)


def test_dask_multiprocess_local_cluster_agrees(spec, agrees, tmp_path):
    # before the fix every run failed in the worker: "Semaphore or Lock <_io.BytesIO ...> not
    # known" (xarray took a distributed lock to encode the NetCDF)
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as cluster:
        result = run_sweep(spec, tmp_path, scheduler=cluster.scheduler_address, progress=False)
    agrees(tmp_path, result)


@pytest.fixture(scope="module")
def cli_cluster(tmp_path_factory):
    """``dask scheduler`` on a free loopback port and ``dask worker --nworkers 2 --nthreads 1``,
    as subprocesses (own sessions); yields (address, Client); all stopped afterwards."""
    distributed = pytest.importorskip("distributed")
    folder = tmp_path_factory.mktemp("cluster")
    info = folder / "scheduler.json"
    dask = [sys.executable, "-m", "dask"]  # the `dask` command of this environment
    log = open(folder / "cluster.log", "w")
    procs = [subprocess.Popen(
        [*dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
         "--scheduler-file", str(info)], stdout=log, stderr=log, start_new_session=True)]
    try:
        deadline = time.monotonic() + 60
        while not info.is_file() or not info.read_text().strip():
            assert procs[0].poll() is None and time.monotonic() < deadline, "no scheduler"
            time.sleep(0.1)
        address = json.loads(info.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        procs.append(subprocess.Popen(
            [*dask, "worker", address, "--nworkers", "2", "--nthreads", "1",
             "--no-dashboard", "--host", "127.0.0.1"], stdout=log, stderr=log,
            start_new_session=True))
        with distributed.Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
            yield address, client
    finally:
        for p in reversed(procs):
            try:
                os.killpg(p.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        for p in reversed(procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        log.close()


def test_dask_cli_cluster_survives_a_killed_worker(spec, agrees, cli_cluster, tmp_path):
    """The first sweep on fresh workers (each compiling for about 10 s in its first run):
    SIGKILL the worker process of a run in progress; the scheduler gives the run to another
    worker (the nanny restarts the killed one) and every run completes."""
    address, client = cli_cluster
    pids = client.run(os.getpid)  # worker address -> its process
    killed = {}

    def kill_a_busy_worker():
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and not killed:
            busy = [w for w, tasks in client.processing().items() if tasks and w in pids]
            if busy:
                time.sleep(1.0)  # well inside the run's compilation
                os.kill(pids[busy[0]], signal.SIGKILL)
                killed[busy[0]] = pids[busy[0]]
            time.sleep(0.02)

    killer = threading.Thread(target=kill_a_busy_worker, daemon=True)
    killer.start()
    result = run_sweep(spec, tmp_path, scheduler=address, progress=False)
    killer.join()
    assert killed, "no worker was busy"
    assert len(result.retried) <= 1  # the scheduler reschedules; the engine retries at most once
    agrees(tmp_path, result)


def test_dask_cli_cluster_agrees(spec, agrees, cli_cluster, tmp_path):
    address, _ = cli_cluster
    result = run_sweep(spec, tmp_path, scheduler=address, progress=False)
    agrees(tmp_path, result)


def test_executor_options_are_checked():
    from railregen.errors import RailregenInputError

    with pytest.raises(RailregenInputError, match="--workers = -1"):
        with open_executor(workers=-1):
            pass
    with pytest.raises(RailregenInputError, match="not used with --scheduler"):
        with open_executor(workers=2, scheduler="tcp://127.0.0.1:1"):
            pass
