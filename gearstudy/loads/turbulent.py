"""A turbulent run of a gear pair or train: the applied torques vary in time, the mesh frequencies
are held.

The torque series is given at knots and is linear in time between them: within a piece
T(t) = T_a + (t − t_a)·Ṫ.  Knots are a whole number of fundamental periods T0 apart when T0 is
no longer than the requested spacing (the pair: mesh periods), else a whole number of steps (a
train whose T0 is long, the NREL 5-MW's: 188 s) (:func:`knot_spacing`).  The torques enter the
constant forcing of every linear system affinely, g(T) = g(T0) + G (T − T0), and not its matrix
A, so a linear ramp has an exact particular solution, a polynomial in time per contact region:

    x_p(t) = p0 + p1 (t − t_a) + p2 (t − t_a)² + (the harmonic part, unchanged),

affine (p2 = 0) where A is invertible, with S = −A⁻¹G (the rest state's sensitivity to the
torques) and W = A⁻¹S (the lag of the response behind the quasi-static rest state, per unit Ṫ);
quadratic along a free flight's zero mode (a body or planet without restoring force, which the
ramp accelerates), from A's modal form (:mod:`gearstudy.dynamics.kernel`'s notes on torque ramps).  The
propagator stays exact: x(t) = x_p(t) + exp(A (t − t_a)) (x(t_a) − x_p(t_a)) within a region,
crossings located on the same modal form (:func:`gearstudy.dynamics.kernel.torque_ramp`,
:func:`~gearstudy.dynamics.kernel.ramp_run`: compiled, the ramp restarted at every block: a fundamental
period, or the piece between knots).  The regions are built as the run meets them, so a train of
any number of meshes runs (the 5-MW's 13 meshes visit a few hundred of their 3^13 regions).

Statistics over the run, per mesh: the fraction of the sample instants in each contact state
(back, free, drive), the contact onsets on each flank (the kernel's counts), the exact extremes of
δ, and the longest double-sided episode: the longest run of consecutive periods of the mesh (its
own mesh period T0/P_j; the pair's: T0) in each of which it has a back-flank contact (a step ending
in back contact or an entry into it), in seconds; per piece between knots the fraction of such
periods and the extremes of δ (the time series of the report's figure).

A smooth stiffness wave (km_harmonics) is refused: its steps are Magnus exponentials, whose
forcing is not the torques' G.  An undamped free flight (a loose gear or planet) met during the run
is propagated like any region: its slow block carries the ramp's forcing g(τ) = g + G (T + Ṫ τ)
exactly in its series.
"""
from __future__ import annotations

import math
import time

import numpy as np

from gearstudy.core.errors import InputError
from gearstudy.dynamics import kernel
from gearstudy.dynamics.solver import SolverOptions
from gearstudy.gearbox import model
from gearstudy.gearbox.params import GearPair


def applied_torques(system) -> tuple[tuple[str, float], ...]:
    """The torques a ramp varies, as (name, N·m now): the pair's (T1, T2) (T2 against the gear's
    rotation), a train's ``<body>.torque`` in the order of its file. Knots give one column each.

    Parameters
    ----------
    system : GearPair, Train or System
        The pair or train.

    Returns
    -------
    tuple
        ((name, torque N·m), ...).
    """
    if isinstance(system, GearPair):
        return (("T1", system.T1), ("T2", system.T2))
    return tuple((f"{body}.torque", float(value)) for body, value in model.as_system(system).train.torques)


def with_torques(system, values):
    """The system with its :func:`applied_torques` set to ``values`` (same order).

    Parameters
    ----------
    system : GearPair, Train or System
        The pair or train.
    values : iterable of float
        Torques (N·m), in the order of :func:`applied_torques`.

    Returns
    -------
    GearPair or Train
        A copy with those torques (a System gives its Train).
    """
    values = [float(v) for v in values]
    if isinstance(system, GearPair):
        return system.replace(T1=values[0], T2=values[1])
    import dataclasses

    train = model.as_system(system).train
    return dataclasses.replace(train, torques=tuple((b, v) for (b, _), v in zip(train.torques, values)))


