"""Every notebook's default parameters that are the paper's numbers equal `backpack.paper`.

papermill needs literals in a notebook's `parameters` cell, so the paper's
numbers are written there again; this test reads each cell (without running
it) and compares them with the one place they are defined.
"""
import ast
import json
import sys
from pathlib import Path

import pytest

from backpack import DEFAULT_HARMONICS, paper

sys.path.insert(0, str(Path(__file__).resolve().parent / "tools"))
import run_notebook  # noqa: E402  (a pipeline tool, not a package)

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("[0-9]*.ipynb"))

#: parameter name -> the value of `backpack.paper` (or the package) it stands for
PAPER_VALUES = {
    "m": paper.MASS,
    "h": paper.STEP,
    "u0": paper.U0,
    "v0": paper.V0,
    "t_end": paper.T_END,
    "c": paper.RECOMMENDED[0],
    "k": paper.RECOMMENDED[1],
    "c_paper": paper.RECOMMENDED[0],
    "k_paper": paper.RECOMMENDED[1],
    "c_fixed": paper.FIXED_C,
    "k_fixed": paper.FIXED_K,
    "k_values": list(paper.K_VALUES),
    "c_values": list(paper.C_VALUES),
    "harmonics": DEFAULT_HARMONICS,
}

#: parameters that share a name with a paper number but are the notebook's own choice
OWN_CHOICES = {
    # the walking notebook resolves a 2 Hz gait in SI: a millisecond step over 16 s
    "05_walking_trunk": {"h", "t_end"},
}


def parameters(notebook):
    """name -> default value of the notebook's cell tagged `parameters` (the runner's reader, evaluated)."""
    return {name: ast.literal_eval(text) for name, text in run_notebook.declared_parameters(notebook).items()}


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.stem)
def test_paper_parameters_equal_backpack_paper(notebook):
    found = parameters(notebook)
    compared = {name: value for name, value in found.items()
                if name in PAPER_VALUES and name not in OWN_CHOICES.get(notebook.stem, set())}
    assert "m" in compared, f"{notebook.name}: no pack mass `m` among its parameters {sorted(found)}"
    wrong = {name: (value, PAPER_VALUES[name]) for name, value in compared.items() if value != PAPER_VALUES[name]}
    assert not wrong, f"{notebook.name}: parameter (default, backpack.paper) differ: {wrong}"


def test_the_check_can_fail(tmp_path):
    # a notebook whose mass drifted from the paper's is caught
    cell = {"cell_type": "code", "metadata": {"tags": ["parameters"]}, "outputs": [], "execution_count": None,
            "source": ["m: float = 3.6  # pack mass, kg\n", "h: float = 0.02  # step, s\n"]}
    path = tmp_path / "99_drift.ipynb"
    path.write_text(json.dumps({"cells": [cell], "metadata": {}, "nbformat": 4, "nbformat_minor": 5}))
    with pytest.raises(AssertionError, match=r"'m': \(3\.6, 3\.5\)"):
        test_paper_parameters_equal_backpack_paper(path)


def test_the_explorers_design_map_is_the_stability_notebooks():
    # notebook 6 marks designs on notebook 4's map: the same grid, by default
    from backpack.views.explorer import MAP_C, MAP_K

    stability = parameters(next(nb for nb in NOTEBOOKS if nb.stem == "04_stability"))
    assert (stability["c_min"], stability["c_max"], stability["k_min"], stability["k_max"]) == \
        (MAP_C[0], MAP_C[-1], MAP_K[0], MAP_K[-1])
    assert stability["grid_size"] == MAP_C.size == MAP_K.size
