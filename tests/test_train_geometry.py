"""Geometry blocks in train files (issue 20 part 2), against calculations written out here:
the base radius r_b = z m cos α / 2 by hand, the transverse contact ratio of standard gears in
closed form, and ISO 6336-1 Method B c′ from the C1..C9 constants term by term (not through
gearstudy.gearbox.geometry, which the train code uses)."""
from __future__ import annotations

import copy
import math

import pytest
import yaml

from gearstudy.analysis import sanity
from gearstudy.core.errors import InputError
from gearstudy.gearbox.params import GearPair
from gearstudy.gearbox.train import pair_train
from gearstudy.gearbox.train_file import train_from_mapping

C = (0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182)  # mm·µm/N

BASE = """
bodies: {a: {inertia: 0.2}, b: {inertia: 40.0}}
shafts:
  - {between: [a, ground], k: 2.0e5, c: 500}
  - {between: [b, ground], k: 4.0e6, c: 500}
meshes:
  - {name: m, driver: a, driven: b, z_driver: 25, z_driven: 98, cm: 800, backlash_m: 2.0e-5, em: 2.0e-5, er: 3.0e-5,
     geometry: {module_mm: 6.5, face_width_mm: 40}}
torques: {a: 100}
speed: {body: a, rpm: 1500}
"""


def hand_base_radius(z, m, alpha_deg=20.0):
    return z * m * math.cos(math.radians(alpha_deg)) / 2.0


def hand_contact_ratio(z1, z2, alpha_deg=20.0):
    """Standard gears (x = 0, h_a* = 1): ε_α = [√((z1+2)² − (z1 cos α)²) + √((z2+2)² − (z2 cos α)²)
    − (z1+z2) sin α] / (2π cos α)."""
    a = math.radians(alpha_deg)
    return (math.sqrt((z1 + 2) ** 2 - (z1 * math.cos(a)) ** 2) + math.sqrt((z2 + 2) ** 2 - (z2 * math.cos(a)) ** 2)
            - (z1 + z2) * math.sin(a)) / (2 * math.pi * math.cos(a))


def hand_c_gamma_alpha(z1, z2, x1=0.0, x2=0.0, dedendum=1.25, alpha_deg=20.0, eps=None):
    """ISO 6336-1 Method B, spur, solid steel blanks: q′ from C1..C9, c′ = 0.8·C_B/q′,
    C_B = [1 + 0.5(1.2 − h_fP/m)][1 − 0.02(20° − α)], c_γα = c′(0.75 ε_α + 0.25), N/(mm·µm)."""
    q = (C[0] + C[1] / z1 + C[2] / z2 + C[3] * x1 + C[4] * x1 / z1 + C[5] * x2 + C[6] * x2 / z2 + C[7] * x1 ** 2
         + C[8] * x2 ** 2)
    c_b = (1 + 0.5 * (1.2 - dedendum)) * (1 - 0.02 * (20.0 - alpha_deg))
    c_prime = 0.8 * c_b / q
    return c_prime, c_prime * (0.75 * eps + 0.25)


def parse(text=BASE, **mesh_changes):
    data = yaml.safe_load(text)
    for k, v in mesh_changes.items():
        if v is None:
            data["meshes"][0].pop(k, None)
        else:
            data["meshes"][0][k] = v
    return train_from_mapping(data, source="t")


def test_geometry_gives_base_radii_contact_ratio_and_stiffness():
    m = parse().meshes[0]
    assert m.rb_driver == pytest.approx(hand_base_radius(25, 6.5e-3), rel=1e-13)
    assert m.rb_driven == pytest.approx(hand_base_radius(98, 6.5e-3), rel=1e-13)
    eps = hand_contact_ratio(25, 98)
    assert m.contact_ratio == pytest.approx(eps, rel=1e-12)
    c_prime, c_ga = hand_c_gamma_alpha(25, 98, eps=eps)
    # c_γα in N/(mm·µm) × b in mm = N/µm
    assert m.km == pytest.approx(c_ga * 40.0 * 1e6, rel=1e-12)
    # one-pair level c′b = k_m(1 − km_var(ε − 1))
    assert m.km * (1 - m.km_var * (eps - 1)) == pytest.approx(c_prime * 40.0 * 1e6, rel=1e-12)
    assert m.module_m == pytest.approx(6.5e-3, rel=1e-15)


