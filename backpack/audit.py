"""The audit of the paper's discussion: each claim measured, in two windows, with a computed verdict.

A claim is tested by one or more `Check` objects, each a yes/no outcome of
one part of the claim (u, u', the transient, ...) in one window:

* the *record* -- the paper's plotted run, 0 to ``t_end``; peaks of the
  response are taken after ``t_after``, so that the initial state u'(0) is
  not mistaken for a response;
* the *steady state* -- the periodic response left once the transient has
  gone (for a claim about decay: the closed-form envelope of the approach to
  it, and what remains of u).

The verdict is computed from the checks alone: *holds* if every check
passes, *does not hold* if none does, and otherwise *holds only under a
reading* whose text lists, from the same outcomes, which parts and windows
the claim is true of and which it is not. A reading can therefore narrow a
claim, never replace it, and no verdict or reading is ever typed.

`measure` runs the paper's sweeps once for given `AuditSettings`,
`score` turns the measurements into the claims, `sensitivity` repeats both
for other values of the paper's unstated choices.

The closed forms the checks lean on -- the damped period 2 pi / omega_d and
the envelope settling time 2 m ln(1/tol) / c of the free response -- are
textbook (e.g. D. J. Inman, *Engineering Vibration*, 4th ed., Pearson, 2014,
ch. 1).
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields, replace

import numpy as np

from . import _validation as check
from . import metrics, paper
from .forcing import SquareWave
from .model import Suspension
from .simulate import simulate, time_grid

HOLDS = "holds"
FAILS = "does not hold"
READING = "holds only under a reading"
VERDICTS = (HOLDS, READING, FAILS)

RECORD = "record"
STEADY = "steady state"
WINDOWS = (RECORD, STEADY)

#: Relative change below which two values count as equal in a trend. Periods from
#: interpolated zero crossings on the paper's grid match 2 pi / omega_d to about
#: 1e-6, and steady peaks sampled 4096 times a period to about 1e-6; 1e-4 is well
#: above both and below the smallest real step tested (the free period between
#: c = 0.2 and 0.02, about 3e-4).
RESOLUTION = 1e-4
#: ¶4 of the paper: at k = 5 the system "decays ... just after 15 seconds" with c = 2
#: and "only ... after 30 seconds" with c = 1, as (c, time in s)
CLAIMED_DECAY = ((2.0, 15.0), (1.0, 30.0))
#: samples a period for the sampled steady-state peaks of a truncated series
STEADY_SAMPLES = 4096


# -- the form of a claim -------------------------------------------------------

@dataclass(frozen=True)
class Check:
    """One part of a claim tested in one window.

    Parameters
    ----------
    part : str
        What is measured, e.g. ``"u"``, ``"u'"``, ``"the transient"``.
    window : str
        `RECORD` or `STEADY`.
    found : str
        The measured values, formatted for the table.
    passed : bool
        Whether this part of the claim is true in this window.
    """

    part: str
    window: str
    found: str
    passed: bool

    def __post_init__(self):
        if self.window not in WINDOWS:
            raise ValueError(f"`window` must be one of {WINDOWS}, got {self.window!r}")
        if not isinstance(self.passed, (bool, np.bool_)):
            raise TypeError(f"`passed` must be a bool, got {self.passed!r}")
        object.__setattr__(self, "passed", bool(self.passed))


class Scored:
    """What holds `checks`: its verdict and reading, computed from them and from nothing else."""

    @property
    def verdict(self) -> str:
        return verdict(self.checks)

    @property
    def reading(self) -> str:
        return reading(self.checks)


@dataclass(frozen=True)
class Claim(Scored):
    """A claim of the paper, the plain-language test and its checks; the verdict is computed.

    Examples
    --------
    >>> c = Claim("¶1", "u falls", "peak |u|", (Check("u", RECORD, "1, 0.5", True),
    ...                                         Check("u", STEADY, "1, 2", False)))
    >>> c.verdict, c.reading
    ('holds only under a reading', 'true of u (record); not of u (steady state)')
    """

    where: str
    quote: str
    test: str
    checks: tuple
    note: str = ""

    def __post_init__(self):
        object.__setattr__(self, "checks", tuple(self.checks))
        if not self.checks or not all(isinstance(c, Check) for c in self.checks):
            raise TypeError(f"`checks` must be a non-empty sequence of Check, got {self.checks!r}")



def verdict(checks) -> str:
    """`HOLDS` if every check passes, `FAILS` if none does, `READING` otherwise."""
    passed = [c.passed for c in checks]
    if not passed:
        raise ValueError("`checks` must not be empty")
    return HOLDS if all(passed) else FAILS if not any(passed) else READING


def _parts(checks) -> str:
    by_part: dict[str, list[str]] = {}
    for c in checks:
        by_part.setdefault(c.part, []).append(c.window)
    return " and ".join(f"{part} ({' and '.join(windows)})" for part, windows in by_part.items())


def reading(checks) -> str:
    """For a `READING`, which parts and windows the claim is true of and which not; else ``""``."""
    if verdict(checks) != READING:
        return ""
    return (f"true of {_parts([c for c in checks if c.passed])}; "
            f"not of {_parts([c for c in checks if not c.passed])}")


def percent(fraction: float) -> str:
    """A fraction as a percentage to 3 significant digits.

    >>> percent(0.02), percent(0.015), percent(0.05)
    ('2%', '1.5%', '5%')
    """
    return f"{100 * float(fraction):.3g}%"


def fmt(values, digits: int = 3) -> str:
    """Numbers joined for a table cell, rounded to `digits` significant digits.

    >>> fmt([0.75123, 13.6912, np.inf])
    '0.751, 13.7, inf'
    """
    return ", ".join(f"{x:.{digits}g}" for x in np.atleast_1d(np.asarray(values, float)))


def _times(x, t_end: float) -> str:
    """Settling times for a table cell; one not reached within the record shows as "> t_end"."""
    return ", ".join(f"{v:.3g}" if np.isfinite(v) else f"> {t_end:g}" for v in np.atleast_1d(x))


def _cell(text: str) -> str:
    return text.replace("|", "\\|")  # a bare "|" (as in |u|) would end the cell


def claims_markdown(claims, record_label: str = "Record", steady_label: str = "Steady state") -> str:
    """A Markdown table of `Claim` rows, numbered, the two windows side by side."""
    head = (f"| # | Where | The paper | Test | {record_label} | {steady_label} | Verdict |\n"
            "|---|---|---|---|---|---|---|\n")
    rows = []
    for i, c in enumerate(claims, 1):
        windows = []
        for w in WINDOWS:
            windows.append("; ".join(f"{x.part}: {x.found} {'✓' if x.passed else '✗'}"
                                     for x in c.checks if x.window == w) or "–")
        v = f"**{c.verdict}**" + (f": {c.reading}" if c.reading else "") + (f" ({c.note})" if c.note else "")
        rows.append("| " + " | ".join([str(i), _cell(c.where), f"*{_cell(c.quote)}*", _cell(c.test),
                                       *map(_cell, windows), _cell(v)]) + " |")
    return head + "\n".join(rows)


# -- trends --------------------------------------------------------------------

def _steps_up(x, resolution: float) -> bool:
    x = np.asarray(x, float)
    a, b = x[:-1], x[1:]
    both = np.isfinite(a) & np.isfinite(b)
    # between finite values a step must exceed the resolution; to or from an infinity any real step counts
    margin = np.where(both, resolution * np.maximum(np.abs(a), np.abs(b)), 0.0)
    with np.errstate(invalid="ignore"):
        return bool(x.size > 1 and np.all(b - a > margin))


def rises(x, resolution: float = RESOLUTION) -> bool:
    """Every step along `x` rises by more than `resolution` of its size (an infinity counts as large).

    >>> rises([1.0, 2.0, 3.0]), rises([1.0, 1.0, 3.0]), rises([1.0, np.inf]), rises([np.inf, np.inf])
    (True, False, True, False)
    """
    return _steps_up(x, resolution)


def falls(x, resolution: float = RESOLUTION) -> bool:
    """Every step along `x` falls by more than `resolution` of its size.

    >>> falls([3.0, 2.0, 1.0]), falls([6.2832, 6.28319]), falls([14.5, np.inf])
    (True, False, False)
    """
    return _steps_up(-np.asarray(x, float), resolution)


def spread(x) -> float:
    """Relative spread max/min - 1."""
    x = np.asarray(x, float)
    return float(np.max(x) / np.min(x) - 1)


# -- what is measured ------------------------------------------------------------

@dataclass(frozen=True)
class AuditSettings:
    """The choices behind one audit run; the paper states m, h, u(0), u'(0) and the designs.

    Parameters
    ----------
    m, h : float
        Mass (kg) and RK4 step (s).
    t_end : float
        Length of the record, s (the paper plots 40 s).
    harmonics : int or None
        Odd harmonics of the forcing series; None for the exact square wave,
        whose runs use the exact solution instead of RK4.
    u0, v0 : float
        Initial displacement (m) and velocity (m/s).
    tol : float
        Settling band, a fraction of the transient's size.
    same_period : float
        Relative spread below which periods count as "the same".
    t_after : float
        Start of the record window for peaks of the response, s.
    """

    m: float = paper.MASS
    h: float = paper.STEP
    t_end: float = 40.0
    harmonics: int | None = 50
    u0: float = paper.U0
    v0: float = paper.V0
    tol: float = 0.02
    same_period: float = 0.05
    t_after: float = 1.0

    def __post_init__(self):
        for name in ("m", "h", "t_end"):
            object.__setattr__(self, name, float(check.positive(name, getattr(self, name))))
        for name in ("u0", "v0"):
            object.__setattr__(self, name, float(check.finite(name, getattr(self, name))))
        object.__setattr__(self, "t_after", float(check.nonnegative("t_after", self.t_after)))
        object.__setattr__(self, "tol", check.fraction("tol", self.tol))
        object.__setattr__(self, "same_period", check.fraction("same_period", self.same_period))
        if self.harmonics is not None:
            object.__setattr__(self, "harmonics", check.positive_int("harmonics", self.harmonics))
        if not self.t_after + 2 * np.pi <= self.t_end:
            raise ValueError(f"`t_end` must exceed `t_after` by at least one forcing period (2 pi s), "
                             f"got t_end = {self.t_end!r} and t_after = {self.t_after!r}")
        if self.h > self.t_end / 10:
            raise ValueError(f"`h` must be at most t_end / 10 = {self.t_end / 10:g} s, got {self.h!r}")

    @property
    def force(self) -> SquareWave:
        return SquareWave(harmonics=self.harmonics)

    @property
    def method(self) -> str:
        return "rk4" if self.harmonics is not None else "exact"


def paper_designs(m: float = paper.MASS) -> dict:
    """The paper's sweeps: ``{"k": ..., "c": ..., "paper": all its distinct designs}``.

    ``"paper"`` lists the k sweep first, so its first design is c = 2, k = 5.
    """
    k_sweep = Suspension(m, paper.FIXED_C, np.array(paper.K_VALUES))
    c_sweep = Suspension(m, np.array(paper.C_VALUES), paper.FIXED_K)
    pairs = [(paper.FIXED_C, k) for k in paper.K_VALUES]
    pairs += [(c, paper.FIXED_K) for c in paper.C_VALUES if (c, paper.FIXED_K) not in pairs]
    c_all, k_all = np.array(pairs).T
    return {"k": k_sweep, "c": c_sweep, "paper": Suspension(m, c_all, k_all)}


@dataclass(frozen=True, eq=False)
class Sweep:
    """Measurements of one family of designs, each array of shape (designs,).

    Record peaks are over ``t >= t_after``; ``record_v_all`` is over the whole
    record, u'(0) included. Periods: of the transient u - u_ss on the record
    (zero crossings while it is outside the settling band) and of u_ss.
    Settling: measured on the record's transient and from the closed-form
    envelope, at ``tol`` and at ``tol / 2``. ``last_u``: peak |u| over the
    record's last forcing period.
    """

    suspension: Suspension
    record_u: np.ndarray
    record_v: np.ndarray
    record_v_all: np.ndarray
    steady_u: np.ndarray
    steady_v: np.ndarray
    period_record: np.ndarray
    period_steady: np.ndarray
    settle_record: np.ndarray
    settle_record_fine: np.ndarray
    settle_envelope: np.ndarray
    settle_envelope_fine: np.ndarray
    last_u: np.ndarray


def _measure_sweep(s: Suspension, settings: AuditSettings) -> Sweep:
    t = time_grid(settings.t_end, settings.h)
    run = simulate(s, t, settings.force, u0=settings.u0, v0=settings.v0, method=settings.method)
    late = t >= settings.t_after
    last = t >= t[-1] - 2 * np.pi
    steady = metrics.steady_state_peaks(s, settings.force, samples=STEADY_SAMPLES)
    u_tr, _ = metrics.transient(run)
    u_ss, _ = metrics.steady_state(s, t, settings.force)
    settle = np.atleast_1d(metrics.settling_time(t, u_tr, settings.tol))
    period = np.array([metrics.oscillation_period(t[t <= min(ts, t[-1])], row[t <= min(ts, t[-1])])
                       if ts > 2 * settings.h else np.inf for ts, row in zip(settle, u_tr)])
    return Sweep(
        s, np.abs(run.u[:, late]).max(-1), np.abs(run.v[:, late]).max(-1), np.abs(run.v).max(-1),
        steady.displacement, steady.velocity, period, metrics.oscillation_period(t, u_ss),
        settle, np.atleast_1d(metrics.settling_time(t, u_tr, settings.tol / 2)),
        s.settling_time(settings.tol), s.settling_time(settings.tol / 2), np.abs(run.u[:, last]).max(-1))


def measure(settings: AuditSettings = AuditSettings()) -> dict:
    """Run the paper's sweeps under `settings`: ``{"k": Sweep, "c": Sweep, "paper": Sweep}``."""
    return {name: _measure_sweep(s, settings) for name, s in paper_designs(settings.m).items()}


