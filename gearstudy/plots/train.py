"""Figures of a gear-train study: one row (or panel) per mesh, from the per-mesh tables of
:mod:`gearstudy.stages.train` (column ``mesh``)."""

from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import MaxNLocator

from gearstudy.analysis.spectra import frequency_groups
from gearstudy.core.vocabulary import REGIMES
from gearstudy.gearbox.train import mesh_group_label
from gearstudy.plots.helpers import (
    cell_edges,
    column_axis,
    looks_log,
    ok_rows,
    regime_codes,
    regime_handles,
    require_columns,
)
from gearstudy.plots.style import NOT_OK_COLOR, REGIME_COLORS, WIDTH_IN, new_figure, style

_MESH_COLORS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442")
_STABLE_LS, _UNSTABLE_LS = "-", "--"


def _meshes(df: pd.DataFrame) -> list[str]:
    return list(dict.fromkeys(df["mesh"].astype(str)))


def train_case(ts: pd.DataFrame, spectrum: pd.DataFrame, poincare: pd.DataFrame, meshes: pd.DataFrame,
               title: str | None = None, *, n_periods: int = 6, max_order: float = 4.0,
               max_phase_points: int = 60000) -> Figure:
    """The paper's three-panel case figure for a train, one row per mesh.

    The paper's three-panel case figure, one row per mesh: (a) δ_j (µm) over ``n_periods`` of
    its own mesh period, ±b_j dashed (where within one δ span: see _near_edges); (b) the amplitude spectrum of δ_j up to ``max_order`` × the
    fastest mesh frequency, with every mesh frequency marked (an impact of one stage shows in the
    other's spectrum); (c) the phase diagram δ_j against dδ_j/dt with the points on the section
    t = j·T0 (red).

    Parameters
    ----------
    ts : pandas.DataFrame
        The window: ``t_s`` (s) and per mesh the ``<mesh>.dte_m`` (m) and ``<mesh>.dte_rate_m_s``
        (m/s) columns (:func:`gearstudy.analysis.rows.case_tables`).
    spectrum : pandas.DataFrame
        (mesh, freq_hz, amp_m): every mesh's δ spectrum, long.
    poincare : pandas.DataFrame
        (mesh, dte_m, dte_rate_m_s): the section points per mesh.
    meshes : pandas.DataFrame
        (mesh, mesh_hz, backlash_m): the meshes drawn, one row each, in order.
    title : str, optional
        Figure title.
    n_periods : int
        Periods of each mesh shown in (a).
    max_order : float
        Spectrum up to this × the fastest mesh frequency.
    max_phase_points : int
        Samples (the last ones) drawn in (c).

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
    require_columns(meshes, ["mesh", "mesh_hz", "backlash_m"], "train_case meshes")
    require_columns(spectrum, ["mesh", "freq_hz", "amp_m"], "train_case spectrum")
    rows = list(meshes.itertuples(index=False))
    t = ts["t_s"].to_numpy(dtype=float)
    f_top = max_order * float(meshes["mesh_hz"].max())
    freq_lines = frequency_groups(meshes["mesh"], meshes["mesh_hz"])  # one marker per distinct frequency
    with style():
        row_in = 2.2 if len(rows) <= 3 else max(1.6, 6.6 / len(rows))  # five rows still fit an A4 page
        fig = new_figure(figsize=(WIDTH_IN, row_in * len(rows) + 0.4), layout="constrained")
        axes = fig.subplots(len(rows), 3, squeeze=False, gridspec_kw={"width_ratios": [1.15, 1.15, 1.0]})
        for i, m in enumerate(rows):
            d = ts[f"{m.mesh}.dte_m"].to_numpy(dtype=float) * 1e6
            rate = ts[f"{m.mesh}.dte_rate_m_s"].to_numpy(dtype=float)
            b_um = float(m.backlash_m) * 1e6
            color = _MESH_COLORS[i % len(_MESH_COLORS)]
            ax = axes[i, 0]
            show = t - t[0] <= n_periods / float(m.mesh_hz)
            ax.plot((t[show] - t[0]) * 1e3, d[show], color=color, lw=0.9)
            for edge in _near_edges(d, b_um):
                ax.axhline(edge, color="0.4", ls="--", lw=0.6)
            ax.set_xlabel("t − t₀ (ms)")
            ax.set_ylabel(f"{m.mesh}: δ (µm)")
            ax.ticklabel_format(axis="y", useOffset=False)  # δ itself, not an offset a label collides with
            ax.set_title(f"(a) {m.mesh}: time history", loc="left")
            ax = axes[i, 1]
            sp = spectrum[(spectrum["mesh"] == m.mesh) & (spectrum["freq_hz"] > 0) & (spectrum["freq_hz"] <= f_top)]
            amp = sp["amp_m"].to_numpy(float) * 1e6
            floor = max(float(amp.max()) * 1e-6, 1e-12) if len(amp) else 1e-12
            ax.vlines(sp["freq_hz"], floor, np.maximum(amp, floor), color=color, lw=0.8)
            ax.set_yscale("log")  # a decade scale: the other stage's mesh line shows beside the own one
            ax.set_ylim(floor, max(float(amp.max()) * 3, floor * 10) if len(amp) else 1.0)
            for k, (hz, names) in enumerate(freq_lines):
                ax.axvline(hz, color=_MESH_COLORS[k % len(_MESH_COLORS)], ls=":", lw=0.9,
                           label=f"{mesh_group_label(names)} mesh {hz:.4g} Hz")
            ax.set_xlim(0, f_top)
            ax.set_xlabel("frequency (Hz)")
            ax.set_ylabel("amplitude (µm)")
            ax.set_title("(b) spectrum of δ", loc="left")
            if i == len(rows) - 1:  # a figure legend: constrained layout makes room for it
                fig.legend(handles=ax.get_legend_handles_labels()[0], loc="outside lower center",
                           ncol=min(len(freq_lines), 3), handlelength=1.2)
            ax = axes[i, 2]
            keep = slice(max(0, len(d) - max_phase_points), None)
            ax.plot(d[keep], rate[keep], color=color, lw=0.5)
            pp = poincare[poincare["mesh"] == m.mesh]
            ax.plot(pp["dte_m"] * 1e6, pp["dte_rate_m_s"], ls="none", marker="o", ms=3, color="#D62728",
                    label="t = j·T0")
            for edge in _near_edges(d, b_um):
                ax.axvline(edge, color="0.4", ls="--", lw=0.6)
            ax.set_xlabel("δ (µm)")
            ax.ticklabel_format(axis="x", useOffset=False)
            ax.xaxis.set_major_locator(MaxNLocator(3))  # full δ labels of a small oscillation stay apart
            ax.set_ylabel("dδ/dt (m/s)")
            ax.set_title("(c) phase diagram", loc="left")
            if i == 0:
                ax.legend(loc="lower right", handlelength=1.0)
        if title:
            fig.suptitle(title, x=0.01, ha="left")
    return fig


def _near_edges(d_um: np.ndarray, b_um: float) -> list[float]:
    """The backlash edges ±b worth drawing beside δ: those within one δ span of its range (an
    edge far off would squash a small oscillation into a line; the tables give δ and b)."""
    finite = d_um[np.isfinite(d_um)]
    if not len(finite):
        return [b_um, -b_um]
    lo, hi = float(finite.min()), float(finite.max())
    span = max(hi - lo, 1e-12)
    return [e for e in (b_um, -b_um) if lo - span <= e <= hi + span]


def _regime_panels(df: pd.DataFrame, x: str, y: str, title: str | None, what: str,
                   axes_of: dict | None = None) -> Figure:
    """One regime map per mesh over the (x, y) columns (shared axes), the regime legend beside;
    axes_of: {column: (label, display scale)} for columns the house labels do not know."""
    require_columns(df, ["mesh", x, y, "regime"], what)
    names = _meshes(df)
    (xl, xs), (yl, ys) = [(axes_of or {}).get(c) or column_axis(c) for c in (x, y)]
    with style():
        fig = new_figure(figsize=(WIDTH_IN, 2.8), layout="constrained")
        axes = fig.subplots(1, len(names), squeeze=False, sharey=True)[0]
        cmap = ListedColormap([REGIME_COLORS[r] for r in REGIMES]).with_extremes(bad=NOT_OK_COLOR)
        norm = BoundaryNorm(np.arange(-0.5, len(REGIMES) + 0.5), len(REGIMES))
        for ax, name in zip(axes, names):
            sub = df[df["mesh"] == name]
            xv, yv = sub[x].to_numpy(float), sub[y].to_numpy(float)
            ux, uy = np.unique(xv), np.unique(yv)
            z = np.full((uy.size, ux.size), np.nan)
            codes = regime_codes(sub, what).astype(float)
            codes[codes < 0] = np.nan
            z[np.searchsorted(uy, yv), np.searchsorted(ux, xv)] = codes
            xlog, ylog = looks_log(ux), looks_log(uy)
            ax.pcolormesh(cell_edges(ux, xlog) * xs, cell_edges(uy, ylog) * ys, np.ma.masked_invalid(z), cmap=cmap,
                          norm=norm, edgecolors="white", linewidth=0.2)
            if xlog:
                ax.set_xscale("log")
            if ylog:
                ax.set_yscale("log")
            ax.set_title(f"mesh {name}", loc="left")
            ax.set_xlabel(xl)
        axes[0].set_ylabel(yl)
        fig.legend(handles=regime_handles(), loc="outside right upper", title="regime", alignment="left")
        if title:
            fig.suptitle(title, x=0.01, ha="left")
    return fig


def train_regime_maps(cases: pd.DataFrame, grid: dict, *, title: str | None = None) -> Figure:
    """The grid over two parameters of one mesh: the regime of every mesh.

    Parameters
    ----------
    cases : pandas.DataFrame
        The train grid (stage ``grid``): columns ``mesh``, ``x``, ``y`` and ``regime``; optional
        ``status``.
    grid : dict
        The config's ``grid`` section: ``mesh`` and the keys ``x``, ``y`` of the two parameters.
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
    mesh, x, y = grid["mesh"], grid["x"], grid["y"]
    axes_of = {c: (f"{mesh}: {column_axis(k)[0]}", column_axis(k)[1]) for c, k in (("x", x), ("y", y))}
    return _regime_panels(cases, "x", "y", title or f"Regime of every mesh over the {mesh} grid",
                          "train_regime_maps", axes_of)


