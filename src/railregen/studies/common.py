"""What every study shares: its folder, the sweep parts it runs, cached fast-path tables, the
figures taken from finished runs, and the self-contained HTML report.

A study folder ``DIR``::

    DIR/study.json              size, and every call: wall time, runs executed and skipped
    DIR/<part>/                 a sweep folder (railregen.sweep: sweep.json, kpis.parquet, runs/)
    DIR/<part>/extras/<hash>.json  figures a study takes from a finished run's Dataset (peaks,
                                damper travel, power-velocity bins), computed once
    DIR/<name>.parquet | .json  a fast-path (frequency-domain) result; <name>.key.json: its inputs
    DIR/report.html             the study report

Resume: every time-domain run goes through :func:`railregen.sweep.run_sweep`, which skips runs
already on disk; a fast-path table is recomputed only when its key (the inputs) changed; the
extras of a run are computed once. A second call with the same size executes nothing new.
"""

from __future__ import annotations

import hashlib
import html
import json
import os
import tempfile
import time
from contextlib import ExitStack
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from railregen.errors import RailregenInputError
from railregen.io import atomic_write, write_json
from railregen.provenance import provenance, utc_now

POWER_BINS = 16
"""Damper-velocity bins of the power–velocity characteristic (seed 002 Fig. 9)."""


# --------------------------------------------------------------------------- sizes

def pick_size(sizes: dict, size):
    """The size object of a study: a name in ``sizes`` or a size object itself."""
    if isinstance(size, str):
        if size not in sizes:
            raise RailregenInputError(
                f"size = {size!r}: unknown study size (allowed: {', '.join(sizes)})")
        return size, sizes[size]
    return "custom", size


# --------------------------------------------------------------------------- the runner

@dataclass
class Part:
    """A finished sweep part of a study: its folder and KPI table (one row per grid point)."""

    name: str
    folder: Path
    table: object  # pandas.DataFrame
    executed: int
    skipped: int

    def ok(self):
        return self.table[self.table["status"] == "ok"]

    def summary(self, run_hash: str) -> dict:
        return json.loads((self.folder / "runs" / f"{run_hash}.json").read_text())

    def extras(self, run_hash: str, compute=None, kind: str = "") -> dict:
        """``compute(nc_path)`` (default :func:`run_extras`) of a finished run, computed once
        (``<part>/extras/<hash>[.<kind>].json``; a study's own extras name their ``kind``)."""
        path = self.folder / "extras" / f"{run_hash}{'.' + kind if kind else ''}.json"
        if path.is_file():
            return json.loads(path.read_text())
        data = (compute or run_extras)(self.folder / "runs" / f"{run_hash}.nc")
        write_json(data, path)
        return data

    def rows(self, extras: bool = True) -> list[dict]:
        """Finished runs: the KPI row, its summary and (``extras``: for the vertical model's
        runs) its extras, in grid order."""
        out = []
        for _, row in self.ok().iterrows():
            h = row["run"]
            out.append({"row": row, "summary": self.summary(h),
                        "extras": self.extras(h) if extras else None})
        return out


@dataclass
class StudyResult:
    """What a study call did, and the headline figures of its report."""

    name: str
    out: Path
    report: Path
    size: str
    executed: int = 0
    skipped: int = 0
    failed: int = 0
    fast_path_computed: int = 0
    wall_time_s: float = 0.0
    figures: dict = field(default_factory=dict)

    def text(self) -> str:
        return (f"study {self.name} ({self.size}): ran {self.executed} time-domain runs, skipped "
                f"{self.skipped} already on disk"
                + (f", {self.failed} not ok" if self.failed else "")
                + f"; {self.fast_path_computed} fast-path tables computed; "
                  f"{self.wall_time_s:.0f} s -> {self.report}")


