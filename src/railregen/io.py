"""Atomic file writers (temporary file + rename: an interrupted run leaves no partial file)."""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path

import xarray as xr


def _atomic(path: Path, write) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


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
    def w(tmp):
        with open(tmp, "w", encoding="utf-8") as fh:
            json.dump(_clean(data), fh, indent=2)
    return _atomic(path, w)


def write_netcdf(ds: xr.Dataset, path: Path) -> Path:
    """Write a Dataset to NetCDF (h5netcdf engine) atomically."""
    return _atomic(path, lambda tmp: ds.to_netcdf(tmp, engine="h5netcdf"))
