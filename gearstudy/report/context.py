"""What the report says: every number and sentence, computed from the loaded tables.

:func:`build_context` turns the output of :func:`gearstudy.report.load.load_results` into the
strings the template shows (the template holds only words and layout). Missing or undefined values
(NaN, status not ok) become "—" with a note, never "nan". The backlash-trend sentence uses the
same rule as the claims test (:func:`gearstudy.analysis.claims.backlash_trend`), so the text cannot
contradict ``claims.json``.
"""
from __future__ import annotations

import json
import math
import re

import numpy as np
import pandas as pd
from markupsafe import Markup

from gearstudy.analysis.claims import TREND, backlash_trend, trend_of
from gearstudy.config.study import PAPER, claims_mode, paper_study
from gearstudy.gearbox.params import SPEC
from gearstudy.report.beyond import km_var_context, literature_context
from gearstudy.report.envelope import envelope_context
from gearstudy.report.format import (
    AXES,
    AXIS_TEXT,
    DASH,
    HOLDS_CLASS,
    HOLDS_LABELS,
    NBSP,
    REGIME_ABBR,
    REGIME_LABELS,
    REGIMES,
    SYMBOL_HTML,
    as_text,
    finite,
    fmt_axis,
    fmt_count,
    fmt_duration,
    fmt_int,
    fmt_num,
    fmt_pct,
    fmt_pm,
    fmt_range,
    intervals,
    ok_mask,
    ordinal,
    regime_label,
    rel_diff,
)
from gearstudy.report.load import case_slug, embed_figure, figure_number
from gearstudy.report.orbits import orbits_context
from gearstudy.report.sanity_view import sanity_context


def _damping_axis(cases: pd.DataFrame, config: dict) -> str:
    axis = ((config.get("grid") or {}).get("damping_axis")) if isinstance(config.get("grid"), dict) else None
    if axis in ("cm", "damping_scale"):
        return axis
    if cases is None:
        return "cm"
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


def _param_rows(config, cases, figure_cases, axis, is_paper_backlash: bool) -> list[dict]:
    """One row per parameter; its source computed: the SPEC source (paper / assumption /
    extension) when the value is the default, "override" when the config sets another."""
    rows = []
    for key, (default, unit, desc, src, *_rest) in SPEC.items():
        value, source = _param_value(config, key)
        if source is None:
            source = src if _same(value, default) else "override"
        note = ""
        if src == "extension":
            note = "model extension, not in the paper"
        if key == "speed_rpm" and source == "override":
            desc = "input speed n1"  # the default's reason (a generator shaft) is not the user's
        if key == "backlash_m":
            shown = ", ".join(fmt_axis("backlash_m", b, unit=False) for b in figure_cases["backlash_m"]) + " µm"
            value_txt = shown
            unit_txt = ""
            source = "paper" if is_paper_backlash else "override"
            note = "figure cases" + (f"; grid {fmt_range('backlash_m', cases['backlash_m'].unique())}"
                                     if cases is not None else "")
        else:
            value_txt = fmt_num(value, 6, None, exact=True) if finite(value) else as_text(value)
            unit_txt = "" if unit == "-" else unit
            if cases is not None and (key == axis or (axis == "damping_scale" and key in ("ct1", "ct2", "cm"))):
                note = "swept in the grid" if axis == key else "scaled in the grid"
        if key == "speed_rpm":
            note = f"mesh frequency {fmt_num(_mesh_hz(config), 4, 'Hz')}"
        if key == "km_var" and (config.get("km_var") or {}).get("values"):
            note += "; also " + ", ".join(fmt_num(v, 3, exact=True) for v in config["km_var"]["values"]) + \
                " at the figure cases"
        rows.append({"key": key, "symbol": Markup(SYMBOL_HTML.get(key, key)), "description": desc,
                     "value": value_txt, "unit": unit_txt, "source": source, "note": note})
    md, md_src = _param_value(config, "mesh_damping")
    md = md if md is not None else config.get("mesh_damping", "always")
    rows.append({"key": "mesh_damping", "symbol": Markup("—"), "description": "mesh-damping law",
                 "value": as_text(md), "unit": "",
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


def _pivot_tables(cases: pd.DataFrame, axis: str, max_rows=26, max_cols=11) -> dict | None:
    if cases is None:
        return None
    ok = ok_mask(cases)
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
                              "title": "" if good else f"status: {as_text(r.status)}"})
            rows.append({"head": fmt_axis("backlash_m", b, unit=False), "cells": cells})
        return {"key": key, "title": title, "rows": rows, "n_dash": n_dash}

    def regime_cls(r):
        return f"reg reg-{r.regime}" if r.regime in REGIMES else "na"

    tables = [
        table("dte_amp_m", "DTE amplitude (max − min)/2 in µm", lambda v: fmt_num(v, 3, None, 1e6)),
        table("force_max_N", "Peak dynamic mesh force in N", lambda v: fmt_num(v, 3)),
        table("force_rms_N", "RMS dynamic mesh force in N", lambda v: fmt_num(v, 3)),
        table("regime", "Contact regime", lambda v: REGIME_ABBR.get(v, as_text(v)), regime_cls),
    ]
    n_not_ok = int((~ok).sum())
    return {
        "tables": tables, "col_label": label, "col_unit": unit, "col_heads": col_heads,
        "row_label": AXES["backlash_m"][0], "row_unit": "µm", "kb": kb, "kd": kd,
        "kb_ord": ordinal(kb), "kd_ord": ordinal(kd),
        "n_rows_shown": len(bs), "n_rows": len(bs_all), "n_cols_shown": len(ds), "n_cols": len(ds_all),
        "n_not_ok": n_not_ok, "regime_legend": [(REGIME_ABBR[r], REGIME_LABELS[r], r) for r in REGIMES],
    }


