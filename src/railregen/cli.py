"""Command-line interface (thin layer over the Python API)."""

import typer

from railregen import __version__

app = typer.Typer(add_completion=False, no_args_is_help=True, help="railregen: regenerative railway suspensions.")


@app.command()
def version() -> None:
    """Print the railregen version."""
    typer.echo(__version__)
