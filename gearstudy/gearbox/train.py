"""Gear trains: rigid bodies, torsional shafts, backlash meshes and applied torques (SI units).

    M q'' + C q' + K q + Σ_j c_j F_j(t) = T,      q = body angles (vibration about the nominal rotation)
    F_j = cm_j δ_j' + km_j(t) f_j(δ_j),           δ_j = c_j·q − e_j(t),
    e_j = em_j + er_j sin(ω_j t + φ_j) + Σ_n e_jn sin(n ω_j t + φ_jn)     (``te_harmonics``, n ≥ 2)

c_j is the mesh's line of action in body coordinates (+rb at the driver, −rb at the driven), f_j the
dead zone of eq. (5) with the mesh's own backlash, km_j(t) the mesh-stiffness wave of the pair
(``km_var``, ``contact_ratio``) phase-locked to the mesh.  Nominal speeds follow from ``speed``
through the train by the tooth numbers (a shaft between two bodies: same speed; a mesh:
n_driven = n_driver·z_driver/z_driven), ω_j = 2π n_driver z_driver / 60.  The mesh frequencies are
in rational ratio, so the forcing repeats after the fundamental period T0 = 1/gcd(f_j): mesh j
runs ``harmonics[j]`` of its periods in T0.

The paper's pair of eq. (6) is the two-body train with both bodies shafted to ground
(:func:`pair_train`).  A train file (YAML) is read by :func:`gearstudy.gearbox.train_file.load_train`;
every bad entry is one :class:`~gearstudy.core.errors.InputError` naming its key.
"""
from __future__ import annotations

import dataclasses
import functools
import math
import os
from fractions import Fraction

import numpy as np

from gearstudy.core.checks import as_number, check_number, range_text
from gearstudy.core.errors import InputError
from gearstudy.core.lazy import cached_property

GROUND = "ground"
MESH_DAMPING = ("always", "contact")
# the fundamental period may hold at most this many periods of the fastest mesh for shooting over T0;
# a longer one is simulated over a long window instead (gearstudy.dynamics.solver, "long-window"), up to
# MAX_LONG_HARMONIC, where the kernel's integer phases p·k (k < N = samples·p) stay within int64
MAX_HARMONIC = 10_000
MAX_LONG_HARMONIC = 100_000_000

# mesh key: (default (None: required), unit, description, lower, lower inclusive, upper, upper inclusive)
MESH_SPEC = {
    "z_driver": (None, "-", "driver teeth", 1, True, math.inf, True),
    "z_driven": (None, "-", "driven teeth", 1, True, math.inf, True),
    "rb_driver": (None, "m", "driver base radius", 0.0, False, math.inf, True),
    "rb_driven": (None, "m", "driven base radius", 0.0, False, math.inf, True),
    "km": (None, "N/m", "mean mesh stiffness", 0.0, False, math.inf, True),
    "cm": (None, "N·s/m", "mesh damping", 0.0, True, math.inf, True),
    "backlash_m": (None, "m", "backlash b, half-width of the dead zone", 0.0, True, math.inf, True),
    "em": (None, "m", "mean transmission error", -math.inf, True, math.inf, True),
    "er": (None, "m", "transmission-error amplitude", 0.0, True, math.inf, True),
    "phi": (0.0, "rad", "transmission-error phase", -math.inf, True, math.inf, True),
    "km_var": (0.0, "-", "mesh-stiffness variation (peak-to-peak over k_m)", 0.0, True, math.inf, True),
    "contact_ratio": (1.6, "-", "contact ratio ε of the stiffness wave", 1.0, False, 2.0, False),
    "km_lag": (0.0, "mesh periods", "lag of the stiffness wave behind the mesh's phase origin: two tooth pairs while "
               "(f t − km_lag) mod 1 < ε − 1 (a planetary mesh: its phasing)", 0.0, True, 1.0, False),
    "module_m": (math.nan, "m", "module (optional: checks the base radii)", 0.0, False, math.inf, True),
}
MESH_NUMBERS = tuple(MESH_SPEC)
MESH_KEYS = ("name", "driver", "driven") + MESH_NUMBERS + ("te_harmonics", "km_harmonics", "geometry")
# an entry of a mesh's ``te_harmonics`` list (Kahraman & Singh 1991): the transmission error's
# harmonic ``order`` n ≥ 2 of the mesh frequency (n = 1 is er, phi), e_n sin(n ω t + φ_n)
TE_HARMONIC_KEYS = ("order", "amplitude_m", "phase_rad")
# an entry of a mesh's ``km_harmonics`` list (the smooth stiffness of Kahraman & Singh 1991 and most
# papers since): k(t) = k_m (1 − Σ_n k_n cos(n ω (t − km_lag/f) + ψ_n)), order n ≥ 1, k_n relative to k_m
KM_HARMONIC_KEYS = ("order", "amplitude", "phase_rad")
# a mesh's optional ``geometry`` block (issue 20): key -> (default (None: required, ""
# optional), unit, SI factor, argument of gearstudy.gearbox.geometry.mesh_parameters, lower, inclusive)
GEOMETRY_SPEC = {
    "module_mm": (None, "mm", 1e-3, "module_m", 0.0, False),
    "pressure_angle_deg": (20.0, "deg", 1.0, "pressure_angle_deg", 0.0, False),
    "helix_angle_deg": (0.0, "deg", 1.0, "helix_angle_deg", 0.0, True),
    "face_width_mm": ("", "mm", 1e-3, "face_width_m", 0.0, False),
    "centre_distance_mm": ("", "mm", 1e-3, "centre_distance_m", 0.0, False),
    "x_driver": (0.0, "-", 1.0, "x1", -math.inf, True),
    "x_driven": (0.0, "-", 1.0, "x2", -math.inf, True),
    "tip_alteration_driver_mm": (0.0, "mm", 1e-3, "tip_alteration1_m", -math.inf, True),
    "tip_alteration_driven_mm": (0.0, "mm", 1e-3, "tip_alteration2_m", -math.inf, True),
    "tip_diameter_driver_mm": ("", "mm", 1e-3, "tip_diameter1_m", 0.0, False),
    "tip_diameter_driven_mm": ("", "mm", 1e-3, "tip_diameter2_m", 0.0, False),
    "root_diameter_driver_mm": ("", "mm", 1e-3, "root_diameter1_m", 0.0, False),
    "root_diameter_driven_mm": ("", "mm", 1e-3, "root_diameter2_m", 0.0, False),
    "addendum_coef": (1.0, "-", 1.0, "addendum_coef", 0.0, False),
    "dedendum_coef": (1.25, "-", 1.0, "dedendum_coef", 0.0, False),
    "youngs_modulus_Pa": (2.06e11, "Pa", 1.0, "youngs_modulus_pa", 0.0, False),
    "poisson": (0.3, "-", 1.0, "poisson", 0.0, True),
    "gear_blank_factor": (1.0, "-", 1.0, "gear_blank_factor", 0.0, False),
    "web_thickness_mm": ("", "mm", 1e-3, "web_thickness_m", 0.0, False),
    "rim_thickness_mm": ("", "mm", 1e-3, "rim_thickness_m", 0.0, False),
    "specific_load_N_per_mm": ("", "N/mm", 1.0, "specific_load_n_per_mm", 0.0, False),
}
# a helical mesh's stiffness wave: the contact lines' (smooth, km_harmonics; the default) or the
# rectangular ISO wave of its transverse contact ratio (km_var: an upper bound, fast)
STIFFNESS_WAVES = ("contact_lines", "rectangular")
GEOMETRY_KEYS = tuple(GEOMETRY_SPEC) + ("stiffness_wave",)
# upper bounds of geometry keys (value, inclusive); the others have none
GEOMETRY_UPPER = {"pressure_angle_deg": (45.0, False), "helix_angle_deg": (45.0, False), "poisson": (0.5, False),
                  "gear_blank_factor": (1.0, True)}
# the keys of one gear of the pair (…_driver / …_driven, x_driver / x_driven)
GEOMETRY_GEAR_KEYS = tuple(k for k in GEOMETRY_SPEC if k.endswith(("_driver", "_driven", "driver_mm", "driven_mm")))
# what a geometry block gives a mesh (with a face width: also km); rb_* typed as well must agree to this
GEOMETRY_RB_RTOL = 0.01
# a shaft given by its dimensions instead of k (gearstudy.gearbox.solids): key -> (default (None:
# required), unit, SI factor, lower, lower inclusive)
SHAFT_DIMENSION_SPEC = {
    "diameter_mm": (None, "mm", 1e-3, 0.0, False),
    "length_mm": (None, "mm", 1e-3, 0.0, False),
    "bore_mm": (0.0, "mm", 1e-3, 0.0, True),
    "shear_modulus_Pa": (8.0e10, "Pa", 1.0, 0.0, False),
    "density_kg_m3": (7850.0, "kg/m³", 1.0, 0.0, False),
}
# a body's (or the planets') ``blank`` block instead of a typed inertia (gearstudy.gearbox.solids)
BLANK_SPEC = {
    "tip_diameter_mm": (None, "mm", 1e-3, 0.0, False),
    "root_diameter_mm": (None, "mm", 1e-3, 0.0, False),
    "face_width_mm": (None, "mm", 1e-3, 0.0, False),
    "bore_mm": (0.0, "mm", 1e-3, 0.0, True),
    "density_kg_m3": (7850.0, "kg/m³", 1.0, 0.0, False),
}
INTEGER_KEYS = ("z_driver", "z_driven")
TRAIN_KEYS = ("bodies", "shafts", "meshes", "planetary", "torques", "speed", "mesh_damping")