class StudyRunner:
    """Runs the parts of one study into ``out`` on one executor (opened at the first part, so
    a pool's workers compile the solver once for every part)."""

    def __init__(self, name: str, out: Path, size_name: str, size, *, workers=None,
                 scheduler=None, executor=None, progress=None):
        from railregen.sweep.executors import check_executor_options

        check_executor_options(workers, scheduler)
        self.name = name
        self.out = Path(out)
        self.size_name = size_name
        self.size = size
        self.workers, self.scheduler, self.progress = workers, scheduler, progress
        self._executor = executor
        self._stack = ExitStack()
        self.parts: dict[str, Part] = {}
        self.fast_path_computed = 0
        self.start = time.perf_counter()

    def __enter__(self):
        self.out.mkdir(parents=True, exist_ok=True)
        return self

    def __exit__(self, *exc):
        # the exception goes to the executor's context too: a local pool left by Ctrl-C or an
        # error is aborted, not waited for (railregen.sweep.executors.open_executor)
        return self._stack.__exit__(*exc)

    def executor(self):
        if self._executor is None:
            from railregen.sweep.executors import open_executor

            self._executor = self._stack.enter_context(
                open_executor(self.workers, self.scheduler))
        return self._executor

    def sweep(self, part: str, spec: dict) -> Part:
        """Run (or resume) a sweep mapping into ``out/part``."""
        from railregen.sweep.engine import run_sweep
        from railregen.sweep.spec import sweep_from_dict

        result = run_sweep(sweep_from_dict(spec), self.out / part, executor=self.executor(),
                           progress=self.progress)
        p = Part(part, self.out / part, result.table, len(result.executed), len(result.skipped))
        self.parts[part] = p
        return p

    def _cached(self, name: str, key: dict, compute, suffix: str, read, write):
        digest = hashlib.sha256(json.dumps(key, sort_keys=True, default=str).encode()).hexdigest()
        path, meta = self.out / f"{name}{suffix}", self.out / f"{name}.key.json"
        if path.is_file() and meta.is_file():
            try:
                if json.loads(meta.read_text()).get("key_sha256") == digest:
                    return read(path)
            except (OSError, ValueError):
                pass
        start = time.perf_counter()
        data = compute()
        write(data, path)
        write_json({"key_sha256": digest, "key": key,
                    "compute_time_s": time.perf_counter() - start,
                    **provenance()}, meta)
        self.fast_path_computed += 1
        return data

    def cached_table(self, name: str, key: dict, compute):
        """A fast-path table (pandas DataFrame ``compute()``) cached as ``out/name.parquet``;
        recomputed when ``key`` (the mapping of its inputs) changed."""
        import pandas as pd

        def write(table, path):
            atomic_write(path, lambda fh: table.to_parquet(fh, index=False), binary=True)

        return self._cached(name, key, compute, ".parquet", pd.read_parquet, write)

    def cached_json(self, name: str, key: dict, compute):
        """A fast-path result (JSON-ready mapping ``compute()``) cached as ``out/name.json``."""
        def write(data, path):
            atomic_write(path, lambda fh: json.dump(data, fh, indent=1, default=_plain))

        return self._cached(name, key, compute, ".json",
                            lambda path: json.loads(path.read_text()), write)

    def elapsed(self) -> float:
        """Wall time since the study started [s]."""
        return time.perf_counter() - self.start

    def result(self, report: Path, figures: dict | None = None) -> StudyResult:
        executed = sum(p.executed for p in self.parts.values())
        skipped = sum(p.skipped for p in self.parts.values())
        failed = sum(int((p.table["status"] != "ok").sum()) for p in self.parts.values())
        return StudyResult(self.name, self.out, report, self.size_name, executed, skipped,
                           failed, self.fast_path_computed, self.elapsed(), figures or {})

    def record_call(self, result: StudyResult) -> dict:
        """Append this call to ``out/study.json`` and return the whole record."""
        path = self.out / "study.json"
        record = json.loads(path.read_text()) if path.is_file() else {"calls": []}
        record.update({"study": self.name, "size": self.size_name,
                       "size_parameters": size_dict(self.size),
                       **provenance()})
        record["calls"].append({
            "time": utc_now(), "wall_time_s": result.wall_time_s,
            "executed": result.executed, "skipped": result.skipped, "failed": result.failed,
            "fast_path_computed": result.fast_path_computed,
            "workers": self.workers, "scheduler": self.scheduler,
            "cores": os.cpu_count()})
        write_json(record, path)
        return record

    def compute_time(self) -> dict:
        """Worker wall time of every finished run, per part [s] (what the runs cost, whether
        run in this call or an earlier one)."""
        out = {}
        for name, p in self.parts.items():
            total = 0.0
            for _, row in p.ok().iterrows():
                s = p.summary(row["run"])
                total += float(s.get("sweep", {}).get("worker_wall_time_s", s["wall_time_s"]))
            out[name] = {"runs": int(len(p.ok())), "worker_time_s": total}
        return out