def torque_inputs(system) -> np.ndarray:
    """G (nx, q): ∂g/∂T of the integrated state for each of :func:`applied_torques` (a torque on a
    body accelerates it by T/I; the pair's T2 acts against the gear's rotation).

    Parameters
    ----------
    system : GearPair, Train or System
        The pair or train.

    Returns
    -------
    numpy.ndarray
        (nx, q) per N·m.
    """
    s = model.as_system(system)
    t = s.train
    n = len(t.bodies)
    sign = (1.0, -1.0) if isinstance(system, GearPair) else (1.0,) * len(t.torques)
    full = np.zeros((2 * n, len(t.torques)))
    for c, (body, _value) in enumerate(t.torques):
        i = t.index[body]
        full[n + i, c] = sign[c] / t.inertia[i]
    return s.T @ full


def _check(system, knots):
    q = len(applied_torques(system))
    K = np.asarray(knots, dtype=float)
    if K.ndim != 2 or K.shape[1] != q or K.shape[0] < 2:
        raise InputError(f"torque knots: an array (knots >= 2, {q}) of "
                         f"{', '.join(n for n, _ in applied_torques(system))}")
    if not np.all(np.isfinite(K)):
        raise InputError("torque knots: allowed finite values")
    return K


def _whole(name, value):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise InputError(f"{name} = {value!r}: allowed a whole number >= 1")
    return int(value)


def _steps(tab, knot_periods, knot_steps) -> tuple[int, float]:
    """(steps, seconds) between knots, given in fundamental periods or in steps (exactly one)."""
    if (knot_periods is None) == (knot_steps is None):
        raise InputError("torque knots: give knot_periods or knot_steps (exactly one)")
    if knot_steps is None:
        kp = _whole("knot_periods", knot_periods)
        return kp * tab.N, kp * (tab.N * tab.h)   # as the compiled loop's period, N·h
    ks = _whole("knot_steps", knot_steps)
    return ks, ks * tab.h


def knot_spacing(system, dt_s: float, samples_per_period: int = SolverOptions.samples_per_period) -> dict:
    """The knot spacing for a requested ``dt_s``: {"knot_periods": k} (a whole number of fundamental
    periods, at least one) when T0 ≤ dt_s, else {"knot_steps": k} (a whole number of steps, T0 too
    long: the 5-MW's); and "dt_s", the spacing it gives.  Pass the first key on to :func:`run`.

    Parameters
    ----------
    system : GearPair, Train or System
        The pair or train.
    dt_s : float
        The requested knot spacing (s): the wind series' sample step.
    samples_per_period : int
        Samples per period of the fastest mesh, as the solver option (raised where a fast mode
        needs more: :func:`~gearstudy.dynamics.kernel.samples_per_T0_for`).

    Returns
    -------
    dict
        ``{"knot_periods": k, "dt_s": k·T0}`` or ``{"knot_steps": k, "dt_s": k·h}`` (s).
    """
    s = model.as_system(system)
    T0 = s.train.fundamental_period_s
    if T0 <= dt_s:
        kp = max(1, int(round(float(dt_s) / T0)))
        return {"knot_periods": kp, "dt_s": kp * T0}
    h = T0 / kernel.samples_per_T0_for(s, samples_per_period)
    ks = max(1, int(round(float(dt_s) / h)))
    return {"knot_steps": ks, "dt_s": ks * h}


def _ramp_tables(system, samples_per_period):
    # per fastest-mesh period as everywhere (the solver option), per fundamental period in the tables
    tab = kernel.build_tables(system, kernel.samples_per_T0_for(model.as_system(system), samples_per_period))
    ramp = kernel.torque_ramp(tab, torque_inputs(system), [v for _, v in applied_torques(system)])
    return tab, ramp


