"""What walking with a pack costs the legs: their positive mechanical work per step, and a metabolic proxy.

The walker-and-pack model (`backpack.core.walker.Walker`) has one vertical
leg force: the ground's force on the body, F = (M + m) g + ``leg_force``,
acting on the body's mass M at its vertical velocity y'. The proxy computed
here is the legs' power on the body, P = F y', and its positive and negative
parts over a steady cycle, per step:

    W+ = (1 / f_step) mean(max(P, 0)),    W- = (1 / f_step) mean(min(P, 0)),

with the metabolic rate they imply at the muscle efficiencies of positive and
negative work, E = f_step (W+ / eta+ + W- / eta-) (`POSITIVE_EFFICIENCY`,
`NEGATIVE_EFFICIENCY`). It is the *combined-limbs* version of the legs' work
[1]_: the sum of the two legs' vertical forces on one point, so that the
trailing leg's positive work and the leading leg's simultaneous negative
work in double support cancel (the combined-limbs measures were about a
third lower than the individual limbs' [1]_). It also does not see the
horizontal work (the model has no fore-aft motion), the work of the joints
and of swinging the legs, nor the cost of producing force without work; a
cost of the rate of force [4]_ is not included (see below). What it can do is
compare designs: the same walker with a suspended pack and with the same load
fixed to the body (a rigid pack, one body of mass M + m under the same gait
force), so the proxy's change is the change of the legs' vertical work.

**The steady cycle.** A design is judged on the walker's mean stride
(`stride_cycle`): the strides of a recording, each resampled on its own
phase and averaged, on the stride harmonics the centre of mass moves with,
so that one period drives the periodic response of the batched core.

The one-mass model (the pack on a trunk that moves as given, whatever the
pack) has the same proxy (`steady_on_trunk`): the body of mass M moves with
the trunk, and the legs' force is M (g + y'') plus the pack's weight and pull.

Over a steady cycle the legs' net work balances what the suspension's damper
dissipates, mean(P) = mean(c z'^2): the weights do no net work, the body's and
the pack's energies return to their values, and the legs' own damping c_leg is
part of the leg force F. For a rigid pack the net is zero and W+ = -W-.

**Efficiencies.** eta+ = 25 % and eta- = -120 %: the efficiencies of walking on
positive and negative slopes (work against gravity over metabolic cost) that
[2]_ quotes as approached, and takes for positive and negative muscle work.
Load carriage itself gives a lower apparent efficiency, about 16 %, the ratio
of the increases of centre-of-mass work rate (1.40 W per kg of load) and of
metabolic rate (7.6 W per kg) [3]_: `LOAD_CARRIAGE_EFFICIENCY`, for the
reader's comparison. A ratio of two designs' proxies does not depend on
eta+ when their net work is the same, and only weakly otherwise.

**The force-rate cost is left out.** Schroeder & Kuo [4]_ add a cost for the
rapid production of force (a coefficient epsilon, 0.5e-3 in their unified
model's Fig. 8) to the work cost; the cost equation itself -- the power of the
force rate, the units of epsilon and the efficiencies it is used with -- was
not available in the text the compendium could check (the abstract and the
figure captions), so no force-rate term is computed.

References
----------
.. [1] Donelan, J. M., Kram, R. & Kuo, A. D. (2002). Simultaneous positive and
   negative external mechanical work in human walking. J. Biomech. 35(1),
   117-124. doi:10.1016/s0021-9290(01)00169-5 (abstract: "The combined limbs
   measures of positive and negative external work were approximately 33 %
   less than those calculated using the individual limbs method").
.. [2] Donelan, J. M., Kram, R. & Kuo, A. D. (2002). Mechanical work for
   step-to-step transitions is a major determinant of the metabolic cost of
   human walking. J. Exp. Biol. 205(23), 3717-3727 (introduction:
   "Efficiencies for walking on positive and negative slopes, defined as work
   performed against gravity divided by metabolic cost, approach 25% and
   -120%, respectively").
.. [3] Huang, T. P. & Kuo, A. D. (2014). Mechanics and energetics of load
   carriage during human walking. J. Exp. Biol. 217(4), 605-613.
   doi:10.1242/jeb.091587 (abstract).
.. [4] Schroeder, R. T. & Kuo, A. D. (2021). Elastic energy savings and active
   energy cost in a simple model of running. PLoS Comput. Biol. 17(11),
   e1009608. doi:10.1371/journal.pcbi.1009608
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validation as check
from ..core.model import Suspension
from ..core.system import periodic_response
from ..core.units import G
from ..core.walker import Walker
from .walking import COM_HARMONICS, calibrate

__all__ = ["LOAD_CARRIAGE_EFFICIENCY", "NEGATIVE_EFFICIENCY", "POSITIVE_EFFICIENCY", "STRIDE_SAMPLES", "LegWork",
           "SteadyWalk", "StrideCycle", "leg_work", "steady_on_trunk", "steady_walk", "stride_cycle",
           "stride_gait"]

#: muscle efficiency of positive work, 25 % (Donelan, Kram & Kuo 2002, J. Exp. Biol. 205:3717, introduction)
POSITIVE_EFFICIENCY = 0.25
#: muscle efficiency of negative work, -120 % (same source)
NEGATIVE_EFFICIENCY = -1.20
#: the apparent efficiency of load carriage, about 16 % (Huang & Kuo 2014, J. Exp. Biol. 217:605, abstract)
LOAD_CARRIAGE_EFFICIENCY = 0.16
#: the phases each stride is resampled on before the strides are averaged (`stride_cycle`)
STRIDE_SAMPLES = 64


@dataclass(frozen=True, eq=False)
class LegWork:
    """The legs' positive and negative work per step over a steady cycle, per design.

    Attributes
    ----------
    positive : ndarray
        W+, J per step (>= 0), the grid's shape.
    negative : ndarray
        W-, J per step (<= 0).
    step_frequency : float
        Hz: steps per second.
    """

    positive: np.ndarray
    negative: np.ndarray
    step_frequency: float

    @property
    def positive_power(self) -> np.ndarray:
        """The mean positive power, W: W+ f_step."""
        return self.positive * self.step_frequency

    @property
    def negative_power(self) -> np.ndarray:
        """The mean negative power, W (<= 0): W- f_step."""
        return self.negative * self.step_frequency

    @property
    def net_power(self) -> np.ndarray:
        """The legs' mean power, W: what the cycle's losses outside the legs take."""
        return self.positive_power + self.negative_power

    @property
    def metabolic_rate(self) -> np.ndarray:
        """The metabolic rate the work implies, W: P+ / `POSITIVE_EFFICIENCY` + P- / `NEGATIVE_EFFICIENCY`."""
        return self.positive_power / POSITIVE_EFFICIENCY + self.negative_power / NEGATIVE_EFFICIENCY


def leg_work(force, velocity, step_frequency) -> LegWork:
    """The work per step of a force on a point moving at `velocity`, over samples of one steady period.

    Parameters
    ----------
    force, velocity : array_like, shape (..., n)
        The force (N, up positive) and the velocity of the point it acts on
        (m/s), on n evenly spaced samples of one period (the record taken as
        one period, as `backpack.core.system.periodic_response` returns it);
        their leading axes broadcast.
    step_frequency : float
        Steps per second, Hz.

    Returns
    -------
    LegWork
        Its arrays of the broadcast leading shape.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(100) / 100.0
    >>> w = leg_work(700.0 + 0.0 * t, 0.1 * np.cos(2 * np.pi * t), 1.0)     # a constant force on a bobbing point
    >>> round(float(w.positive), 2), bool(abs(w.net_power) < 1e-12)     # 700 N x 0.1 m/s / pi; no net work
    (22.27, True)
    """
    F = check.finite("force", force)
    v = check.finite("velocity", velocity)
    f = float(check.positive("step_frequency", check.single("step_frequency", step_frequency)))
    if F.shape[-1:] != v.shape[-1:] or F.ndim == 0:
        raise ValueError(f"`force` and `velocity` must end in the same samples, got shapes {F.shape} and {v.shape}")
    power = F * v
    return LegWork(np.maximum(power, 0.0).mean(axis=-1) / f, np.minimum(power, 0.0).mean(axis=-1) / f, f)


@dataclass(frozen=True, eq=False)
class SteadyWalk:
    """A walker's steady cycle with a suspended pack and with the same load rigid, per design.

    Attributes
    ----------
    legs, rigid : LegWork
        The legs' work with the suspended pack, and with the load fixed to the body.
    dissipation : ndarray
        mean(c z'^2), W: the suspension damper's mean power.
    peak_ground_force, rigid_peak_ground_force : ndarray
        The peak vertical ground force, the weights included, N.
    stroke : ndarray
        The peak |z| of the suspension, m.
    min_tension : ndarray
        The least tension of the linear suspension, N (<= 0: it would have to push).
    """

    legs: LegWork
    rigid: LegWork
    dissipation: np.ndarray
    peak_ground_force: np.ndarray
    rigid_peak_ground_force: np.ndarray
    stroke: np.ndarray
    min_tension: np.ndarray

    @property
    def cost_ratio(self) -> np.ndarray:
        """The metabolic proxy with the suspended pack over the rigid pack's."""
        return self.legs.metabolic_rate / self.rigid.metabolic_rate

    @property
    def ground_force_ratio(self) -> np.ndarray:
        """The peak ground force with the suspended pack over the rigid pack's."""
        return self.peak_ground_force / self.rigid_peak_ground_force


def steady_walk(walker: Walker, t, gait, step_frequency, upsample: int = 4) -> SteadyWalk:
    """The steady cycle of a grid of walkers under a periodic gait input, with their pack and with it rigid.

    The linear model (`Walker.system` with ``drive="gait"``), by
    `backpack.core.system.periodic_response`; the rigid pack is the body of
    mass M + m on the same legs, driven by the same gait force M w. Where
    `SteadyWalk.min_tension` <= 0 the linear suspension pushes, which a cord
    cannot: there the proxy is the linear model's, not a slack one's.

    Parameters
    ----------
    walker : Walker
        A grid of designs (its ``slack`` is ignored: the linear model).
    t : array_like, shape (n,)
        Evenly spaced sample times of one period of the gait, s.
    gait : array_like, shape (..., n)
        The gait input w (the legs' active force per unit body mass, m/s^2) on
        those samples; its leading axes broadcast with the grid.
    step_frequency : float
        Steps per second of the gait, Hz.
    upsample : int
        Points per sample interval where the response is evaluated (the peaks and the positive part of the power).
    """
    if not isinstance(walker, Walker):
        raise TypeError(f"`walker` must be a backpack.Walker, got {type(walker).__name__}")
    t = check.times(t, evenly_spaced=True)
    w = check.finite("gait", gait)
    if w.shape[-1:] != t.shape:
        raise ValueError(f"`gait` must end in one sample per time of `t` ({t.size}), got shape {w.shape}")
    f = float(check.positive("step_frequency", check.single("step_frequency", step_frequency)))
    upsample = check.positive_int("upsample", upsample)
    walker = walker.linear
    M, c_leg, k_leg, m, c, _, _ = walker.parameters()
    r = periodic_response(walker.system("gait"), t, w, ("ydot", "zdot", "z", "leg_force", "tension"), upsample)
    weight = (M + m)[..., None] * G
    ground = weight + r["leg_force"]
    legs = leg_work(ground, r["ydot"], f)
    # the rigid pack does not depend on the suspension: one run per body
    rigid_body = Suspension(M + m, c_leg, k_leg)
    rr = periodic_response(rigid_body.system("force"), t, M[..., None] * w, ("v", "a"), upsample)
    rigid_ground = weight * (1.0 + rr["a"] / G)
    rigid = leg_work(rigid_ground, rr["v"], f)
    shape = legs.positive.shape
    fit = (lambda x: np.broadcast_to(x, shape))
    rigid = LegWork(fit(rigid.positive), fit(rigid.negative), f)
    return SteadyWalk(legs, rigid, fit((c[..., None] * r["zdot"] ** 2).mean(axis=-1)), ground.max(axis=-1),
                      fit(rigid_ground.max(axis=-1)), np.abs(r["z"]).max(axis=-1), r["tension"].min(axis=-1))


@dataclass(frozen=True, eq=False)
class StrideCycle:
    """The mean stride of a walking recording: one period of the centre of mass's acceleration.

    Attributes
    ----------
    acceleration : ndarray, shape (n,)
        m/s^2 at the phases ``arange(n) / n`` of the stride (two steps), zero mean: the fewest
        samples that hold its harmonics (their band-limited interpolant is the mean stride).
    step_frequency : float
        The recording's mean step frequency, Hz (two steps a stride).
    """

    acceleration: np.ndarray
    step_frequency: float

    def at(self, frequency) -> tuple:
        """(t, a): one stride at the step frequency `frequency`, its excursion kept (a scales as frequency^2)."""
        f = float(check.positive("frequency", check.single("frequency", frequency)))
        n = self.acceleration.size
        return np.arange(n) * (2.0 / f) / n, self.acceleration * (f / self.step_frequency) ** 2


def stride_cycle(t, acceleration, step_times, samples: int = STRIDE_SAMPLES, spread: float = 0.2) -> StrideCycle:
    """The mean stride of a recording, on the stride harmonics the centre of mass moves with.

    Each stride (from a detected step to the next but one, so one foot's
    strides) is resampled on `samples` phases and the strides averaged, so a
    cadence that drifts along the record does not blur the mean; strides
    whose duration is more than `spread` (relative) from the median are left
    out. The mean keeps its harmonics up to `COM_HARMONICS` step frequencies
    (the stride's first three: half the step frequency, the step frequency
    and one and a half), the transfer the compendium takes from the lower
    back to the centre of mass (`backpack.analysis.walking.com_band`), and is
    returned on the fewest samples that hold them (8 for three harmonics), so
    that a periodic response solves for no more frequencies than it needs.

    Parameters
    ----------
    t, acceleration : array_like, shape (n,)
        The recording: times (s) and vertical acceleration (m/s^2).
    step_times : array_like
        The detected steps' times, s (`backpack.inputs.gait.WalkingBout`'s ``steps.times``).
    samples : int
        Phases of the mean stride, even.
    spread : float
        Strides within this fraction of the median stride duration are kept.
    """
    t, a = check.record(t, "acceleration", acceleration)
    steps = check.times(step_times, name="step_times")
    samples = check.positive_int("samples", samples)
    if samples % 2 or samples < 8:
        raise ValueError(f"`samples` must be an even number of at least 8, got {samples!r}")
    spread = check.fraction("spread", spread)
    starts, ends = steps[:-2:2], steps[2::2]
    inside = (starts >= t[0]) & (ends <= t[-1])
    starts, ends = starts[inside], ends[inside]
    if starts.size < 2:
        raise ValueError(f"`step_times` must give at least two strides within the record, got {starts.size}")
    duration = ends - starts
    keep = np.abs(duration / np.median(duration) - 1.0) <= spread
    phases = np.arange(samples) / samples
    strides = np.array([np.interp(s + d * phases, t, a) for s, d in zip(starts[keep], duration[keep])])
    spectrum = np.fft.rfft(strides.mean(axis=0))
    harmonics = int(np.floor(2 * COM_HARMONICS + 1e-9))          # stride harmonics within COM_HARMONICS steps
    n = 2 * (harmonics + 1)                                    # the harmonics below the Nyquist bin
    if n > samples:
        raise ValueError(f"`samples` must be at least {n} to hold {harmonics} stride harmonics, got {samples!r}")
    spectrum = spectrum[:harmonics + 2] * (n / samples)
    spectrum[0] = spectrum[-1] = 0.0
    return StrideCycle(np.fft.irfft(spectrum, n), 2.0 / float(duration[keep].mean()))


def stride_gait(body: Suspension, t, acceleration) -> np.ndarray:
    """The gait input w that makes `body` (one design) move as one mean stride `acceleration` on times `t`.

    `backpack.analysis.walking.calibrate` over every harmonic of the stride below its Nyquist
    frequency: a `StrideCycle` holds only the centre of mass's harmonics.
    """
    t = check.times(t, evenly_spaced=True)
    nyquist = (t.size - 1) / (t[-1] - t[0]) / 2
    return calibrate(body, t, acceleration, (0.5 / (t[-1] - t[0] + t[1] - t[0]), nyquist)).gait.values


def _periodic(t, x, upsample, integrate=False):
    """The band-limited interpolant of samples `x` of one period (or its zero-mean integral), upsampled.

    The mean and the Nyquist bin are left out, as `backpack.core.system.periodic_response` leaves them out
    of its input.
    """
    n = t.size
    X = np.fft.rfft(x, axis=-1)
    X[..., 0] = 0.0
    if n % 2 == 0:
        X[..., -1] = 0.0
    if integrate:
        omega = 2.0 * np.pi * np.fft.rfftfreq(n, (t[-1] - t[0]) / (n - 1))
        X = X / (1j * np.where(omega > 0, omega, 1.0))
    return np.fft.irfft(X, n * upsample, axis=-1) * upsample


def steady_on_trunk(M, pack: Suspension, t, acceleration, step_frequency, upsample: int = 4) -> SteadyWalk:
    """The one-mass model's steady cycle: the body moves as `acceleration` whatever its pack; rigid and suspended.

    Parameters
    ----------
    M : float or array_like
        The body's mass, kg; broadcasts with the pack's grid.
    pack : Suspension
        The pack on its suspension (m, c, k), a grid of designs (linear).
    t : array_like, shape (n,)
        Evenly spaced sample times of one period, s.
    acceleration : array_like, shape (n,)
        The body's (the trunk's) vertical acceleration on those samples, m/s^2, zero mean.
    step_frequency : float
        Hz.
    upsample : int
        Points per sample interval where the cycle is evaluated.
    """
    if not isinstance(pack, Suspension):
        raise TypeError(f"`pack` must be a backpack.Suspension, got {type(pack).__name__}")
    t, a = check.record(t, "acceleration", acceleration, evenly_spaced=True)
    f = float(check.positive("step_frequency", check.single("step_frequency", step_frequency)))
    upsample = check.positive_int("upsample", upsample)
    M = check.positive("M", M)
    m, c, _ = pack.parameters()
    r = periodic_response(pack.system("trunk"), t, a, ("z", "zdot", "absolute_acceleration", "tension"), upsample)
    shape = np.broadcast_shapes(np.shape(M), r["z"].shape[:-1])
    M, m, c = (np.broadcast_to(x, shape)[..., None] for x in (M, m, c))
    v, a_fine = _periodic(t, a, upsample, integrate=True), _periodic(t, a, upsample)
    ground = (M + m) * G + M * a_fine + m * r["absolute_acceleration"]
    rigid_ground = (M + m) * (G + a_fine)
    fit = (lambda x: np.broadcast_to(x, shape))
    legs, rigid = leg_work(ground, v, f), leg_work(rigid_ground, v, f)
    return SteadyWalk(LegWork(fit(legs.positive), fit(legs.negative), f),
                      LegWork(fit(rigid.positive), fit(rigid.negative), f),
                      fit((c * r["zdot"] ** 2).mean(axis=-1)), fit(ground.max(axis=-1)), fit(rigid_ground.max(axis=-1)),
                      fit(np.abs(r["z"]).max(axis=-1)), fit(r["tension"].min(axis=-1)))