def check_te_harmonics(where: str, terms) -> None:
    """Check the (order, amplitude_m, phase_rad) terms of a mesh's ``te_harmonics``.

    The transmission error's harmonics n ≥ 2 of the mesh frequency (Kahraman & Singh 1991),
    e_n sin(n ω t + φ_n); n = 1 is the mesh's own ``er``, ``phi``.

    Parameters
    ----------
    where : str
        Names the list in messages: 'train file x: meshes[1] (stage2).te_harmonics'.
    terms : iterable of tuple
        (order, amplitude_m, phase_rad): order a whole number ≥ 2, each order once; amplitude ≥ 0 m;
        phase any finite number (rad).

    Raises
    ------
    InputError
        Naming the entry's key (``...te_harmonics[1].order``): order 1, an order given twice, or a
        value out of range.

    References
    ----------
    Kahraman, A. and Singh, R. (1991). Interactions between time-varying mesh stiffness and clearance
    non-linearities in a geared system. J. Sound Vib. 146(1), 135–156.
    """
    seen = {}
    for i, (order, amplitude_m, phase_rad) in enumerate(terms):
        w = f"{where}[{i}]"
        if order == 1 and not isinstance(order, bool):
            raise InputError(f"{w}.order = 1: the first harmonic is the mesh's er and phi: allowed a whole number >= 2")
        check_number(f"{w}.order", order, 2, True, integer=True)
        if order in seen:
            raise InputError(f"{w}.order = {order:g}: also the order of [{seen[order]}]: each order once")
        seen[order] = i
        check_number(f"{w}.amplitude_m", amplitude_m, 0.0, True, unit="m")
        check_number(f"{w}.phase_rad", phase_rad, unit="rad")


def _parse_terms(where: str, spec, keys, missing, check) -> tuple[tuple[int, float, float], ...]:
    """A list of {order, amplitude, phase_rad} mappings (``keys``: their names, ``missing``: the
    allowed values the missing-key error names for the first two) as checked (order, amplitude,
    phase) terms, sorted by order (one train however the file orders them)."""
    if not isinstance(spec, list):
        raise InputError(f"{where} must be a list of mappings {{{', '.join(keys)}}}, got {type(spec).__name__}")
    terms = []
    for i, entry in enumerate(spec):
        w = f"{where}[{i}]"
        if not isinstance(entry, dict):
            raise InputError(f"{w} must be a mapping {{{', '.join(keys)}}}, got {type(entry).__name__}")
        unknown = sorted(set(entry) - set(keys), key=str)
        if unknown:
            raise InputError(f"{w}.{unknown[0]}: unknown key: allowed {', '.join(keys)}")
        for key, text in zip(keys[:2], missing):
            if key not in entry:
                raise InputError(f"{w}.{key}: missing ({text})")
        terms.append((as_number(entry[keys[0]]), as_number(entry[keys[1]]), as_number(entry.get(keys[2], 0.0))))
    check(where, terms)
    return tuple(sorted((int(n), float(a), float(p)) for n, a, p in terms))


def parse_te_harmonics(where: str, spec) -> tuple[tuple[int, float, float], ...]:
    """A mesh's ``te_harmonics`` list of {order, amplitude_m, phase_rad} as checked terms, sorted by order.

    Parameters
    ----------
    where : str
        Names the list in messages ('train file x: meshes[1] (stage2).te_harmonics').
    spec : list of dict
        As the train file writes it: ``order`` and ``amplitude_m`` required, ``phase_rad`` default 0.

    Returns
    -------
    tuple of (int, float, float)
        (order, amplitude_m, phase_rad) terms, sorted by order (one train however the file orders them).

    Raises
    ------
    InputError
        Not a list, an entry not a mapping, an unknown or missing key, or a term refused by
        :func:`check_te_harmonics`.
    """
    return _parse_terms(where, spec, TE_HARMONIC_KEYS, ("a whole number >= 2", ">= 0 m"), check_te_harmonics)


def check_km_harmonics(where: str, terms) -> None:
    """Check the (order, amplitude, phase_rad) terms of a mesh's ``km_harmonics`` (the smooth stiffness).

    k(t) = k_m (1 − Σ_n k_n cos(n ω (t − km_lag/f) + ψ_n)), the smooth stiffness of Kahraman & Singh
    1991 and most papers since. Σ amplitude < 1 keeps the stiffness positive at every phase.

    Parameters
    ----------
    where : str
        Names the list in messages.
    terms : iterable of tuple
        (order, amplitude, phase_rad): order a whole number ≥ 1, each order once; amplitude k_n
        relative to k_m, ≥ 0 and < 1; phase ψ_n any finite number (rad).

    Raises
    ------
    InputError
        Naming the entry's key: an order given twice, a value out of range, or amplitudes summing to ≥ 1.

    References
    ----------
    Kahraman, A. and Singh, R. (1991). Interactions between time-varying mesh stiffness and clearance
    non-linearities in a geared system. J. Sound Vib. 146(1), 135–156.
    """
    seen = {}
    for i, (order, amplitude, phase_rad) in enumerate(terms):
        w = f"{where}[{i}]"
        check_number(f"{w}.order", order, 1, True, integer=True)
        if order in seen:
            raise InputError(f"{w}.order = {order:g}: also the order of [{seen[order]}]: each order once")
        seen[order] = i
        check_number(f"{w}.amplitude", amplitude, 0.0, True, 1.0, False)
        check_number(f"{w}.phase_rad", phase_rad, unit="rad")
    total = sum(a for _, a, _ in terms)
    if total >= 1.0:
        raise InputError(f"{where}: the amplitudes sum to {total:g}: allowed a sum < 1 (the stiffness "
                         f"k_m (1 − Σ k_n cos(…)) must stay positive)")


def parse_km_harmonics(where: str, spec) -> tuple[tuple[int, float, float], ...]:
    """A mesh's ``km_harmonics`` list of {order, amplitude, phase_rad} as checked terms, sorted by order.

    Parameters
    ----------
    where : str
        Names the list in messages.
    spec : list of dict
        As the train file writes it: ``order`` and ``amplitude`` required, ``phase_rad`` default 0.

    Returns
    -------
    tuple of (int, float, float)
        (order, amplitude, phase_rad) terms, sorted by order.

    Raises
    ------
    InputError
        Not a list, an entry not a mapping, an unknown or missing key, or a term refused by
        :func:`check_km_harmonics`.
    """
    return _parse_terms(where, spec, KM_HARMONIC_KEYS, ("a whole number >= 1", ">= 0 and < 1"), check_km_harmonics)


def km_harmonics_as_list(terms) -> list[dict]:
    """Parsed km_harmonics as a train file writes them.

    Parameters
    ----------
    terms : iterable of tuple
        (order, amplitude, phase_rad) terms (:func:`parse_km_harmonics`).

    Returns
    -------
    list of dict
        ``{"order", "amplitude", "phase_rad"}`` per term.
    """
    return [{"order": n, "amplitude": a, "phase_rad": p} for n, a, p in terms]


def te_harmonics_as_list(terms) -> list[dict]:
    """Parsed te_harmonics as a train file writes them.

    Parameters
    ----------
    terms : iterable of tuple
        (order, amplitude_m, phase_rad) terms (:func:`parse_te_harmonics`).

    Returns
    -------
    list of dict
        ``{"order", "amplitude_m", "phase_rad"}`` per term.
    """
    return [{"order": n, "amplitude_m": a, "phase_rad": p} for n, a, p in terms]


# ---------------------------------------------------------------- geometry blocks (issue 20)

