"""Argument checks shared by the whole package.

Every public entry point funnels its arguments through these helpers so that a
bad value fails early, with a message that names the argument, shows the value
and says what is allowed.
"""
from __future__ import annotations

import csv
import math
import numbers
import os
from pathlib import Path

import numpy as np


def scalar_or_array(x):
    """A float for a 0-d result, else the float array: how every function returns one design's number."""
    x = np.asarray(x, dtype=float)
    return float(x) if x.ndim == 0 else x


def single(name: str, value) -> float:
    """A finite scalar; an array is refused with its shape (for arguments that describe one thing)."""
    arr = finite(name, value)
    if arr.ndim:
        raise ValueError(f"`{name}` must be a single number, got an array of shape {arr.shape}")
    return float(arr)


def _describe(value) -> str:
    arr = np.asarray(value)
    if arr.ndim == 0:
        return repr(arr.item())
    bad = arr[~np.isfinite(arr)] if arr.dtype.kind == "f" else arr
    return f"an array of shape {arr.shape} (e.g. {bad.ravel()[0].item()!r})"


def as_real_array(name: str, value) -> np.ndarray:
    """Return `value` as a float64 array, or raise `TypeError` if it is not real numbers."""
    if isinstance(value, (str, bytes)) or value is None:
        raise TypeError(f"`{name}` must be a real number or an array of them, got {value!r}")
    try:
        arr = np.asarray(value)
    except Exception as exc:  # ragged sequences and the like
        raise TypeError(f"`{name}` must be a real number or an array of them, got {value!r}") from exc
    if arr.dtype == bool or arr.dtype.kind not in "iuf":
        raise TypeError(
            f"`{name}` must be a real number or an array of them, got {value!r} (dtype {arr.dtype})"
        )
    return arr.astype(np.float64, copy=False)


def finite(name: str, value) -> np.ndarray:
    arr = as_real_array(name, value)
    if not np.all(np.isfinite(arr)):
        bad = arr[~np.isfinite(arr)].ravel()[0].item()
        where = "" if arr.ndim == 0 else f" (it contains {bad!r})"
        raise ValueError(f"`{name}` must be finite, got {_describe(arr) if arr.ndim == 0 else 'an array'}{where}")
    return arr


def positive(name: str, value) -> np.ndarray:
    arr = finite(name, value)
    if np.any(arr <= 0):
        bad = arr[arr <= 0].ravel()[0].item()
        raise ValueError(f"`{name}` must be positive, got {bad!r}")
    return arr


def nonnegative(name: str, value) -> np.ndarray:
    arr = finite(name, value)
    if np.any(arr < 0):
        bad = arr[arr < 0].ravel()[0].item()
        raise ValueError(f"`{name}` must be non-negative, got {bad!r}")
    return arr


def fraction(name: str, value) -> float:
    """A scalar strictly between 0 and 1 (a tolerance)."""
    arr = finite(name, value)
    if arr.ndim != 0 or not 0.0 < float(arr) < 1.0:
        raise ValueError(f"`{name}` must be a number strictly between 0 and 1, got {value!r}")
    return float(arr)


def positive_int(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"`{name}` must be a positive integer, got {value!r}")
    if value < 1:
        raise ValueError(f"`{name}` must be a positive integer, got {value!r}")
    return int(value)


