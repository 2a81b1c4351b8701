"""Chaos, a period-doubling route and a quasi-periodic torus, verified independently (issue 12).

Oracles: the reference's two-trajectory LLE (full nonlinear flow of its own SDOF model, no
variational equations), its Newton shooting and variational Floquet multipliers
(reference_orbit / reference_floquet), its long DOP853 runs; nolds (Rosenstein) for the sign.

Cases, free-shaft dimensionless pair (ζ = 0.05, F = 0.1) unless said otherwise:
* chaotic: ε = 0.3, Ω = 1.3, double-sided: package Benettin 43.65 ± 3.53 1/s; two
  trajectories 38.6 ± 5.6 1/s (200 periods), 40.4 ± 2.9 (1000, slow); 0.078 per unit τ.
* period doubling at ε = 0.2: Ω = 0.78 P1, 0.85 P2, 0.90 P4, 0.908 P8, 0.910 P16, 0.912 chaos;
  the period-1 multiplier passes −1 between Ω = 0.79 (−0.9625) and 0.80 (−1.0405).
* quasi-periodic: the paper pair at 650.26 rpm, b = 4.149e-5, er = 4.282e-5, km = 8.437e6,
  damping ×0.0565: package LLE 2e-4 ± 0.013 1/s; the period-1 orbit has a complex pair
  |μ| = 1.0016 (Neimark–Sacker, rotation 0.1907) and the reference's section points turn
  around it monotonically with rotation number 0.1888.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox.nondim import from_dimensionless
from gearstudy.gearbox.params import GearPair
from gearstudy.reference import pair as R

ZETA, LOAD = 0.05, 0.1


def _p(pair: GearPair) -> dict:
    return {k: v for k, v in pair.as_dict().items() if k != "mesh_damping"}


def _two_trajectory(pair, r, n):
    """Reference LLE (1/s) with a standard error from 10 blocks of the per-period logs."""
    a = R.reference_lle_two_trajectories(_p(pair), [r.dte_m[-1], r.dte_rate_m_s[-1]], r.t_s[-1], n, sdof=True)
    rates = a.logs / pair.mesh_period_s
    blocks = rates[: len(rates) // 10 * 10].reshape(10, -1).mean(axis=1)
    err = max(blocks.std(ddof=1), rates.std(ddof=1) / math.sqrt(len(rates) / len(blocks))) / math.sqrt(10)
    return a.lle, err


@pytest.fixture(scope="module")
def chaotic():
    pair = from_dimensionless(ZETA, LOAD, 0.3, 1.3)
    return pair, simulate(pair)


def test_chaotic_case_is_chaotic_for_the_package_and_the_reference(chaotic):
    pair, r = chaotic
    assert (r.status, r.motion, r.regime) == ("ok", "chaotic", "double-sided")
    assert r.lle_per_s > 5 * r.lle_error_per_s
    # the reference from the package's last state: no period <= 16, both flanks hit
    ref = R.reference_sdof(_p(pair), 0.0, 64, 8, x0=[r.dte_m[-1], r.dte_rate_m_s[-1]])
    assert ref.regime == "double-sided" and ref.impacts_per_period["back"] > 0
    assert R.reference_period(ref.poincare_reduced, 1e-4, ref.reduced_scale) is None
    # same attractor: DTE extremes over 64 periods within a few % of the range
    rng = r.dte_max_m - r.dte_min_m
    assert abs(ref.dte_min_m - r.dte_min_m) < 0.05 * rng and abs(ref.dte_max_m - r.dte_max_m) < 0.05 * rng


def test_chaotic_lle_benettin_vs_two_trajectories(chaotic):
    pair, r = chaotic
    lle, err = _two_trajectory(pair, r, 200)
    assert lle > 3 * err
    assert abs(r.lle_per_s - lle) < 2 * math.hypot(r.lle_error_per_s, err)
    # in the literature's units (per unit τ), ≈ 0.08
    wn = pair.omega_rad_s / 1.3
    assert 0.05 < r.lle_per_s / wn < 0.11


def test_chaotic_lle_benettin_vs_long_two_trajectories(chaotic):
    pair, r = chaotic
    lle, err = _two_trajectory(pair, r, 1000)
    assert err < 0.08 * lle  # measured 2.9 of 40.4 1/s (7 %)
    assert abs(r.lle_per_s - lle) < 2 * math.hypot(r.lle_error_per_s, err)


def test_chaotic_lle_sign_by_nolds_on_a_long_dte_series(chaotic):
    from gearstudy.dynamics.lyapunov import nolds_lle

    pair, _ = chaotic
    r = simulate(pair, repeat_orbit=False, window_periods=1000)
    assert r.motion == "chaotic"
    h = r.t_s[1] - r.t_s[0]
    rate, used = nolds_lle(r.dte_m[::4], 4 * h, max_samples=4000)
    assert used == 4000
    # Rosenstein's estimate depends on the embedding (2x between sampling choices): sign
    # and order of magnitude only
    assert 0.3 * r.lle_per_s < rate < 3 * r.lle_per_s


# ------------------------------------------------------------- period-doubling route
ROUTE = [(0.78, "period-1"), (0.85, "period-2"), (0.90, "period-4"), (0.908, "period-8"),
         (0.910, "period-16"), (0.912, "chaotic")]


def test_period_doubling_route_to_chaos():
    for Om, motion in ROUTE:
        r = simulate(from_dimensionless(ZETA, LOAD, 0.2, Om))
        assert (r.status, r.motion, r.regime) == ("ok", motion, "single-sided"), Om
        if r.period:  # every periodic orbit of the route stable, by its multipliers
            assert np.max(np.abs(r.floquet_multipliers)) < 1


def test_period_one_multiplier_passes_minus_one_at_the_doubling():
    """The reference's period-1 orbit (its Newton shooting) and variational multipliers:
    μ real, passing −1 between Ω = 0.79 and 0.80; the package agrees on the stable side and
    switches to period 2 exactly past the reference's doubling point."""
    r = simulate(from_dimensionless(ZETA, LOAD, 0.2, 0.79))
    guess = [r.theta1_rad[0], 0.0, r.dtheta1_rad_s[0], 0.0]

    def orbit(Om):
        return R.reference_orbit(_p(from_dimensionless(ZETA, LOAD, 0.2, Om)), 1, x_guess=guess)

    below, above = orbit(0.79), orbit(0.80)
    assert np.all(below.multipliers.imag == 0) and np.all(above.multipliers.imag == 0)
    assert -1 < below.multipliers[0].real < -0.95 and above.multipliers[0].real < -1.03
    fl = R.reference_floquet(_p(from_dimensionless(ZETA, LOAD, 0.2, 0.79)), below.x, 0.0, 1)
    assert r.motion == "period-1"
    assert np.allclose(np.sort(r.floquet_multipliers.real), np.sort(fl.multipliers.real), atol=1e-9, rtol=0)
    Om_pd = brentq(lambda Om: orbit(Om).multipliers[0].real + 1, 0.79, 0.80, xtol=1e-7)
    assert simulate(from_dimensionless(ZETA, LOAD, 0.2, Om_pd - 2e-4)).motion == "period-1"
    assert simulate(from_dimensionless(ZETA, LOAD, 0.2, Om_pd + 2e-4)).motion == "period-2"
    # the package's period-2 orbit is the reference's: same multipliers
    pair = from_dimensionless(ZETA, LOAD, 0.2, 0.85)
    r2 = simulate(pair)
    o2 = R.reference_orbit(_p(pair), 2, x_guess=[r2.theta1_rad[0], 0.0, r2.dtheta1_rad_s[0], 0.0], tol=1e-9)
    key = lambda m: (round(abs(m), 6), m.imag)  # noqa: E731
    for a, c in zip(sorted(r2.floquet_multipliers, key=key), sorted(o2.multipliers, key=key)):
        assert abs(a - c) < 1e-8


