"""Gear-pair parameters of the paper (SI units), with validation.

Every field carries its source: ``paper`` (the text of the paper), ``assumption``
(the paper is silent: input speed, mesh-damping law, backlash meaning) or ``extension``
(a model term the paper does not have: the mesh-stiffness wave; its default is off).  The paper's
unit typos -- torque "N/m" and torsional damping "N/rad/s" -- are read as N·m and
N·m·s/rad.
"""
from __future__ import annotations

import dataclasses
import math

from gearstudy.core.checks import range_text
from gearstudy.core.errors import InputError

# symbol: (default, unit, description, source, lower, lower_inclusive[, upper, upper_inclusive])
SPEC = {
    "z1": (25, "-", "pinion teeth", "paper", 1, True),
    "z2": (98, "-", "gear teeth", "paper", 1, True),
    "m": (6.5e-3, "m", "module", "paper", 0.0, False),
    "I1": (0.207, "kg·m²", "pinion rotational inertia", "paper", 0.0, False),
    "I2": (44.355, "kg·m²", "gear rotational inertia", "paper", 0.0, False),
    "rb1": (0.1, "m", "pinion base radius", "paper", 0.0, False),
    "rb2": (0.4, "m", "gear base radius", "paper", 0.0, False),
    "kt1": (0.254e6, "N·m/rad", "pinion shaft torsional stiffness", "paper", 0.0, True),
    "kt2": (4.027e6, "N·m/rad", "gear shaft torsional stiffness", "paper", 0.0, True),
    "ct1": (500.0, "N·m·s/rad", "pinion shaft torsional damping", "paper", 0.0, True),
    "ct2": (500.0, "N·m·s/rad", "gear shaft torsional damping", "paper", 0.0, True),
    "cm": (800.0, "N·s/m", "mesh damping", "paper", 0.0, True),
    "km": (6.0e6, "N/m", "mesh stiffness", "paper", 0.0, False),
    "em": (2.0e-5, "m", "mean transmission error", "paper", -math.inf, True),
    "er": (3.0e-5, "m", "transmission-error amplitude", "paper", 0.0, True),
    "T1": (100.0, "N·m", "input torque", "paper", -math.inf, True),
    "T2": (300.0, "N·m", "output (load) torque", "paper", -math.inf, True),
    "phi": (0.0, "rad", "transmission-error phase", "paper", -math.inf, True),
    "backlash_m": (2.0e-5, "m", "backlash b, half-width of the dead zone of eq. (5)", "paper", 0.0, True),
    "speed_rpm": (1500.0, "rpm", "input speed n1 (50 Hz 4-pole generator shaft)", "assumption", 0.0, False),
    "contact_ratio": (1.6, "-", "contact ratio ε of the mesh-stiffness wave", "extension", 1.0, False, 2.0, False),
    "km_var": (0.0, "-", "mesh-stiffness variation, peak-to-peak over the mean k_m (0: constant, eq. (6))",
               "extension", 0.0, True),
}
SYMBOLS = tuple(SPEC)
MESH_DAMPING = ("always", "contact")
INTEGER_KEYS = ("z1", "z2")


def km_var_max(contact_ratio: float) -> float:
    """km_var below which the one-pair stiffness k_m(1 − km_var·(ε − 1)) stays positive."""
    return 1.0 / (contact_ratio - 1.0)


