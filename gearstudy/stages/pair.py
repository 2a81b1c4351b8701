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
from gearstudy.analysis.bifurcation import sweep
from gearstudy.analysis.continuation import branch_rows
from gearstudy.analysis.rows import (
    case_row,
    km_var_rows,
    mean_trace_per_s,
    ordered,
    pair_row,
    pair_rows,
    sweep_case_ids,
)
from gearstudy.config.layout import FIGURE_CASE_FILES, ORBIT_TABLES
from gearstudy.config.study import (
    axis,
    base_pair,
    continuation_runs,
    continuation_windows,
    figure_registry,
    literature_continuation,
    literature_continuation_pair,
    literature_omega_axis,
    literature_pair,
    section,
    solver_options,
    speed_axis,
    sweeps,
)
from gearstudy.core.errors import InputError
from gearstudy.core.io import write_table, write_text
from gearstudy.dynamics.solver import SolverOptions, approach_history, approach_sections, nolds_series, simulate
from gearstudy.gearbox import model
from gearstudy.gearbox.apply import apply_param
from gearstudy.stages.common import (
    chunk_of,
    draw_figures,
    figure_targets,
    file,
    files,
    frame,
    named_outputs,
    plain,
    progress,
    simulate_cases,
)

# ---------------------------------------------------------------- simulation stages

def stage_grid(config, out, chunk):
    """Backlash × damping cases for damping rows [chunk·rows, (chunk+1)·rows).

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        ``out[0]``: the chunk's table (:func:`gearstudy.analysis.rows.pair_row` rows).
    chunk : int
        The job's chunk index.
    """
    g = config["grid"]
    pair0 = base_pair(config)
    damping = chunk_of(axis(g["damping"]), chunk, g["chunk_rows"])
    scaled = g["damping_axis"] == "damping_scale"
    cases = [(apply_param(pair0, g["damping_axis"], float(d)).replace(backlash_m=float(b)),
              {"case_id": f"grid-b{i:03d}-d{chunk * g['chunk_rows'] + j:03d}",
               "damping_scale": float(d) if scaled else 1.0})
             for j, d in enumerate(damping) for i, b in enumerate(axis(g["backlash_m"]))]
    rows = simulate_cases(cases, solver_options(config), pair_rows, f"grid chunk {chunk}")
    write_table(ordered(pd.DataFrame(rows)), out[0])


def stage_speed(config, out, chunk):
    """Independent cases (each from static equilibrium) over the speed grid, per figure backlash.

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        ``out[0]``: the chunk's table.
    chunk : int
        The job's chunk index.
    """
    s = config["speed"]
    speeds = chunk_of(speed_axis(config, s), chunk, s["chunk"])
    pair0 = base_pair(config)
    cases = [(pair0.replace(backlash_m=fig["backlash_m"], speed_rpm=float(n)),
              {"case_id": f"speed-{fig['name']}-{chunk * s['chunk'] + i:04d}"})
             for fig in config["figures"] for i, n in enumerate(speeds)]
    rows = simulate_cases(cases, solver_options(config), pair_rows, f"speed chunk {chunk}")
    write_table(ordered(pd.DataFrame(rows)), out[0])


def stage_bifurcation(config, out, name):
    """One bifurcation sweep of the config, up and down (:func:`gearstudy.analysis.bifurcation.sweep`).

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        ``out[0]``: the sweep's table (with ``case_id``).
    name : str
        The swept parameter, a key of the config's sweeps.

    Raises
    ------
    InputError
        ``name`` is not a sweep of the config.
    """
    if name not in sweeps(config):
        raise InputError(f"unknown bifurcation sweep {name!r}: allowed {', '.join(sweeps(config))}")
    spec = sweeps(config)[name]
    pair = base_pair(config)
    if "backlash_m" in spec and name != "backlash_m":
        pair = pair.replace(backlash_m=spec["backlash_m"])
    values = speed_axis(config, spec) if name == "speed_rpm" else axis(spec)
    df = sweep(pair, name, values, spec.get("direction", "both"),
               progress=progress(f"bifurcation {name}"), **solver_options(config))
    df["case_id"] = sweep_case_ids(name, df)
    write_table(df, out[0])


