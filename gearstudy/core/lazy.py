"""Lazy attributes: a cached property, and the lazily loaded face of a package (PEP 562).

``cached_property`` is functools' without the per-instance lock (Python < 3.12), whose first access
costs ~4 µs: a grid builds a few such values for every case.  :func:`attach` gives a package face
its ``__getattr__``, ``__dir__`` and ``__all__`` (as scipy and ``lazy_loader`` do), so that
``import gearstudy`` (and the Snakefile's DAG build) imports nothing until a name is asked for.

Imports nothing of gearstudy.
"""
from __future__ import annotations

import importlib
import sys


class cached_property:
    """Computed on first access, then stored in the instance's ``__dict__``.

    The stored value shadows this non-data descriptor from then on, so later reads are plain attribute
    lookups. ``functools.cached_property`` without its per-instance lock (Python < 3.12), whose first
    access costs ~4 µs: a grid builds a few such values for every case. Works on frozen dataclasses
    (it writes ``__dict__`` directly, not through ``__setattr__``).

    Parameters
    ----------
    func : callable
        The getter ``func(self)``; its name and docstring become the attribute's.
    """

    def __init__(self, func):
        self.func = func
        self.name = func.__name__
        self.__doc__ = func.__doc__

    def __set_name__(self, owner, name):
        self.name = name

    def __get__(self, obj, owner=None):
        if obj is None:
            return self
        value = self.func(obj)
        obj.__dict__[self.name] = value
        return value


def attach(package: str, submodules=(), names: dict | None = None):
    """The lazy face of ``package``: its submodules and the names they define, loaded on first access.

    As scipy and ``lazy_loader`` do (PEP 562): ``import gearstudy`` (and the Snakefile's DAG build)
    imports nothing until a name is asked for; a name once loaded is set on the package, so later
    reads are plain attribute lookups. The three values returned are assigned at module level of
    the package's ``__init__.py``.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    submodules : iterable of str
        Submodules (or subpackages) reachable as attributes, imported on first access.
    names : dict
        ``{submodule: [name, ...]}``: names defined in a submodule (dotted paths relative to the
        package allowed, ``"dynamics.solver"``) and shown as attributes of the package.

    Returns
    -------
    __getattr__ : callable
        Module ``__getattr__``: imports the submodule or the name's module; ``AttributeError`` for
        anything else.
    __dir__ : callable
        Module ``__dir__``: the public names.
    __all__ : list of str
        The submodules and names, sorted.

    Examples
    --------
    In a package's ``__init__.py``:

    >>> __getattr__, __dir__, __all__ = attach(__name__, submodules=("params",),
    ...                                        names={"params": ["GearPair"]})  # doctest: +SKIP
    """
    submodules = tuple(submodules)
    where = {name: module for module, defined in (names or {}).items() for name in defined}
    public = sorted(set(submodules) | set(where))

    def __getattr__(name):
        if name in submodules:
            return importlib.import_module(f"{package}.{name}")
        if name in where:
            value = getattr(importlib.import_module(f"{package}.{where[name]}"), name)
            setattr(sys.modules[package], name, value)  # later reads are plain attribute lookups
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__():
        return list(public)

    return __getattr__, __dir__, public
