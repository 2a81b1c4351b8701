"""Manufacturing tolerances: the statistics layer of a population of built gearboxes.

Every gearbox built has its own backlash, transmission-error amplitude e_r (and perhaps mesh damping
c_m, stiffness variation km_var, ...) somewhere within tolerance. This module turns a tolerance
table into low-discrepancy samples, runs a model on them, and summarises the population: regime
probabilities with confidence intervals, the backlash below which double-sided impacts are (almost)
certain, and Sobol' sensitivity indices. It knows nothing of gears beyond parameter names, which it
treats as opaque strings (``backlash_m``, or ``stage2.backlash_m`` for a gear train): the model is a
function ``model(dict_of_parameter_values) -> dict_of_outputs``. All values are in the parameters' own
(SI) units.

Typical use::

    spec = parse_spec(config["tolerances"], bounds={"backlash_m": (0.0, None), "er": (0.0, None)})
    x = samples(spec, 1024, seed=1)                      # rows [i0, i1) for one job: rows=(i0, i1)
    out = evaluate(model, x, progress=progress_printer())
    table = regime_probabilities(out["regime"], categories=REGIMES)
    b = backlash_threshold(x["backlash_m"], out["regime"] == "double-sided")

    X, design = sobol_design(spec, 1024, seed=1)          # 1024·(d + 2) model runs
    Y = evaluate(model, X)["dte_amplitude_m"]
    rows = sobol_indices(design, Y)                      # [{parameter, S1, S1_conf, ST, ST_conf}]

Parameters are always ordered by name (sorted), so the design does not change when the keys of a
config file are reordered.

Definitions (why each, in the function docstrings):

* samples: scrambled Sobol' points (``scipy.stats.qmc.Sobol``, LMS + digital-shift scrambling driven
  by ``numpy.random.default_rng(seed)``), a power-of-two count (other counts are rounded up with a
  warning), mapped through each distribution's inverse CDF (``scipy.stats`` ``ppf``);
* regime probabilities: Wilson score interval (Clopper–Pearson on request);
* b*: the 95 % point of a probit (or logit) fit of P(double-sided | b), with a bootstrap interval;
* Sobol' indices: SALib's Saltelli sampling scheme and estimators (Saltelli 2010 for S1, Jansen for ST)
  on the unit hypercube, the inverse CDFs applied here.
"""
from __future__ import annotations

import dataclasses
import math
import numbers
import time
import warnings
from typing import Callable, Mapping

import numpy as np
from scipy import special, stats
from scipy.stats import qmc

from gearstudy.core.errors import InputError

# dist: the fields it needs, in the order they are printed
DISTRIBUTIONS = {
    "normal": ("mean", "std"),
    "truncnormal": ("mean", "std", "low", "high"),
    "uniform": ("low", "high"),
}
INTERVALS = ("wilson", "clopper-pearson")
LINKS = ("probit", "logit")
# threshold statuses (see backlash_threshold)
THRESHOLD_STATUS = ("ok", "extrapolated", "separated", "all-event", "no-event", "increasing", "not-converged")
# a normal tolerance may put at most this much of its mass beyond a physical bound (else: truncnormal)
MAX_OUTSIDE = 1e-6
# Sobol' points are multiples of 2**-30 in [0, 1): u = 0 (ppf = -inf for a normal) is moved half a
# cell inwards; the same at the top for symmetry
_U_EDGE = 2.0 ** -31


def _num(value) -> str:
    return f"{value:g}" if isinstance(value, numbers.Real) and not isinstance(value, bool) else repr(value)


# --------------------------------------------------------------------------------------------------
# distributions
# --------------------------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Tolerance:
    """One toleranced parameter: its name, distribution and fields (SI units of the parameter).

    ``truncnormal``: ``mean`` and ``std`` are those of the *parent* normal before truncation to
    [low, high] (scipy's ``loc`` and ``scale``; scipy's own ``a``, ``b`` are in standard units,
    a = (low − mean)/std). The truncated distribution's own mean and std (:attr:`mean`,
    :attr:`std`) differ from them unless the bounds are far out.

    ``bounds`` is the physical range (low, high) the caller told :func:`parse_spec` about;
    :meth:`ppf` never returns a value outside it (a normal may leak at most :data:`MAX_OUTSIDE`
    of its mass past a bound; those values are set onto the bound).

    ``tol["std"]`` gives a field's value.  Build one with :func:`parse_spec`, which validates.

    Attributes
    ----------
    name : str
        The parameter's name (``backlash_m``, ``stage2.backlash_m``).
    dist : str
        ``normal``, ``truncnormal`` or ``uniform`` (:data:`DISTRIBUTIONS`).
    fields : tuple
        ((field, value), ...) in :data:`DISTRIBUTIONS` order, in the parameter's units.
    bounds : tuple
        (low, high) physical range; ±inf for none.  Default (−inf, inf).
    """

    name: str
    dist: str
    fields: tuple  # ((field, value), ...) in DISTRIBUTIONS order
    bounds: tuple = (-math.inf, math.inf)

    def __getitem__(self, field: str) -> float:
        return dict(self.fields)[field]

    @property
    def frozen(self):
        """The scipy.stats frozen distribution."""
        f = dict(self.fields)
        if self.dist == "normal":
            return stats.norm(loc=f["mean"], scale=f["std"])
        if self.dist == "truncnormal":
            a, b = (f["low"] - f["mean"]) / f["std"], (f["high"] - f["mean"]) / f["std"]
            return stats.truncnorm(a, b, loc=f["mean"], scale=f["std"])
        return stats.uniform(loc=f["low"], scale=f["high"] - f["low"])

    @property
    def mean(self) -> float:
        """Mean of the distribution as sampled (of the truncated one for ``truncnormal``)."""
        return float(self.frozen.mean())

    @property
    def std(self) -> float:
        """Standard deviation of the distribution as sampled (of the truncated one for ``truncnormal``)."""
        return float(self.frozen.std())

    def ppf(self, u) -> np.ndarray:
        """Values at probabilities u ∈ (0, 1) (inverse CDF), within the physical bounds.

        Parameters
        ----------
        u : float or array_like
            Probabilities; clipped to [2⁻³¹, 1 − 2⁻³¹] (a Sobol' point 0 would give −inf).

        Returns
        -------
        numpy.ndarray
            Parameter values, clipped to :attr:`bounds`.
        """
        x = np.asarray(self.frozen.ppf(np.clip(np.asarray(u, dtype=float), _U_EDGE, 1.0 - _U_EDGE)), dtype=float)
        return np.clip(x, self.bounds[0], self.bounds[1])

    def to_config(self) -> dict:
        """The config entry this tolerance was parsed from (canonical form)."""
        return {"dist": self.dist, **dict(self.fields)}

    def describe(self) -> str:
        """One line, e.g. ``normal(mean=2e-05, std=1e-06)``."""
        return f"{self.dist}(" + ", ".join(f"{k}={_num(v)}" for k, v in self.fields) + ")"


