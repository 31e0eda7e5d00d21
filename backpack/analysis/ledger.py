"""A ledger of published results on suspended loads, and each model's verdict on every row.

The ledger (`backpack/analysis/data/published_results.csv`, read by `read_ledger`)
holds one row per published finding (one sentence of a source): where it is
printed, the study's conditions (the load, the speeds, the stiffness where
printed), the quantities the finding is about, its claim for each and, where
the source prints one, its size at each condition. Rows whose numbers could
not be checked are listed with status ``unverified``; rows about a quantity no
model has (metabolic cost) are listed; neither is scored.

`score_ledger` poses each scored row to four models (`MODELS`):

* ``one-mass linear``: the pack on the measured lower back (the trunk's
  motion as recorded, unaffected by the pack);
* ``one-mass slack``: the same with a suspension that cannot push
  (`backpack.core.model.SlackSuspension`);
* ``two-mass linear`` and ``two-mass slack``: the walker and the pack
  (`backpack.core.walker.Walker`, driven by the body's acceleration when it
  walks without the pack, ``drive="walk"``), the body a walking human's
  published single-degree-of-freedom model and its centre of mass the
  sensor's content in `backpack.analysis.walking.com_band`.

Each is compared with a rigid pack (the load fixed to where it hangs: the
trunk's own motion for the one-mass model; one body of mass M + m under the
same gait force for the two-mass model), as the sources compare a suspended
pack with an ordinary one. The recording is taken to a row's speed by the
compendium's cadence law (`backpack.inputs.gait.step_frequency`): its time
axis is scaled so that its step frequency is the law's, with the vertical
excursion kept (the acceleration scales with the square of the time factor).
The linear models' responses are the periodic solutions of the record taken
as one period (`backpack.core.system.periodic_response`); the slack models
are stepped by RK4 from the linear periodic state, `substeps` steps a sample.

**The rule.** A row is scored over every combination of the parameters its
source does not print: the body over its published values and the corners
of their ranges (`backpack.analysis.walking.body_points`), the suspension's
damping ratio over `zetas` and, where no stiffness is printed, its
stiffness over `k_grid`. At one combination the row *holds* when, at every
one of its conditions and for every one of its quantities, the model's
value meets the claim's band (`PASS_BANDS`) and the model is valid there
(`backpack.analysis.validity.validity`: the suspension in tension, for a linear
model, and the stroke within `travel`, for every model). A combination where the
model is not valid counts as one where the row does not hold. The verdict:
``pass`` where it holds at every combination, ``fail`` where at none,
``depends`` otherwise, with the part of each parameter's range where it holds.
Rows of one `group` (one study's findings about one pack) are also scored
together: they hold together only where one combination reproduces them all.

**The bands.** ``lower`` / ``higher``: the ratio suspended / rigid below /
above 1; with a printed size s (the relative change), the model's change
must have the sign of s and lie within a factor `SIZE_FACTOR` of it.
``about_one``: within a factor `ABOUT_ONE` either way ("approximately
equal"); ``opposite_phase``: within `OPPOSITE_PHASE` degrees of 180.

**The metabolic rows** (quantity ``metabolic_cost``) are no output of the
time-domain runs above, and `score_ledger` lists them unscored. `score_metabolic`
scores them on the legs' work proxy (`backpack.analysis.energetics`) over the
same combinations (bodies, damping ratios, stiffnesses where none is printed),
in the steady cycle of the recording's mean stride at each speed: the ratio of
the proxy with the suspended pack to the rigid pack's, against
`METABOLIC_BANDS`. The proxy is the cost of the legs' vertical work only, a
part of the whole metabolic cost that a source's percentage is of: where the
rest of the cost does not change, the whole cost's relative change is the
proxy's diluted, so a printed saving s is met by a proxy that saves at least s
(a one-sided band). The slack models' proxy is computed where the suspension
stays in tension, where they are the linear models; a combination where it
goes slack counts as one where the row does not hold. Rows of one study about
one pack (`METABOLIC_GROUPS`) are also scored together: Foissac et al.'s
slow-speed benefit and fast-speed cost must come from one design, the sign
flip with speed.
"""
from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .. import _validation as check
from ..core.model import SlackSuspension, Suspension
from ..core.simulate import run, simulate_walker
from ..core.system import periodic_response, periodic_state
from ..core.units import G
from ..core.walker import Walker
from ..inputs.gait import step_frequency
from .energetics import StrideCycle, steady_on_trunk, steady_walk, stride_gait
from .validity import validity
from .walking import body_grid, com_band, slack_summary

__all__ = ["ABOUT_ONE", "LEDGER", "METABOLIC_BANDS", "METABOLIC_GROUPS", "MODELS", "OPPOSITE_PHASE", "PASS_BANDS",
           "QUANTITIES", "SIZE_FACTOR", "Condition", "LedgerRow", "LedgerScores", "Record", "Score", "metabolic_passes",
           "passes", "phase_response", "read_ledger", "run_condition", "score_ledger", "score_metabolic", "verdict"]

