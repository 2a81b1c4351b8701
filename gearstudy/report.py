"""The gearstudy report: results directory -> one self-contained HTML file and an A4 PDF.

:func:`build_report` reads only the files the pipeline wrote (contract "Results layout"): tidy
tables (parquet), ``claims.json``, ``provenance.json``, ``config.resolved.yaml`` and the figures
under ``figures/``. It never runs the solver. One Jinja2 template (``report/template.html.j2``,
autoescaped) and one stylesheet (``report/style.css``, inlined) give both outputs: the HTML as is
(figures embedded as ``data:`` URIs, SVG preferred, PNG fallback), the PDF through WeasyPrint
(``@media print`` rules: A4, page numbers, table of contents with ``target-counter``).

Every number shown is computed here from the tables; the template holds only words and layout.
Missing or undefined values (NaN, status not ok) are shown as "—" with a note, never as "nan".
The HTML is a pure function of the results directory (no build timestamp; the run date shown is the
one in provenance.json), and both files are written atomically (temporary file, then rename).

CLI: ``python -m gearstudy.report RESULTS_DIR OUT_HTML OUT_PDF``.
"""

from __future__ import annotations

import argparse
import base64
import json
import logging
import math
import os
import re
import sys
import tempfile
from pathlib import Path

import jinja2
import numpy as np
import pandas as pd
import yaml
from markupsafe import Markup

from gearstudy.params import SPEC

__all__ = ["build_report", "build_context", "render_html", "load_results", "fmt_num", "main"]

REPO_ROOT = Path(__file__).resolve().parent.parent
TEMPLATE_DIR = REPO_ROOT / "report"
TEMPLATE_NAME = "template.html.j2"
STYLESHEET_NAME = "style.css"
DASH = "—"
NBSP = "\u00a0"  # inside numbers ("2.54 × 10⁵") and between number and unit

CASE_COLUMNS = (
    "case_id", "backlash_m", "cm", "damping_scale", "speed_rpm", "mesh_hz", "regime", "motion",
    "period", "impacts_drive", "impacts_back", "dte_min_m", "dte_max_m", "dte_rms_m", "dte_amp_m",
    "force_rms_N", "force_max_N", "lle_per_s", "lle_error_per_s", "transient_s", "status",
)
FIGURE_CASE_COLUMNS = CASE_COLUMNS + (
    "figure", "nolds_lle_per_s", "nolds_samples", "floquet_lle_per_s", "lyapunov_sum_per_s",
    "trace_per_s", "xcheck_dte_error",
)
SWEEP_COLUMNS = ("sweep", "value", "direction", "point", "regime", "motion", "lle_per_s", "status")
REQUIRED_FILES = ("cases.parquet", "figure_cases.parquet", "claims.json", "provenance.json",
                  "config.resolved.yaml")

REGIMES = ("no-contact", "no-impact", "single-sided", "double-sided")
REGIME_LABELS = {
    "no-contact": "no contact", "no-impact": "no impact",
    "single-sided": "single-sided impact", "double-sided": "double-sided impact",
}
REGIME_ABBR = {"no-contact": "NC", "no-impact": "NI", "single-sided": "SS", "double-sided": "DS"}
HOLDS_LABELS = {"yes": "holds", "no": "does not hold", "partly": "holds partly", "n/a": "not decidable"}
HOLDS_CLASS = {"yes": "yes", "no": "no", "partly": "partly", "n/a": "na"}

# how a swept / tabulated parameter is shown: (label html, unit, scale from SI, significant digits)
AXES = {
    "backlash_m": (Markup("backlash <var>b</var>"), "µm", 1e6, 3),
    "cm": (Markup("mesh damping <var>c</var><sub>m</sub>"), "N·s/m", 1.0, 3),
    "damping_scale": (Markup("damping scale (<var>c</var><sub>t1</sub>, <var>c</var><sub>t2</sub>, "
                             "<var>c</var><sub>m</sub> × factor)"), "", 1.0, 3),
    "speed_rpm": (Markup("input speed <var>n</var><sub>1</sub>"), "rpm", 1.0, 4),
}
AXIS_TEXT = {"backlash_m": "b", "cm": "cm", "damping_scale": "damping scale", "speed_rpm": "n1"}

SYMBOL_HTML = {
    "z1": "<var>z</var><sub>1</sub>", "z2": "<var>z</var><sub>2</sub>", "m": "<var>m</var>",
    "I1": "<var>I</var><sub>1</sub>", "I2": "<var>I</var><sub>2</sub>",
    "rb1": "<var>r</var><sub>b1</sub>", "rb2": "<var>r</var><sub>b2</sub>",
    "kt1": "<var>k</var><sub>t1</sub>", "kt2": "<var>k</var><sub>t2</sub>",
    "ct1": "<var>c</var><sub>t1</sub>", "ct2": "<var>c</var><sub>t2</sub>",
    "cm": "<var>c</var><sub>m</sub>", "km": "<var>k</var><sub>m</sub>",
    "em": "<var>e</var><sub>m</sub>", "er": "<var>e</var><sub>r</sub>",
    "T1": "<var>T</var><sub>1</sub>", "T2": "<var>T</var><sub>2</sub>", "phi": "<var>φ</var>",
    "backlash_m": "<var>b</var>", "speed_rpm": "<var>n</var><sub>1</sub>",
}