def test_profile_shift_and_pressure_angle_enter_c_prime():
    geo = {"module_mm": 4.0, "face_width_mm": 30, "x_driver": 0.3, "x_driven": -0.1, "pressure_angle_deg": 22.5,
           "dedendum_coef": 1.4}
    m = parse(geometry=geo).meshes[0]
    c_prime, _ = hand_c_gamma_alpha(25, 98, 0.3, -0.1, 1.4, 22.5, eps=m.contact_ratio)
    assert m.km * (1 - m.km_var * (m.contact_ratio - 1)) == pytest.approx(c_prime * 30.0 * 1e6, rel=1e-12)
    assert m.rb_driver == pytest.approx(hand_base_radius(25, 4e-3, 22.5), rel=1e-13)  # shifts leave r_b alone


def test_youngs_modulus_scales_the_stiffness():
    m = parse().meshes[0]
    soft = parse(geometry={"module_mm": 6.5, "face_width_mm": 40, "youngs_modulus_Pa": 1.03e11}).meshes[0]
    assert soft.km == pytest.approx(m.km / 2, rel=1e-12)


def test_given_base_radii_must_agree_within_one_percent():
    ok = parse(rb_driver=hand_base_radius(25, 6.5e-3) * 1.009).meshes[0]
    assert ok.rb_driver == pytest.approx(hand_base_radius(25, 6.5e-3) * 1.009)
    with pytest.raises(InputError, match=r"meshes\[0\] \(m\)\.rb_driven = 0\.4 m disagrees .* z·m·cos α/2"):
        parse(rb_driven=0.4)


@pytest.mark.parametrize("geometry, match", [
    ({"module_mm": 6.5, "face_widht_mm": 40}, r"\(m\)\.geometry\.face_widht_mm: unknown geometry key: allowed module_mm"),
    ({"face_width_mm": 40}, r"geometry\.module_mm: missing"),
    ({"module_mm": -2}, r"geometry\.module_mm = -2 is out of range"),
    ({"module_mm": 6.5, "poisson": 0.7}, r"geometry\.poisson = 0\.7 is out of range"),
])
def test_bad_geometry_keys_are_one_line_errors(geometry, match):
    with pytest.raises(InputError, match=match) as err:
        parse(geometry=geometry)
    assert "\n" not in str(err.value)


def test_km_twice_and_km_missing_are_errors():
    with pytest.raises(InputError, match=r"\.km: given as well as geometry\.face_width_mm"):
        parse(km=6e6)
    with pytest.raises(InputError, match=r"\.km: missing .*face_width_mm"):
        parse(geometry={"module_mm": 6.5})


def test_round_trip_and_override():
    t = parse()
    again = train_from_mapping(t.as_dict(), source="t")
    assert again == t
    assert "geometry" in t.as_dict()["meshes"][0] and "km" not in t.as_dict()["meshes"][0]
    stiff = t.with_value("m.km", 2e9)
    d = stiff.as_dict()["meshes"][0]
    assert d["km"] == 2e9 and "face_width_mm" not in d["geometry"]
    assert train_from_mapping(stiff.as_dict(), source="t") == stiff


