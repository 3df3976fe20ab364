"""Type stubs of the `latent` package, with the reference text of every function (`help()` shows
it: latent/__init__.py copies these docstrings at import).

Units, everywhere: a series `x` is in its signal unit ("unit" below: rad/s, m/s², deg/h, …)
sampled at `rate` [Hz]; τ is in seconds; model parameters are per sample (docs/processes.md)
except GM's β [1/s]."""

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = Union[npt.ArrayLike, "pandas.Series"]

__version__: str
ALLAN_KINDS: Tuple[str, ...]

class EstimationError(RuntimeError):
    """The estimation failed, where `latent` (the CLI) exits with code 3: a fit that did not
    converge or produced NaN/Inf (status not_converged or numerical_failure), a variance that came
    out non-finite, or another error of the library. The message is the CLI's. For a failed fit,
    `.result` holds the FitResult / Selection / AllanResult / WaveletVarianceResult (its status,
    message and the estimates reached)."""

    result: Any

class Model:
    """A sum of independent latent processes, from its text form (docs/processes.md), e.g.
    "WN+RW+2*GM" (structure only, to fit) or "WN(sigma2=1e-4)+RW(1e-9)+GM(beta=0.5,sigma2_gm=1e-6)"
    (values, positional or named, to simulate). Codes: WN, QN, RW, DR, AR1, GM, MA1, ARMA11, RC, BI.

    Parameters are per sample: WN sigma2 [unit²], QN q2 [unit²], RW gamma2 [unit²] (innovation
    variance per sample), DR omega [unit/sample], AR1 phi [1] and sigma2 [unit²], RC sigma2
    [unit²], BI b [unit] and fc [Hz]; GM beta is in 1/s (it uses `rate`), sigma2_gm [unit²].

    Raises ValueError for text that does not parse, with the CLI's message
    ("model 'WN(': model text, column 4: …")."""

    def __init__(self, text: str, rate: float = 1.0) -> None:
        """Parses `text`; `rate` [Hz] is the sampling rate GM's β refers to."""
    rate: float
    """Sampling rate [Hz] (GM's β in 1/s is converted with it)."""
    @property
    def values(self) -> np.ndarray:
        """Every parameter, concatenated in the order of parameter_names (per sample; GM β in
        1/s); empty when the text had no values."""
    @property
    def has_values(self) -> bool:
        """True when every parameter has a value (needed by simulate)."""
    @property
    def parameter_names(self) -> List[str]:
        """"WN.sigma2", "GM[2].beta", … in the order of values."""
    @property
    def components(self) -> List[str]:
        """Process codes in the order of the text ("WN", "RW", "GM", …)."""
    def with_values(self, values: npt.ArrayLike) -> "Model":
        """A copy with `values` (per sample, order of parameter_names); ValueError outside a
        parameter's domain."""
    def __len__(self) -> int:
        """Number of components."""
    def __str__(self) -> str:
        """The text form, values at full precision (parses back to the same numbers)."""

class AllanResult:
    """An Allan-family deviation per cluster size (latent.allan). Arrays, one entry per τ:
    m — cluster size [samples]; tau — m/rate [s]; variance — σ²(τ) [unit²]; adev — σ(τ) [unit]
    (for kind "time"/"time-total": TDEV/TTOT = τ·σ/√3 [unit·s]; for "mtie"/"tie-rms": a time
    error [s] of phase data); lo, hi — its two-sided interval at `confidence` [same unit], NaN
    when intervals were not computed; edf — equivalent degrees of freedom, NaN where not defined
    (lo/hi then come from the rough fallback of MATHS 3.3); n_terms — squared differences in the
    sum; alpha — power-law noise exponent used per τ (None without intervals).
    Scalars: n — series length; rate [Hz]; kind; confidence; intervals; time_error; status;
    message."""

    kind: str
    m: np.ndarray
    tau: np.ndarray
    variance: np.ndarray
    adev: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    edf: np.ndarray
    n_terms: np.ndarray
    alpha: Optional[np.ndarray]
    n: int
    rate: float
    confidence: float
    intervals: bool
    time_error: bool
    status: str
    message: str
    def to_dict(self) -> Dict[str, Any]:
        """Every field; arrays as lists (ready for json.dumps)."""
    def to_dataframe(self) -> "pandas.DataFrame":
        """One row per τ (needs pandas)."""
    def _repr_html_(self) -> str: ...

