"""Parameter maps over a grid (backlash × damping by default): contact regime, type of motion and
largest Lyapunov exponent, one cell per case, not-ok cases grey hatched."""

from __future__ import annotations

import re

import matplotlib as mpl
import numpy as np
import pandas as pd
from matplotlib.colors import BoundaryNorm, ListedColormap, Normalize, TwoSlopeNorm
from matplotlib.figure import Figure
from matplotlib.patches import Patch, Rectangle

from gearstudy.core.vocabulary import REGIME_LABELS, REGIMES
from gearstudy.plots.helpers import grid_cells, not_ok_patch, ok_rows, regime_codes, require_columns, tick_text
from gearstudy.plots.style import (
    CHAOS_COLOR,
    NOT_OK_COLOR,
    NOT_OK_HATCH,
    PERIOD_COLORS,
    QUASI_COLOR,
    REGIME_COLORS,
    WIDTH_IN,
    new_figure,
    style,
)

# --------------------------------------------------------------------------------------------
# grid axes and cells
# --------------------------------------------------------------------------------------------


def _map_axes(g, figsize=(WIDTH_IN * 0.72, 3.2)):
    fig = new_figure(figsize=figsize, layout="constrained")
    ax = fig.add_subplot()
    if g["xlog"]:
        ax.set_xscale("log")
    if g["ylog"]:
        ax.set_yscale("log")
    ax.set_xlabel(g["xlabel"])
    ax.set_ylabel(g["ylabel"])
    ax.set_xlim(g["xe"][0], g["xe"][-1])
    ax.set_ylim(g["ye"][0], g["ye"][-1])
    _grid_ticks(ax.xaxis, g["xc"])
    _grid_ticks(ax.yaxis, g["yc"])
    return fig, ax


def _grid_ticks(axis, centres, max_labels=12):
    """Ticks on the grid values themselves, plain numbers (no 10^k), thinned to <= max_labels."""
    from matplotlib.ticker import NullLocator

    c = np.asarray(centres, dtype=float)
    if c.size > 2 * max_labels:  # dense grid: let matplotlib choose, but keep plain labels on log axes
        if axis.get_scale() == "log":
            from matplotlib.ticker import FuncFormatter

            axis.set_major_formatter(FuncFormatter(lambda v, _: tick_text(v)))
            axis.set_minor_locator(NullLocator())
        return
    step = int(np.ceil(c.size / max_labels))
    ticks = c[::step]
    axis.set_ticks(ticks, [tick_text(v) for v in ticks])
    axis.set_minor_locator(NullLocator())


def _hatch_cells(ax, g, bad_rows: np.ndarray):
    """Grey hatched rectangles over the grid cells whose case row index is in bad_rows."""
    bad = set(int(i) for i in bad_rows)
    for iy in range(g["idx"].shape[0]):
        for ix in range(g["idx"].shape[1]):
            if g["idx"][iy, ix] in bad:
                x0, x1 = g["xe"][ix], g["xe"][ix + 1]
                y0, y1 = g["ye"][iy], g["ye"][iy + 1]
                ax.add_patch(
                    Rectangle(
                        (x0, y0), x1 - x0, y1 - y0, facecolor=NOT_OK_COLOR,
                        edgecolor="0.45", hatch=NOT_OK_HATCH, linewidth=0.0, zorder=2,
                    )
                )


def _categorical_map(cases, x, y, codes, colors, labels, title, legend_title, what):
    """codes: int per row (-1 = not ok). colors/labels: per code >= 0."""
    g = grid_cells(cases, x, y, what)
    fig, ax = _map_axes(g)
    ncat = len(colors)
    z = np.full(g["idx"].shape, np.nan)
    have = g["idx"] >= 0
    z[have] = codes[g["idx"][have]]
    z[z < 0] = np.nan  # not-ok cells drawn as hatched patches
    cmap = ListedColormap(list(colors)).with_extremes(bad=(1, 1, 1, 0))
    norm = BoundaryNorm(np.arange(-0.5, ncat + 0.5), ncat)
    ax.pcolormesh(g["xe"], g["ye"], np.ma.masked_invalid(z), cmap=cmap, norm=norm,
                  edgecolors="white", linewidth=0.3, zorder=1)
    _hatch_cells(ax, g, np.flatnonzero(codes < 0))
    handles = [Patch(facecolor=c, edgecolor="none", label=lab) for c, lab in zip(colors, labels)]
    handles.append(not_ok_patch())
    fig.legend(handles=handles, loc="outside right upper", title=legend_title, alignment="left",
               handlelength=1.4, handleheight=1.1)
    if title:
        ax.set_title(title, loc="left")
    return fig


