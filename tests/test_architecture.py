"""The house in floors (docs/architecture.md): imports point down the layers, no circle, no private
name crosses a module boundary, and the lazy faces import nothing until asked.

The rules are checked on the package's source with the AST, so they hold for every import,
including the ones inside functions. Each checker is also run on a deliberately bad tree, so a
checker that cannot fail would show.
"""
from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "gearstudy"

# layer of each subpackage (and top-level module): an import may point to a lower layer, or
# stay inside its own subpackage
LAYERS = {"core": 0, "gearbox": 1, "dynamics": 2, "reference": 2, "analysis": 3, "loads": 3, "config": 4,
          "plots": 5, "report": 5, "stages": 6, "cli": 7, "warm": 7, "docblocks": 7, "": 7}
# what a layer may not import although it lies below: the cross-check stays independent, figures and
# the report never simulate, the DAG build stays cheap
FORBIDDEN = {"reference": {"gearbox", "dynamics", "analysis", "loads"},
             "plots": {"dynamics", "reference"}, "report": {"dynamics", "reference"}}


def modules(root: Path) -> dict[str, Path]:
    """Dotted name -> file, for every module under ``root`` (a package directory)."""
    out = {}
    for path in sorted(root.rglob("*.py")):
        parts = list(path.relative_to(root.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def imports(name: str, path: Path, known: dict) -> list[tuple[str, str, int]]:
    """(imported module, imported name or "", line) of every import of the package in one module."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[:len(package.split(".")) - node.level + 1]
                base = ".".join(parts + ([node.module] if node.module else []))
            if base.split(".")[0] != root_name(known):
                continue
            for alias in node.names:
                full = f"{base}.{alias.name}"
                out.append((full, "", node.lineno) if full in known else (base, alias.name, node.lineno))
        elif isinstance(node, ast.Import):
            out += [(a.name, "", node.lineno) for a in node.names if a.name.split(".")[0] == root_name(known)]
    return out


def root_name(known: dict) -> str:
    return min(known, key=len)


def subpackage(name: str) -> str:
    parts = name.split(".")
    return parts[1] if len(parts) > 1 else ""


def upward_imports(root: Path) -> list[str]:
    """Every import that points up a layer, across a layer sideways, or into a forbidden one."""
    known = modules(root)
    bad = []
    for name, path in known.items():
        here = subpackage(name)
        for target, _, line in imports(name, path, known):
            there = subpackage(target)
            if target == root_name(known) or there == here:
                continue
            if LAYERS[there] >= LAYERS[here] and LAYERS[here] != 7 or there in FORBIDDEN.get(here, ()):
                bad.append(f"{path.relative_to(root.parent)}:{line}: {name} imports {target}")
    return bad


def circles(root: Path) -> list[list[str]]:
    """Strongly connected groups of modules (import circles), faces excluded (a face imports its
    own modules lazily, on attribute access)."""
    known = modules(root)
    graph = {name: {t for t, _, _ in imports(name, path, known) if t in known and known[t].name != "__init__.py"}
             for name, path in known.items() if path.name != "__init__.py"}
    index, low, stack, on, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                found.append(sorted(group))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def private_crossings(root: Path) -> list[str]:
    """Private names (one leading underscore) used outside the module that defines them: imported
    by name, or read as an attribute of an imported module."""
    known = modules(root)
    bad = []
    for name, path in known.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        aliases = {}
        for target, imported, line in imports(name, path, known):
            if imported.startswith("_") and not imported.startswith("__") and target != name:
                bad.append(f"{path.relative_to(root.parent)}:{line}: {imported} from {target}")
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                for a in node.names:
                    if a.name in known:
                        aliases[a.asname or a.name] = a.name
            elif isinstance(node, ast.ImportFrom):
                for a in node.names:
                    base = node.module or ""
                    if f"{base}.{a.name}" in known:
                        aliases[a.asname or a.name] = f"{base}.{a.name}"
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and node.attr.startswith("_") and not node.attr.startswith("__"):
                chain, value = [node.attr], node.value
                while isinstance(value, ast.Attribute):
                    chain.append(value.attr)
                    value = value.value
                if isinstance(value, ast.Name) and value.id in aliases and len(chain) == 1:
                    if aliases[value.id] != name:
                        bad.append(f"{path.relative_to(root.parent)}:{node.lineno}: {value.id}.{node.attr}")
    return bad


# ---------------------------------------------------------------- the package

def test_imports_point_only_down_the_layers():
    assert upward_imports(PACKAGE) == []


def test_no_import_circle():
    assert circles(PACKAGE) == []


def test_no_private_name_crosses_a_module_boundary():
    assert private_crossings(PACKAGE) == []


def test_every_module_is_in_a_layer():
    assert {subpackage(n) for n in modules(PACKAGE)} <= set(LAYERS)


@pytest.mark.parametrize("module", ["gearstudy", "gearstudy.config.study", "gearstudy.config.envelope",
                                    "gearstudy.config.layout", "gearstudy.warm"])
def test_the_face_and_the_config_import_nothing_compiled(module):
    """`import gearstudy` and the config the Snakefile's DAG build reads load neither numba nor scipy."""
    code = (f"import sys, {module}; heavy = [m for m in ('numba', 'scipy', 'pandas', 'matplotlib') "
            "if m in sys.modules]; print(','.join(heavy))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.strip()
    assert out == ""


def test_the_public_api_is_lazy_and_complete():
    code = ("import sys, gearstudy; before = set(sys.modules); "
            "from gearstudy import (InputError, GearPair, Train, load_train, System, SolverOptions, CaseResult, "
            "simulate, sweep, continue_study, basins, regime_atlas); "
            "assert not [m for m in before if m.startswith('gearstudy.dynamics')]; "
            "assert set(gearstudy.__all__) >= {'simulate', 'GearPair', 'gearbox', 'dynamics', '__version__'}; "
            "assert 'simulate' in dir(gearstudy); print(gearstudy.__version__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    from importlib.metadata import version

    assert out.stdout.strip() == version("gearstudy")


@pytest.mark.parametrize("face", ["core", "gearbox", "dynamics", "reference", "analysis", "loads", "config",
                                  "stages"])
def test_every_name_a_face_lists_resolves(face):
    import importlib

    module = importlib.import_module(f"gearstudy.{face}")
    assert module.__all__ and sorted(module.__all__) == sorted(dir(module))
    for name in module.__all__:
        assert getattr(module, name) is not None, name


def test_the_old_module_paths_still_import_with_a_warning():
    code = ("import warnings; warnings.simplefilter('error'); "
            "import gearstudy\n"
            "try:\n    import gearstudy.solver\nexcept DeprecationWarning as w:\n    print(w)\n"
            "warnings.simplefilter('ignore'); import gearstudy.solver as s, gearstudy.dynamics.solver as d; "
            "assert s is d and d.__spec__.name == 'gearstudy.dynamics.solver'")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "gearstudy.solver moved to gearstudy.dynamics.solver" in out.stdout


# ---------------------------------------------------------------- the checkers can fail

def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    root = tmp_path / "gearstudy"
    for rel, text in {"__init__.py": "", **files}.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root


def test_an_upward_import_is_found(tmp_path):
    root = _tree(tmp_path, {"core/__init__.py": "", "core/errors.py": "def f():\n    from gearstudy.dynamics import kernel\n",
                            "dynamics/__init__.py": "", "dynamics/kernel.py": "from gearstudy.core.errors import f\n",
                            "plots/__init__.py": "", "plots/a.py": "from gearstudy.dynamics.kernel import x\n",
                            "analysis/__init__.py": "", "analysis/a.py": "import gearstudy.loads.b\n",
                            "loads/__init__.py": "", "loads/b.py": ""})
    bad = upward_imports(root)
    assert len(bad) == 3 and "core.errors imports gearstudy.dynamics.kernel" in bad[1]
    assert any("plots.a" in b for b in bad) and any("analysis.a imports gearstudy.loads.b" in b for b in bad)


def test_a_circle_is_found(tmp_path):
    root = _tree(tmp_path, {"gearbox/__init__.py": "", "gearbox/a.py": "from gearstudy.gearbox import b\n",
                            "gearbox/b.py": "def f():\n    from gearstudy.gearbox.a import g\n"})
    assert circles(root) == [["gearstudy.gearbox.a", "gearstudy.gearbox.b"]]


def test_a_private_crossing_is_found(tmp_path):
    root = _tree(tmp_path, {"gearbox/__init__.py": "", "gearbox/a.py": "def _f():\n    pass\n",
                            "gearbox/b.py": "from gearstudy.gearbox.a import _f\nfrom gearstudy.gearbox import a\n"
                                            "a._f()\n"})
    bad = private_crossings(root)
    assert len(bad) == 2 and "_f from gearstudy.gearbox.a" in bad[0] and "a._f" in bad[1]
