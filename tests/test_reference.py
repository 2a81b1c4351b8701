"""Sanity tests of the independent reference integrator (gearstudy/reference.py).

Every check compares the reference against something it did not produce itself:
closed-form linear algebra, the complex-impedance harmonic solution of the 2-DOF
system, matrix exponentials, finite differences of the flow.  They use nothing of
gearstudy but its independent reference module.
"""

from __future__ import annotations

import math
import os
import sys

import numpy as np
import pytest
from scipy.linalg import expm

from gearstudy.reference import pair as R  # noqa: E402


def _q(**kw):
    q = dict(R.PAPER)
    q.update(kw)
    return q


def _matrices(q, contact=True):
    """M, C, K of the linear 2-DOF system (contact: mesh spring active)."""
    rb = np.array([q["rb1"], -q["rb2"]])
    G = np.outer(rb, rb)
    M = np.diag([q["I1"], q["I2"]])
    C = np.diag([q["ct1"], q["ct2"]]) + q["cm"] * G
    K = np.diag([q["kt1"], q["kt2"]]) + (q["km"] if contact else 0.0) * G
    return M, C, K, rb


def _harmonic_delta(q, contact=True):
    """Closed-form steady harmonic of delta: delta(t) = mean + Im(D exp(i w t)).

    (-w^2 M + i w C + K) Theta = F with F = rb (km_eff + i w cm) er exp(i phi): the
    e(t) terms of eq. (6) moved to the right-hand side.
    """
    M, C, K, rb = _matrices(q, contact)
    w = 2 * math.pi * q["speed_rpm"] * q["z1"] / 60
    km = q["km"] if contact else 0.0
    ehat = q["er"] * np.exp(1j * q["phi"])
    F = rb * (km + 1j * w * q["cm"]) * ehat
    Th = np.linalg.solve(-w ** 2 * M + 1j * w * C + K, F)
    return rb @ Th - ehat, w


def _fit_harmonic(t, y, w):
    """Least-squares fit y = c + a sin(wt) + b cos(wt); returns c, complex amp, residual."""
    X = np.column_stack([np.ones_like(t), np.sin(w * t), np.cos(w * t)])
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    res = y - X @ coef
    # Im(D e^{iwt}) = Re(D) sin + Im(D) cos
    return coef[0], coef[1] + 1j * coef[2], float(np.max(np.abs(res)))


# ------------------------------------------------------------------ static equilibrium
@pytest.mark.parametrize("b", [0.0, 5e-6, 2e-5, 3.2e-5])
def test_static_equilibrium_in_contact_matches_linear_solve(b):
    q = _q(backlash_m=b)
    _, _, K, rb = _matrices(q, contact=True)
    # K theta = [T1, -T2] + rb km (em + b)
    rhs = np.array([q["T1"], -q["T2"]]) + rb * q["km"] * (q["em"] + b)
    th = np.linalg.solve(K, rhs)
    got = R.static_equilibrium(q)
    assert np.allclose(got, th, rtol=1e-13, atol=0)
    delta = rb @ th - q["em"]
    assert delta > b  # really in drive-side contact


def test_static_equilibrium_without_contact_and_back_side():
    q = _q(backlash_m=8.8e-5)  # free static delta = 4.92e-5 < b: teeth apart
    th1, th2 = R.static_equilibrium(q)
    assert th1 == pytest.approx(q["T1"] / q["kt1"], rel=1e-15)
    assert th2 == pytest.approx(-q["T2"] / q["kt2"], rel=1e-15)
    # reversed torques: back-side contact, K theta = [T1, -T2] + rb km (em - b)
    q = _q(backlash_m=1e-5, T1=-100.0, T2=-300.0)
    _, _, K, rb = _matrices(q)
    th = np.linalg.solve(K, np.array([q["T1"], -q["T2"]]) + rb * q["km"] * (q["em"] - q["backlash_m"]))
    assert np.allclose(R.static_equilibrium(q), th, rtol=1e-13, atol=0)
    assert rb @ th - q["em"] < -q["backlash_m"]


