"""Run a scenario (and optionally its conventional-damper twin) into a folder with a report."""

from __future__ import annotations

from pathlib import Path

from railregen.config.scenario import Scenario
from railregen.io import write_json, write_netcdf
from railregen.report.html import table, write_report
from railregen.report.vehicle_plots import vehicle_figures
from railregen.vehicle.run import simulate
from railregen.vehicle.summary import run_summary


def _damper_rows(label, s):
    rows = []
    for d in s["dampers"]:
        if d["name"].endswith("left") and ("axle1" in d["name"] or "bogie1.left" in d["name"]):
            rows.append([label, d["name"], d["type"], d["rms_velocity_m_s"],
                         d["mean_input_power_W"], d["mean_output_power_W"],
                         100 * d["efficiency"] if d["mean_output_power_W"] > 0 else 0.0,
                         d["peak_force_N"]])
    return rows


def run_to_dir(sc: Scenario, out: Path, compare: str | None = None) -> dict:
    """Simulate ``sc`` (and ``compare`` as primary damper on the same track); write results."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    runs, summaries = {}, {}
    label = sc.primary_damper if isinstance(sc.primary_damper, str) else sc.primary_damper.name
    runs[label] = simulate(sc)
    summaries[label] = run_summary(runs[label])
    write_netcdf(runs[label], out / "results.nc")
    if compare is not None:
        twin = sc.model_copy(update={"primary_damper": compare})
        runs[f"{compare} (compare)"] = simulate(twin)
        summaries[f"{compare} (compare)"] = run_summary(runs[f"{compare} (compare)"])
        write_netcdf(runs[f"{compare} (compare)"], out / "results_compare.nc")
    main = summaries[label]
    if compare is not None:
        main = {**main, "compare": summaries[f"{compare} (compare)"]}
    write_json(main, out / "summary.json")
    pngs = vehicle_figures(runs, out)
    ride = [[k, s["carbody_rms_acceleration_z_m_s2"], *s["carbody_rms_acceleration_z_pivots_m_s2"],
             s["bogie_rms_acceleration_z_m_s2"][0], s["comfort"]["nmv_vertical"],
             s["comfort"]["sperling_z"], s["max_wheel_unloading_dQ_over_Q"],
             s["energy_balance_error"], s["real_time_factor"]] for k, s in summaries.items()]
    rows = [r for k, s in summaries.items() for r in _damper_rows(k, s)]
    sections = {
        "Scenario": [f"<p>{sc.speed_kmh:g} km/h on {sc.track}, {sc.length:g} m after a "
                     f"{sc.run_in:g} m run-in (seed {sc.seed}); vehicle "
                     f"{sc.resolved_vehicle().name}, load {sc.load or 'nominal'}.</p>"],
        "Ride and safety": [table(ride, [
            "primary damper", "carbody centre RMS a_z (m/s²)", "pivot 1", "pivot 2",
            "bogie 1 RMS a_z (m/s²)", "N_MV vertical part", "Sperling Wz", "max ΔQ/Q",
            "energy balance error", "real-time factor"])],
        "Dampers (leading axle left, leading bogie left)": [table(rows, [
            "run", "damper", "type", "RMS velocity (m/s)", "mean input (W)", "mean output (W)",
            "efficiency (%)", "peak force (N)"])],
        "Figures": pngs,
    }
    write_report(out / "report.html", "railregen vehicle run", sections)
    return main
