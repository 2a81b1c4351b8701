"""Matplotlib figures for gearstudy: one function per figure type, each returning a Figure.

Every function reads tidy tables (pandas DataFrames with the column names of
``gearstudy.tables.CASE_COLUMNS`` and the sweep/figure-case tables) and never runs the solver. Figures are built with
:class:`matplotlib.figure.Figure` directly (Agg rendering, no pyplot state, nothing to close).

Save with :func:`save` to get byte-reproducible files: fixed SVG hash salt, text as paths
(``svg.fonttype = "path"``, so the SVG looks the same in a browser and in WeasyPrint whatever
fonts are installed), no dates or software versions in the metadata, PNG at 150 dpi.

Units on the axes: δ and b in µm, δ' in m/s, time in ms, frequency in Hz, λ in 1/s.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # harmless if already set; we never open windows

import matplotlib as mpl  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.colors import BoundaryNorm, ListedColormap, Normalize, TwoSlopeNorm  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch, Rectangle  # noqa: E402

from .vocabulary import REGIME_LABELS, REGIMES  # noqa: E402

__all__ = [
    "REGIMES",
    "REGIME_COLORS",
    "NOT_OK_COLOR",
    "figure_case",
    "regime_map",
    "lle_map",
    "motion_map",
    "speed_regimes",
    "bifurcation",
    "amplitude_vs_backlash",
    "save",
]

# --------------------------------------------------------------------------------------------
# style
# --------------------------------------------------------------------------------------------

# Save-time settings also go into the global rcParams so that a plain fig.savefig(...) is
# reproducible too; save() applies them again in a context.
_SAVE_RC = {"svg.hashsalt": "gearstudy", "svg.fonttype": "path"}
mpl.rcParams.update(_SAVE_RC)

_STYLE = {
    **_SAVE_RC,
    "font.family": "DejaVu Sans",  # bundled with matplotlib: same metrics everywhere
    "font.size": 8.0,
    "axes.titlesize": 8.5,
    "axes.labelsize": 8.0,
    "xtick.labelsize": 7.0,
    "ytick.labelsize": 7.0,
    "legend.fontsize": 7.0,
    "legend.title_fontsize": 7.0,
    "figure.titlesize": 9.0,
    "axes.linewidth": 0.7,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "lines.linewidth": 1.0,
    "lines.markersize": 4.0,
    "axes.grid": False,
    "grid.linewidth": 0.4,
    "grid.alpha": 0.5,
    "legend.frameon": False,
    "axes.formatter.use_mathtext": False,  # mathtext tick labels cost ~2/3 of the render time
    "axes.formatter.limits": (-3, 4),
    "mathtext.default": "regular",
    "hatch.linewidth": 0.6,
    "hatch.color": "0.45",
    "path.simplify": True,
}

_WIDTH_IN = 7.5  # A4 text width with ~2 cm margins

#: Fixed regime colours (Okabe-Ito palette, colour-blind safe).
REGIME_COLORS = {
    "no-contact": "#56B4E9",  # sky blue
    "no-impact": "#009E73",  # bluish green
    "single-sided": "#E69F00",  # orange
    "double-sided": "#D55E00",  # vermillion
}
#: Colour (with hatching) of cases whose status is not "ok".
NOT_OK_COLOR = "#DDDDDD"
NOT_OK_LABEL = "not converged / failed"
_NOT_OK_HATCH = "////"

_UP_COLOR, _DOWN_COLOR = "#0072B2", "#D55E00"

# period-k colours: fixed per k, blues -> greens -> yellows (k = 1 … 16)
_PERIOD_COLORS = [
    "#08519C", "#4292C6", "#009E73", "#74C476", "#B8DE6F", "#F0E442", "#FEC44F", "#FE9929",
    "#EC7014", "#CC4C02", "#993404", "#8C6D31", "#BD9E39", "#E7BA52", "#E7CB94", "#C7C7C7",
]
_QUASI_COLOR = "#CC79A7"  # reddish purple
_CHAOS_COLOR = "#222222"  # near black


def _style():
    return mpl.rc_context(_STYLE)


# --------------------------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------------------------

# axis labels and display scale per column name
_COLUMN_AXES = {
    "backlash_m": ("backlash b (µm)", 1e6),
    "cm": ("mesh damping $c_m$ (N·s/m)", 1.0),
    "damping_scale": ("damping scale (–)", 1.0),
    "speed_rpm": ("input speed $n_1$ (rpm)", 1.0),
    "mesh_hz": ("mesh frequency (Hz)", 1.0),
    "km": ("mesh stiffness $k_m$ (N/m)", 1.0),
    "em": ("mean error $e_m$ (µm)", 1e6),
    "er": ("error amplitude $e_r$ (µm)", 1e6),
    "T1": ("input torque $T_1$ (N·m)", 1.0),
    "T2": ("output torque $T_2$ (N·m)", 1.0),
}


def _axis(col: str):
    """(label, scale) for a column or sweep-parameter name."""
    if col in _COLUMN_AXES:
        return _COLUMN_AXES[col]
    if col.endswith("_m"):
        return (f"{col[:-2]} (µm)", 1e6)
    return (col, 1.0)


def _require(df: pd.DataFrame, cols, what: str):
    if not isinstance(df, pd.DataFrame):
        raise TypeError(f"{what}: expected a pandas DataFrame, got {type(df).__name__}")
    missing = [c for c in cols if c not in df.columns]
    if missing:
        raise ValueError(f"{what}: missing column(s) {missing}; has {list(df.columns)}")
    if len(df) == 0:
        raise ValueError(f"{what}: empty table")


def _ok_mask(df: pd.DataFrame) -> np.ndarray:
    if "status" not in df.columns:
        return np.ones(len(df), dtype=bool)
    return (df["status"].astype(object) == "ok").to_numpy()


def _looks_log(v: np.ndarray) -> bool:
    """True for positive, geometrically spaced values spanning at least a decade."""
    if v.size < 3 or np.any(v <= 0) or v.max() / v.min() < 10:
        return False
    d_lin, d_log = np.diff(v), np.diff(np.log(v))
    lin_uniform = np.allclose(d_lin, d_lin[0], rtol=0.05)
    log_uniform = np.allclose(d_log, d_log[0], rtol=0.05)
    return log_uniform and not lin_uniform


def _edges(v: np.ndarray, log: bool) -> np.ndarray:
    """Cell edges around sorted unique centres (midpoints, ends mirrored)."""
    if v.size == 1:
        c = v[0]
        h = 0.5 * abs(c) if c != 0 else 0.5
        return np.array([c / 1.5, c * 1.5]) if (log and c > 0) else np.array([c - h, c + h])
    if log:
        lv = np.log(v)
        mid = 0.5 * (lv[1:] + lv[:-1])
        return np.exp(np.concatenate([[lv[0] - (mid[0] - lv[0])], mid, [lv[-1] + (lv[-1] - mid[-1])]]))
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


def _grid(cases: pd.DataFrame, x: str, y: str, what: str):
    """Unique sorted axis values, display-scaled edges and the row index of each grid cell."""
    xv = cases[x].to_numpy(dtype=float)
    yv = cases[y].to_numpy(dtype=float)
    if not (np.all(np.isfinite(xv)) and np.all(np.isfinite(yv))):
        raise ValueError(f"{what}: columns {x!r} and {y!r} must be finite")
    ux, uy = np.unique(xv), np.unique(yv)
    ix, iy = np.searchsorted(ux, xv), np.searchsorted(uy, yv)
    idx = np.full((uy.size, ux.size), -1, dtype=int)
    flat = iy * ux.size + ix
    if np.unique(flat).size != flat.size:
        dup = pd.Series(list(zip(xv, yv)))
        raise ValueError(
            f"{what}: {int(dup.duplicated().sum())} duplicate ({x}, {y}) pair(s), e.g. "
            f"{dup[dup.duplicated()].iloc[0]}; filter the table to one case per grid cell"
        )
    idx[iy, ix] = np.arange(len(cases))
    (xl, xs), (yl, ys) = _axis(x), _axis(y)
    xlog, ylog = _looks_log(ux), _looks_log(uy)
    return dict(
        idx=idx,
        xc=ux * xs,
        yc=uy * ys,
        xe=_edges(ux, xlog) * xs,
        ye=_edges(uy, ylog) * ys,
        xlog=xlog,
        ylog=ylog,
        xlabel=xl,
        ylabel=yl,
    )


def _map_axes(g, figsize=(_WIDTH_IN * 0.72, 3.2)):
    fig = Figure(figsize=figsize, layout="constrained")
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

            axis.set_major_formatter(FuncFormatter(lambda v, _: _fmt(v)))
            axis.set_minor_locator(NullLocator())
        return
    step = int(np.ceil(c.size / max_labels))
    ticks = c[::step]
    axis.set_ticks(ticks, [_fmt(v) for v in ticks])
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
                        edgecolor="0.45", hatch=_NOT_OK_HATCH, linewidth=0.0, zorder=2,
                    )
                )


def _not_ok_patch():
    return Patch(facecolor=NOT_OK_COLOR, edgecolor="0.45", hatch=_NOT_OK_HATCH, label=NOT_OK_LABEL)


def _categorical_map(cases, x, y, codes, colors, labels, title, legend_title, what):
    """codes: int per row (-1 = not ok). colors/labels: per code >= 0."""
    g = _grid(cases, x, y, what)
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
    handles.append(_not_ok_patch())
    fig.legend(handles=handles, loc="outside right upper", title=legend_title, alignment="left",
               handlelength=1.4, handleheight=1.1)
    if title:
        ax.set_title(title, loc="left")
    return fig


def _regime_codes(df: pd.DataFrame, what: str) -> np.ndarray:
    """Index into REGIMES per row; -1 where status != ok."""
    ok = _ok_mask(df)
    reg = df["regime"].astype(object).to_numpy()
    codes = np.full(len(df), -1, dtype=int)
    for i, (r, good) in enumerate(zip(reg, ok)):
        if not good:
            continue
        if r not in REGIMES:
            raise ValueError(f"{what}: row {i} has regime {r!r} with status ok; allowed {list(REGIMES)}")
        codes[i] = REGIMES.index(r)
    return codes


def _regime_handles(include_not_ok=True, marker=False):
    if marker:
        hs = [Line2D([], [], ls="none", marker="o", mfc=REGIME_COLORS[r], mec="0.2", mew=0.5,
                     label=REGIME_LABELS[r]) for r in REGIMES]
        if include_not_ok:
            hs.append(Line2D([], [], ls="none", marker="X", ms=6, mfc=NOT_OK_COLOR, mec="0.3", mew=0.6,
                             label=NOT_OK_LABEL))
        return hs
    hs = [Patch(facecolor=REGIME_COLORS[r], edgecolor="none", label=REGIME_LABELS[r]) for r in REGIMES]
    if include_not_ok:
        hs.append(_not_ok_patch())
    return hs


def _fmt(v: float) -> str:
    return f"{v:.4g}".replace("-", "\u2212")  # typographic minus, as on matplotlib's own ticks


# --------------------------------------------------------------------------------------------
# Figs. 2-4: time history, spectrum, phase diagram
# --------------------------------------------------------------------------------------------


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

    ts: DataFrame(t_s, dte_m, dte_rate_m_s); spectrum: DataFrame(freq_hz, order, amp_m);
    poincare: DataFrame(dte_m, dte_rate_m_s) (may be empty).
    """
    _require(ts, ["t_s", "dte_m", "dte_rate_m_s"], "figure_case ts")
    _require(spectrum, ["freq_hz", "amp_m"], "figure_case spectrum")
    if not isinstance(poincare, pd.DataFrame) or not {"dte_m", "dte_rate_m_s"} <= set(poincare.columns):
        raise ValueError("figure_case poincare: need a DataFrame with columns dte_m, dte_rate_m_s")
    b_um = float(backlash_m) * 1e6
    fm = float(mesh_hz)
    if not (np.isfinite(fm) and fm > 0):
        raise ValueError(f"figure_case: mesh_hz must be > 0, got {mesh_hz!r}")

    t = ts["t_s"].to_numpy(dtype=float)
    d_um = ts["dte_m"].to_numpy(dtype=float) * 1e6
    rate = ts["dte_rate_m_s"].to_numpy(dtype=float)

    with _style():
        fig = Figure(figsize=(_WIDTH_IN, 2.75), layout="constrained")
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
        _pad_ylim(axa, np.concatenate([d_um[sel], [b_um, -b_um]]))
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
        _pad_xlim(axc, np.concatenate([d_um[n0:], [b_um, -b_um]]))

        # panel labels at one fixed height above every axes (clear of the top order ticks of (b)
        # and of the ±b labels of (c)); not titles, whose height depends on the top ticks
        for ax, lab in zip((axa, axb, axc), ("(a)", "(b)", "(c)")):
            ax.annotate(lab, xy=(0.0, 1.0), xycoords="axes fraction", xytext=(0, 11.5),
                        textcoords="offset points", ha="left", va="bottom", fontweight="bold",
                        fontsize=8.5, annotation_clip=False, gid=f"panel-{lab[1]}")
        if title:
            fig.suptitle(title)
    return fig


