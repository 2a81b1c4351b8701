"""Sweeps and families of cases: speed regimes, the up/down bifurcation diagram, amplitude vs
backlash per damping level, the transient's convergence, and the mesh-stiffness wave (km_var) at
the figure cases."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from gearstudy.core.vocabulary import REGIME_LABELS, REGIMES
from gearstudy.plots.helpers import (
    as_list,
    cell_edges,
    column_axis,
    distinct_points,
    ok_rows,
    pad_ylim,
    regime_codes,
    regime_handles,
    require_columns,
    tick_text,
)
from gearstudy.plots.style import (
    DOWN_COLOR,
    NOT_OK_COLOR,
    NOT_OK_HATCH,
    NOT_OK_LABEL,
    REGIME_COLORS,
    UP_COLOR,
    WIDTH_IN,
    new_figure,
    style,
)

# --------------------------------------------------------------------------------------------
# speed sweep
# --------------------------------------------------------------------------------------------


def speed_regimes(speed_cases: pd.DataFrame, *, title: str | None = None) -> Figure:
    """DTE amplitude and regime vs input speed, one row per backlash value.

    Each row: background bands coloured by the regime of each speed (extending half-way to the
    neighbouring speeds), and ``dte_amp_m`` (µm) vs ``speed_rpm`` as a black line with markers
    filled in the regime colour. Cases with ``status != "ok"`` get a grey hatched band and a grey
    cross. Rows share the speed axis; when ``mesh_hz`` is present the top axis shows the mesh
    frequency. The legend always lists the four regimes.

    Parameters
    ----------
    speed_cases : pandas.DataFrame
        The speed grid: columns ``speed_rpm`` (rpm), ``backlash_m`` (m), ``regime`` and
        ``dte_amp_m`` (m); optional ``status`` and ``mesh_hz`` (Hz; the top axis when proportional to
        the speed).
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
        A required column missing, an empty table, an ok row whose regime is not one of REGIMES.
    """
    require_columns(speed_cases, ["speed_rpm", "backlash_m", "regime", "dte_amp_m"], "speed_regimes")
    df = speed_cases.sort_values(["backlash_m", "speed_rpm"], kind="mergesort").reset_index(drop=True)
    codes = regime_codes(df, "speed_regimes")
    bvals = np.unique(df["backlash_m"].to_numpy(dtype=float))
    nrow = bvals.size
    with style():
        fig = new_figure(figsize=(WIDTH_IN, 0.5 + 1.45 * nrow), layout="constrained")
        axes = np.atleast_1d(fig.subplots(nrow, 1, sharex=True, squeeze=False)[:, 0])
        for r, (ax, b) in enumerate(zip(axes, bvals)):
            sub = np.flatnonzero(df["backlash_m"].to_numpy(dtype=float) == b)
            n = df["speed_rpm"].to_numpy(dtype=float)[sub]
            amp = df["dte_amp_m"].to_numpy(dtype=float)[sub] * 1e6
            c = codes[sub]
            e = cell_edges(n, False) if n.size > 1 else np.array([n[0] - 1, n[0] + 1])
            for i in range(n.size):
                if c[i] >= 0:
                    ax.axvspan(e[i], e[i + 1], color=REGIME_COLORS[REGIMES[c[i]]], alpha=0.28, lw=0, zorder=0)
                else:
                    ax.axvspan(e[i], e[i + 1], facecolor=NOT_OK_COLOR, edgecolor="0.55",
                               hatch=NOT_OK_HATCH, lw=0, zorder=0)
            okm = c >= 0
            ax.plot(n, np.where(okm, amp, np.nan), color="0.15", lw=0.8, zorder=2)
            if okm.any():
                ax.scatter(n[okm], amp[okm], s=14, c=[REGIME_COLORS[REGIMES[k]] for k in c[okm]],
                           edgecolors="0.15", linewidths=0.5, zorder=3)
            bad = ~okm & np.isfinite(amp)
            if bad.any():
                ax.plot(n[bad], amp[bad], ls="none", marker="X", ms=6, mfc=NOT_OK_COLOR, mec="0.3",
                        mew=0.6, zorder=3)
            ax.set_xlim(e[0], e[-1])
            finite = amp[np.isfinite(amp)]
            if finite.size:
                ax.set_ylim(0, 1.15 * finite.max() if finite.max() > 0 else 1.0)
            # facet label in the right margin, clear of data and of the top mesh-frequency axis
            ax.annotate(f"b = {tick_text(b * 1e6)} µm", xy=(1.0, 0.5), xycoords="axes fraction",
                        xytext=(4, 0), textcoords="offset points", rotation=270, ha="left",
                        va="center", fontsize=7.5, annotation_clip=False)
            if r < nrow - 1:
                ax.tick_params(labelbottom=False)
        axes[-1].set_xlabel(column_axis("speed_rpm")[0])
        fig.supylabel("DTE amplitude (µm)", fontsize=8)
        if "mesh_hz" in df.columns:
            ratio = df["mesh_hz"].to_numpy(dtype=float) / df["speed_rpm"].to_numpy(dtype=float)
            if np.all(np.isfinite(ratio)) and np.allclose(ratio, ratio[0], rtol=1e-9):
                k = float(ratio[0])
                sec = axes[0].secondary_xaxis("top", functions=(lambda x: x * k, lambda f: f / k))
                sec.set_xlabel("mesh frequency (Hz)")
        fig.legend(handles=regime_handles(), loc="outside upper center", ncol=5, handlelength=1.4,
                   handleheight=1.0, columnspacing=1.2)
        if title:
            fig.suptitle(title)
    return fig


# --------------------------------------------------------------------------------------------
# bifurcation sweep
# --------------------------------------------------------------------------------------------


def bifurcation(sweep: pd.DataFrame, param_label: str | None = None, *, x_scale: float | None = None,
                title: str | None = None) -> Figure:
    """Bifurcation diagram of a continuation sweep, up and down.

    Top: stroboscopic δ (µm) — every value of ``poincare_dte_m`` (a list per row; JSON or
    space/comma separated strings are accepted too) — vs the swept value; up sweep blue dots,
    down sweep orange open circles, so coexisting branches (hysteresis) show in two colours.
    When a ``backlash_m`` column exists, ±b (µm) is drawn dashed. Bottom: ``lle_per_s`` vs the
    swept value with the same colours and a zero line. Rows with ``status != "ok"`` are marked
    by thin grey vertical lines.

    The x values are ``value * x_scale``; by default ``x_scale`` is 1e6 when the swept parameter
    (column ``sweep``) ends in ``_m`` (metres shown in µm) and 1 otherwise. ``param_label``
    defaults to a label derived from the parameter name; pass one in the displayed units.

    Parameters
    ----------
    sweep : pandas.DataFrame
        One sweep (:func:`gearstudy.analysis.bifurcation.sweep`): columns ``value``, ``direction``
        (``up``/``down``), ``poincare_dte_m`` (m, list per row) and ``lle_per_s`` (1/s); optional
        ``sweep`` (one parameter name), ``backlash_m`` (m) and ``status``.
    param_label : str, optional
        The x-axis label, in the displayed units.
    x_scale : float, optional
        Display scale of ``value`` (default 1e6 for a parameter in metres, else 1).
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
        A required column missing, an empty table, a direction other than up or down, several sweeps
        in one table.
    """
    require_columns(sweep, ["value", "direction", "poincare_dte_m", "lle_per_s"], "bifurcation")
    dirs = set(sweep["direction"].astype(object))
    if not dirs <= {"up", "down"}:
        raise ValueError(f"bifurcation: direction must be 'up' or 'down', got {sorted(map(str, dirs - {'up', 'down'}))}")
    pname = None
    if "sweep" in sweep.columns:
        names = pd.unique(sweep["sweep"].astype(object))
        if len(names) > 1:
            raise ValueError(f"bifurcation: table holds several sweeps {list(names)}; pass one")
        pname = str(names[0])
    auto_label, auto_scale = column_axis(pname) if pname else ("swept value", 1.0)
    xs = auto_scale if x_scale is None else float(x_scale)
    label = param_label if param_label is not None else auto_label
    ok = ok_rows(sweep)
    val = sweep["value"].to_numpy(dtype=float) * xs
    dirn = sweep["direction"].astype(object).to_numpy()
    lle = sweep["lle_per_s"].to_numpy(dtype=float)
    sty = {
        "up": dict(color=UP_COLOR, marker="o", ms=1.8, mfc=UP_COLOR, mec="none", label="sweep up"),
        "down": dict(color=DOWN_COLOR, marker="o", ms=3.6, mfc="none", mec=DOWN_COLOR, mew=0.5,
                     label="sweep down"),
    }
    with style():
        fig = new_figure(figsize=(WIDTH_IN, 4.6), layout="constrained")
        ax1, ax2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [2.2, 1.0]})
        order = ["down", "up"]  # up drawn last: small filled dots inside the open circles
        all_y = []
        for d in order:
            m = (dirn == d) & ok
            if not m.any():
                continue
            xs_pts, ys_pts = [], []
            for xv, pv in zip(val[m], sweep["poincare_dte_m"].to_numpy(dtype=object)[m]):
                p = distinct_points(as_list(pv) * 1e6)
                xs_pts.append(np.full(p.size, xv))
                ys_pts.append(p)
            xp = np.concatenate(xs_pts) if xs_pts else np.empty(0)
            yp = np.concatenate(ys_pts) if ys_pts else np.empty(0)
            all_y.append(yp)
            s = dict(sty[d])
            ax1.plot(xp, yp, ls="none", rasterized=False, **{k: v for k, v in s.items() if k != "color"})
            srt = np.argsort(val[m], kind="mergesort")
            ax2.plot(val[m][srt], lle[m][srt], color=s["color"], lw=0.8,
                     marker="^" if d == "up" else "v", ms=3.0, mfc=s["color"] if d == "up" else "none",
                     mec=s["color"], mew=0.6, label=s["label"])
        if "backlash_m" in sweep.columns:
            bb = sweep[["value", "backlash_m"]].drop_duplicates().sort_values("value", kind="mergesort")
            bx = bb["value"].to_numpy(dtype=float) * xs
            by = bb["backlash_m"].to_numpy(dtype=float) * 1e6
            for sgn, lab in ((1, "±b"), (-1, None)):
                ax1.plot(bx, sgn * by, color="0.4", ls="--", lw=0.7, label=lab, zorder=0)
        ally = np.concatenate(all_y) if all_y else np.empty(0)
        ally = ally[np.isfinite(ally)]
        if ally.size:  # y range from the points only, so a large ±b does not squash them
            pad_ylim(ax1, ally, frac=0.06)
        for xv in np.unique(val[~ok]):
            for ax in (ax1, ax2):
                ax.axvline(xv, color="0.7", lw=0.5, zorder=0)
        ax2.axhline(0.0, color="0.3", lw=0.7, zorder=0)
        ax1.set_ylabel("stroboscopic δ (µm)")
        ax2.set_ylabel("λ₁ (1/s)")
        ax2.set_xlabel(label)
        handles = [Line2D([], [], ls="none", **{k: v for k, v in sty[d].items() if k != "color"}) for d in ("up", "down")]
        for h in handles:
            h.set_markersize(4.5)
        if "backlash_m" in sweep.columns:
            handles.append(Line2D([], [], color="0.4", ls="--", lw=0.7, label="±b"))
        if (~ok).any():
            handles.append(Line2D([], [], color="0.7", lw=0.8, label=NOT_OK_LABEL))
        fig.legend(handles=handles, loc="outside upper center", ncol=len(handles), handlelength=1.6)
        ax1.margins(x=0.01)
        if title:
            fig.suptitle(title)
    return fig


# --------------------------------------------------------------------------------------------
# amplitude vs backlash
# --------------------------------------------------------------------------------------------


_LEVEL_STYLES = [("-", "o"), ("--", "s"), (":", "D"), ("-.", "^"), ((0, (5, 1, 1, 1, 1, 1)), "v"),
                 ((0, (1, 1)), "P")]
_LEVEL_GREYS = ["0.0", "0.25", "0.45", "0.6", "0.35", "0.15"]


def amplitude_vs_backlash(cases: pd.DataFrame, by: str | None = None, *, title: str | None = None) -> Figure:
    """DTE amplitude ``dte_amp_m`` (µm) vs backlash (µm), one line per damping level.

    ``by`` is the column that distinguishes the lines; default ``damping_scale`` if present
    and taking several values, else ``cm``. Lines are black/grey with distinct dash patterns and
    marker shapes; markers are filled with the regime colour (four fixed colours, grey cross for
    ``status != "ok"``; lines join the ok cases only). Legends outside the axes: regimes on top
    (always all four), damping levels on the right.

    Parameters
    ----------
    cases : pandas.DataFrame
        The case grid: columns ``backlash_m`` (m), ``dte_amp_m`` (m), ``regime`` and ``by`` (or
        ``cm``/``damping_scale``); optional ``status``.
    by : str, optional
        The column of the damping levels.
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
        A required column missing, an empty table, no ``cm`` or ``damping_scale`` column (``by`` not
        given), an ok row whose regime is not one of REGIMES.
    """
    require_columns(cases, ["backlash_m", "dte_amp_m", "regime"], "amplitude_vs_backlash")
    if by is None:
        if "damping_scale" in cases.columns and cases["damping_scale"].nunique() > 1:
            by = "damping_scale"
        elif "cm" in cases.columns:
            by = "cm"
        elif "damping_scale" in cases.columns:
            by = "damping_scale"
        else:
            raise ValueError("amplitude_vs_backlash: need a 'cm' or 'damping_scale' column (or pass by=)")
    require_columns(cases, [by], "amplitude_vs_backlash")
    df = cases.sort_values([by, "backlash_m"], kind="mergesort").reset_index(drop=True)
    codes = regime_codes(df, "amplitude_vs_backlash")
    levels = np.unique(df[by].to_numpy(dtype=float))
    with style():
        fig = new_figure(figsize=(WIDTH_IN, 3.3), layout="constrained")
        ax = fig.add_subplot()
        lev_handles = []
        for j, lv in enumerate(levels):
            ls, mk = _LEVEL_STYLES[j % len(_LEVEL_STYLES)]
            col = _LEVEL_GREYS[j % len(_LEVEL_GREYS)]
            sub = np.flatnonzero(df[by].to_numpy(dtype=float) == lv)
            bx = df["backlash_m"].to_numpy(dtype=float)[sub] * 1e6
            amp = df["dte_amp_m"].to_numpy(dtype=float)[sub] * 1e6
            c = codes[sub]
            okm = c >= 0
            ax.plot(bx[okm], amp[okm], color=col, ls=ls, lw=1.0, zorder=2)  # through ok cases only
            if okm.any():
                ax.scatter(bx[okm], amp[okm], marker=mk, s=22, c=[REGIME_COLORS[REGIMES[k]] for k in c[okm]],
                           edgecolors=col, linewidths=0.6, zorder=3)
            bad = ~okm & np.isfinite(amp)
            if bad.any():
                ax.plot(bx[bad], amp[bad], ls="none", marker="X", ms=6, mfc=NOT_OK_COLOR, mec="0.3", mew=0.6, zorder=3)
            lab = f"$c_m$ = {tick_text(lv)} N·s/m" if by == "cm" else (
                f"damping × {tick_text(lv)}" if by == "damping_scale" else f"{by} = {tick_text(lv)}")
            lev_handles.append(Line2D([], [], color=col, ls=ls, marker=mk, mfc="white", mec=col, label=lab))
        ax.set_xlabel(column_axis("backlash_m")[0])
        ax.set_ylabel("DTE amplitude (µm)")
        ax.set_ylim(bottom=0)
        ax.grid(True)
        fig.legend(handles=lev_handles, loc="outside right upper", title="damping", alignment="left")
        # regime legend above the axes (an axes legend, so it is centred on the axes, not the figure)
        ax.legend(handles=regime_handles(marker=True), loc="lower center", bbox_to_anchor=(0.5, 1.0),
                  ncol=5, handletextpad=0.3, columnspacing=0.9, borderaxespad=0.3)
        if title:
            ax.set_title(title, loc="left")
    return fig


# --------------------------------------------------------------------------------------------
# convergence of the transient
# --------------------------------------------------------------------------------------------


def convergence(histories: dict) -> Figure:
    """The approach from rest to the steady orbit, one line per case.

    The approach from rest to the steady orbit: distance of the section points from the orbit's
    (m on the line of action) vs time, one line per case; the slope is the largest Floquet exponent.

    Built outside the house style's context (matplotlib's default fonts and sizes; the house
    style applies when it is saved), as it always was.

    Parameters
    ----------
    histories : dict
        Case name → DataFrame(t_s, residual_m) (s, m; the figure cases' ``convergence`` tables,
        :func:`gearstudy.dynamics.solver.approach_history`).

    Returns
    -------
    matplotlib.figure.Figure
        On its own house-style Agg canvas (:func:`new_figure`); save it with :func:`save`.
    """
    # Built outside ``style()``, as it always was (the module's old ``_style()`` call here was never
    # entered, so it did nothing): matplotlib's default fonts and sizes at creation, the house
    # style only at save time. Wrapping it in ``with style():`` would change the figure
    # (10 pt → 8 pt text, other tick widths), so that is left to a deliberate change.
    fig = new_figure(figsize=(WIDTH_IN * 0.72, 2.6))
    ax = fig.add_subplot(1, 1, 1)
    for name, df in histories.items():
        ax.semilogy(df["t_s"], np.maximum(df["residual_m"], 1e-300), lw=1.0, label=name)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("distance from the orbit (m)")
    ax.grid(True, which="major", lw=0.3, alpha=0.5)
    ax.legend(frameon=False, fontsize="small")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------------------------------
# the mesh-stiffness wave at the figure cases
# --------------------------------------------------------------------------------------------


def km_var_cases(df: pd.DataFrame, *, title: str | None = None) -> Figure:
    """The DTE range against km_var at each figure case.

    The mesh-stiffness wave at the figure cases: DTE min…max (µm, bar) against km_var, one
    panel per figure case, markers coloured by the contact regime; ±b dashed.

    Parameters
    ----------
    df : pandas.DataFrame
        The km_var cases (:func:`gearstudy.analysis.rows.km_var_rows`): columns ``figure``,
        ``backlash_m`` (m), ``km_var`` (–), ``dte_min_m``, ``dte_max_m`` (m) and ``regime``;
        optional ``status``.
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
    require_columns(df, ["figure", "backlash_m", "km_var", "dte_min_m", "dte_max_m", "regime"], "km_var_cases")
    figs = list(pd.unique(df["figure"].astype(object)))
    with style():
        fig = new_figure(figsize=(WIDTH_IN, 2.5), layout="constrained")
        axes = np.atleast_1d(fig.subplots(1, len(figs), sharey=False))
        for ax, name in zip(axes, figs):
            g = df[df["figure"] == name].sort_values("km_var")
            ok = ok_rows(g)
            k = g["km_var"].to_numpy(dtype=float)
            lo, hi = g["dte_min_m"].to_numpy(dtype=float) * 1e6, g["dte_max_m"].to_numpy(dtype=float) * 1e6
            b = float(g["backlash_m"].iloc[0]) * 1e6
            ax.vlines(k[ok], lo[ok], hi[ok], color="0.3", lw=1.2)
            for kk, l, h, r, good in zip(k, lo, hi, g["regime"], ok):
                c = REGIME_COLORS.get(r, NOT_OK_COLOR) if good else NOT_OK_COLOR
                ax.plot([kk, kk], [l, h], ls="none", marker="o", ms=4, mfc=c, mec="0.2", mew=0.5)
            for sgn in (1, -1):
                ax.axhline(sgn * b, color="0.4", ls="--", lw=0.6, zorder=0)
            ax.set_title(f"{name}: b = {b:g} µm", loc="left")
            ax.set_xlabel("km_var (–)")
            ax.set_xticks(k)
            ax.margins(x=0.2)
        axes[0].set_ylabel("DTE δ, min … max (µm)")
        handles = [Patch(color=REGIME_COLORS[r], label=REGIME_LABELS[r]) for r in REGIMES]
        handles.append(Line2D([], [], color="0.4", ls="--", lw=0.6, label="±b"))
        fig.legend(handles=handles, loc="outside upper center", ncol=len(handles))
        if title:
            fig.suptitle(title)
    return fig