def stage_figure_case(config, out, name, outputs=None):
    """One figure case: its arrays and its verification row.

    One figure case: time series, spectrum, Poincaré points, convergence, verification row
    (outputs named as gearstudy.config.layout.FIGURE_CASE_FILES).

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        The five tables, in the order of FIGURE_CASE_FILES (without ``outputs``).
    name : str
        The figure case (``figures[].name``).
    outputs : dict, optional
        ``{key: [paths]}``, the rule's named outputs (timeseries, spectrum, poincare, convergence,
        row); else ``out`` in that order.

    Raises
    ------
    InputError
        ``name`` is not a figure case of the config.
    """
    from gearstudy.dynamics.lyapunov import floquet_exponents, nolds_lle
    from gearstudy.reference.pair import crosscheck

    names = [f["name"] for f in config["figures"]]
    if name not in names:
        raise InputError(f"unknown figure case {name!r}: allowed {', '.join(names)}")
    fig = config["figures"][names.index(name)]
    pair = base_pair(config).replace(backlash_m=fig["backlash_m"])
    opts = solver_options(config)
    res = simulate(pair, **{**opts, "window_periods": max(SolverOptions.from_mapping(opts).window_periods, 256)})
    dt = res.t_s[1] - res.t_s[0]
    ts = pd.DataFrame({"t_s": res.t_s, "dte_m": res.dte_m, "dte_rate_m_s": res.dte_rate_m_s})
    # a periodic record spans whole orbit periods, so the rectangular window has no leakage
    # and gives exact lines; anything else gets a Hann window
    spec = spectra.amplitude_spectrum(res.dte_m, dt, pair.mesh_hz,
                                      window="rectangular" if res.period else "hann")
    strobe, strobe_rate = model.stroboscopic_dte(pair, res.poincare)
    # the approach from rest to the orbit that shooting found, integrated for the record
    sections = approach_sections(pair, res)
    t_conv, distance = approach_history(pair, res, sections=sections)
    conv = pd.DataFrame({"t_s": t_conv, "residual_m": distance})
    row = pair_row(pair, res, case_id=name, figure=fig.get("label", name))
    # nolds on a series it can measure: the approach to a periodic orbit on its section (30 sections of
    # divergence fitted: neighbours a spiral turn apart), else the steady window
    series, step_s, series_kind = nolds_series(pair, res, sections)
    nolds_rate, nolds_n = nolds_lle(series, step_s, max_samples=config["nolds"]["max_samples"],
                                    trajectory_len=30 if series_kind == "approach section" else 20)
    floquet = (floquet_exponents(res.floquet_multipliers, res.period * pair.mesh_period_s)[0]
               if res.floquet_multipliers is not None else math.nan)
    xerr = crosscheck(pair, res, periods=config["verification"]["crosscheck_periods"])
    contact = spectra.contact_fraction(res.dte_m, pair.backlash_m)
    row.update(nolds_lle_per_s=nolds_rate, nolds_samples=nolds_n, nolds_series=series_kind, floquet_lle_per_s=floquet,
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

def stage_tables(config, out, inputs):
    """Concatenate chunk files into one sorted table (parquet + csv).

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        The table's files (each written).
    inputs : dict
        ``{key: [paths]}``, the rule's named inputs: ``chunks``.
    """
    df = pd.concat([pd.read_parquet(p) for p in files(inputs, "chunks")], ignore_index=True)
    df = ordered(df.sort_values("case_id", kind="stable").reset_index(drop=True))
    for path in out:
        write_table(df, path)


def per_figure_case(config, inputs, key) -> dict[str, Path]:
    """Files of one kind per figure case, given in config order (as the rule's expand() lists them)."""
    names = [f["name"] for f in config["figures"]]
    return dict(zip(names, files(inputs, key, len(names))))


def stage_figures(config, out, inputs, outputs=None):
    """Draw one group of the study's figures.

    The figures of :func:`gearstudy.config.study.figure_registry` named by the outputs (one figures
    job draws one group of them, gearstudy.config.layout.FIGURE_GROUPS), from their named inputs.

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        The figure files (without ``outputs``: the stem names the figure).
    inputs : dict
        ``{key: [paths]}``, the rule's named inputs: the tables the figures read (``cases``,
        ``speed``, ``sweeps``, the figure-case arrays, ...).
    outputs : dict, optional
        ``{key: [paths]}``, the rule's named outputs (figure name → its files); else ``out`` in that order.

    Returns
    -------
    list of pathlib.Path
        The files written.

    Raises
    ------
    InputError
        A figure not in the registry; a missing input.
    """
    from gearstudy import plots  # matplotlib: only this stage pays for it

    registry = figure_registry(config)
    by_name, formats = figure_targets(config, out, outputs, registry)

    def table(key):
        return pd.read_parquet(file(inputs, key)) if key in inputs else None

    cases, speed = table("cases"), table("speed")
    arrays = {kind: per_figure_case(config, inputs, kind)
              for kind in ("timeseries", "spectrum", "poincare", "convergence") if kind in inputs}
    on = sweeps(config)
    sweep_files = dict(zip(on, files(inputs, "sweeps", len(on)))) if on and "sweeps" in inputs else {}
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

    orbits = {k: pd.read_parquet(file(inputs, k)) for k in ORBIT_TABLES if k in inputs}
    lit_orbits = {k: pd.read_parquet(file(inputs, f"literature_{k}")) for k in ORBIT_TABLES
                  if f"literature_{k}" in inputs}
    lc = literature_continuation(config)

    def frequency_response(window):
        speed_sweep = pd.read_parquet(sweep_files["speed_rpm"]) if "speed_rpm" in sweep_files else None
        return plots.frequency_response(orbits["branches"], orbits["bifurcations"], window=window, speed=speed,
                                        sweep=speed_sweep)

    def literature(kind):
        by_stem = {Path(p).stem: Path(p) for p in files(inputs, "literature")}
        return pd.read_parquet(by_stem[kind])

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
    return draw_figures(registry, by_name, formats, draw)


# ---------------------------------------------------------------- model extensions, literature

def stage_km_var(config, out):
    """The mesh-stiffness wave at each figure case: km_var = 0 (eq. (6)) and each configured value.

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        ``out[0]``: the km_var cases (:func:`gearstudy.analysis.rows.km_var_rows`).
    """
    pair0 = base_pair(config)
    values = [0.0] + [float(v) for v in config["km_var"]["values"] if float(v) != 0.0]
    cases = [(pair0.replace(backlash_m=fig["backlash_m"], km_var=kv),
              {"case_id": f"kmvar-{fig['name']}-{kv:g}", "figure": fig.get("label", fig["name"]),
               "figure_name": fig["name"]})
             for fig in config["figures"] for kv in values]
    rows = simulate_cases(cases, solver_options(config), km_var_rows, "km_var cases")
    write_table(ordered(pd.DataFrame(rows)), out[0])


def stage_literature_omega(config, out):
    """The free-shaft literature pair over the frequency ratio Ω, up and down.

    The free-shaft pair of ``literature.nondim`` over the frequency ratio Ω: continuation
    up and down (each point starts from the previous point's final state), stroboscopic δ
    (from the section states of the reduced system, :func:`gearstudy.gearbox.model.stroboscopic_dte`),
    regime, LLE.

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        ``out[0]``: the Ω sweep's table (``poincare_x`` = δ/b per row).
    """
    from gearstudy.gearbox import model

    lit = config["literature"]
    omegas = literature_omega_axis(config)
    direction = lit["Omega"].get("direction", "both")
    runs = {"up": omegas, "down": omegas[::-1]}
    names = ("up", "down") if direction == "both" else (direction,)
    report = progress("literature Omega")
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
    """Phase portrait and section of the literature pair at one Ω.

    One long steady window of the literature pair at ``literature.portrait_Omega``: the phase
    portrait (δ/b, δ'/(b ω_n)) and its stroboscopic (Poincaré) section.

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        The time series and the section (without ``outputs``).
    outputs : dict, optional
        ``{key: [paths]}``, the rule's named outputs (timeseries, poincare); else ``out`` in that order.
    """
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
    """The paper's pair over speed for each km_var of ``literature.km_var`` (independent cases).

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        ``out[0]``: the table.
    """
    spec = config["literature"]["km_var"]
    pair0 = base_pair(config).replace(backlash_m=float(spec["backlash_m"]))
    cases = [(pair0.replace(km_var=kv, speed_rpm=float(n)), {"case_id": f"lit-kmvar-{kv:g}-{i:04d}"})
             for kv in map(float, spec["values"]) for i, n in enumerate(axis(spec["speed_rpm"]))]
    rows = simulate_cases(cases, solver_options(config), km_var_rows, "literature km_var")
    write_table(ordered(pd.DataFrame(rows)), out[0])


# ---------------------------------------------------------------- periodic orbits: continuation, atlas, basins

BRANCH_KEYS = ["run", "window", "branch", "point"]
BIFURCATION_KEYS = ["run", "window", "branch", "value"]


BRANCH_COLUMNS = ["run", "window", "backlash_m", "branch", "period", "point", "param", "value", "stable",
                  "dte_min_m", "dte_max_m", "regime", "mu_max_abs", "unstable_multipliers", "impacts_drive",
                  "impacts_back", "section_state"]
BIFURCATION_COLUMNS = ["run", "window", "backlash_m", "branch", "period", "type", "param", "value", "tolerance",
                       "dte_min_m", "dte_max_m", "regime", "mu_max_abs"]


def _ds_max(cont: dict) -> dict:
    """``ds_max`` if the section sets it (the default is gearstudy.analysis.continuation.DS_MAX)."""
    return {"ds_max": float(cont["ds_max"])} if cont.get("ds_max") is not None else {}


def stage_continuation(config, out, name, outputs=None):
    """Periodic-orbit continuation in speed for one continuation run.

    Continuation in speed at one backlash (run ``name``) over each resonance window
    n_res·(1 ± band): branches (one row per point) and bifurcations.

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        The branch and bifurcation tables (without ``outputs``).
    name : str
        The continuation run (a backlash of :func:`gearstudy.config.study.continuation_runs`).
    outputs : dict, optional
        ``{key: [paths]}``, the rule's named outputs (branches, bifurcations); else ``out`` in that order.

    Raises
    ------
    InputError
        ``name`` is not a continuation run of the config.
    """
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
    write_table(frame(points, BRANCH_KEYS, BRANCH_COLUMNS)[BRANCH_COLUMNS], out["branches"][0])
    write_table(frame(bifs, BIFURCATION_KEYS, BIFURCATION_COLUMNS)[BIFURCATION_COLUMNS], out["bifurcations"][0])


def stage_continuation_tables(config, out, inputs, outputs=None):
    """The runs' branch and bifurcation chunks as two tables (parquet + csv each).

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        The two tables' files (without ``outputs``: half each, branches first).
    inputs : dict
        ``{key: [paths]}``, the rule's named inputs: ``branches`` and ``bifurcations``, the runs' chunks.
    outputs : dict, optional
        ``{key: [paths]}``, the rule's named outputs (branches, bifurcations); else ``out`` in that order.
    """
    out = named_outputs(out, outputs, ORBIT_TABLES)
    for key, keys in (("branches", BRANCH_KEYS), ("bifurcations", BIFURCATION_KEYS)):
        paths = out[key]
        frames = [pd.read_parquet(p) for p in files(inputs, key)]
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
    """One chunk of the regime atlas over speed × backlash.

    Regime atlas rows for backlash rows [chunk·rows, (chunk+1)·rows): one shooting solve per
    (speed, backlash), margins δ_min − b, δ_min + b, δ_max − b (zero: grazing).

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        ``out[0]``: the chunk's rows (:func:`gearstudy.analysis.basins.regime_atlas`, with ``case_id``).
    chunk : int
        The job's chunk index.
    """
    from gearstudy.analysis.basins import regime_atlas

    a = config["atlas"]
    rows = a["chunk_rows"]
    backlash = axis(a["backlash_m"])[chunk * rows:(chunk + 1) * rows]
    speeds = atlas_speeds(config)
    df = regime_atlas(base_pair(config), "speed_rpm", speeds, "backlash_m", backlash,
                      progress=progress(f"atlas chunk {chunk}"), **solver_options(config))
    ib = np.repeat(np.arange(len(backlash)) + chunk * rows, len(speeds))
    isp = np.tile(np.arange(len(speeds)), len(backlash))
    df.insert(0, "case_id", [f"atlas-b{j:03d}-n{i:04d}" for j, i in zip(ib, isp)])
    write_table(df, out[0])


def _omega_of(pair0):
    from gearstudy.gearbox.nondim import dimensionless

    per_rpm = dimensionless(pair0)["Omega"] / pair0.speed_rpm
    return lambda n: n * per_rpm, per_rpm


def stage_literature_continuation(config, out, outputs=None):
    """The literature pair's periodic orbits continued over Ω.

    The literature pair (``literature.continuation.nondim``) continued in speed over the Ω range,
    tabulated in Ω: branches (parquet + csv) and bifurcations (parquet + csv).

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        The tables' files (without ``outputs``: half each, branches first).
    outputs : dict, optional
        ``{key: [paths]}``, the rule's named outputs (branches, bifurcations); else ``out`` in that order.
    """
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
    bp = frame(points, BRANCH_KEYS, BRANCH_COLUMNS)
    bf = frame(bifs, BIFURCATION_KEYS, BIFURCATION_COLUMNS)
    out = named_outputs(out, outputs, ORBIT_TABLES)
    for df, paths in ((bp, out["branches"]), (bf, out["bifurcations"])):
        df["Omega"] = df["value"].astype(float)
        for path in paths:
            write_table(df, path)


def stage_literature_basins(config, out, inputs):
    """Basins of attraction of the literature pair at one Ω.

    Basins of attraction at ``literature.continuation.basins.Omega``: the stable orbits of the
    continued branches there (each branch's stable segment spanning Ω, settled by the solver from
    the interpolated section state) and a grid of starts on the section (δ/b, δ'/(b ω_n)).

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        The basins table's files (one row per start: label, attractor, periods needed).
    inputs : dict
        ``{key: [paths]}``, the rule's named inputs: ``branches``, the literature pair's branch table.
    """
    from gearstudy.analysis.basins import basins
    from gearstudy.gearbox import model
    from gearstudy.gearbox.nondim import dimensionless

    lc = literature_continuation(config)
    spec = lc["basins"]
    om = float(spec["Omega"])
    pair = literature_continuation_pair(config, om)
    branches = pd.read_parquet(file(inputs, "branches"))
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
                 samples_per_period=SolverOptions.from_mapping(solver_options(config)).samples_per_period)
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


