"""The suspension model: characteristic numbers, regimes, grids and settling time.

Every expected value is computed here from the textbook definitions (e.g.
Inman, *Engineering Vibration*, 4th ed., ch. 1: omega0 = sqrt(k/m),
zeta = c / (2 sqrt(k m)), omega_d = omega0 sqrt(1 - zeta^2)) or found
numerically (roots of the characteristic polynomial, scipy's brentq and
solve_ivp), never copied from the package.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from backpack import Suspension
from backpack.core.model import CRITICAL_RTOL

# a handful of float operations separate the package's formulas from the ones
# written here: agreement to 1e-14 relative is rounding, not luck
RTOL_ROUNDING = 1e-14


def test_characteristic_numbers_of_the_paper_design(paper_pack):
    m, c, k = 3.5, 2.0, 5.0
    omega0 = np.sqrt(k / m)
    zeta = c / (2.0 * np.sqrt(k * m))
    assert paper_pack.omega0 == pytest.approx(omega0, rel=RTOL_ROUNDING)
    assert paper_pack.zeta == pytest.approx(zeta, rel=RTOL_ROUNDING)
    assert paper_pack.zeta == pytest.approx(0.2390, abs=5e-5)  # 4 digits, as the docstring prints it
    assert paper_pack.sigma == pytest.approx(zeta * omega0, rel=RTOL_ROUNDING)
    assert paper_pack.discriminant == pytest.approx(omega0**2 * (zeta**2 - 1.0), rel=RTOL_ROUNDING)
    assert paper_pack.omega_d == pytest.approx(omega0 * np.sqrt(1.0 - zeta**2), rel=RTOL_ROUNDING)


@pytest.mark.parametrize("c", [0.0, 2.0, 2.0 * np.sqrt(17.5), 20.0])
def test_eigenvalues_are_the_roots_of_the_characteristic_polynomial(c):
    s = Suspension(3.5, c, 5.0)
    expected = np.sort_complex(np.roots([3.5, c, 5.0]))
    got = np.sort_complex(s.eigenvalues)
    assert s.eigenvalues.shape == (2,)
    # np.roots goes through a companion-matrix eigensolver; at the double root
    # (critical damping) both it and the formula lose half the digits, so the
    # comparison is at sqrt(eps) ~ 1e-8 of |lambda| there and 1e-12 elsewhere
    tol = 1e-7 if np.isclose(c, 2.0 * np.sqrt(17.5)) else 1e-12
    np.testing.assert_allclose(got, expected, rtol=0, atol=tol * np.abs(expected).max())
    # Vieta: the product of the roots is k/m and their sum -c/m, to rounding
    assert np.prod(s.eigenvalues).real == pytest.approx(5.0 / 3.5, rel=1e-12)
    assert np.sum(s.eigenvalues).real == pytest.approx(-c / 3.5, rel=1e-12, abs=1e-15)


def test_regime_strings_for_single_designs():
    m, k = 3.5, 5.0
    cc = 2.0 * np.sqrt(k * m)  # lands within a rounding error of zeta = 1
    assert Suspension(m, 0.0, k).regime == "underdamped"
    assert Suspension(m, 2.0, k).regime == "underdamped"
    assert Suspension(m, cc, k).regime == "critical"
    assert Suspension(m, 1.5 * cc, k).regime == "overdamped"
    assert isinstance(Suspension(m, cc, k).regime, str)


def test_regime_array_for_a_grid():
    m, k = 3.5, np.array([1.0, 5.0])
    cc = 2.0 * np.sqrt(k * m)
    grid = Suspension(m, np.stack([0.5 * cc, cc, 2.0 * cc]), k)
    assert grid.regime.shape == (3, 2)
    assert grid.regime.dtype.kind == "U"
    assert grid.regime.tolist() == [["underdamped"] * 2, ["critical"] * 2, ["overdamped"] * 2]


def test_near_critical_designs_are_classified_by_the_sign_of_zeta_minus_one():
    # 1e-9 is far outside CRITICAL_RTOL (1e-12) and far inside the rounding-safe
    # range of zeta, so these are genuinely under- and overdamped
    m, k = 3.5, 5.0
    cc = 2.0 * np.sqrt(k * m)
    assert CRITICAL_RTOL < 1e-9
    below, above = Suspension(m, (1 - 1e-9) * cc, k), Suspension(m, (1 + 1e-9) * cc, k)
    assert below.regime == "underdamped" and below.discriminant < 0
    assert above.regime == "overdamped" and above.discriminant > 0
    assert below.zeta == pytest.approx(1 - 1e-9, abs=1e-15)  # a few rounding errors of 1


def test_omega_d_is_zero_where_the_design_does_not_oscillate():
    m, k = 3.5, 5.0
    cc = 2.0 * np.sqrt(k * m)
    grid = Suspension(m, np.array([0.0, 2.0, cc, 3.0 * cc]), k)
    wd = grid.omega_d
    omega0 = np.sqrt(k / m)
    assert wd[0] == pytest.approx(omega0, rel=RTOL_ROUNDING)  # undamped: omega_d = omega0
    assert wd[1] == pytest.approx(omega0 * np.sqrt(1 - (2.0 / cc) ** 2), rel=RTOL_ROUNDING)
    assert wd[2] == 0.0 and wd[3] == 0.0  # exactly zero (not NaN) so maps stay plottable
    assert Suspension(m, 3.0 * cc, k).omega_d == 0.0


PROPERTIES = ("omega0", "zeta", "sigma", "discriminant", "omega_d", "regime")


@pytest.mark.parametrize("m", [3.5, np.array([[3.5], [3.5], [7.0]])], ids=["one mass", "mass per row"])
def test_every_property_of_a_grid_has_the_grid_shape_and_the_single_design_values(m):
    # with one mass, omega0 depends on k alone and sigma on c alone: they too
    # must come out with the grid's shape, as the class promises
    c = np.array([0.0, 2.0, 9.0])
    k = np.array([1.0, 5.0, 20.0, 40.0])
    grid = Suspension(m, c[:, None], k[None, :])
    m = np.broadcast_to(m, (3, 1))
    assert grid.shape == (3, 4) and grid.size == 12
    for name in PROPERTIES:
        value = getattr(grid, name)
        assert np.shape(value) == grid.shape, name
        for i in range(3):
            for j in range(4):
                single = getattr(Suspension(float(m[i, 0]), float(c[i]), float(k[j])), name)
                if name == "regime":
                    assert value[i, j] == single
                else:
                    assert value[i, j] == pytest.approx(single, rel=RTOL_ROUNDING, abs=0.0)
    assert grid.eigenvalues.shape == (3, 4, 2)
    assert grid.envelope_settling_time().shape == (3, 4)


def test_indexing_a_grid_gives_the_single_design():
    grid = Suspension(3.5, np.array([1.0, 2.0])[:, None], np.array([5.0, 10.0, 20.0]))
    one = grid[1, 2]
    assert one.shape == () and (one.m, one.c, one.k) == (3.5, 2.0, 20.0)
    row = grid[0]
    assert row.shape == (3,)
    np.testing.assert_array_equal(row.k, [5.0, 10.0, 20.0])
    full = grid.broadcast()
    assert np.shape(full.m) == np.shape(full.c) == np.shape(full.k) == (2, 3)


def test_suspension_is_frozen_and_its_arrays_read_only():
    s = Suspension(3.5, np.array([1.0, 2.0]), 5.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.c = 3.0
    with pytest.raises(ValueError, match="read-only"):
        s.c[0] = 3.0
    source = np.array([1.0, 2.0])
    t = Suspension(3.5, source, 5.0)
    source[0] = 99.0  # the design keeps its own copy
    assert t.c[0] == 1.0


# -- settling time ----------------------------------------------------------------


@pytest.mark.parametrize("tol", [0.02, 0.05, 0.001])
@pytest.mark.parametrize("c", [0.5, 2.0, 6.0])
def test_underdamped_settling_time_is_the_envelope_time(c, tol):
    m, k = 3.5, 5.0
    s = Suspension(m, c, k)
    assert s.regime == "underdamped"
    assert s.envelope_settling_time(tol) == pytest.approx(np.log(1.0 / tol) * 2.0 * m / c, rel=RTOL_ROUNDING)


def test_two_percent_rule_is_7_82_m_over_c():
    s = Suspension(3.5, 2.0, 5.0)
    # 2 ln 50 = 7.824: three significant digits, as the rule is quoted
    assert s.envelope_settling_time() / (s.m / s.c) == pytest.approx(7.82, abs=5e-3)
    # the textbook 8 m / c rounds ln 50 = 3.912 up to 4: 2.2 % longer
    assert 8.0 / (s.envelope_settling_time() / (s.m / s.c)) == pytest.approx(4.0 / np.log(50.0), rel=RTOL_ROUNDING)
    assert s.envelope_settling_time() == pytest.approx(13.69, abs=5e-3)  # the docstring's example, 4 digits


def test_underdamped_settling_time_against_the_decay_of_numerically_found_peaks():
    """An independent envelope: fit the peaks of a scipy free response, then solve envelope = tol."""
    m, c, k, tol = 3.5, 2.0, 5.0, 0.02

    def rhs(t, y):
        return [y[1], -(c * y[1] + k * y[0]) / m]

    def velocity_zero(t, y):
        return y[1]

    sol = solve_ivp(rhs, (0.0, 30.0), [1.0, 0.0], method="DOP853", rtol=1e-12, atol=1e-14,
                    events=velocity_zero)
    t_pk = sol.t_events[0][1:]  # skip the start, where the pack is released at rest
    u_pk = np.abs(sol.y_events[0][1:, 0])
    slope, intercept = np.polyfit(t_pk, np.log(u_pk), 1)
    # the peaks of a damped oscillation lie on A exp(-sigma t) exactly, so a
    # straight-line fit recovers sigma to the solver's 1e-12 accuracy
    assert -slope == pytest.approx(c / (2 * m), rel=1e-9)
    # envelope time: where the fitted envelope, normalised to its size, reaches tol
    t_env = np.log(1.0 / tol) / -slope
    assert Suspension(m, c, k).envelope_settling_time(tol) == pytest.approx(t_env, rel=1e-9)


def _unit_release(m, c, k, t):
    """Free response from u = 1 at rest, written with the two real roots (or the double root)."""
    s1, s2 = np.sort(np.roots([m, c, k]).real)  # both real and negative here
    if np.isclose(s1, s2, rtol=1e-6):
        sig = c / (2 * m)
        return (1.0 + sig * t) * np.exp(-sig * t)
    return (s2 * np.exp(s1 * t) - s1 * np.exp(s2 * t)) / (s2 - s1)


@pytest.mark.parametrize("tol", [0.02, 0.1, 1e-4])
@pytest.mark.parametrize("zeta", [1.0, 1.05, 1.5, 3.0, 30.0])
def test_monotone_settling_time_solves_the_free_response_equation(zeta, tol):
    m, k = 3.5, 5.0
    c = zeta * 2.0 * np.sqrt(k * m)
    s = Suspension(m, c, k)
    assert s.regime in ("critical", "overdamped")
    upper = 100.0 / (k / c)  # far past the slow time constant c / k
    expected = brentq(lambda t: _unit_release(m, c, k, t) - tol, 1e-9, upper, xtol=1e-14, rtol=1e-15)
    # the package bisects 60 times; brentq converges to 1e-15: both are exact
    # to rounding, the tolerance allows for the exp/roots round-off of a few
    # units of 1e-13
    assert s.envelope_settling_time(tol) == pytest.approx(expected, rel=1e-11)


def test_critical_settling_time_is_5_83_over_sigma_at_two_percent():
    s = Suspension(3.5, 2.0 * np.sqrt(17.5), 5.0)
    x = brentq(lambda x: (1 + x) * np.exp(-x) - 0.02, 1.0, 20.0, xtol=1e-15)
    assert s.envelope_settling_time() * s.sigma == pytest.approx(x, rel=1e-12)  # bisection and brentq, both to rounding
    assert x == pytest.approx(5.83, abs=5e-3)  # the docstring's three digits


def test_settling_time_is_continuous_across_critical_damping_from_above():
    m, k = 3.5, 5.0
    cc = 2.0 * np.sqrt(k * m)
    crit = Suspension(m, cc, k).envelope_settling_time()
    near = Suspension(m, (1 + 1e-9) * cc, k).envelope_settling_time()
    # the free response depends on the damping through sigma and
    # q = omega0^2 (zeta^2 - 1) only, and analytically in q (cosh(r t) and
    # sinh(r t) / r are even in r), so t_s moves by O(zeta - 1) = 1e-9 of
    # itself, not by O(sqrt(zeta - 1)); 1e-8 leaves a margin of several times
    assert near == pytest.approx(crit, rel=1e-8)


def test_heavily_overdamped_settling_time_tends_to_the_slow_exponential():
    m, k = 3.5, 5.0
    c = 1e4 * 2.0 * np.sqrt(k * m)
    s = Suspension(m, c, k)
    slow = np.sort(np.abs(np.roots([m, c, k])))[0]
    # u -> e^{-l1 t} (1 + l1 / (l2 - l1)), so t_s = [ln(1/tol) + ln(1 + l1/(l2 - l1))] / l1:
    # the relative excess over ln(1/tol) / l1 is about (l1 / l2) / ln 50 = 6e-10 at zeta = 1e4
    assert s.envelope_settling_time() == pytest.approx(np.log(50.0) / slow, rel=1e-8)


def test_settling_time_is_infinite_without_damping_and_vectorised_over_regimes():
    m, k = 3.5, 5.0
    cc = 2.0 * np.sqrt(k * m)
    grid = Suspension(m, np.array([0.0, 2.0, cc, 3.0 * cc]), k)
    ts = grid.envelope_settling_time()
    assert ts.shape == (4,)
    assert ts[0] == np.inf
    for i, c in enumerate([2.0, cc, 3.0 * cc]):
        assert ts[i + 1] == Suspension(m, c, k).envelope_settling_time()  # the same arithmetic, bit for bit
    assert Suspension(m, 0.0, k).envelope_settling_time() == np.inf


def test_damped_period_is_two_pi_over_omega_d_and_inf_without_oscillation(regime_grid):
    wd = np.asarray(regime_grid.omega_d)
    period = np.asarray(regime_grid.damped_period)
    oscillating = wd > 0
    np.testing.assert_allclose(period[oscillating], 2 * np.pi / wd[oscillating], rtol=1e-15)
    assert np.all(np.isinf(period[~oscillating])) and np.any(~oscillating)


def test_rates_are_sigma_discriminant_and_omega0_squared(regime_grid):
    sigma, q, w2 = regime_grid.rates
    np.testing.assert_allclose(sigma, regime_grid.sigma, rtol=0)
    np.testing.assert_allclose(q, regime_grid.discriminant, rtol=0)
    # omega0^2 (zeta^2 - 1), the textbook form of the discriminant: equal to rounding
    w0, z = regime_grid.omega0, regime_grid.zeta
    np.testing.assert_allclose(q, w0**2 * (z**2 - 1), rtol=1e-12, atol=1e-12 * np.max(w2))


def test_cubic_suspension_indexes_like_suspension():
    from backpack import CubicSuspension
    grid = CubicSuspension(5.0, np.array([1.0, 2.0])[:, None], 870.0, k3=np.array([0.0, 1e5, 2e5]))
    assert grid.shape == (2, 3)
    one = grid[1, 2]
    assert isinstance(one, CubicSuspension) and one.shape == ()
    assert (one.m, one.c, one.k, one.k3, one.c3) == (5.0, 2.0, 870.0, 2e5, 0.0)
    assert grid[0].shape == (3,)
    with pytest.raises(ValueError, match=r"`m`, `c`, `k`, `k3` and `c3` must broadcast against each other"):
        CubicSuspension(5.0, [1.0, 2.0], 870.0, k3=[0.0, 1.0, 2.0])
