"""The audit of the paper's discussion: each claim measured, with a verdict by a stated rule.

A claim is tested by one or more `Check` objects, each the outcome of one
part of the claim (u, u', the transient, ...) in one window:

* the *record* -- the paper's plotted run, 0 to ``t_end``; peaks of the
  response are taken after ``t_after``, so that the initial state u'(0) is
  not mistaken for a response;
* the *steady state* -- the periodic response left once the transient has
  gone;
* the *closed-form envelope* -- for the transient, its settling time
  2 m ln(1/tol) / c, a second measure of what the record measures.

An outcome is ✓ (passes), ✗ (fails), a *tie* (a superlative or comparison
won by no more than the effect threshold) or *n/a* (fixed in advance, or not
measurable on the record). The verdict follows `RULES`, computed from the
outcomes alone:

* R1 -- the verdict is scored on the paper's window, the record;
* R2 -- the steady state (and the envelope) is a robustness column; the
  steady state decides only for claims about the long-time state ("decays to
  zero", "stable");
* R3 -- a claim holds only if every asserted part holds; otherwise it *does
  not hold as stated*, and the verdict says what it is true of;
* R4 -- a superlative or comparison needs a win larger than the effect
  threshold; a tie is *not supported*;
* R5 -- trends and "the same" use one effect threshold, `AuditSettings.effect`;
* R6 -- a check fixed in advance or not measurable on the record is *n/a*,
  and a claim with no other check is n/a;
* R7 -- a verdict that flips under one of our analysis choices is *fragile*
  (`Sensitivity.fragile`).

`measure` runs the paper's sweeps once for given `AuditSettings`,
`score` turns the measurements into the claims (one builder per claim,
`CLAIMS`), `sensitivity` repeats both for other values of the choices.

The closed forms the checks lean on -- the damped period 2 pi / omega_d and
the envelope settling time 2 m ln(1/tol) / c of the free response -- are
textbook (e.g. D. J. Inman, *Engineering Vibration*, 4th ed., Pearson, 2014,
ch. 1).
"""
from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np

from .. import _validation as check
from .. import compat
from ..analysis import metrics
from .. import paper
from ..core.forcing import DEFAULT_HARMONICS, SquareWave
from ..core.model import Suspension
from ..core.results import Response
from ..core.simulate import simulate, time_grid
from ..core.solvers import rk4

HOLDS = "holds"
NOT_AS_STATED = "does not hold as stated"
NOT_SUPPORTED = "not supported"
FAILS = "does not hold"
UNTESTABLE = "n/a"
VERDICTS = (HOLDS, NOT_AS_STATED, NOT_SUPPORTED, FAILS, UNTESTABLE)

#: outcomes of one check
PASS, FAIL, TIE, NA = "✓", "✗", "tie", "n/a"
OUTCOMES = (PASS, FAIL, TIE, NA)

RECORD = "record"
STEADY = "steady state"
ENVELOPE = "closed-form envelope"
WINDOWS = (RECORD, STEADY, ENVELOPE)

#: the verdict rule, clause by clause, as the notebooks state it
RULES = {
    "R1": "a claim is scored on the paper's window, the plotted record",
    "R2": "the steady state and the closed-form envelope are robustness columns; the steady state decides "
          "only for a claim about the long-time state (\"decays to zero\", \"stable\")",
    "R3": "a claim holds only if every part it asserts holds; otherwise it does not hold as stated, and the "
          "verdict says what it is true of",
    "R4": "a superlative or a comparison needs a win larger than the effect threshold; a tie is not supported",
    "R5": "trends and \"the same\" use one effect threshold: a trend must change its quantity by more than it "
          "from the first design to the last, with no step back by more than it; \"the same\" must differ by "
          "less than it",
    "R6": "a check whose outcome is fixed in advance, or that cannot be measured on the record, is n/a; a claim "
          "left with no other check is n/a",
    "R7": "a verdict that changes under one of our analysis choices (not the paper's) is fragile, and names it",
}

#: ¶4 of the paper: at k = 5 the system "decays ... just after 15 seconds" with c = 2
#: and "only ... after 30 seconds" with c = 1, as (c, time in s)
CLAIMED_DECAY = ((2.0, 15.0), (1.0, 30.0))
#: samples a period for the sampled steady-state peaks of a truncated series
STEADY_SAMPLES = 4096
#: relative agreement within which a measured period is the forcing's (the steady state's is, by construction):
#: zero crossings interpolated linearly on the paper's step time it to about 2e-6 over a 20 s record, and
#: any real difference a claim could rest on is above the effect threshold, percents
FORCING_PERIOD_MATCH = 1e-4


# -- the form of a claim -------------------------------------------------------

