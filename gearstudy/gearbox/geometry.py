"""Mesh parameters of an involute spur (or helical) gear pair from its geometry.

What
----
From the tooth numbers, module, pressure angle, face width, profile shifts and basic rack of
a cylindrical involute gear pair, this module computes what the package's mesh model needs:
the base radii, the transverse contact ratio ε_α, the mean mesh stiffness k_m and the two
levels of the package's rectangular stiffness wave (``contact_ratio``, ``km_var``; see
``gearstudy.reference.pair``): k_m(1 + km_var(2 − ε)) while two tooth pairs are in contact
(mesh-period fraction ε − 1) and k_m(1 − km_var(ε − 1)) with one pair (fraction 2 − ε).

Public API
----------
``mesh_parameters(z1, z2, *, module_m, face_width_m, ...) -> MeshGeometry`` (frozen dataclass,
fields listed on the class), ``km_from_geometry(z1, z2, *, module_m, face_width_m, ...) -> float``
(N/m), ``face_width_for_km(km_N_m, z1, z2, *, module_m, ...) -> float`` (m, the inverse).

Internal gears (ring–planet meshes): pass ``internal=True`` with ``z2`` = the ring's number of
teeth as a *positive* number; a negative ``z2`` is rejected.  Gear 1 is then the (external)
planet/pinion inside the ring.  The ring's profile-shift coefficient ``x2`` follows ISO 21771
(the convention ISO 6336 is built on): positive x2 thickens the ring's teeth at the reference
circle and moves its tip circle *towards* the axis, r_a2 = r2 − m_n(h_a* + x2).  (KHK and
some textbooks use the opposite sign for the ring.)

Formulas (SI inside; ISO stiffnesses in the standard's units N/(mm·µm))
------------------------------------------------------------------------
Geometry (ISO 21771 involute relations; z2 → −z2 for the ring):

* m_t = m_n / cos β,  tan α_t = tan α_n / cos β,  sin β_b = sin β cos α_n
* r = z m_t / 2,  r_b = r cos α_t,  r_a = r + m_n(h_a* + x) (ring: r − m_n(h_a* + x2)),
  r_f = r − m_n(h_f* − x) (ring: r + m_n(h_f* − x2)); no tip shortening is applied
* working pressure angle (zero backlash): inv α_wt = inv α_t + 2 tan α_n (x1 + x2)/(z1 + z2)
  (ring: z1 − z2), inv φ = tan φ − φ; centre distance a_w = a cos α_t / cos α_wt with
  a = m_t(z1 + z2)/2 (ring: m_t(z2 − z1)/2).  A given ``centre_distance_m`` (not below that
  zero-backlash value) instead sets cos α_wt = a cos α_t / a_w: the flanks then have backlash,
  the tips stay as above.
* transverse base pitch p_bt = π m_t cos α_t; transverse contact ratio ε_α = g_α / p_bt with the
  length of the path of contact
  external: g_α = √(r_a1² − r_b1²) + √(r_a2² − r_b2²) − a_w sin α_wt,
  internal: g_α = √(r_a1² − r_b1²) − √(r_a2² − r_b2²) + a_w sin α_wt;
  overlap ratio ε_β = b sin β / (π m_n) (reported, not used by c_γα).

Stiffness, ISO 6336-1 (2006 and 2019 editions), clause 9 "Tooth stiffness parameters c′ and
c_γ", Method B (the estimate for solid steel gears at the specific load F_t K_A / b ≥ 100 N/mm):

* virtual tooth numbers z_n = z / (cos² β_b cos β) (the form the ISO/TR 6336-30 worked example
  uses; the older approximation z/cos³ β differs by 1 % at β = 15.8°); ring: z_n2 = ∞
* q′ = C1 + C2/z_n1 + C3/z_n2 + C4 x1 + C5 x1/z_n1 + C6 x2 + C7 x2/z_n2 + C8 x1² + C9 x2²
  (mm·µm/N) with gear 1 the pinion (the gear with fewer teeth; a ring is never the pinion),
  whichever of the two is ``z1`` here and whichever drives: the regression is not symmetric, C1…C9 = 0.04723, 0.15551, 0.25791, −0.00635, −0.11654, −0.00193, −0.24188,
  0.00529, 0.00182 (the regression is stated for −0.5 ≤ x1 + x2 ≤ 2.0)
* c′_th = 1/q′, c′ = c′_th C_M C_R C_B cos β × (E/E_st) [× (F_t K_A/(b·100 N/mm))^0.25 below
  100 N/mm], C_M = 0.8, C_R = gear blank factor (1 for solid blanks),
  C_B = [1 + 0.5(1.2 − h_fP/m_n)]·[1 − 0.02(20° − α_Pn)] (same basic rack on both gears),
  E_st = 206 000 N/mm² (for two materials pass E = 2E1E2/(E1 + E2))
* c_γα = c′(0.75 ε_α + 0.25)   (the optional ≤ 10 % reduction of spur gears with ε_α < 1.2 is not
  applied)
* k_m = c_γα b: with c_γα in N/(mm·µm) and b in mm the product is N/µm = 1e6 N/m, so
  k_m [N/m] = c_γα × b[m] × 1e9.  k_m is linear in b, which makes ``face_width_for_km`` exact.

The stiffness wave (a model choice, not ISO): the package's wave has mean k_m and one-pair
level k_m(1 − km_var(ε − 1)).  Taking ε = ε_α, mean k_m = c_γα b and one-pair level = c′ b (the
stiffness of a single tooth pair) gives c′ b = c_γα b (1 − km_var(ε_α − 1)), so

    km_var = (1 − c′/c_γα)/(ε_α − 1),   two-pair level k_m(1 + km_var(2 − ε_α)).

With ISO's c_γα/c′ = 0.75 ε_α + 0.25 this is km_var = 0.75/(0.75 ε_α + 0.25) (0.43 … 0.75 for
1 < ε_α < 2) and the two-pair level is 1.75 c′ b: ISO's c_γα is exactly the mean of a wave with
c′ b for one pair and 1.75 c′ b for two pairs.  The wave needs 1 < ε_α < 2; for ε_α ≥ 2
``km_var`` and ``k_two_pair_N_m`` are NaN and ``gear_pair_overrides`` raises.  For helical gears it ignores the overlap ratio (the real
variation is smaller), so its km_var is an upper bound there.

Assumptions and checks
----------------------
Specific load ≥ 100 N/mm unless ``specific_load_n_per_mm`` is given; solid blanks (C_R = 1)
unless ``gear_blank_factor`` is given; both gears of one material with E (Poisson's ratio is
validated and echoed but Method B does not use it: its fit is for steel, ν ≈ 0.3).  Checked
(``ValueError`` with one line naming the key and the allowed range): input ranges; the ring's tip
circle outside its base circle; pointed teeth (zero tip thickness; the practical minimum
≈ 0.2–0.4 m_n is not enforced); tip–root clearance; involute interference at the base circles
(the contact path leaving the involute of either gear); ε_α > 1.  Undercut, trochoid interference
and internal-gear fouling of small tooth-number differences are not checked.

Reference: ISO 6336-1:2019 (and :2006) clause 9, Method B; ISO/TR 6336-30:2017 Annex A example 1
for a check of the numbers (tests/test_geometry.py); ISO 21771 for the geometry.

Provenance: the standard's text itself was not available when this was written; its sub-clause
and equation numbers are therefore not quoted.  The constants C1…C9, C_M = 0.8, the C_B form,
E/E_st, the (·/100)^0.25 low-load factor and c_γα = c′(0.75 ε_α + 0.25) agree across several
independent public implementations, and reproduce the ISO/TR 6336-30 example-1 reference values
(z_n, c′_th, c′ to 5 digits, c_γα to 0.013 %; that check fixes C_M·C_B = 0.72 with h_fP = 1.4 m_n,
i.e. C_M = 0.8 and C_B = 0.9).  The rules z_n2 = ∞ for a ring and −0.5 ≤ x1 + x2 ≤ 2.0 come from
such implementations (and the DIN 3990 / ISO 6336 practice they follow), not from the examples.
"""
from __future__ import annotations