def _plain(o):
    """numpy scalars and arrays as JSON numbers and lists."""
    if hasattr(o, "tolist"):
        return o.tolist()
    raise TypeError(f"{type(o).__name__} is not JSON serialisable")


def size_dict(size) -> dict:
    from dataclasses import asdict, is_dataclass

    return asdict(size) if is_dataclass(size) else dict(size)


# --------------------------------------------------------------------------- from a run's Dataset

def _travel(x: np.ndarray) -> dict:
    return {"max_abs_m": float(np.max(np.abs(x))),
            "rms_m": float(np.mean(np.sqrt(np.mean(x**2, axis=0)))),
            "peak_to_peak_m": float(np.max(x.max(axis=0) - x.min(axis=0)))}


def power_velocity(velocity: np.ndarray, power_in: np.ndarray, power_out: np.ndarray,
                   bins: int = POWER_BINS) -> dict:
    """Instantaneous damper power against |damper velocity| (seed 002 Fig. 9), pooled over the
    dampers of one position: per velocity bin, the mean and largest input and output power."""
    v = np.abs(velocity).ravel()
    p_in, p_out = power_in.ravel(), power_out.ravel()
    edges = np.linspace(0.0, float(v.max()) if v.size and v.max() > 0 else 1.0, bins + 1)
    k = np.clip(np.searchsorted(edges, v, side="right") - 1, 0, bins - 1)
    count = np.bincount(k, minlength=bins)

    def per_bin(x, how):
        out = np.full(bins, np.nan)
        for b in range(bins):
            if count[b]:
                out[b] = how(x[k == b])
        return out.tolist()

    return {"velocity_edges_m_s": edges.tolist(), "samples": count.tolist(),
            "mean_input_W": per_bin(p_in, np.mean), "mean_output_W": per_bin(p_out, np.mean),
            "max_input_W": per_bin(p_in, np.max), "max_output_W": per_bin(p_out, np.max)}


def run_extras(nc_path: Path) -> dict:
    """Figures of a finished run that its summary does not hold, over the evaluation window.

    Peak |a| of the carbody (centre, above both pivots) and both bogie frames [m/s²]; damper
    travel per position (largest |x| and peak-to-peak over the dampers, mean RMS, from static
    equilibrium) [m]; the largest instantaneous input and output power and |velocity| of one
    damper; RMS dynamic wheel load over the static one (largest of the 8 wheels); and the
    power–velocity characteristic (:func:`power_velocity`).
    """
    import xarray as xr

    from railregen.vehicle.summary import evaluation_slice

    with xr.open_dataset(nc_path, engine="h5netcdf") as ds:
        w = evaluation_slice(ds)
        names = [str(n) for n in ds["damper"].values]
        acc = ds["qddot"].values[w]
        q = ds["wheel_load"].values[w]
        q0 = ds["wheel_load_static"].values
        out = {
            "carbody_peak_acceleration_z_m_s2": {
                p: float(np.max(np.abs(ds[f"carbody_acceleration_{p}"].values[w])))
                for p in ("centre", "pivot1", "pivot2")},
            "bogie_peak_acceleration_z_m_s2": [float(np.max(np.abs(acc[:, 3]))),
                                               float(np.max(np.abs(acc[:, 6])))],
            "wheel_load_rms_ratio": float(np.max(np.std(q, axis=0) / q0)),
            "max_wheel_unloading_dQ_over_Q": float(np.max((q0 - q) / q0)),
        }
        for pos in ("primary", "secondary"):
            idx = [i for i, n in enumerate(names) if n.startswith(pos + ".")]
            x = ds["damper_displacement"].values[w][:, idx]
            v = ds["damper_velocity"].values[w][:, idx]
            p_in = ds["damper_power_in"].values[w][:, idx]
            p_out = ds["damper_power_out"].values[w][:, idx]
            out[f"{pos}_travel"] = _travel(x)
            out[f"{pos}_peak"] = {"input_power_W": float(p_in.max()),
                                  "output_power_W": float(p_out.max()),
                                  "velocity_m_s": float(np.max(np.abs(v)))}
            out[f"{pos}_power_velocity"] = power_velocity(v, p_in, p_out)
    return out