def _pad_ylim(ax, vals, frac=0.08):
    lo, hi = float(np.min(vals)), float(np.max(vals))
    pad = frac * (hi - lo if hi > lo else max(abs(hi), 1.0))
    ax.set_ylim(lo - pad, hi + pad)


def _pad_xlim(ax, vals, frac=0.06):
    lo, hi = float(np.min(vals)), float(np.max(vals))
    pad = frac * (hi - lo if hi > lo else max(abs(hi), 1.0))
    ax.set_xlim(lo - pad, hi + pad)


# --------------------------------------------------------------------------------------------
# parameter maps
# --------------------------------------------------------------------------------------------


def regime_map(cases: pd.DataFrame, x: str = "backlash_m", y: str = "cm", *, title: str | None = None) -> Figure:
    """Contact regime over a parameter grid.

    One cell per case, coloured by ``regime`` with four fixed colours (:data:`REGIME_COLORS`);
    the legend always lists all four regimes plus the grey hatched "not converged / failed"
    (``status != "ok"``). Columns ending in ``_m`` are shown in µm; a geometrically spaced axis
    spanning a decade or more is drawn logarithmic. Missing grid cells stay blank.
    """
    _require(cases, [x, y, "regime"], "regime_map")
    with _style():
        codes = _regime_codes(cases, "regime_map")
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
    """
    _require(cases, [x, y, "motion"], "motion_map")
    ok = _ok_mask(cases)
    keys = [_motion_key(m, good) for m, good in zip(cases["motion"].astype(object), ok)]
    periods = {1, 2} | {int(k.split("-")[1]) for k in keys if k.startswith("period-")}
    cats = [f"period-{k}" for k in sorted(periods)] + ["quasi-periodic", "chaotic"]
    colors = [_PERIOD_COLORS[min(k, len(_PERIOD_COLORS)) - 1] for k in sorted(periods)] + [_QUASI_COLOR, _CHAOS_COLOR]
    codes = np.array([-1 if k == "not-ok" else cats.index(k) for k in keys], dtype=int)
    with _style():
        return _categorical_map(cases, x, y, codes, colors, cats, title, "motion", "motion_map")


def lle_map(cases: pd.DataFrame, x: str = "backlash_m", y: str = "cm", *, title: str | None = None) -> Figure:
    """Largest Lyapunov exponent ``lle_per_s`` (1/s) over a parameter grid.

    Diverging colour map centred on zero (blue: λ₁ < 0, attracting; white: λ₁ ≈ 0; red: λ₁ > 0,
    chaotic); each side of zero is scaled to its own extreme, with its own colourbar ticks. When
    all exponents have one sign only that half of the map is used (white still means λ₁ = 0).
    Cells with ``status != "ok"`` or a non-finite exponent are grey hatched.
    """
    _require(cases, [x, y, "lle_per_s"], "lle_map")
    lle = cases["lle_per_s"].to_numpy(dtype=float)
    good = _ok_mask(cases) & np.isfinite(lle)
    with _style():
        g = _grid(cases, x, y, "lle_map")
        fig, ax = _map_axes(g, figsize=(_WIDTH_IN * 0.62, 3.2))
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
        cb.set_ticks(sorted(set(ticks)), labels=[_fmt(v) for v in sorted(set(ticks))])
        cb.minorticks_off()
        cb.set_label("largest Lyapunov exponent λ₁ (1/s)")
        cb.ax.tick_params(labelsize=7)
        if (~good).any():
            fig.legend(handles=[_not_ok_patch()], loc="outside lower center", handlelength=1.4,
                       handleheight=1.1)
        if title:
            ax.set_title(title, loc="left")
    return fig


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
    """
    _require(speed_cases, ["speed_rpm", "backlash_m", "regime", "dte_amp_m"], "speed_regimes")
    df = speed_cases.sort_values(["backlash_m", "speed_rpm"], kind="mergesort").reset_index(drop=True)
    codes = _regime_codes(df, "speed_regimes")
    bvals = np.unique(df["backlash_m"].to_numpy(dtype=float))
    nrow = bvals.size
    with _style():
        fig = Figure(figsize=(_WIDTH_IN, 0.5 + 1.45 * nrow), layout="constrained")
        axes = np.atleast_1d(fig.subplots(nrow, 1, sharex=True, squeeze=False)[:, 0])
        for r, (ax, b) in enumerate(zip(axes, bvals)):
            sub = np.flatnonzero(df["backlash_m"].to_numpy(dtype=float) == b)
            n = df["speed_rpm"].to_numpy(dtype=float)[sub]
            amp = df["dte_amp_m"].to_numpy(dtype=float)[sub] * 1e6
            c = codes[sub]
            e = _edges(n, False) if n.size > 1 else np.array([n[0] - 1, n[0] + 1])
            for i in range(n.size):
                if c[i] >= 0:
                    ax.axvspan(e[i], e[i + 1], color=REGIME_COLORS[REGIMES[c[i]]], alpha=0.28, lw=0, zorder=0)
                else:
                    ax.axvspan(e[i], e[i + 1], facecolor=NOT_OK_COLOR, edgecolor="0.55",
                               hatch=_NOT_OK_HATCH, lw=0, zorder=0)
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
            ax.annotate(f"b = {_fmt(b * 1e6)} µm", xy=(1.0, 0.5), xycoords="axes fraction",
                        xytext=(4, 0), textcoords="offset points", rotation=270, ha="left",
                        va="center", fontsize=7.5, annotation_clip=False)
            if r < nrow - 1:
                ax.tick_params(labelbottom=False)
        axes[-1].set_xlabel(_axis("speed_rpm")[0])
        fig.supylabel("DTE amplitude (µm)", fontsize=8)
        if "mesh_hz" in df.columns:
            ratio = df["mesh_hz"].to_numpy(dtype=float) / df["speed_rpm"].to_numpy(dtype=float)
            if np.all(np.isfinite(ratio)) and np.allclose(ratio, ratio[0], rtol=1e-9):
                k = float(ratio[0])
                sec = axes[0].secondary_xaxis("top", functions=(lambda x: x * k, lambda f: f / k))
                sec.set_xlabel("mesh frequency (Hz)")
        fig.legend(handles=_regime_handles(), loc="outside upper center", ncol=5, handlelength=1.4,
                   handleheight=1.0, columnspacing=1.2)
        if title:
            fig.suptitle(title)
    return fig


