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
    """attractors: list of (section points (k, nx) of a stable period-k orbit).  A start has
    reached attractor j when its section point is within tol_rel·max(e_r, b) (metres on the
    line of action) of one of j's section points."""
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
    """One tidy row per grid point: both parameters, status, regime, motion, period, DTE
    extremes, the three grazing margins (m) and the LLE."""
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
