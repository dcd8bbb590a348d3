"""Atomic file writers (temporary file + rename: an interrupted run leaves no partial file) and
output folders (checked before any compute, staged in a temporary sibling, renamed when whole)."""

from __future__ import annotations

import errno
import glob
import json
import math
import os
import shutil
import signal
import socket
import sys
import tempfile
import threading
from contextlib import contextmanager, suppress
from pathlib import Path

import xarray as xr


def _atomic(path: Path, write) -> Path:
    """Call ``write(tmp_path)``, then rename the temporary file onto ``path``.

    The file gets the usual permissions (mkstemp's 0600 widened by the umask), not 0600.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        write(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def atomic_write(path: Path, writer, binary: bool = False) -> Path:
    """Atomically write a file through ``writer(file_handle)`` (text UTF-8 or binary)."""
    def w(tmp):
        with open(tmp, "wb" if binary else "w", encoding=None if binary else "utf-8") as fh:
            writer(fh)
    return _atomic(path, w)


def _clean(obj):
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_clean(v) for v in obj]
    return obj


def write_json(data: dict, path: Path) -> Path:
    """Write JSON atomically (non-finite floats become null)."""
    return atomic_write(path, lambda fh: json.dump(_clean(data), fh, indent=2))


def unit_suffix(units: str) -> str:
    """A ``units`` attribute as a column-name suffix: ``m`` → ``m``, ``1/m`` → ``per_m``,
    ``N m`` → ``N_m``, ``m/s2`` → ``m_per_s2``; ``1`` (dimensionless, CF) stays ``1``."""
    text = str(units).strip()
    if text.startswith("1/"):
        text = "per_" + text[2:]
    return "_".join(text.replace("/", " per ").replace("*", " ").replace("^", "").split())


def csv_column(name: str, units: str) -> str:
    """CSV column title with its unit, e.g. ``csv_column("rolling_radius", "m")`` →
    ``rolling_radius_m`` (the convention of every CSV railregen writes)."""
    return f"{name}_{unit_suffix(units)}"


@contextmanager
def _local_write_lock():
    """Make xarray take a lock of this process when it writes a file, whatever runs us.

    xarray chooses its write lock by the dask scheduler in effect: inside a Dask worker that is
    the worker's client, so it asks the scheduler for a ``distributed.Lock`` named after the
    target, which fails for an in-memory target (``Semaphore or Lock <_io.BytesIO ...> not
    known``) and costs a scheduler round trip for a path. Our Datasets are in memory (numpy,
    no dask arrays), so nothing is computed in parallel while writing and no lock across
    processes is needed: the synchronous scheduler, for the duration of the write, gives the
    lock of one process. Without dask imported there is nothing to choose (a Dask worker has
    imported it). ``dask.config.set`` is process-wide: while the write runs, another thread of
    the same worker that computes a dask graph would run it synchronously too (railregen's
    sweep tasks compute none).
    """
    if "dask" not in sys.modules:
        yield
        return
    import dask

    with dask.config.set(scheduler="synchronous"):
        yield


def netcdf_bytes(ds: xr.Dataset) -> bytes:
    """The Dataset encoded as NetCDF-4 (h5netcdf engine) in memory: the bytes
    :func:`write_netcdf` would write, safe in a process-pool or Dask worker."""
    with _local_write_lock():
        return bytes(ds.to_netcdf(engine="h5netcdf"))


IN_MEMORY_NETCDF_BYTES = 64 * 2**20
"""Datasets up to this size are encoded in memory and written as plain bytes
(:func:`write_netcdf`); larger ones go to the file directly, so that a long run's results are
not held twice (a 20 km vertical run: 196 MB of Dataset and as much again encoded, the peak
of the whole run before, issue 17)."""


class OutputSpaceError(OSError):
    """Not enough room on the output device for a file railregen is about to write."""


def check_free_space(folder: Path, needed: int, what: str) -> None:
    """Refuse to write ``needed`` bytes into ``folder`` when its device has less room free:
    :class:`OutputSpaceError` (errno ENOSPC) naming the file, both sizes and the device."""
    folder = Path(folder)
    probe = folder
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    free = shutil.disk_usage(probe).free
    while probe.name.startswith(".") and probe.name.endswith(".partial"):
        probe = probe.parent    # name the output folder's place, not its staging folder
    if needed > free:
        raise OutputSpaceError(
            errno.ENOSPC, f"no space left on the output device for {what}: "
            f"{needed / 1e6:.1f} MB needed, {free / 1e6:.1f} MB free under {probe}")


def write_netcdf(ds: xr.Dataset, path: Path) -> Path:
    """Write a Dataset to NetCDF (h5netcdf engine) atomically.

    Up to :data:`IN_MEMORY_NETCDF_BYTES` the file is encoded in memory first and written as
    bytes, after a check of the free space (:func:`check_free_space`): the HDF5 library never
    writes to a device that fills up, where it cannot close its file and crashes the process
    at exit (measured: a full tmpfs made ``railregen run`` end in a segfault, exit 139, after
    a traceback). A larger Dataset is written by HDF5 directly after the same check on its
    in-memory size.
    """
    path = Path(path)
    if ds.nbytes <= IN_MEMORY_NETCDF_BYTES:
        data = netcdf_bytes(ds)
        check_free_space(path.parent, len(data), path.name)
        return atomic_write(path, lambda fh: fh.write(data), binary=True)
    check_free_space(path.parent, int(ds.nbytes), path.name)

    def w(tmp):
        with _local_write_lock():
            ds.to_netcdf(tmp, engine="h5netcdf")
    return _atomic(path, w)


# ----------------------------------------------------------------------------------------------
# Output folders: checked before any compute, written whole or not at all
# ----------------------------------------------------------------------------------------------

OUTPUT_SUFFIXES = (".json", ".nc", ".png", ".html", ".csv", ".parquet", ".txt")
"""Suffixes of the files railregen writes into an output folder; ``--overwrite`` clears a
folder only when everything in it has one of these (or is a folder of such files), so that a
mistyped ``--out`` cannot delete someone's documents."""


