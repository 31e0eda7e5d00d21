"""The four solvers: agreement, RK4's order, the series' convergence, a textbook table.

References
----------
W. T. Thomson, *Theory of Vibration with Applications*, 4th ed. (Taylor &
Francis reprint, 2010), section 4.8, Example 4.8-1 and Table 4.8-1
("Comparison of methods for Example 4.8-1", p. 119): the undamped system of
Example 4.7-1 integrated by fourth-order Runge-Kutta at h = 0.02 s, the
paper's step, beside its exact solution. The force of Example 4.7-1
(F/m = 25 up to 0.1 s, then falling linearly to 0 at 0.2 s) is the one whose
step-plus-ramps solution reproduces the table's exact column to its five
decimals, and the one the worked first steps use.

E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd ed.,
Springer (1996), section IV.2: RK4's stability function
R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24 meets |R| = 1 at z = -2.785 on the
real axis and at z = +-2 sqrt(2) i on the imaginary axis.
"""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from reference_rk4 import reference_rk4
from scipy.optimize import brentq

from backpack import ResolutionWarning, SquareWave, Suspension, simulate, time_grid
from backpack.core.solvers import rk4

# scipy's DOP853 runs at rtol 1e-10, atol 1e-12 per step. Globally, with the
# dense output that serves t_eval, its error on these ~10 s records ranges
# from 1e-11 to 2e-8 (the worst for the stiffest design, fast rate 14 /s,
# in u'), so the closed forms must agree with it to 1e-7
TOL_SCIPY = 1e-7


def _record(t_end=12.0, h=0.02, t0=0.0):
    return t0 + h * np.arange(int(round((t_end - t0) / h)) + 1)


def _max_err(a, b):
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))))


def _assert_rk4_error_is_its_richardson_estimate(suspension, t, force, exact, **kw):
    """RK4's error at step h must be (16/15) |rk4(h) - rk4(h/2)|, as for a fourth-order method.

    With error C h^4 + O(h^5), rk4(h) - rk4(h/2) = (15/16) C h^4 + O(h^5), so
    the ratio of the true error to this estimate is 1 + O(h |lambda|). At
    h |lambda| <= 0.14 (the overdamped design's fast root) it is measured
    within 0.4 % of 1; 3 % allows for that and fails for any other order or
    for an error that is not the method's own (a wrong force, a wrong matrix).
    """
    h = t[1] - t[0]
    fine = t[0] + 0.5 * h * np.arange(2 * t.size - 1)
    coarse = simulate(suspension, t, force, method="rk4", **kw)
    halved = simulate(suspension, fine, force, method="rk4", **kw)
    for name in ("u", "v"):
        err = _max_err(getattr(coarse, name), getattr(exact, name))
        est = 16.0 / 15.0 * _max_err(getattr(coarse, name), getattr(halved, name)[..., ::2])
        assert err == pytest.approx(est, rel=0.03), name
        assert err < 1e-5  # and it is small: these records are far inside RK4's accuracy


# -- RK4 itself ------------------------------------------------------------------


def test_step_matrix_is_rk4s_polynomial_of_h_times_the_system_matrix():
    h = 0.05
    for m, c, k in [(3.5, 2.0, 5.0), (1.0, 0.0, 100.0), (2.0, 30.0, 4.0)]:
        hA = h * np.array([[0.0, 1.0], [-k / m, -c / m]])
        P = np.eye(2)
        term = np.eye(2)
        for j in range(1, 5):
            term = term @ hA / j
            P = P + term
        system = Suspension(m, c, k).system("force")
        got, G = rk4.step_map(system.A, system.B, h)
        np.testing.assert_allclose(got, P, rtol=1e-14, atol=1e-16)  # the same polynomial, summed differently
        # the input columns: one RK4 step from rest, stage by stage, with a unit input at one sample
        A, b = hA / h, np.array([0.0, 1.0 / m])
        for col, (w0, wh, w1) in enumerate([(1, 0, 0), (0, 1, 0), (0, 0, 1)]):
            k1 = b * w0
            k2 = A @ (0.5 * h * k1) + b * wh
            k3 = A @ (0.5 * h * k2) + b * wh
            k4 = A @ (h * k3) + b * w1
            np.testing.assert_allclose(G[:, col], h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), rtol=1e-13, atol=1e-18)
        # its eigenvalues are R(h lambda), lambda the system's eigenvalues
        lam = np.roots([m, c, k])
        np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(P)),
                                   np.sort_complex(rk4.amplification(h * lam)), rtol=1e-12, atol=1e-14)


