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

The report compares the two routes where both exist. Curves C1–C6 and the speed profile need
the 3-D model or a speed-profile run: they are listed as not yet available.
"""

from __future__ import annotations

from dataclasses import dataclass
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


@dataclass(frozen=True)
class HerdSize:
    """Size of the ``herd`` study.

    ``fd_*``: the fast-path grid (speeds [km/h] × tracks × loads). Time domain: the speed line
    ``td_speeds_kmh`` on ``td_speed_track`` at load ``td_load``, the track line ``td_tracks`` at
    ``td_track_speed_kmh`` and load ``td_load``, the load line ``td_loads`` at
    ``td_track_speed_kmh`` on ``td_speed_track``; each run ``length_m`` after ``run_in_m``.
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


SIZES = {
    "full": HerdSize(),
    "quick": HerdSize(fd_loads=("tare", "crush"), td_speeds_kmh=(150, 250, 350),
                      td_tracks=("fra-1", "fra-6"), td_loads=("tare", "crush"),
                      length_m=200.0, run_in_m=50.0),
    "smoke": HerdSize(fd_speeds_kmh=(200, 350), fd_tracks=("china-hsr", "fra-6"),
                      fd_loads=("tare",), td_speeds_kmh=(200, 350), td_tracks=(),
                      td_loads=(), length_m=60.0, run_in_m=20.0),
}
"""``full``: fast path 6 speeds × 9 tracks × 4 loads (216 points), time domain 17 runs of
1000 m (10–26 s simulated each; 15 minutes with one worker on a loaded 2-core machine:
docs/studies.md). ``quick``: fast
path 6 × 9 × 2, time domain 6 runs of 200 m. ``smoke`` (CI): fast
path 2 × 2 × 1, time domain 2 runs of 60 m."""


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


NOT_AVAILABLE = [
    ("Curves C1–C6 (Table 3; Figs 6e,f, 7e,f, 9e,f; Table 5 'Curve' column)",
     "curving needs the 3-D vehicle with wheel–rail contact (issue #5)"),
    ("Speed profile 25–350 km/h and traction (Fig. 8, Fig. 11; efficiencies 45.62 % / 47.89 %)",
     "the vehicle runs at constant speed; a speed-profile run is not yet available"),
    ("Measured WG line (Figs 3, 5, 9g, 10)",
     "its irregularity is not published; china-hsr (TB/T 3352) stands in for the measured "
     "high-speed line"),
    ("Lateral dynamics, wheel/rail profiles S1002CN / CN60, friction 0.4 (Table 4)",
     "the 3-D model (issue #5)"),
]


def write_report(runner: StudyRunner, part, fd, recs: list[dict], record: dict) -> Path:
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
            "<p><b>The fast path uses the equivalent linear coefficient</b> of each HERD (seed "
            f"002 eq. 12 with A², mean of compression and extension: primary "
            f"{c_eq['primary']:.0f} N·s/m, secondary {c_eq['secondary']:.0f} N·s/m). Its power "
            f"is what that viscous equivalent absorbs (the seed's 'power potential'); times the "
            f"ideal efficiency η_V·η_M·R_B/(R_in+R_B) = {100 * eta['primary']:.1f} % it "
            f"estimates the regenerated power. Valve, line and accumulator effects are only in "
            f"the time domain.</p>",
            f"<p>{seeds.TRACK_CLASS_NOTE}</p>"],
        "Seed 002 against railregen": [comparison_table(_seed_rows(fd, recs, ln, size))],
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
        "Not yet available": not_available(NOT_AVAILABLE),
        "Runtime": runtime_section(runner, record),
    }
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
        run) and ``lines`` (speed, track, load).
    """
    size_name, size = pick_size(SIZES, size)
    with StudyRunner(NAME, out, size_name, size, workers=workers, scheduler=scheduler,
                     executor=executor, progress=progress) as runner:
        part = runner.sweep("time_domain", sweep_spec(size))
        key = {"study": NAME, "base": base(size), "speeds": list(size.fd_speeds_kmh),
               "tracks": list(size.fd_tracks), "loads": list(size.fd_loads)}
        fd = runner.cached_table("fast_path", key, lambda: fast_path_table(size))
        recs = _collect(part, fd, size)
        result = runner.result(runner.out / "report.html")
        record = runner.record_call(result)
        write_report(runner, part, fd, recs, record)
        result.figures = {"fast_path": fd, "time_domain": recs, "lines": lines(recs, size)}
    result.wall_time_s = runner.elapsed()
    return result
