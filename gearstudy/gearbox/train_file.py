"""Train files: the YAML text of a gear train (docs/trains.md) and ``--set`` overrides, as a
validated :class:`~gearstudy.gearbox.train.Train`.

Every bad entry is one :class:`~gearstudy.core.errors.InputError` naming its key as the file writes
it (``train file t.yaml: meshes[1] (stage2).km``).  Imports :mod:`gearstudy.gearbox.train` and
:mod:`gearstudy.gearbox.planetary` (a stage's mapping), nothing else of the package.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

from gearstudy.core.checks import as_number, check_number
from gearstudy.core.errors import InputError
from gearstudy.core.yamlfile import read_mapping
from gearstudy.gearbox.planetary import stage_from_mapping
from gearstudy.gearbox.train import (
    GROUND,
    INTEGER_KEYS,
    MESH_KEYS,
    MESH_NUMBERS,
    MESH_SPEC,
    SHAFT_DIMENSION_SPEC,
    TRAIN_KEYS,
    Body,
    Mesh,
    Shaft,
    Train,
    apply_geometry,
    blank_from_mapping,
    parse_geometry,
    parse_km_harmonics,
    parse_te_harmonics,
    shaft_from_dimensions,
)


def load_train(path) -> Train:
    """A train file (YAML, docs/trains.md) as a validated Train.

    Read by :func:`gearstudy.core.yamlfile.read_mapping` (a regular UTF-8 file of at most 4 MiB, its
    top-level keys checked before it is parsed, a key given twice in one mapping an error, a YAML
    error with its line and column). Numbers written ``1e5`` are read as numbers.

    Parameters
    ----------
    path : str or os.PathLike
        The train file.

    Returns
    -------
    Train
        With ``source="train file NAME"``, the prefix of its error messages.

    Raises
    ------
    InputError
        The file does not exist, is a directory or not a regular file, is too large or not UTF-8
        text, is not valid YAML, has an unknown top-level key, gives a key twice, or has a bad entry
        (:func:`train_from_mapping`): one line naming the key as the file writes it
        (``train file t.yaml: meshes[1] (stage2).km ...``).

    Examples
    --------
    >>> from gearstudy import load_train
    >>> train = load_train("config/trains/two_stage.yaml")   # doctest: +SKIP
    >>> train.mesh_names, train.fundamental_hz                # doctest: +SKIP
    """
    data = read_mapping(path, "train file", TRAIN_KEYS)
    return train_from_mapping(data, source=f"train file {Path(path).name}")


def _mapping(src: str, key: str, value, required: bool = True) -> dict:
    if value is None and not required:
        return {}
    if not isinstance(value, dict):
        raise InputError(f"{src}: {key} must be a mapping, got {type(value).__name__}")
    return value


def _known(src: str, where: str, entry: dict, allowed) -> None:
    unknown = sorted(set(entry) - set(allowed), key=str)
    if unknown:
        raise InputError(f"{src}: {where}.{unknown[0]}: unknown key: allowed {', '.join(allowed)}")


def train_from_mapping(data, source: str = "train") -> Train:
    """A Train from the mapping of a train file (keys as in docs/trains.md).

    Parameters
    ----------
    data : dict
        ``bodies`` ({name: {inertia}}), ``shafts`` (list of {between, k, c}), ``meshes`` (list of mesh
        entries, keys ``MESH_KEYS``), ``planetary`` (list of stages,
        :func:`gearstudy.gearbox.planetary.stage_from_mapping`, each with an optional ``set`` of
        ``<planet>.inertia`` and ``<mesh>.<key>``), ``torques`` ({body: N·m}), ``speed`` ({body, rpm})
        and ``mesh_damping``. Required: bodies, speed, and meshes or planetary. Numbers may be
        strings such as ``'1e5'``.
    source : str
        Where the mapping came from: the prefix of every error message.

    Returns
    -------
    Train

    Raises
    ------
    InputError
        A missing, unknown or bad key, or a train the checks of :class:`Train` refuse.
    """
    src = source
    data = _mapping(src, "the file", data)
    _known(src, "train", data, TRAIN_KEYS)
    for key in ("bodies", "meshes", "speed"):
        if key not in data and not (key == "meshes" and data.get("planetary")):
            raise InputError(f"{src}: {key}: missing (required: bodies, meshes or planetary, speed)")
    bodies = []
    for name, spec in _mapping(src, "bodies", data["bodies"]).items():
        spec = _mapping(src, f"bodies.{name}", spec)
        _known(src, f"bodies.{name}", spec, ("inertia", "blank"))
        if ("inertia" in spec) == ("blank" in spec):
            raise InputError(f"{src}: bodies.{name}: give inertia (kg·m², > 0) or blank (the gear's dimensions), "
                             f"{'not both' if 'inertia' in spec else 'one of them'}")
        if "blank" in spec:
            inertia, _, block = blank_from_mapping(f"{src}: bodies.{name}.blank", spec["blank"])
            bodies.append(Body(str(name), inertia, blank=block))
        else:
            bodies.append(Body(str(name), as_number(spec["inertia"])))
    shafts = []
    for i, spec in enumerate(data.get("shafts") or []):
        spec = _mapping(src, f"shafts[{i}]", spec)
        _known(src, f"shafts[{i}]", spec, ("between", "k", "c") + tuple(SHAFT_DIMENSION_SPEC))
        ends = spec.get("between")
        if not (isinstance(ends, list) and len(ends) == 2):
            raise InputError(f"{src}: shafts[{i}].between must be a list of two names [body, body or {GROUND}], "
                             f"got {ends!r}")
        dimensions = {k: v for k, v in spec.items() if k in SHAFT_DIMENSION_SPEC}
        if "c" not in spec:
            raise InputError(f"{src}: shafts[{i}].c: missing")
        if dimensions:
            if "k" in spec:
                raise InputError(f"{src}: shafts[{i}].k: given as well as the shaft's dimensions "
                                 f"({', '.join(dimensions)}), from which k = G·J/L follows: give one of them")
            k, inertia, block = shaft_from_dimensions(f"{src}: shafts[{i}]", dimensions)
            shafts.append(Shaft(str(ends[0]), str(ends[1]), k, as_number(spec["c"]), inertia, block))
            continue
        if "k" not in spec:
            raise InputError(f"{src}: shafts[{i}].k: missing (N·m/rad; or diameter_mm and length_mm)")
        shafts.append(Shaft(str(ends[0]), str(ends[1]), as_number(spec["k"]), as_number(spec["c"])))
    meshes_spec = data.get("meshes")
    if meshes_spec is None and data.get("planetary"):
        meshes_spec = []
    if not isinstance(meshes_spec, list):
        raise InputError(f"{src}: meshes must be a list of meshes")
    meshes = []
    for i, spec in enumerate(meshes_spec):
        spec = _mapping(src, f"meshes[{i}]", spec)
        _known(src, f"meshes[{i}]", spec, MESH_KEYS)
        values, geometry, derived = {}, (), ()
        where = f"{src}: meshes[{i}]" + (f" ({spec['name']})" if isinstance(spec.get("name"), str) else "")
        if "geometry" in spec:
            geometry = parse_geometry(f"{where}.geometry", spec["geometry"])
            if "module_m" in spec:
                raise InputError(f"{where}.module_m: given as well as geometry.module_mm: give one of them")
            given = {k: (as_number(spec[k]) if k in spec else None) for k in
                     ("z_driver", "z_driven", "rb_driver", "rb_driven", "contact_ratio", "km", "km_var")}
            given["km_harmonics"] = bool(spec.get("km_harmonics"))
            for key in ("z_driver", "z_driven"):
                if given[key] is None:
                    raise InputError(f"{where}.{key}: missing")
                check_number(f"{where}.{key}", given[key], 1, True, integer=True)
            derived = apply_geometry(where, given, geometry)
            spec = {**spec, **{k: v for k, v in given.items() if v is not None and k != "km_harmonics"}}
        te_harmonics = parse_te_harmonics(f"{where}.te_harmonics", spec["te_harmonics"]) if "te_harmonics" in spec \
            else ()
        km_harmonics = parse_km_harmonics(f"{where}.km_harmonics", spec["km_harmonics"]) if "km_harmonics" in spec \
            else ()
        if "km_harmonics" in derived:
            km_harmonics = given["km_harmonics"]
        for key in MESH_KEYS:
            if key in ("geometry", "te_harmonics", "km_harmonics"):
                continue
            default = MESH_SPEC[key][0] if key in MESH_SPEC else None
            if key not in spec:
                if default is None:
                    raise InputError(f"{src}: meshes[{i}].{key}: missing")
                values[key] = default
            else:
                values[key] = spec[key] if key in ("name", "driver", "driven") else as_number(spec[key])
        meshes.append(Mesh(**values, te_harmonics=te_harmonics, km_harmonics=km_harmonics, geometry=geometry,
                           derived=derived))
    stages = []
    planetary = data.get("planetary") or []
    if not isinstance(planetary, list):
        raise InputError(f"{src}: planetary must be a list of stages")
    for i, spec in enumerate(planetary):
        stage = stage_from_mapping(spec, f"{src}: planetary[{i}]")
        planets, stage_meshes = list(stage.planets()), list(stage.meshes())
        for key, value in _mapping(src, f"planetary[{i}] ({stage.name}).set", spec.get("set"), required=False).items():
            owner, _, field = str(key).rpartition(".")
            full = f"{stage.name}.{owner}"
            where = f"{src}: planetary[{i}] ({stage.name}).set.{key}"
            if field == "inertia" and full in stage.planet_names:
                planets = [dataclasses.replace(b, inertia=as_number(value)) if b.name == full else b for b in planets]
            elif full in stage.mesh_names and field in MESH_NUMBERS and field != "module_m":
                stage_meshes = [dataclasses.replace(m, **{field: as_number(value)}) if m.name == full else m
                                for m in stage_meshes]
            else:
                raise InputError(f"{where}: unknown key: allowed <planet>.inertia ({', '.join(n.split('.', 1)[1] for n in stage.planet_names)}) "
                                 f"and <mesh>.<key> ({', '.join(n.split('.', 1)[1] for n in stage.mesh_names)}; "
                                 f"key {', '.join(k for k in MESH_NUMBERS if k != 'module_m')})")
        stages.append(stage)
        bodies += planets
        meshes += stage_meshes
    torques = []
    for body, value in _mapping(src, "torques", data.get("torques"), required=False).items():
        torques.append((str(body), as_number(value)))
    speed = _mapping(src, "speed", data["speed"])
    _known(src, "speed", speed, ("body", "rpm"))
    for key in ("body", "rpm"):
        if key not in speed:
            raise InputError(f"{src}: speed.{key}: missing")
    return Train(bodies=tuple(bodies), shafts=tuple(shafts), meshes=tuple(meshes), torques=tuple(torques),
                 speed_body=str(speed["body"]), speed_rpm=as_number(speed["rpm"]),
                 mesh_damping=data.get("mesh_damping", "always"), stages=tuple(stages), source=src)


def parse_override(text: str) -> tuple[str, float | str]:
    """``KEY=VALUE`` of ``--set`` for a train (``stage2.backlash_m=3e-5``, ``inter.inertia=40``).

    Parameters
    ----------
    text : str
        ``<mesh>.<key>=VALUE``, ``<body>.inertia=VALUE``, ``<body>.torque=VALUE``, ``speed_rpm=VALUE`` or
        ``mesh_damping=contact``.

    Returns
    -------
    tuple of (str, float, int or str)
        The key and its value: a float, an int for a whole z_driver or z_driven, the text for
        mesh_damping. The key and range are checked when it is applied (:meth:`Train.with_value`).

    Raises
    ------
    InputError
        No ``=`` or no key, or a value that is not a number.
    """
    key, sep, value = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise InputError(f"override {text!r} must look like KEY=VALUE (<mesh>.<key>, <body>.inertia, <body>.torque, speed_rpm)")
    if key == "mesh_damping":
        return key, value.strip()
    try:
        number = float(value)
    except ValueError:
        raise InputError(f"parameter {key!r} must be a number, got {value!r}") from None
    return key, (int(number) if key.rsplit(".", 1)[-1] in INTEGER_KEYS and number.is_integer() else number)
