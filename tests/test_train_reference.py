"""Gear trains against the independent reference integrator (gearstudy.reference.train).

For every case gearstudy finds the steady state (shooting), then the reference (region-wise,
event-located DOP853 at rtol 1e-12, sharing no code with the kernel) integrates from the
first state of gearstudy's steady window over whole orbit periods (whole fundamental periods
T0).  Per mesh: the regime is the same, the contact onsets per mesh period on each flank are
exactly equal, and the DTE extremes agree within 1e-6 of that mesh's DTE range; the reference's
orbit closes (δ after the orbit period back where it started).

Each case also asserts what its id says (a back-flank-only mesh really never reaches the drive
flank, a double-sided mesh really goes below −b, a free train really has no grounded spring …),
and that no extreme grazes a flank (every extreme at least 1 % of the DTE range away from ±b), so
the impact counts compared are not decided by rounding.

Small tooth numbers (20/40, 20/60: T0 = 2 stage-1 mesh periods) keep the reference at fractions of
a second per case; the shipped two-stage train (T0 = 98 stage-1 periods) takes about two seconds.
The full set is marked ``slow`` in tests/conftest.py; ``test_train_matches_reference_fast`` runs
three of the cases in the inner loop.
"""
from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest

from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox import model
from gearstudy.gearbox.params import GearPair
from gearstudy.gearbox.train_file import load_train, train_from_mapping
from gearstudy.reference import train as reference_train

ROOT = Path(__file__).resolve().parents[1]
TWO_STAGE = ROOT / "config" / "trains" / "two_stage.yaml"
EXTREME_RTOL = 1e-6   # DTE extremes: within this fraction of the mesh's DTE range
CLOSE_RTOL = 1e-6     # the reference's orbit closes to this fraction of the DTE range
GRAZE_MARGIN = 0.01   # no extreme within this fraction of the DTE range of ±b


# ---------------------------------------------------------------- the trains

def _two_stage(gear2_torque=-1000.0, stage1=None, stage2=None, **top):
    """A small two-stage train: 20/40 then 20/60 (harmonics 2 and 1 in T0), every body grounded."""
    d = {
        "bodies": {"pinion1": {"inertia": 0.207}, "inter": {"inertia": 45.0}, "gear2": {"inertia": 20.0}},
        "shafts": [{"between": ["pinion1", "ground"], "k": 0.254e6, "c": 500.0},
                   {"between": ["inter", "ground"], "k": 4.027e6, "c": 500.0},
                   {"between": ["gear2", "ground"], "k": 6.0e6, "c": 800.0}],
        "meshes": [dict(name="stage1", driver="pinion1", driven="inter", z_driver=20, z_driven=40, rb_driver=0.1,
                        rb_driven=0.2, km=6.0e6, cm=800.0, backlash_m=2e-5, em=2e-5, er=3e-5, phi=0.0),
                   dict(name="stage2", driver="inter", driven="gear2", z_driver=20, z_driven=60, rb_driver=0.1,
                        rb_driven=0.3, km=1.2e7, cm=1500.0, backlash_m=4e-5, em=3e-5, er=4e-5, phi=0.0)],
        "torques": {"pinion1": 100.0, "gear2": gear2_torque},
        "speed": {"body": "pinion1", "rpm": 1500.0},
        "mesh_damping": "always",
    }
    d["meshes"][0].update(stage1 or {})
    d["meshes"][1].update(stage2 or {})
    d.update(top)
    return d


def both_single_sided():
    return _two_stage()


def shipped_two_stage():
    return load_train(TWO_STAGE).as_dict()


def stage2_double_sided():
    # little load through stage 2 and a large error there: both flanks every period
    return _two_stage(gear2_torque=-200.0, stage2=dict(er=6e-5, backlash_m=2e-5))