def _parse_block(where: str, spec, table: dict) -> tuple[tuple[str, float], ...]:
    """A block of numbers in the file's units, checked key by key against ``table``, defaults filled in."""
    if not isinstance(spec, dict):
        raise InputError(f"{where} must be a mapping of {', '.join(table)}, got {type(spec).__name__}")
    unknown = sorted(set(spec) - set(table), key=str)
    if unknown:
        raise InputError(f"{where}.{unknown[0]}: unknown key: allowed {', '.join(table)}")
    out = []
    for key, (default, unit, _, lower, inclusive) in table.items():
        if key not in spec and default is None:
            raise InputError(f"{where}.{key}: missing ({unit}, {range_text(lower, inclusive)})")
        value = as_number(spec[key]) if key in spec else default
        out.append((key, check_number(f"{where}.{key}", value, lower, inclusive, unit=unit)))
    return tuple(out)


def shaft_from_dimensions(where: str, spec) -> tuple[float, float, tuple]:
    """k, the shaft's own polar inertia and the checked block, from a shaft's dimension keys.

    Parameters
    ----------
    where : str
        Names the shaft in messages ('train file x: shafts[0]').
    spec : dict
        The shaft's dimension keys (``SHAFT_DIMENSION_SPEC``): diameter_mm and length_mm required,
        bore_mm (0), shear_modulus_Pa (80 GPa) and density_kg_m3 (7850) optional.

    Returns
    -------
    (float, float, tuple)
        k = G J/L (N·m/rad), I = ρ J L (kg·m²), and the block ((key, value), ...).

    Raises
    ------
    InputError
        A missing key, or a value out of range (a bore not smaller than the diameter).
    """
    from gearstudy.gearbox.solids import shaft_properties

    block = _parse_block(where, spec, SHAFT_DIMENSION_SPEC)
    v = {key: value * SHAFT_DIMENSION_SPEC[key][2] for key, value in block}
    if v["bore_mm"] >= v["diameter_mm"]:
        raise InputError(f"{where}.bore_mm = {dict(block)['bore_mm']:g} mm is out of range: allowed < diameter_mm "
                         f"= {dict(block)['diameter_mm']:g} mm")
    k, inertia = shaft_properties(v["diameter_mm"], v["length_mm"], v["bore_mm"], v["shear_modulus_Pa"],
                                  v["density_kg_m3"], where)
    return k, inertia, block


def blank_from_mapping(where: str, spec) -> tuple[float, float, tuple]:
    """Polar inertia, mass and the checked block of a gear ``blank`` (``BLANK_SPEC``).

    Parameters
    ----------
    where : str
        Names the block in messages ('train file x: bodies.pinion.blank').
    spec : dict
        tip_diameter_mm, root_diameter_mm and face_width_mm required; bore_mm (0) and density_kg_m3
        (7850) optional.

    Returns
    -------
    (float, float, tuple)
        I (kg·m²), m (kg) (:func:`gearstudy.gearbox.solids.blank_properties`) and the block.

    Raises
    ------
    InputError
        A missing key or a value out of range (tip not above root, bore not below the root).
    """
    from gearstudy.gearbox.solids import blank_properties

    block = _parse_block(where, spec, BLANK_SPEC)
    v = {key: value * BLANK_SPEC[key][2] for key, value in block}
    mm = dict(block)
    if v["tip_diameter_mm"] <= v["root_diameter_mm"]:
        raise InputError(f"{where}.tip_diameter_mm = {mm['tip_diameter_mm']:g} mm is out of range: allowed > "
                         f"root_diameter_mm = {mm['root_diameter_mm']:g} mm")
    if v["bore_mm"] >= v["root_diameter_mm"]:
        raise InputError(f"{where}.bore_mm = {mm['bore_mm']:g} mm is out of range: allowed < root_diameter_mm "
                         f"= {mm['root_diameter_mm']:g} mm")
    inertia, mass = blank_properties(v["tip_diameter_mm"], v["root_diameter_mm"], v["face_width_mm"], v["bore_mm"],
                                     v["density_kg_m3"], where)
    return inertia, mass, block


def block_as_dict(block, table: dict) -> dict:
    """A checked block as a train file writes it (defaults left out)."""
    return {k: v for k, v in block if v != table[k][0]}


def parse_geometry(where: str, spec) -> tuple[tuple[str, float], ...]:
    """A mesh's ``geometry`` block, checked key by key, defaults filled in (issue 20).

    Keys (``GEOMETRY_SPEC``, upper bounds ``GEOMETRY_UPPER``; the table in docs/trains.md): the
    module (required), pressure and helix angle, face width (optional: with it the block gives k_m),
    centre distance; per gear (``…_driver``, ``…_driven``) the profile shift, and the tip alteration
    k·m_n or the tip and root diameters as printed; the basic rack (``addendum_coef``,
    ``dedendum_coef``), E, Poisson's ratio, the gear blank factor C_R or the web and rim thickness it
    follows from, the specific load.

    Parameters
    ----------
    where : str
        Names the block in messages ('train file x: meshes[0] (s1).geometry').
    spec : dict
        The block as the file gives it.

    Returns
    -------
    tuple of (str, float)
        (key, value) pairs in the file's keys and units, defaults filled in; face_width_mm only when given.

    Raises
    ------
    InputError
        Not a mapping, an unknown key, module_mm missing, or a value out of range.
    """
    if not isinstance(spec, dict):
        raise InputError(f"{where} must be a mapping of {', '.join(GEOMETRY_KEYS)}, got {type(spec).__name__}")
    unknown = sorted(set(spec) - set(GEOMETRY_KEYS), key=str)
    if unknown:
        raise InputError(f"{where}.{unknown[0]}: unknown geometry key: allowed {', '.join(GEOMETRY_KEYS)}")
    out = []
    if "stiffness_wave" in spec:
        if spec["stiffness_wave"] not in STIFFNESS_WAVES:
            raise InputError(f"{where}.stiffness_wave = {spec['stiffness_wave']!r}: allowed {', '.join(STIFFNESS_WAVES)}")
        out.append(("stiffness_wave", spec["stiffness_wave"]))
    for key, (default, unit, _, _, lower, inclusive) in GEOMETRY_SPEC.items():
        if key not in spec:
            if default is None:
                raise InputError(f"{where}.{key}: missing ({unit}, {range_text(lower, inclusive)})")
            if default == "":
                continue
            value = default
        else:
            value = as_number(spec[key])
        upper, upper_inclusive = GEOMETRY_UPPER.get(key, (math.inf, True))
        out.append((key, check_number(f"{where}.{key}", value, lower, inclusive, upper, upper_inclusive, unit)))
    return tuple(out)


def mesh_geometry(geometry, z_driver: int, z_driven: int, internal: bool = False, where: str = "geometry",
                  face_width_m: float | None = None):
    """gearstudy.gearbox.geometry.MeshGeometry of a parsed geometry block.

    Gear 1 is the driver, gear 2 the driven, except for an internal (ring–planet) mesh: gear 1 the
    planet (driven), gear 2 the ring (driver), as gearstudy.gearbox.geometry takes them (the profile
    shifts swapped to match).

    Parameters
    ----------
    geometry : tuple of (str, float)
        A block from :func:`parse_geometry`.
    z_driver, z_driven : int
        Teeth of the mesh's driver and driven gear.
    internal : bool
        A ring–planet mesh (the driver is the ring).
    where : str
        Prefix of the error messages.
    face_width_m : float, optional
        Face width (m) instead of the block's; without either, 1 m (per-width values only).

    Returns
    -------
    gearstudy.gearbox.geometry.MeshGeometry

    Raises
    ------
    InputError
        What :func:`gearstudy.gearbox.geometry.mesh_parameters` refuses, with the block's key names
        (``x_driver``, ``module_mm``…) instead of the function's.
    """
    from gearstudy.gearbox.geometry import mesh_parameters

    g = dict(geometry)
    kwargs = {GEOMETRY_SPEC[k][3]: v * GEOMETRY_SPEC[k][2] for k, v in g.items() if k in GEOMETRY_SPEC}
    kwargs["face_width_m"] = face_width_m if face_width_m is not None else kwargs.get("face_width_m", 1.0)
    z1, z2 = (z_driven, z_driver) if internal else (z_driver, z_driven)
    names = {spec[3]: key for key, spec in GEOMETRY_SPEC.items()}
    if internal:  # gear 1 of the geometry is the planet (the mesh's driven gear)
        swap = {"1": "2", "2": "1"}
        kwargs = {(a[:-3] + swap[a[-3]] + "_m" if a.endswith(("1_m", "2_m")) else
                   a[:-1] + swap[a[-1]] if a in ("x1", "x2") else a): v for a, v in kwargs.items()}
        names = {(a[:-3] + swap[a[-3]] + "_m" if a.endswith(("1_m", "2_m")) else
                  a[:-1] + swap[a[-1]] if a in ("x1", "x2") else a): k for a, k in names.items()}
    try:
        return mesh_parameters(z1, z2, internal=internal, **kwargs)
    except ValueError as exc:
        text = str(exc)
        for arg, key in sorted(names.items(), key=lambda kv: -len(kv[0])):
            text = text.replace(f"geometry.{arg} ", f"geometry.{key} ")
        raise InputError(f"{where}: {text}") from None


