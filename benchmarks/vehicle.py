"""Vehicle benchmark: real-time factor (simulated s / wall s, one core) of the vertical model.

Cases: linear primary and secondary dampers; 8 PSRDs in the primary suspension. Baseline in the
same run: scipy solve_ivp (Radau) on the same compiled right-hand side (linear dampers only: with
82 states and a Python-level RHS call the reference is impractically slow for the PSRD case).
Prints figures, asserts nothing. Run: python benchmarks/vehicle.py
"""

import time

import numpy as np

from railregen.config.scenario import scenario_from_dict
from railregen.solver.reference import integrate_reference
from railregen.vehicle.run import build_system, simulate
from railregen.vehicle.vertical import N_POW, output_layout, vertical_eval


def rtf(primary: str, length: float) -> tuple[float, dict]:
    sc = scenario_from_dict({"primary_damper": primary, "length": length, "run_in": 50})
    simulate(scenario_from_dict({"primary_damper": primary, "length": 30, "run_in": 10}))
    ds = simulate(sc)
    return ds.attrs["simulated_time_s"] / ds.attrs["wall_time_s"], dict(ds.attrs)


def reference_rtf(length: float) -> float:
    sc = scenario_from_dict({"primary_damper": "linear", "length": length, "run_in": 50})
    sysd = build_system(sc)
    t_out = np.arange(0, sysd["duration"], 1 / 500.0)
    ny = output_layout(12)["_total"][1]
    start = time.perf_counter()
    integrate_reference(vertical_eval, sysd["args"], sysd["z0"], t_out, ny, 0, 12 * N_POW,
                        1e-4, sysd["atol_scale"] * 1e-4)
    return t_out[-1] / (time.perf_counter() - start)


def main():
    lin, a = rtf("linear", 400.0)
    ref = reference_rtf(60.0)
    print(f"linear dampers: real-time factor {lin:.1f} ({a['solver_steps']} steps, "
          f"{a['solver_rhs_evaluations']} RHS calls); scipy Radau reference {ref:.2f} "
          f"-> ratio {lin / ref:.0f}x")
    psrd, b = rtf("psrd", 60.0)
    print(f"8 PSRDs: real-time factor {psrd:.3f} ({b['solver_steps']} steps, "
          f"{b['solver_rhs_evaluations']} RHS calls, {b['solver_jacobians']} Jacobians, "
          f"{b['solver_newton_failures']} Newton failures, {b['n_states']} states)")


if __name__ == "__main__":
    main()
