"""Study ``herd``: seed 002 — HERDs in the primary and secondary suspension.

Presets ``herd`` (8 primary) and ``herd-secondary`` (4 secondary) in the CRH380A vertical
model, over speeds 150–380 km/h × track spectra (FRA classes 1–6, German low/high, China HSR)
× loadings (tare, seated, laden, crush: seed 002 Table 4).

Two routes, because a time-domain run with 12 regenerative dampers runs at about 0.1–0.8× real
time:

1. **Fast path, the whole grid** (power potential maps, seed 002 Fig. 4): FRF × track PSD of the
   linearised vehicle (:func:`railregen.vehicle.frequency_domain.linear_prediction`), every HERD
   entering via its **equivalent linear coefficient** (seed 002 eq. 12 with A², mean of
   compression and extension). It gives the power that viscous equivalent absorbs, the seed's
   "power potential"; times the ideal conversion efficiency it estimates the regenerated power.
2. **Time domain, a subset** (regenerated power and efficiency, seed 002 Figs 6–7, 9, Table 5):
   speeds on one track, track classes at 350 km/h, loadings at 350 km/h, as one zipped sweep
   (resumable, parallel). The rails depend on the track class only (``seed_axes: [track]``), so
   speeds and loadings of one class run on the same rails.

The report compares the two routes where both exist.

The **3-D part** (``DIR/full_model/``, the full model of docs/full_model.md, one zipped sweep on
one rail realisation, friction 0.4 as seed 002 Table 4): (a) curves C1–C6 of seed 002 Table 3
and the straight (presets ``c1``..``c6``, ``straight``) at 350 km/h, once with primary HERDs
(``herd``, linear secondary dampers) and once with secondary HERDs (``herd-secondary``, linear
primary dampers), evaluated on the curve body (Figs 6e,f, 7e,f, 9e,f; Table 5 'Curve'), with the
vertical model on the same rails and window beside the straight; (b) the seed 002 speed profile
25 → 350 km/h over 5 km with traction (§3.3, Fig. 8; ``speed_profile: seed002``), both HERD
positions, mean power and efficiency per 50 km/h speed band
(:func:`railregen.vehicle.summary.speed_profile_summary`).

Not yet available (listed in the report): the measured WG line, the loading cases on the
300–350 km/h profile (Fig. 11) and the S1002CN / CN60 profiles. The profile part also gives
Fig. 8b–d, g per band: RMS damper velocity and force, axle torque, motor angular acceleration.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial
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

NAME = "herd"
FRA = tuple(f"fra-{i}" for i in range(1, 7))
TRACKS = (*FRA, "german-low", "german-high", "china-hsr")
LOADS = ("tare", "seated", "laden", "crush")
SPEEDS = (150, 200, 250, 300, 350, 380)
CURVES = ("c1", "c2", "c3", "c4", "c5", "c6", "straight")
"""Seed 002 Table 3, curves C1–C6, and the straight reference: the designed-track presets of
:func:`railregen.track.geometry.preset_track` (500 m straight, the table's transition, the
curve, transition, straight: 5 km)."""

SEED002_TABLE3 = {"c1": (3000.0, 150.0, 380.0), "c2": (7000.0, 150.0, 540.0),
                  "c3": (8000.0, 135.0, 500.0), "c4": (9000.0, 125.0, 490.0),
                  "c5": (10000.0, 115.0, 430.0), "c6": (12000.0, 100.0, 370.0)}
"""Seed 002 Table 3 ("Track characteristics of a high-speed railway line"), copied from the
seed text: curve radius [m], cant deficiency [mm], transition length [m]."""

HERD_AT = {"primary": ("herd", "linear-secondary"), "secondary": ("linear", "herd-secondary")}
"""The two damper sets of the 3-D part: HERDs in one position, linear dampers in the other."""

SEED002_PROFILE_RATIO = 1.75
"""Seed 002 §3.2 (paragraph on Fig. 8e,f): along the speed profile 'the average power of the
primary damper was 75% greater than that of the secondary'."""

CURVE_BODY_START_M = 1040.0
"""Where the curve body of every preset begins [m of track]: 500 m lead straight plus the
longest transition of Table 3 (C2, 540 m). The rearmost wheelset is at the travelled distance
(the front one 20 m ahead), so a run-in of at least this puts the whole vehicle on the curve."""

FULL_TRACK = "china-hsr"
"""Irregularity of the 3-D part: TB/T 3352 China HSR stands in for the measured WG line."""


@dataclass(frozen=True)
class HerdSize:
    """Size of the ``herd`` study.

    ``fd_*``: the fast-path grid (speeds [km/h] × tracks × loads). Time domain: the speed line
    ``td_speeds_kmh`` on ``td_speed_track`` at load ``td_load``, the track line ``td_tracks`` at
    ``td_track_speed_kmh`` and load ``td_load``, the load line ``td_loads`` at
    ``td_track_speed_kmh`` on ``td_speed_track``; each run ``length_m`` after ``run_in_m``.

    3-D part (``model: full``, :data:`FULL_TRACK` with seed ``full_seed`` for every run,
    ``creep_law``, ``friction``): the ``curves`` at ``curve_speed_kmh``, ``curve_length_m``
    evaluated after ``curve_run_in_m`` from the start of each 5 km preset track, both HERD
    positions (:data:`HERD_AT`), and the vertical model on the straight with the same rails
    and window; the speed profile ``profile`` (None: not run) in ``profile_model``
    (``full`` or ``vertical``), ``profile_length_m`` evaluated after ``profile_run_in_m`` of
    travelled distance, both HERD positions.
    """

    fd_speeds_kmh: tuple[float, ...] = SPEEDS
    fd_tracks: tuple[str, ...] = TRACKS
    fd_loads: tuple[str, ...] = LOADS
    td_speeds_kmh: tuple[float, ...] = SPEEDS
    td_speed_track: str = "china-hsr"
    td_tracks: tuple[str, ...] = TRACKS
    td_track_speed_kmh: float = 350.0
    td_loads: tuple[str, ...] = LOADS
    td_load: str = "tare"
    length_m: float = 1000.0
    run_in_m: float = 100.0
    master_seed: int = 2
    curves: tuple[str, ...] = CURVES
    curve_speed_kmh: float = 350.0
    curve_length_m: float = 500.0
    curve_run_in_m: float = 1100.0
    profile: str | None = "seed002"
    profile_model: str = "full"
    profile_length_m: float = 4980.0
    profile_run_in_m: float = 20.0
    full_seed: int = 2
    creep_law: str = "shen-hedrick-elkins"
    friction: float = 0.4


SIZES = {
    "full": HerdSize(),
    "quick": HerdSize(fd_loads=("tare", "crush"), td_speeds_kmh=(150, 250, 350),
                      td_tracks=("fra-1", "fra-6"), td_loads=("tare", "crush"),
                      length_m=200.0, run_in_m=50.0, curves=("c1", "c6", "straight"),
                      curve_length_m=200.0, profile_length_m=480.0),
    "smoke": HerdSize(fd_speeds_kmh=(200, 350), fd_tracks=("china-hsr", "fra-6"),
                      fd_loads=("tare",), td_speeds_kmh=(200, 350), td_tracks=(),
                      td_loads=(), length_m=60.0, run_in_m=20.0,
                      curves=("c1", "c6", "straight"),
                      curve_length_m=40.0, curve_run_in_m=10.0, profile_length_m=30.0,
                      profile_run_in_m=5.0),
}
"""``full``: fast path 6 speeds × 9 tracks × 4 loads (216 points), time domain 17 runs of
1000 m (10–26 s simulated each; 15 minutes with one worker on a loaded 2-core machine:
docs/studies.md); 3-D part: curves C1–C6 and straight × 2 HERD positions, 500 m on the curve
body after 1100 m (16.5 s simulated each), 2 vertical twins of the straight, and the whole seed002
profile (25 → 350 km/h, 5 km, 96 s simulated) × 2 positions. ``quick``: fast
path 6 × 9 × 2, time domain 6 runs of 200 m; 3-D: C1, C6, straight, 200 m after 1100 m, the
profile's first 500 m (25 → 113 km/h). ``smoke`` (CI): fast
path 2 × 2 × 1, time domain 2 runs of 60 m; 3-D: C1, C6 and straight, 40 m after 10 m (on
the lead straight: the curves equal the straight), the profile's first 35 m (25 → 38 km/h,
3.3 s)."""


