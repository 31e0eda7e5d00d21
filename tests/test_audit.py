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

from backpack import SquareWave, Suspension, audit, paper
from backpack.audit import FAILS, HOLDS, READING, RECORD, STEADY, AuditSettings, Check, Claim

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


# -- the verdict is a function of the checks ------------------------------------------

def _checks(*outcomes):
    return tuple(Check(part, window, "x", ok) for (part, window), ok in
                 zip([("u", RECORD), ("u", STEADY), ("u'", RECORD), ("u'", STEADY)], outcomes))


@pytest.mark.parametrize("outcomes, expected", [
    ((True, True), HOLDS), ((False, False), FAILS), ((True, False), READING), ((False, True), READING),
    ((True, True, True, False), READING), ((False, False, False, False), FAILS),
])
def test_verdict_follows_the_checks(outcomes, expected):
    assert audit.verdict(_checks(*outcomes)) == expected
    claim = Claim("¶", "q", "t", _checks(*outcomes))
    assert claim.verdict == expected
    assert (claim.reading != "") == (expected == READING)


def test_reading_names_what_passed_and_what_failed():
    text = audit.reading(_checks(True, True, True, False))
    assert text == "true of u (record and steady state) and u' (record); not of u' (steady state)"
    # the reading narrows the claim to its passing checks: flipping them swaps the two halves
    assert audit.reading(_checks(False, False, False, True)) == \
        "true of u' (steady state); not of u (record and steady state) and u' (record)"


def test_check_and_claim_reject_bad_input():
    with pytest.raises(ValueError, match="`window` must be one of"):
        Check("u", "late", "x", True)
    with pytest.raises(TypeError, match="`passed` must be a bool"):
        Check("u", RECORD, "x", "yes")
    with pytest.raises(TypeError, match="`checks` must be a non-empty sequence"):
        Claim("¶", "q", "t", ())
    with pytest.raises(ValueError, match="must not be empty"):
        audit.verdict(())


def test_trends_respect_the_resolution():
    assert audit.rises([1.0, 2.0]) and not audit.rises([2.0, 1.0])
    assert not audit.falls([2 * np.pi, 2 * np.pi * (1 - 1e-6)])   # round-off is no trend
    assert audit.falls([2 * np.pi, 2 * np.pi * (1 - 1e-3)])
    assert audit.falls([np.inf, 1.0]) and not audit.falls([1.0, np.inf]) and not audit.falls([np.inf, np.inf])
    assert not audit.rises([1.0])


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
        m, c, k = s.m, float(s.c), float(s[i].k)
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
    verdicts = {c.quote[:30]: c.verdict for c in claims}
    assert by_quote(claims, "pack motions u decrease").verdict == HOLDS
    assert by_quote(claims, "becomes larger as the stiffness").verdict == READING
    assert by_quote(claims, "vibrate more rapidly").verdict == READING
    assert by_quote(claims, "same period").verdict == HOLDS
    assert set(verdicts.values()) <= {HOLDS, READING, FAILS} and len(claims) == 10


def test_claim_6_flips_with_its_data(meas):
    k = meas["k"]
    flipped = dict(meas, k=replace(k, steady_v=k.steady_v[::-1].copy()))
    assert by_quote(audit.score(flipped, DEFAULT), "becomes larger as the stiffness").verdict == HOLDS
    flipped = dict(meas, k=replace(k, record_v=k.record_v[::-1].copy()))
    assert by_quote(audit.score(flipped, DEFAULT), "becomes larger as the stiffness").verdict == FAILS


def test_claim_1_flips_with_its_data(meas):
    k = meas["k"]
    flipped = dict(meas, k=replace(k, steady_u=k.steady_u[::-1].copy()))
    claim = by_quote(audit.score(flipped, DEFAULT), "pack motions u decrease")
    assert claim.verdict == READING and claim.reading == "true of u (record); not of u (steady state)"


def test_claim_7_follows_the_amplitude_ratios(meas):
    k, c = meas["k"], meas["c"]
    flat = dict(meas, k=replace(k, record_u=np.ones(4), steady_u=np.ones(4), record_v=np.ones(4),
                                steady_v=np.ones(4)))
    assert by_quote(audit.score(flat, DEFAULT), "stronger changing effect").verdict == HOLDS
    flat_c = dict(meas, c=replace(c, record_u=np.ones(4), steady_u=np.ones(4), record_v=np.ones(4),
                                  steady_v=np.ones(4)))
    assert by_quote(audit.score(flat_c, DEFAULT), "stronger changing effect").verdict == FAILS


def test_decay_claims_are_scored_alike_and_flip(meas, claims):
    five, eight = by_quote(claims, "decays to zero faster"), by_quote(claims, "just after 15 seconds")
    assert five.reading == eight.reading   # the same "decays to zero" wording, the same reading
    c = meas["c"]
    # if u itself had died out, both claims would hold outright
    dead = dict(meas, c=replace(c, last_u=np.zeros(4), steady_u=np.full(4, 1e-9)))
    scored = audit.score(dead, DEFAULT)
    assert by_quote(scored, "decays to zero faster").verdict == HOLDS
    assert by_quote(scored, "just after 15 seconds").verdict == HOLDS
    # settling times that miss the paper's 15 s and 30 s leave only u's failure: the claim fails
    late = dict(meas, c=replace(c, settle_record=c.settle_record + 5, settle_record_fine=c.settle_record_fine + 5,
                                settle_envelope=c.settle_envelope + 5, settle_envelope_fine=c.settle_envelope_fine + 5))
    assert by_quote(audit.score(late, DEFAULT), "just after 15 seconds").verdict == FAILS


def test_best_design_claim_flips(meas):
    p = meas["paper"]
    least = dict(meas, paper=replace(p, record_u=np.r_[0.0, p.record_u[1:]], steady_u=np.r_[0.0, p.steady_u[1:]],
                                     settle_record=np.r_[0.0, p.settle_record[1:]]))
    assert by_quote(audit.score(least, DEFAULT), "stable condition").verdict == HOLDS


def test_markdown_shows_the_computed_verdicts(claims):
    text = audit.claims_markdown(claims, "Record", "Steady")
    assert text.count("\n") == len(claims) + 1
    assert "\\|u\\|" in text and " |u| " not in text
    for c in claims:
        assert f"**{c.verdict}**" in text


# -- settings and sensitivity -------------------------------------------------------

@pytest.mark.parametrize("kwargs, message", [
    (dict(t_end=-1.0), "`t_end` must be positive"),
    (dict(t_end=5.0), "`t_end` must exceed `t_after`"),
    (dict(harmonics=0), "`harmonics`"),
    (dict(tol=1.5), "`tol`"),
    (dict(v0=np.nan), "`v0`"),
    (dict(h=10.0), "`h` must be at most"),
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
    assert "u'(0) = 0 m/s" in text and "**fails**" in text
    with pytest.raises(ValueError, match="`variations` keys"):
        audit.sensitivity(DEFAULT, {"speed": (1,)})


def test_grid_edges():
    assert audit.grid_edges((0, 0), (3, 4)) == ("smallest c", "smallest k")
    assert audit.grid_edges((2, 3), (3, 4)) == ("largest c", "largest k")
    with pytest.raises(ValueError, match="outside"):
        audit.grid_edges((3, 0), (3, 4))
