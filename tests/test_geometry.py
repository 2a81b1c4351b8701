"""Gear-pair geometry and ISO 6336-1 Method B mesh stiffness (gearstudy.gearbox.geometry), checked
against things the module did not compute.

Oracles:
* the closed-form transverse contact ratio of standard gears (x = 0, h_a* = 1);
* for profile-shifted and internal pairs, a construction written out here: the working pressure
  angle from the zero-backlash condition on tooth thicknesses (solved with brentq, not the
  involute-function formula of the module), and the path of contact from intersecting the line
  of action with the tip circles in coordinates;
* a hand calculation of a ring-planet pair (numbers written out below);
* ISO/TR 6336-30:2017 Annex A, example 1 (single helical, case carburized) reference values, as
  transcribed in gfsReboucas/Drivetrain (MATISO_6336.m, example_01): z_n1 = 18.905,
  z_n2 = 114.543, c'_th = 17.85584, c' = 12.37047, c_γα = 17.46485 N/(mm·µm);
* the Method B formulas written out term by term for two other pairs with profile shift;
* the package's own stiffness wave (gearstudy.gearbox.model.mesh_stiffness_N_m) averaged over a mesh
  period.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from gearstudy.gearbox.geometry import face_width_for_km, km_from_geometry, mesh_parameters
from gearstudy.gearbox.model import mesh_stiffness_N_m
from gearstudy.gearbox.params import GearPair

PAPER = dict(z1=25, z2=98, module_m=6.5e-3)


def inv(a):
    return math.tan(a) - a


# ----------------------------------------------------------------------------- geometry
@pytest.mark.parametrize("z1, z2, m, alpha_deg", [(25, 98, 6.5e-3, 20.0), (17, 40, 1e-3, 20.0),
                                                  (30, 31, 3e-3, 25.0)])
def test_standard_pair_base_radii_and_contact_ratio_closed_form(z1, z2, m, alpha_deg):
    """x = 0, h_a* = 1: ε_α = [√((z1+2)² − (z1 cos α)²) + √((z2+2)² − (z2 cos α)²) − (z1+z2) sin α]
    / (2π cos α), r_b = z m cos α / 2."""
    a = math.radians(alpha_deg)
    closed = (math.sqrt((z1 + 2) ** 2 - (z1 * math.cos(a)) ** 2) + math.sqrt((z2 + 2) ** 2 - (z2 * math.cos(a)) ** 2)
              - (z1 + z2) * math.sin(a)) / (2 * math.pi * math.cos(a))
    g = mesh_parameters(z1, z2, module_m=m, face_width_m=0.01, pressure_angle_deg=alpha_deg)
    assert g.rb1_m == pytest.approx(z1 * m * math.cos(a) / 2, rel=1e-14)
    assert g.rb2_m == pytest.approx(z2 * m * math.cos(a) / 2, rel=1e-14)
    assert g.contact_ratio == pytest.approx(closed, rel=1e-12)
    assert g.centre_distance_m == pytest.approx(m * (z1 + z2) / 2, rel=1e-12)
    assert g.working_pressure_angle_deg == pytest.approx(alpha_deg, abs=1e-9)


def _tooth_half_angle(s_over_2r, inv_ref, phi, ring=False):
    """Half the angular tooth thickness at the radius where the profile angle is phi."""
    return s_over_2r - inv_ref + inv(phi) if ring else s_over_2r + inv_ref - inv(phi)


def _constructed(z1, z2, m, alpha_deg, x1, x2, internal=False):
    """(α_w, a_w, ε_α) of a spur pair from first principles (zero backlash, line of action)."""
    a = math.radians(alpha_deg)
    r1, r2 = z1 * m / 2, z2 * m / 2
    rb1, rb2 = r1 * math.cos(a), r2 * math.cos(a)
    s1 = m * (math.pi / 2 + 2 * x1 * math.tan(a))     # reference tooth thicknesses
    s2 = m * (math.pi / 2 + 2 * x2 * math.tan(a))     # (ring: ISO 21771 sign, + thickens)

    def backlash(phi):   # circular backlash at the working pitch circles, over r_w1
        # external: s_w1 + s_w2 = p_w; internal: the pinion tooth fills the ring's space,
        # s_w1 = p_w − s_w2; both read 2ψ1 r_w1 + 2ψ2 r_w2 = 2π r_w1/z1, r_w2/r_w1 = z2/z1
        psi1 = _tooth_half_angle(s1 / (2 * r1), inv(a), phi)
        psi2 = _tooth_half_angle(s2 / (2 * r2), inv(a), phi, ring=internal)
        return 2 * math.pi / z1 - 2 * psi1 - 2 * psi2 * z2 / z1

    phi_w = brentq(backlash, math.radians(1.0), math.radians(60.0), xtol=1e-15)
    rw1, rw2 = rb1 / math.cos(phi_w), rb2 / math.cos(phi_w)
    ra1 = r1 + m * (1 + x1)
    if internal:
        a_w = rw2 - rw1
        ra2 = r2 - m * (1 + x2)
        O1, O2 = np.array([a_w, 0.0]), np.array([0.0, 0.0])   # pinion inside the ring
    else:
        a_w = rw1 + rw2
        ra2 = r2 + m * (1 + x2)
        O1, O2 = np.array([0.0, 0.0]), np.array([a_w, 0.0])
    C = O1 + np.array([rw1, 0.0])                  # pitch point
    u = np.array([math.sin(phi_w), math.cos(phi_w)])   # line of action C + s u

    def hits(O, R):   # parameters s where the line crosses the circle (O, R)
        d = C - O
        return np.roots([1.0, 2 * d @ u, d @ d - R * R]).real

    s_T1, s_T2 = -(C - O1) @ u, -(C - O2) @ u     # feet of the perpendiculars = tangency points
    assert math.isclose(np.linalg.norm(C + s_T1 * u - O1), rb1, rel_tol=1e-12)
    assert math.isclose(np.linalg.norm(C + s_T2 * u - O2), rb2, rel_tol=1e-12)
    s_end = max(hits(O1, ra1))                     # pinion tip, beyond C
    s_start = max(hits(O2, ra2)) if internal else min(hits(O2, ra2))   # gear-2 tip, before C
    assert s_start < 0 < s_end
    if internal:    # on the line: T2, T1, start (ring tip), C, end (pinion tip)
        assert s_T2 < s_T1 < s_start
    else:           # T1, start (gear tip), C, end (pinion tip), T2
        assert s_T1 < s_start and s_end < s_T2
    return math.degrees(phi_w), a_w, (s_end - s_start) / (math.pi * m * math.cos(a))


@pytest.mark.parametrize("z1, z2, m, x1, x2", [(19, 60, 4e-3, 0.4, 0.1), (14, 33, 2e-3, 0.5, -0.2),
                                               (25, 98, 6.5e-3, 0.3, 0.3)])
def test_profile_shifted_external_pair_against_a_construction(z1, z2, m, x1, x2):
    alpha_w, a_w, eps = _constructed(z1, z2, m, 20.0, x1, x2)
    g = mesh_parameters(z1, z2, module_m=m, face_width_m=0.01, x1=x1, x2=x2)
    assert g.working_pressure_angle_deg == pytest.approx(alpha_w, abs=1e-9)
    assert g.centre_distance_m == pytest.approx(a_w, rel=1e-12)
    assert g.contact_ratio == pytest.approx(eps, rel=1e-10)
    assert (g.ra1_m, g.ra2_m) == pytest.approx((z1 * m / 2 + m * (1 + x1), z2 * m / 2 + m * (1 + x2)), rel=1e-14)


@pytest.mark.parametrize("z1, z2, m, x1, x2", [(20, 70, 2e-3, 0.0, 0.0), (18, 61, 3e-3, 0.3, 0.2),
                                               (21, 75, 5e-3, 0.2, -0.1)])
def test_internal_pair_against_a_construction(z1, z2, m, x1, x2):
    alpha_w, a_w, eps = _constructed(z1, z2, m, 20.0, x1, x2, internal=True)
    g = mesh_parameters(z1, z2, module_m=m, face_width_m=0.02, x1=x1, x2=x2, internal=True)
    assert g.working_pressure_angle_deg == pytest.approx(alpha_w, abs=1e-9)
    assert g.centre_distance_m == pytest.approx(a_w, rel=1e-12)
    assert g.contact_ratio == pytest.approx(eps, rel=1e-10)


def test_internal_ring_planet_pair_by_hand():
    """Planet z1 = 20 in a ring z2 = 70, m = 2 mm, α = 20°, x = 0, h_a* = 1 (mm):
    r_b1 = 20 cos 20° = 18.79385, r_a1 = 22;  r_b2 = 70 cos 20° = 65.77848, r_a2 = 68;  a = 50;
    √(22² − 18.79385²) = 11.43639,  √(68² − 65.77848²) = 17.23923,  a sin 20° = 17.10101,
    g_α = 11.43639 − 17.23923 + 17.10101 = 11.29817,  p_b = 2π cos 20° = 5.90426,
    ε_α = 11.29817/5.90426 = 1.91356 (internal-gear form: the ring's tip term is subtracted, a_w sin α_w added)."""
    g = mesh_parameters(20, 70, module_m=2e-3, face_width_m=0.02, internal=True)
    assert g.rb1_m * 1e3 == pytest.approx(18.79385, abs=1e-5)
    assert g.rb2_m * 1e3 == pytest.approx(65.77848, abs=1e-5)
    assert g.ra2_m * 1e3 == pytest.approx(68.0, abs=1e-12)
    assert g.centre_distance_m * 1e3 == pytest.approx(50.0, abs=1e-12)
    assert g.path_of_contact_m * 1e3 == pytest.approx(11.29817, abs=1e-5)
    assert g.contact_ratio == pytest.approx(1.91356, abs=1e-5)
    # ISO 6336-1: z_n2 = ∞ for the ring, so q' = C1 + C2/z1 (x = 0)
    assert g.zn2 == math.inf
    assert g.c_th_N_per_mm_um == pytest.approx(1 / (0.04723 + 0.15551 / 20), rel=1e-12)


# ----------------------------------------------------------------------------- ISO 6336 stiffness
def test_iso_tr_6336_30_example_1():
    """ISO/TR 6336-30:2017 Annex A example 1: m_n = 8 mm, z = 17/103, α_n = 20°, β = 15.8°,
    x = 0.145/0, b = 100 mm, a_w = 500 mm, basic rack h_aP = 1 m_n, h_fP = 1.4 m_n (→ C_B = 0.9),
    F_t/b = 1273 N/mm (no low-load correction)."""
    g = mesh_parameters(17, 103, module_m=8e-3, face_width_m=0.1, x1=0.145, x2=0.0, helix_angle_deg=15.8,
                        dedendum_coef=1.4, centre_distance_m=0.5, specific_load_n_per_mm=1273.5)
    assert g.zn1 == pytest.approx(18.905, abs=5e-4)
    assert g.zn2 == pytest.approx(114.543, abs=5e-4)
    assert g.c_th_N_per_mm_um == pytest.approx(17.85584, abs=1e-5)
    assert g.c_prime_N_per_mm_um == pytest.approx(12.37047, abs=1e-5)
    # c_γα = c'(0.75 ε_α + 0.25): our ε_α from d_a = d + 2 m_n(1 + x) is 1.54934; the example's
    # c_γα/c' implies 1.54909 (its tip diameters are not in the transcription): 0.013 % apart.
    assert g.c_gamma_alpha_N_per_mm_um == pytest.approx(17.46485, rel=2e-4)
    assert g.load_factor == 1.0


def test_iso_tr_6336_30_example_1_with_the_wheel_named_first():
    """Gear 1 of ISO 6336's q′ is the pinion whichever gear is named first (or drives): the same
    example with the 103-tooth wheel as gear 1 gives the example's c′_th and c′ (the old code took
    the first-named gear as ISO's gear 1: c′_th 16.63, −6.9 %)."""
    g = mesh_parameters(103, 17, module_m=8e-3, face_width_m=0.1, x1=0.0, x2=0.145, helix_angle_deg=15.8,
                        dedendum_coef=1.4, centre_distance_m=0.5, specific_load_n_per_mm=1273.5)
    assert (g.zn1, g.zn2) == pytest.approx((114.543, 18.905), abs=5e-4)   # reported in the order given
    assert g.c_th_N_per_mm_um == pytest.approx(17.85584, abs=1e-5)
    assert g.c_prime_N_per_mm_um == pytest.approx(12.37047, abs=1e-5)


def test_the_stiffness_does_not_depend_on_which_gear_is_named_first():
    """k_m, c′ and c_γα over many external pairs, spur and helical, shifted, both orders: equal to
    rounding, and equal to q′ written out with the pinion (fewer teeth) as ISO's gear 1."""
    rng = np.random.default_rng(30)
    checked = 0
    while checked < 200:
        z1, z2 = (int(z) for z in rng.integers(14, 120, size=2))
        x1, x2 = (float(x) for x in rng.uniform(-0.3, 0.8, size=2))
        beta_deg = float(rng.choice([0.0, rng.uniform(5.0, 30.0)]))
        common = dict(module_m=float(rng.uniform(2e-3, 2e-2)), face_width_m=0.05, helix_angle_deg=beta_deg)
        try:
            a = mesh_parameters(z1, z2, x1=x1, x2=x2, **common)
        except ValueError:        # interference, pointed teeth, ε_α <= 1: not this test's subject
            continue
        b = mesh_parameters(z2, z1, x1=x2, x2=x1, **common)
        for key in ("km_N_m", "c_prime_N_per_mm_um", "c_gamma_alpha_N_per_mm_um", "contact_ratio", "q_prime_mm_um_per_N"):
            assert getattr(b, key) == pytest.approx(getattr(a, key), rel=1e-12), (z1, z2, key)
        (zp, xp), (zw, xw) = sorted([(a.zn1, x1), (a.zn2, x2)])
        q = (0.04723 + 0.15551 / zp + 0.25791 / zw - 0.00635 * xp - 0.11654 * xp / zp - 0.00193 * xw
             - 0.24188 * xw / zw + 0.00529 * xp ** 2 + 0.00182 * xw ** 2)
        assert a.q_prime_mm_um_per_N == pytest.approx(q, rel=1e-13)
        checked += 1


@pytest.mark.parametrize("z1, z2, m, x1, x2, beta_deg, h_fP, alpha_deg", [
    (19, 60, 4e-3, 0.4, 0.1, 0.0, 1.25, 20.0),
    (23, 71, 3e-3, 0.25, -0.15, 12.0, 1.25, 20.0),
    (31, 47, 5e-3, -0.2, 0.3, 0.0, 1.2, 22.5),
])
def test_method_b_written_out_term_by_term(z1, z2, m, x1, x2, beta_deg, h_fP, alpha_deg):
    beta, an = math.radians(beta_deg), math.radians(alpha_deg)
    beta_b = math.asin(math.sin(beta) * math.cos(an))
    zn1 = z1 / (math.cos(beta_b) ** 2 * math.cos(beta))
    zn2 = z2 / (math.cos(beta_b) ** 2 * math.cos(beta))
    q = (0.04723 + 0.15551 / zn1 + 0.25791 / zn2 - 0.00635 * x1 - 0.11654 * x1 / zn1 - 0.00193 * x2
         - 0.24188 * x2 / zn2 + 0.00529 * x1 ** 2 + 0.00182 * x2 ** 2)
    C_B = (1 + 0.5 * (1.2 - h_fP)) * (1 - 0.02 * (20 - alpha_deg))
    c_prime = (1 / q) * 0.8 * 1.0 * C_B * math.cos(beta)
    g = mesh_parameters(z1, z2, module_m=m, face_width_m=0.03, x1=x1, x2=x2, helix_angle_deg=beta_deg,
                        dedendum_coef=h_fP, pressure_angle_deg=alpha_deg)
    assert g.q_prime_mm_um_per_N == pytest.approx(q, rel=1e-13)
    assert g.c_prime_N_per_mm_um == pytest.approx(c_prime, rel=1e-13)
    assert g.c_gamma_alpha_N_per_mm_um == pytest.approx(c_prime * (0.75 * g.contact_ratio + 0.25), rel=1e-13)
    # k_m = c_γα [N/(mm·µm)] × b [mm] = N/µm; × 1e6 → N/m
    assert g.km_N_m == pytest.approx(g.c_gamma_alpha_N_per_mm_um * 30.0 * 1e6, rel=1e-13)


def test_material_blank_and_low_load_corrections():
    base = mesh_parameters(**PAPER, face_width_m=0.02)
    aluminium_bronze = mesh_parameters(**PAPER, face_width_m=0.02, youngs_modulus_pa=1.03e11)
    assert aluminium_bronze.c_prime_N_per_mm_um == pytest.approx(base.c_prime_N_per_mm_um / 2, rel=1e-13)
    webbed = mesh_parameters(**PAPER, face_width_m=0.02, gear_blank_factor=0.9)
    assert webbed.km_N_m == pytest.approx(0.9 * base.km_N_m, rel=1e-13)
    light = mesh_parameters(**PAPER, face_width_m=0.02, specific_load_n_per_mm=50.0)
    assert light.c_prime_N_per_mm_um == pytest.approx(base.c_prime_N_per_mm_um * 0.5 ** 0.25, rel=1e-13)
    assert mesh_parameters(**PAPER, face_width_m=0.02, specific_load_n_per_mm=150.0).load_factor == 1.0


# ----------------------------------------------------------------------------- the paper's pair
def test_papers_pair_contact_ratio_stiffness_and_face_width():
    """z = 25/98, m = 6.5 mm, α = 20°, x = 0, standard addendum: ε_α = 1.731, c' = 13.91 and
    c_γα = 21.53 N/(mm·µm) (≈ 22), so k_m = 6e6 N/m needs a face width of only 0.2786 mm."""
    g = mesh_parameters(**PAPER, face_width_m=0.02)
    assert g.contact_ratio == pytest.approx(1.73096, abs=1e-5)
    assert g.c_th_N_per_mm_um == pytest.approx(1 / (0.04723 + 0.15551 / 25 + 0.25791 / 98), rel=1e-13)
    assert g.c_prime_N_per_mm_um == pytest.approx(13.9082, abs=1e-4)
    assert g.c_gamma_alpha_N_per_mm_um == pytest.approx(21.5329, abs=1e-4)
    b = face_width_for_km(6e6, **PAPER)
    assert b == pytest.approx(2.78644e-4, rel=1e-5)
    assert 0.27e-3 < b < 0.30e-3
    # the paper's base radii (0.1 m, 0.4 m) are not those of this geometry
    assert (g.rb1_m, g.rb2_m) == pytest.approx((0.0763500, 0.2992921), abs=1e-7)


@pytest.mark.parametrize("b", [2.786e-4, 0.01, 0.137])
@pytest.mark.parametrize("geometry", [PAPER, dict(z1=23, z2=71, module_m=3e-3, x1=0.25, x2=-0.15, helix_angle_deg=12.0),
                                      dict(z1=20, z2=70, module_m=2e-3, internal=True, x1=0.1, x2=0.1)])
def test_face_width_round_trip(b, geometry):
    km = km_from_geometry(face_width_m=b, **geometry)
    assert face_width_for_km(km, **geometry) == pytest.approx(b, rel=1e-14)


# ----------------------------------------------------------------------------- the wave
@pytest.mark.parametrize("geometry", [PAPER, dict(z1=19, z2=60, module_m=4e-3, x1=0.4, x2=0.1),
                                      dict(z1=18, z2=61, module_m=3e-3, x1=0.3, x2=0.2, internal=True)])
def test_wave_mean_is_c_gamma_alpha_b_and_one_pair_level_is_c_prime_b(geometry):
    b = 0.025
    g = mesh_parameters(face_width_m=b, **geometry)
    assert 1 < g.contact_ratio < 2
    cga, cp = g.c_gamma_alpha_N_per_mm_um * b * 1e9, g.c_prime_N_per_mm_um * b * 1e9
    # the package's own wave, sampled uniformly over one mesh period
    pair = GearPair().replace(**g.gear_pair_overrides())
    n = 200_000
    t = (np.arange(n) + 0.5) / n * pair.mesh_period_s
    k = mesh_stiffness_N_m(pair, t)
    assert k.mean() == pytest.approx(cga, rel=2e-5)          # sampling error ≤ 1/n of the jump
    assert k.min() == pytest.approx(cp, rel=1e-12)            # one pair: c' b
    assert k.max() == pytest.approx(1.75 * cp, rel=1e-12)     # two pairs: 1.75 c' b (ISO's 0.75 ε + 0.25)
    assert np.mean(k > 0.5 * (k.min() + k.max())) == pytest.approx(g.contact_ratio - 1, abs=1e-5)
    assert (g.k_one_pair_N_m, g.km_N_m) == pytest.approx((cp, cga), rel=1e-13)
    assert g.km_var == pytest.approx((1 - cp / cga) / (g.contact_ratio - 1), rel=1e-13)


def test_high_contact_ratio_has_no_two_pair_wave():
    g = mesh_parameters(40, 120, module_m=2e-3, face_width_m=0.01, pressure_angle_deg=14.5, addendum_coef=1.2,
                        dedendum_coef=1.45)
    assert g.contact_ratio > 2 and math.isnan(g.km_var) and math.isnan(g.k_two_pair_N_m)
    assert g.km_N_m == pytest.approx(g.c_prime_N_per_mm_um * (0.75 * g.contact_ratio + 0.25) * 1e7, rel=1e-13)
    with pytest.raises(ValueError, match=r"^geometry\.contact_ratio = 2\.\d+ is out of range: allowed > 1 and < 2"):
        g.gear_pair_overrides()


# ----------------------------------------------------------------------------- bad inputs
@pytest.mark.parametrize("changes, message", [
    (dict(module_m=-1), r"geometry\.module_m = -1 is out of range: allowed > 0 m$"),
    (dict(module_m=0.0), r"geometry\.module_m = 0 is out of range: allowed > 0 m$"),
    (dict(face_width_m=0.0), r"geometry\.face_width_m = 0 is out of range: allowed > 0 m$"),
    (dict(z1=4), r"geometry\.z1 = 4 is out of range: allowed >= 6 teeth$"),
    (dict(z1=25.5), r"geometry\.z1 must be a whole number"),
    (dict(z2=-98), r"geometry\.z2 = -98 is out of range: allowed >= 6 teeth \(an internal gear \(ring\) is internal=True"),
    (dict(z2=20, internal=True), r"geometry\.z2 = 20 is out of range: allowed > 25 teeth"),
    (dict(pressure_angle_deg=50.0), r"geometry\.pressure_angle_deg = 50 is out of range: allowed > 0 and < 45 deg"),
    (dict(x1=1.5, x2=0.8), r"geometry\.x1 \+ x2 = 2\.3 is out of range: allowed >= -0\.5 and <= 2 \(ISO 6336-1"),
    (dict(x1=math.nan), r"geometry\.x1 must be finite"),
    (dict(youngs_modulus_pa=0.0), r"geometry\.youngs_modulus_pa = 0 is out of range: allowed > 0 Pa"),
    (dict(poisson=0.5), r"geometry\.poisson = 0\.5 is out of range: allowed >= 0 and < 0\.5$"),
    (dict(helix_angle_deg=-10.0), r"geometry\.helix_angle_deg = -10 is out of range: allowed >= 0 and < 45 deg"),
    (dict(gear_blank_factor=1.2), r"geometry\.gear_blank_factor = 1\.2 is out of range: allowed > 0 and <= 1$"),
    (dict(centre_distance_m=0.3995), r"geometry\.centre_distance_m = 0\.3995 is out of range: allowed >= 0\.399746 m \(the zero-backlash centre "
     r"distance of x1, x2, 0\.39975 m, less 1e-05"),
    (dict(addendum_coef=0.3), r"geometry\.contact_ratio = 0\.\d+ is out of range: allowed > 1 \(the gears do not mesh"),
    (dict(z1=6, x1=0.6), r"geometry\.ra\d_m = .* is out of range: allowed < .* m \(pointed tooth"),
    (dict(z1=12, z2=98), r"geometry\.ra2_m = 0\.325 is out of range: allowed <= 0\.3\d+ m \(involute interference"),
    (dict(addendum_coef=1.3), r"geometry\.ra\d_m = .* is out of range: allowed <= .* m \(tip-root clearance\)$"),
    (dict(specific_load_n_per_mm=-5.0), r"geometry\.specific_load_n_per_mm = -5 is out of range: allowed > 0 N/mm"),
])
def test_bad_input_names_the_key_and_the_allowed_range(changes, message):
    args = {**dict(z1=25, z2=98, module_m=6.5e-3, face_width_m=0.02), **changes}
    with pytest.raises(ValueError, match="^" + message) as info:
        mesh_parameters(**args)
    assert "\n" not in str(info.value)


def test_bad_internal_inputs():
    with pytest.raises(ValueError, match=r"^geometry\.z2 = -70 is out of range: allowed > z1 = 20 teeth \(internal=True takes"):
        mesh_parameters(20, -70, module_m=2e-3, face_width_m=0.01, internal=True)
    with pytest.raises(ValueError, match=r"^geometry\.ra2_m = .* is out of range: allowed >= .* m \(involute interference"):
        mesh_parameters(10, 80, module_m=2e-3, face_width_m=0.01, internal=True)
    with pytest.raises(ValueError, match=r"^geometry\.ra2_m = 0\.028 is out of range: allowed > r_b2 = 0\.0281908 m \(the ring's tip"):
        mesh_parameters(20, 30, module_m=2e-3, face_width_m=0.01, internal=True)
    with pytest.raises(ValueError, match=r"^geometry\.internal must be True or False"):
        mesh_parameters(20, 70, module_m=2e-3, face_width_m=0.01, internal="yes")
    with pytest.raises(ValueError, match=r"^geometry\.km_N_m = 0 is out of range: allowed > 0 N/m$"):
        face_width_for_km(0.0, 25, 98, module_m=6.5e-3)


def test_the_module_imports_only_the_standard_library():
    import ast
    import pathlib

    import gearstudy.gearbox.geometry as geometry
    tree = ast.parse(pathlib.Path(geometry.__file__).read_text())
    imported = {alias.name.split(".")[0] for node in ast.walk(tree) if isinstance(node, ast.Import)
                for alias in node.names}
    imported |= {node.module.split(".")[0] for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)
                 and not node.module.startswith("gearstudy")}
    own = {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)
           and node.module.startswith("gearstudy")}
    assert imported <= {"__future__", "dataclasses", "math"}
    # the package's bad-input error and its range checker, themselves standard library only
    assert own <= {"gearstudy.core.errors", "gearstudy.core.checks"}


def test_pointed_tooth_limit_is_where_the_tip_thickness_vanishes():
    """s_a = d_a (s/d + inv α − inv α_a) (transverse tooth thickness at the tip) is zero at the
    allowed bound the error reports."""
    with pytest.raises(ValueError, match="pointed tooth") as info:
        mesh_parameters(6, 98, module_m=6.5e-3, face_width_m=0.02, x1=0.6)
    bound = float(str(info.value).split("allowed < ")[1].split(" m")[0])
    a = math.radians(20.0)
    r, rb = 6 * 6.5e-3 / 2, 6 * 6.5e-3 / 2 * math.cos(a)
    s = 6.5e-3 * (math.pi / 2 + 2 * 0.6 * math.tan(a))

    def tip_thickness(ra):
        return 2 * ra * (s / (2 * r) + inv(a) - inv(math.acos(rb / ra)))

    # the bound is printed to 6 digits (±5e-8 m) and ds_a/dr_a = −2 tan α_a ≈ −2.4 there
    assert abs(tip_thickness(bound)) < 2.5e-7
    assert tip_thickness(0.999 * bound) > 0 > tip_thickness(1.001 * bound)