def td_points(size: HerdSize) -> list[tuple[float, str, str, str]]:
    """Time-domain points ``(speed, track, load, line)``, each configuration once; ``line``
    is the first line the point belongs to (``speed``, ``track``, ``load``)."""
    pts = [(float(v), size.td_speed_track, size.td_load, "speed") for v in size.td_speeds_kmh]
    pts += [(float(size.td_track_speed_kmh), t, size.td_load, "track") for t in size.td_tracks]
    pts += [(float(size.td_track_speed_kmh), size.td_speed_track, ld, "load")
            for ld in size.td_loads]
    out, seen = [], set()
    for p in pts:
        if p[:3] not in seen:
            seen.add(p[:3])
            out.append(p)
    return out


def base(size: HerdSize) -> dict:
    return {"vehicle": "crh380a", "primary_damper": "herd",
            "secondary_damper": "herd-secondary", "length": size.length_m,
            "run_in": size.run_in_m}


def sweep_spec(size: HerdSize) -> dict:
    """The time-domain subset as one zipped sweep (speed, track, load advance together)."""
    pts = td_points(size)
    return {
        "name": "herd study (seed 002): time-domain subset",
        "description": "HERD primary and secondary dampers; speed, track and load lines.",
        "master_seed": size.master_seed, "seed_axes": ["track"], "combine": "zip",
        "base": base(size),
        "axes": {"speed_kmh": [p[0] for p in pts], "track": [p[1] for p in pts],
                 "load": [p[2] for p in pts]},
    }


def full_points(size: HerdSize) -> list[dict]:
    """Points of the 3-D part, slowest first (so two workers finish together): the speed
    profile with primary, then secondary HERDs; the curves with primary HERDs, then with
    secondary HERDs; the vertical model on the straight (same rails and window), both sets.
    ``case``: ``profile``, ``curve`` or ``vertical``; ``herd_at``: the HERD position."""
    pts = []
    if size.profile:
        pts += [{"case": "profile", "herd_at": pos, "model": size.profile_model,
                 "curve": "straight", "speed_profile": size.profile,
                 "run_in": size.profile_run_in_m, "length": size.profile_length_m}
                for pos in HERD_AT]
    for pos in HERD_AT:
        pts += [{"case": "curve", "herd_at": pos, "model": "full", "curve": c,
                 "speed_profile": None, "run_in": size.curve_run_in_m,
                 "length": size.curve_length_m} for c in size.curves]
    if "straight" in size.curves:
        pts += [{"case": "vertical", "herd_at": pos, "model": "vertical", "curve": "straight",
                 "speed_profile": None, "run_in": size.curve_run_in_m,
                 "length": size.curve_length_m} for pos in HERD_AT]
    return pts


def full_spec(size: HerdSize) -> dict:
    """The 3-D part as one zipped sweep on one rail realisation (``seed`` in the base: common
    random numbers): curves C1–C6 and straight, the speed profile, the vertical twins."""
    pts = full_points(size)
    return {
        "name": "herd study (seed 002): 3-D model, curves C1-C6 and the speed profile",
        "description": "CRH380A 3-D model, HERDs in the primary (linear secondary) or the "
                       "secondary (linear primary) suspension; one rail realisation for all "
                       "runs.",
        "combine": "zip",
        "base": {"vehicle": "crh380a", "load": size.td_load, "track": FULL_TRACK,
                 "seed": size.full_seed, "speed_kmh": size.curve_speed_kmh,
                 "creep_law": size.creep_law, "friction": size.friction},
        "axes": {"model": [p["model"] for p in pts],
                 "primary_damper": [HERD_AT[p["herd_at"]][0] for p in pts],
                 "secondary_damper": [HERD_AT[p["herd_at"]][1] for p in pts],
                 "curve": [p["curve"] for p in pts],
                 "speed_profile": [p["speed_profile"] for p in pts],
                 "run_in": [p["run_in"] for p in pts],
                 "length": [p["length"] for p in pts]},
    }


def _pv_extras(nc_path: Path, pos: str) -> dict:
    """Power–velocity bins (:func:`railregen.studies.common.power_velocity`) of the dampers of
    one position over the evaluation window of a run; either model. Cached by the caller
    (``Part.extras(run, …, f"{pos}.pv")``)."""
    import xarray as xr

    from railregen.studies.common import power_velocity
    from railregen.vehicle.summary import evaluation_slice

    with xr.open_dataset(nc_path, engine="h5netcdf") as ds:
        w = evaluation_slice(ds)
        idx = _position_index(ds, pos)
        return power_velocity(ds["damper_velocity"].values[w][:, idx],
                              ds["damper_power_in"].values[w][:, idx],
                              ds["damper_power_out"].values[w][:, idx])


def _position_index(ds, pos: str) -> list[int]:
    """Dataset indices of the dampers named ``<pos>.…`` (not ``secondary_lateral.…``)."""
    return [i for i, n in enumerate(str(x) for x in ds["damper"].values)
            if n.startswith(f"{pos}.")]


def _profile_traces(nc_path: Path, pos: str) -> dict:
    """Seed 002 Fig. 8b–d, g from a profile run's Dataset, per 50 km/h band of the evaluation
    window (each sample by its speed): RMS velocity and RMS force of the HERDs of ``pos``, the
    mean axle torque and motor angular acceleration (gear ratio × wheelset angular
    acceleration) over the motored wheelsets, the mean tractive force. Cached by the caller
    (``Part.extras(run, …, f"{pos}.profile")``)."""
    import xarray as xr

    from railregen.vehicle.summary import SPEED_BAND_KMH, evaluation_slice

    with xr.open_dataset(nc_path, engine="h5netcdf") as ds:
        w = evaluation_slice(ds)
        idx = _position_index(ds, pos)
        kmh = 3.6 * ds["speed"].values[w]
        v = ds["damper_velocity"].values[w][:, idx]
        f = ds["damper_force"].values[w][:, idx]
        has_torque = "axle_torque" in ds
        torque = ds["axle_torque"].values[w] if has_torque else None
        gear = ds["motor_angular_acceleration"].values[w] if has_torque else None
        force = ds["tractive_force"].values[w] if "tractive_force" in ds else None
    # a sample exactly on a band edge belongs to the band below (the profile ends at 350 km/h)
    band = np.maximum(np.ceil(kmh / SPEED_BAND_KMH - 1e-9).astype(int) - 1, 0)
    driven = (np.any(np.abs(torque) > 0, axis=0) if torque is not None
              else np.zeros(0, bool))
    out = {"bands": []}
    for k in np.unique(band):
        sel = band == k
        row = {"range_kmh": [float(k * SPEED_BAND_KMH), float((k + 1) * SPEED_BAND_KMH)],
               "rms_velocity_m_s": float(np.sqrt(np.mean(v[sel] ** 2))),
               "rms_force_N": float(np.sqrt(np.mean(f[sel] ** 2)))}
        if torque is not None and driven.any():
            row["axle_torque_N_m"] = float(np.mean(torque[sel][:, driven]))
            row["motor_angular_acceleration_rad_s2"] = float(np.mean(gear[sel][:, driven]))
        if force is not None:
            row["tractive_force_N"] = float(np.mean(force[sel]))
        out["bands"].append(row)
    out["rms_velocity_m_s"] = float(np.sqrt(np.mean(v ** 2)))
    out["rms_force_N"] = float(np.sqrt(np.mean(f ** 2)))
    return out

def _position_means(dampers: list[dict], pos: str) -> dict:
    """Mean input and output power over the dampers of one position; efficiency their ratio."""
    ds = [d for d in dampers if d["name"].startswith(f"{pos}.")]
    p_in = float(np.mean([d["mean_input_power_W"] for d in ds]))
    p_out = float(np.mean([d["mean_output_power_W"] for d in ds]))
    return {"mean_input_power_W": p_in, "mean_output_power_W": p_out,
            "efficiency": p_out / p_in if p_in > 0 else float("nan")}


def _profile_record(s: dict, pos: str) -> dict:
    """Per 50 km/h band and per phase of the profile: the HERDs' mean powers and efficiency."""
    sp = s["speed_profile"]
    bands = [{"range_kmh": tuple(b["range_kmh"]), "duration_s": b["duration_s"],
              "distance_m": b["distance_m"], **_position_means(b["dampers"], pos)}
             for b in sp["bands"]]
    phases = {k: {"duration_s": ph["duration_s"], "distance_m": ph["distance_m"],
                  "speed_range_kmh": tuple(ph["speed_range_kmh"]),
                  **_position_means(ph["dampers"], pos)} for k, ph in sp["phases"].items()}
    return {"bands": bands, "phases": phases, "speed_range_kmh": tuple(sp["speed_range_kmh"])}


