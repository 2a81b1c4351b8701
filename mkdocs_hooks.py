"""MkDocs hooks (mkdocs.yml `hooks:`): pages generated when the site is built, never hand-copied.

- ``index.md``: the README (links into ``docs/`` made relative).
- ``config_reference.md``: from the schemas' descriptions and defaults (:mod:`gearstudy.config.schema_doc`).
- ``pygments.css``: the code blocks' colours (Pygments highlights at build time: the site needs no
  network, where the theme's highlight.js would come from a CDN).
- Sphinx roles in the API pages become links.

The generated blocks inside the pages (``--help`` texts, included files, the train file's keys) are
committed with the pages (:mod:`gearstudy.docblocks`), so a page reads complete outside the site too.
"""
from __future__ import annotations

import re
import sys
from pathlib import Path

from mkdocs.structure.files import File

ROOT = Path(__file__).resolve().parent
# Document this checkout's package: import it now, while the hook's directory is on sys.path (MkDocs
# restores sys.path after loading a hook; an installed gearstudy may be another checkout). Its
# submodules are then found through gearstudy.__path__.
sys.path.insert(0, str(ROOT))
for _name in [n for n in sys.modules if n == "gearstudy" or n.startswith("gearstudy.")]:
    del sys.modules[_name]
import gearstudy  # noqa: E402

assert Path(gearstudy.__file__).resolve().parent == ROOT / "gearstudy", gearstudy.__file__


def on_files(files, config):
    from gearstudy.config.schema_doc import config_reference_markdown

    files.append(File.generated(config, "config_reference.md", content=config_reference_markdown(ROOT)))
    # the site's front page is the README, its links made relative to docs/
    front = (ROOT / "README.md").read_text(encoding="utf-8").replace("](docs/", "](")
    files.append(File.generated(config, "index.md", content=front))
    from pygments.formatters import HtmlFormatter

    files.append(File.generated(config, "pygments.css", content=HtmlFormatter(style="friendly").get_style_defs(".codehilite")))
    return files


# Sphinx roles in docstrings (``:func:`simulate```, ``:class:`~gearstudy.gearbox.train.Train```):
# mkdocstrings leaves them as text, so they become links here (mkdocs-autorefs resolves the marker
# after every page is rendered; an identifier it does not know stays plain code).
ROLE = re.compile(r":(?:func|class|mod|meth|attr|data|obj|exc):<code>(~?)([\w.]+)</code>")


def _public_names() -> dict[str, list[str]]:
    """Every module of the package and every name defined in one, by dotted suffix."""
    import importlib
    import pkgutil

    index: dict[str, list[str]] = {}
    for info in pkgutil.walk_packages(gearstudy.__path__, "gearstudy."):
        if info.name.endswith("__main__"):
            continue
        try:
            module = importlib.import_module(info.name)
        except Exception:  # noqa: BLE001 - a module that needs an optional extra is not linked
            continue
        full = [info.name] + [f"{info.name}.{n}" for n, v in vars(module).items()
                              if not n.startswith("_") and getattr(v, "__module__", None) == info.name]
        for ident in full:
            parts = ident.split(".")
            for i in range(1, len(parts)):
                index.setdefault(".".join(parts[i:]), []).append(ident)
    return index


_INDEX: dict[str, list[str]] = {}


def _role_link(match) -> str:
    short, target = match.group(1), match.group(2)
    shown = target.rsplit(".", 1)[-1] if short else target.lstrip(".")
    if not _INDEX:
        _INDEX.update(_public_names())
    candidates = [target] if target.startswith("gearstudy.") else _INDEX.get(target.lstrip("."), [])
    if len(set(candidates)) != 1:
        return f"<code>{shown}</code>"
    return f'<autoref identifier="{candidates[0]}" optional><code>{shown}</code></autoref>'


def on_page_content(html, page, config, files):
    return ROLE.sub(_role_link, html)