def _counts(series: pd.Series, order=None) -> list[dict]:
    vc = series.value_counts()
    keys = [k for k in (order or []) if k in vc.index] + sorted(k for k in vc.index if k not in (order or []))
    total = int(vc.sum())
    return [{"key": k, "label": regime_label(k), "n": int(vc[k]), "share": fmt_pct(vc[k] / total)}
            for k in keys]


def _motion_order(m: str):
    mm = re.match(r"period-(\d+)$", str(m))
    return (0, int(mm.group(1)), "") if mm else (1, 0, str(m))


def _case_label(r) -> str:
    return regime_label(r.regime) if r.status == "ok" else f"status {as_text(r.status)}"


def _motion_label(r) -> str:
    return as_text(r.motion) if r.status == "ok" else f"status {as_text(r.status)}"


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


def _case_heading(label: str, b: str) -> str:
    """'Fig. 2: b = 20 µm', or the label alone when it already says the backlash."""
    norm = lambda t: re.sub(r"[\s\u00a0]+", "", t)
    return label if norm(f"b = {b}") in norm(label) else f"{label}: b = {b}"


def _figure_case_items(data, is_paper=True, config=None) -> list[dict]:
    fc = data["figure_cases"].copy()
    fc["_n"] = [figure_number(f) for f in fc["figure"]]
    items = []
    for r in fc.sort_values(["_n", "figure"]).itertuples(index=False):
        slug = case_slug(r)
        arr = data["arrays"].get(slug, {})
        ok = r.status == "ok"
        ts, pp, conv = arr.get("timeseries"), arr.get("poincare"), arr.get("convergence")
        notes = []
        if not ok:
            notes.append(f"Status of this case: {as_text(r.status)}; its metrics are withheld (—).")
        lle_txt, err_txt = fmt_pm(r.lle_per_s, r.lle_error_per_s) if ok else (DASH, DASH)
        if ok and not finite(r.lle_per_s):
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
            ("status", as_text(r.status)),
        ]
        if ts is None:
            notes.append(f"figure_cases/{slug}_timeseries.parquet is missing.")
        md = (config or {}).get("mesh_damping", "always")
        if ok and r.regime == "no-contact" and md == "always":
            notes.append("No contact, yet under mesh_damping: always (eq. (6)) the mesh damping force c_m·dδ/dt "
                         f"acts across the gap: the mesh force shown (RMS {fmt_num(r.force_rms_N, 3, 'N')}) is all "
                         "damping force; the teeth never touch.")
        items.append({
            "slug": slug, "label": as_text(r.figure), "case_id": as_text(r.case_id), "status": as_text(r.status),
            "heading": _case_heading(as_text(r.figure), fmt_axis("backlash_m", r.backlash_m)),
            "b": fmt_axis("backlash_m", r.backlash_m),
            "regime": regime_label(r.regime) if ok else DASH,
            "impacts_drive": fmt_count(r.impacts_drive) if ok else DASH,
            "impacts_back": fmt_count(r.impacts_back) if ok else DASH,
            "motion": as_text(r.motion) if ok else DASH,
            "lle": lle_txt, "lle_err": err_txt, "stats": stats, "notes": notes,
            "figure": embed_figure(data["figures"], slug, f"{as_text(r.figure)}"
                                   + (" (reproduction)" if is_paper else "") + ": time history, spectrum, phase diagram"),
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
    ("trace", Markup("trace of the Jacobian, mean over the orbit (1/s)"), False),
    ("contact", Markup("time in contact, |<var>δ</var>| &gt; <var>b</var>"), False),
    ("sum_rel", Markup("relative difference"), False),
    ("nolds", Markup(f"{_L1}, nolds (Rosenstein) from δ alone (1/s)"), True),
    ("nolds_series", Markup("its series"), False),
    ("nolds_n", Markup("nolds samples"), False),
    ("nolds_rel", Markup("relative difference"), False),
    ("agree", Markup(f"sign agrees with the variational {_L1}"), False),
    ("conv_final", Markup("transient: final residual (µm)"), True),
    ("conv_t", Markup("transient: at <var>t</var> (s)"), False),
)


def _verification(data, mesh_damping="always") -> dict:
    """Checks × figure cases (transposed so that it fits a page and a phone)."""
    fc = data["figure_cases"].copy()
    fc["_n"] = [figure_number(f) for f in fc["figure"]]
    fc = fc.sort_values(["_n", "figure"])
    per_case, notes = [], []
    for r in fc.itertuples(index=False):
        slug = case_slug(r)
        conv = data["arrays"].get(slug, {}).get("convergence")
        if finite(r.nolds_lle_per_s) and finite(r.lle_per_s):
            agree = "yes" if np.sign(r.nolds_lle_per_s) == np.sign(r.lle_per_s) else "no"
        else:
            agree = DASH
        if not finite(r.floquet_lle_per_s):
            notes.append(f"{as_text(r.figure)}: no Floquet exponent (motion {as_text(r.motion)}; "
                         "Floquet multipliers exist only for periodic orbits).")
        has_conv = conv is not None and len(conv) > 0
        per_case.append({
            "xcheck": fmt_num(r.xcheck_dte_error, 2),
            "lle": (" ± ".join(fmt_pm(r.lle_per_s, r.lle_error_per_s)) if finite(r.lle_per_s) else DASH),
            "floquet": fmt_num(r.floquet_lle_per_s, 3),
            "floquet_rel": fmt_num(rel_diff(r.lle_per_s, r.floquet_lle_per_s), 2),
            "sum": fmt_num(r.lyapunov_sum_per_s, 5),
            "trace": fmt_num(r.trace_per_s, 5),
            "contact": fmt_pct(getattr(r, "contact_fraction", math.nan), 4),
            "sum_rel": fmt_num(rel_diff(r.lyapunov_sum_per_s, r.trace_per_s), 2),
            "nolds": fmt_num(r.nolds_lle_per_s, 3),
            "nolds_series": as_text(getattr(r, "nolds_series", "window")),
            "nolds_n": fmt_int(r.nolds_samples),
            "nolds_rel": fmt_num(rel_diff(r.lle_per_s, r.nolds_lle_per_s), 2),
            "agree": agree,
            "conv_final": fmt_num(conv["residual_m"].iloc[-1], 2, None, 1e6) if has_conv else DASH,
            "conv_t": fmt_num(conv["t_s"].iloc[-1], 3) if has_conv else DASH,
        })
    rows = [{"key": k, "label": lab, "group": g, "cells": [c[k] for c in per_case]}
            for k, lab, g in VERIFICATION_ROWS]
    agree_n = sum(c["agree"] == "yes" for c in per_case)
    judged = sum(c["agree"] in ("yes", "no") for c in per_case)
    xmax = fc["xcheck_dte_error"].max() if fc["xcheck_dte_error"].notna().any() else math.nan
    smax = max((rel_diff(a, b) for a, b in zip(fc["lyapunov_sum_per_s"], fc["trace_per_s"])
                if finite(a) and finite(b)), default=math.nan)
    nmax = max((rel_diff(a, b) for a, b in zip(fc["lle_per_s"], fc["nolds_lle_per_s"])
                if finite(a) and finite(b)), default=math.nan)
    return {"cases": [as_text(f) for f in fc["figure"]], "rows": rows, "notes": notes,
            "agree_n": agree_n, "judged": judged, "xcheck_max": fmt_num(xmax, 2),
            "sum_rel_max": fmt_num(smax, 2), "nolds_rel_max": fmt_num(nmax, 2),
            "trace_constant": mesh_damping == "always",
            "figure": embed_figure(data["figures"], "convergence", "transient convergence of the figure cases")}


def _sweep_items(data) -> list[dict]:
    items = []
    for name, sw in data["sweeps"].items():
        ok = ok_mask(sw)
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
            "regimes": intervals(up if len(up) else sw, "value", _case_label, unit_col=name),
            "motion_runs": intervals(up if len(up) else sw, "value", _motion_label, unit_col=name),
            "figure": embed_figure(data["figures"], f"bifurcation_{name}", f"bifurcation diagram over {name}"),
        })
    return items