# --------------------------------------------------------------------------------------------
# bifurcation sweep
# --------------------------------------------------------------------------------------------


def _as_list(v) -> np.ndarray:
    if v is None:
        return np.empty(0)
    if isinstance(v, str):
        s = v.strip()
        if not s:
            return np.empty(0)
        try:
            return np.asarray(json.loads(s), dtype=float).ravel()
        except json.JSONDecodeError:
            return np.asarray([float(p) for p in re.split(r"[\s,;\[\]]+", s) if p], dtype=float)
    if np.isscalar(v):
        return np.empty(0) if (isinstance(v, float) and np.isnan(v)) else np.asarray([float(v)])
    return np.asarray(v, dtype=float).ravel()


def _distinct(values: np.ndarray) -> np.ndarray:
    """Drop repeats (a period-k orbit gives k distinct points however long the record): the
    figure looks the same and its SVG stays small."""
    return np.unique(np.round(values, 4))  # 0.1 nm: far below a pixel, above the orbit tolerance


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
    """
    _require(sweep, ["value", "direction", "poincare_dte_m", "lle_per_s"], "bifurcation")
    dirs = set(sweep["direction"].astype(object))
    if not dirs <= {"up", "down"}:
        raise ValueError(f"bifurcation: direction must be 'up' or 'down', got {sorted(map(str, dirs - {'up', 'down'}))}")
    pname = None
    if "sweep" in sweep.columns:
        names = pd.unique(sweep["sweep"].astype(object))
        if len(names) > 1:
            raise ValueError(f"bifurcation: table holds several sweeps {list(names)}; pass one")
        pname = str(names[0])
    auto_label, auto_scale = _axis(pname) if pname else ("swept value", 1.0)
    xs = auto_scale if x_scale is None else float(x_scale)
    label = param_label if param_label is not None else auto_label
    ok = _ok_mask(sweep)
    val = sweep["value"].to_numpy(dtype=float) * xs
    dirn = sweep["direction"].astype(object).to_numpy()
    lle = sweep["lle_per_s"].to_numpy(dtype=float)
    sty = {
        "up": dict(color=_UP_COLOR, marker="o", ms=1.8, mfc=_UP_COLOR, mec="none", label="sweep up"),
        "down": dict(color=_DOWN_COLOR, marker="o", ms=3.6, mfc="none", mec=_DOWN_COLOR, mew=0.5,
                     label="sweep down"),
    }
    with _style():
        fig = Figure(figsize=(_WIDTH_IN, 4.6), layout="constrained")
        ax1, ax2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [2.2, 1.0]})
        order = ["down", "up"]  # up drawn last: small filled dots inside the open circles
        all_y = []
        for d in order:
            m = (dirn == d) & ok
            if not m.any():
                continue
            xs_pts, ys_pts = [], []
            for xv, pv in zip(val[m], sweep["poincare_dte_m"].to_numpy(dtype=object)[m]):
                p = _distinct(_as_list(pv) * 1e6)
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
            _pad_ylim(ax1, ally, frac=0.06)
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
    """
    _require(cases, ["backlash_m", "dte_amp_m", "regime"], "amplitude_vs_backlash")
    if by is None:
        if "damping_scale" in cases.columns and cases["damping_scale"].nunique() > 1:
            by = "damping_scale"
        elif "cm" in cases.columns:
            by = "cm"
        elif "damping_scale" in cases.columns:
            by = "damping_scale"
        else:
            raise ValueError("amplitude_vs_backlash: need a 'cm' or 'damping_scale' column (or pass by=)")
    _require(cases, [by], "amplitude_vs_backlash")
    df = cases.sort_values([by, "backlash_m"], kind="mergesort").reset_index(drop=True)
    codes = _regime_codes(df, "amplitude_vs_backlash")
    levels = np.unique(df[by].to_numpy(dtype=float))
    with _style():
        fig = Figure(figsize=(_WIDTH_IN, 3.3), layout="constrained")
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
            lab = f"$c_m$ = {_fmt(lv)} N·s/m" if by == "cm" else (
                f"damping × {_fmt(lv)}" if by == "damping_scale" else f"{by} = {_fmt(lv)}")
            lev_handles.append(Line2D([], [], color=col, ls=ls, marker=mk, mfc="white", mec=col, label=lab))
        ax.set_xlabel(_axis("backlash_m")[0])
        ax.set_ylabel("DTE amplitude (µm)")
        ax.set_ylim(bottom=0)
        ax.grid(True)
        fig.legend(handles=lev_handles, loc="outside right upper", title="damping", alignment="left")
        # regime legend above the axes (an axes legend, so it is centred on the axes, not the figure)
        ax.legend(handles=_regime_handles(marker=True), loc="lower center", bbox_to_anchor=(0.5, 1.0),
                  ncol=5, handletextpad=0.3, columnspacing=0.9, borderaxespad=0.3)
        if title:
            ax.set_title(title, loc="left")
    return fig