def apply_geometry(where: str, values: dict, geometry, internal: bool = False) -> tuple:
    """Fill a mesh's numbers from its geometry block, in place.

    Base radii z·m·cos α/2 (given ones must agree within 1 %), contact_ratio = ε_α (unless given),
    and with a face width km = c_γα·b and km_var from the one- and two-pair levels (a given km_var
    stays); a helical mesh (β > 0) gets instead the smooth wave of its contact lines' length as
    ``km_harmonics`` (:func:`gearstudy.gearbox.geometry.helical_stiffness_harmonics`) unless km_var or
    km_harmonics is given or the block says ``stiffness_wave: rectangular`` (the ISO wave of ε_α, an
    upper bound of the variation, and fast); module_m is set from the block as well.

    Parameters
    ----------
    where : str
        Names the mesh in messages.
    values : dict
        The mesh's numbers: z_driver, z_driven, and rb_driver, rb_driven, contact_ratio, km, km_var as
        far as given (``None``: not given). Changed in place.
    geometry : tuple of (str, float)
        The block (:func:`parse_geometry`).
    internal : bool
        A ring–planet mesh.

    Returns
    -------
    tuple of str
        The keys it set (of rb_driver, rb_driven, contact_ratio, km, km_var, km_harmonics; module_m not
        listed).

    Raises
    ------
    InputError
        A given base radius more than 1 % off, ε_α outside 1 < ε < 2 with no contact_ratio given, km
        given as well as face_width_mm, or km missing with no face width; or what the geometry refuses.
    """
    g = mesh_geometry(geometry, values["z_driver"], values["z_driven"], internal, f"{where}.geometry")
    derived = []
    rb = {"rb_driver": g.rb2_m if internal else g.rb1_m, "rb_driven": g.rb1_m if internal else g.rb2_m}
    for key, expected in rb.items():
        given = values.get(key)
        if given is None:
            values[key] = expected
            derived.append(key)
        elif isinstance(given, (int, float)) and not isinstance(given, bool) and abs(given / expected - 1.0) > GEOMETRY_RB_RTOL:
            raise InputError(f"{where}.{key} = {given:g} m disagrees with the geometry block's z·m·cos α/2 = "
                             f"{expected:.6g} m by {100 * (given / expected - 1.0):+.1f} %: allowed within "
                             f"{100 * GEOMETRY_RB_RTOL:g} % (or leave {key} out)")
    if values.get("contact_ratio") is None:
        if not 1.0 < g.contact_ratio < 2.0:
            raise InputError(f"{where}.geometry: the contact ratio ε_α = {g.contact_ratio:.4g} is outside the "
                             f"stiffness wave's 1 < ε < 2: give contact_ratio")
        values["contact_ratio"] = g.contact_ratio
        derived.append("contact_ratio")
    if "face_width_mm" in dict(geometry):
        if values.get("km") is not None:
            raise InputError(f"{where}.km: given as well as geometry.face_width_mm, which fixes km = c_γα·b = "
                             f"{g.km_N_m:.6g} N/m: give one of them")
        values["km"] = g.km_N_m
        derived.append("km")
        wave = dict(geometry).get("stiffness_wave", "contact_lines")
        if values.get("km_var") is None and g.overlap_ratio > 0.0 and not values.get("km_harmonics") \
                and wave == "contact_lines":
            # a helical mesh: the wave of the contact lines' length, smooth (gearstudy.gearbox.geometry)
            from gearstudy.gearbox.geometry import helical_stiffness_harmonics

            values["km_var"] = 0.0
            values["km_harmonics"] = helical_stiffness_harmonics(g.contact_ratio, g.overlap_ratio, g.km_var)
            derived += ["km_var", "km_harmonics"]
        elif values.get("km_var") is None and not values.get("km_harmonics"):
            values["km_var"] = g.km_var
            derived.append("km_var")
    elif values.get("km") is None:
        raise InputError(f"{where}.km: missing (N/m; or geometry.face_width_mm, from which ISO 6336-1 gives it)")
    values["module_m"] = dict(geometry)["module_mm"] * 1e-3
    return tuple(derived)


def geometry_as_dict(geometry) -> dict:
    """A parsed geometry block as a train file writes it (defaults left out).

    Parameters
    ----------
    geometry : tuple of (str, float)
        A block from :func:`parse_geometry`.

    Returns
    -------
    dict
    """
    return {k: v for k, v in geometry if k not in GEOMETRY_SPEC or v != GEOMETRY_SPEC[k][0]}


def mesh_group_label(names, universe=None, every: bool = True) -> str:
    """One label for a set of meshes, exact but short.

    Names that share a dotted prefix (the meshes of one planetary stage) as ``ps1.sun-p{1,2,3}``, or
    ``ps1.* (6 meshes)`` when they are every mesh of that prefix in ``universe`` (all the meshes talked
    about); ``every mesh`` when they are the whole universe (and ``every``).

    Parameters
    ----------
    names : iterable of str
        The meshes to label.
    universe : iterable of str, optional
        All the meshes talked about.
    every : bool
        Say ``every mesh`` when ``names`` is the whole universe.

    Returns
    -------
    str
        A single name as it is; groups joined by ``", "``.
    """
    names = list(names)
    if len(names) == 1:
        return names[0]
    if every and universe is not None and set(names) == set(universe):
        return "every mesh"

    def stage(n):
        return n[:n.find(".") + 1] if "." in n else n
    by_stage: dict[str, list[str]] = {}
    for n in names:
        by_stage.setdefault(stage(n), []).append(n)
    parts = []
    for prefix, group in by_stage.items():
        if len(group) == 1 or prefix == group[0]:
            parts.extend(group)
        elif universe is not None and len(group) == sum(stage(u) == prefix for u in universe):
            parts.append(f"{prefix}* ({len(group)} meshes)")
        else:
            common = os.path.commonprefix(group)
            common = common if len(common) > len(prefix) else prefix
            parts.append(common + "{" + ",".join(g[len(common):] for g in group) + "}")
    return ", ".join(parts)


def group_meshes(pairs) -> list[tuple[str, object]]:
    """(mesh, value) pairs to (label, value): meshes with equal values merged under one label.

    Labels by :func:`mesh_group_label`, in first-seen order (a summary of 13 meshes in a few statements).

    Parameters
    ----------
    pairs : iterable of (str, object)
        (mesh name, value); values must be hashable.

    Returns
    -------
    list of (str, object)
    """
    pairs = list(pairs)
    groups: dict = {}
    for name, value in pairs:
        groups.setdefault(value, []).append(name)
    universe = [name for name, _ in pairs]
    return [(mesh_group_label(names, universe), value) for value, names in groups.items()]


@dataclasses.dataclass(frozen=True)
class Body:
    """A rigid body of a train.

    Parameters
    ----------
    name : str
        Non-empty, without ``.``, not ``ground`` (a planet is named by its stage, ``<stage>.p1``).
    inertia : float
        Polar inertia (kg·m², > 0).
    blank : tuple
        The train file's ``blank`` block it was computed from (:func:`gearstudy.gearbox.solids.blank_properties`),
        () when typed.
    """
    name: str
    inertia: float        # polar inertia (kg·m²)
    blank: tuple = ()     # the file's blank block ((key, value), ...) the inertia came from; () if typed


@dataclasses.dataclass(frozen=True)
class Shaft:
    """A torsional shaft between two bodies, or from a body to ground.

    Parameters
    ----------
    a : str
        A body.
    b : str
        Another body, or ``GROUND`` (``"ground"``).
    k : float
        Torsional stiffness (N·m/rad, ≥ 0).
    c : float
        Torsional damping (N·m·s/rad, ≥ 0).
    inertia : float
        The shaft's own polar inertia (kg·m², ≥ 0), lumped half onto each end body (a ground end's
        half is lost).
    dimensions : tuple
        The train file's dimension keys it was computed from ((key, value), ...; ``SHAFT_DIMENSION_SPEC``),
        () when k was typed.
    """
    a: str
    b: str                # a body, or GROUND
    k: float              # torsional stiffness (N·m/rad)
    c: float              # torsional damping (N·m·s/rad)
    inertia: float = 0.0  # its own polar inertia (kg·m²), half to each end
    dimensions: tuple = ()


