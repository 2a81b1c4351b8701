"""Gear trains (issue 19): the train file contract, and the train model against closed forms.

Oracles: the pair of eq. (6) written out as a train by hand (not by ``pair_train``), the
frequency-domain solution of the linear train (b = 0: each mesh harmonic from
(K − ω²M + iωC) X = F, written here), an eigen-analysis written here, the trace identity and a
finite-difference monodromy.
"""
from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest

from gearstudy.core.errors import InputError
from gearstudy.dynamics import kernel
from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox import model
from gearstudy.gearbox.params import GearPair
from gearstudy.gearbox.train import Body, Mesh, Shaft, Train
from gearstudy.gearbox.train_file import load_train, train_from_mapping

ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]
TWO_STAGE = ROOT / "config" / "trains" / "two_stage.yaml"


@pytest.fixture(scope="module")
def two_stage():
    return load_train(TWO_STAGE)


def test_the_shipped_train_and_its_fundamental_period(two_stage):
    t = two_stage
    assert t.body_names == ("pinion1", "inter", "gear2") and t.mesh_names == ("stage1", "stage2")
    # 25/98 then 29/83: one turn of the intermediate shaft is 98 stage-1 and 29 stage-2 mesh periods
    assert t.harmonics == (98, 29)
    assert t.mesh_hz == pytest.approx([1500 * 25 / 60, 1500 * 25 / 98 * 29 / 60], rel=1e-15)
    assert t.fundamental_hz == pytest.approx(1500 / 60 * 25 / 98, rel=1e-15)
    assert t.speeds_rpm == pytest.approx([1500, 1500 * 25 / 98, 1500 * 25 / 98 * 29 / 83], rel=1e-15)


def test_natural_frequencies_against_an_eigen_analysis_written_here(two_stage):
    I = np.diag([0.207, 45.0, 20.0])
    K = np.diag([0.254e6, 4.027e6, 6.0e6])
    for km, c in ((6.0e6, [0.1, -0.4, 0.0]), (1.2e7, [0.0, 0.115, -0.33])):
        K = K + km * np.outer(c, c)
    w2 = np.sort(np.linalg.eigvals(np.linalg.solve(I, K)).real)
    want = np.sqrt(w2) / (2 * math.pi)
    assert model.natural_frequencies_hz(two_stage) == pytest.approx(want, rel=1e-10)
    assert want == pytest.approx([52.56, 96.32, 196.30], abs=0.01)  # DESIGN.md: ≈ 52.6, 96.3, 196.3 Hz


def _write(tmp_path, text):
    path = tmp_path / "train.yaml"
    if "name: n," in text:  # the hunting-tooth case: a third body on the second mesh
        text = text.replace("b: {inertia: 2.0}}", "b: {inertia: 2.0}, c: {inertia: 1.0}}")
    path.write_text(textwrap.dedent(text))
    return path


GOOD = """\
bodies: {a: {inertia: 1.0}, b: {inertia: 2.0}}
shafts:
  - {between: [a, ground], k: 1.0e5, c: 10}
  - {between: [b, ground], k: 1e5, c: 10}
meshes:
  - {name: m, driver: a, driven: b, z_driver: 20, z_driven: 40, rb_driver: 0.05, rb_driven: 0.1,
     km: 1e7, cm: 100, backlash_m: 1e-5, em: 0.0, er: 1e-5}
torques: {a: 10, b: -20}
speed: {body: a, rpm: 600}
"""


def test_numbers_may_be_written_1e5(tmp_path):
    t = load_train(_write(tmp_path, GOOD))
    assert t.shafts[1].k == 1e5 and t.meshes[0].km == 1e7 and t.mesh_hz[0] == pytest.approx(200.0)


