"""Method ``"rk4"``: classical fixed-step fourth-order Runge-Kutta, vectorised over design grids.

Linear designs are advanced by RK4's exact step map (below); cubic designs
(`CubicSuspension`) stage by stage (`solve_stages`). Either way the step is
first checked against RK4's stability limit, and for the cubic model again
against the stiffest linearisation reached.

For the linear time-invariant system x' = A x + b w(t) of any n states
(`backpack.core.system.LinearSystem`), one RK4 step is exactly

    x_{n+1} = P x_n + g0 w(t_n) + gh w(t_n + h/2) + g1 w(t_n + h),

with P = I + hA + (hA)^2/2 + (hA)^3/6 + (hA)^4/24 (RK4's stability polynomial
of hA) and

    g0 = h/6 (I + hA + (hA)^2/2 + (hA)^3/4) b,
    gh = h/6 (4 I + 2 hA + (hA)^2/2) b,
    g1 = h/6 b,

obtained by expanding the four stages; b is the system's input column
(1/m for a force on the pack, -1 for the trunk's acceleration). The
integrator builds P and the g's once per design (`step_map`) and then
advances every design with n^2 array operations per step
(`backpack.core.solvers.recursion`); the result is the classical RK4 recursion to
rounding (the tests compare it with a stage-by-stage implementation). Any
input that depends on time alone is sampled once, at the steps and half
steps, and its contribution to a block of steps is one small matrix product.
"""
from __future__ import annotations

import numpy as np

from ... import _validation as check
from .recursion import propagate

__all__ = ["REAL_AXIS_LIMIT", "RESOLUTION_TOL", "ResolutionWarning", "amplification", "check_stability",
           "max_stable_step", "resolution_error", "resolution_message", "resolves", "solve", "solve_stages",
           "stability_radius", "steady_error", "step_map", "warn_if_coarse"]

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
    # a design or a system (anything with the property `eigenvalues`) or the eigenvalues themselves
    return np.asarray(getattr(system, "eigenvalues", system), complex).ravel()