# ------------------------------------------------------------- linear harmonic response
LINEAR_CASES = {
    # b = 0: eq. (6) is linear everywhere (regions +1/-1 switch at delta = 0);
    # at the 52 Hz resonance delta changes sign twice per period
    "b0-resonance": (dict(backlash_m=0.0, speed_rpm=125.0, phi=0.7), True),
    # no-impact: small error amplitude keeps delta > b (linear, shifted offset)
    "no-impact": (dict(backlash_m=5e-6, speed_rpm=900.0, er=1e-5), True),
    # no-contact: huge backlash, only ct and cm act (cm is always on in eq. 6)
    "no-contact": (dict(backlash_m=1e-3, speed_rpm=300.0), False),
}
_RUNS = {}


def _linear_run(name):
    if name not in _RUNS:
        kw, _ = LINEAR_CASES[name]
        # 3 s of transient: the slowest decay (7..8.5 1/s) leaves < 1e-9 of it
        _RUNS[name] = R.reference_run(_q(**kw), 3.0, 8, samples_per_period=32)
    return _RUNS[name]


@pytest.mark.parametrize("name", sorted(LINEAR_CASES))
def test_linear_steady_state_matches_impedance_solution(name):
    kw, contact = LINEAR_CASES[name]
    q = _q(**kw)
    r = _linear_run(name)
    D, w = _harmonic_delta(q, contact)
    th1, th2 = R.static_equilibrium(q)
    mean_expected = q["rb1"] * th1 - q["rb2"] * th2 - q["em"]
    mean, amp, resid = _fit_harmonic(r.t_s, r.dte_m, w)
    scale = abs(D)
    assert resid < 1e-10 * scale                     # purely harmonic (measured <= 3e-12)
    assert abs(amp - D) < 1e-10 * scale              # amplitude and phase (measured <= 2e-13)
    assert abs(np.angle(amp / D)) < 1e-10
    assert mean == pytest.approx(mean_expected, rel=0, abs=1e-10 * scale)
    # exact extremes (from d(delta)/dt = 0 events) = mean -+ |D|
    assert r.dte_max_m == pytest.approx(mean_expected + abs(D), abs=1e-10 * scale)
    assert r.dte_min_m == pytest.approx(mean_expected - abs(D), abs=1e-10 * scale)
    if q["backlash_m"] > 0:
        assert r.regime == ("no-impact" if contact else "no-contact")
    assert R.reference_period(r.poincare) == 1


def test_regime_b0_counts_zero_crossings():
    # b = 0, delta crosses 0 twice per period: one "back" and one "drive" entry each
    r = _linear_run("b0-resonance")
    assert r.dte_min_m < 0 < r.dte_max_m
    assert r.regime == "double-sided"
    assert r.impacts_per_period == {"drive": 1.0, "back": 1.0}


# ------------------------------------------------------------------------------ Floquet
def test_floquet_linear_matches_matrix_exponential():
    q = _q(backlash_m=0.0, speed_rpm=300.0, er=1e-6)
    r = R.reference_run(q, 0.5, 2)
    # keep the orbit in one region (delta > 0): then Phi(T) = expm(A T)
    assert r.dte_min_m > 0
    A = R.region_matrices(q, 1)[0]
    for k in (1, 3):
        f = R.reference_floquet(q, r.poincare[-1], r.poincare_t[-1], k)
        mu = np.linalg.eigvals(expm(A * k * r.mesh_period_s))
        mu = mu[np.argsort(-np.abs(mu))]
        assert np.allclose(np.abs(f.multipliers), np.abs(mu), rtol=1e-9, atol=1e-14)
        lam_max = np.max(np.linalg.eigvals(A).real)
        assert f.lle_per_s == pytest.approx(lam_max, rel=1e-9)
    # the slowest decay rate quoted in the design notes (7..10 1/s)
    assert -10.5 < lam_max < -6.5


def _fd_monodromy(q, x0, t0, t1, mesh_damping):
    h = R.STATE_SCALE * 1e-4
    J = np.empty((4, 4))
    for j in range(4):
        dx = np.zeros(4)
        dx[j] = h[j]
        xp = R.reference_flow(q, x0 + dx, t0, t1, mesh_damping)
        xm = R.reference_flow(q, x0 - dx, t0, t1, mesh_damping)
        J[:, j] = (xp - xm) / (2 * h[j])
    return J


