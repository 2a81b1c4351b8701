"""Planetary stages (issue 20): the stage against the published torsional model and the reference.

Oracles written here, not produced by the package: Lin & Parker's (1999) purely rotational model
(M and K in u = r·θ coordinates, ring fixed) and its eigen-analysis; the planet modes' closed form;
the kinematics of Willis' equation; Parker & Lin's (2004) phases worked out by hand for the tooth
numbers used; and the independent reference integrator (gearstudy.reference.train) on train
mappings whose lines of action are written out here.
"""
from __future__ import annotations

import math
import pathlib

import numpy as np
import pytest

from gearstudy.core.errors import InputError
from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox import model
from gearstudy.gearbox.train_file import load_train, train_from_mapping
from gearstudy.reference import train as reference_train

ROOT = pathlib.Path(__file__).resolve().parents[1]
COS20 = math.cos(math.radians(20.0))
RB_S = 0.075


def _stage(n=3, zs=22, zp=38, km=(1.2e9, 1.6e9), cm=(4000.0, 5000.0), b=2e-5, er=1e-5, angles=None, **over):
    """A stage whose geometry closes exactly: rb ∝ z, pin radius (rb_s + rb_p)/cos 20°."""
    zr = zs + 2 * zp
    pitch = RB_S / zs
    st = {"name": "ps", "sun": {"body": "sun", "z": zs, "rb": RB_S}, "ring": {"body": "ground", "z": zr, "rb": zr * pitch},
          "carrier": {"body": "carrier", "r": (RB_S + zp * pitch) / COS20},
          "planets": {"n": n, "z": zp, "rb": zp * pitch, "inertia": 0.15, "mass": 12.0},
          "meshes": {"sun": {"km": km[0], "cm": cm[0], "backlash_m": b, "em": 0.0, "er": er},
                     "ring": {"km": km[1], "cm": cm[1], "backlash_m": b, "em": 0.0, "er": er}}}
    if angles is not None:
        st["planets"]["angles_deg"] = angles
    for path, value in over.items():
        *keys, last = path.split("__")
        d = st
        for k in keys:
            d = d[k]
        d[last] = value
    return st


def _train_spec(stage, k_sun=0.0, k_carrier=2.0e6, torque=3000.0, rpm=7000.0):
    return {"bodies": {"sun": {"inertia": 0.05}, "carrier": {"inertia": 2.0}},
            "shafts": [{"between": ["sun", "ground"], "k": k_sun, "c": 20.0},
                       {"between": ["carrier", "ground"], "k": k_carrier, "c": 200.0}],
            "planetary": [stage], "torques": {"sun": torque}, "speed": {"body": "sun", "rpm": rpm}}


def _lin_parker_frequencies_hz(n, zs, zp, k_sun, k_carrier, ksp, krp, I_s=0.05, I_c=2.0, I_p=0.15, m_p=12.0):
    """Lin & Parker (1999), purely rotational model, ring fixed: coordinates u_c = r_c θ_c,
    u_s = r_s θ_s, u_n = r_p θ_n (base radii; r_c the pin radius), mesh deflections
    δ_sn = u_s + u_n − u_c cos α, δ_rn = −u_n − u_c cos α; M = diag(I_c/r_c² + N m_p, I_s/r_s²,
    I_p/r_p² …), supports k_cu = k_carrier/r_c², k_su = k_sun/r_s²."""
    zr = zs + 2 * zp
    pitch = RB_S / zs
    r_s, r_p = RB_S, zp * pitch
    r_c = (r_s + r_p) / COS20
    dof = 2 + n  # carrier, sun, planets
    M = np.diag([I_c / r_c**2 + n * m_p, I_s / r_s**2] + [I_p / r_p**2] * n)
    K = np.zeros((dof, dof))
    K[0, 0] += k_carrier / r_c**2
    K[1, 1] += k_sun / r_s**2
    for p in range(n):
        v_s = np.zeros(dof)
        v_s[[0, 1, 2 + p]] = -COS20, 1.0, 1.0
        v_r = np.zeros(dof)
        v_r[[0, 2 + p]] = -COS20, -1.0
        K += ksp * np.outer(v_s, v_s) + krp * np.outer(v_r, v_r)
    w2, vec = np.linalg.eig(np.linalg.solve(M, K))
    order = np.argsort(w2.real)
    assert zr == zs + 2 * zp
    return np.sqrt(np.abs(w2.real[order])) / (2 * math.pi), vec[:, order].real, M, K


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
def test_natural_frequencies_against_lin_parker_written_here(n):
    zs = 22  # z_s + z_r = 120: equally spaced planets assemble for N = 1 … 6
    k_sun = 5.0e5
    train = train_from_mapping(_train_spec(_stage(n=n, zs=zs), k_sun=k_sun))
    want, *_ = _lin_parker_frequencies_hz(n, zs, 38, k_sun, 2.0e6, 1.2e9, 1.6e9)
    assert model.natural_frequencies_hz(train) == pytest.approx(want, rel=1e-9)