def position(summary: dict, prefix: str) -> dict:
    """Mean power figures of the dampers of one position (``primary``, ``secondary``: names
    ``<prefix>.…``, not the 3-D model's ``secondary_lateral.…``) in a run summary;
    efficiency is the ratio of the mean powers (of energies)."""
    ds = [d for d in summary["dampers"] if d["name"].startswith(prefix + ".")]
    n = len(ds)
    p_in = sum(d["mean_input_power_W"] for d in ds) / n
    p_out = sum(d["mean_output_power_W"] for d in ds) / n
    return {"type": ds[0]["type"], "mean_input_power_W": p_in, "mean_output_power_W": p_out,
            "efficiency": p_out / p_in if p_in > 0 and p_out > 0 else 0.0,
            "rms_velocity_m_s": sum(d["rms_velocity_m_s"] for d in ds) / n,
            "max_moving_rms_output_power_W": max(d["max_moving_rms_output_power_W"]
                                                 for d in ds)}


# --------------------------------------------------------------------------- report pieces

def figure(ncols: int = 1, nrows: int = 1, width: float = 4.6, height: float = 3.4):
    """A matplotlib Figure (no pyplot state, constrained layout) and its ``ncols × nrows``
    axes, flattened; rows wider than the report's 11 in column wrap
    (:func:`railregen.report.plots.new_figure`)."""
    from railregen.report.plots import new_figure

    return new_figure(ncols * nrows, width, height, ncols=ncols)


def embed(fig) -> str:
    """The figure as an ``<img>`` with a base64 PNG (the report stays one offline file)."""
    from railregen.sweep.report import png_data_uri

    return png_data_uri(fig)


def num(v) -> float:
    """A summary number as a float (JSON ``null``, written for NaN, back to NaN)."""
    return float("nan") if v is None else float(v)


def fmt(v, digits: int = 3) -> str:
    """A number for a comparison cell (text is kept as it is)."""
    if v is None:
        return "—"
    if isinstance(v, str):
        return v
    v = float(v)
    if not np.isfinite(v):
        return "nan"
    return f"{v:.{digits}g}"


def pct(v, digits: int = 3) -> str:
    if v is None or not np.isfinite(float(v)):
        return "—"
    return f"{100 * float(v):.{digits}g} %"


def comparison_table(rows: list[list]) -> str:
    """Seed against railregen: ``[figure, quantity, conditions, seed, railregen, note]``, with
    the difference (railregen − seed)/seed in % after railregen
    (:func:`railregen.report.html.difference_pct`)."""
    from railregen.report.html import difference_pct, table

    cells = [[*r[:5], difference_pct(r[3], r[4]), *r[5:]] for r in rows]
    return table(cells, ["seed figure / table", "quantity", "conditions", "seed value",
                         "railregen", "difference (%)", "note"])


def not_available(items: list[tuple[str, str]]) -> list[str]:
    """The figures a study cannot reproduce yet, each with the reason."""
    from railregen.report.html import table

    return ["<p>Listed, not faked: these need models this release does not have.</p>",
            table([[a, b] for a, b in items], ["seed figure / quantity", "why not yet"])]


def runtime_section(runner: StudyRunner, record: dict) -> list[str]:
    from railregen.report.html import table

    compute = runner.compute_time()
    rows = [[name, c["runs"], c["worker_time_s"]] for name, c in compute.items()]
    total = sum(c["worker_time_s"] for c in compute.values())
    calls = [[c["time"], c["wall_time_s"], c["executed"], c["skipped"],
              c["fast_path_computed"], str(c["workers"]), c["cores"]]
             for c in record["calls"]]
    return [f"<p>Size <b>{html.escape(runner.size_name)}</b>: "
            f"<code>{html.escape(json.dumps(size_dict(runner.size)))}</code></p>",
            table(rows, ["part", "finished runs", "sum of worker wall times (s)"]),
            f"<p>Compute of all time-domain runs: {total:.0f} worker-s (compilation excluded); "
            f"on 2 cores about {total / 2:.0f} s plus about 20 s of start-up.</p>",
            table(calls, ["call", "wall time (s)", "runs executed", "runs skipped",
                          "fast-path tables computed", "workers", "cores"])]


def write_study_report(path: Path, title: str, sections: dict) -> Path:
    """The report as one self-contained HTML file, written atomically."""
    from railregen.report.html import write_report

    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        write_report(Path(tmp), title, sections)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path
