"""The dimensionless gear pair of the literature, both ways.

With free shafts (kt1 = kt2 = 0, ct1 = ct2 = 0) the dynamic transmission error obeys
m_e δ̈ + c_m δ̇ + k_m f(δ) = F_m − m_e ë(t) (Kahraman & Singh, J. Sound Vib. 142, 1990).
With x = δ/b and τ = ω_n t:

    x'' + 2ζ x' + f(x) = F + ε Ω² sin(Ωτ + φ),   f: dead zone of half-width 1,

    1/m_e = rb1²/I1 + rb2²/I2,   ω_n = √(k_m/m_e),   ζ = c_m / (2√(k_m m_e)),
    F = F_m/(k_m b),  F_m = m_e (rb1 T1/I1 + rb2 T2/I2),   ε = e_r/b,   Ω = ω/ω_n.

``dimensionless(pair)`` gives (ζ, F, ε, Ω, and ω_n, m_e, F_m for reference) of any pair
(for grounded shafts: of its mesh alone, a description, not its dynamics);
``from_dimensionless(ζ, F, ε, Ω, base)`` sets c_m, b, e_r and the speed of `base` (free
shafts, no shaft damping; inertias, radii, k_m and torques kept) to realise them.
"""
from __future__ import annotations

import math

from gearstudy.core.errors import InputError
from gearstudy.gearbox import model
from gearstudy.gearbox.params import GearPair

KEYS = ("zeta", "load_F", "er_over_b", "Omega")
DESCRIPTIONS = {
    "zeta": "mesh damping ratio ζ = c_m / (2√(k_m m_e))",
    "load_F": "mean load F = F_m / (k_m b)",
    "er_over_b": "excitation ε = e_r / b",
    "Omega": "frequency ratio Ω = ω / ω_n",
}


def mean_mesh_force_N(pair: GearPair) -> float:
    """The mean mesh force F_m = m_e (rb1 T1/I1 + rb2 T2/I2) (N) of the free-shaft form.

    Parameters
    ----------
    pair : GearPair

    Returns
    -------
    float
        In N.
    """
    return model.effective_mass_kg(pair) * (pair.rb1 * pair.T1 / pair.I1 + pair.rb2 * pair.T2 / pair.I2)


def dimensionless(pair: GearPair) -> dict:
    """The dimensionless parameters (ζ, F, ε, Ω) of a pair, and ω_n, m_e, F_m for reference.

    For free shafts the dynamics; for grounded shafts of its mesh alone, a description, not its
    dynamics (see the module docstring).

    Parameters
    ----------
    pair : GearPair

    Returns
    -------
    dict
        ``zeta`` (ζ = c_m / (2√(k_m m_e))), ``load_F`` (F = F_m/(k_m b)), ``er_over_b`` (ε = e_r/b),
        ``Omega`` (Ω = ω/ω_n), ``omega_n_rad_s`` (rad/s), ``effective_mass_kg`` (kg),
        ``mean_mesh_force_N`` (N). With b = 0, load_F and er_over_b are inf.

    References
    ----------
    Kahraman, A. and Singh, R. (1990). Non-linear dynamics of a spur gear pair. J. Sound Vib. 142(1),
    49–75.
    """
    me = model.effective_mass_kg(pair)
    wn = math.sqrt(pair.km / me)
    Fm = mean_mesh_force_N(pair)
    b = pair.backlash_m
    return {
        "zeta": pair.cm / (2.0 * math.sqrt(pair.km * me)),
        "load_F": Fm / (pair.km * b) if b > 0 else math.inf,
        "er_over_b": pair.er / b if b > 0 else math.inf,
        "Omega": pair.omega_rad_s / wn,
        "omega_n_rad_s": wn, "effective_mass_kg": me, "mean_mesh_force_N": Fm,
    }


def from_dimensionless(zeta: float, load_F: float, er_over_b: float, Omega: float,
                       base: GearPair | None = None) -> GearPair:
    """A free-shaft pair (kt = ct = 0) of `base` with the given (ζ, F, ε, Ω).

    Sets c_m, b, e_r and the speed of ``base``; its inertias, radii, k_m and torques are kept (and
    with them m_e, ω_n and F_m); ``mesh_damping="always"``.

    Parameters
    ----------
    zeta : float
        Mesh damping ratio ζ = c_m / (2√(k_m m_e)), > 0.
    load_F : float
        Mean load F = F_m/(k_m b), > 0.
    er_over_b : float
        Excitation ε = e_r/b, > 0.
    Omega : float
        Frequency ratio Ω = ω/ω_n, > 0.
    base : GearPair, optional
        Default ``GearPair()`` (the paper's inertias and radii: m_e = 19.26 kg, ω_n = 558 rad/s).

    Returns
    -------
    GearPair

    Raises
    ------
    InputError
        A parameter that is not a finite number > 0, or F_m ≤ 0 (check T1, T2).

    References
    ----------
    Kahraman, A. and Singh, R. (1990). Non-linear dynamics of a spur gear pair. J. Sound Vib. 142(1),
    49–75.

    Examples
    --------
    >>> from gearstudy.gearbox.nondim import dimensionless, from_dimensionless
    >>> pair = from_dimensionless(0.05, 0.1, 0.3, 1.3)    # doctest: +SKIP
    >>> dimensionless(pair)["Omega"]                      # doctest: +SKIP
    1.3
    """
    for name, value in (("zeta", zeta), ("load_F", load_F), ("er_over_b", er_over_b), ("Omega", Omega)):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
            raise InputError(f"dimensionless parameter {name!r} = {value!r} is out of range: allowed > 0")
    base = (base or GearPair()).replace(kt1=0.0, kt2=0.0, ct1=0.0, ct2=0.0)
    me = model.effective_mass_kg(base)
    wn = math.sqrt(base.km / me)
    Fm = mean_mesh_force_N(base)
    if Fm <= 0:
        raise InputError("the mean mesh force F_m = m_e (rb1 T1/I1 + rb2 T2/I2) must be > 0 (check T1, T2)")
    b = Fm / (base.km * load_F)
    speed_rpm = 60.0 * Omega * wn / (2.0 * math.pi * base.z1)
    return base.replace(cm=2.0 * zeta * math.sqrt(base.km * me), backlash_m=b, er=er_over_b * b,
                        speed_rpm=speed_rpm, mesh_damping="always")
