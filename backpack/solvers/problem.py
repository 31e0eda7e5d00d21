"""The one contract between the front doors and the solvers.

Both problems of the compendium are one equation per unit mass,

    u'' + (c/m) u' + (k/m) u + (c3/m) u'^3 + (k3/m) u^3 = f(t) / scale,

with f a single function of time for the whole grid of designs and scale per
design:

* the applied force (`backpack.simulate`): f = F, scale = m, u the
  displacement;
* base excitation (`backpack.simulate_base`): f = y'', the trunk's
  acceleration, scale = -1, u the stretch z = x - y of the suspension.

A front door checks the arguments, builds a `Problem` and calls
``solve(problem, t, u0, v0, keep)`` of the method it looked up. Every solver
then checks what it accepts (`Problem.require`), with a message that names the
caller's own argument (`Problem.name`), and returns ``(u, v)`` of shape
``problem.shape + t.shape``, None for a series not named in `keep` (a solver
may skip storing it). `Problem.input` is f wrapped so that a non-finite value
is reported as a problem of the caller's argument, at the time it occurs.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .. import closed_form
from ..model import Suspension


@dataclass(frozen=True, eq=False)
class Problem:
    """What a solver needs: per-unit-mass coefficients, an input and where it came from.

    Attributes
    ----------
    suspension : Suspension or CubicSuspension
        The caller's design(s).
    shape : tuple
        Broadcast shape of the designs and the initial conditions.
    source : object
        The caller's input object (a `SquareWave`, a trunk motion or any
        callable): closed-form solvers read its parameters.
    f : callable
        f(t), vectorised over a 1-D array of times.
    scale : float or ndarray
        Per design, broadcastable to `shape`: the input per unit mass is f / scale.
    name : str
        The caller's name for the input (``"force"``, ``"trunk"``), quoted in errors.
    what : str
        What f is, for errors (``"value"``, ``"acceleration"``).
    jumps : callable or None
        ``jumps(t0, t1)``: times in (t0, t1) where f jumps, for solvers that
        restart there; None for a continuous input.
    """

    suspension: object
    shape: tuple
    source: object
    f: Callable
    scale: object
    name: str
    what: str
    jumps: Callable | None = None

    @property
    def coefficients(self) -> tuple:
        """m, c, k, k3, c3 broadcast to `shape` (zeros for the cubic terms of a linear suspension)."""
        coef = self.suspension.coefficients(self.shape)
        zero = np.zeros(self.shape)
        return coef + (zero,) * (5 - len(coef))

    @property
    def is_linear(self) -> bool:
        """True for a linear `Suspension` (no cubic terms to integrate)."""
        return isinstance(self.suspension, Suspension)

    @property
    def rates(self) -> tuple:
        """(sigma, q, omega0^2) of the linear part, shape `shape`."""
        return self.suspension.rates(self.shape)

    def eigenvalues(self):
        """Eigenvalues of the linear part, shape ``shape + (2,)``."""
        sigma, q, _ = self.rates
        return closed_form.eigenvalues(sigma, q)

    def input(self, t) -> np.ndarray:
        """f at the times `t`; a non-finite value raises `ValueError` naming the caller's argument."""
        out = np.asarray(self.f(t), float)
        if out.shape != np.shape(t):
            raise ValueError(f"`{self.name}` returned shape {out.shape} for times of shape {np.shape(t)}")
        if not np.all(np.isfinite(out)):
            bad = int(np.flatnonzero(~np.isfinite(out.ravel()))[0])
            raise ValueError(f"the {self.what} of `{self.name}` must be finite, got "
                             f"{float(out.ravel()[bad])} at t = {float(np.ravel(t)[bad])}")
        return out

    def require(self, method: str, condition: bool, needs: str, hint: str = "", error=ValueError) -> None:
        """Raise `error` unless `condition`: method `method` needs `needs`."""
        if not condition:
            raise error(f"method {method!r} needs {needs}, got `{self.name}` = {self.source!r}"
                             + (f" ({hint})" if hint else ""))

    def require_linear(self, method: str) -> None:
        if not self.is_linear:
            raise TypeError(f"method {method!r} needs a linear backpack.Suspension: the cubic model has no "
                            f"closed form (use 'rk4' or 'scipy', or `suspension.linear`)")
