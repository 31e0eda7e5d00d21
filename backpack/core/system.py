"""A model as its matrices: the batched state-space system every solver works on.

Every model of the compendium is, or contains, a linear time-invariant system

    x' = A x + B w(t) + G phi(x),    y = C x + D w(t) + y0 + H phi(x),

with the state x, one input w(t) shared by the whole grid of designs, named
outputs y with constant offsets y0, and, for a model with a nonlinear force,
a few nonlinear terms phi(x) of the states entering the rates through G and
the outputs through H (the Lur'e form; `Nonlinearity`). The matrices carry
the grid's shape in front, A of shape ``shape + (n, n)``, B ``shape + (n, p)``,
C ``shape + (q, n)`` and D ``shape + (q, p)``, so one object holds every design
of a sweep. Methods that need linearity refuse a system with a nonlinearity.

The models build their systems (`backpack.core.model.Suspension.system`):
the mass is divided out there, once, and the solvers
(`backpack.core.solvers`) read only A, B and the nonlinearity. A system of
several parts is built by coupling the parts' systems (`interconnect`), so
no model writes a coupled matrix by hand.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

import numpy as np

from .. import _validation as check
from . import closed_form

__all__ = ["LinearSystem", "Nonlinearity", "interconnect", "periodic_response", "periodic_state"]


def _fit(coef, x):
    # a trailing time axis on the state: the coefficients get matching unit axes
    coef = np.asarray(coef)
    return coef.reshape(coef.shape + (1,) * (np.ndim(x) - coef.ndim))


@dataclass(frozen=True, eq=False)
class Nonlinearity:
    """The nonlinear terms phi(x) of a system, and where they enter its rates (G) and outputs (H).

    Attributes
    ----------
    law : callable
        ``law(params, x) -> tuple of r arrays``: the terms phi_1..phi_r from the
        coefficients `params` (each with unit axes appended to broadcast with
        the states) and the states `x` the law reads (a tuple of arrays).
    params : tuple of ndarray
        The law's coefficients, each of the grid's shape.
    G : ndarray, shape ``shape + (n, r)``
        phi's weight in each state's rate.
    H : ndarray, shape ``shape + (q, r)``
        phi's weight in each output.
    slopes : callable
        ``slopes(params, x_abs_max) -> list of ndarray shape + (r, m)``: the
        Jacobians d phi / dx (over the m states the law reads) that bound its
        linearisations while every |x_i| stays below `x_abs_max`; RK4 checks
        its step against the stiffest of A + G J after a run (`tangent`).
    label : str
        What the terms are, for messages (``"cubic terms"``).
    first, size : int
        The law reads the states ``x[first:first + size]`` (a part's place
        in a coupled system); `size` None: every state from `first` on.
    """

    law: Callable
    params: tuple
    G: np.ndarray
    H: np.ndarray
    slopes: Callable
    label: str = "nonlinear terms"
    first: int = 0
    size: int | None = None

    def _own(self, x) -> tuple:
        x = tuple(x)
        return x[self.first:] if self.size is None else x[self.first:self.first + self.size]

    def terms(self, x) -> tuple:
        """phi(x) for the states `x` (a tuple of n arrays, the grid's shape with optional trailing axes)."""
        own = self._own(x)
        return self.law(tuple(_fit(p, own[0]) for p in self.params), own)

    def _weighted(self, weights, phi):
        out = 0.0
        for j, term in enumerate(phi):
            w = weights[..., j]
            if np.any(w):
                out = out + _fit(w, term) * term
        return out

    def rate(self, x) -> tuple:
        """G phi(x): what the terms add to each of the n rates (0.0 for a rate they do not enter)."""
        phi = self.terms(x)
        return tuple(self._weighted(self.G[..., i, :], phi) for i in range(self.G.shape[-2]))

    def rate_function(self, ndim: int) -> Callable:
        """`rate` for states of `ndim` axes, with the coefficients fitted and the zero weights dropped once.

        A solver's inner loop calls the rate four times a step; what does not depend on
        the states is done here, not in every call. The sums are formed in `rate`'s
        order, so both give the same floating-point values.
        """
        def fit(coef):
            coef = np.asarray(coef)
            return coef.reshape(coef.shape + (1,) * (ndim - coef.ndim))

        params = tuple(fit(p) for p in self.params)
        rows = [[(j, fit(self.G[..., i, j])) for j in range(self.G.shape[-1]) if np.any(self.G[..., i, j])]
                for i in range(self.G.shape[-2])]
        law, own = self.law, self._own

        def rate(x) -> tuple:
            phi = law(params, own(x))
            out = []
            for row in rows:
                r = 0.0
                for j, w in row:
                    r = r + w * phi[j]
                out.append(r)
            return tuple(out)

        return rate

    def output(self, row: int, x):
        """H phi(x) for the output of index `row` (0.0 where the terms do not enter it)."""
        return self._weighted(self.H[..., row, :], self.terms(x))

    def tangent(self, A, x_abs_max) -> np.ndarray:
        """The stiffest of the linearisations A + G J over `slopes`, per design: shape ``shape + (n, n)``."""
        own = self._own(x_abs_max)
        width = len(own)
        best, radius = None, None
        for J in self.slopes(self.params, own):
            full = np.zeros(J.shape[:-1] + (A.shape[-1],))
            full[..., self.first:self.first + width] = J
            candidate = A + self.G @ full
            # a term that cancels a linear one (a slack cord's stiffness) leaves rounding, not a slope:
            # a free flight's double zero eigenvalue must stay zero, never a tiny unstable root
            scale = np.abs(A) + np.abs(self.G) @ np.abs(full)
            candidate = np.where(np.abs(candidate) <= 16 * np.finfo(float).eps * scale, 0.0, candidate)
            r = np.abs(np.linalg.eigvals(candidate)).max(axis=-1)
            if best is None:
                best, radius = candidate, r
            else:
                stiffer = r > radius
                best = np.where(stiffer[..., None, None], candidate, best)
                radius = np.maximum(r, radius)
        return best

    def _map(self, f) -> "Nonlinearity":
        return replace(self, params=tuple(f(p, 0) for p in self.params), G=f(self.G, 2), H=f(self.H, 2))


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
    """x' = A x + B w (+ G phi(x)), y = C x + D w + y0 (+ H phi(x)), batched over a grid of designs.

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
        its rates (sigma, q, omega0^2) of `backpack.core.closed_form.rates`,
        computed from the physical coefficients (so the sign of q is reliable
        next to critical damping); the closed forms use them.
    offset : ndarray or None
        y0, the outputs' constant terms, shape ``shape + (q,)``; None for none.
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
    offset: np.ndarray | None = None

    def __post_init__(self):
        A, B, C, D = (np.asarray(x, float) for x in (self.A, self.B, self.C, self.D))
        n, p, q = len(self.states), len(self.inputs), len(self.outputs)
        for name, x, tail in (("A", A, (n, n)), ("B", B, (n, p)), ("C", C, (q, n)), ("D", D, (q, p))):
            if x.ndim < 2 or x.shape[-2:] != tail:
                raise ValueError(f"`{name}` must end in shape {tail} for {n} states, {p} inputs and {q} "
                                 f"outputs, got shape {x.shape}")
        shape = np.broadcast_shapes(A.shape[:-2], B.shape[:-2], C.shape[:-2], D.shape[:-2])
        for name, x in (("A", A), ("B", B), ("C", C), ("D", D)):
            object.__setattr__(self, name, np.broadcast_to(x, shape + x.shape[-2:]))
        if self.offset is not None:
            y0 = np.asarray(self.offset, float)
            if y0.shape[-1:] != (q,):
                raise ValueError(f"`offset` must end in the {q} outputs, got shape {y0.shape}")
            object.__setattr__(self, "offset", np.broadcast_to(y0, shape + (q,)))

    @classmethod
    def from_rows(cls, A, B, C, D, offset=None, **names):
        """Build from nested lists of per-design arrays (``A[i][j]`` broadcastable to the grid).

        `offset`, if given, lists one broadcastable array per output.
        """
        y0 = None if offset is None else np.stack(np.broadcast_arrays(*(np.asarray(x, float) for x in offset)), -1)
        return cls(_stack(A), _stack(B), _stack(C), _stack(D), offset=y0, **names)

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
    def linear(self) -> "LinearSystem":
        """The linear part: the same system without its nonlinear terms."""
        return replace(self, nonlinearity=None)

    @property
    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of A, complex, shape ``shape + (n,)``."""
        if self.oscillator is not None:
            sigma, q, _ = self.oscillator
            return closed_form.eigenvalues(sigma, q)
        return np.linalg.eigvals(self.A)

    def tangent(self, x_abs_max) -> np.ndarray:
        """The stiffest linearisation met while every |x_i| stays below `x_abs_max` (A for a linear system)."""
        return self.A if self.nonlinearity is None else self.nonlinearity.tangent(self.A, x_abs_max)

    # -- the grid ------------------------------------------------------------------------
    def _map(self, f) -> "LinearSystem":
        """The system with `f(array, trailing)` applied to every per-design array (`trailing`: its matrix axes)."""
        return replace(
            self, A=f(self.A, 2), B=f(self.B, 2), C=f(self.C, 2), D=f(self.D, 2),
            offset=None if self.offset is None else f(self.offset, 1),
            oscillator=None if self.oscillator is None else tuple(f(np.asarray(x), 0) for x in self.oscillator),
            nonlinearity=None if self.nonlinearity is None else self.nonlinearity._map(f))

    def broadcast_to(self, shape: tuple) -> "LinearSystem":
        """The same designs broadcast to a larger grid `shape`."""
        shape = tuple(shape)
        if shape == self.shape:
            return self
        try:
            fits = np.broadcast_shapes(self.shape, shape) == shape
        except ValueError:
            fits = False
        if not fits:
            raise ValueError(f"the system's grid of shape {self.shape} does not broadcast to {shape}")

        def f(x, trailing):
            x = np.asarray(x)
            return np.broadcast_to(x, shape + x.shape[x.ndim - trailing:])

        return self._map(f)

    def __getitem__(self, index) -> "LinearSystem":
        """The system of one design or a sub-grid, indexed like an array of shape `shape`."""
        index = index if isinstance(index, tuple) else (index,)
        if len(index) > len(self.shape) or any(i is Ellipsis or i is None for i in index):
            raise IndexError(f"index {index!r} must address the grid's axes {self.shape} only")
        return self._map(lambda x, trailing: np.asarray(x)[index])

    # -- responses -----------------------------------------------------------------------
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
        if self.offset is not None and np.any(self.offset[..., row]):
            out = out + self.offset[..., row, None]
        if self.nonlinearity is not None:
            out = out + self.nonlinearity.output(row, x)
        return np.broadcast_to(out, np.broadcast_shapes(*(np.shape(xj) for xj in x))) if np.ndim(out) == 0 else out


def _block_diagonal(mats, shape):
    rows, cols = sum(m.shape[-2] for m in mats), sum(m.shape[-1] for m in mats)
    out = np.zeros(shape + (rows, cols))
    i = j = 0
    for m in mats:
        out[..., i:i + m.shape[-2], j:j + m.shape[-1]] = m
        i, j = i + m.shape[-2], j + m.shape[-1]
    return out


def interconnect(blocks: dict, connections: dict, inputs: dict, outputs: dict, states=None) -> LinearSystem:
    """One system from several coupled ones: each part's inputs are gains times other parts' outputs.

    Parameters
    ----------
    blocks : dict
        name -> `LinearSystem`, all on the same grid; at most one has a
        nonlinearity.
    connections : dict
        ``(block, input name) -> [(gain, block, output name), ...]``: the
        part's input is the sum of those outputs times their gains (arrays
        that broadcast with the grid).
    inputs : dict
        external input name -> ``[(gain, block, input name), ...]``: where the
        coupled system's inputs enter the parts.
    outputs : dict
        output name -> ``[(gain, block, output name), ...]``; ``block`` None
        names an external input instead (a feedthrough).
    states : sequence of str, optional
        Names of the coupled states (default: the parts' own, in order).

    Returns
    -------
    LinearSystem
        With the states of the parts in the order of `blocks`. The parts'
        inputs solve ``u = K (C x + D u + H phi) + E w``, so an algebraic
        loop through feedthroughs is resolved exactly; it must be well posed
        (I - K D invertible).

    Notes
    -----
    The coupling of state-space systems by their inputs and outputs, as
    python-control's ``interconnect`` builds it (Fuller, Greiner, Moore,
    Murray, van Paassen & Yorke 2021, "The Python Control Systems Library",
    IEEE CDC, doi:10.1109/CDC45484.2021.9683368).
    """
    names = list(blocks)
    parts = [blocks[b] for b in names]
    shape = np.broadcast_shapes(*(p.shape for p in parts))
    parts = [p.broadcast_to(shape) for p in parts]
    state_at, input_at, output_at = {}, {}, {}
    n = p_in = q_out = 0
    for b, part in zip(names, parts):
        state_at[b] = n
        input_at.update({(b, name): p_in + i for i, name in enumerate(part.inputs)})
        output_at.update({(b, name): q_out + i for i, name in enumerate(part.outputs)})
        n, p_in, q_out = n + part.n_states, p_in + len(part.inputs), q_out + len(part.outputs)
    A = _block_diagonal([p.A for p in parts], shape)
    B = _block_diagonal([p.B for p in parts], shape)
    C = _block_diagonal([p.C for p in parts], shape)
    D = _block_diagonal([p.D for p in parts], shape)
    y0 = np.concatenate([np.zeros(shape + (len(p.outputs),)) if p.offset is None else p.offset for p in parts], -1)

    def lookup(table, key, what):
        if key not in table:
            raise ValueError(f"{what} {key!r} is not one of {sorted(table)}")
        return table[key]

    K = np.zeros(shape + (p_in, q_out))
    for (b, name), sources in connections.items():
        i = lookup(input_at, (b, name), "the input")
        for gain, src, out in sources:
            j = lookup(output_at, (src, out), "the output")
            if np.any(y0[..., j]):
                raise ValueError(f"the output {out!r} of {src!r} has a constant term: it cannot drive an input")
            K[..., i, j] += gain
    ext = list(inputs)
    E = np.zeros(shape + (p_in, len(ext)))
    for k, name in enumerate(ext):
        for gain, b, inp in inputs[name]:
            E[..., lookup(input_at, (b, inp), "the input"), k] += gain
    closure = np.linalg.inv(np.eye(p_in) - K @ D)
    KC, E_in = closure @ K @ C, closure @ E
    out_names = list(outputs)
    P = np.zeros(shape + (len(out_names), q_out))
    F = np.zeros(shape + (len(out_names), len(ext)))
    for r, name in enumerate(out_names):
        for gain, b, out in outputs[name]:
            if b is None:
                F[..., r, ext.index(out)] += gain
            else:
                P[..., r, lookup(output_at, (b, out), "the output")] += gain
    nonlinear = [(b, part) for b, part in zip(names, parts) if part.nonlinearity is not None]
    if len(nonlinear) > 1:
        raise ValueError(f"at most one part may have a nonlinearity, got {[b for b, _ in nonlinear]}")
    law = None
    if nonlinear:
        b, part = nonlinear[0]
        g = part.nonlinearity
        r = g.G.shape[-1]
        G_d = np.zeros(shape + (n, r))
        G_d[..., state_at[b]:state_at[b] + part.n_states, :] = g.G
        H_d = np.zeros(shape + (q_out, r))
        H_d[..., output_at[(b, part.outputs[0])]:output_at[(b, part.outputs[0])] + len(part.outputs), :] = g.H
        KH = closure @ K @ H_d
        law = replace(g, G=G_d + B @ KH, H=P @ (H_d + D @ KH), first=state_at[b] + g.first,
                      size=g.size or part.n_states)
    return LinearSystem(A + B @ KC, B @ E_in, P @ (C + D @ KC), P @ D @ E_in + F,
                        states=tuple(states) if states is not None else tuple(s for p in parts for s in p.states),
                        outputs=tuple(out_names), inputs=tuple(ext), nonlinearity=law,
                        offset=(P @ y0[..., None])[..., 0] if np.any(y0) else None)


def periodic_state(system: LinearSystem, t, w) -> tuple:
    """The state at ``t[0]`` of the periodic response of a linear `system` to the samples `w`, taken as one period.

    The DFT of w gives each state's spectrum (i omega I - A)^-1 B W(omega)
    (zero at omega = 0: the mean of a state is not set by a periodic input
    without a mean, and a record's mean is no gait); the inverse DFT's first
    sample is the state. Started there, the response follows the periodic
    solution instead of a transient that light damping takes long to lose.

    Parameters
    ----------
    system : LinearSystem
        Its linear part is used.
    t : array_like, shape (nt,)
        Evenly spaced sample times, s.
    w : array_like, shape (nt,)
        The input on those samples.

    Returns
    -------
    tuple of n arrays of shape ``system.shape``
    """
    if not isinstance(system, LinearSystem):
        raise TypeError(f"`system` must be a backpack LinearSystem, got {type(system).__name__}")
    t, w = check.record(t, "w", w, evenly_spaced=True)
    fs = (t.size - 1) / (t[-1] - t[0])
    f = np.fft.rfftfreq(t.size, 1.0 / fs)[1:]
    W = np.fft.rfft(w)[1:]
    n = system.n_states
    expand = (Ellipsis, None, slice(None), slice(None))
    M = 2j * np.pi * f[:, None, None] * np.eye(n) - system.A[expand]
    X = np.linalg.solve(M, np.broadcast_to(system.B[expand][..., :1], M.shape[:-1] + (1,)).astype(complex))[..., 0]
    X = X * W[:, None]
    # the inverse DFT's first sample: (X_0 + 2 Re sum_k X_k [- X_Nyquist]) / N, with X_0 = 0
    weight = np.full(f.size, 2.0)
    if t.size % 2 == 0:
        weight[-1] = 1.0
    first = np.real(np.sum(weight[:, None] * X, axis=-2))
    return tuple(first[..., i] / t.size for i in range(n))


def periodic_response(system: LinearSystem, t, w, names=None, upsample: int = 1) -> dict:
    """The periodic response of a linear `system` to the samples `w` taken as one period, band-limited.

    The DFT of w (its mean, which no periodic input without a mean sets,
    and its Nyquist bin, whose phase a record does not fix, left out) times
    the frequency response of each state and output gives their spectra; the
    inverse DFT, zero-padded to `upsample` times the samples, gives the
    response between the samples as well: the band-limited (trigonometric)
    interpolant of the periodic solution, the one the record determines.
    Output offsets (``tension``'s T0) are added. It is what a time-stepping
    solver converges to when started on `periodic_state` and driven by the
    same band-limited input, without the stepping.

    Parameters
    ----------
    system : LinearSystem
        Linear (a nonlinearity is refused).
    t : array_like, shape (n,)
        Evenly spaced sample times, s.
    w : array_like, shape (..., n)
        The input on those samples; leading axes broadcast with the grid.
    names : sequence of str, optional
        States and outputs to return (default every state and output).
    upsample : int, optional
        Points per sample interval of the result (default 1).

    Returns
    -------
    dict
        name -> ndarray of shape ``broadcast(shape, w.shape[:-1]) + (n * upsample,)`` on the times
        ``t[0] + i (t[1] - t[0]) / upsample``.

    Examples
    --------
    >>> import numpy as np
    >>> from backpack import Suspension
    >>> t = np.arange(64) / 16.0                                  # 4 s, 1 Hz: four periods
    >>> r = periodic_response(Suspension(1.0, 0.0, 4.0).system("force"), t, np.sin(2 * np.pi * t))
    >>> bool(np.allclose(r["u"], np.sin(2 * np.pi * t) / (4.0 - (2 * np.pi) ** 2)))
    True
    """
    if not isinstance(system, LinearSystem):
        raise TypeError(f"`system` must be a backpack LinearSystem, got {type(system).__name__}")
    if not system.is_linear:
        raise TypeError(f"`periodic_response` needs a linear system: the {system.nonlinearity.label} have no "
                        f"frequency response (use `system.linear`, or a time-stepping method)")
    t = check.times(t, evenly_spaced=True)
    w = check.finite("w", w)
    if w.shape[-1:] != t.shape:
        raise ValueError(f"`w` must end in one sample per time of `t` ({t.size}), got shape {w.shape}")
    upsample = check.positive_int("upsample", upsample)
    names = tuple(system.states) + tuple(system.outputs) if names is None else tuple(names)
    for name in names:
        if name not in system.states and name not in system.outputs:
            raise ValueError(f"`names` may list the states {system.states} and outputs {system.outputs}, "
                             f"got {name!r}")
    n = t.size
    W = np.fft.rfft(w, axis=-1)
    W[..., 0] = 0.0
    if n % 2 == 0:
        W[..., -1] = 0.0
    omega = 2.0 * np.pi * np.fft.rfftfreq(n, (t[-1] - t[0]) / (n - 1))
    expand = (Ellipsis, None, slice(None), slice(None))
    M = 1j * omega[:, None, None] * np.eye(system.n_states) - system.A[expand]
    X = np.linalg.solve(M, np.broadcast_to(system.B[expand][..., :1], M.shape[:-1] + (1,)).astype(complex))[..., 0]
    shape = np.broadcast_shapes(system.shape, w.shape[:-1])
    X = X * W[..., :, None]                                       # shape + (nf, n_states)
    out = {}
    for name in names:
        if name in system.states:
            spectrum = X[..., system.states.index(name)]
            offset = 0.0
        else:
            row = system.outputs.index(name)
            spectrum = np.einsum("...j,...fj->...f", system.C[..., row, :], X) + system.D[..., row, 0][..., None] * W
            offset = 0.0 if system.offset is None else system.offset[..., row, None]
        values = np.fft.irfft(spectrum, n * upsample, axis=-1) * upsample + offset
        out[name] = np.broadcast_to(values, shape + values.shape[-1:])
    return out
