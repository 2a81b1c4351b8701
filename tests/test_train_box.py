"""Every physical train gets an answer (issue 35): the seeded train box of
:mod:`gearstudy.gearbox.train_box` (idlers, compliant shafts, planetary stages with 3–5 planets,
contact-only damping with loose gears and planets, stiffness waves, reversed loads).

Each train must come back ``ok``; a short periodic one is re-integrated by the independent reference
(`gearstudy.reference.train`) from its own first state (the DTE over one period to 1e-6 of each
mesh's range). The loose planets that chattered (more than 16 contact switches in a sample step
beside a slow damped rate) are answered, and identical planets switching together do not chatter. The whole box (120 trains) is ``benchmarks/train_box.py``
(``train_box_unanswered``), too long for the test command's budget; with ``GEARSTUDY_TRAIN_BOX=1``
the suite runs it too, a test per train (about 1.5 h on 2 cores:
``GEARSTUDY_TRAIN_BOX=1 python -m pytest tests/test_train_box.py -m slow --dist load``).
"""
from __future__ import annotations

import functools
import os

import numpy as np
import pytest

from gearstudy import simulate
from gearstudy.dynamics import kernel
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


# box train 60 (4 identical planets beside two parallel meshes, mesh damping always) at the start of
# the T0 in which its sun meshes reached the back flank together and chattered (at global step 2 N)
PLANETS_TOGETHER = [2.4316590098101827, 0.5722411195031326, 0.19239617658158395, 0.06912647300592868,
                    -1.0808910343344116, -1.0808910343344087, -1.0808910343344063, -1.0808910343344116,
                    1.9744341097798015, -0.027553059205571388, 0.00017129412411067546, 0.018317763046501696,
                    0.5089390124150596, 0.5089390124127172, 0.508939012413288, 0.5089390124140225]


def test_identical_planets_switching_together_do_not_chatter():
    """Four sun meshes reach the back flank within picoseconds of each other. With δ recomputed from
    the state after each switch (its rounding, 1e-16 m beside angles of 1 rad, is above the tolerance
    of being on a surface), each planet's switch put the one before back: more than 16 switches in a
    sample step. δ now carries over from the piece that located the switch."""
    train = sample_train_box(61, SEED)[60]
    tab = kernel.build_tables(train, kernel.samples_per_T0_for(train, 32))
    x, n0 = np.array(PLANETS_TOGETHER), 2 * tab.N
    flow = kernel.propagate(tab, x, n0, tab.code_at(x, n0), 1)
    assert flow.status == kernel.OK
    assert np.all(np.isfinite(x))


WHOLE_BOX = 120


@functools.cache
def _whole_box():
    return sample_train_box(WHOLE_BOX, SEED)


@pytest.mark.skipif(os.environ.get("GEARSTUDY_TRAIN_BOX") != "1",
                    reason="the whole box takes about 1.5 h on 2 cores: GEARSTUDY_TRAIN_BOX=1 runs it")
@pytest.mark.parametrize("i", range(WHOLE_BOX))
def test_every_train_of_the_whole_box_is_answered(i):
    res = simulate(_whole_box()[i])
    assert res.status == "ok", f"train box {SEED}:{i}: {res.status}: {res.message}"


LONG_T0 = 72  # T0 = 2.63 s: 30 s of transient are 11 periods; the shooting stages at 1 and 4 of them see no recurrence


def test_a_long_fundamental_period_is_shot_at_the_end_of_its_budget():
    """A stable period-5 orbit (λ1 = −1.06 1/s) of a train with two loose idlers: shooting at 1 and 4 T0
    could not see it, the next stage (16 T0) lay beyond the 30-s budget, and the train came back "not
    converged". A last shot with the budget's 11 periods finds it."""
    res = simulate(_whole_box()[LONG_T0])
    assert res.status == "ok", res.message
    assert (res.period, res.method) == (5, "shooting")
    assert res.lle_per_s < 0.0


def test_the_box_is_seeded():
    again = sample_train_box(3, SEED)
    assert [t.as_dict() for t in again] == [t.as_dict() for t in BOX[:3]]
    assert sample_train_box(3, SEED + 1)[0].as_dict() != BOX[0].as_dict()
