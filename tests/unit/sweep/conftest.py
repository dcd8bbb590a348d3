"""Helpers for the sweep tests: short linear-damper runs (about 0.1–0.4 s each)."""

from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

TIMING = ["wall_time_s", "real_time_factor"]


def _same_runs(a: Path, b: Path) -> None:
    """Two sweep folders hold the same run files, and each pair of ``.nc`` has the same
    data variables, coordinates and configuration (the solver's wall time may differ)."""
    names = sorted(p.name for p in (a / "runs").iterdir())
    assert names == sorted(p.name for p in (b / "runs").iterdir())
    assert names and not [n for n in names if n.startswith(".")]
    for name in names:
        if not name.endswith(".nc"):
            continue
        with xr.open_dataset(a / "runs" / name, engine="h5netcdf") as x, \
                xr.open_dataset(b / "runs" / name, engine="h5netcdf") as y:
            xr.testing.assert_identical(x.drop_attrs(), y.drop_attrs())
            assert x.attrs["config"] == y.attrs["config"]


@pytest.fixture
def short():
    """Base scenario of a 150 m run: under 2 s simulated, linear dampers."""
    return {"length": 100.0, "run_in": 50.0}


@pytest.fixture
def write_spec(tmp_path):
    def write(data: dict, name: str = "sweep.yaml") -> Path:
        path = tmp_path / name
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        return path
    return write


@pytest.fixture
def same_runs():
    """Assert two sweep folders hold the same run files with the same data (``_same_runs``)."""
    return _same_runs


@pytest.fixture
def same_table():
    """Assert two KPI tables are equal: text exactly, numbers to float precision (NaN equal),
    the timing columns left out."""
    def check(a, b):
        a, b = a.drop(columns=TIMING), b.drop(columns=TIMING)
        assert list(a.columns) == list(b.columns)
        for c in a.columns:
            if a[c].dtype.kind == "f":
                np.testing.assert_allclose(a[c], b[c], rtol=1e-12, atol=0, equal_nan=True,
                                           err_msg=c)
            else:
                assert a[c].tolist() == b[c].tolist(), c
    return check
