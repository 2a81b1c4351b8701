"""Rectangular mesh-stiffness wave (issue 12), verified against things the package did not produce.

Oracles: the independent DOP853 reference (``gearstudy.reference.pair``, extended to the wave:
stage switches as integration stops) from the same start state, in every regime and for both
mesh-damping laws; the monodromy of the linear time-periodic system (b = 0) as a product of
two matrix exponentials written here (scipy.linalg.expm), whose largest |μ| locates the
principal parametric instability.

Measured: DTE samples vs the reference within 1.4e-11 of the DTE range, extremes within
4e-12; the package's multipliers of the b = 0 orbit equal the expm product to ~1e-12.
Parametric tongue (free shafts, ct = 0, c_m = 100 N·s/m, km_var = 0.5, ε = 1.6): mesh
frequency 164.27 ... 190.72 Hz around 2 f_n = 177.66 Hz (394.239 ... 457.716 rpm).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.optimize import brentq

from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox.nondim import from_dimensionless
from gearstudy.gearbox.params import GearPair
from gearstudy.reference import pair as R


def _p(pair: GearPair) -> dict:
    return {k: v for k, v in pair.as_dict().items() if k != "mesh_damping"}


ARRAYS = ("t_s", "dte_m", "dte_rate_m_s", "theta1_rad", "theta2_rad", "dtheta1_rad_s", "dtheta2_rad_s",
          "poincare", "final_state", "lyapunov_spectrum_per_s", "convergence_m")
SCALARS = ("status", "regime", "motion", "period", "method", "dte_min_m", "dte_max_m", "impacts_per_period",
           "lle_per_s", "lle_error_per_s", "transient_s", "force_rms_N", "force_max_N")


# ------------------------------------------------------------- km_var = 0: bit for bit
@pytest.mark.parametrize("pair", [GearPair(), GearPair(backlash_m=1e-6, er=6e-5, mesh_damping="contact"),
                                  from_dimensionless(0.05, 0.1, 0.3, 1.3)],
                         ids=["paper", "double-sided-contact", "free-chaotic"])
def test_km_var_zero_is_bit_identical_to_the_default(pair):
    """km_var = 0 given explicitly, and with another contact ratio (which must then play no
    role): every array and scalar identical to the default pair's."""
    ref = simulate(pair)
    for other in (pair.replace(km_var=0.0), pair.replace(km_var=0.0, contact_ratio=1.3)):
        r = simulate(other)
        for name in SCALARS:
            a, b = getattr(ref, name), getattr(r, name)
            assert a == b or (isinstance(a, float) and math.isnan(a) and math.isnan(b)), name
        for name in ARRAYS:
            assert np.array_equal(getattr(ref, name), getattr(r, name), equal_nan=True), name
        if ref.floquet_multipliers is not None:
            assert np.array_equal(ref.floquet_multipliers, r.floquet_multipliers)


# ------------------------------------------------------------- propagator vs reference
WAVE_CASES = {
    "no-impact": dict(backlash_m=5e-6, speed_rpm=900.0, er=1e-5),
    "single-sided": dict(),
    "double-sided": dict(backlash_m=1e-6, er=6e-5),
    "no-contact": dict(backlash_m=1e-3, speed_rpm=300.0),
}


@pytest.mark.parametrize("mesh_damping", ["always", "contact"])
@pytest.mark.parametrize("name", list(WAVE_CASES))
def test_wave_propagator_matches_reference_in_every_regime(name, mesh_damping):
    pair = GearPair(km_var=0.3, mesh_damping=mesh_damping, **WAVE_CASES[name])
    r = simulate(pair)
    assert (r.status, r.regime) == ("ok", name)
    k = r.period
    x0 = [r.theta1_rad[0], r.theta2_rad[0], r.dtheta1_rad_s[0], r.dtheta2_rad_s[0]]
    ref = R.reference_run(_p(pair), 0.0, 2 * k, r.samples_per_period, mesh_damping=mesh_damping, x0=x0)
    rng = r.dte_max_m - r.dte_min_m
    assert ref.regime == name
    assert ref.impacts_per_period == pytest.approx(r.impacts_per_period, abs=1e-12)
    assert abs(ref.dte_min_m - r.dte_min_m) < 5e-11 * rng
    assert abs(ref.dte_max_m - r.dte_max_m) < 5e-11 * rng
    assert np.max(np.abs(ref.dte_m - r.dte_m[:len(ref.dte_m)])) < 1e-10 * rng
    # the report's cross-check (it used to fail on a sample lost at a stage switch)
    assert R.crosscheck(pair, r, 5) < 1e-10


