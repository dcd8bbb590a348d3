"""The partitioned IMEX integrator against the reference solver (issue 12).

The judge is the adaptive TR-BDF2 (``solver.method = "reference"``) at rtol 1e-5 on the same
realisation; the tolerances are the issue's acceptance tolerances (per damper 0.5 % on the mean
powers, the efficiency and the RMS velocity and force, 2 % on the peak force; 1 % on the RMS
accelerations). The IMEX error at the default step (0.5 ms) is 0.1–0.5 % on these KPIs
(docs/validation.md, IMEX table) and first order in the step where the stick band dominates it
(the force), so the CI cases run 400 m after a 100 m run-in and the convergence test shows the
error falling with the step. Also: the whole-vehicle energy balance, the stick band's factor
not mattering, the volume form of the node's stage equation, and no recompiling in a new
process.
"""

import json
import subprocess
import sys

import numpy as np
import pytest

from railregen.config.damper import load_damper, to_params
from railregen.config.scenario import scenario_from_dict
from railregen.damper import layout as L
from railregen.damper.regenerative import line_node_flow, node_storage, solve_line_node
from railregen.vehicle.run import simulate
from railregen.vehicle.summary import run_summary

DAMPER_KPIS = {"mean_input_power_W": 0.5, "mean_output_power_W": 0.5, "efficiency": 0.5,
               "rms_velocity_m_s": 0.5, "rms_force_N": 0.5, "peak_force_N": 2.0}
VEHICLE_KPIS = ("carbody_rms_acceleration_z_m_s2", "bogie_rms_acceleration_z_m_s2",
                "wheelset_rms_acceleration_z_m_s2")


def _summary(case, method, **solver):
    sc = scenario_from_dict({**case, "solver": {"method": method, **solver}})
    return run_summary(simulate(sc))


def _deviations(a, b):
    """Largest |relative deviation| [%] of each KPI over the dampers / positions."""
    dev = {}
    for k in DAMPER_KPIS:
        va = np.array([d[k] for d in a["dampers"]])
        vb = np.array([d[k] for d in b["dampers"]])
        ok = np.abs(vb) > 0
        dev[k] = float(np.max(np.abs(100 * (va[ok] / vb[ok] - 1))))
    for k in VEHICLE_KPIS:
        dev[k] = float(np.max(np.abs(100 * (np.atleast_1d(a[k]) / np.atleast_1d(b[k]) - 1))))
    return dev


CASES = {
    "8 PSRDs + 4 secondary HERDs, china-hsr 350 km/h": {
        "primary_damper": "psrd", "secondary_damper": "herd-secondary"},
    "8 HERDs, fra-6 250 km/h": {"primary_damper": "herd", "track": "fra-6", "speed_kmh": 250},
    "bilinear (Maxwell) + 4 secondary HERDs": {
        "primary_damper": "bilinear", "secondary_damper": "herd-secondary"},
}


@pytest.mark.slow
@pytest.mark.parametrize("label", list(CASES))
def test_imex_matches_the_reference_solver(label):
    case = {**CASES[label], "length": 400.0, "run_in": 100.0}
    a = _summary(case, "imex")
    b = _summary(case, "reference", rtol=1e-5)
    assert a["solver"]["method"] == "imex" and b["solver"]["method"] == "tr-bdf2"
    dev = _deviations(a, b)
    for k, tol in DAMPER_KPIS.items():
        assert dev[k] < tol, (k, dev)
    for k in VEHICLE_KPIS:
        assert dev[k] < 1.0, (k, dev)
    # whole-vehicle energy balance (acceptance 3)
    assert abs(a["energy_balance_error"]) < 5e-3
    assert a["solver"]["newton_failures"] == 0