def _foreign(folder: Path) -> Path | None:
    """The first entry under ``folder`` that railregen would not have written, if any."""
    for entry in sorted(folder.iterdir()):
        if entry.is_symlink():
            return entry
        if entry.is_dir():
            inner = _foreign(entry)
            if inner is not None:
                return inner
        elif entry.suffix not in OUTPUT_SUFFIXES and not entry.name.endswith(".tmp"):
            return entry
    return None


def check_output_folder(out, *, overwrite: bool = False, resume: bool = False,
                        option: str = "--out") -> Path:
    """Check an output folder before any compute; return it as a Path.

    Refused, with one line naming ``option``: an empty path, the current folder or one above
    it, an existing file (or a file where a parent folder should be), a folder that cannot be
    written, and (unless ``resume`` or ``overwrite``) a folder that is not empty. With
    ``overwrite`` a non-empty folder is accepted only if it holds nothing but railregen output
    files (:data:`OUTPUT_SUFFIXES`); :func:`staged_output` then replaces it.
    """
    from railregen.errors import RailregenInputError

    text = str(out)
    p = Path(out)
    where = f"{option} = {text!r}"
    if text.strip() == "" or text.strip() == ".":
        raise RailregenInputError(f"{where}: empty or the current folder; allowed: a folder "
                                  f"name, e.g. {option} results/")
    here = Path.cwd().resolve()
    full = p.resolve()
    if full == here or full in here.parents:
        raise RailregenInputError(f"{where}: the current folder or one above it; allowed: a "
                                  f"new or empty folder")
    if p.exists() and not p.is_dir():
        allowed = "a folder (new, or one to resume)" if resume else \
            "a folder (new, or empty, or with --overwrite a railregen output folder)"
        raise RailregenInputError(f"{where}: is an existing file; allowed: {allowed}")
    anc = full.parent
    while not anc.exists():
        anc = anc.parent
    if not anc.is_dir():
        raise RailregenInputError(f"{where}: {str(anc)!r} is a file, not a folder")
    if not os.access(anc, os.W_OK | os.X_OK) or (p.is_dir() and not os.access(p, os.W_OK)):
        raise RailregenInputError(f"{where}: not writable")
    if p.is_dir() and not resume and any(p.iterdir()):
        if not overwrite:
            n = sum(1 for _ in p.iterdir())
            raise RailregenInputError(
                f"{where}: folder is not empty ({n} entries, perhaps an earlier run); allowed: a "
                f"new or empty folder, or --overwrite to replace its files")
        bad = _foreign(p)
        if bad is not None:
            raise RailregenInputError(
                f"{where}: --overwrite refused, {str(bad.relative_to(p))!r} is not a railregen "
                f"output file; allowed: a folder holding only {', '.join(OUTPUT_SUFFIXES)} files")
    return p


