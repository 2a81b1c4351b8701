"""The reduced model of one stage of a gear train, for what needs a short fundamental period.

A train whose tooth numbers hunt (the NREL 5-MW: T0 = 188 s at rated speed) has no periodic orbit
that shooting can reach, so it cannot be continued; one stage alone can.  The reduced model of a
stage (a planetary stage, or a parallel mesh) keeps

* the stage: its meshes, and the bodies they join (for a planetary stage also its planets);
* every shaft between those bodies, to ground, and from them to another body (the *far* body);

and lumps every other part of the train rigidly: the bodies reached from a far body without passing
through the stage become that far body, those reached from a stage body through another mesh or stage
join the stage body.  Lumped at the speed n_f of the body they join, a body i adds J_i (n_i/n_f)² of
inertia, T_i n_i/n_f of torque and its shafts to ground k (n_i/n_f)², c (n_i/n_f)² (the kinetic and
potential energy and the power of the rigid motion, n the nominal speeds); shafts inside a lumped part
are rigid.  The rest of the train then has no mesh of its own: it forces nothing, and T0 is the
stage's.  Its modes that involve the stage keep their frequencies where the lumped parts are stiff
against the stage (tests/test_reduction.py measures how close for the 5-MW).
"""
from __future__ import annotations

from fractions import Fraction
from typing import NamedTuple

from gearstudy.core.errors import InputError
from gearstudy.gearbox.train import GROUND, Train
from gearstudy.gearbox.train_file import train_from_mapping


class Reduced(NamedTuple):
    """The reduced model of one stage (:func:`stage_model`).

    Attributes
    ----------
    train : Train
        The reduced model.
    factor : float
        Its speed body's rpm per rpm of the train's speed body (a speed of the reduced model is the
        train's times ``factor``).
    parts : dict
        Body of the reduced model -> the sorted names of the train's bodies lumped into it (itself
        included).
    """
    train: Train        # the reduced model
    factor: float       # its speed body's rpm per rpm of the train's speed body
    parts: dict         # body of the reduced model -> the train's bodies lumped into it (itself included)


def stage_model(train: Train, name: str) -> Reduced:
    """The reduced model of the stage ``name`` (see the module docstring).

    The stage's meshes and bodies (for a planetary stage also its planets), every shaft between
    them, to ground and to a far body are kept; every other part of the train is lumped rigidly into
    the body it hangs from, at that body's speed: J (n_i/n_f)², T n_i/n_f, shafts to ground k, c
    (n_i/n_f)².

    Parameters
    ----------
    train : Train
    name : str
        A planetary stage or a parallel mesh of ``train``.

    Returns
    -------
    Reduced
        (train, factor, parts).

    Raises
    ------
    InputError
        ``name`` is neither a planetary stage nor a parallel mesh, or a part of the train hangs from
        more than one place of the stage (or none): ``reduce_to = ...`` named, as the config writes it.
    """
    spec = train.as_dict()
    stages = {st["name"]: st for st in spec.get("planetary", [])}
    meshes = {m["name"]: m for m in spec["meshes"]}
    if name in stages:
        st = stages[name]
        core = {st[k]["body"] for k in ("sun", "ring", "carrier")} - {GROUND}
    elif name in meshes:
        core = {meshes[name]["driver"], meshes[name]["driven"]}
    else:
        allowed = ", ".join(list(stages) + list(meshes))
        raise InputError(f"reduce_to = {name!r} is not a planetary stage or a parallel mesh: allowed {allowed}")
    n = {b.name: Fraction(r) for b, r in zip(train.bodies, train.speed_ratios)}
    inertia = dict(zip([b.name for b in train.bodies], train.inertia.tolist()))  # carriers with their planets' mass
    torque = dict(zip([b.name for b in train.bodies], train.torque.tolist()))
    kept_planets = {p for st in train.stages if st.name == name for p in st.planet_names}
    # rigid links outside the stage: the other meshes, and the other stages (their planets ride along)
    links = [(m["driver"], m["driven"]) for m in spec["meshes"] if m["name"] != name]
    for st in train.stages:
        if st.name != name:
            members = [b for b in (st.sun, st.ring, st.carrier) if b != GROUND]
            links += [(members[0], b) for b in members[1:] + list(st.planet_names)]
    # shafts as plain k and c: their own inertia is already in train.inertia, at both ends
    shafts = [{"between": [s.a, s.b], "k": s.k, "c": s.c} for s in train.shafts]
    between = [s for s in shafts if GROUND not in s["between"]]
    # the parts outside the stage: connected by links and by shafts that do not touch it
    outside = set(n) - core - kept_planets
    adjacent = {b: set() for b in outside}
    for u, v in links + [tuple(s["between"]) for s in between]:
        if u in outside and v in outside:
            adjacent[u].add(v)
            adjacent[v].add(u)
    owner, kept_shafts = {b: b for b in core}, [s for s in shafts if set(s["between"]) <= core | {GROUND}]
    seen = set()
    for start in sorted(outside):
        if start in seen:
            continue
        part, stack = {start}, [start]
        while stack:
            for y in adjacent[stack.pop()] - part:
                part.add(y)
                stack.append(y)
        seen |= part
        # how the part hangs from the stage: by a shaft (kept, its far end the root) or by a link (rigid)
        hangs = [(s["between"][1] if s["between"][0] in core else s["between"][0], s) for s in between
                 if len(set(s["between"]) & core) == 1 and set(s["between"]) & part]
        hangs += [(c, None) for u, v in links for c, x in ((u, v), (v, u)) if c in core and x in part]
        if len(hangs) != 1:
            raise InputError(f"reduce_to = {name!r}: the part of the train with {', '.join(sorted(part))} hangs from "
                             f"{len(hangs)} places of the stage: a reduced model needs exactly one")
        root, shaft = hangs[0]
        if shaft is not None:
            kept_shafts.append(shaft)
        for b in part:
            owner[b] = root
    bodies, torques, ground = {}, {}, {}
    for b, root in owner.items():
        r = n[b] / n[root]
        # with its shafts' share; a kept stage adds its planets' mass to its carrier itself
        j = inertia[b] - sum(st.carrier_inertia_added for st in train.stages if st.name == name and st.carrier == b)
        bodies[root] = bodies.get(root, 0.0) + j * float(r * r)
        torques[root] = torques.get(root, 0.0) + torque[b] * float(r)
        if b in core:
            continue  # its own shafts to ground are kept as they are
        for s in shafts:
            if s["between"] == [b, GROUND]:
                k, c = ground.get(root, (0.0, 0.0))
                ground[root] = (k + s["k"] * float(r * r), c + s["c"] * float(r * r))
    speed_body = owner[spec["speed"]["body"]]
    factor = float(n[speed_body] / n[spec["speed"]["body"]])
    reduced = {
        "bodies": {b: {"inertia": j} for b, j in bodies.items()},
        "shafts": kept_shafts + [{"between": [b, GROUND], "k": k, "c": c} for b, (k, c) in ground.items()],
        "meshes": [meshes[name]] if name in meshes else [],
        "torques": {b: t for b, t in torques.items() if t != 0.0},
        "speed": {"body": speed_body, "rpm": spec["speed"]["rpm"] * factor},
        "mesh_damping": spec.get("mesh_damping", "always"),
    }
    if name in stages:
        reduced["planetary"] = [stages[name]]
    parts = {}
    for b, root in owner.items():
        parts.setdefault(root, []).append(b)
    return Reduced(train_from_mapping(reduced, source=f"the reduced model of {name!r}"), factor,
                   {root: sorted(members) for root, members in parts.items()})
