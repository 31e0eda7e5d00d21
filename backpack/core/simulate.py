"""The front doors: check the arguments, look the method up, call the solver, wrap the result.

`simulate` solves the paper's problem, a force on the pack; `simulate_base`
the pack on the moving trunk (base excitation). Both hand the solver the same
`backpack.solvers.problem.Problem`, so every method serves both.

Base excitation, in SI units: the trunk moves vertically as y(t); the pack, of
mass m, hangs on the suspension and moves as x(t). With both measured from the
static equilibrium under the pack's weight, the weight drops out and
``m x'' + c (x' - y') + k (x - y) = 0``. In the stretch z = x - y, which needs
only the trunk's acceleration,

    m z'' + c z' + k z (+ c3 z'^3 + k3 z^3) = -m y''(t),

that is the forced model per unit mass with the input y'' and scale -1. The
cubic terms are the form Ren, Jones & Howard (2005) used for military pack
suspensions (`CubicSuspension`).

References
----------
.. [1] Ren, L., Jones, R. K. & Howard, D. (2005). Dynamic analysis of load
   carriage biomechanics during level walking. J. Biomech. 38, 853-863.
   doi:10.1016/j.jbiomech.2004.04.030
.. [2] Rao, S. S. (2011). Mechanical Vibrations, 5th ed., Sec. 3.6.2. Pearson.
"""
from __future__ import annotations

import numpy as np

from .. import _validation as check
from .. import compat
from .forcing import PAPER_FORCE, SquareWave
from .model import CubicSuspension, Suspension
from .results import BaseResponse, Response
from .solvers import METHODS
from .solvers.contract import Problem
from .solvers.rk4 import warn_if_coarse
from .trunk import SampledTrunk, TrunkMotion


def time_grid(t_end: float, h: float, t0: float = 0.0) -> np.ndarray:
    """Evenly spaced times t0, t0 + h, ..., t_end for a fixed-step run.

    `t_end - t0` must be a whole number of steps (to 1e-9 of a step), so that
    the grid ends where asked and its spacing is exactly `h` up to rounding.

    Examples
    --------
    >>> time_grid(40.0, 0.02).size
    2001
    """
    h = float(check.positive("h", h))
    t0 = float(check.finite("t0", t0))
    t_end = float(check.finite("t_end", t_end))
    if t_end <= t0:
        raise ValueError(f"`t_end` must be later than `t0` = {t0!r}, got {t_end!r}")
    steps = (t_end - t0) / h
    n = int(round(steps))
    if n < 1 or abs(steps - n) > 1e-9 * max(n, 1):
        raise ValueError(f"`t_end` - `t0` = {t_end - t0!r} must be a whole number of steps `h` = {h!r}")
    return t0 + h * np.arange(n + 1)


def _check_keep(keep, names):
    if isinstance(keep, str):
        keep = (keep,)
    keep = tuple(keep)
    if not keep or any(name not in names for name in keep):
        raise ValueError(f"`keep` must name one or both of {names[0]!r} and {names[1]!r}, got {keep!r}")
    return keep


def _check_callable(force, t):
    """A user's F(t) must be vectorised over t and return real numbers."""
    if not callable(force):
        raise TypeError(f"`force` must be a callable F(t), got {force!r}")
    if isinstance(force, SquareWave):
        return
    probe = t[: min(t.size, 8)]
    try:
        out = np.asarray(force(probe))
    except Exception as exc:
        raise ValueError(f"`force` failed when called with an array of times: {exc!r}") from exc
    if out.shape != probe.shape:
        raise ValueError(
            f"`force` must return an array shaped like its argument (vectorised over t): "
            f"called with shape {probe.shape}, it returned shape {out.shape}"
        )
    if out.dtype.kind not in "iuf":
        raise TypeError(f"`force` must return real numbers, got dtype {out.dtype}")


def _run(suspension, drive, t, x0, names, method, keep, make_problem):
    """What both front doors share: checks of t, the initial state and the method; the call.

    Returns the checked times and the states (None for one not kept).
    """
    check.choice("method", method, METHODS)
    t = check.times(t)
    x0 = tuple(check.finite(name, x) for name, x in zip(names, x0))
    try:
        shape = np.broadcast_shapes(suspension.shape, *(x.shape for x in x0))
    except ValueError:
        raise ValueError(
            f"`{names[0]}` (shape {x0[0].shape}) and `{names[1]}` (shape {x0[1].shape}) must broadcast with the "
            f"suspension grid (shape {suspension.shape})"
        ) from None
    system = suspension.system(drive, shape)
    keep = _check_keep(keep, system.states)
    problem = make_problem(t, system)
    x = METHODS[method](problem, t, x0, keep)
    if method == "rk4":
        warn_if_coarse(problem.signal, t, system)
    return t, tuple(xi if name in keep else None for xi, name in zip(x, system.states))


