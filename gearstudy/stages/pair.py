"""Workflow stages: config → cases → tables → figures → claims → provenance → report.

Each stage reads the (already schema-validated) config and exactly the upstream files it is given
(named inputs: ``gearstudy stage NAME --input KEY PATH… --out PATH…``, the files the rule declares;
no stage builds a path of its own) and writes its declared outputs atomically. Snakemake rules call
them through `gearstudy stage NAME`. Nothing downstream re-simulates what an upstream stage computed.
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from gearstudy.analysis import spectra
from gearstudy.analysis.bifurcation import apply_param, sweep
from gearstudy.analysis.continuation import branch_rows
from gearstudy.analysis.tables import CASE_COLUMNS, case_row, write_table, write_text
from gearstudy.config.layout import FIGURE_CASE_FILES, ORBIT_TABLES
from gearstudy.config.study import (
    axis,
    base_pair,
    continuation_runs,
    continuation_windows,
    figure_registry,
    is_train,
    literature_continuation,
    literature_continuation_pair,
    literature_omega_axis,
    literature_pair,
    load_config,
    section,
    solver_options,
    speed_axis,
    sweeps,
)
from gearstudy.core.errors import InputError
from gearstudy.dynamics.solver import approach_history, simulate
from gearstudy.gearbox import model
from gearstudy.gearbox.params import GearPair


def _progress(label):
    def report(done, total):
        if done == total or done % max(1, total // 20) == 0:
            print(f"{label}: {done}/{total} cases done", file=sys.stderr, flush=True)
    return report


def harmonic_ratio(res, pair: GearPair) -> float:
    """The δ spectrum's distance from a sinusoid (spectra.harmonic_ratio) of a case's window."""
    if res.status != "ok" or len(res.dte_m) < 8:
        return math.nan
    return spectra.harmonic_ratio(res.dte_m, res.t_s[1] - res.t_s[0], pair.mesh_hz,
                                  window="rectangular" if res.period else "hann")


def mean_trace_per_s(pair: GearPair, contact: float) -> float:
    """The orbit-averaged trace the Lyapunov sum must equal (model.mean_trace_per_s); under eq. (6)'s
    mesh damping the trace is the same in every contact state and the pair's closed form gives it
    (GearPair.trace_per_s(), the value the default study has always reported, to the last bit)."""
    if pair.mesh_damping == "always" and not pair.free_shafts:
        return pair.trace_per_s()
    return model.mean_trace_per_s(pair, [contact]) if math.isfinite(contact) else math.nan


def _row(pair, res, **labels):
    row = case_row(pair, res, **labels)
    row["harmonic_ratio"] = harmonic_ratio(res, pair)
    return row


# ---------------------------------------------------------------- simulation stages

def stage_grid(config, out, chunk):
    """Backlash × damping cases for damping rows [chunk·rows, (chunk+1)·rows)."""
    g = config["grid"]
    pair0 = base_pair(config)
    damping = axis(g["damping"])[chunk * g["chunk_rows"]:(chunk + 1) * g["chunk_rows"]]
    backlash = axis(g["backlash_m"])
    report = _progress(f"grid chunk {chunk}")
    rows, total = [], len(damping) * len(backlash)
    for j, d in enumerate(damping):
        for i, b in enumerate(backlash):
            pair = apply_param(pair0, g["damping_axis"], float(d)).replace(backlash_m=float(b))
            res = simulate(pair, **solver_options(config))
            row = _row(pair, res, case_id=f"grid-b{i:03d}-d{chunk * g['chunk_rows'] + j:03d}")
            row["damping_scale"] = float(d) if g["damping_axis"] == "damping_scale" else 1.0
            rows.append(row)
            report(len(rows), total)
    write_table(_ordered(pd.DataFrame(rows)), out[0])


def stage_speed(config, out, chunk):
    """Independent cases (each from static equilibrium) over the speed grid, per figure backlash."""
    s = config["speed"]
    speeds = speed_axis(config, s)[chunk * s["chunk"]:(chunk + 1) * s["chunk"]]
    pair0 = base_pair(config)
    report = _progress(f"speed chunk {chunk}")
    rows, total = [], len(speeds) * len(config["figures"])
    for fig in config["figures"]:
        for i, n in enumerate(speeds):
            pair = pair0.replace(backlash_m=fig["backlash_m"], speed_rpm=float(n))
            res = simulate(pair, **solver_options(config))
            rows.append(_row(pair, res, case_id=f"speed-{fig['name']}-{chunk * s['chunk'] + i:04d}"))
            report(len(rows), total)
    write_table(_ordered(pd.DataFrame(rows)), out[0])


def stage_bifurcation(config, out, name):
    if name not in sweeps(config):
        raise InputError(f"unknown bifurcation sweep {name!r}: allowed {', '.join(sweeps(config))}")
    spec = sweeps(config)[name]
    pair = base_pair(config)
    if "backlash_m" in spec and name != "backlash_m":
        pair = pair.replace(backlash_m=spec["backlash_m"])
    values = speed_axis(config, spec) if name == "speed_rpm" else axis(spec)
    df = sweep(pair, name, values, spec.get("direction", "both"),
               progress=_progress(f"bifurcation {name}"), **solver_options(config))
    df["case_id"] = [f"bif-{name}-{d}-{p:04d}" for d, p in zip(df["direction"], df["point"])]
    write_table(df, out[0])


def stage_figure_case(config, out, name, outputs=None):
    """One figure case: time series, spectrum, Poincaré points, convergence, verification row
    (outputs named as gearstudy.config.layout.FIGURE_CASE_FILES)."""
    from gearstudy.dynamics.lyapunov import floquet_exponents, nolds_lle
    from gearstudy.reference.pair import crosscheck

    names = [f["name"] for f in config["figures"]]
    if name not in names:
        raise InputError(f"unknown figure case {name!r}: allowed {', '.join(names)}")
    fig = config["figures"][names.index(name)]
    pair = base_pair(config).replace(backlash_m=fig["backlash_m"])
    opts = solver_options(config)
    res = simulate(pair, **{**opts, "window_periods": max(opts.get("window_periods", 64), 256)})
    dt = res.t_s[1] - res.t_s[0]
    ts = pd.DataFrame({"t_s": res.t_s, "dte_m": res.dte_m, "dte_rate_m_s": res.dte_rate_m_s})
    # a periodic record spans whole orbit periods, so the rectangular window has no leakage
    # and gives exact lines; anything else gets a Hann window
    spec = spectra.amplitude_spectrum(res.dte_m, dt, pair.mesh_hz,
                                      window="rectangular" if res.period else "hann")
    strobe, strobe_rate = model.stroboscopic_dte(pair, res.poincare)
    # the approach from rest to the orbit that shooting found, integrated for the record
    t_conv, distance = approach_history(pair, res)
    conv = pd.DataFrame({"t_s": t_conv, "residual_m": distance})
    row = _row(pair, res, case_id=name, figure=fig.get("label", name))
    nolds_rate, nolds_n = nolds_lle(res.dte_m, dt, max_samples=config["nolds"]["max_samples"])
    floquet = (floquet_exponents(res.floquet_multipliers, res.period * pair.mesh_period_s)[0]
               if res.floquet_multipliers is not None else math.nan)
    xerr = crosscheck(pair, res, periods=config["verification"]["crosscheck_periods"])
    contact = spectra.contact_fraction(res.dte_m, pair.backlash_m)
    row.update(nolds_lle_per_s=nolds_rate, nolds_samples=nolds_n, floquet_lle_per_s=floquet,
               lyapunov_sum_per_s=float(res.lyapunov_spectrum_per_s.sum()),
               trace_per_s=mean_trace_per_s(pair, contact), contact_fraction=contact,
               xcheck_dte_error=xerr, samples_per_period=res.samples_per_period,
               lyapunov_spectrum_per_s=[float(v) for v in res.lyapunov_spectrum_per_s])
    out = named_outputs(out, outputs, FIGURE_CASE_FILES)
    write_table(ts, out["timeseries"][0])
    write_table(spec, out["spectrum"][0])
    write_table(pd.DataFrame({"dte_m": strobe, "dte_rate_m_s": strobe_rate}), out["poincare"][0])
    write_table(conv, out["convergence"][0])
    write_table(pd.DataFrame([row]), out["row"][0])


# ---------------------------------------------------------------- tables, figures, claims

def _ordered(df: pd.DataFrame) -> pd.DataFrame:
    first = [c for c in CASE_COLUMNS if c in df.columns]
    return df[first + [c for c in df.columns if c not in first]]


def stage_tables(config, out, inputs):
    """Concatenate chunk files into one sorted table (parquet + csv)."""
    df = pd.concat([pd.read_parquet(p) for p in _files(inputs, "chunks")], ignore_index=True)
    df = _ordered(df.sort_values("case_id", kind="stable").reset_index(drop=True))
    for path in out:
        write_table(df, path)


def _files(inputs: dict, key: str, count: int | None = None) -> list[Path]:
    """The files given as ``--input KEY …``; ``count`` checks how many (one per config entry)."""
    if key not in inputs:
        raise InputError(f"missing input {key!r} (give it as --input {key} PATH ...)")
    files = [Path(p) for p in inputs[key]]
    if count is not None and len(files) != count:
        raise InputError(f"input {key!r}: expected {count} files, got {len(files)}")
    return files


def named_outputs(out, job_outputs: dict | None, names) -> dict[str, list[Path]]:
    """The outputs of a stage that writes several products, by name: the rule's ``--output KEY
    PATH…`` (``job_outputs``), or (a call from Python) a list with one path per name in order."""
    if job_outputs:
        missing = [n for n in names if n not in job_outputs]
        extra = sorted(set(job_outputs) - set(names))
        if missing or extra:
            raise InputError(f"outputs: expected {', '.join(names)}; missing {missing}, unknown {extra}")
        return {n: [Path(p) for p in job_outputs[n]] for n in names}
    out = [Path(p) for p in out]
    if len(out) % len(names):
        raise InputError(f"outputs: expected {len(names)} products ({', '.join(names)}), got {len(out)} files")
    k = len(out) // len(names)
    return {n: out[i * k:(i + 1) * k] for i, n in enumerate(names)}


def _file(inputs: dict, key: str) -> Path:
    return _files(inputs, key, 1)[0]


def _per_figure_case(config, inputs, key) -> dict[str, Path]:
    """Files of one kind per figure case, given in config order (as the rule's expand() lists them)."""
    names = [f["name"] for f in config["figures"]]
    return dict(zip(names, _files(inputs, key, len(names))))


def figure_targets(config, out, outputs=None) -> tuple[dict, dict, dict]:
    """(registry, {name: base path}, {name: [formats]}) of the figures one figures job draws: the
    named outputs ``--output NAME PATH.svg PATH.png`` (a group of gearstudy.config.layout.FIGURE_GROUPS),
    or a list of paths from Python. Every name must be in the registry."""
    targets: dict = {}
    if outputs:
        for name, paths in outputs.items():
            for path in map(Path, paths):
                targets.setdefault(name, (path.with_suffix(""), []))[1].append(path.suffix.lstrip("."))
    else:
        for path in map(Path, out):
            targets.setdefault(path.stem, (path.with_suffix(""), []))[1].append(path.suffix.lstrip("."))
    registry = figure_registry(config)
    unknown = sorted(set(targets) - set(registry))
    if unknown or not targets:
        raise InputError(f"figures: outputs {sorted(targets)} are not figures of the registry {sorted(registry)}")
    return registry, {n: t[0] for n, t in targets.items()}, {n: t[1] for n, t in targets.items()}


def stage_figures(config, out, inputs, outputs=None):
    """The figures of :func:`gearstudy.config.study.figure_registry` named by the outputs (one figures
    job draws one group of them, gearstudy.config.layout.FIGURE_GROUPS), from their named inputs."""
    from gearstudy import plots  # matplotlib: only this stage pays for it

    registry, by_name, formats = figure_targets(config, out, outputs)

    def table(key):
        return pd.read_parquet(_file(inputs, key)) if key in inputs else None

    cases, speed = table("cases"), table("speed")
    arrays = {kind: _per_figure_case(config, inputs, kind)
              for kind in ("timeseries", "spectrum", "poincare", "convergence") if kind in inputs}
    on = sweeps(config)
    sweep_files = dict(zip(on, _files(inputs, "sweeps", len(on)))) if on and "sweeps" in inputs else {}
    damping = (section(config, "grid") or {}).get("damping_axis", "cm")
    figures = {f["name"]: f for f in config["figures"]}

    def case_figure(name):
        f = figures[name]
        ts = pd.read_parquet(arrays["timeseries"][name])
        pair = base_pair(config).replace(backlash_m=f["backlash_m"])
        # the phase portrait of a settled orbit needs a few orbits, not the whole record
        per_period = int(round(1.0 / (pair.mesh_hz * (ts["t_s"].iloc[1] - ts["t_s"].iloc[0]))))
        return plots.figure_case(ts, pd.read_parquet(arrays["spectrum"][name]),
                                 pd.read_parquet(arrays["poincare"][name]), f["backlash_m"], pair.mesh_hz,
                                 title=f"{f.get('label', name)}: b = {f['backlash_m'] * 1e6:g} µm",
                                 max_phase_points=64 * per_period)

    orbits = {k: pd.read_parquet(_file(inputs, k)) for k in ORBIT_TABLES if k in inputs}
    lit_orbits = {k: pd.read_parquet(_file(inputs, f"literature_{k}")) for k in ORBIT_TABLES
                  if f"literature_{k}" in inputs}
    lc = literature_continuation(config)

    def frequency_response(window):
        speed_sweep = pd.read_parquet(sweep_files["speed_rpm"]) if "speed_rpm" in sweep_files else None
        return plots.frequency_response(orbits["branches"], orbits["bifurcations"], window=window, speed=speed,
                                        sweep=speed_sweep)

    def literature(kind):
        files = {Path(p).stem: Path(p) for p in _files(inputs, "literature")}
        return pd.read_parquet(files[kind])

    def portrait(_):
        lit = config["literature"]
        return plots.literature_portrait(literature("portrait_timeseries"), literature("portrait_poincare"),
                                         Omega=float(lit["portrait_Omega"]))

    draw = {
        "case": case_figure,
        "regime_map": lambda _: plots.regime_map(cases, x="backlash_m", y=damping),
        "lle_map": lambda _: plots.lle_map(cases, x="backlash_m", y=damping),
        "motion_map": lambda _: plots.motion_map(cases, x="backlash_m", y=damping),
        "amplitude_vs_backlash": lambda _: plots.amplitude_vs_backlash(cases, by=damping),
        "speed_regimes": lambda _: plots.speed_regimes(speed),
        "bifurcation": lambda name: plots.bifurcation(pd.read_parquet(sweep_files[name])),
        "convergence": lambda _: plots.convergence({n: pd.read_parquet(p) for n, p in arrays["convergence"].items()}),
        "km_var_cases": lambda _: plots.km_var_cases(table("km_var")),
        "literature_omega": lambda _: plots.literature_omega(literature("omega")),
        "literature_portrait": portrait,
        "literature_km_var": lambda _: plots.literature_km_var(table("literature_km_var")),
        "frequency_response": frequency_response,
        "regime_atlas": lambda _: plots.regime_atlas(
            table("atlas"), {f.get("label", f["name"]): float(f["backlash_m"]) for f in config["figures"]},
            speed_rpm=float(config["speed_rpm"])),
        "literature_continuation": lambda _: plots.literature_continuation(
            lit_orbits["branches"], lit_orbits["bifurcations"],
            basins_Omega=float(lc["basins"]["Omega"]) if (lc or {}).get("basins") else None),
        "literature_basins": lambda _: plots.literature_basins(table("literature_basins")),
    }
    made = []
    for name, spec in registry.items():
        if name in by_name:
            made.extend(plots.save(draw[spec["kind"]](spec["subject"]), by_name[name], formats=formats[name]))
    return made


# ---------------------------------------------------------------- model extensions, literature

def stage_km_var(config, out):
    """The mesh-stiffness wave at each figure case: km_var = 0 (eq. (6)) and each configured value."""
    pair0 = base_pair(config)
    values = [0.0] + [float(v) for v in config["km_var"]["values"] if float(v) != 0.0]
    rows = []
    report = _progress("km_var cases")
    for fig in config["figures"]:
        for kv in values:
            pair = pair0.replace(backlash_m=fig["backlash_m"], km_var=kv)
            res = simulate(pair, **solver_options(config))
            row = _row(pair, res, case_id=f"kmvar-{fig['name']}-{kv:g}", figure=fig.get("label", fig["name"]),
                       figure_name=fig["name"])
            row.update(km_var=kv, contact_ratio=pair.contact_ratio, dte_range_m=res.dte_max_m - res.dte_min_m)
            rows.append(row)
            report(len(rows), len(values) * len(config["figures"]))
    write_table(_ordered(pd.DataFrame(rows)), out[0])


def stage_literature_omega(config, out):
    """The free-shaft pair of ``literature.nondim`` over the frequency ratio Ω: continuation
    up and down (each point starts from the previous point's final state), stroboscopic δ
    (from the section states of the reduced system, :func:`gearstudy.gearbox.model.stroboscopic_dte`),
    regime, LLE."""
    from gearstudy.gearbox import model

    lit = config["literature"]
    omegas = literature_omega_axis(config)
    direction = lit["Omega"].get("direction", "both")
    runs = {"up": omegas, "down": omegas[::-1]}
    names = ("up", "down") if direction == "both" else (direction,)
    report = _progress("literature Omega")
    rows = []
    for name in names:
        state = None
        for i, om in enumerate(runs[name]):
            pair = literature_pair(config, float(om))
            res = simulate(pair, x0=state, **solver_options(config))
            if res.status != "failed":
                state = res.final_state
            delta, _ = model.stroboscopic_dte(pair, res.poincare)
            row = case_row(pair, res, sweep="Omega", value=float(om), direction=name, point=i)
            row.update(Omega=float(om), poincare_dte_m=delta.tolist(),
                       poincare_x=(delta / pair.backlash_m).tolist(), **{k: float(v) for k, v in lit["nondim"].items()})
            row["case_id"] = f"lit-omega-{name}-{i:04d}"
            rows.append(row)
            report(len(rows), len(omegas) * len(names))
    write_table(pd.DataFrame(rows), out[0])


def stage_literature_portrait(config, out, outputs=None):
    """One long steady window of the literature pair at ``literature.portrait_Omega``: the phase
    portrait (δ/b, δ'/(b ω_n)) and its stroboscopic (Poincaré) section."""
    from gearstudy.gearbox import model
    from gearstudy.gearbox.nondim import dimensionless

    lit = config["literature"]
    pair = literature_pair(config, float(lit["portrait_Omega"]))
    periods = int(lit.get("portrait_periods", 2000))
    opts = {**solver_options(config), "window_periods": periods}
    res = simulate(pair, **opts)
    nd = dimensionless(pair)
    b, wn = pair.backlash_m, nd["omega_n_rad_s"]
    delta, rate = model.stroboscopic_dte(pair, res.poincare)
    ts = pd.DataFrame({"t_s": res.t_s, "dte_m": res.dte_m, "dte_rate_m_s": res.dte_rate_m_s,
                       "x": res.dte_m / b, "x_rate": res.dte_rate_m_s / (b * wn)})
    ts.attrs = {}
    pp = pd.DataFrame({"dte_m": delta, "dte_rate_m_s": rate, "x": delta / b, "x_rate": rate / (b * wn)})
    summary = {"Omega": float(lit["portrait_Omega"]), "regime": res.regime, "motion": res.motion,
               "status": res.status, "lle_per_s": res.lle_per_s, "lle_error_per_s": res.lle_error_per_s,
               "lle_per_tau": res.lle_per_s / wn, "omega_n_rad_s": wn, "backlash_m": b,
               "speed_rpm": pair.speed_rpm, "periods": len(delta)}
    for key, value in summary.items():
        ts[f"case_{key}"] = value  # one value per column: the summary travels with the table
    out = named_outputs(out, outputs, ("timeseries", "poincare"))
    write_table(ts, out["timeseries"][0])
    write_table(pp, out["poincare"][0])


def stage_literature_km_var(config, out):
    """The paper's pair over speed for each km_var of ``literature.km_var`` (independent cases)."""
    spec = config["literature"]["km_var"]
    pair0 = base_pair(config).replace(backlash_m=float(spec["backlash_m"]))
    speeds = axis(spec["speed_rpm"])
    values = [float(v) for v in spec["values"]]
    rows = []
    report = _progress("literature km_var")
    for kv in values:
        for i, n in enumerate(speeds):
            pair = pair0.replace(km_var=kv, speed_rpm=float(n))
            res = simulate(pair, **solver_options(config))
            row = _row(pair, res, case_id=f"lit-kmvar-{kv:g}-{i:04d}")
            row.update(km_var=kv, dte_range_m=res.dte_max_m - res.dte_min_m)
            rows.append(row)
            report(len(rows), len(values) * len(speeds))
    write_table(_ordered(pd.DataFrame(rows)), out[0])


# ---------------------------------------------------------------- periodic orbits: continuation, atlas, basins

BRANCH_KEYS = ["run", "window", "branch", "point"]
BIFURCATION_KEYS = ["run", "window", "branch", "value"]


def _frame(rows, keys, columns):
    df = pd.DataFrame(rows, columns=None if rows else columns)
    for c in columns:
        if c not in df.columns:
            df[c] = pd.Series(dtype=object)
    return df.sort_values([k for k in keys if k in df.columns], kind="stable").reset_index(drop=True)


BRANCH_COLUMNS = ["run", "window", "backlash_m", "branch", "period", "point", "param", "value", "stable",
                  "dte_min_m", "dte_max_m", "regime", "mu_max_abs", "unstable_multipliers", "impacts_drive",
                  "impacts_back", "section_state"]
BIFURCATION_COLUMNS = ["run", "window", "backlash_m", "branch", "period", "type", "param", "value", "tolerance",
                       "dte_min_m", "dte_max_m", "regime", "mu_max_abs"]


def _ds_max(cont: dict) -> dict:
    """``ds_max`` if the section sets it (the default is gearstudy.analysis.continuation.DS_MAX)."""
    return {"ds_max": float(cont["ds_max"])} if cont.get("ds_max") is not None else {}


def stage_continuation(config, out, name, outputs=None):
    """Continuation in speed at one backlash (run ``name``) over each resonance window
    n_res·(1 ± band): branches (one row per point) and bifurcations."""
    from gearstudy.analysis.continuation import continue_study

    runs = continuation_runs(config)
    if name not in runs:
        raise InputError(f"unknown continuation run {name!r}: allowed {', '.join(runs)}")
    cont = config["continuation"]
    pair = base_pair(config).replace(backlash_m=runs[name])
    points, bifs = [], []
    offset = 0
    for w, (lo, hi) in enumerate(continuation_windows(config)):
        # seed_points and max_period: config/config.yaml (merged under every pair study) is their one default
        branches, events = continue_study(pair, "speed_rpm", lo, hi, seed_points=int(cont["seed_points"]),
                                          max_period=int(cont["max_period"]), **_ds_max(cont), **solver_options(config))
        for br in branches:  # ids unique within the run
            br.id += offset
        for ev in events:
            ev.branch += offset
        offset += max((br.id for br in branches), default=offset - 1) + 1 - offset
        p, b = branch_rows(branches, events, "speed_rpm", run=name, window=w, backlash_m=runs[name])
        points += p
        bifs += b
        print(f"continuation {name} window {w} ({lo:.4g}-{hi:.4g} rpm): {len(branches)} branches, "
              f"{len(events)} bifurcations", file=sys.stderr, flush=True)
    out = named_outputs(out, outputs, ORBIT_TABLES)
    write_table(_frame(points, BRANCH_KEYS, BRANCH_COLUMNS)[BRANCH_COLUMNS], out["branches"][0])
    write_table(_frame(bifs, BIFURCATION_KEYS, BIFURCATION_COLUMNS)[BIFURCATION_COLUMNS], out["bifurcations"][0])


def stage_continuation_tables(config, out, inputs, outputs=None):
    """The runs' branch and bifurcation chunks as two tables (parquet + csv each)."""
    out = named_outputs(out, outputs, ORBIT_TABLES)
    for key, keys in (("branches", BRANCH_KEYS), ("bifurcations", BIFURCATION_KEYS)):
        paths = out[key]
        frames = [pd.read_parquet(p) for p in _files(inputs, key)]
        df = pd.concat([f for f in frames if len(f)] or frames[:1], ignore_index=True)
        df = df.sort_values(keys, kind="stable").reset_index(drop=True)
        for path in paths:
            write_table(df, path)


def atlas_speeds(config) -> np.ndarray:
    """The atlas speed axis: linear, or geometric with ``atlas.speed_rpm.spacing: log`` (the contact
    resonances sit in the first decade of the default range)."""
    spec = config["atlas"]["speed_rpm"]
    if spec.get("spacing", "linear") == "log":
        return np.geomspace(spec["from"], spec["to"], spec["points"])
    return axis(spec)


def stage_atlas(config, out, chunk):
    """Regime atlas rows for backlash rows [chunk·rows, (chunk+1)·rows): one shooting solve per
    (speed, backlash), margins δ_min − b, δ_min + b, δ_max − b (zero: grazing)."""
    from gearstudy.analysis.basins import regime_atlas

    a = config["atlas"]
    rows = a["chunk_rows"]
    backlash = axis(a["backlash_m"])[chunk * rows:(chunk + 1) * rows]
    speeds = atlas_speeds(config)
    df = regime_atlas(base_pair(config), "speed_rpm", speeds, "backlash_m", backlash,
                      progress=_progress(f"atlas chunk {chunk}"), **solver_options(config))
    ib = np.repeat(np.arange(len(backlash)) + chunk * rows, len(speeds))
    isp = np.tile(np.arange(len(speeds)), len(backlash))
    df.insert(0, "case_id", [f"atlas-b{j:03d}-n{i:04d}" for j, i in zip(ib, isp)])
    write_table(df, out[0])


def _omega_of(pair0):
    from gearstudy.gearbox.nondim import dimensionless

    per_rpm = dimensionless(pair0)["Omega"] / pair0.speed_rpm
    return lambda n: n * per_rpm, per_rpm


def stage_literature_continuation(config, out, outputs=None):
    """The literature pair (``literature.continuation.nondim``) continued in speed over the Ω range,
    tabulated in Ω: branches (parquet + csv) and bifurcations (parquet + csv)."""
    from gearstudy.analysis.continuation import continue_study

    lc = literature_continuation(config)
    lo, hi = float(lc["Omega"]["from"]), float(lc["Omega"]["to"])
    pair = literature_continuation_pair(config, 1.0)
    to_omega, per_rpm = _omega_of(pair)
    branches, events = continue_study(pair, "speed_rpm", lo / per_rpm, hi / per_rpm,
                                      seed_points=int(lc["seed_points"]), max_period=int(lc["max_period"]),
                                      **solver_options(config))
    nd = lc.get("nondim") or config["literature"]["nondim"]
    labels = dict(run="literature", window=0, backlash_m=pair.backlash_m, **{k: float(v) for k, v in nd.items()})
    points, bifs = branch_rows(branches, events, "Omega", to_omega, **labels)
    bp = _frame(points, BRANCH_KEYS, BRANCH_COLUMNS)
    bf = _frame(bifs, BIFURCATION_KEYS, BIFURCATION_COLUMNS)
    out = named_outputs(out, outputs, ORBIT_TABLES)
    for df, paths in ((bp, out["branches"]), (bf, out["bifurcations"])):
        df["Omega"] = df["value"].astype(float)
        for path in paths:
            write_table(df, path)


def stage_literature_basins(config, out, inputs):
    """Basins of attraction at ``literature.continuation.basins.Omega``: the stable orbits of the
    continued branches there (each branch's stable segment spanning Ω, settled by the solver from
    the interpolated section state) and a grid of starts on the section (δ/b, δ'/(b ω_n))."""
    from gearstudy.analysis.basins import basins
    from gearstudy.gearbox import model
    from gearstudy.gearbox.nondim import dimensionless

    lc = literature_continuation(config)
    spec = lc["basins"]
    om = float(spec["Omega"])
    pair = literature_continuation_pair(config, om)
    branches = pd.read_parquet(_file(inputs, "branches"))
    attractors, info = [], []
    for bid, br in branches.groupby("branch", sort=True):
        br = br.sort_values("point")
        v = br["value"].to_numpy(float)
        st = br["stable"].to_numpy(bool)
        for i in range(len(br) - 1):
            if st[i] and st[i + 1] and (v[i] - om) * (v[i + 1] - om) <= 0:
                w = 0.0 if v[i + 1] == v[i] else (om - v[i]) / (v[i + 1] - v[i])
                xa, xb = (np.asarray(br["section_state"].iloc[j], float) for j in (i, i + 1))
                res = simulate(pair, x0=xa + w * (xb - xa), **solver_options(config))
                if res.status == "ok" and res.period:
                    attractors.append(np.asarray(res.poincare[:res.period], float))
                    d0, v0 = model.stroboscopic_dte(pair, res.poincare[:1])
                    info.append({"branch": int(bid), "regime": res.regime, "period": res.period,
                                 "x0": float(d0[0]), "v0": float(v0[0]),
                                 "dte_max_m": res.dte_max_m, "dte_min_m": res.dte_min_m})
    # the same orbit reached from two branches counts once
    uniq, uinfo = [], []
    for a, meta in zip(attractors, info):
        if not any(abs(m["dte_max_m"] - meta["dte_max_m"]) < 1e-6 * max(abs(meta["dte_max_m"]), 1e-12)
                   and m["regime"] == meta["regime"] for m in uinfo):
            uniq.append(a)
            uinfo.append(meta)
    nd = dimensionless(pair)
    b, wn = pair.backlash_m, nd["omega_n_rad_s"]
    n = int(spec["points"])
    xr, vr = float(spec.get("x_range", 3.0)), float(spec.get("x_rate_range", 3.0))
    x = np.linspace(-xr, xr, n)
    xv = np.linspace(-vr, vr, n)
    res = basins(pair, uniq, x * b, xv * b * wn, model.static_equilibrium(pair),
                 samples_per_period=int(solver_options(config).get("samples_per_period", 32)))
    X, V = np.meshgrid(x, xv)
    label = res.label.ravel()
    df = pd.DataFrame({"Omega": om, "x": X.ravel(), "x_rate": V.ravel(), "dte_m": X.ravel() * b,
                       "dte_rate_m_s": V.ravel() * b * wn, "label": label,
                       "periods_needed": res.periods_needed.ravel()})
    df["attractor_regime"] = [uinfo[k]["regime"] if k >= 0 else "none" for k in label]
    df["attractor_period"] = [int(uinfo[k]["period"]) if k >= 0 else 0 for k in label]
    df["attractor_dte_max_m"] = [uinfo[k]["dte_max_m"] if k >= 0 else math.nan for k in label]
    df["attractor_x"] = [uinfo[k]["x0"] / b if k >= 0 else math.nan for k in label]
    df["attractor_x_rate"] = [uinfo[k]["v0"] / (b * wn) if k >= 0 else math.nan for k in label]
    df["fraction"] = df["label"].map({k: v for k, v in res.fractions.items()})
    df["backlash_m"] = b
    for path in out:
        write_table(df, path)


def sanity_document(config) -> dict:
    """What the report shows of the pair without simulating it: the sanity panel of the base pair
    (modes, damping ratios, load path, geometry) and the contact resonances with the continuation
    windows around them (stage `sanity`, results/sanity.json)."""
    from gearstudy.analysis.sanity import sanity_panel
    from gearstudy.config.study import continuation_windows, resonance_speeds_rpm

    pair = base_pair(config)
    return {"panel": sanity_panel(pair), "mesh_damping": pair.mesh_damping,
            "resonance_speeds_rpm": resonance_speeds_rpm(config),
            "continuation_windows_rpm": [list(w) for w in continuation_windows(config)]}


def _plain(obj):
    """numpy scalars and arrays as JSON numbers and lists."""
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple, np.ndarray)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    return obj


