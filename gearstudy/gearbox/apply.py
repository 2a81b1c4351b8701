"""Setting one named parameter of a pair or train: what sweeps, grids, atlases and continuation vary.

Imports :mod:`gearstudy.core` and :mod:`gearstudy.gearbox.train`.
"""
from __future__ import annotations

from gearstudy.core.errors import InputError
from gearstudy.gearbox.params import SYMBOLS
from gearstudy.gearbox.train import Train

# what a pair can be given: damping_scale (ct1, ct2 and cm together) and every parameter of GearPair
PAIR_PARAMS = ("damping_scale",) + SYMBOLS


def apply_param(system, name: str, value: float):
    """The pair (or train) with one parameter set: what sweeps, grids, atlases and continuation vary.

    A pair: any parameter of :class:`~gearstudy.gearbox.params.GearPair` (``PAIR_PARAMS``), or
    damping_scale, which scales ct1, ct2 and cm of the pair together; a train: speed_rpm, <mesh>.<key>, <body>.inertia or
    <body>.torque (:meth:`Train.with_value`).

    Parameters
    ----------
    system : GearPair or Train
    name : str
        The parameter.
    value : float
        Its value (damping_scale: the factor).

    Returns
    -------
    GearPair or Train
        A new, validated object.

    Raises
    ------
    InputError
        A pair parameter outside ``PAIR_PARAMS``, an unknown train key, or a value out of range.
    """
    if isinstance(system, Train):
        return system.with_value(name, value)
    if name == "damping_scale":
        return system.replace(ct1=system.ct1 * value, ct2=system.ct2 * value, cm=system.cm * value)
    if name not in PAIR_PARAMS:
        raise InputError(f"parameter {name!r} is not a parameter of the pair: allowed {', '.join(PAIR_PARAMS)}")
    return system.replace(**{name: value})