# -- the claims ------------------------------------------------------------------

def score(meas: dict, settings: AuditSettings = AuditSettings()) -> tuple:
    """The paper's claims, each with its checks, from `measure`'s output.

    Returns
    -------
    tuple of Claim
        In the order of the paper's discussion, the untested "more rapidly" last.
    """
    k, c, p = meas["k"], meas["c"], meas["paper"]
    tol, after = settings.tol, f"t ≥ {settings.t_after:g} s"
    at_c, at_k = f"(c = {paper.FIXED_C:g})", f"(k = {paper.FIXED_K:g})"
    c_from = f"c falls from {paper.C_VALUES[0]:g} to {paper.C_VALUES[-1]:g} {at_k}"
    claims = []
    claims.append(Claim(
        "Fig. 2(a), ¶1", "the values of the pack motions u decrease as the stiffness k increases from 5 to 20",
        f"does peak |u| fall as k rises {at_c}? record: {after}; steady state: its peak",
        (Check("u", RECORD, f"{fmt(k.record_u)} m", falls(k.record_u)),
         Check("u", STEADY, f"{fmt(k.steady_u)} m", falls(k.steady_u)))))
    claims.append(Claim(
        "Fig. 2(a), ¶1; Fig. 3(a), ¶2", "the period of oscillation decreases as k increases",
        "does the period fall as k rises? record: the decaying oscillation u − u_ss (zero crossings while it "
        "is outside the settling band); steady state: the period of u_ss",
        (Check("the period", RECORD, f"{fmt(k.period_record)} s", falls(k.period_record)),
         Check("the period", STEADY, f"{fmt(k.period_steady)} s", falls(k.period_steady)))))
    claims.append(Claim(
        "Fig. 2(b), ¶1; Fig. 3(b), ¶3", "the same period of oscillation for different values of the damping coefficient",
        f"do the periods over c = {paper.C_VALUES[0]:g}…{paper.C_VALUES[-1]:g} {at_k} differ by less than {percent(settings.same_period)}? "
        "Windows as in claim 2",
        (Check("the period", RECORD, f"spread {spread(c.period_record):.1%}",
               spread(c.period_record) < settings.same_period),
         Check("the period", STEADY, f"spread {spread(c.period_steady):.1%}",
               spread(c.period_steady) < settings.same_period))))
    claims.append(Claim(
        "Fig. 2(b), 3(b), ¶1, ¶3", "decreasing the damping coefficient will increase the motion [and the velocity]",
        f"do peak |u| and |u'| rise as {c_from}? record: {after}; steady state: its peaks",
        (Check("u", RECORD, f"{fmt(c.record_u)} m", rises(c.record_u)),
         Check("u", STEADY, f"{fmt(c.steady_u)} m", rises(c.steady_u)),
         Check("u'", RECORD, f"{fmt(c.record_v)} m/s", rises(c.record_v)),
         Check("u'", STEADY, f"{fmt(c.steady_v)} m/s", rises(c.steady_v)))))
    claims.append(_decay_faster(c, settings))
    claims.append(Claim(
        "Fig. 3(a), ¶2", "the amplitude [of the velocity] becomes larger as the stiffness values increase",
        f"does peak |u'| rise with k {at_c}? record: {after}, past the initial u'(0); steady state: its peak",
        (Check("u'", RECORD, f"{fmt(k.record_v)} m/s", rises(k.record_v)),
         Check("u'", STEADY, f"{fmt(k.steady_v)} m/s", rises(k.steady_v))),
        note=(f"over the whole record the peak is |u'(0)| = {abs(settings.v0):.3g} m/s for every k"
              if np.allclose(k.record_v_all, abs(settings.v0), rtol=RESOLUTION, atol=0) else "")))
    claims.append(_damping_stronger(k, c, after))
    claims.append(_decay_times(c, settings))
    claims.append(_best_design(p, after, settings))
    claims.append(Claim(
        "¶4", "other smaller values of the damping coefficient make the system vibrate more rapidly",
        f"does the period fall as {c_from}? Windows as in claim 2 (the time to "
        "equilibrium is claim 5)",
        (Check("the period", RECORD, f"{fmt(c.period_record, 4)} s (spread {spread(c.period_record):.1%})",
               falls(c.period_record)),
         Check("the period", STEADY, f"{fmt(c.period_steady, 4)} s", falls(c.period_steady)))))
    return tuple(claims)


