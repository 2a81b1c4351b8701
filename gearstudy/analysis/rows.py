"""Tidy rows: one row per case (the pair) or per case and mesh (a train), stable column order.

Imports :mod:`gearstudy.gearbox` and :mod:`gearstudy.analysis.spectra` where a row needs them; the
solver's results only as types.
"""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd

if TYPE_CHECKING:  # the report and the figures read the column lists; they need not import the solver
    from gearstudy.dynamics.solver import CaseResult
    from gearstudy.gearbox.params import GearPair

CASE_COLUMNS = [
    "case_id", "backlash_m", "cm", "damping_scale", "speed_rpm", "mesh_hz", "status", "regime",
    "motion", "period", "impacts_drive", "impacts_back", "dte_min_m", "dte_max_m", "dte_rms_m",
    "dte_amp_m", "force_rms_N", "force_max_N", "lle_per_s", "lle_error_per_s", "transient_s",
]

# Gear parameters recorded in every case row (added after the columns above; backlash_m,
# speed_rpm and cm are there already): parameter symbol -> column name (units in the name).
PARAM_COLUMNS = {
    "z1": "z1", "z2": "z2", "m": "module_m", "I1": "I1_kg_m2", "I2": "I2_kg_m2",
    "rb1": "rb1_m", "rb2": "rb2_m", "kt1": "kt1_N_m_per_rad", "kt2": "kt2_N_m_per_rad",
    "ct1": "ct1_N_m_s_per_rad", "ct2": "ct2_N_m_s_per_rad", "cm": "cm_N_s_per_m", "km": "km_N_per_m",
    "em": "em_m", "er": "er_m", "T1": "T1_N_m", "T2": "T2_N_m", "phi": "phi_rad",
    "contact_ratio": "contact_ratio", "km_var": "km_var", "mesh_damping": "mesh_damping",
}


def case_row(pair: GearPair, res: CaseResult, **labels) -> dict:
    """One tidy row of a pair case.

    One tidy row: the original columns (CASE_COLUMNS, unchanged), then the honest
    statistics (oscillating RMS, mean, dynamic peak), then the gear parameters.

    Parameters
    ----------
    pair : GearPair
        The pair simulated.
    res : CaseResult
        Its result (:func:`gearstudy.dynamics.solver.simulate`).
    **labels
        Columns added last (``case_id``, sweep labels, ...); they override.

    Returns
    -------
    dict
        CASE_COLUMNS but ``case_id`` (``period`` 0 if not periodic; ``damping_scale`` 1.0), then
        ``dte_mean_m``, ``dte_rms_osc_m``, the force statistics (``CaseResult.force_stats``),
        ``method``, ``samples_per_period``, the parameters of PARAM_COLUMNS (units in the names)
        and ``labels``.
    """
    row = {
        "backlash_m": pair.backlash_m, "cm": pair.cm, "damping_scale": 1.0,
        "speed_rpm": pair.speed_rpm, "mesh_hz": pair.mesh_hz, "status": res.status,
        "regime": res.regime, "motion": res.motion, "period": res.period or 0,
        "impacts_drive": res.impacts_per_period["drive"], "impacts_back": res.impacts_per_period["back"],
        "dte_min_m": res.dte_min_m, "dte_max_m": res.dte_max_m, "dte_rms_m": res.dte_rms_m,
        "dte_amp_m": res.dte_amp_m, "force_rms_N": res.force_rms_N, "force_max_N": res.force_max_N,
        "lle_per_s": res.lle_per_s, "lle_error_per_s": res.lle_error_per_s,
        "transient_s": res.transient_s,
        "dte_mean_m": res.dte_mean_m, "dte_rms_osc_m": res.dte_rms_osc_m,
        **res.force_stats(pair),
        "method": res.method, "samples_per_period": res.samples_per_period,
    }
    for key, column in PARAM_COLUMNS.items():
        row[column] = getattr(pair, key)
    row.update(labels)
    return row


