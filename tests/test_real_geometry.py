"""Gear geometry as designers write it (issue 30), checked against what the code did not produce: the
published NREL 5-MW gearbox (Nejad et al. 2016, Table V, in shared/FACTS.md), the path of contact
constructed from tip circles and the line of action, the planet's flanks constructed point by point,
and the contact lines of a helical mesh integrated over the field of action."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from gearstudy.core.errors import InputError
from gearstudy.gearbox.geometry import CENTRE_DISTANCE_RTOL, blank_factor, helical_stiffness_harmonics, mesh_parameters
from gearstudy.gearbox.train_file import train_from_mapping

# Nejad 2016 Table V: (z, x, tip and root diameter in mm) per gear, module, face width, centre distance
S1 = dict(m=45e-3, b=0.491, a=0.863, sun=(19, 0.617, 978.839, 798.061), planet=(17, 0.802, 905.440, 724.662),
          ring=(56, -0.501, 2475.087, 2677.507), alteration=-10.861e-3)
S2 = dict(m=21e-3, b=0.550, a=0.584, sun=(18, 0.389, 432.845, 341.845), planet=(36, 0.504, 815.655, 724.655),
          ring=(93, 0.117, 1906.074, 2000.574))
S3 = dict(m=14e-3, b=0.360, a=0.861, beta=10.0, pinion=(24, 0.480, 380.751, 319.627), wheel=(95, 0.669, 1395.372, 1334.248))


def _pair(stage, g1, g2, internal=False, **kw):
    (z1, x1, da1, df1), (z2, x2, da2, df2) = stage[g1], stage[g2]
    return mesh_parameters(z1, z2, module_m=stage["m"], face_width_m=stage["b"], x1=x1, x2=x2, internal=internal,
                           tip_diameter1_m=da1 * 1e-3, tip_diameter2_m=da2 * 1e-3, root_diameter1_m=df1 * 1e-3,
                           root_diameter2_m=df2 * 1e-3, helix_angle_deg=stage.get("beta", 0.0), **kw)


def _path_of_contact(g):
    """The path of contact constructed in the plane: the line of action through the pitch point at the
    working pressure angle (cos α_w = (r_b2 ± r_b1)/a_w), cut by the tip circles and the tangent points."""
    a, rb1, rb2, ra1, ra2 = g.centre_distance_m, g.rb1_m, g.rb2_m, g.ra1_m, g.ra2_m
    o1 = np.zeros(2)
    if g.internal:
        o2 = np.array([-a, 0.0])                    # the ring's centre; the pitch point beyond the pinion
        alpha = math.acos((rb2 - rb1) / a)
        c = np.array([a * rb1 / (rb2 - rb1), 0.0])
    else:
        o2 = np.array([a, 0.0])
        alpha = math.acos((rb1 + rb2) / a)
        c = np.array([a * rb1 / (rb1 + rb2), 0.0])
    u = np.array([math.sin(alpha), math.cos(alpha)])   # along the line of action

    def hits(o, r):
        d = c - o
        half = math.sqrt((d @ u) ** 2 - d @ d + r * r)
        return -(d @ u) - half, -(d @ u) + half

    def tangent(o):
        return -(c - o) @ u                          # foot of the perpendicular from a centre

    s1, s2 = hits(o1, ra1), hits(o2, ra2)
    t1, t2 = tangent(o1), tangent(o2)
    cuts = sorted({*s1, *s2, t1, t2, 0.0})
    total = 0.0
    for lo, hi in zip(cuts, cuts[1:]):
        p = c + 0.5 * (lo + hi) * u
        in1 = np.linalg.norm(p - o1) <= ra1
        in2 = np.linalg.norm(p - o2) >= ra2 if g.internal else np.linalg.norm(p - o2) <= ra2
        between = (min(t1, t2) <= 0.5 * (lo + hi) <= max(t1, t2)) if not g.internal else \
            (0.5 * (lo + hi) - t1) * (0.0 - t1) >= 0.0   # on the pitch point's side of T1
        if in1 and in2 and between:
            total += hi - lo
    return total


@pytest.mark.parametrize("stage, g1, g2, internal", [
    (S1, "sun", "planet", False), (S1, "planet", "ring", True), (S2, "sun", "planet", False),
    (S2, "planet", "ring", True), (S3, "pinion", "wheel", False), (S3, "wheel", "pinion", False)])
def test_contact_ratio_from_printed_tips_is_the_constructed_path_of_contact(stage, g1, g2, internal):
    g = _pair(stage, g1, g2, internal)
    assert g.path_of_contact_m == pytest.approx(_path_of_contact(g), rel=1e-12)
    assert g.contact_ratio == pytest.approx(_path_of_contact(g) / g.base_pitch_m, rel=1e-12)


def test_nrel_stage_1_published_tips_against_full_tips_and_the_tip_alteration():
    """FACTS.md: ε_α of the stage-1 sun–planet mesh is 1.115 with the published tips, 1.387 with full
    tips (c_γα +19 %); the published tip alteration −10.861 mm gives the printed tip diameters."""
    printed = _pair(S1, "sun", "planet")
    (z1, x1, da1, _), (z2, x2, da2, _) = S1["sun"], S1["planet"]
    full = mesh_parameters(z1, z2, module_m=S1["m"], face_width_m=S1["b"], x1=x1, x2=x2)
    altered = mesh_parameters(z1, z2, module_m=S1["m"], face_width_m=S1["b"], x1=x1, x2=x2,
                              tip_alteration1_m=S1["alteration"], tip_alteration2_m=S1["alteration"])
    assert printed.contact_ratio == pytest.approx(1.115, abs=5e-4)
    assert full.contact_ratio == pytest.approx(1.387, abs=5e-4)
    assert full.c_gamma_alpha_N_per_mm_um / printed.c_gamma_alpha_N_per_mm_um == pytest.approx(1.19, abs=0.005)
    assert 2e3 * altered.ra1_m == pytest.approx(da1, abs=0.05) and 2e3 * altered.ra2_m == pytest.approx(da2, abs=0.05)
    assert altered.contact_ratio == pytest.approx(printed.contact_ratio, abs=2e-4)
    # KISSsoft's c'_th of the pair, 18.39 N/(mm·µm) (issue 30), in either order: 0.06 % apart
    assert printed.c_th_N_per_mm_um == pytest.approx(18.39, rel=1e-3)
    assert _pair(S1, "planet", "sun").c_th_N_per_mm_um == pytest.approx(printed.c_th_N_per_mm_um, rel=1e-13)


def test_printed_centre_distances_close_and_their_backlash_is_reported():
    """Each published centre distance against the zero-backlash value of its rounded shifts: stage 2's
    584 mm lies 2.3 µm below its sun–planet value (accepted, within CENTRE_DISTANCE_RTOL), stage 1's
    and stage 3's lie above (a few µm of backlash)."""
    for stage, pairs in ((S1, [("sun", "planet", False), ("planet", "ring", True)]),
                         (S2, [("sun", "planet", False), ("planet", "ring", True)]), (S3, [("pinion", "wheel", False)])):
        for g1, g2, internal in pairs:
            g = _pair(stage, g1, g2, internal, centre_distance_m=stage["a"])
            a_w0 = g.zero_backlash_centre_distance_m
            assert a_w0 * (1 - CENTRE_DISTANCE_RTOL) <= stage["a"] < a_w0 + 1e-5     # closes to a few µm
            # the backlash along the line of action: (a_w − a_w0) sin α_w
            assert g.implied_backlash_m == pytest.approx(
                (stage["a"] - g.zero_backlash_centre_distance_m) * math.sin(math.radians(g.working_pressure_angle_deg)),
                rel=1e-12)
    s2 = _pair(S2, "sun", "planet", centre_distance_m=S2["a"])
    assert -2.5e-6 < s2.centre_distance_m - s2.zero_backlash_centre_distance_m < -2.0e-6
    with pytest.raises(InputError, match=r"centre_distance_m = 0\.58 is out of range: allowed >= 0\.583996"):
        _pair(S2, "sun", "planet", centre_distance_m=0.580)