def _first_unstable_step(lam):
    """Smallest h > 0 with |R(h lambda)| = 1, by a scan and brentq (independent of check_stability)."""
    g = lambda h: abs(rk4.amplification(h * lam)) - 1.0
    hs = np.linspace(1e-6, 4.0 / abs(lam), 4001)[1:]
    vals = np.array([g(h) for h in hs])
    i = int(np.argmax(vals > 1e-12))
    return brentq(g, hs[i - 1], hs[i], xtol=1e-15)


def test_rk4_stability_limits_match_the_boundary_of_its_stability_region():
    # the real-axis crossing: R(x) = 1 <=> x (x^3 + 4 x^2 + 12 x + 24) = 0
    x_real = min(r.real for r in np.roots([1.0, 4.0, 12.0, 24.0]) if abs(r.imag) < 1e-12)
    assert x_real == pytest.approx(-2.785293563405282, rel=1e-13)
    designs = {
        "undamped": (1.0, 0.0, 400.0),  # lambda = +-20 i: limit 2 sqrt(2) / 20
        "overdamped": (1.0, 101.0, 100.0),  # lambda = -1, -100: limit 2.785 / 100
        "underdamped": (1.0, 2.0, 400.0),  # a complex pair, zeta = 0.05
    }
    limits = {"undamped": 2.0 * np.sqrt(2.0) / 20.0, "overdamped": -x_real / 100.0}
    for name, (m, c, k) in designs.items():
        s = Suspension(m, c, k)
        lam = np.roots([m, c, k])
        h_max = limits.get(name) or min(_first_unstable_step(l) for l in lam)
        if name in limits:  # the two closed forms agree with the numerical search
            assert min(_first_unstable_step(l) for l in lam) == pytest.approx(h_max, rel=1e-9)
        # 0.1 % either side of the limit: well clear of the 1e-13 slack in |R| <= 1
        rk4.check_stability(s, 0.999 * h_max)
        t_ok = np.arange(3) * 0.999 * h_max
        assert np.isfinite(simulate(s, t_ok, lambda t: 0.0 * t, method="rk4").u).all()
        with pytest.raises(ValueError, match="stability limit"):
            rk4.check_stability(s, 1.001 * h_max)


def test_rk4_converges_with_order_four(paper_pack):
    # a smooth force (3 harmonics) and its exact closed-form response; the
    # record is 20 s and the steps run from 0.08 down to 0.005
    F = SquareWave(harmonics=3)
    steps = np.array([0.08, 0.04, 0.02, 0.01, 0.005])
    errors = []
    for h in steps:
        t = _record(20.0, h)
        exact = simulate(paper_pack, t, F, method="analytic")
        errors.append(_max_err(simulate(paper_pack, t, F, method="rk4").u, exact.u))
    order = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    # the next term of the error expansion is O(h) relative to the leading one,
    # with n h <= 0.4 for the highest harmonic n = 5: the fitted slope is 4 to
    # within a few hundredths (it comes out 4.00); 0.05 would catch order 3 or 5
    assert order == pytest.approx(4.0, abs=0.05)
    # and every halving divides the error by 2^4 = 16 (15 to 17)
    np.testing.assert_allclose(np.array(errors[:-1]) / np.array(errors[1:]), 16.0, rtol=1 / 16)
    assert errors[-1] > 1e-13  # still far above rounding, so the slope is real