def _full_record(s: dict, pos: str) -> dict:
    """The HERD position's figures of one run (either model). Dampers named ``primary.…`` /
    ``secondary.…`` (:func:`~railregen.studies.common.position`): the 3-D model's
    ``secondary_lateral.*`` dampers are not vertical dampers of the position."""
    rec = {**position(s, pos),
           "dampers": [{k: d[k] for k in ("name", "mean_input_power_W", "mean_output_power_W",
                                          "efficiency", "rms_velocity_m_s")}
                       for d in s["dampers"] if d["name"].startswith(f"{pos}.")],
           "max_wheel_unloading": num(s["max_wheel_unloading_dQ_over_Q"]),
           "loss_of_contact_samples": int(s["loss_of_contact_samples"]),
           "simulated_time_s": num(s.get("simulated_time_s")),
           "wall_time_s": num(s.get("sweep", {}).get("worker_wall_time_s", s["wall_time_s"]))}
    if s.get("model") == "full":
        rec.update({
            "max_Y_over_Q": float(np.nanmax([num(x) for x in s["safety"]["max_abs_Y_over_Q"]])),
            "max_uncompensated_m_s2": num(s["max_abs_uncompensated_lateral_acceleration_m_s2"]),
            "carbody_rms_y": num(s["carbody_rms_acceleration_y_m_s2"])})
    return rec


def _collect_full(part, size: HerdSize) -> dict:
    """The 3-D part by case: ``curves[pos][curve]``, ``vertical[pos]`` (the vertical model on
    the straight, same rails and window) and ``profile[pos]``; ``pos`` is the HERD position.
    The curve records of the first and last curve carry their power–velocity bins."""
    out: dict = {"curves": {p: {} for p in HERD_AT}, "vertical": {}, "profile": {}}
    pv_curves = [c for c in size.curves if c != "straight"]
    pv_curves = {pv_curves[0], pv_curves[-1]} if pv_curves else set()
    for r in part.rows(extras=False):
        row, s = r["row"], r["summary"]
        pos = "primary" if str(row["primary_damper"]) == "herd" else "secondary"
        rec = _full_record(s, pos)
        prof = row["speed_profile"]
        if isinstance(prof, str) and prof not in ("", "None", "nan"):  # None reads as 'None'
            rec.update(_profile_record(s, pos))
            rec["traces"] = part.extras(row["run"], partial(_profile_traces, pos=pos),
                                          f"{pos}.profile")
            out["profile"][pos] = rec
        elif str(row["model"]) == "vertical":
            out["vertical"][pos] = rec
        else:
            curve = str(row["curve"])
            if curve in pv_curves:
                rec["power_velocity"] = part.extras(
                    row["run"], partial(_pv_extras, pos=pos), f"{pos}.pv")
            out["curves"][pos][curve] = rec
    return out


def fast_path_table(size: HerdSize):
    """FRF × PSD over the whole grid: absorbed power and RMS velocity per position, and the
    regenerated estimate (absorbed × ideal efficiency)."""
    import pandas as pd

    from railregen.config.scenario import scenario_from_dict
    from railregen.studies.fastpath import ideal_efficiency
    from railregen.vehicle.frequency_domain import linear_prediction

    rows = []
    for load in size.fd_loads:
        for track in size.fd_tracks:
            for v in size.fd_speeds_kmh:
                sc = scenario_from_dict({**base(size), "speed_kmh": v, "track": track,
                                         "load": load})
                p = linear_prediction(sc, duration=size.length_m / (v / 3.6))
                primary, secondary = sc.resolved_dampers()
                row = {"speed_kmh": float(v), "track": track, "load": load}
                for pos, sl, d in (("primary", slice(0, 8), primary),
                                   ("secondary", slice(8, 12), secondary)):
                    absorbed = float(np.mean(p["damper_mean_power_W"][sl]))
                    row.update({
                        f"{pos}_equivalent_damping_N_s_m": p["equivalent_damping_N_s_m"][sl][0],
                        f"{pos}_absorbed_W": absorbed,
                        f"{pos}_regenerated_estimate_W": absorbed * ideal_efficiency(d),
                        f"{pos}_rms_velocity_m_s": float(np.mean(
                            p["damper_rms_velocity_m_s"][sl])),
                        f"{pos}_scatter": float(np.max(p["mean_square_scatter"][sl])),
                    })
                row["carbody_rms_acceleration_z_m_s2"] = p["carbody_rms_acceleration_z_m_s2"]
                rows.append(row)
    return pd.DataFrame(rows)


def _collect(part, fd, size: HerdSize) -> list[dict]:
    """One record per finished time-domain run, with its fast-path twin where the grid has it."""
    line_of = {p[:3]: p[3] for p in td_points(size)}
    out = []
    for r in part.rows():
        row, s, x = r["row"], r["summary"], r["extras"]
        key = (float(row["speed_kmh"]), str(row["track"]), str(row["load"]))
        rec = {"speed_kmh": key[0], "track": key[1], "load": key[2], "line": line_of.get(key),
               "max_wheel_unloading": s["max_wheel_unloading_dQ_over_Q"],
               "loss_of_contact_samples": s["loss_of_contact_samples"],
               "energy_balance_error": num(s["energy_balance_error"]),
               "carbody_rms": s["carbody_rms_acceleration_z_m_s2"],
               "wall_time_s": s["wall_time_s"]}
        m = fd[(fd["speed_kmh"] == key[0]) & (fd["track"] == key[1]) & (fd["load"] == key[2])]
        for pos in ("primary", "secondary"):
            p = position(s, pos)
            rec[pos] = {**p, "peak": x[f"{pos}_peak"], "travel": x[f"{pos}_travel"],
                        "power_velocity": x[f"{pos}_power_velocity"]}
            if len(m):
                f = m.iloc[0]
                rec[pos].update({"fd_absorbed_W": float(f[f"{pos}_absorbed_W"]),
                                 "fd_estimate_W": float(f[f"{pos}_regenerated_estimate_W"]),
                                 "fd_scatter": float(f[f"{pos}_scatter"]),
                                 "fd_rms_velocity_m_s": float(f[f"{pos}_rms_velocity_m_s"])})
        out.append(rec)
    return out


def lines(recs: list[dict], size: HerdSize) -> dict:
    """The speed, track and load lines of the time domain (a point on several lines appears in
    each)."""
    sp = sorted([r for r in recs if r["track"] == size.td_speed_track
                 and r["load"] == size.td_load and r["speed_kmh"] in
                 [float(v) for v in size.td_speeds_kmh]], key=lambda r: r["speed_kmh"])
    tr = [r for t in size.td_tracks for r in recs
          if r["track"] == t and r["speed_kmh"] == float(size.td_track_speed_kmh)
          and r["load"] == size.td_load]
    ld = [r for load in size.td_loads for r in recs
          if r["load"] == load and r["speed_kmh"] == float(size.td_track_speed_kmh)
          and r["track"] == size.td_speed_track]
    return {"speed": sp, "track": tr, "load": ld}


def _range(recs, pos, key):
    vals = [r[pos][key] for r in recs]
    return (min(vals), max(vals)) if vals else None


def _rng(r, f=fmt, unit=""):
    return "—" if r is None else f"{f(r[0])}–{f(r[1])}{unit}"


# --------------------------------------------------------------------------- report

def _maps(fd, size: HerdSize) -> list[str]:
    from matplotlib.colors import LogNorm

    out = []
    speeds = sorted(float(v) for v in size.fd_speeds_kmh)
    tracks = list(size.fd_tracks)
    for load in size.fd_loads:
        sub = fd[fd["load"] == load]
        fig, axs = figure(2, width=max(4.6, 0.9 * len(speeds) + 2.5),
                          height=max(3.0, 0.4 * len(tracks) + 1.5))
        for ax, pos in zip(axs, ("primary", "secondary"), strict=True):
            grid = (sub.pivot_table(index="track", columns="speed_kmh",
                                    values=f"{pos}_absorbed_W", aggfunc="mean")
                    .reindex(index=tracks, columns=speeds).to_numpy(dtype=float))
            finite = grid[np.isfinite(grid) & (grid > 0)]
            norm = LogNorm(finite.min(), finite.max()) if finite.size and \
                finite.max() > finite.min() else None
            im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis", norm=norm)
            for (i, j), v in np.ndenumerate(grid):
                if np.isfinite(v):
                    ax.text(j, i, f"{v:.3g}", ha="center", va="center", fontsize=7,
                            color="white" if norm is None or v < np.sqrt(norm.vmin * norm.vmax)
                            else "black")
            ax.set_xticks(range(len(speeds)), [f"{s:g}" for s in speeds])
            ax.set_yticks(range(len(tracks)), tracks)
            ax.set_xlabel("speed (km/h)")
            ax.set_title(f"{pos}: power potential per damper (W), {load}", fontsize=9)
            fig.colorbar(im, ax=ax, shrink=0.8)
        out.append(embed(fig))
    return out


