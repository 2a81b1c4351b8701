"""Steady-state response of one case: transient, shooting, steady window, regime, exponents.

``simulate(pair)`` starts from rest at the static equilibrium of the mean load (or from
``x0``) and finds the steady state on the stroboscopic section t = j·T (T the mesh
period) with the exact propagator of ``gearstudy.dynamics.kernel``:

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
import typing

import numpy as np

from gearstudy.core.errors import InputError
from gearstudy.core.vocabulary import FLANKS, REGIMES, STATUS  # noqa: F401  (re-exported: the one vocabulary)
from gearstudy.dynamics import kernel
from gearstudy.dynamics.lyapunov import fit_exponents, qr_reorthonormalize
from gearstudy.gearbox import model
from gearstudy.gearbox.params import GearPair

MAX_PERIOD = 16
RENAMED_OPTIONS = {"lyapunov_rtol": "lyapunov_rel_error"}  # options of 0.2 read under their new names
LONG_WINDOW = "long-window"
LONG_SECTION_S = 0.02   # the long window's stroboscopic period: whole periods of the fastest mesh, about this long

# Transient before the first shooting attempt (periods of the fastest mesh, at least one fundamental
# period): enough for the start-up impact sequence to pass; the stages then grow by GROWTH up to
# max_transient_s.  (Counts in periods of the fastest mesh are in fundamental periods for the pair.)
FIRST_STAGE_PERIODS = 8
GROWTH = 4
CHUNK_S, MIN_CHUNK_PERIODS = 0.1, 32  # brute force: test for a period every 0.1 s (≥ 32 mesh periods)
CHUNK_HISTORY = 3 * MIN_CHUNK_PERIODS
NEWTON_MAX_ITER = 25
NEWTON_TOL = 1e-6          # Newton runs to NEWTON_TOL·tol (or until rounding stalls it): the orbit to ~1e-14 of its range
CANDIDATES_PER_STAGE = 3   # periods tried by Newton per stage (k = 1 and the best recurrences)
FINAL_SHOT_PERIODS = 4 * MAX_PERIOD  # a last stage shorter than this (fundamental periods): shoot again at the budget's end
LINEAR_CHECK_RTOL = 0.1    # the trajectory follows the linearised approach to within 10 % ...
LINEAR_CHECK_CYCLES = 4    # ... over its last 4 orbit periods
QR_CONTRACTION = 4.0       # re-orthonormalise before the fastest mode contracts by e^-4
RESOLVED = 1e-6            # eig(M) gives log|μ| to ~1e-10 for |μ| above this fraction of max|μ|
ORTHOGONAL_PERIODS = 8     # orthogonal iteration for the unresolved multipliers (orbit periods)
QUASI_PERIODIC_RTOL = 1e-3  # |LLE| ≈ 0: against the slowest decay rate of the linear system
_TINY = np.finfo(float).tiny  # floor of |μ| before the log (an unresolved multiplier may come out as 0)


@dataclasses.dataclass(frozen=True)
class SolverOptions:
    """Options of :func:`simulate` (the config's ``solver`` section).

    Frozen and validated on construction.  The defaults below and :attr:`BOUNDS` are the one source
    of the solver's defaults and allowed ranges (``workflow/schemas/config.schema.yaml``'s ``solver``
    section states the same; ``tests/test_solver.py`` checks).  "Period" without more is a period of
    the fastest mesh (the pair: its mesh period).

    Attributes
    ----------
    samples_per_period : int
        Sample steps per period of the fastest mesh, raised where a fast mode or harmonic needs
        more (:func:`~gearstudy.dynamics.kernel.samples_per_T0_for`).  Default 32; a whole number,
        8 ≤ n ≤ 4096.
    rtol : float
        Steady when the section points repeat to rtol·max(e_r, b) (m; e_r with the transmission-error
        harmonics, at least 1 µm); Newton runs to 1e-6 of that.  Default 1e-8; 0 < rtol ≤ 0.01.
    max_transient_s : float
        Simulated time (s) after which the case gives up (``not converged``).  Default 30 s;
        0 < t ≤ 10000 s.
    window_periods : int
        The recorded steady window, in periods of the fastest mesh, rounded up to whole orbit
        periods.  Default 64; a whole number, 2 ≤ n ≤ 100000.
    lyapunov_window_s : float
        First Benettin averaging window (s), doubled until converged.  Default 1 s; > 0.
    lyapunov_max_s : float
        The time cap of Benettin's averaging (s): the doubling stops there.  Default 256 s; > 0.
    lyapunov_rel_error : float
        Benettin's precision target: the window doubles until the batch-means error of λ1 is below
        this fraction of |λ1| (of the slowest decay rate where λ1 is within 2 errors of 0: a
        quasi-periodic response), or the time cap; ``CaseResult.lyapunov_stop`` says which stopped
        it.  Default 0.02; > 0.
    lyapunov_exponents : int or None
        Benettin: the leading exponents it follows (None: all; periodic orbits get all of them, by
        Floquet).  Default None; a whole number ≥ 1, or None.
    lyapunov : bool
        False: no exponents, no multipliers (a response that never repeats is then
        ``not converged``).  Default True.
    shooting : bool
        False: brute-force integration only (validation).  Default True.
    benettin_check : bool
        Also run Benettin on periodic orbits (a cross-check of Floquet:
        :attr:`CaseResult.benettin_lle_per_s`).  Default False.
    repeat_orbit : bool
        Periodic: record one orbit period and repeat it over the window (its statistics over whole
        periods are exact).  Default True.
    long_transient_s : float
        A train whose T0 is too long for shooting (``Train.long_period``): the transient (s).
        Default 0.5 s; > 0.
    long_window_s : float
        Such a train's steady window (s; at least ``window_periods`` periods of the fastest mesh).
        Default 1 s; > 0.
    BOUNDS : dict
        Class constant: the allowed range of each numeric option, in JSON-schema words
        (``minimum``, ``exclusiveMinimum``, ``maximum``).
    NULLABLE : dict
        Class constant: the options that may be None, with what None means.

    Raises
    ------
    InputError
        A numeric option that is not a finite number (a bool is not one) or is outside its
        :attr:`BOUNDS`; ``samples_per_period``, ``window_periods`` or ``lyapunov_exponents`` not a
        whole number; a flag that is not a bool.  The message names the option and the allowed range.
    """

    samples_per_period: int = 32     # sample steps per period of the fastest mesh (raised where a fast mode needs more)
    rtol: float = 1e-8               # steady when section points repeat to rtol·max(e_r, b)
    max_transient_s: float = 30.0    # give up (not converged) after this much simulated time
    window_periods: int = 64         # recorded steady window (rounded up to whole orbit periods)
    lyapunov_window_s: float = 1.0   # first Benettin averaging window, doubled until converged
    lyapunov_max_s: float = 256.0    # Benettin's time cap: 2 % on the chaotic free-shaft pair needs ~150 s
    lyapunov_rel_error: float = 0.02  # Benettin: the window doubles until λ1's error is below this fraction of |λ1|
    lyapunov_exponents: int | None = None  # Benettin: the leading exponents it follows (None: all; periodic orbits: all, by Floquet)
    lyapunov: bool = True            # False: no exponents, no multipliers
    shooting: bool = True            # False: brute-force integration only (validation)
    benettin_check: bool = False     # also run Benettin on periodic orbits (cross-check of Floquet)
    repeat_orbit: bool = True        # periodic: record one orbit period and repeat it over the window
    # a train whose T0 is too long for shooting (Train.long_period): transient and window in seconds
    long_transient_s: float = 0.5
    long_window_s: float = 1.0

    # the allowed range of each numeric option, in JSON-schema words: the one source of the bounds
    # (workflow/schemas/config.schema.yaml's `solver` section states the same; tests/test_solver.py checks)
    BOUNDS: typing.ClassVar[dict] = {
        "samples_per_period": {"minimum": 8, "maximum": 4096},
        "rtol": {"exclusiveMinimum": 0.0, "maximum": 0.01},
        "max_transient_s": {"exclusiveMinimum": 0.0, "maximum": 10000.0},
        "long_transient_s": {"exclusiveMinimum": 0.0},
        "long_window_s": {"exclusiveMinimum": 0.0},
        "window_periods": {"minimum": 2, "maximum": 100000},
        "lyapunov_window_s": {"exclusiveMinimum": 0.0},
        "lyapunov_max_s": {"exclusiveMinimum": 0.0},
        "lyapunov_rel_error": {"exclusiveMinimum": 0.0},
        "lyapunov_exponents": {"minimum": 1},
    }
    NULLABLE: typing.ClassVar[dict] = {"lyapunov_exponents": "null (all of them)"}  # options that may be None

    def __post_init__(self):
        for name, bounds in self.BOUNDS.items():
            value = getattr(self, name)
            if value is None and name in self.NULLABLE:
                continue
            lo, hi = bounds.get("minimum", bounds.get("exclusiveMinimum")), bounds.get("maximum", math.inf)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
                    math.isfinite(value) and (value >= lo if "minimum" in bounds else value > lo) and value <= hi):
                allowed = (f"{'>=' if 'minimum' in bounds else '>'} {lo:g}"
                           + (f" and <= {hi:g}" if math.isfinite(hi) else "")
                           + (f", or {self.NULLABLE[name]}" if name in self.NULLABLE else ""))
                raise InputError(f"{name} = {value!r} is out of range: allowed {allowed}")
        for name in ("samples_per_period", "window_periods", "lyapunov_exponents"):
            if getattr(self, name) is not None and getattr(self, name) != int(getattr(self, name)):
                raise InputError(f"{name} = {getattr(self, name)!r} must be a whole number")
        for name in ("lyapunov", "shooting", "benettin_check", "repeat_orbit"):
            if not isinstance(getattr(self, name), bool):
                raise InputError(f"{name} = {getattr(self, name)!r}: allowed true or false")

    @classmethod
    def from_mapping(cls, values: dict | None) -> "SolverOptions":
        """Options from a mapping of field names (the config's ``solver`` section), validated.

        Parameters
        ----------
        values : dict or None
            ``{option: value}``; missing options take their defaults (None or ``{}``: all defaults).

        Returns
        -------
        SolverOptions
            Cached per distinct mapping (a stage passes the same options to every case); a mapping with
            an unhashable value is validated without the cache.

        Raises
        ------
        InputError
            An unknown option (the message lists the allowed ones), or a value out of range (as the
            constructor).
        """
        values = dict(values or {})
        for old, new in RENAMED_OPTIONS.items():  # 0.2's names, still read
            if old in values and new not in values:
                values[new] = values.pop(old)
        items = tuple(sorted(values.items()))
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
            raise InputError(f"unknown solver option {unknown[0]!r}: allowed {', '.join(sorted(known))}")
        return cls(**values)


@functools.lru_cache(maxsize=64)  # a stage passes the same options to every case
def _options_from_items(cls, items):
    return cls._from_items(items)


@dataclasses.dataclass(frozen=True)
class MeshResult:
    """One mesh's steady state: the pair's definitions applied to its δ and b.

    Statistics over the steady window (SI units).  Built by :func:`simulate`; the fields of a case
    that failed are NaN and its regime ``unclassified``.

    Attributes
    ----------
    name : str
        The mesh's name (the pair's single mesh has one too).
    mesh_hz : float
        Mesh frequency (Hz).
    regime : str
        ``no-impact``, ``single-sided``, ``double-sided`` or ``no-contact`` (by the contact states
        visited: :func:`classify_regime`); ``unclassified`` unless the case's status is ``ok``.
    impacts_per_period : dict
        Contact onsets per period of this mesh, ``{"drive", "back"}`` (1 per mesh period).
    dte_min_m, dte_max_m : float
        Exact extremes of δ over the window (m).
    dte_rms_m : float
        RMS of the total δ, mean included (m).
    dte_amp_m : float
        Half the range of δ (m).
    force_rms_N : float
        RMS of the total mesh force k_m(t) f(δ) + c δ̇ (N).
    force_max_N : float
        Peak |total mesh force| (N).
    contact_fractions : dict or None
        The long-window fallback: the fraction of the window's samples in each contact state,
        ``{"drive", "none", "back"}``; None otherwise.
    impacts_per_s : dict or None
        The long-window fallback: contact onsets per second on each flank, ``{"drive", "back"}``
        (1/s); None otherwise.
    flanks : dict or None
        The flanks touched, by the mesh's own periods (:func:`flank_fractions`): the time shares
        ``{"drive_only", "back_only", "both", "none"}``; None for a failed case.
    """

    name: str
    mesh_hz: float
    regime: str
    impacts_per_period: dict  # contact onsets per period of this mesh: {"drive", "back"}
    dte_min_m: float
    dte_max_m: float
    dte_rms_m: float          # RMS of the total δ (mean included)
    dte_amp_m: float          # half the range
    force_rms_N: float        # RMS of the total mesh force
    force_max_N: float        # peak |total mesh force|
    # the long-window fallback: fraction of the window's samples per contact state, and contact
    # onsets per second on each flank; None for a periodic case
    contact_fractions: dict | None = None   # {"drive", "none", "back"}
    impacts_per_s: dict | None = None       # {"drive", "back"}
    flanks: dict | None = None              # {"drive_only", "back_only", "both", "none"}

    def summary(self) -> dict:
        """JSON-ready scalars of the mesh (a row of ``gearstudy case --train … --json``'s ``meshes``).

        Returns
        -------
        dict
            ``name, mesh_hz, regime, impacts_per_period, dte_min, dte_max, dte_rms, dte_amp`` (m),
            ``force_rms, force_max`` (N), ``flanks`` (time shares); with the long-window fallback also
            ``contact_fractions`` and ``impacts_per_s``.
        """
        out = {"name": self.name, "mesh_hz": self.mesh_hz, "regime": self.regime,
               "impacts_per_period": dict(self.impacts_per_period), "dte_min": self.dte_min_m,
               "dte_max": self.dte_max_m, "dte_rms": self.dte_rms_m, "dte_amp": self.dte_amp_m,
               "force_rms": self.force_rms_N, "force_max": self.force_max_N}
        if self.flanks is not None:
            out["flanks"] = dict(self.flanks)
        if self.contact_fractions is not None:
            out.update(contact_fractions=dict(self.contact_fractions), impacts_per_s=dict(self.impacts_per_s))
        return out


@dataclasses.dataclass
class CaseResult:
    """Steady-state response of one case (SI units).

    Arrays cover the steady window; per-mesh arrays have one column per mesh (a pair: one).  The
    pair's scalars (``regime``, ``dte_min_m``, …) are those of its single mesh.  Returned by
    :func:`simulate`; a numerical failure is a CaseResult with status ``failed``, its values NaN and
    its arrays empty.

    Attributes
    ----------
    status : str
        ``ok``, ``not converged`` or ``failed`` (:data:`gearstudy.core.vocabulary.STATUS`).
    motion : str
        ``period-k``, ``chaotic``, ``quasi-periodic``, ``periodic (T0)`` (the long-window fallback,
        λ1 < 0: the period that repeats after T0 is not resolved) or ``unclassified``.
    period : int or None
        The orbit's period in fundamental periods T0 (the pair: mesh periods); None if the response
        is not periodic or not resolved.
    fundamental_hz : float
        1/T0 (Hz): the pair's mesh frequency, a train's greatest common divisor of its mesh
        frequencies.
    samples_per_section : int
        Sample steps per stroboscopic period: T0 (the long window: its section period).
    transient_s : float
        Time until the response is within rtol of the steady state (s); for an orbit found by
        shooting, the integrated time plus the approach at the slowest multiplier.
    method : str
        ``shooting``, ``integration``, ``long-window (…)``, or ``""`` (not converged / failed).
    meshes : tuple of MeshResult
        One per mesh, in the train's order.
    lle_per_s : float
        Largest Lyapunov exponent (1/s).
    lle_error_per_s : float
        Its 1σ standard error (1/s): 0 for an orbit (Floquet), batch means for Benettin
        (:func:`~gearstudy.dynamics.lyapunov.fit_exponents`).
    lyapunov_spectrum_per_s : numpy.ndarray
        Lyapunov exponents, descending (1/s); of an orbit from its Floquet multipliers, else
        Benettin's (the leading ``lyapunov_exponents`` of them).  NaN without ``lyapunov``.
    floquet_multipliers : numpy.ndarray or None
        Complex multipliers of the orbit's monodromy matrix by modulus, descending (a conjugate
        pair: +imag first); None if not periodic or without ``lyapunov``.
    benettin_lle_per_s, benettin_error_per_s : float
        Benettin's λ1 and its error (1/s): a non-periodic response, or an orbit with
        ``benettin_check``; NaN otherwise.
    message : str
        Why the case did not converge or failed; ``""`` if ok (the long window: its note).
    t_s : numpy.ndarray
        (samples,) times of the window's samples (s), one step (the stroboscopic period /
        samples_per_section) apart.
    angles_rad : numpy.ndarray
        (samples, bodies) body angles (rad); free shafts: in the frame of the last body.
    rates_rad_s : numpy.ndarray
        (samples, bodies) body rates (rad/s).
    dtes_m : numpy.ndarray
        (samples, meshes) dynamic transmission error δ_j (m).
    dte_rates_m_s : numpy.ndarray
        (samples, meshes) δ̇_j (m/s).
    poincare : numpy.ndarray
        (points, nx) the integrated state on the stroboscopic section over the window, at every
        period end (the long window: at every section start, the window's start first); rad and
        rad/s, free shafts: the reduced state (``System.state_names``).
    final_state : numpy.ndarray
        (nx,) the integrated state on the section at the end of the recorded window: ``x0`` of a
        continuation.
    convergence_m : numpy.ndarray
        The transient: max |P_j − P_{j−k}| per fundamental period, in metres on the lines of
        action.
    notes : tuple of str
        What a reader must know (the long-window fallback says why it was used).  Default ().
    mesh_periods_per_section : int
        Periods of the fastest mesh in the stroboscopic period.  Default 1.

    Notes
    -----
    The pair's shortcuts (mesh 0 of a train): ``dte_min_m``, ``dte_max_m``, ``dte_rms_m``,
    ``dte_amp_m`` (m), ``force_rms_N``, ``force_max_N`` (N), ``impacts_per_period`` of
    ``meshes[0]``; the arrays ``dte_m`` (m), ``dte_rate_m_s`` (m/s) of mesh 0 and ``theta1_rad``,
    ``theta2_rad`` (rad), ``dtheta1_rad_s``, ``dtheta2_rad_s`` (rad/s) of bodies 0 and 1.
    ``dte_rms_m`` and ``force_rms_N`` are RMS of the *total* signal (mean included);
    :attr:`dte_rms_osc_m` and :meth:`force_stats` give the oscillating part.
    """

    status: str
    motion: str
    period: int | None        # in fundamental periods T0 (the pair: mesh periods)
    fundamental_hz: float
    samples_per_section: int  # sample steps per stroboscopic period: T0 (the long window: its section period)
    transient_s: float        # time until the response is within rtol of the steady state
    method: str               # "shooting", "integration", or "" (not converged / failed)
    meshes: tuple             # MeshResult per mesh, in the train's order
    lle_per_s: float
    lle_error_per_s: float
    lyapunov_spectrum_per_s: np.ndarray
    floquet_multipliers: np.ndarray | None
    benettin_lle_per_s: float  # Benettin estimate (non-periodic, or periodic with benettin_check)
    benettin_error_per_s: float
    message: str
    t_s: np.ndarray
    angles_rad: np.ndarray     # (samples, bodies) in the frame of the last body for free shafts
    rates_rad_s: np.ndarray    # (samples, bodies)
    dtes_m: np.ndarray         # (samples, meshes)
    dte_rates_m_s: np.ndarray  # (samples, meshes)
    poincare: np.ndarray
    final_state: np.ndarray
    convergence_m: np.ndarray  # transient: max |P_j − P_{j−k}| per fundamental period (metres)
    notes: tuple = ()          # what a reader must know (the long-window fallback says why it was used)
    mesh_periods_per_section: int = 1  # periods of the fastest mesh in the stroboscopic period
    lyapunov_stop: str = ""            # what ended Benettin's averaging: "error target", "time cap" ("": not run)

    @property
    def samples_per_period(self) -> int | float:
        """Sample steps per period of the fastest mesh (the option ``samples_per_period``, raised
        where a fast mode or harmonic needs more; fractional where that raise is not a whole
        multiple of the meshes' periods in T0).
        """
        n, p = self.samples_per_section, self.mesh_periods_per_section
        return n // p if n % p == 0 else n / p

    @property
    def long_window(self) -> bool:
        """Classified from a long window (T0 too long for shooting): its section period is samples_per_section steps."""
        return self.method.startswith(LONG_WINDOW)

    # ---- the pair's scalars and arrays (its single mesh; mesh 0 of a train)

    @property
    def regime(self) -> str:
        """The regime of the single mesh; a train's as ``"name: regime, …"`` in mesh order."""
        if len(self.meshes) == 1:
            return self.meshes[0].regime
        return ", ".join(f"{m.name}: {m.regime}" for m in self.meshes)

    @property
    def mesh_hz(self) -> float:
        """Mesh frequency of mesh 0 (Hz): the pair's mesh frequency."""
        return self.meshes[0].mesh_hz

    dte_min_m = property(lambda self: self.meshes[0].dte_min_m)
    dte_max_m = property(lambda self: self.meshes[0].dte_max_m)
    dte_rms_m = property(lambda self: self.meshes[0].dte_rms_m)
    dte_amp_m = property(lambda self: self.meshes[0].dte_amp_m)
    force_rms_N = property(lambda self: self.meshes[0].force_rms_N)
    force_max_N = property(lambda self: self.meshes[0].force_max_N)
    impacts_per_period = property(lambda self: self.meshes[0].impacts_per_period)
    dte_m = property(lambda self: self.dtes_m[:, 0])
    dte_rate_m_s = property(lambda self: self.dte_rates_m_s[:, 0])
    theta1_rad = property(lambda self: self.angles_rad[:, 0])
    theta2_rad = property(lambda self: self.angles_rad[:, 1])
    dtheta1_rad_s = property(lambda self: self.rates_rad_s[:, 0])
    dtheta2_rad_s = property(lambda self: self.rates_rad_s[:, 1])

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

    def mesh_forces(self, system) -> np.ndarray:
        """Total mesh forces k_m(t) f(δ) + c δ̇ over the window (N), one column per mesh.

        Parameters
        ----------
        system : GearPair, Train or System
            The case's system (the result does not keep it).

        Returns
        -------
        numpy.ndarray
            (samples, meshes) forces (N).
        """
        return model.mesh_forces_N(system, self.dtes_m, self.dte_rates_m_s, self.t_s)

    def mesh_force(self, pair) -> np.ndarray:
        """Total mesh force k_m(t) f(δ) + c δ̇ of the pair over the window (N), as force_rms_N / force_max_N use it.

        Parameters
        ----------
        pair : GearPair
            The case's pair (mesh 0 of a train).

        Returns
        -------
        numpy.ndarray
            (samples,) force (N).
        """
        return self.mesh_forces(pair)[:, 0]

    def force_stats(self, pair) -> dict:
        """Mean, min, RMS of the oscillating part and peak of the dynamic part of the mesh force (N).

        Parameters
        ----------
        pair : GearPair
            The case's pair.

        Returns
        -------
        dict
            ``force_mean_N``, ``force_min_N``, ``force_rms_osc_N`` (the standard deviation over the
            window) and ``force_dyn_peak_N`` (max |F − mean F|), all N; NaN for an empty window.
        """
        if not len(self.dte_m):
            return {"force_mean_N": math.nan, "force_min_N": math.nan, "force_rms_osc_N": math.nan,
                    "force_dyn_peak_N": math.nan}
        force = self.mesh_force(pair)
        mean = float(np.mean(force))
        return {"force_mean_N": mean, "force_min_N": float(np.min(force)),
                "force_rms_osc_N": float(np.std(force)), "force_dyn_peak_N": float(np.max(np.abs(force - mean)))}

    def contact_states(self, system) -> np.ndarray:
        """Per sample and mesh: "drive" (δ > b), "none" (|δ| ≤ b: teeth apart) or "back" (δ < −b).

        Parameters
        ----------
        system : GearPair, Train or System
            The case's system (its backlash per mesh).

        Returns
        -------
        numpy.ndarray
            (samples, meshes) of str.
        """
        b = model.as_system(system).mesh_arrays["b"]
        return np.where(self.dtes_m > b, "drive", np.where(self.dtes_m < -b, "back", "none"))

    def contact_state(self, pair) -> np.ndarray:
        """The pair's contact state per sample, "drive", "none" or "back" (:meth:`contact_states`, mesh 0).

        Parameters
        ----------
        pair : GearPair
            The case's pair.

        Returns
        -------
        numpy.ndarray
            (samples,) of str.
        """
        return self.contact_states(pair)[:, 0]

    def section_dtes(self, system, phase: float = 0.0):
        """(δ_j, δ̇_j) on the Poincaré section t = t0 + (j + phase)·T0 of the window.

        ``poincare`` is the raw state.  phase 0: the stroboscopic points of the solver; other phases: on
        the sample grid, so phase·samples_per_section must be whole.

        Parameters
        ----------
        system : GearPair, Train or System
            The case's system.
        phase : float
            Phase of the section in the stroboscopic period, 0 ≤ phase < 1, a multiple of
            1/samples_per_section.

        Returns
        -------
        dte_m : numpy.ndarray
            (points, meshes) δ_j (m).
        dte_rate_m_s : numpy.ndarray
            (points, meshes) δ̇_j (m/s).

        Raises
        ------
        InputError
            A phase outside [0, 1) or off the sample grid.
        """
        if phase == 0.0 and not self.long_window:
            return model.stroboscopic_dtes(system, self.poincare)
        N = self.samples_per_section
        m = phase * N
        if not (0.0 <= phase < 1.0) or abs(m - round(m)) > 1e-9 * N:
            raise InputError(f"Poincaré phase {phase!r}: allowed k/{N} for k = 0..{N - 1} "
                             f"(the sample grid; raise samples_per_period for a finer one)")
        m = int(round(m))
        return self.dtes_m[m::N].copy(), self.dte_rates_m_s[m::N].copy()

    def section_dte(self, pair, phase: float = 0.0):
        """(δ, δ̇) of the pair on the Poincaré section (:meth:`section_dtes`, mesh 0).

        Parameters
        ----------
        pair : GearPair
            The case's pair.
        phase : float
            As for :meth:`section_dtes`.

        Returns
        -------
        dte_m : numpy.ndarray
            (points,) δ (m).
        dte_rate_m_s : numpy.ndarray
            (points,) δ̇ (m/s).

        Raises
        ------
        InputError
            A phase outside [0, 1) or off the sample grid.
        """
        d, v = self.section_dtes(pair, phase)
        return d[:, 0].copy(), v[:, 0].copy()

    def timeseries(self, system):
        """The steady window as a table, one row per sample, units in the column names.

        Parameters
        ----------
        system : GearPair, Train or System
            The case's system.

        Returns
        -------
        pandas.DataFrame
            The pair: its historical columns ``t_s, theta1_rad, theta2_rad, dtheta1_rad_s,
            dtheta2_rad_s, dte_m, dte_rate_m_s, mesh_force_N, contact_state``; a train: ``t_s``, then
            ``<body>.theta_rad``, ``<body>.dtheta_rad_s`` per body and ``<mesh>.dte_m``,
            ``<mesh>.dte_rate_m_s``, ``<mesh>.mesh_force_N``, ``<mesh>.contact_state`` per mesh.
        """
        import pandas as pd

        s = model.as_system(system)
        force = self.mesh_forces(s) if len(self.t_s) else np.zeros((0, s.n_meshes))
        states = self.contact_states(s)
        if s.train.source == "gear pair":
            return pd.DataFrame({
                "t_s": self.t_s, "theta1_rad": self.theta1_rad, "theta2_rad": self.theta2_rad,
                "dtheta1_rad_s": self.dtheta1_rad_s, "dtheta2_rad_s": self.dtheta2_rad_s,
                "dte_m": self.dte_m, "dte_rate_m_s": self.dte_rate_m_s,
                "mesh_force_N": force[:, 0], "contact_state": states[:, 0]})
        cols = {"t_s": self.t_s}
        for i, body in enumerate(s.train.body_names):
            cols[f"{body}.theta_rad"] = self.angles_rad[:, i]
            cols[f"{body}.dtheta_rad_s"] = self.rates_rad_s[:, i]
        for j, mesh in enumerate(s.train.mesh_names):
            cols[f"{mesh}.dte_m"] = self.dtes_m[:, j]
            cols[f"{mesh}.dte_rate_m_s"] = self.dte_rates_m_s[:, j]
            cols[f"{mesh}.mesh_force_N"] = force[:, j]
            cols[f"{mesh}.contact_state"] = states[:, j]
        return pd.DataFrame(cols)

    def summary(self, pair=None) -> dict:
        """JSON-ready scalars (the `gearstudy case --json` object of the pair).

        Parameters
        ----------
        pair : GearPair, optional
            With it, also the mesh-force statistics that need it.

        Returns
        -------
        dict
            ``status, regime, motion, period, mesh_hz, transient_s, method``, ``dte_min, dte_max,
            dte_rms, dte_amp, dte_mean, dte_rms_osc`` (m), ``force_rms, force_max`` (N),
            ``impacts_per_period``, ``lle, lle_error`` (1/s), ``lyapunov_spectrum`` (1/s),
            ``floquet_multipliers`` (``{re, im, abs}`` each, or None), ``samples_per_period``,
            ``message``; with ``pair`` also ``force_mean, force_rms_osc`` (N).
        """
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
            "floquet_multipliers": multipliers_json(fm),
            "benettin_lle_per_s": self.benettin_lle_per_s, "benettin_lle_error_per_s": self.benettin_error_per_s,
            "lyapunov_stop": self.lyapunov_stop,
            "samples_per_period": self.samples_per_period, "message": self.message,
            "dte_mean": self.dte_mean_m, "dte_rms_osc": self.dte_rms_osc_m,
        }
        if pair is not None:
            stats = self.force_stats(pair)
            out.update(force_mean=stats["force_mean_N"], force_rms_osc=stats["force_rms_osc_N"])
        return out

    def train_summary(self) -> dict:
        """JSON-ready scalars of a train case (`gearstudy case --train … --json`).

        Returns
        -------
        dict
            ``status, motion, period, fundamental_hz, method, transient_s``, ``lle, lle_error``,
            ``lyapunov_spectrum`` (1/s), ``floquet_multipliers``, ``final_state``,
            ``samples_per_period, samples_per_section, message, notes`` and ``meshes``
            (:meth:`MeshResult.summary` each).
        """
        return {
            "status": self.status, "motion": self.motion, "period": self.period,
            "fundamental_hz": self.fundamental_hz, "method": self.method, "transient_s": self.transient_s,
            "lle": self.lle_per_s, "lle_error": self.lle_error_per_s,
            "lyapunov_spectrum": [float(v) for v in self.lyapunov_spectrum_per_s],
            "floquet_multipliers": multipliers_json(self.floquet_multipliers),
            "benettin_lle_per_s": self.benettin_lle_per_s, "benettin_lle_error_per_s": self.benettin_error_per_s,
            "lyapunov_stop": self.lyapunov_stop, "final_state": [float(v) for v in self.final_state], "samples_per_period": self.samples_per_period,
            "samples_per_section": self.samples_per_section,
            "message": self.message, "notes": list(self.notes), "meshes": [m.summary() for m in self.meshes],
        }


def multipliers_json(fm):
    """Floquet multipliers as JSON objects ``{re, im, abs}`` (None stays None): the one form of
    ``case --json`` and ``continue --json``."""
    return None if fm is None else [{"re": float(m.real), "im": float(m.imag), "abs": float(abs(m))} for m in fm]


def detect_period(poincare: np.ndarray, scale: np.ndarray, tol: float) -> int | None:
    """Smallest k ≤ 16 with the last max(2k, 8) Poincaré points repeating after k to tol.

    A decaying transient mode near a multiple of the stroboscopic frequency (here the
    52 Hz mode against 625/12 Hz) makes P_j − P_{j−12} small long before the orbit has
    settled.  So k is refused while a smaller k' is still closing in (residual within
    1000·tol): the true minimal period keeps every smaller residual at orbit scale.

    Parameters
    ----------
    poincare : numpy.ndarray
        (points, nx) section states, oldest first.
    scale : numpy.ndarray
        (nx,) factors that turn a state difference into metres on the lines of action
        (``System.state_scale_m``).
    tol : float
        Tolerance (m).

    Returns
    -------
    int or None
        The period in stroboscopic periods; None if no k ≤ 16 qualifies (or too few points).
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
    is smallest (computed only if k = 1 is refused).

    Parameters
    ----------
    poincare : numpy.ndarray
        (points, nx) recent section states, oldest first.
    scale : numpy.ndarray
        (nx,) factors to metres on the lines of action (``System.state_scale_m``).

    Yields
    ------
    int
        1, then up to two more k ≤ 16, best recurrence first.
    """
    yield 1
    P = poincare * scale
    scores = []
    for k in range(2, MAX_PERIOD + 1):
        if len(P) >= 2 * k:
            scores.append((float(np.max(np.abs(P[-k:] - P[-2 * k:-k]))), k))
    yield from (k for _, k in sorted(scores)[:CANDIDATES_PER_STAGE - 1])


def flank_fractions(touched: np.ndarray, n0: int, periods_per_T0: int, N: int) -> dict:
    """The share of time a mesh spends in periods that touch its drive flank only, its back flank
    only, both, or neither: each of its own mesh periods (T0/P) is classed by the flanks touched in it.

    Parameters
    ----------
    touched : numpy.ndarray
        (steps, 2) bool: back and drive flank touched in each step (a column of the kernel's
        ``Window.touched``), steps from global step ``n0`` on.
    n0 : int
        Global step of the first row (t = n0·h).
    periods_per_T0 : int
        P: the mesh's periods in the fundamental period.
    N : int
        Steps per fundamental period.

    Returns
    -------
    dict
        ``{"drive_only", "back_only", "both", "none"}``: fractions of the steps (of time), summing
        to 1; over whole mesh periods they are the shares of the periods.
    """
    steps = len(touched)
    period = ((n0 + np.arange(steps, dtype=np.int64)) * int(periods_per_T0)) // int(N)
    first = np.flatnonzero(np.r_[True, period[1:] != period[:-1]])
    per = np.logical_or.reduceat(touched, first, axis=0)                # (periods, 2): back, drive
    kind = np.repeat(2 * per[:, 1] + per[:, 0], np.diff(np.r_[first, steps]))  # 0 none, 1 back, 2 drive, 3 both
    share = np.bincount(kind, minlength=4) / max(steps, 1)
    return {"drive_only": float(share[2]), "back_only": float(share[1]), "both": float(share[3]),
            "none": float(share[0])}


def classify_regime(visited: np.ndarray) -> str:
    """The regime of one mesh from the contact states it visited (the contract definitions).

    Parameters
    ----------
    visited : array_like
        (3,) booleans: BACK, FREE, DRIVE visited (a row of the kernel's ``Window.visited``).

    Returns
    -------
    str
        ``double-sided`` (a back-flank contact), ``single-sided`` (drive contact and gap),
        ``no-contact`` (the gap, no drive contact) or ``no-impact`` (drive contact throughout).
    """
    back, free, drive = (bool(v) for v in visited)
    if back:
        return "double-sided"
    if free and drive:
        return "single-sided"
    return "no-contact" if free else "no-impact"


class _Case:
    """One train (or pair) on the stroboscopic section t = j·T0: tables, scales, tolerances."""

    def __init__(self, system, opts: SolverOptions):
        self.system, self.opts = model.as_system(system), opts
        self.N = kernel.samples_per_T0_for(self.system, opts.samples_per_period)
        self.tab = kernel.build_tables(self.system, self.N)
        self.T = self.system.train.fundamental_period_s
        self.scale = self.system.state_scale_m
        a = self.system.mesh_arrays
        self.tol = opts.rtol * max(max(a["amplitude"].tolist()), max(a["b"].tolist()), 1e-6)
        self.p_max = int(a["p"].max())  # periods of the fastest mesh in T0

    def in_fundamental(self, mesh_periods: int) -> int:
        """A count of periods of the fastest mesh as whole fundamental periods (at least one)."""
        return max(1, math.ceil(mesh_periods / self.p_max))

    @property
    def rates(self) -> np.ndarray:
        """Decay rates of every linear system built so far (1/s); 0: free flight."""
        rates = self.tab.system_rates()
        return rates[rates > 0.0]

    def region_at_section(self, x) -> int:
        return self.tab.code_at(x, 0)

    def distance_m(self, a, b) -> float:
        return float(np.abs((a - b) * self.scale).max())

    def shoot(self, x_guess, n, k):
        """Newton on P^k(x) = x from x_guess at global step n (a period boundary):
        (x*, monodromy, multipliers) of a converged orbit, or None (also when M − I is singular:
        a multiplier at +1)."""
        if n % self.N:
            raise InputError("shooting starts on the section: n must be a whole number of periods")
        return kernel.shoot(self.tab, x_guess, k, self.scale, NEWTON_TOL * self.tol, self.tol, NEWTON_MAX_ITER)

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
    chunk = max(case.in_fundamental(MIN_CHUNK_PERIODS), int(CHUNK_S / T))  # brute force: period test per chunk
    points = []
    x_start = x.copy()
    next_shot = case.in_fundamental(FIRST_STAGE_PERIODS)
    done = shot_at = 0
    while done < max_periods:
        periods = min(chunk, next_shot - done if opts.shooting else chunk, max_periods - done)
        flow = kernel.propagate(case.tab, x, n, region, periods)
        if flow.status:
            return {"status": flow.status, "n": n + periods * N}
        region = flow.region
        n += periods * N
        done += periods
        points.append(flow.poincare)
        # the last section points over as many chunks as they span (a long T0: chunks of one period)
        keep, count, first = 4 * MAX_PERIOD + CHUNK_HISTORY, 0, len(points)
        while first > 0 and count < keep:
            first -= 1
            count += len(points[first])
        recent = np.concatenate(points[first:])[-keep:]
        if opts.shooting and done >= next_shot:
            next_shot *= GROWTH
            shot_at = done
            found = _shoot_candidates(case, x_start, points, recent, n, region)
            if found is not None:
                return found
        period = detect_period(recent, case.scale, case.tol)
        if period:
            return {"status": 0, "x": x, "n": n, "region": region, "period": period, "method": "integration",
                    "transient_s": n * case.tab.h, "history": np.concatenate(points), "multipliers": None}
    if opts.shooting and shot_at < min(done, FINAL_SHOT_PERIODS):
        # the budget ended before a stage held the recurrences of every period up to MAX_PERIOD (a long
        # T0: 30 s of a 2.6-s T0 are 11 periods, and the stages at 1 and 4 of them hold none of a
        # period-5 orbit): one more shot with all it holds
        found = _shoot_candidates(case, x_start, points, recent, n, region)
        if found is not None:
            return found
    return {"status": 0, "x": x, "n": n, "region": region, "period": None, "method": "",
            "transient_s": n * case.tab.h, "history": np.concatenate(points) if points else np.zeros((0, len(x))),
            "multipliers": None}


def _shoot_candidates(case: _Case, x_start, points, recent, n, region):
    """Newton from the trajectory's last section point for its candidate periods: the first stable
    orbit it approaches (:func:`_accept_orbit`), or None."""
    trajectory = np.concatenate([x_start[None]] + points)
    for k in candidate_periods(recent, case.scale):
        found = _accept_orbit(case, trajectory, n, region, k)
        if found is not None:
            found["history"] = trajectory[1:]
            return found
    return None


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
    orbits = case.in_fundamental(ORTHOGONAL_PERIODS)  # the columns converge within one long orbit
    flow = kernel.benettin(case.tab, x_star.copy(), n, case.region_at_section(x_star), orbits * k,
                           np.eye(nx), np.zeros(nx), qr_every)
    if flow.status:
        return None
    last = (flow.cum_log[-1] - (flow.cum_log[-1 - k] if len(flow.cum_log) > k else 0.0)) / period_s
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


def _exponent_count(opts: SolverOptions, nx: int) -> int:
    """Columns of Benettin's tangent basis: the leading exponents it resolves (0: no Lyapunov)."""
    if not opts.lyapunov:
        return 0
    return nx if opts.lyapunov_exponents is None else min(nx, opts.lyapunov_exponents)


def lyapunov_stop(lle: float, error: float, elapsed_s: float, opts: SolverOptions, slowest_per_s: float) -> str:
    """Why Benettin's averaging may stop now: "error target" (the batch-means error of λ1 below
    ``lyapunov_rel_error``·|λ1|, or, λ1 within 2 errors of 0, below that fraction of the slowest decay
    rate), "time cap" (``lyapunov_max_s`` reached), or "" (go on: the window doubles)."""
    target = opts.lyapunov_rel_error * (abs(lle) if abs(lle) > 2 * error or not math.isfinite(slowest_per_s)
                                        else slowest_per_s)
    if error <= target:
        return "error target"
    return "time cap" if elapsed_s >= opts.lyapunov_max_s else ""


def _benettin(case: _Case, x, n, region):
    """Benettin spectrum from (x, n) after the averaging windows: ((exponents, errors, why it stopped,
    the state and step at its end), 0), or (None, the kernel's status)."""
    opts, tab, T = case.opts, case.tab, case.T
    nx = len(x)
    x = x.copy()
    p = _exponent_count(opts, nx)
    Y, log_r = np.ascontiguousarray(np.eye(nx)[:, :p]), np.zeros(nx)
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
        cum = np.concatenate(logs)[:, :p]
        t_log = n_start * tab.h + T * np.arange(1, len(cum) + 1)
        exponents, errors = fit_exponents(t_log, cum)
        stop = lyapunov_stop(exponents[0], errors[0], len(cum) * T, opts, case.rates.min(initial=math.inf))
        if stop:
            return (exponents, errors, stop, x, n), 0
        target = 2 * len(cum)


RESTARTS = 1  # a response still converging after the Lyapunov averaging (λ1 < 0) is settled again from there


def simulate(system, options: SolverOptions | dict | None = None, *, x0=None, **option_values) -> CaseResult:
    """Steady-state response of one gear pair or train (see the module docstring).

    From rest at the static equilibrium of the mean load (or from ``x0``), a transient, then Newton
    shooting on the stroboscopic map for k ≤ 16 (the orbit accepted only as this trajectory's
    attractor), else integration until the section points repeat; a response that never repeats is
    classified by its largest Lyapunov exponent (Benettin).  Orbits get their Lyapunov spectrum from
    the Floquet multipliers.  A train whose T0 holds more than ``MAX_HARMONIC`` periods of its fastest
    mesh (``Train.long_period``) is classified from a long window instead (``long_transient_s``,
    ``long_window_s``; no shooting, no period detection; motion ``periodic (T0)`` for λ1 < 0).

    Parameters
    ----------
    system : GearPair, Train or System
        A GearPair (the paper's eq. (6)), a Train or a ``model.System``.
    options : SolverOptions, dict or None
        A SolverOptions, or its fields as a mapping (the config's ``solver`` section); None: the
        defaults.
    x0 : array_like, optional
        Start state at t = 0 (continuation: a previous ``final_state``), nx finite numbers in the
        order of ``System.state_names``; default the static equilibrium.
    **option_values
        SolverOptions fields, overriding those of ``options``.

    Returns
    -------
    CaseResult
        status ``ok`` (classified), ``not converged`` (no period ≤ 16 within ``max_transient_s`` and
        λ1 neither > 0 nor ≈ 0) or ``failed``.

    Raises
    ------
    InputError
        An option unknown or out of range (:class:`SolverOptions`); ``x0`` not nx finite numbers; a
        smooth stiffness wave with more systems than a 64-bit key holds.

    Notes
    -----
    Numerical failures are not raised: a diverging state (|δ| > 1 m or non-finite), more than 16
    contact switches per mesh within one sample step, a linearly unstable response (parametric
    instability: no contact switching, λ1 > 0), a contact state without a modal form, or more visited
    contact-state combinations than the tables hold (kernel.MAX_TABLE_BYTES) give a CaseResult with status
    ``failed`` and the reason in ``message``.

    References
    ----------
    G. Benettin, L. Galgani, A. Giorgilli, J.-M. Strelcyn, "Lyapunov characteristic exponents for
    smooth dynamical systems and for Hamiltonian systems; a method for computing all of them",
    Meccanica 15, 9-20 and 21-30 (1980).
    """
    if isinstance(options, SolverOptions):
        opts = options if not option_values else SolverOptions.from_mapping(
            {**{f.name: getattr(options, f.name) for f in dataclasses.fields(options)}, **option_values})
    else:
        opts = SolverOptions.from_mapping({**dict(options or {}), **option_values})
    if model.as_system(system).train.long_period:
        s_long = model.as_system(system)
        try:
            return _simulate_long(s_long, opts, x0)
        except ArithmeticError as exc:  # the kernel could not build a contact state's modal form
            return _failed_result(s_long, 1, 0.0, f"numerical failure in the long-window fallback: {exc}")
    try:
        return _simulate(system, opts, x0, RESTARTS)
    except ArithmeticError as exc:  # the kernel: a system without a modal form, more systems than the tables hold
        return _failed_result(model.as_system(system), 1, 0.0, f"numerical failure: {exc}")


def _simulate(system, opts: SolverOptions, x0, restarts: int) -> CaseResult:
    """simulate() of a train with a short fundamental period: settle, window, exponents."""
    case = _Case(system, opts)
    s = case.system
    nx = s.nx
    x = (model.static_equilibrium(s, case.tab) if x0 is None else np.array(x0, dtype=float)).copy()
    if x.shape != (nx,) or not np.isfinite(x).all():
        raise InputError(f"x0 must be {nx} finite numbers [{', '.join(s.state_names())}]")
    region = case.region_at_section(x)

    st = _settle(case, x, 0, region)
    if st["status"]:
        return _failed_result(s, case.N, st["n"] * case.tab.h, kernel.STATUS_MESSAGES[st["status"]])
    period = st["period"]
    history = st["history"] * case.scale
    k = period or 1
    convergence = np.abs(history[k:] - history[:-k]).max(axis=1) if len(history) > k else np.zeros(0)

    # the window: window_periods periods of the fastest mesh, in whole orbit periods
    fundamental = max(1, math.ceil(opts.window_periods / case.p_max))
    W = int(math.ceil(fundamental / k) * k)
    n_window, x_window = st["n"], st["x"].copy()
    x = st["x"].copy()
    # a periodic orbit is recorded over one orbit period and repeated: its statistics over
    # whole periods are exact, and the repeated record is the orbit to within rtol
    recorded = period if (period and opts.repeat_orbit) else W
    win = kernel.record_window(case.tab, x, n_window, st["region"], recorded)
    if win.status:
        return _failed_result(s, case.N, n_window * case.tab.h, kernel.STATUS_MESSAGES[win.status])
    repeats = W // recorded

    exponents, errors = np.full(nx, np.nan), np.full(nx, np.nan)
    floquet = st["multipliers"]
    benettin = None
    # without contact switching (b = 0, or one contact state throughout, on every mesh) the system
    # is linear: a growing response is a linear (parametric) instability, not chaos, and has no steady state
    visited = win.visited.tolist()
    linear = all(bj == 0.0 or sum(v) == 1 for bj, v in zip(s.mesh_arrays["b"].tolist(), visited))
    if opts.lyapunov:
        if period and floquet is None:
            flow = kernel.monodromy(case.tab, x_window.copy(), n_window, case.region_at_section(x_window), period)
            mu = np.linalg.eigvals(flow.jacobian)
            floquet = mu[_multiplier_order(mu)]
        if period is None or opts.benettin_check:
            benettin, code = _benettin(case, x.copy(), n_window + recorded * case.N, win.region)
            if code == kernel.DIVERGED and linear and period is None:
                return _failed_result(s, case.N, n_window * case.tab.h,
                                      "diverging: a linearly unstable response (parametric instability): no contact "
                                      "switching, and the state grew beyond 1 m during the Lyapunov averaging: no "
                                      "steady state")
            if code:
                return _failed_result(s, case.N, n_window * case.tab.h, kernel.STATUS_MESSAGES[code])
        if period:
            exponents = _floquet_spectrum(case, x_window, n_window, period, floquet)
            if exponents is None:
                return _failed_result(s, case.N, n_window * case.tab.h, kernel.STATUS_MESSAGES[kernel.DIVERGED])
            errors = np.zeros(nx)
        else:
            exponents, errors = benettin[:2]
    else:
        floquet = None
    lle, lle_err = float(exponents[0]), float(errors[0])
    if not period and lle < -2 * lle_err and restarts > 0:
        # still converging (a chaotic transient, a slow approach): the attractor is stable, so settle
        # again from where the averaging ended (a section instant), the time spent counted as transient
        later = _simulate(s, opts, benettin[3], restarts - 1)
        elapsed = benettin[4] * case.tab.h
        return dataclasses.replace(later, t_s=later.t_s + elapsed, transient_s=later.transient_s + elapsed)
    if period:
        motion, status, message = f"period-{period}", "ok", ""
    elif abs(lle) <= max(2 * lle_err, QUASI_PERIODIC_RTOL * case.rates.min()):
        # first: a neutral exponent (6.6e-23 ± 0 1/s, a free rotation's) is neither growth nor chaos
        motion, status, message = "quasi-periodic", "ok", ""
    elif linear and lle > 2 * lle_err:
        return _failed_result(s, case.N, n_window * case.tab.h,
                              "diverging: a linearly unstable response (parametric instability), growing at "
                              f"LLE {lle:.3g} ± {lle_err:.2g} 1/s: no steady state")
    elif lle > 2 * lle_err:
        motion, status, message = "chaotic", "ok", ""
    else:
        motion, status = "unclassified", "not converged"
        message = (f"Poincaré points did not repeat (period <= {MAX_PERIOD}) to rtol={opts.rtol:g} within "
                   f"{opts.max_transient_s:g} s and LLE {lle:.3g} ± {lle_err:.3g} 1/s is neither > 0 nor ≈ 0")
        if lle < 0.0 and len(convergence):
            # the cause, measured: a stable response whose section points do not contract as λ1 says
            moving = float(np.median(convergence[-8:]))
            message += (f": λ1 says a stable response (section points contracting by {math.exp(lle * case.T):.2g} a "
                        f"period), but they still move by {moving:.2g} m a period against a tolerance of "
                        f"{case.tol:.2g} m: the propagation's error per period is above the tolerance here "
                        f"(contact switches beside slow damped modes); a looser rtol may settle it")

    t = (n_window + np.arange(W * case.N)) * case.tab.h
    # statistics over the recorded periods (exact for an orbit), arrays over the window; the
    # window starts on the section, so its sample k has the phase of sample k mod N
    err = case.tab.sample_errors()
    dte_rec = win.samples @ s.cd.T - _repeat(err[:, :, 0], recorded)
    rate_rec = win.samples @ s.cv.T - _repeat(err[:, :, 1], recorded)
    force = model.mesh_forces_N(s, dte_rec, rate_rec, t[:len(dte_rec)])
    q, qd = model.body_states(s, _repeat(win.samples, repeats))
    P = s.mesh_arrays["p"]
    periods = (recorded * P).tolist()
    lo, hi = win.dte_min_m.tolist(), win.dte_max_m.tolist()
    drive, back = win.onsets_drive.tolist(), win.onsets_back.tolist()
    n_rec = len(dte_rec)
    rms_d = np.sqrt(np.einsum("ij,ij->j", dte_rec, dte_rec) / n_rec).tolist()
    rms_f = np.sqrt(np.einsum("ij,ij->j", force, force) / n_rec).tolist()
    peak_f = np.abs(force).max(axis=0).tolist()
    meshes = tuple(MeshResult(
        name=m.name, mesh_hz=f, regime=classify_regime(visited[j]) if status == "ok" else "unclassified",
        impacts_per_period={"drive": drive[j] / periods[j], "back": back[j] / periods[j]},
        dte_min_m=lo[j], dte_max_m=hi[j], dte_rms_m=rms_d[j], dte_amp_m=0.5 * (hi[j] - lo[j]),
        force_rms_N=rms_f[j], force_max_N=peak_f[j],
        flanks=flank_fractions(win.touched[:, :, j], n_window, int(P[j]), case.N) if status == "ok" else None)
        for j, (m, f) in enumerate(zip(s.train.meshes, s.train.mesh_hz.tolist())))
    return CaseResult(
        status=status, motion=motion, period=period, fundamental_hz=s.train.fundamental_hz,
        samples_per_section=case.N, mesh_periods_per_section=int(max(s.train.harmonics)),
        transient_s=float(st["transient_s"]),
        method=st["method"] if status == "ok" else "", meshes=meshes,
        lle_per_s=lle, lle_error_per_s=lle_err, lyapunov_spectrum_per_s=exponents,
        floquet_multipliers=floquet,
        benettin_lle_per_s=float(benettin[0][0]) if benettin else math.nan,
        benettin_error_per_s=float(benettin[1][0]) if benettin else math.nan,
        message=message, t_s=t, angles_rad=q, rates_rad_s=qd, dtes_m=_repeat(dte_rec, repeats),
        dte_rates_m_s=_repeat(rate_rec, repeats), poincare=_repeat(win.poincare, repeats), final_state=x.copy(),
        convergence_m=convergence, lyapunov_stop=benettin[2] if benettin else "")


def _multiplier_order(mu: np.ndarray) -> list:
    """Floquet multipliers by modulus, descending; a conjugate pair with +imag first."""
    values = mu.tolist()
    return sorted(range(len(values)), key=lambda i: (-round(abs(values[i]), 12), -round(values[i].imag, 12)))


def _repeat(a: np.ndarray, times: int) -> np.ndarray:
    """a stacked `times` times along its first axis (np.tile without its Python overhead)."""
    out = np.empty((times * len(a),) + a.shape[1:], dtype=a.dtype)
    out.reshape((times,) + a.shape)[:] = a
    return out


def approach_sections(system, res: CaseResult, x0=None, max_periods: int = 50_000):
    """The trajectory from x0 on the stroboscopic section over the transient of ``res``.

    Parameters
    ----------
    system : GearPair, Train or System
        The system of ``res``.
    res : CaseResult
        A periodic result (status ``ok``, ``period`` not None) of :func:`simulate`.
    x0 : array_like, optional
        Start state at t = 0; default the static equilibrium.
    max_periods : int
        At most this many fundamental periods are integrated.

    Returns
    -------
    t_s : numpy.ndarray
        (periods,) section instants j·T0, j = 1, 2, … (s), over ``res.transient_s``.
    sections : numpy.ndarray
        (periods, nx) the state at those instants. Both empty if ``res`` is not a periodic ``ok``
        result.
    """
    s = model.as_system(system)
    if res.period is None or res.status != "ok":
        return np.zeros(0), np.zeros((0, s.nx))
    tab = kernel.build_tables(s, res.samples_per_section)
    T = s.train.fundamental_period_s
    x = (model.static_equilibrium(s) if x0 is None else np.array(x0, dtype=float)).copy()
    periods = int(min(max_periods, math.ceil(res.transient_s / T)))
    flow = kernel.propagate(tab, x, 0, tab.code_at(x, 0), periods)
    return np.arange(1, periods + 1) * T, flow.poincare


def approach_history(system, res: CaseResult, x0=None, max_periods: int = 50_000, sections=None):
    """The transient that shooting did not integrate: the trajectory's distance from the steady orbit.

    The trajectory from x0 on the section (:func:`approach_sections`), and its distance (metres on
    the line of action) from the steady period-k orbit of ``res`` at the same phase, over
    res.transient_s.

    Parameters
    ----------
    system : GearPair, Train or System
        The system of ``res``.
    res : CaseResult
        A periodic result (status ``ok``, ``period`` not None) of :func:`simulate`.
    x0 : array_like, optional
        Start state at t = 0; default the static equilibrium.
    max_periods : int
        At most this many fundamental periods are integrated.
    sections : tuple, optional
        ``(t_s, sections)`` of :func:`approach_sections` if already integrated.

    Returns
    -------
    t_s : numpy.ndarray
        (periods,) section instants j·T0, j = 1, 2, … (s).
    distance_m : numpy.ndarray
        (periods,) max over the state of |x_j − x*_j| scaled to metres on the lines of action (m).
        Both empty if ``res`` is not a periodic ``ok`` result.
    """
    if res.period is None or res.status != "ok":
        return np.zeros(0), np.zeros(0)
    s = model.as_system(system)
    t, states = sections if sections is not None else approach_sections(s, res, x0, max_periods)
    T = s.train.fundamental_period_s
    first = int(round(res.t_s[0] / T))  # the window starts after `first` periods
    j = np.arange(1, len(t) + 1)
    orbit = res.poincare[(j - first - 1) % res.period]  # the orbit's section point at the same phase
    return t, np.max(np.abs((states - orbit) * model.state_scale_m(s)), axis=1)


def nolds_series(system, res: CaseResult, sections=None):
    """The δ series nolds' Rosenstein estimate can use for this case, its step and what it is.

    A periodic orbit: δ of the first mesh on the stroboscopic section of the approach from rest
    (:func:`approach_sections`; every ``period``-th section, step period·T0): nearest neighbours on
    the contracting spiral are a turn apart and approach the orbit together, so their separation
    shrinks at the largest (negative) exponent, which the method then measures. On the steady window
    itself neighbours sit at exactly the same state (a repeated orbit: log 0) or at rounding
    distance, whose apparent growth over a few samples (+10² to +10³ 1/s) has nothing to do with
    the orbit. Anything else: δ over the steady window at its sample step.

    Parameters
    ----------
    system : GearPair, Train or System
    res : CaseResult
    sections : tuple, optional
        ``(t_s, sections)`` of :func:`approach_sections` if already integrated.

    Returns
    -------
    series : numpy.ndarray
    step_s : float
    kind : str
        ``"approach section"`` or ``"window"``.
    """
    if res.period and res.status == "ok":
        t, states = sections if sections is not None else approach_sections(system, res)
        delta = model.stroboscopic_dtes(system, states)[0][:, 0]
        T = model.as_system(system).train.fundamental_period_s
        return delta[::res.period], res.period * T, "approach section"
    return res.dte_m, float(res.t_s[1] - res.t_s[0]) if len(res.t_s) > 1 else math.nan, "window"


def _failed_result(system, N: int, transient_s: float, message: str, mesh_periods: int | None = None) -> CaseResult:
    """A case that failed numerically (``N`` steps per section of ``mesh_periods`` fastest-mesh
    periods, default T0's): every value NaN, never classified."""
    s = model.as_system(system)
    nx, n = s.nx, len(s.train.bodies)
    nan = np.full(nx, math.nan)
    meshes = tuple(MeshResult(name=m.name, mesh_hz=float(f), regime="unclassified",
                              impacts_per_period={"drive": math.nan, "back": math.nan}, dte_min_m=math.nan,
                              dte_max_m=math.nan, dte_rms_m=math.nan, dte_amp_m=math.nan, force_rms_N=math.nan,
                              force_max_N=math.nan) for m, f in zip(s.train.meshes, s.train.mesh_hz))
    return CaseResult(
        status="failed", motion="unclassified", period=None, fundamental_hz=s.train.fundamental_hz,
        samples_per_section=N, mesh_periods_per_section=mesh_periods or int(max(s.train.harmonics)),
        transient_s=transient_s, method="", meshes=meshes,
        lle_per_s=math.nan, lle_error_per_s=math.nan, lyapunov_spectrum_per_s=nan,
        floquet_multipliers=None, benettin_lle_per_s=math.nan, benettin_error_per_s=math.nan,
        message=message, t_s=np.zeros(0), angles_rad=np.zeros((0, n)), rates_rad_s=np.zeros((0, n)),
        dtes_m=np.zeros((0, s.n_meshes)), dte_rates_m_s=np.zeros((0, s.n_meshes)), poincare=np.zeros((0, nx)),
        final_state=nan, convergence_m=np.zeros(0))


# ---------------------------------------------------------------- T0 too long for shooting

class _SectionTables:
    """The kernel's tables of a train seen with a shorter section: ``propagate`` and friends then
    advance ``N`` steps per call ("period") while the phases stay those of the true T0 (the
    compiled loop reads them from ``data``, whose N is the true one).  The loop's own period-end
    bookkeeping (Poincaré rows, cum_log, the divergence test) happens only at true T0 ends, so
    the caller takes the state, log R and the divergence test itself after each call."""

    def __init__(self, tab, steps: int):
        self._tab, self.N = tab, int(steps)

    def __getattr__(self, name):
        return getattr(self._tab, name)


def _simulate_long(s, opts: SolverOptions, x0=None) -> CaseResult:
    """A train whose T0 holds more than MAX_HARMONIC periods of its fastest mesh: no shooting and
    no period detection (a periodic response would repeat only after T0).  Its stroboscopic
    period T_s is a whole number of periods of the fastest mesh (≈ LONG_SECTION_S); after
    ``long_transient_s`` the steady window of ``long_window_s`` (at least ``window_periods``
    fastest-mesh periods) gives each mesh's contact-state fractions, onsets per second on each
    flank, δ extremes and its regime by the definitions; the Lyapunov spectrum is Benettin's over
    the window that follows (QR at every section, the window doubled until the error is below
    ``lyapunov_rel_error``·|λ1| or ``lyapunov_max_s``).  motion: quasi-periodic (|λ1| ≈ 0: within
    2 err or QUASI_PERIODIC_RTOL of the slowest decay rate), else chaotic (λ1 > 0) or "periodic
    (T0)" (λ1 < 0): attracted to the response that repeats after T0, whose period is not resolved."""
    train = s.train
    harm = int(max(train.harmonics))
    N = kernel.samples_per_T0_for(s, opts.samples_per_period)     # per true T0
    tab = kernel.build_tables(s, N)
    f_fast = float(train.mesh_hz.max())
    per_mesh = N // harm                                                # steps per fastest-mesh period
    L = max(1, int(round(LONG_SECTION_S * f_fast)))
    steps = L * per_mesh
    view = _SectionTables(tab, steps)
    Ts = steps * tab.h
    why = train.long_period_text()
    method = f"{LONG_WINDOW} ({why} for shooting)"
    note = (f"long-window fallback: {why}, too long for shooting over T0; the train was simulated for "
            f"{opts.long_transient_s:g} s and classified from a {{window:.3g}} s window like a non-periodic "
            f"response (contact-state fractions and impacts per second per mesh, λ1 by Benettin); the "
            f"stroboscopic period is {L} periods of the fastest mesh ({Ts * 1e3:.4g} ms), not T0")
    x = (model.static_equilibrium(s, tab) if x0 is None else np.array(x0, dtype=float)).copy()
    if x.shape != (s.nx,) or not np.isfinite(x).all():
        raise InputError(f"x0 must be {s.nx} finite numbers [{', '.join(s.state_names())}]")
    code = tab.code_at(x, 0)
    n = 0
    b = s.mesh_arrays["b"]

    def diverged(xx, nn):
        e, _ = tab.mesh_errors(nn)
        d = s.cd @ xx - e
        return not (np.isfinite(xx).all() and np.abs(d).max() < kernel.BLOWUP_M)

    # transient
    sections = max(1, int(math.ceil(opts.long_transient_s / Ts)))
    flow = kernel.propagate(view, x, n, code, sections)
    n += sections * steps
    if flow.status or diverged(x, n):
        return _failed_result(s, steps, n * tab.h, kernel.STATUS_MESSAGES.get(flow.status, kernel.STATUS_MESSAGES[
            kernel.DIVERGED]), L)
    code = flow.region
    transient_s = n * tab.h
    # the window, with the Lyapunov tangent along it (QR at every section and whenever the fastest
    # mode would contract by e^-4); Benettin's average goes on past the window while it is not converged
    W = max(1, int(math.ceil(max(opts.long_window_s, opts.window_periods / f_fast) / Ts)))
    nx = s.nx
    p = _exponent_count(opts, nx)
    if p:
        rates = tab.system_rates()
        rates = rates[rates > 0.0]
        qr_every = max(1, int(QR_CONTRACTION / rates.max() / tab.h)) if len(rates) else steps
        Y, log_r = np.ascontiguousarray(np.eye(nx)[:, :p]), np.zeros(nx)
    else:
        qr_every, Y, log_r = 0, kernel.NO_TANGENT, np.zeros(nx)
    n_window, x_window = n, x.copy()
    sections, cum = [], []
    for _ in range(W):
        sections.append(kernel.record_window(view, x, n, code, 1, Y, log_r, qr_every))
        n += steps
        if sections[-1].status or diverged(x, n):
            return _failed_result(s, steps, n * tab.h, mesh_periods=L, message=kernel.STATUS_MESSAGES.get(
                sections[-1].status, kernel.STATUS_MESSAGES[kernel.DIVERGED]))
        code = sections[-1].region
        if p:
            qr_reorthonormalize(Y, log_r)   # a section end is a QR point (the loop's is at T0 ends)
            cum.append(log_r.copy())
    win = kernel.joined(sections)
    t = (n_window + np.arange(W * steps)) * tab.h
    k = (n_window + np.arange(W * steps, dtype=np.int64)) % N
    e, ed = model.mesh_errors_at_steps(s, k, N)  # the kernel's integer phases
    dte = win.samples @ s.cd.T - e
    rate = win.samples @ s.cv.T - ed
    poincare = np.vstack([x_window[None], win.samples[steps::steps]]) if W > 1 else x_window[None]
    exponents, errors = np.full(p or nx, np.nan), np.full(p or nx, np.nan)
    if p:
        xb, nb, cb = x.copy(), n, code
        target = max(W, int(math.ceil(opts.lyapunov_window_s / Ts)))
        while True:
            while len(cum) < target:
                flow = kernel.benettin(view, xb, nb, cb, 1, Y, log_r, qr_every)
                nb += steps
                if flow.status or diverged(xb, nb):
                    return _failed_result(s, steps, nb * tab.h, kernel.STATUS_MESSAGES[kernel.DIVERGED], L)
                qr_reorthonormalize(Y, log_r)
                cb = flow.region
                cum.append(log_r.copy())
            t_log = n_window * tab.h + Ts * np.arange(1, len(cum) + 1)
            exponents, errors = fit_exponents(t_log, np.array(cum)[:, :p])
            positive = tab.system_rates()[tab.system_rates() > 0]
            stop = lyapunov_stop(exponents[0], errors[0], len(cum) * Ts, opts, positive.min(initial=math.inf))
            if stop:
                break
            target = 2 * len(cum)
    lle, lle_err = float(exponents[0]), float(errors[0])
    slowest = float(tab.system_rates()[tab.system_rates() > 0].min()) if (tab.system_rates() > 0).any() else 0.0
    if not opts.lyapunov:
        motion = "unclassified"
    elif abs(lle) <= max(2 * lle_err, QUASI_PERIODIC_RTOL * slowest):
        # first: a λ1 of rounding size (2.7e-13 1/s, "error" 3e-28: the free rotations of an unloaded
        # train) is zero, not chaos
        motion = "quasi-periodic"
    elif lle > 0:
        motion = "chaotic"
    else:
        motion = "periodic (T0)"
    window_s = W * Ts
    force = model.mesh_forces_N(s, dte, rate, t)
    visited = win.visited.tolist()
    meshes = []
    for j, (m, f) in enumerate(zip(train.meshes, train.mesh_hz.tolist())):
        col = dte[:, j]
        frac = {"drive": float(np.mean(col > b[j])), "none": float(np.mean(np.abs(col) <= b[j])),
                "back": float(np.mean(col < -b[j]))}
        drive, back = int(win.onsets_drive[j]), int(win.onsets_back[j])
        meshes.append(MeshResult(
            name=m.name, mesh_hz=f, regime=classify_regime(visited[j]),
            impacts_per_period={"drive": drive / (f * window_s), "back": back / (f * window_s)},
            dte_min_m=float(win.dte_min_m[j]), dte_max_m=float(win.dte_max_m[j]),
            dte_rms_m=float(np.sqrt(np.mean(col * col))), dte_amp_m=0.5 * float(win.dte_max_m[j] - win.dte_min_m[j]),
            force_rms_N=float(np.sqrt(np.mean(force[:, j] ** 2))), force_max_N=float(np.abs(force[:, j]).max()),
            contact_fractions=frac, impacts_per_s={"drive": drive / window_s, "back": back / window_s},
            flanks=flank_fractions(win.touched[:, :, j], n_window, int(train.harmonics[j]), N)))
    q, qd = model.body_states(s, win.samples)
    notes = (note.format(window=window_s),)
    return CaseResult(
        status="ok", motion=motion, period=None, fundamental_hz=train.fundamental_hz, samples_per_section=steps,
        mesh_periods_per_section=L,
        transient_s=transient_s, method=method, meshes=tuple(meshes), lle_per_s=lle, lle_error_per_s=lle_err,
        lyapunov_spectrum_per_s=exponents, floquet_multipliers=None, benettin_lle_per_s=lle,
        benettin_error_per_s=lle_err, message=notes[0], t_s=t, angles_rad=q, rates_rad_s=qd, dtes_m=dte,
        dte_rates_m_s=rate, poincare=poincare, final_state=x.copy(), convergence_m=np.zeros(0), notes=notes,
        lyapunov_stop=stop if p else "")
