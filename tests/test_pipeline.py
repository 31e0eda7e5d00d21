"""``make figures`` as a reader meets it: quiet, rerunning only what an override touches, all or nothing.

The Makefile and the pipeline's tools are copied into a small compendium made
here (two notebooks that run in a second, no package), which ``make figures``
builds with this repository's environment; nothing of the repository's own
build/ or figures/ is touched. Then every notebook of the repository: papermill's
``--help-notebook`` must list each parameter its cell declares.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "tools"))
import run_notebook  # noqa: E402  (a pipeline tool, not a package)

#: the environment the tests run in, which the copy's make uses as its own
VENV = Path(sys.prefix) if (Path(sys.prefix) / ".installed").is_file() else None
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9]*.ipynb"))
#: notebooks whose parameters cell papermill cannot read whole yet, each with the reason: an entry is
#: removed when its notebook is fixed (the test of the entry then fails, strict, until it is)
UNPARSED: dict[str, str] = {}


def _notebook(parameters: str, body: str):
    params = nbformat.v4.new_code_cell(parameters)
    params.metadata["tags"] = ["parameters"]
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell("# A notebook"), params,
                                         nbformat.v4.new_code_cell(body)])
    nb.metadata["kernelspec"] = {"display_name": "Python 3 (ipykernel)", "language": "python", "name": "python3"}
    return nb


@pytest.fixture
def compendium(tmp_path):
    """A copy of the pipeline with two notebooks: 01_a declares t_end, 02_b does not."""
    root = tmp_path / "compendium"
    (root / "tests").mkdir(parents=True)
    shutil.copy2(ROOT / "Makefile", root / "Makefile")
    shutil.copytree(ROOT / "tests" / "tools", root / "tests" / "tools")
    (root / "notebooks").mkdir()
    (root / "figures").mkdir()
    write = ('from pathlib import Path\nif t_end <= 0:\n    raise ValueError(f"`t_end` must be positive, got {t_end}")\n'
             'Path(output_dir, "a.csv").write_text(f"t (s)\\n{t_end}\\n")')
    nbformat.write(_notebook('t_end: float = 40.0  # length of the record, s\noutput_dir: str = "out"  # where', write),
                   root / "notebooks" / "01_a.ipynb")
    nbformat.write(_notebook('seed: int = 1  # a seed\noutput_dir: str = "out"  # where',
                             'from pathlib import Path\nPath(output_dir, "b.csv").write_text(f"s\\n{seed}\\n")'),
                   root / "notebooks" / "02_b.ipynb")
    # the environment's sources, older than any environment: make never rebuilds the one it is given
    for name in ("environment.txt", "pyproject.toml"):
        (root / name).write_text("")
        os.utime(root / name, (0, 0))
    (root / "build" / "data").mkdir(parents=True)
    (root / "build" / "data" / "gaitpy_demo_data.csv").write_text("")
    return root


def _make(root, *args):
    if VENV is None:
        pytest.skip("needs the project's virtual environment (make env)")
    stamp = VENV / ".installed"
    env = {k: v for k, v in os.environ.items() if not k.startswith("MAKE")}
    result = subprocess.run(["make", "--no-print-directory", "-o", str(stamp), f"VENV={VENV}", *args],
                            cwd=root, capture_output=True, text=True, env=env)
    return result.returncode, result.stdout + result.stderr


def _lines(output):
    return [line for line in output.splitlines() if line.strip()]


def test_make_figures_is_quiet_and_an_override_reruns_only_its_notebooks(compendium):
    code, output = _make(compendium, "figures")
    assert code == 0, output
    lines = _lines(output)
    # one line per notebook, its name and time, as each ends (they run in parallel), then what figures/ got;
    # nothing else
    assert sorted(re.sub(r"\s+[0-9.]+ s$", "", line) for line in lines[:2]) == ["01_a", "02_b"], output
    assert lines[2:] == ["figures/: 2 of 2 files changed"], output
    for noise in ("warn", "WARN", "ERROR", "KeyboardInterrupt", ".tmp", "Unable to parse", "papermill"):
        assert noise not in output, output
    assert (compendium / "figures" / "a.csv").read_text() == "t (s)\n40.0\n"

    code, output = _make(compendium, "figures", "PARAMS=-p t_end 60")
    assert code == 0, output
    lines = _lines(output)
    assert len(lines) == 3 and re.fullmatch(r"01_a\s+[0-9.]+ s   with -p t_end 60", lines[0]), output
    assert lines[1:] == ["figures/: 1 of 2 files changed",
                         "made with parameters other than the notebooks' defaults: 01_a with -p t_end 60 "
                         "(make figures without PARAMS restores the defaults)"], output
    code, output = _make(compendium, "figures", "PARAMS=-p t_end 60")
    assert code == 0 and _lines(output)[0] == "figures/: all 2 files as they were", output
    code, output = _make(compendium, "figures")
    assert code == 0 and _lines(output)[0].startswith("01_a ") and "02_b" not in output, output
    assert (compendium / "figures" / "a.csv").read_text() == "t (s)\n40.0\n"


def test_a_failed_run_leaves_figures_as_they_were(compendium):
    assert _make(compendium, "figures")[0] == 0
    before = {p.name: p.read_bytes() for p in (compendium / "figures").iterdir()}
    # 02_b succeeds with its new seed, 01_a fails: neither reaches figures/
    code, output = _make(compendium, "figures", "PARAMS=-p t_end -1 -p seed 7")
    assert code != 0
    assert "01_a.ipynb failed" in output and "ValueError: `t_end` must be positive, got -1" in output
    assert {p.name: p.read_bytes() for p in (compendium / "figures").iterdir()} == before
    assert (compendium / "build" / "staged" / "02_b" / "b.csv").read_text() == "s\n7\n"
    # a misspelt name stops everything before any notebook runs
    code, output = _make(compendium, "figures", "PARAMS=-p t_edn 60")
    assert code != 0 and "unknown parameter `t_edn` (did you mean `t_end`?)" in output and "01_a " not in output


def test_shares_are_rewritten_only_when_they_change(tmp_path):
    _, parameters, _ = run_notebook.split_arguments(["-p", "t_end", "60", "-p", "seed", "3"])
    changed = run_notebook.write_shares(tmp_path, NOTEBOOKS, parameters)
    assert len(changed) == len(NOTEBOOKS)
    shares = {nb.stem: json.loads((tmp_path / f"{nb.stem}.json").read_text()) for nb in NOTEBOOKS}
    for nb in NOTEBOOKS:
        declared = run_notebook.declared_parameters(nb)
        want = (["-p", "t_end", "60"] if "t_end" in declared else []) + (["-p", "seed", "3"] if "seed" in declared
                                                                         else [])
        assert shares[nb.stem] == want, nb.stem
    assert run_notebook.write_shares(tmp_path, NOTEBOOKS, parameters) == []


def _help_notebook_names(notebook: Path) -> set:
    """The parameters ``papermill --help-notebook`` lists: its own inspection, in this process."""
    import papermill

    return set(papermill.inspect_notebook(str(notebook)))


@pytest.mark.parametrize("notebook", [
    pytest.param(nb, marks=pytest.mark.xfail(reason=UNPARSED[nb.stem], strict=True)) if nb.stem in UNPARSED else nb
    for nb in NOTEBOOKS], ids=lambda p: p.stem)
def test_papermill_lists_every_declared_parameter(notebook):
    declared = set(run_notebook.declared_parameters(notebook))
    listed = _help_notebook_names(notebook)
    assert listed == declared, f"papermill --help-notebook misses {sorted(declared - listed)}, " \
                               f"lists {sorted(listed - declared)} that the cell does not declare"
