"""Literature checks of the generic QR (Benettin) Lyapunov machinery.

The generic path ``gearstudy.dynamics.lyapunov.lyapunov_spectrum`` is checked against
published spectra of two chaotic flows (not against itself):

* Lorenz (sigma=10, rho=28, beta=8/3): 0.9056, 0, -14.5723
  (J. C. Sprott, "Chaos and Time-Series Analysis", Oxford UP 2003).
* Linz-Sprott piecewise-linear jerk flow, A = 0.6: 0.0362, 0, -0.6362
  (S. J. Linz & J. C. Sprott, Phys. Lett. A 259, 240 (1999); Sprott's list of
  chaotic flows).

Choice of dt and times (runtime budget: the whole file < ~30 s on 2 cores,
numba compilation included; measured 19 s wall / 11 s CPU cold (empty numba
cache, machine shared with other jobs), 9 s wall with a warm cache):

* Lorenz: RK4 dt = 0.004, transient 100, average 5e4 time units
  (1.25e7 steps, ~3 s).  dt is set by the trace identity, not by lambda_1:
  the RK4 propagator's determinant deviates from exp(trace*dt) by O(dt^5)
  per step, the relative error of the exponent sum was measured as 7.5e-6 at
  dt = 0.01, 4.5e-7 at dt = 0.005 and 1.85e-7 at dt = 0.004 (dt^4 scaling),
  so dt = 0.004 keeps a factor ~5 margin below the 1e-6 requirement.  The
  averaging time is set by the statistical (finite-time) fluctuation of
  lambda_1: over 5 initial conditions with T = 2e4 the estimates scattered
  in 0.9042 ... 0.9072 (std ~0.0013); T = 5e4 reduces it to ~0.0008.
* Linz-Sprott: RK4 dt = 0.01, transient 100, average 2e5 time units
  (2e7 steps, ~4.5 s).  The flow is slow (period ~2 pi) and lambda_1 = 0.036
  is small, so the averaging must be long: at T = 1e5 the estimate scattered
  in 0.0352 ... 0.0379 (std ~0.001) over 4 initial conditions and dt = 0.02,
  0.01, 0.005 (no visible dt bias; the kink of |x| limits RK4 to low order
  at the crossings but the Jacobian switch needs no saltation matrix because
  f is continuous); T = 2e5 gives std ~0.0007, i.e. the +-0.005 interval is
  ~7 standard deviations.  The trace is -A in both linear pieces, so the
  exponent sum is -A to ~1e-10 here.
"""

import math
import os
import sys

import numpy as np
import pytest
from numba import njit

sys.path.insert(0, os.path.abspath(os.path.join(os.path.dirname(__file__), os.pardir)))

from gearstudy.dynamics.lyapunov import LyapunovResult, lyapunov_spectrum, qr_reorthonormalize

# ----------------------------------------------------------------------------
# Systems
# ----------------------------------------------------------------------------
SIGMA, RHO, BETA = 10.0, 28.0, 8.0 / 3.0
A_LS = 0.6


@njit(cache=True)
def lorenz_rhs(x, dxdt):
    dxdt[0] = SIGMA * (x[1] - x[0])
    dxdt[1] = x[0] * (RHO - x[2]) - x[1]
    dxdt[2] = x[0] * x[1] - BETA * x[2]


@njit(cache=True)
def lorenz_jac(x, J):
    J[0, 0] = -SIGMA
    J[0, 1] = SIGMA
    J[0, 2] = 0.0
    J[1, 0] = RHO - x[2]
    J[1, 1] = -1.0
    J[1, 2] = -x[0]
    J[2, 0] = x[1]
    J[2, 1] = x[0]
    J[2, 2] = -BETA


# Linz-Sprott jerk flow x''' = -A x'' - x' - |x| + 1, state (x, x', x'').
# (Sprott writes x''' = -A x'' - x' + |x| - 1; the two are the same flow under
# x -> -x, so the Lyapunov spectrum is identical.)
@njit(cache=True)
def linz_sprott_rhs(x, dxdt):
    dxdt[0] = x[1]
    dxdt[1] = x[2]
    dxdt[2] = -A_LS * x[2] - x[1] - abs(x[0]) + 1.0


