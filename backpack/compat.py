"""Former names, kept working for a while: each use warns with `DeprecationWarning` and says what replaces it.

The one place where old names live; the modules that do the work use only
the current ones (the README's table of names).
"""
from __future__ import annotations

import warnings

import numpy as np

#: former keyword arguments: (function, old name) -> new name
RENAMED_ARGUMENTS = {
    ("simulate_base", "u0"): "z0",
    ("simulate_base", "v0"): "zdot0",
}

#: former keyword arguments that are no longer needed: (function, name) -> what gives the value now
REMOVED_ARGUMENTS = {
    ("fine_grid", "fs"): "the trunk's own `sample_rate`",
    ("spectral_leakage", "fs"): "the trunk's own `sample_rate`",
    ("response_map", "fs"): "the trunk's own `sample_rate`",
}

#: former attributes: (class, old name) -> new name
RENAMED_ATTRIBUTES = {
    ("BaseResponse", "u"): "z",
    ("BaseResponse", "v"): "zdot",
    ("TransferEstimate", "h"): "h1",
    # a design's broadcast fields (m, c, k, ...) and the series' Fourier sine amplitudes b_n
    ("Suspension", "coefficients"): "parameters",
    ("CubicSuspension", "coefficients"): "parameters",
    ("Walker", "coefficients"): "parameters",
    ("SquareWave", "coefficients"): "harmonic_amplitudes",
    # the closed-form settling time of the free response's envelope (a measured one is a function)
    ("Suspension", "settling_time"): "envelope_settling_time",
    ("DesignMetrics", "settling_time"): "envelope_settling_time",
}

#: former keys of a dict result: (what the dict is, old key) -> new key
RENAMED_KEYS = {("explorer readout", "settling_time"): "envelope_settling_time"}

#: former module-level functions: (module, old name) -> new name in the same module
RENAMED_FUNCTIONS = {
    ("backpack.analysis.metrics", "settling_time"): "measured_settling_time",
    ("backpack._validation", "time_grid"): "times",
}

#: names that moved out of a module: (the module's last name, name) -> the module that holds the name now
MOVED = {("trunk", "read_trunk_csv"): "backpack", ("trunk", "write_trunk_csv"): "backpack",
         ("units", "paper_to_si"): "backpack.paper.numbers"}

#: former methods that are now properties: (class, name); calling the value warns and returns it
CALLED_PROPERTIES = {("LinearSystem", "eigenvalues"), ("Suspension", "rates"), ("CubicSuspension", "rates")}


def warn(old: str, new: str, stacklevel: int = 3) -> None:
    warnings.warn(f"{old} is deprecated; use {new}", DeprecationWarning, stacklevel=stacklevel + 1)


def renamed_arguments(function: str, given: dict, current: dict) -> tuple:
    """The values of renamed keyword arguments: `given` holds the old names a caller used.

    `current` maps each old name to (new name, the value passed under the new
    name); the result lists the values in that order. Passing both names, or
    an unknown keyword, raises `TypeError`.
    """
    values = {old: value for old, (_, value) in current.items()}
    for old, value in given.items():
        if old not in current:
            raise TypeError(f"{function}() got an unexpected keyword argument {old!r}")
        new = current[old][0]
        warn(f"`{function}({old}=...)`", f"`{new}`", stacklevel=3)
        values[old] = value
    return tuple(values[old] for old in current)


def removed_argument(function: str, old: str, value: float, current: float, rtol: float = 1e-9) -> None:
    """A keyword argument that is no longer needed: warn, and refuse a value other than the one it duplicates.

    `rtol` is the relative distance within which `value` counts as `current`
    (the rounding of a rate computed from times, far below a real difference).
    """
    warn(f"`{function}({old}=...)`", REMOVED_ARGUMENTS[(function, old)], stacklevel=4)
    if abs(value - current) > rtol * abs(current):
        raise ValueError(f"`{old}` = {value!r} contradicts {REMOVED_ARGUMENTS[(function, old)]}, {current!r}; "
                         f"leave `{old}` out")


def attribute(obj, old: str):
    """The value of a renamed attribute, with the warning."""
    new = RENAMED_ATTRIBUTES[(type(obj).__name__, old)]
    warn(f"`{type(obj).__name__}.{old}`", f"`.{new}`", stacklevel=3)
    return getattr(obj, new)


def moved(module: str, name: str):
    """A name that moved out of `module`, with the warning; AttributeError for any other name."""
    import importlib

    home = MOVED.get((module.rsplit(".", 1)[-1], name))
    if home is None:
        raise AttributeError(f"module {module!r} has no attribute {name!r}")
    warn(f"`{module}.{name}`", f"`{home}.{name}`", stacklevel=3)
    return getattr(importlib.import_module(home), name)


