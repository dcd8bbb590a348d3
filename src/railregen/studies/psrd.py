"""Study ``psrd``: seed 001 — conventional (linear) against PSRD primary dampers over speed.

The CRH380A vertical model with 8 PSRDs (preset ``psrd``) or 8 linear dampers (19.6 kN·s/m,
``linear``) in the primary suspension, linear secondary dampers in both, at 150–350 km/h in
50 km/h steps on **the same rails** (one irregularity realisation, the same seed, for every speed
and damper: the differences carry no realisation scatter). Per run: carbody (centre, above both
pivots) and bogie accelerations, RMS and peak; primary damper travel; mean input and output
power and efficiency per damper (seed 001 Table 8 / Fig. 26); N_MV, vertical part, at the three
positions of seed 001 Table 7. The fast path (FRF × PSD, dampers by their equivalent linear
coefficient) runs beside every point: for the linear damper it must agree with the time domain
within the expected scatter of the record.

The 3-D part (``tracks``, the full model of docs/full_model.md) runs both dampers on the seven
tracks of seed 001 Table 5 (R = 3000–12 000 m and straight, preset ``c1``..``c6``,
``straight``) at 350 km/h on the same rails: N_MV with all three axes at body centre, pivot 1
and pivot 2 beside seed 001 Table 7, the Elkins wear number Tγ RMS per wheel (Fig. 21, constant
speed), the power of every primary damper per track (Table 8 / Fig. 26), Y/Q and ΔQ/Q.

The speed phases (``phases``, Figs 22–23): the 3-D model on track 7 (straight) with both dampers
under a uniform acceleration that ends at ``tracks_speed_kmh`` and a uniform deceleration that
starts from it (``phase_rate_m_s2``; the seed prints no rate), with the traction or braking
torques on the axles of the CRH380A motor car (docs/full_model.md "Speed profiles"). Tγ RMS per
wheel in each phase beside the constant-speed run of the track part, the longitudinal creep
force and the tractive effort.

Not yet available (listed in the report): the measured line.
"""

from __future__ import annotations

from dataclasses import dataclass
from html import escape as html_escape
from pathlib import Path

import numpy as np

from railregen.studies import seeds
from railregen.studies.common import (
    StudyRunner,
    comparison_table,
    embed,
    figure,
    fmt,
    not_available,
    num,
    pct,
    pick_size,
    position,
    runtime_section,
    write_study_report,
)

NAME = "psrd"
DAMPERS = ("linear", "psrd")
POSITIONS = ("centre", "pivot1", "pivot2")


TRACKS = ("c1", "c2", "c3", "c4", "c5", "c6", "straight")
"""Seed 001 Table 5, tracks 1–7: R = 3000, 7000, 8000, 9000, 10 000, 12 000 m and straight
(the designed-track presets of :func:`railregen.track.geometry.preset_track`: 500 m straight,
the table's transition, the curve, 5 km in all)."""

TRACK_LABELS = {c: f"track {i + 1}" for i, c in enumerate(TRACKS)}

SEED001_TABLE7 = {
    "conventional": {"c1": (1.96648, 1.98116, 2.01276), "c2": (1.96780, 1.98074, 2.01323),
                     "c3": (1.96607, 1.97877, 1.98449), "c4": (1.96653, 1.97878, 2.01042),
                     "c5": (1.96642, 1.97882, 2.00994), "c6": (1.96656, 1.97902, 2.01000),
                     "straight": (1.96620, 1.97875, 2.00966)},
    "psrd": {"c1": (1.96749, 1.98039, 2.01208), "c2": (1.96723, 1.97998, 2.01187),
             "c3": (1.96594, 1.97803, 2.00841), "c4": (1.96630, 1.97827, 2.00940),
             "c5": (1.96628, 1.97804, 1.95574), "c6": (1.96637, 1.97831, 2.00905),
             "straight": (1.96607, 1.97804, 2.00861)},
}
"""Seed 001 Table 7 ("Ride comfort assessment (95th percentile weighted RMS acceleration (mean
ride comfort)) under different track"): N_MV at body centre, pivot 1, pivot 2 for tracks 1–7,
conventional damper and PSRD, copied from the seed text."""

SEED001_TABLE8 = {"c1": 0.4528, "c2": 0.4528, "c3": 0.4528, "c4": 0.4528, "c5": 0.4527,
                  "c6": 0.4528, "straight": 0.4527}
"""Seed 001 Table 8: energy conversion efficiency η of an individual PSRD on tracks 1–7."""

TABLE7_DAMPER = {"linear": "conventional", "psrd": "psrd"}

PHASES = ("constant", "accelerating", "decelerating")
"""Speed phases of the wear index (seed 001 Figs 21, 22, 23), named as
:data:`railregen.vehicle.summary.PHASES`, each with its own sweep (:func:`phase_specs`): at
constant speed the motors supply the running resistance (F = R). Beside them the report shows
``free-rolling``, the straight run of the track part (constant speed without a profile: no
tractive effort, docs/full_model.md)."""

PHASE_ROWS = ("free-rolling", *PHASES)

PHASE_FIGURES = {"free-rolling": "Fig. 21", "constant": "Fig. 21", "accelerating": "Fig. 22",
                 "decelerating": "Fig. 23"}

PHASE_MARGIN_M = 50.0
"""The profile's uniform part runs this far past the evaluated length, so that the vehicle's
last samples are still in the phase (the wheelsets lead the reference point) [m]."""


@dataclass(frozen=True)
class PsrdSize:
    """Size of the ``psrd`` study.

    Vertical model over speed: speeds [km/h], evaluated length and run-in [m], track spectrum
    and its seed (one realisation for all runs). 3-D model on the tracks of seed 001 Table 5:
    ``tracks`` (names of :data:`TRACKS`) at ``tracks_speed_kmh``, ``tracks_length_m``
    evaluated after ``tracks_run_in_m`` from the start of each 5 km track, with
    ``creep_law``; the same spectrum and seed.
    """

    speeds_kmh: tuple[float, ...] = (150, 200, 250, 300, 350)
    length_m: float = 2000.0
    run_in_m: float = 200.0
    track: str = "china-hsr"
    seed: int = 1
    tracks: tuple[str, ...] = TRACKS
    tracks_speed_kmh: float = 350.0
    tracks_length_m: float = 1700.0
    tracks_run_in_m: float = 300.0
    creep_law: str = "shen-hedrick-elkins"
    phases: bool = True
    phase_rate_m_s2: float = 0.3


SIZES = {
    "full": PsrdSize(),
    "quick": PsrdSize(length_m=500.0, run_in_m=50.0, tracks_length_m=500.0,
                      tracks_run_in_m=200.0),
    "smoke": PsrdSize(speeds_kmh=(150, 350), length_m=100.0, run_in_m=30.0,
                      tracks=("c1", "straight"), tracks_length_m=30.0, tracks_run_in_m=5.0),
}
"""``full`` (2 km per speed, as the demo: 4–9 N_MV windows; 3-D: 1.7 km of each track after
300 m, i.e. the last 200 m of straight, the transition and 1.0–1.2 km of the curve, 3 N_MV
windows), ``quick`` (500 m: at least one 5 s N_MV window at 350 km/h) and ``smoke`` (CI: two
speeds, 100 m, no N_MV; 3-D: tracks 1 and 7, 30 m after 5 m, all on the first straight). The
speed phases (``phases``) run the 3-D part's length and run-in on the straight: at the full size
a uniform 0.3 m/s² from 326 to 350 km/h and back, 330–349 km/h over the evaluated part (the rate
is assumed: seed 001 prints none)."""