def stage2_back_flank_only():
    # the torque on gear2 reverses the static load through stage 2: gear2 drives the intermediate
    # shaft backwards, δ2 < −b in contact, the drive flank never reached
    return _two_stage(gear2_torque=+1000.0, stage2=dict(em=0.0))


def compliant_intermediate_shaft():
    # the intermediate shaft's gear and pinion are two bodies, joined by a shaft
    d = _two_stage()
    d["bodies"] = {"pinion1": {"inertia": 0.207}, "inter_gear": {"inertia": 40.0},
                   "inter_pinion": {"inertia": 5.0}, "gear2": {"inertia": 20.0}}
    d["shafts"] = [{"between": ["pinion1", "ground"], "k": 0.254e6, "c": 500.0},
                   {"between": ["inter_gear", "ground"], "k": 4.027e6, "c": 500.0},
                   {"between": ["inter_gear", "inter_pinion"], "k": 2.0e6, "c": 200.0},
                   {"between": ["gear2", "ground"], "k": 6.0e6, "c": 800.0}]
    d["meshes"][0]["driven"] = "inter_gear"
    d["meshes"][1]["driver"] = "inter_pinion"
    return d


def contact_only_damping():
    # on the double-sided train: the gap (no mesh damping) is crossed twice per period on stage 2
    return {**stage2_double_sided(), "mesh_damping": "contact"}


def stage1_stiffness_wave():
    return _two_stage(stage1=dict(km_var=0.3, contact_ratio=1.6))


def stiffness_waves_lagged():
    # both stages waved, stage 2's wave lagging 0.37 of its mesh period behind its error's origin
    return _two_stage(stage1=dict(km_var=0.3, contact_ratio=1.6), stage2=dict(km_var=0.25, contact_ratio=1.7,
                                                                               km_lag=0.37))


def free_train():
    # no shaft spring to ground (dampers only): the rigid-body rotation is dropped; the torques
    # balance through the ratios 2 and 3
    d = _two_stage(gear2_torque=-6 * 20.0)
    d["torques"]["pinion1"] = 20.0
    d["shafts"] = [{"between": [b, "ground"], "k": 0.0, "c": 50.0} for b in ("pinion1", "inter", "gear2")]
    return d


def free_sdof_train():
    # no shafts at all: no damper on the rigid-body rotation either
    d = _two_stage(gear2_torque=-6 * 40.0)
    d["torques"]["pinion1"] = 40.0
    d["shafts"] = []
    return d


def three_stage():
    # a third stage 30/60 on gear2 (harmonics 4, 2, 1); the load on gear3, gear2 not grounded
    d = _two_stage(stage2=dict(em=0.0))
    d["torques"] = {"pinion1": 100.0, "gear3": -1200.0}
    d["bodies"]["gear3"] = {"inertia": 30.0}
    d["shafts"] = d["shafts"][:2] + [{"between": ["gear3", "ground"], "k": 8.0e6, "c": 800.0}]
    d["meshes"].append(dict(name="stage3", driver="gear2", driven="gear3", z_driver=30, z_driven=60, rb_driver=0.15,
                            rb_driven=0.3, km=1.5e7, cm=1500.0, backlash_m=3e-5, em=2e-5, er=4e-5, phi=0.3))
    return d


def idler_no_contact():
    # an unloaded idler on the input pinion with a wide backlash: its teeth never touch
    d = _two_stage()
    d["bodies"]["idler"] = {"inertia": 2.0}
    d["shafts"].append({"between": ["idler", "ground"], "k": 1.0e5, "c": 50.0})
    d["meshes"].append(dict(name="idle", driver="pinion1", driven="idler", z_driver=20, z_driven=40, rb_driver=0.1,
                            rb_driven=0.2, km=5.0e6, cm=500.0, backlash_m=2e-4, em=0.0, er=1e-5, phi=0.0))
    return d


def phases():
    return _two_stage(stage1=dict(phi=0.7), stage2=dict(phi=2.1))


