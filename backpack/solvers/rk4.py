"""Method ``"rk4"``: classical fixed-step fourth-order Runge-Kutta, vectorised over design grids.

Linear designs are advanced by RK4's exact step map (below); cubic designs
(`CubicSuspension`) stage by stage (`solve_stages`). Either way the step is
first checked against RK4's stability limit, and for the cubic model again
against the stiffest linearisation reached.

For the linear time-invariant system z' = A z + b F(t), z = (u, v), one RK4
step is exactly

    z_{n+1} = P z_n + g0 f(t_n) + gh f(t_n + h/2) + g1 f(t_n + h),

with P = I + hA + (hA)^2/2 + (hA)^3/6 + (hA)^4/24 (RK4's stability polynomial
of hA) and

    g0 = h/6 (I + hA + (hA)^2/2 + (hA)^3/4) b,
    gh = h/6 (4 I + 2 hA + (hA)^2/2) b,
    g1 = h/6 b,

obtained by expanding the four stages; b = (0, 1 / scale) is the input's
column (`backpack.solvers.problem`: scale = m for a force, -1 for a trunk). The integrator builds P and the g's
once per design and then advances every design with a handful of array
operations per step; the result is the classical RK4 recursion to rounding
(the tests compare it with a stage-by-stage implementation). Any force that
depends on time alone is sampled once, at the steps and half steps, and its
contribution to a block of steps is one small matrix product (see `solve`).
"""
from __future__ import annotations

import numpy as np

from .. import _validation as check
from .. import closed_form

#: |R(z)| = 1 on the negative real axis at z = -2.7853, R being RK4's
#: stability polynomial; in other directions the boundary lies between 2.62
#: and 2.83, so `check_stability` tests R itself rather than a radius.
REAL_AXIS_LIMIT = 2.785293563405282


def amplification(z):
    """RK4's stability polynomial R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24."""
    return 1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6.0 + z / 24.0)))


def stability_radius(direction):
    """Largest rho with |R(rho e^{i theta})| <= 1 for all smaller rho, along unit `direction` e^{i theta}.

    Vectorised: a coarse scan finds the first unstable radius, bisection
    refines it to about 1e-12.
    """
    d = np.asarray(direction, complex).ravel()
    rho = np.linspace(0.0, 3.2, 321)[1:]
    unstable = np.abs(amplification(rho[None, :] * d[:, None])) > 1.0 + 1e-13
    first = np.where(unstable.any(axis=1), unstable.argmax(axis=1), rho.size)
    hi = np.where(first < rho.size, rho[np.minimum(first, rho.size - 1)], np.inf)
    lo = np.where(first > 0, rho[np.maximum(first - 1, 0)], 0.0)
    finite = np.isfinite(hi)
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        bad = np.abs(amplification(np.where(finite, mid, 0.0) * d)) > 1.0 + 1e-13
        hi = np.where(finite & bad, mid, hi)
        lo = np.where(finite & ~bad, mid, lo)
    return lo.reshape(np.shape(direction))


def _eigenvalues(system):
    # a design (anything with `eigenvalues`) or the eigenvalues themselves
    return np.asarray(getattr(system, "eigenvalues", system), complex).ravel()


def max_stable_step(system) -> float:
    """Largest RK4 step that is stable for every design of the grid.

    Parameters
    ----------
    system : Suspension or array_like of complex
        A design grid, or the eigenvalues of the system matrices.
    """
    lam = _eigenvalues(system)
    lam = lam[np.abs(lam) > 0]
    return float(np.min(stability_radius(lam / np.abs(lam)) / np.abs(lam)))


def check_stability(system, h):
    """Raise `ValueError` if a step `h` makes RK4 unstable for any design of the grid.

    `system` is a design grid or the eigenvalues of its system matrices.

    The test is exact for the linear system: every eigenvalue lambda of the
    system matrix must satisfy |R(h lambda)| <= 1, and h |lambda| must not pass
    the first crossing of the stability boundary along its ray.
    """
    lam = _eigenvalues(system)
    z = h * lam
    ok = (np.abs(amplification(z)) <= 1.0 + 1e-13) & (np.abs(z) <= REAL_AXIS_LIMIT)
    if np.all(ok):
        return
    # only near the limit (or beyond) is the exact ray radius needed
    near = np.abs(z) > 2.6
    ok[near] = np.abs(z[near]) <= stability_radius(lam[near] / np.abs(lam[near]))
    if np.all(ok):
        return
    h_max = max_stable_step(lam)
    worst = int(np.argmax(np.abs(lam)))
    raise ValueError(
        f"step `h` = {float(h)!r} is beyond RK4's stability limit for the stiffest design "
        f"(eigenvalue {lam[worst]:.4g}, |lambda| h = {abs(lam[worst]) * h:.3g}); "
        f"the largest stable step for this grid is {h_max:.6g}"
    )