@dataclass(frozen=True)
class Check:
    """One part of a claim tested in one window.

    Parameters
    ----------
    part : str
        What is measured, e.g. ``"u"``, ``"u'"``, ``"the transient"``.
    window : str
        One of `WINDOWS`.
    found : str
        The measured values, formatted for the table.
    outcome : str
        One of `OUTCOMES`; a bool is read as `PASS` or `FAIL`.
    why : str
        Why the outcome is a tie or n/a (e.g. "fixed in advance").
    """

    part: str
    window: str
    found: str
    outcome: str
    why: str = ""

    def __post_init__(self):
        if self.window not in WINDOWS:
            raise ValueError(f"`window` must be one of {WINDOWS}, got {self.window!r}")
        if isinstance(self.outcome, (bool, np.bool_)):
            object.__setattr__(self, "outcome", PASS if self.outcome else FAIL)
        if self.outcome not in OUTCOMES:
            raise ValueError(f"`outcome` must be a bool or one of {OUTCOMES}, got {self.outcome!r}")

    @property
    def passed(self) -> bool:
        return self.outcome == PASS

    @property
    def mark(self) -> str:
        return self.outcome + (f" ({self.why})" if self.why and self.outcome in (TIE, NA) else "")


def decides(c: Check, long_time: bool) -> bool:
    """Whether `c` enters the verdict (R1, R2): the record always, the steady state for a long-time claim."""
    return c.window == RECORD or (long_time and c.window == STEADY)


def _parts(checks) -> str:
    by_part: dict[str, list[str]] = {}
    for c in checks:
        by_part.setdefault(c.part, []).append(c.window)
    return " and ".join(f"{part} ({' and '.join(dict.fromkeys(w))})" for part, w in by_part.items())


def judge(checks, long_time: bool = False) -> tuple:
    """The verdict of `checks` by `RULES`, the clause that decided it, and what it is true of.

    Returns
    -------
    verdict : str
        One of `VERDICTS`.
    rule : str
        The deciding clause, e.g. ``"R3"``.
    reading : str
        For `NOT_AS_STATED` (and a tie): which parts the claim is true of and
        which not; else ``""``.

    Examples
    --------
    >>> judge([Check("u", RECORD, "", True), Check("u'", RECORD, "", False)])
    ('does not hold as stated', 'R3', "true of u (record); not of u' (record)")
    """
    checks = tuple(checks)
    if not checks:
        raise ValueError("`checks` must not be empty")
    deciding = [c for c in checks if decides(c, long_time)]
    live = [c for c in deciding if c.outcome != NA]
    if not live:
        return UNTESTABLE, "R6", ""
    passed = [c for c in live if c.outcome == PASS]
    failed = [c for c in live if c.outcome == FAIL]
    tied = [c for c in live if c.outcome == TIE]
    if not failed and not tied:
        return HOLDS, ("R3" if len(live) > 1 else "R1"), ""
    if passed:
        not_of = failed + tied
        text = f"true of {_parts(passed)}; not of {_parts(not_of)}"
        return (NOT_AS_STATED, "R3", text) if failed else (NOT_SUPPORTED, "R4", text)
    if failed:
        return FAILS, ("R3" if tied or len(failed) > 1 else "R1"), ""
    return NOT_SUPPORTED, "R4", ""


def verdict(checks, long_time: bool = False) -> str:
    """`judge`'s verdict."""
    return judge(checks, long_time)[0]


def reading(checks, long_time: bool = False) -> str:
    """`judge`'s reading: what a claim that does not hold as stated is true of, else ``""``."""
    return judge(checks, long_time)[2]


class Scored:
    """What holds `checks` and `long_time`: its verdict, rule and reading, computed from them alone."""

    @property
    def verdict(self) -> str:
        return judge(self.checks, self.long_time)[0]

    @property
    def rule(self) -> str:
        return judge(self.checks, self.long_time)[1]

    @property
    def reading(self) -> str:
        return judge(self.checks, self.long_time)[2]

    def verdict_line(self) -> str:
        """The verdict with the clause that decided it and what the claim is true of."""
        return (f"**{self.verdict}** ({self.rule})" + (f": {self.reading}" if self.reading else "")
                + (f" ({self.note})" if self.note else ""))


@dataclass(frozen=True)
class Claim(Scored):
    """A claim of the paper, the plain-language test and its checks; the verdict is computed.

    ``long_time`` marks a claim about the long-time state, whose steady-state
    checks decide (R2).

    Examples
    --------
    >>> c = Claim("¶1", "u falls", "peak |u|", (Check("u", RECORD, "1, 0.5", True),
    ...                                         Check("u", STEADY, "1, 2", False)))
    >>> c.verdict, c.rule
    ('holds', 'R1')
    """

    where: str
    quote: str
    test: str
    checks: tuple
    note: str = ""
    long_time: bool = False

    def __post_init__(self):
        object.__setattr__(self, "checks", tuple(self.checks))
        if not self.checks or not all(isinstance(c, Check) for c in self.checks):
            raise TypeError(f"`checks` must be a non-empty sequence of Check, got {self.checks!r}")


def percent(fraction: float) -> str:
    """A fraction as a percentage to 3 significant digits.

    >>> percent(0.02), percent(0.015), percent(0.05)
    ('2%', '1.5%', '5%')
    """
    return f"{100 * float(fraction):.3g}%"


UNMEASURABLE = "not measurable on the record"


def fmt(values, digits: int = 3) -> str:
    """Numbers joined for a table cell, rounded to `digits` significant digits; an infinity is not measurable.

    >>> fmt([0.75123, 13.6912]), fmt([np.inf, 8.46])
    ('0.751, 13.7', 'not measurable on the record, 8.46')
    """
    return ", ".join(f"{x:.{digits}g}" if np.isfinite(x) else UNMEASURABLE
                     for x in np.atleast_1d(np.asarray(values, float)))