@njit(cache=True)
def linz_sprott_jac(x, J):
    J[0, 0] = 0.0
    J[0, 1] = 1.0
    J[0, 2] = 0.0
    J[1, 0] = 0.0
    J[1, 1] = 0.0
    J[1, 2] = 1.0
    J[2, 0] = -1.0 if x[0] > 0.0 else 1.0  # -sign(x)
    J[2, 1] = -1.0
    J[2, 2] = -A_LS


# ----------------------------------------------------------------------------
# Literature spectra
# ----------------------------------------------------------------------------
def test_lorenz_spectrum_matches_sprott_2003():
    res = lyapunov_spectrum(
        lorenz_rhs, lorenz_jac, [1.0, 1.0, 1.0], dt=0.004, t_transient=100.0, t_average=5.0e4
    )
    assert isinstance(res, LyapunovResult)
    l1, l2, l3 = res.exponents
    print(f"Lorenz: exponents={res.exponents}, error={res.error}, t_average={res.t_average}")
    assert res.t_average == pytest.approx(5.0e4)
    assert res.exponents[0] >= res.exponents[1] >= res.exponents[2]
    # Intervals: +-0.01 around the published values for lambda_1 and lambda_3
    # (observed finite-time scatter at T = 2e4 was +-0.0015, std at T = 5e4
    # ~0.0008, so this is >10 std but ~1 % of lambda_1 -- a real check);
    # the neutral exponent converges like 1/T (observed ~1e-6): |l2| < 2e-3.
    assert abs(l1 - 0.9056) < 0.01
    assert abs(l2) < 2.0e-3
    assert abs(l3 - (-14.5723)) < 0.01
    # trace identity: div f = -(sigma + 1 + beta) is constant
    trace = -(SIGMA + 1.0 + BETA)
    assert res.exponents.sum() == pytest.approx(trace, rel=1e-6, abs=0.0)
    # the half-window spread is a convergence indicator; it must be small here
    assert res.error.shape == (3,)
    assert np.all(res.error >= 0.0)
    assert res.error[0] < 0.02 and res.error[2] < 0.02


def test_linz_sprott_jerk_spectrum_matches_published():
    res = lyapunov_spectrum(
        linz_sprott_rhs,
        linz_sprott_jac,
        [0.5, 0.0, 0.0],
        dt=0.01,
        t_transient=100.0,
        t_average=2.0e5,
    )
    l1, l2, l3 = res.exponents
    print(f"Linz-Sprott: exponents={res.exponents}, error={res.error}, t_average={res.t_average}")
    # Intervals: +-0.005 for lambda_1 and lambda_3 (~7 std of the finite-time
    # scatter at T = 2e5, see the module docstring); the neutral exponent
    # converges slowly in this slow, weakly chaotic flow (observed up to 3e-4
    # at T = 1e5): |l2| < 1e-3.
    assert abs(l1 - 0.0362) < 0.005
    assert l1 > 0.02  # clearly chaotic, not a rounding artefact
    assert abs(l2) < 1.0e-3
    assert abs(l3 - (-0.6362)) < 0.005
    # trace identity: div f = -A in both linear pieces
    assert res.exponents.sum() == pytest.approx(-A_LS, rel=1e-6, abs=0.0)
    assert res.error[0] < 0.005


def test_reorth_every_gives_same_spectrum():
    """QR every 5 steps must not change the Lorenz estimate beyond statistics."""
    kw = dict(dt=0.005, t_transient=50.0, t_average=2.0e3)
    r1 = lyapunov_spectrum(lorenz_rhs, lorenz_jac, [1.0, 1.0, 1.0], reorth_every=1, **kw)
    r5 = lyapunov_spectrum(lorenz_rhs, lorenz_jac, [1.0, 1.0, 1.0], reorth_every=5, **kw)
    # identical trajectory (the state is not affected by the QR), only the
    # sampling of the log-R sums differs
    np.testing.assert_allclose(r5.exponents, r1.exponents, atol=2e-3)
    assert r5.t_average == pytest.approx(r1.t_average)