def _ratio(x) -> float:
    return float(np.max(x) / np.min(x))


def _damping_stronger(k: Sweep, c: Sweep, after: str) -> Claim:
    checks = []
    for window, attr in ((RECORD, "record"), (STEADY, "steady")):
        for part, q in (("u", "u"), ("u'", "v")):
            rc, rk = _ratio(getattr(c, f"{attr}_{q}")), _ratio(getattr(k, f"{attr}_{q}"))
            checks.append(Check(part, window, f"c {rc:.3g}×, k {rk:.3g}×", rc > rk))
    return Claim(
        "¶4", "changes in the damping coefficient had a stronger changing effect on the amplitudes of the "
        "displacements and the velocities [...] than on stiffness",
        f"is max/min of peak |u| and |u'| larger over the c sweep than over the k sweep? record: {after}; "
        "steady state: its peaks", tuple(checks))


def _decayed(s: Sweep, tol: float):
    """u itself has decayed to zero: on the record its last period's peak is within tol of its peak;
    in the steady state its peak is."""
    return s.last_u <= tol * s.record_u, s.steady_u <= tol * s.record_u


def _decay_faster(c: Sweep, settings: AuditSettings) -> Claim:
    rec_u, ss_u = _decayed(c, settings.tol)
    first = lambda x: bool(np.isfinite(x[0]) and np.all(x[0] < x[1:]))
    return Claim(
        "Fig. 2(b), 3(b), ¶1, ¶3", "the amplitude of the largest value of damping coefficient, c = 2, decays to zero "
        "faster than do the smaller values",
        f"does c = {c.suspension[0].c:g} settle first (k = {c.suspension[0].k:g}), and does u itself reach zero? The transient's {percent(settings.tol)} "
        "settling time measured on the record and from its closed-form envelope; u: peak of the record's last "
        f"forcing period, and of u_ss, against {percent(settings.tol)} of its record peak",
        (Check("the transient", RECORD, f"settles at {_times(c.settle_record, settings.t_end)} s", first(c.settle_record)),
         Check("the transient", STEADY, f"envelope {fmt(c.settle_envelope)} s", first(c.settle_envelope)),
         Check("u itself", RECORD, f"last period {fmt(c.last_u)} m", bool(rec_u[0])),
         Check("u itself", STEADY, f"u_ss {fmt(c.steady_u)} m", bool(ss_u[0]))))