LEDGER = Path(__file__).resolve().parent / "data" / "published_results.csv"

MODELS = ("one-mass linear", "one-mass slack", "two-mass linear", "two-mass slack")

#: quantity -> what it is, for a suspended pack against its rigid reference
QUANTITIES = {
    "pack_peak_acceleration": "peak |x''| of the load, and so of m |x''|, its accelerative (dynamic) force on the carrier",
    "trunk_peak_acceleration": "peak |y''| of the carrier (the body at the centre of mass)",
    "peak_ground_force": "peak vertical ground force, the weights included",
    "amplitude_ratio": "load's over carrier's vertical amplitude at the step frequency",
    "phase": "phase of the load's vertical motion against the carrier's at the step frequency, degrees",
}

#: "approximately equal" read as within this factor either way
ABOUT_ONE = 1.5
#: "opposite in phase" read as within this many degrees of 180
OPPOSITE_PHASE = 30.0
#: a printed size s of a change is met by a model's change of the same sign within a factor SIZE_FACTOR of s:
#: one subject's recording and a model of it against a group's mean
SIZE_FACTOR = 2.0

PASS_BANDS = {
    "lower": ("ratio < 1; with a printed change s < 0: s * SIZE_FACTOR <= ratio - 1 <= s / SIZE_FACTOR",
              "the direction of a significant difference; where a size is printed, that size within a factor "
              f"{SIZE_FACTOR:g}"),
    "higher": ("ratio > 1; with a printed change s > 0: s / SIZE_FACTOR <= ratio - 1 <= s * SIZE_FACTOR",
               "as for lower"),
    "about_one": (f"1/{ABOUT_ONE:g} <= ratio <= {ABOUT_ONE:g}", "'approximately equal' read as within "
                  f"{100 * (ABOUT_ONE - 1):.0f} % either way"),
    "opposite_phase": (f"|phase| >= {180 - OPPOSITE_PHASE:g} deg", "'opposite in phase' read as within "
                       f"{OPPOSITE_PHASE:g} degrees of 180"),
}

#: claim -> the band of the metabolic proxy's ratio (suspended / rigid), and why
METABOLIC_BANDS = {
    "lower": ("ratio < 1; with a printed change s < 0: ratio - 1 <= s",
              "the proxy is a part of the whole cost, whose relative change is the proxy's diluted: a proxy that saves "
              "less than s cannot explain a saving s"),
    "higher": ("ratio > 1; with a printed change s > 0: ratio - 1 >= s", "as for lower"),
}

#: metabolic findings of one study about one pack, scored together: one combination must give them all
METABOLIC_GROUPS = {"foissac-2009-metabolic": ("foissac-2009-metabolic-slow", "foissac-2009-metabolic-fast")}

_COLUMNS = ("id", "source", "doi", "location", "finding", "load", "load_unit", "conditions", "step_to_natural",
            "quantities", "claims", "sizes", "reference", "status", "group", "note")


@dataclass(frozen=True)
class LedgerRow:
    """One published finding; numbers are None where the source does not print them.

    ``conditions`` is a tuple of (speed km/h, stiffness N/m or None), the study's conditions;
    ``quantities`` and ``claims`` pair up; ``sizes`` holds one printed relative change (or None) per
    condition.
    """

    id: str
    source: str
    doi: str
    location: str
    finding: str
    load: float | None
    load_unit: str
    conditions: tuple
    step_to_natural: float | None
    quantities: tuple
    claims: tuple
    sizes: tuple
    reference: str
    status: str
    group: str
    note: str

    @property
    def why_not_scored(self) -> str:
        """Why the row is not scored, or "" for a row the models can be scored on."""
        if self.status != "verified":
            return "unverified"
        if any(q not in QUANTITIES for q in self.quantities):
            return "not a model output"
        if self.step_to_natural is None and (not self.conditions or self.load is None):
            return "condition not quantified in the verified text"
        return ""

    def load_kg(self, body_mass):
        """The load, kg: as printed, or its fraction of `body_mass`."""
        return self.load * np.asarray(body_mass, float) if self.load_unit == "body_mass_fraction" else self.load


def _split(text):
    return tuple(x.strip() for x in text.split(";")) if text.strip() else ()


def _number(path, number, name, text):
    try:
        return float(text)
    except ValueError:
        raise ValueError(f"{path}, line {number}, column {name!r}: {text!r} is not a number") from None


