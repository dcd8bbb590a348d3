"""The demo: every shipped damper on the virtual test rig, the seed 001 rig case, a load sweep.

Until the vehicle model lands this is railregen's main job (README quick start, ``make demo``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from railregen.config.damper import load_damper
from railregen.config.rig import RigConfig, SineExcitation
from railregen.report.html import table, write_report

# seed 001 §4: test rig at 1 Hz, 20 mm sine, 20 ohm internal and external, 0.5 L accumulator:
# "damping force peaking at 12.5 kN and the regenerated power is approximately 230 W"
SEED001_RIG = {"frequency_Hz": 1.0, "amplitude_m": 0.02, "peak_force_N": 12.5e3,
               "regenerated_power_W": 230.0}


def run_demo(out: Path, cycles: int = 6) -> Path:
    """Run the demonstration cases into ``out`` and write ``out/report.html``."""
    from rich.progress import Progress

    from railregen.cli import run_load_sweep, run_rig_to_dir

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    names = ("herd", "herd-secondary", "psrd", "linear", "bilinear")
    summaries = {}
    with Progress(transient=True) as bar:
        task = bar.add_task("rig runs", total=len(names))
        for name in names:
            cfg = RigConfig(damper=load_damper(name),
                            excitation=SineExcitation(frequency=SEED001_RIG["frequency_Hz"],
                                                      amplitude=SEED001_RIG["amplitude_m"],
                                                      cycles=cycles))
            summaries[name] = run_rig_to_dir(cfg, out / name)
            bar.advance(task)
    sweep_cfg = RigConfig(damper=load_damper("herd"),
                          excitation=SineExcitation(frequency=1.0, amplitude=0.02, cycles=4))
    run_load_sweep(sweep_cfg, np.linspace(5.0, 80.0, 16), out / "load-sweep")

    rows = [[n, s["peak_force_N"], s["mean_input_power_W"], s["mean_output_power_W"],
             100 * s["efficiency"] if s["mean_output_power_W"] > 0 else 0.0,
             s["equivalent_damping_Ns_per_m"], s["energy_balance_error"]]
            for n, s in summaries.items()]
    psrd = summaries["psrd"]
    seed_rows = [["peak force (N)", SEED001_RIG["peak_force_N"], psrd["peak_force_N"],
                  psrd["peak_force_N"] / SEED001_RIG["peak_force_N"] - 1],
                 ["regenerated power (W)", SEED001_RIG["regenerated_power_W"],
                  psrd["mean_output_power_W"],
                  psrd["mean_output_power_W"] / SEED001_RIG["regenerated_power_W"] - 1]]
    loss_rows = [[k.removeprefix("loss_").replace("_", " "), 100 * v]
                 for k, v in psrd["loss_share_of_input"].items() if abs(v) > 1e-6]
    sections = {
        "Dampers on the rig (1 Hz, 20 mm sine)": [
            table(rows, ["damper", "peak force (N)", "mean input (W)", "mean output (W)",
                         "efficiency (%)", "equivalent damping (N·s/m)",
                         "energy balance error"])],
        "Seed 001 test-rig case (PSRD, 1 Hz, 20 mm, 20 Ω + 20 Ω)": [
            table(seed_rows, ["quantity", "seed 001 §4", "railregen", "relative difference"]),
            "<p>The seed's own equations and Table 2 parameters give a much smaller force and "
            "power than its reported test: see docs/validation.md for the explanation.</p>",
            table(loss_rows, ["loss", "share of input (%)"]),
            "psrd/force_displacement.png", "psrd/power.png"],
        "HERD primary damper": ["herd/force_displacement.png", "herd/force_velocity.png",
                                "herd/power.png", "herd/pressures.png"],
        "HERD secondary damper (no accumulator)": ["herd-secondary/force_velocity.png",
                                                   "herd-secondary/power.png"],
        "Conventional dampers": ["linear/force_velocity.png", "bilinear/force_velocity.png",
                                 "bilinear/force_displacement.png"],
        "Load-resistance trade-off (HERD, 1 Hz, 20 mm)": ["load-sweep/load_sweep.png"],
    }
    return write_report(out / "report.html", "railregen demo: regenerative dampers on the rig",
                        sections)
