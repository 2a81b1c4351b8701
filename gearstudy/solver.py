"""Steady-state response of one case: transient, shooting, steady window, regime, exponents.

``simulate(pair)`` starts from rest at the static equilibrium of the mean load (or from
``x0``) and finds the steady state on the stroboscopic section t = j·T (T the mesh
period) with the exact propagator of ``gearstudy.kernel``:

1. **Shooting.**  After a short transient, Newton on P^k(x) = x (P the stroboscopic
   map, its Jacobian the monodromy matrix, saltation included) for the period k that the
   recent section points suggest, k ≤ 16.  The orbit is accepted only as the attractor of
   *this* trajectory: Newton converged, every Floquet multiplier inside the unit circle,
   and the trajectory's last section points (integrated on where there are too few)
   follow the linearised approach to the orbit (so it is inside the orbit's linear
   neighbourhood and converges to it).
2. **Fallback: integration.**  Otherwise the trajectory runs on until its section points
   repeat with a period k ≤ 16 to rtol (the transient grows geometrically, shooting is
   retried at each stage).  A response that never settles is classified by its largest
   Lyapunov exponent (Benettin): chaotic if > 0 beyond its error, quasi-periodic if ≈ 0,
   otherwise ``not converged``.

Periodic orbits get their Lyapunov spectrum from the Floquet multipliers (exact); the
Benettin estimate is available as a cross-check (``benettin_check``).
"""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from . import kernel, model
from .lyapunov import fit_exponents
from .params import GearPair
from .vocabulary import REGIMES, STATUS  # noqa: F401  (re-exported: the one vocabulary)

MAX_PERIOD = 16

# Transient before the first shooting attempt (mesh periods): enough for the start-up
# impact sequence to pass; the stages then grow by GROWTH up to max_transient_s.
FIRST_STAGE_PERIODS = 8
GROWTH = 4
CHUNK_S, MIN_CHUNK_PERIODS = 0.1, 32  # brute force: test for a period every 0.1 s (≥ 32 periods)
CHUNK_HISTORY = 3 * MIN_CHUNK_PERIODS
NEWTON_MAX_ITER = 25
NEWTON_TOL = 1e-6          # Newton runs to NEWTON_TOL·tol (or until rounding stalls it): the orbit to ~1e-14 of its range
CANDIDATES_PER_STAGE = 3   # periods tried by Newton per stage (k = 1 and the best recurrences)
LINEAR_CHECK_RTOL = 0.1    # the trajectory follows the linearised approach to within 10 % ...
LINEAR_CHECK_CYCLES = 4    # ... over its last 4 orbit periods
QR_CONTRACTION = 4.0       # re-orthonormalise before the fastest mode contracts by e^-4
RESOLVED = 1e-6            # eig(M) gives log|μ| to ~1e-10 for |μ| above this fraction of max|μ|
ORTHOGONAL_PERIODS = 8     # orthogonal iteration for the unresolved multipliers (orbit periods)
QUASI_PERIODIC_RTOL = 1e-3  # |LLE| ≈ 0: against the slowest decay rate of the linear system
_TINY = np.finfo(float).tiny  # floor of |μ| before the log (an unresolved multiplier may come out as 0)


