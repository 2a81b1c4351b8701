"""Layer 6 of gearstudy: the pipeline's stages (``gearstudy stage NAME``), thin over the layers below.

- :mod:`.pair`: the paper's pair study (grid, speed, bifurcation, figure cases, continuation, atlas,
  literature, tables, figures, claims, sanity, provenance, report);
- :mod:`.train`: the same stages for a gear-train study, one row per case and mesh;
- :mod:`.envelope`: the operating envelope, turbulent runs and tolerances;
- :mod:`.provenance`: code version, environment and timing of a run;
- :mod:`.common`: files, outputs, progress and the one path of a family of cases, shared by the above;
- :mod:`.run`: the registry ``gearstudy stage NAME`` dispatches through (:func:`run_stage`).
"""
from gearstudy.core.lazy import attach

__getattr__, __dir__, __all__ = attach(__name__, submodules=("common", "pair", "train", "envelope", "provenance", "run"), names={
    "run": ["run_stage"],
})