def stage_sanity(config, out):
    write_text(json.dumps(_plain(sanity_document(config)), indent=2, sort_keys=True) + "\n", out[0])


def stage_claims(config, out, inputs):
    from gearstudy.analysis.claims import evaluate

    claims = evaluate(config, cases=_file(inputs, "cases"), speed=_file(inputs, "speed"),
                      figure_cases=_file(inputs, "figure_cases"),
                      branches=_file(inputs, "branches") if "branches" in inputs else None,
                      bifurcations=_file(inputs, "bifurcations") if "bifurcations" in inputs else None)
    write_text(json.dumps(claims, indent=2, allow_nan=False) + "\n", out[0])


def stage_provenance(config, out, inputs, outputs=None):
    """The config this run used and its provenance (code, environment, timing from the run's
    declared benchmark files): metadata kept out of the data files."""
    from gearstudy.stages import provenance

    out = named_outputs(out, outputs, ("config", "provenance"))
    resolved, prov = out["config"][0], out["provenance"][0]
    write_text(yaml.safe_dump(config, sort_keys=True), resolved)
    record = provenance.collect(config, benchmarks=_files(inputs, "benchmarks"))
    write_text(json.dumps(record, indent=2, sort_keys=True) + "\n", prov)


def stage_report(config, out, inputs, template=None, style=None, outputs=None):
    """The report (HTML and PDF) from the rule's named inputs (gearstudy.config.layout.Layout.report_inputs)."""
    from gearstudy.report import ReportInputs, build_report

    files = ReportInputs.from_named({k: v for k, v in inputs.items()})
    out = named_outputs(out, outputs, ("html", "pdf"))
    build_report(files, out["html"][0], out["pdf"][0], template=template, style=style)