def tracks_spec(size: PsrdSize) -> dict:
    """The 3-D sweep of the study: primary damper × track (seed 001 Table 5), one rail
    realisation; the PSRD runs (TR-BDF2, the slow ones) first in grid order."""
    return {
        "name": "psrd study (seed 001): 3-D model on tracks 1-7, linear vs PSRD",
        "description": "CRH380A 3-D model, linear secondary dampers, "
                       f"{size.tracks_speed_kmh:g} km/h; one rail realisation for all runs.",
        "base": {"model": "full", "vehicle": "crh380a", "secondary_damper": "linear-secondary",
                 "track": size.track, "length": size.tracks_length_m,
                 "run_in": size.tracks_run_in_m, "seed": size.seed,
                 "speed_kmh": size.tracks_speed_kmh, "creep_law": size.creep_law},
        "axes": {"primary_damper": list(reversed(DAMPERS)), "curve": list(size.tracks)},
    }


def phase_speeds(size: PsrdSize, phase: str) -> tuple[float, float]:
    """Start and end speed [m/s] of the uniform profile of a speed phase: it reaches (or leaves)
    ``tracks_speed_kmh`` after ``run_in + length + PHASE_MARGIN_M`` of travel at
    ``phase_rate_m_s2``, ``v_low² = v_top² − 2·a·s`` (constant acceleration)."""
    top = size.tracks_speed_kmh / 3.6
    s = size.tracks_run_in_m + size.tracks_length_m + PHASE_MARGIN_M
    low = float(np.sqrt(top**2 - 2.0 * size.phase_rate_m_s2 * s))
    return {"constant": (top, top), "accelerating": (low, top)}.get(phase, (top, low))


def phase_specs(size: PsrdSize) -> dict:
    """Sweeps of the speed phases of the wear index (seed 001 Figs 21–23), by phase name: both
    dampers on track 7 (straight, the rails of the track part) under a uniform speed ramp
    (:func:`phase_speeds`) or at constant speed, with the traction or braking torques of the
    profile's tractive effort F = m·a + R."""
    if not size.phases:
        return {}
    out = {}
    s_end = size.tracks_run_in_m + size.tracks_length_m + PHASE_MARGIN_M
    for phase in PHASES:
        v0, v1 = phase_speeds(size, phase)
        profile = ({"kind": "constant", "speed": v0} if phase == "constant" else
                   {"kind": "table", "distance": [0.0, s_end], "speed": [v0, v1]})
        spec = tracks_spec(size)
        spec["name"] = f"psrd study (seed 001): 3-D model, straight, {phase}, linear vs PSRD"
        spec["description"] = (f"CRH380A 3-D model, track 7 (straight), {3.6 * v0:.4g} → "
                               f"{3.6 * v1:.4g} km/h at {size.phase_rate_m_s2:g} m/s²; the rails "
                               "of the track part.")
        spec["base"] = {**spec["base"], "curve": "straight", "speed_profile": profile}
        spec["axes"] = {"primary_damper": list(reversed(DAMPERS))}
        out[phase] = spec
    return out


def sweep_spec(size: PsrdSize) -> dict:
    """The sweep of the study: primary damper × speed on one rail realisation."""
    return {
        "name": "psrd study (seed 001): linear vs PSRD primary dampers",
        "description": "CRH380A, linear secondary dampers; one rail realisation for all runs.",
        "base": {"vehicle": "crh380a", "secondary_damper": "linear-secondary",
                 "track": size.track, "length": size.length_m, "run_in": size.run_in_m,
                 "seed": size.seed},
        "axes": {"primary_damper": list(DAMPERS), "speed_kmh": list(size.speeds_kmh)},
    }


def fast_path_table(size: PsrdSize):
    """FRF × PSD of every grid point (dampers by their equivalent coefficient)."""
    import pandas as pd

    from railregen.config.scenario import scenario_from_dict
    from railregen.vehicle.frequency_domain import linear_prediction

    rows = []
    for damper in DAMPERS:
        for v in size.speeds_kmh:
            sc = scenario_from_dict({**sweep_spec(size)["base"], "primary_damper": damper,
                                     "speed_kmh": v})
            p = linear_prediction(sc, duration=size.length_m / (v / 3.6))
            rows.append({
                "primary_damper": damper, "speed_kmh": float(v),
                "equivalent_damping_N_s_m": p["equivalent_damping_N_s_m"][0],
                "primary_mean_power_W": float(np.mean(p["damper_mean_power_W"][:8])),
                "primary_power_scatter": float(np.max(p["mean_square_scatter"][:8])),
                "primary_rms_velocity_m_s": float(np.mean(p["damper_rms_velocity_m_s"][:8])),
                "carbody_rms_acceleration_z_m_s2": p["carbody_rms_acceleration_z_m_s2"],
                "carbody_scatter": p["acceleration_mean_square_scatter"]["carbody_centre"],
                "bogie_rms_acceleration_z_m_s2": p["rms_acceleration_z_m_s2"]["bogie1"],
            })
    return pd.DataFrame(rows)


def _primary_dampers(s: dict) -> list[dict]:
    """Name, mean powers, efficiency and RMS velocity of each primary damper of a summary."""
    return [{k: d[k] for k in ("name", "mean_input_power_W", "mean_output_power_W",
                               "efficiency", "rms_velocity_m_s")}
            for d in s["dampers"] if d["name"].startswith("primary.")]


def _collect(part, fd) -> dict:
    """Per damper and speed: the figures of the report from summaries, extras, fast path."""
    out: dict = {d: {} for d in DAMPERS}
    for r in part.rows():
        row, s, x = r["row"], r["summary"], r["extras"]
        damper, v = str(row["primary_damper"]), float(row["speed_kmh"])
        prim = position(s, "primary")
        f = fd[(fd["primary_damper"] == damper) & (fd["speed_kmh"] == v)].iloc[0]
        out[damper][v] = {
            "carbody_rms": {"centre": s["carbody_rms_acceleration_z_m_s2"],
                            "pivot1": s["carbody_rms_acceleration_z_pivots_m_s2"][0],
                            "pivot2": s["carbody_rms_acceleration_z_pivots_m_s2"][1]},
            "carbody_peak": x["carbody_peak_acceleration_z_m_s2"],
            "bogie_rms": max(s["bogie_rms_acceleration_z_m_s2"]),
            "bogie_peak": max(x["bogie_peak_acceleration_z_m_s2"]),
            "nmv_vertical": {p: num(s["comfort"]["positions"][p]["nmv_vertical"])
                             for p in POSITIONS},
            "travel": x["primary_travel"],
            "peak": x["primary_peak"],
            "mean_input_power_W": prim["mean_input_power_W"],
            "mean_output_power_W": prim["mean_output_power_W"],
            "efficiency": prim["efficiency"],
            "rms_velocity_m_s": prim["rms_velocity_m_s"],
            "dampers": _primary_dampers(s),
            "max_wheel_unloading": s["max_wheel_unloading_dQ_over_Q"],
            "energy_balance_error": s["energy_balance_error"],
            "fd_power_W": float(f["primary_mean_power_W"]),
            "fd_scatter": float(f["primary_power_scatter"]),
            "fd_carbody_rms": float(f["carbody_rms_acceleration_z_m_s2"]),
            "fd_equivalent_damping": float(f["equivalent_damping_N_s_m"]),
        }
    return out


