"""Mesh-force outputs and impact counts against oracles the package did not produce.

* b = 0 (linear): the steady response is the 2-DOF harmonic solution, written out here; the
  mesh force is F = k_m δ + c_m δ̇, so force_rms_N = √(F₀² + |F̂|²/2) (exact on whole periods of
  ≥ 3 samples), force_max_N = max |F| at the samples, the timeseries' mesh_force_N is F at the
  samples, and δ crosses zero twice per period exactly when |δ₀| < |δ̂| (one drive and one back
  onset per period).
* b > 0: the independent DOP853 reference, integrated sample by sample from the window's first
  state, with the force law of eq. (6) written in this file (dead zone, mesh-stiffness wave,
  contact-only damping), gives the force at every sample; impacts are the entries into contact
  counted on that reference trajectory.
"""
from __future__ import annotations

import numpy as np
import pytest

from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox.params import GearPair
from gearstudy.reference import pair as R


def _p(pair: GearPair) -> dict:
    return {k: v for k, v in pair.as_dict().items() if k != "mesh_damping"}


def _omega(p: GearPair) -> float:
    return 2 * np.pi * p.speed_rpm * p.z1 / 60


def _harmonic(p: GearPair):
    """(δ₀, δ̂) of the b = 0 steady state: δ(t) = δ₀ + Re(δ̂ e^{iωt}), from the impedance."""
    c = np.array([p.rb1, -p.rb2])
    M = np.diag([p.I1, p.I2])
    K = np.diag([p.kt1, p.kt2]) + p.km * np.outer(c, c)
    C = np.diag([p.ct1, p.ct2]) + p.cm * np.outer(c, c)
    w = _omega(p)
    e_hat = p.er * np.exp(1j * p.phi) / 1j  # e − e_m = Re(ê e^{iωt})
    theta_hat = np.linalg.solve(-w**2 * M + 1j * w * C + K, c * (p.km + 1j * w * p.cm) * e_hat)
    theta0 = np.linalg.solve(K, np.array([p.T1, -p.T2]) + c * p.km * p.em)
    return c @ theta0 - p.em, c @ theta_hat - e_hat


def _force_law(p: GearPair, t, d, v):
    """Eq. (6)'s mesh force, written here: k(t) f(δ) + c δ̇ with the dead zone f, the rectangular
    stiffness wave (two pairs for mesh phase < ε − 1) and c = c_m always or only in contact."""
    f = np.where(d > p.backlash_m, d - p.backlash_m, np.where(d < -p.backlash_m, d + p.backlash_m, 0.0))
    k = np.full_like(t, p.km)
    if p.km_var:
        s = np.mod(t * p.speed_rpm * p.z1 / 60, 1.0)
        eps = p.contact_ratio
        k = p.km * np.where(s < eps - 1, 1 + p.km_var * (2 - eps), 1 - p.km_var * (eps - 1))
    c = p.cm if p.mesh_damping == "always" else p.cm * (np.abs(d) > p.backlash_m)
    return k * f + c * v


# ------------------------------------------------------------------ b = 0: closed form
LINEAR = {"no-impact 1500 rpm": dict(speed_rpm=1500.0, phi=0.0),
          "double-sided 125 rpm": dict(speed_rpm=125.0, phi=0.7)}


@pytest.fixture(scope="module")
def linear():
    out = {}
    for name, kw in LINEAR.items():
        p = GearPair(backlash_m=0.0, **kw)
        out[name] = p, simulate(p)
    return out


@pytest.mark.parametrize("name", LINEAR)
def test_b0_mesh_force_is_the_closed_form(linear, name):
    p, res = linear[name]
    d0, dh = _harmonic(p)
    w = _omega(p)
    t = res.t_s
    delta = d0 + np.real(dh * np.exp(1j * w * t))
    rate = np.real(1j * w * dh * np.exp(1j * w * t))
    F = p.km * delta + p.cm * rate
    F0, Fh = p.km * d0, (p.km + 1j * w * p.cm) * dh
    scale = abs(Fh)
    assert np.max(np.abs(res.mesh_force(p) - F)) < 1e-6 * scale
    assert np.max(np.abs(res.timeseries(p)["mesh_force_N"].to_numpy() - F)) < 1e-6 * scale
    assert res.force_rms_N == pytest.approx(np.sqrt(F0**2 + abs(Fh)**2 / 2), rel=1e-7)
    assert res.force_max_N == pytest.approx(np.max(np.abs(F)), rel=1e-7)
    # the continuous peak lies within the sampling error of the sampled one
    assert res.force_max_N <= abs(F0) + abs(Fh) + 1e-9 * scale
    stats = res.force_stats(p)
    assert stats["force_mean_N"] == pytest.approx(F0, rel=1e-7)
    assert stats["force_rms_osc_N"] == pytest.approx(abs(Fh) / np.sqrt(2), rel=1e-6)


