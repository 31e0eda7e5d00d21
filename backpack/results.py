"""The results of a simulation: time series of the pack's motion, one naming convention.

Both results hold ``t``, ``u`` and ``v``: the unknown of the solved equation
and its rate (the displacement for the applied force; the stretch z = x - y
of the suspension for base excitation), shape ``shape + (nt,)``. Everything
else is derived on access, so a large sweep stores only what it computed.
Both index like their design grid.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from . import _validation as check
from .model import CubicSuspension, Suspension
from .trunk import TrunkMotion
from .units import G


@dataclass(frozen=True, eq=False)
class _Trajectory:
    t: np.ndarray
    u: np.ndarray
    v: np.ndarray
    suspension: Suspension | CubicSuspension

    @property
    def shape(self) -> tuple:
        return (self.u if self.u is not None else self.v).shape[:-1]

    def _coefficients(self, what):
        # m, c, k (, k3, c3) with a trailing time axis; both series are needed
        if self.u is None or self.v is None:
            raise ValueError(f"`{what}` needs both u and v, but this response kept only "
                             f"{'v' if self.u is None else 'u'} (see simulate's `keep`)")
        return tuple(x[..., None] for x in self.suspension.coefficients(self.shape))

    @property
    def interface_force(self) -> np.ndarray:
        """k u + c v (+ k3 u^3 + c3 v^3): the force the suspension passes to the trunk, shape ``shape + (nt,)``."""
        m, c, k, *cubic = self._coefficients("interface_force")
        force = k * self.u + c * self.v
        if cubic:
            k3, c3 = cubic
            force = force + k3 * self.u**3 + c3 * self.v**3
        return force

    def __getitem__(self, index):
        """The response of one design or a sub-grid: `index` applies to `shape`, not to time."""
        if not isinstance(index, tuple):
            index = (index,)
        if len(index) > len(self.shape) or any(i is Ellipsis for i in index):
            raise IndexError(f"index {index!r} must address the design axes {self.shape} only")
        design = type(self.suspension)(*(x[index] for x in self.suspension.coefficients(self.shape)))
        pick = (lambda x: None if x is None else x[index])
        return replace(self, u=pick(self.u), v=pick(self.v), suspension=design)


@dataclass(frozen=True, eq=False)
class Response(_Trajectory):
    """Displacement and velocity of every design under an applied force, on a common time grid.

    Attributes
    ----------
    t : ndarray, shape (nt,)
        Times.
    u, v : ndarray, shape ``shape + (nt,)``, or None
        Displacement and velocity, `shape` being the broadcast shape of the
        suspension grid and the initial conditions; None for a series that
        `simulate` was told not to keep.
    suspension : Suspension
    force : callable
        The force F(t) that drove the pack.
    method : str
        The solver that produced `u` and `v`.

    The acceleration `a` and the `interface_force` are derived from `u` and `v`
    each time they are read.
    """

    force: Callable = None
    method: str = ""

    @property
    def a(self) -> np.ndarray:
        """Acceleration (F(t) - c v - k u) / m, shape ``shape + (nt,)``."""
        m = self._coefficients("a")[0]
        return (np.asarray(self.force(self.t), float) - self.interface_force) / m


@dataclass(frozen=True, eq=False)
class BaseResponse(_Trajectory):
    """The pack's response to the trunk's motion, on a common time grid.

    Attributes
    ----------
    t : ndarray, shape (nt,)
        Times, s.
    u, v : ndarray, shape ``shape + (nt,)``
        Relative displacement z = x - y (m) and its rate z' (m/s): the stretch
        of the suspension, measured from the loaded equilibrium. `z` and
        `zdot` are the same arrays under the base-excitation names.
    suspension : Suspension or CubicSuspension
    trunk : TrunkMotion
    method : str

    The remaining outputs are derived on access (shape ``shape + (nt,)``).
    Sign convention: up is positive for every displacement, acceleration and
    force, as for `Response.interface_force`, which here equals -m x'' (the
    pack's weight excluded): when the pack is accelerated upwards the trunk is
    pulled down.
    """

    trunk: TrunkMotion = None
    method: str = ""

    @property
    def z(self) -> np.ndarray:
        """The stretch x - y, m: `u`."""
        return self.u

    @property
    def zdot(self) -> np.ndarray:
        """The stretch rate, m/s: `v`."""
        return self.v

    @property
    def trunk_displacement(self) -> np.ndarray:
        """y(t), m, shape (nt,)."""
        return self.trunk.displacement(self.t)

    @property
    def absolute_displacement(self) -> np.ndarray:
        """x = y + z: the pack's height above its static equilibrium on a still trunk, m."""
        return self.trunk_displacement + self.u

    @property
    def absolute_acceleration(self) -> np.ndarray:
        """x'': the pack's acceleration in the ground frame, m/s^2 (-interface_force / m)."""
        return -self.interface_force / self._coefficients("absolute_acceleration")[0]

    @property
    def weight(self):
        """m g, N, shape `shape` (g = `backpack.units.G`)."""
        return check.scalar_or_array(self.suspension.coefficients(self.shape)[0] * G)

    @property
    def load(self) -> np.ndarray:
        """m (g + x''): the total downward force the pack puts on the trunk, N."""
        return self._coefficients("load")[0] * G - self.interface_force