def _map_context(data, axis) -> dict | None:
    cases = data["cases"]
    speed = data["speed"]
    if cases is None and speed is None:
        return None
    if cases is None:  # speed grid only
        cases = pd.DataFrame(columns=["status", "regime", "motion", "lle_per_s"])
    ok = ok_mask(cases)
    okc = cases[ok]
    lle = okc["lle_per_s"].dropna()
    pos = okc[okc["lle_per_s"] > 0]
    speed = data["speed"]
    speed_rows = []
    if speed is not None:
        for b, g in sorted(speed.groupby("backlash_m"), key=lambda t: t[0]):
            speed_rows.append({"b": fmt_axis("backlash_m", b), "regimes": intervals(g, "speed_rpm", _case_label),
                               "motions": intervals(g, "speed_rpm", _motion_label)})
    motions = okc["motion"].fillna("—")
    motion_counts = _counts(motions, sorted(motions.unique(), key=_motion_order))
    for mc in motion_counts:
        mc["label"] = mc["key"]
    return {
        "has_grid": data["cases"] is not None,
        "regime_counts": _counts(okc["regime"], list(REGIMES)),
        "motion_counts": motion_counts,
        "n_ok": int(ok.sum()), "n_cases": len(cases), "n_not_ok": int((~ok).sum()),
        "lle_min": fmt_num(lle.min(), 3, "1/s") if len(lle) else DASH,
        "lle_max": fmt_num(lle.max(), 3, "1/s") if len(lle) else DASH,
        "n_positive": len(pos),
        "speed_rows": speed_rows,
        "speed_range": fmt_range("speed_rpm", speed["speed_rpm"].unique()) if speed is not None else DASH,
        "speed_n": speed["speed_rpm"].nunique() if speed is not None else 0,
        "figures": {k: embed_figure(data["figures"], k, alt) for k, alt in (
            ("regime_map", "contact regime over backlash and damping"),
            ("lle_map", "largest Lyapunov exponent over backlash and damping"),
            ("motion_map", "motion type over backlash and damping"),
            ("speed_regimes", "regimes over input speed for the figure backlash values"),
            ("amplitude_vs_backlash", "DTE amplitude against backlash"))},
    }


