"""The paper's numbers: the conversion of its written units to SI, and the former import path."""
import warnings

import numpy as np
import pytest

from backpack import Suspension
from backpack.core.units import PER_MM
from backpack.paper.numbers import paper_to_si

#: the paper's design with its numbers plugged in as they are (the compendium's reading)
PLUGGED = Suspension(3.5, 2.0, 5.0)


def test_paper_to_si():
    s = paper_to_si(3.5, 2.0, 5.0)
    assert (s.m, s.c, s.k) == (3.5, 2000.0, 5000.0)
    assert PER_MM == 1000.0
    # zeta and omega0 scale by sqrt(1000) against the numbers plugged in as they are
    assert s.zeta == pytest.approx(np.sqrt(1000.0) * PLUGGED.zeta, rel=1e-14)
    assert s.omega0 == pytest.approx(np.sqrt(1000.0) * PLUGGED.omega0, rel=1e-14)
    assert s.zeta == pytest.approx(2000.0 / (2 * np.sqrt(5000.0 * 3.5)), rel=1e-15)
    grid = paper_to_si(3.5, np.array([0.5, 2.0])[:, None], np.array([5.0, 10.0, 20.0]))
    assert grid.shape == (2, 3)
    # the message quotes the value in the caller's units, not the converted one
    with pytest.raises(ValueError, match="`k` must be positive, got .*-5.0"):
        paper_to_si(3.5, 2.0, -5.0)
    with pytest.raises(TypeError, match="`c` must be a real number"):
        paper_to_si(3.5, "2 N s/mm", 5.0)


def test_the_former_import_path_warns_and_gives_the_same_function():
    import backpack
    import backpack.core.units as units

    with pytest.warns(DeprecationWarning, match="backpack.paper.numbers.paper_to_si"):
        former = units.paper_to_si
    assert former is paper_to_si
    # the package's front offers it on first use, without a warning
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        assert backpack.paper_to_si is paper_to_si
    with pytest.raises(AttributeError):
        units.no_such_name
