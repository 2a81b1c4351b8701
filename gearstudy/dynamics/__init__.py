"""Layer 2 of gearstudy: the exact piecewise solver of one case.

- :mod:`.kernel`: the numba kernel (exact propagation, crossings, monodromy, tangent QR);
- :mod:`.solver`: :func:`simulate` (transient, shooting, regime, exponents) with
  :class:`SolverOptions` and :class:`CaseResult`;
- :mod:`.lyapunov`: Lyapunov spectra (Benettin's QR method), Floquet exponents, nolds' estimate.

Imports :mod:`gearstudy.core` and :mod:`gearstudy.gearbox`.
"""
from gearstudy.core.lazy import attach

__getattr__, __dir__, __all__ = attach(__name__, submodules=("kernel", "solver", "lyapunov"), names={
    "solver": ["SolverOptions", "CaseResult", "MeshResult", "simulate", "approach_history"],
    "lyapunov": ["lyapunov_spectrum", "floquet_exponents", "nolds_lle"],
})