def simulate(suspension, t, force=PAPER_FORCE, u0=0.0, v0=1.0, method="rk4", keep=("u", "v")):
    """Response of the pack(s) to a force, from initial conditions at ``t[0]``.

    Parameters
    ----------
    suspension : Suspension
        One design or a grid of them.
    t : array_like, shape (nt,)
        Output times: 1-D, finite, strictly increasing, at least two. For
        ``"rk4"`` also evenly spaced; the step is ``t[1] - t[0]``.
    force : callable, optional
        F(t), vectorised over t. Default: the paper's forcing, the unit square
        wave's Fourier series with `DEFAULT_HARMONICS` odd harmonics.
    u0, v0 : float or array_like, optional
        Displacement and velocity at ``t[0]`` (the paper: 0 and 1). Arrays
        broadcast with the suspension grid.
    method : {"rk4", "analytic", "exact", "scipy"}, optional
        ``"rk4"``: the paper's fixed-step RK4 (any force; the step is checked
        against RK4's stability limit first). ``"analytic"``: the corrected
        closed form of Eq. (2)-(3); needs ``SquareWave(harmonics=N)``.
        ``"exact"``: the exact response to ``SquareWave()``. ``"scipy"``:
        `scipy.integrate.solve_ivp` (DOP853, rtol 1e-10, atol 1e-12), any force.
    keep : tuple of {"u", "v"}, optional
        The series to store. With ``"rk4"`` a series left out is never held
        in memory (a large sweep that needs only u stores half as much); the
        Response then has None in its place, and `a` and `interface_force`,
        which need both, raise.

    Returns
    -------
    Response
        With ``t``, ``u``, ``v`` and, derived on access, ``a`` and
        ``interface_force``; arrays of shape ``shape + (nt,)``.

    Raises
    ------
    ValueError, TypeError
        For any argument out of its domain, named in the message.

    Examples
    --------
    >>> import numpy as np
    >>> from backpack import Suspension, simulate
    >>> t = np.linspace(0.0, 40.0, 2001)           # h = 0.02, the paper's step
    >>> r = simulate(Suspension(3.5, 2.0, 5.0), t)
    >>> r.u.shape
    (2001,)
    >>> grid = Suspension(3.5, np.array([2.0, 1.0])[:, None], np.array([5.0, 10.0, 20.0]))
    >>> simulate(grid, t).u.shape
    (2, 3, 2001)
    """
    if not isinstance(suspension, (Suspension, CubicSuspension)):
        raise TypeError(f"`suspension` must be a backpack.Suspension or CubicSuspension, "
                        f"got {type(suspension).__name__}")

    def problem(t, system):
        _check_callable(force, t)
        exact_wave = isinstance(force, SquareWave) and force.is_exact
        needs = {"sinusoids": ("a truncated series, `force=SquareWave(harmonics=N)`",
                               "use method='exact' for the exact square wave" if exact_wave else ""),
                 "pieces": ("the exact square wave, `force=SquareWave()` (harmonics=None)",
                            "use method='analytic' for a truncated series" if isinstance(force, SquareWave) else "")}
        return Problem(system, force, force, "force", "value", needs, ValueError)

    t, (u, v) = _run(suspension, "force", t, (u0, v0), ("u0", "v0"), method, keep, problem)
    return Response(t=t, u=u, v=v, suspension=suspension, force=force, method=method)


