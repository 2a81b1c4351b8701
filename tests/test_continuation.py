"""Periodic-orbit continuation against brute force, closed forms and finite differences.

The classic free-shaft gear pair (ζ = 0.05, F = 0.1, ε = 0.1) has a softening primary
resonance: the no-impact branch loses contact (grazing), folds, and coexists with the
impacting branch; further up a period doubling.  Every number the tests compare with is
computed here independently of the continuation: brute-force simulation, the linear
closed form, a finite-difference monodromy.
"""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from gearstudy.analysis import continuation as C
from gearstudy.analysis.bifurcation import sweep
from gearstudy.analysis.continuation import CONTINUATION_PARAMS, check_param, continue_study
from gearstudy.dynamics import kernel
from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox import model
from gearstudy.gearbox.nondim import from_dimensionless
from gearstudy.gearbox.params import GearPair

BASE = from_dimensionless(0.05, 0.1, 0.1, 1.0)


def rpm(omega_ratio):
    return from_dimensionless(0.05, 0.1, 0.1, omega_ratio).speed_rpm


LO, HI = rpm(0.5), rpm(1.3)


@pytest.fixture(scope="module")
def structure():
    seeds = C.seeds_from_simulation(BASE, "speed_rpm", np.linspace(LO, HI, 8))
    return C.find_branches(BASE, "speed_rpm", LO, HI, seeds)


def _events(structure, kind):
    return [e for e in structure[1] if e.type == kind]


def test_branch_structure_of_the_softening_pair(structure):
    branches, events = structure
    kinds = [e.type for e in events]
    assert kinds.count("fold") == 2  # the jump up and the jump down
    assert "period-doubling" in kinds and "grazing" in kinds
    assert any(br.period == 2 for br in branches)
    # coexisting stable orbits at one speed: the hysteresis loop
    folds = sorted(e.param for e in _events(structure, "fold"))
    mid = 0.5 * (folds[0] + folds[1])
    stable_at_mid = [p for br in branches if br.period == 1 for p in _nearest(br, mid) if p.stable]
    assert len(stable_at_mid) >= 2


def _nearest(branch, value):
    """The points of `branch` at which it passes `value` (one per crossing)."""
    out = []
    for a, b in zip(branch.points[:-1], branch.points[1:]):
        if (a.param - value) * (b.param - value) <= 0:
            out.append(a if abs(a.param - value) < abs(b.param - value) else b)
    return out