def step_coefficients(m, c, k, scale, h):
    """P (2x2) and the input vectors g0, gh, g1 of one RK4 step, per design.

    Parameters
    ----------
    m, c, k, scale : ndarray
        Broadcastable coefficients and the input's scale (m for a force).
    h : float
        The step.

    Returns
    -------
    dict
        Arrays of the broadcast shape: ``P00, P01, P10, P11, g0u, g0v, ghu,
        ghv, g1v`` (g1u is 0).
    """
    m, c, k, scale = (np.asarray(x, float) for x in (m, c, k, scale))
    # hA = [[0, h], [-h k/m, -h c/m]]
    a10, a11 = -h * k / m, -h * c / m
    a01 = h
    # powers of the 2x2 matrix hA, entrywise
    def mul(x, y):
        return (x[0] * y[0] + x[1] * y[2], x[0] * y[1] + x[1] * y[3],
                x[2] * y[0] + x[3] * y[2], x[2] * y[1] + x[3] * y[3])
    one = np.ones_like(a10)
    A1 = (0.0 * one, a01 * one, a10, a11)
    A2 = mul(A1, A1)
    A3 = mul(A2, A1)
    A4 = mul(A3, A1)
    I = (one, 0.0 * one, 0.0 * one, one)
    P = tuple(I[i] + A1[i] + A2[i] / 2 + A3[i] / 6 + A4[i] / 24 for i in range(4))
    G0 = tuple(I[i] + A1[i] + A2[i] / 2 + A3[i] / 4 for i in range(4))
    Gh = tuple(4 * I[i] + 2 * A1[i] + A2[i] / 2 for i in range(4))
    bv = h / (6.0 * scale)  # (h/6) b has components (0, h / (6 scale)); only the second column of G acts
    return dict(P00=P[0], P01=P[1], P10=P[2], P11=P[3],
                g0u=G0[1] * bv, g0v=G0[3] * bv, ghu=Gh[1] * bv, ghv=Gh[3] * bv, g1v=one * bv)


#: Steps per block of the forcing pre-pass, as designs x steps: about 2 MB of
#: float64, so that a block's rows are still in cache when the recursion
#: reads them back.
BLOCK_ELEMENTS = 1 << 18