TREND_WORDS = {"increases": "increases with backlash", "decreases": "decreases with backlash",
               "none": "shows no monotone trend with backlash"}


def _trend_sentence(cases, axis, config) -> str | None:
    """The backlash trend of the DTE amplitude at the configured damping, judged by the rule of
    the claims test (:func:`gearstudy.analysis.claims.trend_of` on Spearman ρ), with its tally."""
    rho = backlash_trend(cases, axis)
    if rho.empty:
        return None
    ref_key = "cm" if axis == "cm" else "damping_scale"
    ref = float(_param_value(config, "cm")[0]) if axis == "cm" else 1.0
    levels = np.array(sorted(rho.index))
    level = levels[np.argmin(np.abs(levels - ref))]
    okc = cases[ok_mask(cases)]
    line = okc[okc[axis] == level].sort_values("backlash_m")
    a = line["dte_amp_m"].to_numpy()
    directions = rho.map(trend_of)
    n = {d: int((directions == d).sum()) for d in TREND_WORDS}
    tally = f"rises at {n['increases']}, falls at {n['decreases']}, no trend at {n['none']}"
    return (f"At {AXIS_TEXT[ref_key]} = {fmt_axis(axis, level)} the DTE amplitude {TREND_WORDS[trend_of(rho[level])]} "
            f"(Spearman ρ{NBSP}={NBSP}{fmt_num(rho[level], 2)}; trend threshold ±{fmt_num(TREND, 2, exact=True)}): "
            f"{fmt_num(a[0], 3, 'µm', 1e6)} at b = {fmt_axis('backlash_m', line['backlash_m'].iloc[0])}, "
            f"{fmt_num(a[-1], 3, 'µm', 1e6)} at b = {fmt_axis('backlash_m', line['backlash_m'].iloc[-1])} "
            f"(peak {fmt_num(a.max(), 3, 'µm', 1e6)}). Over all {len(rho)} damping levels: {tally}.")