@pytest.mark.parametrize("n", [2, 3, 4, 5, 6])
def test_planet_modes_have_multiplicity_n_minus_1(n):
    """Equally spaced identical planets: the motions with sun and carrier at rest and Σ u_p = 0
    are modes at ω² = (k_sp + k_rp) r_p²/I_p (I_p/r_p² the planet's mass in u coordinates), a
    frequency of multiplicity N − 1; the other 3 modes of the N + 2 (carrier, sun, planets) are
    rotational modes."""
    zs = 22
    ksp, krp, I_p, r_p = 1.2e9, 1.6e9, 0.15, 38 * RB_S / zs
    f_planet = math.sqrt((ksp + krp) * r_p**2 / I_p) / (2 * math.pi)
    train = train_from_mapping(_train_spec(_stage(n=n, zs=zs), k_sun=5.0e5))
    f = model.natural_frequencies_hz(train)
    assert np.sum(np.isclose(f, f_planet, rtol=1e-9)) == n - 1
    assert len(f) == n + 2
    # the eigenvectors of that frequency (the hand-built model): sun and carrier still, Σ planets = 0
    hz, vec, M, K = _lin_parker_frequencies_hz(n, zs, 38, 5.0e5, 2.0e6, ksp, krp)
    w2, V = np.linalg.eigh(K / np.sqrt(np.outer(np.diag(M), np.diag(M))))
    V = V / np.sqrt(np.diag(M))[:, None]
    planet = np.isclose(np.sqrt(w2) / (2 * math.pi), f_planet, rtol=1e-9)
    assert planet.sum() == n - 1
    for mode in V[:, planet].T:
        mode = mode / np.abs(mode).max()
        assert abs(mode[0]) < 1e-9 and abs(mode[1]) < 1e-9 and abs(mode[2:].sum()) < 1e-9


def test_kinematics_by_willis():
    """Ring fixed: n_c = n_s z_s/(z_s + z_r); planets n_p = n_c − (n_s − n_c) z_s/z_p; the mesh
    frequency relative to the carrier (n_s − n_c) z_s/60.  Carrier fixed (star): n_r = −n_s z_s/z_r."""
    zs, zp, zr = 22, 38, 98
    t = train_from_mapping(_train_spec(_stage(), rpm=1500.0))
    n_c = 1500.0 * zs / (zs + zr)
    n_p = n_c - (1500.0 - n_c) * zs / zp
    assert t.speeds_rpm == pytest.approx([1500.0, n_c, n_p, n_p, n_p], rel=1e-14)
    assert t.mesh_hz == pytest.approx([(1500.0 - n_c) * zs / 60.0] * 6, rel=1e-14)
    assert t.harmonics == (1,) * 6 and t.fundamental_hz == pytest.approx((1500.0 - n_c) * zs / 60.0, rel=1e-14)
    star = _train_spec(_stage(ring__body="ring", carrier__body="ground"), rpm=1500.0)
    star["bodies"] = {"sun": {"inertia": 0.05}, "ring": {"inertia": 8.0}}
    star["shafts"] = [{"between": ["sun", "ground"], "k": 0.0, "c": 20.0}, {"between": ["ring", "ground"], "k": 1e6, "c": 20.0}]
    t = train_from_mapping(star)
    assert t.speeds_rpm[t.index["ring"]] == pytest.approx(-1500.0 * zs / zr, rel=1e-14)
    assert t.speeds_rpm[t.index["ps.p1"]] == pytest.approx(-1500.0 * zs / zp, rel=1e-14)
    assert t.mesh_hz[0] == pytest.approx(1500.0 * zs / 60.0, rel=1e-14)
    # star: the carrier is ground, so neither line has a carrier term
    assert all("carrier" not in dict(m.line) for m in t.meshes)