# -- agreement of the methods --------------------------------------------------------


def test_every_method_agrees_in_every_damping_regime(regime):
    name, s = regime
    t = _record(12.0, 0.02)
    series = SquareWave(harmonics=5)
    an = simulate(s, t, series, method="analytic")
    sp = simulate(s, t, series, method="scipy")
    assert _max_err(an.u, sp.u) < TOL_SCIPY and _max_err(an.v, sp.v) < TOL_SCIPY
    _assert_rk4_error_is_its_richardson_estimate(s, t, series, an)
    square = SquareWave()
    ex = simulate(s, t, square, method="exact")
    sq = simulate(s, t, square, method="scipy")
    assert _max_err(ex.u, sq.u) < TOL_SCIPY and _max_err(ex.v, sq.v) < TOL_SCIPY


def test_methods_agree_on_a_record_that_does_not_start_at_zero(paper_pack):
    t = _record(10.3, 0.02, t0=0.3)
    series, square = SquareWave(harmonics=4), SquareWave()
    an = simulate(paper_pack, t, series, u0=0.1, v0=-0.4, method="analytic")
    sp = simulate(paper_pack, t, series, u0=0.1, v0=-0.4, method="scipy")
    # the state is imposed at t[0] (as the sum of a particular and a free part: to rounding)
    assert an.u[0] == pytest.approx(0.1, abs=1e-15) and an.v[0] == pytest.approx(-0.4, abs=1e-15)
    assert _max_err(an.u, sp.u) < TOL_SCIPY
    ex = simulate(paper_pack, t, square, u0=0.1, v0=-0.4, method="exact")
    sq = simulate(paper_pack, t, square, u0=0.1, v0=-0.4, method="scipy")
    assert _max_err(ex.u, sq.u) < TOL_SCIPY and _max_err(ex.v, sq.v) < TOL_SCIPY


def test_unforced_response_of_every_method_is_the_free_vibration(regime, free_closed_form):
    name, s = regime
    t = _record(12.0, 0.02)
    u_ref, v_ref = free_closed_form(s.m, s.c, s.k, 0.3, 1.0, t)
    zero_series, zero_wave = SquareWave(0.0, harmonics=2), SquareWave(0.0)
    # the closed forms differ from the one written here by rounding only
    for method, force, tol in [("analytic", zero_series, 1e-13), ("exact", zero_wave, 1e-13),
                               ("scipy", zero_wave, TOL_SCIPY)]:
        r = simulate(s, t, force, u0=0.3, v0=1.0, method=method)
        assert _max_err(r.u, u_ref) < tol, method
        assert _max_err(r.v, v_ref) < tol, method
    _assert_rk4_error_is_its_richardson_estimate(s, t, zero_wave, SimpleNamespace(u=u_ref, v=v_ref),
                                                 u0=0.3, v0=1.0)


def test_grid_rows_equal_single_design_runs(regime_grid):
    t = _record(8.0, 0.02, t0=0.3)
    v0 = np.array([1.0, -1.0, 0.5])  # broadcasts along the stiffness axis
    for method, force in [("rk4", SquareWave(harmonics=5)), ("analytic", SquareWave(harmonics=5)),
                          ("exact", SquareWave()), ("scipy", SquareWave())]:
        grid = simulate(regime_grid, t, force, u0=0.1, v0=v0, method=method)
        assert grid.u.shape == grid.v.shape == (4, 3, t.size)
        # the vectorised arithmetic is the scalar arithmetic, to rounding; scipy
        # steps all designs together, so each meets its tolerance on another mesh
        tol = TOL_SCIPY if method == "scipy" else 1e-14
        for i in range(4):
            for j in range(3):
                one = simulate(regime_grid[i, j], t, force, u0=0.1, v0=v0[j], method=method)
                assert _max_err(grid.u[i, j], one.u) <= tol, (method, i, j)
                assert _max_err(grid.v[i, j], one.v) <= tol, (method, i, j)
                assert _max_err(grid[i, j].u, one.u) <= tol  # Response indexing picks the same row


