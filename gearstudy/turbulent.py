"""A turbulent run of a gear pair or train: the applied torques vary in time, the mesh frequencies
are held.

The torque series is given at knots a whole number of fundamental periods T0 apart (the pair: mesh
periods) and is linear in time
between them: within a piece T(t) = T_a + (t − t_a)·Ṫ. The torques enter the constant forcing
of every linear system affinely, g(T) = g(T0) + G (T − T0), and not its matrix A, so a linear
ramp has an exact particular solution of the same affine form,

    x_p(t) = p0 + p1 (t − t_a) + (the harmonic part, unchanged),
    A p1 + G Ṫ = 0,   A p0 + g(T_a) = p1,

i.e. p1 = S Ṫ and p0 = x_c(T_a) + W Ṫ with S = −A⁻¹G (the rest state's sensitivity to the
torques) and W = A⁻¹S (the lag of the response behind the quasi-static rest state, per unit Ṫ),
per contact region from the region's own A (the kernel's tables). The propagator stays exact:
x(t) = x_p(t) + exp(A (t − t_a)) (x(t_a) − x_p(t_a)) within a region, crossings located on the
same modal form (:func:`gearstudy.kernel.torque_ramp`, :func:`~gearstudy.kernel.ramp_run`: one
compiled call for the whole record, the ramp restarted at every fundamental period's start).

Statistics over the run, per mesh: the fraction of the sample instants in each contact state
(back, free, drive), the contact onsets on each flank (the kernel's counts), the exact extremes of
δ, and the longest double-sided episode: the longest run of consecutive fundamental periods in each of which this mesh
has a back-flank contact (a sample in back contact or an entry into it), in seconds; per piece
between knots the number of such periods and the extremes of δ (the time series of the report's
figure).

Only systems with a rest state in every region are supported (the pair with shaft springs to
ground, or damped free shafts): a free flight without restoring force would drift
quadratically under a ramp (kernel.torque_ramp raises). The ramp tables hold every contact region
(3^M of them), so a train of at most :data:`MAX_RAMP_MESHES` meshes, and its fundamental period
must be short enough for shooting (the knots are whole periods).
"""
from __future__ import annotations

import math
import time

import numpy as np

from . import kernel, model
from .errors import InputError
from .params import GearPair

from .envelope_config import MAX_RAMP_MESHES


def applied_torques(system) -> tuple[tuple[str, float], ...]:
    """The torques a ramp varies, as (name, N·m now): the pair's (T1, T2) (T2 against the gear's
    rotation), a train's ``<body>.torque`` in the order of its file. Knots give one column each."""
    if isinstance(system, GearPair):
        return (("T1", system.T1), ("T2", system.T2))
    return tuple((f"{body}.torque", float(value)) for body, value in model.as_system(system).train.torques)


def with_torques(system, values):
    """The system with its :func:`applied_torques` set to ``values`` (same order)."""
    values = [float(v) for v in values]
    if isinstance(system, GearPair):
        return system.replace(T1=values[0], T2=values[1])
    import dataclasses

    train = model.as_system(system).train
    return dataclasses.replace(train, torques=tuple((b, v) for (b, _), v in zip(train.torques, values)))


def torque_inputs(system) -> np.ndarray:
    """G (nx, q): ∂g/∂T of the integrated state for each of :func:`applied_torques` (a torque on a
    body accelerates it by T/I; the pair's T2 acts against the gear's rotation)."""
    s = model.as_system(system)
    t = s.train
    n = len(t.bodies)
    sign = (1.0, -1.0) if isinstance(system, GearPair) else (1.0,) * len(t.torques)
    full = np.zeros((2 * n, len(t.torques)))
    for c, (body, _value) in enumerate(t.torques):
        i = t.index[body]
        full[n + i, c] = sign[c] / t.inertia[i]
    return s.T @ full


def _check(system, knots, knot_periods):
    meshes = len(model.as_system(system).train.meshes)
    if meshes > MAX_RAMP_MESHES:
        raise InputError(f"a torque ramp on {meshes} meshes: allowed at most {MAX_RAMP_MESHES} (all 3^M contact "
                         "regions are tabulated)")
    q = len(applied_torques(system))
    K = np.asarray(knots, dtype=float)
    if K.ndim != 2 or K.shape[1] != q or K.shape[0] < 2:
        raise InputError(f"torque knots: an array (knots >= 2, {q}) of "
                         f"{', '.join(n for n, _ in applied_torques(system))}")
    if not np.all(np.isfinite(K)):
        raise InputError("torque knots: allowed finite values")
    if isinstance(knot_periods, bool) or not isinstance(knot_periods, (int, np.integer)) or knot_periods < 1:
        raise InputError(f"knot_periods = {knot_periods!r}: allowed a whole number >= 1")
    return K, int(knot_periods)