@dataclasses.dataclass(frozen=True)
class Mesh:
    """A backlash mesh between a driver and a driven body.

    The ranges (``MESH_SPEC``) are checked when a :class:`Train` is built, each error naming the key.

    Parameters
    ----------
    name : str
        Non-empty, without ``.`` (a planetary mesh: ``<stage>.sun-p1``), not a body's name.
    driver, driven : str
        The driving and the driven body (different bodies).
    z_driver, z_driven : int
        Teeth (whole numbers ≥ 1).
    rb_driver, rb_driven : float
        Base radii (m, > 0).
    km : float
        Mean mesh stiffness (N/m, > 0).
    cm : float
        Mesh damping (N·s/m, ≥ 0).
    backlash_m : float
        Backlash b, half-width of the dead zone (m, ≥ 0).
    em : float
        Mean transmission error (m, any finite value).
    er : float
        Transmission-error amplitude (m, ≥ 0).
    phi : float
        Transmission-error phase (rad; default 0).
    km_var : float
        Stiffness wave: peak-to-peak over k_m (≥ 0 and < 1/(ε − 1); default 0: constant).
    contact_ratio : float
        Contact ratio ε of the stiffness wave (> 1 and < 2; default 1.6).
    module_m : float
        Module (m, > 0; default NaN: none). Optional: the sanity checks compare the base radii with it.
    km_lag : float
        The stiffness wave's lag behind the mesh's phase origin, in mesh periods (≥ 0 and < 1; a
        planetary mesh: its mesh phasing): two tooth pairs while (f t − km_lag) mod 1 < ε − 1.
    te_harmonics : tuple of (int, float, float)
        Harmonics n ≥ 2 of the transmission error as (order n, amplitude (m), phase (rad)), sorted by
        order: e += Σ amplitude·sin(n ω t + phase); () for the single harmonic er, phi.
    km_harmonics : tuple of (int, float, float)
        The smooth stiffness wave as (order n ≥ 1, amplitude k_n, phase ψ_n (rad)), sorted by order:
        k(t) = k_m (1 − Σ k_n cos(n ω (t − km_lag/f) + ψ_n)); () without (km_var: the rectangular
        wave). Not together with km_var > 0.
    terms : tuple of (str, float)
        A planetary mesh (see gearstudy.gearbox.planetary): its direction vector as (body,
        coefficient); empty for a parallel mesh.
    carrier : str
        The carrier a planetary mesh's tooth-passing is relative to ("" for a parallel mesh).
    internal : bool
        Ring–planet: the driver (the ring) is an internal gear.
    geometry : tuple of (str, float)
        The mesh's ``geometry`` block as given (file keys and units, defaults filled in); () without one.
    derived : tuple of str
        The mesh keys the block fixed (rb_driver, rb_driven, contact_ratio, km, km_var); not compared.
    """
    name: str
    driver: str
    driven: str
    z_driver: int
    z_driven: int
    rb_driver: float      # base radii (m)
    rb_driven: float
    km: float             # mean mesh stiffness (N/m)
    cm: float             # mesh damping (N·s/m)
    backlash_m: float     # half-width of the dead zone (m)
    em: float             # mean transmission error (m)
    er: float             # transmission-error amplitude (m)
    phi: float = 0.0      # transmission-error phase (rad)
    km_var: float = 0.0   # stiffness wave: peak-to-peak over k_m (0: constant)
    contact_ratio: float = 1.6
    module_m: float = math.nan
    km_lag: float = 0.0   # the stiffness wave's lag in mesh periods (a planetary mesh: its mesh phasing)
    # harmonics n ≥ 2 of the transmission error as (order n, amplitude (m), phase (rad)), sorted by
    # order: e += Σ amplitude·sin(n ω t + phase); () for the single harmonic er, phi
    te_harmonics: tuple[tuple[int, float, float], ...] = ()
    # the smooth stiffness wave as (order n ≥ 1, amplitude k_n, phase ψ_n (rad)), sorted by order:
    # k(t) = k_m (1 − Σ k_n cos(n ω (t − km_lag/f) + ψ_n)); () without (km_var: the rectangular wave)
    km_harmonics: tuple[tuple[int, float, float], ...] = ()
    # a planetary mesh (see gearstudy.gearbox.planetary): its direction vector and the carrier its
    # tooth-passing is relative to; empty for a parallel mesh
    terms: tuple[tuple[str, float], ...] = ()
    carrier: str = ""
    internal: bool = False   # ring–planet: the driver (the ring) is an internal gear
    # the mesh's ``geometry`` block as given (file keys and units, defaults filled in), and the
    # mesh keys it fixed (rb_driver, rb_driven, contact_ratio, km, km_var); () without one
    geometry: tuple[tuple[str, float], ...] = ()
    derived: tuple[str, ...] = dataclasses.field(default=(), compare=False)

    @property
    def line(self) -> tuple[tuple[str, float], ...]:
        """c_j as (body, coefficient) pairs: δ = Σ coefficient·θ_body − e.  A parallel mesh:
        (driver, +rb_driver), (driven, −rb_driven); a planetary mesh: up to three bodies
        (sun or ring, planet, carrier; a grounded member has no term)."""
        if self.terms:
            return self.terms
        return (self.driver, self.rb_driver), (self.driven, -self.rb_driven)

    @property
    def smooth(self) -> bool:
        """The stiffness is the smooth wave of km_harmonics."""
        return bool(self.km_harmonics)

    def stiffness_factor(self, phase) -> np.ndarray:
        """k(t)/k_m of the smooth wave at the mesh-phase fraction(s) f t (the lag is applied here).

        Parameters
        ----------
        phase : float or array_like
            Mesh phase f t in mesh periods (not reduced mod 1).

        Returns
        -------
        numpy.ndarray
            1 − Σ k_n cos(2π n (phase − km_lag) + ψ_n), shaped as ``phase`` (ones without km_harmonics).
        """
        u = 2.0 * np.pi * (np.asarray(phase, dtype=float) - self.km_lag)
        out = np.ones_like(u)
        for n, a, psi in self.km_harmonics:
            out = out - a * np.cos(n * u + psi)
        return out

    def stiffness_factors(self) -> tuple[float, ...]:
        """k_m multipliers of the wave's stages: two tooth pairs for the mesh-period fraction s < ε − 1, then one.

        Returns
        -------
        tuple of float
            (1 + km_var(2 − ε), 1 − km_var(ε − 1)); (1,) without the wave. The mean is k_m.
        """
        if self.km_var == 0.0:
            return (1.0,)
        eps = self.contact_ratio
        return 1.0 + self.km_var * (2.0 - eps), 1.0 - self.km_var * (eps - 1.0)