def _pair_by_hand(pair: GearPair) -> dict:
    """The pair of eq. (6) written out as a two-body train file mapping (not by pair_train)."""
    return {
        "bodies": {"p": {"inertia": pair.I1}, "g": {"inertia": pair.I2}},
        "shafts": [{"between": ["p", "ground"], "k": pair.kt1, "c": pair.ct1},
                   {"between": ["g", "ground"], "k": pair.kt2, "c": pair.ct2}],
        "meshes": [dict(name="mesh", driver="p", driven="g", z_driver=int(pair.z1), z_driven=int(pair.z2),
                        rb_driver=pair.rb1, rb_driven=pair.rb2, km=pair.km, cm=pair.cm, backlash_m=pair.backlash_m,
                        em=pair.em, er=pair.er, phi=pair.phi, km_var=pair.km_var, contact_ratio=pair.contact_ratio)],
        "torques": {"p": pair.T1, "g": -pair.T2},
        "speed": {"body": "p", "rpm": pair.speed_rpm},
        "mesh_damping": pair.mesh_damping,
    }


def pair_fig2():
    return _pair_by_hand(GearPair())


def pair_period2():
    return _pair_by_hand(GearPair(speed_rpm=240.0, backlash_m=6e-5))


def pair_resonance():
    return _pair_by_hand(GearPair(speed_rpm=125.0))


# ---------------------------------------------------------------- what each case is

def _regimes(*want):
    def check(d, train, res):
        assert [m.regime for m in res.meshes] == list(want)
    return check


def _single_sided(m, b):
    assert m.dte_min_m < b < m.dte_max_m and m.dte_min_m > -b
    assert m.impacts_per_period["drive"] > 0 and m.impacts_per_period["back"] == 0


def _double_sided(m, b):
    assert m.dte_min_m < -b and m.dte_max_m > b
    assert m.impacts_per_period["drive"] > 0 and m.impacts_per_period["back"] > 0


def _kinds(res, train, *kinds):
    for m, mesh, kind in zip(res.meshes, train.meshes, kinds):
        {"single": _single_sided, "double": _double_sided}[kind](m, mesh.backlash_m)


def is_both_single_sided(d, train, res):
    assert len(res.meshes) == 2
    _kinds(res, train, "single", "single")


def is_shipped(d, train, res):
    assert train.harmonics == (98, 29) and train.speed_rpm == 1500.0
    _kinds(res, train, "single", "single")


def is_stage2_double(d, train, res):
    _kinds(res, train, "single", "double")


def is_back_flank_only(d, train, res):
    _single_sided(res.meshes[0], train.meshes[0].backlash_m)
    m, b = res.meshes[1], train.meshes[1].backlash_m
    # in contact on the back flank each period, separates, never reaches the drive flank
    assert m.dte_max_m < b and m.dte_min_m < -b < m.dte_max_m
    assert m.impacts_per_period == {"drive": 0.0, "back": 1.0}
    # the static load through stage 2 is reversed (rest under the mean load on the back flank)
    q = reference_train.static_state(reference_train.TrainModel(d))[:len(train.bodies)]
    assert train.lines[1] @ q - train.meshes[1].em < -b


def is_compliant_intermediate(d, train, res):
    assert len(train.bodies) == 4
    inner = [s for s in train.shafts if s.b != "ground"]
    assert [(s.a, s.b) for s in inner] == [("inter_gear", "inter_pinion")] and inner[0].k > 0
    assert train.meshes[0].driven == "inter_gear" and train.meshes[1].driver == "inter_pinion"
    # the shaft really twists: its twist varies over the orbit
    i, j = train.index["inter_gear"], train.index["inter_pinion"]
    twist = res.angles_rad[:, i] - res.angles_rad[:, j]
    assert np.ptp(twist) > 1e-3 * np.abs(twist).max() > 0
    _kinds(res, train, "single", "single")


