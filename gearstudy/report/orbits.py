"""Report context of the periodic-orbit section (issue 13): continuation of the study's pair in
speed around its contact resonances, the regime atlas over speed × backlash, and the literature
pair's softening jump with the basins of its coexisting orbits.

Every number comes from the tables (``continuation/branches.parquet``, ``bifurcations.parquet``,
``atlas.parquet``, ``literature/branches.parquet``, ``bifurcations.parquet``, ``basins.parquet``)
and the resolved config; nothing here runs the solver.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from gearstudy.analysis.claims import coexistence, three_states
from gearstudy.report.format import DASH, REGIME_LABELS, fmt_num, fmt_pct
from gearstudy.report.load import embed_figure

TYPES = (("fold", "fold", "folds"), ("period-doubling", "period doubling", "period doublings"),
         ("neimark-sacker", "Neimark–Sacker point", "Neimark–Sacker points"), ("grazing", "grazing", "grazings"))


def _values(values, sig=4, unit="rpm") -> str:
    v = sorted(float(x) for x in values)
    return ", ".join(fmt_num(x, sig) for x in v) + (f" {unit}" if v and unit else "") if v else "none"


def _count_text(bifs: pd.DataFrame, unit="rpm", sig=4) -> str:
    parts = []
    for key, one, many in TYPES:
        sel = bifs[bifs["type"] == key]
        n = len(sel)
        parts.append(f"{n} {one if n == 1 else many}" + (f" (at {_values(sel['value'], sig, unit)})" if n else ""))
    return "; ".join(parts)


def _ranges(co: pd.DataFrame, unit="rpm", sig=4) -> str:
    if not len(co):
        return "none"
    return ", ".join(f"{fmt_num(g['value'].min(), sig)}–{fmt_num(g['value'].max(), sig)}{' ' + unit if unit else ''}"
                     for _, g in co.groupby(["run", "window"]))


def _speed_runs(speeds: np.ndarray, mask: np.ndarray) -> str:
    """Runs of consecutive grid speeds where mask holds, as "a–b rpm" (grid values)."""
    out, start = [], None
    for i, m in enumerate(list(mask) + [False]):
        if m and start is None:
            start = i
        elif not m and start is not None:
            lo, hi = speeds[start], speeds[i - 1]
            out.append(f"{fmt_num(lo, 4, exact=True)} rpm" if start == i - 1
                       else f"{fmt_num(lo, 4, exact=True)}–{fmt_num(hi, 4, exact=True)} rpm")
            start = None
    return ", ".join(out) if out else "none"


def _validation(branches: pd.DataFrame, speed: pd.DataFrame | None) -> dict | None:
    """Largest difference (µm) between the brute-force speed-grid extremes and the stable branch
    (linear interpolation between branch points) at the same backlash and speed."""
    if speed is None or not len(speed):
        return None
    diffs = []
    for (b, w), grp in branches.groupby(["backlash_m", "window"]):
        s = speed[np.isclose(speed["backlash_m"], b, rtol=1e-9, atol=0) & (speed["status"] == "ok")
                  & speed["speed_rpm"].between(grp["value"].min(), grp["value"].max())]
        for row in s.itertuples():
            best = None
            for _, br in grp.groupby("branch"):
                br = br.sort_values("point")
                v, st = br["value"].to_numpy(float), br["stable"].to_numpy(bool)
                for i in range(len(v) - 1):
                    if st[i] and st[i + 1] and min(v[i], v[i + 1]) <= row.speed_rpm <= max(v[i], v[i + 1]):
                        t = 0.0 if v[i + 1] == v[i] else (row.speed_rpm - v[i]) / (v[i + 1] - v[i])
                        hi = br["dte_max_m"].to_numpy(float)
                        lo = br["dte_min_m"].to_numpy(float)
                        d = max(abs(hi[i] + t * (hi[i + 1] - hi[i]) - row.dte_max_m),
                                abs(lo[i] + t * (lo[i + 1] - lo[i]) - row.dte_min_m))
                        best = d if best is None else min(best, d)
            if best is not None:
                diffs.append(best)
    if not diffs:
        return None
    return {"n": len(diffs), "max": fmt_num(max(diffs), 2, "µm", 1e6)}


def _paper_orbits(data, config) -> dict | None:
    orb = data.get("orbits")
    if not orb:
        return None
    # the contact resonances and the windows around them, as the pipeline computed them (results/sanity.json)
    sanity = data.get("sanity")
    if not sanity:
        raise FileNotFoundError("report input 'sanity' (results/sanity.json, stage `sanity`) is missing")
    br, bf = orb["branches"], orb["bifurcations"]
    windows = [tuple(w) for w in sanity["continuation_windows_rpm"]]
    res = list(sanity["resonance_speeds_rpm"])
    runs = []
    for run, grp in br.groupby("run", sort=False):
        b = float(grp["backlash_m"].iloc[0])
        ev = bf[bf["run"] == run]
        runs.append({"b": fmt_num(b, 3, "µm", 1e6), "branches": str(grp["branch"].nunique()),
                     "points": str(len(grp)), "unstable": str(int((~grp["stable"].astype(bool)).sum())),
                     "events": _count_text(ev)})
    co = coexistence(br)
    folds = int((bf["type"] == "fold").sum())
    figures = []
    for w, (lo, hi) in enumerate(windows):
        figures.append({"figure": embed_figure(data["figures"], f"frequency_response_{w + 1}",
                                               f"frequency response around contact resonance {w + 1}"),
                        "resonance": fmt_num(res[w], 4, "rpm"), "range": f"{fmt_num(lo, 4)}–{fmt_num(hi, 4, 'rpm')}"})
    band = config["continuation"]["speed_rpm"]["band"]
    return {"runs": runs, "figures": figures, "band": fmt_pct(band), "n_runs": len(runs),
            "resonances": _values(res), "folds": folds, "counts": _count_text(bf),
            "n_unstable": int((~br["stable"].astype(bool)).sum()), "n_points": len(br),
            "coexistence": _ranges(co), "unique": folds == 0 and not len(co),
            "validation": _validation(br, data.get("speed"))}


def _atlas(data, config) -> dict | None:
    at = data.get("atlas")
    if at is None or not len(at):
        return None
    figs = {f.get("label", f["name"]): float(f["backlash_m"]) for f in config["figures"]}
    tri = three_states(at, figs)
    speeds = tri["speed_rpm"].to_numpy(float)
    on_axis = [c for c in tri.columns if c not in ("speed_rpm", "distinct", "as_paper")]
    ok = at["status"] == "ok"
    counts = at[ok]["regime"].value_counts()
    n0 = float(config["speed_rpm"])
    j = int(np.argmin(np.abs(speeds - n0))) if len(speeds) else None
    at_speed = ([f"{c}: {REGIME_LABELS.get(tri[c].iloc[j], tri[c].iloc[j])}" for c in on_axis]
                if j is not None and on_axis else [])
    return {"figure": embed_figure(data["figures"], "regime_atlas", "regime atlas over speed and backlash"),
            "n": len(at), "n_speed": at["speed_rpm"].nunique(), "n_b": at["backlash_m"].nunique(),
            "n_not_ok": int((~ok).sum()),
            "speed": f"{fmt_num(at['speed_rpm'].min(), 4, exact=True)}–{fmt_num(at['speed_rpm'].max(), 4, 'rpm', exact=True)}",
            "backlash": f"{fmt_num(at['backlash_m'].min(), 3, scale=1e6)}–{fmt_num(at['backlash_m'].max(), 3, 'µm', 1e6)}",
            "regimes": "; ".join(f"{REGIME_LABELS.get(r, r)} {fmt_pct(n / max(int(ok.sum()), 1))}"
                                 for r, n in counts.items()),
            "figure_rows": ", ".join(on_axis) if on_axis else DASH,
            "missing_rows": ", ".join(k for k in figs if k not in on_axis),
            "distinct": _speed_runs(speeds, tri["distinct"].to_numpy(bool)) if on_axis else DASH,
            "as_paper": _speed_runs(speeds, tri["as_paper"].to_numpy(bool)) if on_axis else DASH,
            "n_distinct": int(tri["distinct"].sum()) if on_axis else 0,
            "n_as_paper": int(tri["as_paper"].sum()) if on_axis else 0,
            "at_speed": "; ".join(at_speed), "at_speed_rpm": fmt_num(speeds[j], 4, "rpm") if j is not None else DASH}


def _literature(data, config) -> dict | None:
    orb = data.get("lit_orbits")
    if not orb:
        return None
    br, bf = orb["branches"], orb["bifurcations"]
    lc = (config.get("literature") or {}).get("continuation") or {}
    nd = lc.get("nondim") or config["literature"]["nondim"]
    co = coexistence(br)
    folds = bf[bf["type"] == "fold"]
    out = {"figure": embed_figure(data["figures"], "literature_continuation",
                                  "periodic orbits of the free-shaft gear pair over the frequency ratio"),
           "nondim": f"ζ = {fmt_num(nd['zeta'], 3, exact=True)}, F = {fmt_num(nd['load_F'], 3, exact=True)}, "
                     f"ε = {fmt_num(nd['er_over_b'], 3, exact=True)}",
           "range": f"{fmt_num(br['value'].min(), 3)}–{fmt_num(br['value'].max(), 3)}",
           "counts": _count_text(bf, unit="", sig=4), "n_branches": br["branch"].nunique(),
           "n_unstable": int((~br["stable"].astype(bool)).sum()), "n_points": len(br),
           "folds": _values(folds["value"], 4, ""), "n_folds": len(folds),
           "coexistence": _ranges(co, unit="", sig=3), "basins": None}
    bas = data.get("lit_basins")
    if bas is not None and len(bas):
        frac = bas["label"].value_counts(normalize=True).sort_index()
        parts = []
        for k, f in frac.items():
            if k < 0:
                parts.append(f"none reached {fmt_pct(f)}")
            else:
                r = bas[bas["label"] == k].iloc[0]
                parts.append(f"{REGIME_LABELS.get(r['attractor_regime'], r['attractor_regime'])} "
                             f"(period {int(r['attractor_period'])}) {fmt_pct(f)}")
        side = int(round(np.sqrt(len(bas))))
        out["basins"] = {"figure": embed_figure(data["figures"], "literature_basins", "basins of attraction"),
                         "Omega": fmt_num(bas["Omega"].iloc[0], 3), "n": len(bas), "side": side,
                         "fractions": "; ".join(parts), "n_attractors": int((frac.index >= 0).sum()),
                         "x": f"{fmt_num(bas['x'].min(), 3)}–{fmt_num(bas['x'].max(), 3)}",
                         "v": f"{fmt_num(bas['x_rate'].min(), 3)}–{fmt_num(bas['x_rate'].max(), 3)}"}
    return out


def orbits_context(data, config) -> dict | None:
    """The section "Periodic orbits and bifurcations", or None when no part of it ran.

    Parameters
    ----------
    data : dict
        From :func:`gearstudy.report.load.load_results` (``orbits``, ``atlas``, ``lit_orbits``,
        ``lit_basins``, ``figures``).
    config : dict
        The resolved config.

    Returns
    -------
    dict or None
        ``paper`` (the continuation of the study's pair), ``atlas`` and ``literature`` (the
        softening jump and its basins), each None if it did not run.
    """
    ctx = {"paper": _paper_orbits(data, config), "atlas": _atlas(data, config), "literature": _literature(data, config)}
    return ctx if any(ctx.values()) else None