def read_ledger(path=None) -> tuple:
    """The ledger's rows (`LedgerRow`); a malformed file raises `ValueError` naming the line and column."""
    path = Path(LEDGER if path is None else path)
    with open(path, newline="") as fh:
        lines = [(i + 1, row) for i, row in enumerate(csv.reader(fh)) if row and not row[0].startswith("#")]
    (_, header), body = lines[0], lines[1:]
    if tuple(header) != _COLUMNS:
        raise ValueError(f"{path}: the header must be {','.join(_COLUMNS)}, got {','.join(header)}")
    rows = []
    for number, cells in body:
        if len(cells) != len(_COLUMNS):
            raise ValueError(f"{path}, line {number}: {len(cells)} cells, expected {len(_COLUMNS)}")
        v = dict(zip(_COLUMNS, cells))
        for name in ("load", "step_to_natural"):
            v[name] = _number(path, number, name, v[name]) if v[name].strip() else None
        conditions = []
        for item in _split(v["conditions"]):
            speed, _, k = item.partition("@")
            conditions.append((_number(path, number, "conditions", speed),
                               _number(path, number, "conditions", k) if k else None))
        v["conditions"] = tuple(conditions)
        v["sizes"] = tuple(_number(path, number, "sizes", s) / 100.0 if s else None for s in _split(v["sizes"]))
        v["quantities"], v["claims"] = _split(v["quantities"]), _split(v["claims"])
        if v["status"] not in ("verified", "unverified"):
            raise ValueError(f"{path}, line {number}: status must be 'verified' or 'unverified', got {v['status']!r}")
        if v["status"] == "verified":
            if len(v["claims"]) != len(v["quantities"]) or any(c not in PASS_BANDS for c in v["claims"]):
                raise ValueError(f"{path}, line {number}: one claim of {sorted(PASS_BANDS)} per quantity, got "
                                 f"{v['claims']!r} for {v['quantities']!r}")
            if v["sizes"] and len(v["sizes"]) != max(len(v["conditions"]), 1):
                raise ValueError(f"{path}, line {number}: one size (or none) per condition, got {len(v['sizes'])} "
                                 f"sizes for {len(v['conditions'])} conditions")
        rows.append(LedgerRow(**v))
    return tuple(rows)


# -- the models under one condition -----------------------------------------------------------

@dataclass(frozen=True)
class Record:
    """The measured lower-back acceleration that drives every model, and its step frequency.

    Attributes
    ----------
    t, acceleration : ndarray
        Evenly spaced times (s) and vertical acceleration (m/s^2), one per time.
    step_frequency : float
        Hz.
    """

    t: np.ndarray
    acceleration: np.ndarray
    step_frequency: float

    def __post_init__(self):
        t, a = check.record(self.t, "acceleration", self.acceleration, evenly_spaced=True)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "acceleration", a)
        object.__setattr__(self, "step_frequency", float(check.positive("step_frequency", self.step_frequency)))

    def at_step_frequency(self, frequency: float) -> tuple:
        """(t, a): the record with its time axis scaled to the step frequency `frequency`, excursion kept."""
        s = float(check.positive("frequency", frequency)) / self.step_frequency
        return (self.t - self.t[0]) / s, self.acceleration * s * s


@dataclass(frozen=True)
class Condition:
    """What the models give under one condition, over a grid of designs (arrays of the grid's shape).

    ``ratio[model][quantity]`` is suspended / rigid; ``valid[model]`` where the model holds (in tension
    for the linear models, and the stroke within travel); ``in_tension[model]``, ``stroke[model]`` (peak
    |z|, m), ``min_tension[model]`` (N) and ``slack[model]`` (`backpack.analysis.walking.SlackSummary`)
    what it rests on; ``runs`` the time series when asked for (``keep_runs``).
    """

    ratio: dict
    valid: dict
    in_tension: dict
    stroke: dict
    min_tension: dict
    slack: dict
    runs: dict = field(default_factory=dict)


class _OnGrid:
    """A band-limited input known on an even grid, read where RK4 reads it (its steps and half steps)."""

    def __init__(self, t0, dt, values):
        self.t0, self.dt, self.values = t0, dt, values

    def __call__(self, t):
        i = np.rint((np.asarray(t, float) - self.t0) / self.dt).astype(int)
        return self.values[np.clip(i, 0, self.values.size - 1)]


def _band_limited(t, a, band, upsample):
    """The record's trigonometric interpolant at `upsample` points a sample, its DFT kept within `band` (Hz)."""
    fs = (t.size - 1) / (t[-1] - t[0])
    f = np.fft.rfftfreq(t.size, 1.0 / fs)
    A = np.fft.rfft(a)
    A[(f < band[0]) | (f > band[1])] = 0.0
    if t.size % 2 == 0:
        A[-1] = 0.0
    return np.fft.irfft(A, t.size * upsample) * upsample, np.fft.irfft(A, t.size)


def _slack_where_needed(linear: dict, taut, run_cord) -> dict:
    """The slack model's series: the linear model's where the suspension stays `taut`, `run_cord`'s elsewhere.

    `taut` (the grid's shape) says where the linear model never reaches the slack law's limit;
    `run_cord(index)` steps the slack model for the designs at the flat `index` of the grid.
    """
    tension = linear["tension"]
    out = {name: np.array(np.broadcast_to(x, tension.shape)) for name, x in linear.items()}
    slack = np.flatnonzero(~np.broadcast_to(taut, tension.shape[:-1]).ravel())
    if slack.size:
        stepped = run_cord(slack)
        for name, x in out.items():
            x.reshape(-1, x.shape[-1])[slack] = stepped[name]
    return out