def run(system, knots, knot_periods: int | None, x0, *, samples_per_period: int = SolverOptions.samples_per_period,
        knot_steps: int | None = None, progress=None, force_history: bool = False) -> dict:
    """Run a pair or train with its applied torques given at knots ``knot_periods`` fundamental
    periods (or ``knot_steps`` steps) apart and linear between them (exact; module docstring), from
    state ``x0`` at t = 0, over len(knots) − 1 pieces. ``knots`` (K, q): one column per
    :func:`applied_torques`. ``samples_per_period``: samples per period of the fastest mesh, as the
    solver option (the contact-state fractions are over these instants). ``progress(seconds done,
    seconds planned)``: called every few seconds of a long run.

    Parameters
    ----------
    system : GearPair, Train or System
        The pair or train.
    knots : array_like
        (K, q) torques at the knots (N·m), K ≥ 2, one column per :func:`applied_torques`, finite.
    knot_periods : int or None
        Fundamental periods T0 between knots (a whole number ≥ 1), or None with ``knot_steps``.
    x0 : array_like
        (nx,) integrated state at t = 0 (``System.state_names``).
    samples_per_period : int
        Samples per period of the fastest mesh, as the solver option (raised where a fast mode
        needs more: :func:`~gearstudy.dynamics.kernel.samples_per_T0_for`).
    knot_steps : int, optional
        Steps between knots (a whole number ≥ 1), instead of ``knot_periods`` (exactly one of
        the two).
    progress : callable, optional
        ``progress(seconds done, seconds planned)`` (simulated seconds).
    force_history : bool
        Also return each mesh's force history for fatigue: per mesh ``period_force_N`` ((periods, 2):
        the smallest and largest total mesh force of each of its mesh periods, over the sample
        instants, N) and ``period_contact_lost`` ((periods,) bool: the period left drive contact).

    Returns
    -------
    dict
        ``status`` (``ok``, or the kernel's message of a numerical failure), ``meshes`` (per mesh: ``name``,
        ``fraction`` of the sample instants in back, free, drive contact, ``impacts_drive``,
        ``impacts_back`` (contact onsets), ``dte_min_m``, ``dte_max_m`` (m),
        ``longest_double_sided_s`` (s: the longest run of consecutive mesh periods with a
        back-flank contact), ``double_sided_fraction`` (of the mesh periods), ``flanks`` (the shares
        of its periods touching the drive flank only, the back only, both, neither)), ``duration_s`` (s),
        ``periods``, ``planned_periods`` (in T0), ``final_state``, per piece between knots
        ``knot_back_fraction``, ``knot_dte_min_m``, ``knot_dte_max_m`` ((pieces, meshes), m),
        ``samples_per_T0`` and ``wall_s`` (s).

    Raises
    ------
    InputError
        Knots not a finite (K ≥ 2, q) array; not exactly one of knot_periods and knot_steps, or
        not a whole number ≥ 1; a smooth stiffness wave (km_harmonics): not supported with torque
        ramps.
    """
    knots = _check(system, knots)
    start = time.perf_counter()
    s = model.as_system(system)
    tab, ramp = _ramp_tables(system, samples_per_period)
    ks, knot_s = _steps(tab, knot_periods, knot_steps)
    x = np.array(x0, dtype=float).copy()
    tell = None if progress is None else (lambda done, total: progress(done * tab.h, total * tab.h))
    forces = _force_terms(s) if force_history else None
    res = kernel.ramp_run(tab, ramp, x, tab.code_at(x, 0), knots, ks, knot_s, tell, forces)
    status = "ok" if res.status == kernel.OK else kernel.STATUS_MESSAGES.get(res.status, f"status {res.status}")
    T = s.train.fundamental_period_s
    periods_in_T0 = tab.data.mesh_i[:tab.M, kernel.PERIODS]
    meshes = []
    for m, mesh in enumerate(s.train.meshes):
        c = res.counts[m]
        frac = c / c.sum() if c.sum() else np.full(3, math.nan)
        meshes.append({"name": mesh.name, "fraction": frac.tolist(), "impacts_drive": float(res.onsets_drive[m]),
                       "impacts_back": float(res.onsets_back[m]), "dte_min_m": float(res.dte_min_m[m]),
                       "dte_max_m": float(res.dte_max_m[m]),
                       "longest_double_sided_s": float(res.longest_back_run[m] * (T / periods_in_T0[m])),
                       "double_sided_fraction": float(res.back_periods[m] / max(res.periods[m], 1)),
                       "flanks": _flank_shares(res.flank_periods[m])})
        if force_history:
            n = int(res.periods[m])
            meshes[-1].update(period_force_N=res.period_force_N[m, :n].copy(),
                              period_contact_lost=res.period_contact_lost[m, :n].copy())
    whole, rest = divmod(res.steps, tab.N)
    return {"status": status, "meshes": meshes, "duration_s": whole * T + rest * tab.h,
            "periods": whole if rest == 0 else res.steps / tab.N,
            "planned_periods": (knots.shape[0] - 1) * ks // tab.N if ks % tab.N == 0 else (knots.shape[0] - 1) * ks / tab.N,
            "final_state": x, "knot_back_fraction": res.knot_back_periods / np.maximum(res.knot_periods, 1),
            "knot_dte_min_m": res.knot_dte_min_m, "knot_dte_max_m": res.knot_dte_max_m,
            "samples_per_T0": tab.N, "wall_s": time.perf_counter() - start}


