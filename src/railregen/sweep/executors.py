"""Executors for sweeps, all behind :class:`concurrent.futures.Executor`.

- :func:`local_pool`: a :class:`LocalPool` of worker processes on the local cores ("spawn"
  start method: a fresh interpreter per worker, safe beside threads; each worker compiles the
  numba kernels that cannot be cached once, about 10 s). A worker that dies costs only the
  run it held (its future raises :class:`WorkerLost`) and is replaced; a worker whose sweep
  process died exits (:func:`railregen.sweep.worker.watch_parent`);
- :func:`dask_executor`: ``dask.distributed.Client(address).get_executor()`` for a running
  Dask scheduler (the workers need railregen installed, and a measured track file at the same
  path);
- :class:`InProcessExecutor`: runs each task when it is submitted, in this process
  (``--workers 0``: debugging, profiling, tests).

Any other ``Executor`` (a ``ThreadPoolExecutor``, a user's own cluster executor) can be passed
to :func:`railregen.sweep.engine.run_sweep` directly.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
from collections import deque
from collections.abc import Iterator
from concurrent.futures import Executor, Future
from contextlib import contextmanager

from railregen.errors import RailregenInputError
from railregen.sweep.worker import init_local_worker, pin_threads


def local_cores() -> int:
    """Cores this process may use (its CPU affinity where the OS tells it)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


class InProcessExecutor(Executor):
    """Run each submitted call at once, in the calling process (no parallelism)."""

    def submit(self, fn, /, *args, **kwargs) -> Future:
        fut: Future = Future()
        fut.set_running_or_notify_cancel()
        try:
            fut.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - handed to the caller through the future
            fut.set_exception(exc)
        return fut


class WorkerLost(RuntimeError):
    """The worker process that held a call died (killed, out of memory, crashed) before it
    returned: a failure of the infrastructure, not of the call."""


