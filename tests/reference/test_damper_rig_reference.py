"""Acceptance checks of the regenerative damper on the rig (issue 2), against outside values.

Outside values: seed 002 eqs 8, 10, 12 (with the piston area squared) and the efficiency
η_V·η_M·R_B/(R_B + R_in); an independent quasi-static hand calculation; energy conservation; the
scipy Radau reference; step-halving convergence; the seed 001 test-rig figures.
"""

import math

import numpy as np
import pytest
from damper_quasi_static import hand_force_and_power

from railregen.config.damper import damper_from_dict, load_damper
from railregen.config.rig import rig_config_from_dict
from railregen.rig import rig_summary, simulate_rig


def _rig(damper, frequency=1.0, amplitude=0.02, cycles=3, transient=1, **solver):
    return rig_config_from_dict({
        "damper": damper if isinstance(damper, dict) else damper.model_dump(),
        "excitation": {"kind": "sine", "frequency": frequency, "amplitude": amplitude,
                       "cycles": cycles},
        "transient": transient, "solver": solver})


def _window(ds):
    k0 = int(np.searchsorted(ds.time.values, ds.attrs["evaluation_start_s"] - 1e-12))
    return slice(k0, None)


def _ideal_herd():
    """HERD PD with inertia, inductance, accumulator and all losses but η_V, η_M switched off."""
    d = load_damper("herd").model_dump()
    d["generator"].update(shaft_inertia=0.0, inductance=0.0)
    d["accumulator"]["kind"] = "none"
    d["check_valves"].update(flow_coefficient=1.0, cracking_pressure=0.0)
    d["lines"]["length"] = 0.0
    return d


def test_quasi_static_limit_equals_seed002_eqs_8_10_12():
    d = _ideal_herd()
    ds = simulate_rig(_rig(d))
    w = _window(ds)
    v = ds.velocity.values[w]
    m, g, c = d["motor"], d["generator"], d["cylinder"]
    area = np.where(v < 0, c["piston_area"], c["rod_side_area"])
    r = g["internal_resistance"] + g["load_resistance"]
    k = 4 * math.pi**2 / (m["displacement"] ** 2 * r)
    # eq. 12 with A^2 (the printed eq. 12 has A to the first power: dimensionally a pressure)
    f12 = k * m["volumetric_efficiency"] * g["torque_constant"] * g["emf_constant"] * area**2 \
        * v / m["mechanical_efficiency"]
    # eq. 10
    p10 = k * g["emf_constant"] ** 2 * m["volumetric_efficiency"] ** 2 * area**2 * v**2 \
        * g["load_resistance"] / r
    force = ds.force.values[w]
    assert np.max(np.abs(force)) == pytest.approx(np.max(np.abs(f12)), rel=0.01)
    assert np.sqrt(np.mean((force - f12) ** 2)) < 0.01 * np.sqrt(np.mean(f12**2))
    s = rig_summary(ds)
    assert s["mean_output_power_W"] == pytest.approx(np.mean(p10), rel=0.01)
    # eq. 11 integrated over the cycle: eta = eta_V eta_M R_B / (R_B + R_in) = 45.125 %
    assert s["efficiency"] == pytest.approx(0.95 * 0.95 * 20 / 40, rel=0.01)
    # eq. 8: motor pressure at peak flow
    q_peak = c["piston_area"] * np.max(np.abs(v))
    p8 = k * m["volumetric_efficiency"] * g["torque_constant"] * g["emf_constant"] * q_peak \
        / m["mechanical_efficiency"]
    assert np.max(ds.p_line.values[w]) == pytest.approx(p8, rel=0.01)


def test_slow_sine_matches_quasi_static_hand_calculation():
    d = load_damper("herd").model_dump()
    ds = simulate_rig(_rig(d, frequency=0.3, amplitude=0.0667, cycles=3, transient=1))
    s = rig_summary(ds)
    w = _window(ds)
    f_hand, p_hand = hand_force_and_power(d, ds.velocity.values[w])
    assert s["peak_force_N"] == pytest.approx(np.max(np.abs(f_hand)), rel=0.03)
    assert s["mean_output_power_W"] == pytest.approx(np.mean(p_hand), rel=0.03)
    e_in_hand = np.mean(f_hand * ds.velocity.values[w])
    assert s["mean_input_power_W"] == pytest.approx(e_in_hand, rel=0.03)
    assert 0.35 < s["efficiency"] < 0.95 * 0.95 * 0.5
    # the accumulator stays below its 20 bar preload here, so it does not act
    assert s["peak_line_pressure_Pa"] < 2e6


@pytest.mark.parametrize(
    ("name", "frequency", "amplitude", "load", "compressible"),
    [
        ("herd", 1.0, 0.02, 20.0, False),
        ("herd", 4.0, 0.01, 5.0, False),
        ("herd", 1.0, 0.05, 60.0, False),
        ("herd-secondary", 2.0, 0.01, 10.0, False),
        ("psrd", 1.0, 0.02, 20.0, False),
        ("psrd", 1.0, 0.02, 20.0, True),
        ("herd", 2.0, 0.02, 20.0, True),
        ("bilinear", 3.0, 0.02, None, False),
    ],
)
def test_energy_balance_closes(name, frequency, amplitude, load, compressible):
    d = load_damper(name).model_dump()
    if load is not None:
        d["generator"]["load_resistance"] = load
    if compressible:
        d["cylinder"]["compressible"] = True
    s = rig_summary(simulate_rig(_rig(d, frequency, amplitude, cycles=3)))
    assert abs(s["energy_balance_error"]) < 0.01
    assert s["mean_input_power_W"] > 0


