"""Numbers as the compendium reports them: at the resolution the computation supports.

A printed or plotted number must come out the same on any x86-64 CPU. Two kinds
of value need care:

* a value that *is* round-off or solver tolerance (the difference of two
  methods that agree) is reported against a stated bound, never by its digits:
  `below` writes ``"below 1e-09 m"``;
* a value that is real but carries round-off in its last digits (an error of
  1e-8 computed from numbers of size 1) is rounded with `significant` before it
  is plotted or written, so that a figure's data do not depend on round-off.
"""
from __future__ import annotations

import numpy as np

from . import _validation as check


def significant(x, digits: int = 4):
    """`x` rounded to `digits` significant digits, element by element.

    Parameters
    ----------
    x : float or array_like
        Real numbers; zeros, infinities and NaNs pass through unchanged.
    digits : int, optional
        Significant digits kept, at least 1 (default 4).

    Returns
    -------
    float or ndarray
        Same shape as `x` (a float for a scalar).

    Raises
    ------
    TypeError, ValueError
        If `x` is not real or `digits` is not a positive integer.

    Examples
    --------
    >>> from backpack.reporting import significant
    >>> significant(8.6123456e-9, 3)
    8.61e-09
    >>> significant([1234.5, -0.0012345, 0.0], 2).tolist()
    [1200.0, -0.0012, 0.0]
    """
    digits = check.positive_int("digits", digits)
    a = check.as_real_array("x", x)
    out = a.copy()
    ok = np.isfinite(a) & (a != 0)
    # the decade of each value fixes which decimal its last kept digit sits on
    decade = np.floor(np.log10(np.abs(a[ok])))
    scale = 10.0 ** (digits - 1 - decade)
    out[ok] = np.round(a[ok] * scale) / scale
    return float(out) if out.ndim == 0 else out


def below(value, bound: float, unit: str = "") -> str:
    """``"below BOUND UNIT"`` if ``max |value| < bound``, else the value itself, flagged.

    Parameters
    ----------
    value : float or array_like
        The quantity checked, e.g. the difference of two solutions; its
        largest magnitude is compared.
    bound : float
        Positive bound the quantity is expected to stay under (its reason
        belongs in the text that prints this).
    unit : str, optional
        Unit appended to the number, e.g. ``"m"``.

    Returns
    -------
    str
        ``"below 1e-09 m"`` when the check holds; otherwise
        ``"2.3e-08 m, ABOVE the bound 1e-09 m"``, the value rounded to two
        significant digits (it is then no longer round-off sized).

    Examples
    --------
    >>> from backpack.reporting import below
    >>> below([3.1e-12, -2e-12], 1e-9, "m")
    'below 1e-09 m'
    >>> below(2.34e-8, 1e-9)
    '2.3e-08, ABOVE the bound 1e-09'
    """
    bound = float(check.positive("bound", bound))
    size = float(np.max(np.abs(check.finite("value", value))))
    suffix = f" {unit}" if unit else ""
    if size < bound:
        return f"below {bound:.0e}{suffix}"
    return f"{size:.2g}{suffix}, ABOVE the bound {bound:.0e}{suffix}"
