"""Lyapunov spectrum of the gear model against identities it did not produce."""
import math

import numpy as np
import pytest

from gearstudy.dynamics.lyapunov import floquet_exponents, nolds_lle
from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox import model
from gearstudy.gearbox.params import GearPair

# one case per regime (and the period-2 case), classified independently in tests/regression
CASES = {
    "no-impact": dict(backlash_m=2e-6, speed_rpm=3000),
    "single-sided": dict(backlash_m=2e-5),
    "double-sided": dict(backlash_m=2e-5, speed_rpm=125),
    "no-contact": dict(backlash_m=8.8e-5),
    "period-2": dict(backlash_m=6e-5, speed_rpm=240, er=6e-5),
}


@pytest.fixture(scope="module")
def results():
    return {name: (GearPair(**kw), simulate(GearPair(**kw))) for name, kw in CASES.items()}


@pytest.mark.parametrize("name", CASES)
def test_spectrum_sum_equals_the_trace(results, name):
    pair, res = results[name]
    # −(ct1/I1 + ct2/I2 + cm(rb1²/I1 + rb2²/I2)), written out independently of the package
    trace = -(pair.ct1 / pair.I1 + pair.ct2 / pair.I2 + pair.cm * (pair.rb1**2 / pair.I1 + pair.rb2**2 / pair.I2))
    assert res.lyapunov_spectrum_per_s.sum() == pytest.approx(trace, rel=1e-6)


def test_regimes_of_the_fixture_cases(results):
    assert {n: r.regime for n, (_, r) in results.items() if n != "period-2"} == {n: n for n in CASES if n != "period-2"}
    assert results["period-2"][1].motion == "period-2"


def _contact_matrix(p, km=None):
    """Eq. (6) in contact, written out here (not model.region_system): with q = [θ1, θ2],
    I1 θ̈1 + ct1 θ̇1 + kt1 θ1 + rb1 (k_m δ + c_m δ̇) = T1, I2 θ̈2 + ct2 θ̇2 + kt2 θ2 − rb2 (k_m δ + c_m δ̇) = −T2,
    δ = rb1 θ1 − rb2 θ2 − e: the first-order matrix of x = [θ1, θ2, θ̇1, θ̇2]."""
    km = p.km if km is None else km
    k11, k12, k22 = p.kt1 + km * p.rb1**2, -km * p.rb1 * p.rb2, p.kt2 + km * p.rb2**2
    c11, c12, c22 = p.ct1 + p.cm * p.rb1**2, -p.cm * p.rb1 * p.rb2, p.ct2 + p.cm * p.rb2**2
    return np.array([[0.0, 0.0, 1.0, 0.0],
                     [0.0, 0.0, 0.0, 1.0],
                     [-k11 / p.I1, -k12 / p.I1, -c11 / p.I1, -c12 / p.I1],
                     [-k12 / p.I2, -k22 / p.I2, -c12 / p.I2, -c22 / p.I2]])


def test_no_impact_exponents_are_the_contact_eigenvalue_real_parts(results):
    """A no-impact orbit stays in one linear system: its exponents are the real parts of that
    system's eigenvalues (matrix built here from eq. (6)), and the multipliers exp(λT)."""
    pair, res = results["no-impact"]
    lam = np.linalg.eigvals(_contact_matrix(pair))
    real = np.sort(lam.real)[::-1]
    assert res.lyapunov_spectrum_per_s == pytest.approx(real, rel=1e-6)
    def canonical(z):  # a conjugate pair's real parts agree only to rounding: sort on a rounded key
        return sorted(np.asarray(z), key=lambda m: (round(m.real, 9), m.imag))

    mu = canonical(np.exp(lam * pair.mesh_period_s))
    assert canonical(res.floquet_multipliers) == pytest.approx(mu, rel=1e-8, abs=1e-12)


def test_no_contact_exponents_are_the_free_flight_eigenvalue_real_parts(results):
    """Teeth apart: no mesh spring, but eq. (6)'s mesh damping c_m δ̇ still acts (it is not
    switched): the matrix of eq. (6) with k_m = 0, built here."""
    pair, res = results["no-contact"]
    real = np.sort(np.linalg.eigvals(_contact_matrix(pair, km=0.0)).real)[::-1]
    assert res.lyapunov_spectrum_per_s == pytest.approx(real, rel=1e-6)


