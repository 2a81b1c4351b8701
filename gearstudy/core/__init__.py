"""Layer 0 of gearstudy: what every other layer may use, importing nothing of gearstudy.

- :mod:`.errors`: :class:`InputError`, the one error for bad input (CLI exit status 2);
- :mod:`.vocabulary`: the words every module shares (status, regimes, motions);
- :mod:`.lazy`: :class:`cached_property` and :func:`attach` (the lazy face of a package);
- :mod:`.moved`: the module paths of gearstudy ≤ 0.2, answered with a ``DeprecationWarning``.
"""
from gearstudy.core.lazy import attach

__getattr__, __dir__, __all__ = attach(__name__, submodules=("errors", "vocabulary", "lazy", "moved"), names={
    "errors": ["InputError"],
    "vocabulary": ["STATUS", "REGIMES", "REGIME_LABELS", "UNCLASSIFIED", "periodic_motion"],
    "lazy": ["cached_property", "attach"],
})