def test_rigid_rotation_deflects_no_mesh():
    """Sun, ring and carrier all bodies: a rigid turn of the whole stage leaves every δ at zero
    (the carrier's coefficient is −(rb_s + rb_p) and −(rb_r − rb_p), exactly)."""
    from gearstudy.gearbox.planetary import stage_from_mapping

    stage = stage_from_mapping(_stage(ring__body="ring", ring__rb=98 * RB_S / 22 * 1.01), "stage")
    for planet in stage.planet_names:
        for line in stage.lines(planet):
            assert len(line) == 3 and sum(c for _, c in line) == 0.0


def test_phasing_worked_out_by_hand():
    """z_s = 22, z_r = 98, z_p = 38, three planets at 0, 120, 240°: γ_si = frac(22 i/3) =
    0, 1/3, 2/3; γ_ri = frac(−98 i/3) = 0, 1/3, 2/3 (equal to γ_si: the assembly condition);
    γ_rs = 1/2 (38 teeth: even).  21 sun teeth: in phase (21/3 whole).  Unequal spacing 0°, 99°,
    219° (multiples of 360/120 = 3°): γ_s2 = frac(22·99/360) = 0.05, γ_r2 = frac(−98·99/360) = 0.05."""
    t = train_from_mapping(_train_spec(_stage()))
    rows = t.phasing
    assert [r["sun_phase"] for r in rows] == pytest.approx([0.0, 1 / 3, 2 / 3], abs=1e-15)
    assert [r["ring_phase"] for r in rows] == pytest.approx([0.0, 1 / 3, 2 / 3], abs=1e-15)
    assert {r["ring_sun_phase"] for r in rows} == {0.5}
    assert [r["ring_phase_total"] for r in rows] == pytest.approx([0.5, 5 / 6, 1 / 6], abs=1e-14)
    # the lags enter e_j(t) = e_m + e_r sin(ω t + φ − 2πγ): sun mesh of planet 2 at t is planet 1's at t − T_m/3
    T = 1.0 / t.mesh_hz[0]
    e, _ = model.mesh_errors(t, np.array([0.3e-3, 0.3e-3 - T / 3, 0.3e-3 - 2 * T / 3, 0.3e-3 - T / 2]))
    names = t.mesh_names
    assert e[0, names.index("ps.sun-p2")] == pytest.approx(e[1, names.index("ps.sun-p1")], abs=1e-18)
    assert e[0, names.index("ps.sun-p3")] == pytest.approx(e[2, names.index("ps.sun-p1")], abs=1e-18)
    assert e[0, names.index("ps.ring-p1")] == pytest.approx(e[3, names.index("ps.sun-p1")], abs=1e-18)
    in_phase = train_from_mapping(_train_spec(_stage(zs=21, zp=39)))
    assert [r["sun_phase"] for r in in_phase.phasing] == [0.0, 0.0, 0.0]
    assert {r["ring_sun_phase"] for r in in_phase.phasing} == {0.0}  # 39 teeth: odd
    uneven = train_from_mapping(_train_spec(_stage(angles=[0, 99, 219])))
    assert uneven.phasing[1]["sun_phase"] == pytest.approx(0.05, abs=1e-12)
    assert uneven.phasing[1]["ring_phase"] == pytest.approx(0.05, abs=1e-12)
    assert uneven.phasing[2]["sun_phase"] == pytest.approx(22 * 219 / 360 % 1, abs=1e-12)


