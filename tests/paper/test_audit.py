"""The audit: verdicts computed from checks, checks computed from data, and both flip with the data.

Independent answers: a plain stage-by-stage RK4 (tests/reference_rk4.py) for
the record, the damped period 2 pi / omega_d and the envelope settling time
2 m ln(1/tol) / c of the free response (e.g. Inman, *Engineering
Vibration*, 4th ed., 2014, ch. 1), and the exact square wave's Fourier
series 4/(n pi) sin(n t) summed with many harmonics for the steady state.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from backpack import SquareWave, Suspension, paper
from backpack.paper import audit
from backpack.paper.audit import (ENVELOPE, FAIL, FAILS, HOLDS, NA, NOT_AS_STATED, NOT_SUPPORTED, PASS,
                                  RECORD, STEADY, TIE, UNTESTABLE, AuditSettings, Check, Claim)

from reference_rk4 import reference_rk4

DEFAULT = AuditSettings()


@pytest.fixture(scope="module")
def meas():
    return audit.measure(DEFAULT)


@pytest.fixture(scope="module")
def claims(meas):
    return audit.score(meas, DEFAULT)


def by_quote(claims, words):
    (claim,) = [c for c in claims if words in c.quote]
    return claim


# -- the verdict rule, clause by clause, on made-up claims ------------------------------

def made_up(*checks, long_time=False):
    return Claim("¶", "a made-up claim", "t", tuple(Check(part, window, "x", outcome, why)
                                                    for part, window, outcome, why in checks), long_time=long_time)


def test_r1_the_record_decides_and_the_steady_state_does_not():
    claim = made_up(("u", RECORD, PASS, ""), ("u", STEADY, FAIL, ""), ("u", ENVELOPE, FAIL, ""))
    assert (claim.verdict, claim.rule) == (HOLDS, "R1")
    claim = made_up(("u", RECORD, FAIL, ""), ("u", STEADY, PASS, ""))
    assert (claim.verdict, claim.rule) == (FAILS, "R1")


def test_r2_the_steady_state_decides_a_long_time_claim():
    checks = (("the transient", RECORD, PASS, ""), ("u itself", STEADY, FAIL, ""))
    assert made_up(*checks).verdict == HOLDS
    claim = made_up(*checks, long_time=True)
    assert claim.verdict == NOT_AS_STATED
    assert claim.reading == "true of the transient (record); not of u itself (steady state)"
    # the envelope is a second measure of the transient: never deciding, even for a long-time claim
    assert made_up(("the transient", RECORD, PASS, ""), ("the transient", ENVELOPE, FAIL, ""),
                   long_time=True).verdict == HOLDS


def test_r3_a_failed_conjunct_fails_the_claim_as_stated():
    claim = made_up(("u", RECORD, FAIL, ""), ("u'", RECORD, PASS, ""))
    assert (claim.verdict, claim.rule) == (NOT_AS_STATED, "R3")
    assert claim.reading == "true of u' (record); not of u (record)"
    both = made_up(("u", RECORD, PASS, ""), ("u'", RECORD, PASS, ""))
    assert (both.verdict, both.rule) == (HOLDS, "R3")
    none = made_up(("u", RECORD, FAIL, ""), ("u'", RECORD, FAIL, ""))
    assert none.verdict == FAILS


def test_r4_a_tie_is_not_supported():
    claim = made_up(("settling", RECORD, TIE, ""))
    assert (claim.verdict, claim.rule) == (NOT_SUPPORTED, "R4")
    assert made_up(("settling", RECORD, TIE, ""), ("motion", RECORD, PASS, "")).verdict == NOT_SUPPORTED
    # a tie with a failed conjunct and nothing passing: does not hold
    assert made_up(("settling", RECORD, TIE, ""), ("motion", RECORD, FAIL, "")).verdict == FAILS
    # the measure of wins: strictly smaller by more than the threshold
    assert audit.least(10.0, [10.4, 20.0], 0.05) == TIE and audit.least(10.0, [10.6], 0.05) == PASS
    assert audit.least(10.0, [9.0], 0.05) == FAIL and audit.least(10.0, [10.0, 10.0], 0.05) == TIE
    assert audit.least(np.inf, [1.0], 0.05) == NA and audit.least(1.0, [np.inf], 0.05) == PASS


def test_r5_trends_and_sameness_share_one_threshold():
    periods = [5.414, 5.295, 5.258, 5.257]   # a 3 % change
    for effect in (0.02, 0.05):
        # at any one threshold, periods cannot be both "the same" and "falling"
        assert (audit.same(periods, effect) == PASS) != (audit.falls(periods, effect) == PASS)
    assert audit.same(periods, 0.05) == PASS and audit.falls(periods, 0.02) == PASS
    # a trend needs no step back by more than the threshold
    assert audit.rises([1.0, 2.0, 1.8, 3.0], 0.05) == FAIL and audit.rises([1.0, 2.0, 1.97, 3.0], 0.05) == PASS
    assert audit.falls([3.0, 2.0, 1.0], 0.05) == PASS and audit.falls([1.0, 1.01], 0.05) == FAIL


def test_r6_fixed_and_unmeasurable_checks_are_na():
    # a check fixed in advance: the steady-state period is the forcing's for every design
    claim = made_up(("the period", RECORD, PASS, ""), ("the period", STEADY, NA, "fixed in advance"))
    assert claim.verdict == HOLDS
    # not measurable on the record: left out, and a claim with nothing else is n/a
    claim = made_up(("the period", RECORD, NA, audit.UNMEASURABLE), ("the period", STEADY, FAIL, ""))
    assert (claim.verdict, claim.rule) == (UNTESTABLE, "R6")
    assert made_up(("c = 1", RECORD, NA, ""), ("c = 2", RECORD, PASS, "")).verdict == HOLDS
    assert audit.falls([np.inf, 8.46, 8.32], 0.05) == NA and audit.same([np.inf, 8.46], 0.05) == NA


def test_r6_the_audit_marks_the_forcing_period_na_only_when_it_is_fixed(meas):
    c = meas["c"]
    claim = audit.claim_same_period_over_c(meas, DEFAULT)
    assert claim.checks[1].outcome == NA and "fixed in advance" in claim.checks[1].why
    moved = dict(meas, c=replace(c, period_steady=np.array([6.0, 7.0, 8.0, 9.0])))
    assert audit.claim_same_period_over_c(moved, DEFAULT).checks[1].outcome == FAIL


def test_r7_a_flip_under_our_choice_is_fragile():
    result = audit.sensitivity(DEFAULT, {"t_after": (0.0,), "v0": (0.0,)})
    six = 5   # "the amplitude becomes larger as the stiffness values increase"
    assert result.verdicts[six][0] == HOLDS and result.verdicts[six][1] == FAILS and result.verdicts[six][2] == FAILS
    assert result.changes(six) == ("t_after", "v0")
    # u'(0) = 1 is the paper's: a flip under it is reported, but only t_after, ours, makes the verdict fragile
    assert result.fragile[six] == ("t_after",)
    text = audit.sensitivity_markdown(result)
    assert "**fragile**: t_after" in text and "(the paper's)" in text and "(ours)" in text
    five = 4   # "decays to zero faster": the same under both
    assert five not in result.fragile


def test_check_and_claim_reject_bad_input():
    with pytest.raises(ValueError, match="`window` must be one of"):
        Check("u", "late", "x", True)
    with pytest.raises(ValueError, match="`outcome` must be a bool or one of"):
        Check("u", RECORD, "x", "yes")
    with pytest.raises(TypeError, match="`checks` must be a non-empty sequence"):
        Claim("¶", "q", "t", ())
    with pytest.raises(ValueError, match="must not be empty"):
        audit.judge(())


# -- measurements against independent answers --------------------------------------

def test_record_peaks_match_a_plain_rk4(meas):
    t = np.arange(0.0, DEFAULT.t_end + DEFAULT.h / 2, DEFAULT.h)
    force = SquareWave(harmonics=DEFAULT.harmonics)
    for name, s in audit.paper_designs().items():
        u, v = reference_rk4(s.m, s.c, s.k, t, force)
        late = t >= DEFAULT.t_after
        # the fast RK4 equals the stage-by-stage one to round-off (1e-12 in the benchmark)
        np.testing.assert_allclose(meas[name].record_u, np.abs(u[:, late]).max(-1), rtol=1e-10)
        np.testing.assert_allclose(meas[name].record_v, np.abs(v[:, late]).max(-1), rtol=1e-10)


def test_independently_recomputed_numbers(meas):
    # values recomputed without the package (plain RK4, 50 harmonics), rounded to 3 digits
    np.testing.assert_allclose(meas["k"].record_v, [0.552, 0.591, 0.651, 0.689], atol=5e-4)
    np.testing.assert_allclose(meas["c"].record_v, [0.552, 0.764, 0.943, 1.018], atol=5e-4)
    np.testing.assert_allclose(meas["c"].steady_v, [0.551, 0.740, 0.812, 0.795], atol=5e-4)
    np.testing.assert_allclose(meas["k"].record_v_all, 1.0, rtol=0, atol=1e-12)   # u'(0) = 1 exactly


def test_steady_peaks_match_a_long_fourier_sum(meas):
    # 2000 odd harmonics of the exact wave: the 50-term series' steady peak differs from it
    # by far less than the spread the claims test, but the audit uses the 50 terms, so compare those
    s = meas["k"].suspension
    t = np.linspace(0, 2 * np.pi, 4096, endpoint=False)
    n = np.arange(1, 2 * DEFAULT.harmonics, 2)[:, None]
    for i in range(s.size):
        m, c, k = float(s[i].m), float(s[i].c), float(s[i].k)
        h = (4 / (n * np.pi)) / (k - m * n**2 + 1j * c * n)
        u = np.imag(h * np.exp(1j * n * t)).sum(0)
        # sampled peaks on 4096 points a period: relative error of order (2 pi / 4096)^2
        assert meas["k"].steady_u[i] == pytest.approx(np.abs(u).max(), rel=1e-5)


def test_periods_and_envelope_times_are_the_closed_forms(meas):
    c = meas["c"]
    # zero crossings interpolated on h = 0.02: periods to about 1e-6 relative
    np.testing.assert_allclose(c.period_record, 2 * np.pi / c.suspension.omega_d, rtol=1e-5)
    np.testing.assert_allclose(c.period_steady, 2 * np.pi, rtol=1e-5)
    np.testing.assert_allclose(c.settle_envelope, 2 * paper.MASS * np.log(1 / DEFAULT.tol) / c.suspension.c,
                               rtol=1e-12)


# -- verdicts flip when their data flip ----------------------------------------------

def test_claim_verdicts_of_the_default_run(claims):
    expected = {"pack motions u decrease": HOLDS, "period of oscillation decreases": HOLDS, "same period": HOLDS,
                "will increase the motion": HOLDS, "decays to zero faster": NOT_AS_STATED,
                "becomes larger as the stiffness": HOLDS, "stronger changing effect": NOT_AS_STATED,
                "just after 15 seconds": NOT_AS_STATED, "stable condition": FAILS, "vibrate more rapidly": FAILS}
    assert {words: by_quote(claims, words).verdict for words in expected} == expected
    assert sum(audit.tally(claims).values()) == len(claims) == 10


def test_claim_6_flips_with_its_data(meas):
    k = meas["k"]
    flipped = dict(meas, k=replace(k, record_v=k.record_v[::-1].copy()))
    assert by_quote(audit.score(flipped, DEFAULT), "becomes larger as the stiffness").verdict == FAILS
    # the steady state is a robustness column: its reversal changes no verdict
    flipped = dict(meas, k=replace(k, steady_v=k.steady_v[::-1].copy()))
    assert by_quote(audit.score(flipped, DEFAULT), "becomes larger as the stiffness").verdict == HOLDS


def test_claim_1_flips_with_its_data(meas):
    k = meas["k"]
    flipped = dict(meas, k=replace(k, record_u=k.record_u[::-1].copy()))
    assert by_quote(audit.score(flipped, DEFAULT), "pack motions u decrease").verdict == FAILS


def test_claim_7_follows_the_amplitude_ratios(meas):
    k, c = meas["k"], meas["c"]
    flat = dict(meas, k=replace(k, record_u=np.ones(4), steady_u=np.ones(4), record_v=np.ones(4),
                                steady_v=np.ones(4)))
    assert by_quote(audit.score(flat, DEFAULT), "stronger changing effect").verdict == HOLDS
    # equal ratios are a tie: not supported
    tie = dict(meas, c=replace(c, record_u=k.record_u, record_v=k.record_v))
    assert by_quote(audit.score(tie, DEFAULT), "stronger changing effect").verdict == NOT_SUPPORTED


def test_decay_claims_are_scored_alike_and_flip(meas, claims):
    five, eight = by_quote(claims, "decays to zero faster"), by_quote(claims, "just after 15 seconds")
    assert five.verdict == eight.verdict == NOT_AS_STATED
    assert "not of u itself (steady state)" in five.reading and "not of u itself (steady state)" in eight.reading
    c = meas["c"]
    # if u itself had died out, both claims would hold outright
    dead = dict(meas, c=replace(c, steady_u=np.full(4, 1e-9)))
    scored = audit.score(dead, DEFAULT)
    assert by_quote(scored, "decays to zero faster").verdict == HOLDS
    assert by_quote(scored, "just after 15 seconds").verdict == HOLDS
    # settling times that miss the paper's 15 s and 30 s leave nothing true: the claim does not hold
    late = dict(meas, c=replace(c, settle_record=c.settle_record + 5, settle_record_fine=c.settle_record_fine + 5))
    assert by_quote(audit.score(late, DEFAULT), "just after 15 seconds").verdict == FAILS
    # a record too short for the c = 1 time: that check is n/a, not a failure
    short = audit.audit(replace(DEFAULT, t_end=20.0))
    marks = [x.outcome for x in by_quote(short, "just after 15 seconds").checks if x.window == RECORD]
    assert marks == [PASS, NA]


def test_claim_8_names_the_band_that_gives_both_times(claims):
    band = np.exp(-15 * 2 / (2 * paper.MASS))
    assert audit.exact_band() == pytest.approx((band, band), rel=1e-12)
    assert audit.percent(band) in by_quote(claims, "just after 15 seconds").note


def test_best_design_claim_is_a_tie_in_settling_and_flips(meas):
    p = meas["paper"]
    claim = audit.claim_best_design(meas, DEFAULT)
    envelope = [x for x in claim.checks if x.window == ENVELOPE][0]
    assert envelope.outcome == TIE   # every c = 2 design shares 2 m ln(1/tol) / c
    least = dict(meas, paper=replace(p, record_u=np.r_[0.0, p.record_u[1:]], steady_u=np.r_[0.0, p.steady_u[1:]],
                                     settle_record=np.r_[0.0, p.settle_record[1:]]))
    assert by_quote(audit.score(least, DEFAULT), "stable condition").verdict == HOLDS


def test_markdown_shows_the_computed_verdicts(claims):
    text = audit.claims_markdown(claims, "Record", "Steady", {0: ("t_after",)})
    assert text.count("\n") == len(claims) + 1
    assert "\\|u\\|" in text and " |u| " not in text
    for c in claims:
        assert f"**{c.verdict}** ({c.rule})" in text
    assert text.count("**fragile**") == 1


# -- settings and sensitivity -------------------------------------------------------

@pytest.mark.parametrize("kwargs, message", [
    (dict(t_end=-1.0), "`t_end` must be positive"),
    (dict(t_end=5.0), "`t_end` must exceed `t_after`"),
    (dict(harmonics=0), "`harmonics`"),
    (dict(tol=1.5), "`tol`"),
    (dict(v0=np.nan), "`v0`"),
    (dict(h=10.0), "`h` must be at most"),
    (dict(h=0.5), "`h` must resolve the series' harmonics on the audited designs"),
    (dict(effect=0.0), "`effect`"),
])
def test_settings_reject_bad_values(kwargs, message):
    with pytest.raises(ValueError, match=message):
        AuditSettings(**kwargs)


def test_exact_wave_uses_the_exact_solution():
    s = AuditSettings(harmonics=None)
    assert s.method == "exact" and s.force.is_exact


def test_sensitivity_reports_the_flips():
    result = audit.sensitivity(DEFAULT, {"v0": (0.0, 1.0)})
    assert result.columns == (("default", None), ("v0", 0.0))   # the default value is not rerun
    six = [i for i, c in enumerate(result.claims[0]) if "becomes larger as the stiffness" in c.quote][0]
    assert six in result.dependent and result.depends_on(six) == ("v0",)
    assert [(c.part, c.window) for c in result.flips(six, 1)] == [("u'", RECORD)]
    text = audit.sensitivity_markdown(result, {"v0": "u'(0)"})
    assert "u'(0) = 0 m/s (the paper's)" in text and "**fails**" in text
    with pytest.raises(ValueError, match="`variations` keys"):
        audit.sensitivity(DEFAULT, {"speed": (1,)})


def test_grid_edges():
    assert audit.grid_edges((0, 0), (3, 4)) == ("smallest c", "smallest k")
    assert audit.grid_edges((2, 3), (3, 4)) == ("largest c", "largest k")
    with pytest.raises(ValueError, match="outside"):
        audit.grid_edges((3, 0), (3, 4))
