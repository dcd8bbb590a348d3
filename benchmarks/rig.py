"""Rig benchmark: real-time factor of the compiled TR-BDF2 path and its ratio to scipy Radau.

Both integrate the same compiled damper model (HERD primary preset, 1 Hz, 20 mm sine, 10 s).
Two baselines, measured in the same run:
  * Radau at the same relative tolerance (1e-4);
  * Radau at 1e-6, the tolerance at which it matches the fast path's accuracy (both within
    ~2e-6 of a 1e-8 run in mean power and peak force).
Prints figures, asserts nothing. Run: python benchmarks/rig.py
"""


from railregen.config.damper import load_damper
from railregen.config.rig import RigConfig, SineExcitation, SolverOptions
from railregen.rig import rig_summary, simulate_rig


def run(damper, method, rtol, seconds=10.0):
    cfg = RigConfig(damper=load_damper(damper),
                    excitation=SineExcitation(frequency=1.0, amplitude=0.02, cycles=int(seconds)),
                    transient=2, solver=SolverOptions(method=method, rtol=rtol))
    ds = simulate_rig(cfg)
    return ds.attrs["wall_time_s"], rig_summary(ds)


def main():
    for damper in ("herd", "psrd", "herd-secondary"):
        run(damper, "fast", 1e-4, 3.0)  # compile
        sim = 10.0
        walls = [run(damper, "fast", 1e-4, sim)[0] for _ in range(3)]
        t_fast = min(walls)
        _, s_fast = run(damper, "fast", 1e-4, sim)
        t_ref4, s_ref4 = run(damper, "reference", 1e-4, sim)
        t_ref6, s_ref6 = run(damper, "reference", 1e-6, sim)
        print(f"{damper}: fast TR-BDF2 rtol 1e-4: {t_fast:.3f} s wall for {sim:.0f} s simulated "
              f"-> real-time factor {sim / t_fast:.0f}")
        print(f"  scipy Radau rtol 1e-4: {t_ref4:.2f} s (ratio {t_ref4 / t_fast:.1f}x), "
              f"mean power {s_ref4['mean_output_power_W']:.4f} W")
        print(f"  scipy Radau rtol 1e-6: {t_ref6:.2f} s (ratio {t_ref6 / t_fast:.1f}x), "
              f"mean power {s_ref6['mean_output_power_W']:.4f} W; fast "
              f"{s_fast['mean_output_power_W']:.4f} W")


if __name__ == "__main__":
    main()
