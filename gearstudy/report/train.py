"""What the report of a gear-train study says: per mesh where the pair's report is per case.

:func:`build_train_context` turns the tables of a train study (:func:`load_train_results`; every
row is one case *and mesh*) into the strings ``templates/train.html.j2`` shows: the train (bodies,
shafts, meshes, the fundamental period), its sanity panel (from the figure-case rows, computed by
the figure-case stage), the figure cases with a table per mesh and the cross-excitation of the
meshes (from the δ spectra), which stage rattles where over the grid, the speed and the atlas,
the continued orbits and their bifurcations, and the numerical checks. Nothing here runs the
solver.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from gearstudy.analysis import sanity
from gearstudy.analysis.spectra import cross_excitation
from gearstudy.config.study import figure_train, resonance_windows, study_train, train_figures
from gearstudy.gearbox import model
from gearstudy.gearbox.reduction import stage_model
from gearstudy.gearbox.train import group_meshes, mesh_group_label
from gearstudy.report.context import provenance_context, table_of_contents
from gearstudy.report.envelope import envelope_context
from gearstudy.report.format import (
    AXES,
    DASH,
    as_text,
    finite,
    fmt_axis,
    fmt_count,
    fmt_duration,
    fmt_int,
    fmt_num,
    fmt_pct,
    fmt_pm,
    intervals,
    ok_mask,
    regime_label,
)
from gearstudy.report.load import embed_figure, load_envelope, load_orbits, read_table

TRAIN_COLUMNS = (
    "case_id", "mesh", "mesh_hz", "speed_rpm", "fundamental_hz", "status", "regime", "motion", "period",
    "impacts_drive", "impacts_back", "dte_min_m", "dte_max_m", "dte_rms_m", "dte_amp_m", "force_rms_N",
    "force_max_N", "lle_per_s", "lle_error_per_s", "transient_s", "method", "backlash_m",
)
TRAIN_FIGURE_COLUMNS = TRAIN_COLUMNS + (
    "figure", "figure_name", "xcheck_dte_error", "lyapunov_sum_per_s", "trace_per_s", "natural_frequencies_hz",
    "mode_energy_share", "mode_shaft_energy_share", "static_dte_m", "static_force_N", "static_flank",
    "sanity_warnings", "contact_fraction",
)
FLANK_TEXT = {"drive": "drive flank", "back": "back flank", "none": "none (within the backlash)"}
WIDE = 6   # meshes beyond which tables and figures show groups, not one column or row per mesh


def load_train_results(inputs, config: dict) -> dict:
    """The tables of a train study (``inputs``: :class:`~gearstudy.report.load.ReportInputs`).

    Parameters
    ----------
    inputs : ReportInputs
        The files the report reads.
    config : dict
        The resolved config.

    Returns
    -------
    dict
        ``config``, ``cases``, ``speed``, ``figure_cases``, ``atlas`` (DataFrames or None),
        ``sweeps`` ({stem: DataFrame}), ``orbits``, ``spectra`` ({slug: DataFrame}),
        ``provenance``, ``envelope`` and ``figures`` ({name: {ext: path}}).

    Raises
    ------
    FileNotFoundError
        A required input is missing.
    ValueError
        A table without the columns read (TRAIN_COLUMNS, TRAIN_FIGURE_COLUMNS, ...).
    """
    inputs.check()

    def table(path, columns, what):
        return read_table(path, columns, what) if path else None

    import json

    out = {
        "config": config,
        "cases": table(inputs.cases, TRAIN_COLUMNS + ("x", "y"), "the grid"),
        "speed": table(inputs.speed, TRAIN_COLUMNS + ("figure_name",), "the speed grid"),
        "figure_cases": table(inputs.figure_cases, TRAIN_FIGURE_COLUMNS, "the figure cases"),
        "atlas": table(inputs.atlas, TRAIN_COLUMNS + ("atlas_backlash_m",), "the atlas"),
        "sweeps": {p.stem: table(p, TRAIN_COLUMNS + ("value", "direction"), f"sweep {p.stem}")
                   for p in map(_path, inputs.sweeps)},
        "orbits": load_orbits(inputs.branches, inputs.bifurcations),
        "spectra": {p.stem[:-len("_spectrum")]: pd.read_parquet(p) for p in map(_path, inputs.arrays)
                    if p.stem.endswith("_spectrum")},
        "provenance": json.loads(_path(inputs.provenance).read_text(encoding="utf-8")),
        "envelope": load_envelope(inputs.envelope),
        "figures": {},
    }
    for p in map(_path, inputs.figures):
        out["figures"].setdefault(p.stem, {})[p.suffix.lstrip(".")] = p
    return out


def _path(p):
    from pathlib import Path

    return Path(p)


# ------------------------------------------------------------------ the train itself

def _train_tables(train) -> dict:
    speeds = train.speeds_rpm
    bodies = [{"name": b.name, "inertia": fmt_num(b.inertia, 4, "kg·m²"),
               "torque": fmt_num(train.torque[i], 4, "N·m") if train.torque[i] else "0",
               "speed": fmt_num(speeds[i], 5, "rpm") + (" (set)" if b.name == train.speed_body else "")}
              for i, b in enumerate(train.bodies)]
    shafts = [{"between": f"{s.a} – {s.b}", "k": fmt_num(s.k, 4, "N·m/rad"), "c": fmt_num(s.c, 4, "N·m·s/rad")}
              for s in train.shafts]
    meshes = []
    for m, f in zip(train.meshes, train.mesh_hz):
        periods = f / train.fundamental_hz
        meshes.append({
            "name": m.name, "pair": f"{m.driver} → {m.driven}", "teeth": f"{m.z_driver}/{m.z_driven}",
            "rb": f"{fmt_num(m.rb_driver, 4)} / {fmt_num(m.rb_driven, 4)} m",
            "km": fmt_num(m.km, 4, "N/m") + (f" ± {fmt_pct(m.km_var / 2)}" if m.km_var else "")
                  + (" × (1" + "".join(f" − {fmt_num(a, 3)} cos({n}ω t + {fmt_num(ps, 3)})" for n, a, ps in m.km_harmonics)
                     + ")" if m.km_harmonics else ""),
            "cm": fmt_num(m.cm, 4, "N·s/m"), "b": fmt_axis("backlash_m", m.backlash_m),
            "e": f"{fmt_num(m.em * 1e6, 3)} + {fmt_num(m.er * 1e6, 3)} sin(ω t + {fmt_num(m.phi, 3)})"
                 + "".join(f" + {fmt_num(a * 1e6, 3)} sin({n}ω t + {fmt_num(ph, 3)})" for n, a, ph in m.te_harmonics)
                 + " µm",
            "hz": fmt_num(f, 5, "Hz"), "periods": fmt_int(round(periods))})
    phasing = [{"stage": r["stage"], "planet": r["planet"], "angle": fmt_num(r["angle_deg"], 4, "°"),
                "sun_mesh": r["sun_mesh"], "sun_phase": fmt_num(r["sun_phase"], 4),
                "ring_mesh": r["ring_mesh"], "ring_phase": fmt_num(r["ring_phase"], 4),
                "ring_sun": fmt_num(r["ring_sun_phase"], 4), "ring_total": fmt_num(r["ring_phase_total"], 4)}
               for r in train.phasing]
    long_text = train.long_period_text() if train.long_period else ""
    return {"bodies": bodies, "shafts": shafts, "meshes": meshes, "phasing": phasing, "long_period": long_text,
            "fundamental_hz": fmt_num(train.fundamental_hz, 5, "Hz"),
            "fundamental_ms": fmt_num(1e3 / train.fundamental_hz, 4, "ms"),
            "periods_text": ", ".join(f"{periods} periods of {label}" for label, periods in group_meshes(
                (m["name"], m["periods"]) for m in meshes)),
            "mesh_list": mesh_group_label(train.mesh_names, train.mesh_names, every=False),
            "speed_body": train.speed_body, "speed": fmt_num(train.speed_rpm, 5, "rpm"),
            "mesh_damping": train.mesh_damping, "n_bodies": len(train.bodies), "n_meshes": len(train.meshes),
            "smooth": mesh_group_label([m.name for m in train.meshes if m.smooth], train.mesh_names, every=False)
            if any(m.smooth for m in train.meshes) else ""}


def _sanity(fc: pd.DataFrame, meshes) -> dict:
    """Modes, static load and warnings from the first figure case's rows (the study's train)."""
    first = fc[fc["case_id"] == fc["case_id"].iloc[0]]
    freqs = list(first["natural_frequencies_hz"].iloc[0])
    shares = {r.mesh: list(r.mode_energy_share) for r in first.itertuples(index=False)}
    shaft = list(first["mode_shaft_energy_share"].iloc[0])
    modes = []
    for i, f in enumerate(freqs):
        per = {m: shares[m][i] for m in meshes}
        dom = max(per, key=per.get)
        # many meshes: the largest shares, planets with equal shares as one entry
        top = sorted(group_meshes((m, fmt_pct(per[m])) for m in meshes), key=lambda g: -_pct_value(g[1]))
        largest = "; ".join(f"{label} {pct}{' each' if '(' in label or ',' in label else ''}"
                            for label, pct in top[:3] if _pct_value(pct) >= 1.0) or DASH
        modes.append({"hz": fmt_num(f, 4, "Hz"), "shares": [fmt_pct(per[m]) for m in meshes], "largest": largest,
                      "shaft": fmt_pct(shaft[i]), "dominant": dom})
    loads = [{"mesh": r.mesh, "dte": fmt_num(r.static_dte_m * 1e6, 3, "µm"), "b": fmt_axis("backlash_m", r.backlash_m),
              "force": fmt_num(r.static_force_N, 4, "N"), "flank": FLANK_TEXT.get(r.static_flank, as_text(r.static_flank)),
              "warn": r.static_flank != "drive"} for r in first.itertuples(index=False)]
    warnings = [str(w) for w in first["sanity_warnings"].iloc[0]]
    return {"modes": modes, "loads": loads, "warnings": warnings, "label": as_text(first["figure"].iloc[0]),
            "wide": len(meshes) > WIDE}


def _pct_value(text: str) -> float:
    try:
        return float(str(text).replace("%", "").replace("<", "").strip())
    except ValueError:
        return -1.0


# ------------------------------------------------------------------ figure cases

def _mesh_row(r) -> dict:
    ok = r.status == "ok"
    return {"mesh": r.mesh, "hz": fmt_num(r.mesh_hz, 4, "Hz"), "b": fmt_axis("backlash_m", r.backlash_m),
            "regime": regime_label(r.regime) if ok else f"status {as_text(r.status)}", "regime_key": r.regime,
            "impacts": f"{fmt_num(r.impacts_drive, 3)} / {fmt_num(r.impacts_back, 3)}" if ok else DASH,
            "dte": f"{fmt_num(r.dte_min_m * 1e6, 3)} … {fmt_num(r.dte_max_m * 1e6, 3)} µm",
            "rms": fmt_num(r.dte_rms_m * 1e6, 3, "µm"), "force": f"{fmt_num(r.force_rms_N, 3)} / {fmt_num(r.force_max_N, 3)} N"}


def _cross_rows(spectrum, rows) -> list[dict]:
    if spectrum is None:
        return []
    meshes = pd.DataFrame({"mesh": rows["mesh"], "mesh_hz": rows["mesh_hz"]})
    cx = cross_excitation(spectrum, meshes)
    return [{"mesh": c.mesh, "at": c.at_mesh, "hz": fmt_num(c.at_hz, 4, "Hz"), "amp": fmt_num(c.amp_m * 1e6, 3, "µm"),
             "own": fmt_num(c.own_amp_m * 1e6, 3, "µm"), "ratio": fmt_pct(c.ratio), "value": float(c.ratio)}
            for c in cx.itertuples(index=False)]


def _figure_items(data, config) -> list[dict]:
    fc = data["figure_cases"]
    items = []
    for name, fig in train_figures(config).items():
        rows = fc[fc["case_id"] == name]
        if rows.empty:
            continue
        r0 = rows.iloc[0]
        ok = r0["status"] == "ok"
        lle, lle_err = fmt_pm(r0["lle_per_s"], r0["lle_error_per_s"]) if ok else (DASH, DASH)
        sets = ", ".join(f"{k} = {fmt_num(v, 4)}" for k, v in fig["set"].items()) or "The train as in its file"
        cross = _cross_rows(data["spectra"].get(name), rows)
        strongest = max(cross, key=lambda c: c["value"] if finite(c["value"]) else -1) if cross else None
        cross_all = len(cross) <= 2 * WIDE
        if not cross_all:  # the strongest cross term of each mesh
            best = {}
            for c in cross:
                if c["mesh"] not in best or (finite(c["value"]) and c["value"] > best[c["mesh"]]["value"]):
                    best[c["mesh"]] = c
            cross = list(best.values())
        t = figure_train(config, name)
        items.append({
            "slug": f"case-{name}", "name": name, "label": fig["label"], "set": sets,
            "motion": as_text(r0["motion"]) if ok else f"status {as_text(r0['status'])}",
            "period": fmt_int(r0["period"]) if ok and r0["period"] else DASH, "lle": lle, "lle_err": lle_err,
            "method": as_text(r0["method"]), "transient": fmt_num(r0["transient_s"], 3, "s"),
            "meshes": [_mesh_row(r) for r in rows.itertuples(index=False)], "cross": cross, "cross_all": cross_all,
            "fig_meshes": list(t.figure_meshes(WIDE)), "fig_all": len(t.figure_meshes(WIDE)) == len(t.meshes),
            "cross_sentence": _cross_sentence(strongest),
            "figure": embed_figure(data["figures"], name, f"Figure case {fig['label']}: δ of every mesh"),
        })
    return items


def _cross_sentence(c) -> str:
    if c is None or not finite(c["value"]):
        return ""
    strength = ("strongly" if c["value"] >= 0.3 else "noticeably" if c["value"] >= 0.03 else "weakly")
    return (f"The strongest cross-excitation: δ of {c['mesh']} has {c['amp']} at the mesh frequency of {c['at']} "
            f"({c['hz']}), {c['ratio']} of its amplitude at its own mesh frequency: {c['at']} excites {c['mesh']} "
            f"{strength}.")


# ------------------------------------------------------------------ grid, speed, atlas

def _regime_counts(df: pd.DataFrame, meshes) -> list[dict]:
    out = []
    for m in meshes:
        sub = df[df["mesh"] == m]
        ok = ok_mask(sub)
        counts = sub[ok]["regime"].value_counts()
        out.append({"mesh": m, "n": fmt_int(len(sub)), "not_ok": fmt_int(int((~ok).sum())),
                    "cells": [fmt_int(int(counts.get(k, 0))) for k in REGIME_ORDER]})
    return out


REGIME_ORDER = ("no-contact", "no-impact", "single-sided", "double-sided")


def _where_sentences(df: pd.DataFrame, meshes, col: str, what: str) -> list[str]:
    """Per mesh, the values of ``col`` at which it impacts double-sided (rattles), or that it never does."""
    said = []
    for m in meshes:
        sub = df[(df["mesh"] == m) & ok_mask(df[df["mesh"] == m])] if len(df) else df
        rattle = sub[sub["regime"] == "double-sided"]
        where = (f"in {fmt_pct(len(rattle) / max(len(sub), 1))} of the {what} cases, at "
                 f"{_values_text(rattle[col], col)}") if len(rattle) else ""
        said.append((m, where))
    out = []
    for label, where in group_meshes(said):
        verb = "" if "(" in label or "," in label else "s"   # a group of meshes, or one (every mesh: one)
        if label == "every mesh":
            out.append(f"Every mesh rattles (double-sided impacts) {where}." if where
                       else f"No mesh impacts on the back flank over {what}.")
        else:
            out.append(f"{label} rattle{verb} (double-sided impacts) {where}." if where
                       else f"{label} never impact{verb} on the back flank over {what}.")
    return out


def _values_text(values, col) -> str:
    vals = np.unique(np.asarray(values, dtype=float))
    if len(vals) <= 4:
        return ", ".join(fmt_axis(col, v) for v in vals)
    return f"{fmt_axis(col, vals.min(), unit=False)} … {fmt_axis(col, vals.max())} ({len(vals)} values)"


def _grid(data, config, meshes) -> dict | None:
    df = data["cases"]
    if df is None:
        return None
    g = config["grid"]
    xk, yk = g["x"], g["y"]
    lines = []
    for m in meshes:
        sub = df[df["mesh"] == m]
        per_y = []
        for y, rows in sub.groupby("y", sort=True):
            per_y.append((y, intervals(rows, "x", lambda r: regime_label(r.regime) if r.status == "ok"
                                        else f"status {as_text(r.status)}", unit_col=xk if xk in AXES else None)))
        same = len({t for _, t in per_y}) == 1
        if same:
            lines.append((m, f"{per_y[0][1]} (the same at every {yk})"))
        else:
            lines.append((m, "; ".join(f"at {yk} = {_fmt_key(yk, y)}: {t}" for y, t in per_y[:6])
                          + (" …" if len(per_y) > 6 else "")))
    lines = [f"{label}: {text}" for label, text in group_meshes(lines)]
    return {"mesh": g["mesh"], "x": xk, "y": yk, "n": fmt_int(df["case_id"].nunique()),
            "counts": _regime_counts(df, meshes), "lines": lines,
            "figure": embed_figure(data["figures"], "regime_maps", f"Regime of every mesh over the {g['mesh']} grid")}


def _fmt_key(key, v) -> str:
    return fmt_axis(key, v) if key in AXES else fmt_num(v, 4)


def _speed(data, config, train) -> dict | None:
    df = data["speed"]
    if df is None:
        return None
    meshes = list(train.mesh_names)
    labels = {n: f["label"] for n, f in train_figures(config).items()}
    rows = []
    for name, sub in df.groupby("figure_name", sort=False):
        texts = [(m, intervals(sub[sub["mesh"] == m], "speed_rpm", lambda r: regime_label(r.regime)
                               if r.status == "ok" else f"status {as_text(r.status)}")) for m in meshes]
        rows += [{"case": labels.get(name, name), "mesh": label, "text": text} for label, text in group_meshes(texts)]
    shown = train.figure_meshes(WIDE)
    return {"n": fmt_int(df["case_id"].nunique()), "rows": rows, "counts": _regime_counts(df, meshes),
            "subset": ", ".join(shown) if len(shown) < len(meshes) else "",
            "figure": embed_figure(data["figures"], "speed_regimes", "DTE range of every mesh over speed")}


def _atlas(data, config, meshes) -> dict | None:
    df = data["atlas"]
    if df is None:
        return None
    a = config["atlas"]
    return {"mesh": a["mesh"], "n": fmt_int(df["case_id"].nunique()), "counts": _regime_counts(df, meshes),
            "lines": _where_sentences(df, meshes, "speed_rpm", "atlas"),
            "figure": embed_figure(data["figures"], "regime_atlas", f"Regime atlas over speed × {a['mesh']} backlash")}


def _sweeps(data) -> list[dict]:
    out = []
    for name, df in data["sweeps"].items():
        per = []
        for direction in ("up", "down"):
            d = df[df["direction"] == direction]
            if len(d):
                first = d[d["mesh"] == d["mesh"].iloc[0]]
                motions = first[ok_mask(first)]["motion"].value_counts()
                per.append(f"{direction}: " + ", ".join(f"{as_text(k)} {v}" for k, v in motions.items())
                           + (f", not converged or failed {int((~ok_mask(first)).sum())}" if (~ok_mask(first)).any() else ""))
        out.append({"id": f"sweep-{name.replace('.', '-')}", "name": name, "points": fmt_int(df["point"].nunique()),
                    "motions": per,
                    "figure": embed_figure(data["figures"], f"bifurcation_{name.replace('.', '_')}",
                                           f"Sweep over {name}")})
    return out


def _orbits_context(data, config, train) -> dict | None:
    orb = data["orbits"]
    if orb is None:
        return None
    br, bif = orb["branches"], orb["bifurcations"]
    runs = []
    for name, fig in train_figures(config).items():
        b = br[br["run"] == name]
        if b.empty:
            continue
        events = bif[bif["run"] == name] if len(bif) else bif
        rows = [{"type": as_text(e["type"]), "speed": fmt_num(e["value"], 5, "rpm"),
                 "mesh": as_text(e.get("mesh")) if e["type"] == "grazing" else DASH,
                 "resonance": as_text(e.get("resonance")), "period": fmt_int(e["period"]),
                 "mu": fmt_num(e["mu_max_abs"], 4)} for _, e in events.sort_values("value").iterrows()]
        runs.append({"name": name, "label": fig["label"], "branches": fmt_int(b.groupby(["window", "branch"]).ngroups),
                     "points": fmt_int(len(b)), "unstable": fmt_int(int((~b["stable"].astype(bool)).sum())),
                     "events": rows,
                     "figure": embed_figure(data["figures"], f"frequency_response_{name}",
                                            f"Periodic orbits of {fig['label']} over speed")})
    windows = [f"{fmt_num(lo, 4)}–{fmt_num(hi, 4, 'rpm')} ({label})"
               for lo, hi, label in resonance_windows(config, train)]
    return {"runs": runs, "windows": windows, "band": fmt_pct(config["continuation"]["speed_rpm"]["band"]),
            "reduced": _reduced_context(config, train)}


def _reduced_context(config, train) -> dict | None:
    """What the reduced model of continuation.reduce_to keeps and lumps, and its stage's mesh modes
    beside the train's (eigenvalues only: no simulation in the report)."""
    name = config["continuation"].get("reduce_to")
    if not name:
        return None
    red = stage_model(train, name)
    meshes = set(red.train.mesh_names)

    def mesh_modes(t):
        return [m for m in sanity.train_panel(model.system_of(t))["modes"]
                if not m["rigid_body"] and sum(m["energy_share"].get(k, 0.0) for k in meshes) >= 0.3]
    full = mesh_modes(train)
    modes = []
    for m in mesh_modes(red.train):
        twin = min(full, key=lambda x: abs(x["frequency_hz"] - m["frequency_hz"]))
        modes.append(f"{fmt_num(m['frequency_hz'], 5, 'Hz')} (train: {fmt_num(twin['frequency_hz'], 5, 'Hz')})")
    parts = [f"{root} ← {', '.join(b for b in members if b != root)}" for root, members in red.parts.items()
             if len(members) > 1]
    return {"stage": name, "bodies": ", ".join(b.name for b in red.train.bodies), "parts": "; ".join(parts),
            "speed_body": train.speed_body, "modes": ", ".join(modes) or DASH,
            "why": train.long_period_text() if train.long_period else ""}


