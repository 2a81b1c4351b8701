"""Free shafts (kt1 = kt2 = 0), verified against things the package did not produce (issue 12).

Oracles: the independent DOP853 event-located integrator (``gearstudy.reference.pair``: the SDOF
gear pair m_e δ̈ + c_m δ̇ + k_m f(δ) = F_m − m_e ë on its own region matrices, physical and
dimensionless, and eq. (6) itself for ct > 0), the closed-form harmonic response of the
linear oscillator written here, the trace of the reduced system written here, and the
formulas of m_e, ω_n, ζ, F, ε, Ω written here.

Dimensionless cases (ζ = 0.05, F = 0.1) of the paper pair with free shafts:
Ω = 0.5, ε = 0.3 no-impact (the contact-loss boundary is ε* = 0.30067); Ω = 2.5 single-sided
period 1; Ω = 0.67 single-sided period 2; ε = 0.4, Ω = 1.5 double-sided period 3.
Measured agreement with the reference from the same start state: DTE samples within
4e-11 of the DTE range, extremes within 1e-11; the reference from its own start (150
forcing periods of transient) within 3e-9 (its transient residue).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox import model
from gearstudy.gearbox.nondim import dimensionless, from_dimensionless
from gearstudy.gearbox.params import GearPair
from gearstudy.reference import pair as R

ZETA, LOAD = 0.05, 0.1
# name: (ε = e_r/b, Ω, regime, motion, impacts per period (drive, back))
SDOF_CASES = {
    "no-impact": (0.3, 0.5, "no-impact", "period-1", (0.0, 0.0)),
    "single-sided": (0.3, 2.5, "single-sided", "period-1", (1.0, 0.0)),
    "single-sided-P2": (0.3, 0.67, "single-sided", "period-2", (1.0, 0.0)),
    "double-sided-P3": (0.4, 1.5, "double-sided", "period-3", (1 / 3, 2 / 3)),
}


def _p(pair: GearPair) -> dict:
    return {k: v for k, v in pair.as_dict().items() if k != "mesh_damping"}


def _me(pair) -> float:
    return 1.0 / (pair.rb1 ** 2 / pair.I1 + pair.rb2 ** 2 / pair.I2)


def _Fm(pair) -> float:
    return _me(pair) * (pair.rb1 * pair.T1 / pair.I1 + pair.rb2 * pair.T2 / pair.I2)


_SIM = {}


def _sim(name, **changes):
    key = (name, tuple(sorted(changes.items())))
    if key not in _SIM:
        eps, Om = SDOF_CASES[name][:2]
        pair = from_dimensionless(ZETA, LOAD, eps, Om).replace(**changes)
        _SIM[key] = (pair, simulate(pair))
    return _SIM[key]


# ------------------------------------------------------------- dimensionless mapping
def test_paper_pair_effective_mass_and_natural_frequency():
    d = dimensionless(GearPair(kt1=0.0, kt2=0.0))
    me = 1.0 / (0.1 ** 2 / 0.207 + 0.4 ** 2 / 44.355)
    assert d["effective_mass_kg"] == pytest.approx(me, rel=1e-14)
    assert d["effective_mass_kg"] == pytest.approx(19.26, abs=0.005)
    assert d["omega_n_rad_s"] == pytest.approx(math.sqrt(6e6 / me), rel=1e-14)
    assert d["omega_n_rad_s"] == pytest.approx(558.1, abs=0.05)
    assert d["zeta"] == pytest.approx(800.0 / (2 * math.sqrt(6e6 * me)), rel=1e-14)
    Fm = me * (0.1 * 100 / 0.207 + 0.4 * 300 / 44.355)
    assert d["mean_mesh_force_N"] == pytest.approx(Fm, rel=1e-14)
    assert d["load_F"] == pytest.approx(Fm / (6e6 * 2e-5), rel=1e-14)
    assert d["er_over_b"] == pytest.approx(3e-5 / 2e-5, rel=1e-14)
    assert d["Omega"] == pytest.approx(2 * math.pi * 1500 * 25 / 60 / math.sqrt(6e6 / me), rel=1e-14)


@pytest.mark.parametrize("nd", [(0.05, 0.1, 0.3, 1.3), (0.01, 0.5, 2.0, 0.4), (0.2, 0.05, 0.1, 3.0)])
def test_dimensionless_round_trip_both_ways(nd):
    zeta, F, eps, Om = nd
    pair = from_dimensionless(zeta, F, eps, Om)
    assert (pair.kt1, pair.kt2, pair.ct1, pair.ct2) == (0.0, 0.0, 0.0, 0.0)
    # physical values from the formulas (written here), then back
    me, wn = _me(pair), math.sqrt(pair.km / _me(pair))
    assert pair.cm == pytest.approx(2 * zeta * math.sqrt(pair.km * me), rel=1e-14)
    assert pair.backlash_m == pytest.approx(_Fm(pair) / (pair.km * F), rel=1e-14)
    assert pair.er == pytest.approx(eps * pair.backlash_m, rel=1e-14)
    assert pair.omega_rad_s == pytest.approx(Om * wn, rel=1e-14)
    d = dimensionless(pair)
    for key, v in zip(("zeta", "load_F", "er_over_b", "Omega"), nd):
        assert d[key] == pytest.approx(v, rel=1e-13)
    # the independent reference's reading of the same pair
    s = R.sdof_parameters(_p(pair))
    for key, v in zip(("zeta", "F", "er_over_b", "Omega"), nd):
        assert s[key] == pytest.approx(v, rel=1e-13)
    # and the other way round: physical -> (ζ, F, ε, Ω) -> physical
    back = from_dimensionless(d["zeta"], d["load_F"], d["er_over_b"], d["Omega"], base=pair)
    for key in ("cm", "backlash_m", "er", "speed_rpm"):
        assert getattr(back, key) == pytest.approx(getattr(pair, key), rel=1e-13)


# ------------------------------------------------------------- free shafts = SDOF
@pytest.mark.parametrize("name", list(SDOF_CASES))
def test_free_shaft_pair_equals_independent_sdof_same_start(name):
    """The reduced 2-state solution vs the reference SDOF integrator from the window's
    first state (t_s[0] is a period boundary, so the start at t = 0 is the same problem)."""
    _, _, regime, motion, (drive, back) = SDOF_CASES[name]
    pair, r = _sim(name)
    assert (r.status, r.regime, r.motion) == ("ok", regime, motion)
    assert r.impacts_per_period["drive"] == pytest.approx(drive, abs=1e-12)
    assert r.impacts_per_period["back"] == pytest.approx(back, abs=1e-12)
    k = r.period
    ref = R.reference_sdof(_p(pair), 0.0, 2 * k, r.samples_per_period, x0=[r.dte_m[0], r.dte_rate_m_s[0]])
    rng = r.dte_max_m - r.dte_min_m
    assert ref.regime == regime
    assert ref.impacts_per_period == pytest.approx({"drive": drive, "back": back}, abs=1e-12)
    assert abs(ref.dte_min_m - r.dte_min_m) < 1e-10 * rng
    assert abs(ref.dte_max_m - r.dte_max_m) < 1e-10 * rng
    n = len(ref.dte_m)
    assert np.max(np.abs(ref.dte_m - r.dte_m[:n])) < 2e-10 * rng
    assert np.max(np.abs(ref.t_s - (r.t_s[:n] - r.t_s[0]))) < 1e-12 * pair.mesh_period_s


@pytest.mark.parametrize("name", ["no-impact", "single-sided-P2", "double-sided-P3"])
def test_free_shaft_pair_equals_sdof_from_its_own_start_physical_and_dimensionless(name):
    """The reference runs its own transient (150 forcing periods, from the static mesh
    deflection) in physical and in dimensionless units: the same attractor."""
    eps, Om, regime, _, (drive, back) = SDOF_CASES[name]
    pair, r = _sim(name)
    k, T, b = r.period, pair.mesh_period_s, pair.backlash_m
    rng = r.dte_max_m - r.dte_min_m
    phys = R.reference_sdof(_p(pair), 150 * T, k, 16)
    nd = R.reference_sdof(None, 150 * 2 * math.pi / Om, k, 16,
                          nondim=dict(zeta=ZETA, F=LOAD, er_over_b=eps, Omega=Om))
    for ref, unit in ((phys, 1.0), (nd, b)):
        assert ref.regime == regime
        assert ref.impacts_per_period == pytest.approx({"drive": drive, "back": back}, abs=1e-12)
        # the reference's transient residue: e^{-ζ Ω⁻¹ 2π 150} ~ 1e-9 of the range
        assert abs(ref.dte_min_m * unit - r.dte_min_m) < 1e-8 * rng
        assert abs(ref.dte_max_m * unit - r.dte_max_m) < 1e-8 * rng
    # physical and dimensionless reference runs are the same solution (units b, 1/ω_n)
    assert abs(phys.dte_min_m - nd.dte_min_m * b) < 1e-10 * rng


@pytest.mark.parametrize("name", ["single-sided", "single-sided-P2", "double-sided-P3"])
def test_free_shafts_with_shaft_damping_equal_reference_eq6(name):
    """ct1, ct2 > 0: the 3-state [y, θ̇1, θ̇2] solution vs the reference's eq. (6) on
    [θ1, θ2, θ̇1, θ̇2] (unbalanced torques: the pair turns at a steady rate)."""
    pair, r = _sim(name, ct1=2.0, ct2=100.0)
    assert r.status == "ok" and r.period is not None
    k = r.period
    x0 = [r.theta1_rad[0], r.theta2_rad[0], r.dtheta1_rad_s[0], r.dtheta2_rad_s[0]]
    ref = R.reference_run(_p(pair), 0.0, 2 * k, r.samples_per_period, x0=x0)
    rng = r.dte_max_m - r.dte_min_m
    assert ref.regime == r.regime
    assert ref.impacts_per_period == pytest.approx(r.impacts_per_period, abs=1e-12)
    assert abs(ref.dte_min_m - r.dte_min_m) < 1e-10 * rng
    assert abs(ref.dte_max_m - r.dte_max_m) < 1e-10 * rng
    assert np.max(np.abs(ref.dte_m - r.dte_m[:len(ref.dte_m)])) < 2e-10 * rng
    # Floquet multipliers of the reduced 3-state system: the reference's variational equations
    fl = R.reference_floquet(_p(pair), x0, 0.0, k)
    mu, mu_ref = np.asarray(r.floquet_multipliers), fl.multipliers
    assert len(mu) == len(mu_ref) == 3
    key = lambda m: (round(abs(m), 6), m.imag)  # noqa: E731
    for a, c in zip(sorted(mu, key=key), sorted(mu_ref, key=key)):
        assert abs(a - c) < 1e-8
    # three exponents, summing to the trace of the reduced system
    spec = r.lyapunov_spectrum_per_s
    assert len(spec) == 3
    trace = -(pair.ct1 / pair.I1 + pair.ct2 / pair.I2 + pair.cm / _me(pair))
    assert spec.sum() == pytest.approx(trace, rel=1e-10)
    assert np.all(np.diff(spec) <= 0)


@pytest.mark.parametrize("name", ["single-sided", "double-sided-P3"])
def test_sdof_floquet_multipliers_and_spectrum(name):
    pair, r = _sim(name)
    fl = R.reference_floquet(_p(pair), [r.theta1_rad[0], 0.0, r.dtheta1_rad_s[0], 0.0], 0.0, r.period)
    mu = np.asarray(r.floquet_multipliers)
    assert len(mu) == len(fl.multipliers) == 2
    key = lambda m: (round(abs(m), 6), m.imag)  # noqa: E731
    for a, c in zip(sorted(mu, key=key), sorted(fl.multipliers, key=key)):
        assert abs(a - c) < 1e-8
    # two exponents; sum = trace −c_m/m_e; det M = exp(−c_m/m_e · kT)
    spec = r.lyapunov_spectrum_per_s
    assert len(spec) == 2
    assert spec.sum() == pytest.approx(-pair.cm / _me(pair), rel=1e-10)
    assert abs(np.prod(mu)) == pytest.approx(math.exp(-pair.cm / _me(pair) * r.period * pair.mesh_period_s),
                                             rel=1e-9)


def test_sdof_chaotic_spectrum_sums_to_the_trace():
    """Benettin on the reduced 2-state: 2 exponents, sum −c_m/m_e = −2ζω_n."""
    pair = from_dimensionless(ZETA, LOAD, 0.3, 1.3)
    r = simulate(pair)
    assert r.motion == "chaotic"
    spec = r.lyapunov_spectrum_per_s
    assert len(spec) == 2 and spec[0] > 0 > spec[1]
    wn = math.sqrt(pair.km / _me(pair))
    assert spec.sum() == pytest.approx(-2 * ZETA * wn, rel=1e-9)


# ------------------------------------------------------------- linear response: closed form
def _closed_form(pair, t):
    """Steady response of m_e δ̈ + c_m δ̇ + k_m (δ − b) = F_m − m_e ë, ë = −e_r ω² sin(ωt + φ):
    δ = b + F_m/k_m + Im(Z e^{i(ωt+φ)}), Z = m_e e_r ω² / (k_m − m_e ω² + i c_m ω)."""
    me, w, k, c = _me(pair), pair.omega_rad_s, pair.km, pair.cm
    Z = me * pair.er * w ** 2 / (k - me * w ** 2 + 1j * c * w)
    psi = w * t + pair.phi
    mean = pair.backlash_m + _Fm(pair) / k
    return mean + np.imag(Z * np.exp(1j * psi)), np.imag(1j * w * Z * np.exp(1j * psi)), abs(Z), mean


@pytest.mark.parametrize("Om, phi", [(0.5, 0.0), (0.9, 1.1), (2.5, 0.3)])
def test_linear_no_impact_response_equals_closed_form(Om, phi):
    eps = 0.5 * LOAD * abs(1 - Om ** 2 + 2j * ZETA * Om) / Om ** 2   # half the contact-loss amplitude
    pair = from_dimensionless(ZETA, LOAD, eps, Om).replace(phi=phi)
    r = simulate(pair)
    assert (r.status, r.regime, r.motion) == ("ok", "no-impact", "period-1")
    d, v, X, mean = _closed_form(pair, r.t_s)
    assert X == pytest.approx(0.5 * LOAD * pair.backlash_m, rel=1e-12)
    assert np.max(np.abs(r.dte_m - d)) < 1e-11 * 2 * X
    assert np.max(np.abs(r.dte_rate_m_s - v)) < 1e-11 * 2 * X * pair.omega_rad_s
    assert r.dte_min_m == pytest.approx(mean - X, abs=1e-12 * X)
    assert r.dte_max_m == pytest.approx(mean + X, abs=1e-12 * X)
    assert r.impacts_per_period == {"drive": 0.0, "back": 0.0}


@pytest.mark.parametrize("Om", [0.5, 2.5])
def test_no_impact_boundary_where_the_closed_form_puts_it(Om):
    """Contact is lost when the linear amplitude reaches the static mesh deflection − b:
    X = F_m/k_m, i.e. ε* = F |1 − Ω² + 2iζΩ| / Ω².  Bisection on ε with simulate."""
    pair0 = from_dimensionless(ZETA, LOAD, 0.1, Om)
    me, w, k, c = _me(pair0), pair0.omega_rad_s, pair0.km, pair0.cm
    er_star = (_Fm(pair0) / k) * abs(k - me * w ** 2 + 1j * c * w) / (me * w ** 2)
    eps_star = er_star / pair0.backlash_m
    assert eps_star == pytest.approx(LOAD * abs(1 - Om ** 2 + 2j * ZETA * Om) / Om ** 2, rel=1e-12)

    def regime(eps):
        return simulate(from_dimensionless(ZETA, LOAD, eps, Om), lyapunov=False).regime

    lo, hi = 0.9 * eps_star, 1.1 * eps_star
    assert regime(lo) == "no-impact" and regime(hi) == "single-sided"
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if regime(mid) == "no-impact":
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-11 * eps_star:
            break
    assert abs(0.5 * (lo + hi) - eps_star) < 1e-9 * eps_star
