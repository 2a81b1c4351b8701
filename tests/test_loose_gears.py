"""Loose gears (issue 35): a body with no shaft of its own and contact-only mesh damping flies freely
while its meshes are open, undamped: a defective zero eigenvalue (its angle grows with its rate),
which the kernel propagates exactly (exp(A s) = I + A s on the flight's block; the particular
solution of a constant torque quadratic in s).

An idler between a pinion on a damper and a wheel on a spring, lightly loaded: it rattles on both
flanks of both meshes and flies between them. Checked against the independent reference integrator
(extremes to 1e-6 of the range, impacts exact), against a finite-difference monodromy, and the
Lyapunov sum against the trace.
"""
from __future__ import annotations

import numpy as np
import pytest

from gearstudy import simulate
from gearstudy.dynamics import kernel
from gearstudy.gearbox import model
from gearstudy.gearbox.train_file import train_from_mapping
from gearstudy.reference import train as reference_train


def idler_train(torque_N_m: float = 0.5) -> dict:
    return {"bodies": {"pinion": {"inertia": 0.02}, "idler": {"inertia": 0.005}, "wheel": {"inertia": 0.3}},
            "shafts": [{"between": ["pinion", "ground"], "k": 0.0, "c": 1.0},
                       {"between": ["wheel", "ground"], "k": 2.0e5, "c": 20.0}],
            "meshes": [{"name": "in", "driver": "pinion", "driven": "idler", "z_driver": 20, "z_driven": 30,
                        "rb_driver": 0.03, "rb_driven": 0.045, "km": 2.0e8, "cm": 300.0, "backlash_m": 5e-5,
                        "em": 0.0, "er": 2e-5, "phi": 0.0},
                       {"name": "out", "driver": "idler", "driven": "wheel", "z_driver": 30, "z_driven": 60,
                        "rb_driver": 0.045, "rb_driven": 0.09, "km": 3.0e8, "cm": 400.0, "backlash_m": 5e-5,
                        "em": 0.0, "er": 2e-5, "phi": 1.0}],
            "torques": {"pinion": torque_N_m}, "speed": {"body": "pinion", "rpm": 600.0}, "mesh_damping": "contact"}


@pytest.fixture(scope="module")
def rattling():
    train = train_from_mapping(idler_train(), source="loose idler")
    res = simulate(train)
    return train, res


def test_the_idler_flies_between_its_meshes(rattling):
    """Both meshes open at once is an undamped flight of the idler: its system has the flight block."""
    train, res = rattling
    assert res.status == "ok" and res.period
    assert [m.regime for m in res.meshes] == ["double-sided", "double-sided"]
    s = model.system_of(train)
    A = model.assemble(s, model.contact_code([model.FREE, model.FREE]), 0)[0]
    lam, V, Vinv, zero, n_modes, mode, weight = kernel.modal_forms(A)
    # the idler's angle and rate (and the pinion's angle on its damper: free too)
    assert (zero == 2).sum() >= 2 and (weight[:n_modes] < 0).sum() == (zero == 2).sum()
    assert np.allclose(V @ np.diag(lam) @ Vinv + _nilpotent(A, V, Vinv, zero), A, atol=1e-9 * np.abs(A).max())
    states = res.contact_states(s)
    assert ((states == "none").all(axis=1)).any()  # the window has instants with both meshes open


def _nilpotent(A, V, Vinv, zero):
    """The flight block's part of A (V diag(λ) V⁻¹ leaves it out: λ = 0 there, A_N ≠ 0)."""
    N = zero == 2
    P = (V[:, N] @ Vinv[N]).real
    return A @ P


def test_the_rattling_idler_is_the_reference(rattling):
    train, res = rattling
    T0 = train.fundamental_period_s
    y0 = np.concatenate([res.angles_rad[0], res.rates_rad_s[0]])
    ref = reference_train.run(train.as_dict(), y0=y0, t0=float(res.t_s[0]), transient_periods=0,
                              window_periods=res.period)
    assert ref.T0 == pytest.approx(T0, rel=1e-14)
    for j, m in enumerate(res.meshes):
        span = m.dte_max_m - m.dte_min_m
        assert ref.regimes[j] == m.regime
        assert ref.impacts_drive[j] == m.impacts_per_period["drive"] and ref.impacts_back[j] == m.impacts_per_period["back"]
        assert max(abs(ref.dte_min[j] - m.dte_min_m), abs(ref.dte_max[j] - m.dte_max_m)) < 1e-6 * span
    assert max(reference_train.crosscheck(train.as_dict(expanded=True), res, periods=2)) < 1e-6


def test_floquet_multipliers_against_a_finite_difference_monodromy(rattling):
    train, res = rattling
    s = model.system_of(train)
    tab = kernel.build_tables(s, res.samples_per_section)
    x_star = res.poincare[0].copy()
    k = res.period
    exact = kernel.monodromy(tab, x_star.copy(), 0, tab.code_at(x_star, 0), k).jacobian
    scale = model.state_scale_m(s)
    fd = np.empty_like(exact)
    for i in range(len(x_star)):
        h = 1e-7 * max(abs(res.meshes[0].dte_max_m), 1e-6) / scale[i]
        plus, minus = x_star.copy(), x_star.copy()
        plus[i] += h
        minus[i] -= h
        kernel.propagate(tab, plus, 0, tab.code_at(plus, 0), k)
        kernel.propagate(tab, minus, 0, tab.code_at(minus, 0), k)
        fd[:, i] = (plus - minus) / (2 * h)
    mu_fd = np.sort(np.abs(np.linalg.eigvals(fd)))[::-1]
    mu = np.sort(np.abs(res.floquet_multipliers))[::-1]
    assert np.allclose(mu[:3], mu_fd[:3], rtol=1e-4, atol=1e-6)


def test_the_lyapunov_sum_is_the_mean_trace(rattling):
    """Σλ = time average of tr A over the orbit: with contact-only damping the trace changes with the
    contact states (least damped in the idler's flight), averaged here over the window's samples."""
    train, res = rattling
    s = model.system_of(train)
    states = res.contact_states(s)
    codes = [model.contact_code([{"back": model.BACK, "none": model.FREE, "drive": model.DRIVE}[v] for v in row])
             for row in states]
    traces = {c: float(np.trace(model.assemble(s, c, 0)[0])) for c in set(codes)}
    mean_trace = float(np.mean([traces[c] for c in codes]))
    # the sampled contact fractions are good to about one sample per switch (12 switches a period, 185 samples)
    assert float(np.sum(res.lyapunov_spectrum_per_s)) == pytest.approx(mean_trace, rel=1e-2)