@dataclasses.dataclass(frozen=True)
class Train:
    """A gear train (see the module docstring); validated on construction.

    Frozen. Built from a train file by :func:`gearstudy.gearbox.train_file.load_train`, from the
    paper's pair by :func:`pair_train`, or directly; a changed copy is :meth:`with_value` (or
    ``dataclasses.replace``, validated again). Nominal speeds, the mesh frequencies and the fundamental
    period T0 follow from ``speed_body``, ``speed_rpm`` and the tooth numbers.

    Parameters
    ----------
    bodies : tuple of Body
        At least one; names unique.
    shafts : tuple of Shaft
        Between bodies, or from a body to ground.
    meshes : tuple of Mesh
        At least one; names unique and different from the bodies'.
    torques : tuple of (str, float)
        Applied torques as (body, N·m), + in the body's θ direction.
    speed_body : str
        The body whose nominal speed is given.
    speed_rpm : float
        Its nominal speed (rpm, > 0); every other speed follows by the tooth numbers.
    mesh_damping : {"always", "contact"}
        Mesh damping at all times (eq. (6), default) or only while the teeth touch.
    stages : tuple of PlanetaryStage
        Planetary stages (gearstudy.gearbox.planetary.PlanetaryStage): their planets and meshes are in
        ``bodies`` and ``meshes``; the stage gives kinematics, carrier mass and phasing.
    source : str
        Where it was read ('train file two_stage.yaml'): the prefix of every error message; not compared.
    validated : bool
        Built from values already checked (``pair_train``: a GearPair checked every value): skip the
        checks once; a ``replace()`` of the train is checked again. Not compared.

    Raises
    ------
    InputError
        One error naming the first bad key: a body, shaft, mesh, torque or stage entry that is missing,
        unknown or out of range; a train that is not connected to the speed body; a loop whose tooth
        numbers disagree; a planetary stage whose speeds are not fixed; or a fundamental period of more
        than ``MAX_LONG_HARMONIC`` periods of the fastest mesh.
    """

    bodies: tuple[Body, ...]
    shafts: tuple[Shaft, ...]
    meshes: tuple[Mesh, ...]
    torques: tuple[tuple[str, float], ...]   # (body, N·m in its θ direction)
    speed_body: str
    speed_rpm: float
    mesh_damping: str = "always"
    stages: tuple = ()    # planetary stages (gearstudy.gearbox.planetary.PlanetaryStage): their planets and meshes
    #                       are in bodies and meshes; the stage gives kinematics, carrier mass and phasing
    source: str = dataclasses.field(default="train", compare=False)  # where it was read: for messages
    validated: bool = dataclasses.field(default=False, compare=False, repr=False)  # built from checked values

    def __post_init__(self):
        if not self.validated:
            _validate(self)
        object.__setattr__(self, "validated", False)  # a replace() of this train is checked again

    # ---- names and parameters

    @cached_property
    def index(self) -> dict[str, int]:
        """Position of each body by name (the row of the matrices)."""
        return {b.name: i for i, b in enumerate(self.bodies)}

    @property
    def body_names(self) -> tuple[str, ...]:
        """The bodies' names, in order."""
        return tuple(b.name for b in self.bodies)

    @property
    def mesh_names(self) -> tuple[str, ...]:
        """The meshes' names, in order."""
        return tuple(m.name for m in self.meshes)

    def mesh(self, name: str) -> Mesh:
        """The mesh named ``name``.

        Parameters
        ----------
        name : str

        Returns
        -------
        Mesh

        Raises
        ------
        InputError
            No mesh of that name.
        """
        for m in self.meshes:
            if m.name == name:
                return m
        raise InputError(f"no mesh named {name!r}: allowed {', '.join(self.mesh_names)}")

    def parameter_keys(self) -> tuple[str, ...]:
        """Every key :meth:`with_value` accepts: speed_rpm, <mesh>.<key>, <body>.inertia, <body>.torque.

        <mesh>.<key> for every number of ``MESH_SPEC`` but module_m; <body>.torque for the bodies with an
        applied torque.

        Returns
        -------
        tuple of str
        """
        return (("speed_rpm",) + tuple(f"{m.name}.{k}" for m in self.meshes for k in MESH_NUMBERS if k != "module_m")
                + tuple(f"{b.name}.inertia" for b in self.bodies) + tuple(f"{b}.torque" for b, _ in self.torques))

    def value(self, key: str) -> float:
        """The current value of one parameter key.

        Parameters
        ----------
        key : str
            ``speed_rpm``, ``<mesh>.<key>``, ``<body>.inertia`` or ``<body>.torque`` (the body's applied
            torques summed, N·m).

        Returns
        -------
        float

        Raises
        ------
        InputError
            An unknown key (the message lists the allowed forms, meshes and bodies).
        """
        if key == "speed_rpm":
            return self.speed_rpm
        owner, _, field = key.rpartition(".")
        if field == "inertia" and owner in self.index:
            return self.bodies[self.index[owner]].inertia
        if field == "torque" and owner in self.index:
            return float(sum(v for b, v in self.torques if b == owner))
        if owner in self.mesh_names and field in MESH_NUMBERS:
            return getattr(self.mesh(owner), field)
        raise InputError(f"unknown train parameter {key!r}: allowed speed_rpm, <mesh>.<key> "
                         f"(mesh {', '.join(self.mesh_names)}; key {', '.join(MESH_NUMBERS)}), <body>.inertia, <body>.torque "
                         f"(body {', '.join(self.body_names)})")

    def with_value(self, key: str, value) -> "Train":
        """The train with one parameter changed; validated, the key named on error.

        Parameters
        ----------
        key : str
            ``speed_rpm``, ``<mesh>.<key>`` (``stage2.backlash_m``), ``<body>.inertia`` (``inter.inertia``),
            ``<body>.torque`` (N·m, replacing what the file gives the body) or ``mesh_damping``. A number
            the mesh's geometry block fixed is typed from then on (km: the block then gives only the module).
        value : float or str
            The new value (str for mesh_damping).

        Returns
        -------
        Train

        Raises
        ------
        InputError
            An unknown key, or a value the train refuses.
        """
        if key == "mesh_damping":
            return dataclasses.replace(self, mesh_damping=value)
        self.value(key)  # names the key if it is unknown
        if key == "speed_rpm":
            return dataclasses.replace(self, speed_rpm=value)
        owner, _, field = key.rpartition(".")
        if field == "torque":  # the applied torque on a body (N·m), replacing what the file gives it
            torques = tuple((b, v) for b, v in self.torques if b != owner) + ((owner, value),)
            return dataclasses.replace(self, torques=torques)
        if field == "inertia":
            bodies = tuple(dataclasses.replace(b, inertia=value, blank=()) if b.name == owner else b for b in self.bodies)
            return dataclasses.replace(self, bodies=bodies)
        meshes = tuple(_set_mesh(m, field, value) if m.name == owner else m for m in self.meshes)
        return dataclasses.replace(self, meshes=meshes)

    # ---- kinematics

    @property
    def grounded(self) -> bool:
        """A spring to ground: a connected train then has no rigid-body rotation."""
        return any(s.b == GROUND and s.k > 0.0 for s in self.shafts)

    @cached_property
    def speed_ratios(self) -> tuple[Fraction, ...]:
        """Nominal speed of every body over the speed body's (exact, from the tooth numbers)."""
        return _speed_ratios(self)

    @property
    def speeds_rpm(self) -> np.ndarray:
        """Nominal speed of every body (rpm), in body order."""
        return np.array([float(r) * self.speed_rpm for r in self.speed_ratios])

    def speed_ratio(self, body: str) -> Fraction:
        """Nominal speed of a body (0 for ground) over the speed body's."""
        return Fraction(0) if body == GROUND else self.speed_ratios[self.index[body]]

    @cached_property
    def _teeth_rates(self) -> tuple[Fraction, ...]:
        """Teeth through each mesh per turn of the speed body (a planetary mesh: relative to its carrier)."""
        return tuple(abs((Fraction(1) if m.driver == self.speed_body else self.speed_ratio(m.driver))
                         - (self.speed_ratio(m.carrier) if m.carrier else 0)) * m.z_driver for m in self.meshes)

    @cached_property
    def _teeth_gcd(self) -> Fraction:
        return _fraction_gcd(self._teeth_rates)

    @cached_property
    def harmonics(self) -> tuple[int, ...]:
        """Mesh periods of each mesh in the fundamental period T0."""
        if len(self.meshes) == 1:
            return (1,)
        return tuple(int(r / self._teeth_gcd) for r in self._teeth_rates)

    @cached_property
    def fundamental_hz(self) -> float:
        """1/T0: the gcd of the mesh frequencies."""
        if len(self.meshes) == 1 and self.meshes[0].driver == self.speed_body:  # the pair: its mesh frequency
            return self.meshes[0].z_driver * self.speed_rpm / 60.0
        return float(self._teeth_gcd) * self.speed_rpm / 60.0

    @cached_property
    def mesh_hz(self) -> np.ndarray:
        """Mesh frequency of every mesh (Hz; a planetary mesh: relative to its carrier)."""
        if len(self.meshes) == 1:
            return np.array([self.fundamental_hz])
        return np.array([float(r) * self.speed_rpm / 60.0 for r in self._teeth_rates])

    def figure_meshes(self, limit: int = 6) -> tuple[str, ...]:
        """The meshes a case figure has a row for: every mesh up to ``limit``; beyond, the first of
        each set with the same mesh frequency and kind (the planets of one sun, of one ring); the
        tables keep every mesh."""
        if len(self.meshes) <= limit:
            return self.mesh_names
        seen, out = set(), []
        for m, rate in zip(self.meshes, self._teeth_rates):
            if (rate, m.internal, m.carrier) not in seen:
                seen.add((rate, m.internal, m.carrier))
                out.append(m.name)
        return tuple(out)

    @cached_property
    def fundamental_period_s(self) -> float:
        """T0 = 1/fundamental_hz (s): the forcing repeats after it."""
        return 1.0 / self.fundamental_hz

    @property
    def long_period(self) -> bool:
        """T0 holds more than MAX_HARMONIC periods of the fastest mesh: too long for shooting over
        T0; the solver classifies the train from a long window instead."""
        return max(self.harmonics) > MAX_HARMONIC

    def long_period_text(self) -> str:
        """Why: 'T0 = 1234 s = 56789 periods of the fastest mesh m exceeds 10000'."""
        j = max(range(len(self.meshes)), key=lambda i: self.harmonics[i])
        return (f"T0 = {self.fundamental_period_s:.5g} s = {self.harmonics[j]} periods of the fastest mesh "
                f"{self.meshes[j].name!r} exceeds {MAX_HARMONIC}")

    # ---- the linear structure

    @cached_property
    def _matrices(self) -> tuple:
        """(inertia, K, C, lines, torque) built in one pass."""
        n, index = len(self.bodies), self.index
        K, C = np.zeros((n, n)), np.zeros((n, n))
        inertia = np.array([b.inertia for b in self.bodies])
        for s in self.shafts:
            i = index[s.a]
            inertia[i] += 0.5 * s.inertia   # the shaft's inertia lumped half onto each end
            if s.b != GROUND:
                inertia[index[s.b]] += 0.5 * s.inertia
            K[i, i] += s.k
            C[i, i] += s.c
            if s.b != GROUND:
                j = index[s.b]
                for out, value in ((K, s.k), (C, s.c)):
                    out[j, j] += value
                    out[i, j] -= value
                    out[j, i] -= value
        L = np.zeros((len(self.meshes), n))
        for j, m in enumerate(self.meshes):
            for body, coef in m.line:
                L[j, index[body]] += coef
        torque = np.zeros(n)
        for body, value in self.torques:
            torque[index[body]] += value
        for stage in self.stages:  # the planets' mass rides on the carrier
            if stage.carrier != GROUND:
                inertia[index[stage.carrier]] += stage.carrier_inertia_added
        return inertia, K, C, L, torque

    @property
    def inertia(self) -> np.ndarray:
        """Polar inertia of every body (kg·m²): with half of each shaft's own inertia at either end, and the
        carriers with their planets' mass N·m_p·r_c²."""
        return self._matrices[0]

    @property
    def stiffness(self) -> np.ndarray:
        """K of the shafts (N·m/rad)."""
        return self._matrices[1]

    @property
    def damping(self) -> np.ndarray:
        """C of the shafts (N·m·s/rad)."""
        return self._matrices[2]

    @property
    def lines(self) -> np.ndarray:
        """(meshes, bodies): row j is c_j, δ_j = c_j·q − e_j."""
        return self._matrices[3]

    @property
    def torque(self) -> np.ndarray:
        """Applied torque on every body (N·m), in body order."""
        return self._matrices[4]

    @property
    def phasing(self) -> list[dict]:
        """The mesh phasing of every planetary stage, one row per planet (PlanetaryStage.phasing)."""
        return [row for stage in self.stages for row in stage.phasing]

    def as_dict(self, expanded: bool = False) -> dict:
        """The train as a train file would write it.

        Planetary stages as ``planetary`` entries, a planet or stage mesh changed by :meth:`with_value` in
        the stage's ``set``; a mesh with a geometry block without what the block fixes.

        Parameters
        ----------
        expanded : bool
            The train as the model sees it instead, for :mod:`gearstudy.reference.train`: the planets as
            bodies, the carriers' inertia with the planets' mass, every stage mesh with its ``line``
            {body: coefficient}, ``carrier`` and ``internal``.

        Returns
        -------
        dict
            The mapping :func:`gearstudy.gearbox.train_file.train_from_mapping` reads (not expanded).
        """
        own_bodies = {n for st in self.stages for n in st.planet_names}
        own_meshes = {n for st in self.stages for n in st.mesh_names}

        def mesh_dict(m):
            d = {k: v for k, v in dataclasses.asdict(m).items() if not (k == "module_m" and math.isnan(v))
                 and not (k == "km_lag" and v == 0.0)
                 and k not in ("terms", "carrier", "internal", "geometry", "derived", "te_harmonics", "km_harmonics")}
            if m.te_harmonics:
                d["te_harmonics"] = te_harmonics_as_list(m.te_harmonics)
            if m.km_harmonics:
                d["km_harmonics"] = km_harmonics_as_list(m.km_harmonics)
            if m.geometry and not m.terms and not expanded:  # the block, without what it fixes
                d = {k: v for k, v in d.items() if k not in m.derived and k != "module_m"}
                d["geometry"] = geometry_as_dict(m.geometry)
            if m.terms:
                d.update(line={b: c for b, c in m.terms}, carrier=m.carrier, internal=m.internal)
            return d

        if expanded:
            return {
                "bodies": {b.name: {"inertia": float(i)} for b, i in zip(self.bodies, self.inertia)},
                "shafts": [{"between": [s.a, s.b], "k": s.k, "c": s.c} for s in self.shafts],
                "meshes": [mesh_dict(m) for m in self.meshes],
                "torques": dict(self.torques),
                "speed": {"body": self.speed_body, "rpm": self.speed_rpm},
                "mesh_damping": self.mesh_damping,
            }
        out = {
            "bodies": {b.name: ({"blank": block_as_dict(b.blank, BLANK_SPEC)} if b.blank else {"inertia": b.inertia})
                       for b in self.bodies if b.name not in own_bodies},
            "shafts": [{"between": [s.a, s.b], **({"k": s.k} if not s.dimensions else
                                                  block_as_dict(s.dimensions, SHAFT_DIMENSION_SPEC)), "c": s.c}
                       for s in self.shafts],
            "meshes": [mesh_dict(m) for m in self.meshes if m.name not in own_meshes],
            "torques": dict(self.torques),
            "speed": {"body": self.speed_body, "rpm": self.speed_rpm},
            "mesh_damping": self.mesh_damping,
        }
        if self.stages:
            bodies = {b.name: b for b in self.bodies}
            meshes = {m.name: m for m in self.meshes}
            out["planetary"] = []
            for st in self.stages:
                entry, changed = st.as_dict(), {}
                for b in st.planets():
                    if bodies[b.name] != b:
                        changed[f"{b.name.split('.', 1)[1]}.inertia"] = bodies[b.name].inertia
                for m in st.meshes():
                    for key in MESH_NUMBERS:
                        new = getattr(meshes[m.name], key)
                        if key != "module_m" and new != getattr(m, key):
                            changed[f"{m.name.split('.', 1)[1]}.{key}"] = new
                if changed:
                    entry["set"] = changed
                out["planetary"].append(entry)
        return out