def _collect_tracks(part) -> dict:
    """Per damper and track: the 3-D figures of the report, from the run summaries
    (:func:`railregen.vehicle.summary.full_run_summary`)."""
    out: dict = {d: {} for d in DAMPERS}
    for r in part.rows(extras=False):
        row, s = r["row"], r["summary"]
        damper, curve = str(row["primary_damper"]), str(row["curve"])
        prim = position(s, "primary")
        pos = s["comfort"]["positions"]
        tg = s["wear"]["t_gamma"]
        out[damper][curve] = {
            "nmv": {p: num(pos[p]["nmv"]) for p in POSITIONS},
            "nmv_vertical": {p: num(pos[p]["nmv_vertical"]) for p in POSITIONS},
            "nmv_windows": int(pos["centre"]["nmv_windows"]),
            "wheels": list(s["wear"]["wheels"]),
            "t_gamma_rms_N": [num(x) for x in tg["rms_N"]],
            "t_gamma_mean_N": [num(x) for x in tg["mean_N"]],
            "t_gamma_rms_mean_N": float(np.mean([num(x) for x in tg["rms_N"]])),
            "mean_input_power_W": prim["mean_input_power_W"],
            "mean_output_power_W": prim["mean_output_power_W"],
            "efficiency": prim["efficiency"],
            "rms_velocity_m_s": prim["rms_velocity_m_s"],
            "dampers": _primary_dampers(s),
            "max_Y_over_Q": float(np.nanmax([num(x) for x in s["safety"]["max_abs_Y_over_Q"]])),
            "max_wheel_unloading": num(s["max_wheel_unloading_dQ_over_Q"]),
            "carbody_rms_y": num(s["carbody_rms_acceleration_y_m_s2"]),
            "carbody_rms_z": num(s["carbody_rms_acceleration_z_m_s2"]),
            "max_uncompensated_m_s2": num(s["max_abs_uncompensated_lateral_acceleration_m_s2"]),
            "wall_time_s": num(s.get("sweep", {}).get("worker_wall_time_s", s["wall_time_s"])),
        }
    return out


PHASE_BLOCK_S = 0.1
"""Block length of the Tγ time history kept for the phase figures (block means) [s]."""


