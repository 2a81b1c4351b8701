"""Transmission-error harmonics per mesh (``te_harmonics``, Kahraman & Singh 1991):
e(t) = e_m + e_r sin(ω t + φ) + Σ_n e_n sin(n ω t + φ_n).

Oracles: the independent reference integrator (gearstudy.reference.train, which evaluates the
harmonics from the train mapping itself) on trains with impacts and without, the planet phasing
n·γ written out here; the frequency-domain solution of the linear train (b = 0, or every mesh
always in contact: each harmonic n ω_j from (K − (nω)² M + i nω C) X = F, written here); zero
amplitudes bit-identical to no harmonics; one InputError per bad entry naming its key.
"""
from __future__ import annotations

import contextlib
import copy
import io
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from test_planetary import _hand_expanded, _stage, _train_spec
from test_train_reference import _kinds, _two_stage, compare_with_reference, free_train, stage2_double_sided

from gearstudy import cli
from gearstudy.core.errors import InputError
from gearstudy.dynamics import kernel
from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox import model
from gearstudy.gearbox.train_file import load_train, train_from_mapping
from gearstudy.reference import train as reference_train

ROOT = Path(__file__).resolve().parents[1]
TWO_STAGE = ROOT / "config" / "trains" / "two_stage.yaml"
PLANETARY = ROOT / "config" / "trains" / "planetary.yaml"
# a 2nd harmonic on stage 1, a 2nd and a 3rd on stage 2
HARMONICS = {"stage1": [{"order": 2, "amplitude_m": 5e-6, "phase_rad": 0.3}],
             "stage2": [{"order": 2, "amplitude_m": 8e-6, "phase_rad": 1.1},
                        {"order": 3, "amplitude_m": 4e-6, "phase_rad": -0.4}]}
MATTERS = 1e-3   # the harmonics move some DTE extreme by more than this fraction of its range (≫ 1e-6)


def _with(d: dict, harmonics=HARMONICS, scale: float = 1.0) -> dict:
    """A train mapping with te_harmonics on the meshes named in `harmonics` (amplitudes × scale)."""
    d = copy.deepcopy(d)
    for m in d["meshes"]:
        if m["name"] in harmonics:
            m["te_harmonics"] = [{**h, "amplitude_m": h["amplitude_m"] * scale} for h in harmonics[m["name"]]]
    return d


def _without(d: dict) -> dict:
    d = copy.deepcopy(d)
    for m in d["meshes"]:
        m.pop("te_harmonics", None)
    return d


def _moved(plain, res, meshes=None) -> float:
    """The largest change of a DTE extreme (over its range) between two results, over `meshes` (names)."""
    return max(max(abs(a.dte_min_m - b.dte_min_m), abs(a.dte_max_m - b.dte_max_m)) / (b.dte_max_m - b.dte_min_m)
               for a, b in zip(plain.meshes, res.meshes) if meshes is None or a.name in meshes)


def _harmonics_matter(d, res):
    """The response differs from the same train without the harmonics (the test is not vacuous)."""
    assert _moved(simulate(train_from_mapping(_without(d), "plain")), res) > MATTERS


def _no_impact(d, train, res):
    for m, mesh in zip(res.meshes, train.meshes):
        assert m.regime == "no-impact" and m.dte_min_m > mesh.backlash_m


def _free(train, res):
    assert model.system_of(train).kind == "free"
    assert [m.regime for m in res.meshes] == ["no-impact", "single-sided"]


def always_in_contact():
    # a heavy load through both stages: every mesh stays on its drive flank
    d = _two_stage(gear2_torque=-3000.0)
    d["torques"]["pinion1"] = 300.0
    return d


def shipped_two_stage():
    return load_train(TWO_STAGE).as_dict()


CASES = [
    pytest.param(_two_stage, lambda d, t, r: _kinds(r, t, "single", "single"), id="both-single-sided"),
    pytest.param(stage2_double_sided, lambda d, t, r: _kinds(r, t, "single", "double"), id="stage2-double-sided"),
    pytest.param(lambda: {**stage2_double_sided(), "mesh_damping": "contact"},
                 lambda d, t, r: _kinds(r, t, "single", "double"), id="contact-only-damping"),
    pytest.param(lambda: _two_stage(stage1=dict(km_var=0.3)), lambda d, t, r: _kinds(r, t, "single", "single"),
                 id="stage1-stiffness-wave"),
    pytest.param(free_train, lambda d, t, r: _free(t, r), id="free-train-no-grounded-shaft"),
    pytest.param(always_in_contact, _no_impact, id="no-impact"),
]


