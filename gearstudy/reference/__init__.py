"""Layer 2 of gearstudy: the independent reference integrators that verify the solver.

- :mod:`.pair`: eq. (6) and its extensions, re-derived from the paper and integrated by event-located
  DOP853 (:func:`reference_run`, :func:`reference_floquet`, :func:`reference_lle`, :func:`crosscheck`);
- :mod:`.train`: any train, from the plain mapping of its file (:class:`TrainModel`, :func:`run`).

They import only :mod:`gearstudy.core` (numpy and scipy otherwise), so the cross-check stays
independent of the model and solver it checks.
"""
from gearstudy.core.lazy import attach

__getattr__, __dir__, __all__ = attach(__name__, submodules=("pair", "train"), names={
    "pair": ["reference_run", "reference_floquet", "reference_lle", "reference_orbit", "reference_flow",
             "reference_torque_run", "reference_sdof", "natural_frequencies_hz", "crosscheck"],
    "train": ["TrainModel"],
})