def _peak(x, keep):
    return np.abs(x[..., keep]).max(axis=-1)


def run_condition(body: Suspension, t, acceleration, step_frequency, m, c, k, settle: float = 5.0,
                  substeps: int = 8, travel: float = 0.05, keep_runs: bool = False,
                  slack_law: str = "force") -> Condition:
    """Every model, with a suspension (m, c, k) and rigidly, under the recorded trunk motion `acceleration`.

    Parameters
    ----------
    body : Suspension
        The walker's body, Suspension(M, c_leg, k_leg); a grid broadcasts with the designs.
    t, acceleration : array_like, shape (n,)
        The lower-back record, evenly spaced (s, m/s^2).
    step_frequency : float
        Its step frequency, Hz (it sets the centre of mass's band, `com_band`).
    m, c, k : float or array_like
        The load and its suspension (kg, N s/m, N/m); they broadcast with each other and `body`.
    settle : float
        Left out at both ends of the record, s: the record taken as one period does not join at its ends.
    substeps : int
        Points a sample of the results (the slack models' RK4 steps).
    travel : float
        The largest |z| a valid design may reach, m.
    keep_runs : bool
        Keep the time series (`Condition.runs`).
    slack_law : {"force", "geometric"}
        The slack models' law (`backpack.core.model.SlackSuspension`).
    """
    t, a = check.record(t, "acceleration", acceleration, evenly_spaced=True)
    check.choice("slack_law", slack_law, ("force", "geometric"))
    if not isinstance(body, Suspension):
        raise TypeError(f"`body` must be a backpack.Suspension (M, c_leg, k_leg), got {type(body).__name__}")
    substeps = check.positive_int("substeps", substeps)
    travel = float(check.positive("travel", check.single("travel", travel)))
    settle = float(check.nonnegative("settle", check.single("settle", settle)))
    if not 2 * settle < t[-1] - t[0]:
        raise ValueError(f"`settle` = {settle!r} s leaves nothing of a {t[-1] - t[0]:g} s record")
    M, c_leg, k_leg = body.parameters()
    walker = Walker(M, c_leg, k_leg, m, c, k)          # checks m, c, k and broadcasts every field
    shape = walker.shape
    M, c_leg, k_leg, m, c, k, _ = walker.parameters()
    h = (t[1] - t[0]) / substeps
    fine = t[0] + h * np.arange(t.size * substeps)
    keep = (fine >= fine[0] + settle) & (fine <= t[-1] - settle)
    fs = (t.size - 1) / (t[-1] - t[0])
    trunk_fine, trunk = _band_limited(t, a, (0.0, fs / 2), 2 * substeps)
    com_fine, com = _band_limited(t, a, com_band(step_frequency), 2 * substeps)
    on_fine = slice(None, None, 2)

    # the linear models: periodic solutions
    pack = Suspension(m, c, k)
    one = periodic_response(pack.system("trunk"), t, trunk, ("z", "absolute_acceleration", "tension"), substeps)
    two = periodic_response(walker.system("walk"), t, com,
                            ("z", "pack_acceleration", "body_acceleration", "leg_force", "tension"), substeps)
    rigid = periodic_response(Suspension(M + m, c_leg, k_leg).system("force"), t, -m[..., None] * com, ("a",),
                              substeps)
    body_rigid = com_fine[on_fine] + rigid["a"]

    # the slack models: where the linear tension stays positive over the whole record they are the linear
    # models; elsewhere they are stepped by RK4 from the linear periodic state
    flat = [np.broadcast_to(x, shape).ravel() for x in (M, c_leg, k_leg, m, c, k)]
    one_start = [np.broadcast_to(x, shape).ravel() for x in periodic_state(pack.system("trunk"), t, trunk)]
    two_start = [np.broadcast_to(x, shape).ravel() for x in periodic_state(walker.system("walk"), t, com)]

    def one_cord(i):
        cord = SlackSuspension(flat[3][i], flat[4][i], flat[5][i], law=slack_law)
        r = run(cord.system("trunk"), fine, _OnGrid(t[0], h / 2, trunk_fine), [x[i] for x in one_start], "rk4",
                model=cord, inputs={"trunk": trunk}, names=("z0", "zdot0"))
        return {"z": r.z, "absolute_acceleration": r.absolute_acceleration, "tension": r.tension}

    def two_cord(i):
        r = simulate_walker(Walker(*(x[i] for x in flat), slack=True, slack_law=slack_law), fine,
                            _OnGrid(t[0], h / 2, com_fine),
                            *(x[i] for x in two_start), drive="walk")
        return {name: getattr(r, name) for name in two}

    def taut(linear):
        # the force law goes slack where the linear tension reaches zero; the geometric law also where the spring
        # alone is past its rest length (k z >= T0)
        ok = linear["tension"].min(axis=-1) > 0
        if slack_law == "geometric":
            ok &= (k[..., None] * linear["z"] < m[..., None] * G).all(axis=-1)
        return ok

    one_slack = _slack_where_needed(one, taut(one), one_cord)
    two_slack = _slack_where_needed(two, taut(two), two_cord)

    trunk_a = trunk_fine[on_fine]
    M_, m_ = M[..., None], m[..., None]
    trunk_grid = np.broadcast_to(trunk_a, shape + trunk_a.shape)
    # per model: the stretch z, the load's and the carrier's accelerations, the ground force and the tension
    series = {
        "one-mass linear": (one["z"], one["absolute_acceleration"], trunk_grid,
                            (M_ + m_) * G + M_ * trunk_a + m_ * one["absolute_acceleration"], one["tension"]),
        "one-mass slack": (one_slack["z"], one_slack["absolute_acceleration"], trunk_grid,
                           (M_ + m_) * G + M_ * trunk_a + m_ * one_slack["absolute_acceleration"], one_slack["tension"]),
        "two-mass linear": (two["z"], two["pack_acceleration"], two["body_acceleration"],
                            (M_ + m_) * G + two["leg_force"], two["tension"]),
        "two-mass slack": (two_slack["z"], two_slack["pack_acceleration"], two_slack["body_acceleration"],
                           (M_ + m_) * G + two_slack["leg_force"], two_slack["tension"]),
    }
    # the rigid pack: the load moves with its carrier
    rigid_ref = {"one-mass": (_peak(trunk_a, keep), ((M_ + m_) * (G + trunk_a))[..., keep].max(axis=-1)),
                 "two-mass": (_peak(body_rigid, keep), ((M_ + m_) * (G + body_rigid))[..., keep].max(axis=-1))}

    ratio, valid, in_tension, stroke, min_tension, slack = {}, {}, {}, {}, {}, {}
    for name, (z, x_acc, y_acc, ground, tension) in series.items():
        ref_acc, ref_ground = rigid_ref[name.split()[0]]
        ratio[name] = {"pack_peak_acceleration": _peak(x_acc, keep) / ref_acc,
                       "trunk_peak_acceleration": (_peak(y_acc, keep) / ref_acc if name.startswith("two")
                                                   else np.full(shape, np.nan)),
                       "peak_ground_force": ground[..., keep].max(axis=-1) / ref_ground}
        min_tension[name] = tension[..., keep].min(axis=-1)
        stroke[name] = _peak(z, keep)
        limits = validity(tension_min=min_tension[name], stroke_peak=stroke[name], travel=travel)
        # a linear model holds where its suspension stays in tension and its stroke within travel; a slack model
        # models the slackening itself, so only its travel limits it
        in_tension[name] = np.asarray(limits.in_tension) if name.endswith("linear") else np.ones(shape, bool)
        valid[name] = in_tension[name] & np.asarray(limits.within_travel)
        slack[name] = slack_summary(fine[keep], tension[..., keep])
    runs = {}
    if keep_runs:
        runs = {"t": fine, "no pack": trunk_a, "centre of mass": com_fine[on_fine], "rigid": body_rigid}
        for name, (z, x_acc, y_acc, ground, tension) in series.items():
            runs[name] = {"body": y_acc, "pack": x_acc, "tension": tension, "z": z, "ground": ground}
    return Condition(ratio, valid, in_tension, stroke, min_tension, slack, runs)


