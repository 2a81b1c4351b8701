"""The exact propagator and the steady-state logic against an integrator that shares no code."""
import dataclasses
import time

import numpy as np
import pytest

from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox.params import GearPair
from gearstudy.reference.pair import crosscheck, reference_run

# one case per regime; low speeds keep the reference integration short
REGIME_CASES = {
    "no-impact": dict(backlash_m=0.0, speed_rpm=240),
    "single-sided": dict(backlash_m=2e-5),
    "double-sided": dict(backlash_m=2e-5, speed_rpm=125),
    "no-contact": dict(backlash_m=8.8e-5),
    "double-sided, period-2": dict(backlash_m=6e-5, speed_rpm=240, er=6e-5),
    "single-sided, contact-only damping": dict(backlash_m=3.2e-5, speed_rpm=480, mesh_damping="contact"),
}


@pytest.fixture(scope="module")
def results():
    return {name: (GearPair(**kw), simulate(GearPair(**kw))) for name, kw in REGIME_CASES.items()}


@pytest.mark.parametrize("name", REGIME_CASES)
def test_window_matches_dop853_to_1e8(results, name):
    """Same start state, 20 mesh periods: the exact propagator vs event-located DOP853 (rtol 1e-12)."""
    pair, res = results[name]
    assert crosscheck(pair, res, periods=20) < 1e-8


@pytest.mark.parametrize("name", REGIME_CASES)
def test_steady_state_vs_independent_integration(results, name):
    """From the same rest state, the reference integrates the same transient on its own: regime
    equal, DTE extremes within 0.1 % of the DTE range."""
    pair, res = results[name]
    ref = reference_run({k: v for k, v in pair.as_dict().items() if k != "mesh_damping"},
                        res.transient_s, 2 * (res.period or 1) * 8, mesh_damping=pair.mesh_damping)
    assert ref.regime == res.regime == name.split(",")[0]
    span = res.dte_max_m - res.dte_min_m
    assert abs(ref.dte_min_m - res.dte_min_m) < 1e-3 * span
    assert abs(ref.dte_max_m - res.dte_max_m) < 1e-3 * span
    assert ref.impacts_per_period == pytest.approx(res.impacts_per_period, abs=1e-12)


def test_step_size_changes_nothing_but_rounding():
    """No truncation error: 32 and 64 samples per period give the same δ at common instants."""
    pair = GearPair(backlash_m=2e-5)
    coarse, fine = simulate(pair, samples_per_period=32), simulate(pair, samples_per_period=64)
    assert coarse.transient_s == pytest.approx(fine.transient_s, rel=1e-9)
    span = coarse.dte_max_m - coarse.dte_min_m
    assert np.max(np.abs(fine.dte_m[::2][:len(coarse.dte_m)] - coarse.dte_m)) < 1e-10 * span
    assert fine.dte_min_m == pytest.approx(coarse.dte_min_m, abs=1e-10 * span)


def test_samples_are_aligned_to_the_mesh_period(results):
    pair, res = results["single-sided"]
    periods = res.t_s[:: res.samples_per_period] * pair.mesh_hz
    assert np.allclose(periods, np.round(periods), atol=1e-9)
    assert len(res.t_s) % res.samples_per_period == 0


def test_forced_divergence_is_reported_failed(monkeypatch):
    # negative shaft damping is refused by validation; force it past the check to make the
    # linear part unstable, as a numerical blow-up would
    import dataclasses

    from gearstudy.gearbox import train as train_module

    good = train_module.pair_train(GearPair(backlash_m=2e-5))
    monkeypatch.setattr(train_module, "_validate", lambda t: None)
    bad = dataclasses.replace(good, shafts=(good.shafts[0], dataclasses.replace(good.shafts[1], c=-4000.0)))
    res = simulate(bad)
    assert res.status == "failed" and res.regime == "unclassified"
    assert "non-finite or diverging" in res.message
    assert np.isnan(res.dte_max_m)


def test_too_short_a_transient_is_not_converged_not_classified():
    res = simulate(GearPair(backlash_m=2e-5), max_transient_s=0.05, shooting=False, lyapunov=False)
    assert res.status == "not converged" and res.regime == "unclassified" and res.method == ""
    assert "did not repeat" in res.message


def test_a_response_still_converging_after_the_averaging_is_settled_again():
    """Too short a transient, but the Lyapunov averaging finds λ1 < 0: the response is converging to
    a stable attractor, so it is settled again from the averaging's end (the time counted as transient)."""
    short = simulate(GearPair(backlash_m=2e-5), max_transient_s=0.05, shooting=False)
    full = simulate(GearPair(backlash_m=2e-5))
    assert short.status == "ok" and short.motion == full.motion == "period-1"
    span = full.dte_max_m - full.dte_min_m
    assert abs(short.dte_max_m - full.dte_max_m) < 1e-6 * span and short.transient_s > 0.05
    assert short.t_s[0] >= short.transient_s - 1e-9


def test_shooting_needs_no_long_transient():
    """The brute-force transient needs ~1.7 s here; shooting finds the same orbit in 0.05 s."""
    brute = simulate(GearPair(backlash_m=2e-5), shooting=False)
    shot = simulate(GearPair(backlash_m=2e-5), max_transient_s=0.05)
    assert brute.method == "integration" and shot.method == "shooting"
    span = brute.dte_max_m - brute.dte_min_m
    assert abs(shot.dte_min_m - brute.dte_min_m) < 1e-7 * span
    assert abs(shot.dte_max_m - brute.dte_max_m) < 1e-7 * span
    assert shot.transient_s == pytest.approx(brute.transient_s, rel=0.15)  # predicted vs integrated


def test_solver_options_are_validated():
    with pytest.raises(ValueError, match="rtol = -1 is out of range"):
        simulate(GearPair(), rtol=-1)
    with pytest.raises(ValueError, match="x0 must be 4 finite numbers"):
        simulate(GearPair(), x0=[0.0, np.nan, 0.0, 0.0])


def test_trajectory_from_rest_approaches_the_shot_orbit_at_the_floquet_rate():
    """Integrated from rest, the response reaches the orbit Newton found: its distance shrinks at the
    largest Floquet exponent and is at the settling tolerance at the predicted transient_s."""
    from gearstudy.dynamics.solver import approach_history

    pair = GearPair(backlash_m=2e-5)
    res = simulate(pair)
    t, distance = approach_history(pair, res)
    half = len(t) // 2
    slope = np.polyfit(t[half:], np.log(distance[half:]), 1)[0]
    assert slope == pytest.approx(res.lle_per_s, rel=0.02)
    tol = 1e-8 * max(pair.er, pair.backlash_m)
    assert 0.3 * tol < distance[-1] < 3 * tol