def _decay_times(c: Sweep, settings: AuditSettings) -> Claim:
    rec_u, ss_u = _decayed(c, settings.tol)
    c_values = list(np.atleast_1d(c.suspension.c))
    rows = [(c_values.index(cc), cc, tt) for cc, tt in CLAIMED_DECAY]

    def inside(coarse, fine):  # the claimed time lies between the tol and tol/2 settling times
        text = "; ".join(f"c = {cc:g}: {_times(coarse[i], settings.t_end)}–{_times(fine[i], settings.t_end)} s"
                         for i, cc, _ in rows)
        return text, all(coarse[i] <= tt <= fine[i] for i, _, tt in rows)

    rec_text, rec_ok = inside(c.settle_record, c.settle_record_fine)
    env_text, env_ok = inside(c.settle_envelope, c.settle_envelope_fine)
    i_u = [i for i, _, _ in rows]
    times = " and ".join(f"{tt:g} s (c = {cc:g})" for cc, tt in CLAIMED_DECAY)
    return Claim(
        "¶4", "by taking [...] k = 5 and [...] c = 2, the system decays fairly quickly just after 15 seconds. "
        "However, with k = 5 and c = 1, the system only decays to zero after 30 seconds",
        f"do {times} lie between the transient's {percent(settings.tol)} and {percent(settings.tol / 2)} settling times "
        "(measured on the record; closed-form envelope), and does u itself reach zero (as in claim 5)?",
        (Check("the transient", RECORD, rec_text, rec_ok),
         Check("the transient", STEADY, env_text, env_ok),
         Check("u itself", RECORD, f"last period {fmt(c.last_u[i_u])} m", bool(np.all(rec_u[i_u]))),
         Check("u itself", STEADY, f"u_ss {fmt(c.steady_u[i_u])} m", bool(np.all(ss_u[i_u])))))


