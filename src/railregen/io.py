"""Atomic file writers (temporary file + rename: an interrupted run leaves no partial file)."""

from __future__ import annotations

import json
import math
import os
import sys
import tempfile
from contextlib import contextmanager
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


def write_netcdf(ds: xr.Dataset, path: Path) -> Path:
    """Write a Dataset to NetCDF (h5netcdf engine) atomically."""
    def w(tmp):
        with _local_write_lock():
            ds.to_netcdf(tmp, engine="h5netcdf")
    return _atomic(path, w)