class WaveletVarianceResult:
    """A Haar (MODWT) wavelet variance per level j = 1..J (latent.wavelet_variance). Arrays:
    scale — τ_j = 2^j [samples]; tau — scale/rate [s]; variance — ν̂²_j [unit²]; lo, hi — its
    interval at `confidence` [unit²] (η₃ χ², MATHS 2.3; widened for the robust estimator, 2.5);
    edf — η_j; n_coefficients — M_j = N − τ_j + 1. Scalars: n — series length; rate [Hz];
    robust; efficiency; tuning_constant (biweight c, robust only); confidence; estimator;
    status (a robust level whose scale equation has no root: not_converged, classical value
    kept); message. In a fit's `wv`, also fitted — ν(θ̂) [unit²], fitted_components
    (levels × components) and components (labels)."""

    scale: np.ndarray
    tau: np.ndarray
    variance: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    edf: np.ndarray
    n_coefficients: np.ndarray
    n: int
    rate: float
    robust: bool
    efficiency: float
    tuning_constant: float
    confidence: float
    estimator: str
    status: str
    message: str
    fitted: Optional[np.ndarray]
    fitted_components: Optional[np.ndarray]
    components: Optional[List[str]]
    def to_dict(self) -> Dict[str, Any]:
        """Every field; arrays as lists (ready for json.dumps)."""
    def to_dataframe(self) -> "pandas.DataFrame":
        """One row per level (needs pandas)."""
    def _repr_html_(self) -> str: ...

class FitResult:
    """A GMWM fit (latent.fit). params — one dict per parameter: name ("GM[2].beta"), value (per
    sample; GM β [1/s]), se, lo, hi (interval at the confidence asked; NaN with ci="none", and for
    the parameters of a component held at a bound), unit (with `unit` substituted), at_bound,
    identified, interval ("wald", "profile" or "none"). engineering — the datasheet quantities
    per component (noise density N [unit/√Hz], rate random walk K [unit·√Hz], correlation time
    T_c [s], …) with se, lo, hi in those units. model — the fitted latent.Model (rate set; usable
    in latent.simulate). status — "ok", "at_bound", "not_positive_definite",
    "weakly_identified" (not_converged and numerical_failure raise EstimationError); message;
    objective — (ν̂ − ν(θ̂))ᵀ Ω (ν̂ − ν(θ̂)); j_test — dict computed, statistic, dof, p_value;
    theta, covariance — θ̂ and Cov(θ̂) (per sample); wv — the empirical WaveletVarianceResult
    with fitted; first_level, last_level (1-based); weights — the Ω used; omega, wv_covariance;
    settings; rate [Hz]; unit; n; diagnostics; timings_s [s]."""

    status: str
    message: str
    model: Model
    params: List[Dict[str, Any]]
    engineering: List[Dict[str, Any]]
    theta: np.ndarray
    covariance: np.ndarray
    objective: float
    j_test: Dict[str, Any]
    wv: WaveletVarianceResult
    first_level: int
    last_level: int
    weights: str
    omega: np.ndarray
    wv_covariance: np.ndarray
    settings: Dict[str, Any]
    rate: float
    unit: str
    n: int
    diagnostics: Dict[str, Any]
    timings_s: Dict[str, float]
    def to_dict(self) -> Dict[str, Any]:
        """Every field; arrays as lists and the model as its text (ready for json.dumps)."""
    def params_dataframe(self) -> "pandas.DataFrame":
        """The parameter table (needs pandas)."""
    def _repr_html_(self) -> str: ...

