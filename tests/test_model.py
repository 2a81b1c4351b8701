"""The model against closed forms it did not produce."""
import numpy as np
import pytest

from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox import model
from gearstudy.gearbox.params import GearPair


def test_static_equilibrium_matches_the_algebraic_solution():
    for b in (0.0, 2e-5, 3.2e-5):
        p = GearPair(backlash_m=b)
        compliance = p.rb1**2 / p.kt1 + p.rb2**2 / p.kt2
        free_delta = p.rb1 * p.T1 / p.kt1 + p.rb2 * p.T2 / p.kt2 - p.em
        delta = b + (free_delta - b) / (1 + p.km * compliance)
        force = p.km * (delta - b)
        x = model.static_equilibrium(p)
        assert x[0] == pytest.approx((p.T1 - p.rb1 * force) / p.kt1, rel=1e-12)
        assert x[1] == pytest.approx((-p.T2 + p.rb2 * force) / p.kt2, rel=1e-12)
        assert np.all(x[2:] == 0)
    # large backlash: the teeth part at rest; the shafts carry the torques alone
    x = model.static_equilibrium(GearPair(backlash_m=8.8e-5))
    assert x[:2] == pytest.approx([100 / 0.254e6, -300 / 4.027e6], rel=1e-12)


def test_natural_frequencies_in_contact():
    f = model.natural_frequencies_hz(GearPair())
    assert f == pytest.approx([52.3, 196.3], abs=0.05)


def _closed_form_delta(p, t):
    """δ(t) of the linear (b = 0) pair from the 2-DOF complex impedance, written out here."""
    c = np.array([p.rb1, -p.rb2])
    M = np.diag([p.I1, p.I2])
    K = np.diag([p.kt1, p.kt2]) + p.km * np.outer(c, c)
    C = np.diag([p.ct1, p.ct2]) + p.cm * np.outer(c, c)
    w = 2 * np.pi * p.speed_rpm * p.z1 / 60
    e_hat = p.er * np.exp(1j * p.phi) / 1j            # e − e_m = Re(ê e^{iωt})
    F_hat = c * (p.km + 1j * w * p.cm) * e_hat
    theta_hat = np.linalg.solve(-w**2 * M + 1j * w * C + K, F_hat)
    theta0 = np.linalg.solve(K, np.array([p.T1, -p.T2]) + c * p.km * p.em)
    delta_hat = c @ theta_hat - e_hat
    return c @ theta0 - p.em + np.real(delta_hat * np.exp(1j * w * t)), abs(delta_hat)


@pytest.mark.parametrize("speed_rpm, phi", [(1500, 0.0), (125, 0.7), (480, 2.0)])
def test_linear_steady_state_equals_the_harmonic_solution(speed_rpm, phi):
    p = GearPair(backlash_m=0.0, speed_rpm=speed_rpm, phi=phi)
    res = simulate(p)
    expected, amplitude = _closed_form_delta(p, res.t_s)
    assert res.regime in ("no-impact", "double-sided")
    assert np.max(np.abs(res.dte_m - expected)) < 1e-7 * amplitude
    assert 0.5 * (res.dte_max_m - res.dte_min_m) == pytest.approx(amplitude, rel=1e-7)


@pytest.mark.parametrize("kw", [{}, {"mesh_damping": "contact"}, {"km_var": 0.2, "phi": 0.7}])
def test_region_systems_equal_the_plain_right_hand_side(kw):
    """A x + g + Re(ĝ e^{iωt}) of the state's contact state and stiffness stage equals eq. (6)
    written out (model.rhs), in all three contact states and at both stages of the wave."""
    pair = GearPair(**kw)
    A, g, gh = model.region_systems(pair)
    rng = np.random.default_rng(3)
    T = pair.mesh_period_s
    for t in T * np.array([0.1, 0.45, 0.8, 3.3]):
        stage = int(np.mod(t / T, 1.0) >= model.stage_switch_fraction(pair)) if pair.km_var else 0
        e, _ = model.mesh_error(pair, t)
        for delta in (-3 * pair.backlash_m, 0.3 * pair.backlash_m, 4 * pair.backlash_m):
            x = rng.normal(size=4) * np.array([1e-4, 1e-4, 1.0, 1.0])
            x[0] = (delta + e + pair.rb2 * x[1]) / pair.rb1  # put δ where wanted
            r = 3 * stage + model.region_of(delta, pair.backlash_m)
            got = A[r] @ x + g[r] + (gh[r] * np.exp(1j * pair.omega_rad_s * t)).real
            want = model.rhs(pair, t, x)
            assert np.allclose(got, want, rtol=1e-12, atol=1e-12 * np.max(np.abs(want)))


def test_cached_modal_forms_give_the_tables_of_a_fresh_computation():
    """The eigen-decompositions are cached on the system matrix: a pair that differs only in
    backlash or speed (same A) reuses them; the tables must equal an uncached build exactly,
    and a different damping must not hit the cache."""
    from gearstudy.dynamics import kernel

    base = GearPair(backlash_m=2e-5, speed_rpm=1500.0)
    variants = [base.replace(backlash_m=8.8e-5), base.replace(speed_rpm=700.0), base.replace(cm=2 * base.cm)]
    kernel.build_tables(base, 32)  # fill the cache with base's A
    for pair in variants:
        hit = kernel.build_tables(pair, 40)
        kernel._modal_forms_cached.cache_clear()
        fresh = kernel.build_tables(pair, 40)
        for name, a, b in zip(kernel.Data._fields, hit.data, fresh.data):
            assert np.array_equal(a, b), name
    def A(pair):
        return model.region_system(pair, model.DRIVE)[0]

    assert kernel.modal_forms(A(base))[0] is kernel.modal_forms(A(variants[0]))[0]
    assert kernel.modal_forms(A(base))[0] is not kernel.modal_forms(A(variants[2]))[0]
