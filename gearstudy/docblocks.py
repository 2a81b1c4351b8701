"""The generated blocks of the documentation's Markdown, committed so every page reads complete.

A block is the text between ``<!-- NAME: ARGUMENT -->`` (or ``<!-- NAME -->``) and ``<!-- /NAME -->``
in a page under ``docs/``; its content is generated here, never typed:

- ``cli-help: COMMAND``: ``gearstudy COMMAND --help`` at 100 columns;
- ``include-yaml: PATH``: the repository's file PATH as a YAML code block;
- ``train-mesh-keys``: the train file's mesh keys and geometry keys, from
  ``gearstudy.gearbox.train.MESH_SPEC`` and ``GEOMETRY_SPEC``;
- ``train-solid-keys``: the keys of shafts given by their dimensions and of gear blanks
  (``SHAFT_DIMENSION_SPEC``, ``BLANK_SPEC``).

``python -m gearstudy.docblocks`` rewrites the blocks of every page; ``--check`` only says which
are stale (exit 1). ``tests/test_docs.py`` runs the check, so a changed option, file or key shows
as a failing test until the pages are regenerated.
"""
from __future__ import annotations

import argparse
import contextlib
import io
import math
import os
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BLOCK = re.compile(r"<!-- ([a-z-]+)(?:: ([A-Za-z0-9_./-]+))? -->\n(.*?)<!-- /\1 -->", re.S)
COLUMNS = 100   # argparse wraps help to the terminal: the same text on every machine


def cli_help(command: str) -> str:
    """``gearstudy COMMAND --help`` as a text code block."""
    from gearstudy import cli

    out = io.StringIO()
    columns = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = str(COLUMNS)
    try:
        with contextlib.redirect_stdout(out), contextlib.suppress(SystemExit):
            cli.main([command, "--help"])
    finally:
        if columns is None:
            os.environ.pop("COLUMNS", None)
        else:
            os.environ["COLUMNS"] = columns
    return f"```text\n{out.getvalue().rstrip()}\n```"


def include_yaml(path: str, root: Path = ROOT) -> str:
    """The repository's file ``path`` as a YAML code block."""
    return f"```yaml\n{(root / path).read_text(encoding='utf-8').rstrip()}\n```"


def train_mesh_keys() -> str:
    """The mesh keys of a train file, then the keys of a mesh's ``geometry`` block (Markdown tables)."""
    from gearstudy.core.checks import range_text
    from gearstudy.gearbox.train import GEOMETRY_SPEC, GEOMETRY_UPPER, MESH_SPEC, STIFFNESS_WAVES

    from_geometry = {"rb_driver": "required, or from `geometry`", "rb_driven": "required, or from `geometry`",
                     "km": "required, or from `geometry.face_width_mm`",
                     "contact_ratio": "1.6, or ε_α from `geometry`",
                     "km_var": "0, or from `geometry.face_width_mm`",
                     "module_m": "none, or from `geometry.module_mm`"}
    lines = ["| key | unit | default | allowed | meaning |", "|---|---|---|---|---|",
             "| `name` | - | required | a name without `.`, not a body's | the mesh's name (`--set NAME.KEY=…`) |",
             "| `driver`, `driven` | - | required | body names | the driving and the driven body |"]
    for key, (default, unit, text, lower, inclusive, upper, upper_inclusive) in MESH_SPEC.items():
        shown = "required" if default is None else ("none" if isinstance(default, float) and math.isnan(default)
                                                    else f"{default:g}")
        allowed = range_text(lower, inclusive, upper, upper_inclusive)
        if key == "km_var":
            allowed += " and < 1/(ε − 1)"
        lines.append(f"| `{key}` | {unit} | {from_geometry.get(key, shown)} | {allowed} | {text} |")
    lines += ["| `te_harmonics` | - | none | a list of `{order, amplitude_m, phase_rad}` (order ≥ 2 once each, "
              "amplitude ≥ 0 m, phase rad, default 0) | transmission-error harmonics n ≥ 2 "
              "([below](#transmission-error-harmonics)) |",
              "| `km_harmonics` | - | none | a list of `{order, amplitude, phase_rad}` (order ≥ 1 once each, "
              "amplitude relative to k_m) | a smooth Fourier-series stiffness instead of the rectangular wave "
              "([below](#smooth-mesh-stiffness)) |",
              "| `geometry` | - | none | the block below | the gear pair's geometry: base radii, ε_α and, with a "
              "face width, k_m and km_var by ISO 6336-1 Method B |",
              "",
              "The keys of a mesh's `geometry` block (`gearstudy.gearbox.train.GEOMETRY_SPEC`; "
              "`gearstudy.gearbox.geometry` has the formulas):",
              "",
              "| key | unit | default | allowed |", "|---|---|---|---|"]
    for key, (default, unit, _, _, lower, inclusive) in GEOMETRY_SPEC.items():
        shown = "required" if default is None else ("optional" if default == "" else f"{default:g}")
        lines.append(f"| `{key}` | {unit} | {shown} | {range_text(lower, inclusive, *GEOMETRY_UPPER.get(key, (math.inf, True)))} |")
    lines.append(f"| `stiffness_wave` | - | {STIFFNESS_WAVES[0]} | {' or '.join(STIFFNESS_WAVES)} (a helical mesh: the "
                 f"smooth wave of its contact lines, or the rectangular ISO wave of ε_α) |")
    return "\n".join(lines)


