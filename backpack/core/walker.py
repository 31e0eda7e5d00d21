"""The walker and the pack: two masses, so the pack can change how the body moves; a suspension that can go slack.

The body, of mass M, rides on the legs (stiffness k_leg, damping c_leg) and
is driven by the gait: a force per unit body mass w(t) (m/s^2) that the legs
apply besides their passive spring and damper. The pack, of mass m, hangs
from the body on the suspension (k, c). With y the body's height and
z = x - y the stretch of the suspension (x the pack's height), both from the
static equilibrium under the weights, the linear model is

    M y'' = M w - k_leg y - c_leg y' + (k z + c z'),
    m x'' = -(k z + c z'),

one more model on the core (`backpack.system.LinearSystem`, state
(y, y', z, z'), input w), solved by any method of `backpack.solvers.METHODS`.
The outputs follow the core's sign convention (up positive):
``interface_force`` = k z + c z' is the suspension's pull on the body beyond
the static weight (as for `backpack.simulate_base`), ``leg_force`` = M y'' +
m x'' the ground's force beyond the weight M g + m g.

A cord or spring suspension can only pull. Its tension is

    T = max(0, T0 + k e + c e'),    e = -z the suspension's extension,

T0 the static pre-tension that holds the load (m g for a hanging load).
`Walker(..., slack=True)` adds the difference max(0, -(T0 - k z - c z')) to
the linear model as a `backpack.system.Nonlinearity`; where the linear
tension never reaches zero the two models are the same.

`calibrate` chooses w from a measured lower-back acceleration: the input that
makes the body without a pack reproduce it, in the frequency domain over the
walking band. `base_slack_system` is the one-mass base-excitation model of
`backpack.simulate_base` with the same slack suspension.

References
----------
.. [1] Ackerman, J. & Seipel, J. (2014). J. Biomech. 47, 1922-1927: walking
   with an elastically suspended load.
.. [2] Foissac, M. et al. (2009). Characterization of the mechanical
   properties of backpacks and their influence on the energetics of walking.
   J. Biomech. 42(2), 125-130. doi:10.1016/j.jbiomech.2008.10.012
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .. import _validation as check
from .. import compat
from .model import Suspension, freeze_fields
from .solvers import METHODS
from .solvers.contract import Problem
from .system import LinearSystem, Nonlinearity
from .trunk import SampledTrunk
from .units import G

@dataclass(frozen=True)
class PublishedValue:
    """A published walking value: the number, its published range, unit, and where it is printed."""

    value: float
    low: float
    high: float
    unit: str
    source: str


#: The body of the model, from published walking values. The leg values come
#: from barefoot racewalkers (the closest verified value to walking), the mass
#: from walkers measured at 1.25-1.75 m/s; the range is what the notebook sweeps.
WALKING_VALUES = {
    "M": PublishedValue(68.2, 61.4, 75.0, "kg", "body mass 68.2 +- 6.8 kg (mean +- SD) of eight walkers, abstract of "
                        "'The fundamental property of human leg during walking: linearity and nonlinearity', "
                        "IEEE Trans. Neural Syst. Rehabil. Eng."),
    "k_leg": PublishedValue((10800.0 + 12900.0) / 2, 10800.0, 12900.0, "N/m", "leg-foot compression stiffness 10.8-12.9 kN/m of "
                            "barefoot racewalkers and runners (the middle of the range), abstract of J. Biomech. "
                            "42(15), 2472-2478 (2009), footfall surface compliance"),
    "zeta_leg": PublishedValue(0.006, 0.006, 0.06, "", "average leg damping factor about 0.6 % for racewalkers and "
                               "6 % for runners, read as a damping ratio, same abstract"),
}

#: state names, in order: the body's height and rate, the suspension's stretch and rate
STATES = ("y", "ydot", "z", "zdot")
OUTPUTS = ("body_acceleration", "pack_acceleration", "interface_force", "leg_force", "tension_change")


@dataclass(frozen=True, eq=False, repr=False)
class Walker:
    """A walker of mass M on damped legs carrying a pack of mass m on a suspension; a grid of designs.

    Parameters
    ----------
    M : float or array_like
        Body mass, kg, > 0.
    c_leg, k_leg : float or array_like
        The legs' vertical damping (N s/m, >= 0) and stiffness (N/m, > 0).
    m : float or array_like
        Pack mass, kg, > 0.
    c, k : float or array_like
        The suspension's damping (N s/m, >= 0) and stiffness (N/m, > 0).
    pretension : float or array_like, optional
        The suspension's static tension T0, N, >= 0; default m g (a hanging
        load).
    slack : bool, optional
        True: the suspension can only pull (tension max(0, T0 + k e + c e')).
        False (default): the linear model, which also pushes.

    The fields broadcast against each other like `backpack.Suspension`'s.
    """

    M: float | np.ndarray
    c_leg: float | np.ndarray
    k_leg: float | np.ndarray
    m: float | np.ndarray
    c: float | np.ndarray
    k: float | np.ndarray
    pretension: float | np.ndarray | None = None
    slack: bool = False

    FIELDS = {"M": check.positive, "c_leg": check.nonnegative, "k_leg": check.positive, "m": check.positive,
              "c": check.nonnegative, "k": check.positive, "pretension": check.nonnegative}

    def __post_init__(self):
        if not isinstance(self.slack, (bool, np.bool_)):
            raise TypeError(f"`slack` must be True or False, got {self.slack!r}")
        if self.pretension is None:
            object.__setattr__(self, "pretension", np.asarray(self.m, float) * G)
        freeze_fields(self, self.FIELDS)

    @property
    def shape(self) -> tuple:
        return self._shape

    def parameters(self, shape: tuple | None = None) -> tuple:
        """(M, c_leg, k_leg, m, c, k, T0) as float arrays broadcast to `shape` (default `shape`)."""
        shape = self._shape if shape is None else shape
        return tuple(np.broadcast_to(np.asarray(getattr(self, n), float), shape) for n in self.FIELDS)

    def coefficients(self, shape: tuple | None = None) -> tuple:
        """Former name of `parameters` (deprecated)."""
        return compat.attribute(self, "coefficients")(shape)

    @property
    def linear(self) -> "Walker":
        """The same designs with a suspension that also pushes."""
        return replace(self, slack=False)

    @property
    def body(self) -> Suspension:
        """The body without a pack, as the core's one-mass model: Suspension(M, c_leg, k_leg)."""
        return Suspension(self.M, self.c_leg, self.k_leg)

    def __getitem__(self, index):
        fields = self.parameters()
        return Walker(*(x[index] for x in fields), slack=self.slack)

    def modal_frequencies(self) -> np.ndarray:
        """The two undamped natural frequencies (Hz), ascending, on a last axis of length 2.

        The closed form of the two-mass eigenproblem det(K - omega^2 M) = 0 with
        M = diag(M, m) and K = [[k_leg + k, -k], [-k, k]] in the absolute
        coordinates (y, x): omega^4 M m - omega^2 (k M + (k_leg + k) m) + k_leg k = 0.
        """
        M, _, kl, m, _, k, _ = self.parameters()
        b = k * M + (kl + k) * m
        root = np.sqrt(b * b - 4.0 * M * m * kl * k)
        low = 2.0 * kl * k / (b + root)          # the small root without cancellation
        high = (b + root) / (2.0 * M * m)
        return np.sqrt(np.stack([low, high], -1)) / (2.0 * np.pi)

    def system(self, shape: tuple | None = None) -> LinearSystem:
        """The state-space system of these designs: states (y, y', z, z'), input w, the `OUTPUTS`."""
        M, cl, kl, m, c, k, T0 = self.parameters(shape)
        zero, one = np.zeros_like(M), np.ones_like(M)
        both = 1.0 / m + 1.0 / M
        body_rate = [-kl / M, -cl / M, k / M, c / M]
        A = [[zero, one, zero, zero],
             body_rate,
             [zero, zero, zero, one],
             [kl / M, cl / M, -k * both, -c * both]]
        B = [[zero], [one], [zero], [-one]]
        C = [body_rate,
             [zero, zero, -k / m, -c / m],
             [zero, zero, k, c],
             [-kl, -cl, zero, zero],
             [zero, zero, -k, -c]]
        D = [[one], [zero], [zero], [M], [zero]]
        extra = _slack_terms(M, m, c, k, T0, _walker_tangent(M, cl, kl, m, c, k)) if self.slack else None
        return LinearSystem.from_rows(A, B, C, D, states=STATES, outputs=OUTPUTS, inputs=("gait",),
                                      nonlinearity=extra)

    def __repr__(self) -> str:
        kind = "slack" if self.slack else "linear"
        if not self.shape:
            fields = ", ".join(f"{n}={float(getattr(self, n)):g}" for n in self.FIELDS)
            return f"Walker({fields}, {kind})"
        return f"Walker(grid of shape {self.shape}, {kind})"


def _fit(coef, x):
    # a trailing time axis on the state: the coefficients get matching unit axes
    return coef.reshape(coef.shape + (1,) * (np.ndim(x) - coef.ndim))


def _slack_terms(M, m, c, k, T0, tangent_matrix):
    """What a suspension that cannot push adds to the linear model, as a `Nonlinearity`.

    The linear tension is T0 - (k z + c z'); where it is negative the cord is
    slack and the force is zero, so the difference s = max(0, k z + c z' - T0)
    is added back: up on the pack, down on the body (absent for a one-mass
    model, M = inf).
    """
    body = M is not None

    def excess(x):
        z, zdot = x[-2], x[-1]
        return np.maximum(0.0, _fit(k, z) * z + _fit(c, zdot) * zdot - _fit(T0, z))

    def rate(x):
        s = excess(x)
        if not body:
            return 0.0, s / _fit(m, s)
        return 0.0, -s / _fit(M, s), 0.0, s * (1.0 / _fit(m, s) + 1.0 / _fit(M, s))

    def output(name, x):
        s = excess(x)
        if name == "interface_force":
            return -s
        if name in ("pack_acceleration", "absolute_acceleration"):
            return s / _fit(m, s)
        if name == "body_acceleration":
            return -s / _fit(M, s)
        if name == "tension_change":
            return s
        return 0.0

    def tangent(x_abs_max):
        return tangent_matrix

    return Nonlinearity(rate, output, tangent, "slack suspension")


def _walker_tangent(M, cl, kl, m, c, k):
    """The stiffer of the taut and the slack linearisation, per design (for RK4's stability check)."""
    both = 1.0 / m + 1.0 / M
    zero, one = np.zeros_like(M), np.ones_like(M)

    def matrix(kk, cc):
        rows = [[zero, one, zero, zero], [-kl / M, -cl / M, kk / M, cc / M], [zero, zero, zero, one],
                [kl / M, cl / M, -kk * both, -cc * both]]
        return np.stack([np.stack(r, -1) for r in rows], -2)

    taut, slack = matrix(k, c), matrix(zero, zero)
    radius = [np.abs(np.linalg.eigvals(a)).max(axis=-1) for a in (taut, slack)]
    return np.where((radius[0] >= radius[1])[..., None, None], taut, slack)


def base_slack_system(suspension: Suspension, pretension=None, shape: tuple | None = None) -> LinearSystem:
    """The one-mass model on a given trunk (`backpack.simulate_base`'s system) with a suspension that can go slack."""
    if not isinstance(suspension, Suspension):
        raise TypeError(f"`suspension` must be a backpack.Suspension, got {type(suspension).__name__}")
    shape = suspension.shape if shape is None else shape
    m, c, k = suspension.parameters(shape)
    T0 = m * G if pretension is None else np.broadcast_to(check.nonnegative("pretension", pretension), shape)
    linear = suspension.system("trunk", shape)
    return replace(linear, nonlinearity=_slack_terms(None, m, c, k, np.asarray(T0, float), linear.A))


@dataclass(frozen=True, eq=False)
class WalkerResponse:
    """The states of every design over time, and the outputs derived from them.

    Attributes
    ----------
    t : ndarray, shape (nt,)
    y, ydot, z, zdot : ndarray, shape ``shape + (nt,)``
        Body height (m) and rate (m/s) from the loaded equilibrium; the
        suspension's stretch z = x - y (m) and its rate.
    system : LinearSystem
    gait : ndarray, shape (nt,)
        The input w at the times `t`, m/s^2.
    pretension : ndarray, shape `shape`
        T0, N.
    method : str
    """

    t: np.ndarray
    y: np.ndarray
    ydot: np.ndarray
    z: np.ndarray
    zdot: np.ndarray
    system: LinearSystem
    gait: np.ndarray
    pretension: np.ndarray
    method: str = ""

    def output(self, name: str) -> np.ndarray:
        return self.system.output(name, (self.y, self.ydot, self.z, self.zdot), self.gait)

    @property
    def body_acceleration(self):
        """y'', m/s^2."""
        return self.output("body_acceleration")

    @property
    def pack_acceleration(self):
        """x'', m/s^2."""
        return self.output("pack_acceleration")

    @property
    def interface_force(self):
        """The suspension's pull on the body beyond the pack's weight, up positive, N."""
        return self.output("interface_force")

    @property
    def leg_force(self):
        """The ground's force beyond the weights, M y'' + m x'', N."""
        return self.output("leg_force")

    @property
    def tension(self):
        """The suspension's tension, N: T0 - (k z + c z'), negative where a linear suspension pushes, 0 where slack.

        For a slack suspension it is max(0, T0 - (k z + c z')) evaluated as
        such, so a slack instant reads exactly 0 (not a rounding error of it).
        """
        linear = replace(self.system, nonlinearity=None).output("tension_change", (self.y, self.ydot, self.z, self.zdot))
        tension = self.pretension[..., None] + linear
        return tension if self.system.is_linear else np.maximum(0.0, tension)

    @property
    def input_power(self):
        """The gait's power into the body, M w y', W."""
        M = self.system.D[..., 3, 0]
        return M[..., None] * self.gait * self.ydot


def simulate_walker(walker: Walker, t, gait, y0=0.0, ydot0=0.0, z0=0.0, zdot0=0.0, method: str = "rk4"):
    """The walker and pack(s) under the gait input `gait`, from the state at ``t[0]``.

    Parameters
    ----------
    walker : Walker
    t : array_like, shape (nt,)
        Output times, s (evenly spaced for ``"rk4"``).
    gait : TrunkMotion or callable
        The gait input w(t), m/s^2: a signal whose ``acceleration`` is w (a
        `SampledTrunk` of kind ``"acceleration"``, as `calibrate` returns; it
        offers the exact method its spline pieces) or a plain vectorised callable.
    y0, ydot0, z0, zdot0 : float or array_like
        The initial state, broadcast with the designs.
    method : {"rk4", "exact", "scipy"}

    Returns
    -------
    WalkerResponse
    """
    if not isinstance(walker, Walker):
        raise TypeError(f"`walker` must be a backpack.walker.Walker, got {type(walker).__name__}")
    check.choice("method", method, METHODS)
    t = check.times(t)
    x0 = tuple(check.finite(n, x) for n, x in zip(("y0", "ydot0", "z0", "zdot0"), (y0, ydot0, z0, zdot0)))
    shape = np.broadcast_shapes(walker.shape, *(np.shape(x) for x in x0))
    system = walker.system(shape)
    signal, source = _signal(gait)
    if hasattr(source, "check_covers"):
        source.check_covers(t)
    problem = Problem(system, signal, source, "gait", "value",
                      {"pieces": ("a sampled gait input (`calibrate`'s, a SampledTrunk of kind 'acceleration')", ""),
                       "sinusoids": ("a sum of sinusoids", "use 'exact', 'rk4' or 'scipy'")}, TypeError)
    x = METHODS[method](problem, t, x0, STATES)
    T0 = walker.parameters(shape)[-1]
    return WalkerResponse(t, *x, system=system, gait=problem.input(t), pretension=np.asarray(T0), method=method)


def simulate_base_slack(suspension: Suspension, t, trunk, z0=0.0, zdot0=0.0, pretension=None, method: str = "rk4"):
    """The one-mass model on the trunk `trunk` with a slack suspension, from (z0, zdot0): (z, zdot, system)."""
    check.choice("method", method, METHODS)
    t = check.times(t)
    x0 = (check.finite("z0", z0), check.finite("zdot0", zdot0))
    system = base_slack_system(suspension, pretension, np.broadcast_shapes(suspension.shape, *(x.shape for x in x0)))
    trunk.check_covers(t)
    problem = Problem(system, trunk.input(), trunk, "trunk", "acceleration", {}, TypeError)
    z, zdot = METHODS[method](problem, t, x0, ("z", "zdot"))
    return z, zdot, system


def periodic_state(system: LinearSystem, t, w) -> tuple:
    """The state at ``t[0]`` of the periodic response of a linear `system` to the samples `w`, taken as one period.

    The DFT of w gives each state's spectrum (i omega I - A)^-1 B W(omega)
    (zero at omega = 0: the mean of a state is not set by a periodic input
    without a mean, and a record's mean is no gait); the inverse DFT's first
    sample is the state. Started there, the response follows the periodic
    solution instead of a transient that light damping takes long to lose.

    Returns
    -------
    tuple of n arrays of shape ``system.shape``
    """
    t = check.times(t, evenly_spaced=True)
    w = check.samples("w", w)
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


def _signal(gait):
    if hasattr(gait, "input") and hasattr(gait, "acceleration"):
        return gait.input(), gait
    if callable(gait):
        return gait, gait
    raise TypeError(f"`gait` must be a sampled signal (SampledTrunk) or a callable w(t), got {gait!r}")


# -- calibration on a measured recording ---------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Calibration:
    """The gait input that makes the body without a pack move as measured.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Sample times, s.
    measured : ndarray
        The measured acceleration restricted to the walking band, m/s^2.
    gait : SampledTrunk
        The input w on the samples (kind ``"acceleration"``), m/s^2.
    y0, ydot0 : float
        The body's state at ``t[0]`` on the periodic solution.
    band : tuple
        (low, high) frequency of the walking band, Hz.
    """

    t: np.ndarray
    measured: np.ndarray
    gait: SampledTrunk
    y0: float
    ydot0: float
    band: tuple


def calibrate(body: Suspension, t, acceleration, band=(0.5, 10.0)) -> Calibration:
    """The gait input w for which the body alone, M y'' + c_leg y' + k_leg y = M w, has the measured y''.

    In the frequency domain over the walking band: the record's DFT A(f),
    kept for band[0] <= f <= band[1] and set to zero elsewhere, gives the
    body's displacement Y = -A / omega^2 and velocity V = A / (i omega), and
    W = A + (c_leg / M) V + (k_leg / M) Y. The inverse DFT of W is the input
    on the samples; the record is treated as one period, so the body's
    response to that periodic input, started from the periodic solution's
    state (y0, ydot0), is the band-limited measured acceleration.

    Parameters
    ----------
    body : Suspension
        One design: the body's mass M and its legs (c_leg, k_leg).
    t, acceleration : array_like, shape (n,)
        Evenly spaced sample times (s) and the measured vertical acceleration (m/s^2).
    band : (float, float)
        The walking band, Hz, 0 < low < high.
    """
    if not isinstance(body, Suspension) or body.shape:
        raise TypeError(f"`body` must be one backpack.Suspension (M, c_leg, k_leg), got {body!r}")
    t = check.times(t, evenly_spaced=True)
    a = check.samples("acceleration", acceleration)
    if a.shape != t.shape:
        raise ValueError(f"`acceleration` must have the shape of `t`, {t.shape}, got {a.shape}")
    low, high = (float(check.positive("band", b)) for b in band)
    if not low < high:
        raise ValueError(f"`band` must be (low, high) with low < high, got {band!r}")
    M, c_leg, k_leg = body.parameters()
    fs = (t.size - 1) / (t[-1] - t[0])
    f = np.fft.rfftfreq(t.size, 1.0 / fs)
    inside = (f >= low) & (f <= high)
    spectrum = np.where(inside, np.fft.rfft(a), 0.0)
    iw = 2j * np.pi * np.where(inside, f, 1.0)
    V = np.where(inside, spectrum / iw, 0.0)
    Y = np.where(inside, V / iw, 0.0)
    W = spectrum + (float(c_leg) / float(M)) * V + (float(k_leg) / float(M)) * Y
    back = (lambda X: np.fft.irfft(X, t.size))
    gait = SampledTrunk(t, back(W), kind="acceleration", source="calibrated gait input")
    return Calibration(t, back(spectrum), gait, float(back(Y)[0]), float(back(V)[0]), (low, high))


# -- what a run says about the suspension ---------------------------------------------------------

@dataclass(frozen=True)
class SlackSummary:
    """Per design: the time fraction the suspension is slack, re-tensionings per second, their jerk.

    ``jerk`` is the mean rate of rise of the tension just after it re-tensions,
    N/s (0 where it never goes slack): the force is continuous, its rate jumps.
    """

    slack_fraction: np.ndarray
    retensions_per_second: np.ndarray
    jerk: np.ndarray


def slack_summary(t, tension) -> SlackSummary:
    """Slack fraction, re-tensionings and their tension rate, from a tension record (shape ``shape + (nt,)``)."""
    t = np.asarray(t, float)
    T = np.asarray(tension, float)
    slack = T <= 0.0
    fraction = slack.mean(axis=-1)
    rises = slack[..., :-1] & ~slack[..., 1:]
    count = rises.sum(axis=-1)
    rate = np.diff(T, axis=-1) / np.diff(t)
    total = np.where(rises, rate, 0.0).sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        jerk = np.where(count > 0, total / np.maximum(count, 1), 0.0)
    return SlackSummary(fraction, count / (t[-1] - t[0]), jerk)


def mean_power(t, *series) -> np.ndarray:
    """The time average of a product of series over the record, by the trapezoidal rule."""
    product = np.prod(np.broadcast_arrays(*series), axis=0)
    return np.trapezoid(product, t, axis=-1) / (t[-1] - t[0])
