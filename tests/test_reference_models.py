"""Model extensions of the reference integrator (issue 12): free shafts, the SDOF gear
pair (physical and dimensionless), the rectangular mesh-stiffness wave.

Oracles: the SDOF equation integrated on its own region matrices, matrix exponentials
of augmented autonomous systems built here from M, C, K, exact steady states.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm

from gearstudy.reference import pair as R


def _q(**kw):
    q = dict(R.PAPER)
    q.update(kw)
    return q


# ------------------------------------------------------------------- SDOF parameters
def test_sdof_parameters_of_the_paper_pair():
    s = R.sdof_parameters(R.PAPER)
    # 1/m_e = rb1^2/I1 + rb2^2/I2 (design notes: m_e ~ 19.26 kg, w_n ~ 558 rad/s)
    assert s["m_e"] == pytest.approx(1 / (0.1 ** 2 / 0.207 + 0.4 ** 2 / 44.355), rel=1e-14)
    assert s["m_e"] == pytest.approx(19.26, abs=0.005)
    assert s["omega_n"] == pytest.approx(558.1, abs=0.1)
    assert s["F_m"] == pytest.approx(s["m_e"] * (0.1 * 100 / 0.207 + 0.4 * 300 / 44.355), rel=1e-14)
    assert s["zeta"] == pytest.approx(800 / (2 * math.sqrt(6e6 * s["m_e"])), rel=1e-14)
    assert s["Omega"] == pytest.approx(2 * math.pi * 625 / s["omega_n"], rel=1e-14)


def _literature_pair(zeta=0.05, F=0.1, er_b=0.25, Omega=1.3, b=1e-4):
    """Free-shaft paper pair set up as the dimensionless case (zeta, F, e_r/b, Omega)."""
    s = R.sdof_parameters(R.PAPER)
    me, wn, km = s["m_e"], s["omega_n"], R.PAPER["km"]
    cm = zeta * 2 * math.sqrt(km * me)
    T1 = F * km * b * R.PAPER["I1"] / (me * R.PAPER["rb1"])     # F_m = F km b, T2 = 0
    rpm = Omega * wn * 60 / (2 * math.pi * R.PAPER["z1"])
    return _q(kt1=0.0, kt2=0.0, ct1=0.0, ct2=0.0, cm=cm, T1=T1, T2=0.0, backlash_m=b,
              er=er_b * b, speed_rpm=rpm)


def test_dimensionless_mapping_round_trip():
    q = _literature_pair()
    s = R.sdof_parameters(q)
    assert s["zeta"] == pytest.approx(0.05, rel=1e-13)
    assert s["F"] == pytest.approx(0.1, rel=1e-13)
    assert s["er_over_b"] == pytest.approx(0.25, rel=1e-13)
    assert s["Omega"] == pytest.approx(1.3, rel=1e-13)


# ------------------------------------------------------ free shafts = the SDOF equation
def test_free_shaft_2dof_equals_sdof_and_dimensionless_sdof():
    """kt1 = kt2 = ct1 = ct2 = 0: eq. (6) reduces exactly to the SDOF gear pair.

    A double-sided impacting transient (12 forcing periods from rest at the static
    deflection) of the 2-DOF reference, the physical SDOF and the dimensionless SDOF
    agree to 1e-8 of the DTE range, with the same impacts."""
    q = _literature_pair()
    s = R.sdof_parameters(q)
    a = R.reference_run(q, 0.0, 12, 16)
    c = R.reference_sdof(q, 0.0, 12, 16)
    nd = {k: s[k] for k in ("zeta", "F", "er_over_b", "Omega")}
    d = R.reference_sdof(None, 0.0, 12, 16, nondim=nd)
    rng = a.dte_max_m - a.dte_min_m
    assert a.regime == c.regime == d.regime == "double-sided"
    assert np.max(np.abs(a.dte_m - c.dte_m)) < 1e-8 * rng
    assert np.max(np.abs(a.dte_m - d.dte_m * s["b"])) < 1e-8 * rng
    assert np.allclose(d.t_s / s["omega_n"], a.t_s, rtol=1e-13, atol=0)
    for side in ("drive", "back"):
        assert len(a.impact_times_s[side]) == len(c.impact_times_s[side]) == len(d.impact_times_s[side])
        assert np.allclose(a.impact_times_s[side], c.impact_times_s[side], rtol=0, atol=1e-8 * a.mesh_period_s)
        assert np.allclose(a.impact_times_s[side], d.impact_times_s[side] / s["omega_n"], rtol=0,
                           atol=1e-8 * a.mesh_period_s)
    assert a.dte_min_m == pytest.approx(c.dte_min_m, abs=1e-9 * rng)
    # the frame theta2 = 0 (rigid rotation removed): delta from the reported angles
    delta = q["rb1"] * a.x[:, 0] - q["rb2"] * a.x[:, 1] - q["em"] - q["er"] * np.sin(
        2 * math.pi / a.mesh_period_s * a.t_s + q["phi"])
    assert np.allclose(delta, a.dte_m, rtol=0, atol=1e-12 * rng)
    assert np.all(a.x[:, 1] == 0.0)


def test_free_shafts_with_damping_start_in_exact_steady_rotation():
    # er = 0 and unbalanced torques: the steady free rotation is an exact solution
    q = _q(kt1=0.0, kt2=0.0, er=0.0, T1=150.0)
    x0 = R.static_state(q)
    assert x0[2] == pytest.approx(q["rb2"] / q["rb1"] * x0[3], rel=1e-15)   # delta' = 0
    r = R.reference_run(q, 0.0, 20, 4)
    F = (q["T1"] - q["ct1"] * x0[2]) / q["rb1"]
    d_static = q["backlash_m"] + F / q["km"]
    assert np.allclose(r.dte_m, d_static, rtol=1e-11, atol=0)
    assert np.allclose(r.x[:, 2:], x0[2:], rtol=1e-11, atol=0)
    # balanced torques: no rotation, the mesh carries F_m = T1/rb1
    qb = _q(kt1=0.0, kt2=0.0, T2=400.0)
    xb = R.static_state(qb)
    assert xb[2] == 0.0 and xb[3] == 0.0
    Fm = R.sdof_parameters(qb)["F_m"]
    assert Fm == pytest.approx(100.0 / 0.1, rel=1e-14)
    assert qb["rb1"] * xb[0] - qb["em"] == pytest.approx(qb["backlash_m"] + Fm / qb["km"], rel=1e-14)


def test_free_shaft_floquet_of_reduced_system_matches_expm():
    # no-impact orbit (tiny er): the reduced monodromy is expm(A_red T), A_red the
    # region-1 matrix in z = [y, theta2, y', theta2'] without the rigid angle
    q = _q(kt1=0.0, kt2=0.0, er=1e-7)
    r = R.reference_run(q, 0.0, 2, 8)
    assert r.regime == "no-impact"
    f = R.reference_floquet(q, r.x_end, r.t_end, 1)
    assert f.reduced == (0, 2, 3)
    A = R.region_matrices(q, 1)[0]
    rb1, rb2 = q["rb1"], q["rb2"]
    S = np.array([[1 / rb1, rb2 / rb1, 0, 0], [0, 1, 0, 0], [0, 0, 1 / rb1, rb2 / rb1], [0, 0, 0, 1.0]])
    Az = np.linalg.solve(S, A @ S)
    assert np.all(Az[:, 1] == 0)                         # the rigid angle never feeds back
    red = [0, 2, 3]
    M = expm(Az[np.ix_(red, red)] * r.mesh_period_s)
    mu = np.linalg.eigvals(M)
    mu = mu[np.argsort(-np.abs(mu))]
    assert np.allclose(np.abs(f.multipliers), np.abs(mu), rtol=1e-8, atol=1e-14)
    sc = np.array([1e-6, 1e-3, 1e-2])
    assert np.max(np.abs((f.monodromy - M) * sc[None, :] / sc[:, None])) < 1e-8
    # ct1 = ct2 = 0: the rigid rate drops out as well
    q0 = _q(kt1=0.0, kt2=0.0, ct1=0.0, ct2=0.0, er=1e-7)
    assert R.reference_floquet(q0, R.static_state(q0), 0.0, 1).reduced == (0, 2)


def test_one_free_shaft_is_grounded():
    for kw in (dict(kt1=0.0), dict(kt2=0.0)):
        q = _q(**kw)
        th1, th2 = R.static_equilibrium(q)
        d = q["rb1"] * th1 - q["rb2"] * th2 - q["em"]
        F = q["km"] * (d - q["backlash_m"])
        # static equations: kt1 th1 + rb1 F = T1, kt2 th2 - rb2 F = -T2
        assert q["kt1"] * th1 + q["rb1"] * F == pytest.approx(q["T1"], rel=1e-12)
        assert q["kt2"] * th2 - q["rb2"] * F == pytest.approx(-q["T2"], rel=1e-12)
        r = R.reference_run(q, 0.0, 2, 8)
        x1 = R.reference_flow(q, R.static_state(q), 0.0, 1e-3)
        assert np.all(np.isfinite(x1)) and r.regime in ("no-impact", "single-sided")


# ------------------------------------------------------- rectangular mesh-stiffness wave
def test_km_var_zero_is_bit_identical_whatever_the_contact_ratio():
    q = _q(backlash_m=2e-5)
    a = R.reference_run(q, 0.004, 3, 16)
    b = R.reference_run(dict(q, km_var=0.0, contact_ratio=1.37), 0.004, 3, 16)
    assert np.array_equal(a.dte_m, b.dte_m) and np.array_equal(a.x_end, b.x_end)


def test_km_factors_mean_and_peak_to_peak():
    for eps, kv in ((1.6, 0.2), (1.3, 0.5), (1.9, 0.1)):
        hi, lo = R.km_factors({"contact_ratio": eps, "km_var": kv})
        assert (eps - 1) * hi + (2 - eps) * lo == pytest.approx(1.0, rel=1e-15)
        assert hi - lo == pytest.approx(kv, rel=1e-14)
    with pytest.raises(ValueError, match="contact_ratio"):
        R.reference_run({"contact_ratio": 2.0}, 0.0, 1)
    with pytest.raises(ValueError, match="km_var"):
        R.reference_run({"km_var": -0.1}, 0.0, 1)


def _augmented(q, factor):
    """Region-1 (delta > b) eq. (6) as an autonomous linear system in
    u = [theta1, theta2, theta1', theta2', sin psi, cos psi, 1], from M, C, K."""
    rb = np.array([q["rb1"], -q["rb2"]])
    km = q["km"] * factor
    M = np.diag([q["I1"], q["I2"]])
    C = np.diag([q["ct1"], q["ct2"]]) + q["cm"] * np.outer(rb, rb)
    K = np.diag([q["kt1"], q["kt2"]]) + km * np.outer(rb, rb)
    w = 2 * math.pi * q["speed_rpm"] * q["z1"] / 60
    # M th'' + C th' + K th = [T1, -T2] + rb km (em + b + er sin) + rb cm er w cos
    Minv = np.linalg.inv(M)
    G = np.zeros((7, 7))
    G[0:2, 2:4] = np.eye(2)
    G[2:4, 0:2] = -Minv @ K
    G[2:4, 2:4] = -Minv @ C
    G[2:4, 4] = Minv @ (rb * km * q["er"])
    G[2:4, 5] = Minv @ (rb * q["cm"] * q["er"] * w)
    G[2:4, 6] = Minv @ (np.array([q["T1"], -q["T2"]]) + rb * km * (q["em"] + q["backlash_m"]))
    G[4, 5] = w          # (sin psi)' = w cos psi
    G[5, 4] = -w         # (cos psi)' = -w sin psi
    return G, w


@pytest.mark.parametrize("eps,kv,phi", [(1.6, 0.3, 0.0), (1.35, 0.5, 0.9)])
def test_mesh_stiffness_wave_matches_piecewise_matrix_exponentials(eps, kv, phi):
    """No-impact trajectory over 3 mesh periods with the wave: exact piecewise
    propagation (two-pair stage on s in [0, eps-1), s from w t, not w t + phi)."""
    q = _q(backlash_m=0.0, er=2e-6, km_var=kv, contact_ratio=eps, phi=phi, speed_rpm=900.0)
    hi, lo = 1 + kv * (2 - eps), 1 - kv * (eps - 1)
    T = R.mesh_period_s(q)
    x0 = R.static_state(q)
    r = R.reference_run(q, 0.0, 3, 5, x0=x0)
    assert r.regime == "no-impact"
    G_hi, w = _augmented(q, hi)
    G_lo, _ = _augmented(q, lo)
    u = np.concatenate([x0, [math.sin(phi), math.cos(phi), 1.0]])
    E_hi, E_lo = expm(G_hi * (eps - 1) * T), expm(G_lo * (2 - eps) * T)
    for _ in range(3):
        u = E_lo @ (E_hi @ u)
    sc = R.STATE_SCALE
    assert np.max(np.abs(r.x_end - u[:4]) / sc) < 1e-8
    # the Floquet multipliers: eig(E_lo E_hi) of the homogeneous part
    f = R.reference_floquet(q, x0, 0.0, 1)
    mu = np.linalg.eigvals(expm(G_lo[:4, :4] * (2 - eps) * T) @ expm(G_hi[:4, :4] * (eps - 1) * T))
    mu = mu[np.argsort(-np.abs(mu))]
    assert np.allclose(np.abs(f.multipliers), np.abs(mu), rtol=1e-8, atol=1e-13)


def test_mesh_stiffness_wave_with_impacts_is_self_consistent():
    q = _q(backlash_m=2e-5, km_var=0.4, speed_rpm=1500.0)
    a = R.reference_run(q, 0.02, 3, 16)
    b = R.reference_run(q, 0.02, 3, 16, rtol=1e-10, atol=R.ATOL * 100)
    rng = a.dte_max_m - a.dte_min_m
    assert a.regime == b.regime == "single-sided"
    assert np.max(np.abs(a.dte_m - b.dte_m)) < 1e-8 * rng
    c = R.reference_run(_q(backlash_m=2e-5), 0.02, 3, 16)
    assert np.max(np.abs(a.dte_m - c.dte_m)) > 1e-3 * rng         # the wave matters


def test_sdof_with_wave_equals_free_2dof_with_wave():
    q = dict(_literature_pair(Omega=1.1), km_var=0.3, contact_ratio=1.5)
    a = R.reference_run(q, 0.0, 6, 8)
    c = R.reference_sdof(q, 0.0, 6, 8)
    rng = a.dte_max_m - a.dte_min_m
    assert np.max(np.abs(a.dte_m - c.dte_m)) < 1e-8 * rng
    assert a.impacts_per_period == c.impacts_per_period
