"""No typed number survives a change of parameters: the notebooks' prose is rendered from values.

Each notebook runs once with every parameter listed below moved off its
default. A sentence that types a number which a parameter changes ("c = 2",
"0–40 s") would then still show the default value; this test reads the text a
reader sees -- Markdown cells, rendered Markdown and printed output -- and
reports every place where a default value stands in a pattern that names the
parameter's quantity ("k = 5", "40 s", "3.5 kg"). Quotations of the paper
(``*"..."*`` and ``>`` block quotes) and code spans are left out: the paper's
own numbers are what it says, not values the notebook computed.
"""
from __future__ import annotations

import json
import re
from pathlib import Path

import papermill as pm
import pytest

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"

#: notebook -> parameter -> (value for the run, patterns in which its default must not appear);
#: ``{v}`` in a pattern stands for a number equal to the default (2, 2.0, 2.00 ...)
CASES = {
    "06_explorer": {
        "m": (4.2, [r"(?<![\w'])m\s*=\s*{v}", r"{v}\s*kg"]),
        "c": (1.3, [r"(?<![\w'])c\s*=\s*{v}", r"{v}\s*N\s*s/m"]),
        "k": (7.5, [r"(?<![\w'])k\s*=\s*{v}", r"{v}\s*N/m"]),
        "v0": (0.7, [r"u'\(0\)\s*=\s*{v}", r"v0\s*=\s*{v}"]),
        "t_end": (30.0, [r"{v}\s*s\b"]),
    },
}


def number_pattern(value: float) -> str:
    """A regex for `value` written as a plain number, with or without trailing zeros."""
    text = f"{value:g}"
    body = re.escape(text) + (r"0*" if "." in text else r"(?:\.0+)?")
    # not followed by a digit, nor by a root or bracket: "c = 2 √(k m)" is a formula, not a value
    return rf"(?<![\d.]){body}(?![\d]|\.\d|\s*[√(])"


def reader_text(notebook: dict) -> str:
    """The prose and printed output of an executed notebook, without quotations and code."""
    parts = []
    for cell in notebook["cells"]:
        if cell["cell_type"] == "markdown":
            parts.append("".join(cell["source"]))
        for output in cell.get("outputs", []):
            if output.get("output_type") == "stream" and output.get("name") == "stdout":
                parts.append("".join(output["text"]))
            data = output.get("data", {})
            for kind in ("text/markdown", "text/plain"):
                if kind in data and "widget" not in "".join(data[kind])[:40]:
                    parts.append("".join(data[kind]))
    text = "\n".join(parts)
    text = re.sub(r'\*"[^"]*"\*', " ", text)                       # the paper quoted
    text = re.sub(r"(?m)^\s*>.*$", " ", text)                     # block quotes
    return re.sub(r"`[^`\n]*`", " ", text)                        # code spans


def surviving_defaults(text: str, defaults: dict, cases: dict) -> list[str]:
    """Every match of a default value in its parameter's patterns, with its context."""
    hits = []
    for name, (_, patterns) in cases.items():
        values = defaults[name] if isinstance(defaults[name], list) else [defaults[name]]
        for value in values:
            for pattern in patterns:
                regex = pattern.replace("{v}", number_pattern(float(value)))
                for match in re.finditer(regex, text):
                    context = text[max(0, match.start() - 50):match.end() + 30].replace("\n", " ")
                    hits.append(f"{name} = {value} (default) still in the text: ...{context}...")
    return hits


def parameter_defaults(notebook: dict) -> dict:
    """The `parameters` cell's values, as papermill reads them (literals only)."""
    import ast

    cell = next(c for c in notebook["cells"] if "parameters" in c["metadata"].get("tags", []))
    tree = ast.parse("".join(cell["source"]))
    return {node.target.id: ast.literal_eval(node.value) for node in tree.body if isinstance(node, ast.AnnAssign)}


def test_number_pattern_matches_a_number_not_its_neighbours():
    assert re.search(number_pattern(2.0), "c = 2.00 N s/m")
    assert not re.search(number_pattern(2.0), "k = 20") and not re.search(number_pattern(2.0), "1.2")
    assert re.search(number_pattern(0.025), "0.025 m") and not re.search(number_pattern(0.025), "0.0251")


@pytest.mark.parametrize("name", sorted(CASES))
def test_no_default_value_survives_in_the_text(name, tmp_path):
    source = NOTEBOOKS / f"{name}.ipynb"
    defaults = parameter_defaults(json.loads(source.read_text()))
    cases = CASES[name]
    for parameter, (value, _) in cases.items():
        assert value != defaults[parameter], f"{parameter}: the run must move it off its default"
    out = tmp_path / source.name
    pm.execute_notebook(str(source), str(out), cwd=str(NOTEBOOKS), kernel_name="python3", progress_bar=False,
                        parameters=dict(output_dir=str(tmp_path / "figures"),
                                        **{p: v for p, (v, _) in cases.items()}))
    hits = surviving_defaults(reader_text(json.loads(out.read_text())), defaults, cases)
    assert not hits, "\n".join(hits)