@dataclasses.dataclass(frozen=True)
class GearPair:
    """One spur-gear pair of eq. (6). Defaults are the paper's values (speed: assumption)."""

    z1: int = SPEC["z1"][0]
    z2: int = SPEC["z2"][0]
    m: float = SPEC["m"][0]
    I1: float = SPEC["I1"][0]
    I2: float = SPEC["I2"][0]
    rb1: float = SPEC["rb1"][0]
    rb2: float = SPEC["rb2"][0]
    kt1: float = SPEC["kt1"][0]
    kt2: float = SPEC["kt2"][0]
    ct1: float = SPEC["ct1"][0]
    ct2: float = SPEC["ct2"][0]
    cm: float = SPEC["cm"][0]
    km: float = SPEC["km"][0]
    em: float = SPEC["em"][0]
    er: float = SPEC["er"][0]
    T1: float = SPEC["T1"][0]
    T2: float = SPEC["T2"][0]
    phi: float = SPEC["phi"][0]
    backlash_m: float = SPEC["backlash_m"][0]
    speed_rpm: float = SPEC["speed_rpm"][0]
    contact_ratio: float = SPEC["contact_ratio"][0]
    km_var: float = SPEC["km_var"][0]
    mesh_damping: str = "always"

    def __post_init__(self):
        for key in SYMBOLS:
            value = getattr(self, key)
            _, unit, _, _, lower, inclusive, *upper = SPEC[key]
            high, high_inclusive = upper or (math.inf, True)
            if key == "km_var":
                high, high_inclusive = km_var_max(self.contact_ratio), False
            def allowed():  # the text only when it is needed: a sweep validates thousands of pairs
                return range_text(lower, inclusive, high, high_inclusive, unit)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise InputError(f"parameter {key!r} must be a number ({allowed()}), got {value!r}")
            if not math.isfinite(value):
                raise InputError(f"parameter {key!r} must be finite ({allowed()}), got {value!r}")
            if key in INTEGER_KEYS and value != int(value):
                raise InputError(f"parameter {key!r} must be a whole number ({allowed()}), got {value!r}")
            if value < lower or (value == lower and not inclusive) or value > high or (
                    value == high and not high_inclusive):
                extra = f" (with contact_ratio = {self.contact_ratio:g})" if key == "km_var" else ""
                raise InputError(f"parameter {key!r} = {value!r} is out of range: allowed {allowed()}{extra}")
        if self.mesh_damping not in MESH_DAMPING:
            raise InputError(f"parameter 'mesh_damping' = {self.mesh_damping!r}: allowed one of {MESH_DAMPING}")

    def replace(self, **changes) -> "GearPair":
        unknown = sorted(set(changes) - set(SYMBOLS) - {"mesh_damping"})
        if unknown:
            raise InputError(f"unknown parameter {unknown[0]!r}: allowed {', '.join(SYMBOLS)}, mesh_damping")
        return dataclasses.replace(self, **changes)

    @property
    def mesh_hz(self) -> float:
        return self.speed_rpm * self.z1 / 60.0

    @property
    def omega_rad_s(self) -> float:
        return 2.0 * math.pi * self.mesh_hz

    @property
    def mesh_period_s(self) -> float:
        return 1.0 / self.mesh_hz

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)

    @property
    def free_shafts(self) -> bool:
        """Both shaft springs removed: the pair has a rigid-body rotation (semi-definite)."""
        return self.kt1 == 0.0 and self.kt2 == 0.0

    def trace_per_s(self) -> float:
        """Trace of the Jacobian (the same in every contact state): the Lyapunov-spectrum sum."""
        mesh = self.cm * (self.rb1**2 / self.I1 + self.rb2**2 / self.I2)
        return -(self.ct1 / self.I1 + self.ct2 / self.I2 + mesh)

    def open_mesh_deflection_m(self) -> float:
        """Mean δ with the teeth apart, grounded shafts: r_b1 T1/k_t1 + r_b2 T2/k_t2 − e_m (the shaft
        springs take the torques; a backlash above it plus the TE swing never closes the mesh)."""
        return self.rb1 * self.T1 / self.kt1 + self.rb2 * self.T2 / self.kt2 - self.em


def parse_override(text: str) -> tuple[str, float | str]:
    """Parse ``KEY=VALUE`` (CLI ``--set``) into a validated-later pair."""
    key, sep, value = text.partition("=")
    key = key.strip()
    if not sep:
        raise InputError(f"override {text!r} must look like KEY=VALUE with KEY one of {', '.join(SYMBOLS)}")
    if key == "mesh_damping":
        return key, value.strip()
    if key not in SPEC:
        raise InputError(f"unknown parameter {key!r}: allowed {', '.join(SYMBOLS)}, mesh_damping")
    try:
        number = float(value)
    except ValueError:
        raise InputError(f"parameter {key!r} must be a number, got {value!r}") from None
    return key, (int(number) if key in INTEGER_KEYS and number.is_integer() else number)


# The physical box of the robustness checks (issue 11): damping factor on ct1, ct2 and cm
# together (log-uniform), speed, backlash, TE amplitude, mesh stiffness (uniform).
PHYSICAL_BOX = {"damping_scale": (0.05, 2.0), "speed_rpm": (60.0, 3000.0), "backlash_m": (0.0, 120e-6),
                "er": (10e-6, 80e-6), "km": (3e6, 9e6)}


def sample_physical_box(count: int, seed: int, base: GearPair | None = None) -> list[GearPair]:
    """`count` gear pairs drawn from PHYSICAL_BOX around `base` (default: the paper's), seeded."""
    import numpy as np

    rng = np.random.default_rng(seed)
    base = base or GearPair()
    lo, hi = PHYSICAL_BOX["damping_scale"]
    pairs = []
    for _ in range(count):
        scale = float(np.exp(rng.uniform(np.log(lo), np.log(hi))))
        values = {key: float(rng.uniform(*PHYSICAL_BOX[key])) for key in ("speed_rpm", "backlash_m", "er", "km")}
        pairs.append(base.replace(ct1=base.ct1 * scale, ct2=base.ct2 * scale, cm=base.cm * scale, **values))
    return pairs