def solve(problem, t, u0, v0, keep=("u", "v")):
    """Integrate `problem` on the evenly spaced grid `t`; (u, v) of shape ``problem.shape + (len(t),)``.

    Linear designs take the step map, cubic ones `solve_stages`.

    A series not named in `keep` is not stored (a rolling block of rows stands
    in for it) and is returned as None.

    Notes
    -----
    The steps are taken in blocks of B steps. For each block the forcing terms
    ``g0 F0 + gh Fh + g1 F1`` of all its steps are written first, as one
    (B x 3) @ (3 x N) matrix product straight into the output rows; the step
    then only adds ``P z_n`` to each row (eight array operations a step
    instead of nineteen). Only the order of the additions differs from the
    stage-by-stage recursion, so the two agree to rounding.
    """
    t = check.time_grid(t, evenly_spaced=True)
    if not problem.is_linear:
        return solve_stages(problem, t, u0, v0)
    nt = t.size
    h = (t[-1] - t[0]) / (nt - 1)
    check_stability(problem.eigenvalues(), h)
    shape = problem.shape
    # work on a flat (N,) grid so that a single design still has views to write into
    n_designs = int(np.prod(shape, dtype=int))
    flat = (n_designs,)
    m, c, k = problem.coefficients[:3]
    coef = {name: np.broadcast_to(x, shape).reshape(flat)
            for name, x in step_coefficients(m, c, k, problem.scale, h).items()}
    f_step = problem.input(t)
    f_half = problem.input(t[:-1] + 0.5 * h)
    # the three force samples of every step, and what each contributes to u and v
    F = np.stack([f_step[:-1], f_half, f_step[1:]], axis=1)
    G_u = np.stack([coef["g0u"], coef["ghu"], np.zeros(flat)])
    G_v = np.stack([coef["g0v"], coef["ghv"], coef["g1v"]])
    P00, P01, P10, P11 = (np.ascontiguousarray(coef[name]) for name in ("P00", "P01", "P10", "P11"))

    block = max(1, min(nt - 1, BLOCK_ELEMENTS // max(n_designs, 1)))
    # time-major buffers make each step's write contiguous; the caller gets a view
    # with time last. A series that is not kept lives in a rolling block.
    U = np.empty(((nt if "u" in keep else block + 1),) + flat)
    V = np.empty(((nt if "v" in keep else block + 1),) + flat)
    U[0] = np.broadcast_to(u0, shape).reshape(flat)
    V[0] = np.broadcast_to(v0, shape).reshape(flat)
    tmp = np.empty(flat)
    for lo in range(0, nt - 1, block):
        hi = min(lo + block, nt - 1)
        rows = []
        for X, G, kept in ((U, G_u, "u" in keep), (V, G_v, "v" in keep)):
            if kept:
                Xb = X[lo:hi + 1]
            else:
                Xb = X[:hi - lo + 1]
                if lo:
                    Xb[0] = X[block]  # the previous block's last row
            np.matmul(F[lo:hi], G, out=Xb[1:])
            rows.append(Xb)
        Ub, Vb = rows
        for j in range(hi - lo):
            u, v, un, vn = Ub[j], Vb[j], Ub[j + 1], Vb[j + 1]
            np.multiply(P00, u, out=tmp)
            un += tmp
            np.multiply(P01, v, out=tmp)
            un += tmp
            np.multiply(P10, u, out=tmp)
            vn += tmp
            np.multiply(P11, v, out=tmp)
            vn += tmp
    if not (np.all(np.isfinite(Ub[-1])) and np.all(np.isfinite(Vb[-1]))):
        raise FloatingPointError(f"RK4 produced non-finite values; `{problem.name}` or the initial conditions "
                                 f"are too large")
    u_out = np.moveaxis(U.reshape((nt,) + shape), 0, -1) if "u" in keep else None
    v_out = np.moveaxis(V.reshape((nt,) + shape), 0, -1) if "v" in keep else None
    return u_out, v_out


def solve_stages(problem, t, u0, v0):
    """Classical RK4, stage by stage, for the cubic model; (u, v) of shape ``problem.shape + (nt,)``."""
    shape = problem.shape
    m, c, k, k3, c3 = (x.ravel() for x in problem.coefficients)
    scale = np.broadcast_to(np.asarray(problem.scale, float), shape).ravel()
    nt = t.size
    h = (t[-1] - t[0]) / (nt - 1)
    check_stability(problem.eigenvalues(), h)
    f_step = problem.input(t)
    f_half = problem.input(t[:-1] + 0.5 * h)
    inv_m = 1.0 / m

    def rate(z, v, f):
        return v, -(c * v + c3 * v**3 + k * z + k3 * z**3) * inv_m + f / scale

    Z = np.empty((nt, m.size))
    V = np.empty((nt, m.size))
    Z[0] = np.broadcast_to(u0, shape).ravel()
    V[0] = np.broadcast_to(v0, shape).ravel()
    # an unstable run overflows; that is detected below and reported, not warned about
    with np.errstate(over="ignore", invalid="ignore"):
        for n in range(nt - 1):
            z, v = Z[n], V[n]
            dz1, dv1 = rate(z, v, f_step[n])
            dz2, dv2 = rate(z + 0.5 * h * dz1, v + 0.5 * h * dv1, f_half[n])
            dz3, dv3 = rate(z + 0.5 * h * dz2, v + 0.5 * h * dv2, f_half[n])
            dz4, dv4 = rate(z + h * dz3, v + h * dv3, f_step[n + 1])
            Z[n + 1] = z + (h / 6.0) * (dz1 + 2.0 * dz2 + 2.0 * dz3 + dz4)
            V[n + 1] = v + (h / 6.0) * (dv1 + 2.0 * dv2 + 2.0 * dv3 + dv4)
    if not (np.isfinite(Z).all() and np.isfinite(V).all()):
        raise ValueError(
            f"RK4 diverged with step `h` = {h!r}: the cubic terms stiffen the suspension beyond RK4's "
            f"stability limit at the amplitudes reached; use a smaller step or method='scipy'"
        )
    z_max, v_max = np.abs(Z).max(axis=0), np.abs(V).max(axis=0)
    # the cubic terms stiffen the system as it moves: RK4 must also be stable for
    # the steepest linearisation met along the way
    try:
        sigma, q, _ = closed_form.rates(m, c + 3 * c3 * v_max**2, k + 3 * k3 * z_max**2)
        check_stability(closed_form.eigenvalues(sigma, q), h)
    except ValueError as exc:
        raise ValueError(f"at the amplitudes reached (|z| up to {z_max.max():.3g} m, |z'| up to "
                         f"{v_max.max():.3g} m/s) the cubic terms make the {exc}") from None
    return Z.T.reshape(shape + t.shape), V.T.reshape(shape + t.shape)