# ------------------------------------------------------------------ verification

def _verification(data, train) -> dict:
    fc = data["figure_cases"]
    rows = []
    for r in fc.itertuples(index=False):
        rel = abs(r.lyapunov_sum_per_s - r.trace_per_s) / abs(r.trace_per_s) if finite(r.trace_per_s) and r.trace_per_s else math.nan
        rows.append({"case": as_text(r.figure), "mesh": r.mesh, "xcheck": fmt_num(r.xcheck_dte_error, 2),
                     "sum": fmt_num(r.lyapunov_sum_per_s, 5, "1/s"), "trace": fmt_num(r.trace_per_s, 5, "1/s"),
                     "rel": fmt_num(rel, 2), "contact": fmt_pct(r.contact_fraction)})
    failures = []
    for what, df in (("grid", data["cases"]), ("speed grid", data["speed"]), ("atlas", data["atlas"]),
                     *((f"sweep {k}", v) for k, v in data["sweeps"].items())):
        if df is None:
            continue
        bad = df[~ok_mask(df)].drop_duplicates("case_id")
        for r in bad.itertuples(index=False):
            failures.append(f"{what}: {r.case_id} at {fmt_num(r.speed_rpm, 5, 'rpm')}: {as_text(r.status)}")
    return {"rows": rows, "xcheck_max": fmt_num(fc["xcheck_dte_error"].max(), 2), "failures": failures[:30],
            "n_failures": len(failures),
            "figure": None if train.long_period else
            embed_figure(data["figures"], "convergence", "Transient convergence of the figure cases")}