def renamed_function(module: str, name: str):
    """A module's function under its former name, with the warning; AttributeError for any other name."""
    import sys

    new = RENAMED_FUNCTIONS.get((module, name))
    if new is None:
        raise AttributeError(f"module {module!r} has no attribute {name!r}")
    warn(f"`{module}.{name}`", f"`{module}.{new}`", stacklevel=3)
    return getattr(sys.modules[module], new)


class RenamedKeys(dict):
    """A dict result whose former keys still read, with the warning; `WHAT` names the dict in `RENAMED_KEYS`."""

    WHAT = ""

    def __missing__(self, key):
        new = RENAMED_KEYS.get((self.WHAT, key))
        if new is None:
            raise KeyError(key)
        warn(f"the {self.WHAT} key {key!r}", repr(new), stacklevel=2)
        return self[new]


class _CalledArray(np.ndarray):
    """An array that a former method returned: calling it warns and gives the plain array."""

    def __call__(self, *args, **kwargs):
        warn(f"`{self._former}()`", f"the property `{self._former}` (no call)", stacklevel=2)
        return self.view(np.ndarray)

    def __array_finalize__(self, obj):
        self._former = getattr(obj, "_former", "")

    def __array_wrap__(self, out, context=None, return_scalar=False):
        # arithmetic on the value gives plain arrays
        out = np.asarray(out).view(np.ndarray)
        return out[()] if return_scalar else out

    def __repr__(self):
        return repr(self.view(np.ndarray))


class _CalledTuple(tuple):
    """A tuple that a former method returned; calling it with a shape warns and broadcasts it."""

    def __call__(self, shape=None):
        warn(f"`{self._former}(shape)`", f"the property `{self._former}` (no call; broadcast it)", stacklevel=2)
        return tuple(x if shape is None else np.broadcast_to(x, shape) for x in self)


def called_property(obj, name: str, value):
    """`value` of the property `name`, which callers may still call like the method it was (with the warning)."""
    former = f"{type(obj).__name__}.{name}"
    if (type(obj).__name__, name) not in CALLED_PROPERTIES:
        raise KeyError(f"{former} is not a former method")
    if isinstance(value, tuple):
        out = _CalledTuple(value)
    else:
        out = np.asarray(value).view(_CalledArray)
    out._former = former
    return out


#: former module paths -> where the module is now, below the package
MOVED_MODULES = {
    "backpack.model": "backpack.core.model", "backpack.system": "backpack.core.system",
    "backpack.closed_form": "backpack.core.closed_form", "backpack.forcing": "backpack.core.forcing",
    "backpack.trunk": "backpack.core.trunk", "backpack.results": "backpack.core.results",
    "backpack.simulate": "backpack.core.simulate", "backpack.units": "backpack.core.units",
    "backpack.solvers": "backpack.core.solvers", "backpack.trunk_csv": "backpack.inputs.trunk_csv",
    "backpack.accelerometer": "backpack.inputs.accelerometer", "backpack.datasets": "backpack.inputs.datasets",
    "backpack.metrics": "backpack.analysis.metrics", "backpack.frequency": "backpack.analysis.frequency",
    "backpack.measured": "backpack.analysis.measured", "backpack.identify": "backpack.analysis.identify",
    "backpack.audit": "backpack.paper.audit", "backpack.paper_figures": "backpack.paper.figures",
    "backpack.plotting": "backpack.views.plotting", "backpack.explorer": "backpack.views.explorer",
}


class _FormerPaths:
    """Import hook: a former module path imports the module from its new place, with the warning.

    It is asked first, but only once the package has its folders (before
    that every module is at its former place and the hook stays out of the
    way), so that a submodule of a moved package (``backpack.solvers.rk4``)
    is the module at its new place, never a second copy of it.
    """

    def find_spec(self, name, path=None, target=None):
        import importlib.util
        from pathlib import Path

        if not name.startswith("backpack.") or not (Path(__file__).parent / "core").is_dir():
            return None
        for old in sorted(MOVED_MODULES, key=len, reverse=True):
            if name == old or name.startswith(old + "."):
                return importlib.util.spec_from_loader(name, self)
        return None

    def create_module(self, spec):
        import importlib

        old = next(o for o in sorted(MOVED_MODULES, key=len, reverse=True)
                   if spec.name == o or spec.name.startswith(o + "."))
        new = MOVED_MODULES[old] + spec.name[len(old):]
        warn(f"the module path `{spec.name}`", f"`{new}`", stacklevel=2)
        module = importlib.import_module(new)
        self._specs = getattr(self, "_specs", {})
        self._specs[id(module)] = module.__spec__
        return module

    def exec_module(self, module):
        # the module is the one already loaded at its new place: it keeps its own spec
        module.__spec__ = self._specs.pop(id(module), module.__spec__)


def _install():
    import sys

    if not any(isinstance(finder, _FormerPaths) for finder in sys.meta_path):
        sys.meta_path.insert(0, _FormerPaths())


_install()