@pytest.mark.slow
def test_ars232_keeps_the_damper_kpis_and_damps_the_wheelset_mode():
    # solver.scheme: ars232, three right-hand sides per step instead of four (docs/model.md
    # §4.1): the damper KPIs within the tolerances, carbody and bogie within 1 %; the
    # wheelsets' RMS acceleration low by the numerical dissipation of RK3's polynomial at the
    # 180 Hz wheelset mode (1.7–2.5 % on 2 000 m, docs/validation.md §5): between 0.5 and 4 %
    case = {"primary_damper": "psrd", "length": 400.0, "run_in": 100.0}
    a = _summary(case, "imex", scheme="ars232")
    b = _summary(case, "reference", rtol=1e-5)
    assert a["solver"]["scheme"] == "ars232"
    dev = _deviations(a, b)
    for k, tol in DAMPER_KPIS.items():
        assert dev[k] < tol, (k, dev)
    for k in VEHICLE_KPIS[:2]:
        assert dev[k] < 1.0, (k, dev)
    ws = 100 * (np.asarray(a[VEHICLE_KPIS[2]]) / np.asarray(b[VEHICLE_KPIS[2]]) - 1)
    assert np.all(ws < -0.5) and np.all(ws > -4.0), ws
    assert abs(a["energy_balance_error"]) < 5e-3
    # three right-hand sides per step (and one to start each chunk)
    assert a["solver"]["rhs_evaluations"] < 3.01 * a["solver"]["steps"]


@pytest.mark.slow
def test_error_falls_with_the_step_and_the_band_factor_does_not_matter():
    # HERDs on german-high at 300 km/h: the case whose error at 0.5 ms is largest (mean
    # output power 0.63 % on 400 m), dominated by the mechanics: third order in the step
    case = {"primary_damper": "herd", "track": "german-high", "speed_kmh": 300,
            "length": 200.0, "run_in": 50.0}
    ref = _summary(case, "reference", rtol=1e-6)
    devs = {h: _deviations(_summary(case, "imex", step=h), ref) for h in (5e-4, 2.5e-4)}
    for k in ("mean_input_power_W", "mean_output_power_W", "wheelset_rms_acceleration_z_m_s2"):
        # halving the step: at least 2.5x smaller (observed ≈ 8x, order 3; 2.5x: order 1.3)
        assert devs[2.5e-4][k] < devs[5e-4][k] / 2.5, (k, devs)
    # κ = 2 … 8 (band 2x wider … 2x narrower) at the default step moves no KPI by more than
    # its tolerance from the default κ = 4
    default = _summary(case, "imex")
    for kappa in (2.0, 8.0):
        dev = _deviations(_summary(case, "imex", stick_band_factor=kappa), default)
        for k, tol in DAMPER_KPIS.items():
            assert dev[k] < tol, (kappa, k, dev)
        for k in VEHICLE_KPIS:
            assert dev[k] < 1.0, (kappa, k, dev)


def test_node_stage_equation_has_one_root_in_volume_form():
    """Where a gas accumulator leaves its empty stop while filling (HERD at 0.17 m/s in
    compression, slow shaft) the stage equation in the accumulator volume has three roots;
    in the node's stored oil W (solver.imex) it has one, which the solve finds."""
    p = to_params(load_damper("herd"))
    v, omega, coef = -0.1742, 59.8, 2.2e-4
    base_v = -1.2304e-08           # the accumulator volume at the step's start (on the stop)
    w0, _, _, _ = node_storage(p, base_v)
    grid = np.linspace(base_v - 1e-5, base_v + 1e-5, 4001)

    def rate_v(s):                  # dV/dt = Q / (dW/dV)
        q, _, _ = line_node_flow(p, s, v, omega)
        return q / node_storage(p, s)[1]

    r_v = np.array([s - base_v - coef * rate_v(s) for s in grid])
    assert np.count_nonzero(np.diff(np.sign(r_v))) >= 2          # several roots in V
    r_w = np.array([node_storage(p, s)[0] - w0 - coef * line_node_flow(p, s, v, omega)[0]
                    for s in grid])
    assert np.all(np.diff(r_w) > 0)                              # monotone in W: one root
    s, _, _, ok = solve_line_node(p, w0, coef, base_v, v, omega)
    assert ok
    k = np.argmax(r_w > 0)
    assert grid[k - 1] <= s <= grid[k]


