"""A model as its matrices: the batched state-space system every solver works on.

Every model of the compendium is, or contains, a linear time-invariant system

    x' = A x + B w(t) (+ g(x)),    y = C x + D w(t) (+ h(x)),

with the state x, one input w(t) shared by the whole grid of designs, and
named outputs y. The matrices carry the grid's shape in front,
A of shape ``shape + (n, n)``, B ``shape + (n, p)``, C ``shape + (q, n)`` and
D ``shape + (q, p)``, so one object holds every design of a sweep. A model
with a nonlinear force (the cubic suspension) adds its `Nonlinearity`, g and
h, to the linear part; methods that need linearity refuse it.

The models build their systems (`backpack.model.Suspension.system`): the
mass is divided out there, once, and the solvers (`backpack.solvers`) read
only A and B.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .. import _validation as check
from .. import compat
from . import closed_form


@dataclass(frozen=True, eq=False)
class Nonlinearity:
    """The nonlinear terms of a system: what they add to the rate, to the outputs, and their steepest slope.

    Each callable takes the state as a tuple of n arrays (one per state, each
    broadcastable with the grid's shape, possibly with trailing time axes).

    Attributes
    ----------
    rate : callable
        ``rate(x) -> tuple of n arrays``: g(x), added to A x + B w.
    output : callable
        ``output(name, x) -> array or 0.0``: h(x) for the output `name`.
    tangent : callable
        ``tangent(x_abs_max) -> ndarray shape + (n, n)``: the steepest
        linearisation A + dg/dx met with every |x_i| up to `x_abs_max`, for a
        solver's stability check after the run.
    label : str
        What the terms are, for messages (``"cubic terms"``).
    """

    rate: Callable
    output: Callable
    tangent: Callable
    label: str = "nonlinear terms"


def _stack(rows):
    """Square or rectangular matrices from nested lists of broadcastable arrays, grid axes first."""
    shape = np.broadcast_shapes(*(np.shape(x) for row in rows for x in row))
    out = np.empty(shape + (len(rows), len(rows[0])))
    for i, row in enumerate(rows):
        for j, x in enumerate(row):
            out[..., i, j] = x
    return out


@dataclass(frozen=True, eq=False)
class LinearSystem:
    """x' = A x + B w (+ g(x)), y = C x + D w (+ h(x)), batched over a grid of designs.

    Attributes
    ----------
    A, B, C, D : ndarray
        Shapes ``shape + (n, n)``, ``shape + (n, p)``, ``shape + (q, n)``,
        ``shape + (q, p)``.
    states : tuple of str
        The n state names, in order (``("u", "v")`` for a forced pack,
        ``("z", "zdot")`` for the stretch of a suspension on a moving trunk).
    outputs : tuple of str
        The q output names.
    inputs : tuple of str
        The p input names.
    nonlinearity : Nonlinearity or None
        Nonlinear terms; None for a linear system.
    oscillator : tuple or None
        For a single damped oscillator in the states (displacement, rate):
        its rates (sigma, q, omega0^2) of `backpack.closed_form.rates`,
        computed from the physical coefficients (so the sign of q is reliable
        next to critical damping); the closed forms use them.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple
    outputs: tuple
    inputs: tuple = ("w",)
    nonlinearity: Nonlinearity | None = None
    oscillator: tuple | None = None

    def __post_init__(self):
        A, B, C, D = (np.asarray(x, float) for x in (self.A, self.B, self.C, self.D))
        n, p, q = len(self.states), len(self.inputs), len(self.outputs)
        for name, x, tail in (("A", A, (n, n)), ("B", B, (n, p)), ("C", C, (q, n)), ("D", D, (q, p))):
            if x.ndim < 2 or x.shape[-2:] != tail:
                raise ValueError(f"`{name}` must end in shape {tail} for {n} states, {p} inputs and {q} "
                                 f"outputs, got shape {x.shape}")
        shape = np.broadcast_shapes(A.shape[:-2], B.shape[:-2], C.shape[:-2], D.shape[:-2])
        for name, x in (("A", A), ("B", B), ("C", C), ("D", D)):
            x = np.broadcast_to(x, shape + x.shape[-2:])
            object.__setattr__(self, name, x)

    @classmethod
    def from_rows(cls, A, B, C, D, **names):
        """Build from nested lists of per-design arrays (``A[i][j]`` broadcastable to the grid)."""
        return cls(_stack(A), _stack(B), _stack(C), _stack(D), **names)

    @property
    def shape(self) -> tuple:
        """The grid's shape (``()`` for one design)."""
        return self.A.shape[:-2]

    @property
    def n_states(self) -> int:
        return len(self.states)

    @property
    def is_linear(self) -> bool:
        return self.nonlinearity is None

    @property
    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of A, complex, shape ``shape + (n,)`` (the former call ``eigenvalues()`` warns)."""
        if self.oscillator is not None:
            sigma, q, _ = self.oscillator
            value = closed_form.eigenvalues(sigma, q)
        else:
            value = np.linalg.eigvals(self.A)
        return compat.called_property(self, "eigenvalues", value)

    def frequency_response(self, omega, output: str | None = None, input: int = 0) -> np.ndarray:
        """C (i omega I - A)^-1 B + D at the angular frequencies `omega` (rad/s), batched.

        Returns
        -------
        ndarray of complex
            With `output` named: the response of that output to input
            `input`, shape ``shape + omega.shape``. Without: every output and
            input, shape ``shape + omega.shape + (q, p)``.
        """
        w = np.asarray(omega, float)
        expand = (Ellipsis,) + (None,) * w.ndim + (slice(None), slice(None))
        eye = np.eye(self.n_states)
        M = 1j * w[..., None, None] * eye - self.A[expand]
        if output is None:
            return self.C[expand] @ np.linalg.solve(M, self.B[expand].astype(complex)) + self.D[expand]
        row = self.output_index(output)
        X = np.linalg.solve(M, self.B[expand][..., input:input + 1].astype(complex))
        return (self.C[expand][..., row:row + 1, :] @ X)[..., 0, 0] + self.D[expand][..., row, input]

    def output_index(self, name: str) -> int:
        check.choice("output", name, self.outputs)
        return self.outputs.index(name)

    def output(self, name: str, x, w=None) -> np.ndarray:
        """The output `name` from the states `x` (a tuple of n arrays, shape ``shape + (nt,)``) and the input.

        `w` is the input's values on the same times, shape (nt,); it may be
        left out for an output that does not depend on it (D = 0).
        """
        row = self.output_index(name)
        C, D = self.C[..., row, :], self.D[..., row, :]
        out = 0.0
        for j, xj in enumerate(x):
            cj = C[..., j]
            if np.any(cj):
                out = out + cj[..., None] * xj
        if np.any(D):
            if w is None:
                raise ValueError(f"the output {name!r} needs the input's values")
            out = out + D[..., 0, None] * np.asarray(w, float)
        if self.nonlinearity is not None:
            out = out + self.nonlinearity.output(name, x)
        return np.broadcast_to(out, np.broadcast_shapes(*(np.shape(xj) for xj in x))) if np.ndim(out) == 0 else out