# --------------------------------------------------------------------------------------------
# the maps
# --------------------------------------------------------------------------------------------


def regime_map(cases: pd.DataFrame, x: str = "backlash_m", y: str = "cm", *, title: str | None = None) -> Figure:
    """Contact regime over a parameter grid.

    One cell per case, coloured by ``regime`` with four fixed colours (:data:`REGIME_COLORS`);
    the legend always lists all four regimes plus the grey hatched "not converged / failed"
    (``status != "ok"``). Columns ending in ``_m`` are shown in µm; a geometrically spaced axis
    spanning a decade or more is drawn logarithmic. Missing grid cells stay blank.

    Parameters
    ----------
    cases : pandas.DataFrame
        One row per grid cell: columns ``x``, ``y`` and ``regime``; optional ``status`` (without it
        every row is ok).
    x : str
        The grid's x column (default the backlash, µm on the axis).
    y : str
        The grid's y column (default the mesh damping ``cm``, N·s/m).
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
        A required column missing, an empty table, non-finite ``x`` or ``y`` values, two rows in one
        grid cell, an ok row whose regime is not one of REGIMES.
    """
    require_columns(cases, [x, y, "regime"], "regime_map")
    with style():
        codes = regime_codes(cases, "regime_map")
        return _categorical_map(cases, x, y, codes, [REGIME_COLORS[r] for r in REGIMES],
                                [REGIME_LABELS[r] for r in REGIMES], title, "regime", "regime_map")


def _motion_key(motion, ok) -> str:
    if not ok:
        return "not-ok"
    m = "" if motion is None or (isinstance(motion, float) and np.isnan(motion)) else str(motion)
    if re.fullmatch(r"period-\d+", m) or m in ("quasi-periodic", "chaotic"):
        return m
    raise ValueError(f"motion_map: motion {motion!r} with status ok; expected period-k, quasi-periodic or chaotic")


def motion_map(cases: pd.DataFrame, x: str = "backlash_m", y: str = "cm", *, title: str | None = None) -> Figure:
    """Type of motion over a parameter grid.

    Categories in legend order: period-1, period-2 (always listed), any other period-k present
    (sorted by k), quasi-periodic, chaotic (always listed), not converged / failed (grey hatched,
    ``status != "ok"``). Colours are fixed per category, so maps are comparable across figures.

    Parameters
    ----------
    cases : pandas.DataFrame
        One row per grid cell: columns ``x``, ``y`` and ``motion``; optional ``status`` (without it
        every row is ok).
    x : str
        The grid's x column (default the backlash, µm on the axis).
    y : str
        The grid's y column (default the mesh damping ``cm``, N·s/m).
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
        A required column missing, an empty table, non-finite ``x`` or ``y`` values, two rows in one
        grid cell, an ok row whose motion is not period-k, quasi-periodic or chaotic.
    """
    require_columns(cases, [x, y, "motion"], "motion_map")
    ok = ok_rows(cases)
    keys = [_motion_key(m, good) for m, good in zip(cases["motion"].astype(object), ok)]
    periods = {1, 2} | {int(k.split("-")[1]) for k in keys if k.startswith("period-")}
    cats = [f"period-{k}" for k in sorted(periods)] + ["quasi-periodic", "chaotic"]
    colors = [PERIOD_COLORS[min(k, len(PERIOD_COLORS)) - 1] for k in sorted(periods)] + [QUASI_COLOR, CHAOS_COLOR]
    codes = np.array([-1 if k == "not-ok" else cats.index(k) for k in keys], dtype=int)
    with style():
        return _categorical_map(cases, x, y, codes, colors, cats, title, "motion", "motion_map")


