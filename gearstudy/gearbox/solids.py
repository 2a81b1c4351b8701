"""Stiffness and inertia of shafts and gear blanks from their dimensions.

A shaft given by its diameter d (bore d_i), length L and material (shear modulus G, density ρ):
polar second moment J = π (d⁴ − d_i⁴)/32, torsional stiffness k = G J/L, polar inertia
I = ρ J L. The train lumps the shaft's inertia half onto each end body (the ground end's half is
lost). For a uniform shaft fixed at one end and free at the other this gives the first torsional
frequency √2/(2π L)·√(G/ρ) against the exact (1/(4L))·√(G/ρ): 2√2/π = 0.900 of it, 10 % low, which
is the lumping's error for the shaft's own modes; a shaft whose inertia is small beside its end
bodies' (the usual case in a gearbox, where the gears dominate) shifts the train's modes by far
less (``tests/test_solids.py`` measures both).

A gear blank given by its tip and root diameters d_a, d_f, face width b, bore d_i and density:
the solid disc up to the root circle plus the teeth as a ring from root to tip at half density
(teeth and tooth spaces about equal at mid-height):

    I = ρ π b [(d_f⁴ − d_i⁴) + (d_a⁴ − d_f⁴)/2] / 32,   m = ρ π b [(d_f² − d_i²) + (d_a² − d_f²)/2] / 4.
"""
from __future__ import annotations

import math

from gearstudy.core.checks import check_number
from gearstudy.core.errors import InputError

__all__ = ["SHEAR_MODULUS_STEEL_PA", "DENSITY_STEEL_KG_M3", "shaft_properties", "blank_properties"]

SHEAR_MODULUS_STEEL_PA = 8.0e10    # G of steel (≈ 80 GPa: E = 206 GPa, ν = 0.3 gives 79 GPa)
DENSITY_STEEL_KG_M3 = 7850.0


def shaft_properties(diameter_m: float, length_m: float, bore_m: float = 0.0,
                     shear_modulus_pa: float = SHEAR_MODULUS_STEEL_PA,
                     density_kg_m3: float = DENSITY_STEEL_KG_M3, where: str = "shaft") -> tuple[float, float]:
    """Torsional stiffness and polar inertia of a uniform (hollow) shaft.

    Parameters
    ----------
    diameter_m, length_m : float
        Outer diameter and length (m, > 0).
    bore_m : float
        Bore diameter (m, ≥ 0 and < the diameter).
    shear_modulus_pa, density_kg_m3 : float
        G (Pa, > 0) and ρ (kg/m³, > 0); default steel.
    where : str
        Prefix of the error messages (``train file x: shafts[0]``).

    Returns
    -------
    (float, float)
        k = G J/L (N·m/rad) and I = ρ J L (kg·m²), J = π (d⁴ − d_i⁴)/32.

    Raises
    ------
    InputError
        A value out of range, naming its key (``…diameter_mm``-style keys are the caller's).
    """
    d = check_number(f"{where}.diameter", diameter_m, 0.0, False, unit="m")
    length = check_number(f"{where}.length", length_m, 0.0, False, unit="m")
    bore = check_number(f"{where}.bore", bore_m, 0.0, True, d, False, unit="m")
    g = check_number(f"{where}.shear_modulus", shear_modulus_pa, 0.0, False, unit="Pa")
    rho = check_number(f"{where}.density", density_kg_m3, 0.0, False, unit="kg/m³")
    j = math.pi * (d ** 4 - bore ** 4) / 32.0
    return g * j / length, rho * j * length


def blank_properties(tip_diameter_m: float, root_diameter_m: float, face_width_m: float, bore_m: float = 0.0,
                     density_kg_m3: float = DENSITY_STEEL_KG_M3, where: str = "blank") -> tuple[float, float]:
    """Polar inertia and mass of a gear blank (see the module docstring for the model).

    Parameters
    ----------
    tip_diameter_m, root_diameter_m : float
        d_a > d_f > 0 (m).
    face_width_m : float
        b (m, > 0).
    bore_m : float
        Bore diameter (m, ≥ 0 and < d_f).
    density_kg_m3 : float
        ρ (kg/m³, > 0); default steel.
    where : str
        Prefix of the error messages.

    Returns
    -------
    (float, float)
        I (kg·m²) about the gear's axis and m (kg).

    Raises
    ------
    InputError
        A value out of range, naming its key.
    """
    d_f = check_number(f"{where}.root_diameter", root_diameter_m, 0.0, False, unit="m")
    d_a = check_number(f"{where}.tip_diameter", tip_diameter_m, 0.0, False, unit="m")
    if d_a <= d_f:
        raise InputError(f"{where}.tip_diameter = {d_a:g} m is out of range: allowed > the root diameter {d_f:g} m")
    b = check_number(f"{where}.face_width", face_width_m, 0.0, False, unit="m")
    bore = check_number(f"{where}.bore", bore_m, 0.0, True, d_f, False, unit="m")
    rho = check_number(f"{where}.density", density_kg_m3, 0.0, False, unit="kg/m³")
    inertia = rho * math.pi * b * ((d_f ** 4 - bore ** 4) + 0.5 * (d_a ** 4 - d_f ** 4)) / 32.0
    mass = rho * math.pi * b * ((d_f ** 2 - bore ** 2) + 0.5 * (d_a ** 2 - d_f ** 2)) / 4.0
    return inertia, mass