def _best_design(p: Sweep, after: str, settings: AuditSettings) -> Claim:
    n, tol = p.suspension.size, settings.tol
    # envelope times of equal c are equal by formula, 2 m ln(1/tol) / c: ties to round-off
    fastest_env = bool(np.all(p.settle_envelope[0] <= p.settle_envelope * (1 + 1e-12)))
    return Claim(
        "¶4, Conclusion", "the vibration system for both displacement and velocity oscillates with a stable "
        "condition damping value of c = 2 and spring stiffness of k = 5",
        f"of the paper's {n} designs, does c = {p.suspension[0].c:g}, k = {p.suspension[0].k:g} settle first ({percent(tol)}; measured on the record, "
        f"closed-form envelope) and move least (peak |u|; record {after}, steady state)?",
        (Check("settling", RECORD, f"{_times(p.settle_record[0], settings.t_end)} s, others {_times(p.settle_record[1:].min(), settings.t_end)} s or more",
               bool(p.settle_record[0] <= p.settle_record.min())),
         Check("settling", STEADY, f"{p.settle_envelope[0]:.3g} s, others {p.settle_envelope[1:].min():.3g} s or more",
               fastest_env),
         Check("motion", RECORD, f"{p.record_u[0]:.3g} m, others {p.record_u[1:].min():.3g}–{p.record_u[1:].max():.3g} m",
               bool(p.record_u[0] <= p.record_u.min())),
         Check("motion", STEADY, f"{p.steady_u[0]:.3g} m, others {p.steady_u[1:].min():.3g}–{p.steady_u[1:].max():.3g} m",
               bool(p.steady_u[0] <= p.steady_u.min()))))


