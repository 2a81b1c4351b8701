"""Shared helpers of the figure modules: table checks, axis labels and scales, grid cells, tick
labels, regime codes and legend handles, list columns."""

from __future__ import annotations

import json
import re

import numpy as np
import pandas as pd
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from gearstudy.core.vocabulary import REGIME_LABELS, REGIMES
from gearstudy.plots.style import NOT_OK_COLOR, NOT_OK_HATCH, NOT_OK_LABEL, REGIME_COLORS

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


def column_axis(col: str):
    """(label, scale) for a column or sweep-parameter name."""
    if col in _COLUMN_AXES:
        return _COLUMN_AXES[col]
    if col.endswith("_m"):
        return (f"{col[:-2]} (µm)", 1e6)
    return (col, 1.0)


def require_columns(df: pd.DataFrame, cols, what: str):
    if not isinstance(df, pd.DataFrame):
        raise TypeError(f"{what}: expected a pandas DataFrame, got {type(df).__name__}")
    missing = [c for c in cols if c not in df.columns]
    if missing:
        raise ValueError(f"{what}: missing column(s) {missing}; has {list(df.columns)}")
    if len(df) == 0:
        raise ValueError(f"{what}: empty table")


def ok_rows(df: pd.DataFrame) -> np.ndarray:
    if "status" not in df.columns:
        return np.ones(len(df), dtype=bool)
    return (df["status"].astype(object) == "ok").to_numpy()


def looks_log(v: np.ndarray) -> bool:
    """True for positive, geometrically spaced values spanning at least a decade."""
    if v.size < 3 or np.any(v <= 0) or v.max() / v.min() < 10:
        return False
    d_lin, d_log = np.diff(v), np.diff(np.log(v))
    lin_uniform = np.allclose(d_lin, d_lin[0], rtol=0.05)
    log_uniform = np.allclose(d_log, d_log[0], rtol=0.05)
    return log_uniform and not lin_uniform


def cell_edges(v: np.ndarray, log: bool) -> np.ndarray:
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


def grid_cells(cases: pd.DataFrame, x: str, y: str, what: str):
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
    (xl, xs), (yl, ys) = column_axis(x), column_axis(y)
    xlog, ylog = looks_log(ux), looks_log(uy)
    return dict(
        idx=idx,
        xc=ux * xs,
        yc=uy * ys,
        xe=cell_edges(ux, xlog) * xs,
        ye=cell_edges(uy, ylog) * ys,
        xlog=xlog,
        ylog=ylog,
        xlabel=xl,
        ylabel=yl,
    )


def not_ok_patch():
    return Patch(facecolor=NOT_OK_COLOR, edgecolor="0.45", hatch=NOT_OK_HATCH, label=NOT_OK_LABEL)


def regime_codes(df: pd.DataFrame, what: str) -> np.ndarray:
    """Index into REGIMES per row; -1 where status != ok."""
    ok = ok_rows(df)
    reg = df["regime"].astype(object).to_numpy()
    codes = np.full(len(df), -1, dtype=int)
    for i, (r, good) in enumerate(zip(reg, ok)):
        if not good:
            continue
        if r not in REGIMES:
            raise ValueError(f"{what}: row {i} has regime {r!r} with status ok; allowed {list(REGIMES)}")
        codes[i] = REGIMES.index(r)
    return codes


def regime_handles(include_not_ok=True, marker=False):
    if marker:
        hs = [Line2D([], [], ls="none", marker="o", mfc=REGIME_COLORS[r], mec="0.2", mew=0.5,
                     label=REGIME_LABELS[r]) for r in REGIMES]
        if include_not_ok:
            hs.append(Line2D([], [], ls="none", marker="X", ms=6, mfc=NOT_OK_COLOR, mec="0.3", mew=0.6,
                             label=NOT_OK_LABEL))
        return hs
    hs = [Patch(facecolor=REGIME_COLORS[r], edgecolor="none", label=REGIME_LABELS[r]) for r in REGIMES]
    if include_not_ok:
        hs.append(not_ok_patch())
    return hs


def tick_text(v: float) -> str:
    return f"{v:.4g}".replace("-", "\u2212")  # typographic minus, as on matplotlib's own ticks


def pad_ylim(ax, vals, frac=0.08):
    lo, hi = float(np.min(vals)), float(np.max(vals))
    pad = frac * (hi - lo if hi > lo else max(abs(hi), 1.0))
    ax.set_ylim(lo - pad, hi + pad)


def pad_xlim(ax, vals, frac=0.06):
    lo, hi = float(np.min(vals)), float(np.max(vals))
    pad = frac * (hi - lo if hi > lo else max(abs(hi), 1.0))
    ax.set_xlim(lo - pad, hi + pad)


def as_list(v) -> np.ndarray:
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


def distinct_points(values: np.ndarray) -> np.ndarray:
    """Drop repeats (a period-k orbit gives k distinct points however long the record): the
    figure looks the same and its SVG stays small."""
    return np.unique(np.round(values, 4))  # 0.1 nm: far below a pixel, above the orbit tolerance