@pytest.mark.parametrize("change, key", [
    (("torques: {a: 10, b: -20}", "torques: {a: 10, b: -20}\ncolour: red"), "colour"),
    (("b: {inertia: 2.0}}", "b: {inertia: 2.0}, a: {inertia: 3.0}}"), "'a' is given twice"),
    (("driven: b,", "driven: c,"), "meshes[0] (m).driven = 'c' is not a body"),
    (("between: [b, ground]", "between: [c, ground]"), "shafts[1].between names 'c'"),
    (("bodies: {a: {inertia: 1.0}, b: {inertia: 2.0}}", "bodies: {a: {inertia: 1.0}, b: {inertia: 2.0}, c: {inertia: 1.0}}"),
     "bodies.c is not connected"),
    (("inertia: 1.0}", "inertia: 0.0}"), "bodies.a.inertia = 0.0 is out of range: allowed > 0 kg·m²"),
    (("k: 1.0e5, c: 10}", "k: -1.0e5, c: 10}"), "shafts[0].k = -100000.0 is out of range: allowed >= 0 N·m/rad"),
    (("torques: {a: 10, b: -20}", "  - {name: n, driver: b, driven: c, z_driver: 100000007, z_driven: 50, rb_driver: 0.05,"
      " rb_driven: 0.1, km: 1e7, cm: 100, backlash_m: 1e-5, em: 0.0, er: 1e-5}\ntorques: {a: 10, b: -20}"),
     "holds 100000007 periods of the fastest mesh"),  # 10 007 is simulated over a long window (test_wind_turbine.py)
    (("km: 1e7", "km: lots"), "meshes[0] (m).km must be a number"),
    (("speed: {body: a, rpm: 600}", "speed: {body: a}"), "speed.rpm: missing"),
])
def test_bad_train_files_name_the_key(tmp_path, change, key):
    old, new = change
    assert old in GOOD
    with pytest.raises(InputError) as err:
        load_train(_write(tmp_path, GOOD.replace(old, new)))
    message = str(err.value)
    assert key in message and "\n" not in message, message


def test_overrides_and_parameter_keys(two_stage):
    t = two_stage.with_value("stage2.backlash_m", 3e-5).with_value("inter.inertia", 40.0)
    assert t.mesh("stage2").backlash_m == 3e-5 and t.bodies[1].inertia == 40.0
    assert two_stage.mesh("stage2").backlash_m == 4e-5  # a new train; the old one is unchanged
    with pytest.raises(InputError, match="unknown train parameter 'stage3.km'"):
        two_stage.with_value("stage3.km", 1.0)
    with pytest.raises(InputError, match="stage2.*backlash_m = -1"):
        two_stage.with_value("stage2.backlash_m", -1e-5)
    assert train_from_mapping(two_stage.as_dict(), "round trip") == two_stage


def _hand_written_pair(pair: GearPair) -> Train:
    """Eq. (6) as a train, written out here from the paper's symbols."""
    return Train(bodies=(Body("p", pair.I1), Body("g", pair.I2)),
                 shafts=(Shaft("p", "ground", pair.kt1, pair.ct1), Shaft("g", "ground", pair.kt2, pair.ct2)),
                 meshes=(Mesh("mesh", "p", "g", pair.z1, pair.z2, pair.rb1, pair.rb2, pair.km, pair.cm,
                              pair.backlash_m, pair.em, pair.er, pair.phi, pair.km_var, pair.contact_ratio),),
                 torques=(("p", pair.T1), ("g", -pair.T2)), speed_body="p", speed_rpm=pair.speed_rpm,
                 mesh_damping=pair.mesh_damping)


@pytest.mark.parametrize("kw", [{}, {"backlash_m": 8.8e-5}, {"speed_rpm": 125.0}, {"speed_rpm": 240.0, "backlash_m": 6e-5},
                                {"mesh_damping": "contact"}, {"km_var": 0.3}],
                         ids=["fig2", "fig4", "resonance", "period-2", "contact", "wave"])
def test_the_pair_written_as_a_train_gives_the_pairs_numbers(kw):
    pair = GearPair(**kw)
    a, b = simulate(pair), simulate(_hand_written_pair(pair))
    span = a.dte_max_m - a.dte_min_m
    assert (b.motion, b.period, b.method) == (a.motion, a.period, a.method)
    assert b.meshes[0].regime == a.regime and b.meshes[0].impacts_per_period == a.impacts_per_period
    assert abs(b.meshes[0].dte_min_m - a.dte_min_m) <= 1e-12 * span
    assert abs(b.meshes[0].dte_max_m - a.dte_max_m) <= 1e-12 * span
    assert b.lle_per_s == pytest.approx(a.lle_per_s, rel=1e-9)


def _linear(train: Train) -> Train:
    for m in train.mesh_names:
        train = train.with_value(f"{m}.backlash_m", 0.0)
    return train


