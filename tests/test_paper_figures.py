"""Figures 2 and 3: SI labels, and the "paper says / we see" line checked against independent answers."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from backpack import audit, paper
from backpack.forcing import SquareWave
from backpack.model import Suspension
from backpack.paper_figures import (PAPER_SAYS, figure_runs, method_sentence, panel, panel_finding,
                                    panel_markdown)


@pytest.fixture(scope="module")
def runs():
    return figure_runs(paper.MASS, paper.FIXED_C, paper.K_VALUES, paper.FIXED_K, paper.C_VALUES)


def test_axis_legend_and_csv_speak_si(runs):
    import matplotlib.pyplot as plt

    fig, data = panel(runs.b, "v", "b")
    ax = fig.axes[0]
    assert ax.get_ylabel() == "Velocity u' (m/s)" and ax.get_xlabel() == "Time t (s)"
    assert ax.get_legend().get_title().get_text() == f"k = {paper.FIXED_K:g} N/m"
    header = list(data)
    assert header[0] == "Time t (s)"
    assert header[1:] == [f"Velocity u' (m/s) [c = {c:g} N s/m]" for c in paper.C_VALUES]
    plt.close(fig)
    fig, data = panel(runs.a, "u", "a")
    assert fig.axes[0].get_legend().get_title().get_text() == f"c = {paper.FIXED_C:g} N s/m"
    assert all(h.startswith("Displacement u (m) [k = ") and h.endswith(" N/m]") for h in list(data)[1:])
    assert not any("mm" in h for h in data)
    plt.close(fig)


def _scipy_peak_after(s: Suspension, t_after: float, t_end: float, which: int) -> float:
    """Largest |u| (which 0) or |u'| (1) after t_after from an independent adaptive solve of the 50-term series."""
    force = SquareWave(harmonics=50)
    sol = solve_ivp(lambda t, z: [z[1], (force(np.array([t]))[0] - s.c * z[1] - s.k * z[0]) / s.m],
                    (0.0, t_end), [paper.U0, paper.V0], method="DOP853", rtol=1e-10, atol=1e-12,
                    t_eval=np.arange(round(t_after / 0.002), round(t_end / 0.002) + 1) * 0.002)
    return float(np.abs(sol.y[which]).max())


@pytest.mark.parametrize("quantity, which", [("u", 0), ("v", 1)])
def test_record_peaks_agree_with_an_independent_solver(runs, quantity, which):
    # RK4 at h = 0.02 s is accurate to about 1e-6 here, but its peaks are sampled every 0.02 s and
    # scipy's every 0.002 s: at a peak a curve of period 2.6 s or more moves by at most
    # (2 pi / 2.6 * 0.01)^2 / 2 = 3e-4 of its size between samples, so rtol 1e-3
    record = panel_finding(runs.a, quantity, "a").measured["record"]
    designs = runs.a.suspension.broadcast()
    expected = [_scipy_peak_after(designs[i], 1.0, paper.T_END, which) for i in range(designs.size)]
    np.testing.assert_allclose(record, expected, rtol=1e-3)


def test_steady_peaks_are_those_of_a_long_run(runs):
    # c = 2 N s/m: after 120 s the transient is below exp(-120 c / 2m) = 1e-15 of its size, so the
    # last forcing period of a 120 s RK4 run is the steady state; sampling as above, rtol 1e-3
    r = figure_runs(paper.MASS, paper.FIXED_C, paper.K_VALUES, paper.FIXED_K, paper.C_VALUES, t_end=120.0)
    last = r.t >= r.t[-1] - r.force.period
    for quantity in ("u", "v"):
        expected = np.abs(getattr(r.a, quantity)[:, last]).max(-1)
        np.testing.assert_allclose(panel_finding(runs.a, quantity, "a").measured["steady"], expected, rtol=1e-3)


def test_findings_reuse_the_audits_measures(runs):
    # the lines under the panels and notebook 4's claims must report the same numbers at the paper's settings
    meas = audit.measure(audit.AuditSettings(t_end=paper.T_END))
    a_u, a_v = panel_finding(runs.a, "u", "a"), panel_finding(runs.a, "v", "a")
    b_u = panel_finding(runs.b, "u", "b")
    assert a_u.checks[0].found.endswith(f"{audit.fmt(meas['k'].record_u)} m")
    assert a_u.checks[1].found.endswith(f"{audit.fmt(meas['k'].steady_u)} m")
    assert a_v.checks[0].found.endswith(f"{audit.fmt(meas['k'].record_v)} m/s")
    assert a_u.checks[2].found == f"free period {audit.fmt(meas['k'].period_record)} s"
    assert b_u.checks[0].found.startswith(f"free periods {audit.fmt(meas['c'].period_record)} s")


