"""Which suspension to build: the robust (k, c) for a load, a range of speeds, a travel and the body's ranges.

A designer gives the load m, the walking speeds the pack must serve and the
travel its frame leaves the suspension. `design` searches a grid of stiffness
k and damping c for the design that minimises an objective (`OBJECTIVES`),
each a ratio to the same load carried rigidly:

* ``"metabolic"``: the metabolic proxy of the legs' work
  (`backpack.analysis.energetics`: the legs' combined positive and negative
  vertical work on the body at the muscle efficiencies);
* ``"ground_force"``: the peak vertical ground force, the weights included.

The model is the walker and the pack, linear (`backpack.core.walker.Walker`),
in its steady cycle (`backpack.analysis.energetics.steady_walk`, the periodic
response of the batched core): the body a walking human's published
single-degree-of-freedom model at its published values and at the corners of
their ranges (`backpack.analysis.walking.body_points`), the gait the measured
lower-back recording's mean stride (`backpack.analysis.energetics.stride_cycle`) taken to each speed's
step frequency by the cadence law (`backpack.inputs.gait.step_frequency`,
the excursion kept, as in `backpack.analysis.ledger`) and calibrated as the
legs' force for each body (`backpack.analysis.walking.calibrate`).

**The robust design** is the design of the grid whose worst value of the
objective over every speed and every body is the least, among the designs
whose suspension stays in tension (so that the linear model holds: least
tension > 0) and whose stroke stays within the travel at every speed and for
every body (`backpack.analysis.validity.validity`). **The speed-adapted
optimum** at one speed is the same search over the bodies at that speed
alone: what a suspension adjusted to each speed can reach, and the gain of
adjusting is the difference of the two at each speed. A constraint *binds*
when dropping it moves the robust design; the *margins* are the least tension
and the travel left at the robust design, over every speed and body. The
objective's *flatness* is the range of k and of c over which the worst value
stays within `FLAT_WITHIN` (relative) of the optimum's.

The command ``python -m backpack.analysis.design --load 5 --speeds 4.5 5.5 6.5
--travel 0.05`` prints the answer (`Design.report`) and, with ``--figure``,
draws the robust-design map (`plot_design`).

References
----------
.. [1] Yang, Z., Huang, L., Zeng, Z., Wang, R., Hu, R. & Xie, L. (2022).
   Evaluation of the load reduction performance via a suspended backpack with
   adjustable stiffness. J. Biomech. Eng. 144(5), 051001.
   doi:10.1115/1.4053005 (abstract: "The stiffness of the suspended backpack
   with a 5-kg load was designed to be 690 N/m for a speed of 4.5 km/h, and it
   was adjusted to 870 and 1050 N/m at speeds of 5.5 and 6.5 km/h").
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass

import numpy as np

from .. import _validation as check
from ..core.model import Suspension
from ..core.units import G
from ..core.walker import Walker
from ..inputs.gait import step_frequency
from .energetics import StrideCycle, stride_gait, steady_walk, stride_cycle
from .validity import validity
from .walking import body_grid

__all__ = ["FLAT_WITHIN", "OBJECTIVES", "UPSAMPLE", "YANG_SCHEDULE", "Design", "design", "main", "plot_design"]

#: objective name -> what it is (each over the same load carried rigidly)
OBJECTIVES = {"metabolic": "metabolic proxy of the legs' work / rigid pack's",
              "ground_force": "peak vertical ground force / rigid pack's"}

#: the worst value within this fraction of the optimum's counts as as good (the objective's flatness)
FLAT_WITHIN = 0.01

#: Yang et al. (2022)'s adjustable stiffness for a 5 kg load: speed (km/h) -> k (N/m) (abstract)
YANG_SCHEDULE = {4.5: 690.0, 5.5: 870.0, 6.5: 1050.0}
YANG_LOAD = 5.0

#: points a drive sample where the steady cycle is evaluated (its peaks, the positive part of the power)
UPSAMPLE = 16


def _argmin(values, allowed):
    """The flat index of the least of `values` where `allowed`, or None."""
    if not np.any(allowed):
        return None
    return int(np.argmin(np.where(allowed, values, np.inf)))


@dataclass(frozen=True, eq=False)
class Design:
    """The design search over a (c, k) grid, speeds and bodies, and its answer.

    Attributes
    ----------
    load, travel : float
        kg, m.
    speeds : ndarray, shape (ns,)
        km/h.
    objective : str
        One of `OBJECTIVES`.
    k, c : ndarray, shapes (nk,), (nc,)
        The grid's stiffnesses (N/m) and dampings (N s/m).
    value, min_tension, stroke : ndarray, shape (ns, nb, nc, nk)
        The objective's ratio to the rigid pack, the least tension (N) and the peak stroke (m) at each
        speed, body and design.
    bodies : tuple of str
        The bodies' names (`backpack.analysis.walking.BODY_POINTS`).
    """

    load: float
    travel: float
    speeds: np.ndarray
    objective: str
    k: np.ndarray
    c: np.ndarray
    value: np.ndarray
    min_tension: np.ndarray
    stroke: np.ndarray
    bodies: tuple

    # -- the constraints ---------------------------------------------------------------------
    @property
    def in_tension(self) -> np.ndarray:
        """(ns, nb, nc, nk): the suspension in tension."""
        return np.asarray(validity(tension_min=self.min_tension, stroke_peak=self.stroke, travel=self.travel).in_tension)

    @property
    def within_travel(self) -> np.ndarray:
        """(ns, nb, nc, nk): the stroke within the travel."""
        return np.asarray(validity(tension_min=self.min_tension, stroke_peak=self.stroke,
                                   travel=self.travel).within_travel)

    @property
    def worst(self) -> np.ndarray:
        """(nc, nk): the objective's worst value over every speed and body."""
        return self.value.max(axis=(0, 1))

    @property
    def feasible(self) -> np.ndarray:
        """(nc, nk): in tension and within travel at every speed and body."""
        return (self.in_tension & self.within_travel).all(axis=(0, 1))

    def _index(self, flat):
        return None if flat is None else np.unravel_index(flat, self.worst.shape)

    @property
    def robust(self):
        """(i_c, i_k) of the robust design, or None where no design of the grid meets the constraints."""
        return self._index(_argmin(self.worst, self.feasible))

    def optimum_at(self, i: int):
        """(i_c, i_k) of the speed-adapted optimum at speed index `i` (None where none is feasible)."""
        ok = (self.in_tension[i] & self.within_travel[i]).all(axis=0)
        return self._index(_argmin(self.value[i].max(axis=0), ok))

    def worst_at(self, i: int) -> np.ndarray:
        """(nc, nk): the objective's worst value over the bodies at speed index `i`."""
        return self.value[i].max(axis=0)

    @property
    def binding(self) -> tuple:
        """The constraints whose removal moves the robust design: of "tension", "travel"."""
        best = _argmin(self.worst, self.feasible)
        out = []
        for name, kept in (("tension", self.within_travel), ("travel", self.in_tension)):
            if _argmin(self.worst, kept.all(axis=(0, 1))) != best:
                out.append(name)
        return tuple(out)

    def margins(self, index=None) -> dict:
        """At a design (default the robust one): the least tension (N, and its share of m g) and the travel left (m)."""
        i_c, i_k = self.robust if index is None else index
        tension = self.min_tension[..., i_c, i_k]
        stroke = self.stroke[..., i_c, i_k]
        return {"least_tension": float(tension.min()), "tension_share": float(tension.min() / (self.load * G)),
                "travel_left": float(self.travel - stroke.max()),
                "tension_at": np.unravel_index(int(np.argmin(tension)), tension.shape),
                "stroke_at": np.unravel_index(int(np.argmax(stroke)), stroke.shape)}

    def flat_range(self, index=None, within: float = FLAT_WITHIN) -> dict:
        """The feasible designs whose worst value is within `within` (relative) of the design's: k's and c's range."""
        i_c, i_k = self.robust if index is None else index
        best = self.worst[i_c, i_k]
        near = self.feasible & (self.worst <= best + within * abs(best))
        cs, ks = np.nonzero(near)
        return {"k": (float(self.k[ks.min()]), float(self.k[ks.max()])),
                "c": (float(self.c[cs.min()]), float(self.c[cs.max()])), "count": int(near.sum())}

    def at_edge(self, index) -> list:
        """The grid's edges a design lies on ("k low", "c high", ...): the optimum may lie beyond."""
        i_c, i_k = index
        return ([f"k {'low' if i_k == 0 else 'high'}"] if i_k in (0, self.k.size - 1) else []) + \
               ([f"c {'low' if i_c == 0 else 'high'}"] if i_c in (0, self.c.size - 1) else [])

    def yang_comparison(self) -> list:
        """Per speed of `YANG_SCHEDULE` among the speeds: (speed, Yang's k, the model's k, best value at Yang's k).

        The value at Yang's k is the least worst-over-bodies value over the damping at the grid's nearest
        stiffness, among the dampings feasible there (NaN where none is).
        """
        out = []
        for i, v in enumerate(self.speeds):
            k_yang = next((k for s, k in YANG_SCHEDULE.items() if abs(s - v) < 1e-9), None)
            best = self.optimum_at(i)
            if k_yang is None or best is None:
                continue
            j = int(np.argmin(np.abs(np.log(self.k / k_yang))))
            ok = (self.in_tension[i] & self.within_travel[i]).all(axis=0)[:, j]
            at = self.worst_at(i)[:, j]
            out.append((float(v), k_yang, float(self.k[best[1]]), float(at[ok].min()) if ok.any() else np.nan))
        return out

    def gain(self) -> np.ndarray:
        """(ns,): the worst value at the robust design minus the speed-adapted optimum's, per speed."""
        robust = self.robust
        out = []
        for i in range(self.speeds.size):
            best = self.optimum_at(i)
            out.append(np.nan if robust is None or best is None else
                       float(self.worst_at(i)[robust] - self.worst_at(i)[best]))
        return np.array(out)

    def report(self) -> str:
        """The answer, in lines of at most 100 characters."""
        lines = [f"Load {self.load:g} kg, speeds {', '.join(f'{v:g}' for v in self.speeds)} km/h, travel "
                 f"{self.travel:g} m; {len(self.bodies)} bodies (published values and range corners)",
                 f"Objective: worst over speeds and bodies of the {OBJECTIVES[self.objective]}",
                 f"Grid: k {self.k[0]:g}-{self.k[-1]:g} N/m ({self.k.size}), c {self.c[0]:g}-{self.c[-1]:g} N s/m "
                 f"({self.c.size}); {int(self.feasible.sum())} of {self.feasible.size} designs meet the constraints"]
        robust = self.robust
        if robust is None:
            lines.append("No design of the grid stays in tension and within the travel at every speed and body.")
            return "\n".join(lines)
        i_c, i_k = robust
        edge = self.at_edge(robust)
        lines.append(f"Robust design: k = {self.k[i_k]:.3g} N/m, c = {self.c[i_c]:.3g} N s/m; worst value "
                     f"{self.worst[robust]:.4f}" + (f" (at the grid's edge: {', '.join(edge)})" if edge else ""))
        m = self.margins()
        s_t, b_t = m["tension_at"]
        s_s, b_s = m["stroke_at"]
        binding = self.binding
        lines.append(f"Binding constraint: {' and '.join(binding) if binding else 'none (an interior optimum)'}")
        lines.append(f"Margins: least tension {m['least_tension']:.3g} N ({100 * m['tension_share']:.0f} % of m g) "
                     f"at {self.speeds[s_t]:g} km/h, body ({self.bodies[b_t]})")
        lines.append(f"         travel left {1000 * m['travel_left']:.3g} mm at {self.speeds[s_s]:g} km/h, "
                     f"body ({self.bodies[b_s]})")
        flat = self.flat_range()
        lines.append(f"Flatness: within {100 * FLAT_WITHIN:g} % of the optimum for k {flat['k'][0]:.3g}-"
                     f"{flat['k'][1]:.3g} N/m, c {flat['c'][0]:.3g}-{flat['c'][1]:.3g} N s/m "
                     f"({flat['count']} designs)")
        lines.append("Per speed: speed-adapted optimum; robust design's value there; gain of adjusting")
        gains = self.gain()
        for i, v in enumerate(self.speeds):
            best = self.optimum_at(i)
            if best is None:
                lines.append(f"  {v:g} km/h: no design meets the constraints")
                continue
            lines.append(f"  {v:g} km/h: k = {self.k[best[1]]:.3g} N/m, c = {self.c[best[0]]:.3g} N s/m, value "
                         f"{self.worst_at(i)[best]:.4f}; robust {self.worst_at(i)[robust]:.4f}; gain {gains[i]:.4f}")
        yang = self.yang_comparison()
        if yang:
            lines.append(f"Yang et al. 2022 (adjustable, {YANG_LOAD:g} kg"
                         f"{'' if self.load == YANG_LOAD else f'; this load {self.load:g} kg'}): "
                         "their k; the model's optimum; best value at their k")
            for v, k_yang, k_model, at in yang:
                lines.append(f"  {v:g} km/h: {k_yang:g} N/m; model {k_model:.3g} N/m; at theirs {at:.4f}")
        return "\n".join(lines)


