"""The configuration reference, generated from the workflow's JSON schemas (Markdown).

Every key of ``workflow/schemas/config.schema.yaml`` (a pair study) and
``workflow/schemas/train.schema.yaml`` (a train study) becomes one table row: its path, type, allowed
values, default and description, all read from the schema.  A pair study's defaults are the values of
``config/config.yaml`` (Snakemake merges a ``--configfile`` over it key by key); a train study is
complete in itself, so its defaults are the schema's ``default`` entries.  The documentation build
(``mkdocs_hooks.py``) renders :func:`config_reference_markdown` as the page ``config_reference.md``;
``tests/test_docs.py`` checks that every key has a description.
"""
from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
SCHEMAS = {"pair": "workflow/schemas/config.schema.yaml", "train": "workflow/schemas/train.schema.yaml"}
PAIR_DEFAULTS = "config/config.yaml"
MISSING = object()


@dataclasses.dataclass(frozen=True)
class Key:
    """One documented key of a schema.

    Attributes
    ----------
    path : str
        Dotted path: ``solver.rtol``, ``figures[].name``, ``bifurcation.<parameter>.from``.
    kind : str
        Type text: number, integer, object or null, one of always | contact, ...
    allowed : str
        Bounds, pattern, sizes ("" if none).
    required : bool
        Required in its object.
    default : object
        The default, ``MISSING`` if none.
    description : str
        The schema's description, whitespace collapsed ("" if it has none).
    """

    path: str            # dotted path: solver.rtol, figures[].name, bifurcation.<parameter>.from
    kind: str            # type text: number, integer, object or null, one of always | contact, ...
    allowed: str         # bounds, pattern, sizes ("" if none)
    required: bool
    default: object      # MISSING if none
    description: str     # "" if the schema has none


def load_schema(name: str, root: Path = ROOT) -> dict:
    """A workflow schema by name, with its ``x-include`` schemas joined (:func:`gearstudy.config.study.read_schema`).

    Parameters
    ----------
    name : {"pair", "train"}
        A key of ``SCHEMAS``.
    root : pathlib.Path
        The repository's root (default: this checkout's).

    Returns
    -------
    dict
    """
    from gearstudy.config.study import read_schema

    return read_schema(root / SCHEMAS[name])


def _resolve(node: dict, defs: dict) -> dict:
    """A node with its $ref (to #/$defs/...) replaced by the definition, local keys kept on top."""
    if "$ref" in node:
        target = defs[node["$ref"].rsplit("/", 1)[-1]]
        node = {**_resolve(target, defs), **{k: v for k, v in node.items() if k != "$ref"}}
    return node


def _nullable(node: dict, defs: dict) -> tuple[dict, bool]:
    """anyOf [X, null] -> (X, True); otherwise (node, False)."""
    options = node.get("anyOf")
    if options and any(o.get("type") == "null" for o in options):
        rest = [_resolve(o, defs) for o in options if o.get("type") != "null"]
        if len(rest) == 1:
            merged = {**rest[0], **{k: v for k, v in node.items() if k != "anyOf"}}
            return merged, True
    return node, False


def _number(value) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def _kind(node: dict, nullable: bool) -> str:
    if "const" in node:
        text = f"`{node['const']}`"
    elif "enum" in node:
        text = "one of " + " \\| ".join(f"`{v}`" for v in node["enum"])
    elif "anyOf" in node:
        text = " or ".join(_kind(o, False) for o in node["anyOf"])
    else:
        kinds = node.get("type", "any")
        kinds = kinds if isinstance(kinds, list) else [kinds]
        if "array" in kinds and isinstance(node.get("items"), dict) and "type" in node["items"]:
            kinds = [f"array of {node['items']['type']}" if k == "array" else k for k in kinds]
        text = " or ".join(kinds)
    if nullable and "null" not in text:
        text += " or null"
    return text


def _allowed(node: dict) -> str:
    parts = []
    for key, op in (("minimum", "≥"), ("exclusiveMinimum", ">"), ("maximum", "≤"), ("exclusiveMaximum", "<")):
        if key in node:
            parts.append(f"{op} {_number(node[key])}")
    if "minItems" in node or "maxItems" in node:
        parts.append(f"{node.get('minItems', 0)}–{node.get('maxItems', '∞')} items")
    items = node.get("items")
    if isinstance(items, dict):
        inner = _allowed(items)
        if inner:
            parts.append(f"each {inner}")
    if "maxLength" in node:
        parts.append(f"≤ {node['maxLength']} characters")
    if "pattern" in node:
        parts.append(f"matches `{node['pattern']}`")
    names = node.get("propertyNames", {}).get("pattern")
    if names:
        parts.append(f"keys match `{names}`")
    return ", ".join(parts)


def _lookup(defaults, path: tuple):
    node = defaults
    for part in path:
        if not isinstance(node, dict) or part not in node:
            return MISSING
        node = node[part]
    return node