def phase_response(step_to_natural, zeta) -> tuple:
    """(amplitude ratio, phase in degrees) of the load against the carrier at f_step = `step_to_natural` f_n.

    Both models give the same answer: the load on a carrier moving as given
    (`backpack.core.system.LinearSystem.frequency_response` of the one-mass system) and,
    for the two-mass model, the ratio of the pack's to the body's response
    to the gait input, whatever the body's mass (the tests compare them).
    """
    zeta = check.nonnegative("zeta", zeta)
    pack = Suspension.from_damping_ratio(1.0, zeta, 1.0)     # f_n = 1 / (2 pi): only r and zeta matter
    omega = float(check.positive("step_to_natural", check.single("step_to_natural", step_to_natural)))
    h = pack.system("trunk").frequency_response(np.array(omega), "absolute_acceleration")
    return np.abs(h), np.degrees(np.angle(h))


# -- verdicts -----------------------------------------------------------------------------------

def passes(claim: str, value, size=None) -> np.ndarray:
    """Whether `value` (a ratio, or a phase in degrees) meets `claim`'s band (`PASS_BANDS`), at a printed `size`."""
    value = np.asarray(value, float)
    if claim in ("lower", "higher") and size is not None:
        if (size < 0) != (claim == "lower") or size == 0:
            raise ValueError(f"a printed change of {100 * size:g} % does not go the way of the claim {claim!r}")
        change = value - 1.0
        lo, hi = sorted((size * SIZE_FACTOR, size / SIZE_FACTOR))
        return (change >= lo) & (change <= hi)
    if claim == "lower":
        return value < 1.0
    if claim == "higher":
        return value > 1.0
    if claim == "about_one":
        return (value >= 1.0 / ABOUT_ONE) & (value <= ABOUT_ONE)
    if claim == "opposite_phase":
        return np.abs(value) >= 180.0 - OPPOSITE_PHASE
    raise ValueError(f"`claim` must be one of {sorted(PASS_BANDS)}, got {claim!r}")