def test_blank_factor_is_iso_6336_1s_formula():
    # C_R = 1 + ln(b_s/b)/(5 exp(s_R/(5 m_n)))
    assert blank_factor(0.1, 0.03, 0.36, module_m=0.014) == pytest.approx(
        1 + math.log(0.1 / 0.36) / (5 * math.exp(0.03 / (5 * 0.014))), rel=1e-14)
    assert blank_factor(0.5, 0.03, 0.36, module_m=0.014) == 1.0
    with pytest.raises(InputError, match=r"web_thickness_m / face_width_m = 0\.1 is out of range: allowed >= 0\.2"):
        blank_factor(0.036, 0.03, 0.36, module_m=0.014)
    g = mesh_parameters(24, 95, module_m=0.014, face_width_m=0.36, web_thickness_m=0.1, rim_thickness_m=0.03)
    solid = mesh_parameters(24, 95, module_m=0.014, face_width_m=0.36)
    assert g.c_prime_N_per_mm_um / solid.c_prime_N_per_mm_um == pytest.approx(g.C_R, rel=1e-14)


# ----------------------------------------------------------------------------- planetary stages
def _stage(stage, r_c=None, **shift):
    def gear(member):
        z, x, da, df = stage[member]
        return z, shift.get(member, x), da, df

    (zs, xs, das, dfs), (zp, xp, dap, dfp), (zr, xr, dar, dfr) = gear("sun"), gear("planet"), gear("ring")
    common = {"module_mm": stage["m"] * 1e3, "face_width_mm": stage["b"] * 1e3}
    return {"bodies": {"carrier": {"inertia": 5e4}, "sun": {"inertia": 800.0}},
            "shafts": [{"between": ["sun", "ground"], "k": 1e9, "c": 1e5}],
            "planetary": [{"name": "ps", "sun": {"body": "sun", "z": zs}, "ring": {"body": "ground", "z": zr},
                           "carrier": {"body": "carrier", **({"r": r_c} if r_c else {})},
                           "planets": {"n": 3, "z": zp, "inertia": 100.0, "mass": 1000.0},
                           "meshes": {"sun": {"cm": 1e5, "backlash_m": 2e-4, "em": 0.0, "er": 1e-5, "geometry": {
                               **common, "x_driver": xs, "x_driven": xp, "tip_diameter_driver_mm": das,
                               "tip_diameter_driven_mm": dap, "root_diameter_driver_mm": dfs,
                               "root_diameter_driven_mm": dfp}},
                               "ring": {"cm": 1e5, "backlash_m": 2e-4, "em": 0.0, "er": 1e-5, "geometry": {
                                   **common, "x_driver": xr, "x_driven": xp, "tip_diameter_driver_mm": dar,
                                   "tip_diameter_driven_mm": dap, "root_diameter_driver_mm": dfr,
                                   "root_diameter_driven_mm": dfp}}}}],
            "torques": {"carrier": 2e6, "sun": -5e5}, "speed": {"body": "carrier", "rpm": 12.1}}


