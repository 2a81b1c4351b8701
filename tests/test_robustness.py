"""Shooting over the physical parameter box, against the independent reference integrator.

A seeded sample of the box of issue 11 (damping 0.05–2× on ct1, ct2, cm; 60–3000 rpm;
b = 0–120 µm; e_r = 10–80 µm; k_m = 3–9·10⁶ N/m).  Every case must be classified; each
periodic orbit is re-integrated by `gearstudy.reference.pair` (DOP853, event-located) from the
orbit's own state: it must close after k periods and give the same regime, impacts and
DTE extremes, and its reference Floquet multipliers must say it is stable.
"""
import numpy as np
import pytest

from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox.params import sample_physical_box
from gearstudy.reference import pair as reference

PAIRS = sample_physical_box(48, seed=11)


def _ref_params(pair):
    return {k: v for k, v in pair.as_dict().items() if k != "mesh_damping"}


@pytest.fixture(scope="module")
def results():
    return [simulate(pair) for pair in PAIRS]


def test_every_case_is_classified(results):
    statuses = [r.status for r in results]
    assert statuses.count("failed") == 0
    assert statuses.count("not converged") == 0, [r.message for r in results if r.status != "ok"]
    assert sum(r.method == "shooting" for r in results) >= 0.9 * len(results)


@pytest.mark.parametrize("i", range(len(PAIRS)))
def test_orbit_against_the_reference(results, i):
    pair, res = PAIRS[i], results[i]
    if res.period is None:
        _check_non_periodic(pair, res)
        return
    k = res.period
    x_star = np.array([res.theta1_rad[0], res.theta2_rad[0], res.dtheta1_rad_s[0], res.dtheta2_rad_s[0]])
    ref = reference.reference_run(_ref_params(pair), 0.0, 2 * k, x0=x_star)
    span = res.dte_max_m - res.dte_min_m
    closure = np.max(np.abs(ref.poincare[-1] - ref.poincare[0]) / np.max(np.abs(ref.poincare), axis=0))
    assert closure < 1e-6
    assert ref.regime == res.regime
    assert ref.impacts_per_period == pytest.approx(res.impacts_per_period, abs=1e-9)
    assert abs(ref.dte_min_m - res.dte_min_m) < 1e-7 * span
    assert abs(ref.dte_max_m - res.dte_max_m) < 1e-7 * span
    floq = reference.reference_floquet(_ref_params(pair), x_star, 0.0, k)
    assert np.max(np.abs(floq.multipliers)) < 1.0
    assert res.lle_per_s == pytest.approx(floq.lle_per_s, rel=1e-6)


def _check_non_periodic(pair, res):
    """A response classified quasi-periodic (or chaotic): the reference, started from the end
    of the window, finds no period ≤ 16 and a largest exponent with the same verdict."""
    assert res.motion in ("quasi-periodic", "chaotic")
    p = _ref_params(pair)
    ref = reference.reference_run(p, 0.0, 64, x0=res.final_state)
    assert reference.reference_period(ref.poincare, tol=1e-6, scale=ref.state_scale) is None
    ref = reference.reference_lle(p, res.final_state, 0.0, 400)
    # over 400 periods the two slow tangent directions have not separated (their rates differ
    # by < 1/s), but their joint area growth λ1 + λ2 has.  On a torus the area oscillates, so
    # the plain average carries an O(1/t) bias; a smooth-weighted average of the reference's
    # own per-period logs does not (Das & Yorke 2018)
    u = (np.arange(len(ref.log_r_per_period)) + 0.5) / len(ref.log_r_per_period)
    w = np.exp(-1.0 / (u * (1.0 - u)))
    area_rate = w @ ref.log_r_per_period[:, :2].sum(axis=1) / w.sum() / pair.mesh_period_s
    assert area_rate == pytest.approx(res.lyapunov_spectrum_per_s[:2].sum(), rel=0.2, abs=0.1)
    if res.motion == "quasi-periodic":
        assert abs(res.lle_per_s) < 0.05 * abs(res.lyapunov_spectrum_per_s[1])
    else:
        assert res.lle_per_s > 0