def _claims(data) -> tuple[list[dict], dict]:
    rows = []
    tally = {"yes": 0, "partly": 0, "no": 0, "other": 0}
    for c in data["claims"]:
        holds = str(c.get("holds", "")).strip().lower()
        tally[holds if holds in tally else "other"] += 1
        rows.append({"claim": as_text(c.get("claim")), "paper_says": as_text(c.get("paper_says")),
                     "finding": as_text(c.get("finding")), "holds": HOLDS_CLASS.get(holds, "unknown"),
                     "holds_label": HOLDS_LABELS.get(holds, as_text(c.get("holds"))),
                     "conditions": as_text(c.get("conditions"))})
    return rows, tally


def _summary(data, axis, fig_items, maps, sweeps, claims_tally, claim_rows, claims_title="",
             km_var=None, literature=None) -> dict:
    cases, cfg, prov = data["cases"], data["config"], data["provenance"]
    run = []
    if cases is not None:
        nb, nd = cases["backlash_m"].nunique(), cases[axis].nunique()
        run.append(("backlash × damping grid",
                    f"{nb} × {nd} = {len(cases)} cases: b = {fmt_range('backlash_m', cases['backlash_m'].unique())}, "
                    f"{AXIS_TEXT[axis]} = {fmt_range(axis, cases[axis].unique())}, at n1 = "
                    f"{fmt_range('speed_rpm', cases['speed_rpm'].unique())}"))
    sp = data["speed"]
    if sp is not None:
        run.append(("speed grid", f"{sp['speed_rpm'].nunique()} speeds ({fmt_range('speed_rpm', sp['speed_rpm'].unique())}) "
                    f"× {sp['backlash_m'].nunique()} backlash values = {len(sp)} cases"))
    for s in sweeps:
        run.append((f"bifurcation sweep over {AXIS_TEXT.get(s['name'], s['name'])}",
                    f"{s['n_points']} points ({s['range']}), {s['directions']}"))
    run.append(("figure cases", f"{len(fig_items)} ({', '.join(i['label'] + ': b = ' + i['b'] for i in fig_items)})"))
    if km_var:
        run.append(("mesh-stiffness wave at the figure cases", f"km_var = {km_var['values']} (and 0)"))
    if literature:
        sw = literature["sweep"]
        run.append(("literature pair over Ω", f"{sw['n_points']} values of Ω ({sw['range']}), {sw['directions']}"))
    run.append(("wall time, first to last pipeline job", fmt_duration(prov.get("wall_time_s"))))
    run.append(("run date (UTC)", as_text(prov.get("run_date_utc"))))

    findings = []
    for i in fig_items:
        if i["regime"] == DASH:
            findings.append(f"{i['label']} (b = {i['b']}): no result (status {i['status']}).")
            continue
        imp = f"{i['impacts_drive']} drive-side and {i['impacts_back']} back-side impacts per mesh period"
        findings.append(f"{i['label']} (b = {i['b']}): {i['regime']}, {imp}, {i['motion']} motion, "
                        f"largest Lyapunov exponent {i['lle']} ± {i['lle_err']}{NBSP}1/s.")
    rc = maps["regime_counts"] if maps else None
    if rc:
        parts = ", ".join(f"{c['label']} {c['share']}" for c in rc)
        extra = f"; {maps['n_not_ok']} cases not ok (not converged or failed)" if maps["n_not_ok"] else ""
        findings.append(f"Over the {maps['n_cases']}-case grid: {parts} of the {maps['n_ok']} ok cases{extra}.")
    t = _trend_sentence(cases, axis, cfg) if cases is not None else None
    if t:
        findings.append(t)
    okc = cases[ok_mask(cases)] if cases is not None else pd.DataFrame(columns=["motion"])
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
    if km_var:
        findings.append(f"The mesh-stiffness wave (km_var = {km_var['values']}) changes the DTE range at the figure "
                        f"cases by at most {km_var['max_change']}; regime or motion change at {km_var['n_changed']} "
                        f"of {km_var['n_figures']} figure cases.")
    if literature:
        sw = literature["sweep"]
        findings.append(f"Free-shaft pair of the literature over Ω = {sw['range']}: chaotic at {sw['n_chaotic']} of "
                        f"{sw['n_up']} values of the upward sweep (Ω = {sw['chaotic_range']}), largest λ₁/ω_n "
                        f"{sw['lle_tau_max']}.")
    n_claims = sum(claims_tally.values())
    if n_claims:
        s = (f"{claims_title}: of {n_claims} claims checked against the tables, {claims_tally['yes']} hold, "
             f"{claims_tally['partly']} hold partly, {claims_tally['no']} do not hold"
             + (f" and {claims_tally['other']} cannot be decided from the tables" if claims_tally["other"] else ""))
        no = [c["claim"] for c in claim_rows if c["holds"] == "no"]
        findings.append(s + (f" ({'; '.join(no)})." if no else "."))
    return {"run": run, "findings": findings}