import dataclasses
import math

from gearstudy.core.checks import check_number
from gearstudy.core.errors import InputError

__all__ = ["MeshGeometry", "mesh_parameters", "involute", "km_from_geometry", "face_width_for_km", "blank_factor",
           "helical_stiffness_harmonics", "HELICAL_ORDERS",
           "ISO_C", "E_STEEL_PA", "C_M", "CENTRE_DISTANCE_RTOL"]

# ISO 6336-1, clause 9, Method B: q' regression constants C1 ... C9 (mm·µm/N).
ISO_C = (0.04723, 0.15551, 0.25791, -0.00635, -0.11654, -0.00193, -0.24188, 0.00529, 0.00182)
C_M = 0.8                  # theoretical correction factor (ISO 6336-1, clause 9, Method B)
E_STEEL_PA = 2.06e11       # E_st = 206 000 N/mm², the modulus the method's fit assumes
SPECIFIC_LOAD_MIN = 100.0  # N/mm: c' is load independent above this specific load
Z_MIN = 6                  # a geometric floor for either gear (undercut is not checked)
# a printed working centre distance may lie this far (relative) below the zero-backlash value of its
# printed, rounded profile shifts (NREL 5-MW stage 1: 2.3 µm of 863 mm, 2.7e-6)
CENTRE_DISTANCE_RTOL = 1e-5


def blank_factor(web_thickness_m, rim_thickness_m, face_width_m, *, module_m) -> float:
    """ISO 6336-1's gear blank factor C_R of a webbed blank: 1 + ln(b_s/b)/(5 e^{s_R/(5 m_n)}).

    Parameters
    ----------
    web_thickness_m : float
        b_s, the web's thickness (m, > 0).
    rim_thickness_m : float
        s_R, the rim's thickness below the roots (m, > 0).
    face_width_m : float
        b (m, > 0).
    module_m : float
        m_n (m, > 0).

    Returns
    -------
    float
        C_R (≤ 1; 1 for b_s/b ≥ 1.2, a blank as stiff as a solid one).

    Raises
    ------
    InputError
        b_s/b below 0.2 or s_R/m_n below 1 (outside the formula's range).
    """
    _check("web_thickness_m", web_thickness_m, 0.0, False, unit="m")
    _check("rim_thickness_m", rim_thickness_m, 0.0, False, unit="m")
    ratio = web_thickness_m / face_width_m
    _check("web_thickness_m / face_width_m", ratio, 0.2, True, why="ISO 6336-1's C_R formula holds for b_s/b >= 0.2")
    _check("rim_thickness_m / module_m", rim_thickness_m / module_m, 1.0, True,
           why="ISO 6336-1's C_R formula holds for s_R/m_n >= 1")
    if ratio >= 1.2:
        return 1.0
    return min(1.0, 1.0 + math.log(ratio) / (5.0 * math.exp(rim_thickness_m / (5.0 * module_m))))


def _fmt(value) -> str:
    return repr(value) if isinstance(value, (int, bool)) or value is None else f"{value:.6g}"


def _out_of_range(key, value, allowed, unit="", why=""):
    """The error of a geometry value outside a bound that depends on the other values."""
    unit = f" {unit}" if unit else ""
    why = f" ({why})" if why else ""
    return InputError(f"geometry.{key} = {_fmt(value)} is out of range: allowed {allowed}{unit}{why}")


