"""What every command of the CLI shares: one-line errors, Ctrl-C, output folders.

Kept apart from :mod:`railregen.cli` so that the commands living in their own packages
(``contact``, ``track``, ``stability``, ``sweep``, ``study``) use it without importing the main
CLI (which imports them). Light at import: typer and the standard library only.
"""

from __future__ import annotations

import errno
import sys
from collections.abc import Callable
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated

import typer

from railregen.errors import RailregenInputError, RailregenRunError

INTERRUPTED = 130
"""Exit status after Ctrl-C (128 + SIGINT, the shell convention)."""

OverwriteOpt = Annotated[bool, typer.Option(
    help="replace the files of a non-empty --out folder (only railregen output files)")]


_SIGINT_SEEN = False


def record_sigint(signum, frame):
    """SIGINT handler of the CLI: Python's own (raise KeyboardInterrupt), which also records
    that a Ctrl-C arrived, for :func:`is_interrupt`."""
    global _SIGINT_SEEN
    _SIGINT_SEEN = True
    raise KeyboardInterrupt


def is_interrupt(exc: BaseException) -> bool:
    """Whether ``exc`` is, or was raised while handling, a KeyboardInterrupt, or came after a
    Ctrl-C that this process received (:func:`record_sigint`).

    A Ctrl-C that lands inside a numba-compiled call surfaces as ``SystemError: CPUDispatcher(…)
    returned a result with an exception set`` whose context is the KeyboardInterrupt; one that
    lands while a C extension module initialises (a lazy import of the plotting or file stack)
    as ``ImportError: initialization failed``, with no trace of the interrupt but the signal.
    """
    if _SIGINT_SEEN:
        return True
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False


class QuietAfterInterrupt:
    """``sys.unraisablehook`` of the CLI (:func:`install_quiet_unraisable_hook`): after a
    Ctrl-C (:func:`record_sigint`), or for a KeyboardInterrupt itself, an exception that
    Python cannot raise (one in a finaliser) is not reported; anything else goes to the hook
    that was installed before (Python's own, or a test runner's).

    An object that Ctrl-C interrupted halfway through its construction is finalised later
    with its attributes missing: a NetCDF file of h5netcdf raised ``AttributeError`` in its
    ``close``, and Python printed ``Exception ignored in: … Traceback …`` beside the
    command's one line (seen in CI, from a sweep worker; the workers now ignore Ctrl-C,
    :func:`railregen.sweep.worker.init_local_worker`; this covers the CLI's own process).
    """

    def __init__(self, previous):
        self.previous = previous

    def __call__(self, unraisable) -> None:
        if _SIGINT_SEEN or isinstance(unraisable.exc_value, KeyboardInterrupt):
            return
        self.previous(unraisable)


def install_quiet_unraisable_hook() -> None:
    """Put :class:`QuietAfterInterrupt` in front of the current ``sys.unraisablehook`` (once:
    a second call in the same process changes nothing)."""
    if not isinstance(sys.unraisablehook, QuietAfterInterrupt):
        sys.unraisablehook = QuietAfterInterrupt(sys.unraisablehook)


OUTPUT_DEVICE_ERRNOS = (errno.ENOSPC, errno.EDQUOT, errno.EROFS, errno.EFBIG)
"""Write errors of the output device that :func:`guarded` reports as one line."""


def output_device_message(exc: OSError) -> str:
    """One line for a write error of the output device (full, over quota, read-only)."""
    if exc.errno == errno.ENOSPC and "no space left" in str(exc.strerror or ""):
        return str(exc.strerror)
    what = {errno.ENOSPC: "no space left on the output device",
            errno.EDQUOT: "disk quota exceeded on the output device",
            errno.EROFS: "the output device is read-only",
            errno.EFBIG: "file too large for the output device"}[exc.errno]
    name = f" ({exc.filename})" if exc.filename else ""
    return f"{what}{name}"


@contextmanager
def guarded(kept: Callable[[], int] | None = None):
    """Input errors → ``error: …`` (one line, exit 2); a run that cannot finish (a solver
    guard, :class:`railregen.errors.RailregenRunError`) or an output device that is full,
    over quota or read-only → ``error: …`` (one line, exit 1; the staged output is removed);
    Ctrl-C → one line, exit 130.

    ``kept`` (sweeps, studies) counts the finished runs left in the folder for the message
    ``interrupted; N finished runs kept``; without it the message is ``interrupted; nothing
    written`` (the command's output is staged, :func:`railregen.io.staged_output`).
    """
    try:
        yield
    except RailregenInputError as exc:
        typer.echo(f"error: {exc}", err=True)
        raise typer.Exit(2) from None
    except RailregenRunError as exc:
        typer.echo(f"error: {exc}", err=True)
        sys.stderr.flush()
        raise typer.Exit(1) from None
    except OSError as exc:
        if exc.errno not in OUTPUT_DEVICE_ERRNOS:
            raise
        typer.echo(f"error: {output_device_message(exc)}; nothing of this run was kept",
                   err=True)
        sys.stderr.flush()
        raise typer.Exit(1) from None
    except (KeyboardInterrupt, Exception) as exc:
        if not is_interrupt(exc):
            raise
        msg = "interrupted; nothing written" if kept is None else \
            f"interrupted; {kept()} finished runs kept"
        typer.echo(msg, err=True)
        # a progress display may still hold sys.stderr behind its redirection proxy, whose
        # buffer the exit would drop
        sys.stderr.flush()
        raise typer.Exit(INTERRUPTED) from None


def finished_runs(folder: Path) -> int:
    """Finished sweep runs under ``folder`` (``runs/<hash>.json`` beside its ``.nc``)."""
    folder = Path(folder)
    if not folder.is_dir():
        return 0
    return sum(1 for p in folder.rglob("runs/*.json")
               if not p.name.endswith(".error.json") and p.with_suffix(".nc").exists())