def provenance_context(prov: dict, cfg: dict) -> dict:
    """The provenance section: one row per provenance key, the package versions.

    Parameters
    ----------
    prov : dict
        The content of provenance.json (:mod:`gearstudy.stages.provenance`).
    cfg : dict
        The resolved config.

    Returns
    -------
    dict
        ``rows`` ((label, text) pairs; unknown keys too, as JSON), ``packages`` ((name, version)
        pairs), ``dirty`` (bool) and ``commit_short`` (12 characters).
    """
    known = ("git_commit", "git_dirty", "packages", "versions", "config_sha256", "platform", "python",
             "run_date_utc", "wall_time_s", "numba_threads", "cpu_count", "jobs", "job_time_s")
    dirty = prov.get("git_dirty")
    commit = as_text(prov.get("git_commit"))
    rows = [
        ("git commit", commit),
        ("working tree", DASH if dirty is None else ("dirty (uncommitted changes)" if dirty else "clean")),
        ("config SHA-256", as_text(prov.get("config_sha256"))),
        ("run date (UTC)", as_text(prov.get("run_date_utc"))),
        ("wall time, first to last pipeline job", fmt_duration(prov.get("wall_time_s"))
         + (f" ({fmt_num(prov.get('wall_time_s'), 4, 's')})" if finite(prov.get("wall_time_s")) else "")),
        ("platform", as_text(prov.get("platform"))),
        ("Python", as_text(prov.get("python"))),
        ("numba threads", as_text(prov.get("numba_threads"))),
        ("CPU count", as_text(prov.get("cpu_count"))),
        ("pipeline jobs", as_text(prov.get("jobs"))),
        ("summed job time", fmt_duration(prov.get("job_time_s"))),
    ]
    for k in sorted(set(prov) - set(known)):
        v = prov[k]
        rows.append((k.replace("_", " "), json.dumps(v, sort_keys=True, ensure_ascii=False)
                     if isinstance(v, (dict, list)) else as_text(v)))
    pk = prov.get("packages") or prov.get("versions") or {}
    packages = sorted((str(k), as_text(v)) for k, v in pk.items()) if isinstance(pk, dict) else []
    return {"rows": rows, "packages": packages, "dirty": bool(dirty), "commit_short": commit[:12]}