def _set_mesh(m: Mesh, field: str, value) -> Mesh:
    """The mesh with one number changed; a number its geometry block fixed is typed from then on
    (km: the face width is dropped from the block, which then gives only the module)."""
    derived, geometry = m.derived, m.geometry
    if field in derived:
        derived = tuple(k for k in derived if k != field)
        if field == "km":  # without the face width the block no longer gives km_var either
            geometry = tuple((k, v) for k, v in geometry if k != "face_width_mm")
            derived = tuple(k for k in derived if k != "km_var")
    return dataclasses.replace(m, **{field: value}, geometry=geometry, derived=derived)


def _fraction_gcd(values) -> Fraction:
    num, den = 0, 1
    for v in values:
        num = math.gcd(num * v.denominator, v.numerator * den)
        den = den * v.denominator
        g = math.gcd(num, den)
        num, den = num // g, den // g
    return Fraction(num, den)


def _speed_ratios(train: Train) -> tuple[Fraction, ...]:
    """Through inter-body shafts (same speed), parallel meshes (tooth ratio) and planetary stages
    (Willis: z_s (n_s − n_c) + z_r (n_r − n_c) = 0 fixes one of sun, ring, carrier from the other
    two, ground turning at 0; a planet turns at n_c − (n_s − n_c) z_s/z_p), until nothing changes."""
    index = train.index
    links = {name: [] for name in index}
    for s in train.shafts:
        if s.b != GROUND:
            links[s.a].append((s.b, Fraction(1), f"shaft between {s.a} and {s.b}"))
            links[s.b].append((s.a, Fraction(1), f"shaft between {s.a} and {s.b}"))
    for m in train.meshes:
        if m.carrier:  # a planetary mesh: its stage's equations
            continue
        links[m.driver].append((m.driven, Fraction(m.z_driver, m.z_driven), f"mesh {m.name!r}"))
        links[m.driven].append((m.driver, Fraction(m.z_driven, m.z_driver), f"mesh {m.name!r}"))
    ratio = {train.speed_body: Fraction(1), GROUND: Fraction(0)}

    def found(body, r, what):
        if body not in ratio:
            ratio[body] = r
            queue.append(body)
        elif ratio[body] != r:
            raise InputError(f"{train.source}: {what} closes a loop whose tooth numbers disagree: body {body!r} "
                             f"would turn at {float(ratio[body]):g} and {float(r):g} times the speed of "
                             f"{train.speed_body!r}")

    queue = [train.speed_body]
    changed = True
    while changed:
        while queue:
            a = queue.pop(0)
            for b, factor, what in links.get(a, ()):
                found(b, ratio[a] * factor, what)
        changed = False
        for st in train.stages:
            what = f"planetary stage {st.name!r}"
            s, r, c = (ratio.get(x) for x in st.members)
            known = sum(v is not None for v in (s, r, c))
            if known == 2:
                if c is None:  # (z_s + z_r) n_c = z_s n_s + z_r n_r
                    found(st.carrier, (st.z_sun * s + st.z_ring * r) / (st.z_sun + st.z_ring), what)
                elif s is None:
                    found(st.sun, c - Fraction(st.z_ring, st.z_sun) * (r - c), what)
                else:
                    found(st.ring, c - Fraction(st.z_sun, st.z_ring) * (s - c), what)
                changed = True
            elif known == 3:
                if st.z_sun * (s - c) + st.z_ring * (r - c) != 0:
                    raise InputError(f"{train.source}: {what}: the speeds of sun, ring and carrier given by the rest "
                                     f"of the train ({float(s):g}, {float(r):g}, {float(c):g} times the speed of "
                                     f"{train.speed_body!r}) break z_sun (n_sun − n_carrier) + z_ring (n_ring − "
                                     f"n_carrier) = 0")
                for planet in st.planet_names:
                    if planet not in ratio:
                        found(planet, c - (s - c) * Fraction(st.z_sun, st.z_planet), what)
                        changed = True
    for st in train.stages:
        unknown = [x for x in st.members if x not in ratio]
        if unknown:
            raise InputError(f"{train.source}: planetary stage {st.name!r}: the speeds of "
                             f"{' and '.join(unknown)} are not fixed: connect one of them to the speed body "
                             f"{train.speed_body!r} (or make it {GROUND})")
        if ratio[st.sun] == ratio[st.carrier]:
            raise InputError(f"{train.source}: planetary stage {st.name!r}: sun and carrier turn together, so no "
                             f"tooth passes a planet (mesh frequency 0)")
    missing = [name for name in index if name not in ratio]
    if missing:
        raise InputError(f"{train.source}: bodies.{missing[0]} is not connected to the speed body "
                         f"{train.speed_body!r} through meshes or shafts between bodies")
    return tuple(ratio[name] for name in index)


