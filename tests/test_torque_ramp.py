"""Torque ramps through free flights, with knots closer than T0, on trains of any size (issue 21).

Oracles: the independent references (``gearstudy.reference.pair``'s eq. (6) with the ramp on its
right-hand side; ``gearstudy.reference.train.torque_run``: DOP853 with the torques linear between
knots), the same input split at its midpoints (the piecewise-polynomial particular solution is
exact, so splitting a piece changes nothing but rounding), and the plain propagation.

A free flight without restoring force (a free-shaft pair in its gap, an unloaded planet, a train
on dampers only) integrates the ramp: its particular solution is quadratic in time.  Measured: the
free-shaft pair within 2e-11 of its DTE range of the reference over 40 mesh periods of a ±30 %
ramp; a train on dampers only within 2e-7 (a free flight is neutral: rounding in the rates becomes
a drift of the angle, against a DTE range of a fraction of a µm); the planetary train with unloaded
planets within 1e-8 over its first two pieces (later, at 30 N·m on the sun, the planets rattle and
the response amplifies a 1e-13 perturbation of the start state a million times in 0.05 s).
"""
from __future__ import annotations

import numpy as np
import pytest
import yaml
from test_envelope_train import ROOT
from test_train_reference import free_train

from gearstudy.dynamics import kernel
from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox import model
from gearstudy.gearbox.nondim import from_dimensionless
from gearstudy.gearbox.train_file import train_from_mapping
from gearstudy.loads import turbulent
from gearstudy.reference import pair as R, train as reference_train


def _window_and_reference(train, knots, knot_steps):
    """The package's window and the train reference from its start state, at the same samples."""
    x0 = simulate(turbulent.with_torques(train, knots[0])).final_state
    w = turbulent.window(train, knots, None, x0, knot_steps=knot_steps)
    s = model.as_system(train)
    q, qd = model.body_states(s, x0[None])
    h = w["t_s"][1] - w["t_s"][0]
    r = reference_train.torque_run(train.as_dict(expanded=True), np.concatenate([q[0], qd[0]]),
                                   np.arange(len(knots)) * knot_steps * h,
                                   {b: knots[:, c] for c, (b, _) in enumerate(train.torques)}, w["t_s"][1:])
    return w, r


def _drift_slots(tab) -> int:
    n = len(tab._keys)
    return int((np.abs(tab.data.mat[:n, kernel.RAMP_Z]).max(axis=(1, 2)) > 0).sum())


def test_a_free_shaft_pair_ramped_through_its_free_flights_is_the_reference():
    """kt1 = kt2 = 0: in the gap δ has no restoring force, and a torque ramp accelerates it (x_p
    quadratic in time); ±30 % on both torques, knots every 8 mesh periods, double-sided."""
    pair = from_dimensionless(0.05, 0.1, 0.4, 1.5)
    rng = np.random.default_rng(3)
    t1 = pair.T1 * (1 + 0.3 * rng.normal(size=6))
    t2 = pair.T2 * (1 + 0.3 * rng.normal(size=6))
    kp = 8
    x0 = simulate(pair.replace(T1=float(t1[0]), T2=float(t2[0]))).final_state
    w = turbulent.window(pair, np.column_stack([t1, t2]), kp, x0)
    N = round(pair.mesh_period_s / (w["t_s"][1] - w["t_s"][0]))
    q = {k: v for k, v in pair.as_dict().items() if k != "mesh_damping"}
    phys = np.array([x0[0] / pair.rb1, 0.0, x0[1] / pair.rb1, 0.0])  # [y, ẏ] of the reduced state, θ2 = 0
    r = R.reference_torque_run(q, phys, np.arange(len(t1)) * kp * pair.mesh_period_s, t1, t2, samples_per_period=N,
                               mesh_damping=pair.mesh_damping)
    n = len(w["t_s"])
    scale = np.ptp(w["dte_m"])
    assert np.abs(r.dte_m[:n] - w["dte_m"][:, 0]).max() <= 1e-9 * scale
    assert abs(r.dte_min_m - w["dte_min_m"][0]) <= 1e-9 * scale and abs(r.dte_max_m - w["dte_max_m"][0]) <= 1e-9 * scale
    assert (r.impacts["back"], r.impacts["drive"]) == (w["onsets_back"][0], w["onsets_drive"][0])
    assert min(r.impacts.values()) > 0
    tab, ramp = turbulent._ramp_tables(pair, 32)
    x = x0.copy()
    res = kernel.ramp_run(tab, ramp, x, tab.code_at(x, 0), np.column_stack([t1, t2]), kp * tab.N, kp * tab.N * tab.h)
    assert res.status == kernel.OK and _drift_slots(tab) >= 1 and res.counts[0, 1] > 0   # free flights met
    assert np.allclose(x, w["final_state"], rtol=1e-12, atol=1e-12 * np.abs(x).max())