# ------------------------------------------------------------------ the report

def _summary(ctx, data, train) -> list[str]:
    out = []
    for i in ctx["fig_items"]:
        regimes = "; ".join(f"{label}: {text}" for label, text in group_meshes(
            (m["mesh"], f"{m['regime']} (impacts per mesh period {m['impacts']} drive/back)") for m in i["meshes"]))
        out.append(f"{i['label']}: {regimes}; motion {i['motion']}, λ₁ = {i['lle']} ± {i['lle_err']} 1/s. "
                   + i["cross_sentence"])
    if ctx["grid"]:
        out.append(f"Over the {ctx['grid']['mesh']} grid ({ctx['grid']['x']} × {ctx['grid']['y']}): "
                   + "; ".join(ctx["grid"]["lines"]) + ".")
    if ctx["speed"]:
        df = data["speed"]
        out += _where_sentences(df[df["figure_name"] == df["figure_name"].iloc[0]], train.mesh_names, "speed_rpm",
                                f"speed grid of {ctx['fig_items'][0]['label'] if ctx['fig_items'] else 'the first case'}")
    if ctx["orbits"]:
        n = sum(len(r["events"]) for r in ctx["orbits"]["runs"])
        graze = sorted({e["mesh"] for r in ctx["orbits"]["runs"] for e in r["events"] if e["mesh"] != DASH})
        out.append(f"Continuation around the contact resonances found {fmt_count(n)} bifurcation"
                   f"{'' if n == 1 else 's'}" + (f"; grazing at mesh {', '.join(graze)}" if graze else "") + ".")
    if ctx["sanity"]["warnings"]:
        out.append("Sanity panel: " + "; ".join(ctx["sanity"]["warnings"]) + ".")
    v = ctx["verification"]
    out.append(f"The figure cases agree with the independent integrator to {v['xcheck_max']} of the DTE range"
               + (f"; {v['n_failures']} case{'s' if v['n_failures'] != 1 else ''} did not converge or failed (listed in "
                  f"the verification section)" if v["n_failures"] else "; every case converged") + ".")
    return out