def _power_velocity_figure(groups: list[tuple[str, list[tuple[str, dict]]]], c_eq: dict,
                           eta: dict) -> str:
    """Seed 002 Fig. 9: one row per group of cases (speed, track), primary and secondary."""
    fig, axs = figure(2, len(groups), height=3.2)
    for g, (title, cases) in enumerate(groups):
        for ax, pos in zip(axs[2 * g:2 * g + 2], ("primary", "secondary"), strict=True):
            vmax, pmax = 0.0, 0.0
            for i, (label, rec) in enumerate(cases):
                pv = rec[pos]["power_velocity"]
                e = np.asarray(pv["velocity_edges_m_s"])
                mid = 0.5 * (e[1:] + e[:-1])
                ax.plot(mid, pv["mean_output_W"], "o-", ms=3, color=f"C{i}",
                        label=f"{label}: mean")
                ax.plot(mid, pv["max_output_W"], "^:", ms=3, color=f"C{i}",
                        label=f"{label}: largest")
                vmax = max(vmax, float(e[-1]))
                pmax = max(pmax, float(np.nanmax(np.asarray(pv["max_output_W"], float))))
            v = np.linspace(0, vmax, 50)
            ax.plot(v, eta[pos] * c_eq[pos] * v**2, "k--", lw=0.8,
                    label="quasi-static η_ideal·c_eq·v²")
            if pmax > 0:
                ax.set_ylim(0, 1.3 * pmax)
            ax.set_xlabel("|damper velocity| (m/s)")
            ax.set_ylabel("regenerated power (W)")
            ax.set_title(f"{pos} HERD, {title}", fontsize=9)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=6)
    return embed(fig)


def _td_table(recs: list[dict]) -> str:
    from railregen.report.html import table

    rows = []
    for r in recs:
        p, s = r["primary"], r["secondary"]
        rows.append([f"{r['speed_kmh']:g}", r["track"], r["load"], p["rms_velocity_m_s"],
                     p["mean_input_power_W"], p["mean_output_power_W"], 100 * p["efficiency"],
                     p["max_moving_rms_output_power_W"], s["rms_velocity_m_s"],
                     s["mean_input_power_W"], s["mean_output_power_W"], 100 * s["efficiency"],
                     s["max_moving_rms_output_power_W"], r["max_wheel_unloading"],
                     r["loss_of_contact_samples"]])
    return table(rows, ["speed (km/h)", "track", "load", "primary RMS velocity (m/s)",
                        "primary input (W)", "primary regenerated (W)", "primary η (%)",
                        "primary max 5 s moving RMS output (W)", "secondary RMS velocity (m/s)",
                        "secondary input (W)", "secondary regenerated (W)", "secondary η (%)",
                        "secondary max moving RMS output (W)", "max ΔQ/Q",
                        "loss-of-contact samples"])


def _seed_rows(fd, recs, ln, size: HerdSize) -> list[list]:
    S = seeds.SEED002
    rows = []
    load0 = size.td_load if size.td_load in set(fd["load"]) else fd["load"].iloc[0]
    fra = fd[fd["track"].isin(FRA) & (fd["load"] == load0)]
    if len(fra):
        sp = sorted(set(fra["speed_kmh"]))
        cl = sorted(set(fra["track"]))
        rows.append(["§3.1 / Fig. 4", "average power potential per damper, primary / secondary "
                     "(W)", f"fast path, mean over {len(fra)} points: {sp[0]:g}–{sp[-1]:g} km/h "
                     f"× {', '.join(cl)}, {load0}",
                     f"{S['potential_primary_W'][0]} / {S['potential_secondary_W'][0]}",
                     f"{fmt(fra['primary_absorbed_W'].mean())} / "
                     f"{fmt(fra['secondary_absorbed_W'].mean())} (range "
                     f"{fmt(fra['primary_absorbed_W'].min())}–"
                     f"{fmt(fra['primary_absorbed_W'].max())} / "
                     f"{fmt(fra['secondary_absorbed_W'].min())}–"
                     f"{fmt(fra['secondary_absorbed_W'].max())})",
                     "equivalent linear coefficient; FRA spectra reach 1.524 m wavelength, "
                     "64 Hz at 350 km/h"])
    at = {(r["speed_kmh"], r["track"], r["load"]): r for r in recs}
    v0, t0, l0 = float(size.td_track_speed_kmh), size.td_speed_track, size.td_load
    ref = at.get((v0, t0, l0))
    if ref is not None:
        p, s = ref["primary"], ref["secondary"]
        cond = f"{v0:g} km/h, {t0} (for the WG line), {l0}"
        rows += [
            ["§3.1 / Fig. 5c,d", "RMS damper velocity, primary / secondary (m/s)", cond,
             f"{S['rms_velocity_primary_m_s'][0]} / {S['rms_velocity_secondary_m_s'][0]}",
             f"{fmt(p['rms_velocity_m_s'])} / {fmt(s['rms_velocity_m_s'])}", "time domain"],
            ["§3.1", "power potential (absorbed), primary / secondary (W)", cond,
             f"{S['potential_wg_primary_W'][0]} / {S['potential_wg_secondary_W'][0]}",
             f"{fmt(p['mean_input_power_W'])} / {fmt(s['mean_input_power_W'])}",
             f"time domain; fast path {fmt(p.get('fd_absorbed_W'))} / "
             f"{fmt(s.get('fd_absorbed_W'))}"],
        ]
    top = max(ln["speed"], key=lambda r: r["speed_kmh"], default=None)
    if top is not None and top["speed_kmh"] >= 380:
        rows.append(["§3.2", "regenerated power, primary (W)", f"{top['speed_kmh']:g} km/h, {t0}",
                     f"{S['regenerated_wg_380_primary_W'][0]}",
                     fmt(top["primary"]["mean_output_power_W"]), "WG line in the seed"])
    worst = at.get((v0, "fra-1", l0))
    if worst is not None:
        rows.append(["§3.2", "regenerated power on I1, primary / secondary (W)",
                     f"{v0:g} km/h, fra-1, {l0}",
                     f"{S['regenerated_i1_primary_W'][0]} / {S['regenerated_i1_secondary_W'][0]}",
                     f"{fmt(worst['primary']['mean_output_power_W'])} / "
                     f"{fmt(worst['secondary']['mean_output_power_W'])}",
                     f"input {fmt(worst['primary']['mean_input_power_W'])} W; "
                     f"{worst['loss_of_contact_samples']} loss-of-contact samples"])
    if ln["track"]:
        rp = _range(ln["track"], "primary", "mean_output_power_W")
        rs = _range(ln["track"], "secondary", "mean_output_power_W")
        rows.append(["§4 (2)", "regenerated power over the track irregularities, primary / "
                     "secondary (W)", f"{v0:g} km/h, {len(ln['track'])} spectra",
                     "2–28.99 / 2.6–46.27", f"{_rng(rp)} / {_rng(rs)}", ""])
    for pos in ("primary", "secondary"):
        for line, label in (("speed", "speeds"), ("track", "track irregularity")):
            if ln[line]:
                seed = S[f"efficiency_{pos}_{'speed' if line == 'speed' else 'track'}"][0]
                ours = _range(ln[line], pos, "efficiency")
                rows.append(["Table 5", f"{pos} regenerative efficiency over {label}",
                             f"time domain, {len(ln[line])} runs",
                             f"{pct(seed[0], 4)}–{pct(seed[1], 4)}",
                             _rng(ours, lambda x: pct(x, 3)),
                             "the ideal η_V·η_M·R_B/(R_in+R_B) is 45.1 %: the seed's secondary "
                             "values exceed it" if pos == "secondary" else
                             "ours includes valve losses and the accumulator preload"])
    if len(ln["load"]) > 1:
        rp = _range(ln["load"], "primary", "mean_output_power_W")
        rs = _range(ln["load"], "secondary", "mean_output_power_W")
        light = min(ln["load"], key=lambda r: LOADS.index(r["load"]))
        heavy = max(ln["load"], key=lambda r: LOADS.index(r["load"]))
        change = {pos: heavy[pos]["mean_output_power_W"] / light[pos]["mean_output_power_W"] - 1
                  for pos in ("primary", "secondary")}
        rows.append(["§3.4 / §4 (1), (3)", "regenerated power over loadings, primary / "
                     "secondary (W)", f"{v0:g} km/h, {t0}, {len(ln['load'])} loads",
                     "no great influence; lower carbody weight beneficial",
                     f"{_rng(rp)} / {_rng(rs)}",
                     f"{light['load']} → {heavy['load']}: primary {pct(change['primary'], 2)}, "
                     f"secondary {pct(change['secondary'], 2)}"])
    rows.append(["abstract", "regenerated power per unit, primary / secondary (W)", "all cases",
                 "5–30 / 5–45",
                 f"{_rng(_range(recs, 'primary', 'mean_output_power_W'))} / "
                 f"{_rng(_range(recs, 'secondary', 'mean_output_power_W'))}",
                 f"all {len(recs)} time-domain runs"])
    rows.append(["§2.2 (b), §4 (4)", "load resistance that maximises regenerated power",
                 "", "R_B = R_in = 20 Ω", "see the load-design study",
                 "railregen study load-design"])
    return rows


