"""IMEX accuracy benchmark: the table of docs/validation.md §5 (issue 12), regenerated.

For each case (CRH380A vertical model: 8 PSRDs, 8 HERDs, 8 PSRDs + 4 secondary HERDs on
china-hsr at 350 km/h, german-high at 300 km/h and fra-6 at 250 km/h; 8 PSRDs on the ballasted
track layer) the default solver (``auto``: the partitioned IMEX integrator at its default step)
against the reference, the adaptive TR-BDF2 at rtol 1e-5, on the same scenario and
realisation. Prints one Markdown row per case: the largest deviation over the dampers of each
damper KPI (signed, %), over the positions of each RMS acceleration (|%|), of N_MV at the
carbody centre, and the whole-vehicle energy balance error of both runs. The issue's tolerances
are 0.5 % (mean powers, efficiency, RMS velocity and force), 2 % (peak force), 1 %
(accelerations, N_MV) and 0.5 % (energy balance). Prints figures, asserts nothing (the CI
subset with the tolerances is ``tests/reference/test_imex_reference.py``).

Run: ``python benchmarks/imex_accuracy.py`` (2 000 m after a 200 m run-in, ≈ 9 min on one core;
``--quick``: 500 m, the three china-hsr cases and the track layer only; ``--step S``: the IMEX
step ``S`` seconds instead of the default; ``--scheme NAME``: another IMEX pair,
``solver.scheme``; ``--band K``: the stick band factor ``solver.stick_band_factor``; ``--case
TEXT``: only the cases whose label contains ``TEXT``, e.g. ``--case "8 PSRD, china"``).
"""

import sys
import time

import numpy as np

from railregen.config.scenario import scenario_from_dict
from railregen.vehicle.run import simulate
from railregen.vehicle.summary import run_summary

DAMPERS = (("8 PSRD", {"primary_damper": "psrd"}),
           ("8 HERD", {"primary_damper": "herd"}),
           ("8 PSRD + 4 HERD-sec", {"primary_damper": "psrd",
                                    "secondary_damper": "herd-secondary"}))
TRACKS = (("china-hsr", 350), ("german-high", 300), ("fra-6", 250))
DAMPER_KPIS = ("mean_input_power_W", "mean_output_power_W", "efficiency", "rms_velocity_m_s",
               "rms_force_N", "peak_force_N")
VEHICLE_KPIS = ("carbody_rms_acceleration_z_m_s2", "bogie_rms_acceleration_z_m_s2",
                "wheelset_rms_acceleration_z_m_s2")


def cases(quick: bool):
    """(label, scenario fields) of every case."""
    out = []
    for track, speed in TRACKS[:1] if quick else TRACKS:
        for name, dampers in DAMPERS:
            out.append((f"{name}, {track} {speed}", {**dampers, "track": track,
                                                     "speed_kmh": speed}))
    out.append(("8 PSRD, ballasted track layer, china-hsr 350",
                {"primary_damper": "psrd", "track_model": "ballasted"}))
    return out


def summary(case: dict, length: float, method: str, **solver) -> dict:
    sc = scenario_from_dict({**case, "length": length, "run_in": 200.0,
                             "solver": {"method": method, **solver}})
    return run_summary(simulate(sc))


def signed_max(a: np.ndarray, b: np.ndarray) -> float:
    """The relative deviation [%] of largest magnitude, with its sign."""
    ok = np.abs(b) > 0
    dev = 100.0 * (a[ok] / b[ok] - 1.0)
    return float(dev[np.argmax(np.abs(dev))]) if dev.size else float("nan")


def row(label: str, a: dict, b: dict) -> str:
    cells = [label]
    for k in DAMPER_KPIS:
        per_damper = (np.array([d[k] for d in run["dampers"]], float) for run in (a, b))
        cells.append(f"{signed_max(*per_damper):+.2f}")
    for k in VEHICLE_KPIS:
        cells.append(f"{abs(signed_max(np.atleast_1d(a[k]), np.atleast_1d(b[k]))):.2f}")
    nmv = (a["comfort"]["positions"]["centre"]["nmv_vertical"],
           b["comfort"]["positions"]["centre"]["nmv_vertical"])
    cells.append(f"{abs(100.0 * (nmv[0] / nmv[1] - 1.0)):.2f}")
    cells.append(f"{a['energy_balance_error']:.1e} ({b['energy_balance_error']:.1e})")
    return "| " + " | ".join(cells) + " |"


def main():
    quick = "--quick" in sys.argv[1:]
    length = 500.0 if quick else 2000.0
    step = {"step": float(sys.argv[sys.argv.index("--step") + 1])} if "--step" in sys.argv else {}
    if "--scheme" in sys.argv:
        step["scheme"] = sys.argv[sys.argv.index("--scheme") + 1]
    if "--band" in sys.argv:
        step["stick_band_factor"] = float(sys.argv[sys.argv.index("--band") + 1])
    only = sys.argv[sys.argv.index("--case") + 1] if "--case" in sys.argv else ""
    print(f"vertical model, IMEX {step or '(defaults)'} against TR-BDF2 rtol 1e-5, "
          f"{length:.0f} m after 200 m; largest deviation, %")
    print("| case | P_in | P_out | η | v_rms | F_rms | F_peak | carbody a | bogie a | wheelset a "
          "| N_MV | energy balance |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for label, case in cases(quick):
        if only not in label:
            continue
        start = time.perf_counter()
        a = summary(case, length, "auto", **step)
        b = summary(case, length, "reference", rtol=1e-5)
        assert a["solver"]["method"] == "imex", a["solver"]
        print(row(label, a, b), f"<!-- {time.perf_counter() - start:.0f} s, "
              f"step {a['solver']['step_s'] * 1e3:.3g} ms -->", flush=True)


if __name__ == "__main__":
    main()
