"""Method ``"scipy"``: scipy's adaptive DOP853 with tight tolerances, an independent cross-check.

All designs are integrated together as one system of 2N equations (their
equations do not couple, so the step control simply follows the fastest
design). Linear and cubic suspensions alike; any input. Where the input jumps
(`Problem.jumps`, as for the exact square wave) the integration restarts at
each jump instead of stepping across it.

References
----------
.. [1] Hairer, E., Norsett, S. P. & Wanner, G. (1993). Solving Ordinary
   Differential Equations I, 2nd ed., Sec. II.10 (DOP853). Springer.
   doi:10.1007/978-3-540-78862-1
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

RTOL = 1e-10
ATOL = 1e-12


def solve(problem, t, u0, v0, keep, rtol=RTOL, atol=ATOL):
    """Integrate `problem` to the times `t`; (u, v) of shape ``problem.shape + t.shape``."""
    shape = problem.shape
    m, c, k, k3, c3 = (x.ravel() for x in problem.coefficients)
    # the input as a force on each pack: m / scale is exactly 1 for an applied force
    to_force = m / np.broadcast_to(np.asarray(problem.scale, float), shape).ravel()
    size = m.size
    inv_m = 1.0 / m

    def rhs(time, y):
        u, v = y[:size], y[size:]
        f = float(problem.input(np.array([time]))[0])
        return np.concatenate((v, (f * to_force - c * v - k * u - c3 * v**3 - k3 * u**3) * inv_m))

    cuts = np.asarray(problem.jumps(t[0], t[-1]) if problem.jumps is not None else [], float)
    edges = np.concatenate(([t[0]], cuts, [t[-1]]))

    U = np.empty((size, t.size))
    V = np.empty((size, t.size))
    y = np.concatenate((np.broadcast_to(u0, shape).ravel(), np.broadcast_to(v0, shape).ravel())).astype(float)
    U[:, 0], V[:, 0] = y[:size], y[size:]
    for a, b in zip(edges[:-1], edges[1:]):
        inside = (t > a) & (t <= b)
        # the end of the piece is always evaluated: it is where the next piece starts
        t_eval = t[inside] if inside.any() and t[inside][-1] == b else np.append(t[inside], b)
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", t_eval=t_eval, rtol=rtol, atol=atol)
        if sol.status != 0:
            raise RuntimeError(f"solve_ivp failed on [{a}, {b}]: {sol.message}")
        n_in = int(inside.sum())
        U[:, inside] = sol.y[:size, :n_in]
        V[:, inside] = sol.y[size:, :n_in]
        y = sol.y[:, -1]
    return U.reshape(shape + t.shape), V.reshape(shape + t.shape)
