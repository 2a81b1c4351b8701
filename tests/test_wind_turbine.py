"""The shipped NREL 5-MW drivetrain (config/trains/wind_turbine.yaml) and the long-window
fallback of the solver for trains whose fundamental period is too long for shooting."""
from __future__ import annotations

import math
import re
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
import yaml

from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox.train import MAX_HARMONIC
from gearstudy.gearbox.train_file import load_train, train_from_mapping
from gearstudy.reference import train as reference_train

ROOT = Path(__file__).resolve().parents[1]
TRAIN = ROOT / "config" / "trains" / "wind_turbine.yaml"

# NREL/TP-500-38060 (Jonkman et al. 2009), as cited in the train file
ROTOR_INERTIA = 38_759_228.0            # kg·m² about the LSS
GENERATOR_INERTIA = 534.116             # kg·m² about the HSS
DRIVE_SHAFT_C = 6_215_000.0             # N·m·s/rad
RATED_ROTOR_RPM = 12.1
RATED_POWER_W = 5.296610e6              # mechanical
REGION2_K = 0.0255764                   # N·m/rpm² (HSS)
# Nejad et al. 2016, Table V (shared/FACTS.md): teeth per stage, modules, face widths, centre distances
TEETH = {"ps1": (19, 17, 56), "ps2": (18, 36, 93), "hss": (24, 95)}
RATIO = Fraction(56 + 19, 19) * Fraction(93 + 18, 18) * Fraction(95, 24)   # 1 : 96.354
CENTRE_DISTANCE_M = {"ps1": 0.863, "ps2": 0.584, "hss": 0.861}
LSS_MM = (700, 2000)                    # the SIMPACK model's LSS, diameter × length
G_PA = 8.0e10


@pytest.fixture(scope="module")
def train():
    return load_train(TRAIN)


def test_ships_the_published_gearbox_with_its_constants(train):
    inertia = {b.name: b.inertia for b in train.bodies}
    assert inertia["rotor"] == ROTOR_INERTIA
    assert inertia["generator"] == GENERATOR_INERTIA
    (lss,) = [s for s in train.shafts if {s.a, s.b} == {"rotor", "carrier1"}]
    d, length = LSS_MM[0] * 1e-3, LSS_MM[1] * 1e-3
    assert lss.k == pytest.approx(G_PA * math.pi * d ** 4 / 32 / length, rel=1e-14) and lss.c == DRIVE_SHAFT_C
    assert train.speed_body == "rotor" and train.speed_rpm == RATED_ROTOR_RPM
    torque = dict(train.torques)
    rated = RATED_POWER_W / (RATED_ROTOR_RPM * 2 * math.pi / 60)
    assert abs(torque["rotor"]) == pytest.approx(rated, rel=1e-6)            # 4.18e6 N·m
    assert torque["rotor"] + float(RATIO) * torque["generator"] == pytest.approx(0.0, abs=1e-6 * rated)
    (gen,) = [s for s in train.shafts if s.a == "generator" and s.b == "ground"]
    generator_rpm = RATED_ROTOR_RPM * float(RATIO)
    assert gen.c == pytest.approx(2 * REGION2_K * generator_rpm * 60 / (2 * math.pi), rel=1e-4)  # N·m·s/rad
    for st in train.stages:
        assert (st.z_sun, st.z_planet, st.z_ring) == TEETH[st.name] and st.r_carrier == CENTRE_DISTANCE_M[st.name]
        assert st.z_ring != st.z_sun + 2 * st.z_planet          # profile-shifted: closed by a_w
    (hss,) = [m for m in train.meshes if m.name == "hss"]
    assert (hss.z_driver, hss.z_driven) == TEETH["hss"] and dict(hss.geometry)["helix_angle_deg"] == 10
    text = TRAIN.read_text()
    for value in ("12.1", "534.116", "6215000.0", "38759228.0", "5.296610", "Table V", "96.354"):
        assert value in text


def test_overall_ratio_is_the_published_one(train):
    assert train.speed_ratio("generator") == RATIO
    assert float(RATIO) == pytest.approx(96.354, abs=5e-4)
    assert len(train.stages) == 2 and all(st.n_planets == 3 for st in train.stages)


def test_the_published_stages_give_their_published_contact_ratio(train):
    """FACTS.md: the stage-1 sun–planet mesh has ε_α = 1.115 with its published tips."""
    (m,) = [m for m in train.meshes if m.name == "ps1.sun-p1"]
    assert m.contact_ratio == pytest.approx(1.115, abs=5e-4)


def test_fundamental_period_too_long_for_shooting(train):
    assert train.long_period and max(train.harmonics) > MAX_HARMONIC
    assert train.fundamental_period_s == pytest.approx(38 * 60 / 12.1)     # 38 rotor turns