def _compare(build, defining):
    d = _with(build())

    def check(d, train, res):
        assert [len(m.te_harmonics) for m in train.meshes] == [1, 2]
        defining(d, train, res)
        _harmonics_matter(d, res)
    return compare_with_reference(lambda: d, check)


@pytest.mark.parametrize("build, defining", CASES)
def test_harmonics_match_the_reference(build, defining):
    """Regime and contact onsets per mesh exactly, DTE extremes within 1e-6 of the range, the
    reference's orbit closed (tests/test_train_reference.py), and the harmonics matter; small
    trains (T0 = 2 stage-1 periods)."""
    _compare(build, defining)


def test_shipped_two_stage_with_harmonics_matches_the_reference():
    """The same on config/trains/two_stage.yaml (T0 = 98 stage-1 periods: slow, ~5 s of reference)."""
    _compare(shipped_two_stage, lambda d, t, r: _kinds(r, t, "single", "single"))


# ---------------------------------------------------------------- the linear train in closed form

def _closed_form_dte(train, t_s, flank: int):
    """δ_j(t) of a linear train with every mesh in one state (b = 0, or always on the drive flank:
    flank = +1) written out: static K q = T + Σ c_j k_j (e_m + flank·b), and for every harmonic
    (order n, amplitude, phase) of mesh j, ω = n ω_j, F = c_j e_n e^{iφ_n} (ω c_m − i k_m),
    (K − ω² M + iω C) X = F.  Bodies grounded by their shafts (diagonal K0, C0)."""
    names = train.body_names
    ix = {b: i for i, b in enumerate(names)}
    I = np.diag([b.inertia for b in train.bodies])
    K0 = np.diag([next(s.k for s in train.shafts if s.a == b) for b in names])
    C0 = np.diag([next(s.c for s in train.shafts if s.a == b) for b in names])
    c = np.zeros((len(train.meshes), len(names)))
    for j, m in enumerate(train.meshes):
        c[j, ix[m.driver]], c[j, ix[m.driven]] = m.rb_driver, -m.rb_driven
    km = np.array([m.km for m in train.meshes])
    cm = np.array([m.cm for m in train.meshes])
    K, C = K0 + (c.T * km) @ c, C0 + (c.T * cm) @ c
    torque = np.zeros(len(names))
    for b, v in train.torques:
        torque[ix[b]] += v
    em = np.array([m.em for m in train.meshes])
    b = np.array([m.backlash_m for m in train.meshes])
    q = np.tile(np.linalg.solve(K, torque + c.T @ (km * (em + flank * b))), (len(t_s), 1))
    # mesh frequencies by the tooth numbers: stage 1 on the input, stage 2 on the intermediate shaft
    m1, m2 = train.meshes
    w1 = 2 * math.pi * train.speed_rpm * m1.z_driver / 60
    w = [w1, w1 * m2.z_driver / m1.z_driven]
    e = np.tile(em, (len(t_s), 1))
    for j, m in enumerate(train.meshes):
        for n, amplitude, phase in ((1, m.er, m.phi),) + m.te_harmonics:
            wn = n * w[j]
            F = c[j] * amplitude * np.exp(1j * phase) * (wn * m.cm - 1j * m.km)
            X = np.linalg.solve(K - wn ** 2 * I + 1j * wn * C, F)
            q = q + (X[None, :] * np.exp(1j * wn * t_s)[:, None]).real
            e[:, j] += amplitude * np.sin(wn * t_s + phase)
    return q @ c.T - e, q


