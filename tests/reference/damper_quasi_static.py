"""Independent quasi-static hand calculation of the regenerative damper (no ODE, no solver).

At a given piston velocity the delivered flow is ``A_i·|v|``; the motor-inlet pressure follows
from the shaft torque balance at steady speed (seed 002 eqs 5–8), and the chamber pressures add the
check-valve (``P_crack + (Q/C)²``) and laminar-line (Hagen–Poiseuille) drops of the delivering
and the sucking chamber. Written from the seed equations directly, sharing no code with railregen.
"""

import math

import numpy as np


def hand_force_and_power(d: dict, v: np.ndarray):
    """Force (tension +) [N] and electrical output power [W] at velocities ``v`` [m/s].

    ``d`` is the damper mapping (``model_dump()`` of a preset). Accumulator, inertia and
    inductance are ignored (quasi-static), which is valid when the line pressure stays below the
    accumulator preload and the motion is slow compared with L/R and J/b.
    """
    cyl, ln, cv, mot, gen, fl = (d["cylinder"], d["lines"], d["check_valves"], d["motor"],
                                 d["generator"], d["fluid"])
    a_a, a_b = cyl["piston_area"], cyl["rod_side_area"]
    r_line = (128 * fl["viscosity"] * ln["length"] / (math.pi * ln["diameter"] ** 4)
              if ln["length"] > 0 else 0.0)
    r_el = gen["internal_resistance"] + gen["load_resistance"]
    disp = mot["displacement"]

    def valve_drop(q):
        return np.where(q > 0, cv["cracking_pressure"] + (q / cv["flow_coefficient"]) ** 2, 0.0)

    v = np.asarray(v, float)
    extension = v > 0
    q_del = np.where(extension, a_b, a_a) * np.abs(v)      # delivering chamber
    q_suc = np.where(extension, a_a, a_b) * np.abs(v)      # sucking chamber
    q_ideal = mot["volumetric_efficiency"] * q_del          # seed 002 eq. 6
    omega = 2 * math.pi * q_ideal / disp
    current = gen["emf_constant"] * omega / r_el             # eq. 7, steady
    torque = gen["torque_constant"] * current + mot["friction_torque"] * np.tanh(
        omega / mot["friction_speed"])
    p_line = mot["flow_resistance"] * q_ideal + 2 * math.pi * torque / (
        mot["mechanical_efficiency"] * disp)                 # eq. 5 solved for P_M
    p_hi = p_line + valve_drop(q_del) + r_line * q_del
    p_lo = -(valve_drop(q_suc) + r_line * q_suc)
    force_ext = p_hi * a_b - p_lo * a_a                      # B pressurised, A sucks
    force_comp = -(p_hi * a_a - p_lo * a_b)                  # A pressurised, B sucks
    force = np.where(extension, force_ext, force_comp)
    force = force + cyl["seal_friction"] * np.tanh(v / cyl["seal_friction_velocity"])
    power_out = current**2 * gen["load_resistance"]
    return force, power_out
