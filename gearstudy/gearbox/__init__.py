"""Layer 1 of gearstudy: the physical model of a gear pair or train, in SI units.

- :mod:`.params`: :class:`GearPair`, the paper's pair of eq. (6), each value with its source;
- :mod:`.geometry`: ISO 6336-1 mesh parameters from the gear geometry (:func:`mesh_parameters`);
- :mod:`.train`: :class:`Train` of bodies, shafts and backlash meshes;
- :mod:`.train_file`: a train file (YAML) or ``--set`` overrides as a validated train (:func:`load_train`);
- :mod:`.planetary`: planetary stages as ordinary meshes of a train (:class:`PlanetaryStage`);
- :mod:`.train_box`: a seeded box of physical trains, the trains' robustness fuzz (:func:`sample_train_box`);
- :mod:`.model`: a pair or train as a piecewise-linear :class:`System` (natural frequencies, static load);
- :mod:`.reduction`: the reduced model of one stage (:func:`stage_model`);
- :mod:`.nondim`: the dimensionless pair of the literature (:func:`dimensionless`, :func:`from_dimensionless`);
- :mod:`.apply`: one named parameter of a pair or train set (:func:`apply_param`).

Imports only :mod:`gearstudy.core`; nothing here is numba-compiled at import.
"""
from gearstudy.core.lazy import attach

__getattr__, __dir__, __all__ = attach(__name__, submodules=(
    "params", "geometry", "train", "train_file", "planetary", "train_box", "model", "reduction", "nondim", "apply"), names={
    "params": ["GearPair"],
    "geometry": ["MeshGeometry", "mesh_parameters"],
    "train": ["Body", "Shaft", "Mesh", "Train", "as_train"],
    "train_file": ["load_train", "train_from_mapping"],
    "planetary": ["PlanetaryStage"],
    "train_box": ["sample_train_box"],
    "model": ["System", "as_system", "natural_frequencies_hz", "static_equilibrium"],
    "reduction": ["stage_model"],
    "nondim": ["dimensionless", "from_dimensionless"],
    "apply": ["apply_param"],
})