@pytest.mark.parametrize("stage", [S1, S2], ids=["stage1", "stage2"])
def test_published_profile_shifted_stages_close_by_their_working_centre_distances(stage):
    train = train_from_mapping(_stage(stage, r_c=stage["a"]))
    st = train.stages[0]
    zs, zp, zr = stage["sun"][0], stage["planet"][0], stage["ring"][0]
    assert zr != zs + 2 * zp                      # the standard rule would refuse it
    assert st.r_carrier == stage["a"]
    sun_mesh = [m for m in train.meshes if m.name == "ps.sun-p1"][0]
    ring_mesh = [m for m in train.meshes if m.name == "ps.ring-p1"][0]
    assert sun_mesh.contact_ratio == pytest.approx(_pair(stage, "sun", "planet").contact_ratio, rel=1e-12)
    assert ring_mesh.contact_ratio == pytest.approx(_pair(stage, "planet", "ring", True).contact_ratio, rel=1e-12)
    # without carrier.r the pin radius is the sun–planet mesh's centre distance
    assert train_from_mapping(_stage(stage)).stages[0].r_carrier == pytest.approx(
        _pair(stage, "sun", "planet").centre_distance_m, rel=1e-15)


def test_a_stage_that_does_not_close_is_refused_with_both_centre_distances():
    spec = _stage(S1, sun=0.3)     # the sun's shift changed: the sun–planet a_w moves off the ring's
    sun = mesh_parameters(19, 17, module_m=45e-3, face_width_m=0.491, x1=0.3, x2=0.802)
    ring = _pair(S1, "planet", "ring", True)
    with pytest.raises(InputError) as info:
        train_from_mapping(spec)
    text = str(info.value)
    assert "does not close" in text
    assert f"{sun.zero_backlash_centre_distance_m * 1e3:.6g} mm (sun–planet)" in text
    assert f"{ring.zero_backlash_centre_distance_m * 1e3:.6g} mm (ring–planet)" in text
    spec = _stage(S1)
    spec["planetary"][0]["meshes"]["ring"]["geometry"]["x_driven"] = 0.7
    with pytest.raises(InputError, match="one planet, one shift"):
        train_from_mapping(spec)


