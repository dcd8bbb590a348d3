"""Faults of the infrastructure: a lost worker costs only its own run (retried once), a dead
driver takes its local workers with it, and resume uses no file it has not checked."""

import json
import os
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import Executor, Future

import pytest
import xarray as xr

from railregen.sweep.engine import ATTEMPTS, run_sweep
from railregen.sweep.executors import LocalPool, WorkerLost
from railregen.sweep.spec import expand, load_sweep
from railregen.sweep.store import leftover_files

psutil = pytest.importorskip("psutil")

FOUR = {"name": "faults", "master_seed": 3, "base": {"length": 400.0, "run_in": 50.0},
        "axes": {"speed_kmh": [250, 300], "track": ["china-hsr", "fra-6"]}}


def _workers(pid: int) -> list:
    """Pool worker processes started by process ``pid`` (spawn children, not the
    multiprocessing resource tracker)."""
    try:
        children = psutil.Process(pid).children()
    except psutil.NoSuchProcess:
        return []
    out = []
    for c in children:
        try:
            if "spawn_main" in " ".join(c.cmdline()):
                out.append(c)
        except psutil.NoSuchProcess:
            pass
    return out


def test_killed_pool_worker_costs_only_its_own_run(tmp_path, write_spec, same_table,
                                                   same_runs):
    # before: BrokenProcessPool broke the whole pool, and both runs in flight were lost
    spec = write_spec(FOUR)
    killed = []

    def kill_one_worker():
        # kill when the first run has finished: then both workers hold a run (the one that
        # finished has taken the next, the other is still in its first). A fixed wait after
        # the workers started missed on a fast machine with the kernels cached: the victim
        # had finished its runs, and nothing was lost to retry.
        runs = tmp_path / "killed" / "runs"
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not (
                runs.is_dir() and any(p.suffix == ".json" for p in runs.iterdir())):
            time.sleep(0.01)
        victim = _workers(psutil.Process().pid)[0]
        victim.send_signal(signal.SIGKILL)
        killed.append(victim.pid)

    killer = threading.Thread(target=kill_one_worker, daemon=True)
    killer.start()
    result = run_sweep(spec, tmp_path / "killed", workers=2, progress=False)
    killer.join()
    assert killed
    assert (result.table["status"] == "ok").all(), result.table["error"].tolist()
    assert len(result.retried) == 1 and len(result.executed) == 4
    assert "WorkerLost" in next(iter(result.retried.values()))
    reference = run_sweep(spec, tmp_path / "reference", workers=0, progress=False)
    same_table(reference.table, result.table)
    same_runs(tmp_path / "reference", tmp_path / "killed")
    assert leftover_files(tmp_path / "killed") == []


def _marked_large_result(marker: str, size: int) -> bytes:
    """A call that marks the moment it returns ``size`` bytes (sending them back takes a while:
    a run's NetCDF bytes are megabytes)."""
    data = bytes(size)
    open(marker, "w").close()
    return data


def test_worker_killed_while_it_sends_its_result_is_lost_not_waited_for(tmp_path):
    # before: a one-process ProcessPoolExecutor per slot kept its own copy of the result
    # queue's writing end, so a worker killed halfway through sending its result (the OOM
    # killer strikes at the peak memory, which sending is) left half a message there and the
    # pool waited for the rest forever: the sweep hung (measured: killed 0.3 s into sending
    # 400 MB, no outcome within 20 s). Kills before, during and after the send, on any machine
    # speed: each call fails with WorkerLost (or had its whole result), none waits, and the
    # slot's next worker runs the next call.
    size = 300_000_000
    outcomes = []
    pool = LocalPool(1)
    try:
        for k, delay in enumerate((0.0, 0.05, 0.1, 0.2, 0.3, 0.5)):
            marker = tmp_path / f"returned{k}"
            fut = pool.submit(_marked_large_result, str(marker), size)
            deadline = time.monotonic() + 120
            while not marker.exists():
                assert time.monotonic() < deadline and not fut.done(), fut
                time.sleep(0.002)
            time.sleep(delay)
            if fut.done():
                continue  # the result arrived before the kill: nothing to lose
            _workers(os.getpid())[0].kill()
            try:
                outcomes.append(len(fut.result(timeout=60)))  # arrived just before the kill
            except WorkerLost as exc:
                assert "died while running it" in str(exc)
                outcomes.append("lost")
        assert "lost" in outcomes and set(outcomes) <= {"lost", size}, outcomes
        assert pool.submit(len, b"abc").result(timeout=120) == 3
    finally:
        pool.shutdown(wait=False, cancel_futures=True)