def test_fast_integrator_agrees_with_scipy_radau():
    d = load_damper("herd")
    fast = rig_summary(simulate_rig(_rig(d, cycles=2, transient=1)))
    ref = rig_summary(simulate_rig(_rig(d, cycles=2, transient=1, method="reference",
                                        rtol=1e-7)))
    assert fast["mean_output_power_W"] == pytest.approx(ref["mean_output_power_W"], rel=5e-3)
    assert fast["mean_input_power_W"] == pytest.approx(ref["mean_input_power_W"], rel=5e-3)
    assert fast["peak_force_N"] == pytest.approx(ref["peak_force_N"], rel=5e-3)


def test_step_halving_converges_at_second_order():
    # fixed steps of 1/8, 1/16, 1/32 of the 4 ms output interval against a tight adaptive run;
    # error measure: RMS force error over the whole run (start-up transient included)
    d = load_damper("herd")
    ref = simulate_rig(_rig(d, cycles=2, transient=1, rtol=1e-8, sample_rate=250.0))
    errors = []
    for sub in (8, 16, 32):
        ds = simulate_rig(_rig(d, cycles=2, transient=1, substeps=sub, sample_rate=250.0))
        diff = ds.force.values - ref.force.values
        errors.append(np.sqrt(np.mean(diff**2) / np.mean(ref.force.values**2)))
    assert errors[2] < errors[1] < errors[0]
    assert errors[0] / errors[2] > 8.0  # 16 for an exactly second-order method
    assert errors[2] < 5e-3


def test_seed001_rig_case_cannot_reach_the_published_force_with_table2_values():
    # seed 001 §4: 1 Hz, 20 mm, 20 + 20 ohm, 0.5 L accumulator -> 12.5 kN, ~230 W reported
    d = load_damper("psrd")
    s = rig_summary(simulate_rig(_rig(d, cycles=4, transient=2)))
    v_peak = 2 * math.pi * 1.0 * 0.02
    c = d.model_dump()
    f_hand, p_hand = hand_force_and_power(c, np.array([-v_peak, v_peak]))
    # with the seed's own Table 2 values the force is set by eq. 12 plus losses (~4 kN), not
    # 12.5 kN; the accumulator compliance and friction keep it near the hand estimate
    assert 0.8 * np.max(np.abs(f_hand)) < s["peak_force_N"] < 1.25 * np.max(np.abs(f_hand))
    assert s["peak_force_N"] < 0.5 * 12.5e3
    assert s["mean_output_power_W"] < 0.5 * 230.0


def test_compressible_option_converges_to_incompressible():
    d = load_damper("herd").model_dump()
    base = rig_summary(simulate_rig(_rig(d, cycles=2)))
    d["cylinder"]["compressible"] = True
    d["cylinder"]["bulk_modulus"] = 1.0e10
    stiff = rig_summary(simulate_rig(_rig(d, cycles=2)))
    assert stiff["mean_output_power_W"] == pytest.approx(base["mean_output_power_W"], rel=0.01)
    assert stiff["peak_force_N"] == pytest.approx(base["peak_force_N"], rel=0.01)


def test_stroke_limit_rejected_before_run():
    from railregen.errors import RailregenInputError

    with pytest.raises(RailregenInputError, match="half the stroke"):
        simulate_rig(_rig(damper_from_dict(load_damper("herd").model_dump()), amplitude=0.08))


# scipy's finite-difference Jacobian overflows its step factor on the 1e9/s port mode of the
# compliant line (harmless: it falls back to a smaller step)
@pytest.mark.filterwarnings("ignore:overflow encountered in multiply:RuntimeWarning")
@pytest.mark.parametrize("name", ["psrd", "herd"])
def test_quasi_steady_line_equals_compliant_line(name, monkeypatch):
    # the line compliance behind the accumulator port relaxes in ~1 ns (C_line/g_port): the
    # quasi-steady node (default with an accumulator) against the compliant line, both by scipy
    # Radau at rtol 1e-7, at 8 Hz where the HERD's empty accumulator leaves the line compliance
    # in charge (the shaft-line oscillation rides on every stroke)
    import railregen.rig as rig_module
    from railregen.config.damper import to_params
    from railregen.damper import layout as L

    cfg = _rig(load_damper(name), frequency=8.0, amplitude=0.002, cycles=2, method="reference",
               rtol=1e-7)
    quasi = rig_summary(simulate_rig(cfg))

    def compliant(damper):
        p = to_params(damper)
        p[L.LINE_MODEL] = L.LINE_COMPLIANT
        return p

    monkeypatch.setattr(rig_module, "to_params", compliant)
    ds = simulate_rig(cfg)
    assert "state_p_line" in ds
    full = rig_summary(ds)
    for key in ("mean_output_power_W", "mean_input_power_W", "peak_force_N"):
        assert quasi[key] == pytest.approx(full[key], rel=1e-5), key
    assert abs(quasi["energy_balance_error"]) < 1e-6
    assert abs(full["energy_balance_error"]) < 1e-5