def _flank_angle(r_b, r_ref, half_angle_ref, side, radius):
    """Polar angle, at ``radius``, of the flank of a tooth centred at angle 0 whose flank crosses the
    reference circle r_ref at ±half_angle_ref, built from the involute's parametric form
    r_b (cos u + u sin u, ±(sin u − u cos u)) (side +1: the flank facing +angle, which turns towards
    −angle outwards)."""
    def point(u):
        x, y = r_b * (math.cos(u) + u * math.sin(u)), r_b * (math.sin(u) - u * math.cos(u))
        return math.hypot(x, y), math.atan2(y, x)

    def u_at(r):
        return brentq(lambda u: point(u)[0] - r, 0.0, 10.0, xtol=1e-15)

    shift = side * half_angle_ref + side * point(u_at(r_ref))[1]   # origin so the flank hits the reference point
    return shift - side * point(u_at(radius))[1]


@pytest.mark.parametrize("sense", [1, -1])
@pytest.mark.parametrize("stage", [S1, S2, dict(S2, sun=(18, 0.0, 0, 0), planet=(36, 0.0, 0, 0), ring=(90, 0.0, 0, 0))],
                         ids=["stage1", "stage2", "standard"])
def test_ring_sun_lag_of_a_shifted_planet_from_its_flanks_built_point_by_point(stage, sense):
    """γ_rs: turn the planet from a tooth's flank on the sun-side pitch point to the next tooth's other
    flank on the ring-side pitch point (−θ when the sun turns in the θ sense relative to the carrier,
    ``sun_sense`` 1; +θ for −1); the pitch points divide the centre distance in the tooth ratio, the
    flanks are involutes through the reference-circle thickness."""
    zs, zp, zr = stage["sun"][0], stage["planet"][0], stage["ring"][0]
    xp, m = stage["planet"][1], stage["m"]
    if stage["ring"][2]:
        spec = _stage(stage, r_c=stage["a"])
        spec["planetary"][0]["sun_sense"] = sense
        st = train_from_mapping(spec).stages[0]
        assert train_from_mapping(train_from_mapping(spec).as_dict()).stages[0].ring_sun_phase == st.ring_sun_phase
        r_c = stage["a"]
    else:                                          # standard gears: the usual closed form
        spec = _stage(stage)
        spec["planetary"][0]["sun_sense"] = sense
        for side in ("sun", "ring"):
            g = spec["planetary"][0]["meshes"][side]["geometry"]
            for key in [k for k in g if "diameter" in k]:
                del g[key]
        st = train_from_mapping(spec).stages[0]
        r_c = st.r_carrier
    alpha = math.radians(20.0)
    r_ref = zp * m / 2
    r_b = r_ref * math.cos(alpha)
    half = (math.pi / 2 + 2 * xp * math.tan(alpha)) / zp       # s/(2r) at the reference circle
    r_sun_pitch, r_ring_pitch = r_c * zp / (zs + zp), r_c * zp / (zr - zp)
    beta_sun = -_flank_angle(r_b, r_ref, half, +1, r_sun_pitch)                  # + flank at angle 0
    beta_ring = math.pi - _flank_angle(r_b, r_ref, half, -1, r_ring_pitch)       # − flank at angle π
    pitch = 2 * math.pi / zp
    lag = ((sense * (beta_sun - beta_ring)) % pitch) / pitch
    assert min(abs(lag - st.ring_sun_phase), 1 - abs(lag - st.ring_sun_phase)) < 1e-9
    if not stage["ring"][2]:
        assert st.ring_sun_phase == ((zp + 1) / 2) % 1