def design(load, speeds, travel, cycle: StrideCycle | None = None, bodies: Suspension | None = None,
           k_range=(100.0, 20000.0), c_range=(1.0, 2000.0), n_k: int = 100, n_c: int = 100,
           objective: str = "metabolic") -> Design:
    """The design search (see the module notes): every (c, k) of a log grid at every speed and body.

    Parameters
    ----------
    load : float
        The pack's mass m, kg.
    speeds : array_like
        Walking speeds, km/h.
    travel : float
        The largest |z| the suspension may reach, m.
    cycle : StrideCycle, optional
        The gait's mean stride (default: the measured recording's longest bout, `stride_cycle`).
    bodies : Suspension, optional
        A 1-D grid of bodies (default `backpack.analysis.walking.body_points`).
    k_range, c_range : (float, float)
        The grid's stiffness (N/m) and damping (N s/m) range, log-spaced.
    n_k, n_c : int
        Points along each.
    objective : str
        One of `OBJECTIVES`.
    """
    load = float(check.positive("load", check.single("load", load)))
    travel = float(check.positive("travel", check.single("travel", travel)))
    speeds = check.positive("speeds", speeds).ravel()
    if not speeds.size:
        raise ValueError("`speeds` must list at least one speed, km/h")
    check.choice("objective", objective, tuple(OBJECTIVES))
    grids = []
    for name, (lo, hi), n_name, n in (("k_range", k_range, "n_k", n_k), ("c_range", c_range, "n_c", n_c)):
        lo, hi = (float(check.positive(name, check.single(name, x))) for x in (lo, hi))
        if not lo < hi:
            raise ValueError(f"`{name}` must be (low, high) with low < high, got {(lo, hi)!r}")
        grids.append(np.geomspace(lo, hi, check.positive_int(n_name, n)))
    k, c = grids
    if cycle is None:
        from ..inputs.datasets import walking_bouts
        bout = walking_bouts()[0]
        cycle = stride_cycle(bout.t, bout.acceleration, bout.steps.times)
    if not isinstance(cycle, StrideCycle):
        raise TypeError(f"`cycle` must be a StrideCycle, got {type(cycle).__name__}")
    bodies, names = body_grid(bodies)
    fs = np.asarray(step_frequency(speeds / 3.6), float).ravel()
    shape = (speeds.size, bodies.shape[0], c.size, k.size)
    value, min_tension, stroke = (np.empty(shape) for _ in range(3))
    M, c_leg, k_leg = bodies.parameters()
    for i, f in enumerate(fs):
        t, a = cycle.at(f)
        for b in range(bodies.shape[0]):
            w = stride_gait(Suspension(M[b], c_leg[b], k_leg[b]), t, a)
            r = steady_walk(Walker(M[b], c_leg[b], k_leg[b], load, c[:, None], k), t, w, f, UPSAMPLE)
            value[i, b] = r.cost_ratio if objective == "metabolic" else r.ground_force_ratio
            min_tension[i, b], stroke[i, b] = r.min_tension, r.stroke
    return Design(load, travel, speeds, objective, k, c, value, min_tension, stroke, names)


