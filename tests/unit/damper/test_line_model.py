"""Quasi-steady high-pressure line node: accumulator slope, state layout, kernel consistency."""

import numpy as np
import pytest
from scipy.optimize import brentq

from railregen.config.damper import load_damper, to_params
from railregen.damper import layout as L
from railregen.damper.hydraulics import (
    gas_accumulator_state,
    gas_accumulator_stiffness,
    regularised_sqrt,
    spring_accumulator_state,
    spring_accumulator_stiffness,
)
from railregen.damper.kernel import (
    damper_eval,
    damper_stored_energy,
    initial_state,
    n_states,
    state_names,
    state_scales,
)

GAS = (5e-4, 2e6, 1.4, 101325.0, 4e14)      # capacity, preload, k, p_atm, stop (HERD PD)
SPRING = (5e-4, 1e5, 2.964e-11, 2e13)        # capacity, preload, C_s, stop (PSRD)


@pytest.mark.parametrize("volume", [-1e-7, -1e-8, -5e-9, -1e-9, 0.0, 1e-9, 5e-9, 1e-8, 1e-6,
                                    1e-4, 4.9e-4, 5.05e-4])
def test_accumulator_stiffness_is_the_slope_of_its_pressure(volume):
    # across the empty-stop blend, the working law and (spring) the full stop
    h = max(abs(volume), 1e-12) * 1e-6
    for state, stiff, par in ((spring_accumulator_state, spring_accumulator_stiffness, SPRING),
                              (gas_accumulator_state, gas_accumulator_stiffness, GAS)):
        if state is gas_accumulator_state and volume > 4.9e-4:
            continue  # gas volume clamped near full: no slope to compare
        fd = (state(volume + h, *par)[0] - state(volume - h, *par)[0]) / (2 * h)
        assert stiff(volume, *par) == pytest.approx(fd, rel=1e-6)


def _compliant(p):
    q = p.copy()
    q[L.LINE_MODEL] = L.LINE_COMPLIANT
    return q


@pytest.mark.parametrize(("name", "compressible", "names"), [
    ("psrd", False, ("v_accumulator", "omega", "current")),
    ("herd", True, ("v_accumulator", "omega", "current", "p_cap_state", "p_rod_state")),
    ("herd-secondary", False, ("p_line", "v_accumulator", "omega", "current")),
])
def test_line_pressure_is_a_state_only_without_accumulator(name, compressible, names):
    d = load_damper(name).model_dump()
    d["cylinder"]["compressible"] = compressible
    p = to_params(type(load_damper(name)).model_validate(d))
    assert state_names(p) == names
    assert n_states(p) == len(names) == state_scales(p).size == initial_state(p, 0.0).size
    full = state_names(_compliant(p))
    assert full[0] == "p_line" and full[1:] == tuple(n for n in names if n != "p_line")


@pytest.mark.parametrize("name", ["psrd", "herd"])
def test_quasi_steady_node_is_the_compliant_line_on_its_slow_manifold(name):
    # the compliant line relaxed onto its slow manifold (port drop from the quasi-steady flow)
    # gives the same force, and both formulations store the same energy up to the port drop
    p = to_params(load_damper(name))
    pc = _compliant(p)
    x, v = 0.004, 0.05
    zq = initial_state(p, x)
    zq[0] = zq[0] + 2e-6 * (1.0 if name == "psrd" else 1e-3)  # accumulator volume in use
    zq[1], zq[2] = 60.0, 1.2
    dzq = np.empty(zq.size)
    yq = np.empty(L.NY)
    damper_eval(p, zq, x, v, dzq, yq)
    p_acc = yq[L.Y["p_accumulator"]]
    q_acc = yq[L.Y["q_accumulator"]]
    # compliant state with the line at the accumulator pressure plus the port drop of q_acc
    drop = brentq(lambda dp: p[L.ACC_PORT] * regularised_sqrt(dp, p[L.ACC_PTRANS]) - q_acc,
                  -1e5, 1e5, xtol=1e-14)
    zc = np.concatenate([[p_acc + drop], zq])
    dzc = np.empty(zc.size)
    yc = np.empty(L.NY)
    damper_eval(pc, zc, x, v, dzc, yc)
    assert abs(drop) < 1e2  # the port is a near short circuit: ~10 Pa at these flows
    assert yc[L.Y["force"]] == pytest.approx(yq[L.Y["force"]], rel=1e-4)
    assert dzc[1:] == pytest.approx(dzq, rel=1e-3, abs=1e-12)
    # the compliant line sits on its slow manifold: its own rate is the line compressibility
    # share of the node's pressure rate
    c_line = p[L.V_LINE] / p[L.BULK_LINE]
    assert dzc[0] * c_line == pytest.approx(yq[L.Y["q_delivered"]] - yq[L.Y["q_motor"]] - q_acc,
                                            rel=1e-2, abs=1e-12)
    e_q = damper_stored_energy(p, zq, x)
    e_c = damper_stored_energy(pc, zc, x)
    assert e_q == pytest.approx(e_c, rel=1e-3)