# ----------------------------------------------------------------------------- helical stiffness
def _contact_length(tau, eps_a, eps_b):
    """Total length of the contact lines (in face widths) at mesh phase τ, exactly: the lines of pair k
    sit at transverse position τ + k + ε_β (1/2 − w) over the face w ∈ [0, 1], inside [0, ε_α)."""
    total = np.zeros_like(tau)
    for k in range(-int(eps_a + eps_b) - 3, int(eps_a + eps_b) + 3):
        p0 = tau + k + eps_b / 2                   # position at w = 0; falls by ε_β across the face
        lo = np.clip((p0 - eps_a) / eps_b, 0.0, 1.0)
        hi = np.clip(p0 / eps_b, 0.0, 1.0)
        total += hi - lo
    return total


@pytest.mark.parametrize("eps_a, eps_b", [(1.4627, 1.4213), (1.62, 0.37), (1.2, 2.9), (1.55, 1e-7)])
def test_helical_wave_is_the_fourier_series_of_the_contact_lines(eps_a, eps_b):
    km_var = 0.6
    tau = np.arange(8192) / 8192
    length = _contact_length(tau, eps_a, eps_b)
    assert length.mean() == pytest.approx(eps_a, rel=1e-3 if eps_b < 1e-3 else 1e-6)
    wave = km_var * eps_a * (length / length.mean() - 1.0)          # k/k_m − 1
    coeffs = 2 * np.fft.rfft(wave) / tau.size
    terms = {n: (a, psi) for n, a, psi in helical_stiffness_harmonics(eps_a, eps_b, km_var, orders=12)}
    for n in range(1, 13):
        a, psi = terms.get(n, (0.0, 0.0))
        # k/k_m − 1 = −Σ k_n cos(2π n τ + ψ_n): complex coefficient −k_n e^{iψ_n}
        assert abs(coeffs[n] - (-a * np.exp(1j * psi))) < (2e-3 if eps_b < 1e-3 else 1e-6) * km_var


def test_whole_number_overlap_ratio_has_no_wave_and_a_helical_mesh_gets_the_smooth_one():
    assert helical_stiffness_harmonics(1.5, 2.0, 0.6) == ()
    spec = {"bodies": {"pinion": {"inertia": 2.55}, "wheel": {"inertia": 424.0}},
            "shafts": [{"between": ["wheel", "ground"], "k": 1e9, "c": 1e4}, {"between": ["pinion", "ground"], "k": 1e7, "c": 1e3}],
            "meshes": [{"name": "hss", "driver": "wheel", "driven": "pinion", "z_driver": 95, "z_driven": 24, "cm": 8e4,
                        "backlash_m": 2.6e-4, "em": 0.0, "er": 6e-6,
                        "geometry": {"module_mm": 14, "helix_angle_deg": 10, "face_width_mm": 360, "centre_distance_mm": 861,
                                     "x_driver": 0.669, "x_driven": 0.48, "tip_diameter_driver_mm": 1395.372,
                                     "tip_diameter_driven_mm": 380.751, "root_diameter_driver_mm": 1334.248,
                                     "root_diameter_driven_mm": 319.627}}],
            "torques": {"wheel": 1e5, "pinion": -2.53e4}, "speed": {"body": "pinion", "rpm": 1165.9}}
    mesh = train_from_mapping(spec).meshes[0]
    g = mesh_parameters(24, 95, module_m=0.014, face_width_m=0.36, x1=0.48, x2=0.669, helix_angle_deg=10,
                        centre_distance_m=0.861, tip_diameter1_m=0.380751, tip_diameter2_m=1.395372,
                        root_diameter1_m=0.319627, root_diameter2_m=1.334248)
    assert g.overlap_ratio == pytest.approx(0.36 * math.sin(math.radians(10)) / (math.pi * 0.014), rel=1e-14)
    assert mesh.km_var == 0.0 and mesh.km == pytest.approx(g.km_N_m, rel=1e-14)
    assert mesh.km_harmonics == helical_stiffness_harmonics(g.contact_ratio, g.overlap_ratio, g.km_var)
    again = train_from_mapping(train_from_mapping(spec).as_dict()).meshes[0]
    assert again.km_harmonics == mesh.km_harmonics