def test_planetary_laws_take_geometry_blocks():
    text = """
bodies: {sun: {inertia: 0.05}, carrier: {inertia: 2.0}}
shafts:
  - {between: [sun, ground], k: 0.0, c: 50}
  - {between: [carrier, ground], k: 1.0e6, c: 100}
planetary:
  - name: ps
    sun: {body: sun, z: 21}
    ring: {body: ground, z: 99}
    carrier: {body: carrier}
    planets: {n: 3, z: 39, inertia: 0.15, mass: 12.0}
    meshes:
      sun:  {cm: 4.0e3, backlash_m: 5.0e-5, em: 0.0, er: 2.0e-6, geometry: {module_mm: 5, face_width_mm: 60}}
      ring: {cm: 5.0e3, backlash_m: 5.0e-5, em: 0.0, er: 2.0e-6, geometry: {module_mm: 5, face_width_mm: 60}}
torques: {sun: 200}
speed: {body: sun, rpm: 1500}
"""
    t = train_from_mapping(yaml.safe_load(text), source="p")
    st = t.stages[0]
    assert st.rb_sun == pytest.approx(hand_base_radius(21, 5e-3), rel=1e-13)
    assert st.rb_ring == pytest.approx(hand_base_radius(99, 5e-3), rel=1e-13)
    assert st.rb_planet == pytest.approx(hand_base_radius(39, 5e-3), rel=1e-13)
    assert st.r_carrier == pytest.approx((21 + 39) * 5e-3 / 2, rel=1e-12)  # standard gears: a = m(z_s + z_p)/2
    eps = hand_contact_ratio(21, 39)
    assert st.sun_law.contact_ratio == pytest.approx(eps, rel=1e-12)
    _, c_ga = hand_c_gamma_alpha(21, 39, eps=eps)
    assert st.sun_law.km == pytest.approx(c_ga * 60.0 * 1e6, rel=1e-12)
    # the ring (internal): z_n2 = ∞, so q′ has no C3 term
    q = C[0] + C[1] / 39
    c_prime = 0.8 * (1 + 0.5 * (1.2 - 1.25)) / q
    assert st.ring_law.km == pytest.approx(c_prime * (0.75 * st.ring_law.contact_ratio + 0.25) * 60.0 * 1e6, rel=1e-12)
    # the wave's one-pair level is c′b, as on a parallel mesh; each planet's wave follows its mesh phasing
    c_prime_sun, _ = hand_c_gamma_alpha(21, 39, eps=eps)
    sun = st.sun_law
    assert sun.km * (1 - sun.km_var * (sun.contact_ratio - 1)) == pytest.approx(c_prime_sun * 60.0 * 1e6, rel=1e-12)
    ring = st.ring_law
    assert ring.km * (1 - ring.km_var * (ring.contact_ratio - 1)) == pytest.approx(c_prime * 60.0 * 1e6, rel=1e-12)
    lags = {m.name: m.km_lag for m in t.meshes}
    for row in st.phasing:
        assert lags[row["sun_mesh"]] == row["sun_phase"] and lags[row["ring_mesh"]] == row["ring_phase_total"]
    assert set(lags.values()) == {0.0}   # 21 sun and 99 ring teeth over 3 equally spaced planets: in phase
    assert train_from_mapping(t.as_dict(), source="p") == t
    bad = yaml.safe_load(text)
    bad["planetary"][0]["sun"]["rb"] = 0.06
    with pytest.raises(InputError, match=r"meshes\.sun\.rb_driver = 0\.06 m disagrees"):
        train_from_mapping(bad, source="p")
    bad = yaml.safe_load(text)
    bad["planetary"][0]["meshes"]["ring"]["geometry"]["tip"] = 1
    with pytest.raises(InputError, match=r"meshes\.ring\.geometry\.tip: unknown geometry key"):
        train_from_mapping(bad, source="p")


def test_sanity_panel_face_width_for_the_papers_pair():
    """k_m = 6e6 N/m on 25/98 teeth of module 6.5 mm: b = k_m / (c_γα·1e9) — about 0.28 mm."""
    panel = sanity.train_panel(pair_train(GearPair()))
    (row,) = panel["iso6336"]
    eps = hand_contact_ratio(25, 98)
    _, c_ga = hand_c_gamma_alpha(25, 98, eps=eps)
    assert row["km_source"] == "typed"
    assert row["face_width_m"] == pytest.approx(6e6 / (c_ga * 1e9), rel=1e-12)
    assert 0.27e-3 < row["face_width_m"] < 0.29e-3
    rows = {r["gear"]: r for r in panel["geometry"]}
    assert rows["driver"]["rb_standard_m"] == pytest.approx(hand_base_radius(25, 6.5e-3), rel=1e-13)
    assert rows["driver"]["rel_diff"] == pytest.approx(0.1 / hand_base_radius(25, 6.5e-3) - 1, rel=1e-12)
    assert any("face width of 0.279 mm" in w for w in panel["warnings"])
    assert "needs a face width of 0.2786 mm" in sanity.format_train_panel(panel)


def test_sanity_panel_module_without_face_width():
    t = parse(geometry={"module_mm": 6.5}, km=2e9)
    (row,) = sanity.train_panel(t)["iso6336"]
    assert row["km_source"] == "typed"
    eps = hand_contact_ratio(25, 98)
    _, c_ga = hand_c_gamma_alpha(25, 98, eps=eps)
    assert row["face_width_m"] == pytest.approx(2e9 / (c_ga * 1e9), rel=1e-12)
    full = sanity.train_panel(parse())["iso6336"][0]
    assert full["km_source"] == "geometry" and full["face_width_m"] == pytest.approx(0.04)
