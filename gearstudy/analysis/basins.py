"""Basins of attraction on the stroboscopic section, and the regime atlas over two parameters.

``basins``: a grid of initial states in the (δ, δ̇) plane of the section t = 0 through a
reference state (other state components as in the reference), each integrated by the exact
propagator until its section points settle on one of the given attractors (period-k orbits,
e.g. the stable points of continued branches at one parameter value).  Returns the label of
each grid point and the fraction of each attractor.

``regime_atlas``: steady-state regime, motion and DTE margins over a grid of two parameters
(e.g. speed × backlash), one shooting solve per point.  The margins δ_min − b, δ_min + b,
δ_max − b are continuous across the grazing boundaries, so their zero contours draw those
boundaries exactly (to interpolation between grid points), not as staircase edges.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from gearstudy.analysis.rows import grazing_margins
from gearstudy.dynamics import kernel
from gearstudy.dynamics.solver import SolverOptions
from gearstudy.gearbox import model
from gearstudy.gearbox.apply import apply_param
from gearstudy.gearbox.params import GearPair

OTHER = -1  # a start that reached none of the attractors within the allowed time


@dataclasses.dataclass
class Basins:
    """Basins of attraction on a grid of the section plane (δ, δ̇) at t = 0 (:func:`basins`).

    Attributes
    ----------
    delta_m : numpy.ndarray
        δ of the grid's columns, shape (n,) (m).
    rate_m_s : numpy.ndarray
        δ̇ of the grid's rows, shape (m,) (m/s).
    label : numpy.ndarray
        Index of the attractor each start reached, int, shape (m, n); OTHER (−1) if none.
    fractions : dict
        Attractor index (or OTHER) → fraction of the grid's starts.
    periods_needed : numpy.ndarray
        Mesh periods integrated until settled, int, shape (m, n) (a multiple of the check
        interval; the limit, or less after a numerical failure, for OTHER).
    """
    delta_m: np.ndarray          # (n,) δ of the grid (m)
    rate_m_s: np.ndarray         # (m,) δ̇ of the grid (m/s)
    label: np.ndarray            # (m, n) index of the attractor reached, OTHER if none
    fractions: dict              # attractor index (or OTHER) → fraction of the grid
    periods_needed: np.ndarray   # (m, n) mesh periods until settled


def _slice_basis(pair: GearPair):
    """State directions that change δ and δ̇ by one unit each, leaving the other one alone."""
    cd, cv = model.contact_vector(pair), model.rate_vector(pair)
    return cd / (cd @ cd), cv / (cv @ cv)


def basins(pair: GearPair, attractors, delta_m, rate_m_s, reference_state, *, max_periods: int = 400,
           chunk: int = 8, tol_rel: float = 1e-3,
           samples_per_period: int = SolverOptions.samples_per_period) -> Basins:
    """Basins of attraction of given attractors on the stroboscopic section t = 0.

    The starts form a grid in the (δ, δ̇) plane through ``reference_state``: each is the reference
    state moved along the two state directions that change δ and δ̇ by one unit each (the other
    state components as in the reference), propagated by the exact propagator and checked every
    ``chunk`` mesh periods.  attractors: list of (section points (k, nx) of a stable period-k
    orbit).  A start has reached attractor j when its section point is within tol_rel·max(e_r, b)
    (metres on the line of action) of one of j's section points.

    Parameters
    ----------
    pair : GearPair
        The gear pair.
    attractors : list of array_like
        Each the section points, shape (k, nx), of one stable period-k orbit (e.g. a settled
        case's first k Poincaré points, or the stable points of continued branches at one
        parameter value); a start reaching several counts for the first.
    delta_m : array_like of float
        δ at t = 0 of the grid's columns, shape (n,) (m).
    rate_m_s : array_like of float
        δ̇ at t = 0 of the grid's rows, shape (m,) (m/s).
    reference_state : array_like of float
        The state at t = 0 the grid's plane passes through, shape (nx,) (e.g. the static
        equilibrium).
    max_periods : int
        Longest integration of one start (mesh periods); a start not settled by then is OTHER.
    chunk : int
        Mesh periods between two checks.
    tol_rel : float
        Tolerance relative to max(e_r, b), in the largest component of the scaled state (m).
    samples_per_period : int
        Sample steps per mesh period of the propagator.

    Returns
    -------
    Basins
        The label of each grid point, the fraction of each attractor, the periods needed.

    References
    ----------
    * H. E. Nusse, J. A. Yorke, Dynamics: Numerical Explorations, 2nd ed., Springer (1998):
      basins from a grid of starts, each followed until it settles on a known attractor.
    """
    tab = kernel.build_tables(pair, kernel.samples_per_T0_for(pair, samples_per_period))
    scale = model.state_scale_m(pair)
    tol = tol_rel * max(pair.er, pair.backlash_m, 1e-6)
    u_d, u_v = _slice_basis(pair)
    ref = np.asarray(reference_state, float)
    e, edot = tab.mesh_errors(0)
    d_ref = float(ref @ model.contact_vector(pair) - e[0])
    v_ref = float(ref @ model.rate_vector(pair) - edot[0])
    targets = [np.atleast_2d(np.asarray(a, float)) * scale for a in attractors]
    label = np.full((len(rate_m_s), len(delta_m)), OTHER, dtype=int)
    needed = np.zeros_like(label)
    for i, v in enumerate(rate_m_s):
        for j, d in enumerate(delta_m):
            x = ref + (d - d_ref) * u_d + (v - v_ref) * u_v
            region = tab.code_at(x, 0)
            done = 0
            while done < max_periods:
                flow = kernel.propagate(tab, x, 0, region, chunk)
                if flow.status:
                    break
                region = flow.region
                done += chunk
                hit = [a for a, t in enumerate(targets) if np.min(np.max(np.abs(t - x * scale), axis=1)) < tol]
                if hit:
                    label[i, j] = hit[0]
                    break
            needed[i, j] = done
    values, counts = np.unique(label, return_counts=True)
    fractions = {int(k): float(c) / label.size for k, c in zip(values, counts)}
    return Basins(np.asarray(delta_m, float), np.asarray(rate_m_s, float), label, fractions, needed)


def regime_atlas(pair: GearPair, x_param: str, x_values, y_param: str, y_values, progress=None,
                 **solver_options) -> pd.DataFrame:
    """Regime, motion and grazing margins over a grid of two parameters.

    One tidy row per grid point: both parameters, status, regime, motion, period, DTE
    extremes, the three grazing margins (m) and the LLE.

    Each point is an independent shooting solve from the static equilibrium
    (:func:`gearstudy.dynamics.solver.simulate`).  The margins δ_min − b, δ_min + b, δ_max − b
    are continuous across the grazing boundaries, so their zero contours draw those boundaries
    exactly (to interpolation between grid points).

    Parameters
    ----------
    pair : GearPair
        The gear pair; not changed.
    x_param, y_param : str
        The two parameters (:func:`gearstudy.gearbox.apply.apply_param`: ``backlash_m``, ``cm``,
        ``speed_rpm``, ``damping_scale``), e.g. ``"speed_rpm"`` × ``"backlash_m"``.
    x_values, y_values : sequence of float
        Their values, in their SI units.
    progress : callable, optional
        ``progress(done, total)`` after each point.
    **solver_options
        :class:`~gearstudy.dynamics.solver.SolverOptions` fields passed to simulate.

    Returns
    -------
    pandas.DataFrame
        One row per (y, x) point, x fastest: columns ``x_param``, ``y_param`` (named so),
        ``status``, ``regime``, ``motion``, ``period`` (0 if not periodic), ``method``,
        ``dte_min_m``, ``dte_max_m``, ``margin_drive_m`` (δ_min − b), ``margin_back_m``
        (δ_min + b), ``margin_contact_m`` (δ_max − b) and ``lle_per_s`` (1/s).

    Raises
    ------
    InputError
        A parameter that cannot be set, or a value out of its range; an unknown solver option.
    """
    from gearstudy.dynamics.solver import simulate

    rows = []
    total = len(x_values) * len(y_values)
    for yv in y_values:
        for xv in x_values:
            p = apply_param(apply_param(pair, y_param, float(yv)), x_param, float(xv))
            res = simulate(p, **solver_options)
            b = p.backlash_m
            rows.append({x_param: float(xv), y_param: float(yv), "status": res.status, "regime": res.regime,
                         "motion": res.motion, "period": res.period or 0, "method": res.method,
                         "dte_min_m": res.dte_min_m, "dte_max_m": res.dte_max_m,
                         **grazing_margins(res.dte_min_m, res.dte_max_m, b), "lle_per_s": res.lle_per_s})
            if progress:
                progress(len(rows), total)
    return pd.DataFrame(rows)