def train_speed_regimes(speed: pd.DataFrame, *, speed_body: str | None = None, title: str | None = None) -> Figure:
    """The δ range and regime of every mesh over speed, per figure case.

    Over the speed of the speed body, per figure case (a row of panels under its label) and
    mesh (columns): the DTE range [δ_min, δ_max] (µm) coloured by the mesh's regime, ±b dashed
    where near.

    Parameters
    ----------
    speed : pandas.DataFrame
        The train's speed grid: columns ``mesh``, ``figure_name``, ``speed_rpm`` (rpm),
        ``regime``, ``dte_min_m``, ``dte_max_m`` and ``backlash_m`` (m); optional ``figure`` (the
        row labels) and ``status``.
    speed_body : str, optional
        The body whose speed is on the x axis (its name in the label).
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
    require_columns(speed, ["mesh", "figure_name", "speed_rpm", "regime", "dte_min_m", "dte_max_m", "backlash_m"],
             "train_speed_regimes")
    meshes, figs = _meshes(speed), list(dict.fromkeys(speed["figure_name"]))
    labels = dict(zip(speed["figure_name"], speed.get("figure", speed["figure_name"])))
    with style():
        fig = new_figure(figsize=(WIDTH_IN, 2.0 * len(figs) + 0.8), layout="constrained")
        rows = np.atleast_1d(fig.subfigures(len(figs), 1))
        for i, (sf, f) in enumerate(zip(rows, figs)):
            axes = sf.subplots(1, len(meshes), squeeze=False)[0]
            sf.suptitle(str(labels[f]), x=0.01, ha="left", fontsize="medium")
            for j, (ax, m) in enumerate(zip(axes, meshes)):
                sub = speed[(speed["figure_name"] == f) & (speed["mesh"] == m)].sort_values("speed_rpm")
                ok = ok_rows(sub)
                n = sub["speed_rpm"].to_numpy(float)
                lo, hi = sub["dte_min_m"].to_numpy(float) * 1e6, sub["dte_max_m"].to_numpy(float) * 1e6
                colors = [REGIME_COLORS.get(r, NOT_OK_COLOR) if good else NOT_OK_COLOR
                          for r, good in zip(sub["regime"], ok)]
                ax.vlines(n, lo, hi, colors=colors, lw=1.6)
                bad = ~np.asarray(ok, bool)
                mid = np.where(np.isfinite(lo + hi), 0.5 * (lo + hi), 0.0)  # a failed case may have no DTE
                ax.plot(n[bad], mid[bad], ls="none", marker="X", ms=6, mfc=NOT_OK_COLOR, mec="0.3")
                for edge in _near_edges(np.concatenate([lo, hi]), float(sub["backlash_m"].iloc[0]) * 1e6):
                    ax.axhline(edge, color="0.4", ls="--", lw=0.6)
                if looks_log(np.unique(n)):
                    ax.set_xscale("log")
                ax.set_title(f"mesh {m}", loc="left")
                ax.ticklabel_format(axis="y", useOffset=False)
                if j == 0:
                    ax.set_ylabel("δ range (µm)")
                if i == len(figs) - 1:
                    ax.set_xlabel(f"speed of {speed_body} (rpm)" if speed_body else "speed (rpm)")
        fig.legend(handles=regime_handles(), loc="outside lower center", ncol=5)
        if title:
            fig.suptitle(title, x=0.01, ha="left")
    return fig


def train_bifurcation(sweep: pd.DataFrame, *, title: str | None = None) -> Figure:
    """Bifurcation diagram of a train sweep, one panel per mesh.

    A continuation sweep: the stroboscopic δ of every mesh against the swept parameter, up and
    down (each point starts from the previous point's state), the mesh's regime as a strip.

    Parameters
    ----------
    sweep : pandas.DataFrame
        A train sweep (:func:`gearstudy.analysis.bifurcation.sweep`): columns ``mesh``, ``value``,
        ``direction``, ``poincare_dte_m`` (m, list per row), ``regime`` and ``sweep``.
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
    require_columns(sweep, ["mesh", "value", "direction", "poincare_dte_m", "regime", "sweep"], "train_bifurcation")
    from gearstudy.plots.helpers import as_list

    meshes = _meshes(sweep)
    param = str(sweep["sweep"].iloc[0])
    key = param.split(".")[-1]
    label, scale = column_axis(key)
    with style():
        fig = new_figure(figsize=(WIDTH_IN, 2.4 * len(meshes) + 0.3), layout="constrained")
        axes = fig.subplots(len(meshes), 1, squeeze=False, sharex=True)[:, 0]
        for ax, m in zip(axes, meshes):
            for direction, color, marker in (("up", "#0072B2", "."), ("down", "#D55E00", "x")):
                sub = sweep[(sweep["mesh"] == m) & (sweep["direction"] == direction)]
                xs, ys = [], []
                for v, pts in zip(sub["value"], sub["poincare_dte_m"]):
                    for p in as_list(pts):
                        xs.append(v * scale)
                        ys.append(p * 1e6)
                ax.plot(xs, ys, ls="none", marker=marker, ms=2.5, color=color, label=direction)
            up = sweep[(sweep["mesh"] == m) & (sweep["direction"] == "up")].sort_values("value")
            if len(up):
                y0 = ax.get_ylim()[0]
                ax.scatter(up["value"] * scale, np.full(len(up), y0), marker="s", s=8,
                           c=[REGIME_COLORS.get(r, NOT_OK_COLOR) for r in up["regime"]], clip_on=False)
            ax.set_ylabel(f"{m}: δ at t = j·T0 (µm)")
            ax.legend(loc="upper right")
        axes[-1].set_xlabel(f"{param} ({label.split('(')[-1]}" if "(" in label else param)
        fig.suptitle(title or f"Sweep over {param} (up and down)", x=0.01, ha="left")
    return fig


def train_frequency_response(branches: pd.DataFrame, bifurcations: pd.DataFrame, run: str, *,
                             speed_body: str | None = None, title: str | None = None,
                             backlash_m: dict | None = None) -> Figure:
    """Continued periodic orbits of one figure case over speed, per mesh.

    Continued periodic orbits of one figure case over speed: δ_max and δ_min of every mesh
    (stable solid, unstable dashed), one panel per mesh, bifurcations marked (a grazing at the
    mesh that grazes, on the extreme that touches ±b); ±b dotted where the extremes reach near it.

    Parameters
    ----------
    branches : pandas.DataFrame
        The train's branch table: columns ``run``, ``window``, ``branch``, ``point``, ``value``
        (rpm), ``stable`` and per mesh ``<mesh>.dte_min_m``, ``<mesh>.dte_max_m`` (m).
    bifurcations : pandas.DataFrame
        Columns ``run``, ``type``, ``value``, ``mesh`` and the ``<mesh>.`` extremes (may be empty).
    run : str
        The figure case drawn.
    speed_body : str, optional
        The body whose speed is on the x axis.
    title : str, optional
        Figure title.
    backlash_m : dict, optional
        Mesh → backlash (m): the ±b lines and the grazing extremes.

    Returns
    -------
    matplotlib.figure.Figure
        On its own house-style Agg canvas (:func:`new_figure`); save it with :func:`save`.

    Raises
    ------
    ValueError
        No branch points for ``run``.
    """
    br = branches[branches["run"] == run]
    if br.empty:
        raise ValueError(f"train_frequency_response: no branch points for run {run!r}")
    meshes = [c.split(".")[0] for c in br.columns if c.endswith(".dte_max_m")]
    bif = bifurcations[bifurcations["run"] == run] if len(bifurcations) else bifurcations
    with style():
        fig = new_figure(figsize=(WIDTH_IN, 2.3 * len(meshes) + 0.4), layout="constrained")
        axes = fig.subplots(len(meshes), 1, squeeze=False, sharex=True)[:, 0]
        for ax, m in zip(axes, meshes):
            color = _MESH_COLORS[meshes.index(m) % len(_MESH_COLORS)]
            for (_, bid), pts in br.groupby(["window", "branch"]):
                pts = pts.sort_values("point")
                v = pts["value"].to_numpy(float)
                st = pts["stable"].to_numpy(bool)
                for col in (f"{m}.dte_max_m", f"{m}.dte_min_m"):
                    y = pts[col].to_numpy(float) * 1e6
                    for stable, ls in ((True, _STABLE_LS), (False, _UNSTABLE_LS)):
                        yy = np.where(st == stable, y, np.nan)
                        ax.plot(v, yy, ls=ls, color=color, lw=0.9)
            b = (backlash_m or {}).get(m)
            if b is not None:
                lo, hi = br[f"{m}.dte_min_m"].min(), br[f"{m}.dte_max_m"].max()
                pad = 0.25 * (hi - lo)
                for level in (b, -b):
                    if lo - pad <= level <= hi + pad:
                        ax.axhline(level * 1e6, color="0.45", ls=":", lw=0.8)
            if len(bif):
                for _, e in bif.iterrows():
                    if e["type"] == "grazing" and e.get("mesh", "") not in ("", m):
                        continue
                    y = e[f"{m}.dte_max_m"] if f"{m}.dte_max_m" in e.index else np.nan
                    if e["type"] == "grazing" and b is not None and f"{m}.dte_min_m" in e.index:
                        # the extreme that touches a surface ±b
                        y = min((e[f"{m}.dte_min_m"], e[f"{m}.dte_max_m"]),
                                key=lambda v: min(abs(v - b), abs(v + b)))
                    marker = {"grazing": "v", "fold": "s", "period-doubling": "D", "neimark-sacker": "*"}.get(e["type"], "o")
                    ax.plot(e["value"], float(y) * 1e6, marker=marker, ls="none", color="k", ms=4)
            ax.set_ylabel(f"{m}: δ extremes (µm)")
        axes[-1].set_xlabel(f"speed of {speed_body} (rpm)" if speed_body else "speed (rpm)")
        handles = [Line2D([], [], color="0.3", ls=_STABLE_LS, label="stable"),
                   Line2D([], [], color="0.3", ls=_UNSTABLE_LS, label="unstable")]
        if backlash_m:
            handles.append(Line2D([], [], color="0.45", ls=":", label="±b"))
        handles += [Line2D([], [], color="k", marker=mk, ls="none", label=lab) for mk, lab in
                    (("v", "grazing"), ("s", "fold"), ("D", "period doubling"), ("*", "Neimark–Sacker"))]
        fig.legend(handles=handles, loc="outside right upper", alignment="left")
        fig.suptitle(title or f"Periodic orbits of figure case {run} over speed", x=0.01, ha="left")
    return fig


def train_atlas(atlas: pd.DataFrame, mesh: str, *, speed_rpm: float | None = None, speed_body: str | None = None,
                title: str | None = None) -> Figure:
    """The regime of every mesh over speed × the backlash of ``mesh``; the study's speed dotted.

    Parameters
    ----------
    atlas : pandas.DataFrame
        The train's atlas (stage ``atlas``): columns ``mesh``, ``speed_rpm`` (rpm),
        ``atlas_backlash_m`` (m) and ``regime``; optional ``status``.
    mesh : str
        The mesh whose backlash is on the y axis.
    speed_rpm : float, optional
        The study's speed (rpm).
    speed_body : str, optional
        The body whose speed is on the x axis.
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
    axes_of = {"speed_rpm": (f"speed of {speed_body} (rpm)" if speed_body else "speed (rpm)", 1.0),
               "atlas_backlash_m": (f"backlash of {mesh} (µm)", 1e6)}
    fig = _regime_panels(atlas, "speed_rpm", "atlas_backlash_m", title or f"Regime atlas over speed × {mesh} backlash",
                         "train_atlas", axes_of)
    if speed_rpm is not None:
        with style():
            for ax in fig.axes:
                ax.axvline(speed_rpm, color="k", lw=0.6, ls=":")
    return fig