def simulate_base(suspension, t, trunk, z0=0.0, zdot0=0.0, method: str = "rk4", keep=("z", "zdot"),
                  **legacy) -> BaseResponse:
    """Response of the pack(s) to the trunk's vertical motion, from initial conditions at ``t[0]``.

    Parameters
    ----------
    suspension : Suspension or CubicSuspension
        One design or a grid of them, in SI units (kg, N s/m, N/m; see
        `backpack.paper.numbers.paper_to_si` for the paper's N/mm).
    t : array_like, shape (nt,)
        Output times in s: 1-D, finite, strictly increasing, at least two;
        evenly spaced for ``"rk4"`` (the step is ``t[1] - t[0]``). For a
        `SampledTrunk` they must lie within its samples.
    trunk : TrunkMotion
        The trunk's motion: `HarmonicTrunk` or `SampledTrunk`.
    z0, zdot0 : float or array_like, optional
        Stretch z (m) and stretch rate z' (m/s) at ``t[0]``. The default
        0, 0 is the pack at its static equilibrium, moving with the trunk.
        Arrays broadcast with the suspension grid. (``u0``, ``v0``: former
        names, deprecated.)
    method : {"rk4", "exact", "scipy", "analytic"}, optional
        ``"rk4"``: fixed-step classical RK4 (the exact step map for a linear
        `Suspension`, stage by stage for a `CubicSuspension`), the step first
        checked against RK4's stability limit, and for the cubic model again
        against the stiffest linearisation reached. ``"exact"``: exact
        discretisation of the linear model for a `SampledTrunk` (its spline
        is piecewise cubic), any spacing of `t`. ``"scipy"``:
        `scipy.integrate.solve_ivp` (DOP853, rtol 1e-10, atol 1e-12).
        ``"analytic"``: the closed form; needs a linear `Suspension` and a
        `HarmonicTrunk`.
    keep : tuple of {"z", "zdot"}, optional
        The series to store (with ``"rk4"`` a series left out is never held
        whole in memory).

    Returns
    -------
    BaseResponse
        ``z`` and ``zdot`` of shape ``shape + (nt,)``, and the derived outputs.

    Raises
    ------
    TypeError, ValueError
        For an argument out of its domain, named in the message (a
        non-finite trunk signal as a problem of `trunk`); ValueError for an
        RK4 step beyond the stability limit.

    Examples
    --------
    >>> import numpy as np
    >>> from backpack import HarmonicTrunk, Suspension, simulate_base
    >>> t = np.linspace(0.0, 5.0, 5001)                      # h = 1 ms
    >>> trunk = HarmonicTrunk(0.025, 1.95)
    >>> r = simulate_base(Suspension(3.5, 2000.0, 5000.0), t, trunk)
    >>> r.z.shape, r.interface_force.shape
    ((5001,), (5001,))
    >>> a = simulate_base(Suspension(3.5, 2000.0, 5000.0), t, trunk, method="analytic")
    >>> bool(np.max(np.abs(r.z - a.z)) < 1e-9)
    True
    """
    z0, zdot0 = compat.renamed_arguments("simulate_base", legacy, {"u0": ("z0", z0), "v0": ("zdot0", zdot0)})
    if not isinstance(suspension, (Suspension, CubicSuspension)):
        raise TypeError(
            f"`suspension` must be a backpack.Suspension or CubicSuspension, got {type(suspension).__name__}"
        )
    if not isinstance(trunk, TrunkMotion):
        raise TypeError(
            f"`trunk` must be a trunk motion (HarmonicTrunk, SampledTrunk or read_trunk_csv's result), "
            f"got {type(trunk).__name__}"
        )

    def problem(t, system):
        trunk.check_covers(t)
        sampled = isinstance(trunk, SampledTrunk)
        needs = {"sinusoids": ("a HarmonicTrunk", "use 'rk4', 'exact' or 'scipy' for a sampled signal"
                               if sampled else ""),
                 "pieces": ("a SampledTrunk (its spline is piecewise cubic)",
                            "use 'analytic' or 'rk4' for a HarmonicTrunk" if not sampled else "")}
        return Problem(system, trunk.input(), trunk, "trunk", "acceleration", needs, TypeError)

    t, (z, zdot) = _run(suspension, "trunk", t, (z0, zdot0), ("z0", "zdot0"), method, keep, problem)
    return BaseResponse(t=t, z=z, zdot=zdot, suspension=suspension, trunk=trunk, method=method)


def pack_acceleration(trunk, fs, m, c, k, z0=0.0, v0=0.0):
    """The pack's acceleration x'' on a sampled trunk, by the exact method (one design).

    The trunk acceleration samples are interpolated by their not-a-knot
    cubic spline (`SampledTrunk` of kind ``"acceleration"``) and the linear
    model is stepped exactly over each sample interval
    (`backpack.solvers.exact`): ``simulate_base(Suspension(m, c, k), t,
    SampledTrunk(t, trunk, kind="acceleration"), method="exact")`` at the
    sample times t = i / fs, its output ``absolute_acceleration``.

    Parameters
    ----------
    trunk : array_like, shape (n,)
        Trunk acceleration samples, m/s^2, at the rate `fs` (Hz).
    m, c, k : float
        The suspension (kg, N s/m, N/m), one design.
    z0, v0 : float, optional
        Stretch (m) and stretch rate (m/s) at the first sample.

    Returns
    -------
    ndarray, shape (n,)
        x'' = -(k z + c z') / m, m/s^2.

    Examples
    --------
    >>> import numpy as np
    >>> from backpack import pack_acceleration
    >>> t = np.arange(2000) / 50.0
    >>> x = pack_acceleration(np.sin(2 * np.pi * 0.2 * t), 50.0, 3.5, 20.0, 3000.0)
    >>> round(float(np.abs(x[1000:]).max()), 3)     # far below resonance: the transmissibility, 1.002
    1.002
    """
    samples = check.samples("trunk", trunk)
    if samples.size < 4:
        raise ValueError(f"`trunk` must hold at least 4 samples for a cubic spline, got {samples.size}")
    fs = float(check.positive("fs", fs))
    s = Suspension(m, c, k)
    if s.shape:
        raise ValueError("`m`, `c` and `k` must be single numbers here: one design at a time")
    t = np.arange(samples.size) / fs
    r = simulate_base(s, t, SampledTrunk(t, samples, kind="acceleration"),
                      float(check.finite("z0", z0)), float(check.finite("v0", v0)), method="exact")
    return r.absolute_acceleration
