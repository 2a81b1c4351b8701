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


# figures drawn once per study (name = kind), from the grid, speed and figure-case tables
STUDY_FIGURES = ("regime_map", "lle_map", "motion_map", "amplitude_vs_backlash", "speed_regimes", "convergence")


def figure_registry(config: dict) -> dict[str, dict]:
    """The one list of figures: base name -> {"kind", "subject"}. The `figures` rule declares
    these as outputs and the figures stage draws exactly these. Kinds: "case" (one per figure
    case, subject = its name), "bifurcation" (one per sweep, subject = the swept parameter) and
    each of :data:`STUDY_FIGURES`."""
    reg = {f["name"]: {"kind": "case", "subject": f["name"]} for f in config["figures"]}
    reg.update({name: {"kind": name, "subject": None} for name in STUDY_FIGURES})
    reg.update({f"bifurcation_{name}": {"kind": "bifurcation", "subject": name} for name in config["bifurcation"]})
    return reg


def figure_names(config: dict) -> list[str]:
    """Base names of every figure the figures stage writes (the rule's declared outputs)."""
    return list(figure_registry(config))


SHARED_SECTIONS = ("params", "speed_rpm", "mesh_damping", "solver")


def stage_config(config: dict, *sections, **only) -> dict:
    """The config a stage reads: the shared sections, ``sections`` whole, and for each
    ``only={section: key}`` one entry of that section (one sweep, one figure case), so that editing
    anything else does not rerun the stage."""
    out = {k: config[k] for k in SHARED_SECTIONS + sections if k in config}
    for section, key in only.items():
        if section == "figures":
            out["figures"] = [f for f in config["figures"] if f["name"] == key]
        else:
            out[section] = {key: config[section][key]}
    return out


def report_files() -> dict[str, str]:
    """The report's template and stylesheet, shipped as package data (an editable install points
    into the checkout, a plain one into site-packages); the `report` rule declares them."""
    from importlib.resources import files

    root = files("gearstudy") / "report" / "templates"
    return {"template": str(root / "template.html.j2"), "style": str(root / "style.css")}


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
