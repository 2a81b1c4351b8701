"""Lyapunov exponents by the QR (Benettin) method, numba-compiled.

Method
------
The tangent dynamics ``Y' = J(x) Y`` is integrated together with the
trajectory ``x' = f(x)`` and the tangent matrix ``Y`` is periodically
re-orthonormalised by a QR decomposition ``Y = Q R`` (Gram-Schmidt).  The
running sums of ``log R_ii`` grow linearly in time with slopes equal to the
Lyapunov exponents ``lambda_1 >= ... >= lambda_n``.

References
----------
* G. Benettin, L. Galgani, A. Giorgilli, J.-M. Strelcyn, "Lyapunov
  characteristic exponents for smooth dynamical systems and for Hamiltonian
  systems; a method for computing all of them", Meccanica 15, 9-20 and 21-30
  (1980).
* I. Shimada, T. Nagashima, "A numerical approach to ergodic problem of
  dissipative dynamical systems", Prog. Theor. Phys. 61, 1605-1616 (1979).
* The interface follows ChaosTools.jl's ``lyapunovspectrum`` (one function,
  a result object, literature-checked tests).

Contents
--------
``qr_reorthonormalize(Y, log_r)``
    In-place QR step (modified Gram-Schmidt with one re-orthogonalisation
    pass, R_ii > 0) that adds ``log R_ii`` to ``log_r``.  Called from inside
    other ``@njit`` kernels (the gear propagator in ``gearstudy.dynamics.kernel``).
``lyapunov_spectrum(rhs, jac, x0, dt, t_transient, t_average, reorth_every=1)``
    Generic fixed-step RK4 Benettin integrator for an autonomous ODE given by
    two ``@njit`` functions, returning a :class:`LyapunovResult`.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit, types

__all__ = [
    "LyapunovResult",
    "fit_exponents",
    "floquet_exponents",
    "nolds_lle",
    "qr_reorthonormalize",
    "lyapunov_spectrum",
    "RHS_SIGNATURE",
    "JAC_SIGNATURE",
]

LyapunovResult = namedtuple("LyapunovResult", ["exponents", "error", "t_average"])
LyapunovResult.__doc__ = """Result of :func:`lyapunov_spectrum`.

exponents : ndarray (n,)
    Lyapunov exponents, sorted descending, in 1/(time unit of the ODE).
error : ndarray (n,)
    Per exponent (same order): its 1σ standard error by batch means (see
    :func:`fit_exponents`).
t_average : float
    Length of the averaging window actually used (``n_steps * dt``).
