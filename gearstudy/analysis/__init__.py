"""Layer 3 of gearstudy: what is computed from many cases of the solver.

- :mod:`.bifurcation`: sweeps up and down a parameter (:func:`sweep`);
- :mod:`.continuation`: pseudo-arclength continuation of periodic orbits (:func:`continue_study`);
- :mod:`.basins`: basins of attraction and the regime atlas (:func:`basins`, :func:`regime_atlas`);
- :mod:`.spectra`: spectra, harmonic content and contact fractions of a δ series;
- :mod:`.sanity`: the sanity panel of a pair or train (:func:`sanity_panel`, :func:`train_panel`);
- :mod:`.claims`: the paper's claims tested against the tables (:func:`evaluate`);
- :mod:`.rows`: one tidy row per case (and mesh), the tables of a train case.

Imports layers 0-2; never :mod:`gearstudy.loads`.
"""
from gearstudy.core.lazy import attach

__getattr__, __dir__, __all__ = attach(__name__, submodules=(
    "bifurcation", "continuation", "basins", "spectra", "sanity", "claims", "rows"), names={
    "bifurcation": ["sweep"],
    "continuation": ["continue_study", "continue_branch", "Branch", "Bifurcation"],
    "basins": ["Basins", "basins", "regime_atlas"],
    "spectra": ["amplitude_spectrum", "harmonic_ratio", "contact_fraction"],
    "sanity": ["sanity_panel", "train_panel"],
})
