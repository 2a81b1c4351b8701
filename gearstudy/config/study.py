"""Study configuration: loading, physical checks the schema cannot express, derived sizes.

Kept free of numba/scipy/pandas so that building the Snakemake DAG stays fast.
"""
from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import yaml

from gearstudy.core.errors import InputError
from gearstudy.gearbox.params import GearPair

# The paper this package reproduces: cited by this title wherever the report means it.
PAPER = {
    "title": "Dynamic characteristics of a spur gear transmission system for a wind turbine",
    "figures": "Figs. 2–4",
    # the backlash values of the paper's Figs. 2, 3 and 4 (m)
    "backlash_m": (2.0e-5, 3.2e-5, 8.8e-5),
}

DEFAULT_OUTPUT = {"results": "results", "report": "report/output", "logs": "logs"}
CLAIMS_MODES = ("auto", "always", "never")
# keys whose values are free text: never converted to numbers
TEXT_KEYS = frozenset({"title", "label", "name", "mesh_damping", "damping_axis", "direction", "claims", "train",
                       "driver", "driven", "body", "mesh", "x", "y",
                       "results", "report", "logs"})
_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")


def normalize_numbers(obj, key=None):
    """The config with numbers written as strings by YAML 1.1 turned into numbers, recursively.

    ``1e5``, ``1.0e5``: YAML 1.1 needs a dot *and* a signed exponent, ``1.0e+5``, to read a float.
    Free-text keys (:data:`TEXT_KEYS`) are left alone. Any other string stays a string, so the
    schema then names the key that is wrong.

    Parameters
    ----------
    obj : object
        A config, a section or a value.
    key : str, optional
        The key ``obj`` is the value of (a list's items take their list's key).

    Returns
    -------
    object
        ``obj`` with such strings as ``int`` (no dot, no exponent) or ``float``.
    """
    if isinstance(obj, dict):
        return {k: normalize_numbers(v, k) for k, v in obj.items()}
    if isinstance(obj, list):
        return [normalize_numbers(v, key) for v in obj]
    if isinstance(obj, str) and key not in TEXT_KEYS and _NUMBER.fullmatch(obj.strip()):
        value = float(obj)
        return int(value) if value.is_integer() and not re.search(r"[.eE]", obj) else value
    return obj


def load_config(source) -> dict:
    """A config given as a YAML file path or as a JSON object string (from a Snakemake rule).

    Numbers written as ``1e5`` are read as numbers (:func:`normalize_numbers`). Not validated:
    :func:`validate`, then :func:`check_config`.

    Parameters
    ----------
    source : str or os.PathLike
        A path, or text starting with ``{`` (JSON).

    Returns
    -------
    dict
    """
    text = str(source)
    if text.lstrip().startswith("{"):
        return normalize_numbers(json.loads(text))
    with open(text, encoding="utf-8") as fh:
        return normalize_numbers(yaml.safe_load(fh))


