"""Is the linear model right? Tests of the output-error residual for what a linear suspension cannot produce.

Each test asks whether the residual r of the fit follows a regressor that a
particular departure from the linear model would add to the pack's
acceleration, to first order in that departure: a Lagrange-multiplier
(score) test. The regressor and the residual are prefiltered as the fit is
(`noise.Whitening`), and the regressor is made orthogonal to the fit's
Jacobian and nuisance terms (what the fit itself can absorb); its
coefficient is the size of the departure; its standard error comes from the
intervals' contiguous blocks, corrected for the residual's leverage as the
intervals' are (`sandwich.bell_mccaffrey`), with Student's t on
Satterthwaite's degrees of freedom (`block_regression`).

1. `CubicStiffness`: a spring k z + k3 z^3 changes the pack's acceleration
   by (k3 / m) s(t), s the linear model's response to the input z^3 (z the
   fitted stretch) minus z^3 itself (the spring force's direct share of
   x'' = -(k z + c z' + k3 z^3) / m). Flagged when p < `NONLINEAR_P`.
2. `AmplitudeDependence`: do the record's high-amplitude stretches follow
   another k and c than its low-amplitude ones? The samples are split at the
   median of the stretch's local RMS (a Hann window of `AMPLITUDE_WINDOW`
   seconds); the regressors are the Jacobian's columns of ln k and ln c
   times +1/2 on the high half and -1/2 on the low one, so that their
   coefficients are the differences of ln k and ln c between the halves (one
   Gauss-Newton step from the fit: the two halves' f_n and zeta). A
   stiffening spring gives the high half the higher f_n. Flagged when the
   smaller of the two p-values, doubled (Bonferroni), is below `AMPLITUDE_P`.
3. `HarmonicDistortion`: the terms of a restoring force polynomial in z and
   z' up to the third degree, besides the linear ones and k3 z^3, that a pack
   strap or damper plausibly has (`DISTORTION_TERMS`: an asymmetric spring z^2,
   z z', quadratic damping z'|z'| and cubic damping z'^3), each filtered
   through the fitted model as the cubic term is. Their responses carry power
   at the input's harmonics and intermodulation products that the linear model
   cannot produce from the trunk's motion (the restoring-force view of Masri &
   Caughey 1979; Worden & Tomlinson 2001, Ch. 6). Flagged when the smallest
   p-value times the number of terms (Bonferroni) is below `DISTORTION_P`.

Errors in variables. The regressors are made of the stretch of the noisy
trunk record, and the same noise, filtered by the model, is in the residual:
on a correct model their product has a mean, proportional to the record's
length, which made the tests flag linear packs at low SNR. Each test takes
off that expected share (`noise_bias`, from the model's impulse responses,
the trunk noise's density the fit compensated and the prefilter), and that
of the fit's own columns, which the bias compensation sets.

Whiteness is not tested, on purpose. The residual of a correct model is the
pack sensor's noise minus the trunk sensor's noise filtered by the model
(errors in variables): it is coloured, with the model's resonance, however
right the model is, so a plain whiteness test (Ljung & Box 1978) rejects a
correct model on any record with trunk noise. `ljung_box` computes that test
on the residual as fitted, before the prefilter, so that the result can show
it (`Diagnostics.ljung_box_p`, reported and never flagged); after the
prefilter, which is fitted to that residual's colour, the residual is white
by construction.

The family-wise false-alarm rate of the three flagged tests on a linear pack
is at most the sum of their levels (Bonferroni), `FAMILY_P`, when the block
t tests hold their levels; with fewer than `MIN_CHECK_BLOCKS` blocks no check
flags (`Diagnostics.conclusive`); `diagnose` runs all of them on one fit. The
benchmark measures the rate under white and coloured sensor noise
(`tests/benchmark_identify.py`, `check_false_alarms`, which fails above the count
that tells 1 % from 2.4 %), and the power against a cubic spring.

References
----------
.. [1] Masri, S. F. & Caughey, T. K. (1979). A nonparametric identification
   technique for nonlinear dynamic problems. J. Appl. Mech. 46(2), 433-447.
   doi:10.1115/1.3424568
.. [2] Worden, K. & Tomlinson, G. R. (2001). Nonlinearity in Structural
   Dynamics: Detection, Identification and Modelling. IOP Publishing.
   doi:10.1201/9780429138331
.. [3] Cameron, A. C. & Miller, D. L. (2015). A practitioner's guide to
   cluster-robust inference. J. Human Resources 50(2), 317-372.
   doi:10.3368/jhr.50.2.317
.. [4] Ljung, G. M. & Box, G. E. P. (1978). On a measure of lack of fit in
   time series models. Biometrika 65(2), 297-303. doi:10.1093/biomet/65.2.297
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import special, stats

from ...core.model import Suspension
from .sandwich import bell_mccaffrey_blocks, block_edges, satterthwaite

__all__ = ["AMPLITUDE_P", "AMPLITUDE_WINDOW", "DISTORTION_P", "DISTORTION_TERMS", "FAMILY_P", "FILTER_EFFECT",
           "FILTER_MIN_EFFECT", "FILTER_ORDERS", "FILTER_P", "LJUNG_BOX_LAGS", "MIN_CHECK_BLOCKS", "NONLINEAR_P",
           "AmplitudeDependence", "CubicStiffness", "Diagnostics", "FilterMismatch", "HarmonicDistortion", "NoiseBias",
           "block_regression", "block_regressions", "diagnose", "ljung_box", "local_rms", "noise_bias"]

#: the family-wise false-alarm rate of the three tests on a linear pack, split evenly among them (Bonferroni)
FAMILY_P = 0.01
#: two-sided p-value of the cubic-spring test below which the linear model is flagged
NONLINEAR_P = FAMILY_P / 3
#: Bonferroni p-value of the amplitude-dependence test below which the linear model is flagged
AMPLITUDE_P = FAMILY_P / 3
#: Bonferroni p-value of the harmonic-distortion test below which the linear model is flagged
DISTORTION_P = FAMILY_P / 3
#: the fewest blocks with which a check may flag: Student's t on blocks - 1 degrees of freedom calibrates a
#: block (cluster-robust) test only roughly when the blocks are few and unequal (Cameron & Miller 2015,
#: Sec. VI), and a lightly damped pack on a short record fits only 3-5 blocks of its decay times
MIN_CHECK_BLOCKS = 6
#: the (Hann) window of the stretch's local RMS that splits a record into its low- and high-amplitude
#: halves, s: many step periods, so that the split follows the gait's amplitude, neither its cycle nor the
#: trunk noise in the fitted stretch. That noise is in the residual too (errors in variables): a split that
#: follows it puts more of it into one half, and the test then reads its share of the residual as another
#: k and c. With 2 s the test flagged a linear soft pack (m 5 kg, k 300 N/m, zeta 0.2) at 10 dB in 8 of 40
#: runs; with 6 s in none, and a cubic spring's detection (by the other tests) is unchanged
AMPLITUDE_WINDOW = 6.0
#: the restoring-force terms of the harmonic-distortion test, as functions of the stretch z and its rate v,
#: with their derivatives in z and v (which carry the trunk noise into the regressor, `noise_bias`)
DISTORTION_TERMS = {
    "z^2": (lambda z, v: z * z, lambda z, v: 2.0 * z, lambda z, v: 0.0 * v),
    "z z'": (lambda z, v: z * v, lambda z, v: v, lambda z, v: z),
    "z'|z'|": (lambda z, v: v * np.abs(v), lambda z, v: 0.0 * z, lambda z, v: 2.0 * np.abs(v)),
    "z'^3": (lambda z, v: v**3, lambda z, v: 0.0 * z, lambda z, v: 3.0 * v * v),
}
#: lags of the plain Ljung-Box statistic reported for the residual
LJUNG_BOX_LAGS = 20
#: the relative filter check (`FilterMismatch`): the orders of the forced output's time derivatives it tests, its
#: Bonferroni level, and the effect on f_n or zeta, in standard errors, above which a rejection is a warning
FILTER_ORDERS = (2, 3, 4)
FILTER_P = 0.01
FILTER_EFFECT = 0.5
#: and the smallest relative effect on f_n or zeta that is a warning whatever the standard errors: a noise-free
#: record's standard errors are round-off, and a change of a thousandth is below anything a user acts on
FILTER_MIN_EFFECT = 1e-3


def block_regression(S, X, r, n_blocks, bias_s=None, bias_x=None):
    """Coefficients of the residual on the regressors `S`, made orthogonal to `X`, with corrected block t tests.

    `bias_s` (one per column of `S`) and `bias_x` (one per column of `X`)
    are the expected products of the columns with the residual of the true
    linear model, S^T r and X^T r, that the trunk noise gives them (errors in
    variables; None: none); their share is taken off the coefficients. The
    blocks' scores of the residual left by the coefficients give their
    covariance, corrected as the intervals' (`sandwich.bell_mccaffrey`, the
    design [X, S]).

    Returns
    -------
    coefficients : ndarray, shape (q,)
    covariance : ndarray, shape (q, q)
    p : ndarray, shape (q,)
        Two-sided p-values, Student's t on each coefficient's Satterthwaite
        degrees of freedom; 1 for a regressor that `X` absorbs whole.
    dof : ndarray, shape (q,)
    """
    S = np.asarray(S, float).reshape(r.size, -1)
    q = S.shape[1]
    expected = np.zeros(q) if bias_s is None else np.asarray(bias_s, float)
    basis, triangle = np.linalg.qr(X)
    return block_regressions(S, (basis, triangle), r, n_blocks, [np.arange(q)], expected, bias_x)[0][0]


def block_regressions(S, factors, r, n_blocks, groups, bias_s, bias_x=None):
    """`block_regression` of each group of `S`'s columns (a list of index arrays), the shared work done once.

    `factors` is (Q, R), the QR factorisation of the fit's design X; `bias_s`
    holds one expected product per column of `S`. Every block's products of
    the regressors with each other, with Q and with the residual are formed
    once; each group's test is then a matter of small matrices. Returns the
    groups' results and X^+ S, the regressors' coefficients on X's columns.
    """
    basis, triangle = factors
    coordinates = basis.T @ S
    S_perp = S - basis @ coordinates
    expected = np.asarray(bias_s, float).copy()
    # X^+ S = R^-1 Q^T S: the coefficients of S on X's columns
    on_design = np.linalg.solve(triangle, coordinates)
    if bias_x is not None:
        expected -= on_design.T @ bias_x
    edges = block_edges(r.size, n_blocks)
    blocks = list(zip(edges[:-1], edges[1:]))
    on_basis = np.stack([basis[a:b].T @ S_perp[a:b] for a, b in blocks])          # (blocks, r, q)
    grams = np.stack([S_perp[a:b].T @ S_perp[a:b] for a, b in blocks])            # (blocks, q, q)
    with_residual = np.stack([S_perp[a:b].T @ r[a:b] for a, b in blocks])         # (blocks, q)
    results = []
    for cols in groups:
        q = len(cols)
        G = grams[:, cols][:, :, cols]
        A = G.sum(axis=0)
        eigenvalues = np.diag(A) if q == 1 else np.linalg.eigvalsh(A)
        if not (np.all(np.diag(A) > 0) and eigenvalues.min() > 1e-12 * eigenvalues.max()):
            results.append((np.zeros(q), np.full((q, q), np.inf), np.ones(q), np.full(q, n_blocks - 1.0)))
            continue
        A_inv = np.linalg.inv(A)
        b = A_inv @ (with_residual[:, cols].sum(axis=0) - expected[cols])
        # each block's score of the residual that the coefficients leave, centred
        scores = with_residual[:, cols] - G @ b
        scores -= scores.mean(axis=0)
        # the test's own design [X, S]: S is orthogonal to X, so S L (L L^T = A^-1) extends X's orthonormal basis
        L = np.linalg.cholesky(A_inv)
        projected = np.concatenate([on_basis[:, :, cols], np.einsum("ji,gjk->gik", L, G)], axis=1)
        scale, gram = bell_mccaffrey_blocks(projected, G)
        cov = A_inv @ scale @ (scores.T @ scores) @ scale.T @ A_inv
        dof = np.array([satterthwaite(gram, scale.T @ A_inv[:, j]) for j in range(q)])
        sd = np.sqrt(np.clip(np.diag(cov), 0.0, None))
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(sd > 0, b / sd, np.inf)
        results.append((b, cov, 2.0 * special.stdtr(dof, -np.abs(t)), dof))
    return results, on_design


@dataclass(frozen=True)
class CubicStiffness:
    """The score test for a cubic spring term: estimate k3 (N/m^3), its t statistic, p-value and verdict.

    ``dof`` is the test's Satterthwaite degrees of freedom, ``blocks`` the
    record's blocks (no verdict with fewer than `MIN_CHECK_BLOCKS`).
    """

    k3: float
    t: float
    dof: float
    p_value: float
    relative_change: float      # k3 z_rms^2 / k: the spring's stiffening at the record's RMS stretch
    blocks: int = MIN_CHECK_BLOCKS

    @property
    def flagged(self) -> bool:
        return bool(self.p_value < NONLINEAR_P and self.blocks >= MIN_CHECK_BLOCKS)

    def note(self) -> str:
        kind = "stiffens" if self.k3 > 0 else "softens"
        return (f"the linear model does not fit: the residual follows a cubic spring term (k3 = {self.k3:.3g} N/m^3, "
                f"the spring {kind} by {100 * abs(self.relative_change):.2g} % at the RMS stretch; "
                f"p = {self.p_value:.2g} < {NONLINEAR_P:g}); k and c describe an average over the amplitudes")


@dataclass(frozen=True)
class AmplitudeDependence:
    """k and c of the record's low- and high-amplitude halves (one Gauss-Newton step from the fit), and the test.

    ``k_ratio`` and ``c_ratio`` are high over low; ``p_value`` is the
    Bonferroni p-value of the two (min of the two t tests' p, doubled).
    """

    rms_low: float               # RMS stretch of the low-amplitude half, m
    rms_high: float
    f_n_low: float               # Hz
    f_n_high: float
    zeta_low: float
    zeta_high: float
    k_ratio: float
    c_ratio: float
    dof: float
    p_value: float
    blocks: int = MIN_CHECK_BLOCKS

    @property
    def flagged(self) -> bool:
        return bool(self.p_value < AMPLITUDE_P and self.blocks >= MIN_CHECK_BLOCKS)

    def note(self) -> str:
        return (f"the linear model does not fit: the record's high-amplitude half (RMS stretch "
                f"{1e3 * self.rms_high:.3g} mm) has f_n = {self.f_n_high:.3g} Hz and zeta = {self.zeta_high:.3g}, "
                f"its low-amplitude half ({1e3 * self.rms_low:.3g} mm) f_n = {self.f_n_low:.3g} Hz and "
                f"zeta = {self.zeta_low:.3g} (p = {self.p_value:.2g} < {AMPLITUDE_P:g})")


@dataclass(frozen=True)
class HarmonicDistortion:
    """The restoring-force terms of `DISTORTION_TERMS`: each one's t statistic, and the Bonferroni p-value."""

    terms: tuple
    t: tuple
    dof: float
    p_value: float
    blocks: int = MIN_CHECK_BLOCKS

    @property
    def flagged(self) -> bool:
        return bool(self.p_value < DISTORTION_P and self.blocks >= MIN_CHECK_BLOCKS)

    @property
    def strongest(self) -> str:
        return self.terms[int(np.argmax(np.abs(self.t)))]

    def note(self) -> str:
        return (f"the linear model does not fit: the residual carries the harmonic distortion of a restoring-force "
                f"term {self.strongest} (p = {self.p_value:.2g} < {DISTORTION_P:g}, over the terms "
                f"{', '.join(self.terms)})")


@dataclass(frozen=True)
class FilterMismatch:
    """A relative filter between the two sensors beyond their gain and skew, and what it does to f_n and zeta.

    Two sensors' anti-alias filters that differ (cut-off, order) filter the
    pack's record relative to the trunk's by F_y / F_x. Its delay is the
    skew's share, which the fit estimates; what is left is, to first order,
    a sum of the forced output's time derivatives of orders 2 to 4
    (`FILTER_ORDERS`). Their coefficients are tested as the model checks'
    regressors are (``p_value``: the smallest of their p-values times their
    number), and their effect on the fit is one Gauss-Newton step with them:
    ``f_n_change`` and ``zeta_change``, relative, against the intervals'
    relative standard errors ``f_n_se`` and ``zeta_se``. Flagged (a warning)
    when the test rejects at `FILTER_P` and the effect on f_n or zeta exceeds
    `FILTER_EFFECT` standard errors and `FILTER_MIN_EFFECT`: the intervals
    leave the mismatch out.
    """

    t: tuple
    dof: float
    p_value: float
    f_n_change: float
    zeta_change: float
    f_n_se: float
    zeta_se: float
    blocks: int = MIN_CHECK_BLOCKS

    @property
    def flagged(self) -> bool:
        large = (abs(self.f_n_change) > max(FILTER_EFFECT * self.f_n_se, FILTER_MIN_EFFECT)
                 or abs(self.zeta_change) > max(FILTER_EFFECT * self.zeta_se, FILTER_MIN_EFFECT))
        return bool(self.p_value < FILTER_P and large and self.blocks >= MIN_CHECK_BLOCKS)

    def note(self) -> str:
        return (f"the two sensors filter the signals differently beyond their skew (their anti-alias filters differ): "
                f"the residual follows the relative filter's terms (p = {self.p_value:.2g} < {FILTER_P:g}), which would "
                f"move f_n by {100 * self.f_n_change:+.2g} % and zeta by {100 * self.zeta_change:+.2g} %, more than "
                f"{FILTER_EFFECT:g} of their standard errors; the intervals leave that out (record both with sensors "
                f"of one kind, or at a higher rate)")


@dataclass(frozen=True)
class Diagnostics:
    """The model checks of an output-error fit; `flagged` if any of the three tests rejects the linear model.

    ``ljung_box_p`` is the plain whiteness test of the residual as fitted,
    shown and never flagged: the residual of a correct model is coloured by
    the trunk noise filtered through it (the module's notes). ``filters`` is
    the check of the sensors' relative filter (`FilterMismatch`), a warning
    about the intervals, not about the suspension (it is not in `flagged`).
    """

    cubic: CubicStiffness
    amplitude: AmplitudeDependence
    distortion: HarmonicDistortion
    ljung_box_p: float
    n_blocks: int
    filters: FilterMismatch | None = None

    @property
    def tests(self) -> tuple:
        return (self.cubic, self.amplitude, self.distortion)

    @property
    def conclusive(self) -> bool:
        """Whether the record has the `MIN_CHECK_BLOCKS` blocks with which a check may flag."""
        return self.n_blocks >= MIN_CHECK_BLOCKS

    @property
    def flagged(self) -> bool:
        return any(test.flagged for test in self.tests)

    def notes(self) -> list:
        if not self.conclusive:
            return [f"the model checks are not conclusive on this record: it holds {self.n_blocks} blocks of the "
                    f"pack's decay times, and a check flags with {MIN_CHECK_BLOCKS} or more (a longer record, or a "
                    f"better damped pack); their p-values are shown, not judged"]
        notes = [test.note() for test in self.tests if test.flagged]
        if self.filters is not None and self.filters.flagged:
            notes.append(self.filters.note())
        return notes


@dataclass(frozen=True)
class NoiseBias:
    """What the trunk sensor's noise adds, on average, to the products of a model check's prefiltered regressors
    and the true model's prefiltered residual (errors in variables).

    A regressor made from the stretch z and its rate v of the noisy trunk
    carries the noise through phi_z dz + phi_v dv, filtered by F = G - 1;
    the residual carries it as -gain G e. Their expected product, summed over
    the record, is -gain^2 (C_z sum phi_z + C_v sum phi_v) with
    C_z = sum over frequency of conj(F H_z) G |A|^2 S_e / sd^2 (H_z, H_v the
    stretch's and its rate's responses to a unit trunk sample,
    `OutputError.impulse_responses`; A / sd the prefilter; S_e the trunk
    noise's density). The fit's own columns get theirs from the bias
    compensation: minus half its gradient for the model's Jacobian, -gain c
    for the forced output (c the compensation per unit gain^2), 0 for the
    noise-free columns. The forced output's j-th time derivative, delayed as
    the residual is, carries the noise (i w)^j G e: its expected product is
    -gain times the sum over frequency of Re((i w)^j) |G|^2 |A|^2 S_e / sd^2.
    """

    gain: float
    c_z: float
    c_v: float
    columns: np.ndarray          # the expected X^T r of the fit's columns
    derivatives: np.ndarray = None   # the expected products of the forced output's time derivatives (`FILTER_ORDERS`)

    def of_force(self, phi_z, phi_v) -> float:
        return float(-self.gain**2 * (self.c_z * np.sum(phi_z) + self.c_v * np.sum(phi_v)))


def noise_bias(fit) -> NoiseBias:
    """The `NoiseBias` of a `output_error.Fit` (zero without trunk noise)."""
    problem, ev = fit.problem, fit.evaluation
    p = fit.jacobian.shape[1]
    columns = np.zeros(fit.design_matrix.shape[1])
    if fit.noise is None:
        return NoiseBias(ev.gain, 0.0, 0.0, columns, np.zeros(len(FILTER_ORDERS)))
    d = ev.design
    _, _, _, spectra, n_fft = problem._impulses(d.k, d.c)
    base, f = problem.noise_weights(ev.theta, fit.weighting, fit.noise, n_fft)
    q = float(ev.theta[2]) if problem.skew else 0.0
    W, H_z, H_v = spectra[0], spectra[3], spectra[4]
    delayed = W * np.exp(-2j * np.pi * f * problem.h * q)
    F = W - 1.0
    c_z = float(np.real(np.sum(base * np.conj(F * H_z) * delayed)))
    c_v = float(np.real(np.sum(base * np.conj(F * H_v) * delayed)))
    # the Jacobian of the model (not of the residual): its noise -gain dG e meets -gain G e, -1/2 the gradient
    columns[:p] = -0.5 * fit.gradient_compensation
    if problem.gain:
        columns[p] = -ev.gain * ev.compensation
    n_w = ev.weighted_residual.size
    power = base * np.abs(W) ** 2
    derivatives = np.array([-ev.gain * n_w * float(np.sum(power * np.real((2j * np.pi * f) ** j)))
                            for j in FILTER_ORDERS])
    return NoiseBias(ev.gain, c_z, c_v, columns, derivatives)


def _weighted(fit, X):
    return X if fit.weighting is None else fit.weighting.apply(X)


def _kept_weighted(fit, values):
    # samples of the kept record on the prefiltered samples (the prefilter's first `order` samples are dropped)
    order = 0 if fit.weighting is None else fit.weighting.order
    return values[order:]


def local_rms(z, window):
    """RMS of `z` under a centred Hann window of `window` samples (renormalised where it overhangs the ends).

    A Hann window rather than a boxcar: a boxcar that spans a fractional number of the gait's periods lets
    the local RMS ripple with the signal itself and can even rank a record's samples backwards.
    """
    weights = np.hanning(max(int(window), 3) + 2)[1:-1]
    power = np.convolve(z * z, weights, mode="same") / np.convolve(np.ones(z.size), weights, mode="same")
    return np.sqrt(power)


def ljung_box(r, lags=LJUNG_BOX_LAGS) -> float:
    """p-value of the plain Ljung-Box test that `r` is white, over `lags` lags (chi-square on `lags` dof)."""
    r = np.asarray(r, float) - np.mean(r)
    n = r.size
    denominator = float(r @ r)
    if denominator <= 0:
        return 1.0
    rho = np.array([r[:-j] @ r[j:] for j in range(1, lags + 1)]) / denominator
    q = n * (n + 2) * float(np.sum(rho**2 / (n - np.arange(1, lags + 1))))
    return float(stats.chi2.sf(q, lags))


def diagnose(fit, n_blocks, factors=None, covariance=None) -> Diagnostics:
    """All model checks of a `output_error.Fit`, on the intervals' blocks (`factors`: the design's QR factors).

    `covariance` (of theta, the intervals') sets the standard errors the
    relative filter's effect is judged against (without it, no filter check).

    The regressors of the three tests (the cubic spring's response, the four
    restoring-force terms' and the two amplitude halves') are built from one
    simulation of the forces and made orthogonal to the fit's columns
    together; each test is then its own regression (`block_regressions`).
    """
    problem, ev = fit.problem, fit.evaluation
    d = ev.design
    bias = noise_bias(fit)
    r = ev.weighted_residual
    factors = np.linalg.qr(fit.design_matrix) if factors is None else factors
    z, v = problem.forced_states(ev)
    terms = list(DISTORTION_TERMS.items())
    forces = np.column_stack([z**3] + [term(z, v) for _, (term, _, _) in terms])
    responses = _weighted(fit, problem.force_responses(ev, forces))
    keep = problem.keep
    force_bias = [bias.of_force(3.0 * z[keep] ** 2, 0.0 * v[keep])]
    force_bias += [bias.of_force(term_z(z, v)[keep], term_v(z, v)[keep]) for _, (_, term_z, term_v) in terms]
    # the amplitude halves: the samples split at the median of the stretch's local RMS
    stretch = z[keep]
    amplitude = local_rms(stretch, AMPLITUDE_WINDOW / problem.h)
    high = amplitude > np.median(amplitude)
    w = _kept_weighted(fit, np.where(high, 0.5, -0.5))
    # r ~ J d theta: the difference of (ln k, ln c) between the halves is the coefficient of J w; the noise in J
    # times w averages out over the two halves (sum of w = 0), that of the fit's columns does not
    derivatives = _weighted(fit, problem.forced_derivatives(ev, max(FILTER_ORDERS)))[:, [j - 1 for j in FILTER_ORDERS]]
    S = np.column_stack([responses, fit.jacobian[:, :2] * w[:, None], derivatives])
    first = 1 + len(terms)
    groups = ([np.array([j]) for j in range(first)] + [np.array([first, first + 1])]
              + [first + 2 + np.arange(len(FILTER_ORDERS))])
    results, on_design = block_regressions(S, factors, r, n_blocks, groups,
                                           np.concatenate([force_bias, [0.0, 0.0], bias.derivatives]), bias.columns)
    # the cubic spring
    b, cov, p, dof = results[0]
    if np.isfinite(cov[0, 0]):
        sd = np.sqrt(cov[0, 0])
        k3 = float(b[0]) * problem.m
        cubic = CubicStiffness(k3, float(b[0] / sd) if sd > 0 else np.inf, float(dof[0]), float(p[0]),
                               float(k3 * np.mean(z**2) / d.k), n_blocks)
    else:
        cubic = CubicStiffness(0.0, 0.0, float(dof[0]), 1.0, 0.0, n_blocks)
    # the other restoring-force terms
    ts, ps, dofs = [], [], []
    for b, cov, p, dof in results[1:1 + len(terms)]:
        sd = np.sqrt(cov[0, 0]) if np.isfinite(cov[0, 0]) else np.inf
        ts.append(float(b[0] / sd) if sd > 0 else np.inf)
        ps.append(float(p[0]))
        dofs.append(float(dof[0]))
    distortion = HarmonicDistortion(tuple(name for name, _ in terms), tuple(ts), float(min(dofs)),
                                    float(min(1.0, len(ps) * min(ps))), n_blocks)
    # the amplitude halves' k and c, one Gauss-Newton step from the fit
    b, cov, p, dof = results[-2]
    if not np.all(np.isfinite(cov)):
        b, p = np.zeros(2), np.ones(2)
    halves = {}
    for name, sign in (("low", -0.5), ("high", 0.5)):
        half = Suspension(problem.m, d.c * np.exp(sign * b[1]), d.k * np.exp(sign * b[0]))
        halves[name] = (float(half.natural_frequency), float(half.zeta))
    amplitude_test = AmplitudeDependence(float(np.sqrt(np.mean(stretch[~high] ** 2))),
                                         float(np.sqrt(np.mean(stretch[high] ** 2))), halves["low"][0],
                                         halves["high"][0], halves["low"][1], halves["high"][1], float(np.exp(b[0])),
                                         float(np.exp(b[1])), float(np.min(dof)), float(min(1.0, 2.0 * np.min(p))),
                                         n_blocks)
    # the relative filter: its coefficients' one Gauss-Newton step moves theta by -(X^+ S) b
    filters = None
    b, cov, p, dof = results[-1]
    if covariance is not None and np.all(np.isfinite(cov)):
        step = -on_design[:2, groups[-1]] @ b
        g_f, g_z = np.array([0.5, 0.0]), np.array([-0.5, 1.0])
        se = [float(np.sqrt(max(g @ covariance[:2, :2] @ g, 0.0))) for g in (g_f, g_z)]
        sd = np.sqrt(np.clip(np.diag(cov), 0.0, None))
        filters = FilterMismatch(tuple(float(v) for v in np.where(sd > 0, b / np.where(sd > 0, sd, 1.0), 0.0)),
                                 float(np.min(dof)), float(min(1.0, len(p) * np.min(p))),
                                 float(np.expm1(g_f @ step)), float(np.expm1(g_z @ step)), se[0], se[1], n_blocks)
    return Diagnostics(cubic, amplitude_test, distortion, ljung_box(ev.residual), n_blocks, filters)