class Selection:
    """A model selection (latent.select). candidates — the ranking, one dict per distinct
    sub-model in rank order: rank (1 = smallest WVIC), text ("WN+RW+2*GM"), parameters,
    objective, optimism, criterion (WVIC = objective + optimism), j_test (computed, statistic,
    dof, p_value), status, message, degenerate, eligible, equivalent (not distinguishable from
    the selected one), selected, model (the candidate's fitted latent.Model). selected — index
    of the selected candidate (best is its row); fit — its FitResult with intervals; status,
    message; omega, wv_covariance (shared by the candidates); settings; timings_s [s]."""

    status: str
    message: str
    candidates: List[Dict[str, Any]]
    selected: int
    fit: FitResult
    omega: np.ndarray
    wv_covariance: np.ndarray
    settings: Dict[str, Any]
    timings_s: Dict[str, float]
    @property
    def best(self) -> Dict[str, Any]:
        """The selected candidate's row of the ranking."""
    def to_dict(self) -> Dict[str, Any]:
        """Every field; arrays as lists and models as text (ready for json.dumps)."""
    def to_dataframe(self) -> "pandas.DataFrame":
        """The ranking, one row per candidate, j_test flattened (needs pandas)."""
    def _repr_html_(self) -> str: ...

def allan(x: ArrayLike, rate: float, kind: str = "overlapping",
          taus: Union[str, Sequence[int]] = "octave", ci: bool = True, *,
          confidence: float = 0.95, data: str = "rate",
          noise_alpha: Optional[int] = None) -> AllanResult:
    """Allan-family deviation of `x` with equivalent-degrees-of-freedom χ² intervals, as
    `latent allan --type KIND --taus TAUS` computes it (same numbers).

    x: rate / fractional-frequency samples [unit] (data="rate", IMU rates), or phase samples
    [s] (data="phase"); any 1-D float64/float32/integer array, list or pandas Series; finite.
    rate: sampling rate [Hz] (τ₀ = 1/rate).
    kind: one of ALLAN_KINDS — overlapping, non-overlapping, modified, time (TDEV), hadamard,
    non-overlapping-hadamard, total, modified-total, time-total, hadamard-total, theo1, mtie,
    tie-rms (mtie and tie-rms need data="phase"). Intervals exist for overlapping,
    non-overlapping, modified, time, hadamard, non-overlapping-hadamard and total.
    taus: cluster sizes m: "octave" (1, 2, 4, …), "decade" (1, 2, 4, 10, 20, 40, …), "all",
    "N-per-decade" (e.g. "10-per-decade"), or a sequence of integers ≥ 1; the largest m follows
    Stable32's stop ratio (m ≤ N/4 for overlapping Allan).
    ci: compute lo, hi and edf. confidence: two-sided level of the interval (the CLI's default
    0.95). noise_alpha: power-law exponent α ∈ −2..2 for the EDF if known; default identified per τ.

    Returns an AllanResult (tau [s], adev [unit], lo, hi, edf, …). Raises ValueError for bad
    input (NaN/Inf, too short for one cluster, unknown kind, …), EstimationError if the
    deviation comes out non-finite."""

def wavelet_variance(x: ArrayLike, rate: float, robust: bool = False, *,
                     efficiency: float = 0.6, levels: Optional[int] = None,
                     confidence: float = 0.95) -> WaveletVarianceResult:
    """Haar wavelet variance of `x` per scale τ_j = 2^j samples, with its interval, as
    `latent wv` computes it (same numbers).

    x: samples [unit], any 1-D float64/float32/integer array, list or pandas Series; at least 4,
    finite. rate: sampling rate [Hz] (tau = scale/rate [s]). robust: Tukey biweight M-estimator
    (MATHS 2.5) at Gaussian `efficiency` in (0, 1). levels: J (default ⌊log₂N⌋ − 1).
    confidence: level of the intervals (0.95).

    Returns a WaveletVarianceResult (scale [samples], tau [s], variance, lo, hi [unit²], edf, …).
    Raises ValueError for bad input, EstimationError for a non-finite variance."""