def _ramp_tables(system, samples_per_period):
    # per fastest-mesh period as everywhere (the solver option), per fundamental period in the tables
    tab = kernel.build_tables(system, kernel.samples_per_period_for(model.as_system(system), samples_per_period))
    ramp = kernel.torque_ramp(tab, torque_inputs(system), [v for _, v in applied_torques(system)])
    return tab, ramp


def run(system, knots, knot_periods: int, x0, *, samples_per_period: int = 32) -> dict:
    """Run a pair or train with its applied torques given at knots ``knot_periods`` fundamental
    periods apart and linear between them (exact; module docstring), from state ``x0`` at t = 0,
    over (len(knots) − 1)·knot_periods periods. ``knots`` (K, q): one column per
    :func:`applied_torques`. ``samples_per_period``: samples per period of the fastest mesh, as the
    solver option (the contact-state fractions are over these instants)."""
    knots, kp = _check(system, knots, knot_periods)
    start = time.perf_counter()
    s = model.as_system(system)
    tab, ramp = _ramp_tables(system, samples_per_period)
    x = np.array(x0, dtype=float).copy()
    res = kernel.ramp_run(tab, ramp, x, tab.code_at(x, 0), knots, kp)
    status = "ok" if res.status == kernel.OK else kernel.STATUS_MESSAGES.get(res.status, f"status {res.status}")
    done = res.periods
    T = s.train.fundamental_period_s
    meshes = []
    for m, mesh in enumerate(s.train.meshes):
        c = res.counts[m]
        frac = c / c.sum() if c.sum() else np.full(3, math.nan)
        meshes.append({"name": mesh.name, "fraction": frac.tolist(), "impacts_drive": float(res.onsets_drive[m]),
                       "impacts_back": float(res.onsets_back[m]), "dte_min_m": float(res.dte_min_m[m]),
                       "dte_max_m": float(res.dte_max_m[m]),
                       "longest_double_sided_s": float(res.longest_back_run[m] * T),
                       "double_sided_fraction": float(res.back_periods[m] / max(done, 1))})
    return {"status": status, "meshes": meshes, "duration_s": done * T, "periods": done,
            "planned_periods": (knots.shape[0] - 1) * kp, "final_state": x,
            "knot_back_fraction": res.knot_back_periods / kp, "knot_dte_min_m": res.knot_dte_min_m,
            "knot_dte_max_m": res.knot_dte_max_m, "samples_per_period": tab.N,
            "wall_s": time.perf_counter() - start}


def window(system, knots, knot_periods: int, x0, *, samples_per_period: int = 32) -> dict:
    """The same input through the kernel's generic window (one record_window call per piece between
    knots, the ramp set per piece): {"t_s", "x", "dte_m", "dte_min_m", "dte_max_m", "onsets_drive",
    "onsets_back"} per mesh. For checks (it keeps every sample)."""
    knots, kp = _check(system, knots, knot_periods)
    s = model.as_system(system)
    tab, ramp = _ramp_tables(system, samples_per_period)
    T = s.train.fundamental_period_s
    x = np.array(x0, dtype=float).copy()
    code = tab.code_at(x, 0)
    xs, lo, hi = [], np.full(tab.M, np.inf), np.full(tab.M, -np.inf)
    on_d, on_b = np.zeros(tab.M, dtype=np.int64), np.zeros(tab.M, dtype=np.int64)
    for j in range(knots.shape[0] - 1):
        kernel.set_torque_ramp(tab, ramp, knots[j], (knots[j + 1] - knots[j]) / (kp * T))
        win = kernel.record_window(tab, x, j * kp * tab.N, code, kp)
        if win.status:
            raise RuntimeError(kernel.STATUS_MESSAGES[win.status])
        code = win.region
        xs.append(win.samples)
        lo, hi = np.minimum(lo, win.dte_min_m), np.maximum(hi, win.dte_max_m)
        on_d += win.onsets_drive
        on_b += win.onsets_back
    X = np.vstack(xs)
    n = np.arange(len(X))
    err = tab.sample_errors()[n % tab.N, :, 0]
    return {"t_s": n * tab.h, "x": X, "dte_m": X @ tab.cd.T - err, "dte_min_m": lo, "dte_max_m": hi,
            "onsets_drive": on_d, "onsets_back": on_b, "final_state": x}