@pytest.mark.parametrize("per", [0.37, 1.5], ids=["knots-within-T0", "knots-1.5-T0"])
def test_a_train_on_dampers_only_with_knots_closer_than_T0_is_the_reference(per):
    """No spring to ground: a mesh in its gap leaves its two sides free (a zero mode); knots a
    whole number of steps apart (not of periods); torques ±20 %."""
    train = train_from_mapping(free_train())
    base = np.array([v for _, v in train.torques])
    knots = base[None, :] * (1 + 0.2 * np.random.default_rng(1).uniform(-1, 1, (3, 1)))
    tab, _ = turbulent._ramp_tables(train, 32)
    ks = int(tab.N * per)
    assert ks % tab.N
    w, r = _window_and_reference(train, knots, ks)
    scale = np.ptp(w["dte_m"], axis=0)
    assert (np.abs(r.dte_m - w["dte_m"][1:]).max(axis=0) <= 1e-6 * scale).all()
    assert list(r.drive) == list(w["onsets_drive"]) and list(r.back) == list(w["onsets_back"])
    assert w["onsets_drive"].sum() > 0


def test_splitting_every_piece_at_its_midpoint_changes_nothing():
    """The particular solution is exact: a knot at each midpoint (the same torque) restarts it there."""
    train = train_from_mapping(free_train())
    base = np.array([v for _, v in train.torques])
    knots = base[None, :] * (1 + 0.5 * np.random.default_rng(1).uniform(-1, 1, (4, 1)))
    x0 = simulate(turbulent.with_torques(train, knots[0])).final_state
    tab, _ = turbulent._ramp_tables(train, 32)
    ks = 2 * int(tab.N * 0.37 / 2)
    fine = np.empty((2 * len(knots) - 1, knots.shape[1]))
    fine[0::2], fine[1::2] = knots, 0.5 * (knots[:-1] + knots[1:])
    w1 = turbulent.window(train, knots, None, x0, knot_steps=ks)
    w2 = turbulent.window(train, fine, None, x0, knot_steps=ks // 2)
    scale = np.ptp(w1["dte_m"], axis=0)
    assert (np.abs(w1["dte_m"] - w2["dte_m"]).max(axis=0) <= 1e-11 * scale).all()
    r1 = turbulent.run(train, knots, None, x0, knot_steps=ks)
    r2 = turbulent.run(train, fine, None, x0, knot_steps=ks // 2)
    for m1, m2 in zip(r1["meshes"], r2["meshes"]):
        assert m1["fraction"] == m2["fraction"] and m1["impacts_drive"] == m2["impacts_drive"]


def _rattling_planetary():
    d = yaml.safe_load((ROOT / "config" / "trains" / "planetary.yaml").read_text())
    for side in ("sun", "ring"):
        d["planetary"][0]["meshes"][side]["er"] = 2.0e-5
    d["torques"] = {"sun": 150.0}
    return train_from_mapping(d)


def test_systems_built_as_the_run_meets_them_equal_all_built_up_front():
    """The planetary train's 7 meshes have 2187 contact regions; a run builds the few it meets (its
    free planets among them) and gives what the tables with all of them give, bit for bit."""
    train = _rattling_planetary()
    knots = 150.0 * (1 + 0.8 * np.random.default_rng(1).uniform(-1, 1, (4, 1)))
    x0 = simulate(turbulent.with_torques(train, knots[0])).final_state
    out = []
    for up_front in (False, True):
        tab, ramp = turbulent._ramp_tables(train, 32)
        if up_front:
            for code in range(3 ** tab.M):
                tab.ensure(code)
        x = x0.copy()
        ks = int(tab.N * 0.37)
        res = kernel.ramp_run(tab, ramp, x, tab.code_at(x, 0), knots, ks, ks * tab.h)
        out.append((res, x, len(tab._keys), _drift_slots(tab)))
    (lazy, x_lazy, n_lazy, drifting), (full, x_full, n_full, _) = out
    assert lazy.status == full.status == kernel.OK
    assert n_lazy < n_full == 3 ** 7 and drifting > 0
    assert np.array_equal(x_lazy, x_full) and np.array_equal(lazy.counts, full.counts)
    assert np.array_equal(lazy.dte_min_m, full.dte_min_m) and np.array_equal(lazy.dte_max_m, full.dte_max_m)
    assert np.array_equal(lazy.onsets_drive, full.onsets_drive) and np.array_equal(lazy.back_periods, full.back_periods)


def test_free_planets_under_a_ramp_are_the_reference():
    """Planets that lose both meshes spin free on their pins; the sun torque ±80 % between knots
    0.37 T0 apart: the first two pieces."""
    train = _rattling_planetary()
    knots = 150.0 * (1 + 0.8 * np.random.default_rng(1).uniform(-1, 1, (3, 1)))
    tab, _ = turbulent._ramp_tables(train, 32)
    w, r = _window_and_reference(train, knots, int(tab.N * 0.37))
    scale = np.ptp(w["dte_m"], axis=0)
    assert (np.abs(r.dte_m - w["dte_m"][1:]).max(axis=0) <= 1e-7 * scale).all()
    assert (np.abs(r.dte_min_m - w["dte_min_m"]) <= 1e-7 * scale).all()
    assert (np.abs(r.dte_max_m - w["dte_max_m"]) <= 1e-7 * scale).all()
    assert list(r.drive) == list(w["onsets_drive"]) and w["onsets_drive"][1:].min() > 0


def test_mesh_periods_are_each_meshs_own():
    """The double-sided bookkeeping counts each mesh's own mesh periods (of T0/P_j), begun in the run."""
    train = train_from_mapping(free_train())
    knots = np.array([[v for _, v in train.torques]] * 3)
    x0 = simulate(train).final_state
    tab, ramp = turbulent._ramp_tables(train, 32)
    ks = int(tab.N * 0.37)
    res = kernel.ramp_run(tab, ramp, x0.copy(), tab.code_at(x0, 0), knots, ks, ks * tab.h)
    steps = np.arange(res.steps)
    for j, P in enumerate(tab.data.mesh_i[:tab.M, kernel.PERIODS]):
        assert res.periods[j] == len(np.unique(steps * P // tab.N))
        assert res.knot_periods[:, j].sum() == res.periods[j]


def test_a_torque_ramp_over_a_loose_idler_is_the_reference():
    """A loose idler (contact-only damping) flies undamped whenever both its meshes are open; a torque
    ramp over such a flight was refused. Its slow block carries the ramp's forcing in its series:
    the window against the train reference, ±60 % on the pinion's torque, knots a period apart."""
    from test_loose_gears import idler_train

    train = train_from_mapping(idler_train())
    knots = 0.5 * (1 + 0.6 * np.random.default_rng(4).uniform(-1, 1, (4, 1)))
    tab, ramp = turbulent._ramp_tables(train, 32)
    w, r = _window_and_reference(train, knots, tab.N)
    scale = np.ptp(w["dte_m"], axis=0)
    assert (np.abs(r.dte_m - w["dte_m"][1:]).max(axis=0) <= 1e-6 * scale).all()
    assert list(r.drive) == list(w["onsets_drive"]) and list(r.back) == list(w["onsets_back"])
    assert w["onsets_back"].sum() > 0 and w["onsets_drive"].sum() > 0   # it rattles on both flanks
    x = simulate(turbulent.with_torques(train, knots[0])).final_state
    res = kernel.ramp_run(tab, ramp, x, tab.code_at(x, 0), knots, tab.N, tab.N * tab.h)
    flights = [slot for slot in tab._keys.values() if (tab.data.vec[slot, kernel.VEC_WEIGHT] < 0).any()]
    assert res.status == kernel.OK and flights  # the flight (both meshes open) was met under the ramp