# -- undamped resonance and near-critical damping ------------------------------------


def test_undamped_resonance_gives_the_secular_term():
    """m = k = 3.5, c = 0: omega0 = 1 is the fundamental of the forcing."""
    m = k = 3.5
    s = Suspension(m, 0.0, k)
    F = SquareWave(harmonics=3)
    t = _record(30.0, 0.02)
    # u'' + u = sum_n (b_n / m) sin(n t), u(0) = 0, u'(0) = 1, by hand:
    # n = 1 resonates: (b_1 / 2m)(sin t - t cos t); each n > 1 contributes
    # (b_n / m)(sin n t - n sin t) / (1 - n^2); the initial velocity adds sin t
    b = F.harmonic_amplitudes
    u_ref = np.sin(t) + b[0] / (2 * m) * (np.sin(t) - t * np.cos(t))
    v_ref = np.cos(t) + b[0] / (2 * m) * t * np.sin(t)
    for n, bn in zip((3.0, 5.0), b[1:]):
        u_ref += bn / m * (np.sin(n * t) - n * np.sin(t)) / (1 - n * n)
        v_ref += bn / m * n * (np.cos(n * t) - np.cos(t)) / (1 - n * n)
    an = simulate(s, t, F, method="analytic")
    # the amplitude grows to ~5 by t = 30; rounding of terms of that size
    assert _max_err(an.u, u_ref) < 1e-12 and _max_err(an.v, v_ref) < 1e-12
    assert np.abs(an.u).max() > 5.0  # it really is secular: b_1 t / (2m) = 5.5 at t = 30
    sp = simulate(s, t, F, method="scipy")
    assert _max_err(an.u, sp.u) < TOL_SCIPY and _max_err(an.v, sp.v) < TOL_SCIPY
    _assert_rk4_error_is_its_richardson_estimate(s, t, F, an)


@pytest.mark.parametrize("eps", [-1e-9, 1e-9])
def test_near_critical_free_response_is_the_critical_formula_plus_its_first_order_correction(eps):
    """zeta = 1 + eps, with m = k = 1 so that zeta = 1 itself is exactly critical (q == 0)."""
    m = k = 1.0
    s = Suspension(m, 2.0 * (1.0 + eps), k)
    assert s.regime == ("underdamped" if eps < 0 else "overdamped")
    sig, q = s.sigma, s.discriminant  # q = zeta^2 - 1 ~ 2 eps
    t = _record(15.0, 0.05)
    u0, v0 = 0.3, 1.0
    # C(t) = 1 + q t^2/2 + O(q^2), S(t) = t + q t^3/6 + O(q^2) in every regime
    u_ref = np.exp(-sig * t) * (u0 * (1 + q * t**2 / 2) + (v0 + sig * u0) * (t + q * t**3 / 6))
    for method, force in [("exact", SquareWave(0.0)), ("analytic", SquareWave(0.0, harmonics=1))]:
        u = simulate(s, t, force, u0=u0, v0=v0, method=method).u
        # the O(q^2) remainder is ~1e-17; what is left is rounding, unless a
        # formula cancels next to zeta = 1: (e^{r t} - e^{-r t}) / (2 r) with
        # r = sqrt(|q|) = 4.5e-5 would already err by eps / (r t) ~ 1e-12
        assert _max_err(u, u_ref) < 1e-13, method
        # and the correction is visible: the design is not treated as critical
        u_crit = np.exp(-sig * t) * (u0 + (v0 + sig * u0) * t)
        assert _max_err(u, u_crit) > 1e-11