def _check(key, value, lower=-math.inf, lower_inclusive=True, upper=math.inf, upper_inclusive=True,
           unit="", integer=False, why=""):
    check_number(f"geometry.{key}", value, lower, lower_inclusive, upper, upper_inclusive, unit or "-", integer, why,
                 show=_fmt)


def involute(angle: float) -> float:
    """Involute function inv φ = tan φ − φ."""
    return math.tan(angle) - angle


def _inv_inverse(value: float) -> float:
    """The angle φ in (0, π/2) with inv φ = value > 0 (Newton from the small-angle guess)."""
    phi = min((3.0 * value) ** (1.0 / 3.0), 1.5)
    for _ in range(60):
        t = math.tan(phi)
        step = (t - phi - value) / (t * t)   # d inv/dφ = tan² φ
        phi = min(max(phi - step, 0.5 * phi), 0.5 * (phi + math.pi / 2))
        if abs(step) < 1e-15 * max(phi, 1.0):
            break
    return phi


@dataclasses.dataclass(frozen=True)
class MeshGeometry:
    """Geometry and ISO 6336-1 Method B mesh stiffness of one gear pair (see the module docstring).

    Lengths in m, angles in degrees, ISO stiffnesses per unit face width in N/(mm·µm), mesh
    stiffnesses in N/m.  Gear 2 is the ring when ``internal``; its radii are then positive numbers
    (r_a2 < r2 < r_f2). Built by :func:`mesh_parameters`; frozen.

    Attributes
    ----------
    z1, z2 : int
        Teeth of gear 1 and gear 2 as given (a ring is gear 2, its teeth a positive number; the planet of
        a ring mesh is gear 1). ISO 6336's q′ takes the gear with fewer teeth as its gear 1 whatever
        the order here.
    internal : bool
        Gear 2 is an internal gear (ring).
    module_m : float
        Normal module m_n (m).
    transverse_module_m : float
        m_t = m_n / cos β (m).
    pressure_angle_deg : float
        Normal pressure angle α_n of the basic rack (deg).
    transverse_pressure_angle_deg : float
        α_t (deg).
    working_pressure_angle_deg : float
        Transverse working pressure angle α_wt (deg).
    helix_angle_deg, base_helix_angle_deg : float
        β and β_b (deg).
    face_width_m : float
        b (m).
    x1, x2 : float
        Profile-shift coefficients (the ring's with the ISO 21771 sign).
    reference_centre_distance_m : float
        a (m).
    centre_distance_m : float
        Working centre distance a_w (m).
    zero_backlash_centre_distance_m : float
        a_w0, the centre distance of the shifts x1, x2 with zero backlash (m).
    implied_backlash_m : float
        (a_w − a_w0) sin α_wt: the backlash the centre distance gives, along the line of action, as the
        half-width of the dead zone (m; the model's ``backlash_m``). Slightly negative when a printed
        a_w lies within the tolerance below a_w0 (the rounding of printed shifts).
    tip_alteration1_m, tip_alteration2_m : float
        Tip alteration k·m_n of each gear (m; negative shortens the tooth; 0 when printed tip
        diameters were given instead).
    r1_m, r2_m : float
        Reference radii (m).
    rb1_m, rb2_m : float
        Base radii z m_t/2 cos α_t (m).
    ra1_m, ra2_m : float
        Tip radii (m).
    rf1_m, rf2_m : float
        Root radii (m).
    base_pitch_m : float
        Transverse base pitch p_bt (m).
    path_of_contact_m : float
        Length of the path of contact g_α (m).
    contact_ratio : float
        Transverse contact ratio ε_α.
    overlap_ratio : float
        ε_β = b sin β/(π m_n) (reported, not used by c_γα).
    zn1, zn2 : float
        Virtual tooth numbers (ring: inf).
    q_prime_mm_um_per_N : float
        q′ (mm·µm/N), the Method B regression.
    c_th_N_per_mm_um : float
        Theoretical single stiffness c′_th = 1/q′ (N/(mm·µm)).
    C_R : float
        Gear blank factor.
    C_B : float
        Basic rack factor.
    material_factor : float
        E/E_st.
    load_factor : float
        (F_t K_A/b / 100)^0.25 below 100 N/mm, else 1.
    c_prime_N_per_mm_um : float
        Single stiffness c′ (N/(mm·µm)).
    c_gamma_alpha_N_per_mm_um : float
        Mesh stiffness c_γα = c′(0.75 ε_α + 0.25) (N/(mm·µm)).
    km_N_m : float
        Mean mesh stiffness c_γα b (N/m).
    k_one_pair_N_m : float
        One-pair level c′ b (N/m).
    km_var : float
        The stiffness wave's km_var = (1 − c′/c_γα)/(ε_α − 1) (NaN unless 1 < ε_α < 2).
    k_two_pair_N_m : float
        Two-pair level k_m(1 + km_var(2 − ε_α)) (N/m; NaN unless 1 < ε_α < 2).
    youngs_modulus_pa : float
        E (Pa).
    poisson : float
        Poisson's ratio, echoed (Method B does not use it).
    """

    z1: int
    z2: int
    internal: bool
    module_m: float                     # normal module m_n
    transverse_module_m: float          # m_t
    pressure_angle_deg: float           # normal pressure angle α_n of the basic rack
    transverse_pressure_angle_deg: float  # α_t
    working_pressure_angle_deg: float   # transverse working pressure angle α_wt
    helix_angle_deg: float              # β
    base_helix_angle_deg: float         # β_b
    face_width_m: float                 # b
    x1: float
    x2: float
    reference_centre_distance_m: float  # a
    centre_distance_m: float            # a_w (working)
    zero_backlash_centre_distance_m: float  # a_w0 of the shifts
    implied_backlash_m: float           # (a_w − a_w0) sin α_wt, along the line of action
    tip_alteration1_m: float            # k·m_n (negative shortens the tooth)
    tip_alteration2_m: float
    r1_m: float                         # reference radii
    r2_m: float
    rb1_m: float                        # base radii z m_t/2 cos α_t
    rb2_m: float
    ra1_m: float                        # tip radii
    ra2_m: float
    rf1_m: float                        # root radii
    rf2_m: float
    base_pitch_m: float                 # transverse base pitch p_bt
    path_of_contact_m: float            # g_α
    contact_ratio: float                # ε_α
    overlap_ratio: float                # ε_β = b sin β/(π m_n)
    zn1: float                          # virtual tooth numbers (ring: inf)
    zn2: float
    q_prime_mm_um_per_N: float          # q'
    c_th_N_per_mm_um: float             # c'_th = 1/q'
    C_R: float                          # gear blank factor
    C_B: float                          # basic rack factor
    material_factor: float              # E/E_st
    load_factor: float                  # (F_t K_A/b / 100)^0.25 below 100 N/mm, else 1
    c_prime_N_per_mm_um: float          # single stiffness c'
    c_gamma_alpha_N_per_mm_um: float    # mesh stiffness c_γα
    km_N_m: float                       # mean mesh stiffness c_γα b
    k_one_pair_N_m: float               # c' b
    km_var: float                       # the wave's km_var (NaN unless 1 < ε_α < 2)
    k_two_pair_N_m: float               # k_m(1 + km_var(2 − ε_α)) (NaN unless 1 < ε_α < 2)
    youngs_modulus_pa: float
    poisson: float

    def gear_pair_overrides(self) -> dict:
        """Keys of ``gearstudy.gearbox.params.GearPair`` this geometry fixes (for ``GearPair().replace(**...)``).

        Needs 1 < ε_α < 2 (the package's two-/one-pair stiffness wave).

        Returns
        -------
        dict
            z1, z2, m, rb1, rb2, km, contact_ratio, km_var.

        Raises
        ------
        InputError
            ε_α ≥ 2 (the wave has no one-pair stage).
        """
        if not 1.0 < self.contact_ratio < 2.0:
            raise _out_of_range("contact_ratio", self.contact_ratio, "> 1 and < 2",
                                why="the package's two-/one-pair stiffness wave")
        return {"z1": self.z1, "z2": self.z2, "m": self.module_m, "rb1": self.rb1_m, "rb2": self.rb2_m,
                "km": self.km_N_m, "contact_ratio": self.contact_ratio, "km_var": self.km_var}


