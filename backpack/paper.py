"""The paper's numbers in one place, and the form in which its claims are audited.

The paper, "Analysis of backpack response to trunk motion during load carriage
activity", is cited by its title. Everything the paper
fixes -- mass, step, initial conditions, the designs of Figures 2 and 3 -- is
defined here once, so the notebooks and tests cannot drift apart.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: the pack's mass, kg
MASS = 3.5
#: RK4 step, s
STEP = 0.02
#: initial conditions u(0), u'(0)
U0, V0 = 0.0, 1.0
#: length of the records of Figures 2 and 3, s
T_END = 40.0
#: Figure 2(a)/3(a): c fixed, k varied
FIXED_C = 2.0
K_VALUES = (5.0, 10.0, 15.0, 20.0)
#: Figure 2(b)/3(b) and the discussion: k fixed (Fig. 2(b)'s caption says 2), c varied
FIXED_K = 5.0
C_VALUES = (2.0, 1.0, 0.2, 0.02)
#: the design the paper recommends
RECOMMENDED = (2.0, 5.0)  # (c, k)

HOLDS = "holds"
FAILS = "does not hold"
READING = "holds only under a reading"


@dataclass(frozen=True)
class Claim:
    """One claim of the paper, the measure that tests it, what was found and the verdict."""

    where: str
    quote: str
    measure: str
    found: str
    verdict: str
    reading: str = ""

    def __post_init__(self):
        if self.verdict not in (HOLDS, FAILS, READING):
            raise ValueError(f"`verdict` must be one of {HOLDS!r}, {FAILS!r}, {READING!r}, got {self.verdict!r}")


def verdict(condition: bool, reading_condition: bool | None = None) -> str:
    """HOLDS if `condition`; READING if not but `reading_condition`; FAILS otherwise."""
    if condition:
        return HOLDS
    return READING if reading_condition else FAILS


def claims_markdown(claims) -> str:
    """A Markdown table of `Claim` rows, numbered."""
    def cell(text):  # a bare "|" (as in |u|) would end the cell
        return text.replace("|", "\\|")

    head = "| # | Where | The paper | Measure | Found | Verdict |\n|---|---|---|---|---|---|\n"
    rows = []
    for i, c in enumerate(claims, 1):
        v = f"**{c.verdict}**" + (f": {cell(c.reading)}" if c.reading else "")
        rows.append(f"| {i} | {cell(c.where)} | *{cell(c.quote)}* | {cell(c.measure)} | {cell(c.found)} | {v} |")
    return head + "\n".join(rows)


def fmt(values, digits: int = 3) -> str:
    """Numbers joined for a table cell, rounded to `digits` significant digits."""
    return ", ".join(f"{x:.{digits}g}" for x in np.atleast_1d(values))
