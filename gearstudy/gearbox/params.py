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
    """km_var below which the one-pair stiffness k_m(1 − km_var·(ε − 1)) stays positive.

    Parameters
    ----------
    contact_ratio : float
        ε of the stiffness wave, > 1 and < 2.

    Returns
    -------
    float
        1/(ε − 1): the exclusive upper bound of ``km_var`` (1.667 at ε = 1.6).
    """
    return 1.0 / (contact_ratio - 1.0)


@dataclasses.dataclass(frozen=True)
class GearPair:
    """One spur-gear pair of eq. (6). Defaults are the paper's values (speed: assumption).

    Frozen and validated on construction: every value is checked against its range (``SPEC``, the
    one table of defaults, units, sources and bounds), so a pair that exists is a valid pair.
    ``replace`` gives a changed copy, validated again. Each parameter's source is ``paper``,
    ``assumption`` (the paper is silent) or ``extension`` (a model term the paper does not have; off by
    default). The paper's unit typos -- torque "N/m" and torsional damping "N/rad/s" -- are read as
    N·m and N·m·s/rad.

    Parameters
    ----------
    z1 : int
        Pinion teeth (whole number ≥ 1; paper: 25).
    z2 : int
        Gear teeth (whole number ≥ 1; paper: 98).
    m : float
        Module (m, > 0; paper: 6.5e-3).
    I1 : float
        Pinion rotational inertia (kg·m², > 0; paper: 0.207).
    I2 : float
        Gear rotational inertia (kg·m², > 0; paper: 44.355).
    rb1 : float
        Pinion base radius (m, > 0; paper: 0.1).
    rb2 : float
        Gear base radius (m, > 0; paper: 0.4).
    kt1 : float
        Pinion shaft torsional stiffness to ground (N·m/rad, ≥ 0; paper: 0.254e6).
    kt2 : float
        Gear shaft torsional stiffness to ground (N·m/rad, ≥ 0; paper: 4.027e6). kt1 = kt2 = 0:
        free shafts, a rigid-body rotation (``free_shafts``).
    ct1 : float
        Pinion shaft torsional damping (N·m·s/rad, ≥ 0; paper: 500, written "N/rad/s").
    ct2 : float
        Gear shaft torsional damping (N·m·s/rad, ≥ 0; paper: 500).
    cm : float
        Mesh damping c_m (N·s/m, ≥ 0; paper: 800).
    km : float
        Mean mesh stiffness k_m (N/m, > 0; paper: 6e6).
    em : float
        Mean transmission error e_m (m, any finite value; paper: 2e-5).
    er : float
        Transmission-error amplitude e_r (m, ≥ 0; paper: 3e-5): e(t) = e_m + e_r sin(ωt + φ).
    T1 : float
        Input torque on the pinion (N·m, any finite value; paper: 100, written "N/m").
    T2 : float
        Output (load) torque on the gear (N·m, any finite value; paper: 300), acting as −T2 in eq. (6).
    phi : float
        Transmission-error phase φ (rad, any finite value; paper: 0).
    backlash_m : float
        Backlash b (m, ≥ 0; paper: 2e-5), read as the half-width of the dead zone of eq. (5)
        (assumption: as eq. (5) is written).
    speed_rpm : float
        Input (pinion) speed n1 (rpm, > 0). Assumption: 1500 rpm (50 Hz 4-pole generator shaft);
        the paper gives none. Mesh frequency n1·z1/60 (625 Hz).
    contact_ratio : float
        Contact ratio ε of the mesh-stiffness wave (> 1 and < 2; extension, default 1.6).
    km_var : float
        Mesh-stiffness variation, peak-to-peak over the mean k_m (≥ 0 and < 1/(ε − 1),
        :func:`km_var_max`; extension, default 0: constant stiffness, eq. (6)). Two tooth pairs:
        k_m(1 + km_var(2 − ε)) for the mesh-period fraction ε − 1, then one pair: k_m(1 − km_var(ε − 1)).
    mesh_damping : {"always", "contact"}
        ``"always"``: c_m acts at all times, as eq. (6) is written (default); ``"contact"``: only
        while the teeth touch (assumption: the paper does not say).

    Raises
    ------
    InputError
        A value that is not a number (a bool counts as none), not finite, not whole (z1, z2) or out
        of its range (km_var's bound depends on contact_ratio); a mesh_damping other than the two.

    References
    ----------
    The paper this package reproduces: "Dynamic characteristics of a spur gear transmission system
    for a wind turbine" (``gearstudy.config.study.PAPER``), eqs. (5) and (6).

    Examples
    --------
    >>> from gearstudy import GearPair
    >>> pair = GearPair(backlash_m=3.2e-5)                 # doctest: +SKIP
    >>> pair.replace(cm=400.0, speed_rpm=240.0).mesh_hz    # doctest: +SKIP
    100.0
    """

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
        """The pair with some values changed, validated again.

        Parameters
        ----------
        **changes
            New values by name: any parameter of ``SPEC`` (``km=5e6``) or ``mesh_damping``.

        Returns
        -------
        GearPair

        Raises
        ------
        InputError
            An unknown name, or a value out of its range (as on construction).
        """
        unknown = sorted(set(changes) - set(SYMBOLS) - {"mesh_damping"})
        if unknown:
            raise InputError(f"unknown parameter {unknown[0]!r}: allowed {', '.join(SYMBOLS)}, mesh_damping")
        return dataclasses.replace(self, **changes)

    @property
    def mesh_hz(self) -> float:
        """Mesh frequency n1·z1/60 (Hz)."""
        return self.speed_rpm * self.z1 / 60.0

    @property
    def omega_rad_s(self) -> float:
        """Mesh angular frequency ω = 2π·mesh_hz (rad/s), the ω of e(t) = e_m + e_r sin(ωt + φ)."""
        return 2.0 * math.pi * self.mesh_hz

    @property
    def mesh_period_s(self) -> float:
        """Mesh period 1/mesh_hz (s)."""
        return 1.0 / self.mesh_hz

    def as_dict(self) -> dict:
        """Every parameter by name (``dataclasses.asdict``): ``GearPair(**pair.as_dict())`` is the same pair."""
        return dataclasses.asdict(self)

    @property
    def free_shafts(self) -> bool:
        """Both shaft springs removed: the pair has a rigid-body rotation (semi-definite)."""
        return self.kt1 == 0.0 and self.kt2 == 0.0

    def trace_per_s(self) -> float:
        """Trace of the Jacobian: the Lyapunov-spectrum sum (1/s).

        −(ct1/I1 + ct2/I2 + c_m(rb1²/I1 + rb2²/I2)). The same in every contact state with
        ``mesh_damping="always"``; with ``"contact"`` it is the in-contact value (in the gap the c_m term
        is absent, and the spectrum sums to the orbit's average, :func:`gearstudy.gearbox.model.mean_trace_per_s`).

        Returns
        -------
        float
        """
        mesh = self.cm * (self.rb1**2 / self.I1 + self.rb2**2 / self.I2)
        return -(self.ct1 / self.I1 + self.ct2 / self.I2 + mesh)

    def open_mesh_deflection_m(self) -> float:
        """Mean δ with the teeth apart, grounded shafts: r_b1 T1/k_t1 + r_b2 T2/k_t2 − e_m (m).

        The shaft springs take the torques; a backlash above it plus the TE swing never closes the mesh.

        Returns
        -------
        float
            In m. Needs both shafts grounded (k_t1, k_t2 > 0): a free shaft divides by zero
            (``ZeroDivisionError``).
        """
        return self.rb1 * self.T1 / self.kt1 + self.rb2 * self.T2 / self.kt2 - self.em