def train_rows(train, res: CaseResult, **labels) -> list[dict]:
    """Tidy rows of a train case, one per mesh.

    Tidy rows of a train case, one per mesh: the case's columns (status, motion, period,
    exponents, the fundamental frequency, speed of the speed body) and the mesh's (name, mesh
    frequency, regime, impacts per period of that mesh, δ statistics, force).

    Parameters
    ----------
    train : Train
        The train simulated.
    res : CaseResult
        Its result.
    **labels
        Columns put first in every row.

    Returns
    -------
    list of dict
        Per mesh: ``labels``, ``speed_rpm``, ``fundamental_hz``, ``status``, ``motion``,
        ``period``, ``lle_per_s``, ``lle_error_per_s``, ``transient_s``, ``method``,
        ``samples_per_period``, ``samples_per_section``, ``mesh``, ``mesh_hz``, ``regime``,
        ``impacts_drive``, ``impacts_back``, ``dte_min_m``, ``dte_max_m``, ``dte_rms_m``,
        ``dte_amp_m``, ``force_rms_N``, ``force_max_N``, ``backlash_m``, ``cm``, ``km_N_per_m``,
        ``er_m``, ``em_m``.
    """
    case = {"speed_rpm": train.speed_rpm, "fundamental_hz": res.fundamental_hz, "status": res.status,
            "motion": res.motion, "period": res.period or 0, "lle_per_s": res.lle_per_s,
            "lle_error_per_s": res.lle_error_per_s, "transient_s": res.transient_s, "method": res.method,
            "samples_per_period": res.samples_per_period, "samples_per_section": res.samples_per_section}
    rows = []
    for m, mr in zip(train.meshes, res.meshes):
        rows.append({**labels, **case, "mesh": m.name, "mesh_hz": mr.mesh_hz, "regime": mr.regime,
                     "impacts_drive": mr.impacts_per_period["drive"], "impacts_back": mr.impacts_per_period["back"],
                     "dte_min_m": mr.dte_min_m, "dte_max_m": mr.dte_max_m, "dte_rms_m": mr.dte_rms_m,
                     "dte_amp_m": mr.dte_amp_m, "force_rms_N": mr.force_rms_N, "force_max_N": mr.force_max_N,
                     "backlash_m": m.backlash_m, "cm": m.cm, "km_N_per_m": m.km, "er_m": m.er, "em_m": m.em})
    return rows


def harmonic_ratio(res: CaseResult, pair: GearPair) -> float:
    """The harmonic ratio of a case's δ over its steady window.

    The δ spectrum's distance from a sinusoid (:func:`gearstudy.analysis.spectra.harmonic_ratio`)
    over a case's steady window; NaN for a case that is not ok or too short to have a spectrum.

    A periodic record spans whole orbit periods and gets the rectangular window, anything else
    the Hann window.

    Parameters
    ----------
    res : CaseResult
        The case (its steady window ``t_s``, ``dte_m``).
    pair : GearPair
        Its pair (the mesh frequency).

    Returns
    -------
    float
        √(Σ A_k², k = 2..6) / A_1 (–), or NaN.
    """
    from gearstudy.analysis import spectra

    if res.status != "ok" or len(res.dte_m) < 8:
        return math.nan
    return spectra.harmonic_ratio(res.dte_m, res.t_s[1] - res.t_s[0], pair.mesh_hz,
                                  window="rectangular" if res.period else "hann")


def mean_trace_per_s(pair: GearPair, contact: float) -> float:
    """The orbit-averaged trace the Lyapunov exponents must sum to (1/s).

    The orbit-averaged trace the Lyapunov sum must equal (:func:`gearstudy.gearbox.model.mean_trace_per_s`);
    under eq. (6)'s mesh damping the trace is the same in every contact state and the pair's closed
    form gives it (``GearPair.trace_per_s()``, the value the default study has always reported, to
    the last bit).

    Parameters
    ----------
    pair : GearPair
        The gear pair.
    contact : float
        Fraction of time in contact (:func:`gearstudy.analysis.spectra.contact_fraction`).

    Returns
    -------
    float
        The mean trace (1/s); NaN for a non-finite ``contact`` where it is needed.
    """
    from gearstudy.gearbox import model

    if pair.mesh_damping == "always" and not pair.free_shafts:
        return pair.trace_per_s()
    return model.mean_trace_per_s(pair, [contact]) if math.isfinite(contact) else math.nan


def pair_row(pair: GearPair, res: CaseResult, **labels) -> dict:
    """:func:`case_row` with the case's :func:`harmonic_ratio` (the rows of the pair's studies).

    Parameters
    ----------
    pair : GearPair
        The pair simulated.
    res : CaseResult
        Its result (:func:`gearstudy.dynamics.solver.simulate`).
    **labels
        As for :func:`case_row`.

    Returns
    -------
    dict
        The row, with ``harmonic_ratio``.
    """
    row = case_row(pair, res, **labels)
    row["harmonic_ratio"] = harmonic_ratio(res, pair)
    return row


def pair_rows(pair: GearPair, res: CaseResult, **labels) -> list[dict]:
    """The one row of a pair case, as a list (the shape :func:`train_rows` has).

    Parameters
    ----------
    pair : GearPair
        The pair simulated.
    res : CaseResult
        Its result (:func:`gearstudy.dynamics.solver.simulate`).
    **labels
        As for :func:`case_row`.

    Returns
    -------
    list of dict
        ``[pair_row(pair, res, **labels)]``.
    """
    return [pair_row(pair, res, **labels)]


def km_var_rows(pair: GearPair, res: CaseResult, **labels) -> list[dict]:
    """The row of a pair case of the mesh-stiffness wave.

    A pair case of the mesh-stiffness wave: :func:`pair_row` with the stiffness-wave columns and
    the δ range.

    Parameters
    ----------
    pair : GearPair
        The pair simulated.
    res : CaseResult
        Its result (:func:`gearstudy.dynamics.solver.simulate`).
    **labels
        As for :func:`case_row`.

    Returns
    -------
    list of dict
        One row: :func:`pair_row` with ``km_var``, ``contact_ratio`` and ``dte_range_m``
        (δ_max − δ_min, m).
    """
    row = pair_row(pair, res, **labels)
    row.update(km_var=pair.km_var, contact_ratio=pair.contact_ratio, dte_range_m=res.dte_max_m - res.dte_min_m)
    return [row]