def _stiffness_per_width(*, z1, z2, module_m, pressure_angle_deg, x1, x2, addendum_coef, dedendum_coef,
                         youngs_modulus_pa, poisson, helix_angle_deg, centre_distance_m, internal,
                         gear_blank_factor, specific_load_n_per_mm, tip_alteration1_m=0.0, tip_alteration2_m=0.0,
                         tip_diameter1_m=None, tip_diameter2_m=None, root_diameter1_m=None, root_diameter2_m=None):
    """Validated geometry and ISO stiffness per unit face width (everything but b)."""
    if not isinstance(internal, bool):
        raise InputError(f"geometry.internal must be True or False, got {internal!r}")
    _check("z1", z1, Z_MIN, True, unit="teeth", integer=True)
    if internal:
        if isinstance(z2, (int, float)) and not isinstance(z2, bool) and z2 < 0:
            raise _out_of_range("z2", z2, f"> z1 = {z1}", "teeth",
                                "internal=True takes the ring's tooth count as a positive number")
        _check("z2", z2, z1, False, unit="teeth", integer=True, why="a ring has more teeth than the pinion")
    else:
        if isinstance(z2, (int, float)) and not isinstance(z2, bool) and z2 < 0:
            raise _out_of_range("z2", z2, f">= {Z_MIN}", "teeth",
                                "an internal gear (ring) is internal=True with a positive z2")
        _check("z2", z2, Z_MIN, True, unit="teeth", integer=True)
    z1, z2 = int(z1), int(z2)
    _check("module_m", module_m, 0.0, False, unit="m")
    _check("pressure_angle_deg", pressure_angle_deg, 0.0, False, 45.0, False, unit="deg")
    _check("x1", x1)
    _check("x2", x2)
    _check("x1 + x2", x1 + x2, -0.5, True, 2.0, True, why="ISO 6336-1 Method B regression range")
    _check("addendum_coef", addendum_coef, 0.0, False)
    _check("dedendum_coef", dedendum_coef, 0.0, False)
    _check("youngs_modulus_pa", youngs_modulus_pa, 0.0, False, unit="Pa")
    _check("poisson", poisson, 0.0, True, 0.5, False)
    _check("helix_angle_deg", helix_angle_deg, 0.0, True, 45.0, False, unit="deg")
    _check("gear_blank_factor", gear_blank_factor, 0.0, False, 1.0, True)
    _check("tip_alteration1_m", tip_alteration1_m, unit="m")
    _check("tip_alteration2_m", tip_alteration2_m, unit="m")
    for i, (diameter, alteration) in enumerate(((tip_diameter1_m, tip_alteration1_m),
                                                (tip_diameter2_m, tip_alteration2_m)), 1):
        if diameter is not None and alteration != 0.0:
            raise InputError(f"geometry.tip_diameter{i}_m and geometry.tip_alteration{i}_m: give one of them "
                             f"(the tip diameter as printed, or the tip alteration k·m_n)")
    for key, value in (("tip_diameter1_m", tip_diameter1_m), ("tip_diameter2_m", tip_diameter2_m),
                       ("root_diameter1_m", root_diameter1_m), ("root_diameter2_m", root_diameter2_m)):
        if value is not None:
            _check(key, value, 0.0, False, unit="m")
    if specific_load_n_per_mm is not None:
        _check("specific_load_n_per_mm", specific_load_n_per_mm, 0.0, False, unit="N/mm")

    alpha_n = math.radians(pressure_angle_deg)
    beta = math.radians(helix_angle_deg)
    m_n = float(module_m)
    m_t = m_n / math.cos(beta)
    alpha_t = math.atan(math.tan(alpha_n) / math.cos(beta))
    beta_b = math.asin(math.sin(beta) * math.cos(alpha_n))
    sign = -1.0 if internal else 1.0          # ISO 21771: z2 < 0 for the ring
    r1, r2 = z1 * m_t / 2.0, z2 * m_t / 2.0
    rb1, rb2 = r1 * math.cos(alpha_t), r2 * math.cos(alpha_t)
    # tips and roots: from the basic rack, the shift and the tip alteration k·m_n (negative shortens the
    # tooth), unless printed diameters are given
    ra1 = r1 + m_n * (addendum_coef + x1) + tip_alteration1_m
    rf1 = r1 - m_n * (dedendum_coef - x1)
    ra2 = r2 + sign * (m_n * (addendum_coef + x2) + tip_alteration2_m)
    rf2 = r2 - sign * m_n * (dedendum_coef - x2)
    ra1, ra2 = (ra1 if tip_diameter1_m is None else tip_diameter1_m / 2.0,
                ra2 if tip_diameter2_m is None else tip_diameter2_m / 2.0)
    rf1, rf2 = (rf1 if root_diameter1_m is None else root_diameter1_m / 2.0,
                rf2 if root_diameter2_m is None else root_diameter2_m / 2.0)
    for key, ra, rf, ring in (("tip_diameter1_m", ra1, rf1, False), ("tip_diameter2_m", ra2, rf2, internal)):
        if (ra <= rf) if not ring else (ra >= rf):
            raise _out_of_range(key, 2.0 * ra, f"{'>' if not ring else '<'} the root diameter {_fmt(2.0 * rf)}", "m",
                                "the tooth would have no height")
    a_ref = m_t * (z2 + sign * z1) / 2.0 if internal else m_t * (z1 + z2) / 2.0

    # Working pressure angle and centre distance (zero backlash unless a larger a_w is given).
    inv_wt = involute(alpha_t) + 2.0 * math.tan(alpha_n) * (x1 + x2) / (z1 + sign * z2)
    if inv_wt <= 0.0:
        bound = -involute(alpha_t) * (z1 + sign * z2) / (2.0 * math.tan(alpha_n))
        raise _out_of_range("x1 + x2", x1 + x2, f"{'<' if internal else '>'} {_fmt(bound)}",
                            why="the working pressure angle would be <= 0")
    alpha_wt = _inv_inverse(inv_wt)
    a_w = a_w0 = a_ref * math.cos(alpha_t) / math.cos(alpha_wt)
    if centre_distance_m is not None:
        _check("centre_distance_m", centre_distance_m, a_w0 * (1.0 - CENTRE_DISTANCE_RTOL), True, unit="m",
               why=f"the zero-backlash centre distance of x1, x2, {a_w0:.6g} m, less {CENTRE_DISTANCE_RTOL:g} of it "
                   f"for the rounding of printed shifts; closer, the flanks would overlap")
        a_w = float(centre_distance_m)
        alpha_wt = math.acos(a_ref * math.cos(alpha_t) / a_w)
    # the backlash the centre distance implies, along the line of action (half the normal backlash
    # 2 (a_w − a_w0) sin α_wt: the model's b); negative within the tolerance: the rounding's overlap
    implied_backlash = (a_w - a_w0) * math.sin(alpha_wt)

    # Tips: the ring's tip circle must lie outside its base circle.
    if internal and ra2 <= rb2:
        raise _out_of_range("ra2_m", ra2, f"> r_b2 = {_fmt(rb2)}", "m",
                            "the ring's tip circle lies inside its base circle")
    # Pointed teeth: zero transverse tooth thickness at the tip circle.
    for key, z, r, rb, ra, x, ring in (("ra1_m", z1, r1, rb1, ra1, x1, False),
                                       ("ra2_m", z2, r2, rb2, ra2, x2, internal)):
        half = (math.pi / 2.0 + 2.0 * x * math.tan(alpha_n)) / z   # s_t/(2r) = s_t/(z m_t)
        if not ring:       # external tooth thins outwards: ψ(r) = s/(2r) + inv α_t − inv α(r)
            r_pointed = rb / math.cos(_inv_inverse(half + involute(alpha_t)))
            if ra >= r_pointed:
                raise _out_of_range(key, ra, f"< {_fmt(r_pointed)}", "m", "pointed tooth: zero tip thickness")
        else:              # ring tooth thins inwards: ψ(r) = s/(2r) − inv α_t + inv α(r)
            target = involute(alpha_t) - half
            if target > 0.0:
                r_pointed = rb / math.cos(_inv_inverse(target))
                if ra <= r_pointed:
                    raise _out_of_range(key, ra, f"> {_fmt(r_pointed)}", "m", "pointed ring tooth: zero tip thickness")
    # Tip–root clearance.
    if internal:
        if ra1 > rf2 - a_w:
            raise _out_of_range("ra1_m", ra1, f"<= r_f2 − a_w = {_fmt(rf2 - a_w)}", "m", "tip-root clearance")
        if ra2 < a_w + rf1:
            raise _out_of_range("ra2_m", ra2, f">= a_w + r_f1 = {_fmt(a_w + rf1)}", "m", "tip-root clearance")
    else:
        if ra1 > a_w - rf2:
            raise _out_of_range("ra1_m", ra1, f"<= a_w − r_f2 = {_fmt(a_w - rf2)}", "m", "tip-root clearance")
        if ra2 > a_w - rf1:
            raise _out_of_range("ra2_m", ra2, f"<= a_w − r_f1 = {_fmt(a_w - rf1)}", "m", "tip-root clearance")

    # Path of contact along the line of action T1T2 (|T1T2| = a_w sin α_wt).
    t1t2 = a_w * math.sin(alpha_wt)
    e1 = math.sqrt(ra1 * ra1 - rb1 * rb1)       # from T1 to the pinion's tip point
    e2 = math.sqrt(ra2 * ra2 - rb2 * rb2)       # from T2 to gear 2's tip point
    if internal:
        # Order T2, T1, C on the line: the ring's tip point must lie beyond T1 (pinion involute).
        if e2 < t1t2:
            bound = math.sqrt(t1t2 * t1t2 + rb2 * rb2)
            raise _out_of_range("ra2_m", ra2, f">= {_fmt(bound)}", "m",
                                "involute interference: the ring's tip meets the pinion inside its base circle")
        g_alpha = e1 - e2 + t1t2
    else:
        for key, ra, e, rb in (("ra2_m", ra2, e2, rb2), ("ra1_m", ra1, e1, rb1)):
            if e > t1t2:
                bound = math.sqrt(t1t2 * t1t2 + rb * rb)
                raise _out_of_range(key, ra, f"<= {_fmt(bound)}", "m",
                                    "involute interference: a tip meets the mating flank inside its base circle")
        g_alpha = e1 + e2 - t1t2
    p_bt = math.pi * m_t * math.cos(alpha_t)
    eps_alpha = g_alpha / p_bt
    if eps_alpha <= 1.0:
        raise _out_of_range("contact_ratio", eps_alpha, "> 1", why="the gears do not mesh continuously")

    # ISO 6336-1, clause 9, Method B.
    zn_factor = math.cos(beta_b) ** 2 * math.cos(beta)
    zn1 = z1 / zn_factor
    zn2 = math.inf if internal else z2 / zn_factor
    q = _q_prime(zn1, x1, zn2, x2) if zn1 <= zn2 else _q_prime(zn2, x2, zn1, x1)
    c_th = 1.0 / q
    c_b = (1.0 + 0.5 * (1.2 - dedendum_coef)) * (1.0 - 0.02 * (20.0 - pressure_angle_deg))
    e_ratio = youngs_modulus_pa / E_STEEL_PA
    load = 1.0
    if specific_load_n_per_mm is not None and specific_load_n_per_mm < SPECIFIC_LOAD_MIN:
        load = (specific_load_n_per_mm / SPECIFIC_LOAD_MIN) ** 0.25
    c_prime = c_th * C_M * gear_blank_factor * c_b * math.cos(beta) * e_ratio * load
    c_gamma_alpha = c_prime * (0.75 * eps_alpha + 0.25)
    return dict(z1=z1, z2=z2, internal=internal, module_m=m_n, transverse_module_m=m_t,
                pressure_angle_deg=float(pressure_angle_deg), transverse_pressure_angle_deg=math.degrees(alpha_t),
                working_pressure_angle_deg=math.degrees(alpha_wt), helix_angle_deg=float(helix_angle_deg),
                base_helix_angle_deg=math.degrees(beta_b), x1=float(x1), x2=float(x2),
                reference_centre_distance_m=a_ref, centre_distance_m=a_w, r1_m=r1, r2_m=r2, rb1_m=rb1, rb2_m=rb2,
                zero_backlash_centre_distance_m=a_w0, implied_backlash_m=implied_backlash,
                tip_alteration1_m=float(tip_alteration1_m), tip_alteration2_m=float(tip_alteration2_m),
                ra1_m=ra1, ra2_m=ra2, rf1_m=rf1, rf2_m=rf2, base_pitch_m=p_bt, path_of_contact_m=g_alpha,
                contact_ratio=eps_alpha, zn1=zn1, zn2=zn2, q_prime_mm_um_per_N=q, c_th_N_per_mm_um=c_th,
                C_R=float(gear_blank_factor), C_B=c_b, material_factor=e_ratio, load_factor=load,
                c_prime_N_per_mm_um=c_prime, c_gamma_alpha_N_per_mm_um=c_gamma_alpha,
                youngs_modulus_pa=float(youngs_modulus_pa), poisson=float(poisson))