def _sigint_ignored() -> bool:
    """Ignored in Python, and blocked since the worker's start (it imports before it can
    ignore anything)."""
    return (signal.getsignal(signal.SIGINT) is signal.SIG_IGN
            and signal.SIGINT in signal.pthread_sigmask(signal.SIG_BLOCK, []))


def _sleep_then_pid(marker: str, seconds: float) -> int:
    open(marker, "w").close()
    time.sleep(seconds)
    return os.getpid()


def _busy_worker(ex, tmp_path, seconds=60.0):
    """Submit a call that sleeps ``seconds`` to ``ex``; once it runs, its future and worker."""
    marker = tmp_path / "running"
    fut = ex.submit(_sleep_then_pid, str(marker), seconds)
    deadline = time.monotonic() + 120
    while not marker.exists():
        assert time.monotonic() < deadline and not fut.done(), fut
        time.sleep(0.01)
    (worker,) = _workers(os.getpid())
    return fut, worker


def test_pool_workers_leave_ctrl_c_to_the_sweep_which_kills_them(tmp_path):
    # a terminal's Ctrl-C reaches every process of the group. A worker that took the
    # KeyboardInterrupt itself printed tracebacks of its own on the shared stderr (once in CI:
    # h5netcdf's half-built writer, reported from its finaliser, beside "interrupted; 1
    # finished runs kept"); so a worker ignores SIGINT, and the sweep process, leaving its
    # executor by the exception, kills the workers instead of waiting for their runs
    from railregen.sweep.executors import open_executor

    start = None
    with pytest.raises(KeyboardInterrupt):
        with open_executor(workers=1) as ex:
            assert ex.submit(_sigint_ignored).result(timeout=120) is True
            fut, worker = _busy_worker(ex, tmp_path)
            worker.send_signal(signal.SIGINT)
            time.sleep(0.5)
            assert worker.is_running() and not fut.done()  # the signal changed nothing
            start = time.monotonic()
            raise KeyboardInterrupt
    assert time.monotonic() - start < 10.0  # not the 60 s the call had left
    assert not worker.is_running() or worker.status() == psutil.STATUS_ZOMBIE
    assert isinstance(fut.exception(timeout=10), WorkerLost)


def test_a_study_left_by_an_exception_does_not_wait_for_its_runs(tmp_path):
    # the study's runner passes the exception on to its executor (it had closed its contexts
    # as if they ended normally: the pool waited for the workers' runs to finish)
    from railregen.studies.common import StudyRunner

    start = None
    with pytest.raises(RuntimeError, match="stop"):
        with StudyRunner("psrd", tmp_path / "study", "smoke", None, workers=1) as runner:
            _, worker = _busy_worker(runner.executor(), tmp_path)
            start = time.monotonic()
            raise RuntimeError("stop")
    assert time.monotonic() - start < 10.0
    assert not worker.is_running() or worker.status() == psutil.STATUS_ZOMBIE