# --------------------------------------------------------------------------------------------
# saving
# --------------------------------------------------------------------------------------------

_METADATA = {
    "svg": {"Date": None, "Creator": "gearstudy (matplotlib)"},
    "png": {"Software": None},
    "pdf": {"CreationDate": None, "ModDate": None, "Producer": None, "Creator": "gearstudy (matplotlib)"},
}


def _freeze_layout(fig: Figure) -> None:
    """Run the constrained layout once, then fix the axes where they are.

    Constrained layout is not idempotent (each draw starts from the previous positions), so a
    figure saved twice, or as SVG then PNG, would differ by fractions of a point. Freezing after
    one layout pass makes every save of the figure identical, and a fresh figure always gets the
    same layout. Modify the figure before the first save.
    """
    from matplotlib.layout_engine import PlaceHolderLayoutEngine

    eng = fig.get_layout_engine()
    if eng is None or isinstance(eng, PlaceHolderLayoutEngine):
        return
    with mpl.rc_context(_STYLE):
        fig.draw_without_rendering()
    fig.set_layout_engine("none")


def save(fig: Figure, path_without_ext, formats=("svg", "png"), dpi: int = 150) -> list[Path]:
    """Write ``fig`` to ``path_without_ext.<fmt>`` for each format; returns the paths written.

    Output is byte-reproducible for a given matplotlib version: SVG hash salt "gearstudy",
    text as paths, no date/software metadata, PNG (and raster parts) at ``dpi``. Formats:
    svg, png, pdf. Parent directories are created. The first save freezes the figure's
    constrained layout (see :func:`_freeze_layout`), so finish editing the figure before it.
    """
    base = Path(path_without_ext)
    base.parent.mkdir(parents=True, exist_ok=True)
    _freeze_layout(fig)
    out = []
    for fmt in formats:
        fmt = fmt.lower().lstrip(".")
        if fmt not in _METADATA:
            raise ValueError(f"save: format {fmt!r} not supported; use one of {sorted(_METADATA)}")
        path = base.with_name(base.name + "." + fmt)
        with mpl.rc_context(_STYLE):
            fig.savefig(path, format=fmt, dpi=dpi, metadata=_METADATA[fmt])
        out.append(path)
    return out


