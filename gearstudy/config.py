"""Study configuration: loading, physical checks the schema cannot express, derived sizes.

Kept free of numba/scipy/pandas so that building the Snakemake DAG stays fast.
"""
from __future__ import annotations

import json
import math

import numpy as np
import yaml

from .params import GearPair


def load_config(source) -> dict:
    """A config given as a YAML file path or as a JSON object string (from a Snakemake rule)."""
    text = str(source)
    if text.lstrip().startswith("{"):
        return json.loads(text)
    with open(text, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def check_config(config: dict) -> None:
    """Physical checks the schema cannot express; raises ValueError naming the key."""
    base_pair(config)
    for f in config["figures"]:
        base_pair(config).replace(backlash_m=f["backlash_m"])
    for key in ("grid.backlash_m", "grid.damping", "speed"):
        section, _, sub = key.partition(".")
        spec = config[section][sub] if sub else config[section]
        if spec["from"] >= spec["to"]:
            raise ValueError(f"{key}: 'from' ({spec['from']}) must be smaller than 'to' ({spec['to']})")
    for name, spec in config["bifurcation"].items():
        if spec["from"] >= spec["to"]:
            raise ValueError(f"bifurcation.{name}: 'from' ({spec['from']}) must be smaller than 'to' ({spec['to']})")
        if name == "speed_rpm" and spec["from"] <= 0:
            raise ValueError(f"bifurcation.speed_rpm.from = {spec['from']}: allowed > 0 rpm")
    names = [f["name"] for f in config["figures"]]
    if len(set(names)) != len(names):
        raise ValueError(f"figures: names must be unique, got {names}")


def figure_names(config: dict) -> list[str]:
    """Base names of every figure the figures stage writes (the rule's declared outputs)."""
    fixed = ["regime_map", "lle_map", "motion_map", "amplitude_vs_backlash", "speed_regimes", "convergence"]
    return ([f["name"] for f in config["figures"]] + fixed
            + [f"bifurcation_{name}" for name in config["bifurcation"]])


def base_pair(config: dict) -> GearPair:
    values = dict(config.get("params") or {})
    values["speed_rpm"] = config["speed_rpm"]
    values["mesh_damping"] = config.get("mesh_damping", "always")
    return GearPair().replace(**values)


def solver_options(config: dict) -> dict:
    return dict(config.get("solver") or {})


def axis(spec: dict) -> np.ndarray:
    """A grid axis: {from, to, points} linear, or {values: [...]}."""
    if "values" in spec:
        return np.array(spec["values"], dtype=float)
    return np.linspace(spec["from"], spec["to"], spec["points"])


def grid_chunks(config) -> int:
    g = config["grid"]
    return math.ceil(len(axis(g["damping"])) / g["chunk_rows"])


def speed_chunks(config) -> int:
    return math.ceil(len(speed_axis(config, config["speed"])) / config["speed"]["chunk"])


def speed_axis(config: dict, spec: dict) -> np.ndarray:
    """Speeds (rpm): the linear axis plus `resonance_points` speeds within ±`resonance_band`
    of each primary resonance (mesh frequency = a contact natural frequency, computed from
    the parameters), which a uniform axis would step over (the peaks are a few rpm wide)."""
    from .model import natural_frequencies_hz

    values = axis(spec)
    count = spec.get("resonance_points", 0)
    if count:
        pair = base_pair(config)
        band = spec.get("resonance_band", 0.05)
        for f_hz in natural_frequencies_hz(pair):
            centre = 60.0 * f_hz / pair.z1
            values = np.union1d(values, np.linspace(centre * (1 - band), centre * (1 + band), count))
        values = values[(values >= spec["from"]) & (values <= spec["to"])]
    return values
