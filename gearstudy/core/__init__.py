"""Layer 0 of gearstudy: what every other layer may use, importing nothing of gearstudy.

- :mod:`.errors`: :class:`InputError`, the one error for bad input (CLI exit status 2);
- :mod:`.vocabulary`: the words every module shares (status, regimes, motions);
- :mod:`.lazy`: :class:`cached_property` and :func:`attach` (the lazy face of a package);
- :mod:`.checks`: :func:`check_number` and :func:`range_text`, the one range check of every input;
- :mod:`.io`: :func:`atomic_write`, :func:`write_table`, :func:`write_text` (nothing half-written);
- :mod:`.moved`: the module paths of gearstudy ≤ 0.2, answered with a ``DeprecationWarning``.
"""
from gearstudy.core.lazy import attach

__getattr__, __dir__, __all__ = attach(__name__, submodules=("errors", "vocabulary", "lazy", "checks", "io", "moved"), names={
    "errors": ["InputError"],
    "vocabulary": ["STATUS", "REGIMES", "REGIME_LABELS", "UNCLASSIFIED", "periodic_motion"],
    "lazy": ["cached_property", "attach"],
    "checks": ["check_number", "range_text"],
    "io": ["atomic_write", "write_table", "write_text"],
})
