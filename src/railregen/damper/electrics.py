"""Hydraulic motor and DC permanent-magnet generator laws (pure functions, SI units)."""

import math

from numba import njit

from railregen.damper.elementary import tanh

# 1/(2π), a product on the hot path where a division would cost several multiplications
_INV_TWO_PI = 0.5 / math.pi


@njit(cache=True)
def motor_ideal_flow(omega, displacement):
    """Displacement flow of the hydraulic motor ``D_M·ω/2π`` [m³/s] (seed 002 eq. 6 with η_V = 1).

    ``displacement`` is ``D_M`` in m³ per revolution. Seed 002 Table 2 and seed 001 Table 2 print
    30 (PD) and 18 (SD) "m³/rev": that is evidently cm³/rev (a 30 m³/rev motor would be the size
    of a house); the presets hold 30e-6 and 18e-6 m³/rev.
    """
    return displacement * omega * _INV_TWO_PI


@njit(cache=True)
def motor_leakage_flow(ideal_flow, pressure, volumetric_efficiency, pressure_scale):
    """Leakage flow of the motor for a constant volumetric efficiency (seed 002 eq. 6) [m³/s].

    Seed 002 eq. 6 ``ω = 2π·Q_M·η_V/D_M`` means the motor passes ``Q_M = Q_ideal/η_V``: the leakage
    is ``(1/η_V − 1)·|Q_ideal|``. Leakage physically flows from high to low pressure, so its sign
    follows the motor pressure (smoothed over ``pressure_scale``); this keeps the loss
    ``P·Q_leak`` non-negative when the shaft over-runs.
    """
    leak_fraction = 1.0 / volumetric_efficiency - 1.0
    return leak_fraction * abs(ideal_flow) * tanh(pressure / pressure_scale)


@njit(cache=True)
def motor_torque(ideal_torque, omega, mechanical_efficiency):
    """Output torque of the hydraulic motor (seed 002 eq. 5, seed 001 ``T_m = V_d·P_m·η_m/2π``).

    ``ideal_torque = D_M·ΔP/2π``. In motoring (``T_i·ω ≥ 0``) the shaft receives ``η_M·T_i``; when
    the shaft drives the motor as a pump (over-running after a flow reversal) it must supply
    ``T_i/η_M``. Both branches lose ``|T_i·ω|·(1 − η_M)``-type power, never create it.
    """
    if ideal_torque * omega >= 0.0:
        return mechanical_efficiency * ideal_torque
    return ideal_torque / mechanical_efficiency


@njit(cache=True)
def friction_torque(omega, coulomb_torque, omega_scale, viscous):
    """Shaft friction ``T_rf·tanh(ω/ω_s) + b·ω`` [N·m].

    Seed 001 writes the motor pressure loss ``P_hm = f_hm·q_hm + T_rf·ω_m``; the second term is a
    power, not a pressure (dimensional error in the seed). Its physical content is a friction torque
    ``T_rf`` on the motor–generator shaft (seed 001 also adds ``T_rf`` to the generator torque
    ``T_g = K_T·I + T_rf``). railregen applies it once, as a shaft torque, which is equivalent to a
    pressure loss ``2π·T_rf/V_d``.
    """
    return coulomb_torque * tanh(omega / omega_scale) + viscous * omega


@njit(cache=True)
def generator_current_rate(current, omega, k_emf, inductance, r_internal, r_load):
    """``dI/dt`` from Kirchhoff's voltage law ``K_E·ω = L_G·dI/dt + I·(R_in + R_B)``.

    Seed 002 eq. 7.

    Seed 001 prints ``I = K_E·ω_g/(R_in + R_ex + L_G·dt)``, a garbled form of the same law.
    """
    return (k_emf * omega - current * (r_internal + r_load)) / inductance