def test_measured_free_period_is_the_closed_form_one(runs):
    # zero crossings of u - u_ss, linearly interpolated on the 0.02 s grid over two or more
    # cycles, against 2 pi / omega_d: the interpolation error is far below 1 %
    for run, letter in ((runs.a, "a"), (runs.b, "b")):
        order = np.argsort(run.suspension.k) if letter == "a" else np.argsort(-np.asarray(run.suspension.c))
        np.testing.assert_allclose(panel_finding(run, "u", letter).measured["period"],
                                   np.asarray(run.suspension.broadcast().damped_period)[order], rtol=1e-2)


def test_verdicts_follow_the_checks(runs):
    a_u, a_v = panel_finding(runs.a, "u", "a"), panel_finding(runs.a, "v", "a")
    b_v = panel_finding(runs.b, "v", "b")
    assert a_u.verdict == audit.HOLDS
    # u' rises with k on the plotted transient, not in the steady state (peaks 0.551 ... 0.159 m/s)
    assert [c.passed for c in a_v.checks] == [True, False, True] and a_v.verdict == audit.READING
    assert "not of |u'| (steady state)" in a_v.reading
    # the steady velocity peak of the two lightest dampings steps down (0.812, 0.795 m/s)
    assert [c.window for c in b_v.checks if not c.passed] == [audit.STEADY]
    for f in (a_u, a_v, b_v):
        line = f.markdown()
        assert f'*"{PAPER_SAYS[(f.letter, f.quantity)]}"*' in line and f"**Verdict: {f.verdict}**" in line
        assert line.count("not as the paper says") == sum(not c.passed for c in f.checks)


def test_a_statement_that_fails_is_reported_as_failing():
    # with the velocity's initial swing included (t_after = 0) every stiffness peaks at u'(0):
    # no rise, so the record check fails, as does the steady state
    r = figure_runs(paper.MASS, paper.FIXED_C, paper.K_VALUES, paper.FIXED_K, paper.C_VALUES, t_end=20.0)
    f = panel_finding(r.a, "v", "a", t_after=0.0)
    assert not f.checks[0].passed and not f.checks[1].passed
    assert "peak |u'| after t = 0 s: 1, 1, 1, 1 m/s" in f.checks[0].found


def test_designs_are_read_in_the_papers_order():
    # the statements read k rising and c falling, whatever order the parameters list them in
    r = figure_runs(3.5, 2.0, [20.0, 5.0, 10.0], 5.0, [0.2, 2.0, 1.0], t_end=20.0)
    assert panel_finding(r.a, "u", "a").varied == "k = 5, 10, 20 N/m"
    assert panel_finding(r.b, "u", "b").varied == "c = 2, 1, 0.2 N s/m"


@pytest.mark.parametrize("args, message", [
    (("w", "a"), "`quantity` must be one of"),
    (("u", "c"), "`letter` must be 'a' or 'b'"),
    (("u", "b"), "panel (b) varies c, but `run` varies k"),
    (("u", "a", 20.0), "`t_after` must lie before the end of the record"),
    (("u", "a", -1.0), "`t_after`"),
])
def test_bad_arguments_are_named(args, message):
    r = figure_runs(3.5, 2.0, [5.0, 10.0], 5.0, [2.0, 1.0], t_end=20.0)
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        panel_finding(r.a, *args)


def test_one_design_shows_no_trend():
    r = figure_runs(3.5, 2.0, [5.0], 5.0, [2.0, 1.0], t_end=20.0)
    with pytest.raises(ValueError, match="at least two designs"):
        panel_finding(r.a, "u", "a")


def test_method_sentence_states_the_parameters():
    text = method_sentence("rk4", 30, 0.01, 25.0, 0.1, 0.7)
    assert "30 odd harmonics" in text and "h = 0.01 s" in text and "u(0) = 0.1 m" in text
    assert "u'(0) = 0.7 m/s" in text and "0–25 s" in text and "shorter than" in text
    with pytest.raises(ValueError, match="`method` must be one of"):
        method_sentence("euler", 50, 0.02, 40.0, 0.0, 1.0)


def test_a_panel_that_cannot_be_tested_says_why():
    # the figure notebooks also draw a single design or an undamped one; the line then says why it tests nothing
    r = figure_runs(3.5, 2.0, [5.0], 5.0, [2.0, 0.0], t_end=6.0)
    assert "one design (k = 5 N/m)" in panel_markdown(r.a, "u", "a")
    assert "undamped pack" in panel_markdown(r.b, "v", "b")
    r = figure_runs(3.5, 2.0, [5.0, 10.0], 5.0, [2.0, 1.0], t_end=6.0)
    assert panel_markdown(r.a, "u", "a") == panel_finding(r.a, "u", "a").markdown()