def verdict(holds) -> str:
    """pass (holds everywhere), fail (nowhere) or depends, over the combinations `holds` (bool array)."""
    holds = np.asarray(holds, bool)
    return "pass" if holds.all() else "fail" if not holds.any() else "depends"


@dataclass(frozen=True)
class Score:
    """One model's verdict on one row (or group of rows) over its combinations, and where it holds.

    ``held`` / ``combinations``: how many combinations the row holds at, of how many; ``invalid``: at how
    many the model is not valid at some condition; ``where``: each parameter's range among those where it
    holds; ``values``: the smallest and largest value of each quantity over the valid combinations;
    ``not_applicable``: the row's quantities the model does not have (the one-mass model's carrier moves
    as recorded, whatever the pack: its conjunct is n/a, not a pass).
    """

    row: str
    model: str
    verdict: str
    held: int = 0
    combinations: int = 0
    invalid: int = 0
    where: str = ""
    values: dict = field(default_factory=dict)
    not_applicable: tuple = ()

    @property
    def text(self) -> str:
        """The verdict as the ledger's table prints it."""
        if not self.combinations:
            return self.verdict
        counts = f"{self.held}/{self.combinations}" + (f"; {self.invalid} not valid" if self.invalid else "")
        na = "; n/a: " + ", ".join(self.not_applicable) if self.not_applicable else ""
        return f"{self.verdict} ({counts}{'; ' + self.where if self.where else ''}{na})"


@dataclass
class LedgerScores:
    """Every row's (and group's) score per model, and the conditions that were run."""

    scores: list = field(default_factory=list)
    conditions: dict = field(default_factory=dict)
    axes: dict = field(default_factory=dict)

    def of(self, row: str, model: str) -> Score:
        return next(s for s in self.scores if s.row == row and s.model == model)

    def table(self) -> dict:
        """row id -> model -> verdict."""
        out = {}
        for s in self.scores:
            out.setdefault(s.row, {})[s.model] = s.verdict
        return out


def _where(holds, axes) -> str:
    """Where a row that holds at some combinations does, or, if it holds at most, where it does not.

    Each varied parameter's values among the described combinations (a range for a number, the names of
    the bodies), the parameters the description does not narrow left out.
    """
    if not holds.any() or holds.all():
        return ""
    fails = holds.sum() > holds.size / 2
    picked = ~holds if fails else holds
    parts = []
    for axis, (name, values, fmt) in enumerate(axes):
        values = np.asarray(values)
        if values.size < 2:
            continue
        at = np.nonzero(picked.any(axis=tuple(i for i in range(picked.ndim) if i != axis)))[0]
        if at.size == values.size:
            continue
        if name == "body":
            parts.append(("body " + " and ".join(fmt(i) for i in at)) if at.size < 3 else f"{at.size} of the {values.size} bodies")
        else:
            parts.append(f"{name} {fmt(values[at[0]])}" + (f" to {fmt(values[at[-1]])}" if at.size > 1 else ""))
    text = ", ".join(parts) or "combinations no single range describes"
    return ("fails for " if fails else "holds for ") + text