def _bounds_of(key, bounds):
    if not bounds or key not in bounds:
        return (-math.inf, math.inf)
    value = bounds[key]
    try:
        low, high = value
    except (TypeError, ValueError):
        raise InputError(f"bounds[{key!r}] = {value!r}: allowed a pair (low, high), None for no bound") from None
    low = -math.inf if low is None else float(low)
    high = math.inf if high is None else float(high)
    if not low < high:
        raise InputError(f"bounds[{key!r}] = {value!r}: allowed low < high")
    return (low, high)


def _parse_one(key: str, entry, bounds, prefix: str, max_outside: float) -> Tolerance:
    where = f"{prefix}.{key}"
    allowed_dists = ", ".join(DISTRIBUTIONS)
    if not isinstance(entry, Mapping):
        raise InputError(f"{where} = {entry!r}: allowed a mapping with dist: {allowed_dists} and its fields")
    if "dist" not in entry:
        raise InputError(f"{where}.dist is missing: allowed {allowed_dists}")
    dist = entry["dist"]
    if dist not in DISTRIBUTIONS:
        raise InputError(f"{where}.dist = {dist!r} is not supported: allowed {allowed_dists}")
    needed = DISTRIBUTIONS[dist]
    for field in entry:
        if field != "dist" and field not in needed:
            raise InputError(f"{where}.{field} is not a field of a {dist}: allowed {', '.join(needed)}")
    values = {}
    for field in needed:
        if field not in entry:
            raise InputError(f"{where}.{field} is missing: a {dist} needs {', '.join(needed)}")
        value = entry[field]
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
            raise InputError(f"{where}.{field} = {value!r} is out of range: allowed a finite number")
        values[field] = float(value)
    if "std" in values and values["std"] <= 0:
        raise InputError(f"{where}.std = {_num(entry['std'])} is out of range: allowed > 0")
    if "low" in values and values["low"] >= values["high"]:
        raise InputError(f"{where}.low = {_num(entry['low'])} is out of range: allowed < high "
                         f"(= {_num(entry['high'])})")
    phys_low, phys_high = _bounds_of(key, bounds)
    if "low" in values:
        if values["low"] < phys_low:
            raise InputError(f"{where}.low = {_num(entry['low'])} is out of range: allowed >= {phys_low:g} "
                             f"(the physical lower bound)")
        if values["high"] > phys_high:
            raise InputError(f"{where}.high = {_num(entry['high'])} is out of range: allowed <= {phys_high:g} "
                             f"(the physical upper bound)")
    tol = Tolerance(key, dist, tuple((f, values[f]) for f in needed), (phys_low, phys_high))
    if dist == "truncnormal":
        mass = stats.norm.cdf(values["high"], values["mean"], values["std"]) - stats.norm.cdf(
            values["low"], values["mean"], values["std"])
        if not mass > 1e-12:  # [low, high] lies far in a tail: almost surely mean/std mistaken for a+b
            raise InputError(f"{where} = {tol.describe()}: [low, high] holds only {mass:.3g} of the parent "
                             f"normal's mass: allowed > 1e-12 (mean and std are the parent normal's, "
                             f"before truncation)")
    if dist == "normal":
        m, s = values["mean"], values["std"]
        z = float(stats.norm.isf(max_outside))
        for side, bound, outside in (("lower", phys_low, stats.norm.cdf(phys_low, m, s)),
                                     ("upper", phys_high, stats.norm.sf(phys_high, m, s))):
            if outside > max_outside:
                amount = "most" if outside > 0.5 else f"{outside:.3g}"
                rule = (f"mean - {z:.3g} std >= {bound:g}" if side == "lower" else f"mean + {z:.3g} std <= {bound:g}")
                raise InputError(f"{where} = {tol.describe()} puts {amount} of its mass "
                                 f"{'below' if side == 'lower' else 'above'} the physical {side} bound {bound:g}: "
                                 f"allowed at most {max_outside:g}, i.e. {rule} "
                                 f"(or use dist: truncnormal with {'low' if side == 'lower' else 'high'}: {bound:g})")
    return tol


