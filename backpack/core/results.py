"""The results of a simulation: the states of the designs' system on a time grid, one name per quantity.

`Response` (a force on the pack) holds the displacement ``u`` and velocity
``v``; `BaseResponse` (the pack on a moving trunk) the stretch ``z`` = x - y
of the suspension and its rate ``zdot``; arrays of shape ``shape + (nt,)``.
Every other quantity is an output of the designs' system,
``C x + D w (+ h(x))`` (`backpack.system.LinearSystem.output`), derived on
access, so a large sweep stores only what it computed. Both index like their
design grid.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from .. import _validation as check
from .. import compat
from .model import CubicSuspension, Suspension
from .trunk import TrunkMotion
from .units import G


class _Trajectory:
    """What both results share: the states, the system they belong to, indexing."""

    DRIVE = ""
    STATES = ()

    @property
    def _states(self) -> tuple:
        return tuple(getattr(self, name) for name in self.STATES)

    @property
    def shape(self) -> tuple:
        x = next(x for x in self._states if x is not None)
        return x.shape[:-1]

    @property
    def system(self):
        """The designs' `backpack.system.LinearSystem`, broadcast to `shape`."""
        return self.suspension.system(self.DRIVE, self.shape)

    def output(self, name: str) -> np.ndarray:
        """The system's output `name` over time, shape ``shape + (nt,)`` (both states are needed)."""
        missing = [n for n, x in zip(self.STATES, self._states) if x is None]
        if missing:
            kept = [n for n in self.STATES if n not in missing]
            raise ValueError(f"`{name}` needs both {' and '.join(self.STATES)}, but this response kept only "
                             f"{', '.join(kept)} (see `keep`)")
        return self.system.output(name, self._states, self._input())

    def _input(self):
        return None

    @property
    def interface_force(self) -> np.ndarray:
        """The force the suspension passes to the trunk, k x0 + c x1 (+ the cubic terms), shape ``shape + (nt,)``."""
        return self.output("interface_force")

    def __getitem__(self, index):
        """The response of one design or a sub-grid: `index` applies to `shape`, not to time."""
        if not isinstance(index, tuple):
            index = (index,)
        if len(index) > len(self.shape) or any(i is Ellipsis for i in index):
            raise IndexError(f"index {index!r} must address the design axes {self.shape} only")
        design = type(self.suspension)(*(x[index] for x in self.suspension.parameters(self.shape)))
        pick = (lambda x: None if x is None else x[index])
        return replace(self, suspension=design, **{name: pick(getattr(self, name)) for name in self.STATES})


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
    suspension : Suspension or CubicSuspension
    force : callable
        The force F(t) that drove the pack.
    method : str
        The solver that produced `u` and `v`.

    The acceleration `a` and the `interface_force` are outputs of the
    system, derived from `u`, `v` and F each time they are read.
    """

    t: np.ndarray
    u: np.ndarray
    v: np.ndarray
    suspension: Suspension | CubicSuspension
    force: Callable = None
    method: str = ""

    DRIVE = "force"
    STATES = ("u", "v")

    def _input(self):
        return np.asarray(self.force(self.t), float)

    @property
    def a(self) -> np.ndarray:
        """Acceleration (F(t) - c v - k u) / m, shape ``shape + (nt,)``."""
        return self.output("a")


@dataclass(frozen=True, eq=False)
class BaseResponse(_Trajectory):
    """The pack's response to the trunk's motion, on a common time grid.

    Attributes
    ----------
    t : ndarray, shape (nt,)
        Times, s.
    z, zdot : ndarray, shape ``shape + (nt,)``, or None
        The stretch z = x - y of the suspension (m), measured from the loaded
        equilibrium, and its rate z' (m/s).
    suspension : Suspension or CubicSuspension
    trunk : TrunkMotion
    method : str

    The remaining outputs are derived on access (shape ``shape + (nt,)``).
    Sign convention: up is positive for every displacement, acceleration and
    force, as for `Response.interface_force`, which here equals -m x'' (the
    pack's weight excluded): when the pack is accelerated upwards the trunk is
    pulled down.
    """

    t: np.ndarray
    z: np.ndarray
    zdot: np.ndarray
    suspension: Suspension | CubicSuspension
    trunk: TrunkMotion = None
    method: str = ""

    DRIVE = "trunk"
    STATES = ("z", "zdot")

    @property
    def u(self) -> np.ndarray:
        """Former name of `z` (deprecated)."""
        return compat.attribute(self, "u")

    @property
    def v(self) -> np.ndarray:
        """Former name of `zdot` (deprecated)."""
        return compat.attribute(self, "v")

    @property
    def trunk_displacement(self) -> np.ndarray:
        """y(t), m, shape (nt,)."""
        return self.trunk.displacement(self.t)

    @property
    def absolute_displacement(self) -> np.ndarray:
        """x = y + z: the pack's height above its static equilibrium on a still trunk, m."""
        return self.trunk_displacement + self.z

    @property
    def absolute_acceleration(self) -> np.ndarray:
        """x'': the pack's acceleration in the ground frame, m/s^2 (-interface_force / m)."""
        return self.output("absolute_acceleration")

    @property
    def weight(self):
        """m g, N, shape `shape` (g = `backpack.units.G`)."""
        return check.scalar_or_array(self.suspension.parameters(self.shape)[0] * G)

    @property
    def load(self) -> np.ndarray:
        """m (g + x''): the total downward force the pack puts on the trunk, N."""
        m = self.suspension.parameters(self.shape)[0][..., None]
        return m * G - self.interface_force