def _flank_shares(counts) -> dict:
    """{drive_only, back_only, both, none}: the shares of a mesh's periods by the flanks they touch."""
    total = max(float(counts.sum()), 1.0)
    return {"drive_only": counts[2] / total, "back_only": counts[1] / total, "both": counts[3] / total,
            "none": counts[0] / total}


def _force_terms(s) -> np.ndarray:
    """(M, kernel.FORCE_COLUMNS) the terms of :func:`gearstudy.gearbox.model.mesh_forces_N` per mesh."""
    a = s.mesh_arrays
    out = np.zeros((s.n_meshes, kernel.FORCE_COLUMNS))
    out[:, kernel.FK_KM], out[:, kernel.FK_TWO], out[:, kernel.FK_ONE] = a["km"], a["factors"][:, 0], a["factors"][:, 1]
    out[:, kernel.FK_CM], out[:, kernel.FK_CONTACT], out[:, kernel.FK_LAG] = a["cm"], float(s.contact_damping), a["lag"]
    return out


def window(system, knots, knot_periods: int | None, x0, *,
           samples_per_period: int = SolverOptions.samples_per_period,
           knot_steps: int | None = None) -> dict:
    """The same input through the kernel's generic window (one record_window call per piece between
    knots, the ramp set per piece): {"t_s", "x", "dte_m", "dte_min_m", "dte_max_m", "onsets_drive",
    "onsets_back"} per mesh. For checks (it keeps every sample).

    Parameters
    ----------
    system : GearPair, Train or System
        The pair or train.
    knots : array_like
        (K, q) torques at the knots (N·m), K ≥ 2, one column per :func:`applied_torques`, finite.
    knot_periods : int or None
        Fundamental periods T0 between knots (a whole number ≥ 1), or None with ``knot_steps``.
    x0 : array_like
        (nx,) integrated state at t = 0 (``System.state_names``).
    samples_per_period : int
        Samples per period of the fastest mesh, as the solver option (raised where a fast mode
        needs more: :func:`~gearstudy.dynamics.kernel.samples_per_T0_for`).
    knot_steps : int, optional
        Steps between knots (a whole number ≥ 1), instead of ``knot_periods`` (exactly one of
        the two).

    Returns
    -------
    dict
        ``t_s`` (steps,) (s), ``x`` (steps, nx), ``dte_m`` (steps, meshes) (m), ``dte_min_m``,
        ``dte_max_m`` (meshes,) (m), ``onsets_drive``, ``onsets_back`` (meshes,), ``final_state``.

    Raises
    ------
    InputError
        Knots not a finite (K ≥ 2, q) array; not exactly one of knot_periods and knot_steps, or
        not a whole number ≥ 1; a smooth stiffness wave (km_harmonics): not supported with torque
        ramps.
    RuntimeError
        A numerical failure of the kernel (the status message).
    """
    knots = _check(system, knots)
    tab, ramp = _ramp_tables(system, samples_per_period)
    ks, knot_s = _steps(tab, knot_periods, knot_steps)
    x = np.array(x0, dtype=float).copy()
    code = tab.code_at(x, 0)
    xs, lo, hi = [], np.full(tab.M, np.inf), np.full(tab.M, -np.inf)
    on_d, on_b = np.zeros(tab.M, dtype=np.int64), np.zeros(tab.M, dtype=np.int64)
    for j in range(knots.shape[0] - 1):
        kernel.set_torque_ramp(tab, ramp, knots[j], (knots[j + 1] - knots[j]) / knot_s)
        win = kernel.record_window(tab, x, j * ks, code, 0, steps=ks)
        if win.status:
            raise RuntimeError(kernel.STATUS_MESSAGES[win.status])
        code = win.region
        xs.append(win.samples)
        lo, hi = np.minimum(lo, win.dte_min_m), np.maximum(hi, win.dte_max_m)
        on_d += win.onsets_drive
        on_b += win.onsets_back
    X = np.vstack(xs)
    n = np.arange(len(X))
    err = np.array([tab.mesh_errors(k)[0] for k in n % tab.N]) if not tab.data.tabulated else \
        tab.sample_errors()[n % tab.N, :, 0]
    return {"t_s": n * tab.h, "x": X, "dte_m": X @ tab.cd.T - err, "dte_min_m": lo, "dte_max_m": hi,
            "onsets_drive": on_d, "onsets_back": on_b, "final_state": x}
