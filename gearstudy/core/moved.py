"""The module paths of gearstudy ≤ 0.2 (one flat package) and their homes since 0.3.

``import gearstudy.solver`` (and ``from gearstudy.params import GearPair``) keep working, with a
``DeprecationWarning`` naming the new path: a finder on ``sys.meta_path`` (installed by
``gearstudy/__init__.py``) answers an old name with the module at its new path, the same module
object.  The old paths go away in 0.4 (CHANGELOG.md).

Imports nothing of gearstudy.
"""
from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys
import warnings

MOVED = {
    "gearstudy.errors": "gearstudy.core.errors",
    "gearstudy.vocabulary": "gearstudy.core.vocabulary",
    "gearstudy.lazy": "gearstudy.core.lazy",
    "gearstudy.params": "gearstudy.gearbox.params",
    "gearstudy.geometry": "gearstudy.gearbox.geometry",
    "gearstudy.train": "gearstudy.gearbox.train",
    "gearstudy.planetary": "gearstudy.gearbox.planetary",
    "gearstudy.model": "gearstudy.gearbox.model",
    "gearstudy.reduction": "gearstudy.gearbox.reduction",
    "gearstudy.nondim": "gearstudy.gearbox.nondim",
    "gearstudy.kernel": "gearstudy.dynamics.kernel",
    "gearstudy.solver": "gearstudy.dynamics.solver",
    "gearstudy.lyapunov": "gearstudy.dynamics.lyapunov",
    "gearstudy.reference_train": "gearstudy.reference.train",
    "gearstudy.bifurcation": "gearstudy.analysis.bifurcation",
    "gearstudy.continuation": "gearstudy.analysis.continuation",
    "gearstudy.basins": "gearstudy.analysis.basins",
    "gearstudy.spectra": "gearstudy.analysis.spectra",
    "gearstudy.sanity": "gearstudy.analysis.sanity",
    "gearstudy.claims": "gearstudy.analysis.claims",
    "gearstudy.wind": "gearstudy.loads.wind",
    "gearstudy.turbulent": "gearstudy.loads.turbulent",
    "gearstudy.tolerances": "gearstudy.loads.tolerances",
    "gearstudy.envelope_config": "gearstudy.config.envelope",
    "gearstudy.layout": "gearstudy.config.layout",
    "gearstudy.schema_doc": "gearstudy.config.schema_doc",
    "gearstudy.study": "gearstudy.stages.pair",
    "gearstudy.train_study": "gearstudy.stages.train",
    "gearstudy.envelope_study": "gearstudy.stages.envelope",
    "gearstudy.provenance": "gearstudy.stages.provenance",
}


class _Alias(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds an old path and loads it as the module at the new one (no second copy)."""

    def __init__(self):
        self.specs = {}

    def find_spec(self, fullname, path=None, target=None):
        if fullname not in MOVED:
            return None
        return importlib.util.spec_from_loader(fullname, self)

    def create_module(self, spec):
        new = MOVED[spec.name]
        warnings.warn(f"{spec.name} moved to {new} in gearstudy 0.3 (the old path goes in 0.4)",
                      DeprecationWarning, stacklevel=3)
        module = importlib.import_module(new)
        self.specs[spec.name] = module.__spec__
        return module

    def exec_module(self, module):
        # the module at the new path is already executed; the import system has just set its
        # __spec__ to the old name's: give it back its own
        module.__spec__ = self.specs.pop(module.__spec__.name, module.__spec__)


def install() -> None:
    if not any(isinstance(finder, _Alias) for finder in sys.meta_path):
        sys.meta_path.insert(0, _Alias())  # before an editable install's finder, which knows the old files