def test_stable_points_agree_with_brute_force(structure):
    branches, _ = structure
    checked = 0
    for br in branches:
        for pt in br.points[:: max(1, len(br.points) // 10)]:
            if not pt.stable or not (LO <= pt.param <= HI):
                continue
            pair = BASE.replace(speed_rpm=pt.param)
            res = simulate(pair, x0=pt.x)  # started on the orbit: the same attractor
            span = pt.dte_max_m - pt.dte_min_m
            assert res.period is not None and br.period % res.period == 0
            assert abs(res.dte_min_m - pt.dte_min_m) < 1e-6 * span
            assert abs(res.dte_max_m - pt.dte_max_m) < 1e-6 * span
            assert res.regime == pt.regime
            checked += 1
    assert checked >= 6


def test_unstable_points_are_left_by_a_trajectory(structure):
    branches, _ = structure
    unstable = [p for br in branches if br.period == 1 for p in br.points if not p.stable and LO <= p.param <= HI]
    assert unstable
    pt = unstable[len(unstable) // 2]
    assert np.max(np.abs(pt.multipliers)) > 1.0
    pair = BASE.replace(speed_rpm=pt.param)
    tab = kernel.build_tables(pair, kernel.samples_per_T0_for(pair, 32))
    scale = model.state_scale_m(pair)
    x = pt.x + 1e-9 * pair.backlash_m / scale  # a tiny push off the orbit
    region = tab.code_at(x, 0)
    flow = kernel.propagate(tab, x, 0, region, 60)
    distance = np.max(np.abs((flow.poincare - pt.x) * scale), axis=1)
    assert distance[-1] > 1e3 * distance[0]


def test_folds_are_the_jumps_of_fine_brute_force_sweeps(structure):
    folds = sorted(e.param for e in _events(structure, "fold"))
    # each sweep starts where only one branch exists, and is 0.05 rpm fine around the fold
    outside = {"down": folds[1] + 5.0, "up": folds[0] - 5.0}
    for fold, direction in zip(folds, ("down", "up")):
        values = np.union1d(np.linspace(fold - 1.0, fold + 1.0, 41), np.linspace(fold, outside[direction], 12))
        df = sweep(BASE, "speed_rpm", values, direction)
        amp = df["dte_max_m"].to_numpy() - df["dte_min_m"].to_numpy()
        v = df["value"].to_numpy()
        jump = int(np.argmax(np.abs(np.diff(amp))))
        assert min(v[jump], v[jump + 1]) <= fold <= max(v[jump], v[jump + 1]), (fold, v[jump], v[jump + 1])


def test_grazing_of_the_linear_branch_is_the_closed_form(structure):
    """No impact: m_e δ̈ + c_m δ̇ + k_m (δ − b) = F_m + m_e e_r ω² sin ωt; contact is lost when
    the amplitude reaches the static mesh deflection F_m/k_m."""
    me = model.effective_mass_kg(BASE)
    Fm = me * (BASE.rb1 * BASE.T1 / BASE.I1 + BASE.rb2 * BASE.T2 / BASE.I2)

    def excess(speed):
        w = BASE.replace(speed_rpm=speed).omega_rad_s
        amp = me * BASE.er * w**2 / math.hypot(BASE.km - me * w**2, BASE.cm * w)
        return amp - Fm / BASE.km

    grazes = [e for e in _events(structure, "grazing") if e.point.regime in ("no-impact", "single-sided")
              and abs(e.point.dte_min_m - BASE.backlash_m) < 1e-8 * (e.point.dte_max_m - e.point.dte_min_m)]
    assert grazes
    first = min(grazes, key=lambda e: e.param)
    exact = brentq(excess, LO, first.param + 5.0)
    assert first.param == pytest.approx(exact, abs=max(first.tolerance, 1e-6 * exact))


def test_period_doubling_has_a_multiplier_minus_one_by_finite_differences(structure):
    ev = _events(structure, "period-doubling")[0]
    pair = BASE.replace(speed_rpm=ev.param)
    tab = kernel.build_tables(pair, kernel.samples_per_T0_for(pair, 32))
    x0 = ev.point.x

    def strobe(x):
        x = x.copy()
        region = tab.code_at(x, 0)
        kernel.propagate(tab, x, 0, region, 1)
        return x

    step = 1e-7 * np.abs(x0).clip(1e-6)
    J = np.column_stack([(strobe(x0 + d) - strobe(x0 - d)) / (2 * d[i]) for i, d in enumerate(np.diag(step))])
    mu = np.linalg.eigvals(J)
    assert np.min(np.abs(mu + 1.0)) < 1e-4


def test_period_doubled_branch_is_born_at_the_doubling(structure):
    branches, events = structure
    ev = _events(structure, "period-doubling")[0]
    doubled = [br for br in branches if br.period == 2]
    assert doubled
    # the period-2 branch reaches back to the doubling point
    closest = min(abs(p.param - ev.param) for br in doubled for p in br.points)
    assert closest < 0.01 * (HI - LO)


def test_neimark_sacker_of_the_lightly_damped_paper_pair():
    """With all damping scaled down, the paper pair's period-1 orbit (650 rpm, b = 41.5 µm) loses
    stability through a complex pair: located where the reference's own Floquet multipliers cross
    the unit circle, with a torus (quasi-periodic response) just beyond."""
    from gearstudy.gearbox.apply import apply_param
    from gearstudy.gearbox.params import GearPair
    from gearstudy.reference import pair as reference

    base = GearPair(speed_rpm=650.2607252339848, backlash_m=4.1489744850676745e-05, er=4.282357143957393e-05,
                    km=8436806.033373363)
    branches, events = C.continue_study(base, "damping_scale", 0.04, 0.2, seed_points=5, max_period=1)
    ns = [e for e in events if e.type == "neimark-sacker"]
    assert len(ns) == 1
    ev = ns[0]
    pair_ns = apply_param(base, "damping_scale", ev.param)
    p = {k: v for k, v in pair_ns.as_dict().items() if k != "mesh_damping"}
    assert np.max(np.abs(reference.reference_floquet(p, ev.point.x, 0.0, 1).multipliers)) == pytest.approx(1.0, abs=1e-6)
    crossing = ev.multipliers[np.argmin(np.abs(np.abs(ev.multipliers) - 1.0))]
    assert abs(crossing.imag) > 0.1  # a complex pair, not ±1
    above = simulate(apply_param(base, "damping_scale", ev.param * 1.05))
    below = simulate(apply_param(base, "damping_scale", ev.param * 0.8))
    assert above.motion == "period-1" and below.motion == "quasi-periodic"


def test_merge_branches_drops_a_retraced_branch_and_repeated_events():
    from gearstudy.analysis.continuation import Bifurcation, Branch, MeshPoint, Point, merge_branches

    def pt(p, hi, lo):
        mesh = MeshPoint("mesh", dte_min_m=lo, dte_max_m=hi, regime="no-impact", impacts={"drive": 0.0, "back": 0.0})
        return Point(param=p, x=np.zeros(4), stable=True, multipliers=np.array([0.5]), meshes=(mesh,))

    v = np.linspace(100, 150, 40)
    curve = lambda p: 5e-5 + 4e-5 * np.exp(-((p - 125) / 6) ** 2)  # noqa: E731
    a = Branch(0, 1, [pt(p, curve(p), 2e-5) for p in v])
    b = Branch(1, 1, [pt(p, curve(p), 2e-5) for p in np.linspace(98, 148, 23)])   # the same orbit, other seed
    c = Branch(2, 1, [pt(p, curve(p) + 3e-5, 1e-5) for p in v])                     # a distinct orbit
    ev = lambda br, p: Bifurcation("grazing", p, br, 1e-6, np.array([0.5]), pt(p, 6e-5, 2e-5))  # noqa: E731
    kept, events = merge_branches([a, b, c], [ev(0, 120.0), ev(0, 120.0), ev(1, 120.0), ev(2, 130.0)])
    assert [br.id for br in kept] == [0, 2]
    assert [(e.branch, e.param) for e in events] == [(0, 120.0), (2, 130.0)]


def test_continue_study_passes_the_solver_samples_per_period_on(monkeypatch):
    """Issue 22: `solver.samples_per_period` reached the seeds but not the continuation itself."""
    seen = {}

    def fake_find_branches(*args, **kwargs):
        seen.update(kwargs)
        return [], []

    monkeypatch.setattr(C, "seeds_from_simulation", lambda *args, **kwargs: [])
    monkeypatch.setattr(C, "find_branches", fake_find_branches)
    C.continue_study(BASE, "speed_rpm", LO, HI, seed_points=2, samples_per_period=64)
    assert seen["samples_per_period"] == 64


@pytest.mark.parametrize("param", CONTINUATION_PARAMS)
def test_every_continuation_parameter_of_the_pair_can_be_set(param):
    """check_param admits these names; apply_param must set each (it refused all but four before)."""
    from gearstudy.gearbox.apply import apply_param

    pair = GearPair()
    value = 1.1 * (getattr(pair, param) if param != "damping_scale" else 1.0) or 0.1
    check_param(pair, param)
    changed = apply_param(pair, param, value)
    assert changed != pair


def test_the_pair_continued_in_its_transmission_error():
    branches, _ = continue_study(GearPair(backlash_m=2e-5), "er", 2.5e-5, 3.5e-5, seed_points=2, max_period=1)
    values = [p.param for b in branches for p in b.points]
    assert branches and min(values) <= 2.6e-5 and max(values) >= 3.4e-5
