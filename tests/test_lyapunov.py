"""Lyapunov spectrum of the gear model against identities it did not produce."""
import numpy as np
import pytest

from gearstudy import model
from gearstudy.lyapunov import floquet_exponents, nolds_lle
from gearstudy.params import GearPair
from gearstudy.solver import simulate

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


def test_no_impact_exponents_are_the_contact_eigenvalue_real_parts(results):
    pair, res = results["no-impact"]
    real = np.sort(np.linalg.eigvals(model.region_system(pair, model.DRIVE)[0]).real)[::-1]
    assert res.lyapunov_spectrum_per_s == pytest.approx(real, rel=1e-3)


@pytest.mark.parametrize("name", CASES)
def test_lle_agrees_with_floquet(results, name):
    pair, res = results[name]
    assert res.floquet_multipliers is not None
    floquet = floquet_exponents(res.floquet_multipliers, res.period * pair.mesh_period_s)[0]
    assert res.lle_per_s == pytest.approx(floquet, rel=0.01)
    assert abs(res.lle_per_s - floquet) <= max(3 * res.lle_error_per_s, 1e-3 * abs(floquet))


@pytest.mark.parametrize("mesh_damping", ["always", "contact"])
def test_floquet_multipliers_against_finite_differences(mesh_damping):
    """Monodromy from the tangent kernel vs central differences of the Poincaré map; with
    contact-only damping the vector field jumps at δ = ±b, so this also checks the saltation."""
    from gearstudy import kernel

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
