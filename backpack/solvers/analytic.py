"""The closed-form solvers: ``"analytic"`` (a sum of sinusoids) and ``"exact"`` (the true square wave).

``"analytic"`` -- the paper's Eq. (2)-(3), corrected: the steady state of each
sinusoid of the input (each odd harmonic b_n sin(n t) of `SquareWave(harmonics=N)`,
or each term of a `HarmonicTrunk`), secular terms at undamped resonance, plus
the free response that meets the initial conditions, for every damping regime
(`backpack.closed_form.sinusoid_response`, `forced_response`). That replaces
the paper's underdamped-only ``A cos + B sin``.

``"exact"`` -- propagation over each half period of `SquareWave()`: there the
input is a constant, so the motion is the static deflection plus the free
response from the state at the start of that half period (the closed form of
the matrix exponential). The state is carried from one switching time to the
next, and every sample is then evaluated from the switch that precedes it. Up
to rounding this is the exact solution; it is the reference that the series
and RK4 are measured against.
"""
from __future__ import annotations

import numpy as np

from .. import closed_form
from ..forcing import SquareWave
from ..trunk import HarmonicTrunk


def solve(problem, t, u0, v0, keep):
    """Method ``"analytic"``: a truncated `SquareWave` series or a `HarmonicTrunk`, linear designs."""
    problem.require_linear("analytic")
    src = problem.source
    scale = np.asarray(problem.scale, float)[..., None]
    if isinstance(src, HarmonicTrunk):
        # f = y'' = sum of -omega^2 A sin(omega t + phi)
        omega, phase, amplitude = src.omega, src.phase, -src.omega ** 2 * src.amplitude / scale
    else:
        on_trunk = problem.name == "trunk"
        hint = ("use 'rk4' or 'scipy' for a sampled signal" if on_trunk else
                "use method='exact' for the exact square wave" if isinstance(src, SquareWave) else "")
        problem.require("analytic", isinstance(src, SquareWave) and not src.is_exact,
                        "a HarmonicTrunk" if on_trunk else "a truncated series, `force=SquareWave(harmonics=N)`",
                        hint, error=TypeError if on_trunk else ValueError)
        omega, phase, amplitude = src.harmonic_numbers, 0.0, src.coefficients / scale
    sigma, q, w2 = problem.rates
    particular = closed_form.sinusoid_response(sigma, w2, amplitude, omega, phase, t)
    return closed_form.forced_response(sigma, q, w2, particular, np.broadcast_to(u0, problem.shape),
                                       np.broadcast_to(v0, problem.shape), t)


def solve_exact(problem, t, u0, v0, keep):
    """Method ``"exact"``: the exact square wave `SquareWave()`, linear designs."""
    problem.require_linear("exact")
    src = problem.source
    problem.require("exact", isinstance(src, SquareWave) and src.is_exact,
                    "the exact square wave, `force=SquareWave()` (harmonics=None)",
                    "use method='analytic' for a truncated series" if isinstance(src, SquareWave) else "")
    sigma, q, w2 = problem.rates
    scale = np.broadcast_to(np.asarray(problem.scale, float), problem.shape)

    starts = np.concatenate(([t[0]], src.discontinuities(t[0], t[-1])))
    # level of the input on each piece, read at its midpoint to avoid the jump itself
    ends = np.append(starts[1:], t[-1] if t[-1] > starts[-1] else starts[-1] + src.half_period)
    level = problem.input(0.5 * (starts + ends))

    u_start = np.empty(problem.shape + starts.shape)
    v_start = np.empty(problem.shape + starts.shape)
    u_start[..., 0] = u0
    v_start[..., 0] = v0
    for j in range(1, starts.size):
        us = level[j - 1] / (scale * w2)
        du, dv = closed_form.free_response(sigma, q, w2, u_start[..., j - 1] - us, v_start[..., j - 1],
                                           starts[j] - starts[j - 1])
        u_start[..., j] = us + du
        v_start[..., j] = dv

    piece = np.searchsorted(starts, t, side="right") - 1
    us = level[piece] / (scale * w2)[..., None]
    du, dv = closed_form.free_response(sigma[..., None], q[..., None], w2[..., None],
                                       u_start[..., piece] - us, v_start[..., piece], t - starts[piece])
    return us + du, dv