def test_every_mesh_is_statically_loaded_on_its_drive_flank(train):
    from gearstudy.analysis import sanity

    panel = sanity.train_panel(train)
    assert {r["flank"] for r in panel["static_load"]} == {"drive"}
    assert {r["km_source"] for r in panel["iso6336"]} == {"geometry"}


# a reduced train with the same difficulty: three parallel stages of hunting teeth, T0 = 10 807
# periods of the fastest mesh
REDUCED = """
bodies: {a: {inertia: 0.05}, b: {inertia: 0.4}, c: {inertia: 0.8}, d: {inertia: 1.5}}
shafts:
  - {between: [a, ground], k: 1.0e5, c: 20}
  - {between: [b, ground], k: 1.0e6, c: 50}
  - {between: [c, ground], k: 2.0e6, c: 80}
  - {between: [d, ground], k: 4.0e6, c: 100}
meshes:
  - {name: s1, driver: a, driven: b, z_driver: 89, z_driven: 97, rb_driver: 0.05, rb_driven: 0.0545, km: 2.0e8,
     cm: 400, backlash_m: 2.0e-5, em: 0.0, er: 1.5e-5}
  - {name: s2, driver: b, driven: c, z_driver: 101, z_driven: 103, rb_driver: 0.06, rb_driven: 0.0612, km: 3.0e8,
     cm: 500, backlash_m: 2.0e-5, em: 0.0, er: 1.0e-5}
  - {name: s3, driver: c, driven: d, z_driver: 107, z_driven: 109, rb_driver: 0.07, rb_driven: 0.0713, km: 4.0e8,
     cm: 600, backlash_m: 2.0e-5, em: 0.0, er: 1.0e-5}
torques: {a: 5}
speed: {body: a, rpm: 300}
"""


def test_long_window_fallback_agrees_with_the_reference_integrator():
    spec = yaml.safe_load(REDUCED)
    t = train_from_mapping(spec, source="reduced")
    assert t.long_period and max(t.harmonics) == 10807
    res = simulate(t, long_transient_s=0.05, long_window_s=0.03, lyapunov_window_s=0.1, lyapunov_max_s=0.2)
    assert res.status == "ok" and res.period is None
    assert re.match(r"long-window \(T0 = .* = 10807 periods of the fastest mesh 's3' exceeds 10000", res.method)
    assert res.long_window and res.notes and "too long for shooting" in res.notes[0]
    summary = res.train_summary()
    assert summary["method"] == res.method and summary["notes"] == list(res.notes)
    for m in summary["meshes"]:
        fr = m["contact_fractions"]
        assert fr["drive"] + fr["none"] + fr["back"] == pytest.approx(1.0)
        assert set(m["impacts_per_s"]) == {"drive", "back"}
    assert math.isfinite(res.lle_per_s) and math.isfinite(res.lle_error_per_s)
    # the package's window against the independent integrator from the window's first state,
    # over two stroboscopic sections
    err = reference_train.crosscheck(t.as_dict(expanded=True), res, periods=2)
    assert np.all(err < 1e-5), err
    # the stroboscopic points are the window's samples every section
    delta, _ = res.section_dtes(t)
    assert np.allclose(delta[1], res.dtes_m[res.samples_per_section])


def test_identical_planets_at_low_torque_are_simulated_not_failed(train):
    """The planets' repeated eigenvalues: numpy's complex eigensolver split a degenerate pair so
    that no conjugate partner matched, and every low-torque case of the drivetrain failed."""
    from gearstudy.dynamics import kernel
    from gearstudy.gearbox import model

    low = train.with_value("rotor.torque", -2.0e5).with_value("generator.torque", 2061.9).with_value(
        "speed_rpm", 8.0)
    s = model.system_of(low)
    for code in (model.all_contact(s), model.contact_code([model.FREE] * s.n_meshes)):
        A = model.assemble(s, code, 0)[0]
        lam, V, Vinv, zero, n_modes, mode, weight = kernel.modal_forms(A)
        np.testing.assert_allclose(_rebuilt(A, lam, V, Vinv, zero), A, atol=1e-8 * np.abs(A).max())
        assert np.abs(weight[:n_modes]).sum() == len(lam)  # every eigenvalue real, in a pair or in the slow block
    res = simulate(low, long_transient_s=0.05, long_window_s=0.1, lyapunov_window_s=0.05, lyapunov_max_s=0.1)
    assert res.status == "ok", res.message
    assert all(m.regime in ("no-impact", "single-sided", "double-sided", "no-contact") for m in res.meshes)