def _serve(conn, parent_pid: int) -> None:
    """A local pool worker's loop (:class:`_Worker`): run each call that arrives on ``conn`` and
    send its outcome back, ``("ok", result)`` or ``("error", exception)``; end at ``None`` or
    when the pipe closes (the pool's process died)."""
    init_local_worker(parent_pid)
    while True:
        try:
            task = conn.recv()
        except (EOFError, OSError):
            return
        if task is None:
            return
        fn, args, kwargs = task
        try:
            outcome = ("ok", fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - handed back, as ProcessPoolExecutor does
            outcome = ("error", exc)
        try:
            conn.send(outcome)
        except Exception as exc:  # noqa: BLE001 - an outcome that cannot be pickled
            conn.send(("error", RuntimeError(
                f"cannot send the call's outcome back: {type(exc).__name__}: {exc}")))


@contextmanager
def _sigint_blocked():
    """SIGINT blocked in the calling thread for the block (POSIX; elsewhere a no-op).

    A process started in the block inherits the blocked signal across its ``exec``, so a
    spawned worker takes no Ctrl-C even while it imports, before its initializer ignores
    SIGINT (:func:`~railregen.sweep.worker.init_local_worker`). This process loses none: a
    Ctrl-C that arrives meanwhile goes to another thread or waits until the block ends.
    """
    if not hasattr(signal, "pthread_sigmask"):  # pragma: no cover - not POSIX
        yield
        return
    # the resource tracker, started with the first spawned process, unblocks SIGINT after
    # starting itself (multiprocessing.resource_tracker.ensure_running): started first
    from multiprocessing import resource_tracker

    resource_tracker.ensure_running()
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


class _Worker:
    """One worker process of a :class:`LocalPool` and the pipe to it, one call at a time.

    The pool keeps only its own end of the pipe, so a worker that dies closes the pipe, even
    halfway through sending a result: the call fails with :class:`WorkerLost`. (A one-process
    :class:`~concurrent.futures.ProcessPoolExecutor`, used before, keeps its own copy of the
    result queue's writing end: a worker killed while it sent a large result, a run's NetCDF
    bytes, left half a message in the queue, and the pool waited for the rest forever;
    ``test_worker_killed_while_it_sends_its_result_is_lost_not_waited_for``.)
    """

    def __init__(self, context):
        self._conn, child = context.Pipe()
        self._process = context.Process(target=_serve, args=(child, os.getpid()),
                                        name="railregen-worker")
        with _sigint_blocked():
            self._process.start()
        child.close()

    def submit(self, fn, args, kwargs) -> Future:
        """Send the call to the worker; its future is set from a thread that waits for it."""
        fut: Future = Future()
        fut.set_running_or_notify_cancel()
        threading.Thread(target=self._call, args=(fut, fn, args, kwargs),
                         name="railregen-worker-call", daemon=True).start()
        return fut

    def _call(self, fut: Future, fn, args, kwargs) -> None:
        try:
            self._conn.send((fn, args, kwargs))  # pickles first: a pickling error sends nothing
        except (EOFError, OSError):
            fut.set_exception(self._lost())
            return
        except BaseException as exc:  # noqa: BLE001 - arguments that cannot be pickled
            fut.set_exception(exc)
            return
        try:
            status, value = self._conn.recv()
        except (EOFError, OSError):
            fut.set_exception(self._lost())
            return
        if status == "ok":
            fut.set_result(value)
        else:
            fut.set_exception(value)

    def _lost(self) -> WorkerLost:
        """The worker closed its pipe: it has died (or ends now); reap it."""
        self._process.join(timeout=10.0)
        if self._process.is_alive():
            self.kill()
        return WorkerLost(f"worker process died while running it (exit code "
                          f"{self._process.exitcode})")

    def kill(self) -> None:
        """End the worker now, its call abandoned (the call's future gets
        :class:`WorkerLost`)."""
        self._process.kill()
        self._process.join()

    def close(self, wait: bool) -> None:
        """Ask the worker to exit once its call (if any) is done; with ``wait``, join it."""
        try:
            self._conn.send(None)
        except OSError:
            pass  # it has died
        if wait:
            self._process.join()


class LocalPool(Executor):
    """``workers`` local processes, each running one call at a time.

    Each worker is a process of its own (a *slot*, :class:`_Worker`), and calls wait here
    until a slot is free. So when a worker dies only the call it held fails, with
    :class:`WorkerLost`, and the slot starts a fresh process for the next call; one shared
    pool would instead break as a whole and fail every call in it (``BrokenProcessPool``).
    Workers are initialised by :func:`~railregen.sweep.worker.init_local_worker` (threads
    pinned, and exit when this process dies).
    """

    def __init__(self, workers: int):
        self._max_workers = workers
        self._slots: list[_Worker | None] = [None] * workers
        self._busy = [False] * workers
        self._queue: deque = deque()
        self._cond = threading.Condition()
        self._shutdown = False
        self._context = multiprocessing.get_context("spawn")

    def submit(self, fn, /, *args, **kwargs) -> Future:
        outer: Future = Future()
        with self._cond:
            if self._shutdown:
                raise RuntimeError("cannot submit to a LocalPool after shutdown")
            self._queue.append((outer, fn, args, kwargs))
            self._dispatch()
        return outer

    def _dispatch(self) -> None:
        """Hand queued calls to free slots (with ``self._cond`` held)."""
        for i in range(self._max_workers):
            while not self._busy[i] and self._queue:
                outer, fn, args, kwargs = self._queue.popleft()
                if not outer.set_running_or_notify_cancel():
                    continue  # cancelled while it waited
                self._busy[i] = True
                try:
                    if self._slots[i] is None:
                        self._slots[i] = _Worker(self._context)
                    inner = self._slots[i].submit(fn, args, kwargs)
                except BaseException as exc:  # noqa: BLE001 - a worker that cannot start
                    self._busy[i] = False
                    self._retire(i)
                    outer.set_exception(exc)
                    continue
                inner.add_done_callback(
                    lambda f, i=i, outer=outer: self._finished(i, outer, f))
        self._cond.notify_all()

    def _retire(self, i: int) -> None:
        worker, self._slots[i] = self._slots[i], None
        if worker is not None:
            worker.close(wait=False)

    def _finished(self, i: int, outer: Future, inner: Future) -> None:
        exc = inner.exception()
        with self._cond:
            self._busy[i] = False
            if isinstance(exc, WorkerLost):
                self._retire(i)
            if not self._shutdown:
                self._dispatch()
            self._cond.notify_all()
        if exc is not None:
            outer.set_exception(exc)
        else:
            outer.set_result(inner.result())

    def _take_workers(self, cancel_queued: bool, wait: bool) -> list[_Worker]:
        """Shut the pool: queued calls cancelled (``cancel_queued``), with ``wait`` the running
        ones waited for; returns its workers, which the pool no longer holds."""
        with self._cond:
            if cancel_queued:
                while self._queue:
                    self._queue.popleft()[0].cancel()
            if wait:
                self._cond.wait_for(lambda: not self._queue and not any(self._busy))
            self._shutdown = True
            slots, self._slots = self._slots, [None] * self._max_workers
        return [w for w in slots if w is not None]

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        for worker in self._take_workers(cancel_futures, wait):
            worker.close(wait=wait)

    def abort(self) -> None:
        """End the pool now: queued calls cancelled, every worker killed, its call abandoned
        (what a sweep that stops, at Ctrl-C or on an error, does with its unfinished runs;
        :func:`open_executor`). The workers ignore Ctrl-C themselves
        (:func:`~railregen.sweep.worker.init_local_worker`), so the sweep process does not
        wait for their runs to end."""
        for worker in self._take_workers(cancel_queued=True, wait=False):
            worker.kill()


def local_pool(workers: int | None = None) -> LocalPool:
    """:class:`LocalPool` of ``workers`` (default: every local core), threads pinned per
    worker."""
    n = local_cores() if workers is None else int(workers)
    if n < 1:
        raise RailregenInputError(f"workers = {workers}: a pool needs at least one")
    return LocalPool(n)


def _pin_plugin():
    from distributed import WorkerPlugin

    class PinThreads(WorkerPlugin):
        """Pin numba/OpenMP/BLAS to one thread on every Dask worker (also on late joiners)."""

        name = "railregen-pin-threads"

        def setup(self, worker):
            pin_threads()

    return PinThreads()


@contextmanager
def dask_executor(address: str) -> Iterator[Executor]:
    """``Client(address).get_executor()`` with thread pinning; the client closes on exit."""
    try:
        from distributed import Client
    except ImportError:
        raise RailregenInputError(
            "--scheduler needs dask.distributed: pip install 'railregen[dask]'") from None
    try:
        client = Client(address, timeout="20s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise RailregenInputError(
            f"--scheduler = {address!r}: cannot connect ({exc})") from None
    try:
        client.register_plugin(_pin_plugin())
        yield client.get_executor(pure=False)
    finally:
        client.close()


def check_executor_options(workers: int | None, scheduler: str | None) -> None:
    """Raise on ``--workers`` / ``--scheduler`` values :func:`open_executor` cannot use."""
    if scheduler is not None and workers is not None:
        raise RailregenInputError("--workers: not used with --scheduler (the Dask cluster has "
                                  "its own workers)")
    if workers is not None and workers < 0:
        raise RailregenInputError(f"--workers = {workers}: allowed range [0, inf) (0: in this "
                                  f"process)")


@contextmanager
def open_executor(workers: int | None = None, scheduler: str | None = None
                  ) -> Iterator[Executor]:
    """The executor the CLI options select: Dask with ``scheduler``, in this process with
    ``workers == 0``, else a local process pool of ``workers`` (default: all cores). A local
    pool left by an exception (Ctrl-C, an error) is aborted (:meth:`LocalPool.abort`), one
    left normally shut down once its calls are done."""
    check_executor_options(workers, scheduler)
    if scheduler is not None:
        with dask_executor(scheduler) as ex:
            yield ex
        return
    if workers == 0:
        yield InProcessExecutor()
        return
    pool = local_pool(workers)
    try:
        yield pool
    except BaseException:
        # Ctrl-C or an error ends the sweep: its unfinished runs are not waited for
        pool.abort()
        raise
    pool.shutdown(wait=True, cancel_futures=True)