def convergence(histories: dict) -> Figure:
    """The approach from rest to the steady orbit: distance of the section points from the orbit's
    (m on the line of action) vs time, one line per case; the slope is the largest Floquet exponent."""
    _style()
    fig = Figure(figsize=(_WIDTH_IN * 0.72, 2.6))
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
# model extensions and the literature study (issue 12)
# --------------------------------------------------------------------------------------------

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
    """The dimensionless free-shaft gear pair over the frequency ratio Ω: contact regime along the
    upward sweep (band), stroboscopic x = δ/b of both sweeps (the route to chaos), and the largest
    Lyapunov exponent per unit dimensionless time, λ₁/ω_n."""
    _require(sweep, ["Omega", "direction", "poincare_x", "lle_per_s", "mesh_hz", "regime"], "literature_omega")
    ok = _ok_mask(sweep)
    om = sweep["Omega"].to_numpy(dtype=float)
    wn = 2 * np.pi * sweep["mesh_hz"].to_numpy(dtype=float) / om
    lle = sweep["lle_per_s"].to_numpy(dtype=float) / wn
    dirn = sweep["direction"].astype(object).to_numpy()
    sty = {"up": dict(marker="o", ms=1.2, mfc=_UP_COLOR, mec="none", label="sweep up"),
           "down": dict(marker="o", ms=2.6, mfc="none", mec=_DOWN_COLOR, mew=0.4, label="sweep down")}
    with _style():
        fig = Figure(figsize=(_WIDTH_IN, 5.2), layout="constrained")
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
                p = np.unique(np.round(_as_list(pv), 4))
                xs.append(np.full(p.size, xv))
                ys.append(p)
            yp = np.concatenate(ys)
            ally.append(yp)
            ax1.plot(np.concatenate(xs), yp, ls="none", **sty[d])
            s = np.argsort(om[m], kind="mergesort")
            ax2.plot(om[m][s], lle[m][s], color=_UP_COLOR if d == "up" else _DOWN_COLOR, lw=0.7,
                     ls="-" if d == "up" else "--", label=sty[d]["label"])
        for sgn in (1, -1):
            ax1.axhline(sgn, color="0.4", ls="--", lw=0.7, zorder=0)
        if ally:
            _pad_ylim(ax1, np.concatenate(ally), frac=0.05)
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
    """Phase portrait (x = δ/b, x' = dx/dτ) of the literature pair at one Ω with its stroboscopic
    (Poincaré) section, left, and the section alone, right."""
    _require(ts, ["x", "x_rate"], "literature_portrait")
    _require(poincare, ["x", "x_rate"], "literature_portrait")
    x, v = ts["x"].to_numpy(dtype=float), ts["x_rate"].to_numpy(dtype=float)
    if len(x) > max_phase_points:
        x, v = x[:max_phase_points], v[:max_phase_points]
    px, pv = poincare["x"].to_numpy(dtype=float), poincare["x_rate"].to_numpy(dtype=float)
    with _style():
        fig = Figure(figsize=(_WIDTH_IN, 3.3), layout="constrained")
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