def audit(settings: AuditSettings = AuditSettings()) -> tuple:
    """`score` of `measure`: the claims under `settings`.

    Examples
    --------
    >>> claims = audit(AuditSettings(t_end=20.0))
    >>> claims[0].verdict, claims[7].reading
    ('holds', 'true of the transient (steady state); not of the transient (record) and u itself (record and steady state)')
    """
    return score(measure(settings), settings)


# -- sensitivity -----------------------------------------------------------------

@dataclass(frozen=True)
class Sensitivity:
    """Verdicts of every claim under one-at-a-time changes of the settings.

    ``columns`` are ``(parameter, value)`` pairs, the first ``("default", None)``;
    ``claims[j]`` are the claims scored under column j.
    """

    base: AuditSettings
    columns: tuple
    claims: tuple

    @property
    def verdicts(self) -> tuple:
        """``verdicts[i][j]``: claim i's verdict under column j."""
        return tuple(zip(*[[c.verdict for c in col] for col in self.claims]))

    def flips(self, claim: int, column: int) -> tuple:
        """The checks of claim `claim` whose outcome under `column` differs from the default's."""
        base, other = self.claims[0][claim].checks, self.claims[column][claim].checks
        return tuple(o for b, o in zip(base, other) if b.passed != o.passed)

    @property
    def dependent(self) -> tuple:
        """Indices (0-based) of the claims of which some check changes outcome in some column."""
        return tuple(i for i in range(len(self.claims[0]))
                     if any(self.flips(i, j) for j in range(1, len(self.columns))))

    def depends_on(self, claim: int) -> tuple:
        """The parameters whose change alters an outcome of claim `claim`."""
        return tuple(dict.fromkeys(self.columns[j][0] for j in range(1, len(self.columns)) if self.flips(claim, j)))