def max_stable_step(system) -> float:
    """Largest RK4 step that is stable for every design of the grid.

    Parameters
    ----------
    system : Suspension, LinearSystem or array_like of complex
        A design grid, its system, or the eigenvalues of the system matrices.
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


def step_map(A, B, h):
    """RK4's step map of x' = A x + B w: P = R(hA) and the input columns g0, gh, g1, per design.

    Parameters
    ----------
    A, B : ndarray, shapes ``shape + (n, n)`` and ``shape + (n, 1)``
    h : float
        The step.

    Returns
    -------
    P : ndarray, shape ``shape + (n, n)``
    G : ndarray, shape ``shape + (n, 3)``
        The columns g0, gh, g1: what w(t_n), w(t_n + h/2) and w(t_n + h)
        add to x_{n+1}.
    """
    hA = h * np.asarray(A, float)
    b = np.asarray(B, float)
    eye = np.broadcast_to(np.eye(hA.shape[-1]), hA.shape)
    A2 = hA @ hA
    A3 = A2 @ hA
    A4 = A3 @ hA
    P = eye + hA + A2 / 2 + A3 / 6 + A4 / 24
    g0 = (h / 6.0) * ((eye + hA + A2 / 2 + A3 / 4) @ b)
    gh = (h / 6.0) * ((4 * eye + 2 * hA + A2 / 2) @ b)
    g1 = (h / 6.0) * b
    return P, np.concatenate([g0, gh, g1], axis=-1)


def solve(problem, t, x0, keep):
    """Integrate `problem` on the evenly spaced grid `t`; the states of shape ``problem.shape + (len(t),)``.

    Linear systems take the step map (`step_map`, `backpack.core.solvers.recursion`),
    nonlinear ones `solve_stages`. A state not named in `keep` is not stored
    (a rolling block of rows stands in for it) and is returned as None.
    """
    t = check.times(t, evenly_spaced=True)
    system = problem.system
    if not system.is_linear:
        x = solve_stages(problem, t, x0)
        return tuple(xi if name in keep else None for xi, name in zip(x, system.states))
    nt = t.size
    h = (t[-1] - t[0]) / (nt - 1)
    check_stability(system, h)
    P, G = step_map(system.A, system.B, h)
    w_step = problem.input(t)
    w_half = problem.input(t[:-1] + 0.5 * h)
    # the three input samples of every step
    F = np.stack([w_step[:-1], w_half, w_step[1:]], axis=1)
    x = propagate(P, G, F, problem.initial_state(x0), [name in keep for name in system.states])
    if not all(np.all(np.isfinite(xi[..., -1])) for xi in x if xi is not None):
        raise FloatingPointError(f"RK4 produced non-finite values; `{problem.name}` or the initial conditions "
                                 f"are too large")
    return x


def solve_stages(problem, t, x0):
    """Classical RK4, stage by stage, for a nonlinear system; the n states, shape ``problem.shape + (nt,)``."""
    system = problem.system
    shape, n = problem.shape, system.n_states
    A, b = system.A, system.B[..., 0]
    g = system.nonlinearity
    nt = t.size
    h = (t[-1] - t[0]) / (nt - 1)
    check_stability(system, h)
    w_step = problem.input(t)
    w_half = problem.input(t[:-1] + 0.5 * h)
    links = [[(j, A[..., i, j]) for j in range(n) if np.any(A[..., i, j])] for i in range(n)]
    drive = [b[..., i] if np.any(b[..., i]) else None for i in range(n)]

    nonlinear = g.rate_function(len(shape))

    def rate(x, w):
        extra = nonlinear(x)
        out = []
        for i in range(n):
            r = extra[i] + (drive[i] * w if drive[i] is not None else 0.0)
            for j, a in links[i]:
                r = r + a * x[j]
            out.append(r)
        return out

    X = np.empty((nt, n) + shape)
    X[0] = problem.initial_state(x0)
    # an unstable run overflows; that is detected below and reported, not warned about
    with np.errstate(over="ignore", invalid="ignore"):
        for step in range(nt - 1):
            x = tuple(X[step])
            k1 = rate(x, w_step[step])
            k2 = rate(tuple(x[i] + 0.5 * h * k1[i] for i in range(n)), w_half[step])
            k3 = rate(tuple(x[i] + 0.5 * h * k2[i] for i in range(n)), w_half[step])
            k4 = rate(tuple(x[i] + h * k3[i] for i in range(n)), w_step[step + 1])
            for i in range(n):
                X[step + 1, i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    if not np.isfinite(X).all():
        raise ValueError(
            f"RK4 diverged with step `h` = {float(h)!r}: the {g.label} stiffen the suspension beyond RK4's "
            f"stability limit at the amplitudes reached; use a smaller step or method='scipy'"
        )
    x_max = np.abs(X).max(axis=0)
    # the nonlinear terms stiffen the system as it moves: RK4 must also be stable for
    # the steepest linearisation met along the way
    try:
        tangent = system.tangent(tuple(x_max))
        lam = np.linalg.eigvals(tangent) if n > 2 else _eigenvalues_2x2(tangent)
        check_stability(lam, h)
    except ValueError as exc:
        reached = ", ".join(f"|{name}| up to {x_max[i].max():.3g}" for i, name in enumerate(system.states))
        raise ValueError(f"at the amplitudes reached ({reached}) the {g.label} make the {exc}") from None
    return tuple(np.moveaxis(X[:, i], 0, -1) for i in range(n))


def _eigenvalues_2x2(A):
    # the roots of s^2 - tr s + det, complex
    half = 0.5 * (A[..., 0, 0] + A[..., 1, 1])
    det = A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]
    root = np.sqrt((half * half - det).astype(complex))
    return np.stack([half - root, half + root], axis=-1)


# -- resolution of the input ---------------------------------------------------------------

class ResolutionWarning(UserWarning):
    """RK4's step is stable but too coarse for the input's highest harmonics (see `steady_error`)."""


#: the largest steady-state error RK4 may make on the harmonics of the input, as
#: a fraction of the size of the steady response (`steady_error`)
RESOLUTION_TOL = 1e-3


def steady_error(system, h, sinusoids, state=0):
    """RK4's error on the steady response to a sum of sinusoids, relative to that response's size.

    For an input component a e^{i omega t}, RK4's steady state is
    x_n = X e^{i omega t_n} with

        X_rk4 = (e^{i theta} I - P)^-1 (g0 + gh e^{i theta / 2} + g1 e^{i theta}),   theta = omega h,

    P and the g's being the step map (`step_map`), while the exact steady
    state is X = (i omega I - A)^-1 b. This is the phase and the amplitude
    error of a whole run, per harmonic, with nothing expanded in theta. The
    returned number is sum |a| |X_rk4 - X| over the harmonics, divided by
    sum |a| |X| (both for the state `state`: the displacement or the
    stretch), the largest over the designs.
    """
    omega, _, amplitude = (np.asarray(x, float) for x in sinusoids)
    if system.n_states != 2:
        return _steady_error_any(system, h, omega, amplitude, state)
    P, G = step_map(system.A, system.B, h)
    flat = (-1, 1)
    # entry by entry over (designs, harmonics): no n x n arrays of that size
    p00, p01, p10, p11 = (P[..., i, j].reshape(flat) for i, j in ((0, 0), (0, 1), (1, 0), (1, 1)))
    a00, a01, a10, a11 = (system.A[..., i, j].reshape(flat) for i, j in ((0, 0), (0, 1), (1, 0), (1, 1)))
    b0, b1 = (system.B[..., i, 0].reshape(flat) for i in (0, 1))
    z = np.exp(1j * omega * h)
    half = np.exp(0.5j * omega * h)
    iw = 1j * omega
    g = [G[..., i, 0].reshape(flat) + G[..., i, 1].reshape(flat) * half + G[..., i, 2].reshape(flat) * z
         for i in (0, 1)]
    other = 1 - state
    # Cramer's rule for (z I - P) x = g and (i w I - A) x = b, component `state`
    m_rk4 = ((z - p00, -p01), (-p10, z - p11))
    m_true = ((iw - a00, -a01), (-a10, iw - a11))
    b = (b0, b1)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_rk4 = ((g[state] * m_rk4[other][other] - m_rk4[state][other] * g[other])
                 / (m_rk4[0][0] * m_rk4[1][1] - m_rk4[0][1] * m_rk4[1][0]))
        x_true = ((b[state] * m_true[other][other] - m_true[state][other] * b[other])
                  / (m_true[0][0] * m_true[1][1] - m_true[0][1] * m_true[1][0]))
        a = np.abs(amplitude)
        # an undamped design driven at resonance has no steady state (inf, nan): it is not judged here
        rel = (np.abs(x_rk4 - x_true) @ a) / (np.abs(x_true) @ a)
    rel = rel[np.isfinite(rel)]
    return float(rel.max()) if rel.size else 0.0


def _steady_error_any(system, h, omega, amplitude, state):
    P, G = step_map(system.A, system.B, h)
    expand = (Ellipsis, None, slice(None), slice(None))
    P, G, A, b = P[expand], G[expand], system.A[expand], system.B[expand].astype(complex)
    theta = omega * h
    ph = np.exp(1j * theta)[:, None, None]
    eye = np.eye(P.shape[-1])
    g = G[..., 0:1] + G[..., 1:2] * np.exp(0.5j * theta)[:, None, None] + G[..., 2:3] * ph
    with np.errstate(divide="ignore", invalid="ignore"):
        x_rk4 = _solve_or_nan(ph * eye - P, g)[..., state, 0]
        x_true = _solve_or_nan(1j * omega[:, None, None] * eye - A, b)[..., state, 0]
        a = np.abs(amplitude)
        rel = (np.abs(x_rk4 - x_true) @ a) / (np.abs(x_true) @ a)
    rel = rel[np.isfinite(rel)]
    return float(rel.max()) if rel.size else 0.0


def _solve_or_nan(M, g):
    """np.linalg.solve, batched, with nan where M is singular."""
    try:
        return np.linalg.solve(M, g)
    except np.linalg.LinAlgError:
        out = np.full(g.shape, np.nan, complex)
        ok = np.abs(np.linalg.det(M)) > 0
        out[ok] = np.linalg.solve(M[ok], g[ok])
        return out


#: a grid of more designs than this is judged on this many of them (see `judged_designs`)
JUDGED_DESIGNS = 512


def judged_designs(system, h):
    """The designs a large grid is judged on: the stiffest, the least damped, and a spread of the rest.

    RK4's error grows with h |lambda| and with the harmonics' omega h (the
    same for every design), and is amplified next to a lightly damped
    resonance; so a grid of more than `JUDGED_DESIGNS` designs is judged on
    the quarter of them with the largest h |lambda|, the quarter with the
    smallest -Re(lambda) / |lambda| (damping ratio), and the half evenly
    spaced through the grid. This keeps the check at a few per cent of a
    sweep's run time.
    """
    from .. import system as systems

    lam = np.asarray(system.eigenvalues, complex).reshape(-1, system.n_states)
    size = lam.shape[0]
    if size <= JUDGED_DESIGNS:
        return system
    quarter = JUDGED_DESIGNS // 4
    stiff = np.argpartition(-np.abs(lam).max(axis=1), quarter)[:quarter]
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(np.abs(lam) > 0, -lam.real / np.abs(lam), np.inf).min(axis=1)
    light = np.argpartition(ratio, quarter)[:quarter]
    spread = np.linspace(0, size - 1, JUDGED_DESIGNS - 2 * quarter).round().astype(int)
    pick = np.unique(np.concatenate([stiff, light, spread]))
    flat = lambda x: x.reshape((size,) + x.shape[-2:])[pick]  # noqa: E731
    return systems.LinearSystem(flat(system.A), flat(system.B), flat(system.C), flat(system.D),
                                states=system.states, outputs=system.outputs, inputs=system.inputs)


def resolves(system, h: float, sinusoids) -> bool:
    """Whether RK4 at step `h` resolves an input that is a sum of sinusoids, on every judged design.

    The one resolution criterion of the package: RK4's steady error on the
    input's harmonics (`steady_error`, on the designs of `judged_designs`) is
    at most `RESOLUTION_TOL` of the steady response. `simulate` warns with
    `ResolutionWarning` where it fails; the explorer and the audit ask it.

    Parameters
    ----------
    system : LinearSystem
        The designs' system (its linear part is judged).
    h : float
        RK4's step, s.
    sinusoids : tuple
        (omega, phase, amplitude) of the input, as an input's ``sinusoids()``.

    Examples
    --------
    >>> from backpack import PAPER_FORCE, Suspension
    >>> pack = Suspension(3.5, 2.0, 5.0).system("force")
    >>> resolves(pack, 0.02, PAPER_FORCE.sinusoids()), resolves(pack, 0.5, PAPER_FORCE.sinusoids())
    (True, False)
    """
    return resolution_error(system, h, sinusoids) <= RESOLUTION_TOL


def resolution_error(system, h: float, sinusoids) -> float:
    """The number `resolves` compares with `RESOLUTION_TOL`: `steady_error` on the `judged_designs`."""
    h = float(h)
    return steady_error(judged_designs(system, h), h, sinusoids)


def resolution_message(h: float, sinusoids, error: float) -> str:
    """Why a step does not resolve an input, in words: its highest harmonic, the angle per step, the error.

    The clause that every report of an unresolved step quotes (the warning of
    `simulate`, the explorer's readout, the audit's "not tested").
    """
    omega_max = float(np.max(np.asarray(sinusoids[0], float)))
    return (f"its highest harmonic, {omega_max:.3g} rad/s, takes {omega_max * float(h):.2f} rad per step and "
            f"RK4's steady response is off by up to {100 * error:.2g} % (more than {100 * RESOLUTION_TOL:g} %)")


def warn_if_coarse(signal, t, system, stacklevel=4):
    """Warn with `ResolutionWarning` where RK4's step does not resolve the input's harmonics (`resolves`).

    Only inputs that are sums of sinusoids (``sinusoids`` capability) are
    judged; the check is on the linear part of the system, on the designs of
    `judged_designs`.
    """
    if "sinusoids" not in getattr(signal, "capabilities", ()) or t.size < 2:
        return
    h = float(t[1] - t[0])
    sinusoids = signal.sinusoids()
    error = resolution_error(system, h, sinusoids)
    if error > RESOLUTION_TOL:
        import warnings

        warnings.warn(f"RK4's step h = {h:g} s does not resolve the input's harmonics on these designs: "
                      f"{resolution_message(h, sinusoids, error)}; use a smaller step, fewer harmonics or "
                      f"method='analytic'", ResolutionWarning, stacklevel=stacklevel)