def km_var_cases(df: pd.DataFrame, *, title: str | None = None) -> Figure:
    """The mesh-stiffness wave at the figure cases: DTE min…max (µm, bar) against km_var, one
    panel per figure case, markers coloured by the contact regime; ±b dashed."""
    _require(df, ["figure", "backlash_m", "km_var", "dte_min_m", "dte_max_m", "regime"], "km_var_cases")
    figs = list(pd.unique(df["figure"].astype(object)))
    with _style():
        fig = Figure(figsize=(_WIDTH_IN, 2.5), layout="constrained")
        axes = np.atleast_1d(fig.subplots(1, len(figs), sharey=False))
        for ax, name in zip(axes, figs):
            g = df[df["figure"] == name].sort_values("km_var")
            ok = _ok_mask(g)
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


def literature_km_var(df: pd.DataFrame, *, title: str | None = None) -> Figure:
    """The paper's pair over input speed for several km_var: DTE amplitude (µm) and λ₁ (1/s)."""
    _require(df, ["speed_rpm", "km_var", "dte_amp_m", "lle_per_s"], "literature_km_var")
    with _style():
        fig = Figure(figsize=(_WIDTH_IN, 4.2), layout="constrained")
        a, b = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [1.6, 1.0]})
        for i, (kv, g) in enumerate(sorted(df.groupby("km_var"), key=lambda t: t[0])):
            g = g.sort_values("speed_rpm")
            ok = _ok_mask(g)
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