def test_killed_driver_takes_its_workers_with_it(tmp_path, write_spec):
    # before: both workers stayed alive (and idle) after the sweep process died
    spec = write_spec(FOUR)
    cmd = [sys.executable, "-c", "from railregen.cli import app; app()", "sweep", str(spec),
           "--out", str(tmp_path / "out"), "--workers", "2"]
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    workers = []
    try:
        deadline = time.monotonic() + 60
        while len(workers) < 2:
            assert proc.poll() is None and time.monotonic() < deadline, "no workers started"
            workers = _workers(proc.pid)
            time.sleep(0.05)
        time.sleep(1.0)
        proc.send_signal(signal.SIGKILL)  # the driver alone, not its process group
        proc.wait()
        gone, alive = psutil.wait_procs(workers, timeout=15)
        assert not alive, f"workers outlived their sweep process: {[p.pid for p in alive]}"
    finally:
        for w in workers:
            try:
                w.kill()
            except psutil.NoSuchProcess:
                pass
        if proc.poll() is None:
            proc.kill()
            proc.wait()


class _Losing(Executor):
    """Runs calls in this process, except that the call for each config in ``lose`` raises
    :class:`WorkerLost` the given number of times first (a worker killed under it)."""

    def __init__(self, lose: dict[str, int]):
        self.lose = dict(lose)
        self.calls = 0

    def submit(self, fn, /, *args, **kwargs):
        self.calls += 1
        fut = Future()
        fut.set_running_or_notify_cancel()
        if self.lose.get(args[0], 0) > 0:
            self.lose[args[0]] -= 1
            fut.set_exception(WorkerLost("worker process died while running it (injected)"))
        else:
            fut.set_result(fn(*args, **kwargs))
        return fut


def test_lost_run_is_retried_once_then_failed(tmp_path, write_spec, short):
    spec = write_spec({"base": short, "axes": {"speed_kmh": [250, 300]}})
    points = expand(load_sweep(spec))
    config = points[1].config_json
    once = run_sweep(spec, tmp_path / "once", executor=_Losing({config: 1}), progress=False)
    assert once.table["status"].tolist() == ["ok", "ok"]
    assert list(once.retried) == [points[1].run_hash]

    out = tmp_path / "twice"
    ex = _Losing({config: ATTEMPTS})
    twice = run_sweep(spec, out, executor=ex, progress=False)
    assert ex.calls == 3
    assert twice.table["status"].tolist() == ["ok", "failed"]
    assert twice.table["error"][1].startswith("worker lost on each of 2 attempts, last: "
                                              "WorkerLost: worker process died")
    record = json.loads((out / "runs" / f"{points[1].run_hash}.error.json").read_text())
    assert record["error_type"] == "WorkerLost"
    # --retry-failed stays for the rest
    assert run_sweep(spec, out, executor=_Losing({}), progress=False).executed == []
    again = run_sweep(spec, out, executor=_Losing({}), progress=False, retry_failed=True)
    assert again.executed == [points[1].run_hash]
    assert again.table["status"].tolist() == ["ok", "ok"]


def _truncate(path, keep=0.5):
    data = path.read_bytes()
    path.write_bytes(data[:int(len(data) * keep)])


def _flip(path):
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0xFF
    path.write_bytes(bytes(data))


def _drop_dampers(path):
    summary = json.loads(path.read_text())
    del summary["dampers"]
    path.write_text(json.dumps(summary))


def _strip_record(path):
    summary = json.loads(path.read_text())
    del summary["sweep"]["result_file"]  # as an earlier railregen wrote it
    path.write_text(json.dumps(summary))