def test_weighted_average_removes_the_rotation_bias():
    """cum_log = λ t + a sin(νt) + 0.3 cos(2.3νt) (bounded rotation of a conjugate pair) over a window
    that is not a whole number of rotations: the exponent is λ, which a plain average (or a slope
    fit) misses by ~a/T; the bump-weighted average (Das & Yorke) gets it to ~2e-9 (measured). Its batch-means
    error is conservative here (the rotation still moves batches shorter than a rotation) but covers it."""
    from gearstudy.dynamics.lyapunov import fit_exponents

    t = np.linspace(0.0, 40.37, 8001)
    lam = np.array([-7.0, 0.5, -30.0])
    L = lam[None] * t[:, None] + np.array([1.0, 0.4, 2.0])[None] * np.sin(2 * np.pi * t)[:, None] \
        + 0.3 * np.cos(2.3 * 2 * np.pi * t)[:, None]
    exps, err = fit_exponents(t, L)
    assert exps == pytest.approx(np.sort(lam)[::-1], abs=1e-7)
    plain = (L[-1] - L[0]) / (t[-1] - t[0])  # what an unweighted average gives
    assert np.max(np.abs(np.sort(plain)[::-1] - np.sort(lam)[::-1])) > 1e-2
    assert np.all(np.abs(exps - np.sort(lam)[::-1]) <= err)  # the stated error covers the true one


@pytest.mark.parametrize("name", CASES)
def test_lle_and_multipliers_agree_with_the_reference_variational_equations(results, name):
    """The package's multipliers and LLE come from its own tangent kernel; the oracle integrates
    the variational equations with the independent DOP853 reference along the same orbit."""
    from gearstudy.reference import pair as R

    pair, res = results[name]
    x0 = [res.theta1_rad[0], res.theta2_rad[0], res.dtheta1_rad_s[0], res.dtheta2_rad_s[0]]
    ref = R.reference_floquet({k: v for k, v in pair.as_dict().items() if k != "mesh_damping"}, x0,
                              res.t_s[0], res.period, mesh_damping=pair.mesh_damping)
    assert ref.closure < 1e-7  # the package's orbit closes under the reference's flow
    assert res.lle_per_s == pytest.approx(ref.lle_per_s, rel=1e-6)
    resolved = np.abs(ref.multipliers) > 1e-6 * np.abs(ref.multipliers[0])
    assert np.abs(res.floquet_multipliers[resolved]) == pytest.approx(np.abs(ref.multipliers[resolved]), rel=1e-6)
    assert floquet_exponents(ref.multipliers[resolved], res.period * pair.mesh_period_s)[0] == \
        pytest.approx(res.lle_per_s, rel=1e-6)


@pytest.mark.parametrize("mesh_damping", ["always", "contact"])
def test_floquet_multipliers_against_finite_differences(mesh_damping):
    """Monodromy from the tangent kernel vs central differences of the Poincaré map; with
    contact-only damping the vector field jumps at δ = ±b, so this also checks the saltation."""
    from gearstudy.dynamics import kernel

    pair = GearPair(backlash_m=2e-5, mesh_damping=mesh_damping)  # all four |μ| > 0.05: FD resolves them
    res = simulate(pair)
    tab = kernel.build_tables(pair, res.samples_per_period)
    x0 = res.final_state
    c = model.contact_vector(pair)
    region = model.region_of(c @ x0 - pair.em - pair.er * np.sin(pair.phi), pair.backlash_m)

    def strobe(x):
        x = x.copy()
        r = model.region_of(c @ x - pair.em - pair.er * np.sin(pair.phi), pair.backlash_m)
        kernel.propagate(tab, x, 0, r, 1)
        return x

    step = np.array([1e-9, 1e-10, 1e-6, 1e-7])
    J = np.column_stack([(strobe(x0 + d) - strobe(x0 - d)) / (2 * d[i]) for i, d in enumerate(np.diag(step))])
    M = kernel.monodromy(tab, x0.copy(), 0, region, 1).jacobian  # over one period from the same state
    # the whole matrix, not only its eigenvalues: these turn out the same with and without the
    # saltation matrix, the entries do not
    assert np.max(np.abs(J - M)) < 1e-5 * np.max(np.abs(M))
    mu_fd = np.sort(np.abs(np.linalg.eigvals(J)))[::-1]
    assert mu_fd == pytest.approx(np.abs(res.floquet_multipliers), rel=1e-5)
    assert res.lle_per_s == pytest.approx(np.log(mu_fd[0]) * pair.mesh_hz, rel=0.01)