# --------------------------------------------------------------------------------------------
# periodic orbits: continuation, regime atlas, basins (issue 13)
# --------------------------------------------------------------------------------------------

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


def _draw_branches(ax, branches: pd.DataFrame, scale: float, xscale: float = 1.0):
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


def _draw_bifurcations(ax, bifs: pd.DataFrame, backlash: float, scale: float, xscale: float = 1.0):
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


def _bifurcation_handles(types, periods, validation=()):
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
    """Frequency-response diagram of continued periodic orbits: DTE maximum and minimum (µm) against
    input speed, one panel per backlash value of the continuation window ``window``.

    Stable orbits solid, unstable dashed (coloured by period), bifurcations as symbols per type
    (:data:`BIFURCATION_MARKERS`), ±b dotted. Validation: brute-force points of the speed grid
    (``speed`` table, open circles) and of the up/down speed sweep (``sweep``, + and ×) at the same
    backlash inside the window.
    """
    _require(branches, ["window", "backlash_m", "branch", "period", "point", "value", "stable",
                        "dte_min_m", "dte_max_m"], "frequency_response")
    br = branches[branches["window"] == window]
    if not len(br):
        raise ValueError(f"frequency_response: no branch points in window {window}")
    bf = bifurcations[bifurcations["window"] == window] if bifurcations is not None and len(bifurcations) else None
    bvals = list(dict.fromkeys(br["backlash_m"].to_numpy(float)))
    lo, hi = br["value"].min(), br["value"].max()
    with _style():
        fig = Figure(figsize=(_WIDTH_IN, 0.9 + 1.75 * len(bvals)), layout="constrained")
        axes = np.atleast_1d(fig.subplots(len(bvals), 1, sharex=True, squeeze=False)[:, 0])
        types, periods, val_handles = set(), set(), {}
        for ax, b in zip(axes, bvals):
            sub = br[br["backlash_m"] == b]
            periods |= _draw_branches(ax, sub, 1e6)
            if bf is not None:
                types |= _draw_bifurcations(ax, bf[bf["backlash_m"] == b], b, 1e6)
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
            ax.annotate(f"b = {_fmt(b * 1e6)} µm", xy=(1.0, 0.5), xycoords="axes fraction", xytext=(4, 0),
                        textcoords="offset points", rotation=270, ha="left", va="center", fontsize=7.5,
                        annotation_clip=False)
        axes[-1].set_xlabel(_axis("speed_rpm")[0])
        fig.supylabel("DTE extremes δ$_{max}$, δ$_{min}$ (µm)", fontsize=8)
        fig.legend(handles=_bifurcation_handles(types, periods, val_handles.values()), loc="outside upper center",
                   ncol=5, handlelength=2.0, columnspacing=1.2)
        if title:
            fig.suptitle(title)
    return fig


def three_states(atlas: pd.DataFrame, figure_backlash: dict, rtol: float = 1e-6) -> pd.DataFrame:
    """Per atlas speed: the regime at each figure backlash (the atlas row at that backlash, within
    ``rtol`` of the backlash axis range) and whether they are all different (``distinct``) and the
    paper's three, no-impact, single-sided and double-sided (``as_paper``). Rows: speed_rpm, one
    column per figure label, distinct, as_paper. Figure values not on the atlas axis are left out."""
    b_axis = np.unique(atlas["backlash_m"].to_numpy(float))
    tol = rtol * (b_axis.max() - b_axis.min() or 1.0)
    cols = {}
    for label, b in figure_backlash.items():
        j = np.argmin(np.abs(b_axis - b))
        if abs(b_axis[j] - b) <= tol:
            row = atlas[atlas["backlash_m"] == b_axis[j]].set_index("speed_rpm")
            ok = row["status"] == "ok"
            cols[label] = row["regime"].where(ok, "not ok")
    out = pd.DataFrame(cols).sort_index()
    out.index.name = "speed_rpm"
    reg = out.to_numpy(dtype=object)
    out["distinct"] = [len(set(r)) == len(r) and "not ok" not in r for r in reg] if len(cols) else False
    out["as_paper"] = [set(r) == {"no-impact", "single-sided", "double-sided"} and len(r) == 3 for r in reg] \
        if len(cols) else False
    return out.reset_index()