def _hand_expanded(n, zs=22, zp=38, b=2e-5, er=1e-5, cm=(4000.0, 5000.0), torque=3000.0, rpm=7000.0, k_carrier=2e6,
                   phases=None, ring_sun=0.5, wave=((0.0, 1.6), (0.0, 1.6))):
    """The stage written out by hand as the reference reads it: planets as bodies, the carrier with
    N m_p r_c², each mesh's line {body: coefficient} from the derivation (δ_sp = rb_s θ_s + rb_p θ_p
    − (rb_s + rb_p) θ_c, δ_rp = −rb_p θ_p − (rb_r − rb_p) θ_c), phases φ = −2πγ; ``wave``: (km_var,
    ε) of the sun and ring meshes, each planet's wave lagging by its γ as its error does."""
    zr = zs + 2 * zp
    pitch = RB_S / zs
    rs, rp, rr = RB_S, zp * pitch, zr * pitch
    rc = (rs + rp) / COS20
    phases = phases or [0.0] * n
    bodies = {"sun": {"inertia": 0.05}, "carrier": {"inertia": 2.0 + n * 12.0 * rc**2}}
    meshes = []
    for i in range(n):
        p = f"ps.p{i + 1}"
        bodies[p] = {"inertia": 0.15}
        law = {"backlash_m": b, "em": 0.0, "er": er, "z_driven": zp, "rb_driven": rp, "carrier": "carrier"}
        meshes.append({"name": f"ps.sun-p{i + 1}", "driver": "sun", "driven": p, "z_driver": zs, "rb_driver": rs,
                       "km": 1.2e9, "cm": cm[0], "phi": -2 * math.pi * phases[i], "km_var": wave[0][0],
                       "contact_ratio": wave[0][1], "km_lag": phases[i],
                       "line": {"sun": rs, p: rp, "carrier": -(rs + rp)}, **law})
    for i in range(n):
        p = f"ps.p{i + 1}"
        law = {"backlash_m": b, "em": 0.0, "er": er, "z_driven": zp, "rb_driven": rp, "carrier": "carrier"}
        meshes.append({"name": f"ps.ring-p{i + 1}", "driver": "ground", "driven": p, "z_driver": zr, "rb_driver": rr,
                       "km": 1.6e9, "cm": cm[1], "phi": -2 * math.pi * ((phases[i] + ring_sun) % 1.0), "internal": True,
                       "km_var": wave[1][0], "contact_ratio": wave[1][1], "km_lag": (phases[i] + ring_sun) % 1.0,
                       "line": {p: -rp, "carrier": -(rr - rp)}, **law})
    return {"bodies": bodies, "shafts": [{"between": ["sun", "ground"], "k": 0.0, "c": 20.0},
                                         {"between": ["carrier", "ground"], "k": k_carrier, "c": 200.0}],
            "meshes": meshes, "torques": {"sun": torque}, "speed": {"body": "sun", "rpm": rpm}}


@pytest.mark.parametrize("n, rpm, torque, cm, phases, wave", [
    (1, 9000.0, 50.0, (400.0, 500.0), [0.0], ((0.0, 1.6), (0.0, 1.6))),
    (3, 7000.0, 3000.0, (4000.0, 5000.0), [0.0, 1 / 3, 2 / 3], ((0.0, 1.6), (0.0, 1.6))),
    (3, 7000.0, 3000.0, (4000.0, 5000.0), [0.0, 1 / 3, 2 / 3], ((0.3, 1.6), (0.2, 1.75))),
], ids=["one-planet", "three-planets", "three-planets-stiffness-waves"])
def test_against_the_reference_integrator(n, rpm, torque, cm, phases, wave):
    """The package's steady orbit (period 1, double-sided impacts on every mesh) re-integrated by
    the reference from its first state, on the train written out by hand: extremes to 1e-6 of the
    range, contact onsets per mesh period exact. With stiffness waves, each planet's wave lags by
    its mesh phase (22 sun teeth over 3 planets: γ = 0, 1/3, 2/3)."""
    over = {"meshes__sun__km_var": wave[0][0], "meshes__sun__contact_ratio": wave[0][1],
            "meshes__ring__km_var": wave[1][0], "meshes__ring__contact_ratio": wave[1][1]}
    train = train_from_mapping(_train_spec(_stage(n=n, cm=cm, **over), torque=torque, rpm=rpm))
    res = simulate(train)
    assert res.status == "ok" and res.period == 1
    assert {m.regime for m in res.meshes} == {"double-sided"}
    spec = _hand_expanded(n, cm=cm, torque=torque, rpm=rpm, phases=phases, wave=wave)
    ref = reference_train.run(spec, y0=np.concatenate([res.angles_rad[0], res.rates_rad_s[0]]), t0=float(res.t_s[0]),
                              transient_periods=0, window_periods=1)
    assert ref.T0 == pytest.approx(train.fundamental_period_s, rel=1e-14)
    for j, m in enumerate(res.meshes):
        span = m.dte_max_m - m.dte_min_m
        assert abs(ref.dte_min[j] - m.dte_min_m) <= 1e-6 * span, m.name
        assert abs(ref.dte_max[j] - m.dte_max_m) <= 1e-6 * span, m.name
        assert ref.impacts_drive[j] == m.impacts_per_period["drive"], m.name
        assert ref.impacts_back[j] == m.impacts_per_period["back"], m.name


