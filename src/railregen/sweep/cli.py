"""``railregen sweep`` and ``railregen report`` (registered in the main CLI).

Kept light at import (the main CLI imports it at start-up): the engine loads in the command.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer


def _fail(exc: Exception) -> None:
    typer.echo(f"error: {exc}", err=True)
    raise typer.Exit(2)


def sweep(
    spec: Annotated[Path, typer.Argument(help="sweep YAML: base scenario, axes, zip, "
                                              "master_seed (docs/sweeps.md)")],
    out: Annotated[Path, typer.Option(help="sweep folder (runs/, kpis.parquet)")] = Path(
        "sweep-output"),
    workers: Annotated[int | None, typer.Option(
        help="local worker processes (0: run in this process)",
        show_default="every core")] = None,
    scheduler: Annotated[str | None, typer.Option(
        help="address of a Dask scheduler, e.g. tcp://10.0.0.5:8786 (instead of local "
             "workers)", show_default="none")] = None,
    retry_failed: Annotated[bool, typer.Option(
        help="also rerun the points whose run raised before")] = False,
) -> None:
    """Run a sweep of vehicle runs (speeds in km/h), resuming what is already in --out; write
    runs/<hash>.nc + .json per run and kpis.parquet. Exit status 1 when a point failed, is
    invalid or was not run."""
    from railregen.clitools import finished_runs, guarded
    from railregen.io import check_output_folder
    from railregen.sweep.engine import run_sweep

    with guarded():
        check_output_folder(out, resume=True)
    with guarded(kept=lambda: finished_runs(out)):
        result = run_sweep(spec, out, workers=workers, scheduler=scheduler,
                           retry_failed=retry_failed)
    typer.echo(f"{result.text()}  -> {out / 'kpis.parquet'}")
    bad = result.table[result.table["status"] != "ok"]
    for _, row in bad.head(20).iterrows():
        typer.echo(f"  point {row['point']} ({row['run']}): {row['status']}: {row['error']}",
                   err=True)
    if len(bad):
        raise typer.Exit(1)


def report(
    folder: Annotated[Path, typer.Argument(help="sweep folder written by `railregen sweep`")],
    out: Annotated[Path | None, typer.Option(help="HTML file",
                                             show_default="FOLDER/report.html")] = None,
) -> None:
    """Self-contained HTML report of a sweep: power maps, efficiency and comfort tables, trend
    plots against the linear-damper baseline, failed runs."""
    from railregen.clitools import guarded
    from railregen.sweep.report import write_sweep_report

    with guarded():
        path = write_sweep_report(folder, out)
    typer.echo(f"report: {path}")