def build_train_context(data: dict) -> dict:
    """Everything ``templates/train.html.j2`` shows, as formatted strings (module docstring).

    Parameters
    ----------
    data : dict
        From :func:`load_train_results`.

    Returns
    -------
    dict
        The template's context: ``title``, ``train``, ``sanity``, ``meshes``, ``fig_items``,
        ``grid``, ``speed``, ``sweeps``, ``atlas``, ``orbits``, ``verification``, ``envelope``,
        ``provenance``, ``run`` and more.
    """
    cfg = data["config"]
    train = study_train(cfg)
    meshes = list(train.mesh_names)
    ctx = {
        "title": as_text(cfg.get("title")) if cfg.get("title") else "gearstudy report: gear train",
        "train_file": as_text(cfg.get("train")), "train": _train_tables(train),
        "sanity": _sanity(data["figure_cases"], meshes), "meshes": meshes,
        "fig_items": _figure_items(data, cfg), "grid": _grid(data, cfg, meshes), "speed": _speed(data, cfg, train),
        "sweeps": _sweeps(data), "atlas": _atlas(data, cfg, meshes), "orbits": _orbits_context(data, cfg, train),
        "verification": _verification(data, train), "envelope": envelope_context(data), "regime_order": [regime_label(r) for r in REGIME_ORDER],
        "provenance": provenance_context(data["provenance"], cfg),
        "run_date": as_text(data["provenance"].get("run_date_utc")),
    }
    prov = data["provenance"]
    ctx["run"] = [("train file", ctx["train_file"]),
                  ("train", f"{len(train.bodies)} bodies, {len(train.shafts)} shafts, {len(meshes)} meshes "
                            f"({ctx['train']['mesh_list']}); mesh damping “{train.mesh_damping}”"),
                  ("speed", f"{ctx['train']['speed']} at {train.speed_body}"),
                  ("fundamental period", f"{ctx['train']['fundamental_ms']} ({ctx['train']['periods_text']})"),
                  ("figure cases", ", ".join(i["label"] for i in ctx["fig_items"]))]
    for key, label in (("grid", "grid cases"), ("speed", "speed cases"), ("atlas", "atlas points")):
        if ctx[key]:
            ctx["run"].append((label, ctx[key]["n"]))
    ctx["run"].append(("wall time", fmt_duration(prov.get("wall_time_s"))))
    ctx["findings"] = _summary(ctx, data, train)
    entries = [("summary", "Summary", []), ("model", "The gear train", [("sanity", "Sanity panel of this train")]),
               ("figure-cases", "Figure cases, mesh by mesh", [(i["slug"], i["label"]) for i in ctx["fig_items"]])]
    if ctx["grid"]:
        entries.append(("grid", f"Regimes over the {ctx['grid']['mesh']} grid", []))
    if ctx["speed"]:
        entries.append(("speed", "Regimes over speed", []))
    if ctx["sweeps"]:
        entries.append(("bifurcation", "Bifurcation diagrams", [(s["id"], f"Sweep over {s['name']}") for s in ctx["sweeps"]]))
    if ctx["orbits"]:
        entries.append(("orbits", "Periodic orbits around the contact resonances", []))
    if ctx["atlas"]:
        entries.append(("atlas", f"Regime atlas over speed × {ctx['atlas']['mesh']} backlash", []))
    if ctx["envelope"]:
        entries.append(("envelope", "Operating envelope and tolerances", ctx["envelope"]["toc"]))
    entries += [("verification", "Numerical verification", []), ("provenance", "Provenance", [])]
    ctx["toc"] = table_of_contents(entries)
    ctx["sec"] = {e["id"]: e for e in ctx["toc"]}
    for e in ctx["toc"]:
        for c in e["children"]:
            ctx["sec"][c["id"]] = c
    return ctx
