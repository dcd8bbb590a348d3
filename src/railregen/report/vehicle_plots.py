"""Figures of a vehicle run: accelerations and their spectra, damper power, power–velocity."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.signal import welch  # noqa: E402

from railregen.report.plots import _save  # noqa: E402
from railregen.vehicle.summary import evaluation_slice  # noqa: E402


def vehicle_figures(runs: dict, out: Path) -> list[str]:
    """``runs``: label -> Dataset. Returns the PNG file names written into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    names = []
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5))
    for label, ds in runs.items():
        w = evaluation_slice(ds)
        t = ds["time"].values[w]
        fs = (t.size - 1) / (t[-1] - t[0])
        for row, (var, title) in enumerate((("carbody_acceleration_centre", "carbody centre"),
                                            (None, "bogie 1"))):
            a = ds[var].values[w] if var else ds["qddot"].values[w, 3]
            axes[row, 0].plot(t, a, lw=0.6, label=label)
            f, p = welch(a, fs=fs, nperseg=min(a.size, int(4 * fs)))
            axes[row, 1].semilogy(f, p, lw=0.8, label=label)
            axes[row, 0].set(title=f"{title} vertical acceleration", xlabel="time (s)",
                             ylabel="m/s²")
            axes[row, 1].set(title=f"{title} acceleration PSD", xlabel="frequency (Hz)",
                             ylabel="(m/s²)²/Hz", xlim=(0, 100))
    for ax in axes.flat:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    names.append(_save(fig, out / "accelerations.png").name)

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for label, ds in runs.items():
        w = evaluation_slice(ds)
        t = ds["time"].values[w]
        axes[0].plot(t, ds["damper_power_in"].values[w, 0], lw=0.6, label=f"{label} input")
        if np.any(ds["damper_power_out"].values[w, 0] != 0):
            axes[0].plot(t, ds["damper_power_out"].values[w, 0], lw=0.6,
                         label=f"{label} output")
            axes[1].plot(ds["damper_velocity"].values[w, 0],
                         ds["damper_power_out"].values[w, 0], ".", ms=1, label=label)
    axes[0].set(title="primary damper, leading axle left: power", xlabel="time (s)",
                ylabel="W")
    axes[1].set(title="power–velocity (seed 002 Fig. 9)", xlabel="damper velocity (m/s)",
                ylabel="output power (W)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    names.append(_save(fig, out / "damper_power.png").name)

    fig, ax = plt.subplots(figsize=(6, 4))
    for label, ds in runs.items():
        w = evaluation_slice(ds)
        t = ds["time"].values[w]
        x = ds["damper_displacement"].values[w, 0]
        fs = (t.size - 1) / (t[-1] - t[0])
        f, p = welch(x, fs=fs, nperseg=min(x.size, int(4 * fs)))
        ax.semilogy(f, p, lw=0.8, label=label)
    ax.set(title="primary damper displacement PSD", xlabel="frequency (Hz)", ylabel="m²/Hz",
           xlim=(0, 100))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    names.append(_save(fig, out / "damper_displacement_psd.png").name)
    return names
