"""scipy reference integration of the same compiled system (the test and benchmark baseline)."""

import numpy as np
from scipy.integrate import solve_ivp


def integrate_reference(sys_eval, args, z0, t_out, ny, power_first, power_last, rtol, atol,
                        method="Radau", max_step=np.inf):
    """Integrate with :func:`scipy.integrate.solve_ivp`; same return layout as the fast path.

    The power channels are appended to the state as quadrature states, so the energies are
    integrated by the reference method itself.
    """
    n = z0.size
    npow = power_last - power_first + 1
    dz = np.empty(n)
    y = np.empty(ny)
    counter = [0]

    def rhs(t, za):
        sys_eval(t, za[:n], args, dz, y)
        counter[0] += 1
        return np.concatenate([dz, y[power_first:power_last + 1]])

    za0 = np.concatenate([z0, np.zeros(npow)])
    atol_a = np.concatenate([atol, np.full(npow, 1e-6)])
    sol = solve_ivp(rhs, (t_out[0], t_out[-1]), za0, method=method, t_eval=t_out, rtol=rtol,
                    atol=atol_a, max_step=max_step)
    if not sol.success:
        raise RuntimeError(f"reference solver failed: {sol.message}")
    Z = sol.y[:n].T.copy()
    E = sol.y[n:].T.copy()
    Y = np.empty((t_out.size, ny))
    for k, t in enumerate(t_out):
        sys_eval(t, Z[k], args, dz, y)
        Y[k] = y
    stats = np.array([sol.t.size, 0, counter[0], sol.njev, 0], dtype=np.int64)
    return Z, Y, E, stats