@pytest.mark.parametrize("case", ["shipped-b0-300rpm", "shipped-b0-1500rpm", "always-in-contact"])
def test_linear_train_is_the_frequency_domain_solution(case):
    if case == "always-in-contact":
        t, flank = train_from_mapping(_with(always_in_contact()), "contact"), 1
    else:
        t, flank = train_from_mapping(_with(shipped_two_stage()), "b0"), 0
        t = t.with_value("speed_rpm", float(case.split("-")[-1][:-3]))
        for m in t.mesh_names:
            t = t.with_value(f"{m}.backlash_m", 0.0)
    res = simulate(t)
    assert res.status == "ok" and res.period == 1
    if flank:
        _no_impact(None, t, res)
    dte, q = _closed_form_dte(t, res.t_s, flank)
    span = dte.max(axis=0) - dte.min(axis=0)
    assert np.max(np.abs(res.dtes_m - dte) / span) < 1e-9
    assert np.max(np.abs(res.angles_rad - q)) < 1e-9 * np.abs(q).max()
    # the harmonics are there: without them the DTE differs by far more than the tolerance
    plain, _ = _closed_form_dte(train_from_mapping(_without(t.as_dict()), "plain"), res.t_s, flank)
    assert np.max(np.abs(plain - dte) / span) > MATTERS


def test_errors_at_the_kernels_samples_are_the_formula():
    """e_j, ė_j from the kernel's tables, its per-sample phases, the long-window path's integer phases
    and model.mesh_errors at t = k·T0/N all equal e_m + e_r sin(ω t + φ) + Σ e_n sin(n ω t + φ_n) written here."""
    t = train_from_mapping(_with(shipped_two_stage()), "t")
    s = model.system_of(t)
    N = kernel.samples_per_T0_for(s, 32)
    tab, computed = kernel.build_tables(s, N), kernel.build_tables(s, N)
    computed.data = computed.data._replace(tabulated=0)  # e from the integer phase at each sample (large N)
    k = np.arange(0, N, 7)
    time = k * t.fundamental_period_s / N
    w = 2 * math.pi * np.array(t.mesh_hz)
    e = np.array([[m.em + sum(a * math.sin(n * w[j] * tt + ph) for n, a, ph in ((1, m.er, m.phi),) + m.te_harmonics)
                   for j, m in enumerate(t.meshes)] for tt in time])
    edot = np.array([[sum(a * n * w[j] * math.cos(n * w[j] * tt + ph) for n, a, ph in ((1, m.er, m.phi),) + m.te_harmonics)
                      for j, m in enumerate(t.meshes)] for tt in time])
    for got_e, got_edot in (tab.sample_errors()[k].transpose(2, 0, 1), computed.sample_errors()[k].transpose(2, 0, 1),
                            model.mesh_errors_at_steps(s, k, N), model.mesh_errors(s, time)):
        assert np.max(np.abs(got_e - e)) < 1e-9 * 4e-5 and np.max(np.abs(got_edot - edot)) < 1e-9 * np.abs(edot).max()


# ---------------------------------------------------------------- zero amplitudes

@pytest.mark.parametrize("build", [shipped_two_stage, stage2_double_sided], ids=["shipped", "stage2-double-sided"])
def test_zero_amplitudes_are_bit_identical_to_no_harmonics(build):
    d = build()
    plain = simulate(train_from_mapping(copy.deepcopy(d), "plain"))
    zero_train = train_from_mapping(_with(d, scale=0.0), "zero")
    assert all(m.te_harmonics for m in zero_train.meshes)
    assert len(model.system_of(zero_train).harmonics) > len(set(zero_train.harmonics))  # more forcing rows
    zero = simulate(zero_train)
    assert zero.samples_per_period == plain.samples_per_period
    for name in ("t_s", "dtes_m", "angles_rad", "rates_rad_s", "final_state", "lyapunov_spectrum_per_s",
                 "floquet_multipliers"):
        a, b = getattr(zero, name), getattr(plain, name)
        assert np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True), name
    for a, b in zip(zero.meshes, plain.meshes):
        assert (a.regime, a.impacts_per_period, a.dte_min_m, a.dte_max_m) == \
               (b.regime, b.impacts_per_period, b.dte_min_m, b.dte_max_m)


# ---------------------------------------------------------------- planetary stages

SUN = [{"order": 2, "amplitude_m": 1e-5, "phase_rad": 0.4}]
RING = [{"order": 2, "amplitude_m": 6e-6, "phase_rad": -0.7}, {"order": 3, "amplitude_m": 3e-6, "phase_rad": 1.3}]


def _phased(terms, lag):
    """Planet phasing by hand: harmonic n lags n·γ periods (the same delay in time as e_r's γ)."""
    return [{**h, "phase_rad": h["phase_rad"] - 2 * math.pi * h["order"] * lag} for h in terms]


