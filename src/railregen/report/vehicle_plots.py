"""Figures of a vehicle run: accelerations and their spectra, damper power, power–velocity."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from railregen.analysis.spectra import welch_psd  # noqa: E402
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
            a = ds[var].values[w] if var else ds["qddot"].sel(dof="bogie1_bounce").values[w]
            axes[row, 0].plot(t, a, lw=0.6, label=label)
            f, p = welch_psd(a, fs, resolution=0.25)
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
        fs = (t.size - 1) / (t[-1] - t[0])
        # 1 s moving means: the instantaneous power is a dense forest of spikes
        n = min(max(int(round(fs)), 1), t.size)
        kernel = np.ones(n) / n
        tm = t[(n - 1) // 2:(n - 1) // 2 + t.size - n + 1]
        p_in = np.convolve(ds["damper_power_in"].values[w, 0], kernel, mode="valid")
        axes[0].plot(tm, p_in, lw=1.0, label=f"{label} input, 1 s mean")
        if np.any(ds["damper_power_out"].values[w, 0] != 0):
            p_out = np.convolve(ds["damper_power_out"].values[w, 0], kernel, mode="valid")
            axes[0].plot(tm, p_out, lw=1.0, label=f"{label} output, 1 s mean")
            axes[1].plot(ds["damper_velocity"].values[w, 0],
                         ds["damper_power_out"].values[w, 0], ".", ms=1, label=label)
    axes[0].set(title="primary damper, leading axle left: power", xlabel="time (s)",
                ylabel="W")
    axes[1].set(title="power–velocity (seed 002 Fig. 9)", xlabel="damper velocity (m/s)",
                ylabel="output power (W)")
    for ax in axes:
        ax.grid(alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    names.append(_save(fig, out / "damper_power.png").name)

    fig, ax = plt.subplots(figsize=(6, 4))
    for label, ds in runs.items():
        w = evaluation_slice(ds)
        t = ds["time"].values[w]
        x = ds["damper_displacement"].values[w, 0]
        fs = (t.size - 1) / (t[-1] - t[0])
        f, p = welch_psd(x, fs, resolution=0.25)
        ax.semilogy(f, p, lw=0.8, label=label)
    ax.set(title="primary damper displacement PSD", xlabel="frequency (Hz)", ylabel="m²/Hz",
           xlim=(0, 100))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    names.append(_save(fig, out / "damper_displacement_psd.png").name)
    return names


def spectra_figure(spectra: dict, out: Path) -> str:
    """Acceleration PSDs of :func:`railregen.analysis.spectra.vehicle_spectra`.

    ``spectra``: label -> spectra Dataset. Carbody centre and pivots (left), bogie bounce
    (right). Returns the PNG file name written into ``out``.
    """
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for label, sp in spectra.items():
        f = sp["frequency"].values
        for pos in ("centre", "pivot1", "pivot2"):
            axes[0].semilogy(f, sp[f"carbody_acceleration_{pos}"].values, lw=0.8,
                             label=f"{label}, {pos}")
        for i, bogie in enumerate(sp["bogie"].values):
            axes[1].semilogy(f, sp["bogie_acceleration"].values[i], lw=0.8,
                             label=f"{label}, {bogie}")
    first = next(iter(spectra.values()))
    note = (f"Welch, {first.attrs['window']} window, {first.attrs['segment_s']:g} s segments "
            f"({first.attrs['resolution_Hz']:g} Hz)")
    axes[0].set(title="carbody vertical acceleration PSD", ylabel="(m/s²)²/Hz")
    axes[1].set(title="bogie bounce acceleration PSD", ylabel="(m/s²)²/Hz")
    for ax in axes:
        ax.set(xlabel="frequency (Hz)", xlim=(0, 100))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(note, fontsize=9)
    return _save(fig, out / "acceleration_psd.png").name


def _moving_mean(x: np.ndarray, n: int) -> np.ndarray:
    """Centred ``n``-sample moving mean along axis 0 ('valid' part)."""
    c = np.cumsum(np.vstack([np.zeros((1,) + x.shape[1:]), x]), axis=0)
    return (c[n:] - c[:-n]) / n


def full_model_figures(runs: dict, out: Path) -> list[str]:
    """Figures of full 3-D runs (``runs``: label -> Dataset of
    :func:`railregen.vehicle.full_run.simulate_full`): the Elkins wear number Tγ of every wheel
    against time (seed 001 Fig. 21a; 0.1 s moving mean beside the raw signal of the leading
    wheelset) and the carbody lateral floor accelerations with the uncompensated lateral
    acceleration. Returns the PNG file names written into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    names = []
    n_runs = len(runs)
    fig, axes = plt.subplots(n_runs, 1, figsize=(11, 3.2 * n_runs), squeeze=False)
    for ax, (label, ds) in zip(axes[:, 0], runs.items(), strict=True):
        w = evaluation_slice(ds)
        t = ds["time"].values[w]
        tg = ds["wheel_t_gamma"].values[w]
        fs = (t.size - 1) / (t[-1] - t[0])
        n = min(max(int(round(0.1 * fs)), 1), t.size)
        tm = t[(n - 1) // 2:(n - 1) // 2 + t.size - n + 1]
        mm = _moving_mean(tg, n)
        for i, wheel in enumerate(ds["contact"].values):
            ax.plot(tm, mm[:, i], lw=0.9, label=f"{wheel}, 0.1 s mean")
        ax.plot(t, tg[:, 0], lw=0.3, color="0.6", label=f"{ds['contact'].values[0]}, raw")
        ax.set(title=f"{label}: wear number Tγ per wheel", xlabel="time (s)", ylabel="Tγ (N)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, ncol=3)
    names.append(_save(fig, out / "wear_t_gamma.png").name)

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for label, ds in runs.items():
        w = evaluation_slice(ds)
        t = ds["time"].values[w]
        for pos, style in (("centre", "-"), ("pivot1", "--"), ("pivot2", ":")):
            axes[0].plot(t, ds[f"carbody_acceleration_y_{pos}"].values[w], style, lw=0.6,
                         label=f"{label}, {pos}")
        axes[1].plot(t, ds["uncompensated_lateral_acceleration"].values[w], lw=1.0,
                     label=label)
    axes[0].set(title="carbody lateral floor acceleration", xlabel="time (s)", ylabel="m/s²")
    axes[1].set(title="uncompensated lateral acceleration a_q = V²κ − g·h/G",
                xlabel="time (s)", ylabel="m/s²")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    names.append(_save(fig, out / "lateral_accelerations.png").name)
    return names