def plot_design(result: Design, path=None):
    """The robust-design map: the worst value over (k, c), the constraints' edges, the optima; saved to `path`."""
    import matplotlib
    if path is not None:
        matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    worst = np.where(result.feasible, result.worst, np.nan)
    mesh = ax.pcolormesh(result.k, result.c, worst, shading="nearest", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label=f"Worst {OBJECTIVES[result.objective]}")
    for field, style, label in ((result.in_tension, "-", "tension"), (result.within_travel, "--", "travel")):
        edge = field.all(axis=(0, 1)).astype(float)
        if 0 < edge.sum() < edge.size:
            ax.contour(result.k, result.c, edge, levels=[0.5], colors="k", linestyles=style, linewidths=1)
            ax.plot([], [], "k" + style, lw=1, label=f"edge: {label}")
    for i, v in enumerate(result.speeds):
        best = result.optimum_at(i)
        if best is not None:
            ax.plot(result.k[best[1]], result.c[best[0]], "o", mfc="none", mec="w", ms=6)
            ax.annotate(f"{v:g}", (result.k[best[1]], result.c[best[0]]), color="w", fontsize=7,
                        xytext=(4, 4), textcoords="offset points")
    for v, k_yang in YANG_SCHEDULE.items():
        if np.any(np.abs(result.speeds - v) < 1e-9):
            ax.axvline(k_yang, color="0.85", lw=0.8, ls=":")
    if result.robust is not None:
        i_c, i_k = result.robust
        ax.plot(result.k[i_k], result.c[i_c], "*", color="r", ms=11, label="robust design")
    ax.set(xscale="log", yscale="log", xlabel="Stiffness k (N/m)", ylabel="Damping c (N s/m)")
    ax.legend(fontsize=7, loc="lower right")
    if path is not None:
        fig.savefig(path, dpi=150, bbox_inches="tight")
        plt.close(fig)
    return fig