def times_text(x, t_end: float) -> str:
    """Settling times for a table cell; one not reached within the record shows as "> t_end".

    >>> times_text([14.52, np.inf], 40.0)
    '14.5, > 40'
    """
    return ", ".join(f"{v:.3g}" if np.isfinite(v) else f"> {t_end:g}" for v in np.atleast_1d(x))


def _cell(text: str) -> str:
    return text.replace("|", "\\|")  # a bare "|" (as in |u|) would end the cell


def checks_text(checks, windows) -> list:
    """One table cell per window: its checks' parts, findings and outcomes."""
    return ["; ".join(f"{x.part}: {x.found} {x.mark}" for x in checks if x.window == w) or "–" for w in windows]


def claims_markdown(claims, record_label: str = "Record", robustness_label: str = "Steady state; envelope",
                    fragile: dict | None = None) -> str:
    """A Markdown table of `Claim` rows, numbered: the deciding window, the robustness windows, the verdict.

    `fragile` maps a claim's index (0-based) to the choices that flip its
    verdict (`Sensitivity.fragile`); such a verdict is labelled fragile (R7).
    """
    fragile = fragile or {}
    head = (f"| # | Where | The paper | Test | {record_label} | {robustness_label} | Verdict (rule) |\n"
            "|---|---|---|---|---|---|---|\n")
    rows = []
    for i, c in enumerate(claims):
        record, = checks_text(c.checks, (RECORD,))
        robust = "; ".join(x for x in checks_text(c.checks, (STEADY, ENVELOPE)) if x != "–") or "–"
        if c.long_time:
            robust = "decides (long-time claim): " + robust
        v = c.verdict_line() + (f"; **fragile** (R7): flips with {', '.join(fragile[i])}" if fragile.get(i) else "")
        rows.append("| " + " | ".join([str(i + 1), _cell(c.where), f"*{_cell(c.quote)}*", _cell(c.test),
                                       _cell(record), _cell(robust), _cell(v)]) + " |")
    return head + "\n".join(rows)


def tally(claims) -> dict:
    """``{verdict: count}`` over `claims`, in the order of `VERDICTS`."""
    return {v: sum(c.verdict == v for c in claims) for v in VERDICTS}


# -- trends, sameness and wins, by one effect threshold (R4, R5) ----------------

def _finite(x) -> bool:
    return bool(np.all(np.isfinite(np.asarray(x, float))))


def rises(x, effect: float) -> str:
    """`PASS` if `x` rises by more than `effect` from first to last with no step back by more than it.

    `NA` if a value is not measurable (not finite), `FAIL` otherwise.

    >>> rises([1.0, 1.5, 2.0], 0.05), rises([1.0, 1.02], 0.05), rises([1.0, np.inf], 0.05)
    ('✓', '✗', 'n/a')
    """
    x = np.asarray(x, float)
    if x.size < 2 or not _finite(x) or np.any(x <= 0):
        return NA
    total = x[-1] / x[0] - 1
    back = np.min(x[1:] / x[:-1] - 1)
    return PASS if total > effect and back > -effect else FAIL


def falls(x, effect: float) -> str:
    """`rises` of 1/x: a fall by more than `effect` with no step up by more than it.

    >>> falls([5.41, 3.77, 2.65], 0.05), falls([5.414, 5.295, 5.258, 5.257], 0.05)
    ('✓', '✗')
    """
    x = np.asarray(x, float)
    if x.size < 2 or not _finite(x) or np.any(x <= 0):
        return NA
    return rises(1.0 / x, effect)


def same(x, effect: float) -> str:
    """`PASS` if `spread` is below `effect`; `NA` if a value is not measurable.

    >>> same([5.41, 5.26], 0.05), same([5.41, 4.0], 0.05)
    ('✓', '✗')
    """
    return NA if not _finite(x) else PASS if spread(x) < effect else FAIL


def spread(x) -> float:
    """Relative spread max/min - 1."""
    x = np.asarray(x, float)
    return float(np.max(x) / np.min(x) - 1)


def least(first, others, effect: float) -> str:
    """Whether `first` is smaller than every one of `others` by more than `effect` (R4).

    `TIE` if the smallest other lies within `effect` of it, `FAIL` if it is
    smaller by more, `NA` if `first` is not measurable (an other that is not
    is larger than anything measured).

    >>> least(14.5, [27.5, np.inf], 0.05), least(14.52, [14.30, 16.6], 0.05), least(0.75, [0.29], 0.05)
    ('✓', 'tie', '✗')
    """
    first = float(first)
    best = float(np.min(np.asarray(others, float)))
    if not np.isfinite(first):
        return NA
    if best > first * (1 + effect):
        return PASS
    return TIE if best >= first * (1 - effect) else FAIL


# -- what is measured ------------------------------------------------------------

#: where each analysis choice comes from: the paper, or the compendium
ORIGIN = {
    "m": "the paper's", "h": "the paper's", "u0": "the paper's", "v0": "the paper's",
    "t_end": "ours (the paper prints no time span)",
    "harmonics": "ours (the paper does not say how many terms)",
    "t_after": "ours", "tol": "ours (the paper gives no band)", "effect": "ours",
    "intermediate": "ours (the text names k = 5 to 20, c = 2, 1 and 0.02 only)",
}