# ------------------------------------------------------------- quasi-periodic torus
S = 0.0565
QP = GearPair(speed_rpm=650.26, backlash_m=4.149e-5, er=4.282e-5, km=8.437e6, ct1=500 * S, ct2=500 * S, cm=800 * S)


@pytest.fixture(scope="module")
def quasi():
    return simulate(QP)


def test_quasi_periodic_case_torus_from_a_neimark_sacker_pair(quasi):
    r = quasi
    assert (r.status, r.motion, r.regime) == ("ok", "quasi-periodic", "double-sided")
    assert abs(r.lle_per_s) < 0.1 and r.lyapunov_spectrum_per_s[1] < -0.3
    # the reference: the period-1 orbit is an unstable focus with one complex pair just
    # outside the unit circle (Neimark-Sacker), the other inside
    o = R.reference_orbit(_p(QP), 1)
    mod = np.abs(o.multipliers)
    assert 1.0 < mod[0] < 1.01 and abs(mod[0] - mod[1]) < 1e-12 and mod[2] < 0.8
    rot = abs(np.angle(o.multipliers[0])) / (2 * np.pi)
    # the reference's section points from the package's window start: not periodic
    # (k <= 16), and they turn around the unstable orbit monotonically at the NS rotation
    x0 = [r.theta1_rad[0], r.theta2_rad[0], r.dtheta1_rad_s[0], r.dtheta2_rad_s[0]]
    ref = R.reference_run(_p(QP), 0.0, 200, 4, x0=x0)
    assert ref.regime == "double-sided"
    assert R.reference_period(ref.poincare, 1e-4, ref.state_scale) is None
    d = ref.poincare - o.x
    u = d @ np.array([QP.rb1, -QP.rb2, 0, 0])
    v = d @ np.array([0, 0, QP.rb1, -QP.rb2]) / QP.omega_rad_s
    ang = np.unwrap(np.arctan2(v, u))
    inc = np.diff(ang)
    assert np.all(inc < 0) or np.all(inc > 0)
    assert abs(ang[-1] - ang[0]) / (2 * np.pi * len(inc)) == pytest.approx(rot, rel=0.02)
    # neither decaying to the orbit nor growing: the section stays on an annulus
    radius = np.hypot(u, v)
    assert radius[100:].min() > 0.1 * radius[100:].max()
    # along the window (LLE ~ 0) the package's trajectory is the reference's
    rng = r.dte_max_m - r.dte_min_m
    n = len(r.dte_m)
    ref_s = R.reference_run(_p(QP), 0.0, n // r.samples_per_period, r.samples_per_period, x0=x0)
    assert np.max(np.abs(ref_s.dte_m - r.dte_m)) < 1e-8 * rng
