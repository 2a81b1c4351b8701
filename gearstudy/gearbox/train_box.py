"""A seeded box of physical gear trains: the trains' robustness fuzz (issue 35), as the pair's is
:func:`gearstudy.gearbox.params.sample_physical_box`.

Each train has two or three stages. A parallel stage has module 3–8 mm, 17–29 pinion and 40–109
wheel teeth, base radii from the teeth (α = 20°), steel discs 10–20 modules wide for inertias; in a
quarter of them an idler (25–59 teeth, no shaft of its own) sits between pinion and wheel. The next
pinion rides on the last wheel, or on a compliant steel shaft (d 30–120 mm, 0.2–1 m) in 40 % of
stages. A third of the trains start with a planetary stage (3–5 planets, ring fixed, sun in and
carrier out or the reverse; planets have no shafts: with contact-only damping they are loose).
Every mesh: k_m log-uniform in 1e8–2e9 N/m, damping 1–10 % of critical on the mesh's equivalent
mass, backlash 0–100 µm, transmission error 2–40 µm at a random phase, a stiffness wave
(km_var 0.05–0.3) on a quarter of them. Contact-only mesh damping in 30 % of trains; 300–3000 rpm
at the input, which sits on a damper to ground; the output on a damper, with a spring to ground in
half of the trains, and in 30 % of those a torque that reverses the last mesh. The input torque is
5–500 N·m; the output's balances it.
"""
from __future__ import annotations

import math

__all__ = ["sample_train_box", "sample_train_mapping"]

STEEL_DENSITY_KG_M3 = 7850.0
SHEAR_MODULUS_PA = 80e9
PRESSURE_ANGLE_DEG = 20.0
PLANETARY_SHARE = 1 / 3


def _disc(z: int, module_m: float, width_m: float) -> tuple[float, float]:
    """Polar inertia (kg·m²) and mass (kg) of a steel disc of the pitch diameter z·m."""
    r = z * module_m / 2
    mass = STEEL_DENSITY_KG_M3 * math.pi * width_m * r ** 2
    return mass * r ** 2 / 2, mass


def _log_uniform(rng, lo: float, hi: float) -> float:
    return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))


class _Builder:
    def __init__(self, rng):
        self.rng = rng
        self.bodies, self.shafts, self.meshes, self.stages = {}, [], [], []

    def law(self, equivalent_mass_kg: float) -> dict:
        """A mesh's stiffness, damping and errors."""
        rng = self.rng
        km = _log_uniform(rng, 1e8, 2e9)
        zeta = float(rng.uniform(0.01, 0.10))
        law = {"km": km, "cm": 2 * zeta * math.sqrt(km * equivalent_mass_kg),
               "backlash_m": float(rng.uniform(0, 100e-6)), "em": 0.0, "er": float(rng.uniform(2e-6, 40e-6)),
               "phi": float(rng.uniform(0, 2 * math.pi))}
        if rng.random() < 0.25:
            law["km_var"] = float(rng.uniform(0.05, 0.3))
            law["contact_ratio"] = float(rng.uniform(1.3, 1.8))
        return law

    def mesh(self, name, driver, driven, z_driver, z_driven, module_m):
        cos_a = math.cos(math.radians(PRESSURE_ANGLE_DEG))
        rb1, rb2 = z_driver * module_m / 2 * cos_a, z_driven * module_m / 2 * cos_a
        i1, i2 = self.bodies[driver]["inertia"], self.bodies[driven]["inertia"]
        self.meshes.append({"name": name, "driver": driver, "driven": driven, "z_driver": z_driver,
                            "z_driven": z_driven, "rb_driver": rb1, "rb_driven": rb2,
                            **self.law(1.0 / (rb1 ** 2 / i1 + rb2 ** 2 / i2))})

    def parallel(self, s: int, on: str | None) -> tuple[str, str, float]:
        """A parallel stage driven from body ``on`` (None: the input): (pinion body, wheel body, ratio)."""
        rng = self.rng
        m = float(rng.uniform(3e-3, 8e-3))
        zp, zw = int(rng.integers(17, 30)), int(rng.integers(40, 110))
        width = float(rng.uniform(10, 20)) * m
        (ip, _), (iw, _) = _disc(zp, m, width), _disc(zw, m, width)
        if on is None:
            pinion = f"p{s}"
            self.bodies[pinion] = {"inertia": ip + float(rng.uniform(0.01, 1.0))}  # the motor's rotor
        elif rng.random() < 0.4:
            pinion = f"p{s}"
            self.bodies[pinion] = {"inertia": ip}
            d, length = float(rng.uniform(0.03, 0.12)), float(rng.uniform(0.2, 1.0))
            k = SHEAR_MODULUS_PA * math.pi * d ** 4 / 32 / length
            self.shafts.append({"between": [on, pinion], "k": k, "c": 1e-4 * k})
        else:
            pinion = on
            self.bodies[pinion]["inertia"] += ip
        wheel = f"w{s}"
        self.bodies[wheel] = {"inertia": iw}
        if rng.random() < 0.25:
            zi = int(rng.integers(25, 60))
            idler = f"i{s}"
            self.bodies[idler] = {"inertia": _disc(zi, m, width)[0]}
            self.mesh(f"s{s}a", pinion, idler, zp, zi, m)
            self.mesh(f"s{s}b", idler, wheel, zi, zw, m)
        else:
            self.mesh(f"s{s}", pinion, wheel, zp, zw, m)
        return pinion, wheel, zp / zw

    def planetary(self) -> tuple[str, str, float]:
        """A planetary stage, ring fixed: (input body, output body, output speed over input speed)."""
        rng = self.rng
        m = float(rng.uniform(4e-3, 10e-3))
        n = int(rng.integers(3, 6))
        z_p = int(rng.integers(18, 40))
        z_s = int(rng.integers(17, 40))
        while (z_s + z_p) % n:  # assembly: (z_sun + z_ring)/n = 2(z_sun + z_planet)/n whole
            z_s += 1
        z_r = z_s + 2 * z_p
        width = float(rng.uniform(8, 15)) * m
        cos_a = math.cos(math.radians(PRESSURE_ANGLE_DEG))
        rb = {key: z * m / 2 * cos_a for key, z in (("sun", z_s), ("ring", z_r), ("planet", z_p))}
        i_s, _ = _disc(z_s, m, width)
        i_p, m_p = _disc(z_p, m, width)
        r_c = (rb["sun"] + rb["planet"]) / cos_a
        sun_in = rng.random() < 0.5
        self.bodies["sun"] = {"inertia": i_s + (float(rng.uniform(0.01, 0.5)) if sun_in else 0.0)}
        self.bodies["carrier"] = {"inertia": float(rng.uniform(0.5, 3.0)) * n * m_p * r_c ** 2}
        sun_law = self.law(1.0 / (rb["sun"] ** 2 / i_s + rb["planet"] ** 2 / i_p))
        ring_law = self.law(i_p / rb["planet"] ** 2)
        for law in (sun_law, ring_law):
            law.pop("phi")  # the planets' phases follow from the tooth numbers
        self.stages.append({"name": "ps", "sun": {"body": "sun", "z": z_s, "rb": rb["sun"]},
                            "ring": {"body": "ground", "z": z_r, "rb": rb["ring"]},
                            "carrier": {"body": "carrier", "r": r_c},
                            "planets": {"n": n, "z": z_p, "rb": rb["planet"], "inertia": i_p, "mass": m_p},
                            "meshes": {"sun": sun_law, "ring": ring_law}})
        ratio = z_s / (z_s + z_r)  # carrier over sun
        return ("sun", "carrier", ratio) if sun_in else ("carrier", "sun", 1.0 / ratio)


