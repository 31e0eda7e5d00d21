"""The paper's Figures 2 and 3: two families of designs, their runs, a panel each and a table.

Figure 2 shows the displacement u and Figure 3 the velocity u' of the same
runs: panel (a) fixes c and varies k, panel (b) fixes k and varies c. The
figure notebooks differ only in which of the two they draw, so everything
they do is here, once, with the quantity as an argument.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import paper
from .forcing import DEFAULT_HARMONICS, SquareWave
from .model import Suspension
from .plotting import family_plot
from .results import Response
from .simulate import simulate, time_grid

#: quantity -> (axis label, the symbol in the table's header)
QUANTITIES = {
    "u": ("Displacement u (mm)", "|u|"),
    "v": ("Velocity u' (mm/s)", "|v|"),
}


@dataclass(frozen=True, eq=False)
class FigureRuns:
    """The two panels' runs on one time grid.

    Attributes
    ----------
    t : ndarray, shape (nt,)
    force : SquareWave
    a, b : Response
        Panel (a), c fixed and k varied, and panel (b), k fixed and c varied;
        each of shape (number of designs,) + (nt,).
    """

    t: np.ndarray
    force: SquareWave
    a: Response
    b: Response


def figure_runs(m, c_fixed, k_values, k_fixed, c_values, method="rk4", harmonics=DEFAULT_HARMONICS, h=paper.STEP,
                t_end=paper.T_END, u0=paper.U0, v0=paper.V0) -> FigureRuns:
    """Run both panels of Figures 2 and 3 (the arguments are the figure notebooks' parameters).

    `method` ``"exact"`` drives the packs with the exact square wave, every
    other method with the series of `harmonics` odd terms. Every argument is
    checked by `Suspension`, `SquareWave`, `time_grid` and `simulate`.
    """
    force = SquareWave() if method == "exact" else SquareWave(harmonics=harmonics)
    t = time_grid(t_end, h)
    panels = (Suspension(m, c_fixed, np.asarray(k_values, float)), Suspension(m, np.asarray(c_values, float), k_fixed))
    a, b = (simulate(s, t, force, u0, v0, method=method) for s in panels)
    return FigureRuns(t, force, a, b)


def panel(run: Response, quantity: str, letter: str):
    """One panel: a curve of `quantity` ("u" or "v") per design, labelled by the field that varies.

    Returns
    -------
    fig : matplotlib.figure.Figure
    data : dict
        The plotted columns for `backpack.plotting.save_figure`.
    """
    s = run.suspension
    varied, fixed = ("k", "c") if np.ndim(s.k) else ("c", "k")
    curves = {f"{varied} = {x:g}": y for x, y in zip(getattr(s, varied), getattr(run, quantity))}
    return family_plot(run.t, curves, QUANTITIES[quantity][0], letter,
                       legend_title=f"{fixed} = {getattr(s, fixed):g}")


def design_table(runs: FigureRuns, quantity: str) -> str:
    """For each design: the peak of `quantity`, its amplitude over the last forcing period, the free period, the settling time.

    Numbers to three significant digits; one line per design, panel (a)'s first.
    """
    t = runs.t
    last_period = t >= t[-1] - runs.force.period
    lines = [f"{'design':>16s} {'peak ' + QUANTITIES[quantity][1]:>10s} {'late amplitude':>15s} "
             f"{'free period (s)':>16s} {'settling (s)':>13s}"]
    for run in (runs.a, runs.b):
        pack = run.suspension.broadcast()
        for i in range(pack.size):
            d = pack[i]
            y = getattr(run, quantity)[i]
            lines.append(f"{f'c = {d.c:g}, k = {d.k:g}':>16s} {np.abs(y).max():10.3g} "
                         f"{np.abs(y[last_period]).max():15.3g} {d.damped_period:16.3g} {d.settling_time():13.3g}")
    return "\n".join(lines)