def _q_prime(zn_pinion, x_pinion, zn_wheel, x_wheel):
    """ISO 6336-1 Method B's q′ (mm·µm/N). The regression is not symmetric: its gear 1 is the pinion
    (fewer teeth), whichever gear drives and whichever is named first."""
    C = ISO_C
    return (C[0] + C[1] / zn_pinion + C[2] / zn_wheel + C[3] * x_pinion + C[4] * x_pinion / zn_pinion
            + C[5] * x_wheel + C[6] * x_wheel / zn_wheel + C[7] * x_pinion * x_pinion + C[8] * x_wheel * x_wheel)


_N_PER_MM_UM_TIMES_M = 1e9   # c [N/(mm·µm)] × b [m] → N/m: × 1e3 (m → mm) × 1e6 (N/µm → N/m)


def mesh_parameters(z1, z2, *, module_m, face_width_m, pressure_angle_deg=20.0, x1=0.0, x2=0.0,
                    addendum_coef=1.0, dedendum_coef=1.25, youngs_modulus_pa=E_STEEL_PA, poisson=0.3,
                    helix_angle_deg=0.0, centre_distance_m=None, internal=False, gear_blank_factor=1.0,
                    specific_load_n_per_mm=None, tip_alteration1_m=0.0, tip_alteration2_m=0.0,
                    tip_diameter1_m=None, tip_diameter2_m=None, root_diameter1_m=None, root_diameter2_m=None,
                    web_thickness_m=None, rim_thickness_m=None) -> MeshGeometry:
    """Geometry, contact ratio, ISO 6336-1 Method B stiffness and the stiffness wave of a gear pair.

    The formulas, assumptions and checks are in the module docstring. Beyond the ranges below, a
    geometry is refused whose ring tip circle lies inside its base circle, whose teeth are pointed
    (zero tip thickness; the practical minimum ≈ 0.2–0.4 m_n is not enforced), that lacks tip–root
    clearance, whose contact path leaves the involute of either gear (interference at the base
    circles) or whose ε_α ≤ 1. Undercut, trochoid interference and internal-gear fouling are not
    checked.

    Parameters
    ----------
    z1, z2 : int
        Teeth, whole numbers ≥ 6; with ``internal=True`` z2 is the ring's, as a positive number > z1
        (a negative z2 is refused).
    module_m : float
        Normal module m_n (m, > 0).
    face_width_m : float
        Face width b (m, > 0); k_m is linear in it.
    pressure_angle_deg : float
        Normal pressure angle α_n of the basic rack (deg, > 0 and < 45; default 20).
    x1, x2 : float
        Profile-shift coefficients (ring: ISO 21771 sign, positive x2 moves its tip circle towards the
        axis), with −0.5 ≤ x1 + x2 ≤ 2.0 (the range of the Method B regression).
    addendum_coef : float
        h_aP/m_n of the basic rack (> 0; default 1).
    dedendum_coef : float
        h_fP/m_n of the basic rack (> 0; default 1.25).
    youngs_modulus_pa : float
        E (Pa, > 0; default E_st = 2.06e11): c′ scales with E/206 GPa. For two materials pass
        E = 2E1E2/(E1 + E2).
    poisson : float
        Poisson's ratio (≥ 0 and < 0.5), validated and echoed only: Method B's fit is for steel.
    helix_angle_deg : float
        β (deg, ≥ 0 and < 45).
    centre_distance_m : float, optional
        Working centre distance a_w (m), not below the zero-backlash value a_w0 of x1, x2 by more than
        ``CENTRE_DISTANCE_RTOL`` (default: a_w0). A larger one gives the flanks backlash
        (``implied_backlash_m``); the tips stay as they are.
    internal : bool
        Gear 2 is a ring (internal gear); gear 1 the planet or pinion inside it.
    gear_blank_factor : float
        C_R (> 0 and ≤ 1; default 1, solid blanks).
    tip_alteration1_m, tip_alteration2_m : float
        Tip alteration k·m_n of each gear (m; default 0; negative shortens the tooth): r_a = r + m_n(h_a* + x)
        + k m_n (ring: r_a2 = r2 − m_n(h_a* + x2) − k2 m_n).
    tip_diameter1_m, tip_diameter2_m, root_diameter1_m, root_diameter2_m : float, optional
        Diameters as printed on a drawing (m), instead of the basic rack's (a tip diameter excludes the
        gear's tip alteration).
    web_thickness_m, rim_thickness_m : float, optional
        b_s and s_R of a webbed blank, both or neither: C_R by :func:`blank_factor` (instead of
        ``gear_blank_factor``).
    specific_load_n_per_mm : float, optional
        F_t K_A/b (N/mm, > 0); below 100 N/mm c′ is scaled by (F_t K_A/(b·100 N/mm))^0.25. Default:
        assumed ≥ 100 N/mm.

    Returns
    -------
    MeshGeometry

    Raises
    ------
    InputError
        A value out of its range, or a geometry that cannot mesh (above), naming the key
        (``geometry.x1 + x2``, ``geometry.ra2_m``, ``geometry.contact_ratio``…) and the allowed range.
        A ``ValueError`` subclass.

    References
    ----------
    ISO 6336-1:2019 (and :2006), clause 9 "Tooth stiffness parameters c′ and c_γ", Method B; ISO/TR
    6336-30:2017 Annex A example 1 (the check of the numbers, tests/test_geometry.py); ISO 21771 for
    the involute geometry.

    Examples
    --------
    >>> g = mesh_parameters(25, 98, module_m=6.5e-3, face_width_m=0.05)   # doctest: +SKIP
    >>> GearPair().replace(**g.gear_pair_overrides())                    # doctest: +SKIP
    """
    _check("face_width_m", face_width_m, 0.0, False, unit="m")
    if (web_thickness_m is None) != (rim_thickness_m is None):
        raise InputError("geometry.web_thickness_m and geometry.rim_thickness_m: give both (a webbed blank) or neither")
    if web_thickness_m is not None:
        if gear_blank_factor != 1.0:
            raise InputError("geometry.gear_blank_factor: given as well as the web and rim thickness, from which "
                             "ISO 6336-1 gives it: give one of them")
        _check("module_m", module_m, 0.0, False, unit="m")
        gear_blank_factor = blank_factor(web_thickness_m, rim_thickness_m, face_width_m, module_m=module_m)
    d = _stiffness_per_width(z1=z1, z2=z2, module_m=module_m, pressure_angle_deg=pressure_angle_deg, x1=x1,
                             x2=x2, addendum_coef=addendum_coef, dedendum_coef=dedendum_coef,
                             youngs_modulus_pa=youngs_modulus_pa, poisson=poisson,
                             helix_angle_deg=helix_angle_deg, centre_distance_m=centre_distance_m,
                             internal=internal, gear_blank_factor=gear_blank_factor,
                             specific_load_n_per_mm=specific_load_n_per_mm, tip_alteration1_m=tip_alteration1_m,
                             tip_alteration2_m=tip_alteration2_m, tip_diameter1_m=tip_diameter1_m,
                             tip_diameter2_m=tip_diameter2_m, root_diameter1_m=root_diameter1_m,
                             root_diameter2_m=root_diameter2_m)
    b = float(face_width_m)
    eps = d["contact_ratio"]
    km = d["c_gamma_alpha_N_per_mm_um"] * b * _N_PER_MM_UM_TIMES_M
    k_one = d["c_prime_N_per_mm_um"] * b * _N_PER_MM_UM_TIMES_M
    if eps < 2.0:
        # one-pair level k_m(1 − km_var(ε − 1)) = c' b  →  km_var = (1 − c'/c_γα)/(ε − 1)
        km_var = (1.0 - d["c_prime_N_per_mm_um"] / d["c_gamma_alpha_N_per_mm_um"]) / (eps - 1.0)
        k_two = km * (1.0 + km_var * (2.0 - eps))
    else:
        km_var = k_two = math.nan
    beta = math.radians(d["helix_angle_deg"])
    return MeshGeometry(face_width_m=b, overlap_ratio=b * math.sin(beta) / (math.pi * d["module_m"]),
                        km_N_m=km, k_one_pair_N_m=k_one, km_var=km_var, k_two_pair_N_m=k_two, **d)


