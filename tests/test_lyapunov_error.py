"""The stated error of a Lyapunov exponent covers the truth (issue 22, "Error bars that cover the truth").

For a non-periodic response the log-stretch per period is autocorrelated: the error of its mean is a
batch-means standard error, and it must cover the value as a 1σ error does (≈ 68 % of independent
estimates within 1σ, ≈ 95 % within 2σ). Checked on a synthetic series with a known mean and
long-run variance (closed form), and on the chaotic free-shaft pair of the issue against a long run
and the issue's independent value.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from gearstudy.dynamics.lyapunov import fit_exponents


def _ar1(rng, n, phi, mean, sigma):
    """An AR(1) series x_k = mean + phi (x_{k-1} − mean) + σ ε_k, started in its stationary law."""
    e = rng.standard_normal(n) * sigma
    x = np.empty(n)
    x[0] = mean + e[0] / math.sqrt(1 - phi ** 2)
    for k in range(1, n):
        x[k] = mean + phi * (x[k - 1] - mean) + e[k]
    return x


def test_fit_exponents_error_of_an_ar1_mean_matches_its_long_run_variance():
    # Var(mean) → σ²/(1 − φ)² / n for an AR(1) series (for the bump-weighted mean: times n Σw²/(Σw)²);
    # the naive standard error σ_x/√n is (1 + φ)/(1 − φ) = 9 times too small in variance here
    rng = np.random.default_rng(7)
    n, phi, sigma = 40_000, 0.8, 1.0
    u = (np.arange(n) + 0.5) / n
    w = np.exp(-1.0 / (u * (1.0 - u)))
    exact = sigma / (1 - phi) * math.sqrt(w @ w) / w.sum()
    t = np.arange(n + 1.0)
    stated = [fit_exponents(t, np.concatenate([[0.0], np.cumsum(_ar1(rng, n, phi, 0.0, sigma))])[:, None])[1][0]
              for _ in range(40)]
    assert np.median(stated) == pytest.approx(exact, rel=0.15)


def test_fit_exponents_error_covers_the_mean_of_an_autocorrelated_series():
    rng = np.random.default_rng(11)
    mean, n, trials = 3.0, 4000, 300
    z = []
    for _ in range(trials):
        rate = _ar1(rng, n, 0.7, mean, 2.0)
        t = np.arange(n + 1) * 0.01
        cum = np.concatenate([[0.0], np.cumsum(rate * 0.01)])[:, None]
        exps, err = fit_exponents(t, cum)
        z.append((exps[0] - mean) / err[0])
    z = np.abs(np.array(z))
    assert 0.60 <= np.mean(z <= 1) <= 0.76  # binomial spread of 300 trials: ± 0.027 (1σ)
    assert 0.91 <= np.mean(z <= 2) <= 0.98


def test_constant_increments_give_no_error():
    # a periodic orbit seen once per period: every increment the same, the exponent exact, its error 0
    t = np.arange(2001) * 0.01
    exps, err = fit_exponents(t, np.outer(t, [-2.0, -9.0]))
    assert exps == pytest.approx([-2.0, -9.0], rel=1e-12)
    assert np.all(err < 1e-9)


def test_chaotic_free_shaft_pair_lle_error_covers_a_long_run():
    """The issue's case (ζ = 0.05, F = 0.1, ε = 0.2, Ω = 1.3, chaotic; two independent long
    integrations: λ1 = 40.1 ± 0.5 1/s) from 96 seeded starts with the default solver options.
    The estimates have heavier tails than a normal law: 96 starts (not 24, whose coverage moved
    by ±10 % with any rounding change in the kernel) measured 54–67 % within 1σ and 85–96 % within
    2σ for two seeds."""
    from gearstudy.dynamics.solver import simulate
    from gearstudy.gearbox.nondim import from_dimensionless

    pair = from_dimensionless(0.05, 0.1, 0.2, 1.3)
    long = simulate(pair, lyapunov_max_s=350.0, lyapunov_rel_error=1e-9)  # ~40 000 mesh periods
    assert long.motion == "chaotic"
    assert abs(long.lle_per_s - 40.1) <= 2 * math.hypot(long.lle_error_per_s, 0.5)
    rng = np.random.default_rng(2026)
    x = np.asarray(long.final_state)
    z = []
    for _ in range(96):  # the 0.2 defaults: each run stops at its 32 s cap, 4–5 % error (the bars tested here)
        r = simulate(pair, x0=x * (1 + 0.05 * rng.standard_normal(len(x))), lyapunov_max_s=32.0)
        assert r.motion == "chaotic" and r.lle_error_per_s > 0
        z.append((r.lle_per_s - long.lle_per_s) / math.hypot(r.lle_error_per_s, long.lle_error_per_s))
    z = np.abs(np.array(z))
    assert 0.5 <= np.mean(z <= 1) <= 0.9, z   # 96 starts: 68 % ± 4.8 % (1σ) for a normal law
    assert np.mean(z <= 2) >= 0.83, z


def test_chaotic_lle_to_the_stated_precision_by_default():
    """Issue 34: the window grows until λ1's error is below lyapunov_rel_error (2 %) of λ1, and the
    result says what stopped it; from 4 seeded starts each estimate is within 2.5 of its error bars
    (and of 5 %) of the long runs' 40.1 ± 0.5 1/s. With a 32 s cap the cap stops it instead."""
    from gearstudy.dynamics.solver import simulate
    from gearstudy.gearbox.nondim import from_dimensionless

    pair = from_dimensionless(0.05, 0.1, 0.2, 1.3)
    rng = np.random.default_rng(7)
    x = np.asarray(simulate(pair, lyapunov=False, max_transient_s=5.0).final_state)
    for _ in range(4):
        r = simulate(pair, x0=x * (1 + 0.05 * rng.standard_normal(len(x))))
        assert r.motion == "chaotic" and r.lyapunov_stop == "error target"
        assert r.lle_error_per_s <= 0.02 * r.lle_per_s
        assert abs(r.lle_per_s - 40.1) <= min(2.5 * math.hypot(r.lle_error_per_s, 0.5), 0.05 * 40.1)
    capped = simulate(pair, lyapunov_max_s=4.0)
    assert capped.lyapunov_stop == "time cap" and capped.lle_error_per_s > 0.02 * capped.lle_per_s
