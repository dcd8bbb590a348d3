"""One way through the solvers for both vehicle models: the choice of method, the IMEX setup of
the dampers, compilation (timed apart) and the chunked integration with progress.

Each model hands in its :class:`ModelIntegrators`, compiled specialisations of the three
integrators on its own right-hand side (cached on disk by numba, so that a new process compiles
nothing), and its system dictionary (``args``, ``z0``, ``atol_scale``, ``damper_params``,
``damper_offsets``, ``damper_sizes``, ``n_head``, ``mass``, ``damper_G``).
"""

from __future__ import annotations

import math
import os
import time as _time
from collections.abc import Callable
from dataclasses import dataclass

import numba
import numpy as np

from railregen.config.scenario import Scenario
from railregen.damper import layout as L
from railregen.damper.kernel import imex_unsupported, node_slots
from railregen.errors import RailregenInputError, RailregenRunError
from railregen.solver.integrators import MAX_STEPS_PER_S

CHUNK_S = 1.0
"""Simulated time per call of the compiled integrator [s]; progress is reported in between."""

IMEX_STEP = 4.0e-4
"""Default step of the IMEX integrator [s] with the rigid track (issue 12; docs/validation.md
§5): every KPI of the acceptance cases within its tolerance of the reference solver. The error
falls as h³ where the mechanics dominate it (HERDs on german-high at 300 km/h: mean output
power 0.63 % at 0.5 ms, 0.07 % at 0.25 ms), as h where the stick band does (the force); 0.5 ms
left the former at the tolerance, 0.4 ms (5 steps per 2 ms output interval) puts it near
0.3 %. The wheelset modes on the Hertz contact (≈ 1 100–1 600 rad/s) lie well inside the
explicit part's stability region there (|R(iy)| ≤ 1 up to |hλ| = 2√2: to 1e-10 the explicit
tableau's stability polynomial is RK4's)."""

IMEX_STEP_SPRING_ACCUMULATORS = 5.0e-4
"""Default IMEX step of the vertical model on the rigid track when every regenerative damper
has a spring accumulator (the PSRD) [s]. Chosen by validation (docs/validation.md §5, the ten
acceptance cases at 2 000 m, this tree): at 0.5 ms the three cases with 8 PSRDs hold every
tolerance (largest mean output power +0.35 %, RMS force 0.14 %, peak force 0.95 %, wheelset
acceleration 0.62 %, energy balance 0.36 %), while a gas accumulator (HERD: RMS force +0.58 %,
peak force +2.56 % on china-hsr) or a line without accumulator (secondary HERD: peak force
+2.83 %) does not: their line node and shaft have a fast mode of their own (≈ 190 Hz with the
HERD's gas spring) and a larger force jump at reversals, which the stick band smooths over a
width ∝ h. 25 % fewer steps than :data:`IMEX_STEP`."""

IMEX_STABLE_H_LAMBDA = 1.0
"""Largest ``h·|λ|`` of the stiffest mechanical mode that the default step allows (a margin
of 2.8 on the explicit part's imaginary-axis limit, for accuracy of the lightly damped
track modes): with the track layer (rail on pad, ≈ 4 000 rad/s) the default step shrinks to
``1/|λ|``."""

STICK_BAND_FACTOR = 4.0
"""Default κ of the stick band (:func:`railregen.damper.regenerative.stick_band_half_width`):
the band's slope times ``h·g_dd`` is κ/2."""

MAX_NODE_FAILURES = 1000
"""Line-node solves without convergence after which an IMEX run gives up."""

MEMORY_BASE_BYTES = 4.0e8
"""Resident memory of a vehicle run besides its results: Python, numpy, scipy, numba and the
compiled kernels (measured, ``benchmarks/memory.py``: 429 MiB peak for a 2 km PSRD run, about
40 MB of it results)."""

MEMORY_PER_RECORDED_BYTE = 2.0
"""Peak bytes per byte the solver records: its output and the results Dataset copied from it
(measured: 3.8 kB per output sample of a 20 km PSRD run against 1.9 kB recorded)."""

DEFAULT_MEMORY_SHARE = 0.8
"""Share of the machine's physical memory a run may expect to use when
``solver.max_memory_gb`` is not set."""