def times(t, *, evenly_spaced: bool = False, name: str = "t") -> np.ndarray:
    """Check times: 1-D, at least two points, finite, strictly increasing (`backpack.time_grid` builds such a grid).

    With ``evenly_spaced=True`` the spacing must also be constant (to a few
    rounding errors of the largest time), as a fixed-step method needs.
    """
    t = as_real_array(name, t)
    if t.ndim != 1:
        raise ValueError(f"`{name}` must be 1-D, got an array of shape {t.shape}")
    if t.size < 2:
        raise ValueError(f"`{name}` must hold at least 2 times, got {t.size}")
    if not np.all(np.isfinite(t)):
        bad = int(np.flatnonzero(~np.isfinite(t))[0])
        raise ValueError(f"`{name}` must be finite, got {t[bad].item()!r} at index {bad}")
    dt = np.diff(t)
    if np.any(dt <= 0):
        bad = int(np.flatnonzero(dt <= 0)[0])
        raise ValueError(
            f"`{name}` must be strictly increasing, got {name}[{bad}] = {t[bad].item()!r} "
            f"followed by {name}[{bad + 1}] = {t[bad + 1].item()!r}"
        )
    if evenly_spaced:
        h = (t[-1] - t[0]) / (t.size - 1)
        # linspace/arange grids carry rounding of order eps * max|t| in each entry
        slack = 64 * np.finfo(float).eps * max(abs(t[0]), abs(t[-1]))
        worst = int(np.argmax(np.abs(dt - h)))
        if abs(dt[worst] - h) > slack + 1e-9 * h:
            raise ValueError(
                f"`{name}` must be evenly spaced for a fixed-step method, but the step "
                f"{name}[{worst + 1}] - {name}[{worst}] = {dt[worst].item()!r} differs from the mean step {float(h)!r}"
            )
    return t


def choice(name: str, value, allowed) -> str:
    if value not in allowed:
        raise ValueError(f"`{name}` must be one of {sorted(allowed)}, got {value!r}")
    return value


def text_lines(what: str, path):
    """The lines of the UTF-8 text file `path`, or an error that says what the file was for.

    `what` names the file in messages, e.g. ``"trunk signal file"``. Returns
    ``(Path, list of str)``.
    """
    if isinstance(path, (bytes, bytearray)) or not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"`path` must be a file name (str or os.PathLike), got {path!r}")
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"{what} '{path}' does not exist")
    if not path.is_file():
        raise ValueError(f"{what} '{path}' is not a regular file (a directory?)")
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{what} '{path}' is not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    return path, text.splitlines()


def csv_table(lines):
    """The header row (its cells and line number) and the data rows of CSV `lines`.

    Blank lines and lines starting with ``#`` are skipped. Returns
    ``(header, header_line, rows)``, rows as ``(line number, cells)``; `header`
    is None when the text holds no row at all (the caller says what was expected).
    """
    header, header_line, rows = None, None, []
    for line_no, row in enumerate(csv.reader(lines), start=1):
        if not row or all(not cell.strip() for cell in row) or row[0].lstrip().startswith("#"):
            continue
        if header is None:
            header, header_line = [cell.strip() for cell in row], line_no
        else:
            rows.append((line_no, row))
    return header, header_line, rows


def where_in_file(path, line, column=None) -> str:
    """``'file', line 12, column 'x'``: the place a message about a data file points to."""
    return f"'{path}', line {line}" + (f", column '{column}'" if column else "")


def cell_number(path, line, column, cell: str, unit: str = "") -> float:
    """The finite number in one cell of a data file, or an error naming file, line and column."""
    text = cell.strip()
    if not text:
        expected = f"a number ({unit})" if unit else "a number"
        raise ValueError(f"{where_in_file(path, line, column)}: the cell is empty, expected {expected}")
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"{where_in_file(path, line, column)}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise ValueError(f"{where_in_file(path, line, column)}: {text!r} is not a finite number")
    return value


def samples(name, value):
    """A 1-D array of finite samples, or ValueError naming the first non-finite one."""
    arr = as_real_array(name, value)
    if arr.ndim != 1:
        raise ValueError(f"`{name}` must be a 1-D array of samples, got shape {arr.shape}")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise ValueError(f"`{name}` must be finite, got {arr[bad[0]].item()!r} at sample {int(bad[0])} "
                         f"({bad.size} non-finite samples in all): fill or cut the gap first")
    return arr


def record(t, name: str, value, *, evenly_spaced: bool = False) -> tuple:
    """``(t, samples)``: the times `t` (`times`) and the samples `name`, one per time, or ValueError."""
    t = times(t, evenly_spaced=evenly_spaced)
    arr = samples(name, value)
    if arr.shape != t.shape:
        raise ValueError(f"`{name}` must hold one sample per time of `t` ({t.size}), got {arr.size}")
    return t, arr