# --------------------------------------------------------------------------- 3-D part: report

def _curve_label(c: str) -> str:
    return "straight" if c == "straight" else c.upper()


def _trend(curves: dict, size: HerdSize, key: str = "mean_output_power_W") -> dict | None:
    """Over C1..C6 (those run): range, spread (max − min)/mean, change C1 → C6 and the least-
    squares slope against the radius per 1000 m, relative to the mean."""
    cs = [c for c in size.curves if c in curves and c != "straight"]
    if len(cs) < 2:
        return None
    r = np.array([SEED002_TABLE3[c][0] for c in cs])
    y = np.array([curves[c][key] for c in cs])
    slope = float(np.polyfit(r / 1000.0, y, 1)[0]) if len(cs) > 2 else \
        float((y[-1] - y[0]) / ((r[-1] - r[0]) / 1000.0))
    return {"curves": cs, "min": float(y.min()), "max": float(y.max()),
            "mean": float(y.mean()), "spread": float((y.max() - y.min()) / y.mean()),
            "change": float(y[-1] / y[0] - 1.0), "slope_per_km": slope / float(y.mean())}


def _seed_rows_full(full: dict, recs: list[dict], size: HerdSize) -> list[list]:
    """Seed 002 rows of the 3-D part (curves, speed profile)."""
    S = seeds.SEED002
    rows = []
    cond = (f"3-D, {size.curve_speed_kmh:g} km/h, {FULL_TRACK}, {size.curve_length_m:g} m "
            f"after {size.curve_run_in_m:g} m")
    cur = full["curves"]
    for pos, statement in (("primary", "no significant effect of the radius"),
                           ("secondary", "slightly increases with the radius")):
        t = _trend(cur[pos], size)
        if t is None:
            continue
        rows.append([f"§3.2 / Fig. 6{'e' if pos == 'primary' else 'f'}",
                     f"{pos} regenerated power over curves {_curve_label(t['curves'][0])}–"
                     f"{_curve_label(t['curves'][-1])} (W)", cond, statement,
                     f"{fmt(t['min'])}–{fmt(t['max'])} (spread {pct(t['spread'], 2)}; "
                     f"C1 → C6 {pct(t['change'], 2)})",
                     f"least-squares slope {pct(t['slope_per_km'], 2)} of the mean per 1000 m "
                     f"of radius"])
    for pos in ("primary", "secondary"):
        t = _trend(cur[pos], size, "efficiency")
        if t is None:
            continue
        seed = S[f"efficiency_{pos}_curve"][0]
        rows.append(["Table 5 'Curve'", f"{pos} regenerative efficiency over the curves", cond,
                     f"≈{pct(seed[0], 4)}" if seed[0] == seed[1] else
                     f"{pct(seed[0], 4)}–{pct(seed[1], 4)}",
                     f"{pct(t['min'], 3)}–{pct(t['max'], 3)}",
                     "the ideal η_V·η_M·R_B/(R_in+R_B) is 45.1 %"])
    c_hi = [c for c in size.curves if c != "straight"]
    if len(c_hi) >= 2 and all(c in cur["secondary"] for c in (c_hi[0], c_hi[-1])):
        a, b = cur["secondary"][c_hi[0]], cur["secondary"][c_hi[-1]]
        rows.append(["§3.2 / Fig. 9f", f"secondary damper RMS velocity, {_curve_label(c_hi[0])} "
                     f"vs {_curve_label(c_hi[-1])} (m/s)", cond,
                     "the smaller radius shows a higher damper velocity (slight difference)",
                     f"{fmt(a['rms_velocity_m_s'])} / {fmt(b['rms_velocity_m_s'])}",
                     pct(a["rms_velocity_m_s"] / b["rms_velocity_m_s"] - 1, 2)])
    st = {pos: cur[pos].get("straight") for pos in HERD_AT}
    vt = full["vertical"]
    if all(st.values()) and all(vt.get(p) for p in HERD_AT):
        rows.append(["—", "straight: 3-D against the vertical model, regenerated power, "
                     "primary / secondary (W)", cond + ", same rails and window", "—",
                     f"{fmt(st['primary']['mean_output_power_W'])} / "
                     f"{fmt(st['secondary']['mean_output_power_W'])} (vertical "
                     f"{fmt(vt['primary']['mean_output_power_W'])} / "
                     f"{fmt(vt['secondary']['mean_output_power_W'])})",
                     "docs/full_model.md: with vertical irregularity alone, independent rails "
                     "and cross-level add 6.0 % (primary) and 20.6 % (secondary) to linear "
                     "dampers' power (300 m); here the lateral irregularity acts as well"])
    pr = full["profile"]
    if all(pr.get(p) for p in HERD_AT):
        p, s = pr["primary"], pr["secondary"]
        pcond = (f"{size.profile_model}, {size.profile}: "
                 f"{p['speed_range_kmh'][0]:.0f}–{p['speed_range_kmh'][1]:.0f} km/h, "
                 f"{size.profile_length_m:g} m after {size.profile_run_in_m:g} m")
        seed = S["efficiency_profile"][0]
        rows += [
            ["§3.2 (Fig. 8e,f), §4 (4)", "regenerative efficiency along the speed profile, "
             "primary / secondary", pcond, f"{pct(seed[0], 4)} / {pct(seed[1], 4)}",
             f"{pct(p['efficiency'])} / {pct(s['efficiency'])}", "whole evaluated profile"],
            ["§3.2 (Fig. 8e,f)", "average regenerated power along the profile, primary over "
             "secondary", pcond, f"{SEED002_PROFILE_RATIO:.2f} ('75% greater')",
             f"{p['mean_output_power_W'] / s['mean_output_power_W']:.2f} "
             f"({fmt(p['mean_output_power_W'])} / {fmt(s['mean_output_power_W'])} W)", ""],
        ]
        tp, ts = p.get("traces"), s.get("traces")
        if tp and ts:
            rows.append(["§3.3 / Fig. 8g", "RMS damping force and RMS damper velocity along the "
                         "profile, primary over secondary", pcond, "nearly double",
                         f"force {tp['rms_force_N'] / ts['rms_force_N']:.2f}, velocity "
                         f"{tp['rms_velocity_m_s'] / ts['rms_velocity_m_s']:.2f}",
                         f"RMS force {fmt(tp['rms_force_N'])} / {fmt(ts['rms_force_N'])} N, "
                         f"velocity {fmt(tp['rms_velocity_m_s'])} / "
                         f"{fmt(ts['rms_velocity_m_s'])} m/s"])
            tb = [b for b in tp["bands"] if "axle_torque_N_m" in b]
            if tb:
                rows.append(["§3.3 / Fig. 8c", "drive torque and gear acceleration along the "
                             "profile", pcond, "traction torque 'dramatically reduced' with "
                             "increasing speed, gear acceleration decreasing",
                             f"axle torque {fmt(tb[0]['axle_torque_N_m'] / 1e3)} → "
                             f"{fmt(tb[-1]['axle_torque_N_m'] / 1e3)} kN·m per motored axle, "
                             f"motor angular acceleration "
                             f"{fmt(tb[0]['motor_angular_acceleration_rad_s2'])} → "
                             f"{fmt(tb[-1]['motor_angular_acceleration_rad_s2'])} rad/s²",
                             "lowest → highest band; constant acceleration assumed (the seed "
                             "gives the profile's shape only): the torque rises with the running "
                             "resistance (Davis coefficients assumed, docs/full_model.md)"])
        be = {pos: [b["efficiency"] for b in pr[pos]["bands"] if b["duration_s"] > 0]
              for pos in HERD_AT}
        rows.append(["§3.2 (Fig. 8e,f)", "efficiency over the 50 km/h speed bands, primary / "
                     "secondary", pcond, "no obvious change with speed and driving torque",
                     f"{pct(min(be['primary']))}–{pct(max(be['primary']))} / "
                     f"{pct(min(be['secondary']))}–{pct(max(be['secondary']))}",
                     "per band below"])
    return rows


