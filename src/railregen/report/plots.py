"""Matplotlib figures of rig runs (Agg backend, PNG files)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def _window(ds: xr.Dataset) -> slice:
    k0 = int(np.searchsorted(ds["time"].values, ds.attrs["evaluation_start_s"] - 1e-12))
    return slice(k0, None)


def rig_figures(ds: xr.Dataset, out: Path, title: str = "") -> list[Path]:
    """Force–displacement loop, force–velocity loop, power vs time, pressures; returns paths."""
    out.mkdir(parents=True, exist_ok=True)
    w = _window(ds)
    x = ds["displacement"].values[w] * 1e3
    v = ds["velocity"].values[w]
    f = ds["force"].values[w] / 1e3
    t = ds["time"].values
    paths = []

    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(x, f, lw=1)
    ax.set(xlabel="displacement (mm)", ylabel="force, tension + (kN)",
           title=f"{title} force–displacement loop")
    ax.grid(alpha=0.3)
    paths.append(_save(fig, out / "force_displacement.png"))

    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(v, f, lw=1)
    ax.set(xlabel="velocity (m/s)", ylabel="force, tension + (kN)",
           title=f"{title} force–velocity loop")
    ax.grid(alpha=0.3)
    paths.append(_save(fig, out / "force_velocity.png"))

    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(t, ds["power_in"].values, lw=1, label="input F·v")
    ax.plot(t, ds["power_out"].values, lw=1, label="electrical output I²·R_load")
    ax.axvline(ds.attrs["evaluation_start_s"], color="0.5", ls=":", label="evaluation start")
    ax.set(xlabel="time (s)", ylabel="power (W)", title=f"{title} power")
    ax.legend()
    ax.grid(alpha=0.3)
    paths.append(_save(fig, out / "power.png"))

    fig, ax = plt.subplots(figsize=(8, 4))
    for name, label in (("p_cap", "chamber A (rod-free)"), ("p_rod", "chamber B (rod side)"),
                        ("p_line", "high-pressure line"), ("p_accumulator", "accumulator")):
        ax.plot(t, ds[name].values / 1e5, lw=1, label=label)
    ax.set(xlabel="time (s)", ylabel="gauge pressure (bar)", title=f"{title} pressures")
    ax.legend()
    ax.grid(alpha=0.3)
    paths.append(_save(fig, out / "pressures.png"))
    return paths


def load_sweep_figure(sweep: xr.Dataset, out: Path, title: str = "") -> Path:
    """Mean power, efficiency and equivalent damping against the load resistance."""
    r = sweep["load_resistance"].values
    fig, axes = plt.subplots(3, 1, figsize=(6.5, 8), sharex=True)
    axes[0].plot(r, sweep["mean_output_power_W"], "o-", label="output")
    axes[0].plot(r, sweep["mean_input_power_W"], "s--", label="input")
    axes[0].set_ylabel("mean power (W)")
    axes[0].legend()
    axes[1].plot(r, 100 * sweep["efficiency"], "o-")
    axes[1].set_ylabel("efficiency (%)")
    axes[2].plot(r, sweep["equivalent_damping_Ns_per_m"] / 1e3, "o-")
    axes[2].set_ylabel("equivalent damping (kN·s/m)")
    axes[2].set_xlabel("external load resistance (Ω)")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].set_title(f"{title} load-resistance trade-off")
    return _save(fig, out / "load_sweep.png")