def is_contact_only_damping(d, train, res):
    assert train.mesh_damping == "contact" and model.system_of(train).contact_damping
    _kinds(res, train, "single", "double")
    # the gap is visited on every mesh, so switching the damping off there matters
    always = simulate(train.with_value("mesh_damping", "always"))
    assert any(abs(a.dte_min_m - c.dte_min_m) > 1e-3 * (c.dte_max_m - c.dte_min_m)
               for a, c in zip(always.meshes, res.meshes))


def is_stiffness_wave(d, train, res):
    assert train.meshes[0].km_var == 0.3 and train.meshes[1].km_var == 0.0
    _kinds(res, train, "single", "single")
    flat = simulate(train.with_value("stage1.km_var", 0.0))
    a, w = flat.meshes[0], res.meshes[0]
    assert abs(a.dte_max_m - w.dte_max_m) > 1e-3 * (w.dte_max_m - w.dte_min_m)


def is_lagged_waves(d, train, res):
    assert train.meshes[1].km_lag == 0.37 and train.meshes[1].km_var == 0.25
    unlagged = simulate(train.with_value("stage2.km_lag", 0.0))
    a, w = unlagged.meshes[1], res.meshes[1]
    assert abs(a.dte_max_m - w.dte_max_m) > 1e-4 * (w.dte_max_m - w.dte_min_m)   # the lag matters


def is_free(d, train, res):
    s = model.system_of(train)
    assert s.kind == "free" and s.rigid.shape == (3, 1) and s.nx == 5 and not train.grounded
    assert np.allclose(train.lines @ s.rigid[:, 0], 0.0, atol=1e-14)
    assert res.meshes[0].regime == "no-impact" and res.meshes[0].dte_min_m > train.meshes[0].backlash_m
    _single_sided(res.meshes[1], train.meshes[1].backlash_m)


def is_free_sdof(d, train, res):
    s = model.system_of(train)
    assert s.kind == "free-sdof" and s.nx == 4 and not train.shafts
    for m, mesh in zip(res.meshes, train.meshes):
        assert m.dte_min_m > mesh.backlash_m  # always on the drive flank


def is_three_stage(d, train, res):
    assert len(train.meshes) == 3 and train.harmonics == (4, 2, 1)
    _kinds(res, train, "single", "single", "single")


def is_idler_no_contact(d, train, res):
    m, b = res.meshes[2], train.meshes[2].backlash_m
    assert m.regime == "no-contact" and -b < m.dte_min_m < m.dte_max_m < b
    assert m.dte_max_m - m.dte_min_m > 0.02 * b  # it does move
    _kinds(res, train, "single", "single")


def is_phases(d, train, res):
    assert [m.phi for m in train.meshes] == [0.7, 2.1]
    _kinds(res, train, "single", "single")


def is_pair(regime, period, kind):
    def check(d, train, res):
        assert len(train.bodies) == 2 and len(train.meshes) == 1 and train.harmonics == (1,)
        assert res.period == period and res.meshes[0].regime == regime
        _kinds(res, train, kind)
    return check