def test_planetary_stage_with_harmonics_matches_the_reference():
    """Three planets, double-sided on every mesh: the reference on the stage written out by hand,
    planet i's sun mesh lagging γ = i/3 periods, its ring mesh γ + 1/2 (38 planet teeth: even)."""
    st = _stage(n=3)
    st["meshes"]["sun"]["te_harmonics"], st["meshes"]["ring"]["te_harmonics"] = SUN, RING
    train = train_from_mapping(_train_spec(st))
    res = simulate(train)
    assert res.status == "ok" and res.period == 1
    assert {m.regime for m in res.meshes} == {"double-sided"}
    lags = [0.0, 1 / 3, 2 / 3]
    spec = _hand_expanded(3, phases=lags)
    for m in spec["meshes"]:
        i = int(m["name"][-1]) - 1
        m["te_harmonics"] = _phased(SUN, lags[i]) if ".sun-" in m["name"] else _phased(RING, (lags[i] + 0.5) % 1.0)
    _against_reference(res, spec)
    plain = simulate(train_from_mapping(_train_spec(_stage(n=3))))
    for side in (".sun-", ".ring-"):
        assert _moved(plain, res, [m for m in train.mesh_names if side in m]) > MATTERS


def test_shipped_planetary_train_with_harmonics_matches_the_reference():
    """config/trains/planetary.yaml (T0 = 49 planet-mesh periods; every mesh in contact) with
    harmonics on both laws and the parallel stage (slow: the reference takes ~10 s)."""
    d = yaml.safe_load(PLANETARY.read_text())
    laws = d["planetary"][0]["meshes"]
    laws["sun"]["te_harmonics"], laws["ring"]["te_harmonics"] = SUN, RING
    d["meshes"][0]["te_harmonics"] = [{"order": 2, "amplitude_m": 1e-6}]
    train = train_from_mapping(d, "planetary")
    res = simulate(train)
    assert res.status == "ok" and res.period == 1
    st = train.stages[0]
    assert (st.z_sun, st.z_ring, st.z_planet, st.n_planets) == (22, 98, 38, 3)
    spec = train.as_dict(expanded=True)
    lags = [0.0, 1 / 3, 2 / 3]  # frac(22 i/3) on the sun side; frac(−98 i/3) = the same on the ring side
    for m in spec["meshes"]:
        if m["name"].startswith("ps1."):
            i = int(m["name"][-1]) - 1
            m["te_harmonics"] = _phased(SUN, lags[i]) if ".sun-" in m["name"] else _phased(RING, (lags[i] + 0.5) % 1)
    _against_reference(res, spec)


def _against_reference(res, spec):
    ref = reference_train.run(spec, y0=np.concatenate([res.angles_rad[0], res.rates_rad_s[0]]), t0=float(res.t_s[0]),
                              transient_periods=0, window_periods=res.period)
    for j, m in enumerate(res.meshes):
        span = m.dte_max_m - m.dte_min_m
        assert ref.regimes[j] == m.regime, m.name
        assert ref.impacts_drive[j] == m.impacts_per_period["drive"], m.name
        assert ref.impacts_back[j] == m.impacts_per_period["back"], m.name
        assert abs(ref.dte_min[j] - m.dte_min_m) <= 1e-6 * span, m.name
        assert abs(ref.dte_max[j] - m.dte_max_m) <= 1e-6 * span, m.name


# ---------------------------------------------------------------- the train file

def test_round_trip_with_value_and_file(tmp_path):
    d = _with(shipped_two_stage())
    d["meshes"][1]["te_harmonics"].reverse()  # any order in the file: stored by order
    t = train_from_mapping(d, "t")
    assert t.mesh("stage2").te_harmonics == ((2, 8e-6, 1.1), (3, 4e-6, -0.4))
    assert train_from_mapping(t.as_dict(), "round trip") == t
    path = tmp_path / "t.yaml"
    path.write_text(yaml.safe_dump(t.as_dict(), sort_keys=False))
    assert load_train(path) == t
    changed = t.with_value("stage2.er", 1e-5)
    assert changed.mesh("stage2").te_harmonics == t.mesh("stage2").te_harmonics and changed.mesh("stage2").er == 1e-5
    assert "te_harmonics" not in load_train(TWO_STAGE).as_dict()["meshes"][0]  # no key without harmonics
    # a planetary law's harmonics: phased per planet, written back once on the law
    p = yaml.safe_load(PLANETARY.read_text())
    p["planetary"][0]["meshes"]["ring"]["te_harmonics"] = RING
    tp = train_from_mapping(p, "p")
    assert train_from_mapping(tp.as_dict(), "round trip") == tp
    assert tp.as_dict()["planetary"][0]["meshes"]["ring"]["te_harmonics"] == RING
    assert tp.mesh("ps1.ring-p1").te_harmonics[1][2] == pytest.approx(1.3 - 2 * math.pi * 3 * 0.5, abs=1e-12)