def sensitivity(base: AuditSettings, variations: dict) -> Sensitivity:
    """Recompute the claims with each parameter of `variations` changed alone.

    Parameters
    ----------
    base : AuditSettings
        The defaults every other parameter keeps.
    variations : dict
        ``{name: values}`` for fields of `AuditSettings`; a value equal to
        the base's is not rerun.
    """
    names = {f.name for f in fields(AuditSettings)}
    for name in variations:
        if name not in names:
            raise ValueError(f"`variations` keys must be fields of AuditSettings {sorted(names)}, got {name!r}")
    columns, claims = [("default", None)], [audit(base)]
    for name, values in variations.items():
        for value in values:
            if value == getattr(base, name):
                continue
            columns.append((name, value))
            claims.append(audit(replace(base, **{name: value})))
    return Sensitivity(base, tuple(columns), tuple(claims))


def value_label(name: str, value) -> str:
    """A setting's value with its unit, e.g. ``"20 s"``; the exact wave for ``harmonics=None``."""
    if name == "harmonics" and value is None:
        return "exact wave"
    unit = {"t_end": " s", "v0": " m/s", "u0": " m", "h": " s", "t_after": " s", "m": " kg"}.get(name, "")
    return f"{value:g}{unit}" if isinstance(value, (int, float)) else str(value)


SHORT = {HOLDS: "holds", READING: "reading", FAILS: "fails"}


def sensitivity_markdown(result: Sensitivity, names: dict | None = None, default_label: str = "default") -> str:
    """A Markdown table: claims as rows, the default and each change as columns.

    A changed verdict is bold; a check whose outcome changes is listed with
    its new outcome, e.g. ``u' (record) ✗``.
    """
    names = names or {}
    heads = [default_label] + [f"{names.get(p, p)} = {value_label(p, v)}" for p, v in result.columns[1:]]
    out = ["| # | " + " | ".join(heads) + " |", "|---" * (len(heads) + 1) + "|"]
    for i, row in enumerate(result.verdicts):
        cells = [SHORT[row[0]]]
        for j in range(1, len(result.columns)):
            text = f"**{SHORT[row[j]]}**" if row[j] != row[0] else SHORT[row[j]]
            flips = result.flips(i, j)
            if flips:
                text += ": " + ", ".join(f"{c.part} ({c.window}) {'✓' if c.passed else '✗'}" for c in flips)
            cells.append(text)
        out.append(f"| {i + 1} | " + " | ".join(map(_cell, cells)) + " |")
    return "\n".join(out)


# -- grids ------------------------------------------------------------------------

def grid_edges(index, shape, names=("c", "k")) -> tuple:
    """The edges of a grid on which `index` lies, e.g. ``("largest c",)``.

    >>> grid_edges((0, 5), (10, 10)), grid_edges((4, 9), (10, 10)), grid_edges((3, 3), (10, 10))
    (('smallest c',), ('largest k',), ())
    """
    shape = tuple(shape)
    index = tuple(int(i) for i in np.atleast_1d(index))
    if len(index) != len(shape) or len(names) < len(shape):
        raise ValueError(f"`index` {index} must have one entry per axis of `shape` {shape}")
    out = []
    for i, n, name in zip(index, shape, names):
        if not 0 <= i < n:
            raise ValueError(f"`index` {index} lies outside a grid of shape {shape}")
        if i == 0:
            out.append(f"smallest {name}")
        if i == n - 1:
            out.append(f"largest {name}")
    return tuple(out)


def edge_note(index, shape, names=("c", "k")) -> str:
    """``"on the grid's edge (largest c)"`` or ``"inside the grid"``, for a report.

    >>> edge_note((9, 3), (10, 10)), edge_note((3, 3), (10, 10))
    ("on the grid's edge (largest c)", 'inside the grid')
    """
    edges = grid_edges(index, shape, names)
    return f"on the grid's edge ({', '.join(edges)})" if edges else "inside the grid"