def phase_extras(nc_path: Path) -> dict:
    """What the phase report takes from a finished 3-D run's Dataset, over the evaluated part:
    the profile's speed range, the mean demanded tractive force ``F = m·a + R`` and running
    resistance R, the mean longitudinal creep force per wheelset (all contact points: the rail
    on the wheelset, +forward) and the Tγ history of every wheel as block means of
    :data:`PHASE_BLOCK_S` against travelled distance (seed 001 Figs 22a / 23a)."""
    import xarray as xr

    from railregen.vehicle.summary import evaluation_slice

    with xr.open_dataset(nc_path, engine="h5netcdf") as ds:
        w = evaluation_slice(ds)
        t = ds["time"].values[w]
        n = max(1, int(round(PHASE_BLOCK_S / (t[1] - t[0]))))
        m = (t.size // n) * n

        def blocks(a):
            return a[:m].reshape(m // n, n, *a.shape[1:]).mean(axis=1)

        def mean(name):   # constant-speed runs have no profile channels
            return float(ds[name].values[w].mean()) if name in ds else float("nan")

        tg = ds["wheel_t_gamma"].values[w]
        speed = (ds["speed"].values[w] if "speed" in ds
                 else np.full(t.size, float(ds.attrs["speed_m_s"])))
        return {
            "speed_range_kmh": [float(3.6 * speed.min()), float(3.6 * speed.max())],
            "mean_acceleration_m_s2": mean("longitudinal_acceleration") if "speed" in ds else 0.0,
            "mean_tractive_force_N": mean("tractive_force"),
            "mean_running_resistance_N": mean("running_resistance"),
            "mean_creep_force_long_N": [float(x) for x in
                                        ds["contact_creep_force_long"].values[w].sum(axis=2)
                                        .mean(axis=0)],
            "history": {"distance_m": [float(x) for x in blocks(ds["distance"].values[w])],
                        "speed_kmh": [float(x) for x in blocks(3.6 * speed)],
                        "t_gamma_N": blocks(tg).T.tolist()},
        }


def _collect_phases(phase_parts: dict, tracks_part, size: PsrdSize) -> dict:
    """Per phase (:data:`PHASE_ROWS`) and damper: Tγ per wheel (RMS and mean, with and without
    spin) over the evaluated part, from ``summary["wear"]["phases"][phase]``, and
    :func:`phase_extras`. ``free-rolling`` is the straight run of the track part (same rails,
    same window, no tractive effort)."""
    out: dict = {}
    parts = dict(phase_parts)
    if tracks_part is not None and "straight" in size.tracks:
        parts = {"free-rolling": tracks_part, **parts}
    for phase, part in parts.items():
        for r in part.rows(extras=False):
            row, s = r["row"], r["summary"]
            if phase == "free-rolling" and str(row["curve"]) != "straight":
                continue
            key = "constant" if phase == "free-rolling" else phase
            entry = s["wear"]["phases"].get(key)
            if entry is None:   # the window is not in the phase (a too-short size)
                continue
            tg = [num(x) for x in entry["t_gamma"]["rms_N"]]
            x = part.extras(row["run"], phase_extras, "phase")
            out.setdefault(phase, {})[str(row["primary_damper"])] = {
                "wheels": list(s["wear"]["wheels"]),
                "duration_s": entry["duration_s"],
                "t_gamma_rms_N": tg,
                "t_gamma_mean_N": [num(v) for v in entry["t_gamma"]["mean_N"]],
                "t_gamma_spin_rms_N": [num(v) for v in entry["t_gamma_spin"]["rms_N"]],
                "t_gamma_rms_mean_N": float(np.mean(tg)),
                **x,
            }
    return out


def fast_path_check(data: dict) -> list[dict]:
    """Linear dampers: time-domain mean primary power against FRF × PSD, tolerance ``3ε + 2 %``
    (ε: expected relative scatter of the record's mean square; docs/vehicle.md)."""
    rows = []
    for v, d in sorted(data["linear"].items()):
        dev = d["mean_input_power_W"] / d["fd_power_W"] - 1.0
        tol = 3 * d["fd_scatter"] + 0.02
        rows.append({"speed_kmh": v, "time_domain_W": d["mean_input_power_W"],
                     "fast_path_W": d["fd_power_W"], "deviation": dev, "tolerance": tol,
                     "agree": abs(dev) <= tol})
    return rows


# --------------------------------------------------------------------------- report

def _plots(data: dict, speeds: list[float]) -> list[str]:
    lin, ps = data["linear"], data["psrd"]
    sp = [v for v in speeds if v in lin and v in ps]
    out = []
    fig, (a1, a2) = figure(2)
    a1.plot(sp, [lin[v]["mean_input_power_W"] for v in sp], "s--", color="k",
            label="linear: absorbed (time domain)")
    a1.plot(sp, [ps[v]["mean_input_power_W"] for v in sp], "o-", color="C0",
            label="PSRD: input (time domain)")
    a1.plot(sp, [ps[v]["mean_output_power_W"] for v in sp], "o-", color="C2",
            label="PSRD: regenerated (time domain)")
    a1.plot(sp, [ps[v]["fd_power_W"] for v in sp], ":", color="C0",
            label="PSRD equivalent linear (fast path)")
    a1.axhline(seeds.value(seeds.SEED001, "mean_output_power_W"), color="C3", lw=0.8,
               label="seed 001: 21.6 W regenerated at 350 km/h")
    a1.set_xlabel("speed (km/h)")
    a1.set_ylabel("mean power per primary damper (W)")
    a1.set_title("power vs speed", fontsize=10)
    a1.legend(fontsize=7)
    a2.plot(sp, [100 * ps[v]["efficiency"] for v in sp], "o-", color="C2", label="railregen")
    a2.axhline(100 * seeds.value(seeds.SEED001, "efficiency_straight"), color="C3", lw=0.8,
               label="seed 001 Table 8 (45.27 %)")
    a2.set_xlabel("speed (km/h)")
    a2.set_ylabel("efficiency (%)")
    a2.set_ylim(0, 60)
    a2.set_title("PSRD efficiency (output/input energy)", fontsize=10)
    a2.legend(fontsize=7)
    for a in (a1, a2):
        a.grid(alpha=0.3)
    out.append(embed(fig))

    fig, axs = figure(3)
    for key, label, ax in (("carbody", "carbody centre", axs[0]), ("bogie", "bogie", axs[1])):
        for name, dd, style in (("linear", lin, "--"), ("PSRD", ps, "-")):
            rms = [dd[v][f"{key}_rms"]["centre"] if key == "carbody" else dd[v][f"{key}_rms"]
                   for v in sp]
            peak = [dd[v][f"{key}_peak"]["centre"] if key == "carbody" else dd[v][f"{key}_peak"]
                    for v in sp]
            ax.plot(sp, rms, "o" + style, color="C0", label=f"{name} RMS")
            ax.plot(sp, peak, "^" + style, color="C1", label=f"{name} peak")
        ax.set_title(f"{label} vertical acceleration (m/s²)", fontsize=10)
    axs[0].axhline(1.0, color="C3", lw=0.8, label="seed 001: peak below 1")
    axs[1].axhline(4.0, color="C3", lw=0.8, label="seed 001: peak about 4")
    for name, dd, style in (("linear", lin, "--"), ("PSRD", ps, "-")):
        axs[2].plot(sp, [1e3 * dd[v]["travel"]["max_abs_m"] for v in sp], "o" + style,
                    color="C0", label=f"{name}: largest |x|")
        axs[2].plot(sp, [1e3 * dd[v]["travel"]["rms_m"] for v in sp], "^" + style,
                    color="C1", label=f"{name}: RMS")
    axs[2].set_title("primary damper travel (mm)", fontsize=10)
    for a in axs:
        a.set_xlabel("speed (km/h)")
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    out.append(embed(fig))

    fig, (ax,) = figure(1, width=5.5)
    for i, p in enumerate(POSITIONS):
        ax.plot(sp, [lin[v]["nmv_vertical"][p] for v in sp], "s--", color=f"C{i}",
                label=f"linear, {p}")
        ax.plot(sp, [ps[v]["nmv_vertical"][p] for v in sp], "o-", color=f"C{i}",
                label=f"PSRD, {p}")
    ax.set_xlabel("speed (km/h)")
    ax.set_ylabel("N_MV, vertical part")
    ax.set_title("N_MV vertical part (6·a_ZP95, Wb)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    out.append(embed(fig))
    return out


def _per_damper_figure(d350: dict) -> str:
    fig, (ax,) = figure(1, width=7.0)
    names = [x["name"].removeprefix("primary.") for x in d350["dampers"]]
    k = np.arange(len(names))
    ax.bar(k - 0.2, [x["mean_input_power_W"] for x in d350["dampers"]], 0.4, label="input")
    ax.bar(k + 0.2, [x["mean_output_power_W"] for x in d350["dampers"]], 0.4, label="output")
    ax.axhline(seeds.value(seeds.SEED001, "mean_output_power_W"), color="C3", lw=0.8,
               label="seed 001 Fig. 26: 21.6 W output")
    ax.set_xticks(k, names, rotation=30, fontsize=7)
    ax.set_ylabel("mean power (W)")
    ax.set_title("average power of each PSRD (seed 001 Fig. 26)", fontsize=10)
    ax.legend(fontsize=7)
    return embed(fig)


def _seed_rows(data: dict, size: PsrdSize) -> list[list]:
    S = seeds.SEED001
    v = max(data["psrd"]) if data["psrd"] else None
    if v is None:
        return []
    ps, lin = data["psrd"][v], data["linear"].get(v)
    cond = f"{v:g} km/h, {size.track}, {size.length_m:g} m"
    nmv_c, nmv_p = S["nmv_straight_conventional"][0], S["nmv_straight_psrd"][0]
    rows = [
        ["§3.1", "carbody vertical acceleration, centre, peak (m/s²)", cond,
         "below 1", fmt(ps["carbody_peak"]["centre"]),
         f"linear {fmt(lin['carbody_peak']['centre']) if lin else '—'}"],
        ["§3.1", "bogie vertical acceleration, peak (m/s²)", cond, "≈ 4",
         fmt(ps["bogie_peak"]), f"linear {fmt(lin['bogie_peak']) if lin else '—'}; vertical "
         f"model, no wavelengths below the spectrum's band"],
    ]
    for p in POSITIONS:
        rows.append([
            "Table 7, track 7", f"N_MV at {p}: conventional / PSRD", cond,
            f"{nmv_c[p]:.5f} / {nmv_p[p]:.5f}",
            f"{fmt(lin['nmv_vertical'][p], 4) if lin else '—'} / "
            f"{fmt(ps['nmv_vertical'][p], 4)}",
            "ours: vertical part only (the seed's N_MV includes x and y)"])
    if lin:
        dev = max((abs(ps["nmv_vertical"][p] / lin["nmv_vertical"][p] - 1) for p in POSITIONS),
                  key=lambda x: -1 if np.isnan(x) else x)
        seed_dev = max(abs(nmv_p[p] / nmv_c[p] - 1) for p in POSITIONS)
        rows.append(["§3.3", "largest relative N_MV change PSRD vs conventional", cond,
                     f"< 0.1 % ({pct(seed_dev, 2)} in Table 7)", pct(dev, 2),
                     "vertical part, same rails"])
    rows += [
        ["Table 8, track 7", "efficiency per damper (output/input energy)", cond,
         pct(S["efficiency_straight"][0], 4), pct(ps["efficiency"]),
         "seed's value equals the ideal η_V·η_M·R_B/(R_in+R_B) = 45.1 %: no valve, friction "
         "losses (docs/validation.md §3)"],
        ["§3.4 / Fig. 26", "mean regenerated power per PSRD (W)", cond, "21.6 (up to 21.72)",
         fmt(ps["mean_output_power_W"]),
         f"input {fmt(ps['mean_input_power_W'])} W; the seed's measured line is not available"],
        ["§3.4 / Fig. 25", "largest instantaneous input / output power (W)", cond,
         "≈ 996 / 450", f"{fmt(ps['peak']['input_power_W'])} / "
                        f"{fmt(ps['peak']['output_power_W'])}", "one damper, evaluated length"],
        ["§3.4 / Fig. 25b", "damper velocity (m/s)", cond, "hovering around 0.15",
         f"RMS {fmt(ps['rms_velocity_m_s'])}, peak {fmt(ps['peak']['velocity_m_s'])}", ""],
    ]
    if lin:
        d_car = ps["carbody_peak"]["centre"] / lin["carbody_peak"]["centre"] - 1
        d_bog = ps["bogie_peak"] / lin["bogie_peak"] - 1
        rows.append(["§3.1 / Figs 6–10", "PSRD reduces carbody and bogie peak acceleration",
                     cond, "yes (slightly)", f"carbody {pct(d_car, 2)}, bogie {pct(d_bog, 2)}",
                     "change of the peak, PSRD against linear"])
    return rows


def _track_runs(tracks: dict, size: PsrdSize):
    """(track label, curve, damper, figures) of every run of the 3-D part, tracks in the
    size's order, conventional then PSRD."""
    for curve in size.tracks:
        for damper in DAMPERS:
            d = tracks[damper].get(curve)
            if d is not None:
                yield f"{TRACK_LABELS[curve]} ({curve})", curve, damper, d


def _track_pairs(tracks: dict, size: PsrdSize):
    """(track label, curve, conventional, PSRD) of every track that has both runs."""
    for curve in size.tracks:
        lin, ps = tracks["linear"].get(curve), tracks["psrd"].get(curve)
        if lin is not None and ps is not None:
            yield f"{TRACK_LABELS[curve]} ({curve})", curve, lin, ps


def _table7_rows(tracks: dict, size: PsrdSize) -> list[list]:
    """Seed 001 Table 7 beside ours: N_MV (x, y, z) at the three positions, per track."""
    rows = []
    for label, curve, damper, d in _track_runs(tracks, size):
        seed = SEED001_TABLE7[TABLE7_DAMPER[damper]][curve]
        rows.append([label, TABLE7_DAMPER[damper], *[f"{x:.5f}" for x in seed],
                     *[d["nmv"][p] for p in POSITIONS],
                     *[pct(d["nmv"][p] / x - 1, 3) for p, x in zip(POSITIONS, seed,
                                                                    strict=True)],
                     d["nmv_windows"]])
    return rows


def _nmv_change_rows(tracks: dict, size: PsrdSize) -> list[list]:
    """PSRD against conventional, relative N_MV change per track and position (§3.3)."""
    rows = []
    for label, curve, lin, ps in _track_pairs(tracks, size):
        seed = [SEED001_TABLE7["psrd"][curve][i] / SEED001_TABLE7["conventional"][curve][i] - 1
                for i in range(3)]
        ours = [ps["nmv"][p] / lin["nmv"][p] - 1 for p in POSITIONS]
        rows.append([label, *[pct(x, 2) for x in seed], *[pct(x, 2) for x in ours]])
    return rows


def _wear_rows(tracks: dict, size: PsrdSize) -> list[list]:
    return [[label, damper, *d["t_gamma_rms_N"], d["t_gamma_rms_mean_N"]]
            for label, _, damper, d in _track_runs(tracks, size)]


def _wear_change(lin: dict, ps: dict) -> list[str]:
    """PSRD against conventional Tγ RMS: the change of the wheels' mean, the smallest and
    largest change of a wheel, and how many wheels are lower under PSRD."""
    dev = [b / a - 1 if a > 0 else float("nan")
           for a, b in zip(lin["t_gamma_rms_N"], ps["t_gamma_rms_N"], strict=True)]
    return [pct(ps["t_gamma_rms_mean_N"] / lin["t_gamma_rms_mean_N"] - 1, 2),
            pct(min(dev), 2), pct(max(dev), 2),
            f"{sum(1 for x in dev if x < 0)} of {len(dev)}"]


def _wear_change_rows(tracks: dict, size: PsrdSize) -> list[list]:
    return [[label, *_wear_change(lin, ps)] for label, _, lin, ps in _track_pairs(tracks, size)]


def _track_power_rows(tracks: dict, size: PsrdSize) -> list[list]:
    rows = []
    for curve in size.tracks:
        ps, lin = tracks["psrd"].get(curve), tracks["linear"].get(curve)
        if ps is None:
            continue
        rows.append([f"{TRACK_LABELS[curve]} ({curve})", ps["rms_velocity_m_s"],
                     ps["mean_input_power_W"], ps["mean_output_power_W"],
                     min(x["mean_output_power_W"] for x in ps["dampers"]),
                     max(x["mean_output_power_W"] for x in ps["dampers"]),
                     100 * ps["efficiency"], pct(SEED001_TABLE8[curve], 4),
                     lin["mean_input_power_W"] if lin else float("nan")])
    return rows


def _track_safety_rows(tracks: dict, size: PsrdSize) -> list[list]:
    return [[label, damper, d["carbody_rms_z"], d["carbody_rms_y"], d["max_Y_over_Q"],
             d["max_wheel_unloading"], d["max_uncompensated_m_s2"], d["wall_time_s"]]
            for label, _, damper, d in _track_runs(tracks, size)]


def _track_plots(tracks: dict, size: PsrdSize) -> list[str]:
    curves = [c for c in size.tracks if c in tracks["linear"] or c in tracks["psrd"]]
    if not curves:
        return []
    k = np.arange(len(curves))
    labels = [f"{TRACK_LABELS[c].removeprefix('track ')}\n{c}" for c in curves]
    out = []
    fig, axs = figure(3)
    for i, (p, ax) in enumerate(zip(POSITIONS, axs, strict=True)):
        for j, (damper, marker) in enumerate((("linear", "s"), ("psrd", "o"))):
            dd = tracks[damper]
            ax.plot(k, [dd[c]["nmv"][p] if c in dd else np.nan for c in curves], marker + "-",
                    color=f"C{j}", label=f"railregen, {damper}")
            ax.plot(k, [SEED001_TABLE7[TABLE7_DAMPER[damper]][c][i] for c in curves],
                    marker + ":", color=f"C{j}", mfc="none",
                    label=f"seed 001 Table 7, {TABLE7_DAMPER[damper]}")
        ax.set_xticks(k, labels, fontsize=7)
        ax.set_ylabel("N_MV (x, y, z)")
        ax.set_title(f"N_MV at {p} (seed 001 Table 7 / Fig. 24)", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    out.append(embed(fig))

    fig, (a1, a2) = figure(2)
    for j, damper in enumerate(DAMPERS):
        dd = tracks[damper]
        a1.bar(k + (j - 0.5) * 0.4, [dd[c]["t_gamma_rms_mean_N"] if c in dd else 0.0
                                     for c in curves], 0.4, label=damper, color=f"C{j}")
    a1.set_xticks(k, labels, fontsize=7)
    a1.set_ylabel("Tγ RMS, mean of 8 wheels (N)")
    a1.set_title("wear index RMS, constant speed (seed 001 Fig. 21b)", fontsize=10)
    a1.legend(fontsize=7)
    ps = tracks["psrd"]
    a2.bar(k - 0.2, [ps[c]["mean_input_power_W"] if c in ps else 0.0 for c in curves], 0.4,
           label="input (mean of 8)", color="C0")
    a2.bar(k + 0.2, [ps[c]["mean_output_power_W"] if c in ps else 0.0 for c in curves], 0.4,
           label="output (mean of 8)", color="C2")
    a2.axhline(seeds.value(seeds.SEED001, "mean_output_power_W"), color="C3", lw=0.8,
               label="seed 001 Fig. 26: 21.6 W output")
    a2.set_xticks(k, labels, fontsize=7)
    a2.set_ylabel("mean power per PSRD (W)")
    a2.set_title("power per damper on the tracks (seed 001 Fig. 26)", fontsize=10)
    a2.legend(fontsize=7)
    for a in (a1, a2):
        a.grid(alpha=0.3, axis="y")
    out.append(embed(fig))
    return out


def _nan_extreme(how, values) -> float:
    """``min`` or ``max`` of the finite values, NaN when there is none (records too short for
    the 5 s N_MV window)."""
    finite = [float(v) for v in values if np.isfinite(v)]
    return how(finite) if finite else float("nan")


def _seed_rows_3d(tracks: dict, size: PsrdSize) -> list[list]:
    """Headline rows of the 3-D part for the seed comparison table."""
    lin, ps = tracks["linear"], tracks["psrd"]
    both = [c for c in size.tracks if c in lin and c in ps]
    if not both:
        return []
    cond = f"{size.tracks_speed_kmh:g} km/h, 3-D, {len(both)} tracks, {size.tracks_length_m:g} m"
    seed_all = [x for dd in SEED001_TABLE7.values() for c in both for x in dd[c]]
    ours_all = [d["nmv"][p] for dd in (lin, ps) for c in both for d in [dd[c]]
                for p in POSITIONS]
    dev = [abs(ps[c]["nmv"][p] / lin[c]["nmv"][p] - 1) for c in both for p in POSITIONS]
    seed_dev = [abs(SEED001_TABLE7["psrd"][c][i] / SEED001_TABLE7["conventional"][c][i] - 1)
                for c in both for i in range(3)]
    wear = [ps[c]["t_gamma_rms_mean_N"] / lin[c]["t_gamma_rms_mean_N"] - 1 for c in both]
    out_w = [ps[c]["mean_output_power_W"] for c in both]
    eff = [ps[c]["efficiency"] for c in both]
    return [
        ["Table 7, tracks 1–7", "N_MV (x, y, z), all tracks, positions and dampers", cond,
         f"{min(seed_all):.5f} – {max(seed_all):.5f}",
         f"{fmt(_nan_extreme(min, ours_all), 4)} – {fmt(_nan_extreme(max, ours_all), 4)}",
         "per track below; N_MV of the 3-D model"],
        ["§3.3 / Table 7", "largest |N_MV change| PSRD vs conventional, tracks 1–7", cond,
         f"< 0.1 % ({pct(max(seed_dev), 2)} in Table 7)",
         pct(_nan_extreme(max, dev), 2), ""],
        ["Fig. 21b", "wear index RMS PSRD vs conventional (mean of 8 wheels)", cond,
         "slightly lower", f"{pct(min(wear), 2)} … {pct(max(wear), 2)}", "per track below"],
        ["Fig. 26", "mean regenerated power per PSRD over the tracks (W)", cond,
         "21.6", f"{fmt(np.mean(out_w))} ({fmt(min(out_w))} – {fmt(max(out_w))})", ""],
        ["Table 8, tracks 1–7", "efficiency per PSRD", cond, "45.27 – 45.28 %",
         f"{pct(min(eff))} – {pct(max(eff))}", ""],
    ]


def track_sections(tracks: dict, size: PsrdSize, part) -> dict:
    """Report sections of the 3-D part: seed 001 Table 7, the wear index, power per damper."""
    from railregen.report.html import table

    cond = (f"CRH380A 3-D model at {size.tracks_speed_kmh:g} km/h, {size.creep_law}, "
            f"{size.track} (seed {size.seed}) on every track, {size.tracks_length_m:g} m "
            f"evaluated after {size.tracks_run_in_m:g} m from the start of each track")
    wheels = next((d["wheels"] for dd in tracks.values() for d in dd.values()), [])
    sec = {
        "Seed 001 Table 7: N_MV on tracks 1–7 (3-D model)": [
            f"<p>{html_escape(cond)}; sweep folder <code>{part.folder.name}/</code>. "
            "Seed 001 Table 5 tracks: R = 3000, 7000, 8000, 9000, 10 000, 12 000 m with the "
            "table's transitions, track 7 straight. N_MV: EN 12299 simplified method with x, y "
            "(Wd) and z (Wb) floor accelerations, 95th percentile of 5 s RMS values; the seed "
            "evaluates 5 km per track, this size the length above.</p>",
            table(_table7_rows(tracks, size),
                  ["track", "damper", "seed: centre", "seed: pivot 1", "seed: pivot 2",
                   "railregen: centre", "pivot 1", "pivot 2", "ours/seed − 1: centre",
                   "pivot 1", "pivot 2", "5 s windows"]),
            "<p>PSRD against conventional (seed 001 §3.3: 'less than 0.1 %'):</p>",
            table(_nmv_change_rows(tracks, size),
                  ["track", "seed: centre", "seed: pivot 1", "seed: pivot 2",
                   "railregen: centre", "pivot 1", "pivot 2"])],
        "Wear index (seed 001 Figs 21–23)": [
            "<p>Elkins wear number Tγ = T_x·γ_x + T_y·γ_y per wheel (tread + flange contact, "
            "seed 001 eq. of §3.2 without the spin term), RMS over the evaluated length, "
            "constant speed (Fig. 21b). Seed 001: the PSRD vehicle's wear index is 'slightly "
            "lower' than the conventional one (no numbers printed).</p>",
            table(_wear_rows(tracks, size),
                  ["track", "damper", *[f"{w} (N)" for w in wheels], "mean of wheels (N)"]),
            table(_wear_change_rows(tracks, size),
                  ["track", "PSRD vs conventional, mean", "smallest change of a wheel",
                   "largest", "wheels with lower Tγ under PSRD"]),
            "<p>Acceleration and deceleration (Figs 22–23): next section.</p>"],
        "Power per damper on tracks 1–7 (seed 001 Table 8 / Fig. 26)": [
            table(_track_power_rows(tracks, size),
                  ["track", "PSRD RMS velocity (m/s)", "PSRD input, mean of 8 (W)",
                   "PSRD output, mean of 8 (W)", "smallest output of a PSRD (W)",
                   "largest (W)", "efficiency (%)", "seed 001 Table 8 η",
                   "linear damper absorbed, mean of 8 (W)"]),
            "<p>Seed 001 Fig. 26: 21.6 W output per PSRD averaged over the seven tracks "
            "(their measured 5 km line); ours on the China HSR spectrum (see the speed part "
            "for the reason the power is lower).</p>"],
        "Ride and safety on tracks 1–7": [
            table(_track_safety_rows(tracks, size),
                  ["track", "damper", "carbody centre RMS a_z (m/s²)", "RMS a_y (m/s²)",
                   "max |Y/Q|", "max ΔQ/Q", "max |a_q| (m/s²)", "worker wall time (s)"])],
        "Tracks 1–7: figures": _track_plots(tracks, size),
    }
    return sec


def _phase_rows(phases: dict) -> list[list]:
    rows = []
    for phase in PHASE_ROWS:
        for damper in DAMPERS:
            d = phases.get(phase, {}).get(damper)
            if d is not None:
                lo, hi = d["speed_range_kmh"]
                rows.append([f"{phase} ({PHASE_FIGURES[phase]})", damper, f"{lo:.1f} – {hi:.1f}",
                             d["mean_acceleration_m_s2"], d["mean_tractive_force_N"] / 1e3,
                             sum(d["mean_creep_force_long_N"]) / 1e3, *d["t_gamma_rms_N"],
                             d["t_gamma_rms_mean_N"]])
    return rows


def _phase_pairs(phases: dict):
    """(phase, conventional, PSRD) of every phase of :data:`PHASE_ROWS` that has both."""
    for phase in PHASE_ROWS:
        lin, ps = phases.get(phase, {}).get("linear"), phases.get(phase, {}).get("psrd")
        if lin is not None and ps is not None:
            yield phase, lin, ps


def _phase_change_rows(phases: dict) -> list[list]:
    return [[f"{phase} ({PHASE_FIGURES[phase]})", *_wear_change(lin, ps)]
            for phase, lin, ps in _phase_pairs(phases)]


def _phase_plots(phases: dict) -> list[str]:
    present = [ph for ph in PHASES if ph in phases]
    if not present:
        return []
    out = []
    fig, axs = figure(len(present))
    for ax, phase in zip(axs, present, strict=True):
        for j, damper in enumerate(DAMPERS):
            d = phases[phase].get(damper)
            if d is None:
                continue
            h = d["history"]
            ax.plot(h["distance_m"], h["t_gamma_N"][0], color=f"C{j}", lw=0.8,
                    label=f"{damper}, {d['wheels'][0]}")
        ax.set_xlabel("travelled distance (m)")
        ax.set_ylabel(f"Tγ, {PHASE_BLOCK_S:g} s means (N)")
        ax.set_title(f"wear index, {phase} (seed 001 {PHASE_FIGURES[phase]}a)", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    out.append(embed(fig))

    fig, (a1, a2) = figure(2)
    present = [ph for ph in PHASE_ROWS if ph in phases]
    k = np.arange(len(present))
    for j, damper in enumerate(DAMPERS):
        a1.bar(k + (j - 0.5) * 0.4, [phases[ph][damper]["t_gamma_rms_mean_N"]
                                     if damper in phases[ph] else 0.0 for ph in present],
               0.4, label=damper, color=f"C{j}")
    a1.set_xticks(k, [f"{ph}\n{PHASE_FIGURES[ph]}b" for ph in present], fontsize=8)
    a1.set_ylabel("Tγ RMS, mean of 8 wheels (N)")
    a1.set_title("wear index RMS per speed phase", fontsize=10)
    a1.legend(fontsize=7)
    a1.grid(alpha=0.3, axis="y")
    wheels = next(d["wheels"] for dd in phases.values() for d in dd.values())
    kw = np.arange(len(wheels))
    for i, ph in enumerate(present):
        d = phases[ph].get("psrd") or phases[ph].get("linear")
        a2.plot(kw, d["t_gamma_rms_N"], "o-", color=f"C{i + 2}", label=ph, lw=1.0)
    a2.set_xticks(kw, [w.replace("wheelset", "ws") for w in wheels], rotation=30, fontsize=7)
    a2.set_ylabel("Tγ RMS (N)")
    a2.set_title("distribution over the wheels (PSRD vehicle)", fontsize=10)
    a2.legend(fontsize=7)
    a2.grid(alpha=0.3)
    out.append(embed(fig))
    return out


def phase_sections(phases: dict, size: PsrdSize, phase_parts: dict) -> dict:
    """Report section of the speed phases: Tγ per wheel at constant speed, in acceleration and
    in deceleration (seed 001 Figs 21–23), conventional against PSRD."""
    from railregen.report.html import table

    wheels = next((d["wheels"] for dd in phases.values() for d in dd.values()), [])
    folders = ", ".join(f"<code>{p.folder.name}/</code>" for p in phase_parts.values())
    text = (
        f"<p>CRH380A 3-D model on track 7 (straight), {size.creep_law}, the rails of the track "
        f"part; {size.tracks_length_m:g} m evaluated after {size.tracks_run_in_m:g} m. "
        f"Acceleration and deceleration: a uniform {size.phase_rate_m_s2:g} m/s² ending at, or "
        f"starting from, {size.tracks_speed_kmh:g} km/h, and constant {size.tracks_speed_kmh:g} "
        f"km/h (sweep folders {folders}); free-rolling: the straight run of the track part, "
        "at constant speed without a profile and so without tractive effort (what the other "
        "tables of this report use). Seed 001 names the phases but not the rate; "
        f"{size.phase_rate_m_s2:g} m/s² is assumed. The profile's tractive effort F = m·a + R "
        "(R: running resistance, Davis, assumed coefficients) goes to the motored axles as "
        "traction torque when positive and to the braked axles as brake torque when negative, "
        "so the longitudinal creep force (the sum over all contacts) equals F: at constant "
        "speed F = R; in deceleration at these speeds most of m·a is the running resistance "
        "itself, and the wheels carry less longitudinal force than at constant speed.</p>")
    return {"Wear index in the speed phases (seed 001 Figs 21–23)": [
        text,
        table(_phase_rows(phases),
              ["phase", "damper", "speed over the evaluated part (km/h)", "mean a (m/s²)",
               "mean F = m·a + R (kN)", "Σ longitudinal creep force (kN)",
               *[f"Tγ RMS {w} (N)" for w in wheels], "mean of wheels (N)"]),
        "<p>PSRD against conventional per phase (seed 001: the PSRD vehicle's wear index is "
        "'slightly lower'; 'consistent wear index values … under varying conditions of "
        "acceleration, constant speed, and deceleration', §4):</p>",
        table(_phase_change_rows(phases),
              ["phase", "PSRD vs conventional, mean", "smallest change of a wheel",
               "largest", "wheels with lower Tγ under PSRD"]),
        *_phase_plots(phases)]}


def _seed_rows_phases(phases: dict) -> list[list]:
    rows = []
    for phase, lin, ps in _phase_pairs(phases):
        lo, hi = ps["speed_range_kmh"]
        rows.append([f"{PHASE_FIGURES[phase]}b", f"wear index RMS, {phase}: PSRD vs "
                     "conventional (mean of 8 wheels)", f"3-D, straight, {lo:.0f}–{hi:.0f} km/h",
                     "slightly lower", pct(ps["t_gamma_rms_mean_N"] / lin["t_gamma_rms_mean_N"]
                                           - 1, 2),
                     f"conventional {fmt(lin['t_gamma_rms_mean_N'])} N"])
    return rows


NOT_AVAILABLE = [
    ("the measured 5 km line of seed 001 (§3.4, Table 6)",
     "its irregularity is not published; the China HSR spectrum (TB/T 3352) stands in"),
]


def write_report(runner: StudyRunner, part, data: dict, check: list[dict], record: dict,
                 tracks_part=None, tracks: dict | None = None, phase_parts: dict | None = None,
                 phases: dict | None = None) -> Path:
    from railregen.report.html import table

    size = runner.size
    speeds = sorted(float(v) for v in size.speeds_kmh)
    rows = []
    for v in speeds:
        for damper in DAMPERS:
            d = data[damper].get(v)
            if d is None:
                continue
            rows.append([f"{v:g}", damper, d["carbody_rms"]["centre"], d["carbody_peak"]["centre"],
                         d["carbody_rms"]["pivot1"], d["carbody_rms"]["pivot2"], d["bogie_rms"],
                         d["bogie_peak"], 1e3 * d["travel"]["max_abs_m"],
                         1e3 * d["travel"]["peak_to_peak_m"], d["mean_input_power_W"],
                         d["mean_output_power_W"], 100 * d["efficiency"],
                         *[d["nmv_vertical"][p] for p in POSITIONS], d["max_wheel_unloading"]])
    header = ["speed (km/h)", "primary damper", "carbody centre RMS (m/s²)",
              "carbody centre peak (m/s²)", "pivot 1 RMS", "pivot 2 RMS",
              "bogie RMS, larger of 2 (m/s²)", "bogie peak (m/s²)",
              "damper travel, largest |x| (mm)", "largest peak-to-peak (mm)",
              "input power per damper (W)", "output per damper (W)", "efficiency (%)",
              "N_MV vert. centre", "pivot 1", "pivot 2", "max ΔQ/Q"]
    fd_rows = [[f"{c['speed_kmh']:g}", c["time_domain_W"], c["fast_path_W"],
                pct(c["deviation"], 2), pct(c["tolerance"], 2), "yes" if c["agree"] else "NO"]
               for c in check]
    psrd_fd = [[f"{v:g}", d["fd_equivalent_damping"], d["mean_input_power_W"], d["fd_power_W"],
                d["carbody_rms"]["centre"], d["fd_carbody_rms"]]
               for v, d in sorted(data["psrd"].items())]
    sections = {
        "Study": [
            f"<p>Seed 001 (PSRD, Energies 2024, 17, 3496). CRH380A vertical model, 8 primary "
            f"dampers either conventional linear (19.6 kN·s/m) or PSRD (preset <code>psrd</code>), "
            f"linear secondary dampers; {size.track} (seed {size.seed}), {size.length_m:g} m "
            f"evaluated after a {size.run_in_m:g} m run-in; <b>the same rails</b> for every speed "
            f"and damper. Time-domain runs through the sweep engine: "
            f"<code>{part.folder.name}/</code> (its own report: <code>railregen report "
            f"{part.folder.name}</code>). The 3-D part (<code>tracks/</code>): the full "
            f"model on the seven tracks of seed 001 Table 5 at {size.tracks_speed_kmh:g} km/h "
            f"(sections below).</p>"],
        "Seed 001 against railregen": [comparison_table(
            _seed_rows(data, size) + (_seed_rows_3d(tracks, size) if tracks else [])
            + (_seed_rows_phases(phases) if phases else []))],
        "Per speed": [table(rows, header),
                      "<p>N_MV: EN 12299 simplified method, vertical part only (Wb-weighted "
                      "z, 95th percentile of 5 s RMS values); nan when the record is shorter "
                      "than 5 s. Travel from static equilibrium.</p>"],
        "Power and ride against speed": _plots(data, speeds),
        "Power of each damper (seed 001 Fig. 26)": [],
        "Fast path against time domain": [
            "<p>Linear dampers: mean primary damper power of the time domain against FRF × PSD "
            "(<code>linear_prediction</code>); tolerance 3ε + 2 %, ε the expected scatter of "
            "the record's mean square.</p>",
            table(fd_rows, ["speed (km/h)", "time domain (W)", "fast path (W)", "deviation",
                            "tolerance", "agree"]),
            "<p>PSRD: the fast path uses the equivalent linear coefficient (seed 002 eq. 12 "
            "with A²), so it predicts the power that viscous equivalent absorbs; the time "
            "domain has the valve, friction and accumulator non-linearities.</p>",
            table(psrd_fd, ["speed (km/h)", "equivalent coefficient (N·s/m)",
                            "time-domain input (W)", "fast path (W)",
                            "carbody RMS, time domain (m/s²)", "fast path (m/s²)"])],
    }
    if tracks is not None:
        sections.update(track_sections(tracks, size, tracks_part))
    if phases:
        sections.update(phase_sections(phases, size, phase_parts or {}))
    sections.update({"Not yet available": not_available(NOT_AVAILABLE),
                     "Runtime": runtime_section(runner, record)})
    v_top = max(data["psrd"]) if data["psrd"] else None
    if v_top is not None:
        d = data["psrd"][v_top]
        sections["Power of each damper (seed 001 Fig. 26)"] = [
            f"<p>{v_top:g} km/h.</p>",
            table([[x["name"], x["rms_velocity_m_s"], x["mean_input_power_W"],
                    x["mean_output_power_W"], 100 * x["efficiency"]] for x in d["dampers"]],
                  ["damper", "RMS velocity (m/s)", "input (W)", "output (W)",
                   "efficiency (%)"]),
            _per_damper_figure(d)]
    return write_study_report(runner.out / "report.html",
                              "railregen study psrd: seed 001, linear vs PSRD", sections)


def run(out: Path, size="full", *, workers=None, scheduler=None, executor=None,
        progress=None):
    """Run (or resume) the ``psrd`` study into ``out`` and write ``out/report.html``.

    Parameters
    ----------
    out : path
        Study folder.
    size : {'full', 'quick', 'smoke'} or PsrdSize
        Study size (:data:`SIZES`).
    workers, scheduler, executor, progress
        As for :func:`railregen.sweep.run_sweep`.

    Returns
    -------
    StudyResult
        ``figures``: per damper and speed the report's figures (vertical model), the fast-path
        check, ``tracks``: per damper and track (seed 001 Table 5) the 3-D figures, and
        ``phases``: per speed phase and damper the wear figures (:func:`_collect_phases`).
    """
    size_name, size = pick_size(SIZES, size)
    with StudyRunner(NAME, out, size_name, size, workers=workers, scheduler=scheduler,
                     executor=executor, progress=progress) as runner:
        part = runner.sweep("time_domain", sweep_spec(size))
        fd = runner.cached_table("fast_path", {"study": NAME, "spec": sweep_spec(size)},
                                 lambda: fast_path_table(size))
        data = _collect(part, fd)
        check = fast_path_check(data)
        tracks_part = runner.sweep("tracks", tracks_spec(size)) if size.tracks else None
        tracks = _collect_tracks(tracks_part) if tracks_part is not None else None
        phase_parts = {phase: runner.sweep(f"wear_{phase}", spec)
                       for phase, spec in phase_specs(size).items()}
        phases = _collect_phases(phase_parts, tracks_part, size)
        result = runner.result(runner.out / "report.html")
        record = runner.record_call(result)
        write_report(runner, part, data, check, record, tracks_part, tracks, phase_parts,
                     phases)
        result.figures = {**data, "fast_path_check": check, "tracks": tracks or {},
                          "phases": phases}
    result.wall_time_s = runner.elapsed()
    return result