def stage_sanity(config, out):
    """The sanity document of the base pair as results/sanity.json (:func:`sanity_document`).

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        ``out[0]``: the JSON file.
    """
    write_text(json.dumps(plain(sanity_document(config)), indent=2, sort_keys=True) + "\n", out[0])


def stage_claims(config, out, inputs):
    """The paper's claims tested against the tables (claims.json).

    :func:`gearstudy.analysis.claims.evaluate`.

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        ``out[0]``: the JSON file.
    inputs : dict
        ``{key: [paths]}``, the rule's named inputs: ``cases``, ``speed``, ``figure_cases``;
        ``branches`` and ``bifurcations`` when continuation ran.

    Raises
    ------
    InputError
        A required input is missing.
    """
    from gearstudy.analysis.claims import evaluate

    claims = evaluate(config, cases=file(inputs, "cases"), speed=file(inputs, "speed"),
                      figure_cases=file(inputs, "figure_cases"),
                      branches=file(inputs, "branches") if "branches" in inputs else None,
                      bifurcations=file(inputs, "bifurcations") if "bifurcations" in inputs else None)
    write_text(json.dumps(claims, indent=2, allow_nan=False) + "\n", out[0])


def stage_provenance(config, out, inputs, outputs=None):
    """The resolved config and the provenance of the run.

    The config this run used and its provenance (code, environment, timing from the run's
    declared benchmark files): metadata kept out of the data files.

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        config.resolved.yaml and provenance.json (without ``outputs``).
    inputs : dict
        ``{key: [paths]}``, the rule's named inputs: ``benchmarks``, the run's Snakemake benchmark files.
    outputs : dict, optional
        ``{key: [paths]}``, the rule's named outputs (config, provenance); else ``out`` in that order.
    """
    from gearstudy.stages import provenance

    out = named_outputs(out, outputs, ("config", "provenance"))
    resolved, prov = out["config"][0], out["provenance"][0]
    write_text(yaml.safe_dump(config, sort_keys=True), resolved)
    record = provenance.collect(config, benchmarks=files(inputs, "benchmarks"))
    write_text(json.dumps(record, indent=2, sort_keys=True) + "\n", prov)


def stage_report(config, out, inputs, template=None, style=None, outputs=None):
    """The report (HTML and PDF) from the rule's named inputs (gearstudy.config.layout.Layout.report_inputs).

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        The HTML and the PDF (without ``outputs``).
    inputs : dict
        ``{key: [paths]}``, the rule's named inputs: the names of :class:`gearstudy.report.ReportInputs`.
    template : path, optional
        The report's template.
    style : path, optional
        The report's stylesheet.
    outputs : dict, optional
        ``{key: [paths]}``, the rule's named outputs (html, pdf); else ``out`` in that order.
    """
    from gearstudy.report import ReportInputs, build_report

    files = ReportInputs.from_named({k: v for k, v in inputs.items()})
    out = named_outputs(out, outputs, ("html", "pdf"))
    build_report(files, out["html"][0], out["pdf"][0], template=template, style=style)
