"""The smooth mesh stiffness k(t) = k_m (1 − Σ k_n cos(n ω t + ψ_n)) of a mesh's km_harmonics:
the kernel's fourth-order Magnus step against the independent reference integrating k(t) itself,
against Floquet multipliers of the linear time-periodic pair written out here, and the file keys."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from test_wind_turbine import ROOT

from gearstudy.core.errors import InputError
from gearstudy.dynamics import kernel
from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox import model
from gearstudy.gearbox.params import GearPair
from gearstudy.gearbox.train import as_train
from gearstudy.gearbox.train_file import load_train, train_from_mapping
from gearstudy.reference import train as reference_train

TERMS = ((1, 0.2, 0.3), (2, 0.05, 0.0))   # k_1 = 0.2 at ψ_1 = 0.3 rad, k_2 = 0.05


def smooth_pair(terms=TERMS, **values):
    t = as_train(GearPair().replace(**values))
    return dataclasses.replace(t, meshes=(dataclasses.replace(t.meshes[0], km_harmonics=terms),))


def test_stiffness_is_the_fourier_series_and_round_trips_through_a_train_file():
    t = smooth_pair()
    f = float(t.mesh_hz[0])
    times = np.linspace(0.0, 3.0 / f, 50)
    k = model.mesh_stiffnesses_N_m(model.system_of(t), times)[:, 0]
    u = 2 * math.pi * f * times
    np.testing.assert_allclose(k, 6e6 * (1 - 0.2 * np.cos(u + 0.3) - 0.05 * np.cos(2 * u)), rtol=1e-12)
    again = train_from_mapping(t.as_dict(), source="round trip")
    assert again.meshes[0].km_harmonics == TERMS


@pytest.mark.parametrize("entry, words", [
    ([{"order": 0, "amplitude": 0.1}], "order"),
    ([{"order": 1, "amplitude": 0.6}, {"order": 2, "amplitude": 0.5}], "sum to 1.1"),
    ([{"order": 1, "amplitude": 0.1, "psi": 0.0}], "unknown key"),
    ([{"order": 1}], "amplitude: missing"),
    ([{"order": 2, "amplitude": 0.1}, {"order": 2, "amplitude": 0.1}], "each order once"),
])
def test_bad_km_harmonics_are_one_clear_error(entry, words):
    spec = smooth_pair().as_dict()
    spec["meshes"][0]["km_harmonics"] = entry
    with pytest.raises(InputError, match=words) as exc:
        train_from_mapping(spec, source="f")
    assert "km_harmonics" in str(exc.value)


def test_km_var_and_km_harmonics_together_are_refused():
    spec = smooth_pair().as_dict()
    spec["meshes"][0]["km_var"] = 0.1
    with pytest.raises(InputError, match="one stiffness wave per mesh"):
        train_from_mapping(spec, source="f")


def _monodromy_by_scipy(t, T):
    """Y' = A(t) Y over one mesh period for the grounded pair in contact with b = 0 (linear), written out."""
    m1, m2 = (b.inertia for b in t.bodies)
    s1, s2 = t.shafts
    mesh = t.meshes[0]
    c = np.array([mesh.rb_driver, -mesh.rb_driven])
    K0, C0 = np.diag([s1.k, s2.k]), np.diag([s1.c, s2.c])
    Minv = np.diag([1 / m1, 1 / m2])
    f = 1.0 / T

    def rhs(time, y):
        k = mesh.km * (1 - sum(a * math.cos(2 * math.pi * n * f * time + psi) for n, a, psi in mesh.km_harmonics))
        A = np.block([[np.zeros((2, 2)), np.eye(2)],
                      [-Minv @ (K0 + k * np.outer(c, c)), -Minv @ (C0 + mesh.cm * np.outer(c, c))]])
        return (A @ y.reshape(4, 4)).ravel()
    sol = solve_ivp(rhs, (0.0, T), np.eye(4).ravel(), method="DOP853", rtol=1e-13, atol=1e-15)
    return sol.y[:, -1].reshape(4, 4)


def test_floquet_multipliers_of_the_linear_time_periodic_pair():
    """b = 0: the pair is a linear system with periodic stiffness (a damped Mathieu–Hill system);
    its multipliers from the package's monodromy against the variational equations written out."""
    t = smooth_pair(backlash_m=0.0)
    res = simulate(t)
    assert res.period == 1 and res.meshes[0].regime == "no-impact"
    mu_ref = np.linalg.eigvals(_monodromy_by_scipy(t, 1.0 / float(t.mesh_hz[0])))
    mu = np.asarray(res.floquet_multipliers)
    assert np.sort(np.abs(mu)) == pytest.approx(np.sort(np.abs(mu_ref)), rel=1e-8)
    assert np.sort(np.angle(mu)) == pytest.approx(np.sort(np.angle(mu_ref)), abs=1e-8)


