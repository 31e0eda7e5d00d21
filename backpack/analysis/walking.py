"""The walking body: its published values, the gait input calibrated on a recording, what a run says of a slack suspension.

Everything here stands on the walker-and-pack model of the core
(`backpack.core.walker.Walker`, run by `backpack.core.simulate.simulate_walker`):

* `WALKING_BODY` -- the body as a walking human's vertical single-degree-of-freedom
  model identified in human-structure interaction (mass, natural frequency,
  damping ratio, each with its published range), and `walking_body`,
  `body_points`, the body and the corners of those ranges as the core's
  one-mass model;
* `com_band`, `peak_ground_force`, `published_peak_ground_force` -- how the
  lower-back sensor relates to the body's centre of mass (the stated
  transfer), the peak vertical ground force a body acceleration implies, and
  the published walking values it is held to;
* `calibrate` -- the gait input w that makes the body without a pack move as
  a given centre-of-mass acceleration, in the frequency domain;
* `slack_summary`, `mean_power` -- what a run says: the time a suspension is
  slack, its re-tensionings, their jerk and tension step; the mean of a power.

References
----------
.. [1] Shahabpoor, E., Pavić, A. & Racić, V. (2016). Identification of
   mass-spring-damper model of walking humans. Structures 5 (abstract: "the
   range of 2.75-3.00 Hz for the natural frequency and 27.5 %-30 % for the
   damping ratio of the model of a walking human, having constant mass of
   70 kg"; University of Exeter repository record).
.. [2] Neugebauer, J. M., Collins, K. H. & Hawkins, D. A. (2014). Ground
   reaction force estimates from ActiGraph GT3X+ hip accelerations. PLoS ONE
   9(6), e99023. doi:10.1371/journal.pone.0099023 (abstract: 39 walkers of
   mass 67.6 +- 11.5 kg).
.. [3] Keller, T. S. et al. (1996). Relationship between vertical ground
   reaction force and speed during walking, slow jogging, and running. Clin.
   Biomech. 11(5), 253-259. doi:10.1016/0268-0033(95)00068-2 (abstract: the
   peak vertical force rose linearly from 1.2 body weights, at the slowest
   walking speed tested, 1.5 m/s, to about 2.5 at 6.0 m/s).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validation as check
from ..core.model import Suspension
from ..core.trunk import SampledTrunk
from ..core.units import G

__all__ = ["BODY_POINTS", "COM_HARMONICS", "Calibration", "GRF_TOLERANCE", "PublishedValue", "SlackSummary",
           "WALKING_BODY", "body_grid", "body_points", "calibrate", "com_band", "mean_power", "peak_ground_force",
           "published_peak_ground_force", "slack_summary", "walking_body"]


@dataclass(frozen=True)
class PublishedValue:
    """A published walking value: the number, its published range, unit, and where it is printed."""

    value: float
    low: float
    high: float
    unit: str
    source: str


#: The body of the model: a walking human's vertical single-degree-of-freedom model, as identified from
#: the structures people walked on (mass, natural frequency, damping ratio). The frequency and the damping
#: are the identified ranges (their middle as the value); the mass of the identified model is a constant
#: 70 kg, and its range is the spread of walkers' masses (mean +- SD) of another walking study.
WALKING_BODY = {
    "M": PublishedValue(70.0, 67.6 - 11.5, 67.6 + 11.5, "kg", "the identified model's constant mass, 70 kg "
                        "(Shahabpoor, Pavic & Racic 2016, Structures 5, abstract); the range is the walkers' mass, "
                        "67.6 +- 11.5 kg (mean +- SD, Neugebauer, Collins & Hawkins 2014, PLoS ONE 9(6):e99023, abstract)"),
    "f_body": PublishedValue(2.875, 2.75, 3.00, "Hz", "natural frequency of the walking human's mass-spring-damper "
                             "model, 2.75-3.00 Hz (Shahabpoor, Pavic & Racic 2016, Structures 5, abstract)"),
    "zeta_body": PublishedValue(0.2875, 0.275, 0.30, "", "its damping ratio, 27.5-30 % (same abstract)"),
}


def walking_body(M=None, f_body=None, zeta_body=None) -> Suspension:
    """The body as the core's one-mass model, Suspension(M, c_leg, k_leg), from `WALKING_BODY` or given values.

    k_leg = M (2 pi f_body)^2 and c_leg = zeta_body c_c (`Suspension.from_natural_frequency`); the fields
    broadcast, so arrays give a grid of bodies.

    >>> body = walking_body()
    >>> round(float(body.natural_frequency), 3), round(float(body.zeta), 4)
    (2.875, 0.2875)
    """
    M = WALKING_BODY["M"].value if M is None else M
    f = WALKING_BODY["f_body"].value if f_body is None else f_body
    zeta = WALKING_BODY["zeta_body"].value if zeta_body is None else zeta_body
    return Suspension.from_natural_frequency(M, f, zeta)


#: the bodies a verdict is computed over: the published values, then every corner of their ranges
BODY_POINTS = ("published", *(f"M {m}, f {f}, zeta {z}" for m in ("low", "high") for f in ("low", "high")
                              for z in ("low", "high")))


def body_points() -> Suspension:
    """The body at its published values and at the 8 corners of the published ranges: a grid of shape (9,).

    The order is `BODY_POINTS`'s.
    """
    values = [tuple(v.value for v in WALKING_BODY.values())]
    ranges = [(v.low, v.high) for v in WALKING_BODY.values()]
    values += [(m, f, z) for m in ranges[0] for f in ranges[1] for z in ranges[2]]
    M, f, zeta = (np.array(x, float) for x in zip(*values))
    return walking_body(M, f, zeta)


def body_grid(bodies: Suspension | None = None) -> tuple:
    """The bodies a model is scored or designed over, and their names: ``(bodies, names)``.

    `bodies` is a 1-D grid of `Suspension` bodies (M, c_leg, k_leg); None gives
    `body_points`, named by `BODY_POINTS`. Another grid's bodies are named by their index.
    """
    bodies = body_points() if bodies is None else bodies
    if not isinstance(bodies, Suspension) or len(bodies.shape) != 1:
        raise TypeError(f"`bodies` must be a 1-D grid of backpack.Suspension bodies, got {bodies!r}")
    names = BODY_POINTS if bodies.shape[0] == len(BODY_POINTS) else tuple(str(i) for i in range(bodies.shape[0]))
    return bodies, names


# -- the body's centre of mass and the ground force ------------------------------------------------

#: The stated transfer from the lower-back sensor to the body's centre of mass: the centre of mass moves
#: with the sensor's content up to this many step frequencies (the step frequency, and the stride's
#: asymmetry at half of it), and not with the sensor's higher harmonics, which carry the heel strike
#: through the spine and the soft tissue (`com_band`)
COM_HARMONICS = 1.5

#: the half-width of the band about the published line of `published_peak_ground_force`, body weights:
#: a single walker's recording against a group's relation (an assumption, stated)
GRF_TOLERANCE = 0.1


def com_band(step_frequency, low: float = 0.5) -> tuple:
    """(low, high) Hz: the band of the lower-back signal taken as the centre of mass's (`COM_HARMONICS`)."""
    f = float(check.positive("step_frequency", check.single("step_frequency", step_frequency)))
    low = float(check.positive("low", check.single("low", low)))
    if not low < COM_HARMONICS * f:
        raise ValueError(f"`low` = {low!r} Hz must lie below {COM_HARMONICS:g} x the step frequency, {COM_HARMONICS * f:g} Hz")
    return low, COM_HARMONICS * f