def expected_memory(n_samples: int, n_columns: int) -> float:
    """Expected peak resident memory [bytes] of a run recording ``n_columns`` float64 columns
    (states, outputs, energies) at ``n_samples`` output times."""
    return MEMORY_BASE_BYTES + MEMORY_PER_RECORDED_BYTE * 8.0 * n_samples * n_columns


def memory_limit(sc: Scenario) -> tuple[float, str]:
    """The memory a run may expect to use [bytes], and where the limit comes from."""
    if sc.solver.max_memory_gb is not None:
        return sc.solver.max_memory_gb * 1e9, f"solver.max_memory_gb = {sc.solver.max_memory_gb:g}"
    try:
        physical = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not a POSIX system
        return math.inf, "no limit"
    return (DEFAULT_MEMORY_SHARE * physical,
            f"{100 * DEFAULT_MEMORY_SHARE:.0f} % of this machine's {physical / 1e9:.1f} GB "
            "(solver.max_memory_gb to change it)")


MIN_STEPS_PER_CHUNK = 20_000
"""The guard's floor for one chunk (short chunks at the end of a run)."""


@dataclass(frozen=True)
class ModelIntegrators:
    """A model's compiled integrators (uniform signatures, any of them may be a plain Python
    function for models whose right-hand side numba cannot cache)."""

    dopri5: Callable      # (args, z0, t, ny, last_power, rtol, atol, h_max, max_steps)
    tr_bdf2: Callable     # (... , h_max, max_steps, n_head, block_off, block_size)
    imex: Callable        # (args, z0, t, ny, last_power, n_sub, node, omega, damper, dP, fails)
    imex_ars232: Callable  # the same with solver.scheme ars232


def regenerative_present(sysd: dict) -> bool:
    """Whether any damper of the system is regenerative."""
    return any(int(p[L.KIND]) == L.REGENERATIVE for p in sysd["damper_params"])


def imex_obstacle(sysd: dict) -> str | None:
    """Why the IMEX integrator cannot run this system (the first damper feature it lacks)."""
    for name, p in zip(sysd["damper_names"], sysd["damper_params"], strict=True):
        why = imex_unsupported(p)
        if why is not None:
            return f"damper {name} has {why}"
    return None


def choose_method(sc: Scenario, sysd: dict, explicit_ok: bool = True) -> str:
    """``"dopri5"``, ``"tr-bdf2"`` or ``"imex"``: the scenario's choice or, for ``"auto"``,
    the IMEX integrator whenever a regenerative damper is present (TR-BDF2 where a damper
    needs the reference formulation: compressible chambers, the compliant line, a massless
    shaft), otherwise the explicit method. A model whose mechanics are too stiff for an
    explicit step (a track layer far stiffer than the presets) passes ``explicit_ok = False``
    and gets TR-BDF2 either way.

    ``"reference"`` is TR-BDF2. Asking for ``"imex"`` where it cannot run is an input error.
    """
    method = sc.solver.method
    if method == "reference":
        return "tr-bdf2"
    if method == "imex":
        why = imex_obstacle(sysd)
        if why is not None:
            raise RailregenInputError(
                f"solver.method = 'imex': {why}, which only the reference solver takes "
                f"(allowed: reference, tr-bdf2 or auto for this vehicle)")
        return "imex"
    if method != "auto":
        return method
    if regenerative_present(sysd) and explicit_ok and imex_obstacle(sysd) is None:
        return "imex"
    if regenerative_present(sysd) or not explicit_ok:
        return "tr-bdf2"
    return "dopri5"


def damper_mobility(mass: np.ndarray, damper_G: np.ndarray) -> np.ndarray:
    """``g_dd = G_d·M⁻¹·G_dᵀ`` of every damper [1/kg]: its extension's acceleration per newton
    of its own force (diagonal mass matrix)."""
    return np.einsum("dj,j,dj->d", damper_G, 1.0 / np.asarray(mass, float), damper_G)


