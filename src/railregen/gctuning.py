"""Python's cyclic garbage collector while numba compiles (issue 12: cold start).

Numba's compiler builds millions of Python objects (IR, type information, LLVM wrappers), many
of which live through a whole compile, so they reach the oldest generation, and every full
collection then traverses them and everything else alive, freeing little. While any numba
dispatcher compiles (numba's ``"numba:compile"`` event, raised under numba's global compiler
lock, so one thread at a time), the collector's third threshold, the number of collections of
the middle generation between two full ones, is raised to :data:`COMPILE_FULL_COLLECTION_EVERY`;
the young generations are collected as usual and the thresholds are restored when the
outermost compile ends. Loading from numba's disk cache raises no event and is not affected.

Measured on a cold cache, one core, ``railregen run --model full --damper psrd --length 300``
(two interleaved pairs, the machine's speed drifting between them): 61.9 → 51.2 s and 83.0 →
67.3 s, peak memory 716 → 781 MB and 726 → 781 MB. Pausing the collector altogether saved about
as much (61.9 → 48.9 s) but raised the peak to 976 MB; a threshold of 1000 gave 47.7 s at
1240 MB.
"""

from __future__ import annotations

import gc

from numba.core import event

COMPILE_FULL_COLLECTION_EVERY = 100
"""The collector's third threshold while numba compiles (Python's default: 10)."""


class CompileCollectorPolicy(event.Listener):
    """Raises the collector's third threshold to :data:`COMPILE_FULL_COLLECTION_EVERY` from
    the start of the outermost numba compile to its end (nested compiles count once)."""

    def __init__(self):
        self.depth = 0
        self.saved: tuple[int, int, int] | None = None

    def on_start(self, ev) -> None:
        self.depth += 1
        if self.depth == 1:
            self.saved = gc.get_threshold()
            first, second, third = self.saved
            gc.set_threshold(first, second, max(third, COMPILE_FULL_COLLECTION_EVERY))

    def on_end(self, ev) -> None:
        self.depth -= 1
        if self.depth == 0 and self.saved is not None:
            gc.set_threshold(*self.saved)
            self.saved = None


_POLICY: CompileCollectorPolicy | None = None


def install_compile_policy() -> CompileCollectorPolicy:
    """Register :class:`CompileCollectorPolicy` for numba's compile event, once per process
    (``import railregen.solver`` does, which every simulation path imports); returns the
    registered listener."""
    global _POLICY
    if _POLICY is None:
        _POLICY = CompileCollectorPolicy()
        event.register("numba:compile", _POLICY)
    return _POLICY
