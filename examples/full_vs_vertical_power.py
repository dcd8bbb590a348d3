"""Where the 3-D model's extra damper power on straight track comes from (docs/validation.md §4.3).

The 3-D model (docs/full_model.md) absorbs more power in the primary and secondary vertical
dampers than the vertical model (docs/vehicle.md) on the same rails. This script splits the
difference by the irregularity component that drives it: the same realisation of the
``china-hsr`` spectrum is written to measured-track CSV files (railregen.track.measured) with

- all four rail signals (vertical and lateral of both rails),
- the vertical signals only (profile and cross-level; lateral zero),
- the lateral signals only (alignment and gauge; vertical zero),

and run through the vertical model (vertical signals; it has no lateral input) and the 3-D model
(all three files), linear dampers, 350 km/h, straight track. It prints the mean input power per
primary and per secondary vertical damper and the carbody vertical RMS acceleration.

Run: ``OPENBLAS_NUM_THREADS=1 python examples/full_vs_vertical_power.py [LENGTH_M]``
(about 2 minutes at the default 1700 m after a 300 m run-in).
"""

import sys
import tempfile
from pathlib import Path

import numpy as np

from railregen.config.scenario import scenario_from_dict
from railregen.track.irregularity import synthesise_irregularity
from railregen.vehicle.full_run import simulate_full
from railregen.vehicle.run import simulate
from railregen.vehicle.summary import run_summary

SIGNALS = ("left_vertical", "right_vertical", "left_lateral", "right_lateral")


def write_track(path: Path, irr, keep: tuple[str, ...]) -> Path:
    """The rail signals of ``irr`` as a measured-track CSV; signals not in ``keep`` are zero."""
    x = irr.start + irr.spacing * np.arange(irr.n_samples)
    cols = [x] + [getattr(irr, s) if s in keep else np.zeros(irr.n_samples) for s in SIGNALS]
    header = "distance [m]," + ",".join(f"{s} [m]" for s in SIGNALS)
    np.savetxt(path, np.column_stack(cols), delimiter=",", header=header, comments="")
    return path


def mean_power(summary: dict, prefix: str, count: int) -> float:
    """Mean input power of the first ``count`` dampers whose name starts with ``prefix.``
    (the vertical ones: the 3-D model also has secondary lateral and yaw dampers)."""
    p = [d["mean_input_power_W"] for d in summary["dampers"] if d["name"].startswith(prefix + ".")]
    return float(np.mean(p[:count]))


def main(length: float = 1700.0) -> None:
    run_in = 300.0
    irr = synthesise_irregularity("china-hsr", run_in + length + 40.0, seed=1)
    base = {"length": length, "run_in": run_in, "speed_kmh": 350.0}
    with tempfile.TemporaryDirectory() as tmp:
        files = {name: write_track(Path(tmp) / f"{name}.csv", irr, keep)
                 for name, keep in (("all", SIGNALS), ("vertical", SIGNALS[:2]),
                                    ("lateral", SIGNALS[2:]))}
        runs = [("vertical model", "vertical", {})]
        runs += [(f"3-D model, {name} signals", name, {"model": "full", "curve": "straight"})
                 for name in ("all", "vertical", "lateral")]
        print(f"china-hsr (seed 1), 350 km/h, linear dampers, {length:g} m after {run_in:g} m")
        print(f"{'case':32s} {'primary (W)':>12s} {'secondary (W)':>14s} "
              f"{'carbody a_z (m/s²)':>19s}")
        for label, track, extra in runs:
            sc = scenario_from_dict({**base, "track": str(files[track]), **extra})
            ds = simulate(sc) if not extra else simulate_full(sc)
            s = run_summary(ds)
            print(f"{label:32s} {mean_power(s, 'primary', 8):12.3f} "
                  f"{mean_power(s, 'secondary', 4):14.3f} "
                  f"{s['carbody_rms_acceleration_z_m_s2']:19.4f}", flush=True)


if __name__ == "__main__":
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 1700.0)
