"""The literature study (issues 12 and 13): the dimensionless free-shaft pair over Ω, its phase
portrait, the paper's pair over speed for several km_var, the literature pair's continued orbits
(softening jump) and the basins of its coexisting attractors."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from gearstudy.core.vocabulary import REGIME_LABELS, REGIMES
from gearstudy.plots.helpers import as_list, grid_cells, ok_rows, pad_ylim, require_columns, tick_text
from gearstudy.plots.orbits import bifurcation_handles, draw_bifurcations, draw_branches
from gearstudy.plots.style import DOWN_COLOR, NOT_OK_COLOR, REGIME_COLORS, UP_COLOR, WIDTH_IN, new_figure, style

_KMVAR_COLORS = ["#000000", "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9"]


def _regime_strip(ax, x, regimes, ok):
    """A thin band coloured by the contact regime along x (cells between midpoints)."""
    x = np.asarray(x, dtype=float)
    edges = np.r_[x[0] - (x[1] - x[0]) / 2, (x[1:] + x[:-1]) / 2, x[-1] + (x[-1] - x[-2]) / 2] if len(x) > 1 \
        else np.array([x[0] - 0.5, x[0] + 0.5])
    for i, (r, good) in enumerate(zip(regimes, ok)):
        color = REGIME_COLORS.get(r, NOT_OK_COLOR) if good else NOT_OK_COLOR
        ax.axvspan(edges[i], edges[i + 1], color=color, lw=0)
    ax.set_yticks([])
    ax.set_xlim(edges[0], edges[-1])


def literature_omega(sweep: pd.DataFrame, *, title: str | None = None) -> Figure:
    """The free-shaft gear pair over the frequency ratio Ω.

    The dimensionless free-shaft gear pair over the frequency ratio Ω: contact regime along the
    upward sweep (band), stroboscopic x = δ/b of both sweeps (the route to chaos), and the largest
    Lyapunov exponent per unit dimensionless time, λ₁/ω_n.

    Parameters
    ----------
    sweep : pandas.DataFrame
        The Ω sweep (stage ``literature-omega``): columns ``Omega`` (–), ``direction``,
        ``poincare_x`` (δ/b, list per row), ``lle_per_s`` (1/s), ``mesh_hz`` (Hz; ω_n = 2π·mesh_hz/Ω)
        and ``regime``; optional ``status``.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        On its own house-style Agg canvas (:func:`new_figure`); save it with :func:`save`.

    Raises
    ------
    TypeError
        A table that is not a pandas DataFrame.
    ValueError
        A required column missing, an empty table.
    """
    require_columns(sweep, ["Omega", "direction", "poincare_x", "lle_per_s", "mesh_hz", "regime"], "literature_omega")
    ok = ok_rows(sweep)
    om = sweep["Omega"].to_numpy(dtype=float)
    wn = 2 * np.pi * sweep["mesh_hz"].to_numpy(dtype=float) / om
    lle = sweep["lle_per_s"].to_numpy(dtype=float) / wn
    dirn = sweep["direction"].astype(object).to_numpy()
    sty = {"up": dict(marker="o", ms=1.2, mfc=UP_COLOR, mec="none", label="sweep up"),
           "down": dict(marker="o", ms=2.6, mfc="none", mec=DOWN_COLOR, mew=0.4, label="sweep down")}
    with style():
        fig = new_figure(figsize=(WIDTH_IN, 5.2), layout="constrained")
        ax0, ax1, ax2 = fig.subplots(3, 1, sharex=True, gridspec_kw={"height_ratios": [0.18, 2.4, 1.0]})
        main = "up" if (dirn == "up").any() else str(dirn[0])
        m = dirn == main
        srt = np.argsort(om[m], kind="mergesort")
        _regime_strip(ax0, om[m][srt], sweep["regime"].to_numpy(dtype=object)[m][srt], ok[m][srt])
        ax0.set_ylabel("regime", rotation=0, ha="right", va="center")
        ally = []
        for d in ("down", "up"):
            m = (dirn == d) & ok
            if not m.any():
                continue
            xs, ys = [], []
            for xv, pv in zip(om[m], sweep["poincare_x"].to_numpy(dtype=object)[m]):
                p = np.unique(np.round(as_list(pv), 4))
                xs.append(np.full(p.size, xv))
                ys.append(p)
            yp = np.concatenate(ys)
            ally.append(yp)
            ax1.plot(np.concatenate(xs), yp, ls="none", **sty[d])
            s = np.argsort(om[m], kind="mergesort")
            ax2.plot(om[m][s], lle[m][s], color=UP_COLOR if d == "up" else DOWN_COLOR, lw=0.7,
                     ls="-" if d == "up" else "--", label=sty[d]["label"])
        for sgn in (1, -1):
            ax1.axhline(sgn, color="0.4", ls="--", lw=0.7, zorder=0)
        if ally:
            pad_ylim(ax1, np.concatenate(ally), frac=0.05)
        ax2.axhline(0.0, color="0.3", lw=0.7, zorder=0)
        ax1.set_ylabel("stroboscopic δ/b (–)")
        ax2.set_ylabel("λ₁/ω$_n$ (–)")
        ax2.set_xlabel("frequency ratio Ω = ω/ω$_n$ (–)")
        handles = [Line2D([], [], ls="none", **{**sty[d], "ms": 4.0}) for d in ("up", "down")]
        handles.append(Line2D([], [], color="0.4", ls="--", lw=0.7, label="δ = ±b"))
        handles += [Patch(color=REGIME_COLORS[r], label=REGIME_LABELS[r]) for r in REGIMES]
        fig.legend(handles=handles, loc="outside upper center", ncol=4, handlelength=1.4)
        if title:
            fig.suptitle(title)
    return fig


def literature_portrait(ts: pd.DataFrame, poincare: pd.DataFrame, *, Omega: float, title: str | None = None,
                        max_phase_points: int = 6000) -> Figure:
    """Phase portrait and Poincaré section of the literature pair at one Ω.

    Phase portrait (x = δ/b, x' = dx/dτ) of the literature pair at one Ω with its stroboscopic
    (Poincaré) section, left, and the section alone, right.

    Parameters
    ----------
    ts : pandas.DataFrame
        The steady window: columns ``x`` and ``x_rate`` (–).
    poincare : pandas.DataFrame
        The section points: columns ``x`` and ``x_rate`` (–).
    Omega : float
        The frequency ratio Ω = ω/ω_n (–), for the title.
    title : str, optional
        Figure title.
    max_phase_points : int
        Samples of ``ts`` (the first ones) drawn as the trajectory.

    Returns
    -------
    matplotlib.figure.Figure
        On its own house-style Agg canvas (:func:`new_figure`); save it with :func:`save`.

    Raises
    ------
    TypeError
        A table that is not a pandas DataFrame.
    ValueError
        A required column missing, an empty table.
    """
    require_columns(ts, ["x", "x_rate"], "literature_portrait")
    require_columns(poincare, ["x", "x_rate"], "literature_portrait")
    x, v = ts["x"].to_numpy(dtype=float), ts["x_rate"].to_numpy(dtype=float)
    if len(x) > max_phase_points:
        x, v = x[:max_phase_points], v[:max_phase_points]
    px, pv = poincare["x"].to_numpy(dtype=float), poincare["x_rate"].to_numpy(dtype=float)
    with style():
        fig = new_figure(figsize=(WIDTH_IN, 3.3), layout="constrained")
        a, b = fig.subplots(1, 2, gridspec_kw={"width_ratios": [1.15, 1.0]})
        a.plot(x, v, color="0.62", lw=0.3, label=f"trajectory (first {len(px) and round(len(x) * len(px) / len(ts))} periods)")
        a.plot(px, pv, ls="none", marker="o", ms=1.2, mfc="k", mec="none", label="Poincaré points")
        b.plot(px, pv, ls="none", marker="o", ms=1.0, mfc="k", mec="none")
        for ax in (a, b):
            ax.axvline(1.0, color="0.4", ls="--", lw=0.6, zorder=0)
            ax.axvline(-1.0, color="0.4", ls="--", lw=0.6, zorder=0)
            ax.set_xlabel("x = δ/b (–)")
        a.set_ylabel("dx/dτ (–)")
        b.set_ylabel("dx/dτ (–)")
        a.set_title(f"(a) phase portrait, Ω = {Omega:g}", loc="left")
        b.set_title(f"(b) Poincaré section ({len(px)} points)", loc="left")
        a.legend(loc="upper left", markerscale=3)
        if title:
            fig.suptitle(title)
    return fig


def literature_km_var(df: pd.DataFrame, *, title: str | None = None) -> Figure:
    """The paper's pair over input speed for several km_var: DTE amplitude (µm) and λ₁ (1/s).

    Parameters
    ----------
    df : pandas.DataFrame
        The speed sweeps: columns ``speed_rpm`` (rpm), ``km_var`` (–), ``dte_amp_m`` (m) and
        ``lle_per_s`` (1/s); optional ``status`` (ok cases only are drawn).
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        On its own house-style Agg canvas (:func:`new_figure`); save it with :func:`save`.

    Raises
    ------
    TypeError
        A table that is not a pandas DataFrame.
    ValueError
        A required column missing, an empty table.
    """
    require_columns(df, ["speed_rpm", "km_var", "dte_amp_m", "lle_per_s"], "literature_km_var")
    with style():
        fig = new_figure(figsize=(WIDTH_IN, 4.2), layout="constrained")
        a, b = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [1.6, 1.0]})
        for i, (kv, g) in enumerate(sorted(df.groupby("km_var"), key=lambda t: t[0])):
            g = g.sort_values("speed_rpm")
            ok = ok_rows(g)
            c = _KMVAR_COLORS[i % len(_KMVAR_COLORS)]
            ls = "-" if i == 0 else ("--" if i % 2 else "-.")
            a.plot(g["speed_rpm"][ok], g["dte_amp_m"][ok] * 1e6, color=c, ls=ls, lw=0.9,
                       label=f"km_var = {kv:g}")
            b.plot(g["speed_rpm"][ok], g["lle_per_s"][ok], color=c, ls=ls, lw=0.9)
        b.axhline(0.0, color="0.3", lw=0.6, zorder=0)
        a.set_ylabel("DTE amplitude (µm)")
        b.set_ylabel("λ₁ (1/s)")
        b.set_xlabel("input speed $n_1$ (rpm)")
        a.grid(True, which="major", lw=0.3, alpha=0.5)
        fig.legend(loc="outside upper center", ncol=min(6, df["km_var"].nunique()))
        if title:
            fig.suptitle(title)
    return fig


def literature_continuation(branches: pd.DataFrame, bifurcations: pd.DataFrame, *, basins_Omega: float | None = None,
                            title: str | None = None) -> Figure:
    """The literature pair's continued periodic orbits against Ω.

    The literature pair's periodic orbits against Ω: x_max and x_min (δ/b) of every continued
    branch, stable solid, unstable dashed, bifurcations as symbols; the hysteresis loop between
    folds (two stable orbits) shaded, the Ω of the basin plot dotted.

    Parameters
    ----------
    branches : pandas.DataFrame
        The branch table in Ω: columns ``branch``, ``period``, ``point``, ``value`` (Ω), ``stable``,
        ``dte_min_m``, ``dte_max_m`` and ``backlash_m`` (m), and ``run`` and ``window`` (the
        coexistence shading, :func:`gearstudy.analysis.claims.coexistence`).
    bifurcations : pandas.DataFrame or None
        Columns ``type``, ``value``, ``dte_min_m``, ``dte_max_m``.
    basins_Omega : float, optional
        The Ω of the basin plot (a dash-dotted line).
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        On its own house-style Agg canvas (:func:`new_figure`); save it with :func:`save`.

    Raises
    ------
    TypeError
        A table that is not a pandas DataFrame.
    ValueError
        A required column missing, an empty table.
    """
    require_columns(branches, ["branch", "period", "point", "value", "stable", "dte_min_m", "dte_max_m", "backlash_m"],
             "literature_continuation")
    from gearstudy.analysis.claims import coexistence

    b = float(branches["backlash_m"].iloc[0])
    with style():
        fig = new_figure(figsize=(WIDTH_IN, 3.9), layout="constrained")
        ax = fig.add_subplot()
        co = coexistence(branches)
        handles_extra = []
        if len(co):
            ax.axvspan(co["value"].min(), co["value"].max(), color="#F0E442", alpha=0.35, lw=0, zorder=0)
            handles_extra.append(Patch(color="#F0E442", alpha=0.35, label="coexisting stable orbits"))
        periods = draw_branches(ax, branches, 1.0 / b)
        types = draw_bifurcations(ax, bifurcations, b, 1.0 / b) if bifurcations is not None else set()
        for sgn in (1, -1):
            ax.axhline(sgn, color="0.55", lw=0.7, ls=":", zorder=1)
        if basins_Omega is not None:
            ax.axvline(basins_Omega, color="0.3", lw=0.8, ls="-.", zorder=2)
            handles_extra.append(Line2D([], [], color="0.3", lw=0.8, ls="-.", label=f"basins at Ω = {tick_text(basins_Omega)}"))
        ax.set_xlim(branches["value"].min(), branches["value"].max())
        pad_ylim(ax, np.r_[branches["dte_min_m"].to_numpy(float), branches["dte_max_m"].to_numpy(float), b, 0.0] / b)
        ax.set_xlabel("frequency ratio Ω = ω/ω$_n$ (–)")
        ax.set_ylabel("x$_{max}$, x$_{min}$ = δ/b (–)")
        handles = bifurcation_handles(types, periods, handles_extra)
        handles[-1] = Line2D([], [], color="0.55", lw=0.7, ls=":", label="x = ±1 (δ = ±b)")
        fig.legend(handles=handles, loc="outside upper center", ncol=5, handlelength=2.0, columnspacing=1.2)
        if title:
            fig.suptitle(title)
    return fig


def literature_basins(basins: pd.DataFrame, *, title: str | None = None) -> Figure:
    """Basins of attraction of the literature pair on the stroboscopic section.

    Basins of attraction on the stroboscopic section (x = δ/b, x' = δ'/(b ω_n)): each start
    coloured by the attractor it reaches (regime colours; grey: none within the time allowed),
    the fractions in the legend.

    Parameters
    ----------
    basins : pandas.DataFrame
        One row per start (stage ``literature-basins``): columns ``x``, ``x_rate`` (–), ``label``
        (attractor index, −1 none), ``attractor_regime``, ``attractor_period``; optional
        ``attractor_x``, ``attractor_x_rate`` (the attractors' section points, starred) and
        ``Omega``.
    title : str, optional
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        On its own house-style Agg canvas (:func:`new_figure`); save it with :func:`save`.

    Raises
    ------
    TypeError
        A table that is not a pandas DataFrame.
    ValueError
        A required column missing, an empty table, non-finite or repeated (x, x_rate) starts.
    """
    require_columns(basins, ["x", "x_rate", "label", "attractor_regime", "attractor_period"], "literature_basins")
    labels = sorted(set(int(v) for v in basins["label"]))
    frac = basins["label"].value_counts(normalize=True)
    palette = []
    names = []
    extra = ["#0072B2", "#CC79A7", "#F0E442", "#000000"]
    for k in labels:
        sel = basins[basins["label"] == k].iloc[0]
        if k < 0:
            palette.append(NOT_OK_COLOR)
            names.append(f"no attractor reached: {100 * frac[k]:.1f} %")
            continue
        reg = str(sel["attractor_regime"])
        color = REGIME_COLORS.get(reg, extra[k % len(extra)])
        if color in palette:
            color = extra[k % len(extra)]
        palette.append(color)
        names.append(f"{REGIME_LABELS.get(reg, reg)} (period {int(sel['attractor_period'])}): {100 * frac[k]:.1f} %")
    code = {k: i for i, k in enumerate(labels)}
    with style():
        g = grid_cells(basins.assign(xv=basins["x"], yv=basins["x_rate"]), "xv", "yv", "literature_basins")
        fig = new_figure(figsize=(WIDTH_IN * 0.78, 3.8), layout="constrained")
        ax = fig.add_subplot()
        z = np.full(g["idx"].shape, np.nan)
        have = g["idx"] >= 0
        z[have] = [code[int(v)] for v in basins["label"].to_numpy()[g["idx"][have]]]
        cmap = ListedColormap(palette)
        norm = BoundaryNorm(np.arange(-0.5, len(palette) + 0.5), len(palette))
        ax.pcolormesh(g["xe"], g["ye"], z, cmap=cmap, norm=norm, linewidth=0, rasterized=True)
        for sgn in (1, -1):
            ax.axvline(sgn, color="0.2", lw=0.6, ls=":")
        if {"attractor_x", "attractor_x_rate"} <= set(basins.columns):
            att = basins[basins["label"] >= 0].drop_duplicates("label")
            ax.plot(att["attractor_x"], att["attractor_x_rate"], ls="none", marker="*", ms=9, mfc="white",
                    mec="0.1", mew=0.7, zorder=4)
            names.append("attractor (section point)")
        ax.set_xlabel("x = δ/b at t = 0 (–)")
        ax.set_ylabel("x' = δ'/(b ω$_n$) at t = 0 (–)")
        om = basins["Omega"].iloc[0] if "Omega" in basins.columns else None
        handles = [Patch(color=c, label=n) for c, n in zip(palette, names)]
        if len(names) > len(palette):
            handles.append(Line2D([], [], ls="none", marker="*", ms=9, mfc="white", mec="0.1", mew=0.7, label=names[-1]))
        fig.legend(handles=handles, loc="outside upper center", ncol=2 if len(handles) > 2 else len(handles),
                   title=f"attractor reached (Ω = {tick_text(om)})" if om is not None else "attractor reached")
        if title:
            fig.suptitle(title)
    return fig