HELICAL_ORDERS = 12   # harmonics of a helical mesh's stiffness wave (the n-th falls off as 1/n²)


def helical_stiffness_harmonics(contact_ratio: float, overlap_ratio: float, km_var: float,
                                orders: int = HELICAL_ORDERS) -> tuple[tuple[int, float, float], ...]:
    """The stiffness wave of a helical mesh as ``km_harmonics`` terms (order, k_n, ψ_n).

    The mesh stiffness is taken proportional to the total length of the contact lines in the field
    of action, scaled so that a spur mesh (ε_β = 0) gives the package's rectangular wave exactly:
    k(t) = k_m (1 + km_var ε_α (L(τ)/L̄ − 1)), τ = f t − km_lag. In the field of action (ε_α base
    pitches long, ε_β pitches of lead across the face) the contact lines are oblique, so the
    number of tooth pairs of a spur mesh, n(τ) = ε_α + Σ_n (2 sin(π n ε_α)/(π n)) cos(2π n τ − π n ε_α)
    (two pairs while τ mod 1 < ε_α − 1), is averaged over the transverse sections across the face,
    each shifted by its lead, v ∈ [−ε_β/2, ε_β/2] (the mid-face section is the reference). The
    average multiplies harmonic n by sinc(π n ε_β) = sin(π n ε_β)/(π n ε_β):

        L/L̄ − 1 = Σ_n A_n cos(2π n τ − π n ε_α),  A_n = 2 sin(π n ε_α)/(π n ε_α) · sinc(π n ε_β),

    which vanishes at whole-number ε_β. As ``km_harmonics`` (k(t) = k_m(1 − Σ k_n cos(2π n τ + ψ_n))):
    k_n = km_var ε_α |A_n| and ψ_n = −π n ε_α + (π if A_n > 0 else 0).

    Parameters
    ----------
    contact_ratio : float
        ε_α (> 1).
    overlap_ratio : float
        ε_β (> 0).
    km_var : float
        The rectangular wave's depth (:attr:`MeshGeometry.km_var`).
    orders : int
        How many harmonics (the tail beyond falls off as 1/n²).

    Returns
    -------
    tuple of (int, float, float)
        (order, amplitude, phase_rad), orders whose amplitude is below 1e-12 left out.
    """
    _check("contact_ratio", contact_ratio, 1.0, False)
    _check("overlap_ratio", overlap_ratio, 0.0, False)
    terms = []
    for n in range(1, int(orders) + 1):
        x = math.pi * n * overlap_ratio
        a = 2.0 * math.sin(math.pi * n * contact_ratio) / (math.pi * n * contact_ratio) * math.sin(x) / x
        k = km_var * contact_ratio * abs(a)
        if k > 1e-12:
            psi = -math.pi * n * contact_ratio + (math.pi if a > 0.0 else 0.0)
            terms.append((n, k, math.remainder(psi, 2.0 * math.pi)))
    return tuple(terms)