def unresolved_step(designs: Suspension, h: float, force: SquareWave) -> str:
    """Why RK4 at step `h` does not resolve the series `force` on `designs`, or ``""`` if it does.

    The criterion is the package's one (`backpack.core.solvers.rk4.resolves`):
    a coarser RK4 step turns step error into the response, and checks on such
    a record say nothing about the paper.

    >>> pack = Suspension(3.5, 2.0, 5.0)
    >>> unresolved_step(pack, 0.02, SquareWave(harmonics=50))
    ''
    >>> unresolved_step(pack, 0.5, SquareWave(harmonics=50))
    "its highest harmonic, 99 rad/s, takes 49.50 rad per step and RK4's steady response is off by up to 17 % (more than 0.1 %)"
    """
    system, sinusoids = designs.system("force"), force.sinusoids()
    if rk4.resolves(system, h, sinusoids):
        return ""
    return rk4.resolution_message(h, sinusoids, rk4.resolution_error(system, h, sinusoids))


def resolves_forcing(h: float, harmonics: int) -> bool:
    """Former test of a step against the series' highest harmonic (deprecated): use `unresolved_step`.

    It now judges the paper's designs (`paper_designs`) on the package's one
    criterion.
    """
    compat.warn("`backpack.paper.audit.resolves_forcing(h, harmonics)`",
                "`unresolved_step(designs, h, force)` (the designs' steady error, `backpack.core.solvers.rk4.resolves`)")
    return not unresolved_step(paper_designs()["paper"], h, SquareWave(harmonics=harmonics))


@dataclass(frozen=True)
class AuditSettings:
    """The choices behind one audit run; the paper states m, h, u(0), u'(0) and the designs' ranges.

    Parameters
    ----------
    m, h : float
        Mass (kg) and RK4 step (s).
    t_end : float
        Length of the record, s.
    harmonics : int or None
        Odd harmonics of the forcing series; None for the exact square wave,
        whose runs use the exact solution instead of RK4.
    u0, v0 : float
        Initial displacement (m) and velocity (m/s).
    tol : float
        Settling band, a fraction of the transient's size.
    effect : float
        The one effect threshold of trends, "the same" and wins (R4, R5), relative.
    t_after : float
        Start of the record window for peaks of the response, s.
    intermediate : bool
        Whether the sweeps include the designs the text does not name (k = 10, 15; c = 0.2).
    """

    m: float = paper.MASS
    h: float = paper.STEP
    t_end: float = paper.T_END
    harmonics: int | None = DEFAULT_HARMONICS
    u0: float = paper.U0
    v0: float = paper.V0
    tol: float = 0.02
    effect: float = 0.05
    t_after: float = 1.0
    intermediate: bool = True

    def __post_init__(self):
        for name in ("m", "h", "t_end"):
            object.__setattr__(self, name, float(check.positive(name, getattr(self, name))))
        for name in ("u0", "v0"):
            object.__setattr__(self, name, float(check.finite(name, getattr(self, name))))
        object.__setattr__(self, "t_after", float(check.nonnegative("t_after", self.t_after)))
        object.__setattr__(self, "tol", check.fraction("tol", self.tol))
        object.__setattr__(self, "effect", check.fraction("effect", self.effect))
        if not isinstance(self.intermediate, (bool, np.bool_)):
            raise TypeError(f"`intermediate` must be a bool, got {self.intermediate!r}")
        if self.harmonics is not None:
            object.__setattr__(self, "harmonics", check.positive_int("harmonics", self.harmonics))
        period = SquareWave().period
        if not self.t_after + period <= self.t_end:
            raise ValueError(f"`t_end` must exceed `t_after` by at least one forcing period ({period:.4g} s), "
                             f"got t_end = {self.t_end!r} and t_after = {self.t_after!r}")
        if self.h > self.t_end / 10:
            raise ValueError(f"`h` must be at most t_end / 10 = {self.t_end / 10:g} s, got {self.h!r}")
        why = "" if self.harmonics is None else unresolved_step(paper_designs(self.m, self.intermediate)["paper"],
                                                                self.h, self.force)
        if why:
            raise ValueError(f"`h` must resolve the series' harmonics on the audited designs, got h = {self.h!r}: "
                             f"{why}; a coarser step measures step error")

    @property
    def force(self) -> SquareWave:
        return SquareWave(harmonics=self.harmonics)

    @property
    def method(self) -> str:
        return "rk4" if self.harmonics is not None else "exact"


def paper_designs(m: float = paper.MASS, intermediate: bool = True) -> dict:
    """The paper's sweeps: ``{"k": ..., "c": ..., "paper": all its distinct designs}``.

    ``"paper"`` lists the k sweep first, so its first design is c = 2, k = 5.
    Without `intermediate`, only the designs the text names: k from 5 to 20,
    c = 2, 1 and 0.02.

    >>> paper_designs(intermediate=False)["k"].k
    array([ 5., 20.])
    """
    k_values = paper.K_VALUES if intermediate else tuple(k for k in paper.K_VALUES if k in paper.NAMED_K)
    c_values = paper.C_VALUES if intermediate else tuple(c for c in paper.C_VALUES if c in paper.NAMED_C)
    k_sweep = Suspension(m, paper.FIXED_C, np.array(k_values))
    c_sweep = Suspension(m, np.array(c_values), paper.FIXED_K)
    pairs = [(paper.FIXED_C, k) for k in k_values]
    pairs += [(c, paper.FIXED_K) for c in c_values if (c, paper.FIXED_K) not in pairs]
    c_all, k_all = np.array(pairs).T
    return {"k": k_sweep, "c": c_sweep, "paper": Suspension(m, c_all, k_all)}


