"""The paper's Figures 2 and 3: two families of designs, their runs, a panel each, a table and a verdict.

Figure 2 shows the displacement u and Figure 3 the velocity u' of the same
runs: panel (a) fixes c and varies k, panel (b) fixes k and varies c. The
figure notebooks differ only in which of the two they draw, so everything
they do is here, once, with the quantity as an argument.

Units are SI, the paper's plain numbers read as one consistent system: m in
kg, c in N s/m, k in N/m, F in N, so u is in m and u' in m/s. Under each
panel, `panel_markdown` sets what the paper says of it against what the run
shows, with the windows and the trend tests of `backpack.audit`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _validation as check
from . import metrics, paper
from .audit import RECORD, STEADY, Check, Scored, falls, fmt, percent, reading, rises, verdict
from .forcing import DEFAULT_HARMONICS, SquareWave
from .model import Suspension
from .plotting import family_plot
from .results import Response
from .simulate import simulate, time_grid

#: quantity -> (axis label, the symbol in the table's header, its SI unit)
QUANTITIES = {
    "u": ("Displacement u (m)", "|u|", "m"),
    "v": ("Velocity u' (m/s)", "|u'|", "m/s"),
}
#: SI units of the design coefficients (the paper's plain numbers read as one consistent system)
UNITS = {"m": "kg", "c": "N s/m", "k": "N/m"}


@dataclass(frozen=True, eq=False)
class FigureRuns:
    """The two panels' runs on one time grid.

    Attributes
    ----------
    t : ndarray, shape (nt,)
    force : SquareWave
    a, b : Response
        Panel (a), c fixed and k varied, and panel (b), k fixed and c varied;
        each of shape (number of designs,) + (nt,).
    """

    t: np.ndarray
    force: SquareWave
    a: Response
    b: Response


def figure_runs(m, c_fixed, k_values, k_fixed, c_values, method="rk4", harmonics=DEFAULT_HARMONICS, h=paper.STEP,
                t_end=paper.T_END, u0=paper.U0, v0=paper.V0) -> FigureRuns:
    """Run both panels of Figures 2 and 3 (the arguments are the figure notebooks' parameters).

    `method` ``"exact"`` drives the packs with the exact square wave, every
    other method with the series of `harmonics` odd terms. Every argument is
    checked by `Suspension`, `SquareWave`, `time_grid` and `simulate`.
    """
    force = SquareWave() if method == "exact" else SquareWave(harmonics=harmonics)
    t = time_grid(t_end, h)
    panels = (Suspension(m, c_fixed, np.asarray(k_values, float)), Suspension(m, np.asarray(c_values, float), k_fixed))
    a, b = (simulate(s, t, force, u0, v0, method=method) for s in panels)
    return FigureRuns(t, force, a, b)


def panel(run: Response, quantity: str, letter: str):
    """One panel: a curve of `quantity` ("u" or "v") per design, labelled by the field that varies.

    Returns
    -------
    fig : matplotlib.figure.Figure
    data : dict
        The plotted columns for `backpack.plotting.save_figure`.
    """
    s = run.suspension
    varied, fixed = ("k", "c") if np.ndim(s.k) else ("c", "k")
    curves = {f"{varied} = {x:g} {UNITS[varied]}": y for x, y in zip(getattr(s, varied), getattr(run, quantity))}
    return family_plot(run.t, curves, QUANTITIES[quantity][0], letter,
                       legend_title=f"{fixed} = {getattr(s, fixed):g} {UNITS[fixed]}")


def design_table(runs: FigureRuns, quantity: str) -> str:
    """For each design: the peak of `quantity`, its amplitude over the last forcing period, the free period, the settling time.

    Numbers to three significant digits; one line per design, panel (a)'s first.
    """
    t = runs.t
    last_period = t >= t[-1] - runs.force.period
    _, symbol, unit = QUANTITIES[quantity]
    lines = [f"c in {UNITS['c']}, k in {UNITS['k']}; peak and late amplitude of {symbol} in {unit}",
             f"{'design':>16s} {'peak ' + symbol:>10s} {'late amplitude':>15s} "
             f"{'free period (s)':>16s} {'settling (s)':>13s}"]
    for run in (runs.a, runs.b):
        pack = run.suspension.broadcast()
        for i in range(pack.size):
            d = pack[i]
            y = getattr(run, quantity)[i]
            lines.append(f"{f'c = {d.c:g}, k = {d.k:g}':>16s} {np.abs(y).max():10.3g} "
                         f"{np.abs(y[last_period]).max():15.3g} {d.damped_period:16.3g} {d.settling_time():13.3g}")
    return "\n".join(lines)


# -- what the paper says about each panel, and what the recomputed panel shows ----

#: (panel letter, quantity) -> the paper's words about that panel (its discussion, ¶1-¶3)
PAPER_SAYS = {
    ("a", "u"): "the values of the pack motions u decrease as the stiffness k increases from 5 to 20 [...] "
                "the system vibrates with a higher frequency",
    ("b", "u"): "the same period of oscillation for different values of the damping coefficient. Decreasing the "
                "damping coefficient will increase the motion [...] the largest value of damping coefficient, "
                "c = 2, decays to zero faster",
    ("a", "v"): "the amplitude becomes larger as the stiffness values increase. However, the period of "
                "oscillation decreases",
    ("b", "v"): "the periods of oscillation for all damping coefficient values are similar. Decreasing the "
                "damping coefficient from 2 to 0.02 increases the velocity [...] a large value of the damping "
                "coefficient decays to zero faster",
}
#: relative spread below which the periods of panel (b) count as "the same" (as `backpack.audit.AuditSettings`)
SAME_PERIOD = 0.05


@dataclass(frozen=True)
class PanelFinding(Scored):
    """What the paper says about one panel and what the recomputed panel shows.

    Attributes
    ----------
    letter, quantity : str
        The panel ("a" or "b") and the quantity drawn ("u" or "v").
    says : str
        The paper's words (`PAPER_SAYS`).
    varied : str
        The varied coefficient and its values, in the order the checks read them.
    checks : tuple of backpack.audit.Check
        One per part of the statement and window; the verdict is computed from them.
    measured : dict of str -> ndarray, shape (designs,)
        The unrounded values behind the checks, in the same order: ``"record"``
        and ``"steady"`` peaks, ``"period"``, and for panel (b) ``"settling"``
        (measured) and ``"envelope"`` (closed form) settling times.
    """

    letter: str
    quantity: str
    says: str
    varied: str
    checks: tuple
    measured: dict

    def markdown(self) -> str:
        """The "paper says / we see" line, every number and outcome computed."""
        seen = "; ".join(f"{c.found} ({'as the paper says' if c.passed else 'not as the paper says'})"
                         for c in self.checks)
        tail = f": {self.reading}" if self.reading else ""
        return (f"**Panel ({self.letter}).** The paper says *\"{self.says}\"*. "
                f"We see, for {self.varied}: {seen}. **Verdict: {self.verdict}**{tail}.")


def _ordered(run: Response, varied: str):
    """Design indices in the order of the paper's statement: k rising, or c falling."""
    x = np.asarray(getattr(run.suspension, varied), float)
    return np.argsort(x) if varied == "k" else np.argsort(-x)


def panel_finding(run: Response, quantity: str, letter: str, t_after: float = 1.0,
                  tol: float = 0.02) -> PanelFinding:
    """Test the paper's statement about one panel of Figure 2 (`quantity` "u") or 3 ("v") on its run.

    Windows as in `backpack.audit`: the *record*, peaks taken after `t_after`
    so that the initial u'(0) is not mistaken for a response, and the *steady
    state* (`backpack.metrics.steady_state_peaks`). Periods are those of the
    decaying free oscillation, the transient u - u_ss, measured from its zero
    crossings while it lies outside the `tol` settling band. Panel (a) (k
    varied) checks that the peaks fall (u) or rise (u') and that the period
    falls as k rises; panel (b) (c varied) that the periods agree within
    `SAME_PERIOD`, that the peaks rise as c falls and that the largest c
    settles first (the `tol` settling time of the transient on the record,
    and of its closed-form envelope).

    Parameters
    ----------
    run : Response
        One panel of `figure_runs`, shape (designs, nt), at least two designs.
    quantity : {"u", "v"}
    letter : {"a", "b"}
    t_after : float
        Start of the record window for peaks, s; before the record's end.
    tol : float
        Settling band, a fraction of the transient's size.

    Returns
    -------
    PanelFinding

    Examples
    --------
    >>> runs = figure_runs(3.5, 2.0, [5.0, 20.0], 5.0, [2.0, 0.2], t_end=20.0)
    >>> f = panel_finding(runs.a, "u", "a")
    >>> f.verdict, f.checks[0].found
    ('holds', 'peak |u| after t = 1 s: 0.751, 0.294 m')
    """
    if quantity not in QUANTITIES:
        raise ValueError(f"`quantity` must be one of {sorted(QUANTITIES)}, got {quantity!r}")
    if (letter, quantity) not in PAPER_SAYS:
        raise ValueError(f"`letter` must be 'a' or 'b', got {letter!r}")
    t = run.t
    t_after = float(check.nonnegative("t_after", t_after))
    tol = check.fraction("tol", tol)
    if not t_after < t[-1]:
        raise ValueError(f"`t_after` must lie before the end of the record, {t[-1]:g} s; got {t_after!r}")
    s = run.suspension
    varied = "k" if np.ndim(s.k) else "c"
    if np.size(getattr(s, varied)) < 2:
        raise ValueError(f"`run` must hold at least two designs to show a trend, got {varied} = "
                         f"{getattr(s, varied)!r}")
    if (letter == "a") != (varied == "k"):
        raise ValueError(f"panel ({letter}) varies {'k' if letter == 'a' else 'c'}, but `run` varies {varied}")
    order = _ordered(run, varied)
    designs = Suspension(*(np.asarray(x)[order] for x in s.broadcast().coefficients()))
    y = getattr(run, quantity)[order]
    _, symbol, unit = QUANTITIES[quantity]
    record = np.abs(y[:, t >= t_after]).max(-1)
    steady = getattr(metrics.steady_state_peaks(designs, run.force, samples=4096),
                     "displacement" if quantity == "u" else "velocity")
    u_tr = metrics.transient(run)[0][order]
    settle = np.atleast_1d(metrics.settling_time(t, u_tr, tol))
    period = np.array([metrics.oscillation_period(t[t <= ts], row[t <= ts]) if ts > t[2] else np.inf
                       for ts, row in zip(settle, u_tr)])
    values = getattr(designs, varied)
    label = f"{varied} = {fmt(values)} {UNITS[varied]}"
    trend = audit_trend(quantity, varied)
    checks = [Check(symbol, RECORD, f"peak {symbol} after t = {t_after:g} s: {fmt(record)} {unit}", trend(record)),
              Check(symbol, STEADY, f"steady-state peak {fmt(steady)} {unit}", trend(steady))]
    if varied == "k":
        checks.append(Check("the period", RECORD, f"free period {fmt(period)} s", falls(period)))
    else:
        spread = float(np.max(period) / np.min(period) - 1)
        checks.insert(0, Check("the period", RECORD, f"free periods {fmt(period)} s, spread {percent(spread)}",
                               spread < SAME_PERIOD))
        envelope = np.atleast_1d(designs.settling_time(tol))
        shown = ", ".join(f"{x:.3g}" if np.isfinite(x) else f"> {t[-1]:g}" for x in settle)
        first = lambda x: bool(np.isfinite(x[0]) and np.all(x[0] < x[1:]))
        checks += [Check("the decay", RECORD, f"{percent(tol)} settling of u − u_ss at {shown} s", first(settle)),
                   Check("the decay", STEADY, f"{percent(tol)} settling of its envelope at {fmt(envelope)} s",
                         first(envelope))]
    measured = {"record": record, "steady": np.asarray(steady, float), "period": period}
    if varied == "c":
        measured.update(settling=settle, envelope=envelope)
    return PanelFinding(letter, quantity, PAPER_SAYS[(letter, quantity)], label, tuple(checks), measured)


def audit_trend(quantity: str, varied: str):
    """The trend the paper states for peaks of `quantity` along its ordering of `varied`.

    u falls as k rises, u' rises as k rises, both rise as c falls (`backpack.audit.rises`, `falls`).

    >>> audit_trend("v", "k")([0.55, 0.59, 0.65]), audit_trend("u", "k")([0.55, 0.59])
    (True, False)
    """
    return falls if (quantity, varied) == ("u", "k") else rises


#: method -> how the notebooks describe it
METHODS = {
    "rk4": "RK4 (the paper's method) on the Fourier series of {harmonics} odd harmonics",
    "analytic": "the closed-form solution for the Fourier series of {harmonics} odd harmonics",
    "scipy": "SciPy's adaptive solver on the Fourier series of {harmonics} odd harmonics",
    "exact": "the exact solution for the true square wave",
}


def method_sentence(method: str, harmonics: int, h: float, t_end: float, u0: float, v0: float) -> str:
    """The figure notebooks' statement of how the panels are computed, from their parameters.

    >>> method_sentence("exact", 50, 0.02, 20.0, 0.0, 1.0)
    "the exact solution for the true square wave, sampled every h = 0.02 s, from u(0) = 0 m and u'(0) = 1 m/s, over 0–20 s: shorter than the 15 s and 30 s the discussion mentions."
    """
    if method not in METHODS:
        raise ValueError(f"`method` must be one of {sorted(METHODS)}, got {method!r}")
    from .audit import CLAIMED_DECAY
    claimed = " s and ".join(f"{tt:g}" for _, tt in CLAIMED_DECAY) + " s"
    reach = (f"long enough for the {claimed} the discussion mentions" if t_end >= max(tt for _, tt in CLAIMED_DECAY)
             else f"shorter than the {claimed} the discussion mentions")
    step = "in steps of" if method == "rk4" else "sampled every"
    return (f"{METHODS[method].format(harmonics=harmonics)}, {step} h = {h:g} s, from u(0) = {u0:g} m "
            f"and u'(0) = {v0:g} m/s, over 0–{t_end:g} s: {reach}.")


def untested(run: Response) -> str:
    """Why the paper's statement about a panel cannot be tested on `run`, or ``""`` if it can.

    A trend needs two designs, and the steady state a damped pack.

    >>> runs = figure_runs(3.5, 2.0, [5.0, 10.0], 5.0, [2.0], t_end=10.0)
    >>> untested(runs.a), untested(runs.b)
    ('', 'it states a trend, and this panel has one design (c = 2 N s/m)')
    """
    s = run.suspension
    varied = "k" if np.ndim(s.k) else "c"
    values = np.atleast_1d(getattr(s, varied))
    if values.size < 2:
        return f"it states a trend, and this panel has one design ({varied} = {fmt(values)} {UNITS[varied]})"
    if np.any(np.asarray(s.c) == 0):
        return "an undamped pack (c = 0) never reaches the steady state the statement is tested in"
    return ""


def panel_markdown(run: Response, quantity: str, letter: str, t_after: float = 1.0) -> str:
    """The line under a panel: `panel_finding`'s, or why the statement is not tested on this run."""
    reason = untested(run)
    if reason:
        return f"**Panel ({letter}).** The paper's statement about this panel is not tested here: {reason}."
    return panel_finding(run, quantity, letter, t_after).markdown()
