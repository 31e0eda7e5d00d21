"""Identify a pack's suspension, k and c, from trunk and pack accelerations.

A researcher straps one accelerometer to the trunk and one to the pack,
weighs the pack (m) and walks. The two vertical accelerations, y''(t) of the
trunk and x''(t) of the pack, sampled together at fs, determine the
suspension of the base-excitation model (`backpack.base_excitation`),

    m z'' + c z' + k z = -m y''(t),    x'' = -(k z + c z') / m,    z = x - y,

through two methods that check each other:

1. `identify_frequency` -- the transfer function pack/trunk acceleration,
   estimated from the records by Welch averaging (H1 with its coherence),
   fitted to the transmissibility H(w) = (k + i c w) / (k - m w^2 + i c w)
   over the bins where the coherence is high. Multiplied out, the fit is
   linear in k and c, ``(H - 1) k + i w (H - 1) c = m w^2 H``, which gives
   the start (iterated with the Sanathanan-Koerner weights); a weighted
   nonlinear least-squares fit in ln k, ln c refines it.
2. `identify_time` -- output error: the pack is simulated on the measured
   trunk (`pack_acceleration`, the exact discretisation of the model driven
   by the trunk samples' cubic spline, the input `SampledTrunk` uses) and
   ln k, ln c are fitted by `scipy.optimize.least_squares` to the measured
   pack acceleration; the pack's initial state and a constant offset are
   linear nuisance parameters, eliminated at each step (variable projection,
   Golub & Pereyra 2003).

Constant sensor biases are removed: each record's mean is subtracted, and
the time-domain fit carries an offset of its own.

Uncertainty. The trunk signal's noise enters the simulation itself (errors
in variables) and the residuals are coloured, so the textbook covariance
s^2 (J^T J)^-1 of the output-error fit is too small (notebook 8 counts how
often it covers the truth). `identify_time` uses instead a
block (cluster-robust) sandwich covariance: the record is cut into
contiguous blocks (`N_BLOCKS` at most, each at least `BLOCK_DECAY_TIMES`
decay times of the pack long), each block's contribution to the gradient of
the cost is its score, and the spread of the scores replaces s^2 J^T J
(Liang & Zeger 1986; Cameron & Miller 2015). Blocks several decay times long
carry the residuals' correlation within themselves; the interval uses
Student's t with ``N_BLOCKS - 1`` degrees of freedom, as the number of
blocks is small. Input noise also biases an output-error fit (the cost
gains the term N sigma^2 ||g||^2 of the noise filtered by the model, which
favours less responsive designs; Soderstrom 2018, Ch. 5). Given the trunk
sensor's noise level `trunk_noise` (white noise, standard deviation in
m/s^2: a datasheet's noise density times the square root of the bandwidth,
or the spread of a recording at rest), that term is subtracted from the
cost (bias-compensated least squares, solved by Newton steps from the plain
fit, with the full Hessian of the compensated cost as the sandwich's bread),
and the frequency-domain H1 gets the same noise power taken off the trunk
spectrum.

All intervals are in ln k and ln c, so they are positive, and f_n and zeta,
linear in ln k and ln c, inherit them exactly.

References
----------
.. [1] Bendat, J. S. & Piersol, A. G. (2010). Random Data: Analysis and
   Measurement Procedures, 4th ed., Ch. 9 (random errors of frequency
   response estimates). Wiley. doi:10.1002/9781118032428
.. [2] Pintelon, R. & Schoukens, J. (2012). System Identification: A
   Frequency Domain Approach, 2nd ed. Wiley-IEEE Press.
   doi:10.1002/9781118287422
.. [3] Sanathanan, C. K. & Koerner, J. (1963). Transfer function synthesis
   as a ratio of two complex polynomials. IEEE Trans. Autom. Control 8(1),
   56-58. doi:10.1109/TAC.1963.1105517
.. [4] Golub, G. & Pereyra, V. (2003). Separable nonlinear least squares:
   the variable projection method and its applications. Inverse Problems
   19(2), R1-R26. doi:10.1088/0266-5611/19/2/201
.. [5] Liang, K.-Y. & Zeger, S. L. (1986). Longitudinal data analysis
   using generalized linear models. Biometrika 73(1), 13-22.
   doi:10.1093/biomet/73.1.13
.. [6] Cameron, A. C. & Miller, D. L. (2015). A practitioner's guide to
   cluster-robust inference. J. Human Resources 50(2), 317-372.
   doi:10.3368/jhr.50.2.317
.. [7] Soderstrom, T. (2018). Errors-in-Variables Methods in System
   Identification. Springer. doi:10.1007/978-3-319-75001-9
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy import linalg, optimize, signal, stats
from scipy.interpolate import CubicSpline

from . import _validation as check
from .model import Suspension
from .trunk import SampledTrunk

#: the shortest record accepted, in periods of the trunk signal's dominant frequency
MIN_PERIODS = 20
#: the most contiguous blocks of the block sandwich covariance of `identify_time`
N_BLOCKS = 10
#: the fewest blocks (Student's t then has 2 degrees of freedom)
MIN_BLOCKS = 3
#: a block lasts at least this many decay times 1 / (zeta omega0) = 2 m / c of the fitted pack, so
#: that the residuals' correlation stays (mostly) within blocks
BLOCK_DECAY_TIMES = 4.0
#: confidence level of every interval
CONFIDENCE = 0.95
#: bins above this fraction of the Nyquist frequency are left out of the frequency fit: there
#: a sensor's anti-aliasing filter and the spline interpolation shape the signals
NYQUIST_FRACTION = 0.8
#: a warning when the trunk puts less than this fraction of its power within f_n / 2 to 2 f_n
MIN_BAND_POWER = 0.01

PARAMETERS = ("k", "c", "f_n", "zeta")


class IdentificationWarning(UserWarning):
    """The fit ran but its result is weak: an unexcited band, or an interval wider than the estimate."""


# -- the result ----------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Identification:
    """Estimated suspension with its uncertainty and the fit's diagnostics.

    Attributes
    ----------
    method : str
        ``"frequency"`` or ``"time"``.
    m : float
        The pack's mass (given), kg.
    k, c : float
        Estimated stiffness (N/m) and damping (N s/m).
    covariance : ndarray, shape (2, 2)
        Covariance of (ln k, ln c).
    dof : int
        Degrees of freedom of the Student t quantile of the intervals.
    interval_method : str
        How `covariance` was obtained.
    band : tuple of float
        (lowest, highest) frequency of the bins the transfer function was
        fitted on, Hz (for ``"time"``: of its frequency-domain start).
    coherence : float
        Mean coherence of trunk and pack over the bins of `band`.
    residual : float
        RMS of the fit's residual relative to the RMS of what was fitted
        (pack acceleration, or the transfer function in `band`).
    condition : float
        Condition number of the Jacobian in ln k, ln c: large when k and c
        cannot be told apart.
    n_samples : int
    fs : float
        Sampling rate, Hz.
    trunk_noise : float
        Trunk sensor noise (m/s^2) compensated for, 0 if none.
    notes : tuple of str
        The warnings issued by the fit.
    fitted : ndarray, shape (n,), or None
        ``"time"``: the fitted pack acceleration (the measured one with its
        mean removed, minus the residual), m/s^2.
    jacobian_covariance : ndarray, shape (2, 2), or None
        ``"time"``: the textbook s^2 (J^T J)^-1 of the same fit, for
        comparison only (it ignores the residuals' colour and the trunk
        noise in the simulation, and is too small).

    Examples
    --------
    >>> import numpy as np
    >>> from backpack.identify import identify_time, pack_acceleration
    >>> fs = 50.0
    >>> t = np.arange(3000) / fs
    >>> trunk = np.random.default_rng(0).standard_normal(t.size)
    >>> pack = pack_acceleration(trunk, fs, 3.5, 20.0, 1000.0)
    >>> r = identify_time(trunk, pack, fs, 3.5)
    >>> round(r.k, 3), round(r.c, 4)
    (1000.0, 20.0)
    """

    method: str
    m: float
    k: float
    c: float
    covariance: np.ndarray
    dof: int
    interval_method: str
    band: tuple
    coherence: float
    residual: float
    condition: float
    n_samples: int
    fs: float
    trunk_noise: float = 0.0
    notes: tuple = field(default=())
    fitted: np.ndarray | None = field(default=None, repr=False)
    jacobian_covariance: np.ndarray | None = field(default=None, repr=False)

    @property
    def suspension(self) -> Suspension:
        return Suspension(self.m, self.c, self.k)

    @property
    def f_n(self) -> float:
        """Undamped natural frequency sqrt(k / m) / (2 pi), Hz."""
        return math.sqrt(self.k / self.m) / (2.0 * math.pi)

    @property
    def zeta(self) -> float:
        """Damping ratio c / (2 sqrt(k m))."""
        return self.c / (2.0 * math.sqrt(self.k * self.m))

    def _log_gradient(self, name):
        # ln f_n = (ln k - ln m) / 2 - ln 2 pi and ln zeta = ln c - (ln k + ln m) / 2 - ln 2
        return {"k": (1.0, 0.0), "c": (0.0, 1.0), "f_n": (0.5, 0.0), "zeta": (-0.5, 1.0)}[name]

    def log_se(self, name: str) -> float:
        """Standard error of ln(`name`), `name` one of `PARAMETERS` (a relative standard error)."""
        check.choice("name", name, PARAMETERS)
        g = np.array(self._log_gradient(name))
        return float(np.sqrt(g @ self.covariance @ g))

    def se(self, name: str) -> float:
        """Standard error of `name` (delta method: the value times `log_se`)."""
        return getattr(self, name) * self.log_se(name)

    def interval(self, name: str) -> tuple:
        """The `CONFIDENCE` interval of `name` ("k", "c", "f_n" or "zeta"), symmetric in its logarithm."""
        q = stats.t.ppf(0.5 + CONFIDENCE / 2.0, self.dof)
        value, half = getattr(self, name), q * self.log_se(name)
        return value * math.exp(-half), value * math.exp(half)

    def covers(self, name: str, value: float) -> bool:
        lo, hi = self.interval(name)
        return bool(lo <= value <= hi)

    def __repr__(self) -> str:
        parts = []
        for name, unit in (("k", "N/m"), ("c", "N s/m"), ("f_n", "Hz"), ("zeta", "")):
            lo, hi = self.interval(name)
            parts.append(f"{name} = {getattr(self, name):.4g} [{lo:.4g}, {hi:.4g}]{' ' + unit if unit else ''}")
        return f"Identification({self.method}: " + ", ".join(parts) + ")"


# -- input checks --------------------------------------------------------------------------

def _signal(name, value):
    arr = check.as_real_array(name, value)
    if arr.ndim != 1:
        raise ValueError(f"`{name}` must be a 1-D array of samples, got shape {arr.shape}")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise ValueError(f"`{name}` must be finite, got {arr[bad[0]].item()!r} at sample {int(bad[0])} "
                         f"({bad.size} non-finite samples in all): fill or cut the gap first")
    return arr


def _prepare(trunk, pack, fs, m):
    """Checked, mean-free trunk and pack accelerations, fs and m."""
    m = float(check.positive("m", m)) if np.ndim(m) == 0 else None
    if m is None:
        raise ValueError("`m` must be one number, the pack's mass in kg")
    if isinstance(trunk, SampledTrunk):
        times = check.time_grid(trunk.t, evenly_spaced=True, name="trunk.t")
        fs_trunk = (times.size - 1) / (times[-1] - times[0])
        if fs is None:
            fs = fs_trunk
        elif abs(float(check.positive("fs", fs)) - fs_trunk) > 1e-9 * fs_trunk:
            raise ValueError(f"`fs` = {fs!r} Hz does not match the trunk signal's sampling, {fs_trunk!r} Hz")
        trunk = trunk.acceleration(times)
    if fs is None:
        raise TypeError("`fs`, the sampling rate in Hz, is needed when the trunk signal is an array")
    fs = float(check.positive("fs", fs))
    u, y = _signal("trunk", trunk), _signal("pack", pack)
    if u.size != y.size:
        raise ValueError(f"`trunk` has {u.size} samples but `pack` has {y.size}: the two must be "
                         f"sampled together, at the same rate and over the same time")
    if u.size < 64:
        raise ValueError(f"the record holds {u.size} samples; at least 64 are needed")
    u, y = u - u.mean(), y - y.mean()
    if not np.any(u) or not np.any(y):
        raise ValueError(f"the {'trunk' if not np.any(u) else 'pack'} signal is constant: nothing moves it")
    f, p = signal.welch(u, fs, nperseg=min(u.size, 512))
    dominant = float(f[1:][np.argmax(p[1:])])
    periods = u.size / fs * dominant
    if periods < MIN_PERIODS:
        raise ValueError(
            f"the record lasts {u.size / fs:.3g} s, {periods:.3g} periods of the trunk signal's dominant "
            f"frequency {dominant:.3g} Hz; at least {MIN_PERIODS} periods are needed "
            f"({MIN_PERIODS / dominant:.3g} s)")
    return u, y, fs, m


def _noise(trunk_noise):
    if trunk_noise is None:
        return 0.0
    return float(check.nonnegative("trunk_noise", trunk_noise))


def _default_nperseg(n):
    # at least 8 segments with 50 % overlap, at most 512 samples (10 s at 50 Hz)
    return int(min(512, 2 ** math.floor(math.log2(max(n // 4, 16)))))


# -- transfer function ------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class TransferEstimate:
    """The H1 estimate of the transfer function pack/trunk acceleration.

    Attributes
    ----------
    frequency : ndarray, shape (nf,)
        Hz, 0 to fs / 2.
    h : ndarray of complex, shape (nf,)
        H1 = P_ty / P_tt (P_tt with the trunk noise power taken off, when given).
    coherence : ndarray, shape (nf,)
        |P_ty|^2 / (P_tt P_yy), between 0 and 1.
    trunk_psd : ndarray, shape (nf,)
        One-sided PSD of the trunk acceleration, (m/s^2)^2 / Hz.
    n_averages : int
        Number of Welch segments averaged.
    """

    frequency: np.ndarray
    h: np.ndarray
    coherence: np.ndarray
    trunk_psd: np.ndarray
    n_averages: int

    def relative_error(self):
        """Random error of |H1| relative to |H| (one standard deviation), ``sqrt(1 - g^2) / (|g| sqrt(2 n))``.

        Bendat & Piersol (2010), Ch. 9; also the standard deviation of the phase in rad.
        """
        g2 = np.clip(self.coherence, 1e-12, 1.0)
        return np.sqrt((1.0 - g2) / (2.0 * self.n_averages * g2))


def transfer_function(trunk, pack, fs=None, *, nperseg=None, window="hann", trunk_noise=None) -> TransferEstimate:
    """Welch estimate of the transfer function pack/trunk acceleration, with its coherence.

    Parameters
    ----------
    trunk, pack : array_like, shape (n,)
        Vertical accelerations of the trunk and the pack, m/s^2, sampled
        together (or `trunk` a `SampledTrunk` on an even grid, then `fs` may
        be left out). Means are removed.
    fs : float
        Sampling rate, Hz.
    nperseg : int, optional
        Welch segment length (default: a power of two, a quarter of the
        record or less, at most 512).
    window : str, optional
        Welch window (default Hann; ``"boxcar"`` with `nperseg` a whole
        number of periods suits a periodic excitation).
    trunk_noise : float, optional
        Standard deviation of the trunk sensor's white noise, m/s^2; its
        power is taken off the trunk's spectrum, which removes the bias of H1.

    Returns
    -------
    TransferEstimate
    """
    u, y, fs, _ = _prepare(trunk, pack, fs, 1.0)
    sigma = _noise(trunk_noise)
    nperseg = _default_nperseg(u.size) if nperseg is None else check.positive_int("nperseg", nperseg)
    if nperseg > u.size:
        raise ValueError(f"`nperseg` = {nperseg} is longer than the record, {u.size} samples")
    kw = dict(fs=fs, window=window, nperseg=nperseg, detrend="constant")
    f, ptt = signal.welch(u, **kw)
    _, pyy = signal.welch(y, **kw)
    _, pty = signal.csd(u, y, **kw)
    # white noise of variance sigma^2 has the one-sided density 2 sigma^2 / fs
    ptt_clean = ptt - 2.0 * sigma**2 / fs
    usable = ptt_clean > 0.1 * ptt
    with np.errstate(divide="ignore", invalid="ignore"):
        h = np.where(usable, pty / np.where(usable, ptt_clean, 1.0), np.nan)
        coherence = np.where(ptt * pyy > 0, np.abs(pty) ** 2 / (ptt * pyy), 0.0)
    step = nperseg - nperseg // 2
    n_averages = (u.size - nperseg) // step + 1
    return TransferEstimate(f, h, np.clip(coherence, 0.0, 1.0), ptt, n_averages)


def _gain(m, c, k, w):
    return (k + 1j * c * w) / (k - m * w * w + 1j * c * w)


def _linear_start(h, w, m, weights):
    """k, c from the multiplied-out fit, iterated with Sanathanan-Koerner weights."""
    k = c = None
    for _ in range(5):
        scale = weights if k is None else weights / np.abs(k - m * w * w + 1j * c * w)
        a = np.column_stack([(h - 1.0), 1j * w * (h - 1.0)]) * scale[:, None]
        b = m * w * w * h * scale
        A = np.vstack([a.real, a.imag])
        rhs = np.concatenate([b.real, b.imag])
        k, c = np.linalg.lstsq(A, rhs, rcond=None)[0]
        if k <= 0:
            raise ValueError("no positive stiffness fits the transfer function: the pack signal does not "
                             "follow the trunk's as a spring-mass system would (swapped signals?)")
        c = max(c, 1e-6 * 2.0 * math.sqrt(k * m))
    return float(k), float(c)


def _check_band(result_k, m, f, psd, notes):
    f_n = math.sqrt(result_k / m) / (2.0 * math.pi)
    near = (f >= f_n / 2.0) & (f <= 2.0 * f_n)
    share = float(psd[near].sum() / psd[1:].sum()) if psd[1:].sum() > 0 else 0.0
    if share < MIN_BAND_POWER:
        notes.append(f"the trunk signal puts {100 * share:.2g} % of its power between f_n / 2 and 2 f_n "
                     f"({f_n / 2:.3g} to {2 * f_n:.3g} Hz): the band around the natural frequency is not "
                     f"excited, so k and c are poorly determined")


def _finish(method, m, k, c, cov, dof, interval_method, band, coherence, residual, condition, n, fs,
            sigma, notes, fitted=None, jacobian_covariance=None):
    r = Identification(method, m, k, c, cov, dof, interval_method, band, coherence, residual, condition,
                       n, fs, sigma, tuple(notes))
    for name in ("k", "c"):
        lo, hi = r.interval(name)
        if hi - lo > getattr(r, name):
            notes.append(f"the {100 * CONFIDENCE:g} % interval of {name}, {lo:.3g} to {hi:.3g}, is wider "
                         f"than the estimate {getattr(r, name):.3g}: the record does not determine {name}")
    for note in notes:
        warnings.warn(note, IdentificationWarning, stacklevel=3)
    return Identification(method, m, k, c, _frozen(cov), dof, interval_method, band, coherence, residual, condition,
                          n, fs, sigma, tuple(notes), _frozen(fitted), _frozen(jacobian_covariance))


def _frozen(arr):
    if arr is None:
        return None
    arr = np.array(arr, float)
    arr.flags.writeable = False
    return arr


def identify_frequency(trunk, pack, fs=None, m=None, *, min_coherence=0.5, band=None, nperseg=None,
                       window="hann", trunk_noise=None) -> Identification:
    """k and c from the H1 transfer function, fitted where the coherence is high.

    Parameters
    ----------
    trunk, pack : array_like, shape (n,)
        Vertical accelerations, m/s^2, sampled together (`trunk` may be a
        `SampledTrunk` on an even grid). At least `MIN_PERIODS` periods of
        the trunk's dominant frequency. Means are removed.
    fs : float
        Sampling rate, Hz.
    m : float
        The pack's mass, kg, > 0.
    min_coherence : float, optional
        Bins with a lower coherence are left out (default 0.5).
    band : (float, float), optional
        Restrict the fit to these frequencies, Hz.
    nperseg, window, trunk_noise
        As in `transfer_function`.

    Returns
    -------
    Identification
        With the covariance of the weighted fit: the variance of each bin
        from its coherence (`TransferEstimate.relative_error`), scaled by the
        fit's reduced chi-square. Neighbouring Welch bins are correlated
        (overlapping windows), so these intervals are indicative; the
        calibrated ones are `identify_time`'s.

    Raises
    ------
    ValueError
        For bad input (named), or when fewer than four bins reach
        `min_coherence`.
    """
    if m is None:
        raise TypeError("`m`, the pack's mass in kg, is needed")
    u, y, fs, m = _prepare(trunk, pack, fs, m)
    min_coherence = check.fraction("min_coherence", min_coherence)
    est = transfer_function(u, y, fs, nperseg=nperseg, window=window, trunk_noise=trunk_noise)
    f = est.frequency
    sel = (f > 0) & (f <= NYQUIST_FRACTION * fs / 2) & (est.coherence >= min_coherence) & np.isfinite(est.h)
    if band is not None:
        lo, hi = (float(x) for x in check.nonnegative("band", band))
        if not lo < hi:
            raise ValueError(f"`band` must be (low, high) with low < high, got {band!r}")
        sel &= (f >= lo) & (f <= hi)
    if sel.sum() < 4:
        raise ValueError(
            f"only {int(sel.sum())} frequency bins reach the coherence {min_coherence:g} (highest "
            f"{float(est.coherence[1:].max()):.3g}): trunk and pack do not share a band of motion "
            f"(are they from the same walk, sampled together?)")
    fb, h, w = f[sel], est.h[sel], 2.0 * np.pi * f[sel]
    rel = est.relative_error()[sel]
    sd = np.maximum(rel * np.abs(h), 1e-12 * np.abs(h).max())
    k0, c0 = _linear_start(h, w, m, 1.0 / sd)

    def residual(theta):
        e = (h - _gain(m, math.exp(theta[1]), math.exp(theta[0]), w)) / sd
        return np.concatenate([e.real, e.imag])

    sol = optimize.least_squares(residual, np.log([k0, c0]), method="lm", xtol=1e-14, ftol=1e-14)
    jac = _jacobian(residual, sol.x)
    r = residual(sol.x)
    dof = r.size - 2
    s2 = float(r @ r) / dof
    cov = s2 * np.linalg.inv(jac.T @ jac)
    k, c = (float(x) for x in np.exp(sol.x))
    model = _gain(m, c, k, w)
    notes = []
    _check_band(k, m, f, est.trunk_psd, notes)
    return _finish("frequency", m, k, c, cov, dof,
                   "Jacobian of the weighted transfer-function fit, bin variances from the coherence",
                   (float(fb[0]), float(fb[-1])), float(est.coherence[sel].mean()),
                   float(np.sqrt(np.mean(np.abs(h - model) ** 2) / np.mean(np.abs(h) ** 2))),
                   float(np.linalg.cond(jac)), u.size, fs, _noise(trunk_noise), notes)


def _coherent_band(est, min_coherence, fs):
    """(band, mean coherence) of the bins reaching `min_coherence`; (nan, nan) and the highest if none."""
    f = est.frequency
    sel = (f > 0) & (f <= NYQUIST_FRACTION * fs / 2) & (est.coherence >= min_coherence)
    if not sel.any():
        return (math.nan, math.nan), float(est.coherence[1:].max())
    return (float(f[sel][0]), float(f[sel][-1])), float(est.coherence[sel].mean())


def _hessian(fun, theta, step=1e-3):
    """Central second differences of a scalar function of ln k, ln c (truncation ~1e-6 relative)."""
    h = np.zeros((2, 2))
    f0 = fun(theta)
    e = np.eye(2) * step
    for i in range(2):
        h[i, i] = (fun(theta + e[i]) - 2.0 * f0 + fun(theta - e[i])) / step**2
    h[0, 1] = h[1, 0] = (fun(theta + e[0] + e[1]) - fun(theta + e[0] - e[1]) - fun(theta - e[0] + e[1])
                         + fun(theta - e[0] - e[1])) / (4.0 * step**2)
    return h


def _jacobian(fun, theta, step=1e-6):
    """Central differences in ln k, ln c (the residuals are smooth, so 1e-6 leaves ~1e-10 error)."""
    cols = []
    for i in range(theta.size):
        d = np.zeros_like(theta)
        d[i] = step
        cols.append((fun(theta + d) - fun(theta - d)) / (2 * step))
    return np.column_stack(cols)


# -- time domain -------------------------------------------------------------------------------

def _spline_coefficients(u, fs):
    """Power-series coefficients (4, n - 1) of the not-a-knot cubic spline of the samples, s^0 first."""
    spline = CubicSpline(np.arange(u.size) / fs, u)
    return spline.c[::-1]


def _step_maps(m, c, k, h):
    """Transition matrix Phi = e^{A h} and the input maps Gamma_j of the powers s^j, exactly.

    Van Loan's block exponential: the state (z, z') is driven by w0 of the chain
    w0' = w1, w1' = w2, w2' = w3, w3' = 0, which starting from w_j = 1 traces s^j / j!.
    """
    M = np.zeros((6, 6))
    M[0, 1] = 1.0
    M[1, 0], M[1, 1], M[1, 2] = -k / m, -c / m, -1.0
    M[2, 3] = M[3, 4] = M[4, 5] = 1.0
    E = linalg.expm(M * h)
    return E[:2, :2], E[:2, 2:] * np.array([1.0, 1.0, 2.0, 6.0])


def _simulate(coef, h, m, c, k, x0=(0.0, 0.0)):
    """(z, z') at the samples of the spline with coefficients `coef`, from the state `x0`."""
    phi, gamma = _step_maps(m, c, k, h)
    d = gamma @ coef
    # x_{n+1} = Phi x_n + d_n as two second-order recursions; x0 enters as a first input
    drive = np.concatenate([np.asarray(x0, float)[:, None], d, np.zeros((2, 1))], axis=1)
    a = [1.0, -(phi[0, 0] + phi[1, 1]), phi[0, 0] * phi[1, 1] - phi[0, 1] * phi[1, 0]]
    z = signal.lfilter([0.0, 1.0, -phi[1, 1]], a, drive[0]) + signal.lfilter([0.0, 0.0, phi[0, 1]], a, drive[1])
    v = signal.lfilter([0.0, 0.0, phi[1, 0]], a, drive[0]) + signal.lfilter([0.0, 1.0, -phi[0, 0]], a, drive[1])
    return z[1:], v[1:]


def pack_acceleration(trunk, fs, m, c, k, z0=0.0, v0=0.0):
    """The pack's acceleration x'' on a sampled trunk, by the exact discretisation of the model.

    The trunk acceleration is interpolated by the not-a-knot cubic spline of
    its samples (as `backpack.SampledTrunk` does), and the linear model is
    stepped exactly over each sample interval: the transition matrix and
    the response to each power of time within the interval come from one
    matrix exponential (Van Loan 1978), and the recursion runs in
    `scipy.signal.lfilter`. It agrees with
    ``simulate_base(Suspension(m, c, k), t, SampledTrunk(t, trunk, kind="acceleration"), method="scipy")``
    to that solver's tolerance (checked in the tests), at about a
    thousandth of its cost.

    Parameters
    ----------
    trunk : array_like, shape (n,)
        Trunk acceleration samples, m/s^2, at the rate `fs` (Hz).
    m, c, k : float
        The suspension (kg, N s/m, N/m), one design.
    z0, v0 : float, optional
        Relative displacement (m) and velocity (m/s) at the first sample.

    Returns
    -------
    ndarray, shape (n,)
        x'' = -(k z + c z') / m, m/s^2.

    References
    ----------
    Van Loan, C. F. (1978). Computing integrals involving the matrix
    exponential. IEEE Trans. Autom. Control 23(3), 395-404.
    doi:10.1109/TAC.1978.1101743

    Examples
    --------
    >>> import numpy as np
    >>> from backpack.identify import pack_acceleration
    >>> t = np.arange(2000) / 50.0
    >>> x = pack_acceleration(np.sin(2 * np.pi * 0.2 * t), 50.0, 3.5, 20.0, 3000.0)
    >>> round(float(np.abs(x[1000:]).max()), 3)     # far below resonance: the transmissibility, 1.002
    1.002
    """
    u = _signal("trunk", trunk)
    if u.size < 4:
        raise ValueError(f"`trunk` must hold at least 4 samples for a cubic spline, got {u.size}")
    fs = float(check.positive("fs", fs))
    s = Suspension(m, c, k)
    if s.shape:
        raise ValueError("`m`, `c` and `k` must be single numbers here: one design at a time")
    z, v = _simulate(_spline_coefficients(u, fs), 1.0 / fs, s.m, s.c, s.k,
                     (float(check.finite("z0", z0)), float(check.finite("v0", v0))))
    return -(s.k * z + s.c * v) / s.m


class _OutputError:
    """Residuals of the output-error fit in ln k, ln c, the nuisance parameters projected out."""

    def __init__(self, u, y, fs, m):
        self.coef, self.y, self.h, self.m, self.n = _spline_coefficients(u, fs), y, 1.0 / fs, m, y.size
        self._zero = np.zeros_like(self.coef)

    def _output(self, coef, c, k, x0=(0.0, 0.0)):
        z, v = _simulate(coef, self.h, self.m, c, k, x0)
        return -(k * z + c * v) / self.m

    def simulate(self, theta):
        """Forced output and the basis of the nuisance terms (free responses, offset), shape (n, 3)."""
        k, c = np.exp(theta)
        basis = np.column_stack([self._output(self._zero, c, k, (1.0, 0.0)),
                                 self._output(self._zero, c, k, (0.0, 1.0)), np.ones(self.n)])
        return self._output(self.coef, c, k), basis

    def fitted(self, theta):
        g, basis = self.simulate(theta)
        beta = np.linalg.lstsq(basis, self.y - g, rcond=None)[0]
        return g + basis @ beta

    def residual(self, theta):
        return self.y - self.fitted(theta)

    def grid_start(self):
        """The best (k, c) of a coarse grid of f_n (0.3 Hz to 0.4 fs) and zeta, by the forced output alone."""
        best = (np.inf, None)
        for f_n in np.geomspace(0.3, 0.4 / self.h, 32):
            k = self.m * (2.0 * np.pi * f_n) ** 2
            for zeta in (0.03, 0.1, 0.3, 1.0):
                c = 2.0 * zeta * math.sqrt(k * self.m)
                r = self.y - self._output(self.coef, c, k)
                cost = float(r @ r) - r.sum() ** 2 / self.n
                if cost < best[0]:
                    best = (cost, (k, c))
        return best[1]

    def noise_gain(self, theta):
        """Sum of squares of the model's response to a unit sample of trunk acceleration, (1/1)."""
        k, c = np.exp(theta)
        zeta_w = c / (2.0 * self.m)
        # long enough for the impulse response to decay below 1e-8 of its peak, both sides of it
        half = int(min(max(64, math.ceil(20.0 / (zeta_w * self.h))), 20000))
        impulse = np.zeros(2 * half + 1)
        impulse[half] = 1.0
        g = self._output(_spline_coefficients(impulse, 1.0 / self.h), c, k)
        return float(g @ g)


def identify_time(trunk, pack, fs=None, m=None, *, start=None, trunk_noise=None, n_blocks=None,
                  min_coherence=0.5) -> Identification:
    """k and c by output error: simulate the pack on the measured trunk, fit its acceleration.

    Parameters
    ----------
    trunk, pack : array_like, shape (n,)
        Vertical accelerations, m/s^2, sampled together (`trunk` may be a
        `SampledTrunk` on an even grid). At least `MIN_PERIODS` periods of
        the trunk's dominant frequency. Means are removed.
    fs : float
        Sampling rate, Hz.
    m : float
        The pack's mass, kg, > 0.
    start : Suspension or (k, c), optional
        Starting point; default: the best of a coarse grid of f_n and zeta.
    trunk_noise : float, optional
        Standard deviation of the trunk sensor's white noise, m/s^2. Given,
        the fit is bias-compensated for it; without it, a noisy trunk signal
        biases k and c (see the module notes).
    n_blocks : int, optional
        Blocks of the sandwich covariance. Default: as many as fit
        `BLOCK_DECAY_TIMES` decay times 2 m / c of the fitted pack each,
        between `MIN_BLOCKS` and `N_BLOCKS`; a lightly damped pack on a short
        record gets few blocks and so wide intervals.
    min_coherence : float, optional
        The coherence that defines the `band` reported in the diagnostics.

    Returns
    -------
    Identification
        Intervals from the block sandwich covariance with Student's t on
        ``n_blocks - 1`` degrees of freedom.

    Raises
    ------
    ValueError, TypeError
        For bad input, named in the message.
    """
    if m is None:
        raise TypeError("`m`, the pack's mass in kg, is needed")
    u, y, fs, m = _prepare(trunk, pack, fs, m)
    sigma = _noise(trunk_noise)
    if n_blocks is not None:
        n_blocks = check.positive_int("n_blocks", n_blocks)
        if not 2 <= n_blocks <= u.size // 32:
            raise ValueError(f"`n_blocks` must be between 2 and {u.size // 32} for {u.size} samples, got {n_blocks}")
    problem = _OutputError(u, y, fs, m)
    if start is None:
        k0, c0 = problem.grid_start()
    elif isinstance(start, Suspension):
        k0, c0 = float(start.k), float(start.c)
    else:
        k0, c0 = (float(x) for x in check.positive("start", start))
    sol = optimize.least_squares(problem.residual, np.log([k0, c0]), method="lm", xtol=1e-13, ftol=1e-13)
    theta = sol.x
    jac, r = _jacobian(problem.residual, theta), problem.residual(theta)
    if not (np.all(np.isfinite(theta)) and np.all(np.isfinite(jac)) and np.linalg.cond(jac) < 1e10):
        raise ValueError(
            f"the output-error fit ended at k = {math.exp(theta[0]):.3g} N/m, c = {math.exp(theta[1]):.3g} N s/m, "
            f"where the pack's response does not determine them: the record does not excite the suspension "
            f"(or the signals are not trunk and pack of one walk)")
    notes = []

    def cost(th):
        r_ = problem.residual(th)
        return float(r_ @ r_) - (sigma**2 * problem.n * problem.noise_gain(th) if sigma > 0 else 0.0)

    def compensation_gradient(th):
        if sigma == 0:
            return np.zeros(2)
        return sigma**2 * problem.n * _jacobian(lambda x: np.atleast_1d(problem.noise_gain(x)), th, 1e-4)[0]

    if sigma > 0:
        # bias compensation: minimise |r|^2 - C with C = n sigma^2 |g|^2, by Newton steps from the
        # plain fit, with the full Hessian: the input noise in r makes r . r'' matter (it cancels
        # against part of C''), so the Gauss-Newton J^T J alone would misstate the curvature
        plain = theta, jac, r
        for _ in range(8):
            hess = _hessian(cost, theta)
            if np.linalg.eigvalsh(hess)[0] <= 0:
                break
            step = -np.linalg.solve(hess, 2.0 * jac.T @ r - compensation_gradient(theta))
            # damped: at most a quarter in ln k or ln c per step
            theta = theta + step * min(1.0, 0.25 / np.max(np.abs(step)))
            jac, r = _jacobian(problem.residual, theta), problem.residual(theta)
            if np.max(np.abs(step)) < 1e-9:
                break
        hess = _hessian(cost, theta)
        if np.linalg.eigvalsh(hess)[0] <= 0 or np.max(np.abs(theta - plain[0])) > 1.0:
            theta, jac, r = plain
            sigma_used = 0.0
            notes.append("the bias compensation for the trunk noise did not converge (the noise swamps the "
                         "band around f_n); the estimate is the plain output-error fit, biased by that noise")
            hess = _hessian(lambda th: float(problem.residual(th) @ problem.residual(th)), theta)
        else:
            sigma_used = sigma
    else:
        sigma_used = 0.0
        hess = _hessian(cost, theta)
    if np.linalg.eigvalsh(hess)[0] <= 0:
        hess = 2.0 * jac.T @ jac             # Gauss-Newton, positive by the rank check above
    grad_c = compensation_gradient(theta) if sigma_used > 0 else np.zeros(2)
    if n_blocks is None:
        decay = 2.0 * m / math.exp(theta[1])
        n_blocks = int(np.clip(u.size / fs // (BLOCK_DECAY_TIMES * decay), MIN_BLOCKS, N_BLOCKS))
    edges = np.linspace(0, u.size, n_blocks + 1).round().astype(int)
    # each block's share of the gradient of the cost (halved), the compensation shared out evenly
    scores = np.array([jac[a:b].T @ r[a:b] for a, b in zip(edges[:-1], edges[1:])])
    scores -= 0.5 * grad_c / n_blocks
    scores -= scores.mean(axis=0)
    bread = np.linalg.inv(0.5 * hess)
    cov = bread @ (scores.T @ scores * n_blocks / (n_blocks - 1)) @ bread
    k, c = (float(x) for x in np.exp(theta))
    f = np.fft.rfftfreq(u.size, 1.0 / fs)
    _check_band(k, m, f, np.abs(np.fft.rfft(u)) ** 2, notes)
    return _finish("time", m, k, c, cov, n_blocks - 1,
                   f"block sandwich over {n_blocks} contiguous blocks, Student t with {n_blocks - 1} "
                   f"degrees of freedom" + (", bias-compensated for the trunk noise" if sigma_used > 0 else ""),
                   *_coherent_band(transfer_function(u, y, fs, trunk_noise=trunk_noise), min_coherence, fs),
                   float(np.sqrt(np.mean(r**2) / np.mean(y**2))),
                   float(np.linalg.cond(jac)), u.size, fs, sigma_used, notes, y - r,
                   float(r @ r) / (u.size - 5) * np.linalg.inv(jac.T @ jac))