# stage name → its call, from (config, outputs, the job's arguments)
_STAGES = {
    "grid": lambda c, o, j: stage_grid(c, o, j["chunk"]),
    "speed": lambda c, o, j: stage_speed(c, o, j["chunk"]),
    "bifurcation": lambda c, o, j: stage_bifurcation(c, o, j["name"]),
    "figure-case": lambda c, o, j: stage_figure_case(c, o, j["name"], j["outputs"]),
    "km-var": lambda c, o, j: stage_km_var(c, o),
    "literature-omega": lambda c, o, j: stage_literature_omega(c, o),
    "literature-portrait": lambda c, o, j: stage_literature_portrait(c, o, j["outputs"]),
    "literature-km-var": lambda c, o, j: stage_literature_km_var(c, o),
    "continuation": lambda c, o, j: stage_continuation(c, o, j["name"], j["outputs"]),
    "continuation-tables": lambda c, o, j: stage_continuation_tables(c, o, j["inputs"], j["outputs"]),
    "atlas": lambda c, o, j: stage_atlas(c, o, j["chunk"]),
    "literature-continuation": lambda c, o, j: stage_literature_continuation(c, o, j["outputs"]),
    "literature-basins": lambda c, o, j: stage_literature_basins(c, o, j["inputs"]),
    "tables": lambda c, o, j: stage_tables(c, o, j["inputs"]),
    "figures": lambda c, o, j: stage_figures(c, o, j["inputs"], j["outputs"]),
    "claims": lambda c, o, j: stage_claims(c, o, j["inputs"]),
    "sanity": lambda c, o, j: stage_sanity(c, o),
    "provenance": lambda c, o, j: stage_provenance(c, o, j["inputs"], j["outputs"]),
    "report": lambda c, o, j: stage_report(c, o, j["inputs"], j["template"], j["style"], j["outputs"]),
}