def test_case_json_gives_each_geometry_mesh_its_geometry(tmp_path):
    """``case --train --json``: every mesh with a geometry block has ``geometry`` with exactly the
    documented keys, the numbers of ``mesh_parameters`` for the same gears; a typed mesh has none."""
    import contextlib
    import io
    import json

    import yaml

    from gearstudy import cli
    from gearstudy.analysis.sanity import GEOMETRY_JSON_KEYS

    spec = _stage(S1, r_c=S1["a"])
    spec["bodies"]["out"] = {"inertia": 10.0}
    spec["meshes"] = [{"name": "typed", "driver": "sun", "driven": "out", "z_driver": 40, "z_driven": 20,
                       "rb_driver": 0.4, "rb_driven": 0.2, "km": 1e9, "cm": 1e3, "backlash_m": 1e-4, "em": 0.0,
                       "er": 0.0}]
    spec["shafts"].append({"between": ["out", "ground"], "k": 1e6, "c": 10.0})
    path = tmp_path / "stage.yaml"
    path.write_text(yaml.safe_dump(spec), encoding="utf-8")
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert cli.main(["case", "--train", str(path), "--json", "--no-lyapunov"]) in (0, 4)
    meshes = {m["name"]: m for m in json.loads(out.getvalue())["meshes"]}
    assert "geometry" not in meshes["typed"]
    for name, expected in (("ps.sun-p2", _pair(S1, "sun", "planet")), ("ps.ring-p3", _pair(S1, "planet", "ring", True))):
        geometry = meshes[name]["geometry"]
        assert tuple(geometry) == GEOMETRY_JSON_KEYS
        for key in GEOMETRY_JSON_KEYS:
            assert geometry[key] == pytest.approx(getattr(expected, key), rel=1e-12), (name, key)


def test_a_helical_mesh_can_take_the_rectangular_iso_wave_instead():
    spec = {"bodies": {"pinion": {"inertia": 2.55}, "wheel": {"inertia": 424.0}},
            "shafts": [{"between": ["wheel", "ground"], "k": 1e9, "c": 1e4}],
            "meshes": [{"name": "hss", "driver": "pinion", "driven": "wheel", "z_driver": 24, "z_driven": 95, "cm": 8e4,
                        "backlash_m": 2.6e-4, "em": 0.0, "er": 6e-6,
                        "geometry": {"module_mm": 14, "helix_angle_deg": 10, "face_width_mm": 360,
                                     "stiffness_wave": "rectangular"}}],
            "speed": {"body": "pinion", "rpm": 1165.9}}
    mesh = train_from_mapping(spec).meshes[0]
    g = mesh_parameters(24, 95, module_m=0.014, face_width_m=0.36, helix_angle_deg=10)
    assert mesh.km_harmonics == () and mesh.km_var == pytest.approx(g.km_var, rel=1e-14)
    assert train_from_mapping(train_from_mapping(spec).as_dict()).meshes[0].km_var == mesh.km_var
    spec["meshes"][0]["geometry"]["stiffness_wave"] = "smooth"
    with pytest.raises(InputError, match=r"geometry\.stiffness_wave = 'smooth': allowed contact_lines, rectangular"):
        train_from_mapping(spec)


def test_static_load_of_the_shipped_shifted_stage_is_the_torque_balance():
    """config/trains/shifted_planetary.yaml: each planet's sun and ring meshes carry the same force,
    the carrier torque over N (rb_sun + rb_ring) (a planet's torque balance; the carrier's lever arms
    rb_s + rb_p and rb_r − rb_p of a shifted stage differ, their sum does not), though the two meshes'
    stiffness waves differ (the panel once took the mean k_m with the two-pair δ: 257 against 287 kN)."""
    from pathlib import Path

    from gearstudy.analysis import sanity
    from gearstudy.gearbox.train_file import load_train

    train = load_train(Path(__file__).resolve().parents[1] / "config" / "trains" / "shifted_planetary.yaml")
    st = train.stages[0]
    expected = -dict(train.torques)["carrier"] / (st.n_planets * (st.rb_sun + st.rb_ring))
    for row in sanity.train_panel(train)["static_load"]:
        assert row["flank"] == "drive" and row["force_N"] == pytest.approx(expected, rel=1e-9), row