def sample_train_mapping(rng) -> dict:
    """One train of the box as a train file's mapping (docs/trains.md), drawn from ``rng``."""
    box = _Builder(rng)
    first, out, ratio = None, None, 1.0
    n_stages = int(rng.integers(2, 4))
    if rng.random() < PLANETARY_SHARE:
        first, out, ratio = box.planetary()
        n_stages -= 1
    for s in range(1, n_stages + 1):
        pinion, out, r = box.parallel(s, out)
        first = first or pinion
        ratio *= r
    contact = rng.random() < 0.3
    box.shafts.append({"between": [first, "ground"], "k": 0.0, "c": float(rng.uniform(0.1, 5.0))})
    grounded = rng.random() < 0.5
    box.shafts.append({"between": [out, "ground"], "k": _log_uniform(rng, 1e5, 1e7) if grounded else 0.0,
                       "c": float(rng.uniform(1, 50))})
    torque_in = float(rng.uniform(5, 500))
    torque_out = -torque_in / ratio
    if grounded and rng.random() < 0.3:
        torque_out = -2.0 * torque_out * float(rng.uniform(0.6, 1.5))  # drives the last mesh backwards
    spec = {"bodies": box.bodies, "shafts": box.shafts, "meshes": box.meshes,
            "torques": {first: torque_in, out: torque_out},
            "speed": {"body": first, "rpm": float(rng.uniform(300, 3000))},
            "mesh_damping": "contact" if contact else "always"}
    if box.stages:
        spec["planetary"] = box.stages
    return spec


def sample_train_box(count: int, seed: int) -> list:
    """`count` physical trains of the box (the module's docstring), seeded.

    Parameters
    ----------
    count : int
        Number of trains.
    seed : int
        Seed of ``numpy.random.default_rng``: the same seed gives the same trains.

    Returns
    -------
    list of Train
        Each built by :func:`gearstudy.gearbox.train_file.train_from_mapping` (source ``train box <seed>:<i>``).
    """
    import numpy as np

    from gearstudy.gearbox.train_file import train_from_mapping

    rng = np.random.default_rng(seed)
    return [train_from_mapping(sample_train_mapping(rng), source=f"train box {seed}:{i}") for i in range(count)]