def score_ledger(rows, record: Record, zetas, k_grid, bodies: Suspension | None = None, settle: float = 5.0,
                 substeps: int = 8, travel: float = 0.05) -> LedgerScores:
    """Each model's verdict on each row and group of rows (see the module notes for the rule and the bands).

    Parameters
    ----------
    rows : sequence of LedgerRow
    record : Record
        The measured drive.
    zetas : array_like
        Damping ratios tried (no source prints a damping).
    k_grid : array_like
        Stiffnesses (N/m) tried where the source prints none.
    bodies : Suspension, optional
        The bodies tried, a grid of shape (nb,) (default `backpack.analysis.walking.body_points`: the
        published values and the corners of their ranges).
    settle, substeps, travel
        As `run_condition`'s.
    """
    zetas = check.positive("zetas", zetas).ravel()
    k_grid = check.positive("k_grid", k_grid).ravel()
    bodies, names = body_grid(bodies)
    if not isinstance(record, Record):
        raise TypeError(f"`record` must be a backpack.analysis.ledger.Record, got {type(record).__name__}")
    M, c_leg, k_leg = (x[:, None, None] for x in bodies.parameters())
    grid = Suspension(M, c_leg, k_leg)
    body_axis = ("body", np.arange(bodies.shape[0]), lambda i: f"({names[int(i)]})")
    out = LedgerScores()
    holds_of = {}
    for row in rows:
        reason = row.why_not_scored
        if reason:
            out.scores.extend(Score(row.id, model, f"not scored ({reason})") for model in MODELS)
            continue
        if row.step_to_natural is not None:
            amplitude, phase = phase_response(row.step_to_natural, zetas)
            values = {"amplitude_ratio": amplitude, "phase": phase}
            holds = np.logical_and.reduce([passes(cl, values[q]) for q, cl in zip(row.quantities, row.claims)])
            axes = (("zeta", zetas, lambda z: f"{z:g}"),)
            for model in MODELS:
                out.scores.append(Score(row.id, model, verdict(holds), int(holds.sum()), holds.size, 0,
                                        _where(holds, axes),
                                        {q: (float(v.min()), float(v.max())) for q, v in values.items()}))
            continue
        free_k = any(k is None for _, k in row.conditions)
        holds = {model: True for model in MODELS}
        invalid = {model: False for model in MODELS}
        values = {model: {} for model in MODELS}
        na = {model: set() for model in MODELS}
        for i, (speed, k_printed) in enumerate(row.conditions):
            k = k_grid if k_printed is None else np.array([k_printed])
            m = row.load_kg(M)
            kk, zz = np.meshgrid(k, zetas)
            key = (row.id, speed, k_printed)
            if key not in out.conditions:
                t, a = record.at_step_frequency(step_frequency(speed / 3.6))
                c = zz * Suspension(m, 0.0, kk).critical_damping
                out.conditions[key] = run_condition(grid, t, a, step_frequency(speed / 3.6), m, c, kk, settle,
                                                    substeps, travel)
            cond = out.conditions[key]
            size = row.sizes[i] if row.sizes else None
            for model in MODELS:
                ok = cond.valid[model]
                holds[model] = holds[model] & ok
                for q, cl in zip(row.quantities, row.claims):
                    value = cond.ratio[model][q]
                    if np.isnan(value).all():           # a quantity the model does not have (the one-mass carrier)
                        na[model].add(q)
                        continue
                    holds[model] = holds[model] & passes(cl, value, size)
                    shown = value[ok & np.isfinite(value)]
                    if shown.size:
                        lo, hi = values[model].get(q, (np.inf, -np.inf))
                        values[model][q] = (min(lo, float(shown.min())), max(hi, float(shown.max())))
                invalid[model] = invalid[model] | ~ok
        axes = (body_axis, ("zeta", zetas, lambda z: f"{z:g}"),
                ("k", k_grid if free_k else np.array([np.nan]), lambda x: f"{float(f'{x:.3g}'):g} N/m"))
        out.axes[row.id] = axes
        for model in MODELS:
            h = np.broadcast_to(holds[model], (bodies.shape[0], zetas.size, k_grid.size if free_k else 1))
            bad = np.broadcast_to(invalid[model], h.shape)
            holds_of[(row.id, model)] = h
            out.scores.append(Score(row.id, model, verdict(h), int(h.sum()), h.size, int(bad.sum()),
                                    _where(h, axes), values[model], tuple(q for q in row.quantities if q in na[model])))
    for group in sorted({r.group for r in rows if r.group and not r.why_not_scored}):
        members = [r for r in rows if r.group == group and not r.why_not_scored]
        if len(members) < 2:
            continue
        axes = out.axes[members[0].id]
        for model in MODELS:
            h = np.logical_and.reduce([holds_of[(r.id, model)] for r in members])
            out.scores.append(Score(group, model, verdict(h), int(h.sum()), h.size, 0, _where(h, axes)))
    return out


# -- the metabolic rows ----------------------------------------------------------------------------

def metabolic_passes(claim: str, ratio, size=None) -> np.ndarray:
    """Whether a metabolic proxy's `ratio` (suspended / rigid) meets `claim`'s band (`METABOLIC_BANDS`)."""
    ratio = np.asarray(ratio, float)
    if claim not in METABOLIC_BANDS:
        raise ValueError(f"`claim` of a metabolic row must be one of {sorted(METABOLIC_BANDS)}, got {claim!r}")
    if size is not None and ((size < 0) != (claim == "lower") or size == 0):
        raise ValueError(f"a printed change of {100 * size:g} % does not go the way of the claim {claim!r}")
    if claim == "lower":
        return ratio - 1.0 <= size if size is not None else ratio < 1.0
    return ratio - 1.0 >= size if size is not None else ratio > 1.0


def _metabolic_why_not(row) -> str:
    if row.status != "verified":
        return "unverified"
    if not row.conditions or row.load is None or any(v is None for v, _ in row.conditions):
        return "condition not quantified in the verified text"
    return ""