def ordered(df: pd.DataFrame) -> pd.DataFrame:
    """The columns of :data:`CASE_COLUMNS` first, in their order, then the rest as they come.

    Parameters
    ----------
    df : pandas.DataFrame
        A table of case rows.

    Returns
    -------
    pandas.DataFrame
        The same columns, reordered.
    """
    first = [c for c in CASE_COLUMNS if c in df.columns]
    return df[first + [c for c in df.columns if c not in first]]


def sweep_case_ids(name: str, df: pd.DataFrame) -> list[str]:
    """``bif-<param>-<direction>-<point>``: the case ids of a bifurcation sweep's rows.

    Parameters
    ----------
    name : str
        The swept parameter.
    df : pandas.DataFrame
        The sweep's rows (columns ``direction``, ``point``).

    Returns
    -------
    list of str
        One id per row (the point four digits wide).
    """
    return [f"bif-{name}-{d}-{p:04d}" for d, p in zip(df["direction"], df["point"])]


def grazing_margins(dte_min_m: float, dte_max_m: float, backlash_m: float) -> dict:
    """The three grazing margins of a mesh's δ extremes (m).

    The distances of a mesh's δ extremes from ±b (zero: grazing): δ_min − b (< 0: it leaves the
    drive flank), δ_min + b (< 0: it reaches the back flank), δ_max − b (≤ 0: no contact).

    Parameters
    ----------
    dte_min_m, dte_max_m : float
        The extremes of δ (m).
    backlash_m : float
        Backlash b (m).

    Returns
    -------
    dict
        ``margin_drive_m``, ``margin_back_m``, ``margin_contact_m`` (m).
    """
    return {"margin_drive_m": dte_min_m - backlash_m, "margin_back_m": dte_min_m + backlash_m,
            "margin_contact_m": dte_max_m - backlash_m}


def atlas_rows(train, res: CaseResult, **labels) -> list[dict]:
    """:func:`train_rows` with each mesh's :func:`grazing_margins` (the rows of a train's atlas).

    Parameters
    ----------
    train : Train
        The train simulated.
    res : CaseResult
        Its result.
    **labels
        As for :func:`train_rows`.

    Returns
    -------
    list of dict
        Per mesh: the :func:`train_rows` row with the three margins (m).
    """
    rows = train_rows(train, res, **labels)
    for row in rows:
        row.update(grazing_margins(row["dte_min_m"], row["dte_max_m"], row["backlash_m"]))
    return rows


def case_tables(system, res, phase: float = 0.0) -> dict[str, pd.DataFrame]:
    """The tables of a train case: window, spectra, section points, meshes.

    The arrays of a train case: the steady window (column groups per body and mesh), the δ
    spectrum of every mesh (long: mesh, freq_hz, order of that mesh's frequency, amp_m), the
    stroboscopic points per mesh, and a table of the meshes (name, mesh_hz, backlash_m).

    Parameters
    ----------
    system : Train or System
        The train simulated.
    res : CaseResult
        Its result.
    phase : float
        Section phase in [0, 1): the points at t = (j + phase)·T0.

    Returns
    -------
    dict of pandas.DataFrame
        ``timeseries`` (``CaseResult.timeseries``), ``spectrum`` (``mesh``, ``freq_hz``, ``order``,
        ``amp_m``), ``poincare`` (``mesh``, ``point``, ``dte_m``, ``dte_rate_m_s``) and ``meshes``
        (``mesh``, ``mesh_hz``, ``backlash_m``).
    """
    from gearstudy.analysis import spectra
    from gearstudy.gearbox import model

    s = model.as_system(system)
    ts = res.timeseries(s)
    dt = res.t_s[1] - res.t_s[0]
    spec, strobe = [], []
    delta, rate = res.section_dtes(s, phase)
    for j, (m, f) in enumerate(zip(s.train.meshes, s.train.mesh_hz)):
        # a periodic record spans whole orbit periods: the rectangular window gives exact lines
        one = spectra.amplitude_spectrum(res.dtes_m[:, j], dt, float(f), window="rectangular" if res.period else "hann")
        one.insert(0, "mesh", m.name)
        spec.append(one)
        strobe.append(pd.DataFrame({"mesh": m.name, "point": np.arange(len(delta)), "dte_m": delta[:, j],
                                    "dte_rate_m_s": rate[:, j]}))
    meshes = pd.DataFrame({"mesh": list(s.train.mesh_names), "mesh_hz": s.train.mesh_hz,
                           "backlash_m": [m.backlash_m for m in s.train.meshes]})
    return {"timeseries": ts, "spectrum": pd.concat(spec, ignore_index=True),
            "poincare": pd.concat(strobe, ignore_index=True), "meshes": meshes}