@dataclass(frozen=True, eq=False)
class Sweep:
    """Measurements of one family of designs, each array of shape (designs,).

    Record peaks are over ``t >= t_after``; ``record_v_all`` is over the whole
    record, u'(0) included. Periods: of the transient u - u_ss on the record
    (`transient_measures`) and of u_ss.
    Settling: measured on the record's transient and from the closed-form
    envelope, at ``tol`` and at ``tol / 2``. ``t_end``: the record's length;
    ``t`` and ``transient``: the record's times and its transient u - u_ss.
    """

    suspension: Suspension
    t_end: float
    record_u: np.ndarray
    record_v: np.ndarray
    record_v_all: np.ndarray
    steady_u: np.ndarray
    steady_v: np.ndarray
    period_record: np.ndarray
    period_steady: np.ndarray
    forcing_period: float
    settle_record: np.ndarray
    settle_record_fine: np.ndarray
    settle_envelope: np.ndarray
    settle_envelope_fine: np.ndarray
    t: np.ndarray
    transient: np.ndarray


#: the band, a fraction of the transient's size, outside which its zero crossings time its period: far
#: above the record's step error (about 1e-6 of it at the paper's h) and independent of the settling band
PERIOD_BAND = 1e-3


def transient_measures(t, u_tr, tol: float):
    """Settling time of each transient (`metrics.measured_settling_time`) and its period, both from the record.

    The period is the mean spacing of the upward zero crossings while the
    transient lies outside `PERIOD_BAND` of its size (over the whole record if
    it never falls inside); ``inf`` where fewer than two crossings happen
    there: not measurable on the record.

    Returns
    -------
    settle, period : ndarray, shape ``u_tr.shape[:-1]``
    """
    u_tr = np.atleast_2d(u_tr)
    settle = np.atleast_1d(metrics.measured_settling_time(t, u_tr, tol))
    window = np.atleast_1d(metrics.measured_settling_time(t, u_tr, PERIOD_BAND))
    period = np.array([metrics.oscillation_period(t[t <= min(ts, t[-1])], row[t <= min(ts, t[-1])])
                       if ts >= t[2] else np.inf for ts, row in zip(window, u_tr)])
    return settle, period


def measure_run(run: Response, settings: AuditSettings) -> Sweep:
    """The measurements of a simulated family `run` (designs on its first axis), as `measure` makes them."""
    if not isinstance(run, Response):
        raise TypeError(f"`run` must be a backpack.Response, got {type(run).__name__}")
    t, s = run.t, Suspension(*run.suspension.parameters(run.shape))
    late = t >= settings.t_after
    steady = metrics.steady_state_peaks(s, run.force, samples=STEADY_SAMPLES)
    u_tr, _ = metrics.transient(run)
    u_ss, _ = metrics.steady_state(s, t, run.force)
    settle, period = transient_measures(t, u_tr, settings.tol)
    settle_fine, _ = transient_measures(t, u_tr, settings.tol / 2)
    return Sweep(
        s, float(t[-1]), np.abs(run.u[:, late]).max(-1), np.abs(run.v[:, late]).max(-1), np.abs(run.v).max(-1),
        np.atleast_1d(steady.displacement), np.atleast_1d(steady.velocity), period,
        np.atleast_1d(metrics.oscillation_period(t, u_ss)), run.force.period, settle, settle_fine,
        np.atleast_1d(s.envelope_settling_time(settings.tol)), np.atleast_1d(s.envelope_settling_time(settings.tol / 2)),
        t, np.atleast_2d(u_tr))


def measure(settings: AuditSettings = AuditSettings()) -> dict:
    """Run the paper's sweeps under `settings`: ``{"k": Sweep, "c": Sweep, "paper": Sweep}``."""
    t = time_grid(settings.t_end, settings.h)
    return {name: measure_run(simulate(s, t, settings.force, u0=settings.u0, v0=settings.v0,
                                       method=settings.method), settings)
            for name, s in paper_designs(settings.m, settings.intermediate).items()}


# -- the claims: one builder each ------------------------------------------------

def _after(settings) -> str:
    return f"t ≥ {settings.t_after:g} s"


def _at_c(sweep: Sweep) -> str:
    return f"(c = {float(np.atleast_1d(sweep.suspension.c)[0]):g})"


def _at_k(sweep: Sweep) -> str:
    return f"(k = {float(np.atleast_1d(sweep.suspension.k)[0]):g})"


def _c_from(c: Sweep) -> str:
    values = np.atleast_1d(c.suspension.c)
    return f"c falls from {values[0]:g} to {values[-1]:g} {_at_k(c)}"