def test_wave_free_shafts_matches_reference_sdof_with_the_wave():
    """Free shafts + wave: the reduced 2-state solution vs the reference SDOF with k(t)."""
    pair = from_dimensionless(0.05, 0.1, 0.3, 2.5).replace(km_var=0.4, contact_ratio=1.45)
    r = simulate(pair)
    assert r.status == "ok" and r.period is not None
    ref = R.reference_sdof(_p(pair), 0.0, 2 * r.period, r.samples_per_period, x0=[r.dte_m[0], r.dte_rate_m_s[0]])
    rng = r.dte_max_m - r.dte_min_m
    assert ref.regime == r.regime
    assert abs(ref.dte_min_m - r.dte_min_m) < 5e-11 * rng
    assert abs(ref.dte_max_m - r.dte_max_m) < 5e-11 * rng
    assert np.max(np.abs(ref.dte_m - r.dte_m[:len(ref.dte_m)])) < 1e-10 * rng


# ------------------------------------------------------------- parametric resonance (b = 0)
BASE = GearPair(kt1=0.0, kt2=0.0, ct1=0.0, ct2=0.0, backlash_m=0.0, cm=100.0, km_var=0.5)


def _me(p):
    return 1.0 / (p.rb1 ** 2 / p.I1 + p.rb2 ** 2 / p.I2)


def _monodromy(rpm, p=BASE):
    """m_e δ̈ + c_m δ̇ + k(t) δ = ...: two constant-stiffness intervals per mesh period,
    two tooth pairs for s < ε − 1 then one; M = e^{A₂(2−ε)T} e^{A₁(ε−1)T}."""
    T, eps, me = 60.0 / (rpm * p.z1), p.contact_ratio, _me(p)
    k1, k2 = p.km * (1 + p.km_var * (2 - eps)), p.km * (1 - p.km_var * (eps - 1))

    def A(k):
        return np.array([[0.0, 1.0], [-k / me, -p.cm / me]])

    return expm(A(k2) * (2 - eps) * T) @ expm(A(k1) * (eps - 1) * T)


def _mu_max(rpm, p=BASE):
    return float(np.max(np.abs(np.linalg.eigvals(_monodromy(rpm, p)))))


@pytest.fixture(scope="module")
def tongue():
    fn = math.sqrt(BASE.km / _me(BASE)) / (2 * math.pi)
    rpm_2fn = 2 * fn * 60 / BASE.z1        # mesh frequency = 2 f_n
    assert _mu_max(rpm_2fn) > 1.2          # deep inside
    lo = brentq(lambda r: _mu_max(r) - 1, 0.8 * rpm_2fn, rpm_2fn, xtol=1e-12)
    hi = brentq(lambda r: _mu_max(r) - 1, rpm_2fn, 1.2 * rpm_2fn, xtol=1e-12)
    return lo, hi, rpm_2fn


def test_tongue_is_the_principal_parametric_resonance(tongue):
    lo, hi, rpm_2fn = tongue
    assert lo < rpm_2fn < hi
    assert lo == pytest.approx(394.239, abs=1e-3) and hi == pytest.approx(457.716, abs=1e-3)
    # constant stiffness: no instability anywhere (the wave makes it)
    for rpm in (lo, rpm_2fn, hi):
        p = BASE.replace(km_var=0.0, speed_rpm=rpm)
        assert _mu_max(rpm, p) < 1.0
        assert simulate(p).motion == "period-1"


@pytest.mark.parametrize("side, edge, factor", [("stable", 0, 1 - 1e-3), ("unstable", 0, 1 + 1e-3),
                                                ("unstable", None, None), ("unstable", 1, 1 - 1e-3),
                                                ("stable", 1, 1 + 1e-3), ("stable", 0, 1 - 1e-5)])
def test_simulate_is_unstable_exactly_inside_the_tongue(tongue, side, edge, factor):
    lo, hi, rpm_2fn = tongue
    rpm = rpm_2fn if edge is None else (lo, hi)[edge] * factor
    mu_ref = np.linalg.eigvals(_monodromy(rpm))
    r = simulate(BASE.replace(speed_rpm=rpm))
    if side == "stable":
        assert np.max(np.abs(mu_ref)) < 1
        assert (r.status, r.motion, r.method) == ("ok", "period-1", "shooting")
        key = lambda m: (round(abs(m), 8), m.imag)  # noqa: E731
        for a, c in zip(sorted(r.floquet_multipliers, key=key), sorted(mu_ref, key=key)):
            assert abs(a - c) < 1e-10
    else:
        assert np.max(np.abs(mu_ref)) > 1
        assert r.status == "failed" and "diverging" in r.message


def test_slowly_growing_parametric_instability_is_not_called_chaotic(tongue):
    lo, _, _ = tongue
    rpm = lo * (1 + 1e-5)
    assert 1 < _mu_max(rpm) < 1.001
    r = simulate(BASE.replace(speed_rpm=rpm))
    # a linear system that grows has no steady state: reported as diverging, never as chaos
    assert r.status == "failed" and "diverging" in r.message and "parametric" in r.message
