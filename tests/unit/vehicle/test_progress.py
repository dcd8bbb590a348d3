"""Chunked integration: progress reports, and restart invariance of the results."""

import numpy as np
import pytest

import railregen.vehicle.run as run
import railregen.vehicle.solve as solve
from railregen.config.scenario import scenario_from_dict
from railregen.vehicle.summary import run_summary


def test_progress_is_reported_and_chunks_do_not_change_results(monkeypatch):
    sc = scenario_from_dict({"primary_damper": "linear", "length": 60, "run_in": 40})
    monkeypatch.setattr(solve, "CHUNK_S", 1e9)
    whole = run.simulate(sc)
    calls = []
    monkeypatch.setattr(solve, "CHUNK_S", 0.2)
    parts = run.simulate(sc, progress=lambda done, total: calls.append((done, total)))
    total = whole["time"].values[-1]
    assert len(calls) == int(np.ceil(total / 0.2 - 1e-9))
    assert [c[0] for c in calls] == sorted(c[0] for c in calls)
    assert calls[-1] == (pytest.approx(total), pytest.approx(total))
    # a restart from the exact final state of a chunk perturbs the solution at the level of the
    # integration tolerance (rtol 1e-4) only
    a, b = run_summary(whole), run_summary(parts)
    assert b["dampers"][0]["mean_input_power_W"] == pytest.approx(
        a["dampers"][0]["mean_input_power_W"], rel=1e-3)
    assert b["carbody_rms_acceleration_z_m_s2"] == pytest.approx(
        a["carbody_rms_acceleration_z_m_s2"], rel=1e-3)
    assert abs(b["energy_balance_error"]) < 0.01
    np.testing.assert_array_equal(whole["time"].values, parts["time"].values)


def test_imex_chunks_do_not_change_the_solution(monkeypatch):
    """The IMEX integrator's fixed steps land on every output time, and a chunk restarts from
    the last one's state with the same step: chunking changes the solution by rounding only
    (an adaptive method's restart moves it by its tolerance, 1e-4 above)."""
    sc = scenario_from_dict({"primary_damper": "psrd", "secondary_damper": "herd-secondary",
                             "length": 40, "run_in": 20})
    monkeypatch.setattr(solve, "CHUNK_S", 1e9)
    whole = run.simulate(sc)
    monkeypatch.setattr(solve, "CHUNK_S", 0.3)
    phases = []
    parts = run.simulate(sc, status=phases.append)
    assert whole.attrs["solver_method"] == "imex" and phases[-1] == "integrating"
    assert phases[0].startswith("compiling")
    for name in ("q", "damper_force", "damper_p_line", "damper_energy_power_out"):
        a, b = whole[name].values, parts[name].values
        np.testing.assert_allclose(b, a, rtol=1e-9, atol=1e-9 * np.max(np.abs(a)))