def _steady_period_check(sweep: Sweep, test, effect: float) -> Check:
    """The period of u_ss: n/a when it is the forcing's for every design, as it is by construction (R6)."""
    p = sweep.period_steady
    if np.allclose(p, sweep.forcing_period, rtol=FORCING_PERIOD_MATCH, atol=0):
        return Check("the period", STEADY, f"{fmt(p)} s", NA, "fixed in advance: the forcing's period")
    return Check("the period", STEADY, f"{fmt(p)} s", test(p, effect))


def _period_found(p, prefix: str = "") -> tuple:
    """A period check's text and, for a period not measurable on the record, its n/a reason."""
    return f"{prefix}{fmt(p, 4)} s", ("" if _finite(p) else UNMEASURABLE)


def _outcome(test, x, effect):
    out = test(x, effect)
    return out, (UNMEASURABLE if out == NA else "")


def claim_u_falls_with_k(meas, settings) -> Claim:
    k = meas["k"]
    e = settings.effect
    return Claim(
        "Fig. 2(a), ¶1", "the values of the pack motions u decrease as the stiffness k increases from 5 to 20",
        f"does peak |u| fall as k rises {_at_c(k)}? record: {_after(settings)}; steady state: its peak",
        (Check("u", RECORD, f"{fmt(k.record_u)} m", *_outcome(falls, k.record_u, e)),
         Check("u", STEADY, f"{fmt(k.steady_u)} m", *_outcome(falls, k.steady_u, e))))


def claim_period_falls_with_k(meas, settings) -> Claim:
    k = meas["k"]
    text, why = _period_found(k.period_record)
    return Claim(
        "Fig. 2(a), ¶1; Fig. 3(a), ¶2", "the period of oscillation decreases as k increases",
        f"does the period fall as k rises? record: the decaying oscillation u − u_ss (zero crossings while it "
        f"is outside {percent(PERIOD_BAND)} of its size); steady state: the period of u_ss",
        (Check("the period", RECORD, text, falls(k.period_record, settings.effect), why),
         _steady_period_check(k, falls, settings.effect)))


def claim_same_period_over_c(meas, settings) -> Claim:
    c = meas["c"]
    values = np.atleast_1d(c.suspension.c)
    p = c.period_record
    found = (f"{fmt(p, 4)} s, spread {spread(p):.1%}" if _finite(p) else f"{fmt(p, 4)} s")
    return Claim(
        "Fig. 2(b), ¶1; Fig. 3(b), ¶3", "the same period of oscillation for different values of the damping coefficient",
        f"do the periods over c = {values[0]:g}…{values[-1]:g} {_at_k(c)} differ by less than "
        f"{percent(settings.effect)}? Windows as in claim 2",
        (Check("the period", RECORD, found, same(p, settings.effect), "" if _finite(p) else UNMEASURABLE),
         _steady_period_check(c, same, settings.effect)))


def claim_motion_rises_as_c_falls(meas, settings) -> Claim:
    c = meas["c"]
    e = settings.effect
    return Claim(
        "Fig. 2(b), 3(b), ¶1, ¶3", "decreasing the damping coefficient will increase the motion [and the velocity]",
        f"do peak |u| and |u'| rise as {_c_from(c)}? record: {_after(settings)}; steady state: its peaks",
        (Check("u", RECORD, f"{fmt(c.record_u)} m", *_outcome(rises, c.record_u, e)),
         Check("u'", RECORD, f"{fmt(c.record_v)} m/s", *_outcome(rises, c.record_v, e)),
         Check("u", STEADY, f"{fmt(c.steady_u)} m", *_outcome(rises, c.steady_u, e)),
         Check("u'", STEADY, f"{fmt(c.steady_v)} m/s", *_outcome(rises, c.steady_v, e))))


def _u_itself(sweep: Sweep, index, settings) -> Check:
    """u itself has decayed to zero: its steady-state peak within tol of its record peak (one check per quantity)."""
    ok = np.all(sweep.steady_u[index] <= settings.tol * sweep.record_u[index])
    return Check("u itself", STEADY, f"u_ss peak {fmt(sweep.steady_u[index])} m", bool(ok))


def claim_largest_c_decays_first(meas, settings) -> Claim:
    c = meas["c"]
    first = c.suspension[0]
    e = settings.effect
    return Claim(
        "Fig. 2(b), 3(b), ¶1, ¶3", "the amplitude of the largest value of damping coefficient, c = 2, decays to zero "
        "faster than do the smaller values",
        f"does c = {first.c:g} settle first (k = {first.k:g}), and does u itself reach zero? The transient's "
        f"{percent(settings.tol)} settling time measured on the record, and from its closed-form envelope; u: the "
        f"peak of u_ss against {percent(settings.tol)} of its record peak",
        (Check("the transient", RECORD, f"settles at {times_text(c.settle_record, c.t_end)} s",
               least(c.settle_record[0], c.settle_record[1:], e)),
         Check("the transient", ENVELOPE, f"{fmt(c.settle_envelope)} s",
               least(c.settle_envelope[0], c.settle_envelope[1:], e)),
         _u_itself(c, 0, settings)), long_time=True)


