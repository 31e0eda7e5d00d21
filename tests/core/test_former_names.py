"""Each former name of the core still works, warns with DeprecationWarning naming its successor, and gives the same value."""
import numpy as np
import pytest

from backpack import SquareWave, Suspension
from backpack.core.model import CubicSuspension
from backpack.core.walker import Walker

GRID = Suspension(3.5, np.array([0.5, 2.0, 30.0])[:, None], np.array([5.0, 20.0]))


def same(a, b):
    # the former name runs the new one: equal bit for bit, element by element
    for x, y in zip(np.atleast_1d(a) if not isinstance(a, tuple) else a,
                    np.atleast_1d(b) if not isinstance(b, tuple) else b):
        np.testing.assert_array_equal(x, y)


@pytest.mark.parametrize("design", [GRID, CubicSuspension(5.0, 6.6, 870.0, k3=2.0e6),
                                    Walker(70.0, 1500.0, 2.0e4, 5.0, 60.0, 2000.0)],
                         ids=["Suspension", "CubicSuspension", "Walker"])
def test_coefficients_is_parameters(design):
    with pytest.warns(DeprecationWarning, match=r"\.coefficients` is deprecated; use `\.parameters`"):
        old = design.coefficients((2,) + design.shape)
    same(old, design.parameters((2,) + design.shape))
    with pytest.warns(DeprecationWarning):
        same(design.coefficients(), design.parameters())


def test_square_wave_coefficients_are_its_harmonic_amplitudes():
    wave = SquareWave(1.5, 4)
    with pytest.warns(DeprecationWarning, match=r"SquareWave.coefficients` is deprecated; use `\.harmonic_amplitudes`"):
        old = wave.coefficients
    same(old, wave.harmonic_amplitudes)
    np.testing.assert_allclose(wave.harmonic_amplitudes, 4 * 1.5 / (np.pi * np.array([1, 3, 5, 7])), rtol=1e-15)


def test_settling_time_is_the_envelope_settling_time():
    with pytest.warns(DeprecationWarning, match=r"Suspension.settling_time` is deprecated; use `\.envelope_settling_time`"):
        old = GRID.settling_time(0.05)
    same(old, GRID.envelope_settling_time(0.05))


def test_rates_is_a_property_and_the_former_call_warns():
    sigma, q, w2 = GRID.rates
    np.testing.assert_allclose(sigma, np.broadcast_to(GRID.c / (2 * GRID.m), GRID.shape), rtol=1e-15)
    np.testing.assert_allclose(w2, np.broadcast_to(GRID.k / GRID.m, GRID.shape), rtol=1e-15)
    with pytest.warns(DeprecationWarning, match=r"Suspension.rates\(shape\)` is deprecated"):
        old = GRID.rates((4,) + GRID.shape)
    assert all(x.shape == (4,) + GRID.shape for x in old)
    same(tuple(x[2] for x in old), GRID.rates)
    with pytest.warns(DeprecationWarning):
        same(GRID.rates(), GRID.rates)


def test_system_eigenvalues_is_a_property_like_the_designs_and_the_former_call_warns():
    system = GRID.system("force")
    np.testing.assert_array_equal(system.eigenvalues, GRID.eigenvalues)
    with pytest.warns(DeprecationWarning, match=r"LinearSystem.eigenvalues\(\)` is deprecated"):
        old = system.eigenvalues()
    assert type(old) is np.ndarray
    np.testing.assert_array_equal(old, system.eigenvalues)
    # arithmetic on the property's value gives plain arrays, and its repr is an array's
    assert type(system.eigenvalues + 0) is np.ndarray and type(np.abs(system.eigenvalues)) is np.ndarray
    assert repr(system.eigenvalues) == repr(np.asarray(system.eigenvalues))
    # a system with no closed form: numpy's eigenvalues of A
    walker = Walker(70.0, 1500.0, 2.0e4, 5.0, 60.0, 2000.0).system()
    np.testing.assert_array_equal(walker.eigenvalues, np.linalg.eigvals(walker.A))