def parse_spec(config: Mapping, bounds: Mapping | None = None, *, prefix: str = "tolerances",
               max_outside: float = MAX_OUTSIDE) -> dict[str, Tolerance]:
    """The tolerances of a config mapping ``{name: {"dist": ..., fields...}}``, sorted by name.

    Distributions and their fields (SI units of the parameter):

    * ``normal``: ``mean``, ``std`` (std > 0);
    * ``truncnormal``: ``mean``, ``std``, ``low``, ``high`` — a normal(mean, std) *truncated* to
      [low, high] and renormalised (mean/std are the parent normal's, see :class:`Tolerance`);
    * ``uniform``: ``low``, ``high`` (low < high).

    ``bounds`` maps a name to its physical range ``(low, high)`` (``None`` for no bound), e.g.
    ``{"backlash_m": (0.0, None)}``: a uniform or truncated normal must lie within it, and a normal
    may put at most ``max_outside`` (default 1e-6) of its mass beyond it; ``samples`` never
    returns a value outside it.

    Parameters
    ----------
    config : Mapping
        ``{name: {"dist": ..., field: value, ...}}``, non-empty; names non-empty strings.
    bounds : Mapping, optional
        ``{name: (low, high)}`` physical ranges, None for no bound; low < high.
    prefix : str
        The config key the messages name.
    max_outside : float
        The mass a normal may put beyond a physical bound.  Default ``MAX_OUTSIDE`` = 1e-6.

    Returns
    -------
    dict
        ``{name: Tolerance}``, sorted by name.

    Raises
    ------
    InputError
        A ``ValueError`` with one line naming the key and the allowed values, e.g.
        ``tolerances.backlash_m.std = -1 is out of range: allowed > 0``: an unknown distribution, a
        missing or unknown field, a value not finite, std ≤ 0, low ≥ high, a uniform or truncnormal
        outside the physical bounds, a truncnormal whose [low, high] holds ≤ 1e-12 of the parent's
        mass, a normal beyond a bound by more than ``max_outside``, or a malformed ``bounds``.
    """
    if not isinstance(config, Mapping) or not config:
        raise InputError(f"{prefix} = {config!r}: allowed a non-empty mapping of parameter name to "
                         f"{{dist: {', '.join(DISTRIBUTIONS)}, ...}}")
    for key in config:
        if not isinstance(key, str) or not key.strip():
            raise InputError(f"{prefix}: parameter name {key!r} is out of range: allowed a non-empty string")
    return {key: _parse_one(key, config[key], bounds, prefix, max_outside) for key in sorted(config)}


def _as_spec(spec) -> dict[str, Tolerance]:
    if isinstance(spec, Mapping) and spec and all(isinstance(v, Tolerance) for v in spec.values()):
        return {k: spec[k] for k in sorted(spec)}
    return parse_spec(spec)


def spec_config(spec) -> dict:
    """The canonical config mapping of a parsed spec (round-trips through :func:`parse_spec`).

    Parameters
    ----------
    spec : dict
        ``{name: Tolerance}`` or a config mapping.

    Returns
    -------
    dict
        ``{name: {"dist": ..., field: value, ...}}``, sorted by name.
    """
    return {k: t.to_config() for k, t in _as_spec(spec).items()}


# --------------------------------------------------------------------------------------------------
# samples
# --------------------------------------------------------------------------------------------------

def sobol_size(n: int) -> int:
    """The number of points actually used for a request of n: the next power of two ≥ n (Sobol'
    points are balanced, and their error bounds hold, only for powers of two).

    Parameters
    ----------
    n : int
        Requested points (≥ 1).

    Returns
    -------
    int

    Raises
    ------
    InputError
        n not an integer ≥ 1.
    """
    if isinstance(n, bool) or not isinstance(n, numbers.Integral) or n < 1:
        raise InputError(f"n = {n!r} is out of range: allowed an integer >= 1 (a power of two)")
    return 1 << (int(n) - 1).bit_length()


def _rounded(n: int, what: str) -> int:
    size = sobol_size(n)
    if size != n:
        warnings.warn(f"{what} = {n} is not a power of two: rounded up to {size} (Sobol' points are "
                      f"balanced only for powers of two)", UserWarning, stacklevel=3)
    return size


def _rows(rows, total: int) -> tuple[int, int]:
    if rows is None:
        return 0, total
    i0, i1 = (int(r) for r in rows)
    if not 0 <= i0 <= i1 <= total:
        raise InputError(f"rows = {tuple(rows)!r} is out of range: allowed 0 <= i0 <= i1 <= {total}")
    return i0, i1


def samples(spec, n: int, seed: int, *, rows: tuple[int, int] | None = None) -> dict[str, np.ndarray]:
    """Samples of every toleranced parameter: ``{name: array}``, names sorted.

    Scrambled Sobol' points in [0, 1)^d (``scipy.stats.qmc.Sobol(d, scramble=True,
    rng=numpy.random.default_rng(seed))``), one dimension per parameter in name order, mapped through
    each distribution's inverse CDF. ``n`` should be a power of two; another n is rounded up to the
    next power of two with a UserWarning (:func:`sobol_size` gives the count beforehand).

    ``rows=(i0, i1)`` returns rows [i0, i1) of the n-point design only, bit-identical to the same rows
    of the whole design (the sequence is fast-forwarded), so jobs can share one design. The same seed
    gives the same samples.

    Parameters
    ----------
    spec : dict
        What :func:`parse_spec` returned (``{name: Tolerance}``), or a config mapping (then parsed
        without physical bounds).
    n : int
        Points of the whole design (a power of two).
    seed : int
        Seed of the scrambling.
    rows : tuple of int, optional
        (i0, i1), 0 ≤ i0 ≤ i1 ≤ the design's size.

    Returns
    -------
    dict
        ``{name: (i1 − i0,) array}`` in the parameters' units.

    Raises
    ------
    InputError
        n not an integer ≥ 1, rows out of range, or a config mapping that does not parse.

    Warns
    -----
    UserWarning
        n is not a power of two (rounded up).

    References
    ----------
    I. M. Sobol', "On the distribution of points in a cube and the approximate evaluation of
    integrals", USSR Comput. Math. Math. Phys. 7(4), 86-112 (1967); the scrambled sequence of
    ``scipy.stats.qmc.Sobol``.
    """
    tol = _as_spec(spec)
    size = _rounded(n, "n")
    i0, i1 = _rows(rows, size)
    engine = qmc.Sobol(len(tol), scramble=True, rng=np.random.default_rng(seed))
    if i0:
        engine.fast_forward(i0)
    with warnings.catch_warnings():  # a chunk of a power-of-two design need not be one itself
        warnings.filterwarnings("ignore", message="The balance properties of Sobol", category=UserWarning)
        u = engine.random(i1 - i0)
    return {name: t.ppf(u[:, j]) for j, (name, t) in enumerate(tol.items())}