CASES = [
    pytest.param(both_single_sided, is_both_single_sided, id="two-stage-both-single-sided"),
    pytest.param(shipped_two_stage, is_shipped, id="shipped-two-stage-1500rpm-98-periods"),
    pytest.param(stage2_double_sided, is_stage2_double, id="stage2-double-sided-stage1-single-sided"),
    pytest.param(stage2_back_flank_only, is_back_flank_only, id="stage2-back-flank-only-reversed-load"),
    pytest.param(compliant_intermediate_shaft, is_compliant_intermediate, id="compliant-intermediate-shaft"),
    pytest.param(contact_only_damping, is_contact_only_damping, id="contact-only-damping-double-sided"),
    pytest.param(stage1_stiffness_wave, is_stiffness_wave, id="stage1-km-var-stiffness-wave"),
    pytest.param(free_train, is_free, id="free-train-no-grounded-shaft"),
    pytest.param(stiffness_waves_lagged, is_lagged_waves, id="stiffness-waves-on-both-stages-one-lagged"),
    pytest.param(free_sdof_train, is_free_sdof, id="free-sdof-train-no-shafts"),
    pytest.param(three_stage, is_three_stage, id="three-stage-all-single-sided"),
    pytest.param(idler_no_contact, is_idler_no_contact, id="idler-mesh-no-contact"),
    pytest.param(phases, is_phases, id="phases-0.7-2.1"),
    pytest.param(pair_fig2, is_pair("single-sided", 1, "single"), id="pair-as-two-body-train-fig2"),
    pytest.param(pair_period2, is_pair("single-sided", 2, "single"), id="pair-as-two-body-train-period-2"),
    pytest.param(pair_resonance, is_pair("double-sided", 1, "double"), id="pair-as-two-body-train-125rpm-double-sided"),
]
FAST = ("two-stage-both-single-sided", "stage2-back-flank-only-reversed-load", "pair-as-two-body-train-fig2")


# ---------------------------------------------------------------- the comparison

def compare_with_reference(build, defining):
    """gearstudy's steady state, then the reference from its window's first state over the orbit."""
    d = build()
    train = train_from_mapping(copy.deepcopy(d), "reference case")
    res = simulate(train)
    assert res.status == "ok" and res.method == "shooting" and res.period, res.message
    defining(d, train, res)
    for m, mesh in zip(res.meshes, train.meshes):  # no extreme grazes a flank: counts not decided by rounding
        span, b = m.dte_max_m - m.dte_min_m, mesh.backlash_m
        assert span > 0
        for value in (m.dte_min_m, m.dte_max_m):
            assert min(abs(value - b), abs(value + b)) > GRAZE_MARGIN * span, (m.name, value / b)

    spec = train.as_dict()
    T0 = train.fundamental_period_s
    t0 = float(res.t_s[0])
    assert abs(t0 / T0 - round(t0 / T0)) < 1e-9  # the window starts on the section t = j·T0
    y0 = np.concatenate([res.angles_rad[0], res.rates_rad_s[0]])
    ref = reference_train.run(spec, y0=y0, t0=t0, transient_periods=0, window_periods=res.period)
    assert ref.T0 == pytest.approx(T0, rel=1e-14)
    assert list(ref.model.periods) == list(train.harmonics)

    errors = []
    for j, m in enumerate(res.meshes):
        span = m.dte_max_m - m.dte_min_m
        assert ref.regimes[j] == m.regime, m.name
        assert ref.impacts_drive[j] == m.impacts_per_period["drive"], m.name
        assert ref.impacts_back[j] == m.impacts_per_period["back"], m.name
        err = max(abs(ref.dte_min[j] - m.dte_min_m), abs(ref.dte_max[j] - m.dte_max_m)) / span
        assert err < EXTREME_RTOL, (m.name, err)
        errors.append(err)
    # the reference's orbit closes: δ after the orbit period where it started
    d_start = ref.model.delta(t0, y0)[0]
    d_end = ref.model.delta(ref.t_end, ref.y_end)[0]
    spans = np.array([m.dte_max_m - m.dte_min_m for m in res.meshes])
    assert np.all(np.abs(d_end - d_start) < CLOSE_RTOL * spans)
    return max(errors)


@pytest.mark.parametrize("build, defining", CASES)
def test_train_matches_reference(build, defining):
    compare_with_reference(build, defining)


@pytest.mark.parametrize("build, defining", [c for c in CASES if c.id in FAST])
def test_train_matches_reference_fast(build, defining):
    """The inner loop's share (not slow): three small cases, each a fraction of a second."""
    compare_with_reference(build, defining)


def test_the_cases_are_distinct_and_enough():
    ids = [c.id for c in CASES]
    assert len(set(ids)) == len(ids) >= 12 and set(FAST) <= set(ids)