def _validate(t: Train) -> None:
    src = t.source
    names = [b.name for b in t.bodies]
    if not names:
        raise InputError(f"{src}: bodies: at least one body is needed")
    stage_bodies = {n for st in t.stages for n in st.planet_names}
    stage_meshes = {n for st in t.stages for n in st.mesh_names}
    for i, b in enumerate(t.bodies):
        if b.name in stage_bodies:  # a planet, named by its stage
            check_number(f"{src}: bodies.{b.name}.inertia", b.inertia, 0.0, False, unit="kg·m²")
            continue
        if not isinstance(b.name, str) or not b.name or b.name == GROUND or "." in b.name:
            raise InputError(f"{src}: bodies: name {b.name!r} is not allowed (a non-empty name without '.', "
                             f"not {GROUND!r})")
        if b.name in names[:i]:
            raise InputError(f"{src}: bodies.{b.name} is named twice")
        check_number(f"{src}: bodies.{b.name}.inertia", b.inertia, 0.0, False, unit="kg·m²")
    allowed = ", ".join(n for n in names if n not in stage_bodies)
    missing = stage_bodies - set(names)
    if missing:
        raise InputError(f"{src}: planetary: the planet {sorted(missing)[0]!r} is not among the bodies")
    for i, st in enumerate(t.stages):
        where = f"{src}: planetary[{i}] ({st.name})"
        if st.name in names or st.name in [m.name for m in t.meshes] or st.name in [x.name for x in t.stages[:i]]:
            raise InputError(f"{where}.name: {st.name!r} also names a body, a mesh or another stage")
        for member, body in zip(("sun", "ring", "carrier"), st.members):
            if body != GROUND and (body not in names or body in stage_bodies):
                raise InputError(f"{where}.{member}.body = {body!r} is not a body: allowed {allowed}, {GROUND}")
    for i, s in enumerate(t.shafts):
        where = f"{src}: shafts[{i}]"
        for end in (s.a, s.b):
            if (end not in names or end in stage_bodies) and end != GROUND:
                raise InputError(f"{where}.between names {end!r}, which is not a body: allowed {allowed}, {GROUND}")
        if s.a == s.b or s.a == GROUND:
            raise InputError(f"{where}.between = [{s.a}, {s.b}]: a shaft joins a body to another body or to "
                             f"{GROUND} (write the body first)")
        check_number(f"{where}.k", s.k, 0.0, True, unit="N·m/rad")
        check_number(f"{where}.c", s.c, 0.0, True, unit="N·m·s/rad")
    if not t.meshes:
        raise InputError(f"{src}: meshes: at least one mesh is needed")
    mesh_names = [m.name for m in t.meshes]
    for i, m in enumerate(t.meshes):
        where = f"{src}: meshes[{i}]"
        if not isinstance(m.name, str) or not m.name or ("." in m.name and m.name not in stage_meshes):
            raise InputError(f"{where}.name = {m.name!r}: a non-empty name without '.' is needed")
        where = f"{where} ({m.name})"
        if m.name in mesh_names[:i]:
            raise InputError(f"{where}.name: mesh {m.name!r} is named twice")
        if m.name in names:
            raise InputError(f"{where}.name: {m.name!r} is also a body name (keys like {m.name}.backlash_m "
                             f"must name one thing)")
        if m.terms:
            for body, _ in m.terms:
                if body not in names:
                    raise InputError(f"{where}: its line names {body!r}, which is not a body")
        for key in ("driver", "driven"):
            if m.terms and getattr(m, key) == GROUND:
                continue
            if getattr(m, key) not in names or (not m.terms and getattr(m, key) in stage_bodies):
                raise InputError(f"{where}.{key} = {getattr(m, key)!r} is not a body: allowed {allowed}")
        if m.driver == m.driven:
            raise InputError(f"{where}: driver and driven are the same body {m.driver!r}")
        for key in MESH_NUMBERS:
            _, unit, _, lower, inclusive, upper, upper_inclusive = MESH_SPEC[key]
            value = getattr(m, key)
            if key == "module_m" and isinstance(value, float) and math.isnan(value):
                continue
            if key == "km_var":
                upper, upper_inclusive = 1.0 / (m.contact_ratio - 1.0), False
            check_number(f"{where}.{key}", value, lower, inclusive, upper, upper_inclusive, unit,
                         integer=key in INTEGER_KEYS)
        check_te_harmonics(f"{where}.te_harmonics", m.te_harmonics)
        check_km_harmonics(f"{where}.km_harmonics", m.km_harmonics)
        if m.km_harmonics and m.km_var > 0.0:
            raise InputError(f"{where}: km_var (the rectangular stiffness wave) and km_harmonics (the smooth one) "
                             f"are both given: one stiffness wave per mesh")
    for body, value in t.torques:
        if body not in names or body in stage_bodies:
            raise InputError(f"{src}: torques.{body}: not a body: allowed {allowed}")
        check_number(f"{src}: torques.{body}", value, unit="N·m")
    if t.speed_body not in names:
        raise InputError(f"{src}: speed.body = {t.speed_body!r} is not a body: allowed {allowed}")
    check_number(f"{src}: speed.rpm", t.speed_rpm, 0.0, False, unit="rpm")
    if t.mesh_damping not in MESH_DAMPING:
        raise InputError(f"{src}: mesh_damping = {t.mesh_damping!r}: allowed one of {', '.join(MESH_DAMPING)}")
    t.speed_ratios  # connectivity and consistent loops
    if max(t.harmonics) > MAX_LONG_HARMONIC:
        raise InputError(f"{src}: meshes: the fundamental period holds {max(t.harmonics)} periods of the fastest mesh "
                         f"(tooth numbers " + ", ".join(f"{m.z_driver}/{m.z_driven}" for m in t.meshes)
                         + f"): even the long-window fallback allows <= {MAX_LONG_HARMONIC} (its integer phases)")


# ---------------------------------------------------------------- the paper's pair as a train

PAIR_BODIES = ("pinion", "gear")
PAIR_MESH = "mesh"


@functools.lru_cache(maxsize=4096)  # a grid builds each pair once; continuation asks again
def pair_train(pair) -> Train:
    """Eq. (6) as the two-body train: pinion and gear shafted to ground (kt, ct), one mesh.

    Bodies ``pinion`` and ``gear``, the mesh ``mesh``; torques T1 on the pinion and −T2 on the gear;
    the speed body the pinion at ``speed_rpm``. Cached: a grid builds each pair once.

    Parameters
    ----------
    pair : GearPair

    Returns
    -------
    Train
        With ``source="gear pair"``, not checked again (the GearPair checked every value).
    """
    return Train(
        bodies=(Body("pinion", pair.I1), Body("gear", pair.I2)),
        shafts=(Shaft("pinion", GROUND, pair.kt1, pair.ct1), Shaft("gear", GROUND, pair.kt2, pair.ct2)),
        meshes=(Mesh(PAIR_MESH, "pinion", "gear", int(pair.z1), int(pair.z2), pair.rb1, pair.rb2, pair.km, pair.cm,
                     pair.backlash_m, pair.em, pair.er, pair.phi, pair.km_var, pair.contact_ratio, pair.m),),
        torques=(("pinion", pair.T1), ("gear", -pair.T2)),
        speed_body="pinion", speed_rpm=pair.speed_rpm, mesh_damping=pair.mesh_damping, source="gear pair",
        validated=True)  # GearPair checked every value


def as_train(system) -> Train:
    """A Train as it is; a GearPair as its two-body train (:func:`pair_train`).

    Parameters
    ----------
    system : Train or GearPair

    Returns
    -------
    Train
    """
    return system if isinstance(system, Train) else pair_train(system)