@pytest.mark.parametrize("eps", [-1e-9, 1e-9])
def test_near_critical_forced_response_agrees_with_the_critical_design(eps):
    t = _record(15.0, 0.02)
    crit, near = Suspension(1.0, 2.0, 1.0), Suspension(1.0, 2.0 * (1.0 + eps), 1.0)
    assert crit.discriminant == 0.0
    for method, force in [("exact", SquareWave()), ("analytic", SquareWave(harmonics=10)),
                          ("rk4", SquareWave(harmonics=10))]:
        a, b = (simulate(s, t, force, method=method) for s in (crit, near))
        # u depends smoothly on c with |du/dc| <= ~1 here, so a 2e-9 change of c
        # moves u by ~1e-9; 1e-8 allows that and nothing like a wrong branch
        assert _max_err(a.u, b.u) < 1e-8 and _max_err(a.v, b.v) < 1e-8, method


# -- series against the exact square wave -------------------------------------------------


def test_series_response_converges_to_the_exact_square_wave_response(paper_pack):
    """Rate from the paper's initial state: N^-1 for both u and u'.

    Harmonic n has b_n = 4/(n pi). Switched on at t = 0 it starts a transient
    whose size is that of its velocity mismatch, b_n / n ~ n^-2; summed over
    the omitted n > 2N this is ~ N^-1, in u and in u' alike (the steady state
    alone converges faster in u, see test_metrics.py).
    """
    t = _record(30.0, 0.02)
    exact = simulate(paper_pack, t, SquareWave(), method="exact")
    counts = np.array([8, 16, 32, 64, 128])
    err_u, err_v = [], []
    for n in counts:
        r = simulate(paper_pack, t, SquareWave(harmonics=int(n)), method="analytic")
        err_u.append(_max_err(r.u, exact.u))
        err_v.append(_max_err(r.v, exact.v))
    rate_u = -np.polyfit(np.log(counts), np.log(err_u), 1)[0]
    rate_v = -np.polyfit(np.log(counts), np.log(err_v), 1)[0]
    # measured 1.00 for u and 1.08 for u': the tail sums are 1/N up to O(1/N^2)
    # corrections, but the maximum of |u'_N - u'| jumps between instants as N
    # changes (ratios per doubling scatter from 1.9 to 2.1); a rate of 2 or 0.5
    # is far outside 0.15
    assert rate_u == pytest.approx(1.0, abs=0.05)
    assert rate_v == pytest.approx(1.0, abs=0.15)
    # the constant: for n >> omega0 the omitted harmonic's steady velocity at
    # t = 0 is -b_n / (m n), so the error is the free response from (0, dv)
    # with dv = sum_{odd n > 2N} 4 / (pi m n^2) = 1 / (pi m N) (1 + O(1/N)),
    # i.e. dv e^{-sigma t} sin(omega_d t) / omega_d, whose largest value is
    # predicted here; measured within 1e-5 of it at N = 128, so 1 % is loose
    sig, wd = paper_pack.sigma, paper_pack.omega_d
    t_peak = np.arctan2(wd, sig) / wd
    predicted = np.exp(-sig * t_peak) * np.sin(wd * t_peak) / (np.pi * 3.5 * counts[-1] * wd)
    assert err_u[-1] == pytest.approx(predicted, rel=0.01)


# -- the textbook example -------------------------------------------------------------


def _thomson_force(t):
    """F(t)/m of Thomson's Example 4.7-1: 25 up to 0.1 s, then falling linearly to 0 at 0.2 s."""
    return np.interp(t, [0.0, 0.1, 0.2], [25.0, 25.0, 0.0], right=0.0)


#: Table 4.8-1, times 0, 0.02, ..., 0.48 s: the book's "exact solution" and
#: "Runge-Kutta" columns, printed to five decimals
THOMSON_T = 0.02 * np.arange(25)
THOMSON_EXACT = np.array([
    0.0, 0.00492, 0.01870, 0.03864, 0.06082, 0.08086, 0.09451, 0.09743, 0.08710, 0.06356,
    0.02949, -0.01005, -0.04761, -0.07581, -0.08910, -0.08486, -0.06393, -0.03043, 0.00906,
    0.04677, 0.07528, 0.08898, 0.08518, 0.06463, 0.03136])
