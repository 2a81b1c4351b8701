"""Trains of any number of meshes (issue 34): the contact code of 40 or more meshes does not fit an
int64 (3^40 > 2^63); the kernel keys its systems by a hash of the contact states and checks every
match against the stored states, and the Python side keeps exact contact codes.

Chains of N meshes (N + 1 bodies, the input on a damper, the output on a spring to ground, every mesh
loaded by the input torque) with a few meshes whose transmission error opens them: checked against
the independent reference integrator (``gearstudy.reference.train``).
"""
from __future__ import annotations

import collections

import pytest

from gearstudy import simulate
from gearstudy.dynamics import kernel
from gearstudy.gearbox.train_file import train_from_mapping
from gearstudy.reference import train as reference_train


def chain(meshes: int, rattling=(), er_rattling: float = 2.5e-5) -> dict:
    """A chain train file: equal gears, one mesh frequency (1500 Hz, above the chain's passband: a
    rattling mesh stays local), each mesh 15 µm into contact, TE 1 µm except on the ``rattling``
    meshes, whose TE opens them."""
    bodies = {f"b{i}": {"inertia": 0.05 + 0.01 * (i % 3)} for i in range(meshes + 1)}
    shafts = [{"between": [f"b{i}", "ground"], "k": 0.0, "c": 5.0} for i in range(meshes)]
    shafts.append({"between": [f"b{meshes}", "ground"], "k": 1.0e6, "c": 50.0})
    mesh = [{"name": f"m{i}", "driver": f"b{i}", "driven": f"b{i + 1}", "z_driver": 30, "z_driven": 30,
             "rb_driver": 0.05, "rb_driven": 0.05, "km": 2.0e8, "cm": 400.0, "backlash_m": 1.0e-5, "em": 0.0,
             "er": er_rattling if i in rattling else 1.0e-6, "phi": 0.3 * i} for i in range(meshes)]
    return {"bodies": bodies, "shafts": shafts, "meshes": mesh, "torques": {"b0": 150.0},
            "speed": {"body": "b0", "rpm": 3000.0}}


def _run_and_check(meshes, rattling, periods=3):
    train = train_from_mapping(chain(meshes, rattling), source=f"chain of {meshes}")
    res = simulate(train)
    assert res.status == "ok", res.message
    regimes = collections.Counter(m.regime for m in res.meshes)
    assert regimes["single-sided"] + regimes["double-sided"] == len(rattling), regimes  # they open and close
    err = reference_train.crosscheck(train.as_dict(expanded=True), res, periods=periods)
    assert max(err) < 1e-6, max(err)
    return res


@pytest.mark.parametrize("meshes", [40, 45])
def test_trains_beyond_39_meshes_run_and_agree_with_the_reference(meshes):
    _run_and_check(meshes, rattling=(meshes // 2, meshes - 1))


def test_a_200_mesh_chain_end_to_end_against_the_reference():
    """A 402-state train (slow: its monodromy is 402 × 402 per step): every mesh classified, the
    rattling ones impacting, δ within 1e-6 of its range of the reference."""
    res = _run_and_check(200, rattling=(100, 199))
    assert len(res.meshes) == 200 and len(res.lyapunov_spectrum_per_s) == 2 * 201  # every body: angle, rate


def test_a_hash_collision_costs_a_probe_not_a_wrong_system(monkeypatch):
    """With every key weight 0 every system of a train shares one hash key: each lookup must find
    its own system by the stored contact states, and the result is the same bit for bit."""
    from gearstudy.gearbox.train_file import load_train

    train = load_train("config/trains/two_stage.yaml")
    plain = simulate(train)
    monkeypatch.setattr(kernel, "key_weights", lambda M: kernel.np.zeros(M, dtype=kernel.np.int64))
    monkeypatch.setattr(kernel, "stage_multiplier", lambda M: 0)
    kernel._case_arrays.cache_clear()
    colliding = simulate(train_from_mapping(train.as_dict(), source=train.source))
    kernel._case_arrays.cache_clear()
    assert [m.regime for m in colliding.meshes] == [m.regime for m in plain.meshes]
    assert [m.dte_max_m for m in colliding.meshes] == [m.dte_max_m for m in plain.meshes]
    assert colliding.lle_per_s == plain.lle_per_s


def test_more_systems_than_the_tables_hold_is_a_reported_failure(monkeypatch):
    """A response that visits too many contact-state combinations fails with a message that says so
    (instead of exhausting the memory)."""
    monkeypatch.setattr(kernel, "MAX_TABLE_BYTES", 1)
    res = simulate(train_from_mapping(chain(6, rattling=range(6)), source="chain of 6"))
    assert res.status == "failed" and "combinations of contact states" in res.message