def _parser():
    p = argparse.ArgumentParser(prog="python -m backpack.analysis.design",
                                description="The robust suspension design for a load, speeds and a travel.")
    p.add_argument("--load", type=float, required=True, help="the pack's mass, kg")
    p.add_argument("--speeds", type=float, nargs="+", required=True, help="walking speeds, km/h")
    p.add_argument("--travel", type=float, default=0.05, help="the suspension's travel, m (default 0.05)")
    p.add_argument("--objective", choices=tuple(OBJECTIVES), default="metabolic", help="what to minimise")
    p.add_argument("--k-range", type=float, nargs=2, default=(100.0, 20000.0), metavar=("LOW", "HIGH"),
                   help="stiffness range, N/m (log grid)")
    p.add_argument("--c-range", type=float, nargs=2, default=(1.0, 2000.0), metavar=("LOW", "HIGH"),
                   help="damping range, N s/m (log grid)")
    p.add_argument("--n-k", type=int, default=100, help="stiffnesses on the grid")
    p.add_argument("--n-c", type=int, default=100, help="dampings on the grid")
    p.add_argument("--figure", default=None, help="write the robust-design map to this file (PNG, PDF)")
    return p


def main(argv=None) -> int:
    """The command: parse the options, search, print the report (and write the figure)."""
    parser = _parser()
    args = parser.parse_args(argv)
    options = {"--load": ("load", args.load), "--speeds": ("speeds", args.speeds), "--travel": ("travel", args.travel),
               "--k-range": ("k_range", args.k_range), "--c-range": ("c_range", args.c_range),
               "--n-k": ("n_k", args.n_k), "--n-c": ("n_c", args.n_c)}
    for option, (_, value) in options.items():
        try:
            if option in ("--n-k", "--n-c"):
                check.positive_int(option, value)
            else:
                check.positive(option, value)
        except (TypeError, ValueError) as exc:
            parser.error(str(exc))
    for option in ("--k-range", "--c-range"):
        low, high = options[option][1]
        if not low < high:
            parser.error(f"`{option}` must be LOW HIGH with LOW < HIGH, got {low:g} {high:g}")
    result = design(args.load, args.speeds, args.travel, k_range=args.k_range, c_range=args.c_range,
                    n_k=args.n_k, n_c=args.n_c, objective=args.objective)
    print(result.report())
    if args.figure:
        plot_design(result, args.figure)
        print(f"Figure: {args.figure}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
