"""Periodic orbits (issue 13): frequency response of the continued orbits with their bifurcations,
and the regime atlas over speed × backlash with the speeds where the figure values differ."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from gearstudy.analysis.claims import three_states
from gearstudy.core.vocabulary import REGIME_LABELS, REGIMES
from gearstudy.plots.helpers import cell_edges, column_axis, grid_cells, regime_codes, require_columns, tick_text
from gearstudy.plots.style import NOT_OK_COLOR, REGIME_COLORS, WIDTH_IN, new_figure, style

#: Marker per bifurcation type (continuation tables), in legend order.
BIFURCATION_MARKERS = {
    "fold": dict(marker="s", ms=5.0, mfc="#D55E00", mec="0.1", mew=0.5, label="fold"),
    "period-doubling": dict(marker="^", ms=5.5, mfc="#0072B2", mec="0.1", mew=0.5, label="period doubling"),
    "neimark-sacker": dict(marker="D", ms=4.5, mfc="#CC79A7", mec="0.1", mew=0.5, label="Neimark–Sacker"),
    "grazing": dict(marker="o", ms=5.0, mfc="white", mec="0.1", mew=0.8, label="grazing"),
}
_BRANCH_COLORS = {1: "0.05", 2: "#0072B2", 4: "#009E73", 8: "#CC79A7"}


def _runs_of(mask: np.ndarray):
    """(start, stop) index pairs of the maximal runs of equal values of a boolean array; each run
    shares its end point with the next, so the drawn line has no gaps."""
    out, start = [], 0
    for i in range(1, len(mask) + 1):
        if i == len(mask) or mask[i] != mask[start]:
            out.append((start, min(i + 1, len(mask)), bool(mask[start])))
            start = i
    return out


def draw_branches(ax, branches: pd.DataFrame, scale: float, xscale: float = 1.0):
    """DTE max and min of every branch: stable solid, unstable dashed, coloured by period."""
    periods = set()
    for _, br in branches.groupby("branch", sort=True):
        br = br.sort_values("point")
        v = br["value"].to_numpy(float) * xscale
        st = br["stable"].to_numpy(bool)
        k = int(br["period"].iloc[0])
        periods.add(k)
        color = _BRANCH_COLORS.get(k, "#E69F00")
        for col in ("dte_max_m", "dte_min_m"):
            y = br[col].to_numpy(float) * scale
            for a, b, stable in _runs_of(st):
                ax.plot(v[a:b], y[a:b], color=color, lw=1.1 if stable else 0.9, ls="-" if stable else (0, (3, 2)),
                        zorder=3)
    return periods


def draw_bifurcations(ax, bifs: pd.DataFrame, backlash: float, scale: float, xscale: float = 1.0):
    """Symbols per type: folds, doublings and Neimark–Sacker points on both extremes, grazings on
    the extremum that touches ±b."""
    types = set()
    for row in bifs.itertuples():
        sty = BIFURCATION_MARKERS.get(row.type)
        if sty is None:
            continue
        types.add(row.type)
        sty = {k: v for k, v in sty.items() if k != "label"}
        x = row.value * xscale
        if row.type == "grazing":
            ext = min((row.dte_min_m, row.dte_max_m), key=lambda d: min(abs(d - backlash), abs(d + backlash)))
            ax.plot([x], [ext * scale], ls="none", zorder=5, **sty)
        else:
            ax.plot([x, x], [row.dte_min_m * scale, row.dte_max_m * scale], ls="none", zorder=5, **sty)
    return types


def bifurcation_handles(types, periods, validation=()):
    handles = [Line2D([], [], color="0.05", lw=1.1, label="stable"),
               Line2D([], [], color="0.05", lw=0.9, ls=(0, (3, 2)), label="unstable")]
    handles += [Line2D([], [], color=_BRANCH_COLORS.get(k, "#E69F00"), lw=1.1, label=f"period {k}")
                for k in sorted(periods) if k != 1]
    handles += [Line2D([], [], ls="none", **BIFURCATION_MARKERS[t]) for t in BIFURCATION_MARKERS if t in types]
    handles += list(validation)
    handles.append(Line2D([], [], color="0.55", lw=0.7, ls=":", label="δ = ±b"))
    return handles


def frequency_response(branches: pd.DataFrame, bifurcations: pd.DataFrame, *, window: int = 0,
                       speed: pd.DataFrame | None = None, sweep: pd.DataFrame | None = None,
                       title: str | None = None) -> Figure:
    """Frequency-response diagram of the continued periodic orbits.

    Frequency-response diagram of continued periodic orbits: DTE maximum and minimum (µm) against
    input speed, one panel per backlash value of the continuation window ``window``.

    Stable orbits solid, unstable dashed (coloured by period), bifurcations as symbols per type
    (:data:`BIFURCATION_MARKERS`), ±b dotted. Validation: brute-force points of the speed grid
    (``speed`` table, open circles) and of the up/down speed sweep (``sweep``, + and ×) at the same
    backlash inside the window.

    Parameters
    ----------
    branches : pandas.DataFrame
        The branch table: columns ``window``, ``backlash_m`` (m), ``branch``, ``period``, ``point``,
        ``value`` (speed, rpm), ``stable``, ``dte_min_m`` and ``dte_max_m`` (m).
    bifurcations : pandas.DataFrame or None
        The bifurcation table: columns ``window``, ``backlash_m``, ``type``, ``value``,
        ``dte_min_m``, ``dte_max_m``; None or empty: no symbols.
    window : int
        The continuation window drawn.
    speed : pandas.DataFrame, optional
        The speed grid (columns ``speed_rpm``, ``backlash_m``, ``status``, ``dte_min_m``,
        ``dte_max_m``).
    sweep : pandas.DataFrame, optional
        The up/down speed sweep (columns ``value``, ``backlash_m``, ``status``, ``direction``,
        ``dte_min_m``, ``dte_max_m``).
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
        A required column missing, an empty table, no branch points in ``window``.
    """
    require_columns(branches, ["window", "backlash_m", "branch", "period", "point", "value", "stable",
                        "dte_min_m", "dte_max_m"], "frequency_response")
    br = branches[branches["window"] == window]
    if not len(br):
        raise ValueError(f"frequency_response: no branch points in window {window}")
    bf = bifurcations[bifurcations["window"] == window] if bifurcations is not None and len(bifurcations) else None
    bvals = list(dict.fromkeys(br["backlash_m"].to_numpy(float)))
    lo, hi = br["value"].min(), br["value"].max()
    with style():
        fig = new_figure(figsize=(WIDTH_IN, 0.9 + 1.75 * len(bvals)), layout="constrained")
        axes = np.atleast_1d(fig.subplots(len(bvals), 1, sharex=True, squeeze=False)[:, 0])
        types, periods, val_handles = set(), set(), {}
        for ax, b in zip(axes, bvals):
            sub = br[br["backlash_m"] == b]
            periods |= draw_branches(ax, sub, 1e6)
            if bf is not None:
                types |= draw_bifurcations(ax, bf[bf["backlash_m"] == b], b, 1e6)
            if speed is not None and len(speed):
                s = speed[np.isclose(speed["backlash_m"], b, rtol=1e-9, atol=0) & speed["speed_rpm"].between(lo, hi)
                          & (speed["status"] == "ok")]
                if len(s):
                    for col in ("dte_max_m", "dte_min_m"):
                        ax.plot(s["speed_rpm"], s[col] * 1e6, ls="none", marker="o", ms=4.2, mfc="none",
                                mec="#E69F00", mew=0.8, zorder=4)
                    val_handles["speed"] = Line2D([], [], ls="none", marker="o", ms=4.2, mfc="none", mec="#E69F00",
                                                  mew=0.8, label="brute force (speed grid)")
            if sweep is not None and len(sweep) and "backlash_m" in sweep.columns:
                s = sweep[np.isclose(sweep["backlash_m"], b, rtol=1e-9, atol=0) & sweep["value"].between(lo, hi)
                          & (sweep["status"] == "ok")]
                for d, mk in (("up", "+"), ("down", "x")):
                    sd = s[s["direction"] == d]
                    if len(sd):
                        for col in ("dte_max_m", "dte_min_m"):
                            ax.plot(sd["value"], sd[col] * 1e6, ls="none", marker=mk, ms=4.0, color="#56B4E9",
                                    mew=0.8, zorder=4)
                        val_handles[d] = Line2D([], [], ls="none", marker=mk, ms=4.0, color="#56B4E9", mew=0.8,
                                                label=f"brute force (sweep {d})")
            for sgn in (1, -1):
                ax.axhline(sgn * b * 1e6, color="0.55", lw=0.7, ls=":", zorder=1)
            ax.set_xlim(lo, hi)
            ax.annotate(f"b = {tick_text(b * 1e6)} µm", xy=(1.0, 0.5), xycoords="axes fraction", xytext=(4, 0),
                        textcoords="offset points", rotation=270, ha="left", va="center", fontsize=7.5,
                        annotation_clip=False)
        axes[-1].set_xlabel(column_axis("speed_rpm")[0])
        fig.supylabel("DTE extremes δ$_{max}$, δ$_{min}$ (µm)", fontsize=8)
        fig.legend(handles=bifurcation_handles(types, periods, val_handles.values()), loc="outside upper center",
                   ncol=5, handlelength=2.0, columnspacing=1.2)
        if title:
            fig.suptitle(title)
    return fig


def regime_atlas(atlas: pd.DataFrame, figure_backlash: dict | None = None, *, speed_rpm: float | None = None,
                 title: str | None = None) -> Figure:
    """Regime atlas over speed × backlash, with its grazing boundaries.

    Regime over speed × backlash (colours of :data:`REGIME_COLORS`), the grazing boundaries as the
    zero contours of the margins δ_min − b (no-impact edge), δ_min + b (double-sided edge) and
    δ_max − b (no-contact edge), the figure backlash values as horizontal lines and, in a strip
    below, the speeds where the figure values have three different states (:func:`three_states`).

    Parameters
    ----------
    atlas : pandas.DataFrame
        The regime atlas (:func:`gearstudy.analysis.basins.regime_atlas`): columns ``speed_rpm``
        (rpm), ``backlash_m`` (m), ``regime``, ``margin_drive_m``, ``margin_back_m`` and
        ``margin_contact_m`` (m); optional ``status`` (not-ok cells grey).
    figure_backlash : dict, optional
        Figure label → backlash (m): the lines and the three-states strip.
    speed_rpm : float, optional
        The study's speed (rpm), drawn dash-dotted when inside the axis.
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
        A required column missing, an empty table, non-finite axis values, two rows in one grid
        cell, an ok row whose regime is not one of REGIMES.
    """
    require_columns(atlas, ["speed_rpm", "backlash_m", "regime", "margin_drive_m", "margin_back_m", "margin_contact_m"],
             "regime_atlas")
    figure_backlash = figure_backlash or {}
    with style():
        g = grid_cells(atlas, "speed_rpm", "backlash_m", "regime_atlas")
        fig = new_figure(figsize=(WIDTH_IN, 4.6), layout="constrained")
        ax, ax2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [1.0, 0.07]})
        if g["xe"][0] > 0 and g["xe"][-1] / g["xe"][0] >= 10:  # the resonances sit in the first decade
            ax.set_xscale("log")
            from matplotlib.ticker import FuncFormatter, LogLocator

            ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
            ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: tick_text(v)))
            ax.xaxis.set_minor_formatter(FuncFormatter(lambda v, _: ""))
        codes = regime_codes(atlas, "regime_atlas")
        z = np.full(g["idx"].shape, np.nan)
        have = g["idx"] >= 0
        z[have] = codes[g["idx"][have]]
        z[z < 0] = np.nan
        cmap = ListedColormap([REGIME_COLORS[r] for r in REGIMES]).with_extremes(bad=NOT_OK_COLOR)
        norm = BoundaryNorm(np.arange(-0.5, len(REGIMES) + 0.5), len(REGIMES))
        ax.pcolormesh(g["xe"], g["ye"], np.ma.masked_invalid(z), cmap=cmap, norm=norm, linewidth=0, rasterized=True,
                      zorder=1)
        styles = {"margin_drive_m": ("-", "δ$_{min}$ = +b (impacts begin)"),
                  "margin_back_m": ("--", "δ$_{min}$ = −b (back-side impacts)"),
                  "margin_contact_m": (":", "δ$_{max}$ = +b (teeth separate for good)")}
        handles = [Patch(color=REGIME_COLORS[r], label=REGIME_LABELS[r]) for r in REGIMES]
        for col, (ls, label) in styles.items():
            m = np.full(g["idx"].shape, np.nan)
            m[have] = atlas[col].to_numpy(float)[g["idx"][have]]
            if np.nanmin(m) < 0 < np.nanmax(m):
                ax.contour(g["xc"], g["yc"], m, levels=[0.0], colors="0.1", linewidths=0.9, linestyles=ls, zorder=3)
                handles.append(Line2D([], [], color="0.1", lw=0.9, ls=ls, label=label))
        for label, b in figure_backlash.items():
            ax.axhline(b * 1e6, color="white", lw=1.6, zorder=4)
            ax.axhline(b * 1e6, color="0.1", lw=0.7, ls=(0, (6, 2)), zorder=4)
            ax.annotate(f"{label}: b = {tick_text(b * 1e6)} µm", xy=(0.995, b * 1e6), xycoords=("axes fraction", "data"),
                        xytext=(0, 2), textcoords="offset points", ha="right", va="bottom", fontsize=7, zorder=5,
                        bbox=dict(boxstyle="square,pad=0.15", fc="white", ec="none", alpha=0.85))
        if speed_rpm is not None and g["xe"][0] <= speed_rpm <= g["xe"][-1]:
            ax.axvline(speed_rpm, color="0.1", lw=0.7, ls="-.", zorder=4)
            handles.append(Line2D([], [], color="0.1", lw=0.7, ls="-.", label=f"study speed {tick_text(speed_rpm)} rpm"))
        ax.set_xlim(g["xe"][0], g["xe"][-1])
        ax.set_ylim(g["ye"][0], g["ye"][-1])
        ax.set_ylabel(g["ylabel"])
        ax.tick_params(labelbottom=False)
        # where the figure values have three different states
        ax2.set_yticks([])
        ax2.set_ylabel("3 states", rotation=0, ha="right", va="center")
        if figure_backlash:
            tri = three_states(atlas, figure_backlash)
            if len(tri.columns) > 3:
                n = tri["speed_rpm"].to_numpy(float)
                e = cell_edges(n, False) if n.size > 1 else np.array([n[0] - 1, n[0] + 1])
                for i in range(n.size):
                    if tri["as_paper"].iloc[i]:
                        ax2.axvspan(e[i], e[i + 1], color="0.1", lw=0)
                    elif tri["distinct"].iloc[i]:
                        ax2.axvspan(e[i], e[i + 1], color="0.6", lw=0)
                handles += [Patch(color="0.1", label="paper's three states at the figure values"),
                            Patch(color="0.6", label="three other distinct states")]
        ax2.set_xlabel(g["xlabel"])
        fig.legend(handles=handles, loc="outside upper center", ncol=3, handlelength=2.0, columnspacing=1.2)
        if title:
            fig.suptitle(title)
    return fig