@pytest.mark.parametrize("name", LINEAR)
def test_b0_impacts_per_period_are_the_zero_crossings(linear, name):
    """Closed form: two zero crossings per period iff |δ₀| < |δ̂| (one drive onset, one back);
    also counted on the reference trajectory from the window's first state."""
    p, res = linear[name]
    d0, dh = _harmonic(p)
    n = 1.0 if abs(d0) < abs(dh) else 0.0
    assert (n == 1.0) == name.startswith("double-sided")
    assert res.impacts_per_period == {"drive": n, "back": n}
    assert res.regime == ("double-sided" if n else "no-impact")
    t, d, _ = _reference_samples(p, res, periods=1, refine=4)
    up = int(np.sum((d[:-1] <= 0) & (d[1:] > 0)))
    down = int(np.sum((d[:-1] >= 0) & (d[1:] < 0)))
    assert (up, down) == (int(n), int(n))


# ------------------------------------------------------------------ b > 0: the reference
def _reference_samples(p: GearPair, res, periods: int = 1, refine: int = 1):
    """(t, δ, δ̇) of the reference trajectory through the window's first state, at the window's
    sample instants (refine > 1: that many sub-steps per sample step), over `periods` orbit
    periods, endpoint included."""
    N = res.samples_per_period
    k = res.period or 1
    h = 1.0 / (p.speed_rpm * p.z1 / 60) / N
    t0 = float(res.t_s[0])
    x = np.array([res.theta1_rad[0], res.theta2_rad[0], res.dtheta1_rad_s[0], res.dtheta2_rad_s[0]])
    ts = t0 + h / refine * np.arange(periods * k * N * refine + 1)
    xs = [x]
    for a, b in zip(ts[:-1], ts[1:]):
        x = R.reference_flow(_p(p), x, a, b, mesh_damping=p.mesh_damping)
        xs.append(x)
    X = np.array(xs)
    w = _omega(p)
    e = p.em + p.er * np.sin(w * ts + p.phi)
    edot = p.er * w * np.cos(w * ts + p.phi)
    return ts, p.rb1 * X[:, 0] - p.rb2 * X[:, 1] - e, p.rb1 * X[:, 2] - p.rb2 * X[:, 3] - edot


FORCE_CASES = {
    "double-sided": dict(backlash_m=2e-5, speed_rpm=125.0),
    "single-sided": dict(backlash_m=2e-5),
    "single-sided, contact-only damping": dict(backlash_m=3.2e-5, speed_rpm=480.0, mesh_damping="contact"),
    "double-sided, stiffness wave": dict(backlash_m=1e-6, er=6e-5, km_var=0.3),
}
IMPACTS = {"double-sided": (1.0, 1.0), "single-sided": (1.0, 0.0),
           "single-sided, contact-only damping": (1.0, 0.0), "double-sided, stiffness wave": None}


@pytest.mark.parametrize("name", FORCE_CASES)
def test_mesh_force_against_the_reference_trajectory(name):
    p = GearPair(**FORCE_CASES[name])
    res = simulate(p)
    assert res.status == "ok" and res.regime == name.split(",")[0]
    t, d, v = _reference_samples(p, res)
    n = len(t) - 1  # one orbit period of samples
    F = _force_law(p, t[:-1], d[:-1], v[:-1])
    scale = np.max(F) - np.min(F)
    got = res.mesh_force(p)[:n]
    assert np.max(np.abs(got - F)) < 1e-6 * scale
    assert np.max(np.abs(res.timeseries(p)["mesh_force_N"].to_numpy()[:n] - F)) < 1e-6 * scale
    # a periodic orbit's window statistics are those of one orbit period
    assert res.force_rms_N == pytest.approx(np.sqrt(np.mean(F**2)), rel=1e-6)
    assert res.force_max_N == pytest.approx(np.max(np.abs(F)), rel=1e-6)
    # impacts per period: entries into contact on the reference trajectory (fine sub-steps)
    t, d, _ = _reference_samples(p, res, periods=2, refine=4)
    b = p.backlash_m
    drive = int(np.sum((d[:-1] <= b) & (d[1:] > b))) / (2 * (res.period or 1))
    back = int(np.sum((d[:-1] >= -b) & (d[1:] < -b))) / (2 * (res.period or 1))
    assert res.impacts_per_period == {"drive": drive, "back": back}
    if IMPACTS[name] is not None:
        assert (drive, back) == IMPACTS[name]