def _curve_rows(full: dict, size: HerdSize) -> list[list]:
    from railregen.track.geometry import preset_track

    rows = []
    for c in size.curves:
        p, s = full["curves"]["primary"].get(c), full["curves"]["secondary"].get(c)
        if p is None and s is None:
            continue
        seed = SEED002_TABLE3.get(c)
        d = preset_track(c)
        geo = ("—" if seed is None else f"{seed[0]:g} / {seed[1]:g} / {seed[2]:g}")
        row = [_curve_label(c), geo, "—" if seed is None else f"{1e3 * d.applied_cant:.0f}"]
        for r in (p, s):
            row += ([r["rms_velocity_m_s"], r["mean_input_power_W"], r["mean_output_power_W"],
                     100 * r["efficiency"], r["max_moving_rms_output_power_W"]]
                    if r is not None else ["—"] * 5)
        ref = p or s
        row += [ref["max_Y_over_Q"], ref["max_wheel_unloading"], ref["max_uncompensated_m_s2"]]
        rows.append(row)
    return rows


def _vertical_rows(full: dict, recs: list[dict], size: HerdSize) -> list[list]:
    """The straight in the 3-D and the vertical model (same rails, window), and the vertical
    study line's run at the same speed (both HERD sets, its own rails)."""
    rows = []
    for pos in HERD_AT:
        st, vt = full["curves"][pos].get("straight"), full["vertical"].get(pos)
        if st is None or vt is None:
            continue
        rows.append([pos, st["rms_velocity_m_s"], vt["rms_velocity_m_s"],
                     st["mean_input_power_W"], vt["mean_input_power_W"],
                     pct(st["mean_input_power_W"] / vt["mean_input_power_W"] - 1, 3),
                     st["mean_output_power_W"], vt["mean_output_power_W"],
                     pct(st["mean_output_power_W"] / vt["mean_output_power_W"] - 1, 3),
                     100 * st["efficiency"], 100 * vt["efficiency"]])
    line = next((r for r in recs if r["speed_kmh"] == float(size.curve_speed_kmh)
                 and r["track"] == FULL_TRACK and r["load"] == size.td_load), None)
    if line is not None:
        for pos in HERD_AT:
            p = line[pos]
            rows.append([f"{pos} (vertical line, both HERD sets, {size.length_m:g} m)",
                         "—", p["rms_velocity_m_s"], "—", p["mean_input_power_W"], "—", "—",
                         p["mean_output_power_W"], "—", "—", 100 * p["efficiency"]])
    return rows


def _band_rows(full: dict, recs: list[dict], size: HerdSize) -> list[list]:
    pr = full["profile"]
    if not pr:
        return []
    const = {r["speed_kmh"]: r for r in lines(recs, size)["speed"]}
    ranges = [b["range_kmh"] for b in next(iter(pr.values()))["bands"]]
    rows = []
    for i, rng in enumerate(ranges):
        row = [f"{rng[0]:g}–{rng[1]:g}"]
        first = None
        for pos in HERD_AT:
            b = pr[pos]["bands"][i] if pos in pr and i < len(pr[pos]["bands"]) else None
            first = first or b
            row += ([b["mean_input_power_W"], b["mean_output_power_W"], 100 * b["efficiency"]]
                    if b is not None else ["—"] * 3)
        row.insert(1, first["duration_s"])
        row.insert(2, first["distance_m"])
        pb, sb = (pr[pos]["bands"][i] if pos in pr and i < len(pr[pos]["bands"]) else None
                  for pos in HERD_AT)
        row.append(pb["mean_output_power_W"] / sb["mean_output_power_W"]
                   if pb and sb and sb["mean_output_power_W"] > 0 else "—")
        c = const.get(float(rng[0]))
        row.append("—" if c is None else
                   f"{c['speed_kmh']:g} km/h: {pct(c['primary']['efficiency'])} / "
                   f"{pct(c['secondary']['efficiency'])}")
        rows.append(row)
    whole = ["whole profile", sum(b["duration_s"] for b in pr[next(iter(pr))]["bands"]),
             sum(b["distance_m"] for b in pr[next(iter(pr))]["bands"])]
    for pos in HERD_AT:
        r = pr.get(pos)
        whole += ([r["mean_input_power_W"], r["mean_output_power_W"], 100 * r["efficiency"]]
                  if r else ["—"] * 3)
    whole += [pr["primary"]["mean_output_power_W"] / pr["secondary"]["mean_output_power_W"]
              if all(pr.get(p) for p in HERD_AT) else "—", "—"]
    rows.append(whole)
    return rows


def _curve_plots(full: dict, size: HerdSize, c_eq: dict, eta: dict) -> list[str]:
    curves = [c for c in size.curves if c in full["curves"]["primary"]
              or c in full["curves"]["secondary"]]
    if not curves:
        return []
    out = []
    k = np.arange(len(curves))
    fig, axs = figure(2)
    for ax, pos in zip(axs, HERD_AT, strict=True):
        dd = full["curves"][pos]
        ax.bar(k - 0.2, [dd[c]["mean_input_power_W"] if c in dd else 0.0 for c in curves], 0.4,
               label="input", color="C0")
        ax.bar(k + 0.2, [dd[c]["mean_output_power_W"] if c in dd else 0.0 for c in curves], 0.4,
               label="regenerated", color="C2")
        ax2 = ax.twinx()
        ax2.plot(k, [100 * dd[c]["efficiency"] if c in dd else np.nan for c in curves], "ko-",
                 ms=3, label="η (right axis)")
        ax2.set_ylim(0, 60)
        ax2.set_ylabel("efficiency (%)")
        ax.set_xticks(k, [_curve_label(c) for c in curves], fontsize=8)
        ax.set_ylabel(f"mean power per {pos} HERD (W)")
        fig_id = "6e" if pos == "primary" else "6f"
        ax.set_title(f"{pos} HERDs on the curves (seed 002 Fig. {fig_id})", fontsize=9)
        ax.grid(alpha=0.3, axis="y")
        ax.legend(fontsize=7, loc="upper left")
        ax2.legend(fontsize=7, loc="upper right")
    out.append(embed(fig))
    ends = [c for c in size.curves if c != "straight"]
    if len(ends) >= 2:
        a, b = ends[0], ends[-1]
        if all("power_velocity" in full["curves"][pos].get(c, {}) for pos in HERD_AT
               for c in (a, b)):
            cases = [(_curve_label(c), {pos: full["curves"][pos][c] for pos in HERD_AT})
                     for c in (a, b)]
            out.append(_power_velocity_figure(
                [(f"{_curve_label(a)} vs {_curve_label(b)}, 3-D (Fig. 9e,f)", cases)], c_eq, eta))
    return out