def vertical_imex_step(damper_params: np.ndarray) -> float:
    """The vertical model's default IMEX step [s]: :data:`IMEX_STEP_SPRING_ACCUMULATORS` when
    every regenerative damper of ``damper_params`` (one parameter vector per row,
    :mod:`railregen.damper.layout`) has a spring accumulator, else :data:`IMEX_STEP`."""
    regenerative = [p for p in np.atleast_2d(damper_params) if node_slots(p) is not None]
    if regenerative and all(int(p[L.ACC_KIND]) == L.ACC_SPRING for p in regenerative):
        return IMEX_STEP_SPRING_ACCUMULATORS
    return IMEX_STEP


def imex_substeps(sc: Scenario, stiffest: float = 0.0,
                  default_step: float = IMEX_STEP) -> tuple[int, float]:
    """Steps per output interval and the step [s] of an IMEX run.

    The requested step (``solver.step``, default ``default_step``, the model's
    (:data:`IMEX_STEP`, :func:`vertical_imex_step`), or ``1/|λ|`` of the stiffest mechanical
    mode ``stiffest`` [rad/s] when that is shorter, :data:`IMEX_STABLE_H_LAMBDA`) is shortened
    to the largest that divides the output interval ``1/sample_rate``.
    """
    h = sc.solver.step
    if h is None:
        h = default_step
        if stiffest > 0.0:
            h = min(h, IMEX_STABLE_H_LAMBDA / stiffest)
    dt_out = 1.0 / sc.solver.sample_rate
    n_sub = max(1, math.ceil(dt_out / h * (1.0 - 1e-12)))
    return n_sub, dt_out / n_sub


def imex_setup(sc: Scenario, sysd: dict, step: float):
    """The dampers' parameters with their stick bands for ``step`` and the IMEX index arrays.

    Returns ``(dP, node_state, omega_state, damper_index)``: ``dP`` is a copy of the system's
    damper parameters with ``p[STICK_BAND] = h·g_dd/κ`` on every regenerative damper
    (:func:`damper_mobility`, κ = ``solver.stick_band_factor``); the three int arrays give,
    per regenerative damper, the global index of its line node and of its shaft speed, and
    its damper index.
    """
    dP = np.array(sysd["damper_params"], float, copy=True)
    g_dd = damper_mobility(sysd["mass"], sysd["damper_G"])
    node, omega, which = [], [], []
    for d, p in enumerate(dP):
        slots = node_slots(p)
        if slots is None:
            continue
        p[L.STICK_BAND] = step * g_dd[d] / sc.solver.stick_band_factor
        off = int(sysd["damper_offsets"][d])
        node.append(off + slots[0])
        omega.append(off + slots[1])
        which.append(d)
    as_int = lambda a: np.array(a, dtype=np.int64)  # noqa: E731
    return dP, as_int(node), as_int(omega), as_int(which)


def _compile(fn, args) -> float:
    """Compile (or load from numba's disk cache) ``fn`` for ``args``' types; seconds taken."""
    if not isinstance(fn, numba.core.registry.CPUDispatcher):
        return 0.0
    sig = tuple(numba.typeof(a) for a in args)
    if sig in fn.overloads:
        return 0.0
    start = _time.perf_counter()
    fn.compile(sig)
    return _time.perf_counter() - start


@dataclass
class Integration:
    """What :func:`integrate_in_chunks` returns: states, outputs, integrated outputs, solver
    counters, the method, its fixed step (IMEX) and the compile and integration wall times."""

    Z: np.ndarray
    Y: np.ndarray
    E: np.ndarray
    stats: np.ndarray
    method: str
    step: float | None
    compile_time_s: float
    wall_time_s: float
    scheme: str = ""

    def __iter__(self):
        """``Z, Y, E, stats = integration`` (the tuple of the integrators themselves)."""
        return iter((self.Z, self.Y, self.E, self.stats))


def step_guard(chunk: np.ndarray) -> int:
    """The adaptive integrators' step limit for one chunk of output times (the guard
    :data:`MAX_STEPS_PER_S`)."""
    return max(MIN_STEPS_PER_CHUNK, int(math.ceil((chunk[-1] - chunk[0]) * MAX_STEPS_PER_S)))