def peak_ground_force(acceleration, axis: int = -1):
    """The peak vertical ground force, in body weights, that a centre-of-mass acceleration implies: 1 + max(a) / g."""
    a = check.finite("acceleration", acceleration)
    return check.scalar_or_array(1.0 + a.max(axis=axis) / G)


def published_peak_ground_force(speed) -> tuple:
    """(low, line, high): the published peak vertical ground force of walking at `speed` (m/s), body weights.

    The line of Keller et al. (1996) [3]_: 1.2 body weights at 1.5 m/s, rising linearly to about 2.5
    at 6.0 m/s, and `GRF_TOLERANCE` either side. Below 1.5 m/s (their slowest walk) the line is
    extended, which the band's width is meant to cover.
    """
    v = check.positive("speed", speed)
    line = 1.2 + (2.5 - 1.2) / (6.0 - 1.5) * (v - 1.5)
    return (check.scalar_or_array(line - GRF_TOLERANCE), check.scalar_or_array(line),
            check.scalar_or_array(line + GRF_TOLERANCE))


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
    """The gait input w for which the body alone, M y'' + c_leg y' + k_leg y = M w, has the given y''.

    The gait force M w is the legs' active force; it is held fixed when a
    load is added (`backpack.core.walker.Walker`), so a pack changes the body's
    motion only through the suspension's pull. Pass `band` = `com_band` to
    take the lower-back sensor to the centre of mass.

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
    fs = (t.size - 1) / (t[-1] - t[0])
    if not low < high <= fs / 2:
        raise ValueError(f"`band` must be (low, high) with low < high <= the Nyquist frequency {fs / 2:g} Hz, "
                         f"got {band!r}")
    M, c_leg, k_leg = body.parameters()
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
    """Per design: the time fraction the suspension is slack, re-tensionings per second, and how they re-tension.

    ``jerk`` is the mean rate of the tension over the sample interval in
    which it re-tensions, N/s, and ``step`` the mean tension at the first
    taut sample, N (both 0 where it never goes slack). Under the force law
    the tension is continuous and its rate jumps (a finite jerk, a step that
    shrinks with the sampling interval); under the geometric law it jumps (a
    step of c |z'| whatever the sampling, and a jerk that grows as the
    interval shrinks).
    """

    slack_fraction: np.ndarray
    retensions_per_second: np.ndarray
    jerk: np.ndarray
    step: np.ndarray


def slack_summary(t, tension) -> SlackSummary:
    """Slack fraction, re-tensionings and their tension rate, from a tension record (shape ``shape + (nt,)``)."""
    t = check.times(t)
    T = check.as_real_array("tension", tension)
    if T.shape[-1:] != t.shape:
        raise ValueError(f"`tension` must end in one value per time of `t` ({t.size}), got shape {T.shape}")
    slack = T <= 0.0
    fraction = slack.mean(axis=-1)
    rises = slack[..., :-1] & ~slack[..., 1:]
    count = rises.sum(axis=-1)
    rate = np.diff(T, axis=-1) / np.diff(t)
    total = np.where(rises, rate, 0.0).sum(axis=-1)
    first = np.where(rises, T[..., 1:], 0.0).sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        jerk = np.where(count > 0, total / np.maximum(count, 1), 0.0)
        step = np.where(count > 0, first / np.maximum(count, 1), 0.0)
    return SlackSummary(fraction, count / (t[-1] - t[0]), jerk, step)


def mean_power(t, *series) -> np.ndarray:
    """The time average of a product of series over the record, by the trapezoidal rule.

    Each series ends in one value per time of `t`; their other axes broadcast.
    """
    t = check.times(t)
    if not series:
        raise ValueError("give at least one series to average")
    for i, x in enumerate(series):
        if np.shape(x)[-1:] != t.shape:
            raise ValueError(f"series {i} must end in one value per time of `t` ({t.size}), got shape {np.shape(x)}")
    product = np.prod(np.broadcast_arrays(*series), axis=0)
    return np.trapezoid(product, t, axis=-1) / (t[-1] - t[0])