THOMSON_RK4 = np.array([
    0.0, 0.00492, 0.01869, 0.03862, 0.06076, 0.08083, 0.09447, 0.09741, 0.08709, 0.06359,
    0.02956, -0.00955, -0.04750, -0.07571, -0.08903, -0.08485, -0.06400, -0.03056, 0.00887,
    0.04656, 0.07509, 0.08886, 0.08516, 0.06473, 0.03157])
#: two RK4 entries that are misprints: at 0.08 s the force is still the constant
#: 25, where any RK4 at h = 0.02 gives 0.060787 (the stage-by-stage recursion
#: too); at 0.22 s the printed -0.00955 is 5e-4 from the book's own exact value,
#: ten times its error anywhere else, and -0.00995 (two digits swapped) fits
THOMSON_MISPRINTS = {4: 0.06079, 11: -0.00995}


def _thomson_closed_form(t):
    """Superposed step and ramp responses of x'' + 500 x = F/m, as the book builds its exact column."""
    w = np.sqrt(500.0)

    def ramp(t0):  # response to the ramp (t - t0)_+ with unit slope
        s = np.maximum(t - t0, 0.0)
        return (s - np.sin(w * s) / w) / w**2

    step = 25.0 * (1.0 - np.cos(w * t)) / w**2
    return step - 250.0 * ramp(0.1) + 250.0 * ramp(0.2)


def test_rk4_at_h_002_reproduces_thomson_example_4_8_1():
    # the book's reduced form x'' = F(t)/m - 500 x: m = 1, k = 500, c = 0, at rest
    s = Suspension(1.0, 0.0, 500.0)
    r = simulate(s, THOMSON_T, _thomson_force, u0=0.0, v0=0.0, method="rk4")
    # the worked first two steps, printed to 8 and 7 significant digits:
    # x2 = 0.00491667, y2 = 0.4833333, x3 = 0.01869431 (half a unit of the last digit)
    assert r.u[1] == pytest.approx(0.00491667, abs=0.5e-8)
    assert r.v[1] == pytest.approx(0.4833333, abs=0.5e-7)
    assert r.u[2] == pytest.approx(0.01869431, abs=0.5e-8)
    # the table: five decimals, so half a unit (0.5e-5) for its rounding and as
    # much again for the book's own arithmetic (its entry at 0.40 s is 0.55e-5 off)
    ok = np.array([i not in THOMSON_MISPRINTS for i in range(THOMSON_T.size)])
    np.testing.assert_allclose(r.u[ok], THOMSON_RK4[ok], rtol=0, atol=1e-5)
    for i, corrected in THOMSON_MISPRINTS.items():
        assert r.u[i] == pytest.approx(corrected, abs=0.5e-5)
        assert abs(r.u[i] - THOMSON_RK4[i]) > 2e-5  # they really disagree with the print
    # the stage-by-stage recursion gives the same numbers, to rounding
    u_ref, _ = reference_rk4(1.0, 0.0, 500.0, THOMSON_T, _thomson_force, u0=0.0, v0=0.0)
    np.testing.assert_allclose(r.u, u_ref, rtol=0, atol=1e-15)


def test_thomson_exact_column_is_reproduced_by_the_closed_form_and_scipy():
    x = _thomson_closed_form(THOMSON_T)
    # five printed decimals: half a unit for rounding, the rest for the book's
    # arithmetic (its entry at 0.24 s is 0.51e-5 from the true value)
    np.testing.assert_allclose(x, THOMSON_EXACT, rtol=0, atol=1e-5)
    t = np.linspace(0.0, 0.48, 241)
    r = simulate(Suspension(1.0, 0.0, 500.0), t, _thomson_force, u0=0.0, v0=0.0, method="scipy")
    # the force has kinks at 0.1 and 0.2 that DOP853 steps across; its error
    # control still holds the solution to ~1e-10 of its 0.1 amplitude
    assert _max_err(r.u, _thomson_closed_form(t)) < 1e-9
    # and RK4 at the book's step is within its O(h^4) error of the exact
    # solution: (omega h)^4 omega T / 120 with omega h = 0.45 gives ~4e-3 of
    # the amplitude, the size of the gap between the book's two columns
    rk = simulate(Suspension(1.0, 0.0, 500.0), THOMSON_T, _thomson_force, u0=0.0, v0=0.0, method="rk4")
    assert _max_err(rk.u, x) < 4e-3 * 0.1