@pytest.mark.parametrize(("damage", "suffix", "reason"), [
    (_truncate, ".nc", "bytes, its summary records"),
    (_flip, ".nc", "content differs from the SHA-256 its summary records"),
    (_truncate, ".json", "truncated or not JSON"),
    (lambda p: p.write_bytes(b"\xff\xfe\x00garbage"), ".json", "truncated or not JSON"),
    (_strip_record, ".json", "no record of its .nc's size and checksum"),
    (_drop_dampers, ".json", "not a complete run summary (KeyError: 'dampers')"),
    (lambda p: p.unlink(), ".json", "no summary beside it"),
])
def test_damaged_run_files_are_reported_and_recomputed(tmp_path, write_spec, short,
                                                        same_table, capfd, damage, suffix,
                                                        reason):
    # before: a truncated .nc was reused as finished; a truncated .json raised JSONDecodeError
    spec = write_spec({"base": short, "axes": {"speed_kmh": [250, 300]}})
    out = tmp_path / "out"
    first = run_sweep(spec, out, workers=0, progress=False)
    a, b = first.table["run"]
    with xr.open_dataset(out / "runs" / f"{a}.nc", engine="h5netcdf") as ds:
        before = ds.load()
    capfd.readouterr()
    damage(out / "runs" / f"{a}{suffix}")
    again = run_sweep(spec, out, workers=0, progress=False)
    err = capfd.readouterr().err.strip().splitlines()
    assert again.executed == [a] and again.skipped == [b]
    assert len(err) == 1 and err[0].startswith(f"warning: runs/{a}") and reason in err[0], err
    assert err[0].endswith(": computing the run again")
    assert list(again.distrusted) == [a]
    same_table(first.table, again.table)
    with xr.open_dataset(out / "runs" / f"{a}.nc", engine="h5netcdf") as ds:
        xr.testing.assert_identical(before.drop_attrs(), ds.drop_attrs())
    # and the folder resumes: nothing left to do, nothing reported
    third = run_sweep(spec, out, workers=0, progress=False)
    assert third.executed == [] and capfd.readouterr().err == ""
    assert leftover_files(out) == []


def test_damaged_error_record_is_reported_and_rerun(tmp_path, write_spec, short, capfd):
    # the second run is stopped by the wall-clock guard in the simulation (failed)
    spec = write_spec({"base": short, "axes": {"speed_kmh": [300],
                                               "solver.max_wall_s": [1e7, 1e-9]}})
    out = tmp_path / "out"
    first = run_sweep(spec, out, workers=0, progress=False)
    assert first.table["status"].tolist() == ["ok", "failed"]
    failed = first.table["run"][1]
    _truncate(out / "runs" / f"{failed}.error.json")
    capfd.readouterr()
    again = run_sweep(spec, out, workers=0, progress=False)
    err = capfd.readouterr().err.strip().splitlines()
    assert again.executed == [failed]
    assert len(err) == 1 and f"runs/{failed}.error.json: truncated or not JSON" in err[0]
    assert again.table["status"].tolist() == ["ok", "failed"]
    assert run_sweep(spec, out, workers=0, progress=False).executed == []


def test_ctrl_c_after_a_run_reached_the_disk_leaves_it_ok_in_the_table(tmp_path, write_spec,
                                                                       monkeypatch):
    """A Ctrl-C between a run's summary reaching the disk and its KPIs reaching the engine's
    memory (seen once in a clean-clone CI run: the table had every point pending while the
    run's files, and the "finished runs kept" line, counted one): the table written on the
    way out reads the disk, so the run is ``ok`` there as in a rerun."""
    import railregen.sweep.engine as engine

    spec = write_spec({**FOUR, "base": {"length": 60.0, "run_in": 50.0}})
    real = engine.kpi_values
    calls = []

    def interrupted_once(summary):
        calls.append(1)
        if len(calls) == 1:   # the first finished run, right after its files were written
            raise KeyboardInterrupt
        return real(summary)

    monkeypatch.setattr(engine, "kpi_values", interrupted_once)
    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, tmp_path / "out", workers=0, progress=False)
    import pandas as pd

    table = pd.read_parquet(tmp_path / "out" / "kpis.parquet")
    on_disk = [p for p in (tmp_path / "out" / "runs").glob("*.json")
               if not p.name.endswith(".error.json")]
    assert len(on_disk) == 1
    assert (table["status"] == "ok").sum() == 1
    assert (table["status"] == "pending").sum() == len(table) - 1
