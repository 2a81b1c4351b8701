"""Layer 6 of gearstudy: the pipeline's stages (``gearstudy stage NAME``), thin over the layers below.

- :mod:`.pair`: the paper's pair study (grid, speed, bifurcation, figure cases, continuation, atlas,
  literature, tables, figures, claims, sanity, provenance, report) and :func:`run_stage`;
- :mod:`.train`: the same stages for a gear-train study, one row per case and mesh;
- :mod:`.envelope`: the operating envelope, turbulent runs and tolerances;
- :mod:`.provenance`: code version, environment and timing of a run.
"""
from gearstudy.core.lazy import attach

__getattr__, __dir__, __all__ = attach(__name__, submodules=("pair", "train", "envelope", "provenance"), names={
    "pair": ["run_stage"],
})