def test_a_slow_real_mode_is_not_taken_for_half_a_conjugate_pair(train):
    """Near cut-in (6.9 rpm, 1e5 N·m at the rotor) the planets lose contact one by one. In the region
    where no planet of stage 1 carries torque, the slow relative rotation of the two halves is a
    real eigenvalue (−0.0399 1/s) that LAPACK returns with an imaginary part of rounding size
    (1.2e-13, above 1e-12 of the eigenvalue, far below the matrix's scale): it was taken for half a
    conjugate pair and dropped, and the propagation blew up (every bin below 5 m/s failed)."""
    from gearstudy.dynamics import kernel
    from gearstudy.gearbox import model

    k = 1.0e5 / 4180074.4
    low = train.with_value("rotor.torque", -4180074.4 * k).with_value("generator.torque", 43093.5505 * k).with_value(
        "speed_rpm", 6.9)
    s = model.system_of(low)
    # hss, ps1 sun p1..p3, ps1 ring p1..p3, ps2 sun p1..p3, ps2 ring p1..p3 (0 back, 1 free, 2 drive)
    code = model.contact_code([2, 1, 2, 1, 2, 1, 2, 1, 1, 2, 1, 1, 2])
    A = model.assemble(s, code, 0)[0]
    lam, V, Vinv, zero, n_modes, mode, weight = kernel.modal_forms(A)
    assert np.abs(weight[:n_modes]).sum() == len(lam)
    np.testing.assert_allclose(_rebuilt(A, lam, V, Vinv, zero), A, atol=1e-8 * np.abs(A).max())
    res = simulate(low, long_transient_s=0.05, long_window_s=0.03, lyapunov_window_s=0.05, lyapunov_max_s=0.1)
    assert res.status == "ok", res.message
    err = reference_train.crosscheck(low.as_dict(expanded=True), res, periods=1)
    assert np.all(err < 1e-5), err


def test_an_unloaded_drivetrain_is_not_called_chaotic(train):
    """No torque: every mesh floats in its backlash, the free rotations give λ1 of rounding size
    (2.7e-13 1/s with a batch error of 3e-28) — zero, not chaos; the window is the independent
    reference's."""
    idle = train.with_value("rotor.torque", 0.0).with_value("generator.torque", 0.0).with_value("speed_rpm", 6.9)
    res = simulate(idle, long_transient_s=0.3, long_window_s=0.4, lyapunov_window_s=0.2, lyapunov_max_s=0.4)
    assert res.status == "ok" and {m.regime for m in res.meshes} == {"no-contact"}
    assert abs(res.lle_per_s) < 1e-9 and res.motion == "quasi-periodic"
    err = reference_train.crosscheck(idle.as_dict(expanded=True), res, periods=4)
    assert np.all(err < 1e-7), err


def _rebuilt(A, lam, V, Vinv, zero):
    """A from its modal form: V_R diag(λ_R) W_R on the modes, A U_N W_N on the slow block (whose A_N
    is not diagonal); a split that is not invariant does not rebuild A."""
    N = zero == 2
    return ((V[:, ~N] * lam[~N]) @ Vinv[~N]).real + A @ (V[:, N] @ Vinv[N]).real


def test_damped_zero_eigenvalues_of_a_badly_scaled_region_are_counted_not_guessed(train):
    """A region of the 5-MW with 8 meshes open has four zero eigenvalues, every one damped (mesh
    damping acts always): semisimple. The balanced matrix's fourth-smallest singular value is
    2e-10 of the largest (rotor 3.9e7 kg·m² beside a pinion of 9), so a rank threshold took it for
    an undamped flight (a Jordan block), and a turbulent run refused the region. Counted from K and
    C (zero_eigenvalues(..., flights=True)) they are semisimple zeros; with the slow relative
    rotation beside them they form the slow block (its series in s, no particular solution that
    cancels to 1/(|λ| h))."""
    from gearstudy.dynamics import kernel
    from gearstudy.gearbox import model

    system = model.system_of(train)
    open_meshes = {"hss", "ps1.sun-p2", "ps1.ring-p1", "ps1.ring-p3", "ps2.sun-p1", "ps2.sun-p2", "ps2.sun-p3",
                   "ps2.ring-p3"}
    states = np.array([model.FREE if name in open_meshes else model.DRIVE for name in train.mesh_names], dtype=np.int64)
    n_zero, n_flight = model.zero_eigenvalues(states, 0, system.structure, flights=True)
    assert (n_zero, n_flight) == (4, 0)
    A = model.assemble_region(states, 0, *system.structure)[0]
    lam, V, Vinv, zero, *_ , weight = kernel.modal_forms(A, n_zero, n_flight)
    # the four zeros and the slow relative rotation beside them (|λ| < 1e-4 of the fastest) form the
    # slow block; the zeros are exactly 0, the slow mode keeps its decay rate
    size = np.sort(np.abs(np.linalg.eigvals(A)))
    slow = int(np.sum(size < kernel.SLOW_RATIO * size[-1]))
    assert slow > n_zero and (zero == 2).sum() == slow and (weight < 0).sum() == slow
    assert (lam[:n_zero] == 0).all() and (np.abs(lam[n_zero:slow]) > 0).all()
    assert np.abs(V @ Vinv - np.eye(len(A))).max() < 1e-9
    np.testing.assert_allclose(_rebuilt(A, lam, V, Vinv, zero), A, atol=1e-9 * np.abs(A).max())