@pytest.mark.parametrize("mesh_damping", ["always", "contact"])
def test_floquet_with_impacts_matches_finite_differences(mesh_damping):
    # single-sided impacting orbit (2 switches per period); "contact" needs saltation
    q = _q(backlash_m=2e-5, speed_rpm=1500.0)
    r = R.reference_run(q, 0.05, 2, mesh_damping=mesh_damping)
    x0, t0 = r.poincare[-1], r.poincare_t[-1]
    t1 = t0 + 2 * r.mesh_period_s
    assert r.impacts_per_period["drive"] == 1.0
    f = R.reference_floquet(q, x0, t0, 2, mesh_damping=mesh_damping)
    J = _fd_monodromy(q, x0, t0, t1, mesh_damping)
    S = R.STATE_SCALE
    Mn = f.monodromy * S[None, :] / S[:, None]  # scaled, dimensionless
    Jn = J * S[None, :] / S[:, None]
    assert np.max(np.abs(Mn - Jn)) < 1e-6 * np.max(np.abs(Jn))


def test_reference_lle_matches_floquet_on_period1_orbit():
    q = _q(backlash_m=3.2e-5, speed_rpm=150.0)
    r = R.reference_run(q, 2.0, 4)
    assert R.reference_period(r.poincare, 1e-6) == 1
    f = R.reference_floquet(q, r.poincare[-1], r.poincare_t[-1], 1)
    le = R.reference_lle(q, r.poincare[-1], r.poincare_t[-1], 60)  # 1 s
    assert le.lle_per_s == pytest.approx(f.lle_per_s, abs=1.0)


# ------------------------------------------------------------ accuracy and period tools
def test_tolerance_refinement_changes_little():
    # single-sided impacting case: tightening rtol by 100x moves the DTE extremes
    # by less than 1e-10 of the DTE range (switching times are event-located)
    q = _q(backlash_m=3.2e-5, speed_rpm=240.0)
    a = R.reference_run(q, 1.0, 4)
    b = R.reference_run(q, 1.0, 4, rtol=1e-10, atol=R.ATOL * 100)
    rng = a.dte_max_m - a.dte_min_m
    assert abs(a.dte_min_m - b.dte_min_m) < 1e-8 * rng
    assert abs(a.dte_max_m - b.dte_max_m) < 1e-8 * rng
    assert np.max(np.abs(a.dte_m - b.dte_m)) < 1e-8 * rng
    assert a.regime == b.regime


def test_window_alignment_and_shapes():
    q = _q(backlash_m=2e-5, speed_rpm=1500.0)
    r = R.reference_run(q, 0.01, 3, samples_per_period=16)
    T = R.mesh_period_s(q)
    assert T == pytest.approx(1 / 625)
    assert r.t_s.shape == (48,) and r.x.shape == (48, 4) and r.poincare.shape == (4, 4)
    n0 = r.t_s[0] / T
    assert abs(n0 - round(n0)) < 1e-9
    assert np.allclose(np.diff(r.t_s), T / 16, rtol=1e-9)
    assert np.allclose(r.poincare[:3], r.x[::16], rtol=0, atol=0)


def test_reference_period_on_synthetic_sequences():
    rng = np.random.default_rng(0)
    base = rng.normal(size=(5, 4)) * R.STATE_SCALE
    for k in (1, 2, 3, 5):
        P = np.vstack([base[j % k] for j in range(40)])
        assert R.reference_period(P) == k
    P = rng.normal(size=(40, 4)) * R.STATE_SCALE
    assert R.reference_period(P) is None


def test_classifier_and_margin():
    b = 1e-5
    assert R.classify_regime(2e-5, 5e-5, b) == "no-impact"
    assert R.classify_regime(0.0, 5e-5, b) == "single-sided"
    assert R.classify_regime(-2e-5, 5e-5, b) == "double-sided"
    assert R.classify_regime(-5e-6, 5e-6, b) == "no-contact"
    assert R.dte_margin(2e-5, 5e-5, b) == pytest.approx(1e-5 / 3e-5)