def read_schema(schema_path) -> dict:
    """A workflow schema (YAML) with the properties of the schemas its ``x-include`` names joined to its own.

    Sections that pair and train studies share are written once (``x-include``: file names in the
    same directory, read recursively).

    Parameters
    ----------
    schema_path : str or os.PathLike

    Returns
    -------
    dict
        The JSON schema, without ``x-include``.
    """
    path = Path(schema_path)
    schema = yaml.load(path.read_text(encoding="utf-8"), Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    for name in schema.pop("x-include", ()):
        schema["properties"].update(read_schema(path.parent / name)["properties"])
    return schema


def validate(config: dict, schema_path) -> dict:
    """Validate ``config`` against the JSON schema at ``schema_path`` (YAML) and fill in its defaults.

    The schema's ``default`` values are filled in, in place, as snakemake.utils.validate does; a
    section switched off (``null``) gets no defaults. The schema is read with libyaml when present:
    the Snakefile validates at every start, and pure-Python YAML made that a visible part of a no-op
    rerun.

    Parameters
    ----------
    config : dict
        Changed in place.
    schema_path : str or os.PathLike
        ``workflow/schemas/config.schema.yaml`` (a pair study) or ``train.schema.yaml``.

    Returns
    -------
    dict
        ``config``.

    Raises
    ------
    jsonschema.ValidationError
        A wrong type, an out-of-range value or an unknown key (what the schema states).
    """
    import jsonschema
    from jsonschema import Draft202012Validator

    schema = read_schema(schema_path)
    properties = Draft202012Validator.VALIDATORS["properties"]

    def set_defaults(validator, props, instance, schema):
        if isinstance(instance, dict):
            for name, sub in props.items():
                if isinstance(sub, dict) and "default" in sub:
                    instance.setdefault(name, sub["default"])
        yield from properties(validator, props, instance, schema)

    Validator = jsonschema.validators.extend(Draft202012Validator, {"properties": set_defaults})
    Validator(schema).validate(config)
    return config


def section(config: dict, name: str):
    """An optional section, or None if it is absent or switched off (``name: null``).

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).
    name : str

    Returns
    -------
    object or None
        The section; None also for an empty one.
    """
    value = config.get(name)
    return value if value else None


def sweeps(config: dict) -> dict:
    """The bifurcation sweeps that are switched on (a sweep set to null is off).

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).

    Returns
    -------
    dict
        Swept parameter -> its spec ({from, to, points, ...}).
    """
    return {k: v for k, v in (section(config, "bifurcation") or {}).items() if v}


def output_dirs(config: dict) -> dict:
    """Per-study output directories: {"results", "report", "logs"} (config key `output`).

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).

    Returns
    -------
    dict
        Each as a string without a trailing ``/``; defaults ``results``, ``report/output``, ``logs``.
    """
    out = dict(DEFAULT_OUTPUT)
    out.update({k: v for k, v in (config.get("output") or {}).items() if v})
    return {k: str(v).rstrip("/") for k, v in out.items()}


def claims_mode(config: dict) -> str:
    """The config's ``report.claims``: ``auto`` (default), ``always`` or ``never``.

    Parameters
    ----------
    config : dict
        The study's config.

    Returns
    -------
    str
        As written (:func:`check_config` refuses any other value).
    """
    return ((config.get("report") or {}).get("claims")) or "auto"


def paper_study(config: dict) -> dict:
    """Is this study the paper's gear pair? Decided by computing.

    Every parameter the paper gives (source "paper" in params.SPEC) has the paper's value, the
    model extensions are off, the mesh-damping law is eq. (6)'s, and the figure backlash values are
    the paper's three. The speed is an assumption: any.

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).

    Returns
    -------
    dict
        {"is_paper": bool, "differences": [text, ...]}.
    """
    from gearstudy.gearbox.params import SPEC

    pair = base_pair(config)
    diffs = []
    for key, (default, _unit, _desc, source, *_rest) in SPEC.items():
        if key in ("backlash_m", "speed_rpm"):
            continue
        if source in ("paper", "extension") and not math.isclose(float(getattr(pair, key)), float(default),
                                                               rel_tol=1e-12, abs_tol=0.0):
            diffs.append(f"{key} = {getattr(pair, key):g} (paper: {default:g})" if source == "paper"
                         else f"model extension {key} = {getattr(pair, key):g} (paper: {default:g})")
    if pair.mesh_damping != "always":
        diffs.append(f"mesh damping law {pair.mesh_damping!r} (eq. (6): always)")
    figs = sorted(float(f["backlash_m"]) for f in config.get("figures") or [])
    paper_b = sorted(PAPER["backlash_m"])
    if len(figs) != len(paper_b) or not all(math.isclose(a, b, rel_tol=1e-9) for a, b in zip(figs, paper_b)):
        diffs.append("figure backlash values " + ", ".join(f"{b * 1e6:g}" for b in figs)
                     + " µm (paper: " + ", ".join(f"{b * 1e6:g}" for b in paper_b) + " µm)")
    return {"is_paper": not diffs, "differences": diffs}


def claims_wanted(config: dict) -> bool:
    """Whether the paper's claims are tested: `report.claims` always / never, or auto (only for the paper's pair).

    They need the grid and the speed tables; a train study has none (the claims are about the pair).

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).

    Returns
    -------
    bool
    """
    mode = claims_mode(config)
    if is_train(config) or not (section(config, "grid") and section(config, "speed")):
        return False  # the paper's claims are about its pair
    return mode == "always" or (mode == "auto" and paper_study(config)["is_paper"])


def check_config(config: dict) -> None:
    """Physical checks the schema cannot express; raises InputError naming the key.

    A pair study: every pair the config implies is built (figures, km_var values, the literature and
    continuation pairs, the atlas's largest backlash), every axis runs from < to, the continuation
    windows lie above 0 rpm, figure names are unique. A train study: the train and every key the
    figure cases, grid, sweeps and atlas name; a continuation needs a fundamental period short
    enough for shooting (or ``continuation.reduce_to``).

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).

    Raises
    ------
    InputError
        The first key that fails, with its value and what is allowed.
    """
    if is_train(config):
        return _check_train_config(config)
    base_pair(config)
    for f in config["figures"]:
        base_pair(config).replace(backlash_m=f["backlash_m"])
    for key in ("grid.backlash_m", "grid.damping", "speed"):
        name, _, sub = key.partition(".")
        if not section(config, name):
            continue
        spec = config[name][sub] if sub else config[name]
        if "from" in spec and spec["from"] >= spec["to"]:
            raise InputError(f"{key}: 'from' ({spec['from']}) must be smaller than 'to' ({spec['to']})")
    for value in (section(config, "km_var") or {}).get("values", []):
        base_pair(config).replace(km_var=float(value))
    lit = section(config, "literature")
    if lit:
        literature_pair(config, lit["Omega"]["from"])
        literature_pair(config, lit["Omega"]["to"])
        kv = lit.get("km_var") or {}
        for value in kv.get("values", []):
            base_pair(config).replace(km_var=float(value))
        if kv and kv["speed_rpm"]["from"] >= kv["speed_rpm"]["to"]:
            raise InputError("literature.km_var.speed_rpm: 'from' must be smaller than 'to'")
        if not lit["Omega"]["from"] < lit["Omega"]["to"]:
            raise InputError("literature.Omega: 'from' must be smaller than 'to'")
    cont = section(config, "continuation")
    if cont:
        values = continuation_backlash(config)
        if not values:
            raise InputError("continuation.backlash_m: give at least one value (or 'figures')")
        for b in values:
            base_pair(config).replace(backlash_m=b)
        for lo, hi in continuation_windows(config):
            if not 0 < lo < hi:
                raise InputError(f"continuation.speed_rpm.band = {cont['speed_rpm']['band']}: the window "
                                 f"{lo:g}–{hi:g} rpm must lie above 0 rpm")
    atlas = section(config, "atlas")
    if atlas:
        for key in ("speed_rpm", "backlash_m"):
            if atlas[key]["from"] >= atlas[key]["to"]:
                raise InputError(f"atlas.{key}: 'from' ({atlas[key]['from']}) must be smaller than 'to' "
                                 f"({atlas[key]['to']})")
        if atlas["speed_rpm"]["from"] <= 0:
            raise InputError(f"atlas.speed_rpm.from = {atlas['speed_rpm']['from']}: allowed > 0 rpm")
        base_pair(config).replace(backlash_m=float(atlas["backlash_m"]["to"]))
    lc = (lit or {}).get("continuation") if lit else None
    if lc:
        literature_continuation_pair(config, lc["Omega"]["from"])
        literature_continuation_pair(config, lc["Omega"]["to"])
        if not lc["Omega"]["from"] < lc["Omega"]["to"]:
            raise InputError("literature.continuation.Omega: 'from' must be smaller than 'to'")
        bas = lc.get("basins")
        if bas and not lc["Omega"]["from"] <= bas["Omega"] <= lc["Omega"]["to"]:
            raise InputError(f"literature.continuation.basins.Omega = {bas['Omega']}: must lie in the continued "
                             f"range {lc['Omega']['from']}–{lc['Omega']['to']}")
    if claims_mode(config) not in CLAIMS_MODES:
        raise InputError(f"report.claims = {claims_mode(config)!r}: allowed one of {', '.join(CLAIMS_MODES)}")
    for name, spec in sweeps(config).items():
        if spec["from"] >= spec["to"]:
            raise InputError(f"bifurcation.{name}: 'from' ({spec['from']}) must be smaller than 'to' ({spec['to']})")
        if name == "speed_rpm" and spec["from"] <= 0:
            raise InputError(f"bifurcation.speed_rpm.from = {spec['from']}: allowed > 0 rpm")
    names = [f["name"] for f in config["figures"]]
    if len(set(names)) != len(names):
        raise InputError(f"figures: names must be unique, got {names}")


# figures drawn once per study (name = kind), from the grid, speed and figure-case tables
STUDY_FIGURES = ("regime_map", "lle_map", "motion_map", "amplitude_vs_backlash", "speed_regimes", "convergence")


def figure_registry(config: dict, resonance_speeds: list | None = None) -> dict[str, dict]:
    """The one list of figures: base name -> {"kind", "subject"}.

    The `figures` rule declares these as outputs and the figures stage draws exactly these. Kinds:
    "case" (one per figure case, subject = its name), "bifurcation" (one per sweep, subject = the
    swept parameter) and each of :data:`STUDY_FIGURES` (a train study: its own kinds).

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).
    resonance_speeds : list, optional
        The contact resonances if already known (results/sanity.json), else computed from the
        parameters.

    Returns
    -------
    dict of str to dict
    """
    reg = {f["name"]: {"kind": "case", "subject": f["name"]} for f in config["figures"]}
    if is_train(config):
        return _train_figure_registry(config, reg)
    reg.update({name: {"kind": name, "subject": None} for name in STUDY_FIGURES})
    reg.update({f"bifurcation_{name}": {"kind": "bifurcation", "subject": name} for name in sweeps(config)})
    if not section(config, "grid"):
        for name in ("regime_map", "lle_map", "motion_map", "amplitude_vs_backlash"):
            reg.pop(name)
    if not section(config, "speed"):
        reg.pop("speed_regimes")
    if section(config, "km_var"):
        reg["km_var_cases"] = {"kind": "km_var_cases", "subject": None}
    lit = section(config, "literature")
    if lit:
        reg["literature_omega"] = {"kind": "literature_omega", "subject": None}
        reg["literature_portrait"] = {"kind": "literature_portrait", "subject": None}
        if lit.get("km_var"):
            reg["literature_km_var"] = {"kind": "literature_km_var", "subject": None}
        lc = section(lit, "continuation")
        if lc:
            reg["literature_continuation"] = {"kind": "literature_continuation", "subject": None}
            if lc.get("basins"):
                reg["literature_basins"] = {"kind": "literature_basins", "subject": None}
    if section(config, "continuation"):
        for i in range(len(resonance_speeds if resonance_speeds is not None else resonance_speeds_rpm(config))):
            reg[f"frequency_response_{i + 1}"] = {"kind": "frequency_response", "subject": i}
    if section(config, "atlas"):
        reg["regime_atlas"] = {"kind": "regime_atlas", "subject": None}
    return reg


def _train_figure_registry(config: dict, reg: dict) -> dict:
    if not study_train(config).long_period:  # a long-window train has no stroboscopic convergence history
        reg.update({name: {"kind": name, "subject": None} for name in TRAIN_STUDY_FIGURES})
    if section(config, "grid"):
        reg["regime_maps"] = {"kind": "train_regime_maps", "subject": None}
    if section(config, "speed"):
        reg["speed_regimes"] = {"kind": "train_speed_regimes", "subject": None}
    for name in sweeps(config):
        reg[f"bifurcation_{slug(name)}"] = {"kind": "train_bifurcation", "subject": name}
    for run in continuation_runs(config):
        reg[f"frequency_response_{run}"] = {"kind": "train_frequency_response", "subject": run}
    if section(config, "atlas"):
        reg["regime_atlas"] = {"kind": "train_atlas", "subject": None}
    return reg


def slug(name: str) -> str:
    """A parameter key as a file-name part: stage2.backlash_m -> stage2-backlash_m.

    Parameters
    ----------
    name : str

    Returns
    -------
    str
    """
    return name.replace(".", "-")


def continuation_backlash(config: dict) -> list[float]:
    """The backlash values continued in speed (m): ``continuation.backlash_m``.

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).

    Returns
    -------
    list of float
        ``"figures"`` (the default): the figure cases' values, in config order; [] without the section.
    """
    cont = section(config, "continuation")
    if not cont:
        return []
    spec = cont.get("backlash_m", "figures")
    if spec == "figures":
        return [float(f["backlash_m"]) for f in config["figures"]]
    return [float(v) for v in spec]


def continuation_runs(config: dict) -> dict[str, float]:
    """One continuation job per backlash value: run name -> backlash (m).

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).

    Returns
    -------
    dict of str to float
        Figure names when the values come from the figures, else b0, b1, ...; a train study: its
        figure cases, with NaN.
    """
    cont = section(config, "continuation")
    if not cont:
        return {}
    if is_train(config):  # a train study continues its figure cases
        return {f["name"]: math.nan for f in config["figures"]}
    if cont.get("backlash_m", "figures") == "figures":
        return {f["name"]: float(f["backlash_m"]) for f in config["figures"]}
    return {f"b{i}": float(v) for i, v in enumerate(cont["backlash_m"])}


def resonance_speeds_rpm(config: dict) -> list[float]:
    """Input speeds (rpm) at which the mesh frequency equals a contact natural frequency.

    Computed from the parameters, as :func:`speed_axis` does: the primary contact resonances
    60 f_n/z1 of the study's pair.

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).

    Returns
    -------
    list of float
    """
    from gearstudy.gearbox.model import natural_frequencies_hz

    pair = base_pair(config)
    return [60.0 * float(f) / pair.z1 for f in natural_frequencies_hz(pair) if f > 0]


def continuation_windows(config: dict) -> list[tuple[float, float]]:
    """The speed windows continued: n_res·(1 ± band) around each primary contact resonance.

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).

    Returns
    -------
    list of (float, float)
        (from, to) in rpm; [] without a continuation section.
    """
    cont = section(config, "continuation")
    if not cont:
        return []
    band = float(cont["speed_rpm"]["band"])
    return [(n * (1.0 - band), n * (1.0 + band)) for n in resonance_speeds_rpm(config)]


def atlas_chunks(config: dict) -> int:
    """The number of atlas jobs: backlash points over ``atlas.chunk_rows`` (0 without an atlas).

    Parameters
    ----------
    config : dict
        The study's config.

    Returns
    -------
    int
    """
    a = section(config, "atlas")
    return math.ceil(a["backlash_m"]["points"] / a["chunk_rows"]) if a else 0


def literature_continuation(config: dict):
    """The literature pair's continuation section (``literature.continuation``), or None.

    Parameters
    ----------
    config : dict
        The study's config.

    Returns
    -------
    dict or None
    """
    lit = section(config, "literature")
    return section(lit, "continuation") if lit else None


def literature_continuation_pair(config: dict, Omega: float) -> GearPair:
    """The free-shaft pair continued in Ω.

    ``literature.continuation.nondim`` (default: the literature study's ``nondim``) at frequency
    ratio Ω, on the study's pair (:func:`gearstudy.gearbox.nondim.from_dimensionless`).

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).
    Omega : float
        Frequency ratio Ω = ω/ω_n, > 0.

    Returns
    -------
    GearPair

    Raises
    ------
    InputError
        As :func:`gearstudy.gearbox.nondim.from_dimensionless`.
    """
    from gearstudy.gearbox.nondim import from_dimensionless

    lc = literature_continuation(config) or {}
    nd = lc.get("nondim") or config["literature"]["nondim"]
    return from_dimensionless(float(nd["zeta"]), float(nd["load_F"]), float(nd["er_over_b"]), float(Omega),
                              base_pair(config))


def figure_names(config: dict) -> list[str]:
    """Base names of every figure the figures stage writes (the rule's declared outputs).

    Parameters
    ----------
    config : dict
        The study's config.

    Returns
    -------
    list of str
        The keys of :func:`figure_registry`, in its order.
    """
    return list(figure_registry(config))


SHARED_SECTIONS = ("params", "speed_rpm", "mesh_damping", "solver", "train", "train_spec", "train_set")


def stage_config(config: dict, *sections, **only) -> dict:
    """The config a stage reads, so that editing anything else does not rerun the stage.

    The shared sections (``SHARED_SECTIONS``), ``sections`` whole, and for each
    ``only={section: key}`` one entry of that section (one sweep, one figure case).

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).
    *sections : str
        Sections passed whole.
    **only : str
        Section -> the one key of it passed (``figures=NAME``: that figure case).

    Returns
    -------
    dict
    """
    out = {k: config[k] for k in SHARED_SECTIONS + sections if k in config}
    for section, key in only.items():
        if section == "figures":
            out["figures"] = [f for f in config["figures"] if f["name"] == key]
        else:
            out[section] = {key: config[section][key]}
    return out


def report_files(config: dict | None = None) -> dict[str, str]:
    """The report's template (a train study has its own) and stylesheet, shipped as package data.

    An editable install points into the checkout, a plain one into site-packages; the `report` rule
    declares them.

    Parameters
    ----------
    config : dict, optional
        The study's config (a train study: its template).

    Returns
    -------
    dict
        {"template": path, "style": path}.
    """
    from importlib.resources import files

    root = files("gearstudy") / "report" / "templates"
    template = "train.html.j2" if config and is_train(config) else "template.html.j2"
    return {"template": str(root / template), "style": str(root / "style.css")}


def base_pair(config: dict) -> GearPair:
    """The study's pair: ``params`` over the paper's values, with ``speed_rpm`` and ``mesh_damping``.

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).

    Returns
    -------
    GearPair

    Raises
    ------
    InputError
        An unknown parameter or a value out of range.
    """
    values = dict(config.get("params") or {})
    values["speed_rpm"] = config["speed_rpm"]
    values["mesh_damping"] = config.get("mesh_damping", "always")
    return GearPair().replace(**values)


def solver_options(config: dict) -> dict:
    """The config's ``solver`` section as keyword arguments (a copy; {} without one).

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).

    Returns
    -------
    dict
        For ``gearstudy.dynamics.solver.SolverOptions(**...)``, which holds the defaults and bounds.
    """
    return dict(config.get("solver") or {})


def axis(spec: dict) -> np.ndarray:
    """A grid axis: {from, to, points} linear, or {values: [...]}.

    Parameters
    ----------
    spec : dict

    Returns
    -------
    numpy.ndarray
    """
    if "values" in spec:
        return np.array(spec["values"], dtype=float)
    return np.linspace(spec["from"], spec["to"], spec["points"])


def grid_chunks(config) -> int:
    """The number of grid jobs: rows (a pair: the damping axis; a train: grid.y) over ``grid.chunk_rows``.

    Parameters
    ----------
    config : dict
        The study's config.

    Returns
    -------
    int
        0 without a grid.
    """
    g = section(config, "grid")
    if not g:
        return 0
    rows = g[g["y"]] if is_train(config) else g["damping"]
    return math.ceil(len(axis(rows)) / g["chunk_rows"])


def speed_chunks(config) -> int:
    """The number of speed jobs: the speed axis (:func:`speed_axis`) over ``speed.chunk``.

    Parameters
    ----------
    config : dict
        The study's config.

    Returns
    -------
    int
        0 without a speed section.
    """
    s = section(config, "speed")
    return math.ceil(len(speed_axis(config, s)) / s["chunk"]) if s else 0


def literature_pair(config: dict, Omega: float) -> GearPair:
    """The free-shaft pair of the literature study at frequency ratio Ω.

    The dimensionless (ζ, F, ε) of ``literature.nondim`` mapped through
    :func:`gearstudy.gearbox.nondim.from_dimensionless` onto the study's pair (its inertias, radii,
    k_m and torques).

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).
    Omega : float
        Frequency ratio Ω = ω/ω_n, > 0.

    Returns
    -------
    GearPair

    Raises
    ------
    InputError
        As :func:`gearstudy.gearbox.nondim.from_dimensionless`.
    """
    from gearstudy.gearbox.nondim import from_dimensionless

    nd = config["literature"]["nondim"]
    return from_dimensionless(float(nd["zeta"]), float(nd["load_F"]), float(nd["er_over_b"]), float(Omega),
                              base_pair(config))


def literature_omega_axis(config: dict) -> np.ndarray:
    """The literature study's Ω axis (``literature.Omega``, :func:`axis`).

    Parameters
    ----------
    config : dict
        The study's config.

    Returns
    -------
    numpy.ndarray
    """
    return axis(config["literature"]["Omega"])


def speed_axis(config: dict, spec: dict) -> np.ndarray:
    """Speeds (rpm): the linear axis plus speeds around each primary resonance.

    ``resonance_points`` speeds within ±``resonance_band`` (default 0.05) of each primary resonance
    (mesh frequency = a contact natural frequency, computed from the parameters; a train: of every
    mesh, :func:`gearstudy.gearbox.model.resonance_speeds`), which a uniform axis would step over (the
    peaks are a few rpm wide).

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).
    spec : dict
        The axis: {from, to, points} or {values}, with ``resonance_points`` and ``resonance_band``.

    Returns
    -------
    numpy.ndarray
        In rpm; with resonance points sorted and kept within from–to.
    """
    from gearstudy.gearbox.model import natural_frequencies_hz, resonance_speeds

    values = axis(spec)
    count = spec.get("resonance_points", 0)
    if count:
        band = spec.get("resonance_band", 0.05)
        if is_train(config):
            centres = [n for n, _ in resonance_speeds(study_train(config))]
        else:
            pair = base_pair(config)
            centres = [60.0 * f_hz / pair.z1 for f_hz in natural_frequencies_hz(pair)]
        for centre in centres:
            values = np.union1d(values, np.linspace(centre * (1 - band), centre * (1 + band), count))
        values = values[(values >= spec["from"]) & (values <= spec["to"])]
    return values


# ---------------------------------------------------------------- gear-train studies (config key `train`)

TRAIN_STUDY_FIGURES = ("convergence",)


def is_train(config: dict) -> bool:
    """A gear-train study: the config names a train file (``train:``).

    Parameters
    ----------
    config : dict

    Returns
    -------
    bool
    """
    return bool(config.get("train"))


def read_train_file(path) -> dict:
    """A train file's mapping (numbers written 1e5 read as numbers), checked by loading it.

    Parameters
    ----------
    path : str or os.PathLike

    Returns
    -------
    dict
        ``Train.as_dict()`` of the loaded train.

    Raises
    ------
    InputError
        As :func:`gearstudy.gearbox.train_file.load_train`.
    """
    from gearstudy.gearbox.train_file import load_train

    train = load_train(path)
    return normalize_numbers(train.as_dict())


def study_train(config: dict):
    """The study's Train.

    ``train_spec`` (the train file's content, put into the config when the workflow loads it, so that
    editing the file reruns what depends on it) or the file ``train``, with ``train_set`` applied
    (keys as ``gearstudy case --set``).

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).

    Returns
    -------
    Train

    Raises
    ------
    InputError
        A bad train file, or a ``train_set`` key or value the train refuses.
    """
    from gearstudy.gearbox.train_file import load_train, train_from_mapping

    if config.get("train_spec"):
        train = train_from_mapping(config["train_spec"], source=f"train file {config['train']}")
    else:
        train = load_train(config["train"])
    for key, value in (config.get("train_set") or {}).items():
        train = train.with_value(key, value)
    return train


def train_figures(config: dict) -> dict[str, dict]:
    """name -> {"label", "set"} of the train study's figure cases.

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).

    Returns
    -------
    dict
    """
    return {f["name"]: {"label": f.get("label", f["name"]), "set": dict(f.get("set") or {})}
            for f in config["figures"]}


def figure_train(config: dict, name: str):
    """The study's train with the figure case's ``set`` applied.

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).
    name : str
        A figure case.

    Returns
    -------
    Train

    Raises
    ------
    InputError
        A ``set`` key or value the train refuses.
    """
    train = study_train(config)
    for key, value in train_figures(config)[name]["set"].items():
        train = train.with_value(key, value)
    return train


def continuation_model(config: dict, train=None):
    """(the train continued, its speed body's rpm per rpm of the study's).

    The study's train, or with ``continuation.reduce_to`` the reduced model of that stage
    (:mod:`gearstudy.gearbox.reduction`).

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).
    train : Train, optional
        The study's train, if already built.

    Returns
    -------
    tuple of (Train, float)

    Raises
    ------
    InputError
        ``reduce_to`` names no stage or parallel mesh (:func:`gearstudy.gearbox.reduction.stage_model`).
    """
    from gearstudy.gearbox.reduction import stage_model

    train = train or study_train(config)
    name = (section(config, "continuation") or {}).get("reduce_to")
    return (train, 1.0) if not name else stage_model(train, name)[:2]


def resonance_windows(config: dict, train=None) -> list[tuple[float, float, str]]:
    """Continuation windows n_res·(1 ± band) around every contact resonance of the train, merged where they overlap.

    Of the mesh-frequency harmonics ``continuation.harmonics`` (default 1); with ``reduce_to`` of the
    reduced model; clipped to ``continuation.speed_rpm.from``/``to``.

    Parameters
    ----------
    config : dict
        The study's config (merged and validated).
    train : Train, optional
        The study's train, if already built.

    Returns
    -------
    list of (float, float, str)
        (from, to in the study's speed (rpm), the resonances inside); [] without a continuation section.
    """
    cont = section(config, "continuation")
    if not cont:
        return []
    band = float(cont["speed_rpm"]["band"])
    continued, factor = continuation_model(config, train)
    lo_cap, hi_cap = cont["speed_rpm"].get("from", 0.0), cont["speed_rpm"].get("to", math.inf)
    windows = []
    from gearstudy.gearbox.model import resonance_speeds

    for n, label in resonance_speeds(continued, tuple(cont.get("harmonics", (1,)))):
        n /= factor
        lo, hi = max(n * (1 - band), lo_cap), min(n * (1 + band), hi_cap)
        if not lo < hi:
            continue
        if windows and lo <= windows[-1][1]:
            a, b, text = windows[-1]
            windows[-1] = (a, max(b, hi), f"{text}; {label}")
        else:
            windows.append((lo, hi, label))
    return windows


def _check_train_config(config: dict) -> None:
    """What the schema cannot check in a train study: the train itself, the keys the figure
    cases, grid, sweeps and atlas name, and the axes' order."""
    train = study_train(config)
    for name in train_figures(config):
        figure_train(config, name)
    cont = section(config, "continuation")
    if cont and cont.get("reduce_to"):
        continued, _ = continuation_model(config, train)   # a name that is no stage: one error
        if continued.long_period:
            raise InputError(f"continuation.reduce_to = {cont['reduce_to']!r}: its reduced model still has "
                             f"{continued.long_period_text()}")
    elif cont and train.long_period:
        raise InputError(f"continuation: the train's {train.long_period_text()} for shooting, so it has no "
                         "periodic orbit to continue: give continuation.reduce_to (a planetary stage or a parallel "
                         "mesh) to continue its reduced model")
    g = section(config, "grid")
    if g:
        for key in (g["x"], g["y"]):
            if key not in g:
                raise InputError(f"grid.{key}: the axis of grid.x/grid.y = {key!r} is missing (give {key}: "
                                 "{from, to, points})")
            train.with_value(f"{g['mesh']}.{key}", float(g[key]["to"]))
            if g[key]["from"] >= g[key]["to"]:
                raise InputError(f"grid.{key}: 'from' ({g[key]['from']}) must be smaller than 'to' ({g[key]['to']})")
    for name, spec in sweeps(config).items():
        train.with_value(name, float(spec["to"]))
        if spec["from"] >= spec["to"]:
            raise InputError(f"bifurcation.{name}: 'from' ({spec['from']}) must be smaller than 'to' ({spec['to']})")
    a = section(config, "atlas")
    if a:
        train.with_value(f"{a['mesh']}.backlash_m", float(a["backlash_m"]["to"]))
    s = section(config, "speed")
    if s and s["from"] >= s["to"]:
        raise InputError(f"speed: 'from' ({s['from']}) must be smaller than 'to' ({s['to']})")
