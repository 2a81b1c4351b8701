"""gearstudy: reproducible nonlinear dynamics of backlash gear pairs and gear trains.

The public API, loaded on first use (``import gearstudy`` itself imports nothing compiled):

==================  ==========================================================================
``GearPair``        the paper's spur pair, eq. (6) (:mod:`gearstudy.gearbox.params`)
``Train``           bodies, shafts, backlash meshes, planetary stages (:mod:`gearstudy.gearbox.train`)
``load_train``      a train file (YAML) as a validated ``Train``
``System``          a pair or train as a piecewise-linear system (:mod:`gearstudy.gearbox.model`)
``SolverOptions``   options of :func:`simulate` (defaults and bounds, the one source)
``CaseResult``      the steady state of one case, with named fields
``simulate``        one case: transient, shooting, regime, Lyapunov exponents
``sweep``           a bifurcation sweep up and down a parameter
``continue_study``  pseudo-arclength continuation of periodic orbits, with bifurcations
``basins``          basins of attraction on the stroboscopic section
``regime_atlas``    regimes over two parameters by shooting
``InputError``      bad input: one line naming the key and the allowed range
==================  ==========================================================================

The subpackages, in the order they may import each other (each imports only from those above it):
``core`` (errors, vocabulary, checks, file output), ``gearbox`` (the physical model), ``dynamics`` and
``reference`` (the exact solver; the independent integrators), ``analysis`` and ``loads`` (what is
computed from many cases; wind, turbulence, tolerances), ``config`` (study configs, the results
layout), ``plots`` and ``report`` (tables to figures and the report), ``stages`` (the pipeline's
stages). ``cli`` and ``warm`` sit on top.

Examples
--------
>>> from gearstudy import GearPair, simulate
>>> res = simulate(GearPair(backlash_m=2e-5))   # doctest: +SKIP
>>> res.regime, res.motion                       # doctest: +SKIP
('single-sided', 'period-1')
"""
from __future__ import annotations

from importlib import metadata as _metadata

from gearstudy.core import moved as _moved
from gearstudy.core.lazy import attach as _attach

try:
    __version__ = _metadata.version("gearstudy")
except _metadata.PackageNotFoundError:  # a source tree on sys.path, not installed
    __version__ = "0+unknown"

_moved.install()

__getattr__, __dir__, _public = _attach(__name__, submodules=(
    "core", "gearbox", "dynamics", "reference", "analysis", "loads", "config", "plots", "report", "stages",
    "cli", "warm"), names={
    "core.errors": ["InputError"],
    "gearbox.params": ["GearPair"],
    "gearbox.train": ["Train"],
    "gearbox.train_file": ["load_train"],
    "gearbox.model": ["System"],
    "dynamics.solver": ["SolverOptions", "CaseResult", "simulate"],
    "analysis.bifurcation": ["sweep"],
    "analysis.continuation": ["continue_study"],
    "analysis.basins": ["basins", "regime_atlas"],
})
__all__ = [*_public, "__version__"]
