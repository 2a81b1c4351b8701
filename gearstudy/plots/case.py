"""Figs. 2-4 of the paper: the three-panel case figure (time history, spectrum, phase diagram)."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from gearstudy.plots.helpers import pad_xlim, pad_ylim, require_columns
from gearstudy.plots.style import WIDTH_IN, new_figure, style


def figure_case(ts: pd.DataFrame, spectrum: pd.DataFrame, poincare: pd.DataFrame, backlash_m: float,
                mesh_hz: float, title: str | None = None, *, n_periods: int = 8,
                max_order: float = 6.0, max_phase_points: int = 40000) -> Figure:
    """The paper's three-panel case figure (Figs. 2-4).

    (a) time history of δ (µm) over the first ``n_periods`` mesh periods of ``ts``, time in ms
        from the start of the window (t − t₀; the solver aligns t₀ to a mesh-period multiple),
        with the dead-zone edges ±b dashed;
    (b) one-sided amplitude spectrum of δ (µm) vs frequency (Hz) up to ``max_order`` × mesh
        frequency, drawn as stems; the DC line (the mean) is left out; mesh orders on the top axis;
    (c) phase diagram δ (µm) vs dδ/dt (m/s) — the last ``max_phase_points`` samples of ``ts`` — with
        ±b dashed and the Poincaré (once-per-mesh-period) points as red dots.

    Parameters
    ----------
    ts : pandas.DataFrame
        The steady window: DataFrame(t_s, dte_m, dte_rate_m_s) (s, m, m/s).
    spectrum : pandas.DataFrame
        DataFrame(freq_hz, order, amp_m) (Hz, –, m; :func:`gearstudy.analysis.spectra.amplitude_spectrum`);
        ``freq_hz`` and ``amp_m`` are read.
    poincare : pandas.DataFrame
        DataFrame(dte_m, dte_rate_m_s) (m, m/s) (may be empty).
    backlash_m : float
        Backlash b (m), drawn as ±b.
    mesh_hz : float
        Mesh frequency (Hz, > 0).
    title : str, optional
        Figure title.
    n_periods : int
        Mesh periods shown in (a).
    max_order : float
        Highest mesh order shown in (b).
    max_phase_points : int
        Samples of ``ts`` (the last ones) drawn in (c).

    Returns
    -------
    matplotlib.figure.Figure
        On its own house-style Agg canvas (:func:`new_figure`); save it with :func:`save`.

    Raises
    ------
    TypeError
        A table that is not a pandas DataFrame.
    ValueError
        A required column missing, an empty table, a ``poincare`` without its columns, ``mesh_hz`` not > 0.
    """
    require_columns(ts, ["t_s", "dte_m", "dte_rate_m_s"], "figure_case ts")
    require_columns(spectrum, ["freq_hz", "amp_m"], "figure_case spectrum")
    if not isinstance(poincare, pd.DataFrame) or not {"dte_m", "dte_rate_m_s"} <= set(poincare.columns):
        raise ValueError("figure_case poincare: need a DataFrame with columns dte_m, dte_rate_m_s")
    b_um = float(backlash_m) * 1e6
    fm = float(mesh_hz)
    if not (np.isfinite(fm) and fm > 0):
        raise ValueError(f"figure_case: mesh_hz must be > 0, got {mesh_hz!r}")

    t = ts["t_s"].to_numpy(dtype=float)
    d_um = ts["dte_m"].to_numpy(dtype=float) * 1e6
    rate = ts["dte_rate_m_s"].to_numpy(dtype=float)

    with style():
        fig = new_figure(figsize=(WIDTH_IN, 2.75), layout="constrained")
        axa, axb, axc = fig.subplots(1, 3, gridspec_kw={"width_ratios": [1.15, 1.0, 1.0]})

        # (a) time history
        t_end = t[0] + n_periods / fm
        sel = t <= t_end * (1 + 1e-12)
        tm = (t[sel] - t[0]) * 1e3
        axa.plot(tm, d_um[sel], color="#0072B2", lw=1.0)
        for s in (+1, -1):
            axa.axhline(s * b_um, color="0.35", ls="--", lw=0.7)
        axa.set_xlim(tm[0], tm[-1])
        axa.set_xlabel("time $t-t_0$ (ms)")
        axa.set_ylabel("δ (µm)")
        pad_ylim(axa, np.concatenate([d_um[sel], [b_um, -b_um]]))
        # ±b labels just inside the right edge, above their lines
        # ±b labels just outside the right edge, level with their lines (never on the curve)
        for s, lab in ((+1, "+b"), (-1, "−b")):
            axa.annotate(lab, xy=(1.0, s * b_um), xycoords=("axes fraction", "data"),
                         xytext=(2, 0), textcoords="offset points", ha="left", va="center",
                         fontsize=6.5, color="0.3", annotation_clip=False)

        # (b) spectrum
        f = spectrum["freq_hz"].to_numpy(dtype=float)
        a_um = spectrum["amp_m"].to_numpy(dtype=float) * 1e6
        fmax = max_order * fm
        keep = (f > 0) & (f <= fmax * 1.0001)
        top = float(a_um[keep].max()) if keep.any() else 1.0
        visible = keep & (a_um > 1e-4 * top)  # lines below 0.01 % of the top are below a pixel
        axb.vlines(f[visible], 0.0, a_um[visible], color="#0072B2", lw=0.9)
        axb.set_xlim(0, fmax)
        axb.set_ylim(0, 1.1 * top if top > 0 else 1.0)
        axb.set_xlabel("frequency (Hz)")
        axb.set_ylabel("amplitude (µm)")
        sec = axb.secondary_xaxis("top", functions=(lambda x: x / fm, lambda o: o * fm))
        orders = np.arange(1, int(max_order) + 1)
        sec.set_xticks(orders, [f"{k}×" for k in orders])
        sec.tick_params(labelsize=6.5, length=2.5, pad=1.0)

        # (c) phase diagram
        n0 = max(0, d_um.size - int(max_phase_points))
        n_pp = len(poincare)
        # many Poincaré points = non-periodic motion = a dense trajectory: thinner line, smaller dots
        dense = n_pp > 32
        axc.plot(d_um[n0:], rate[n0:], color="#0072B2", lw=0.3 if dense else 0.6)
        for s, lab in ((+1, "+b"), (-1, "−b")):
            axc.axvline(s * b_um, color="0.35", ls="--", lw=0.7)
            axc.annotate(lab, xy=(s * b_um, 1.0), xycoords=("data", "axes fraction"),
                         xytext=(0, 1.5), textcoords="offset points", ha="center", va="bottom",
                         fontsize=6.5, color="0.3", annotation_clip=False)
        if len(poincare):
            pts = np.unique(np.round(np.column_stack([poincare["dte_m"].to_numpy(dtype=float) * 1e6,
                                                      poincare["dte_rate_m_s"].to_numpy(dtype=float)]), 4), axis=0)
            axc.plot(pts[:, 0], pts[:, 1], ls="none", marker="o",
                     ms=1.6 if dense else 3.0, mfc="#E41A1C", mec="#7F0000" if not dense else "none",
                     mew=0.4, zorder=3)
        axc.set_xlabel("δ (µm)")
        axc.set_ylabel("dδ/dt (m/s)")
        pad_xlim(axc, np.concatenate([d_um[n0:], [b_um, -b_um]]))

        # panel labels at one fixed height above every axes (clear of the top order ticks of (b)
        # and of the ±b labels of (c)); not titles, whose height depends on the top ticks
        for ax, lab in zip((axa, axb, axc), ("(a)", "(b)", "(c)")):
            ax.annotate(lab, xy=(0.0, 1.0), xycoords="axes fraction", xytext=(0, 11.5),
                        textcoords="offset points", ha="left", va="bottom", fontweight="bold",
                        fontsize=8.5, annotation_clip=False, gid=f"panel-{lab[1]}")
        if title:
            fig.suptitle(title)
    return fig