def test_invalid_arguments_are_named():
    x0 = [1.0, 1.0, 1.0]
    with pytest.raises(ValueError, match="dt"):
        lyapunov_spectrum(lorenz_rhs, lorenz_jac, x0, dt=-0.01, t_transient=0.0, t_average=1.0)
    with pytest.raises(ValueError, match="t_average"):
        lyapunov_spectrum(lorenz_rhs, lorenz_jac, x0, dt=0.01, t_transient=0.0, t_average=0.01)
    with pytest.raises(ValueError, match="reorth_every"):
        lyapunov_spectrum(
            lorenz_rhs, lorenz_jac, x0, dt=0.01, t_transient=0.0, t_average=1.0, reorth_every=0
        )
    with pytest.raises(TypeError, match="rhs"):
        lyapunov_spectrum(
            lorenz_rhs.py_func, lorenz_jac, x0, dt=0.01, t_transient=0.0, t_average=1.0
        )


# ----------------------------------------------------------------------------
# qr_reorthonormalize unit tests
# ----------------------------------------------------------------------------
def _check_qr(A, log_r0, Q, log_r, log_tol):
    n = A.shape[0]
    col_norm = np.linalg.norm(A, axis=0)
    # Q orthonormal to machine precision
    np.testing.assert_allclose(Q.T @ Q, np.eye(n), atol=1e-13)
    # R = Q^T A must be upper triangular with R_ii > 0 (relative to each
    # column's own scale), and Q R == A column by column
    R = Q.T @ A
    for j in range(n):
        assert np.all(np.abs(R[j + 1 :, j]) <= 1e-13 * col_norm[j])
        assert R[j, j] > 0.0
    Rt = np.triu(R)
    err = np.linalg.norm(Q @ Rt - A, axis=0) / col_norm
    assert np.all(err < 1e-13)
    # log_r incremented by log R_ii; compare with LAPACK Householder QR
    _, R_np = np.linalg.qr(A)
    np.testing.assert_allclose(log_r - log_r0, np.log(np.abs(np.diag(R_np))), rtol=0, atol=log_tol)
    np.testing.assert_allclose(log_r - log_r0, np.log(np.diag(R)), rtol=0, atol=log_tol)


@pytest.mark.parametrize("n", [3, 4])
def test_qr_reorthonormalize_badly_scaled(n):
    rng = np.random.default_rng(12345 + n)
    M = rng.standard_normal((n, n))
    scales = 10.0 ** -np.linspace(0.0, 10.0, n)  # columns 1 ... 1e-10
    A = M * scales[None, :]
    Q = A.copy()
    log_r0 = rng.standard_normal(n)  # must be *added to*, not overwritten
    log_r = log_r0.copy()
    qr_reorthonormalize(Q, log_r)
    _check_qr(A, log_r0, Q, log_r, log_tol=1e-12)


@pytest.mark.parametrize("n", [3, 4])
def test_qr_reorthonormalize_nearly_parallel_columns(n):
    """Columns that coincide to 1e-10 (what the tangent vectors of a chaotic
    flow look like between QR steps): classical Gram-Schmidt would lose
    orthogonality, the two-pass MGS must not."""
    rng = np.random.default_rng(777 + n)
    v = rng.standard_normal(n)
    A = np.empty((n, n))
    for j in range(n):
        A[:, j] = (10.0 ** (3 * j)) * (v + 1e-10 * j * rng.standard_normal(n))
    A[:, 0] = v
    Q = A.copy()
    log_r0 = np.zeros(n)
    log_r = log_r0.copy()
    qr_reorthonormalize(Q, log_r)
    np.testing.assert_allclose(Q.T @ Q, np.eye(n), atol=1e-13)
    assert np.all(np.isfinite(log_r))
    # R_00 = |v|, R_11 ~ 1e3 * 1e-10 * |noise|: the small R_ii carry relative
    # error ~ eps * |A_j| / R_jj ~ 1e-6, hence the log tolerance
    assert log_r[0] == pytest.approx(math.log(np.linalg.norm(v)), abs=1e-14)
    _, R_np = np.linalg.qr(A)
    np.testing.assert_allclose(log_r, np.log(np.abs(np.diag(R_np))), rtol=0, atol=1e-4)


def test_qr_reorthonormalize_exactly_dependent_column_stays_orthonormal():
    A = np.array([[1.0, 2.0, 0.0], [1.0, 2.0, 1.0], [0.0, 0.0, 3.0]])
    Q = A.copy()
    log_r = np.zeros(3)
    qr_reorthonormalize(Q, log_r)
    np.testing.assert_allclose(Q.T @ Q, np.eye(3), atol=1e-14)
    assert np.all(np.isfinite(log_r))
    assert log_r[1] < -25.0  # R_11 ~ 0 reported as a huge contraction