def _case_json(path):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert cli.main(["case", "--train", str(path), "--json"]) == 0
    return json.loads(out.getvalue())


def _keys(obj, prefix=""):
    if isinstance(obj, dict):
        return {k2 for k, v in obj.items() for k2 in {f"{prefix}{k}"} | _keys(v, f"{prefix}{k}.")}
    if isinstance(obj, list) and obj and isinstance(obj[0], dict):
        return _keys(obj[0], f"{prefix}[].")
    return set()


def test_case_json_keys_are_unchanged(tmp_path):
    small = _two_stage()
    for name, d in (("plain", small), ("harmonics", _with(small))):
        (tmp_path / f"{name}.yaml").write_text(yaml.safe_dump(d, sort_keys=False))
    plain, harmonics = _case_json(tmp_path / "plain.yaml"), _case_json(tmp_path / "harmonics.yaml")
    assert _keys(harmonics) == _keys(plain)
    assert harmonics["meshes"][0]["dte_max"] != plain["meshes"][0]["dte_max"]


BAD = [
    ([{"order": 1, "amplitude_m": 1e-6}], "te_harmonics[0].order = 1: the first harmonic is the mesh's er and phi"),
    ([{"order": 0, "amplitude_m": 1e-6}], "te_harmonics[0].order = 0 is out of range: allowed >= 2"),
    ([{"order": 2.5, "amplitude_m": 1e-6}], "te_harmonics[0].order must be a whole number (>= 2)"),
    ([{"order": 2, "amplitude_m": 1e-6}, {"order": 2, "amplitude_m": 2e-6}],
     "te_harmonics[1].order = 2: also the order of [0]: each order once"),
    ([{"order": 2, "amplitude_m": -1e-6}], "te_harmonics[0].amplitude_m = -1e-06 is out of range: allowed >= 0 m"),
    ([{"order": 2, "amplitude_m": math.inf}], "te_harmonics[0].amplitude_m must be finite (>= 0 m)"),
    ([{"order": 2, "amplitude_m": 1e-6, "phase_rad": math.nan}], "te_harmonics[0].phase_rad must be finite"),
    ([{"order": 2, "amplitude_m": 1e-6, "phase": 0.3}],
     "te_harmonics[0].phase: unknown key: allowed order, amplitude_m, phase_rad"),
    ([{"amplitude_m": 1e-6}], "te_harmonics[0].order: missing (a whole number >= 2)"),
    ([{"order": 2}], "te_harmonics[0].amplitude_m: missing (>= 0 m)"),
    ({"order": 2, "amplitude_m": 1e-6}, "te_harmonics must be a list of mappings {order, amplitude_m, phase_rad}"),
    ([2], "te_harmonics[0] must be a mapping {order, amplitude_m, phase_rad}"),
]


@pytest.mark.parametrize("value, fragment", BAD, ids=[f"bad-{i}" for i in range(len(BAD))])
def test_bad_entries_name_the_key(tmp_path, value, fragment):
    d = _two_stage()
    d["meshes"][1]["te_harmonics"] = value
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(d, sort_keys=False))
    with pytest.raises(InputError) as err:
        load_train(path)
    message = str(err.value)
    assert message.startswith("train file bad.yaml: meshes[1] (stage2).te_harmonics") and fragment in message, message
    assert "\n" not in message
    st = _stage(n=3)  # a planetary law: the same checks, named by the law's key
    st["meshes"]["ring"]["te_harmonics"] = value
    with pytest.raises(InputError) as err:
        train_from_mapping(_train_spec(st))
    assert "planetary[0] (ps).meshes.ring.te_harmonics" in str(err.value) and fragment in str(err.value)