def test_stick_band_keeps_the_damper_energy_balance_exact():
    """Inside the band the force is interpolated; its extra power is booked as
    ``compressibility_residual`` so that input = losses + output + d(stored)/dt holds."""
    from railregen.damper.kernel import damper_eval

    p = to_params(load_damper("psrd"))
    p[L.STICK_BAND] = 5e-4 * 1.2e-3 / 4.0
    z = np.array([2e-4, 80.0, 1.5])            # accumulator volume, ω, I
    dz, y = np.zeros(3), np.zeros(L.NY)
    damper_eval(p, z, 0.0, 1e-5, dz, y)
    assert y[L.Y_COMPRESSIBILITY_RESIDUAL] != 0.0
    losses = sum(y[L.Y[n]] for n in L.LOSS_NAMES)
    # stored-energy rate: line node p·dV/dt·(1 + C·k)/(1 + C·k) … as regenerative_eval books
    from railregen.damper.kernel import damper_stored_energy
    h = 1e-9
    e1 = damper_stored_energy(p, z + h * dz, 0.0)
    e0 = damper_stored_energy(p, z - h * dz, 0.0)
    d_stored = (e1 - e0) / (2 * h)
    # central difference along dz: rounding ~1e-16·E/1e-9 s, 1e-7 of the largest term; the
    # band's own power here is 2e-2 W, 50x the tolerance
    terms = max(abs(y[L.Y_POWER_IN]), abs(losses), abs(d_stored))
    assert abs(y[L.Y_POWER_IN] - losses - y[L.Y_POWER_OUT] - d_stored) < 1e-6 * terms
    assert abs(y[L.Y_COMPRESSIBILITY_RESIDUAL]) > 20 * 1e-6 * terms


def test_second_process_compiles_nothing(tmp_path):
    """Kernels are cached on disk: after one run, a new process loads every integrator."""
    code = (
        "import json\n"
        "from railregen.config.scenario import scenario_from_dict\n"
        "from railregen.vehicle.run import simulate, INTEGRATORS\n"
        "ds = simulate(scenario_from_dict({'primary_damper': 'psrd', 'length': 40, "
        "'run_in': 10}))\n"
        "st = INTEGRATORS.imex.stats\n"
        "print(json.dumps({'hits': sum(st.cache_hits.values()), "
        "'misses': sum(st.cache_misses.values()), 'method': ds.attrs['solver_method']}))\n")
    for _ in range(2):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             check=True, cwd=tmp_path)
    res = json.loads(out.stdout.strip().splitlines()[-1])
    assert res == {"hits": 1, "misses": 0, "method": "imex"}, res


@pytest.mark.slow
def test_imex_matches_the_reference_solver_in_the_3d_model():
    """The 3-D model with 8 PSRDs (Kalker's linear creep law, straight, china-hsr): the same
    tolerances on the 12 vertical dampers and the vertical accelerations. At the default step
    this 200 m case is at 0.44 % on the mean output power (docs/validation.md §5: Kalker on
    300 m, FASTSIM on 150 m, both within tolerance); the test takes half the step, where the
    error is several times smaller, so that it does not sit on the tolerance on another CPU."""
    case = {"model": "full", "primary_damper": "psrd", "creep_law": "kalker-linear",
            "length": 200.0, "run_in": 100.0}
    a = _summary(case, "imex", step=2e-4)
    b = _summary(case, "reference", rtol=1e-5)
    assert a["solver"]["method"] == "imex"
    va = {**a, "dampers": a["dampers"][:12]}
    vb = {**b, "dampers": b["dampers"][:12]}
    dev = _deviations(va, vb)
    for k, tol in DAMPER_KPIS.items():
        assert dev[k] < tol, (k, dev)
    for k in VEHICLE_KPIS:
        assert dev[k] < 1.0, (k, dev)
