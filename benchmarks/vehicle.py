"""Vehicle benchmark: real-time factor (simulated s / integration wall s, one core) of the
vertical model, each solver against the reference measured in the same run (issue 12).

Cases (CRH380A, 350 km/h, china-hsr): linear dampers (the explicit Dormand–Prince path); 8 PSRDs;
8 HERDs; 8 PSRDs + 4 secondary HERDs; 8 PSRDs on the ballasted track layer; 8 PSRDs and 8 PSRDs +
4 secondary HERDs with the second-order IMEX pair ``solver.scheme: ars232``. For each case the
default solver (``auto``: the partitioned IMEX integrator with regenerative dampers) and the
reference, the adaptive TR-BDF2 at its default rtol 1e-4 (what ``auto`` ran before issue 12),
on the same scenario and realisation; the reference covers a shorter run (it is slow) and real-
time factors are per simulated second. For the linear case the baseline is scipy ``solve_ivp``
RK45, the same Dormand–Prince pair, on the same compiled right-hand side over a window in
mid-run. Compilation is excluded (every integrator is compiled, or loaded from numba's cache,
before it is timed; ``compile_time_s`` reports it apart). Each figure is the best of ``--repeat``
runs, wall clock and, steadier on a shared machine, CPU time of the process. The process pins
itself to one core. Prints figures, asserts nothing. Run: ``python benchmarks/vehicle.py``
(``--quick``: shorter runs).
"""

import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

import railregen.vehicle.run as run
from railregen.config.scenario import scenario_from_dict
from railregen.vehicle.vertical import N_POW, output_layout, vertical_eval

CASES = (
    ("linear dampers", {"primary_damper": "linear"}),
    ("8 PSRDs", {"primary_damper": "psrd"}),
    ("8 HERDs", {"primary_damper": "herd"}),
    ("8 PSRDs + 4 secondary HERDs", {"primary_damper": "psrd",
                                     "secondary_damper": "herd-secondary"}),
    ("8 PSRDs, ballasted track layer", {"primary_damper": "psrd", "track_model": "ballasted"}),
    ("8 PSRDs, solver.scheme ars232", {"primary_damper": "psrd", "solver": {"scheme": "ars232"}}),
    ("8 PSRDs + 4 secondary HERDs, ars232", {"primary_damper": "psrd",
                                             "secondary_damper": "herd-secondary",
                                             "solver": {"scheme": "ars232"}}),
)


def timed(case: dict, length: float, method: str, repeat: int):
    """Integrate ``case`` over ``length`` m (50 m run-in) with ``method``: RTF (wall, CPU),
    steps, the method used, its step, compile time, and the run's states."""
    sc = scenario_from_dict({**case, "length": length, "run_in": 50.0,
                             "solver": {**case.get("solver", {}), "method": method}})
    sysd = run.build_system(sc)
    nd = len(sysd["configs"])
    ny = output_layout(nd, sysd["geometry"].n_track_lumps)["_total"][1]
    last = nd * N_POW + 2 * sysd["geometry"].n_track_lumps
    fs = sc.solver.sample_rate
    t_out = np.arange(int(np.floor(sysd["duration"] * fs)) + 1) / fs
    wall = cpu = np.inf
    for _ in range(repeat):
        start_cpu = time.process_time()
        res = run._integrate(sc, sysd, t_out, ny, last, None)
        cpu = min(cpu, time.process_time() - start_cpu - res.compile_time_s)
        wall = min(wall, res.wall_time_s)
    return sc, sysd, t_out, res, t_out[-1] / wall, t_out[-1] / max(cpu, 1e-9)


def rk45_baseline(sc, sysd, t_out, Z, window: float) -> float:
    """scipy RK45 on the same right-hand side from the run's state in mid-run: RTF."""
    k0 = t_out.size // 2
    t0 = t_out[k0]
    ny = output_layout(len(sysd["configs"]))["_total"][1]
    dz, y = np.empty(Z.shape[1]), np.empty(ny)

    def rhs(t, z):
        vertical_eval(t, z, sysd["args"], dz, y)
        return dz.copy()

    rhs(t0, Z[k0])
    start = time.perf_counter()
    sol = solve_ivp(rhs, (t0, t0 + window), Z[k0], method="RK45", rtol=sc.solver.rtol,
                    atol=sysd["atol_scale"] * sc.solver.rtol, max_step=sc.solver.max_step)
    if not sol.success:
        raise RuntimeError(sol.message)
    return window / (time.perf_counter() - start)


def main():
    quick = "--quick" in sys.argv
    repeat = 1 if quick else 2
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[-1]})
    length, ref_length = (300.0, 60.0) if quick else (1000.0, 150.0)
    print(f"vertical model, 350 km/h, china-hsr; default solver over {length:g} m, reference "
          f"over {ref_length:g} m; one core, best of {repeat}")
    for label, case in CASES:
        timed(case, 60.0, "auto", 1)                    # compile / load from the disk cache
        sc, sysd, t_out, res, rtf, rtf_cpu = timed(case, length, "auto", repeat)
        line = (f"{label}: {res.method}"
                + (f" h = {res.step * 1e3:.3g} ms" if res.step else "")
                + f", RTF {rtf:.3g} (CPU {rtf_cpu:.3g}), {res.stats[0] / t_out[-1]:.0f} "
                  f"steps/s, compile {res.compile_time_s:.2f} s")
        if case["primary_damper"] == "linear":
            base = rk45_baseline(sc, sysd, t_out, res.Z, 0.5)
            line += f"; scipy RK45, same RHS: RTF {base:.3g} -> {rtf / base:.1f}x"
        else:
            timed(case, 60.0, "reference", 1)
            _, _, t_ref, ref, rtf_ref, rtf_ref_cpu = timed(case, ref_length, "reference", 1)
            line += (f"; reference TR-BDF2 rtol 1e-4: RTF {rtf_ref:.3g} (CPU {rtf_ref_cpu:.3g})"
                     f", {ref.stats[0] / t_ref[-1]:.0f} steps/s -> {rtf / rtf_ref:.1f}x "
                     f"(CPU {rtf_cpu / rtf_ref_cpu:.1f}x)")
        print(line, flush=True)


if __name__ == "__main__":
    main()