def claim_velocity_rises_with_k(meas, settings) -> Claim:
    k = meas["k"]
    e = settings.effect
    return Claim(
        "Fig. 3(a), ¶2", "the amplitude [of the velocity] becomes larger as the stiffness values increase",
        f"does peak |u'| rise with k {_at_c(k)}? record: {_after(settings)}, past the initial u'(0); steady state: "
        "its peak",
        (Check("u'", RECORD, f"{fmt(k.record_v)} m/s", *_outcome(rises, k.record_v, e)),
         Check("u'", STEADY, f"{fmt(k.steady_v)} m/s", *_outcome(rises, k.steady_v, e))),
        note=(f"over the whole record the peak is |u'(0)| = {abs(settings.v0):.3g} m/s for every k"
              if np.allclose(k.record_v_all, abs(settings.v0), rtol=1e-4, atol=0) else ""))


def _ratio(x) -> float:
    return float(np.max(x) / np.min(x))


def claim_damping_stronger(meas, settings) -> Claim:
    k, c = meas["k"], meas["c"]
    checks = []
    for window, attr in ((RECORD, "record"), (STEADY, "steady")):
        for part, q in (("u", "u"), ("u'", "v")):
            rc, rk = _ratio(getattr(c, f"{attr}_{q}")), _ratio(getattr(k, f"{attr}_{q}"))
            checks.append(Check(part, window, f"c {rc:.3g}×, k {rk:.3g}×", least(1 / rc, [1 / rk], settings.effect)))
    return Claim(
        "¶4", "changes in the damping coefficient had a stronger changing effect on the amplitudes of the "
        "displacements and the velocities [...] than on stiffness",
        f"is max/min of peak |u| and |u'| larger over the c sweep than over the k sweep, by more than "
        f"{percent(settings.effect)}? record: {_after(settings)}; steady state: its peaks", tuple(checks))


def exact_band(m: float = paper.MASS) -> tuple:
    """The settling bands e^{-c t / 2m} at which the envelope gives the paper's times exactly, one per (c, t).

    >>> [round(x, 5) for x in exact_band()]
    [0.01376, 0.01376]
    """
    return tuple(float(np.exp(-c * tt / (2 * m))) for c, tt in CLAIMED_DECAY)


def claim_decay_times(meas, settings) -> Claim:
    c = meas["c"]
    c_values = list(np.atleast_1d(c.suspension.c))
    rows = [(c_values.index(cc), cc, tt) for cc, tt in CLAIMED_DECAY if cc in c_values]
    checks = []
    for i, cc, tt in rows:
        coarse, fine = c.settle_record[i], c.settle_record_fine[i]
        text = f"{times_text(coarse, c.t_end)}–{times_text(fine, c.t_end)} s"
        measurable = np.isfinite(coarse) and np.isfinite(fine)
        checks.append(Check(f"the transient, c = {cc:g}", RECORD, text,
                            bool(coarse <= tt <= fine) if measurable else NA, "" if measurable else UNMEASURABLE))
        env = f"{c.settle_envelope[i]:.3g}–{c.settle_envelope_fine[i]:.3g} s"
        checks.append(Check(f"the transient, c = {cc:g}", ENVELOPE, env,
                            bool(c.settle_envelope[i] <= tt <= c.settle_envelope_fine[i])))
    checks.append(_u_itself(c, [i for i, _, _ in rows], settings))
    bands = exact_band(float(c.suspension.m if np.ndim(c.suspension.m) == 0 else c.suspension.m[0]))
    one_band = np.allclose(bands, bands[0], rtol=1e-9, atol=0)
    times = " and ".join(f"{tt:g} s (c = {cc:g})" for cc, tt in CLAIMED_DECAY)
    at_band = np.atleast_1d(metrics.measured_settling_time(c.t, c.transient[[i for i, _, _ in rows]], bands[0]))
    note = (f"one band reproduces both times exactly on the envelope: tol = e^(−c t/2m) = {percent(bands[0])}, "
            f"the strongest support the paper gets; measured on the record at that band the transient settles at "
            f"{times_text(at_band, c.t_end)} s" if one_band else "no single band reproduces both times on the envelope: e^(−c t/2m) = "
            + ", ".join(percent(b) for b in bands))
    return Claim(
        "¶4", "by taking [...] k = 5 and [...] c = 2, the system decays fairly quickly just after 15 seconds. "
        "However, with k = 5 and c = 1, the system only decays to zero after 30 seconds",
        f"do {times} lie between the transient's {percent(settings.tol)} and {percent(settings.tol / 2)} settling "
        "times (measured on the record; closed-form envelope), and does u itself reach zero (as in claim 5)?",
        tuple(checks), note=note, long_time=True)