def _profile_plot(full: dict, recs: list[dict], size: HerdSize) -> list[str]:
    pr = full["profile"]
    if not pr:
        return []
    S = seeds.SEED002
    fig, (a1, a2) = figure(2)
    for i, pos in enumerate(HERD_AT):
        if pos not in pr:
            continue
        bands = [b for b in pr[pos]["bands"] if b["duration_s"] > 0]
        mid = [0.5 * (b["range_kmh"][0] + b["range_kmh"][1]) for b in bands]
        a1.plot(mid, [b["mean_output_power_W"] for b in bands], "o-", color=f"C{i}",
                label=f"{pos}: regenerated")
        a1.plot(mid, [b["mean_input_power_W"] for b in bands], "s:", color=f"C{i}",
                label=f"{pos}: input")
        a2.plot(mid, [100 * b["efficiency"] for b in bands], "o-", color=f"C{i}",
                label=f"{pos}, profile ({size.profile_model})")
        a2.axhline(100 * S["efficiency_profile"][0][i], color=f"C{i}", lw=0.8, ls="--",
                   label=f"seed 002 §3.2/§4 (4): {pct(S['efficiency_profile'][0][i], 4)}")
        sp = lines(recs, size)["speed"]
        if sp:
            a2.plot([r["speed_kmh"] for r in sp], [100 * r[pos]["efficiency"] for r in sp], "^",
                    color=f"C{i}", mfc="none", label=f"{pos}, constant speed (vertical line)")
        st = full["curves"][pos].get("straight")
        if st is not None:
            a2.plot([size.curve_speed_kmh], [100 * st["efficiency"]], "D", color=f"C{i}",
                    mfc="none", label=f"{pos}, constant speed, 3-D straight")
    out = []
    tr = {pos: pr[pos].get("traces") for pos in HERD_AT if pos in pr}
    if tr and all(tr.values()):
        fig2, (b1, b2, b3) = figure(3)
        for i, pos in enumerate(tr):
            bands = tr[pos]["bands"]
            mid = [0.5 * (b["range_kmh"][0] + b["range_kmh"][1]) for b in bands]
            b1.plot(mid, [b["rms_velocity_m_s"] for b in bands], "o-", color=f"C{i}",
                    label=f"{pos} HERD")
            b2.plot(mid, [b["rms_force_N"] for b in bands], "o-", color=f"C{i}",
                    label=f"{pos} HERD")
        b1.set_ylabel("RMS damper velocity (m/s)")
        b1.set_title("damper velocity (seed 002 Fig. 8b)", fontsize=9)
        b2.set_ylabel("RMS damping force (N)")
        b2.set_title("damping force (seed 002 Fig. 8d, g)", fontsize=9)
        bands = [b for b in next(iter(tr.values()))["bands"] if "axle_torque_N_m" in b]
        if bands:
            mid = [0.5 * (b["range_kmh"][0] + b["range_kmh"][1]) for b in bands]
            b3.plot(mid, [b["axle_torque_N_m"] / 1e3 for b in bands], "o-", color="C3",
                    label="axle torque per motored axle")
            b3.set_ylabel("axle torque (kN·m)")
            b4 = b3.twinx()
            gear = [b["motor_angular_acceleration_rad_s2"] for b in bands]
            b4.plot(mid, gear, "s--", color="C4", label="motor angular acceleration (right)")
            b4.set_ylabel("motor angular acceleration (rad/s²)")
            b4.set_ylim(0, 1.3 * max(max(gear), 1e-9))
            b4.legend(fontsize=6, loc="lower right")
        b3.set_title("drive torque, gear acceleration (seed 002 Fig. 8c)", fontsize=9)
        for b in (b1, b2, b3):
            b.set_xlabel("speed band centre (km/h)")
            b.grid(alpha=0.3)
            b.legend(fontsize=6, loc="upper left")
        out.append(embed(fig2))
    a1.set_xlabel("speed band centre (km/h)")
    a1.set_ylabel("mean power per HERD (W)")
    a1.set_title("power along the speed profile (seed 002 Fig. 8e,f)", fontsize=9)
    a2.set_xlabel("speed (km/h)")
    a2.set_ylabel("efficiency (%)")
    a2.set_ylim(0, 60)
    a2.set_title("efficiency per 50 km/h band", fontsize=9)
    for a in (a1, a2):
        a.grid(alpha=0.3)
        a.legend(fontsize=6)
    return [embed(fig), *out]


def full_sections(full: dict, recs: list[dict], size: HerdSize, part, c_eq: dict,
                  eta: dict) -> dict:
    """Report sections of the 3-D part: curves C1–C6 and the speed profile."""
    from railregen.report.html import table

    base_cond = (f"CRH380A 3-D model (docs/full_model.md), {size.creep_law}, μ = "
                 f"{size.friction:g} (seed 002 Table 4), {size.td_load}, {FULL_TRACK} "
                 f"(seed {size.full_seed}) for every run; sweep folder "
                 f"<code>{part.folder.name}/</code>")
    sec = {}
    window = ("the longest transition, C2's, ends at 1040 m: the window lies on the curve body "
              "of every preset" if size.curve_run_in_m >= CURVE_BODY_START_M else
              "this size's window lies on the 500 m lead straight: every curve equals the "
              "straight" if size.curve_run_in_m + size.curve_length_m <= 500.0 else
              "this size's window is not on the curve body of every preset")
    if size.curves:
        sec["Curves C1–C6 (3-D model; seed 002 Table 3, Figs 6e,f, 7e,f, 9e,f)"] = [
            f"<p>{base_cond}. Each curve of seed 002 Table 3 as a 5 km designed track (500 m "
            f"straight, the table's transition, the curve, transition, straight; applied cant "
            f"for the table's cant deficiency at 350 km/h, capped at 180 mm: C1 is then run "
            f"above its design speed of 290 km/h) at {size.curve_speed_kmh:g} km/h, "
            f"{size.curve_length_m:g} m evaluated after {size.curve_run_in_m:g} m of each "
            f"track ({window}). Once with 8 primary HERDs "
            f"(linear secondary dampers), once with 4 secondary HERDs (linear primary "
            f"dampers); the straight is the reference.</p>",
            table(_curve_rows(full, size),
                  ["curve", "seed Table 3: R (m) / cant deficiency (mm) / transition (m)",
                   "applied cant (mm)", "primary RMS velocity (m/s)", "primary input (W)",
                   "primary regenerated (W)", "primary η (%)",
                   "primary max 5 s moving RMS output (W)", "secondary RMS velocity (m/s)",
                   "secondary input (W)", "secondary regenerated (W)", "secondary η (%)",
                   "secondary max moving RMS output (W)", "max |Y/Q|", "max ΔQ/Q",
                   "max |a_q| (m/s²)"]),
            "<p>Seed 002 §3.2: 'an increase in curve radius had no significant effect on the "
            "power regeneration of the primary damper, but the secondary damper's regenerated "
            "power slightly increased along with the value of the curve radius' (Fig. 6e,f); "
            "Table 5 'Curve': η ≈ 45.38 % (primary), 48.68–48.77 % (secondary). The trend over "
            "C1–C6 is in the seed comparison table above.</p>",
            "<p>The straight in the 3-D model against the vertical model on the same rails "
            "and window (and the study's vertical line at the same speed, with HERDs in both "
            "positions and its own rails):</p>",
            table(_vertical_rows(full, recs, size),
                  ["HERD position", "RMS velocity 3-D (m/s)", "vertical (m/s)",
                   "input 3-D (W)", "vertical (W)", "3-D/vertical − 1", "regenerated 3-D (W)",
                   "vertical (W)", "3-D/vertical − 1", "η 3-D (%)", "η vertical (%)"]),
            *_curve_plots(full, size, c_eq, eta)]
    if size.profile:
        prof = full["profile"]
        model = ("3-D model (docs/full_model.md: prescribed longitudinal motion, axle "
                 "torques of the four motored wheelsets, Davis resistance)"
                 if size.profile_model == "full" else
                 "vertical model (no traction torques: the 3-D run did not fit the budget)")
        sec[f"Speed profile {size.profile} (seed 002 §3.3, Fig. 8)"] = [
            f"<p>{base_cond}, straight track. Seed 002 §3.3: 25 → 350 km/h over 5 km "
            f"(Fig. 8a; constant acceleration assumed, ≈ 0.94 m/s²: the seed shows the shape "
            f"only), in the {model}; {size.profile_length_m:g} m evaluated after "
            f"{size.profile_run_in_m:g} m of travelled distance. Once with primary HERDs, "
            f"once with secondary HERDs. Per 50 km/h band: the HERDs' mean input and output "
            f"power (energy over the band's time) and their ratio; the last column the "
            f"efficiency of the study's constant-speed vertical runs (both HERD sets) at the "
            f"band's lower edge. The second figure: per band the RMS velocity and force of the "
            f"HERDs (Fig. 8b, d, g) and, from the primary-HERD run, the mean torque of a "
            f"motored axle and the motor angular acceleration (gear ratio × wheelset angular "
            f"acceleration, Fig. 8c).</p>",
            table(_band_rows(full, recs, size),
                  ["band (km/h)", "duration (s)", "distance (m)", "primary input (W)",
                   "primary regenerated (W)", "primary η (%)", "secondary input (W)",
                   "secondary regenerated (W)", "secondary η (%)",
                   "primary / secondary regenerated",
                   "constant speed, vertical line: η primary / secondary"]),
            f"<p>Seed 002 (§3.2 on Fig. 8e,f; §4 (4)): efficiency 'around 45.62% and 47.89%' "
            f"(primary, secondary), 'no obvious change with the increase in running speed and "
            f"driving torque'; the primary's average power 75 % above the secondary's. "
            f"Wall time of the runs: primary "
            f"{fmt(prof.get('primary', {}).get('wall_time_s'))} s, secondary "
            f"{fmt(prof.get('secondary', {}).get('wall_time_s'))} s.</p>",
            *_profile_plot(full, recs, size)]
    return sec

