"""The force: the exact square wave and the paper's truncated Fourier series.

The series is checked against Fourier coefficients integrated numerically
from the exact wave, and against two textbook facts about its partial sums
(e.g. Kreyszig, *Advanced Engineering Mathematics*, 10th ed., ch. 11, on
Fourier series and the Gibbs phenomenon): at t = pi/2 the series is
alternating, so its truncation error is below the first omitted term; and
next to a jump the partial sums overshoot to (2/pi) Si(pi) = 1.17898 A.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import sici

from backpack import DEFAULT_HARMONICS, PAPER_FORCE, SquareWave


def test_exact_wave_levels_and_right_continuity():
    F = SquareWave(amplitude=2.5)
    inside = np.array([0.1, 1.0, np.pi - 1e-9, np.pi + 1e-9, 4.0, 2 * np.pi - 1e-9])
    np.testing.assert_array_equal(F(inside), [2.5, 2.5, 2.5, -2.5, -2.5, -2.5])
    # at a jump it takes the level of the half period that starts there
    np.testing.assert_array_equal(F(np.array([0.0, np.pi, 2 * np.pi, -np.pi])), [2.5, -2.5, 2.5, -2.5])
    # periodic and odd (away from the jumps)
    t = np.linspace(0.05, 30.0, 997)
    t = t[np.abs(np.sin(t)) > 1e-6]
    np.testing.assert_array_equal(F(t + 2 * np.pi), F(t))
    np.testing.assert_array_equal(F(-t), -F(t))
    assert F.period == 2 * np.pi and F.is_exact


def test_force_keeps_the_shape_of_its_argument():
    t = np.linspace(0.0, 7.0, 12).reshape(3, 4)
    for F in (SquareWave(), SquareWave(harmonics=4)):
        assert F(t).shape == (3, 4)
        assert np.ndim(F(1.0)) == 0


def test_series_harmonics_and_coefficients():
    F = SquareWave(amplitude=1.5, harmonics=4)
    np.testing.assert_array_equal(F.harmonic_numbers, [1.0, 3.0, 5.0, 7.0])
    np.testing.assert_allclose(F.harmonic_amplitudes, 4 * 1.5 / (np.pi * np.array([1, 3, 5, 7])), rtol=1e-15)
    assert not F.is_exact
    with pytest.raises(ValueError, match="infinitely many harmonics"):
        SquareWave().harmonic_numbers


@pytest.mark.parametrize("n", range(1, 10))
def test_series_coefficients_are_the_fourier_coefficients_of_the_exact_wave(n):
    """b_n = (1/pi) int_0^{2 pi} F(t) sin(n t) dt, by quadrature on each half period."""
    A = 1.0
    F = SquareWave(A)
    b_n = sum(quad(lambda t: float(F(t)) * np.sin(n * t), a, a + np.pi, epsabs=1e-13, epsrel=0.0)[0]
              for a in (0.0, np.pi)) / np.pi
    series = SquareWave(A, harmonics=5)
    expected = dict(zip(series.harmonic_numbers.astype(int), series.harmonic_amplitudes)).get(n, 0.0)
    # quad integrates a smooth integrand on each piece to its requested 1e-13
    assert b_n == pytest.approx(expected, abs=1e-12)
    # and the cosine coefficients vanish: the wave is odd
    a_n = sum(quad(lambda t: float(F(t)) * np.cos(n * t), a, a + np.pi, epsabs=1e-13, epsrel=0.0)[0]
              for a in (0.0, np.pi)) / np.pi
    assert a_n == pytest.approx(0.0, abs=1e-12)


def test_series_is_the_sum_of_its_terms():
    t = np.linspace(-3.0, 9.0, 301)
    F = SquareWave(amplitude=0.7, harmonics=6)
    direct = sum(4 * 0.7 / (np.pi * n) * np.sin(n * t) for n in (1, 3, 5, 7, 9, 11))
    np.testing.assert_allclose(F(t), direct, rtol=0, atol=1e-14)  # same terms, different summation order
    np.testing.assert_allclose(SquareWave(0.7, 6)(t), 0.7 * SquareWave(1.0, 6)(t), rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize("N", [1, 2, 5, 10, 50, 200])
def test_series_at_quarter_period_is_within_the_first_omitted_term(N):
    # sin(n pi / 2) = +-1 alternately for odd n: an alternating series with
    # decreasing terms, whose remainder is smaller than the first omitted term
    # 4 / (pi (2N + 1)) and has that term's sign
    F = SquareWave(harmonics=N)
    remainder = 1.0 - float(F(np.pi / 2))
    first_omitted = 4.0 / (np.pi * (2 * N + 1)) * np.sin((2 * N + 1) * np.pi / 2)
    assert abs(remainder) < abs(first_omitted)
    assert np.sign(remainder) == np.sign(first_omitted)


def test_partial_sums_converge_away_from_the_jumps_and_overshoot_next_to_them():
    gibbs = 2.0 / np.pi * sici(np.pi)[0]  # 1.178979...
    assert gibbs == pytest.approx(1.17898, abs=5e-6)  # the value textbooks print, 6 digits
    near = np.linspace(0.0, np.pi / 2, 100001)
    away = np.linspace(0.5, np.pi - 0.5, 501)
    peaks, sup_away = [], []
    for N in (25, 50, 100, 200):
        F = SquareWave(harmonics=N)
        peaks.append(F(near).max())
        sup_away.append(np.abs(F(away) - 1.0).max())
    # the overshoot tends to the Gibbs constant like 1/N^2 (the peak sits at
    # t = pi / (2N)); at N = 200 it is within 1e-4 of its limit
    assert peaks[-1] == pytest.approx(gibbs, abs=1e-4)
    assert all(p > 1.17 for p in peaks)  # it does not shrink with N
    # away from the jumps the error falls like 1/N: halving the spacing halves it
    ratios = np.array(sup_away[:-1]) / np.array(sup_away[1:])
    np.testing.assert_allclose(ratios, 2.0, rtol=0.1)  # 10 %: the 1/N law up to its O(1/N^2) correction


def test_discontinuities_are_the_multiples_of_pi_inside_the_interval():
    F = SquareWave()
    np.testing.assert_allclose(F.discontinuities(0.0, 10.0), np.pi * np.array([1, 2, 3]), rtol=1e-15)
    # open interval: the end points are excluded even when they are jumps
    np.testing.assert_allclose(F.discontinuities(np.pi, 3 * np.pi), [2 * np.pi], rtol=1e-15)
    np.testing.assert_allclose(F.discontinuities(-4.0, 0.5), [-np.pi, 0.0], rtol=0, atol=1e-15)
    assert F.discontinuities(0.5, 1.0).size == 0
    assert SquareWave(harmonics=3).discontinuities(0.0, 100.0).size == 0


def test_paper_force_and_default_harmonics():
    assert PAPER_FORCE == SquareWave(1.0, DEFAULT_HARMONICS)
    assert PAPER_FORCE.harmonic_numbers[-1] == 2 * DEFAULT_HARMONICS - 1
    assert repr(SquareWave(2.0)) == "SquareWave(amplitude=2, exact)"
    assert repr(SquareWave(1.0, 3)) == "SquareWave(amplitude=1, harmonics=3)"


def test_square_wave_is_frozen():
    F = SquareWave(harmonics=3)
    with pytest.raises(dataclasses.FrozenInstanceError):
        F.harmonics = 4
    assert isinstance(SquareWave(amplitude=2).amplitude, float)
    assert SquareWave(harmonics=np.int64(3)).harmonics == 3