def train_solid_keys() -> str:
    """The keys of a shaft given by its dimensions and of a gear ``blank`` (Markdown tables)."""
    from gearstudy.core.checks import range_text
    from gearstudy.gearbox.train import BLANK_SPEC, SHAFT_DIMENSION_SPEC

    out = []
    for title, table in (("a shaft's dimensions, instead of `k` (`SHAFT_DIMENSION_SPEC`)", SHAFT_DIMENSION_SPEC),
                         ("a `blank`, instead of `inertia` (`BLANK_SPEC`)", BLANK_SPEC)):
        out += [f"The keys of {title}:", "", "| key | unit | default | allowed |", "|---|---|---|---|"]
        for key, (default, unit, _, lower, inclusive) in table.items():
            out.append(f"| `{key}` | {unit} | {'required' if default is None else f'{default:g}'} | "
                       f"{range_text(lower, inclusive)} |")
        out.append("")
    return "\n".join(out).rstrip()


def render(name: str, argument: str | None, root: Path = ROOT) -> str:
    """The content of one block (without its markers)."""
    if name == "cli-help":
        return cli_help(argument)
    if name == "include-yaml":
        return include_yaml(argument, root)
    if name == "train-mesh-keys":
        return train_mesh_keys()
    if name == "train-solid-keys":
        return train_solid_keys()
    raise KeyError(f"unknown documentation block {name!r}")


GENERATED = ("cli-help", "include-yaml", "train-mesh-keys", "train-solid-keys")


def refresh(text: str, root: Path = ROOT) -> str:
    """``text`` with every generated block's content regenerated."""
    def one(match):
        name, argument = match.group(1), match.group(2)
        if name not in GENERATED:
            return match.group(0)
        head = f"<!-- {name}: {argument} -->" if argument else f"<!-- {name} -->"
        return f"{head}\n{render(name, argument, root)}\n<!-- /{name} -->"
    return BLOCK.sub(one, text)


def stale_pages(root: Path = ROOT, write: bool = False) -> list[Path]:
    """The pages under ``docs/`` whose generated blocks are not current (rewritten when ``write``)."""
    stale = []
    for page in sorted((root / "docs").rglob("*.md")):
        text = page.read_text(encoding="utf-8")
        new = refresh(text, root)
        if new != text:
            stale.append(page)
            if write:
                page.write_text(new, encoding="utf-8")
    return stale


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m gearstudy.docblocks", description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true", help="only list the stale pages (exit 1 if any)")
    args = parser.parse_args(argv)
    stale = stale_pages(write=not args.check)
    for page in stale:
        print(f"{'stale' if args.check else 'rewritten'}: {page.relative_to(ROOT)}")
    return 1 if (stale and args.check) else 0


if __name__ == "__main__":
    sys.exit(main())