# -- the Response ------------------------------------------------------------------------


def test_keep_stores_only_the_named_series(paper_pack):
    t = _record(5.0, 0.02)
    full = simulate(paper_pack, t)
    for method in ("rk4", "analytic"):
        only_u = simulate(paper_pack, t, keep=("u",), method=method)
        assert only_u.v is None
        np.testing.assert_allclose(only_u.u, simulate(paper_pack, t, method=method).u, rtol=0, atol=0)
        with pytest.raises(ValueError, match="keep"):
            only_u.a
    only_v = simulate(paper_pack, t, keep="v")
    assert only_v.u is None
    np.testing.assert_array_equal(only_v.v, full.v)
    assert only_v.shape == ()


def test_acceleration_and_interface_force(paper_pack):
    t = np.linspace(0.0, 6.0, 6001)
    F = SquareWave(harmonics=5)
    r = simulate(paper_pack, t, F, method="analytic")
    np.testing.assert_allclose(r.interface_force, 5.0 * r.u + 2.0 * r.v, rtol=1e-15, atol=1e-15)
    np.testing.assert_allclose(r.a, (F(t) - 5.0 * r.u - 2.0 * r.v) / 3.5, rtol=1e-15, atol=1e-15)
    # a is the time derivative of v: central differences are accurate to
    # dt^2 |v'''| / 6 with dt = 1e-3 and |v'''| <= sum n^2 b_n / m ~ 10, i.e. ~2e-6
    dvdt = np.gradient(r.v, t)
    assert _max_err(r.a[1:-1], dvdt[1:-1]) < 1e-5


# -- RK4's resolution of the input's harmonics -------------------------------------

def test_a_step_too_coarse_for_the_harmonics_warns():
    # a light, stiff pack at a coarse step: stable (h omega0 = 0.95), but the 99 rad/s harmonic takes
    # 9.9 rad per step
    for c in (0.02, 2.0, 4.0):
        with pytest.warns(ResolutionWarning, match=r"h = 0.1 s does not resolve the input.s harmonics .* off by up to"):
            simulate(Suspension(0.5, c, 45.0), time_grid(10.0, 0.1))


def test_the_papers_step_and_harmonics_do_not_warn(recwarn):
    grid = Suspension(3.5, np.linspace(0.02, 4.0, 12)[:, None], np.linspace(1.0, 25.0, 12)[None, :])
    simulate(grid, time_grid(40.0, 0.02))
    simulate(Suspension(0.5, 2.0, 45.0), time_grid(10.0, 0.02))   # the light pack at the paper's step
    assert not [w for w in recwarn if issubclass(w.category, ResolutionWarning)]


def test_the_resolution_criterion_is_the_steady_error_rk4_makes():
    # a damped design, run until its transient has gone (e^{-sigma t} < 1e-12): the RK4 error that
    # remains is the steady error the criterion computes, per harmonic and summed
    s, h = Suspension(0.5, 4.0, 45.0), 0.05
    force = SquareWave(harmonics=50)
    t = time_grid(12.0, h)
    late = t > 8.0
    with pytest.warns(ResolutionWarning):
        r = simulate(s, t, force)
    exact = simulate(s, t, force, method="analytic")
    measured = np.abs(r.u - exact.u)[late].max()
    omega, _, amplitude = force.sinusoids()
    size = np.abs(s.system("force").frequency_response(omega, "u")) @ np.abs(amplitude)
    bound = rk4.steady_error(s.system("force"), h, force.sinusoids()) * size
    assert 0.3 * bound < measured <= bound