_SUPERSCRIPT = str.maketrans("0123456789-+", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺")


# ------------------------------------------------------------------------------------------------
# number formatting
# ------------------------------------------------------------------------------------------------


def _finite(x) -> bool:
    try:
        return x is not None and not isinstance(x, (str, bool)) and math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


def fmt_num(x, sig: int = 3, unit: str | None = None, scale: float = 1.0, sci_low: float = 1e-3,
            sci_high: float = 1e5, sign: bool = False, exact: bool = False) -> str:
    """Format a number with ``sig`` significant digits (Unicode minus, ``× 10ⁿ`` outside
    [sci_low, sci_high)); "—" for None/NaN/inf. ``scale`` multiplies first (e.g. 1e6 for µm);
    ``exact`` strips trailing zeros (parameter values); ``sign`` forces a leading "+"."""
    if not _finite(x):
        return DASH
    v = float(x) * scale
    if v == 0.0:
        s = "0"
    else:
        e = math.floor(math.log10(abs(v)))
        if abs(v) >= sci_high or abs(v) < sci_low:
            mant = round(v / 10.0**e, sig - 1)
            if abs(mant) >= 10.0:
                mant, e = mant / 10.0, e + 1
            ms = f"{mant:.{max(sig - 1, 0)}f}"
            if exact and "." in ms:
                ms = ms.rstrip("0").rstrip(".")
            s = f"{ms}{NBSP}×{NBSP}10{str(e).translate(_SUPERSCRIPT)}"
        else:
            decimals = max(sig - 1 - e, 0)
            s = f"{round(v, decimals):.{decimals}f}"
            if exact and "." in s:
                s = s.rstrip("0").rstrip(".")
    if s.startswith("-"):
        s = "−" + s[1:]
    elif sign and v > 0:
        s = "+" + s
    if s in ("−0", "+0"):
        s = "0"
    return f"{s}{NBSP}{unit}" if unit else s


def fmt_pm(value, error, unit: str | None = None, max_sig: int = 6) -> tuple[str, str]:
    """(value, error) strings: the error to 2 significant digits and the value to the same decimal
    place, as long as that needs at most ``max_sig`` digits of the value; otherwise (or when the
    error is missing/zero) each is formatted on its own."""
    if not _finite(value):
        return DASH, fmt_num(error, 2)
    v, err = float(value), float(error) if _finite(error) else math.nan
    if not (err > 0) or not (1e-6 <= err < 1e5) or abs(v) >= 1e6:
        return fmt_num(v, 3, unit), fmt_num(error, 2)
    decimals = max(1 - math.floor(math.log10(err)), 0)
    if v != 0 and decimals + 1 + math.floor(math.log10(abs(v))) > max_sig:
        return fmt_num(v, max_sig, unit), fmt_num(err, 2)
    vs = f"{round(v, decimals):.{decimals}f}"
    vs = vs[1:] if re.fullmatch(r"-0\.?0*", vs) else vs.replace("-", "−")
    return (f"{vs}{NBSP}{unit}" if unit else vs), f"{round(err, decimals):.{decimals}f}"


def fmt_pct(x, sig: int = 2) -> str:
    return DASH if not _finite(x) else fmt_num(100.0 * float(x), sig=sig, sci_low=1e-2) + " %"


def fmt_int(x) -> str:
    return str(int(round(float(x)))) if _finite(x) else DASH


def fmt_count(x) -> str:
    """Impacts per period: whole numbers as integers, otherwise 3 significant digits."""
    if not _finite(x):
        return DASH
    v = float(x)
    return str(int(round(v))) if abs(v - round(v)) < 1e-9 else fmt_num(v, 3)


def fmt_duration(seconds) -> str:
    if not _finite(seconds):
        return DASH
    s = float(seconds)
    if s < 60:
        return fmt_num(s, 3, "s")
    m, sec = divmod(int(round(s)), 60)
    h, m = divmod(m, 60)
    if h:
        return f"{h} h {m:02d} min"
    return f"{m} min {sec:02d} s"


def fmt_axis(col: str, v, unit: bool = True) -> str:
    """A grid/sweep coordinate (b in µm, cm in N·s/m, n1 in rpm), trailing zeros stripped."""
    _, u, scale, sig = AXES.get(col, ("", "", 1.0, 3))
    return fmt_num(v, sig, (u or None) if unit else None, scale, exact=True)


def fmt_range(col: str, values) -> str:
    vals = [float(v) for v in values if _finite(v)]
    if not vals:
        return DASH
    lo, hi = min(vals), max(vals)
    if lo == hi:
        return fmt_axis(col, lo)
    return f"{fmt_axis(col, lo, unit=False)}–{fmt_axis(col, hi)}"


def _text(x) -> str:
    """A label from a table cell; '—' for missing."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return DASH
    s = str(x).strip()
    return s if s and s.lower() not in ("nan", "none", "null") else DASH


def regime_label(r) -> str:
    return REGIME_LABELS.get(r, _text(r))


def _ok(df: pd.DataFrame) -> pd.Series:
    return df["status"].astype(str).eq("ok")


def _rel_diff(a, b):
    if not (_finite(a) and _finite(b)):
        return math.nan
    a, b = float(a), float(b)
    den = max(abs(a), abs(b))
    return 0.0 if den == 0.0 else abs(a - b) / den


# ------------------------------------------------------------------------------------------------
# loading
# ------------------------------------------------------------------------------------------------


def _read_table(path: Path, columns, what: str) -> pd.DataFrame:
    df = pd.read_parquet(path)
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ValueError(f"{path}: {what} is missing columns {missing}")
    return df


def _read_optional(path: Path, columns=(), what="table"):
    return _read_table(path, columns, what) if path.is_file() else None


def load_results(results_dir) -> dict:
    """Read every results file the report uses. Raises FileNotFoundError naming the required
    files that are missing; optional files (speed, sweeps, arrays, figures) may be absent."""
    res = Path(results_dir)
    missing = [f for f in REQUIRED_FILES if not (res / f).is_file()]
    if missing:
        raise FileNotFoundError(f"results directory {res} lacks {', '.join(missing)}")
    out = {
        "dir": res,
        "cases": _read_table(res / "cases.parquet", CASE_COLUMNS, "the case grid"),
        "figure_cases": _read_table(res / "figure_cases.parquet", FIGURE_CASE_COLUMNS, "the figure cases"),
        "speed": _read_optional(res / "speed.parquet", CASE_COLUMNS, "the speed grid"),
        "claims": json.loads((res / "claims.json").read_text(encoding="utf-8")),
        "provenance": json.loads((res / "provenance.json").read_text(encoding="utf-8")),
        "config": yaml.safe_load((res / "config.resolved.yaml").read_text(encoding="utf-8")) or {},
        "sweeps": {},
        "arrays": {},
    }
    if not isinstance(out["claims"], list):
        raise ValueError(f"{res / 'claims.json'}: expected a list of claims")
    bif = res / "bifurcation"
    if bif.is_dir():
        names = sorted(p.stem for p in bif.glob("*.parquet"))
        order = [n for n in ("backlash_m", "cm", "speed_rpm") if n in names] + \
                [n for n in names if n not in ("backlash_m", "cm", "speed_rpm")]
        for name in order:
            out["sweeps"][name] = _read_table(bif / f"{name}.parquet", SWEEP_COLUMNS, f"sweep {name}")
    for slug in (_case_slug(r) for r in out["figure_cases"].itertuples(index=False)):
        arrays = {}
        for kind, cols in (("timeseries", ("t_s", "dte_m", "dte_rate_m_s")),
                           ("spectrum", ("freq_hz", "order", "amp_m")),
                           ("poincare", ("dte_m", "dte_rate_m_s")), ("convergence", ("t_s", "residual_m"))):
            arrays[kind] = _read_optional(res / "figure_cases" / f"{slug}_{kind}.parquet", cols, kind)
        out["arrays"][slug] = arrays
    return out


def _figure_number(label) -> int:
    digits = re.findall(r"\d+", str(label))
    return int(digits[0]) if digits else 10**6


def _case_slug(row) -> str:
    """File stem and section id of a figure case: its case_id (= the config figure name, e.g.
    "fig2", which names results/figure_cases/fig2_*.parquet and figures/fig2.svg)."""
    cid = str(getattr(row, "case_id", "") or "")
    return cid if re.fullmatch(r"[A-Za-z][\w-]*", cid) else _slug(row.figure)


def _slug(figure_label) -> str:
    digits = re.findall(r"\d+", str(figure_label))
    return "fig" + digits[0] if digits else re.sub(r"[^a-z0-9]+", "-", str(figure_label).lower()).strip("-")


def _figure(res: Path, name: str, alt: str) -> dict:
    """Embed results/figures/NAME.svg (preferred) or .png as a data: URI."""
    for ext, mime in (("svg", "image/svg+xml"), ("png", "image/png")):
        p = res / "figures" / f"{name}.{ext}"
        if p.is_file() and p.stat().st_size > 0:
            data = base64.b64encode(p.read_bytes()).decode("ascii")
            return {"name": name, "src": f"data:{mime};base64,{data}", "format": ext, "alt": alt,
                    "missing": False}
    return {"name": name, "src": None, "format": None, "alt": alt, "missing": True,
            "note": f"Figure not available: neither figures/{name}.svg nor figures/{name}.png exists."}


# ------------------------------------------------------------------------------------------------
# context
# ------------------------------------------------------------------------------------------------


def _damping_axis(cases: pd.DataFrame, config: dict) -> str:
    axis = ((config.get("grid") or {}).get("damping_axis")) if isinstance(config.get("grid"), dict) else None
    if axis in ("cm", "damping_scale"):
        return axis
    return "cm" if cases["cm"].nunique() > 1 or cases["damping_scale"].nunique() <= 1 else "damping_scale"


def _param_value(config: dict, key: str):
    """(value, source-or-None) of a parameter from the resolved config."""
    params = config.get("params") or {}
    entry = params.get(key) if isinstance(params, dict) else None
    if isinstance(entry, dict):
        return entry.get("value", SPEC.get(key, (None,))[0]), entry.get("source")
    if entry is not None:
        return entry, None
    if key in config and not isinstance(config[key], (dict, list)):
        return config[key], None
    return (SPEC[key][0], None) if key in SPEC else (None, None)


def _same(a, b) -> bool:
    try:
        return math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=0.0)
    except (TypeError, ValueError):
        return a == b


def _param_rows(config, cases, figure_cases, axis) -> list[dict]:
    rows = []
    for key, (default, unit, desc, src, *_rest) in SPEC.items():
        value, source = _param_value(config, key)
        if source is None:
            source = src if _same(value, default) else "override"
        note = ""
        if key == "backlash_m":
            shown = ", ".join(fmt_axis("backlash_m", b, unit=False) for b in figure_cases["backlash_m"]) + " µm"
            value_txt = shown
            unit_txt = ""
            note = f"figure cases; grid {fmt_range('backlash_m', cases['backlash_m'].unique())}"
        else:
            value_txt = fmt_num(value, 6, None, exact=True) if _finite(value) else _text(value)
            unit_txt = "" if unit == "-" else unit
            if key == axis or (axis == "damping_scale" and key in ("ct1", "ct2", "cm")):
                note = "swept in the grid" if axis == key else "scaled in the grid"
        if key == "speed_rpm":
            note = f"mesh frequency {fmt_num(_mesh_hz(config), 4, 'Hz')}"
        rows.append({"key": key, "symbol": Markup(SYMBOL_HTML.get(key, key)), "description": desc,
                     "value": value_txt, "unit": unit_txt, "source": source, "note": note})
    md, md_src = _param_value(config, "mesh_damping")
    md = md if md is not None else config.get("mesh_damping", "always")
    rows.append({"key": "mesh_damping", "symbol": Markup("—"), "description": "mesh-damping law",
                 "value": _text(md), "unit": "",
                 "source": md_src or ("paper" if md == "always" else "override"),
                 "note": "as in eq. (6)" if md == "always" else "differs from eq. (6)"})
    return rows


def _mesh_hz(config) -> float:
    z1, _ = _param_value(config, "z1")
    n1, _ = _param_value(config, "speed_rpm")
    return float(n1) * float(z1) / 60.0


def _subset(values, limit):
    """Every k-th value so at most ``limit`` remain; returns (values, k)."""
    values = list(values)
    k = max(1, math.ceil(len(values) / limit))
    return values[::k], k


def _pivot_tables(cases: pd.DataFrame, axis: str, max_rows=26, max_cols=11) -> dict:
    ok = _ok(cases)
    bs_all = sorted(cases["backlash_m"].unique())
    ds_all = sorted(cases[axis].unique())
    bs, kb = _subset(bs_all, max_rows)
    ds, kd = _subset(ds_all, max_cols)
    by = {(r.backlash_m, getattr(r, axis)): r for r in cases.itertuples(index=False)}
    label, unit, _, _ = AXES[axis]
    col_heads = [fmt_axis(axis, d, unit=False) for d in ds]

    def table(key, title, fmt, cls=None):
        rows, n_dash = [], 0
        for b in bs:
            cells = []
            for d in ds:
                r = by.get((b, d))
                if r is None:
                    cells.append({"text": DASH, "cls": "na", "title": "no case"})
                    n_dash += 1
                    continue
                good = r.status == "ok"
                txt = fmt(getattr(r, key)) if good else DASH
                if txt == DASH:
                    n_dash += 1
                c = cls(r) if (cls and good) else ("na" if txt == DASH else "")
                cells.append({"text": txt, "cls": c,
                              "title": "" if good else f"status: {_text(r.status)}"})
            rows.append({"head": fmt_axis("backlash_m", b, unit=False), "cells": cells})
        return {"key": key, "title": title, "rows": rows, "n_dash": n_dash}

    def regime_cls(r):
        return f"reg reg-{r.regime}" if r.regime in REGIMES else "na"

    tables = [
        table("dte_amp_m", "DTE amplitude (max − min)/2 in µm", lambda v: fmt_num(v, 3, None, 1e6)),
        table("force_max_N", "Peak dynamic mesh force in N", lambda v: fmt_num(v, 3)),
        table("force_rms_N", "RMS dynamic mesh force in N", lambda v: fmt_num(v, 3)),
        table("regime", "Contact regime", lambda v: REGIME_ABBR.get(v, _text(v)), regime_cls),
    ]
    n_not_ok = int((~ok).sum())
    return {
        "tables": tables, "col_label": label, "col_unit": unit, "col_heads": col_heads,
        "row_label": AXES["backlash_m"][0], "row_unit": "µm", "kb": kb, "kd": kd,
        "kb_ord": _ordinal(kb), "kd_ord": _ordinal(kd),
        "n_rows_shown": len(bs), "n_rows": len(bs_all), "n_cols_shown": len(ds), "n_cols": len(ds_all),
        "n_not_ok": n_not_ok, "regime_legend": [(REGIME_ABBR[r], REGIME_LABELS[r], r) for r in REGIMES],
    }


def _ordinal(k: int) -> str:
    suffix = "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"{k}{suffix}"


def _counts(series: pd.Series, order=None) -> list[dict]:
    vc = series.value_counts()
    keys = [k for k in (order or []) if k in vc.index] + sorted(k for k in vc.index if k not in (order or []))
    total = int(vc.sum())
    return [{"key": k, "label": regime_label(k), "n": int(vc[k]), "share": fmt_pct(vc[k] / total)}
            for k in keys]


def _motion_order(m: str):
    mm = re.match(r"period-(\d+)$", str(m))
    return (0, int(mm.group(1)), "") if mm else (1, 0, str(m))


def _intervals(df: pd.DataFrame, x: str, label_fn, unit_col: str | None = None, max_runs: int = 12) -> str:
    """'300–750 rpm: no impact; 900 rpm: single-sided impact; …' over the sorted column x
    (formatted with the units of ``unit_col``, default x)."""
    d = df.sort_values(x)
    runs = []
    for v, lab in zip(d[x], (label_fn(r) for r in d.itertuples(index=False))):
        if runs and runs[-1][2] == lab:
            runs[-1][1] = v
        else:
            runs.append([v, v, lab])
    parts = [f"{fmt_range(unit_col or x, [a, b])}: {lab}" for a, b, lab in runs]
    if len(parts) > max_runs:
        parts = parts[:max_runs] + [f"… {len(parts) - max_runs} further changes (see the figure)"]
    return "; ".join(parts)


def _case_label(r) -> str:
    return regime_label(r.regime) if r.status == "ok" else f"status {_text(r.status)}"


def _motion_label(r) -> str:
    return _text(r.motion) if r.status == "ok" else f"status {_text(r.status)}"


def _dominant_orders(spec: pd.DataFrame | None, n=3) -> str:
    if spec is None or spec.empty:
        return DASH
    f = spec["freq_hz"].to_numpy(dtype=float)
    df = float(np.min(np.diff(np.unique(f)))) if len(np.unique(f)) > 1 else 0.0
    # leave out DC and its window leakage (a Hann main lobe is ±2 bins wide)
    s = spec[(spec["freq_hz"] > 2.5 * df) & np.isfinite(spec["amp_m"])]
    if s.empty:
        return DASH
    peak = s["amp_m"].max()
    a = s["amp_m"].to_numpy()
    # local maxima only, so one line's leakage does not count as several
    is_peak = np.r_[a[0] > a[1] if len(a) > 1 else True,
                    (a[1:-1] >= a[:-2]) & (a[1:-1] >= a[2:]),
                    a[-1] > a[-2] if len(a) > 1 else False]
    top = s[is_peak & (a >= 0.01 * peak)].nlargest(n, "amp_m")
    return ", ".join(f"{fmt_num(o, 3, exact=True)}× ({fmt_num(v, 2, 'µm', 1e6)})"
                     for o, v in zip(top["order"], top["amp_m"]))


def _figure_case_items(data, res: Path) -> list[dict]:
    fc = data["figure_cases"].copy()
    fc["_n"] = [_figure_number(f) for f in fc["figure"]]
    items = []
    for r in fc.sort_values(["_n", "figure"]).itertuples(index=False):
        slug = _case_slug(r)
        arr = data["arrays"].get(slug, {})
        ok = r.status == "ok"
        ts, pp, conv = arr.get("timeseries"), arr.get("poincare"), arr.get("convergence")
        notes = []
        if not ok:
            notes.append(f"Status of this case: {_text(r.status)}; its metrics are withheld (—).")
        lle_txt, err_txt = fmt_pm(r.lle_per_s, r.lle_error_per_s) if ok else (DASH, DASH)
        if ok and not _finite(r.lle_per_s):
            notes.append("The largest Lyapunov exponent was not computed for this case.")
        stats = [
            ("DTE min / max", f"{fmt_num(r.dte_min_m, 3, None, 1e6)} / {fmt_num(r.dte_max_m, 3, 'µm', 1e6)}"),
            ("DTE amplitude / RMS", f"{fmt_num(r.dte_amp_m, 3, None, 1e6)} / {fmt_num(r.dte_rms_m, 3, 'µm', 1e6)}"),
            ("mesh force RMS / peak", f"{fmt_num(r.force_rms_N, 3)} / {fmt_num(r.force_max_N, 3, 'N')}"),
            ("mesh frequency", fmt_num(r.mesh_hz, 4, "Hz")),
            ("transient discarded", fmt_num(r.transient_s, 3, "s")),
            ("window analysed", (f"{fmt_int(len(ts) / max(1, round(len(ts) / max(len(pp), 1))))} mesh periods"
                                 if ts is not None and pp is not None and len(pp) else DASH)),
            ("Poincaré points", fmt_int(len(pp)) if pp is not None else DASH),
            ("dominant spectral lines (order × mesh)", _dominant_orders(arr.get("spectrum"))),
            ("status", _text(r.status)),
        ]
        if ts is None:
            notes.append(f"figure_cases/{slug}_timeseries.parquet is missing.")
        items.append({
            "slug": slug, "label": _text(r.figure), "case_id": _text(r.case_id), "status": _text(r.status),
            "b": fmt_axis("backlash_m", r.backlash_m),
            "regime": regime_label(r.regime) if ok else DASH,
            "impacts_drive": fmt_count(r.impacts_drive) if ok else DASH,
            "impacts_back": fmt_count(r.impacts_back) if ok else DASH,
            "motion": _text(r.motion) if ok else DASH,
            "lle": lle_txt, "lle_err": err_txt, "stats": stats, "notes": notes,
            "figure": _figure(res, slug, f"{_text(r.figure)} reproduction: time history, spectrum, phase diagram"),
            "conv_final": fmt_num(conv["residual_m"].iloc[-1], 2, "µm", 1e6) if conv is not None and len(conv) else DASH,
        })
    return items


_L1 = "<var>λ</var><sub>1</sub>"
VERIFICATION_ROWS = (
    # key, label (trusted HTML), starts a group
    ("xcheck", Markup("DTE vs scipy DOP853 (error relative to the DTE range)"), True),
    ("lle", Markup(f"{_L1}, variational QR (1/s)"), True),
    ("floquet", Markup(f"{_L1}, Floquet (1/s)"), False),
    ("floquet_rel", Markup("relative difference"), False),
    ("sum", Markup("sum of the Lyapunov spectrum (1/s)"), True),
    ("trace", Markup("trace of the Jacobian (1/s)"), False),
    ("sum_rel", Markup("relative difference"), False),
    ("nolds", Markup(f"{_L1}, nolds time-series estimate (1/s)"), True),
    ("nolds_n", Markup("nolds samples"), False),
    ("agree", Markup(f"sign agrees with the variational {_L1}"), False),
    ("conv_final", Markup("transient: final residual (µm)"), True),
    ("conv_t", Markup("transient: at <var>t</var> (s)"), False),
)


def _verification(data) -> dict:
    """Checks × figure cases (transposed so that it fits a page and a phone)."""
    fc = data["figure_cases"].copy()
    fc["_n"] = [_figure_number(f) for f in fc["figure"]]
    fc = fc.sort_values(["_n", "figure"])
    per_case, notes = [], []
    for r in fc.itertuples(index=False):
        slug = _case_slug(r)
        conv = data["arrays"].get(slug, {}).get("convergence")
        if _finite(r.nolds_lle_per_s) and _finite(r.lle_per_s):
            agree = "yes" if np.sign(r.nolds_lle_per_s) == np.sign(r.lle_per_s) else "no"
        else:
            agree = DASH
        if not _finite(r.floquet_lle_per_s):
            notes.append(f"{_text(r.figure)}: no Floquet exponent (motion {_text(r.motion)}; "
                         "Floquet multipliers exist only for periodic orbits).")
        has_conv = conv is not None and len(conv) > 0
        per_case.append({
            "xcheck": fmt_num(r.xcheck_dte_error, 2),
            "lle": (" ± ".join(fmt_pm(r.lle_per_s, r.lle_error_per_s)) if _finite(r.lle_per_s) else DASH),
            "floquet": fmt_num(r.floquet_lle_per_s, 3),
            "floquet_rel": fmt_num(_rel_diff(r.lle_per_s, r.floquet_lle_per_s), 2),
            "sum": fmt_num(r.lyapunov_sum_per_s, 5),
            "trace": fmt_num(r.trace_per_s, 5),
            "sum_rel": fmt_num(_rel_diff(r.lyapunov_sum_per_s, r.trace_per_s), 2),
            "nolds": fmt_num(r.nolds_lle_per_s, 3),
            "nolds_n": fmt_int(r.nolds_samples),
            "agree": agree,
            "conv_final": fmt_num(conv["residual_m"].iloc[-1], 2, None, 1e6) if has_conv else DASH,
            "conv_t": fmt_num(conv["t_s"].iloc[-1], 3) if has_conv else DASH,
        })
    rows = [{"key": k, "label": lab, "group": g, "cells": [c[k] for c in per_case]}
            for k, lab, g in VERIFICATION_ROWS]
    agree_n = sum(c["agree"] == "yes" for c in per_case)
    judged = sum(c["agree"] in ("yes", "no") for c in per_case)
    xmax = fc["xcheck_dte_error"].max() if fc["xcheck_dte_error"].notna().any() else math.nan
    smax = max((_rel_diff(a, b) for a, b in zip(fc["lyapunov_sum_per_s"], fc["trace_per_s"])
                if _finite(a) and _finite(b)), default=math.nan)
    return {"cases": [_text(f) for f in fc["figure"]], "rows": rows, "notes": notes,
            "agree_n": agree_n, "judged": judged, "xcheck_max": fmt_num(xmax, 2),
            "sum_rel_max": fmt_num(smax, 2),
            "figure": _figure(data["dir"], "convergence", "transient convergence of the figure cases")}


def _sweep_items(data) -> list[dict]:
    items = []
    for name, sw in data["sweeps"].items():
        ok = _ok(sw)
        up = sw[sw["direction"] == "up"]
        down = sw[sw["direction"] == "down"]
        n_dirs = sw["direction"].nunique()
        # disagreement between up and down at the same parameter value (hysteresis / coexistence)
        m = up.merge(down, on="value", suffixes=("_u", "_d"))
        both_ok = (m["status_u"] == "ok") & (m["status_d"] == "ok")
        diff = both_ok & ((m["regime_u"] != m["regime_d"]) | (m["motion_u"] != m["motion_d"]))
        diff_vals = sorted(m.loc[diff, "value"].unique())
        lle = sw.loc[ok, "lle_per_s"]
        motions = sorted(sw.loc[ok, "motion"].dropna().unique(), key=_motion_order)
        chaotic = sw.loc[ok, "motion"].eq("chaotic")
        label, unit, _, _ = AXES.get(name, (Markup(name), "", 1.0, 3))
        items.append({
            "name": name, "id": f"bif-{name.replace('_', '-')}", "label": label,
            "range": fmt_range(name, sw["value"].unique()),
            "n_points": fmt_int(len(up) if len(up) else len(sw)), "n_dirs": n_dirs,
            "directions": " and ".join(sorted(sw["direction"].unique(), key=lambda d: (d != "up", d))),
            "n_diff": len(diff_vals),
            "diff_range": fmt_range(name, diff_vals) if diff_vals else "",
            "motions": ", ".join(motions) if motions else DASH,
            "n_chaotic": int(chaotic.sum()), "n_total": len(sw), "n_not_ok": int((~ok).sum()),
            "lle_max": fmt_num(lle.max(), 3, "1/s") if len(lle.dropna()) else DASH,
            "lle_min": fmt_num(lle.min(), 3, "1/s") if len(lle.dropna()) else DASH,
            "regimes": _intervals(up if len(up) else sw, "value", _case_label, unit_col=name),
            "motion_runs": _intervals(up if len(up) else sw, "value", _motion_label, unit_col=name),
            "figure": _figure(data["dir"], f"bifurcation_{name}", f"bifurcation diagram over {name}"),
        })
    return items


def _map_context(data, axis) -> dict:
    cases = data["cases"]
    ok = _ok(cases)
    okc = cases[ok]
    lle = okc["lle_per_s"].dropna()
    pos = okc[okc["lle_per_s"] > 0]
    speed = data["speed"]
    speed_rows = []
    if speed is not None:
        for b, g in sorted(speed.groupby("backlash_m"), key=lambda t: t[0]):
            speed_rows.append({"b": fmt_axis("backlash_m", b), "regimes": _intervals(g, "speed_rpm", _case_label),
                               "motions": _intervals(g, "speed_rpm", _motion_label)})
    motions = okc["motion"].fillna("—")
    motion_counts = _counts(motions, sorted(motions.unique(), key=_motion_order))
    for mc in motion_counts:
        mc["label"] = mc["key"]
    res = data["dir"]
    return {
        "regime_counts": _counts(okc["regime"], list(REGIMES)),
        "motion_counts": motion_counts,
        "n_ok": int(ok.sum()), "n_cases": len(cases), "n_not_ok": int((~ok).sum()),
        "lle_min": fmt_num(lle.min(), 3, "1/s") if len(lle) else DASH,
        "lle_max": fmt_num(lle.max(), 3, "1/s") if len(lle) else DASH,
        "n_positive": len(pos),
        "speed_rows": speed_rows,
        "speed_range": fmt_range("speed_rpm", speed["speed_rpm"].unique()) if speed is not None else DASH,
        "speed_n": speed["speed_rpm"].nunique() if speed is not None else 0,
        "figures": {k: _figure(res, k, alt) for k, alt in (
            ("regime_map", "contact regime over backlash and damping"),
            ("lle_map", "largest Lyapunov exponent over backlash and damping"),
            ("motion_map", "motion type over backlash and damping"),
            ("speed_regimes", "regimes over input speed for the figure backlash values"),
            ("amplitude_vs_backlash", "DTE amplitude against backlash"))},
    }


def _trend_sentence(cases, axis, config) -> str | None:
    okc = cases[_ok(cases)]
    if okc.empty:
        return None
    ref_key = "cm" if axis == "cm" else "damping_scale"
    ref = float(_param_value(config, "cm")[0]) if axis == "cm" else 1.0
    levels = np.array(sorted(okc[axis].unique()))
    level = levels[np.argmin(np.abs(levels - ref))]
    line = okc[okc[axis] == level].sort_values("backlash_m")
    if len(line) < 2:
        return None
    a = line["dte_amp_m"].to_numpy()
    first, last = a[0], a[-1]
    d = np.diff(a)
    if np.all(d >= 0):
        how = "increases monotonically"
    elif np.all(d <= 0):
        how = "decreases monotonically"
    elif last > first:
        how = "increases overall, not monotonically"
    else:
        how = "decreases overall, not monotonically"
    return (f"At {AXIS_TEXT[ref_key]} = {fmt_axis(axis, level)} the DTE amplitude {how} with backlash: "
            f"{fmt_num(first, 3, 'µm', 1e6)} at b = {fmt_axis('backlash_m', line['backlash_m'].iloc[0])}, "
            f"{fmt_num(last, 3, 'µm', 1e6)} at b = {fmt_axis('backlash_m', line['backlash_m'].iloc[-1])} "
            f"(peak {fmt_num(a.max(), 3, 'µm', 1e6)}).")


def _claims(data) -> tuple[list[dict], dict]:
    rows = []
    tally = {"yes": 0, "partly": 0, "no": 0, "other": 0}
    for c in data["claims"]:
        holds = str(c.get("holds", "")).strip().lower()
        tally[holds if holds in tally else "other"] += 1
        rows.append({"claim": _text(c.get("claim")), "paper_says": _text(c.get("paper_says")),
                     "finding": _text(c.get("finding")), "holds": HOLDS_CLASS.get(holds, "unknown"),
                     "holds_label": HOLDS_LABELS.get(holds, _text(c.get("holds"))),
                     "conditions": _text(c.get("conditions"))})
    return rows, tally


def _summary(data, axis, fig_items, maps, sweeps, claims_tally, claim_rows) -> dict:
    cases, cfg, prov = data["cases"], data["config"], data["provenance"]
    nb, nd = cases["backlash_m"].nunique(), cases[axis].nunique()
    run = [
        ("backlash × damping grid",
         f"{nb} × {nd} = {len(cases)} cases: b = {fmt_range('backlash_m', cases['backlash_m'].unique())}, "
         f"{AXIS_TEXT[axis]} = {fmt_range(axis, cases[axis].unique())}, at n1 = "
         f"{fmt_range('speed_rpm', cases['speed_rpm'].unique())}"),
    ]
    sp = data["speed"]
    if sp is not None:
        run.append(("speed grid", f"{sp['speed_rpm'].nunique()} speeds ({fmt_range('speed_rpm', sp['speed_rpm'].unique())}) "
                    f"× {sp['backlash_m'].nunique()} backlash values = {len(sp)} cases"))
    for s in sweeps:
        run.append((f"bifurcation sweep over {AXIS_TEXT.get(s['name'], s['name'])}",
                    f"{s['n_points']} points ({s['range']}), {s['directions']}"))
    run.append(("figure cases", f"{len(fig_items)} ({', '.join(i['label'] + ': b = ' + i['b'] for i in fig_items)})"))
    run.append(("wall time, first job to report", fmt_duration(prov.get("wall_time_s"))))
    run.append(("run date (UTC)", _text(prov.get("run_date_utc"))))

    findings = []
    for i in fig_items:
        if i["regime"] == DASH:
            findings.append(f"{i['label']} (b = {i['b']}): no result (status {i['status']}).")
            continue
        imp = f"{i['impacts_drive']} drive-side and {i['impacts_back']} back-side impacts per mesh period"
        findings.append(f"{i['label']} (b = {i['b']}): {i['regime']}, {imp}, {i['motion']} motion, "
                        f"largest Lyapunov exponent {i['lle']} ± {i['lle_err']}{NBSP}1/s.")
    rc = maps["regime_counts"]
    if rc:
        parts = ", ".join(f"{c['label']} {c['share']}" for c in rc)
        extra = f"; {maps['n_not_ok']} cases not ok (not converged or failed)" if maps["n_not_ok"] else ""
        findings.append(f"Over the {maps['n_cases']}-case grid: {parts} of the {maps['n_ok']} ok cases{extra}.")
    t = _trend_sentence(cases, axis, cfg)
    if t:
        findings.append(t)
    okc = cases[_ok(cases)]
    chaotic = okc[okc["motion"] == "chaotic"]
    if len(chaotic):
        top = chaotic.loc[chaotic["lle_per_s"].idxmax()] if chaotic["lle_per_s"].notna().any() else chaotic.iloc[0]
        findings.append(f"Chaotic motion in {len(chaotic)} of {len(okc)} ok grid cases, "
                        f"b = {fmt_range('backlash_m', chaotic['backlash_m'].unique())}, "
                        f"{AXIS_TEXT[axis]} = {fmt_range(axis, chaotic[axis].unique())}; largest exponent "
                        f"{fmt_num(top['lle_per_s'], 3, '1/s')} at b = {fmt_axis('backlash_m', top['backlash_m'])}, "
                        f"{AXIS_TEXT[axis]} = {fmt_axis(axis, top[axis])}.")
    elif len(okc):
        findings.append(f"No grid case is chaotic; the largest Lyapunov exponent is {maps['lle_max']}.")
    for s in sweeps:
        if s["n_diff"]:
            findings.append(f"The up and down {AXIS_TEXT.get(s['name'], s['name'])} sweeps disagree at "
                            f"{s['n_diff']} parameter values ({s['diff_range']}): coexisting attractors.")
    n_claims = sum(claims_tally.values())
    if n_claims:
        s = (f"Of {n_claims} claims of the paper checked against the tables, {claims_tally['yes']} hold, "
             f"{claims_tally['partly']} hold partly, {claims_tally['no']} do not hold"
             + (f" and {claims_tally['other']} cannot be decided from the tables" if claims_tally["other"] else ""))
        no = [c["claim"] for c in claim_rows if c["holds"] == "no"]
        findings.append(s + (f" ({'; '.join(no)})." if no else "."))
    return {"run": run, "findings": findings}


def _provenance(prov: dict, cfg: dict) -> dict:
    known = ("git_commit", "git_dirty", "packages", "versions", "config_sha256", "platform", "python",
             "run_date_utc", "wall_time_s", "numba_threads", "cpu_count", "jobs", "job_time_s")
    dirty = prov.get("git_dirty")
    commit = _text(prov.get("git_commit"))
    rows = [
        ("git commit", commit),
        ("working tree", DASH if dirty is None else ("dirty (uncommitted changes)" if dirty else "clean")),
        ("config SHA-256", _text(prov.get("config_sha256"))),
        ("run date (UTC)", _text(prov.get("run_date_utc"))),
        ("wall time, first job to report", fmt_duration(prov.get("wall_time_s"))
         + (f" ({fmt_num(prov.get('wall_time_s'), 4, 's')})" if _finite(prov.get("wall_time_s")) else "")),
        ("platform", _text(prov.get("platform"))),
        ("Python", _text(prov.get("python"))),
        ("numba threads", _text(prov.get("numba_threads"))),
        ("CPU count", _text(prov.get("cpu_count"))),
        ("pipeline jobs", _text(prov.get("jobs"))),
        ("summed job time", fmt_duration(prov.get("job_time_s"))),
    ]
    for k in sorted(set(prov) - set(known)):
        v = prov[k]
        rows.append((k.replace("_", " "), json.dumps(v, sort_keys=True, ensure_ascii=False)
                     if isinstance(v, (dict, list)) else _text(v)))
    pk = prov.get("packages") or prov.get("versions") or {}
    packages = sorted((str(k), _text(v)) for k, v in pk.items()) if isinstance(pk, dict) else []
    return {"rows": rows, "packages": packages, "dirty": bool(dirty), "commit_short": commit[:12]}


def build_context(data: dict) -> dict:
    """Everything the template shows, as formatted strings (and Markup for trusted snippets)."""
    res = data["dir"]
    cfg, cases = data["config"], data["cases"]
    axis = _damping_axis(cases, cfg)
    fig_items = _figure_case_items(data, res)
    maps = _map_context(data, axis)
    sweeps = _sweep_items(data)
    claim_rows, tally = _claims(data)
    summary = _summary(data, axis, fig_items, maps, sweeps, tally, claim_rows)
    influence = _pivot_tables(cases, axis)
    speed_val, speed_src = _param_value(cfg, "speed_rpm")
    md, _ = _param_value(cfg, "mesh_damping")
    md = md if md is not None else cfg.get("mesh_damping", "always")
    title = _text(cfg.get("title")) if cfg.get("title") else "gearstudy report"
    fig_labels = [i["label"] for i in fig_items]
    toc = [
        {"id": "summary", "num": "1", "title": "Summary"},
        {"id": "model", "num": "2", "title": "Model and parameters"},
        {"id": "reproduction", "num": "3", "title": "Reproduction of " + _join_figs(fig_labels),
         "children": [{"id": i["slug"], "num": f"3.{k + 1}", "title": f"{i['label']}: b = {i['b']}"}
                      for k, i in enumerate(fig_items)]},
        {"id": "claims", "num": "4", "title": "Claims of the paper vs results"},
        {"id": "maps", "num": "5", "title": "Regime, Lyapunov-exponent and motion maps",
         "children": [{"id": "map-regime", "num": "5.1", "title": "Contact regime"},
                      {"id": "map-lle", "num": "5.2", "title": "Largest Lyapunov exponent"},
                      {"id": "map-motion", "num": "5.3", "title": "Motion type"},
                      {"id": "map-speed", "num": "5.4", "title": "Regimes over input speed"}]},
        {"id": "bifurcation", "num": "6", "title": "Bifurcation diagrams",
         "children": [{"id": s["id"], "num": f"6.{k + 1}", "title": f"Sweep over {AXIS_TEXT.get(s['name'], s['name'])}"}
                      for k, s in enumerate(sweeps)]},
        {"id": "influence", "num": "7", "title": "Influence of backlash and damping"},
        {"id": "verification", "num": "8", "title": "Numerical verification"},
        {"id": "provenance", "num": "9", "title": "Provenance"},
    ]
    for entry in toc:
        entry.setdefault("children", [])
    return {
        "title": title,
        "fig_labels": _join_figs(fig_labels),
        "toc": toc,
        "summary": summary,
        "params": _param_rows(cfg, cases, data["figure_cases"], axis),
        "assume": {
            "speed": fmt_num(speed_val, 4, "rpm"), "speed_source": speed_src or
            ("assumption" if _same(speed_val, SPEC["speed_rpm"][0]) else "override"),
            "mesh_hz": fmt_num(_mesh_hz(cfg), 4, "Hz"),
            "mesh_damping": _text(md), "mesh_damping_is_eq6": md == "always",
        },
        "axis": axis, "axis_label": AXES[axis][0], "axis_text": AXIS_TEXT[axis],
        "fig_items": fig_items,
        "claims": claim_rows, "claims_tally": tally,
        "maps": maps,
        "sweeps": sweeps,
        "influence": influence,
        "verification": _verification(data),
        "provenance": _provenance(data["provenance"], cfg),
        "run_date": _text(data["provenance"].get("run_date_utc")),
        "run_date_meta": _iso_meta(data["provenance"].get("run_date_utc")),
    }


def _join_figs(labels) -> str:
    nums = [re.findall(r"\d+", s) for s in labels]
    if labels and all(nums):
        ns = [n[0] for n in nums]
        if len(ns) == 1:
            return f"Fig. {ns[0]}"
        return "Figs. " + ", ".join(ns[:-1]) + " and " + ns[-1]
    return ", ".join(labels)


def _iso_meta(value) -> str:
    """W3C date-time for the PDF metadata from 'YYYY-MM-DD[ T]HH:MM:SS[ UTC|Z|±hh:mm]'; '' if unparsable."""
    m = re.match(r"^(\d{4}-\d{2}-\d{2})(?:[ T](\d{2}:\d{2}(?::\d{2})?))?\s*(UTC|Z|[+-]\d{2}:?\d{2})?$",
                 _text(value).strip())
    if not m:
        return ""
    date, time, zone = m.groups()
    if not time:
        return date
    zone = "Z" if zone in (None, "UTC", "Z") else (zone if ":" in zone else zone[:3] + ":" + zone[3:])
    return f"{date}T{time}{zone}"


# ------------------------------------------------------------------------------------------------
# rendering
# ------------------------------------------------------------------------------------------------


def _environment(template_dir: Path) -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(template_dir)),
        autoescape=True,  # config titles, claims etc. are data: always escaped
        undefined=jinja2.StrictUndefined,
        trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True,
    )
    env.filters["num"] = fmt_num
    return env


def render_html(context: dict, template_dir=None) -> str:
    tdir = Path(template_dir) if template_dir else TEMPLATE_DIR
    css = (tdir / STYLESHEET_NAME).read_text(encoding="utf-8")
    env = _environment(tdir)
    return env.get_template(TEMPLATE_NAME).render(**context, stylesheet=Markup(css))


def _data_only_fetcher():
    """A WeasyPrint URL fetcher that serves data: URIs only (the report must be self-contained)."""
    try:  # WeasyPrint >= 66
        from weasyprint.urls import URLFetcher

        return URLFetcher(allowed_protocols={"data"})
    except ImportError:  # older WeasyPrint: a plain function
        from weasyprint import default_url_fetcher

        def fetch(url, *args, **kwargs):
            if not url.startswith("data:"):
                raise ValueError(f"report is self-contained; refusing to fetch {url}")
            return default_url_fetcher(url, *args, **kwargs)

        return fetch


def render_pdf(html: str) -> bytes:
    """The PDF of the report HTML (WeasyPrint, print media)."""
    import weasyprint

    log = logging.getLogger("weasyprint")
    level = log.level
    log.setLevel(logging.ERROR)  # screen-only CSS (overflow-x, …) would otherwise warn
    try:
        return weasyprint.HTML(string=html, url_fetcher=_data_only_fetcher(), base_url=".").write_pdf()
    finally:
        log.setLevel(level)


def _atomic_write(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def build_report(results_dir, out_html, out_pdf=None, *, template_dir=None) -> tuple[Path, Path | None]:
    """Render the report of ``results_dir`` to ``out_html`` (self-contained HTML) and ``out_pdf``
    (A4 PDF via WeasyPrint; skipped if None). Returns the two paths. Both are written atomically;
    the PDF is rendered before either file is replaced, so a failure leaves the old files."""
    data = load_results(results_dir)
    html = render_html(build_context(data), template_dir)
    pdf = render_pdf(html) if out_pdf is not None else None
    out_html = Path(out_html)
    _atomic_write(out_html, html.encode("utf-8"))
    if out_pdf is not None:
        out_pdf = Path(out_pdf)
        _atomic_write(out_pdf, pdf)
    return out_html, out_pdf


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m gearstudy.report",
                                 description="Build the gearstudy report (HTML + PDF) from a results directory.")
    ap.add_argument("results_dir", help="results directory written by the pipeline")
    ap.add_argument("out_html", help="output HTML file (self-contained)")
    ap.add_argument("out_pdf", help="output PDF file (A4)")
    ap.add_argument("--template-dir", default=None, help=f"template directory (default {TEMPLATE_DIR})")
    args = ap.parse_args(argv)
    html, pdf = build_report(args.results_dir, args.out_html, args.out_pdf, template_dir=args.template_dir)
    print(html)
    print(pdf)
    return 0


if __name__ == "__main__":
    sys.exit(main())