def claim_best_design(meas, settings) -> Claim:
    p = meas["paper"]
    n, e = p.suspension.size, settings.effect
    t_end = p.t_end
    first = p.suspension[0]
    return Claim(
        "¶4, Conclusion", "the vibration system for both displacement and velocity oscillates with a stable "
        "condition damping value of c = 2 and spring stiffness of k = 5",
        f"of the paper's {n} designs, does c = {first.c:g}, k = {first.k:g} settle first "
        f"({percent(settings.tol)}; measured on the record, closed-form envelope) and move least (peak |u|; record "
        f"{_after(settings)}, steady state), each by more than {percent(e)}?",
        (Check("settling", RECORD, f"{times_text(p.settle_record[0], t_end)} s, others "
                                   f"{times_text(p.settle_record[1:].min(), t_end)} s or more",
               least(p.settle_record[0], p.settle_record[1:], e)),
         Check("settling", ENVELOPE, f"{p.settle_envelope[0]:.3g} s, others {p.settle_envelope[1:].min():.3g} s or more",
               least(p.settle_envelope[0], p.settle_envelope[1:], e)),
         Check("motion", RECORD, f"{p.record_u[0]:.3g} m, others {p.record_u[1:].min():.3g}–{p.record_u[1:].max():.3g} m",
               least(p.record_u[0], p.record_u[1:], e)),
         Check("motion", STEADY, f"{p.steady_u[0]:.3g} m, others {p.steady_u[1:].min():.3g}–{p.steady_u[1:].max():.3g} m",
               least(p.steady_u[0], p.steady_u[1:], e))), long_time=True)


def claim_faster_vibration(meas, settings) -> Claim:
    c = meas["c"]
    p = c.period_record
    found = f"{fmt(p, 4)} s" + (f" (change {spread(p):.2%})" if _finite(p) else "")
    return Claim(
        "¶4", "other smaller values of the damping coefficient make the system vibrate more rapidly",
        f"does the period fall by more than {percent(settings.effect)} as {_c_from(c)}? Windows as in claim 2 "
        "(the time to equilibrium is claim 5)",
        (Check("the period", RECORD, found, falls(p, settings.effect), "" if _finite(p) else UNMEASURABLE),
         _steady_period_check(c, falls, settings.effect)))


#: the claims in the order of the paper's discussion, the untested "more rapidly" last
CLAIMS = (claim_u_falls_with_k, claim_period_falls_with_k, claim_same_period_over_c, claim_motion_rises_as_c_falls,
          claim_largest_c_decays_first, claim_velocity_rises_with_k, claim_damping_stronger, claim_decay_times,
          claim_best_design, claim_faster_vibration)


def claim_key(build) -> str:
    """The key of a claim builder of `CLAIMS`, e.g. ``"u_falls_with_k"``."""
    return build.__name__.removeprefix("claim_")


def score(meas: dict, settings: AuditSettings = AuditSettings()) -> tuple:
    """The paper's claims, each with its checks, from `measure`'s output: `CLAIMS` applied in turn."""
    return tuple(build(meas, settings) for build in CLAIMS)


def audit(settings: AuditSettings = AuditSettings()) -> tuple:
    """`score` of `measure`: the claims under `settings`.

    Examples
    --------
    >>> claims = audit(AuditSettings(t_end=20.0))
    >>> claims[0].verdict, claims[7].checks[2].mark
    ('holds', 'n/a (not measurable on the record)')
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
        return tuple(o for b, o in zip(base, other) if b.outcome != o.outcome)

    def changes(self, claim: int) -> tuple:
        """The parameters under which the verdict of claim `claim` changes."""
        row = self.verdicts[claim]
        return tuple(dict.fromkeys(self.columns[j][0] for j in range(1, len(self.columns)) if row[j] != row[0]))

    @property
    def fragile(self) -> dict:
        """Claim index -> our choices (`ORIGIN` not the paper's) that change its verdict (R7)."""
        out = {i: tuple(p for p in self.changes(i) if not ORIGIN.get(p, "ours").startswith("the paper"))
               for i in range(len(self.claims[0]))}
        return {i: ps for i, ps in out.items() if ps}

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
    if name == "intermediate":
        return "included" if value else "left out"
    if name in ("tol", "effect"):
        return percent(value)
    unit = {"t_end": " s", "v0": " m/s", "u0": " m", "h": " s", "t_after": " s", "m": " kg"}.get(name, "")
    return f"{value:g}{unit}" if isinstance(value, (int, float)) else str(value)


SHORT = {HOLDS: "holds", NOT_AS_STATED: "not as stated", NOT_SUPPORTED: "not supported", FAILS: "fails",
         UNTESTABLE: "n/a"}


def sensitivity_markdown(result: Sensitivity, names: dict | None = None, default_label: str = "default") -> str:
    """A Markdown table: claims as rows, the default and each change as columns, and a fragility column.

    A changed verdict is bold; a check whose outcome changes is listed with
    its new outcome, e.g. ``u' (record) ✗``. Each column head says whether the
    choice is the paper's or ours (`ORIGIN`).
    """
    names = names or {}
    heads = [default_label] + [f"{names.get(p, p)} = {value_label(p, v)} ({ORIGIN.get(p, 'ours').split(' (')[0]})"
                               for p, v in result.columns[1:]]
    out = ["| # | " + " | ".join(heads) + " | fragile (R7) |", "|---" * (len(heads) + 2) + "|"]
    fragile = result.fragile
    for i, row in enumerate(result.verdicts):
        cells = [SHORT[row[0]]]
        for j in range(1, len(result.columns)):
            text = f"**{SHORT[row[j]]}**" if row[j] != row[0] else SHORT[row[j]]
            flips = result.flips(i, j)
            if flips:
                text += ": " + ", ".join(f"{c.part} ({c.window}) {c.outcome}" for c in flips)
            cells.append(text)
        cells.append("**fragile**: " + ", ".join(names.get(p, p) for p in fragile[i]) if i in fragile else "no")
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