def schema_keys(schema: dict, defaults: dict | None = None) -> list[Key]:
    """Every key of the schema, depth first in the schema's order.

    ``$ref`` to ``#/$defs`` resolved, ``anyOf [X, null]`` read as a nullable X; a mapping of free names
    (``additionalProperties``) as ``<name>``, the items of a list of objects as ``[]``.

    Parameters
    ----------
    schema : dict
        A JSON schema (:func:`load_schema`).
    defaults : dict, optional
        A config whose values are the defaults (a pair study's config/config.yaml); otherwise the
        schema's ``default`` entries.

    Returns
    -------
    list of Key
    """
    defs = schema.get("$defs", {})
    keys: list[Key] = []

    def walk(node: dict, path: tuple, shown: str, required: bool, lookup: bool) -> None:
        node = _resolve(node, defs)
        node, nullable = _nullable(node, defs)
        if path:
            default = node.get("default", MISSING)
            if defaults is not None and lookup:
                default = _lookup(defaults, path)
            keys.append(Key(shown, _kind(node, nullable), _allowed(node), required, default,
                            " ".join(str(node.get("description", "")).split())))
        props = node.get("properties", {})
        need = set(node.get("required", ()))
        for name, child in props.items():
            walk(child, path + (name,), f"{shown}.{name}" if shown else name, name in need, lookup)
        extra = node.get("additionalProperties")
        if isinstance(extra, dict):
            walk(extra, path + ("<name>",), f"{shown}.<name>", False, False)
        items = node.get("items")
        if isinstance(items, dict) and (items.get("properties") or "$ref" in items):
            walk_items(items, path, shown)

    def walk_items(items: dict, path: tuple, shown: str) -> None:
        items = _resolve(items, defs)
        need = set(items.get("required", ()))
        for name, child in items.get("properties", {}).items():
            walk(child, path + ("[]", name), f"{shown}[].{name}", name in need, False)

    walk(schema, (), "", True, True)
    return keys


def _default_text(value) -> str:
    if value is MISSING:
        return ""
    text = json.dumps(value, ensure_ascii=False)
    if len(text) > 90:
        text = text[:88] + "…"
    return f"`{text}`"


def _cell(text: str) -> str:
    return text.replace("\n", " ")


def keys_table(keys: list[Key]) -> str:
    """Keys as one Markdown table: key (required marked), type, allowed, default, description.

    Parameters
    ----------
    keys : list of Key

    Returns
    -------
    str
    """
    lines = ["| key | type | allowed | default | description |", "|---|---|---|---|---|"]
    for k in keys:
        name = f"`{k.path}`" + (" (required)" if k.required else "")
        lines.append("| " + " | ".join(_cell(c) for c in (name, k.kind, k.allowed, _default_text(k.default),
                                                           k.description)) + " |")
    return "\n".join(lines)


def _sections(keys: list[Key]) -> dict[str, list[Key]]:
    out: dict[str, list[Key]] = {}
    for k in keys:
        out.setdefault(k.path.split(".")[0].split("[")[0], []).append(k)
    return out


def schema_markdown(name: str, root: Path = ROOT, level: int = 2) -> str:
    """One schema as Markdown: its description, then one table per top-level key.

    Parameters
    ----------
    name : {"pair", "train"}
    root : pathlib.Path
        The repository's root.
    level : int
        Heading level of the sections.

    Returns
    -------
    str
    """
    schema = load_schema(name, root)
    defaults = None
    if name == "pair":
        defaults = yaml.safe_load((root / PAIR_DEFAULTS).read_text(encoding="utf-8"))
    keys = schema_keys(schema, defaults)
    head = "#" * level
    parts = [" ".join(str(schema.get("description", "")).split()) + "."]
    required = ", ".join(f"`{k}`" for k in schema.get("required", ()))
    if required:
        parts.append(f"Required at the top level (after merging): {required}.")
    for section, rows in _sections(keys).items():
        top = rows[0]
        parts.append(f"{head} `{section}` ({name})\n\n{top.description}".rstrip())
        parts.append(keys_table(rows))
    return "\n\n".join(parts)


def config_reference_markdown(root: Path = ROOT) -> str:
    """The page docs/config_reference.md of the documentation site (generated at build time).

    Parameters
    ----------
    root : pathlib.Path
        The repository's root.

    Returns
    -------
    str
        Markdown: the pair study's keys, then the train study's.
    """
    return "\n\n".join([
        "# Configuration reference",
        "Generated when the documentation is built, from the descriptions, bounds and defaults in "
        f"`{SCHEMAS['pair']}` and `{SCHEMAS['train']}` (`gearstudy.config.schema_doc`); to change a text here, "
        "change the schema. Besides the schema, `gearstudy.config.study` runs physical checks before any job "
        "starts (a wrong type, an out-of-range value or an unknown key fails with the key named). "
        "Numbers may be written `1e5` or `1.0e5`.",
        "## Pair study",
        f"A `--configfile` is merged over `{PAIR_DEFAULTS}` key by key, so the *default* column is the "
        f"value in `{PAIR_DEFAULTS}`; a section set to `null` is switched off.",
        schema_markdown("pair", root, level=3),
        "## Train study",
        "A config with `train` is a train study: it is complete in itself (not merged over "
        f"`{PAIR_DEFAULTS}`); the *default* column is the schema's default. The train file itself is "
        "described in [Gear trains](trains.md).",
        schema_markdown("train", root, level=3),
    ]) + "\n"
