"""Identify a pack's suspension, k and c, from trunk and pack accelerations.

A researcher straps one accelerometer to the trunk and one to the pack,
weighs the pack (m) and walks. The two vertical accelerations, y''(t) of the
trunk and x''(t) of the pack, sampled together at fs, determine the
suspension of the base-excitation model (`backpack.simulate_base`),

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
   trunk by the core's exact method (`backpack.solvers.exact`, the exact
   discretisation of the model driven by the trunk samples' cubic spline,
   the input `SampledTrunk` uses) and
   ln k, ln c are fitted by `scipy.optimize.least_squares` to the measured
   pack acceleration; the pack's initial state and a constant offset are
   linear nuisance parameters, eliminated at each step (variable projection,
   Golub & Pereyra 2003).

What an experiment gets wrong. Constant sensor biases are removed: each
record's mean is subtracted, and the time-domain fit carries an offset of its
own. For base excitation the transmissibility tends to exactly 1 at low
frequency and its phase to 0, so the pack sensor's gain relative to the
trunk's and a time skew between the two sensors are identifiable:
`identify_time` fits both (the gain as a linear parameter, the skew, up to
`MAX_SKEW_SAMPLES` samples either way, by the exact step map of the fraction
of a sample interval). The data determine k / m and c / m: f_n and zeta do
not depend on the mass, and the mass's standard deviation (``mass_sd``)
widens the intervals of k and c.

Uncertainty. The trunk signal's noise enters the simulation itself (errors
in variables) and the residuals are coloured, so the textbook covariance
s^2 (J^T J)^-1 of the output-error fit is too small (notebook 8 counts how
often it covers the truth). `identify_time` uses instead a
block (cluster-robust) sandwich covariance: the record is cut into
contiguous blocks (`N_BLOCKS` at most, each at least `BLOCK_DECAY_TIMES`
decay times of the pack long, `MIN_BLOCKS` at least), each block's
contribution to the gradient of the cost is its score, and the spread of
the scores replaces s^2 J^T J (Liang & Zeger 1986; Cameron & Miller 2015).
A few blocks understate the spread: the fitted residual is shorter than
the noise, and a lightly damped pack's ringing carries the residuals'
correlation across the blocks' ends (docs/benchmarks.md measures both). So
the sandwich is corrected as Bell & McCaffrey (2002) do, under a working
model of the residual: the two sensors' white noises, the trunk's through
the fitted pack, at the levels the fit knows (the trunk's from
`trunk_noise`, the pack's from what the residual leaves); the correction
makes the sandwich unbiased under that model while it is still computed
from the residuals. Each interval uses Student's t with the Satterthwaite
degrees of freedom of its own variance under the same model (fewer than
blocks - 1 when a few blocks carry most of the information; Imbens &
Kolesar 2016; both cited in full in `output_error`), and the declared
mass's share gets the Welch-Satterthwaite combination
(`Identification.dof_of`). The model checks below have no such correction
and keep longer blocks (`CUBIC_BLOCK_DECAY_TIMES`, at most `CUBIC_N_BLOCKS`).
Input noise also biases an output-error fit (the cost gains the term N sigma^2 ||g||^2 of the noise filtered by the model,
which favours less responsive designs; Soderstrom 2018, Ch. 5). With the trunk
sensor's noise level `trunk_noise` (white noise, standard deviation in
m/s^2; by default estimated from the record's spectrum near the Nyquist
frequency, `estimate_trunk_noise`), that term is subtracted from the
cost (bias-compensated least squares, solved by Newton steps from the plain
fit, with the full Hessian of the compensated cost as the sandwich's bread),
and the frequency-domain H1 gets the same noise power taken off the trunk
spectrum. The frequency method's intervals treat overlapping Welch bins as
independent and ignore the window's leakage bias: they are marked
indicative (``calibrated`` False) and `Identification.covers` refuses them.

Are the records aligned? Before the fit, `spectra.estimate_skew` estimates
the skew between the sensors from the phase of H1, fitted with the
transmissibility times a pure delay (not from the cross-correlation's peak,
which the suspension's own phase lag moves). A skew the fit cannot reach
(beyond `MAX_SKEW_SAMPLES` less half a sample) is taken out by whole samples
when the output-error fit predicts the aligned records better by
`MIN_ALIGNMENT_GAIN` than as recorded (a soft pack's skew is otherwise
ambiguous by whole step periods); the fit then estimates the rest, and the
reported skew is the total (`Identification.alignment`).

Is the model right? `diagnostics` tests the residual, by score tests on
contiguous blocks of the record, for what a linear suspension cannot produce: a cubic
spring (`NONLINEAR_P`), a difference of k and c between the record's low-
and high-amplitude halves (`AMPLITUDE_P`; the two halves' f_n and zeta are
reported) and the harmonic distortion of other restoring-force terms
(`DISTORTION_P`). The regressors are made of the noisy trunk, so each
test takes off the trunk noise's expected share of its score (errors in
variables, as the fit's bias compensation does). Any rejection is a warning;
on a linear pack the three together flag at most `FAMILY_P` of records
(Bonferroni), and the benchmark measures the rate. With fewer than
`diagnostics.MIN_CHECK_BLOCKS` blocks their t tests do not hold their levels,
and no check flags (a warning says so). Whiteness is not tested:
the trunk noise filtered by a correct model colours its residual, so a plain
whiteness test rejects correct models (`Diagnostics.ljung_box_p` shows it).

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

The subpackage's modules: `result` (the result and its intervals),
`spectra` (Welch H1, the trunk noise estimate, the input checks and the
misalignment pre-check),
`frequency_fit`, `output_error`, `diagnostics` (the model checks),
`numdiff` (the finite differences the fits use),
`__main__` (``python -m backpack.analysis.identify FILE --mass 5 --mass-sd 0.05``, reading a
user's recording with `backpack.inputs.recordings`)
`record_length` (the fit on independent windows of each duration, notebook
8's advice on how long to walk)
and `truth`, the independent experiment the tests, the benchmark and
notebook 8 validate against (it imports numpy and scipy only, and nothing
of the fit).
"""
from ...core.simulate import pack_acceleration
from . import truth
from .frequency_fit import identify_frequency
from .output_error import BLOCK_DECAY_TIMES, MAX_SKEW_SAMPLES, MIN_BLOCKS, N_BLOCKS, identify_time
from .diagnostics import (AMPLITUDE_P, DISTORTION_P, FAMILY_P, NONLINEAR_P, AmplitudeDependence, CubicStiffness,
                          Diagnostics, HarmonicDistortion)
from .result import CONFIDENCE, MIN_BAND_POWER, PARAMETERS, Identification, IdentificationWarning
from .spectra import (MIN_ALIGNMENT_GAIN, MIN_PERIODS, NOISE_BAND, NYQUIST_FRACTION, Alignment, TransferEstimate,
                      estimate_skew, estimate_trunk_noise, transfer_function)

__all__ = ["AMPLITUDE_P", "Alignment", "AmplitudeDependence", "BLOCK_DECAY_TIMES", "CONFIDENCE", "CubicStiffness",
           "DISTORTION_P", "Diagnostics", "FAMILY_P", "HarmonicDistortion", "Identification",
           "IdentificationWarning", "MAX_SKEW_SAMPLES", "MIN_ALIGNMENT_GAIN", "MIN_BAND_POWER", "MIN_BLOCKS",
           "MIN_PERIODS", "NOISE_BAND", "NONLINEAR_P", "NYQUIST_FRACTION", "N_BLOCKS", "PARAMETERS",
           "TransferEstimate", "estimate_skew", "estimate_trunk_noise", "identify_frequency", "identify_time",
           "pack_acceleration", "transfer_function", "truth"]