def integrate_in_chunks(sc: Scenario, sysd: dict, t_out: np.ndarray, integrators:
                        ModelIntegrators, *, method: str, ny: int, last_power: int,
                        explicit_max_step: float, z0: np.ndarray | None = None,
                        stiffest: float = 0.0, imex_step: float = IMEX_STEP,
                        progress: Callable[[float, float], None] | None = None,
                        status: Callable[[str], None] | None = None,
                        model: str = "vehicle",
                        diagnose: Callable[[float, np.ndarray], str] | None = None,
                        y_columns: np.ndarray | None = None,
                        e_columns: np.ndarray | None = None) -> Integration:
    """Run a model's compiled integrator over ``t_out`` in chunks of :data:`CHUNK_S` simulated
    seconds.

    ``method``: ``"dopri5"``, Dormand–Prince 5(4) with steps up to ``explicit_max_step``;
    ``"tr-bdf2"``, the block-structured TR-BDF2 (the reference); ``"imex"``, the partitioned
    IMEX pair ``solver.scheme`` (ARS(3,4,3) by default) at the fixed step of
    :func:`imex_substeps` (``stiffest``: the model's stiffest mechanical mode [rad/s];
    ``imex_step``: the model's default step, :func:`vertical_imex_step`). Outputs
    ``0 … last_power`` are integrated in time (the energies). Each chunk restarts from the
    previous chunk's final state, energies are carried over and the counters summed. Before the
    first chunk the integrator is compiled (or loaded from the disk cache), timed apart, with
    ``status("compiling …")``; between chunks
    ``progress(simulated_s, total_s)`` is called.

    Guards (issue 17): an adaptive method that needs more than :data:`MAX_STEPS_PER_S` steps
    per simulated second, an IMEX run with more than :data:`MAX_NODE_FAILURES` unconverged node
    solves, or a run past ``solver.max_wall_s`` ends with a
    :class:`~railregen.errors.RailregenRunError` saying where; ``diagnose(t, z)``, given by the
    model, adds what the state looked like at the last output time reached. Before anything is
    compiled, a run whose :func:`expected_memory` exceeds :func:`memory_limit` is refused
    (:class:`~railregen.errors.RailregenInputError`); one expected to need more than 1 GB says
    so through ``status``.

    ``y_columns``, ``e_columns``: the output and integrated-output columns to record
    (``Integration.Y``, ``.E`` hold those, in that order;
    :func:`railregen.vehicle.shared.recorded_columns`, ``recorded_energy_columns``); None: all.
    """
    per = max(int(round(CHUNK_S * sc.solver.sample_rate)), 1)
    max_wall = sc.solver.max_wall_s
    z = sysd["z0"] if z0 is None else np.asarray(z0, float)
    atol = sysd["atol_scale"] * sc.solver.rtol
    args = sysd["args"]
    step = None
    if method == "dopri5":
        fn = integrators.dopri5

        def arguments(z, chunk):
            return (args, z, chunk, ny, last_power, sc.solver.rtol, atol, explicit_max_step,
                    step_guard(chunk))
    elif method == "tr-bdf2":
        fn = integrators.tr_bdf2

        def arguments(z, chunk):
            return (args, z, chunk, ny, last_power, sc.solver.rtol, atol, sc.solver.max_step,
                    step_guard(chunk), sysd["n_head"], sysd["damper_offsets"],
                    sysd["damper_sizes"])
    elif method == "imex":
        fn = integrators.imex_ars232 if sc.solver.scheme == "ars232" else integrators.imex
        n_sub, step = imex_substeps(sc, stiffest, imex_step)
        dP, node, omega, which = imex_setup(sc, sysd, step)
        i_dp = sysd["args_damper_slot"]
        args = (*args[:i_dp], dP, *args[i_dp + 1:])

        def arguments(z, chunk):
            return (args, z, chunk, ny, last_power, n_sub, node, omega, which, dP,
                    MAX_NODE_FAILURES)
    else:
        raise RailregenInputError(f"solver.method = {method!r}: allowed: auto, imex, "
                                  f"reference, tr-bdf2, dopri5")
    n_columns = (z.size + (ny if y_columns is None else len(y_columns))
                 + (last_power + 1 if e_columns is None else len(e_columns)))
    need = expected_memory(t_out.size, n_columns)
    limit, source = memory_limit(sc)
    if need > limit:
        raise RailregenInputError(
            f"{model} run: expected peak memory {need / 1e9:.2f} GB for {t_out.size:,} output "
            f"samples of {n_columns} columns exceeds {limit / 1e9:.2f} GB ({source}); allowed: "
            "a shorter length, a lower solver.sample_rate, or a larger solver.max_memory_gb")
    if status is not None:
        if need > 1e9:
            status(f"expected peak memory {need / 1e9:.1f} GB, results about "
                   f"{8.0 * t_out.size * n_columns / 1e9:.1f} GB")
        status(f"compiling the {method} integrator (numba; cached for later runs)")
    compile_s = _compile(fn, arguments(z, t_out[:2].copy()))
    if status is not None:
        status("integrating")
    start = _time.perf_counter()
    # the whole output is allocated once and filled chunk by chunk: collecting the chunks and
    # concatenating them held every output twice at the end (1.3 of the 1.6 GB peak of a 20 km
    # vertical run, issue 17)
    out_z = out_y = out_e = None
    stats = np.zeros(6, dtype=np.int64)
    e0 = np.zeros(last_power + 1)
    k = 0
    while k < t_out.size - 1:
        chunk = t_out[k:min(k + per, t_out.size - 1) + 1]
        Z, Y, E, st = fn(*arguments(z, chunk))
        stats[:5] += st[:5]
        if st[5]:
            t_stop = float(chunk[Z.shape[0] - 1])
            if method == "imex":
                what = "too many line-node solves did not converge"
            else:
                done = int(st[0] + st[1])
                what = (f"more than {MAX_STEPS_PER_S:,} steps per simulated second "
                        f"({done:,} steps, mean step {1e6 * (chunk[-1] - chunk[0]) / done:.2g} "
                        f"µs, in the chunk from t = {chunk[0]:.3f} s): the system stiffened "
                        "beyond what the model resolves (wheel lift-off or flange contact on a "
                        "rough track, an extreme damper setting); the results up to there "
                        "are not kept")
            if diagnose is not None:
                try:
                    what += "; at that time " + diagnose(t_stop, Z[-1])
                except Exception:  # pragma: no cover - the diagnosis must not mask the stop
                    pass
            raise RailregenRunError(f"{model} integration ({method}) stopped at "
                                    f"t = {t_stop:.4f} s: {what}")
        first = 0 if k == 0 else 1
        if out_z is None:
            out_z = np.empty((t_out.size, Z.shape[1]))
            out_y = np.empty((t_out.size, Y.shape[1] if y_columns is None
                              else len(y_columns)))
            out_e = np.empty((t_out.size, E.shape[1] if e_columns is None
                              else len(e_columns)))
        rows = slice(k + first, k + Z.shape[0])
        out_z[rows] = Z[first:]
        out_y[rows] = Y[first:] if y_columns is None else Y[first:, y_columns]
        out_e[rows] = (E[first:] + e0) if e_columns is None else E[first:, e_columns] + \
            e0[e_columns]
        e0 = e0 + E[-1]
        z = Z[-1].copy()
        k += chunk.size - 1
        if progress is not None:
            progress(float(t_out[k]), float(t_out[-1]))
        if max_wall is not None and k < t_out.size - 1 \
                and _time.perf_counter() - start > max_wall:
            raise RailregenRunError(
                f"{model} integration ({method}) stopped at t = {t_out[k]:.4f} s of "
                f"{t_out[-1]:.4f} s: solver.max_wall_s = {max_wall:g} s of wall-clock time "
                "reached")
    wall = _time.perf_counter() - start
    return Integration(out_z, out_y, out_e, stats, method, step, compile_s, wall,
                       sc.solver.scheme if method == "imex" else "")


def solver_attrs(run: Integration, sim_s: float) -> dict:
    """Dataset attributes of the solve: method, step, counters, compile and wall times, and
    the real-time factor (simulated over integration wall time, compile excluded)."""
    st = run.stats
    return {"solver_method": run.method, "solver_scheme": run.scheme,
            "solver_step_s": run.step or 0.0,
            "solver_steps": int(st[0]), "solver_rejected_steps": int(st[1]),
            "solver_rhs_evaluations": int(st[2]), "solver_jacobians": int(st[3]),
            "solver_newton_failures": int(st[4]), "wall_time_s": run.wall_time_s,
            "compile_time_s": run.compile_time_s, "simulated_time_s": sim_s}