def test_nolds_cross_check_units_and_determinism():
    # an integrated record: a repeated orbit has exact neighbours at distance 0
    res = simulate(GearPair(**CASES["single-sided"]), repeat_orbit=False)
    dt = res.t_s[1] - res.t_s[0]
    a = nolds_lle(res.dte_m, dt, max_samples=1500)
    b = nolds_lle(res.dte_m, dt, max_samples=1500)
    assert a == b and a[1] == 1500 and np.isfinite(a[0])


@pytest.mark.parametrize("kw", [dict(backlash_m=3.2e-5, speed_rpm=480.0), dict(backlash_m=1e-6, er=6e-5)],
                         ids=["single-sided", "double-sided"])
def test_contact_only_damping_multipliers_against_the_reference(kw):
    """The vector field jumps at δ = ±b (c_m only in contact): the kernel's saltation matrices
    against the reference's own (variational DOP853 with its saltation at each switch)."""
    from gearstudy.reference import pair as R

    pair = GearPair(mesh_damping="contact", **kw)
    res = simulate(pair)
    assert res.status == "ok" and res.period
    x0 = [res.theta1_rad[0], res.theta2_rad[0], res.dtheta1_rad_s[0], res.dtheta2_rad_s[0]]
    ref = R.reference_floquet({k: v for k, v in pair.as_dict().items() if k != "mesh_damping"}, x0,
                              res.t_s[0], res.period, mesh_damping="contact")
    assert ref.closure < 1e-7
    resolved = np.abs(ref.multipliers) > 1e-6 * np.abs(ref.multipliers[0])
    key = lambda m: (round(abs(m), 6), m.imag)  # noqa: E731
    got = sorted(res.floquet_multipliers[resolved], key=key)
    want = sorted(ref.multipliers[resolved], key=key)
    assert np.max(np.abs(np.array(got) - np.array(want))) < 1e-6 * abs(ref.multipliers[0])
    assert res.lle_per_s == pytest.approx(ref.lle_per_s, rel=1e-6)
    # the multipliers come out the same with and without the saltation matrices (similar
    # monodromies): the matrix itself must agree, in metres on the line of action
    from gearstudy.dynamics import kernel

    tab = kernel.build_tables(pair, res.samples_per_period)
    n0 = int(round(res.t_s[0] / tab.h))
    x = np.array(x0)
    d = pair.rb1 * x[0] - pair.rb2 * x[1] - pair.em - pair.er * np.sin(pair.omega_rad_s * res.t_s[0] + pair.phi)
    region = model.DRIVE if d > pair.backlash_m else (model.BACK if d < -pair.backlash_m else model.FREE)
    M = kernel.monodromy(tab, x.copy(), n0, region, res.period).jacobian
    w = pair.omega_rad_s
    D = np.array([pair.rb1, pair.rb2, pair.rb1 / w, pair.rb2 / w])
    Ms, Rs = D[:, None] * M / D[None, :], D[:, None] * ref.monodromy / D[None, :]
    assert np.max(np.abs(Ms - Rs)) < 1e-6 * np.max(np.abs(Rs))


@pytest.mark.parametrize("backlash_m", [2e-5, 3.2e-5, 8.8e-5])
def test_nolds_measures_the_figure_cases_largest_exponent(backlash_m):
    """The figure cases' nolds cross-check (issue 34: it was −inf for all three): on the approach to
    the orbit on its section, Rosenstein's estimate from δ alone is finite and within 5 % of the
    Floquet exponent (−8.4, −8.0, −7.1 1/s)."""
    from gearstudy.dynamics.solver import nolds_series

    pair = GearPair(backlash_m=backlash_m)
    res = simulate(pair)
    series, step_s, kind = nolds_series(pair, res)
    rate, n = nolds_lle(series, step_s, max_samples=4000, trajectory_len=30)
    floquet = floquet_exponents(res.floquet_multipliers, res.period * pair.mesh_period_s)[0]
    assert kind == "approach section" and n > 200 and math.isfinite(rate)
    assert abs(rate - floquet) <= 0.05 * abs(floquet), (rate, floquet)