def score_metabolic(rows, cycle: StrideCycle, zetas, k_grid, bodies: Suspension | None = None,
                    travel: float = 0.05) -> LedgerScores:
    """Each model's verdict on each metabolic row (quantity ``metabolic_cost``) and group, on the work proxy.

    See the module notes. Rows of other quantities are left out; a metabolic row whose condition is not
    quantified, or that is unverified, gets ``not scored (...)``.

    Parameters
    ----------
    rows : sequence of LedgerRow
    cycle : StrideCycle
        The walker's mean stride (`backpack.analysis.energetics.stride_cycle`), taken to each row's speed.
    zetas : array_like
        Damping ratios tried.
    k_grid : array_like
        Stiffnesses (N/m) tried where the source prints none.
    bodies : Suspension, optional
        A 1-D grid of bodies (default `backpack.analysis.walking.body_points`).
    travel : float
        The largest |z| a valid design may reach, m.

    Returns
    -------
    LedgerScores
        ``scores`` as `score_ledger`'s, each Score's ``values`` the ratio's range over the valid
        combinations; ``conditions[(row id, speed, k)]`` the model -> (ratio, valid) arrays of shape
        (bodies, zetas, stiffnesses).
    """
    zetas = check.positive("zetas", zetas).ravel()
    k_grid = check.positive("k_grid", k_grid).ravel()
    travel = float(check.positive("travel", check.single("travel", travel)))
    if not isinstance(cycle, StrideCycle):
        raise TypeError(f"`cycle` must be a backpack.analysis.energetics.StrideCycle, got {type(cycle).__name__}")
    bodies, names = body_grid(bodies)
    body_axis = ("body", np.arange(bodies.shape[0]), lambda i: f"({names[int(i)]})")
    M, c_leg, k_leg = bodies.parameters()
    out = LedgerScores()
    holds_of = {}
    for row in rows:
        if row.quantities != ("metabolic_cost",):
            continue
        reason = _metabolic_why_not(row)
        if reason:
            out.scores.extend(Score(row.id, model, f"not scored ({reason})") for model in MODELS)
            continue
        free_k = any(k is None for _, k in row.conditions)
        nk = k_grid.size if free_k else 1
        shape = (bodies.shape[0], zetas.size, nk)
        holds = {model: np.ones(shape, bool) for model in MODELS}
        invalid = {model: np.zeros(shape, bool) for model in MODELS}
        values = {model: {} for model in MODELS}
        for i, (speed, k_printed) in enumerate(row.conditions):
            k = k_grid if k_printed is None else np.array([k_printed])
            f = float(step_frequency(speed / 3.6))
            t, a = cycle.at(f)
            ratio = {name: np.empty(shape) for name in ("one-mass", "two-mass")}
            tension, stroke = (({name: np.empty(shape) for name in ratio}) for _ in range(2))
            for b in range(bodies.shape[0]):
                m = float(np.asarray(row.load_kg(M[b])))
                c = zetas[:, None] * Suspension(m, 0.0, k).critical_damping
                one = steady_on_trunk(M[b], Suspension(m, c, k), t, a, f)
                body = Suspension(M[b], c_leg[b], k_leg[b])
                two = steady_walk(Walker(M[b], c_leg[b], k_leg[b], m, c, k), t, stride_gait(body, t, a), f)
                for name, r in (("one-mass", one), ("two-mass", two)):
                    ratio[name][b], tension[name][b], stroke[name][b] = r.cost_ratio, r.min_tension, r.stroke
            size = row.sizes[i] if row.sizes else None
            cond = {}
            for model in MODELS:
                kind = model.split()[0]
                limits = validity(tension_min=tension[kind], stroke_peak=stroke[kind], travel=travel)
                ok = np.asarray(limits.in_tension) & np.asarray(limits.within_travel)
                value = ratio[kind]
                cond[model] = (value, ok)
                holds[model] &= ok & metabolic_passes(row.claims[0], value, size)
                invalid[model] |= ~ok
                shown = value[ok]
                if shown.size:
                    lo, hi = values[model].get("metabolic_cost", (np.inf, -np.inf))
                    values[model]["metabolic_cost"] = (min(lo, float(shown.min())), max(hi, float(shown.max())))
            out.conditions[(row.id, speed, k_printed)] = cond
        axes = (body_axis, ("zeta", zetas, lambda z: f"{z:g}"),
                ("k", k_grid if free_k else np.array([np.nan]), lambda x: f"{float(f'{x:.3g}'):g} N/m"))
        out.axes[row.id] = axes
        for model in MODELS:
            h = holds[model]
            holds_of[(row.id, model)] = h
            out.scores.append(Score(row.id, model, verdict(h), int(h.sum()), h.size, int(invalid[model].sum()),
                                    _where(h, axes), values[model]))
    for group, members in METABOLIC_GROUPS.items():
        if not all((r, MODELS[0]) in holds_of for r in members):
            continue
        axes = out.axes[members[0]]
        for model in MODELS:
            h = np.logical_and.reduce([holds_of[(r, model)] for r in members])
            out.scores.append(Score(group, model, verdict(h), int(h.sum()), h.size, 0, _where(h, axes)))
    return out
