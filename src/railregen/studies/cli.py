"""``railregen study`` (registered in the main CLI; light at import, the study loads in the
command)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer


def study(
    name: Annotated[str, typer.Argument(help="psrd | herd | load-design (docs/studies.md)")],
    out: Annotated[Path, typer.Option(help="study folder (sweep parts, tables, report.html)")],
    quick: Annotated[bool, typer.Option(
        help="reduced size: a few minutes on 2 cores instead of the full study")] = False,
    workers: Annotated[int | None, typer.Option(
        help="local worker processes (0: run in this process)",
        show_default="every core")] = None,
    scheduler: Annotated[str | None, typer.Option(
        help="address of a Dask scheduler, e.g. tcp://10.0.0.5:8786 (instead of local "
             "workers)", show_default="none")] = None,
    size: Annotated[str | None, typer.Option(
        hidden=True, help="study size by name (full, quick, smoke); smoke is the CI size")
                    ] = None,
) -> None:
    """Run a study (speeds in km/h), resuming what is already in --out, and write
    --out/report.html with the seeds' values beside ours. Exit status 1 when a run failed."""
    from railregen.clitools import finished_runs, guarded
    from railregen.io import check_output_folder
    from railregen.studies import run_study

    if size is not None and quick:
        typer.echo("error: --quick and --size: give one", err=True)
        raise typer.Exit(2)
    with guarded():
        check_output_folder(out, resume=True)
    with guarded(kept=lambda: finished_runs(out)):
        result = run_study(name, out, size or ("quick" if quick else "full"), workers=workers,
                           scheduler=scheduler)
    typer.echo(result.text())
    if result.failed:
        raise typer.Exit(1)