def km_from_geometry(z1, z2, *, module_m, face_width_m, **geometry) -> float:
    """Mean mesh stiffness k_m = c_γα b (N/m) of ``mesh_parameters`` with the same arguments.

    Parameters
    ----------
    z1, z2 : int
        Teeth (see :func:`mesh_parameters`).
    module_m : float
        Normal module (m).
    face_width_m : float
        Face width b (m).
    **geometry
        Any other keyword argument of :func:`mesh_parameters`.

    Returns
    -------
    float
        k_m in N/m.

    Raises
    ------
    InputError
        As :func:`mesh_parameters`.
    """
    return mesh_parameters(z1, z2, module_m=module_m, face_width_m=face_width_m, **geometry).km_N_m


def face_width_for_km(km_N_m, z1, z2, *, module_m, **geometry) -> float:
    """Face width b (m) for which ISO 6336-1 Method B gives the mean mesh stiffness ``km_N_m``.

    Same keyword arguments as ``mesh_parameters`` except ``face_width_m``: k_m is linear in b, so
    b = k_m / (c_γα × 1e9) with c_γα in N/(mm·µm), the exact inverse of ``km_from_geometry``.

    Parameters
    ----------
    km_N_m : float
        The mean mesh stiffness wanted (N/m, > 0).
    z1, z2 : int
        Teeth (see :func:`mesh_parameters`).
    module_m : float
        Normal module (m).
    **geometry
        Any other keyword argument of :func:`mesh_parameters`, except ``face_width_m``.

    Returns
    -------
    float
        b in m.

    Raises
    ------
    InputError
        ``face_width_m`` given, ``km_N_m`` ≤ 0, or as :func:`mesh_parameters`.
    """
    if "face_width_m" in geometry:
        raise InputError("geometry.face_width_m is what face_width_for_km returns: allowed not given")
    _check("km_N_m", km_N_m, 0.0, False, unit="N/m")
    unit_width = mesh_parameters(z1, z2, module_m=module_m, face_width_m=1.0, **geometry)
    return km_N_m / (unit_width.c_gamma_alpha_N_per_mm_um * _N_PER_MM_UM_TIMES_M)