def as_rows(values: Mapping[str, np.ndarray]) -> list[dict]:
    """``{name: array}`` → one ``{name: float}`` per sample (what :func:`evaluate` passes the model).

    Parameters
    ----------
    values : Mapping
        ``{name: array}``, all of one length.

    Returns
    -------
    list of dict

    Raises
    ------
    InputError
        Columns of different lengths.
    """
    names = list(values)
    columns = [np.asarray(values[k]) for k in names]
    lengths = {len(c) for c in columns}
    if len(lengths) > 1:
        raise InputError(f"samples: columns of different lengths {sorted(lengths)}: allowed one length")
    return [{k: c[i].item() for k, c in zip(names, columns)} for i in range(lengths.pop() if lengths else 0)]


# --------------------------------------------------------------------------------------------------
# Monte Carlo driver
# --------------------------------------------------------------------------------------------------

def evaluate(model: Callable[[dict], Mapping], values: Mapping[str, np.ndarray],
             progress: Callable[[int, int], None] | None = None, *, every: int | None = None) -> dict[str, np.ndarray]:
    """Run ``model({name: float}) -> {output: value}`` on every sample, in order.

    Returns ``{output: array}`` (numbers → float array, strings such as regime labels → str array,
    booleans → bool array). Every call must return the same output names. ``progress(done, total)``
    is called after every ``every`` samples (default: about 20 times in all) and after the last.
    An exception from the model propagates with a note naming the sample index and its values.
    For a chunk of a design, pass that chunk's samples and concatenate the outputs in row order.

    Parameters
    ----------
    model : callable
        ``model({name: float}) -> {output: value}``.
    values : Mapping
        ``{name: array}`` samples (:func:`samples`, :func:`sobol_design`).
    progress : callable, optional
        ``progress(done, total)``.
    every : int, optional
        Samples between progress calls.

    Returns
    -------
    dict
        ``{output: numpy.ndarray}``, one entry per sample.

    Raises
    ------
    InputError
        A sample's outputs differ in name from sample 0's, or the columns of ``values`` differ in
        length.
    """
    rows = as_rows(values)
    total = len(rows)
    step = every if every else max(1, total // 20)
    names, collected = None, None
    for i, row in enumerate(rows):
        try:
            out = model(dict(row))
        except Exception as exc:
            exc.add_note(f"tolerances.evaluate: sample {i} of {total}: {row}")
            raise
        if names is None:
            names = list(out)
            collected = {k: [] for k in names}
        elif set(out) != set(names):
            raise InputError(f"model outputs at sample {i} are {sorted(out)}: allowed the same names as "
                             f"sample 0 ({', '.join(sorted(names))})")
        for k in names:
            collected[k].append(out[k])
        if progress and ((i + 1) % step == 0 or i + 1 == total):
            progress(i + 1, total)
    return {k: np.asarray(v) for k, v in (collected or {}).items()}


def progress_printer(write: Callable[[str], None] = print, label: str = "samples") -> Callable[[int, int], None]:
    """A ``progress(done, total)`` that writes ``"samples 128 / 1024, 41.2 /s"`` via ``write``.

    Parameters
    ----------
    write : callable
        Takes one line.
    label : str
        The first word.

    Returns
    -------
    callable
        ``progress(done, total)``; the rate is samples per second of wall time since creation.
    """
    start = time.perf_counter()

    def report(done: int, total: int) -> None:
        elapsed = time.perf_counter() - start
        rate = done / elapsed if elapsed > 0 else math.inf
        write(f"{label} {done} / {total}, {rate:.3g} /s")
    return report


# --------------------------------------------------------------------------------------------------
# regime probabilities
# --------------------------------------------------------------------------------------------------

def wilson_interval(k: int, n: int, conf: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion k/n at confidence ``conf``.

    The lower end is 0 at k = 0 and the upper 1 at k = n, never outside [0, 1].

    Parameters
    ----------
    k : int
        Successes, 0 ≤ k ≤ n.
    n : int
        Trials, n ≥ 1.
    conf : float
        Confidence level, in (0, 1).

    Returns
    -------
    low, high : float

    Raises
    ------
    InputError
        n < 1 or k outside [0, n].

    References
    ----------
    E. B. Wilson, "Probable inference, the law of succession, and statistical inference",
    J. Am. Stat. Assoc. 22, 209-212 (1927).
    """
    if n <= 0 or not 0 <= k <= n:
        raise InputError(f"k = {k}, n = {n}: allowed 0 <= k <= n, n >= 1")
    z = float(stats.norm.isf((1.0 - conf) / 2.0))
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half) if k else 0.0, min(1.0, centre + half) if k < n else 1.0


def clopper_pearson_interval(k: int, n: int, conf: float = 0.95) -> tuple[float, float]:
    """Clopper–Pearson ("exact") interval of a binomial proportion k/n at confidence ``conf``.

    From beta quantiles: at least the nominal coverage for every p.

    Parameters
    ----------
    k : int
        Successes, 0 ≤ k ≤ n.
    n : int
        Trials, n ≥ 1.
    conf : float
        Confidence level, in (0, 1).

    Returns
    -------
    low, high : float

    Raises
    ------
    InputError
        n < 1 or k outside [0, n].

    References
    ----------
    C. J. Clopper, E. S. Pearson, "The use of confidence or fiducial limits illustrated in the case
    of the binomial", Biometrika 26, 404-413 (1934).
    """
    if n <= 0 or not 0 <= k <= n:
        raise InputError(f"k = {k}, n = {n}: allowed 0 <= k <= n, n >= 1")
    alpha = 1.0 - conf
    low = 0.0 if k == 0 else float(stats.beta.ppf(alpha / 2, k, n - k + 1))
    high = 1.0 if k == n else float(stats.beta.isf(alpha / 2, k + 1, n - k))
    return low, high


def regime_probabilities(labels, categories=None, *, conf: float = 0.95, method: str = "wilson") -> list[dict]:
    """Per regime: ``{regime, count, n, p, low, high, method}``, the fraction of samples with that
    label and its ``conf`` interval.

    ``categories`` fixes the regimes listed (and their order), with a zero count for one that no sample
    has; a label not among them raises InputError (a ValueError; e.g. a failed case: filter those out
    first and say so). Without it, the labels seen, sorted. A gear train: one call per mesh, with that
    mesh's labels.

    Interval: ``wilson`` (default) — the Wilson score interval keeps close to its nominal coverage even
    for p near 0 or 1 (where regimes of a tolerance study often are: a regime seen in 0 or 3 of 1024
    gearboxes), never leaves [0, 1] and is not empty at k = 0, unlike the Wald interval; Clopper–Pearson
    (``clopper-pearson``) guarantees at least the nominal coverage but is wider than needed. Both assume
    independent samples. Sobol' points are not independent: they are spread more evenly than random
    points, so the estimate's actual error is usually smaller than a binomial interval says (the
    error of QMC on an indicator whose boundary is a smooth surface decays faster than n^-1/2); the
    interval is therefore conservative-ish, not exact. An independent error estimate needs
    replicates with different seeds.

    Parameters
    ----------
    labels : array_like
        One regime label per sample (at least one).
    categories : iterable of str, optional
        The regimes to list, in order (e.g. :data:`gearstudy.core.vocabulary.REGIMES`).
    conf : float
        Confidence level, 0 < conf < 1.
    method : {"wilson", "clopper-pearson"}
        The interval.

    Returns
    -------
    list of dict
        ``{regime, count, n, p, low, high, method}`` per regime.

    Raises
    ------
    InputError
        An unknown method, conf outside (0, 1), no labels, or a label not among ``categories``.

    References
    ----------
    E. B. Wilson, "Probable inference, the law of succession, and statistical inference",
    J. Am. Stat. Assoc. 22, 209-212 (1927).
    C. J. Clopper, E. S. Pearson, "The use of confidence or fiducial limits illustrated in the case
    of the binomial", Biometrika 26, 404-413 (1934).
    """
    if method not in INTERVALS:
        raise InputError(f"method = {method!r} is not supported: allowed {', '.join(INTERVALS)}")
    if not 0 < conf < 1:
        raise InputError(f"conf = {conf!r} is out of range: allowed 0 < conf < 1")
    labels = np.asarray(labels).astype(str).ravel()
    n = labels.size
    if n == 0:
        raise InputError("labels: no samples: allowed at least one label")
    seen = sorted(set(labels.tolist()))
    if categories is None:
        categories = seen
    else:
        categories = list(categories)
        extra = [s for s in seen if s not in categories]
        if extra:
            raise InputError(f"label {extra[0]!r} is not a regime: allowed {', '.join(categories)}")
    interval = wilson_interval if method == "wilson" else clopper_pearson_interval
    rows = []
    for regime in categories:
        k = int(np.count_nonzero(labels == regime))
        low, high = interval(k, n, conf)
        rows.append({"regime": regime, "count": k, "n": n, "p": k / n, "low": low, "high": high, "method": method})
    return rows


# --------------------------------------------------------------------------------------------------
# backlash below which double-sided impacts are (almost) certain
# --------------------------------------------------------------------------------------------------

_LOG_SQRT_2PI = 0.5 * math.log(2 * math.pi)
_INVERSE_LINK = {"probit": special.ndtri, "logit": special.logit}


def _terms(eta, y, link):
    """Log-likelihood, its derivative in eta and the Fisher weight of P(y) = F(eta)."""
    if link == "probit":
        up, down = special.log_ndtr(eta), special.log_ndtr(-eta)
        log_phi = -0.5 * eta * eta - _LOG_SQRT_2PI
        # from logs: no 0/0 far in the tails
        score = np.where(y, np.exp(log_phi - up), -np.exp(log_phi - down))
        return float(np.sum(np.where(y, up, down))), score, np.exp(2 * log_phi - up - down)
    p = special.expit(eta)
    return float(np.sum(np.where(y, special.log_expit(eta), special.log_expit(-eta)))), y - p, p * (1 - p)


def _fit(z, y, link, start=None):
    """Maximum-likelihood (β0, β1) of P(y | z) = F(β0 + β1 z) by Fisher scoring with step halving;
    None if it does not converge (near separation)."""
    X = np.column_stack([np.ones_like(z), z])
    if start is None:
        start = [float(_INVERSE_LINK[link](min(max(y.mean(), 1e-3), 1 - 1e-3))), 0.0]
    beta = np.asarray(start, dtype=float)
    current, score, weight = _terms(X @ beta, y, link)
    for _ in range(100):
        info = X.T @ (X * weight[:, None])
        try:
            step = np.linalg.solve(info, X.T @ score)
        except np.linalg.LinAlgError:
            return None
        for _ in range(30):
            trial = beta + step
            value, trial_score, trial_weight = _terms(X @ trial, y, link)
            if value >= current - 1e-12 * abs(current):
                break
            step = step / 2
        else:
            return None
        beta, current, score, weight = trial, value, trial_score, trial_weight
        if np.max(np.abs(step)) < 1e-9 * (1 + np.max(np.abs(beta))):
            return beta
    return None


def _threshold(x, y, level, link, centre=None, start=None):
    """(b*, median, spread, status, beta) of one data set (see backlash_threshold); ``centre`` =
    (mu, sd) standardises x, ``start`` the β to start from (the bootstrap: the full data's)."""
    if y.all():
        return math.inf, math.nan, math.nan, "all-event", None
    if not y.any():
        return -math.inf, math.nan, math.nan, "no-event", None
    hi_event, lo_clear = x[y].max(), x[~y].min()
    if hi_event <= lo_clear:  # every double-sided sample below every other: a sharp threshold
        b = 0.5 * float(hi_event + lo_clear)
        return b, b, 0.0, "separated", None
    if x[~y].max() <= x[y].min():
        return math.nan, math.nan, math.nan, "increasing", None
    mu, sd = centre or (x.mean(), x.std())
    beta = _fit((x - mu) / sd, y, link, start)
    if beta is None:
        return math.nan, math.nan, math.nan, "not-converged", None
    if not beta[1] < 0:
        return math.nan, math.nan, math.nan, "increasing", beta
    inverse = _INVERSE_LINK[link]
    b_star = mu + sd * (float(inverse(level)) - beta[0]) / beta[1]
    median = mu - sd * beta[0] / beta[1]
    spread = -sd / beta[1]
    status = "ok" if x.min() <= b_star <= x.max() else "extrapolated"
    return float(b_star), float(median), float(spread), status, beta


def backlash_threshold(backlash, double_sided, *, level: float = 0.95, conf: float = 0.95,
                       link: str = "probit", n_boot: int = 1000, seed: int = 0,
                       event: str = "double-sided") -> dict:
    """b*: the backlash at and below which a gearbox is double-sided with probability ≥ ``level``.

    Definition. Over the population of built gearboxes (the other tolerances — e_r, c_m, ... — as
    sampled), P(double-sided | b) is the fraction of gearboxes with backlash b that show double-sided
    impacts; it falls as b grows. b* solves P(double-sided | b*) = level (0.95): a gearbox built with
    b ≤ b* is double-sided with probability ≥ 95 %, its other tolerances being unknown (as toleranced);
    so is the population fraction P(double-sided | b ≤ b*), for any backlash distribution. Each
    gearbox has a critical backlash b_c (its other tolerances fixed, double-sided iff b < b_c); b* is
    the 5 % quantile of b_c over the population. b* depends on the other tolerances' spread, not on
    how the backlash itself was sampled (it only needs to cover b*).

    Estimate. A probit fit (default; ``link="logit"`` for a logistic one) of P(double-sided | b) =
    Φ((b_med − b)/s) by maximum likelihood — i.e. b_c ~ normal(b_med, s), natural when b_c is a sum
    of many small tolerance effects — then b* = b_med − Φ⁻¹(level)·s. Interval: percentile bootstrap
    (``n_boot`` resamples of the (b, double-sided) pairs, seeded) at ``conf``. It treats the samples as
    independent and does not cover a wrong link; ``fraction_below`` (the observed fraction of
    double-sided among the samples with b ≤ b*, ≥ level if the fit is right) is a check that does.
    With Sobol' samples (not independent) the bootstrap interval is conservative-ish, as in
    :func:`regime_probabilities`.

    Parameters
    ----------
    backlash : array_like
        Backlash of each sample (m), finite.
    double_sided : array_like
        Booleans, or regime labels compared with ``event``; as many as ``backlash`` (≥ 2).
    level : float
        The probability b* guarantees, 0 < level < 1.
    conf : float
        Confidence of the bootstrap interval, 0 < conf < 1.
    link : {"probit", "logit"}
        The fitted link.
    n_boot : int
        Bootstrap resamples.
    seed : int
        Seed of the resampling.
    event : str
        The label that counts as an event.

    Returns
    -------
    dict
        ``b_star, low, high`` (m), ``b_median`` (P = 1/2), ``spread`` (s; the logistic scale for logit),
        ``level, conf, link, n, n_event, fraction_below, n_boot, n_boot_undefined`` and ``status``:
        ``ok``; ``extrapolated`` (b* outside the sampled backlash range: widen it); ``separated`` (no
        sample overlap: a sharp threshold b_c, b* = the middle of the gap between the largest
        double-sided and the smallest other backlash, the interval that gap); ``all-event`` (b* = +inf:
        every sample double-sided; interval [max b, inf]) or ``no-event`` (b* = −inf; [−inf, min b]);
        ``increasing`` (P grows with b: b* is undefined, nan); ``not-converged`` (the fit did not
        converge: nan). Bootstrap resamples with an undefined b* are counted in ``n_boot_undefined``.

    Raises
    ------
    InputError
        An unknown link, level or conf outside (0, 1), arrays of different lengths or fewer than 2,
        or a non-finite backlash.

    References
    ----------
    B. Efron, R. J. Tibshirani, An Introduction to the Bootstrap, Chapman & Hall (1993): the
    percentile interval.
    """
    if link not in LINKS:
        raise InputError(f"link = {link!r} is not supported: allowed {', '.join(LINKS)}")
    for name, value in (("level", level), ("conf", conf)):
        if not 0 < value < 1:
            raise InputError(f"{name} = {value!r} is out of range: allowed 0 < {name} < 1")
    x = np.asarray(backlash, dtype=float).ravel()
    y = np.asarray(double_sided).ravel()
    y = (y.astype(str) == event) if y.dtype.kind in "USO" else y.astype(bool)
    if x.size != y.size or x.size < 2:
        raise InputError(f"backlash ({x.size}) and double_sided ({y.size}): allowed two equal lengths >= 2")
    if not np.all(np.isfinite(x)):
        raise InputError("backlash: non-finite values: allowed finite numbers")
    centre = (float(x.mean()), float(x.std()))
    b_star, median, spread, status, beta = _threshold(x, y, level, link, centre)
    boots = np.array([])
    if status == "separated":  # every resample would say the same
        low, high = float(x[y].max()), float(x[~y].min())
    elif status == "all-event":
        low, high = float(x.max()), math.inf
    elif status == "no-event":
        low, high = -math.inf, float(x.min())
    elif status in ("increasing", "not-converged"):
        low = high = math.nan
    else:
        rng = np.random.default_rng(seed)
        boots = np.array([_threshold(x[i], y[i], level, link, centre, beta)[0]
                          for i in (rng.integers(0, x.size, x.size) for _ in range(n_boot))])
    defined = boots[~np.isnan(boots)]
    if boots.size:
        if defined.size:
            alpha = 1 - conf
            low = float(np.quantile(defined, alpha / 2, method="lower"))
            high = float(np.quantile(defined, 1 - alpha / 2, method="higher"))
        else:
            low = high = math.nan
    below = y[x <= b_star] if not math.isnan(b_star) else y[:0]
    return {"b_star": float(b_star), "low": low, "high": high, "b_median": median, "spread": spread,
            "level": level, "conf": conf, "link": link, "status": status, "n": int(x.size),
            "n_event": int(y.sum()), "fraction_below": float(below.mean()) if below.size else math.nan,
            "n_boot": int(boots.size), "n_boot_undefined": int(boots.size - defined.size)}


# --------------------------------------------------------------------------------------------------
# Sobol' sensitivity indices
# --------------------------------------------------------------------------------------------------

def _salib():
    try:
        from SALib.analyze import sobol as analyze
        from SALib.sample import sobol as sample
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise ImportError("Sobol' indices need SALib (pip install SALib)") from exc
    return sample, analyze


@dataclasses.dataclass(frozen=True)
class SobolDesign:
    """What :func:`sobol_indices` needs to know about a design: JSON-able (:meth:`to_dict`), so the
    job that gathers the outputs can rebuild it (:meth:`from_dict`) and the samples (``sobol_design``
    of :meth:`spec`).

    Attributes
    ----------
    names : tuple of str
        The parameters, sorted.
    n_base : int
        N, the base sample size (a power of two).
    seed : int
        The design's seed.
    config : dict
        Canonical tolerance config (:func:`spec_config`).
    bounds : dict
        The physical bounds the spec was parsed with, ``{name: (low, high)}``.
    """

    names: tuple
    n_base: int
    seed: int
    config: dict       # canonical tolerance config (spec_config)
    bounds: dict       # the physical bounds the spec was parsed with

    @property
    def n_rows(self) -> int:
        """N·(d + 2): the model evaluations the design needs."""
        return self.n_base * (len(self.names) + 2)

    @property
    def problem(self) -> dict:
        """SALib's problem dict: the unit hypercube, one dimension per parameter."""
        d = len(self.names)
        return {"num_vars": d, "names": list(self.names), "bounds": [[0.0, 1.0]] * d}

    def spec(self) -> dict[str, Tolerance]:
        """The tolerances, parsed again from :attr:`config` and :attr:`bounds` (``{name: Tolerance}``)."""
        return parse_spec(self.config, {k: tuple(v) for k, v in self.bounds.items()})

    def to_dict(self) -> dict:
        """JSON-ready form (infinite bounds as None), for :meth:`from_dict`."""
        return {"names": list(self.names), "n_base": self.n_base, "seed": self.seed, "config": self.config,
                "bounds": {k: [None if math.isinf(v) else v for v in b] for k, b in self.bounds.items()}}

    @classmethod
    def from_dict(cls, data: Mapping) -> "SobolDesign":
        """The design from :meth:`to_dict`'s mapping.

        Parameters
        ----------
        data : Mapping
            ``names, n_base, seed, config, bounds`` (None for no bound).

        Returns
        -------
        SobolDesign
        """
        bounds = {k: (-math.inf if low is None else float(low), math.inf if high is None else float(high))
                  for k, (low, high) in data["bounds"].items()}
        return cls(tuple(data["names"]), int(data["n_base"]), int(data["seed"]), dict(data["config"]), bounds)


def sobol_design(spec, n_base: int, seed: int, *, rows: tuple[int, int] | None = None):
    """The parameter samples of a Sobol'-index design and its handle: ``(samples, design)``.

    The design is Saltelli's (SALib ``SALib.sample.sobol.sample``, ``calc_second_order=False``): base
    matrices A and B from one scrambled Sobol' sequence of dimension 2d, and for each parameter i the
    matrix AB_i = A with column i from B, interleaved per base row as SALib's analysis expects. It
    needs **N·(d + 2) model evaluations** (N = ``n_base``, d parameters; ``design.n_rows``): e.g. 4
    tolerances, N = 1024 → 6144 runs. N should be a power of two (rounded up with a warning).

    Non-uniform distributions: SALib samples the unit hypercube ([0, 1] bounds for every parameter);
    each column is then mapped through that parameter's inverse CDF here (:meth:`Tolerance.ppf`), so
    the indices are those of the parameters as distributed, and SALib only sees the outputs.

    ``rows=(i0, i1)``: only those rows of the whole design (the design is deterministic for a seed);
    concatenate the outputs of all rows, in order, for :func:`sobol_indices`.

    Parameters
    ----------
    spec : dict
        What :func:`parse_spec` returned (``{name: Tolerance}``), or a config mapping (then parsed
        without physical bounds).
    n_base : int
        N, the base sample size (a power of two).
    seed : int
        Seed of the scrambling.
    rows : tuple of int, optional
        (i0, i1), 0 ≤ i0 ≤ i1 ≤ N·(d + 2).

    Returns
    -------
    samples : dict
        ``{name: array}`` of the rows, in the parameters' units.
    design : SobolDesign

    Raises
    ------
    InputError
        n_base not an integer ≥ 1, rows out of range, or a config that does not parse.
    ImportError
        SALib is not installed.

    Warns
    -----
    UserWarning
        n_base is not a power of two (rounded up).

    References
    ----------
    A. Saltelli, P. Annoni, I. Azzini, F. Campolongo, M. Ratto, S. Tarantola, "Variance based
    sensitivity analysis of model output. Design and estimator for the total sensitivity index",
    Comput. Phys. Commun. 181, 259-270 (2010); M. J. W. Jansen, "Analysis of variance designs for
    model output", Comput. Phys. Commun. 117, 35-43 (1999); J. Herman, W. Usher, "SALib: An
    open-source Python library for sensitivity analysis", J. Open Source Softw. 2(9), 97 (2017).
    """
    tol = _as_spec(spec)
    sample, _ = _salib()
    n = _rounded(n_base, "n_base")
    design = SobolDesign(tuple(tol), n, int(seed), spec_config(tol),
                         {k: t.bounds for k, t in tol.items() if t.bounds != (-math.inf, math.inf)})
    i0, i1 = _rows(rows, design.n_rows)
    u = sample.sample(design.problem, n, calc_second_order=False, scramble=True,
                      seed=np.random.default_rng(seed))[i0:i1]
    return {name: t.ppf(u[:, j]) for j, (name, t) in enumerate(tol.items())}, design


def sobol_indices(design: SobolDesign, outputs, *, conf: float = 0.95, n_resamples: int = 1000,
                  seed: int | None = None) -> list[dict]:
    """First-order and total Sobol' indices of a scalar output, one row per parameter:
    ``{parameter, S1, S1_conf, ST, ST_conf}``, the intervals being S1 ± S1_conf, ST ± ST_conf.

    ``outputs``: the model output on all ``design.n_rows`` = N·(d + 2) rows, in design order.
    Computed by SALib ``SALib.analyze.sobol.analyze`` (outputs standardised first): S1 by the
    Saltelli et al. (2010) estimator mean(f(B)·(f(AB_i) − f(A)))/V, ST by Jansen's
    ½·mean((f(A) − f(AB_i))²)/V. ``*_conf`` is the half-width z·sd of ``n_resamples`` bootstrap
    resamples of the N base rows (seeded: ``seed``, default the design's), at ``conf``; it treats the
    Sobol' rows as independent, so it is conservative-ish. A constant output has no variance to share:
    the indices are nan (with a warning).

    Parameters
    ----------
    design : SobolDesign
        The design the outputs belong to.
    outputs : array_like
        (N·(d + 2),) finite model outputs, in design order.
    conf : float
        Confidence level of the intervals.
    n_resamples : int
        Bootstrap resamples.
    seed : int, optional
        Seed of the resampling; default the design's.

    Returns
    -------
    list of dict
        ``{parameter, S1, S1_conf, ST, ST_conf}`` per parameter, in name order.

    Raises
    ------
    InputError
        Not N·(d + 2) outputs, or a non-finite one.
    ImportError
        SALib is not installed.

    Warns
    -----
    UserWarning
        A constant output (the indices are nan).

    References
    ----------
    A. Saltelli, P. Annoni, I. Azzini, F. Campolongo, M. Ratto, S. Tarantola, "Variance based
    sensitivity analysis of model output. Design and estimator for the total sensitivity index",
    Comput. Phys. Commun. 181, 259-270 (2010); M. J. W. Jansen, "Analysis of variance designs for
    model output", Comput. Phys. Commun. 117, 35-43 (1999); J. Herman, W. Usher, "SALib: An
    open-source Python library for sensitivity analysis", J. Open Source Softw. 2(9), 97 (2017).
    """
    _, analyze = _salib()
    y = np.asarray(outputs, dtype=float).ravel()
    if y.size != design.n_rows:
        raise InputError(f"outputs: {y.size} values: allowed {design.n_rows} = N·(d + 2) = "
                         f"{design.n_base}·({len(design.names)} + 2), one per design row")
    bad = int(np.count_nonzero(~np.isfinite(y)))
    if bad:
        raise InputError(f"outputs: {bad} non-finite values: allowed finite numbers (drop or re-run "
                         f"those cases; Sobol' estimators need every row)")
    if np.ptp(y) == 0:
        warnings.warn("sobol_indices: the output is constant: indices undefined (nan)", UserWarning, stacklevel=2)
        return [{"parameter": k, "S1": math.nan, "S1_conf": math.nan, "ST": math.nan, "ST_conf": math.nan}
                for k in design.names]
    # SALib falls back to the global numpy state for a seed of 0: give it seed + 1 (never 0)
    result = analyze.analyze(design.problem, y, calc_second_order=False, num_resamples=n_resamples,
                             conf_level=conf, seed=(design.seed if seed is None else int(seed)) + 1)
    return [{"parameter": k, "S1": float(result["S1"][j]), "S1_conf": float(result["S1_conf"][j]),
             "ST": float(result["ST"][j]), "ST_conf": float(result["ST_conf"][j])}
            for j, k in enumerate(design.names)]