def test_magnus_step_converges_at_fourth_order():
    errors = []
    for N in (32, 64):
        t = smooth_pair(backlash_m=0.0)
        tab = kernel.build_tables(t, N)   # samples as given (the solver would raise them)
        x = model.static_equilibrium(t, tab)
        flow = kernel.propagate(tab, x, 0, tab.code_at(x, 0), 20)
        assert flow.status == 0
        win = kernel.record_window(tab, x, 20 * N, tab.code_at(x, 0), 2)
        spec = t.as_dict(expanded=True)
        ref = reference_train.TrainModel(spec)
        s = model.system_of(t)
        q, qd = model.body_states(s, win.samples)
        times = (20 * N + np.arange(2 * N)) * tab.h
        _, _, samples = reference_train.advance(ref, np.concatenate([q[0], qd[0]]), times[0], times[-1],
                                                t_eval=times[1:])
        e, _ = ref.e(times[1:, None])
        d_ref = samples[:, :2] @ ref.c.T - e
        d = win.samples[1:] @ s.cd.T - model.mesh_errors(s, times[1:])[0]
        errors.append(np.abs(d - d_ref).max() / np.ptp(d))
    assert errors[0] < 5e-8
    assert 12.0 < errors[0] / errors[1] < 20.0, errors  # 2⁴ = 16


@pytest.mark.parametrize("rpm", [1500.0, 900.0])
def test_impacting_pair_against_the_reference(rpm):
    t = smooth_pair(backlash_m=2e-5, speed_rpm=rpm)
    res = simulate(t)
    assert res.status == "ok" and res.period == 1 and res.meshes[0].regime == "single-sided"
    assert res.samples_per_period >= kernel.SMOOTH_SAMPLES
    err = reference_train.crosscheck(t.as_dict(expanded=True), res, periods=2)
    assert err[0] < 2e-8, err   # measured 4.5e-9 and 5.8e-9 (crossings: partial steps of the Magnus system)
    ref = reference_train.run(t.as_dict(expanded=True), y0=np.concatenate([res.angles_rad[0], res.rates_rad_s[0]]),
                              t0=float(res.t_s[0]), transient_periods=0, window_periods=2)
    assert ref.regimes == [res.meshes[0].regime]
    assert ref.impacts_drive[0] == res.meshes[0].impacts_per_period["drive"]
    assert ref.impacts_back[0] == res.meshes[0].impacts_per_period["back"]
    assert res.meshes[0].dte_min_m == pytest.approx(ref.dte_min[0], rel=1e-6)


def test_phased_planetary_stage_with_smooth_stiffness_against_the_reference():
    """Each planet's wave lags by its mesh phasing (km_lag), as the rectangular wave does."""
    spec = load_train(ROOT / "config" / "trains" / "planetary.yaml").as_dict()
    for side in ("sun", "ring"):
        spec["planetary"][0]["meshes"][side]["km_harmonics"] = [{"order": 1, "amplitude": 0.15, "phase_rad": 0.4}]
    t = train_from_mapping(spec, source="planetary with smooth waves")
    lags = {m.km_lag for m in t.meshes if m.smooth}
    assert len(lags) > 1   # the planets are phased
    res = simulate(t)
    assert res.status == "ok" and res.period is not None
    err = reference_train.crosscheck(t.as_dict(expanded=True), res, periods=1)
    assert np.all(err < 1e-8), err   # measured 3.2e-9 at 561 samples per mesh period (its modes are fast)


def test_a_turbulent_input_with_a_smooth_wave_is_refused():
    tab = kernel.build_tables(smooth_pair(), 128)
    with pytest.raises(InputError, match="km_harmonics"):
        kernel.torque_ramp(tab, np.zeros((tab.nx, 1)), [0.0])


def test_fourier_partial_sums_of_the_rectangular_wave_converge_to_its_exact_response():
    """The rectangular wave (km_var, ε) is propagated exactly, without Magnus; its Fourier series
    k/k_m = 1 + Σ (2v sin(nπd)/(nπ)) cos(n(ωt − πd)), d = ε − 1, as km_harmonics converges to it:
    measured 6e-4 of the DTE range with one term, 8e-5 with two, 5e-8 with sixteen."""
    v, eps = 0.3, 1.6
    d = eps - 1.0
    exact = simulate(as_train(GearPair().replace(km_var=v, contact_ratio=eps))).meshes[0]
    span = exact.dte_max_m - exact.dte_min_m
    errors = {}
    for count in (2, 16):
        terms = []
        for n in range(1, count + 1):
            a = 2.0 * v * math.sin(n * math.pi * d) / (n * math.pi)
            terms.append((n, abs(a), (math.pi * (1.0 if a > 0 else 0.0) - n * math.pi * d) % (2.0 * math.pi)))
        m = simulate(smooth_pair(tuple(terms))).meshes[0]
        assert m.regime == exact.regime
        errors[count] = max(abs(m.dte_min_m - exact.dte_min_m), abs(m.dte_max_m - exact.dte_max_m)) / span
    assert errors[2] < 3e-4 and errors[16] < 1e-6, errors