def test_shipped_train_and_round_trip():
    t = load_train(ROOT / "config" / "trains" / "planetary.yaml")
    assert t.body_names[-3:] == ("ps1.p1", "ps1.p2", "ps1.p3")
    assert {"ps1.sun-p1", "ps1.ring-p3", "stage2"} <= set(t.mesh_names)
    assert train_from_mapping(t.as_dict(), "round trip") == t
    changed = t.with_value("ps1.sun-p2.backlash_m", 3e-5).with_value("ps1.p1.inertia", 0.2)
    assert changed.mesh("ps1.sun-p2").backlash_m == 3e-5 and changed.mesh("ps1.sun-p1").backlash_m == 5e-5
    assert changed.as_dict()["planetary"][0]["set"] == {"p1.inertia": 0.2, "sun-p2.backlash_m": 3e-5}
    assert train_from_mapping(changed.as_dict(), "round trip") == changed
    # the expanded mapping carries the model: the planets' mass on the carrier
    st = t.stages[0]
    assert t.as_dict(expanded=True)["bodies"]["carrier"]["inertia"] == pytest.approx(2.0 + 3 * 12.0 * st.r_carrier**2)


@pytest.mark.parametrize("change, key", [
    ({"ring__z": 97}, "planetary[0] (ps).ring.z = 97: the stage does not close"),
    ({"planets__rb": 0.14}, "planetary[0] (ps).planets.rb = 0.14 m is out of proportion"),
    ({"ring__rb": 0.30}, "planetary[0] (ps).ring.rb = 0.3 m is out of proportion"),
    ({"carrier__r": 0.25}, "planetary[0] (ps).carrier.r = 0.25 m: the pin radius"),
    ({"pressure_angle_deg": 25.0}, "carrier.r"),
    ({"planets__n": 7}, "planetary[0] (ps).planets.n = 7: equally spaced planets cannot be assembled"),
    ({"planets__n": 2, "planets__angles_deg": [0, 100]}, "planets.angles_deg[1] = 100: planet 2 cannot be assembled"),
    ({"planets__angles_deg": [0, 120]}, "planets.angles_deg must be a list of 3 angles"),
    ({"sun__body": "motor"}, "planetary[0] (ps).sun.body = 'motor' is not a body"),
    ({"carrier__body": "sun"}, "sun, ring and carrier must be three different bodies"),
    ({"meshes__sun__km_var": 5.0}, "meshes.sun.km_var = 5.0 is out of range"),
    ({"planets__colour": "red"}, "planetary[0] (ps).planets.colour: unknown key"),
    ({"meshes__ring__km": -1.0}, "planetary[0] (ps).meshes.ring.km = -1.0 is out of range"),
])
def test_bad_stages_name_the_key(change, key):
    with pytest.raises(InputError) as err:
        train_from_mapping(_train_spec(_stage(**change)))
    message = str(err.value)
    assert key in message and "\n" not in message, message


def test_a_stage_whose_speeds_are_not_fixed():
    spec = _train_spec(_stage(ring__body="ring"))
    spec["bodies"]["ring"] = {"inertia": 8.0}
    with pytest.raises(InputError, match="the speeds of ring and carrier are not fixed|bodies.ring is not connected"):
        train_from_mapping(spec)