def parse_override(text: str) -> tuple[str, float | str]:
    """Parse ``KEY=VALUE`` (CLI ``--set``) into a validated-later pair.

    Parameters
    ----------
    text : str
        ``"backlash_m=3.2e-5"``, ``"z1=25"`` or ``"mesh_damping=contact"``.

    Returns
    -------
    tuple of (str, float, int or str)
        The key and its value: a float, an int for a whole z1 or z2, the text for mesh_damping. The
        range is checked when the pair is built (:meth:`GearPair.replace`).

    Raises
    ------
    InputError
        No ``=``, a key that is no parameter, or a value that is not a number.
    """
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
    """`count` gear pairs drawn from PHYSICAL_BOX around `base` (default: the paper's), seeded.

    The physical box of the robustness checks (issue 11): one damping factor on ct1, ct2 and cm together,
    log-uniform in [0.05, 2]; speed_rpm in [60, 3000] rpm, backlash_m in [0, 120e-6] m, er in
    [10e-6, 80e-6] m and km in [3e6, 9e6] N/m, uniform. Every other value is ``base``'s.

    Parameters
    ----------
    count : int
        Number of pairs.
    seed : int
        Seed of ``numpy.random.default_rng``: the same seed gives the same pairs.
    base : GearPair, optional
        The pair the box is placed around (default ``GearPair()``).

    Returns
    -------
    list of GearPair
    """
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


def load_pair(path) -> GearPair:
    """A gear pair from a YAML file of parameters (``gearstudy case --config pair.yaml``).

    The file maps parameter symbols to values, as ``--set`` takes them (``backlash_m: 3.2e-5``,
    ``speed_rpm: 240``, ``mesh_damping: contact``); what it does not give keeps the paper's value.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    GearPair

    Raises
    ------
    InputError
        The file cannot be read as a mapping (:func:`gearstudy.core.yamlfile.read_mapping`), has a key
        that is not a parameter, or a value out of its range; the message starts ``pair file NAME:``.
    """
    from pathlib import Path

    from gearstudy.core.checks import as_number
    from gearstudy.core.yamlfile import read_mapping

    data = read_mapping(path, "pair file", SYMBOLS + ("mesh_damping",))
    values = {str(k): (v if k == "mesh_damping" else as_number(v)) for k, v in data.items()}
    for key, value in values.items():
        if key in INTEGER_KEYS and isinstance(value, float) and value.is_integer():
            values[key] = int(value)
    try:
        return GearPair().replace(**values)
    except InputError as exc:
        raise InputError(f"pair file {Path(path).name}: {exc}") from None