def lle_map(cases: pd.DataFrame, x: str = "backlash_m", y: str = "cm", *, title: str | None = None) -> Figure:
    """Largest Lyapunov exponent ``lle_per_s`` (1/s) over a parameter grid.

    Diverging colour map centred on zero (blue: λ₁ < 0, attracting; white: λ₁ ≈ 0; red: λ₁ > 0,
    chaotic); each side of zero is scaled to its own extreme, with its own colourbar ticks. When
    all exponents have one sign only that half of the map is used (white still means λ₁ = 0).
    Cells with ``status != "ok"`` or a non-finite exponent are grey hatched.

    Parameters
    ----------
    cases : pandas.DataFrame
        One row per grid cell: columns ``x``, ``y`` and ``lle_per_s`` (1/s); optional ``status``
        (without it every row is ok).
    x : str
        The grid's x column (default the backlash, µm on the axis).
    y : str
        The grid's y column (default the mesh damping ``cm``, N·s/m).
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
        A required column missing, an empty table, non-finite ``x`` or ``y`` values, two rows in one
        grid cell.
    """
    require_columns(cases, [x, y, "lle_per_s"], "lle_map")
    lle = cases["lle_per_s"].to_numpy(dtype=float)
    good = ok_rows(cases) & np.isfinite(lle)
    with style():
        g = grid_cells(cases, x, y, "lle_map")
        fig, ax = _map_axes(g, figsize=(WIDTH_IN * 0.62, 3.2))
        z = np.full(g["idx"].shape, np.nan)
        have = g["idx"] >= 0
        vals = np.where(good, lle, np.nan)
        z[have] = vals[g["idx"][have]]
        finite = vals[np.isfinite(vals)]
        lo = float(finite.min()) if finite.size else -1.0
        hi = float(finite.max()) if finite.size else 1.0
        span = max(abs(lo), abs(hi), 1e-12)
        full = mpl.colormaps["RdBu_r"]
        if lo < 0 < hi:
            norm = TwoSlopeNorm(vcenter=0.0, vmin=lo, vmax=hi)
            cmap = full
        elif hi <= 0:  # all attracting (the usual case): blue half only, white at λ₁ = 0
            norm = Normalize(vmin=min(lo, -1e-3 * span), vmax=0.0)
            cmap = ListedColormap(full(np.linspace(0.0, 0.5, 128)))
        else:  # all λ₁ >= 0: red half only
            norm = Normalize(vmin=0.0, vmax=max(hi, 1e-3 * span))
            cmap = ListedColormap(full(np.linspace(0.5, 1.0, 128)))
        cmap = cmap.with_extremes(bad=(1, 1, 1, 0))
        mesh = ax.pcolormesh(g["xe"], g["ye"], np.ma.masked_invalid(z), cmap=cmap, norm=norm,
                             edgecolors="white", linewidth=0.3, zorder=1)
        _hatch_cells(ax, g, np.flatnonzero(~good))
        cb = fig.colorbar(mesh, ax=ax, shrink=0.9, pad=0.02)
        # each half of the diverging scale gets its own ticks (a single locator over [lo, hi]
        # leaves the compressed half bare)
        from matplotlib.ticker import MaxNLocator

        ticks = [0.0]
        for a, b_ in ((norm.vmin, 0.0), (0.0, norm.vmax)):
            if b_ - a <= 1e-3 * span * 1.0001:  # empty half
                continue
            nb = 3 if isinstance(norm, TwoSlopeNorm) else 5
            tk = MaxNLocator(nbins=nb, steps=[1, 2, 2.5, 5, 10]).tick_values(a, b_)
            ticks += [v for v in tk if a - 1e-12 * span <= v <= b_ + 1e-12 * span and v != 0.0]
        cb.set_ticks(sorted(set(ticks)), labels=[tick_text(v) for v in sorted(set(ticks))])
        cb.minorticks_off()
        cb.set_label("largest Lyapunov exponent λ₁ (1/s)")
        cb.ax.tick_params(labelsize=7)
        if (~good).any():
            fig.legend(handles=[not_ok_patch()], loc="outside lower center", handlelength=1.4,
                       handleheight=1.1)
        if title:
            ax.set_title(title, loc="left")
    return fig