def regime_atlas(atlas: pd.DataFrame, figure_backlash: dict | None = None, *, speed_rpm: float | None = None,
                 title: str | None = None) -> Figure:
    """Regime over speed × backlash (colours of :data:`REGIME_COLORS`), the grazing boundaries as the
    zero contours of the margins δ_min − b (no-impact edge), δ_min + b (double-sided edge) and
    δ_max − b (no-contact edge), the figure backlash values as horizontal lines and, in a strip
    below, the speeds where the figure values have three different states (:func:`three_states`)."""
    _require(atlas, ["speed_rpm", "backlash_m", "regime", "margin_drive_m", "margin_back_m", "margin_contact_m"],
             "regime_atlas")
    figure_backlash = figure_backlash or {}
    with _style():
        g = _grid(atlas, "speed_rpm", "backlash_m", "regime_atlas")
        fig = Figure(figsize=(_WIDTH_IN, 4.6), layout="constrained")
        ax, ax2 = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": [1.0, 0.07]})
        if g["xe"][0] > 0 and g["xe"][-1] / g["xe"][0] >= 10:  # the resonances sit in the first decade
            ax.set_xscale("log")
            from matplotlib.ticker import FuncFormatter, LogLocator

            ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
            ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: _fmt(v)))
            ax.xaxis.set_minor_formatter(FuncFormatter(lambda v, _: ""))
        codes = _regime_codes(atlas, "regime_atlas")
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
            ax.annotate(f"{label}: b = {_fmt(b * 1e6)} µm", xy=(0.995, b * 1e6), xycoords=("axes fraction", "data"),
                        xytext=(0, 2), textcoords="offset points", ha="right", va="bottom", fontsize=7, zorder=5,
                        bbox=dict(boxstyle="square,pad=0.15", fc="white", ec="none", alpha=0.85))
        if speed_rpm is not None and g["xe"][0] <= speed_rpm <= g["xe"][-1]:
            ax.axvline(speed_rpm, color="0.1", lw=0.7, ls="-.", zorder=4)
            handles.append(Line2D([], [], color="0.1", lw=0.7, ls="-.", label=f"study speed {_fmt(speed_rpm)} rpm"))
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
                e = _edges(n, False) if n.size > 1 else np.array([n[0] - 1, n[0] + 1])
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


def literature_continuation(branches: pd.DataFrame, bifurcations: pd.DataFrame, *, basins_Omega: float | None = None,
                            title: str | None = None) -> Figure:
    """The literature pair's periodic orbits against Ω: x_max and x_min (δ/b) of every continued
    branch, stable solid, unstable dashed, bifurcations as symbols; the hysteresis loop between
    folds (two stable orbits) shaded, the Ω of the basin plot dotted."""
    _require(branches, ["branch", "period", "point", "value", "stable", "dte_min_m", "dte_max_m", "backlash_m"],
             "literature_continuation")
    from .claims import coexistence

    b = float(branches["backlash_m"].iloc[0])
    with _style():
        fig = Figure(figsize=(_WIDTH_IN, 3.9), layout="constrained")
        ax = fig.add_subplot()
        co = coexistence(branches)
        handles_extra = []
        if len(co):
            ax.axvspan(co["value"].min(), co["value"].max(), color="#F0E442", alpha=0.35, lw=0, zorder=0)
            handles_extra.append(Patch(color="#F0E442", alpha=0.35, label="coexisting stable orbits"))
        periods = _draw_branches(ax, branches, 1.0 / b)
        types = _draw_bifurcations(ax, bifurcations, b, 1.0 / b) if bifurcations is not None else set()
        for sgn in (1, -1):
            ax.axhline(sgn, color="0.55", lw=0.7, ls=":", zorder=1)
        if basins_Omega is not None:
            ax.axvline(basins_Omega, color="0.3", lw=0.8, ls="-.", zorder=2)
            handles_extra.append(Line2D([], [], color="0.3", lw=0.8, ls="-.", label=f"basins at Ω = {_fmt(basins_Omega)}"))
        ax.set_xlim(branches["value"].min(), branches["value"].max())
        _pad_ylim(ax, np.r_[branches["dte_min_m"].to_numpy(float), branches["dte_max_m"].to_numpy(float), b, 0.0] / b)
        ax.set_xlabel("frequency ratio Ω = ω/ω$_n$ (–)")
        ax.set_ylabel("x$_{max}$, x$_{min}$ = δ/b (–)")
        handles = _bifurcation_handles(types, periods, handles_extra)
        handles[-1] = Line2D([], [], color="0.55", lw=0.7, ls=":", label="x = ±1 (δ = ±b)")
        fig.legend(handles=handles, loc="outside upper center", ncol=5, handlelength=2.0, columnspacing=1.2)
        if title:
            fig.suptitle(title)
    return fig


def literature_basins(basins: pd.DataFrame, *, title: str | None = None) -> Figure:
    """Basins of attraction on the stroboscopic section (x = δ/b, x' = δ'/(b ω_n)): each start
    coloured by the attractor it reaches (regime colours; grey: none within the time allowed),
    the fractions in the legend."""
    _require(basins, ["x", "x_rate", "label", "attractor_regime", "attractor_period"], "literature_basins")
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
    with _style():
        g = _grid(basins.assign(xv=basins["x"], yv=basins["x_rate"]), "xv", "yv", "literature_basins")
        fig = Figure(figsize=(_WIDTH_IN * 0.78, 3.8), layout="constrained")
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
                   title=f"attractor reached (Ω = {_fmt(om)})" if om is not None else "attractor reached")
        if title:
            fig.suptitle(title)
    return fig
