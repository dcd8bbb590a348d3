"""Per-damper power statistics of a run (seed 001 Table 8 / Fig. 25–26, seed 002 Figs 6–9)."""

from __future__ import annotations

import numpy as np


def moving_rms(x: np.ndarray, fs: float, window: float) -> np.ndarray:
    """Centred moving RMS over ``window`` seconds (seed 002 Fig. 7 "moving RMS power")."""
    n = max(1, int(round(window * fs)))
    kernel = np.ones(n) / n
    return np.sqrt(np.convolve(np.asarray(x, float) ** 2, kernel, mode="same"))


def damper_power_stats(time, velocity, force, power_in, power_out, energy_in, energy_out,
                       distance, window: float = 1.0) -> dict:
    """Statistics of one damper over the evaluation window (arrays already cut to it).

    Mean powers come from the integrated energies (exact to the solver tolerance), not from
    sample means. ``efficiency`` = energy out / energy in (seed 001 Table 8, seed 002 Table 5).
    """
    duration = float(time[-1] - time[0])
    e_in = float(energy_in[-1] - energy_in[0])
    e_out = float(energy_out[-1] - energy_out[0])
    km = float(distance[-1] - distance[0]) / 1000.0
    fs = (len(time) - 1) / duration
    return {
        "rms_velocity_m_s": float(np.sqrt(np.mean(velocity**2))),
        "peak_velocity_m_s": float(np.max(np.abs(velocity))),
        "peak_force_N": float(np.max(np.abs(force))),
        "rms_force_N": float(np.sqrt(np.mean(force**2))),
        "mean_input_power_W": e_in / duration,
        "mean_output_power_W": e_out / duration,
        "rms_input_power_W": float(np.sqrt(np.mean(power_in**2))),
        "rms_output_power_W": float(np.sqrt(np.mean(power_out**2))),
        "peak_input_power_W": float(np.max(power_in)),
        "peak_output_power_W": float(np.max(power_out)),
        "max_moving_rms_output_power_W": float(np.max(moving_rms(power_out, fs, window))),
        "efficiency": e_out / e_in if e_in > 0 else float("nan"),
        "energy_in_per_km_J": e_in / km if km > 0 else float("nan"),
        "energy_out_per_km_J": e_out / km if km > 0 else float("nan"),
    }