@pytest.mark.parametrize("speed", [1500.0, 300.0, 125.0])
def test_b0_train_is_the_frequency_domain_solution(two_stage, speed):
    """With b = 0 on every mesh the train is linear: each mesh harmonic p_j ω0 solved from
    (K − ω²M + iωC) X = F, F = Σ c_j e_r e^{iφ} (ω c_m − i k_m), plus the static deflection."""
    t = _linear(two_stage.with_value("speed_rpm", speed).with_value("stage1.phi", 0.4))
    res = simulate(t)
    assert res.status == "ok" and res.period == 1
    I = np.diag([b.inertia for b in t.bodies])
    K0 = np.diag([s.k for s in t.shafts])
    C0 = np.diag([s.c for s in t.shafts])
    c = np.array([[m.rb_driver, -m.rb_driven, 0.0] if m.name == "stage1" else [0.0, m.rb_driver, -m.rb_driven]
                  for m in t.meshes])
    km = np.array([m.km for m in t.meshes])
    cm = np.array([m.cm for m in t.meshes])
    K = K0 + (c.T * km) @ c
    C = C0 + (c.T * cm) @ c
    torque = np.array([100.0, 0.0, -1000.0])
    q_static = np.linalg.solve(K, torque + c.T @ (km * np.array([m.em for m in t.meshes])))
    w = 2 * math.pi * np.array([speed * 25 / 60, speed * 25 / 98 * 29 / 60])
    time = res.t_s
    q = np.tile(q_static, (len(time), 1))
    for j, m in enumerate(t.meshes):
        F = c[j] * m.er * np.exp(1j * m.phi) * (w[j] * m.cm - 1j * m.km)
        X = np.linalg.solve(K - w[j] ** 2 * I + 1j * w[j] * C, F)
        q = q + (X[None, :] * np.exp(1j * w[j] * time)[:, None]).real
    e = np.array([[m.em + m.er * math.sin(w[j] * tt + m.phi) for j, m in enumerate(t.meshes)] for tt in time])
    dte = q @ c.T - e
    span = dte.max(axis=0) - dte.min(axis=0)
    assert np.max(np.abs(res.dtes_m - dte) / span) < 1e-9
    assert np.max(np.abs(res.angles_rad - q)) < 1e-9 * np.abs(q).max()


def test_lyapunov_sum_is_the_trace_and_multipliers_match_finite_differences(two_stage):
    t = two_stage.with_value("speed_rpm", 600.0)
    res = simulate(t)
    assert res.period == 1
    s = model.system_of(t)
    # always-on mesh damping: the trace is the same in every contact state
    assert res.lyapunov_spectrum_per_s.sum() == pytest.approx(model.trace_per_s(s), rel=1e-9)
    tab = kernel.build_tables(s, res.samples_per_section)
    x0 = res.final_state
    M = kernel.monodromy(tab, x0.copy(), 0, tab.code_at(x0), 1).jacobian
    scale = s.state_scale_m
    fd = np.empty_like(M)
    for i in range(s.nx):
        h = 1e-7 * 1e-5 / scale[i]
        xp, xm = x0.copy(), x0.copy()
        xp[i] += h
        xm[i] -= h
        kernel.propagate(tab, xp, 0, tab.code_at(xp), 1)
        kernel.propagate(tab, xm, 0, tab.code_at(xm), 1)
        fd[:, i] = (xp - xm) / (2 * h)
    assert np.max(np.abs((fd - M) * scale[:, None] / scale[None, :])) < 1e-5
    mu = np.sort(np.abs(np.linalg.eigvals(M)))[::-1]
    assert np.abs(res.floquet_multipliers)[:2] == pytest.approx(mu[:2], rel=1e-6)


def test_a_train_without_a_grounded_shaft_drops_its_rigid_body_mode(two_stage):
    d = two_stage.as_dict()
    d["shafts"] = [{"between": [b, "ground"], "k": 0.0, "c": 50.0} for b in ("pinion1", "inter", "gear2")]
    d["torques"] = {"pinion1": 100.0, "gear2": -100.0 * (0.4 / 0.1) * (0.33 / 0.115)}
    t = train_from_mapping(d, "free")
    s = model.system_of(t)
    assert s.kind == "free" and s.nx == 5 and s.rigid.shape == (3, 1)
    # the rigid-body mode turns every mesh without deflecting it
    assert np.allclose(t.lines @ s.rigid[:, 0], 0.0, atol=1e-14)
    res = simulate(t)
    assert res.status == "ok" and len(res.lyapunov_spectrum_per_s) == 5