def simulate(model: Union[Model, str], n: int, rate: Optional[float] = None,
             seed: int = 1) -> np.ndarray:
    """Exact simulation of `model` (every parameter with a value): n samples [unit] at `rate`
    [Hz] (default: the model's rate; with model text, 1 Hz), from master seed `seed`
    (0 … 2^64−1). The same series, bit for bit, as
    `latent simulate --model TEXT --n N --rate RATE --seed SEED` (its column x). Raises
    ValueError for a model without values, n < 1, or a simulation that overflows."""

def fit(x: ArrayLike, model: Union[Model, str], rate: float, weights: str = "diagonal",
        ci: Optional[str] = "asymptotic", *, confidence: float = 0.95, robust: bool = False,
        efficiency: float = 0.6, levels: Union[None, int, Tuple[int, int]] = None,
        bootstrap_replicates: int = 100, seed: int = 1, imu_constraints: bool = False,
        use_start: bool = False, max_iterations: int = 500, threads: int = 0,
        unit: str = "") -> FitResult:
    """GMWM fit of a latent model to `x`, as `latent fit --model MODEL` computes it (same
    numbers with the same settings; the defaults are the CLI's).

    x: samples [unit] at `rate` [Hz]; any 1-D array, list or pandas Series; finite, not
    constant. model: model text ("WN+RW+2*GM"; values are ignored unless use_start) or a
    latent.Model. weights: the Ω of the objective — "diagonal" (two-step, diagonal of the
    analytic V; the library's and the CLI's default), "optimal" (full V), "bootstrap",
    "diagonal-ci-width" (simts' Ω), "diagonal-eta3", "identity". ci: "asymptotic", "bootstrap"
    (bootstrap_replicates series, seeded by `seed`) or "none" (None). confidence: level of the
    intervals (0.95). robust, efficiency: robust GMWM (biweight WV). levels: fit WV levels 1..B
    (B) or A..B ((A, B)), 1-based. imu_constraints: AR1/MA1 coefficients in (0, 1). use_start:
    start from the model's values. max_iterations: per optimisation. threads: OpenMP threads for
    the bootstraps (0: all). unit: signal unit, substituted into the parameters' and datasheet
    quantities' units.

    Returns a FitResult (params: per-sample values, se, lo, hi; model; status; objective; j_test;
    engineering: datasheet units). Raises ValueError for bad input (model text that does not
    parse or is not identifiable, NaN/Inf, a series too short for the model), EstimationError
    when the fit did not converge or produced NaN/Inf (status not_converged /
    numerical_failure; `.result` holds the fit)."""

def select(x: ArrayLike, maximal: Union[Model, str], rate: float, criterion: str = "wvic", *,
           optimism: str = "asymptotic", optimism_replicates: int = 100,
           weights: str = "diagonal", ci: Optional[str] = "asymptotic",
           confidence: float = 0.95, robust: bool = False, efficiency: float = 0.6,
           levels: Union[None, int, Tuple[int, int]] = None, bootstrap_replicates: int = 100,
           seed: int = 1, imu_constraints: bool = False, max_iterations: int = 500,
           threads: int = 0, unit: str = "") -> Selection:
    """Ranks every distinct sub-model of `maximal` ("QN+WN+RW+DR+3*GM": 0..k copies of each
    code) by the wavelet-variance information criterion and fits the selected one with
    intervals, as `latent select --model MAXIMAL` does (same numbers; CLI defaults).

    criterion: "wvic" (smallest WVIC = objective + optimism) or "smallest-adequate" (fewest
    parameters among the candidates whose J-test p-value exceeds 1 − confidence). optimism:
    "asymptotic" or "bootstrap" (optimism_replicates series, seeded). The other settings are
    fit()'s (weights: the maximal model's Ω shared by all candidates; ci: the selected fit's
    intervals). Candidates run in parallel (OpenMP, `threads`) without the GIL.

    Returns a Selection (candidates: the ranking; fit: the selected model's FitResult). Raises
    ValueError for bad input (a maximal model of one component, more than 1024 candidates, …),
    EstimationError when the selected fit failed (`.result` holds the Selection)."""