def table_of_contents(entries) -> list[dict]:
    """Number the sections that this study has (a switched-off section has no number).

    Parameters
    ----------
    entries : iterable of tuple
        ``(id, title, children)`` per section, children ``(id, title)`` pairs.

    Returns
    -------
    list of dict
        ``{"id", "num", "title", "children"}`` per section, numbered 1, 2, … and 1.1, 1.2, ….
    """
    toc = []
    for k, (sid, title, children) in enumerate(entries, start=1):
        toc.append({"id": sid, "num": str(k), "title": title,
                    "children": [{"id": cid, "num": f"{k}.{j + 1}", "title": ct} for j, (cid, ct) in enumerate(children)]})
    return toc


def build_context(data: dict) -> dict:
    """Everything the template shows, as formatted strings (and Markup for trusted snippets).

    Missing or undefined values (NaN, status not ok) become "—" with a note, never "nan"; the
    backlash-trend sentence uses the claims' rule (:func:`gearstudy.analysis.claims.backlash_trend`).

    Parameters
    ----------
    data : dict
        From :func:`gearstudy.report.load.load_results`.

    Returns
    -------
    dict
        The template's context: ``title``, ``paper``, ``toc`` and ``sec``, ``summary``, ``params``,
        ``sanity``, ``assume``, ``fig_items``, ``claims``, ``maps``, ``sweeps``, ``influence``,
        ``km_var``, ``literature``, ``orbits``, ``envelope``, ``verification``, ``provenance``,
        ``run_date`` and more; sections a study switched off are None or empty.

    Raises
    ------
    FileNotFoundError
        No sanity panel (results/sanity.json) in ``data``.
    """
    cfg, cases = data["config"], data["cases"]
    axis = _damping_axis(cases, cfg)
    study = paper_study(cfg)
    is_paper = study["is_paper"]
    fig_items = _figure_case_items(data, is_paper, cfg)
    maps = _map_context(data, axis)
    sweeps = _sweep_items(data)
    claim_rows, tally = _claims(data)
    mode = claims_mode(cfg)
    claims_title = ("Claims of the paper vs results" if is_paper else "The paper's claims, tested on this configuration")
    km_var = km_var_context(data)
    literature = literature_context(data, cfg)
    orbits = orbits_context(data, cfg)
    summary = _summary(data, axis, fig_items, maps, sweeps, tally, claim_rows, claims_title, km_var, literature)
    influence = _pivot_tables(cases, axis)
    speed_val, speed_src = _param_value(cfg, "speed_rpm")
    md, _ = _param_value(cfg, "mesh_damping")
    md = md if md is not None else cfg.get("mesh_damping", "always")
    title = as_text(cfg.get("title")) if cfg.get("title") else "gearstudy report"
    fig_labels = [i["label"] for i in fig_items]
    cases_title = (f"Reproduction of the paper's {PAPER['figures']}" if is_paper
                   else f"Figure cases of this configuration: {title}")
    entries = [("summary", "Summary", []),
               ("model", "Model and parameters", [("sanity", "Sanity panel of this gear pair")]),
               ("reproduction" if is_paper else "figure-cases", cases_title,
                [(i["slug"], i["heading"]) for i in fig_items]
                + ([("km-var", "Mesh-stiffness wave at the figure cases")] if km_var else []))]
    if claim_rows:
        entries.append(("claims", claims_title, []))
    if maps:
        entries.append(("maps", "Regime, Lyapunov-exponent and motion maps",
                        [("map-regime", "Contact regime"), ("map-lle", "Largest Lyapunov exponent"),
                         ("map-motion", "Motion type")] + ([("map-speed", "Regimes over input speed")]
                                                           if data["speed"] is not None else [])))
    elif data["speed"] is not None:
        entries.append(("maps", "Regimes over input speed", [("map-speed", "Regimes over input speed")]))
    if sweeps:
        entries.append(("bifurcation", "Bifurcation diagrams",
                        [(s["id"], f"Sweep over {AXIS_TEXT.get(s['name'], s['name'])}") for s in sweeps]))
    if orbits:
        entries.append(("orbits", "Periodic orbits and bifurcations",
                        ([("orbits-continuation", "Continuation around the contact resonances")] if orbits["paper"] else [])
                        + ([("orbits-atlas", "Regime atlas over speed and backlash")] if orbits["atlas"] else [])
                        + ([("orbits-literature", "The softening jump of the free-shaft pair and its basins")]
                           if orbits["literature"] else [])))
    if influence:
        entries.append(("influence", "Influence of backlash and damping", []))
    if literature:
        entries.append(("beyond", "Beyond the paper",
                        [("beyond-omega", "The free-shaft gear pair over the frequency ratio")]
                        + ([("beyond-portrait", "A chaotic orbit: phase portrait and Poincaré section")]
                           if literature["portrait"] else [])
                        + ([("beyond-km-var", "Time-varying mesh stiffness on the paper's pair")]
                           if literature["km_var"] else [])))
    envelope = envelope_context(data)
    if envelope:
        entries.append(("envelope", "Operating envelope and tolerances", envelope["toc"]))
    entries += [("verification", "Numerical verification", []), ("provenance", "Provenance", [])]
    toc = table_of_contents(entries)
    sec = {e["id"]: e for e in toc}
    for e in toc:
        for c in e["children"]:
            sec[c["id"]] = c
    speed_source = speed_src or ("assumption" if _same(speed_val, SPEC["speed_rpm"][0]) else "override")
    return {
        "title": title,
        "paper": {"title": PAPER["title"], "figures": PAPER["figures"], "is_paper": is_paper,
                  "differences": study["differences"], "claims_mode": mode},
        "fig_labels": _join_figs(fig_labels) if is_paper else ", ".join(fig_labels),
        "toc": toc, "sec": sec,
        "summary": summary,
        "params": _param_rows(cfg, cases, data["figure_cases"], axis, _paper_backlash(data["figure_cases"])),
        "sanity": sanity_context(data.get("sanity")),
        "assume": {
            "speed": fmt_num(speed_val, 4, "rpm"), "speed_source": speed_source,
            "speed_is_assumption": speed_source == "assumption",
            "mesh_hz": fmt_num(_mesh_hz(cfg), 4, "Hz"),
            "mesh_damping": as_text(md), "mesh_damping_is_eq6": md == "always",
        },
        "axis": axis, "axis_label": AXES[axis][0], "axis_text": AXIS_TEXT[axis],
        "fig_items": fig_items,
        "claims": claim_rows, "claims_tally": tally, "claims_title": claims_title,
        "maps": maps, "has_speed": data["speed"] is not None,
        "sweeps": sweeps,
        "influence": influence,
        "km_var": km_var,
        "literature": literature,
        "orbits": orbits,
        "envelope": envelope,
        "verification": _verification(data, md),
        "provenance": provenance_context(data["provenance"], cfg),
        "run_date": as_text(data["provenance"].get("run_date_utc")),
        "run_date_meta": _iso_meta(data["provenance"].get("run_date_utc")),
    }


def _paper_backlash(figure_cases) -> bool:
    b = sorted(float(v) for v in figure_cases["backlash_m"])
    return len(b) == len(PAPER["backlash_m"]) and all(math.isclose(x, y, rel_tol=1e-9)
                                                      for x, y in zip(b, sorted(PAPER["backlash_m"])))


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
                 as_text(value).strip())
    if not m:
        return ""
    date, time, zone = m.groups()
    if not time:
        return date
    zone = "Z" if zone in (None, "UTC", "Z") else (zone if ":" in zone else zone[:3] + ":" + zone[3:])
    return f"{date}T{time}{zone}"