@dataclasses.dataclass(frozen=True)
class SolverOptions:
    """Options of :func:`simulate` (the config's ``solver`` section)."""

    samples_per_period: int = 32     # sample steps per mesh period (raised for slow meshes)
    rtol: float = 1e-8               # steady when section points repeat to rtol·max(e_r, b)
    max_transient_s: float = 30.0    # give up (not converged) after this much simulated time
    window_periods: int = 64         # recorded steady window (rounded up to whole orbit periods)
    lyapunov_window_s: float = 1.0   # first Benettin averaging window, doubled until converged
    lyapunov_max_s: float = 32.0
    lyapunov_rtol: float = 0.005     # Benettin: the two halves agree to this fraction of |LLE|
    lyapunov: bool = True            # False: no exponents, no multipliers
    shooting: bool = True            # False: brute-force integration only (validation)
    benettin_check: bool = False     # also run Benettin on periodic orbits (cross-check of Floquet)
    repeat_orbit: bool = True        # periodic: record one orbit period and repeat it over the window

    def __post_init__(self):
        for name, lo in (("samples_per_period", 4), ("rtol", 0.0), ("max_transient_s", 0.0),
                         ("window_periods", 1), ("lyapunov_window_s", 0.0), ("lyapunov_max_s", 0.0),
                         ("lyapunov_rtol", 0.0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
                    math.isfinite(value) and value > lo):
                raise ValueError(f"{name} = {value!r} is out of range: allowed > {lo}")
        for name in ("samples_per_period", "window_periods"):
            if getattr(self, name) != int(getattr(self, name)):
                raise ValueError(f"{name} = {getattr(self, name)!r} must be a whole number")
        for name in ("lyapunov", "shooting", "benettin_check", "repeat_orbit"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"{name} = {getattr(self, name)!r}: allowed true or false")

    @classmethod
    def from_mapping(cls, values: dict | None) -> "SolverOptions":
        items = tuple(sorted((values or {}).items()))
        try:
            return _options_from_items(cls, items)
        except TypeError:  # an unhashable value: validate it the long way
            return cls._from_items(items)

    @classmethod
    def _from_items(cls, items) -> "SolverOptions":
        values = dict(items)
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ValueError(f"unknown solver option {unknown[0]!r}: allowed {', '.join(sorted(known))}")
        return cls(**values)


@functools.lru_cache(maxsize=64)  # a stage passes the same options to every case
def _options_from_items(cls, items):
    return cls._from_items(items)


@dataclasses.dataclass
class CaseResult:
    """Steady-state response of one case (SI units). Arrays cover the steady window."""

    status: str
    regime: str
    motion: str
    period: int | None
    mesh_hz: float
    samples_per_period: int
    transient_s: float        # time until the response is within rtol of the steady state
    method: str               # "shooting", "integration", or "" (not converged / failed)
    dte_min_m: float
    dte_max_m: float
    dte_rms_m: float
    dte_amp_m: float
    force_rms_N: float
    force_max_N: float
    impacts_per_period: dict
    lle_per_s: float
    lle_error_per_s: float
    lyapunov_spectrum_per_s: np.ndarray
    floquet_multipliers: np.ndarray | None
    benettin_lle_per_s: float  # Benettin estimate (non-periodic, or periodic with benettin_check)
    benettin_error_per_s: float
    message: str
    t_s: np.ndarray
    theta1_rad: np.ndarray
    theta2_rad: np.ndarray
    dtheta1_rad_s: np.ndarray
    dtheta2_rad_s: np.ndarray
    dte_m: np.ndarray
    dte_rate_m_s: np.ndarray
    poincare: np.ndarray
    final_state: np.ndarray
    convergence_m: np.ndarray  # transient: max |P_j − P_{j−k}| per mesh period (metres)

    # ---- derived statistics (honest names; the fields above are kept as they were) ----
    # dte_rms_m / force_rms_N are RMS of the *total* signal (mean included); the *_osc
    # values are the RMS of the oscillating part (the standard deviation over the window).
    # force_max_N is the peak of |total mesh force|, not of its dynamic part.

    @property
    def dte_mean_m(self) -> float:
        """Mean of δ over the steady window (m)."""
        return float(np.mean(self.dte_m)) if len(self.dte_m) else math.nan

    @property
    def dte_rms_osc_m(self) -> float:
        """RMS of the oscillating part of δ, √(mean((δ − mean δ)²)) (m); dte_rms_m includes the mean."""
        return float(np.std(self.dte_m)) if len(self.dte_m) else math.nan

    def mesh_force(self, pair: GearPair) -> np.ndarray:
        """Total mesh force k_m(t) f(δ) + c δ̇ over the window (N), as force_rms_N / force_max_N use it."""
        return model.mesh_force_N(pair, self.dte_m, self.dte_rate_m_s, self.t_s)

    def force_stats(self, pair: GearPair) -> dict:
        """Mean, min, RMS of the oscillating part and peak of the dynamic part of the mesh force (N)."""
        if not len(self.dte_m):
            return {"force_mean_N": math.nan, "force_min_N": math.nan, "force_rms_osc_N": math.nan,
                    "force_dyn_peak_N": math.nan}
        force = self.mesh_force(pair)
        mean = float(np.mean(force))
        return {"force_mean_N": mean, "force_min_N": float(np.min(force)),
                "force_rms_osc_N": float(np.std(force)), "force_dyn_peak_N": float(np.max(np.abs(force - mean)))}

    def contact_state(self, pair: GearPair) -> np.ndarray:
        """Per sample: "drive" (δ > b), "none" (|δ| ≤ b: teeth apart) or "back" (δ < −b)."""
        b = pair.backlash_m
        return np.where(self.dte_m > b, "drive", np.where(self.dte_m < -b, "back", "none"))

    def section_dte(self, pair: GearPair, phase: float = 0.0):
        """(δ, δ̇) on the Poincaré section t = t0 + (j + phase)·T of the window (``poincare``
        is the raw state; this is δ).  phase 0: the stroboscopic points of the solver; other
        phases: on the sample grid, so phase·samples_per_period must be a whole number."""
        if phase == 0.0:
            return model.stroboscopic_dte(pair, self.poincare)
        N = self.samples_per_period
        m = phase * N
        if not (0.0 <= phase < 1.0) or abs(m - round(m)) > 1e-9 * N:
            raise ValueError(f"Poincaré phase {phase!r}: allowed k/{N} for k = 0..{N - 1} "
                             f"(the sample grid; raise samples_per_period for a finer one)")
        m = int(round(m))
        return self.dte_m[m::N].copy(), self.dte_rate_m_s[m::N].copy()

    def timeseries(self, pair: GearPair):
        """The steady window as a table, one row per sample, units in the column names."""
        import pandas as pd

        return pd.DataFrame({
            "t_s": self.t_s, "theta1_rad": self.theta1_rad, "theta2_rad": self.theta2_rad,
            "dtheta1_rad_s": self.dtheta1_rad_s, "dtheta2_rad_s": self.dtheta2_rad_s,
            "dte_m": self.dte_m, "dte_rate_m_s": self.dte_rate_m_s,
            "mesh_force_N": self.mesh_force(pair) if len(self.dte_m) else np.zeros(0),
            "contact_state": self.contact_state(pair),
        })

    def summary(self, pair: GearPair | None = None) -> dict:
        """JSON-ready scalars (the `gearstudy case --json` object); with ``pair`` also the
        mesh-force statistics that need it."""
        fm = self.floquet_multipliers
        out = {
            "status": self.status, "regime": self.regime, "motion": self.motion,
            "period": self.period, "mesh_hz": self.mesh_hz, "transient_s": self.transient_s,
            "method": self.method,
            "dte_min": self.dte_min_m, "dte_max": self.dte_max_m, "dte_rms": self.dte_rms_m,
            "dte_amp": self.dte_amp_m, "force_rms": self.force_rms_N, "force_max": self.force_max_N,
            "impacts_per_period": self.impacts_per_period,
            "lle": self.lle_per_s, "lle_error": self.lle_error_per_s,
            "lyapunov_spectrum": [float(v) for v in self.lyapunov_spectrum_per_s],
            "floquet_multipliers": None if fm is None else [
                {"re": float(m.real), "im": float(m.imag), "abs": float(abs(m))} for m in fm],
            "samples_per_period": self.samples_per_period, "message": self.message,
            "dte_mean": self.dte_mean_m, "dte_rms_osc": self.dte_rms_osc_m,
        }
        if pair is not None:
            stats = self.force_stats(pair)
            out.update(force_mean=stats["force_mean_N"], force_rms_osc=stats["force_rms_osc_N"])
        return out


def detect_period(poincare: np.ndarray, scale: np.ndarray, tol: float) -> int | None:
    """Smallest k ≤ 16 with the last max(2k, 8) Poincaré points repeating after k to tol.

    A decaying transient mode near a multiple of the stroboscopic frequency (here the
    52 Hz mode against 625/12 Hz) makes P_j − P_{j−12} small long before the orbit has
    settled.  So k is refused while a smaller k' is still closing in (residual within
    1000·tol): the true minimal period keeps every smaller residual at orbit scale.
    """
    P = poincare * scale
    residual = []
    for k in range(1, MAX_PERIOD + 1):
        m = max(2 * k, 8)
        if len(P) < m + k:
            return None
        residual.append(np.max(np.abs(P[-m:] - P[-m - k:-k])))
        if residual[-1] < tol:
            return k if min(residual) >= residual[-1] and all(r > 1e3 * tol for r in residual[:-1]) else None
    return None


def candidate_periods(poincare: np.ndarray, scale: np.ndarray):
    """Periods to try by Newton, lazily: 1, then the k whose recent recurrence |P_j − P_{j−k}|
    is smallest (computed only if k = 1 is refused)."""
    yield 1
    P = poincare * scale
    scores = []
    for k in range(2, MAX_PERIOD + 1):
        if len(P) >= 2 * k:
            scores.append((float(np.max(np.abs(P[-k:] - P[-2 * k:-k]))), k))
    yield from (k for _, k in sorted(scores)[:CANDIDATES_PER_STAGE - 1])


def classify_regime(visited: np.ndarray) -> str:
    back, free, drive = (bool(v) for v in visited)
    if back:
        return "double-sided"
    if free and drive:
        return "single-sided"
    return "no-contact" if free else "no-impact"


class _Case:
    """One gear pair on the stroboscopic section: tables, scales, tolerances."""

    def __init__(self, pair: GearPair, opts: SolverOptions):
        self.pair, self.opts = pair, opts
        self.N = kernel.samples_per_period_for(pair, opts.samples_per_period)
        self.tab = kernel.build_tables(pair, self.N)
        self.T = pair.mesh_period_s
        self.scale = model.state_scale_m(pair)
        self.tol = opts.rtol * max(pair.er, pair.backlash_m, 1e-6)
        rates = np.abs(self.tab.lam.real).ravel()
        self.rates = rates[rates > 0.0]  # decay rates of every linear system (1/s); 0: free flight

    def region_at_section(self, x) -> int:
        return model.region_of(float(self.tab.cd @ x - self.tab.e[0]), self.pair.backlash_m)

    def distance_m(self, a, b) -> float:
        return float(np.abs((a - b) * self.scale).max())

    def shoot(self, x_guess, n, k):
        """Newton on P^k(x) = x from x_guess at global step n (a period boundary):
        (x*, monodromy) of a converged orbit, or None."""
        if n % self.N:
            raise ValueError("shooting starts on the section: n must be a whole number of periods")
        try:
            return kernel.shoot(self.tab, x_guess, k, self.scale, NEWTON_TOL * self.tol, self.tol, NEWTON_MAX_ITER)
        except Exception as exc:  # a singular M − I inside the compiled Newton (a multiplier at +1)
            if "singular" in str(exc).lower():
                return None
            raise

    def minimal_period(self, x_star, flow, k) -> int:
        """Smallest divisor d of k with P^d(x*) = x* (to tol)."""
        for d in range(1, k):
            if k % d == 0 and self.distance_m(flow.poincare[d - 1], x_star) <= self.tol:
                return d
        return k


def _settle(case: _Case, x, n, region):
    """Transient + shooting (+ brute-force fallback) on the section. Returns a dict with
    x (on the section), n, region, period, method, transient_s, multipliers, history."""
    opts, N, T = case.opts, case.N, case.T
    max_periods = int(math.ceil(opts.max_transient_s / T))
    chunk = max(MIN_CHUNK_PERIODS, int(CHUNK_S / T))  # brute force: period test after each chunk
    points = []
    x_start = x.copy()
    next_shot = FIRST_STAGE_PERIODS
    done = 0
    while done < max_periods:
        periods = min(chunk, next_shot - done if opts.shooting else chunk, max_periods - done)
        flow = kernel.propagate(case.tab, x, n, region, periods)
        if flow.status:
            return {"status": flow.status, "n": n + periods * N}
        region = flow.region
        n += periods * N
        done += periods
        points.append(flow.poincare)
        recent = np.concatenate(points[-3:])[-4 * MAX_PERIOD - CHUNK_HISTORY:]
        if opts.shooting and done >= next_shot:
            next_shot *= GROWTH
            trajectory = np.concatenate([x_start[None]] + points)
            for k in candidate_periods(recent, case.scale):
                found = _accept_orbit(case, trajectory, n, region, k)
                if found is not None:
                    found["history"] = trajectory[1:]
                    return found
        period = detect_period(recent, case.scale, case.tol)
        if period:
            return {"status": 0, "x": x, "n": n, "region": region, "period": period, "method": "integration",
                    "transient_s": n * case.tab.h, "history": np.concatenate(points), "multipliers": None}
    return {"status": 0, "x": x, "n": n, "region": region, "period": None, "method": "",
            "transient_s": n * case.tab.h, "history": np.concatenate(points) if points else np.zeros((0, len(x))),
            "multipliers": None}


def _accept_orbit(case: _Case, trajectory, n, region, k):
    """A stable period-k orbit that the trajectory approaches, or None.

    trajectory: its section points, the last one (at step n, in contact state `region`)
    the start of Newton.  Over its last LINEAR_CHECK_CYCLES orbit periods (integrated on
    if it is shorter) it must follow the linearised approach M^j (x − x*) to within
    LINEAR_CHECK_RTOL: it is then in the orbit's linear neighbourhood, where |μ| < 1 makes
    it converge.
    """
    x_end = trajectory[-1]
    shot = case.shoot(x_end, n, k)
    if shot is None:
        return None
    x_star, M, mu = shot
    if k > 1:
        orbit = kernel.propagate(case.tab, x_star.copy(), n, case.region_at_section(x_star), k)
        d = case.minimal_period(x_star, orbit, k)
        if d != k:
            flow = kernel.monodromy(case.tab, x_star.copy(), n, case.region_at_section(x_star), d)
            if flow.status:
                return None
            M = flow.jacobian
            mu = np.linalg.eigvals(M)
    else:
        d = 1
    mu_max = float(np.abs(mu).max())
    if not mu_max < 1.0:
        return None
    d_end = case.distance_m(x_end, x_star)
    if d_end > case.tol:
        span = LINEAR_CHECK_CYCLES * d
        if len(trajectory) > span:
            first, last = trajectory[-1 - span], x_end
        else:
            first, last = x_end, x_end.copy()
            if kernel.propagate(case.tab, last, n, region, span).status:
                return None
        predicted = first - x_star
        for _ in range(LINEAR_CHECK_CYCLES):
            predicted = M @ predicted
        if case.distance_m(last - x_star, predicted) > LINEAR_CHECK_RTOL * case.distance_m(predicted, 0.0) + case.tol:
            return None
        # time for the deviation to shrink below tol at the slowest rate
        settle = d * case.T * math.log(case.tol / d_end) / math.log(mu_max) if mu_max > 0.0 else 0.0
    else:
        settle = 0.0
    order = _multiplier_order(mu)
    return {"status": 0, "x": x_star.copy(), "n": n, "region": case.region_at_section(x_star), "period": d,
            "method": "shooting", "transient_s": n * case.tab.h + settle, "multipliers": mu[order],
            "monodromy_x": x_star}


def _floquet_spectrum(case: _Case, x_star, n, k, mu):
    """Lyapunov spectrum of a period-k orbit: log|μ_i| / (kT), descending.

    eig(M) resolves the multipliers within RESOLVED of the largest; slower-decaying ones
    are lost in M's rounding (at low speed they span 1e-13).  Those come from QR through
    the steps of ORTHOGONAL_PERIODS orbit periods (orthogonal iteration: the columns
    converge to the moduli in order; each period's Σ log R_ii is log|det M| to rounding),
    averaged over each conjugate pair and shifted to that exact total."""
    period_s = k * case.T
    moduli = np.abs(mu)
    rates = np.log(np.maximum(moduli, _TINY)) / period_s  # unresolved ones are replaced below
    resolved = moduli >= RESOLVED * moduli[0]
    if resolved.all():  # sorted: a conjugate pair's moduli may differ in the last digit
        return np.sort(rates)[::-1]
    nx = len(x_star)
    qr_every = max(1, int(QR_CONTRACTION / case.rates.max() / case.tab.h))
    flow = kernel.benettin(case.tab, x_star.copy(), n, case.region_at_section(x_star), ORTHOGONAL_PERIODS * k,
                           np.eye(nx), np.zeros(nx), qr_every)
    if flow.status:
        return None
    last = (flow.cum_log[-1] - flow.cum_log[-1 - k]) / period_s
    tail = np.flatnonzero(~resolved)
    i = 0
    while i < len(tail):  # conjugate pairs share their modulus
        j = tail[i]
        if i + 1 < len(tail) and mu[j].imag != 0.0 and np.isclose(mu[tail[i + 1]], np.conj(mu[j]), rtol=1e-3):
            rates[[j, tail[i + 1]]] = last[[j, tail[i + 1]]].mean()
            i += 2
        else:
            rates[j] = last[j]
            i += 1
    rates[tail] += (last.sum() - rates.sum()) / len(tail)
    return np.sort(rates)[::-1]


def _benettin(case: _Case, x, n, region):
    """Benettin spectrum from (x, n): (exponents, errors) after the averaging windows."""
    opts, tab, T = case.opts, case.tab, case.T
    nx = len(x)
    x = x.copy()
    Y, log_r = np.eye(nx), np.zeros(nx)
    qr_every = max(1, int(QR_CONTRACTION / case.rates.max() / tab.h))
    logs = []
    n_start = n
    target = int(math.ceil(opts.lyapunov_window_s / T))
    while True:
        done = sum(len(v) for v in logs)
        if done < target:
            flow = kernel.benettin(tab, x, n, region, target - done, Y, log_r, qr_every)
            if flow.status:
                return None, flow.status
            region = flow.region
            n += (target - done) * case.N
            logs.append(flow.cum_log)
        cum = np.concatenate(logs)
        t_log = n_start * tab.h + T * np.arange(1, len(cum) + 1)
        exponents, errors = fit_exponents(t_log, cum)
        if errors[0] <= opts.lyapunov_rtol * abs(exponents[0]) or len(cum) * T >= opts.lyapunov_max_s:
            return (exponents, errors), 0
        target = 2 * len(cum)


def simulate(pair: GearPair, options: SolverOptions | dict | None = None, *, x0=None, **option_values) -> CaseResult:
    """Steady-state response of one gear pair (see the module docstring).

    options: a SolverOptions, or its fields as a mapping / keyword arguments;
    x0: start state at t = 0 (continuation), default the static equilibrium.
    """
    if isinstance(options, SolverOptions):
        opts = dataclasses.replace(options, **option_values) if option_values else options
    else:
        opts = SolverOptions.from_mapping({**dict(options or {}), **option_values})
    case = _Case(pair, opts)
    nx = case.tab.A.shape[1]
    x = (model.static_equilibrium(pair, case.tab.xc, case.tab.xv) if x0 is None
         else np.array(x0, dtype=float)).copy()
    if x.shape != (nx,) or not np.isfinite(x).all():
        names = ", ".join(model.STATE_NAMES[model.state_kind(pair)])
        raise ValueError(f"x0 must be {nx} finite numbers [{names}]")
    region = model.region_of(float(case.tab.cd @ x - pair.em - pair.er * math.sin(pair.phi)), pair.backlash_m)

    s = _settle(case, x, 0, region)
    if s["status"]:
        return _failed_result(pair, case.N, s["n"] * case.tab.h, kernel.STATUS_MESSAGES[s["status"]])
    period = s["period"]
    history = s["history"] * case.scale
    k = period or 1
    convergence = np.abs(history[k:] - history[:-k]).max(axis=1) if len(history) > k else np.zeros(0)

    W = int(math.ceil(opts.window_periods / k) * k)
    n_window, x_window = s["n"], s["x"].copy()
    x = s["x"].copy()
    # a periodic orbit is recorded over one orbit period and repeated: its statistics over
    # whole periods are exact, and the repeated record is the orbit to within rtol
    recorded = period if (period and opts.repeat_orbit) else W
    win = kernel.record_window(case.tab, x, n_window, s["region"], recorded)
    if win.status:
        return _failed_result(pair, case.N, n_window * case.tab.h, kernel.STATUS_MESSAGES[win.status])
    repeats = W // recorded

    exponents, errors = np.full(nx, np.nan), np.full(nx, np.nan)
    floquet = s["multipliers"]
    benettin = None
    if opts.lyapunov:
        if period and floquet is None:
            flow = kernel.monodromy(case.tab, x_window.copy(), n_window, case.region_at_section(x_window), period)
            mu = np.linalg.eigvals(flow.jacobian)
            floquet = mu[_multiplier_order(mu)]
        if period is None or opts.benettin_check:
            benettin, code = _benettin(case, x.copy(), n_window + recorded * case.N, win.region)
            if code:
                return _failed_result(pair, case.N, n_window * case.tab.h, kernel.STATUS_MESSAGES[code])
        if period:
            exponents = _floquet_spectrum(case, x_window, n_window, period, floquet)
            if exponents is None:
                return _failed_result(pair, case.N, n_window * case.tab.h, kernel.STATUS_MESSAGES[kernel.DIVERGED])
            errors = np.zeros(nx)
        else:
            exponents, errors = benettin
    else:
        floquet = None
    lle, lle_err = float(exponents[0]), float(errors[0])
    # without contact switching (b = 0, or one contact state throughout) the system is linear:
    # a growing response is a linear (parametric) instability, not chaos, and has no steady state
    linear = pair.backlash_m == 0.0 or int(win.visited.sum()) == 1
    if period:
        motion, status, message = f"period-{period}", "ok", ""
    elif linear and lle > 2 * lle_err:
        return _failed_result(pair, case.N, n_window * case.tab.h,
                              "diverging: a linearly unstable response (parametric instability), growing at "
                              f"LLE {lle:.3g} ± {lle_err:.2g} 1/s: no steady state")
    elif lle > 2 * lle_err:
        motion, status, message = "chaotic", "ok", ""
    elif abs(lle) <= max(2 * lle_err, QUASI_PERIODIC_RTOL * case.rates.min()):
        motion, status, message = "quasi-periodic", "ok", ""
    else:
        motion, status = "unclassified", "not converged"
        message = (f"Poincaré points did not repeat (period <= {MAX_PERIOD}) to rtol={opts.rtol:g} within "
                   f"{opts.max_transient_s:g} s and LLE {lle:.3g} ± {lle_err:.3g} 1/s is neither > 0 nor ≈ 0")

    t = (n_window + np.arange(W * case.N)) * case.tab.h
    # statistics over the recorded periods (exact for an orbit), arrays over the window
    dte_rec = win.samples @ case.tab.cd - _repeat(case.tab.e[:-1], recorded)
    rate_rec = win.samples @ case.tab.cv - _repeat(case.tab.edot[:-1], recorded)
    force = model.mesh_force_N(pair, dte_rec, rate_rec, t[:len(dte_rec)])
    S = _repeat(win.samples, repeats)
    dte, rate = _repeat(dte_rec, repeats), _repeat(rate_rec, repeats)
    regime = classify_regime(win.visited) if status == "ok" else "unclassified"
    angles = model.angles_of(pair, S)
    return CaseResult(
        status=status, regime=regime, motion=motion, period=period, mesh_hz=pair.mesh_hz,
        samples_per_period=case.N, transient_s=float(s["transient_s"]),
        method=s["method"] if status == "ok" else "",
        dte_min_m=win.dte_min_m, dte_max_m=win.dte_max_m,
        dte_rms_m=_rms(dte_rec), dte_amp_m=float(0.5 * (win.dte_max_m - win.dte_min_m)),
        force_rms_N=_rms(force), force_max_N=float(np.abs(force).max()),
        impacts_per_period={"drive": win.onsets_drive / recorded, "back": win.onsets_back / recorded},
        lle_per_s=lle, lle_error_per_s=lle_err, lyapunov_spectrum_per_s=exponents,
        floquet_multipliers=floquet,
        benettin_lle_per_s=float(benettin[0][0]) if benettin else math.nan,
        benettin_error_per_s=float(benettin[1][0]) if benettin else math.nan,
        message=message, t_s=t, **angles, dte_m=dte, dte_rate_m_s=rate,
        poincare=_repeat(win.poincare, repeats), final_state=x.copy(), convergence_m=convergence)


def _multiplier_order(mu: np.ndarray) -> list:
    """Floquet multipliers by modulus, descending; a conjugate pair with +imag first."""
    values = mu.tolist()
    return sorted(range(len(values)), key=lambda i: (-round(abs(values[i]), 12), -round(values[i].imag, 12)))


def _rms(a: np.ndarray) -> float:
    return math.sqrt(float(a @ a) / len(a))


def _repeat(a: np.ndarray, times: int) -> np.ndarray:
    """a stacked `times` times along its first axis (np.tile without its Python overhead)."""
    out = np.empty((times * len(a),) + a.shape[1:], dtype=a.dtype)
    out.reshape((times,) + a.shape)[:] = a
    return out


def approach_history(pair: GearPair, res: CaseResult, x0=None, max_periods: int = 50_000):
    """(t_s, distance_m): the trajectory from x0 (default the static equilibrium) on the section,
    and its distance (metres on the line of action) from the steady period-k orbit of `res`
    at the same phase, over res.transient_s: the transient that shooting did not integrate."""
    if res.period is None or res.status != "ok":
        return np.zeros(0), np.zeros(0)
    tab = kernel.build_tables(pair, res.samples_per_period)
    scale = model.state_scale_m(pair)
    x = (model.static_equilibrium(pair, tab.xc, tab.xv) if x0 is None else np.array(x0, dtype=float)).copy()
    region = model.region_of(float(tab.cd @ x - tab.e[0]), pair.backlash_m)
    periods = int(min(max_periods, math.ceil(res.transient_s / pair.mesh_period_s)))
    flow = kernel.propagate(tab, x, 0, region, periods)
    first = int(round(res.t_s[0] * pair.mesh_hz))  # the window starts after `first` periods
    j = np.arange(1, periods + 1)
    orbit = res.poincare[(j - first - 1) % res.period]  # the orbit's section point at the same phase
    return j * pair.mesh_period_s, np.max(np.abs((flow.poincare - orbit) * scale), axis=1)


def _failed_result(pair: GearPair, N: int, transient_s: float, message: str) -> CaseResult:
    empty = np.zeros(0)
    nx = len(model.contact_vector(pair))
    nan4 = np.full(nx, math.nan)
    return CaseResult(
        status="failed", regime="unclassified", motion="unclassified", period=None,
        mesh_hz=pair.mesh_hz, samples_per_period=N, transient_s=transient_s, method="",
        dte_min_m=math.nan, dte_max_m=math.nan, dte_rms_m=math.nan, dte_amp_m=math.nan,
        force_rms_N=math.nan, force_max_N=math.nan,
        impacts_per_period={"drive": math.nan, "back": math.nan},
        lle_per_s=math.nan, lle_error_per_s=math.nan, lyapunov_spectrum_per_s=nan4,
        floquet_multipliers=None, benettin_lle_per_s=math.nan, benettin_error_per_s=math.nan,
        message=message, t_s=empty, theta1_rad=empty, theta2_rad=empty,
        dtheta1_rad_s=empty, dtheta2_rad_s=empty, dte_m=empty, dte_rate_m_s=empty,
        poincare=np.zeros((0, nx)), final_state=nan4, convergence_m=np.zeros(0))
