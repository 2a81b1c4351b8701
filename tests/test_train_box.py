"""Every physical train gets an answer (issue 35): the seeded train box of
:mod:`gearstudy.gearbox.train_box` (idlers, compliant shafts, planetary stages with 3–5 planets,
contact-only damping with loose gears and planets, stiffness waves, reversed loads).

Each train must come back ``ok``; a short periodic one is re-integrated by the independent reference
(`gearstudy.reference.train`) from its own first state (the DTE over one period to 1e-6 of each
mesh's range). The loose planets that chattered (more than 16 contact switches in a sample step
beside a slow damped rate) are answered. The whole box (120 trains) is ``benchmarks/train_box.py``
(``train_box_unanswered``), too long for the test command's budget.
"""
from __future__ import annotations

import numpy as np
import pytest

from gearstudy import simulate
from gearstudy.gearbox.train_box import sample_train_box
from gearstudy.reference import train as reference_train

SEED = 35
BOX = sample_train_box(40, SEED)


def _kinds(train) -> set:
    kinds = {"planetary" if train.stages else "parallel", train.mesh_damping}
    if any(b.startswith("i") for b in train.body_names):
        kinds.add("idler")
    return kinds


# trains of the box whose fundamental period is short enough for the reference (seconds, not minutes)
FAST = [2, 11]
# answered, simulated only (the reference over their T0 of 0.1–11 s takes minutes); the chaotic
# ones of the first 16 (6, 10, 12, 13: 2–65 s each) are left to benchmarks/train_box.py
SLOW = [0, 1, 3, 4, 5, 7, 8, 9, 14, 18]  # 18: "not converged" beside slow damped modes before the slow block
CHATTER = 15  # loose planets (contact-only damping): chattered (more than 16 contact switches in a sample step)


def _answered(i: int):
    res = simulate(BOX[i])
    assert res.status == "ok", f"train box {SEED}:{i}: {res.status}: {res.message}"
    return res


def test_the_box_holds_every_kind():
    kinds = [_kinds(t) for t in BOX]
    for want in ({"planetary", "contact"}, {"planetary", "always"}, {"idler", "contact"}, {"idler", "always"}):
        assert any(want <= k for k in kinds), want
    planets = [t.stages[0].n_planets for t in BOX if t.stages]
    assert min(planets) >= 3 and max(planets) <= 5 and len(set(planets)) > 1


@pytest.mark.parametrize("i", FAST)
def test_a_short_train_is_answered_and_is_the_reference(i):
    res = _answered(i)
    assert res.period
    dev = reference_train.crosscheck(BOX[i].as_dict(expanded=True), res, periods=1)
    assert np.max(dev) < 1e-6, f"train box {SEED}:{i}: {dev}"


@pytest.mark.parametrize("i", SLOW)
def test_the_box_is_answered(i):
    _answered(i)


def test_loose_planets_that_chattered_are_answered():
    """A loose planet beside a slow damped rate (λ = 0.21 1/s next to 8.5e3): the particular solution
    and the homogeneous part cancelled to five digits of δ̇, and the planet switched at every
    rounding (more than 16 contact switches in a sample step). The slow block carries it now."""
    _answered(CHATTER)


def test_the_box_is_seeded():
    again = sample_train_box(3, SEED)
    assert [t.as_dict() for t in again] == [t.as_dict() for t in BOX[:3]]
    assert sample_train_box(3, SEED + 1)[0].as_dict() != BOX[0].as_dict()