# written into a staging folder while its run is alive: "host pid"
STAGE_OWNER = ".railregen-owner"


def _owner_alive(stage: Path) -> bool:
    """Whether the process that owns staging folder ``stage`` may still be running: True
    unless its owner file names this host and a process id that no longer exists."""
    try:
        host, pid = (stage / STAGE_OWNER).read_text().split()
        pid = int(pid)
    except (OSError, ValueError):
        return True  # no readable owner: not ours to judge
    if host != socket.gethostname():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:
        return True  # exists, owned by another user
    return True


def remove_dead_stages(out: Path) -> list[Path]:
    """Remove the staging folders of ``out`` (``.NAME.*.partial`` beside it) that a killed
    run left (SIGKILL, power loss: no clean-up ran); return those removed. A folder whose
    owner is alive, or on another host, or unknown, is left alone."""
    out = Path(out)
    parent = out.absolute().parent
    if not parent.is_dir():
        return []
    removed = []
    for stage in parent.glob(f".{glob.escape(out.name)}.*.partial"):
        if stage.is_dir() and not stage.is_symlink() and not _owner_alive(stage):
            shutil.rmtree(stage, ignore_errors=True)
            removed.append(stage)
    return removed


@contextmanager
def staged_output(out):
    """Yield a temporary sibling folder of ``out``; move it into place when the block ends.

    The temporary folder (``.NAME.XXXX.partial`` beside ``out``) is removed if the block raises
    (a Ctrl-C included), so ``out`` holds either the whole result of this run or nothing of it.
    An existing ``out`` (empty, or accepted by :func:`check_output_folder` with
    ``overwrite``) is replaced; a Ctrl-C during the final renames is ignored (the result is
    complete by then). A run killed outright (SIGKILL) leaves its staging folder, hidden and
    named ``.partial``, never ``out``; it records its host and process id
    (:data:`STAGE_OWNER`, removed before the move), so that the next staged run into the same
    ``out`` removes it (:func:`remove_dead_stages`).
    """
    out = Path(out)
    parent = out.absolute().parent
    made = [d for d in (parent, *parent.parents) if not d.exists()]
    parent.mkdir(parents=True, exist_ok=True)
    remove_dead_stages(out)
    tmp = Path(tempfile.mkdtemp(dir=parent, prefix=f".{out.name}.", suffix=".partial"))
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o777 & ~umask)  # mkdtemp's 0700 widened as for a plain mkdir
        (tmp / STAGE_OWNER).write_text(f"{socket.gethostname()} {os.getpid()}\n")
        yield tmp
        (tmp / STAGE_OWNER).unlink(missing_ok=True)
        with _ignoring_sigint():
            old = None
            if out.is_dir():
                if any(out.iterdir()):
                    old = Path(tempfile.mkdtemp(dir=parent, prefix=f".{out.name}.",
                                                suffix=".old"))
                    os.rename(out, old / "previous")
                else:
                    out.rmdir()
            os.rename(tmp, out)
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        for d in made:
            with suppress(OSError):
                d.rmdir()
        raise


@contextmanager
def _ignoring_sigint():
    """Hold off Ctrl-C (SIGINT) in the block (main thread only; elsewhere a no-op)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
