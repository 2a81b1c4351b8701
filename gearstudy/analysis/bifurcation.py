"""Continuation sweeps: stroboscopic δ against a swept parameter, up and down.

Each point starts from the final state of the previous point, so a sweep follows one
attractor until it disappears; running the sweep in both directions exposes jumps and
coexisting responses (hysteresis).
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from gearstudy.analysis.rows import case_row, train_rows
from gearstudy.core.errors import InputError
from gearstudy.dynamics.solver import simulate
from gearstudy.gearbox import model
from gearstudy.gearbox.apply import apply_param
from gearstudy.gearbox.params import GearPair
from gearstudy.gearbox.train import Train

DIRECTIONS = ("up", "down", "both")


def sweep(system, param: str, values, direction: str = "both", progress=None,
          **simulate_kw) -> pd.DataFrame:
    """Sweep one parameter up and down: a tidy table of the steady states, with stroboscopic δ.

    Each point starts from the final state of the previous point of its direction (a failed case
    passes its own start on), so a run follows one attractor until it disappears; each direction
    starts from the static equilibrium. Running both directions exposes jumps and coexisting
    responses (hysteresis).

    Parameters
    ----------
    system : GearPair or Train
        The pair (the paper's eq. (6)) or gear train swept; not changed.
    param : str
        The swept parameter (:func:`gearstudy.gearbox.apply.apply_param`). A pair: ``backlash_m``
        (m), ``cm`` (N·s/m), ``speed_rpm`` (rpm) or ``damping_scale`` (–, scales ct1, ct2 and cm);
        a train: ``speed_rpm``, ``<mesh>.<key>`` or ``<body>.inertia``.
    values : array_like of float
        At least 2 strictly increasing values of ``param``, in its SI unit.
    direction : {"both", "up", "down"}
        ``"up"``: increasing values; ``"down"``: decreasing; ``"both"``: up, then down.
    progress : callable, optional
        ``progress(done, total)`` after each point (``total``: points × directions).
    **simulate_kw
        Passed to :func:`gearstudy.dynamics.solver.simulate`: ``options`` or
        :class:`~gearstudy.dynamics.solver.SolverOptions` fields (``rtol=1e-10``, ...).

    Returns
    -------
    pandas.DataFrame
        One row per point per direction (a train: per point, direction and mesh): the columns of
        :func:`gearstudy.analysis.rows.case_row` (a pair; ``damping_scale`` is the swept value
        when ``param`` is ``damping_scale``, else 1.0) or :func:`gearstudy.analysis.rows.train_rows`
        (a train), the labels ``sweep`` (``param``), ``value``, ``direction`` (``"up"`` or
        ``"down"``) and ``point`` (index within its direction), and ``poincare_dte_m`` (list per
        row: δ (m) at each stroboscopic point of the steady window; a train: that mesh's δ).

    Raises
    ------
    InputError
        ``direction`` not one of up, down, both; ``values`` not at least 2 increasing numbers; a
        ``param`` that cannot be set, or a first or last value out of its range (checked before
        anything is simulated); an unknown solver option.
    """
    if direction not in DIRECTIONS:
        raise InputError(f"direction {direction!r}: allowed one of {', '.join(DIRECTIONS)}")
    values = np.asarray(values, dtype=float)
    if values.ndim != 1 or len(values) < 2 or not np.all(np.diff(values) > 0):
        raise InputError("sweep values must be at least 2 increasing numbers (use --from < --to)")
    apply_param(system, param, float(values[0]))  # validates the name and the range early
    apply_param(system, param, float(values[-1]))
    rows = []
    runs = {"up": values, "down": values[::-1]}
    for name in (("up", "down") if direction == "both" else (direction,)):
        state = None
        for i, value in enumerate(runs[name]):
            p = apply_param(system, param, float(value))
            res = simulate(p, x0=state, **simulate_kw)
            if res.status != "failed":
                state = res.final_state
            labels = dict(sweep=param, value=float(value), direction=name, point=i)
            if isinstance(system, Train):  # one row per mesh, its stroboscopic δ
                strobe = model.stroboscopic_dtes(p, res.poincare)[0]
                for j, row in enumerate(train_rows(p, res, **labels)):
                    row["poincare_dte_m"] = strobe[:, j].tolist()
                    rows.append(row)
            else:
                strobe = model.stroboscopic_dte(p, res.poincare)[0]
                row = case_row(p, res, **labels)
                row["damping_scale"] = float(value) if param == "damping_scale" else 1.0
                row["poincare_dte_m"] = strobe.tolist()
                rows.append(row)
            if progress:
                progress(i + 1 + (len(values) if name == "down" and direction == "both" else 0),
                         len(values) * (2 if direction == "both" else 1))
    return pd.DataFrame(rows)
