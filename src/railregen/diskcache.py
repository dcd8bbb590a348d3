"""A disk cache of arrays that are slow to build and the same in every run (the wheel–rail
contact tables of the standard profiles: about 3.5 s of each 3-D run's start, issue 12).

Where: the folder named by ``RAILREGEN_CACHE_DIR``, else the user's cache folder
(``platformdirs.user_cache_dir("railregen")``, e.g. ``~/.cache/railregen`` on Linux);
``RAILREGEN_CACHE_DIR=off`` turns the cache off. An entry is one ``.npz`` file (no pickles)
named by a SHA-256 digest of what it depends on: the caller's key (every argument of the
build), and :func:`source_fingerprint` (railregen's own source files and the numpy and scipy
versions that computed it), so that an edited or upgraded railregen never reads what an older
one wrote. Entries live in a folder per kind and fingerprint; a kind keeps the folders of the
:data:`KEEP_FINGERPRINTS` fingerprints used last and drops older ones when a new one starts
(so the cache does not grow with every upgrade, and a few installs side by side share it).
Entries are written atomically (:func:`railregen.io.atomic_write`), so that processes that build
the same entry at once do not disturb each other; an unreadable entry is rebuilt and replaced,
and a cache that cannot be written is skipped (the build's result is returned all the same).
"""

from __future__ import annotations

import functools
import hashlib
import os
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

from railregen.io import atomic_write

CACHE_ENV = "RAILREGEN_CACHE_DIR"
"""Environment variable: the cache folder, or ``off`` for no cache."""

PACKAGE_DIR = Path(__file__).resolve().parent

KEEP_FINGERPRINTS = 4
"""Fingerprint folders kept per kind of entry (the most recently used)."""


def cache_dir() -> Path | None:
    """The cache folder (:data:`CACHE_ENV`, else the user's cache folder); None: off."""
    chosen = os.environ.get(CACHE_ENV, "").strip()
    if chosen.lower() == "off":
        return None
    if chosen:
        return Path(chosen)
    import platformdirs

    return Path(platformdirs.user_cache_dir("railregen", appauthor=False))


@functools.cache
def source_fingerprint(root: Path = PACKAGE_DIR) -> str:
    """SHA-256 digest of every ``.py`` file under ``root`` (relative path and bytes) and of
    the numpy and scipy versions: what a cached result may depend on (about 10 ms)."""
    import scipy

    digest = hashlib.sha256(f"numpy {np.__version__} scipy {scipy.__version__}".encode())
    for path in sorted(Path(root).rglob("*.py")):
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def entry_path(kind: str, key: tuple) -> Path | None:
    """The file of the entry ``kind``/``key`` (``key``: a tuple of str, int, float, bool;
    floats by their exact ``repr``); None when the cache is off."""
    folder = cache_dir()
    if folder is None:
        return None
    fingerprint = source_fingerprint()
    digest = hashlib.sha256(repr((kind, key, fingerprint)).encode()).hexdigest()
    return folder / kind / fingerprint[:16] / f"{digest[:40]}.npz"


def _prune(kind_folder: Path, keep: Path) -> None:
    """Drop all but the :data:`KEEP_FINGERPRINTS` most recently used fingerprint folders of a
    kind (``keep`` among them)."""
    import shutil

    try:
        others = [d for d in kind_folder.iterdir() if d.is_dir() and d != keep]
        others.sort(key=lambda d: d.stat().st_mtime, reverse=True)
        for old in others[KEEP_FINGERPRINTS - 1:]:
            shutil.rmtree(old, ignore_errors=True)
    except OSError:
        pass


def _load(path: Path) -> dict[str, np.ndarray] | None:
    try:
        with np.load(path, allow_pickle=False) as data:
            return {name: data[name] for name in data.files}
    except (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile):
        return None     # missing, truncated or foreign: rebuilt


def _store(path: Path, arrays: dict[str, np.ndarray]) -> None:
    try:
        if not path.parent.is_dir():
            path.parent.mkdir(parents=True, exist_ok=True)
            _prune(path.parent.parent, path.parent)
        atomic_write(path, lambda fh: np.savez(fh, **arrays), binary=True)
    except OSError:         # read-only or full device: the cache is an optimisation only
        pass


def cached_arrays(kind: str, key: tuple, build: Callable[[], dict[str, np.ndarray]]
                  ) -> dict[str, np.ndarray]:
    """The arrays ``build()`` returns for ``key``, from the cache when an entry is there,
    else built and stored. ``build`` must depend on nothing but ``key`` and railregen's code.
    """
    path = entry_path(kind, key)
    if path is not None:
        found = _load(path)
        if found is not None:
            try:
                os.utime(path.parent)       # this fingerprint's folder: used now
            except OSError:
                pass
            return found
    arrays = {name: np.asarray(value) for name, value in build().items()}
    if path is not None:
        _store(path, arrays)
    return arrays
