"""Report sections beyond eq. (6) of the paper: the mesh-stiffness wave at the figure cases and the
literature study (the free-shaft gear pair over the frequency ratio Ω, km_var on the paper's pair).

Every number comes from the tables of the run (``km_var_cases.parquet``, ``literature/*.parquet``)
or from the config (the dimensionless parameters and their physical mapping through
:mod:`gearstudy.gearbox.nondim`).
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from gearstudy.config.study import literature_pair
from gearstudy.gearbox.nondim import dimensionless
from gearstudy.report.format import (
    DASH,
    as_text,
    fmt_axis,
    fmt_num,
    fmt_pm,
    fmt_range,
    intervals,
    ok_mask,
    regime_label,
)
from gearstudy.report.load import embed_figure


def _intervals(df, x, label_fn, unit_col, max_runs=14) -> str:
    return intervals(df, x, label_fn, unit_col=unit_col, max_runs=max_runs)


def _regime_or_status(r) -> str:
    return regime_label(r.regime) if r.status == "ok" else f"status {as_text(r.status)}"


def _motion_or_status(r) -> str:
    return as_text(r.motion) if r.status == "ok" else f"status {as_text(r.status)}"


def km_var_context(data) -> dict | None:
    """The mesh-stiffness wave at each figure case: one row per (figure case, km_var).

    Parameters
    ----------
    data : dict
        From :func:`gearstudy.report.load.load_results` (its ``km_var`` table).

    Returns
    -------
    dict or None
        The section's rows and sentences; None without a km_var table.
    """
    df = data.get("km_var")
    if df is None or df.empty:
        return None
    rows = []
    for r in df.itertuples(index=False):
        ok = r.status == "ok"
        lle, err = fmt_pm(r.lle_per_s, r.lle_error_per_s) if ok else (DASH, DASH)
        rows.append({
            "figure": as_text(r.figure), "b": fmt_axis("backlash_m", r.backlash_m),
            "km_var": fmt_num(r.km_var, 3, exact=True),
            "dte": (f"{fmt_num(r.dte_min_m, 3, None, 1e6)} … {fmt_num(r.dte_max_m, 3, 'µm', 1e6)}" if ok else DASH),
            "range": fmt_num(r.dte_max_m - r.dte_min_m, 3, "µm", 1e6) if ok else DASH,
            "regime": regime_label(r.regime) if ok else DASH, "motion": as_text(r.motion) if ok else DASH,
            "lle": f"{lle} ± {err}" if ok else DASH, "baseline": float(r.km_var) == 0.0,
        })
    # how much the wave changes the DTE range, largest over the figure cases
    changes = []
    for _, g in df[ok_mask(df)].groupby("figure_name" if "figure_name" in df else "figure", sort=False):
        base = g[g["km_var"] == 0.0]
        if len(base):
            r0 = float(base["dte_max_m"].iloc[0] - base["dte_min_m"].iloc[0])
            for r in g[g["km_var"] != 0.0].itertuples(index=False):
                changes.append((abs((r.dte_max_m - r.dte_min_m) / r0 - 1.0) if r0 > 0 else math.nan,
                                r.km_var, as_text(r.figure)))
    regime_changes = 0
    for _, g in df[ok_mask(df)].groupby("figure", sort=False):
        regime_changes += int(g["regime"].nunique() > 1 or g["motion"].nunique() > 1)
    top = max((c for c in changes if math.isfinite(c[0])), default=None)
    values = sorted(v for v in df["km_var"].unique() if v != 0.0)
    return {
        "rows": rows, "values": ", ".join(fmt_num(v, 3, exact=True) for v in values),
        "contact_ratio": fmt_num(df["contact_ratio"].iloc[0], 3, exact=True) if "contact_ratio" in df else DASH,
        "speed": fmt_range("speed_rpm", df["speed_rpm"].unique()),
        "max_change": (f"{fmt_num(100 * top[0], 2)} % ({top[2]}, km_var = {fmt_num(top[1], 3, exact=True)})"
                       if top else DASH),
        "n_changed": regime_changes, "n_figures": df["figure"].nunique(),
        "figure": embed_figure(data["figures"], "km_var_cases", "DTE range against km_var at each figure case"),
    }


def _omega_sweep(sw: pd.DataFrame) -> dict:
    ok = ok_mask(sw)
    up = sw[sw["direction"] == "up"] if (sw["direction"] == "up").any() else sw
    down = sw[sw["direction"] == "down"]
    okc = sw[ok]
    wn = 2 * np.pi * okc["mesh_hz"] / okc["Omega"]
    lle_tau = okc["lle_per_s"] / wn
    chaotic = okc[okc["motion"] == "chaotic"]
    m = up.merge(down, on="Omega", suffixes=("_u", "_d")) if len(down) else pd.DataFrame()
    n_diff, diff_range = 0, ""
    if len(m):
        both = (m["status_u"] == "ok") & (m["status_d"] == "ok")
        diff = both & ((m["regime_u"] != m["regime_d"]) | (m["motion_u"] != m["motion_d"]))
        vals = sorted(m.loc[diff, "Omega"].unique())
        n_diff, diff_range = len(vals), fmt_range("Omega", vals) if vals else ""
    # the first period doubling met going up from the lowest Ω: period-1 then period-2 (or higher)
    route = []
    prev = None
    for r in up[ok_mask(up)].sort_values("Omega").itertuples(index=False):
        if r.motion != prev:
            route.append(f"{r.motion} from Ω = {fmt_num(r.Omega, 3, exact=True)}")
            prev = r.motion
    return {
        "range": fmt_range("Omega", sw["Omega"].unique()), "n_points": len(up),
        "directions": " and ".join(sorted(sw["direction"].unique(), key=lambda d: (d != "up", d))),
        "regimes": _intervals(up, "Omega", _regime_or_status, "Omega"),
        "motions": _intervals(up, "Omega", _motion_or_status, "Omega"),
        "n_chaotic": int((up["motion"] == "chaotic").sum()), "n_up": len(up),
        "chaotic_range": fmt_range("Omega", chaotic["Omega"].unique()) if len(chaotic) else DASH,
        "lle_tau_max": fmt_num(lle_tau.max(), 3) if len(lle_tau.dropna()) else DASH,
        "n_diff": n_diff, "diff_range": diff_range, "n_not_ok": int((~ok).sum()),
        "route": "; ".join(route[:10]) + ("; …" if len(route) > 10 else ""),
    }


def literature_context(data, config) -> dict | None:
    """The literature study's section of the report.

    The free-shaft pair over Ω (its dimensionless parameters mapped to physical ones, regimes and
    motions along Ω, the route to chaos), its phase portrait and km_var on the paper's pair.

    Parameters
    ----------
    data : dict
        From :func:`gearstudy.report.load.load_results` (``literature``, ``literature_km_var``).
    config : dict
        The resolved config (its ``literature`` section).

    Returns
    -------
    dict or None
        The section's rows and sentences; None without a ``literature`` section or its Ω sweep.
    """
    lit_cfg = config.get("literature")
    tables = data.get("literature") or {}
    if not lit_cfg or "omega" not in tables:
        return None
    nd = lit_cfg["nondim"]
    om = lit_cfg["Omega"]
    p_lo, p_hi = literature_pair(config, om["from"]), literature_pair(config, om["to"])
    d = dimensionless(p_lo)
    mapping = [
        ("mesh damping ratio ζ = c_m / (2√(k_m m_e))", fmt_num(nd["zeta"], 3, exact=True),
         f"c_m = {fmt_num(p_lo.cm, 4, 'N·s/m')}"),
        ("mean load F = F_m / (k_m b)", fmt_num(nd["load_F"], 3, exact=True),
         f"b = {fmt_num(p_lo.backlash_m, 4, 'µm', 1e6)} (F_m = {fmt_num(d['mean_mesh_force_N'], 4, 'N')})"),
        ("excitation ε = e_r / b", fmt_num(nd["er_over_b"], 3, exact=True),
         f"e_r = {fmt_num(p_lo.er, 4, 'µm', 1e6)}"),
        ("frequency ratio Ω = ω / ω_n", f"{fmt_num(om['from'], 3, exact=True)}–{fmt_num(om['to'], 3, exact=True)}",
         f"n1 = {fmt_num(p_lo.speed_rpm, 4)}–{fmt_num(p_hi.speed_rpm, 4, 'rpm')}"),
        ("effective mass m_e, 1/m_e = rb1²/I1 + rb2²/I2", DASH, fmt_num(d["effective_mass_kg"], 4, "kg")),
        ("mesh natural frequency ω_n = √(k_m/m_e)", DASH,
         f"{fmt_num(d['omega_n_rad_s'], 4, 'rad/s')} ({fmt_num(d['omega_n_rad_s'] / (2 * math.pi), 4, 'Hz')})"),
    ]
    out = {"mapping": mapping, "sweep": _omega_sweep(tables["omega"]),
           "omega_figure": embed_figure(data["figures"], "literature_omega",
                                        "bifurcation diagram of the free-shaft gear pair over the frequency ratio"),
           "portrait": None, "km_var": None}
    ts = tables.get("portrait_timeseries")
    pp = tables.get("portrait_poincare")
    if ts is not None and len(ts):
        c = ts.iloc[0]
        ok = c["case_status"] == "ok"
        lle, err = fmt_pm(c["case_lle_per_s"], c["case_lle_error_per_s"]) if ok else (DASH, DASH)
        out["portrait"] = {
            "Omega": fmt_num(c["case_Omega"], 3, exact=True), "regime": regime_label(c["case_regime"]) if ok else DASH,
            "motion": as_text(c["case_motion"]) if ok else DASH, "lle": lle, "lle_err": err,
            "lle_tau": fmt_num(c["case_lle_per_tau"], 3) if ok else DASH,
            "n_points": len(pp) if pp is not None else 0,
            "speed": fmt_num(c["case_speed_rpm"], 4, "rpm"),
            "figure": embed_figure(data["figures"], "literature_portrait",
                                   "phase portrait and Poincaré section of the free-shaft pair"),
        }
    kv = data.get("literature_km_var")
    if kv is not None and len(kv):
        rows = []
        for value, g in sorted(kv.groupby("km_var"), key=lambda t: t[0]):
            okg = g[ok_mask(g)]
            top = okg.loc[okg["dte_amp_m"].idxmax()] if len(okg) else None
            rows.append({
                "km_var": fmt_num(value, 3, exact=True), "n": len(g), "n_ok": len(okg),
                "peak": (f"{fmt_num(top['dte_amp_m'], 3, 'µm', 1e6)} at {fmt_axis('speed_rpm', top['speed_rpm'])}"
                         if top is not None else DASH),
                "regimes": ", ".join(regime_label(r) for r in sorted(okg["regime"].unique())) or DASH,
                "n_positive": int((okg["lle_per_s"] > 0).sum()),
                "lle_max": fmt_num(okg["lle_per_s"].max(), 3, "1/s") if len(okg) else DASH,
            })
        out["km_var"] = {
            "rows": rows, "b": fmt_axis("backlash_m", kv["backlash_m"].iloc[0]),
            "speed": fmt_range("speed_rpm", kv["speed_rpm"].unique()), "n_speeds": kv["speed_rpm"].nunique(),
            "figure": embed_figure(data["figures"], "literature_km_var",
                                   "DTE amplitude and largest Lyapunov exponent over speed for each km_var"),
        }
    return out
