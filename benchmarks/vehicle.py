"""Vehicle benchmark: real-time factor (simulated s / wall s, one core) of the vertical model.

Cases: linear primary and secondary dampers (34 states); PSRDs, then HERDs, in the 8 primary
positions (58 states: 3 per damper with the quasi-steady line node); linear primary dampers with
the HERD secondary damper (no accumulator, 4 states each). Baseline, measured in the same run:
scipy ``solve_ivp`` (Radau) on the same compiled right-hand side and the same structured
Jacobian (and, for the non-stiff linear case, scipy RK45: the same Dormand–Prince pair as
our explicit path), same rtol and atol, started from the fast solution's state in mid-run (so both
integrate the same stretch of random track); energies are not integrated by the reference, which
only makes it cheaper. The reference covers a shorter window than the fast run (Radau with a
Python-level right-hand side is slow); real-time factors are per simulated second, so the ratio
is fair as long as the window is statistically like the rest of the run. Prints figures, asserts
nothing. Run: ``python benchmarks/vehicle.py``.
"""

import time

import numpy as np
from scipy.integrate import solve_ivp

import railregen.vehicle.run as run
from railregen.config.scenario import scenario_from_dict
from railregen.vehicle.vertical import N_POW, output_layout, vertical_eval, vertical_jacobian


def fast(primary: str, length: float, rtol: float, secondary: str = "linear-secondary"):
    sc = scenario_from_dict({"primary_damper": primary, "secondary_damper": secondary,
                             "length": length, "run_in": 50, "solver": {"rtol": rtol}})
    sysd = run.build_system(sc)
    nd = len(sysd["configs"])
    ny = output_layout(nd)["_total"][1]
    fs = sc.solver.sample_rate
    t_out = np.arange(int(np.floor(sysd["duration"] * fs)) + 1) / fs
    start = time.perf_counter()
    Z, _, _, stats = run._integrate(sc, sysd, t_out, ny, nd * N_POW, None)
    wall = time.perf_counter() - start
    return sc, sysd, t_out, Z, stats, t_out[-1] / wall


def reference(sc, sysd, t_out, Z, window: float, method: str = "Radau"):
    """scipy ``solve_ivp`` from the fast solution's state at the middle of the run, over
    ``window`` seconds: ``"Radau"`` (given our structured Jacobian), or ``"RK45"`` — the same
    Dormand–Prince 5(4) pair as our explicit path, so the ratio measures the implementation
    alone."""
    k0 = t_out.size // 2
    t0 = t_out[k0]
    nd = len(sysd["configs"])
    ny = output_layout(nd)["_total"][1]
    n = Z.shape[1]
    args = sysd["args"]
    atol = sysd["atol_scale"] * sc.solver.rtol
    dz = np.empty(n)
    y = np.empty(ny)
    jac = np.zeros((n, n))
    ytmp = np.empty(ny)
    stats = np.zeros(6, dtype=np.int64)

    def rhs(t, z):
        vertical_eval(t, z, args, dz, y)
        return dz.copy()

    def jacobian(t, z):
        vertical_eval(t, z, args, dz, y)
        vertical_jacobian(vertical_eval, t, z, args, dz, atol, jac, ytmp, stats)
        return jac.copy()

    rhs(t0, Z[k0])
    jacobian(t0, Z[k0])
    start = time.perf_counter()
    extra = {"jac": jacobian} if method == "Radau" else {}
    sol = solve_ivp(rhs, (t0, t0 + window), Z[k0], method=method, rtol=sc.solver.rtol,
                    atol=atol, max_step=sc.solver.max_step, **extra)
    wall = time.perf_counter() - start
    if not sol.success:
        raise RuntimeError(sol.message)
    return window / wall, sol.t.size


def main():
    fast("linear", 30.0, 1e-4)  # compile the explicit path
    fast("psrd", 30.0, 1e-4)  # and the implicit one (not cached on disk: function arguments)
    cases = (("linear", "linear-secondary", 400.0, 1.0), ("psrd", "linear-secondary", 100.0, 0.1),
             ("herd", "linear-secondary", 100.0, 0.1), ("linear", "herd-secondary", 200.0, 0.3))
    for primary, secondary, length, window in cases:
        for rtol in (1e-4, 1e-3):
            sc, sysd, t_out, Z, st, rtf = fast(primary, length, rtol, secondary)
            ref, ref_steps = reference(sc, sysd, t_out, Z, window)
            print(f"{primary}/{secondary} rtol {rtol:g}: {Z.shape[1]} states, real-time factor "
                  f"{rtf:.3g} ({st[0] / t_out[-1]:.0f} steps/s, {st[4]} Newton failures, "
                  f"{st[3]} Jacobians over {t_out[-1]:.2f} s); scipy Radau, same RHS and "
                  f"Jacobian, {window:g} s window: {ref:.3g} ({ref_steps / window:.0f} steps/s) "
                  f"-> {rtf / ref:.1f}x", flush=True)
            if primary == "linear" and secondary == "linear-secondary":
                ref, ref_steps = reference(sc, sysd, t_out, Z, window, "RK45")
                print(f"    scipy RK45 (the same Dormand-Prince pair), {window:g} s window: "
                      f"{ref:.3g} ({ref_steps / window:.0f} steps/s) -> {rtf / ref:.1f}x",
                      flush=True)


if __name__ == "__main__":
    main()
