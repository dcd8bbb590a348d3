"""Benchmark: synthesise 100 km of rail irregularity at 0.1 m (issue 3, acceptance 5).

Prints the wall time of :func:`railregen.track.irregularity.synthesise_irregularity` (inverse FFT,
four components, 1 000 001 samples each) and compares it with two direct cosine sums measured
in the same run on shorter tracks and extrapolated:

- **fixed 2048-bin series** (reference.md §1d(i), the MATLAB ``Irr_fun_v`` layout): cost
  N·2048 per component, linear in length;
- **same-resolution series** (the very series the FFT sums, one term per DFT bin in the band):
  cost N·M with M ∝ length, quadratic in length.

Run: ``python benchmarks/track.py``. Prints figures only.
"""

import math
import time

import numpy as np

from railregen.track.irregularity import COMPONENTS, spectrum_set, synthesise_irregularity

LENGTH = 100_000.0
SPACING = 0.1
SPECTRUM = "fra-6"


def best_of(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def cosine_sum(psd, x, omega, d_omega, rng, chunk=2048):
    """η(x) = Σ sqrt(2·S(Ω_k)·ΔΩ)·cos(Ω_k x + φ_k), evaluated directly (O(N·M))."""
    amp = np.sqrt(2 * psd(omega) * d_omega)
    phase = rng.uniform(0, 2 * np.pi, omega.size)
    out = np.zeros_like(x)
    for i in range(0, x.size, chunk):
        xs = x[i:i + chunk, None]
        out[i:i + chunk] = np.cos(xs * omega[None, :] + phase[None, :]) @ amp
    return out


def direct_fixed_bins(spec, length, n_bins=2048):
    lo, hi = spec.band()
    d_omega = (hi - lo) / n_bins
    omega = lo + (np.arange(n_bins) + 0.5) * d_omega
    x = np.arange(0, length + SPACING / 2, SPACING)
    rng = np.random.default_rng(0)
    for c in COMPONENTS:
        cosine_sum(spec.psd[c], x, omega, d_omega, rng)


def direct_same_resolution(spec, length):
    lo, hi = spec.band()
    n = int(length / SPACING) + 1
    d_omega = 2 * np.pi / (n * SPACING)
    k = np.arange(1, n // 2)
    omega = k * d_omega
    omega = omega[(omega >= lo) & (omega <= hi)]
    x = np.arange(n) * SPACING
    rng = np.random.default_rng(0)
    for c in COMPONENTS:
        cosine_sum(spec.psd[c], x, omega, d_omega, rng)
    return omega.size


def main():
    spec = spectrum_set(SPECTRUM)
    n = int(LENGTH / SPACING) + 1
    t_fft = best_of(lambda: synthesise_irregularity(spec, LENGTH, SPACING, seed=1))

    short_a = 2_000.0
    t_a = best_of(lambda: direct_fixed_bins(spec, short_a), repeat=2)
    t_a_100 = t_a * LENGTH / short_a

    short_b = 1_000.0
    bins_b = direct_same_resolution(spec, short_b)
    t_b = best_of(lambda: direct_same_resolution(spec, short_b), repeat=2)
    t_b_100 = t_b * (LENGTH / short_b) ** 2

    print(f"railregen track benchmark: {SPECTRUM}, {LENGTH / 1e3:g} km at {SPACING} m "
          f"({n:,} samples x 4 components)")
    print(f"  inverse FFT synthesis (measured, best of 3):            {t_fft:8.3f} s")
    print(f"  direct sum, 2048 fixed bins ({short_a / 1e3:g} km measured "
          f"{t_a:.3f} s, x{LENGTH / short_a:g}):  {t_a_100:8.1f} s   ratio {t_a_100 / t_fft:8.0f}")
    print(f"  direct sum, same resolution ({short_b / 1e3:g} km, {bins_b} bins, measured "
          f"{t_b:.3f} s, x{(LENGTH / short_b) ** 2:g}): {t_b_100:8.0f} s   "
          f"ratio {t_b_100 / t_fft:8.0f}")
    print(f"  FFT throughput: {4 * n / t_fft / 1e6:.1f} M samples/s; "
          f"{math.log10(t_b_100 / t_fft):.1f} decades faster than the equivalent direct sum")


if __name__ == "__main__":
    main()
