"""Notebooks 1 and 5 reject bad values of the parameters they add, naming the parameter."""
from pathlib import Path

import papermill as pm
import pytest

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"


@pytest.mark.parametrize("notebook, parameters, message", [
    ("01_model_verification.ipynb", dict(k_sweep=[5.0]), "`k_sweep` must list at least two positive values"),
    ("01_model_verification.ipynb", dict(c_sweep=[2.0, -1.0]), "`c_sweep` must list at least two positive values"),
    ("01_model_verification.ipynb", dict(walking_step_frequency=0.0), "`walking_step_frequency` must be positive"),
    ("05_walking_trunk.ipynb", dict(zeta_sweep=[0.1, 0.0]), "`zeta_sweep` must be a non-empty list of positive"),
    ("05_walking_trunk.ipynb", dict(c_discussed=[1.0]), "`c_discussed` must list at least two positive"),
])
def test_bad_parameter_fails_before_any_figure(tmp_path, notebook, parameters, message):
    with pytest.raises(pm.PapermillExecutionError) as info:
        pm.execute_notebook(str(NOTEBOOKS / notebook), str(tmp_path / notebook),
                            parameters=dict(output_dir=str(tmp_path / "figures"), **parameters),
                            cwd=str(NOTEBOOKS), kernel_name="python3", progress_bar=False)
    assert message in str(info.value)
    assert not (tmp_path / "figures").exists()