def _train_stages():
    from gearstudy.stages import train as ts

    return {
        "grid": lambda c, o, j: ts.stage_grid(c, o, j["chunk"]),
        "speed": lambda c, o, j: ts.stage_speed(c, o, j["chunk"]),
        "bifurcation": lambda c, o, j: ts.stage_bifurcation(c, o, j["name"]),
        "figure-case": lambda c, o, j: ts.stage_figure_case(c, o, j["name"]),
        "continuation": lambda c, o, j: ts.stage_continuation(c, o, j["name"]),
        "atlas": lambda c, o, j: ts.stage_atlas(c, o, j["chunk"]),
        "figures": lambda c, o, j: ts.stage_figures(c, o, j["inputs"], j["outputs"]),
    }


def run_stage(stage: str, config_path, out, chunk=None, name=None, inputs=None, template=None, style=None,
              outputs=None):
    """Run one stage. ``inputs``: {key: [paths]} (the rule's named inputs); ``outputs``: {key: [paths]}
    (the rule's named outputs, :mod:`gearstudy.config.layout`; ``out`` is all of them in order, for the
    stages that write one product).  A gear-train study (config key ``train``) runs the train
    versions of the stages that simulate, draw and report."""
    from gearstudy.stages.envelope import STAGES as envelope_stages

    if stage not in _STAGES and stage not in envelope_stages:
        raise InputError(f"unknown stage {stage!r}: allowed {', '.join([*_STAGES, *envelope_stages])}")
    job = {"chunk": chunk, "name": name, "inputs": inputs or {}, "template": template, "style": style,
           "outputs": {k: [Path(p) for p in v] for k, v in (outputs or {}).items()}}
    config = load_config(config_path)
    stages = {**_STAGES, **_train_stages()} if is_train(config) else _STAGES
    if stage not in stages:  # the envelope study's stages (issue 21): gearstudy.stages.envelope
        stages = {**stages, **envelope_stages}
    stages[stage](config, [Path(p) for p in out], job)
