"""Conventional hydraulic dampers: linear and bilinear viscous, optionally in series with a joint
stiffness (Maxwell model as in EN 13802 for railway dampers).
"""

from numba import njit

from railregen.damper import layout as L


@njit(cache=True)
def bilinear_force(v, c_low, c_high, v_knee):
    """Force of a bilinear viscous damper [N] (tension positive, ``v`` extension rate [m/s]).

    ``F = c_low·v`` for ``|v| ≤ v_knee`` and ``F = sign(v)·(c_low·v_knee + c_high·(|v| − v_knee))``
    above: the CRH380A primary vertical damper has 19.6 kN·s/m up to 0.1 m/s, then 14.7 kN·s/m
    (reference.md §7a). ``c_low = c_high`` is the linear damper of seed 001 Table 4.
    """
    a = abs(v)
    if a <= v_knee:
        return c_low * v
    f = c_low * v_knee + c_high * (a - v_knee)
    return f if v > 0.0 else -f


@njit(cache=True)
def bilinear_velocity(force, c_low, c_high, v_knee):
    """Inverse of :func:`bilinear_force`: damper-element velocity carrying ``force`` [m/s]."""
    f_knee = c_low * v_knee
    a = abs(force)
    if a <= f_knee:
        return force / c_low
    vel = v_knee + (a - f_knee) / c_high
    return vel if force > 0.0 else -vel


@njit(cache=True)
def conventional_eval(p, z, x, v, dz, y):
    """Force and power of a conventional damper; Maxwell element if ``k_series > 0``.

    Maxwell model (EN 13802 representation of a damper with its rubber joints): the spring
    ``k_s`` and the viscous element in series carry the same force,
    ``F = k_s·(x − x_d) = F_c(dx_d/dt)``, so the element displacement ``x_d`` is a state with
    ``dx_d/dt = F_c⁻¹(k_s·(x − x_d))``. Dissipation is ``F·dx_d/dt``; the spring stores
    ``k_s·(x − x_d)²/2``.
    """
    for i in range(y.shape[0]):
        y[i] = 0.0
    c_low = p[L.C_LOW]
    c_high = p[L.C_HIGH]
    v_knee = p[L.V_KNEE]
    k_s = p[L.K_SERIES]
    if k_s > 0.0:
        force = k_s * (x - z[0])
        v_d = bilinear_velocity(force, c_low, c_high, v_knee)
        dz[0] = v_d
    else:
        force = bilinear_force(v, c_low, c_high, v_knee)
        v_d = v
    y[L.Y_FORCE] = force
    y[L.Y_POWER_IN] = force * v
    y[L.Y_LOSS_CONVENTIONAL] = force * v_d


@njit(cache=True)
def conventional_stored_energy(p, z, x):
    """Energy in the series joint stiffness [J]."""
    if p[L.K_SERIES] > 0.0:
        return 0.5 * p[L.K_SERIES] * (x - z[0]) ** 2
    return 0.0