NOT_AVAILABLE = [
    ("Measured WG line (Figs 3, 5, 9g, 10)",
     "its irregularity is not published; china-hsr (TB/T 3352) stands in for the measured "
     "high-speed line"),
    ("Speed profile 300–350 km/h over the loading cases (Fig. 11)",
     "not run: the profile part runs the 25–350 km/h profile of Fig. 8 at tare only (the "
     "scenario takes seed002-300-350 and the loads; a sweep over them is not in this study)"),
    ("Wheel/rail profiles S1002CN / CN60 (Table 4)",
     "the 3-D part runs the standard S1002 / 60E1 (1/40); the scenario takes profile files "
     "(wheel_profile / rail_profile) but the S1002CN and CN60 data are neither in the seed nor "
     "in the repository; friction 0.4 as Table 4"),
]


def write_report(runner: StudyRunner, part, fd, recs: list[dict], record: dict,
                 full_part=None, full: dict | None = None) -> Path:
    from railregen.report.html import table
    from railregen.studies.fastpath import ideal_efficiency
    from railregen.vehicle.vertical import equivalent_damping

    size = runner.size
    ln = lines(recs, size)
    from railregen.config.damper import load_damper

    dampers = {"primary": load_damper("herd"), "secondary": load_damper("herd-secondary")}
    c_eq = {k: equivalent_damping(d) for k, d in dampers.items()}
    eta = {k: ideal_efficiency(d) for k, d in dampers.items()}
    cmp_rows = []
    for r in recs:
        for pos in ("primary", "secondary"):
            p = r[pos]
            if "fd_absorbed_W" not in p:
                continue
            cmp_rows.append([f"{r['speed_kmh']:g}", r["track"], r["load"], pos,
                             p["mean_input_power_W"], p["fd_absorbed_W"],
                             pct(p["mean_input_power_W"] / p["fd_absorbed_W"] - 1, 2),
                             pct(3 * p["fd_scatter"] + 0.02, 2), p["mean_output_power_W"],
                             p["fd_estimate_W"],
                             pct(p["mean_output_power_W"] / p["fd_estimate_W"] - 1, 2)])
    groups = []
    if len(ln["speed"]) >= 2:
        groups.append(("speed (Fig. 9a,b)",
                       [(f"{r['speed_kmh']:g} km/h", r) for r in (ln["speed"][0],
                                                                   ln["speed"][-1])]))
    trk = {r["track"]: r for r in ln["track"]}
    ends = [t for t in ("fra-6", "fra-1") if t in trk]
    if len(ends) == 2:
        groups.append((f"track, {size.td_track_speed_kmh:g} km/h (Fig. 9c,d)",
                       [(t, trk[t]) for t in ends]))
    load_fd = fd[fd["speed_kmh"] == float(size.td_track_speed_kmh)]
    load_rows = [[t, *[fmt(load_fd[(load_fd["track"] == t) & (load_fd["load"] == ld)]
                            ["primary_absorbed_W"].mean()) for ld in size.fd_loads]]
                 for t in size.fd_tracks]
    sections = {
        "Study": [
            f"<p>Seed 002 (HERDs, CRH380A). Presets <code>herd</code> (8 primary dampers) and "
            f"<code>herd-secondary</code> (4 secondary). Fast path over "
            f"{len(size.fd_speeds_kmh)} speeds × {len(size.fd_tracks)} tracks × "
            f"{len(size.fd_loads)} loadings ({len(fd)} points); time domain on {len(recs)} "
            f"runs of {size.length_m:g} m after a {size.run_in_m:g} m run-in (sweep folder "
            f"<code>{part.folder.name}/</code>). The rails depend on the track class only.</p>",
            *([f"<p>3-D part (<code>{full_part.folder.name}/</code>, "
               f"{len(full_points(size))} runs on one rail realisation): curves "
               f"{', '.join(_curve_label(c) for c in size.curves)} at "
               f"{size.curve_speed_kmh:g} km/h and the speed profile "
               f"<code>{size.profile}</code>, each with primary HERDs (linear secondary "
               f"dampers) and with secondary HERDs (linear primary dampers); sections below."
               f"</p>"] if full_part is not None else []),
            "<p><b>The fast path uses the equivalent linear coefficient</b> of each HERD (seed "
            f"002 eq. 12 with A², mean of compression and extension: primary "
            f"{c_eq['primary']:.0f} N·s/m, secondary {c_eq['secondary']:.0f} N·s/m). Its power "
            f"is what that viscous equivalent absorbs (the seed's 'power potential'); times the "
            f"ideal efficiency η_V·η_M·R_B/(R_in+R_B) = {100 * eta['primary']:.1f} % it "
            f"estimates the regenerated power. Valve, line and accumulator effects are only in "
            f"the time domain.</p>",
            f"<p>{seeds.TRACK_CLASS_NOTE}</p>"],
        "Seed 002 against railregen": [comparison_table(
            _seed_rows(fd, recs, ln, size) + (_seed_rows_full(full, recs, size) if full else []))],
        "Power potential maps (fast path, seed 002 Fig. 4)": _maps(fd, size),
        "Loadings (fast path, primary absorbed power per damper, W)": [
            f"<p>{size.td_track_speed_kmh:g} km/h.</p>",
            table(load_rows, ["track", *size.fd_loads])],
        "Time domain: speed line": [_td_table(ln["speed"])],
        "Time domain: track line": [_td_table(ln["track"])] if ln["track"] else
        ["<p>Not in this size.</p>"],
        "Time domain: load line": [_td_table(ln["load"])] if ln["load"] else
        ["<p>Not in this size.</p>"],
        "Power–velocity characteristic (seed 002 Fig. 9)": [
            _power_velocity_figure(groups, c_eq, eta) if groups else "<p>No runs.</p>",
            "<p>Instantaneous regenerated power of all dampers of a position, binned by |damper "
            "velocity|: mean and largest per bin.</p>"],
        "Fast path against time domain": [
            "<p>Absorbed: the time-domain input power of the HERD against the fast path's "
            "equivalent linear damper (3ε + 2 %: the agreement a linear damper would reach "
            "on this record). Regenerated: the time-domain output against the fast path × "
            "ideal efficiency.</p>",
            table(cmp_rows, ["speed (km/h)", "track", "load", "position",
                             "time-domain input (W)", "fast path absorbed (W)", "deviation",
                             "linear-damper tolerance", "time-domain regenerated (W)",
                             "fast-path estimate (W)", "deviation"])],
    }
    if full is not None:
        sections.update(full_sections(full, recs, size, full_part, c_eq, eta))
    sections.update({"Not yet available": not_available(NOT_AVAILABLE),
                     "Runtime": runtime_section(runner, record)})
    return write_study_report(runner.out / "report.html",
                              "railregen study herd: seed 002, HERD power", sections)


def run(out: Path, size="full", *, workers=None, scheduler=None, executor=None,
        progress=None):
    """Run (or resume) the ``herd`` study into ``out`` and write ``out/report.html``.

    Parameters
    ----------
    out : path
        Study folder.
    size : {'full', 'quick', 'smoke'} or HerdSize
        Study size (:data:`SIZES`).
    workers, scheduler, executor, progress
        As for :func:`railregen.sweep.run_sweep`.

    Returns
    -------
    StudyResult
        ``figures``: ``fast_path`` (DataFrame of the grid), ``time_domain`` (one record per
        run) and ``lines`` (speed, track, load); from the 3-D part ``curves`` (HERD position →
        curve → record), ``vertical`` (position → the vertical model on the straight, same
        rails and window) and ``profile`` (position → record with ``bands`` and ``phases``).
    """
    size_name, size = pick_size(SIZES, size)
    with StudyRunner(NAME, out, size_name, size, workers=workers, scheduler=scheduler,
                     executor=executor, progress=progress) as runner:
        full_part = runner.sweep("full_model", full_spec(size)) if full_points(size) else None
        part = runner.sweep("time_domain", sweep_spec(size))
        key = {"study": NAME, "base": base(size), "speeds": list(size.fd_speeds_kmh),
               "tracks": list(size.fd_tracks), "loads": list(size.fd_loads)}
        fd = runner.cached_table("fast_path", key, lambda: fast_path_table(size))
        recs = _collect(part, fd, size)
        result = runner.result(runner.out / "report.html")
        record = runner.record_call(result)
        full = _collect_full(full_part, size) if full_part is not None else None
        write_report(runner, part, fd, recs, record, full_part, full)
        result.figures = {"fast_path": fd, "time_domain": recs, "lines": lines(recs, size),
                          **(full or {"curves": {}, "vertical": {}, "profile": {}})}
    result.wall_time_s = runner.elapsed()
    return result