"""

# Relative size below which a column is treated as numerically dependent on
# the preceding ones (after two orthogonalisation passes).
_DEPENDENT_TOL = 1e-14


@njit(cache=True)
def qr_reorthonormalize(Y, log_r):
    """In-place QR of the float64 matrix ``Y`` (n x p, p ≤ n small: a tangent basis of p columns).

    Modified Gram-Schmidt on the columns, with a second orthogonalisation pass
    per column ("twice is enough"), so the result is orthonormal to machine
    precision even when columns are nearly parallel or differ in scale by many
    orders of magnitude (each column is normalised by its own norm, so scale
    differences such as 1e-10 are harmless).  ``Y`` is overwritten by ``Q``;
    ``log(R_ii)`` (``R_ii > 0`` by construction) is added to ``log_r[i]``.

    If a column is exactly (numerically) dependent on the previous ones, the
    logarithm of its (tiny or zero) residual norm is still added -- clipped at
    1e-300 to stay finite -- and the column is replaced by a unit vector
    orthogonal to the previous columns, so Q stays orthonormal.

    Compiled (``@njit``); called from inside other compiled kernels (the gear propagator in
    :mod:`gearstudy.dynamics.kernel`) and from Python.

    Parameters
    ----------
    Y : numpy.ndarray
        (n, p) float64 tangent basis, overwritten by Q.
    log_r : numpy.ndarray
        (≥ p,) float64 running sums; log R_jj is added to entry j, j < p.

    References
    ----------
    G. Benettin, L. Galgani, A. Giorgilli, J.-M. Strelcyn, Meccanica 15, 9-20 and 21-30 (1980):
    the QR re-orthonormalisation of the tangent basis.
    """
    n, p = Y.shape
    for j in range(p):
        # norm before orthogonalisation (for the dependency test)
        nrm0 = 0.0
        for k in range(n):
            nrm0 += Y[k, j] * Y[k, j]
        nrm0 = math.sqrt(nrm0)
        # two MGS passes against the already orthonormal columns 0..j-1
        for _ in range(2):
            for i in range(j):
                d = 0.0
                for k in range(n):
                    d += Y[k, i] * Y[k, j]
                for k in range(n):
                    Y[k, j] -= d * Y[k, i]
        nrm = 0.0
        for k in range(n):
            nrm += Y[k, j] * Y[k, j]
        nrm = math.sqrt(nrm)
        if nrm > _DEPENDENT_TOL * nrm0 and nrm > 0.0:
            inv = 1.0 / nrm
            for k in range(n):
                Y[k, j] *= inv
            log_r[j] += math.log(nrm)
        else:
            # degenerate column: R_jj ~ 0; choose the canonical basis vector
            # with the largest residual after orthogonalisation as Q[:, j].
            log_r[j] += math.log(max(nrm, 1e-300))
            best = -1.0
            best_m = 0
            for m in range(n):
                # residual norm^2 of e_m against columns 0..j-1 = 1 - sum Q[m, i]^2
                s = 1.0
                for i in range(j):
                    s -= Y[m, i] * Y[m, i]
                if s > best:
                    best = s
                    best_m = m
            for k in range(n):
                Y[k, j] = 0.0
            Y[best_m, j] = 1.0
            for _ in range(2):
                for i in range(j):
                    d = 0.0
                    for k in range(n):
                        d += Y[k, i] * Y[k, j]
                    for k in range(n):
                        Y[k, j] -= d * Y[k, i]
            nrm = 0.0
            for k in range(n):
                nrm += Y[k, j] * Y[k, j]
            inv = 1.0 / math.sqrt(nrm)
            for k in range(n):
                Y[k, j] *= inv


@njit(cache=True)
def _matmul_into(J, Y, out):
    """out = J @ Y for small square matrices (no allocation)."""
    n = J.shape[0]
    for i in range(n):
        for j in range(n):
            s = 0.0
            for k in range(n):
                s += J[i, k] * Y[k, j]
            out[i, j] = s


# Cumulative sums kept for the average (every stride-th QR step): enough for the weighted
# Birkhoff average, small enough for memory.
MAX_RECORDS = 20000

# Signatures of the user functions.  The kernel takes them as numba
# first-class function types (not as specialised ``Dispatcher`` types): the
# compiled kernel is then the same for every ODE and its on-disk cache is
# reused across processes (specialising on a Dispatcher type makes a new
# cache entry for every process and never hits).
RHS_SIGNATURE = types.void(types.float64[::1], types.float64[::1])
JAC_SIGNATURE = types.void(types.float64[::1], types.float64[:, ::1])
_KERNEL_SIGNATURE = (
    types.FunctionType(RHS_SIGNATURE),
    types.FunctionType(JAC_SIGNATURE),
    types.float64[::1],
    types.float64,
    types.int64,
    types.int64,
    types.int64,
    types.float64[:, ::1],
)


def _benettin_kernel_py(rhs, jac, x0, dt, n_transient, n_points, reorth_every, cum_log):
    """RK4 Benettin loop; the cumulative log R_ii after every ``stride``-th QR step of the
    averaging window go to ``cum_log`` (row 0: the start of the window, zeros), where
    stride = n_points // (len(cum_log) - 1).

    Returns (status, x_final); status 0 = ok, 1 = non-finite state or tangent encountered.
    """
    n = x0.shape[0]
    x = x0.copy()
    Y = np.eye(n)
    J = np.empty((n, n))
    xs = np.empty(n)
    Ys = np.empty((n, n))
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    K1 = np.empty((n, n))
    K2 = np.empty((n, n))
    K3 = np.empty((n, n))
    K4 = np.empty((n, n))
    log_r = np.zeros(n)
    h = dt
    h2 = 0.5 * dt
    h6 = dt / 6.0

    n_rec = cum_log.shape[0] - 1
    stride = n_points // n_rec

    n_total = n_transient + n_points * reorth_every
    point = 0
    for step in range(n_total):
        # ---- RK4 on (x, Y) ----
        rhs(x, k1)
        jac(x, J)
        _matmul_into(J, Y, K1)
        for i in range(n):
            xs[i] = x[i] + h2 * k1[i]
            for j in range(n):
                Ys[i, j] = Y[i, j] + h2 * K1[i, j]
        rhs(xs, k2)
        jac(xs, J)
        _matmul_into(J, Ys, K2)
        for i in range(n):
            xs[i] = x[i] + h2 * k2[i]
            for j in range(n):
                Ys[i, j] = Y[i, j] + h2 * K2[i, j]
        rhs(xs, k3)
        jac(xs, J)
        _matmul_into(J, Ys, K3)
        for i in range(n):
            xs[i] = x[i] + h * k3[i]
            for j in range(n):
                Ys[i, j] = Y[i, j] + h * K3[i, j]
        rhs(xs, k4)
        jac(xs, J)
        _matmul_into(J, Ys, K4)
        for i in range(n):
            x[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            for j in range(n):
                Y[i, j] += h6 * (K1[i, j] + 2.0 * K2[i, j] + 2.0 * K3[i, j] + K4[i, j])

        if step < n_transient:
            # pre-alignment: orthonormalise, discard the sums
            if (step + 1) % reorth_every == 0 or step == n_transient - 1:
                for i in range(n):
                    if not math.isfinite(x[i]):
                        return 1, x
                qr_reorthonormalize(Y, log_r)
                for i in range(n):
                    log_r[i] = 0.0
            continue

        if (step + 1 - n_transient) % reorth_every != 0:
            continue
        for i in range(n):
            if not math.isfinite(x[i]):
                return 1, x
        qr_reorthonormalize(Y, log_r)
        for i in range(n):
            if not math.isfinite(log_r[i]):
                return 1, x
        point += 1
        if point % stride == 0 and point // stride <= n_rec:
            for i in range(n):
                cum_log[point // stride, i] = log_r[i]

    return 0, x


_kernel = None


def _get_kernel():
    """Compile (or load from the numba cache) the Benettin kernel on first use,
    so importing this module (e.g. for qr_reorthonormalize) stays cheap."""
    global _kernel
    if _kernel is None:
        _kernel = njit(_KERNEL_SIGNATURE, cache=True)(_benettin_kernel_py)
    return _kernel


def _check_njit_function(f, name):
    from numba.core.registry import CPUDispatcher

    if not isinstance(f, CPUDispatcher):
        raise TypeError(
            f"{name}: must be a numba @njit function {name}(x, out) writing into out, "
            f"got {type(f).__name__}"
        )


def lyapunov_spectrum(rhs, jac, x0, dt, t_transient, t_average, reorth_every=1):
    """Full Lyapunov spectrum of an autonomous ODE by the QR (Benettin) method.

    Benettin et al. (1980); Shimada & Nagashima (1979): the trajectory
    ``x' = f(x)`` and the tangent matrix ``Y' = J(x) Y`` (``Y(0) = I``) are
    integrated together with fixed-step classical RK4; every ``reorth_every``
    steps ``Y`` is re-orthonormalised by :func:`qr_reorthonormalize` and the
    ``log R_ii`` are accumulated.  During ``t_transient`` the QR steps are
    performed (to relax the trajectory onto the attractor and to pre-align
    the tangent vectors with the Lyapunov directions) but their sums are
    discarded.  Over the averaging window ``t_average`` each exponent is the
    weighted Birkhoff average of the growth rates of ``log R_ii``
    (:func:`fit_exponents`, the same estimator as the gear kernel's).

    Parameters
    ----------
    rhs : numba ``@njit`` function ``rhs(x, dxdt)``
        Writes f(x) into ``dxdt`` (float64 arrays of length n).
    jac : numba ``@njit`` function ``jac(x, J)``
        Writes the Jacobian df/dx (n x n float64) into ``J``.

        Both are passed to the compiled kernel as numba first-class functions
        with the signatures ``RHS_SIGNATURE`` (``void(float64[::1],
        float64[::1])``) and ``JAC_SIGNATURE`` (``void(float64[::1],
        float64[:, ::1])``); a plain ``@njit`` function is compiled for them
        automatically.  Parameters can be baked in as globals/closure
        constants.
    x0 : array_like (n,)
        Initial state.
    dt : float
        Fixed RK4 step (> 0), in the time unit of the ODE.
    t_transient : float
        Discarded transient (>= 0), rounded to whole steps.
    t_average : float
        Averaging window (> 0), rounded up to a whole number of QR intervals;
        must contain at least 4 QR steps.
    reorth_every : int
        Number of RK4 steps between QR re-orthonormalisations (>= 1).

    Returns
    -------
    LyapunovResult
        ``exponents`` (descending, 1/time unit), ``error`` (per exponent, the
        batch-means standard error) and ``t_average`` (the window
        actually used).

    Raises
    ------
    ValueError
        For an invalid argument (the message names it).
    TypeError
        ``rhs`` or ``jac`` is not a numba ``@njit`` function.
    FloatingPointError
        If the trajectory or the tangent dynamics become non-finite.

    References
    ----------
    G. Benettin, L. Galgani, A. Giorgilli, J.-M. Strelcyn, "Lyapunov characteristic exponents for
    smooth dynamical systems and for Hamiltonian systems; a method for computing all of them",
    Meccanica 15, 9-20 and 21-30 (1980).  I. Shimada, T. Nagashima, "A numerical approach to
    ergodic problem of dissipative dynamical systems", Prog. Theor. Phys. 61, 1605-1616 (1979).
    """
    x0 = np.ascontiguousarray(np.asarray(x0, dtype=np.float64).ravel())
    if x0.size < 1:
        raise ValueError("x0: must have at least one component")
    if not np.all(np.isfinite(x0)):
        raise ValueError("x0: must be finite")
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"dt: must be a finite number > 0, got {dt!r}")
    if not (np.isfinite(t_transient) and t_transient >= 0):
        raise ValueError(f"t_transient: must be finite and >= 0, got {t_transient!r}")
    if not (np.isfinite(t_average) and t_average > 0):
        raise ValueError(f"t_average: must be finite and > 0, got {t_average!r}")
    if int(reorth_every) != reorth_every or reorth_every < 1:
        raise ValueError(f"reorth_every: must be an integer >= 1, got {reorth_every!r}")
    reorth_every = int(reorth_every)
    n_transient = int(round(t_transient / dt))
    n_points = int(math.ceil(round(t_average / dt, 9) / reorth_every))
    if n_points < 4:
        raise ValueError(
            "t_average: window must contain at least 4 QR steps "
            f"(t_average >= 4 * reorth_every * dt = {4 * reorth_every * dt!r})"
        )
    _check_njit_function(rhs, "rhs")
    _check_njit_function(jac, "jac")
    n_rec = min(n_points, MAX_RECORDS)
    n_points -= n_points % n_rec  # whole strides
    cum_log = np.zeros((n_rec + 1, x0.size))
    status, _ = _get_kernel()(rhs, jac, x0, float(dt), n_transient, n_points, reorth_every, cum_log)
    if status != 0:
        raise FloatingPointError(
            "lyapunov_spectrum: trajectory or tangent matrix became non-finite "
            "(unbounded orbit or dt too large)"
        )
    t = np.arange(n_rec + 1) * (n_points // n_rec) * reorth_every * float(dt)
    exponents, error = fit_exponents(t, cum_log)
    return LyapunovResult(exponents, error, n_points * reorth_every * float(dt))


def fit_exponents(t_s: np.ndarray, cum_log: np.ndarray):
    """Exponents from cumulative log R_ii sampled at times t_s, with their standard errors.

    A weighted Birkhoff average of the increments with the smooth bump weight
    exp(−1/(u(1−u))) (Das & Yorke, Nonlinearity 31, 2018): for periodic and
    quasi-periodic orbits it converges faster than any power of the window, where the
    plain average (or a least-squares slope) carries the O(1/T) bias of the bounded
    rotation of a complex-conjugate multiplier pair.  Sorted descending.

    The error is a 1σ standard error by batch means: on a chaotic orbit the log-stretch
    of successive intervals is autocorrelated, so neither the spread of the increments
    nor that of two halves measures the error of their mean; the means of √n batches of
    √n increments are nearly independent once a batch outlasts the correlation time
    (Flegal & Jones, Ann. Stat. 38, 2010), and the weight's variance factor n Σw²/(Σw)²
    carries the error of the plain mean over to the weighted one.  On a quasi-periodic
    orbit it is conservative: the rotation that the weighted average removes still moves
    the batch means.

    Parameters
    ----------
    t_s : numpy.ndarray
        (m,) increasing sample times (s, or the ODE's time unit).
    cum_log : numpy.ndarray
        (m, p) running Σ log R_ii at those times.

    Returns
    -------
    exponents : numpy.ndarray
        (p,) exponents, descending (1/s, or per the time unit of ``t_s``).
    errors : numpy.ndarray
        (p,) their 1σ standard errors, in the same order; inf with fewer than 8 increments.

    References
    ----------
    S. Das, J. A. Yorke, "Super convergence of ergodic averages for quasiperiodic orbits",
    Nonlinearity 31, 491-501 (2018).  J. M. Flegal, G. L. Jones, "Batch means and spectral
    variance estimators in Markov chain Monte Carlo", Ann. Stat. 38, 1034-1070 (2010).
    """
    rate = np.diff(cum_log, axis=0) / np.diff(t_s)[:, None]
    n = len(rate)
    u = (np.arange(n) + 0.5) / n
    w = np.exp(-1.0 / (u * (1.0 - u)))
    w /= w.sum()
    exps = w @ rate
    err = np.full(rate.shape[1], math.inf)
    if n >= 8:
        batches = max(2, math.isqrt(n))
        size = n // batches
        means = rate[n - batches * size:].reshape(batches, size, -1).mean(axis=1)
        err = means.std(axis=0, ddof=1) / math.sqrt(batches) * math.sqrt(n * (w @ w))
    order = np.argsort(-exps, kind="stable")
    return exps[order], err[order]


def floquet_exponents(multipliers, period_s: float) -> np.ndarray:
    """log|μ| / (k·T) of the monodromy multipliers over one orbit period (1/s), descending.

    Parameters
    ----------
    multipliers : array_like
        Floquet multipliers μ (complex) of the monodromy matrix over the orbit period.
    period_s : float
        The orbit period k·T (s).

    Returns
    -------
    numpy.ndarray
        The Lyapunov exponents of the orbit, descending (1/s); −inf for a multiplier 0.
    """
    rates = np.log(np.abs(np.asarray(multipliers))) / period_s
    return np.sort(rates)[::-1]


def nolds_lle(dte_m, dt_s: float, max_samples: int = 4000, emb_dim: int = 6,
              trajectory_len: int = 20):
    """Data-driven largest exponent of the δ series (Rosenstein et al. 1993, nolds.lyap_r).

    ``tau = dt_s`` makes the result 1/s; ``fit="poly"`` keeps it deterministic.  The
    cost is O(N²) in time and memory, so the series is cut to its last ``max_samples``.
    The method resolves positive rates; for contracting (periodic) responses it
    measures little more than the divergence of near neighbours on a closed curve, so
    only its sign is compared with the variational LLE.  Returns (rate, samples used).

    Parameters
    ----------
    dte_m : array_like
        δ(t) (m), uniformly sampled.
    dt_s : float
        Sample step (s).
    max_samples : int
        The last this many samples are used.
    emb_dim : int
        Embedding dimension (delay 1 sample).
    trajectory_len : int
        Steps over which the divergence of neighbours is fitted.

    Returns
    -------
    rate_per_s : float
        The estimated largest Lyapunov exponent (1/s).
    n : int
        Samples used.

    References
    ----------
    M. T. Rosenstein, J. J. Collins, C. J. De Luca, "A practical method for calculating largest
    Lyapunov exponents from small data sets", Physica D 65, 117-134 (1993); the ``nolds`` package
    (``nolds.lyap_r``).
    """
    import nolds  # heavy import (pkg_resources), only where used

    x = np.asarray(dte_m, dtype=float)[-max_samples:]
    rate = nolds.lyap_r(x, emb_dim=emb_dim, lag=1, min_tsep=None, tau=dt_s,
                        trajectory_len=trajectory_len, fit="poly")
    return float(rate), len(x)
