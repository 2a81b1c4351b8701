"""Workflow stages of a gear-train study (a config with ``train:``).

The same rules, file layout and stage names as the pair's study (:mod:`gearstudy.stages.pair`); the
tables have one row per case *and mesh* (column ``mesh``), so every mesh is classified on its own.
A figure case is the study's train with some parameters set (``figures[].set``); the grid runs
over two parameters of one mesh (``grid: {mesh, x, y}``), the speed grid, the sweeps and the
continuation over the speed body's speed, the atlas over speed × one mesh's backlash.  The
continuation windows surround every contact resonance of the train: a mesh frequency (or its
first harmonics) at a natural frequency with every mesh in contact.
"""
from __future__ import annotations

import sys

import numpy as np
import pandas as pd

from gearstudy.analysis import sanity, spectra
from gearstudy.analysis.rows import atlas_rows, case_tables, sweep_case_ids, train_rows
from gearstudy.config.study import (
    axis,
    continuation_model,
    figure_train,
    resonance_windows,
    solver_options,
    speed_axis,
    study_train,
    sweeps,
    train_figures,
)
from gearstudy.core.errors import InputError
from gearstudy.core.io import write_table
from gearstudy.dynamics.solver import SolverOptions, approach_history, simulate
from gearstudy.gearbox import model
from gearstudy.stages.common import chunk_of, draw_figures, figure_targets, file, files, frame, progress, simulate_cases


def _figure(config, name):
    figs = train_figures(config)
    if name not in figs:
        raise InputError(f"unknown figure case {name!r}: allowed {', '.join(figs)}")
    return figs[name]


def stage_grid(config, out, chunk):
    """Rows of the grid over two parameters of one mesh, for y rows [chunk·rows, (chunk+1)·rows).

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        ``out[0]``: the chunk's rows, one per case and mesh.
    chunk : int
        The job's chunk index.
    """
    g = config["grid"]
    train = study_train(config)
    mesh, xk, yk = g["mesh"], g["x"], g["y"]
    ys = chunk_of(axis(g[yk]), chunk, g["chunk_rows"])
    cases = [(train.with_value(f"{mesh}.{yk}", float(yv)).with_value(f"{mesh}.{xk}", float(xv)),
              {"case_id": f"grid-x{i:03d}-y{chunk * g['chunk_rows'] + j:03d}", "grid_mesh": mesh, "x": float(xv),
               "y": float(yv)})
             for j, yv in enumerate(ys) for i, xv in enumerate(axis(g[xk]))]
    write_table(pd.DataFrame(simulate_cases(cases, solver_options(config), train_rows, f"grid chunk {chunk}")),
                out[0])


def stage_speed(config, out, chunk):
    """Independent cases over the speed of the speed body, for each figure case.

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        ``out[0]``: the chunk's rows, one per case and mesh.
    chunk : int
        The job's chunk index.
    """
    s = config["speed"]
    speeds = chunk_of(speed_axis(config, s), chunk, s["chunk"])
    cases = [(figure_train(config, name).with_value("speed_rpm", float(n)),
              {"case_id": f"speed-{name}-{chunk * s['chunk'] + i:04d}", "figure": fig["label"], "figure_name": name})
             for name, fig in train_figures(config).items() for i, n in enumerate(speeds)]
    write_table(pd.DataFrame(simulate_cases(cases, solver_options(config), train_rows, f"speed chunk {chunk}")),
                out[0])


def stage_bifurcation(config, out, name):
    """One sweep of the study's train, up and down, one row per point, direction and mesh.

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
    from gearstudy.analysis.bifurcation import sweep

    if name not in sweeps(config):
        raise InputError(f"unknown bifurcation sweep {name!r}: allowed {', '.join(sweeps(config))}")
    spec = sweeps(config)[name]
    values = speed_axis(config, spec) if name == "speed_rpm" else axis(spec)
    df = sweep(study_train(config), name, values, spec.get("direction", "both"),
               progress=progress(f"bifurcation {name}"), **solver_options(config))
    df["case_id"] = sweep_case_ids(name, df)
    write_table(df, out[0])


def _only(df: pd.DataFrame, meshes) -> pd.DataFrame:
    return df[df["mesh"].isin(list(meshes))]


def stage_figure_case(config, out, name):
    """One figure case of the train: its arrays and per-mesh rows.

    One figure case: the steady window, spectra, stroboscopic points, convergence and the
    per-mesh rows with the verification columns (the independent reference integrator from the
    same state, the Lyapunov sum against the trace).

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        Time series, spectrum, Poincaré points, convergence, rows: five files in that order.
    name : str
        The figure case.

    Raises
    ------
    InputError
        ``name`` is not a figure case of the config.
    ArithmeticError
        The case failed.
    """
    from gearstudy.reference import train as reference_train

    fig = _figure(config, name)
    train = figure_train(config, name)
    s = model.system_of(train)
    opts = solver_options(config)
    # the whole Lyapunov spectrum: its sum is checked against the trace
    res = simulate(s, **{**opts, "window_periods": max(SolverOptions.from_mapping(opts).window_periods, 256),
                         "lyapunov_exponents": None})
    if res.status == "failed":
        raise ArithmeticError(f"figure case {name!r}: {res.message}")
    tables = case_tables(s, res)
    t_conv, distance = approach_history(s, res)
    rows = train_rows(train, res, case_id=name, figure=fig["label"], figure_name=name)
    periods = int(config["verification"]["crosscheck_periods"])
    xerr = reference_train.crosscheck(train.as_dict(expanded=True), res, periods=periods)
    ts = tables["timeseries"]
    contact = [spectra.contact_fraction(ts[f"{m.name}.dte_m"], m.backlash_m) for m in train.meshes]
    trace = model.mean_trace_per_s(s, contact)
    panel = sanity.train_panel(s)
    modes = [m for m in panel["modes"] if not m["rigid_body"]]
    for row, err, load in zip(rows, xerr, panel["static_load"]):
        row.update(xcheck_dte_error=float(err), lyapunov_sum_per_s=float(np.sum(res.lyapunov_spectrum_per_s)),
                   trace_per_s=trace, contact_fraction=contact[list(train.mesh_names).index(row["mesh"])],
                   lyapunov_spectrum_per_s=[float(v) for v in res.lyapunov_spectrum_per_s],
                   natural_frequencies_hz=[m["frequency_hz"] for m in modes],
                   mode_energy_share=[m["energy_share"][row["mesh"]] for m in modes],
                   mode_shaft_energy_share=[m["shaft_energy_share"] for m in modes],
                   static_dte_m=load["dte_m"], static_force_N=load["force_N"], static_flank=load["flank"],
                   sanity_warnings=list(panel["warnings"]))
    ts_out, spec_out, poincare_out, conv_out, row_out = out
    write_table(tables["timeseries"], ts_out)
    write_table(tables["spectrum"], spec_out)
    write_table(tables["poincare"], poincare_out)
    write_table(pd.DataFrame({"t_s": t_conv, "residual_m": distance}), conv_out)
    write_table(pd.DataFrame(rows), row_out)


def stage_continuation(config, out, name):
    """The figure case ``name`` continued in speed over every resonance window of the train.

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        The branch and the bifurcation table, in that order.
    name : str
        The figure case continued.
    """
    from gearstudy.analysis.continuation import branch_rows, continue_study
    from gearstudy.stages.pair import BIFURCATION_KEYS, BRANCH_KEYS

    cont = config["continuation"]
    train = figure_train(config, name)
    continued, factor = continuation_model(config, train)   # a reduced model runs factor × the study's speed
    points, bifs, offset = [], [], 0
    for w, (lo, hi, label) in enumerate(resonance_windows(config, train)):
        branches, events = continue_study(continued, "speed_rpm", lo * factor, hi * factor,
                                          seed_points=int(cont.get("seed_points", 4)),
                                          max_period=int(cont.get("max_period", 2)),
                                          ds_max=float(cont.get("ds_max", 0.05)), **solver_options(config))
        for br in branches:
            br.id += offset
        for ev in events:
            ev.branch += offset
        offset += len(branches)
        p, b = branch_rows(branches, events, "speed_rpm", value_of=lambda v: v / factor, mesh_columns=True,
                           run=name, window=w, resonance=label)
        points += p
        bifs += b
        print(f"continuation {name} window {w} ({lo:.4g}-{hi:.4g} rpm, {label}): {len(branches)} branches, "
              f"{len(events)} bifurcations", file=sys.stderr, flush=True)
    write_table(frame(points, BRANCH_KEYS, ["run", "window", "branch", "point"]), out[0])
    write_table(frame(bifs, BIFURCATION_KEYS, ["run", "window", "branch", "value"]), out[1])


def stage_atlas(config, out, chunk):
    """One chunk of the train's atlas over speed × one mesh's backlash.

    Atlas rows over speed × one mesh's backlash (backlash rows [chunk·rows, (chunk+1)·rows)),
    one row per point and mesh with the grazing margins of every mesh.

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        ``out[0]``: the chunk's rows (:func:`gearstudy.analysis.rows.atlas_rows`).
    chunk : int
        The job's chunk index.
    """
    from gearstudy.stages.pair import atlas_speeds

    a = config["atlas"]
    mesh = a["mesh"]
    train = study_train(config)
    backlash = chunk_of(axis(a["backlash_m"]), chunk, a["chunk_rows"])
    speeds = atlas_speeds(config)
    cases = [(train.with_value(f"{mesh}.backlash_m", float(b)).with_value("speed_rpm", float(n)),
              {"case_id": f"atlas-b{chunk * a['chunk_rows'] + j:03d}-n{i:04d}", "atlas_mesh": mesh,
               "atlas_backlash_m": float(b)})
             for j, b in enumerate(backlash) for i, n in enumerate(speeds)]
    rows = simulate_cases(cases, solver_options(config), atlas_rows, f"atlas chunk {chunk}")
    write_table(pd.DataFrame(rows), out[0])


def stage_figures(config, out, inputs, outputs=None):
    """The figures of the train study's registry named by the outputs (one group per job).

    Parameters
    ----------
    config : dict
        The study's config (schema-validated, resolved).
    out : list of pathlib.Path
        The figure files (without ``outputs``: the stem names the figure).
    inputs : dict
        ``{key: [paths]}``, the rule's named inputs: the tables the figures read.
    outputs : dict, optional
        ``{key: [paths]}``, the rule's named outputs (figure name → its files); else ``out`` in that order.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    from gearstudy import plots
    from gearstudy.config.study import figure_registry

    registry = figure_registry(config)
    by_name, formats = figure_targets(config, out, outputs, registry)

    def table(key):
        return pd.read_parquet(file(inputs, key)) if key in inputs else None

    names = list(train_figures(config))
    arrays = {kind: dict(zip(names, files(inputs, kind, len(names))))
              for kind in ("timeseries", "spectrum", "poincare", "convergence") if kind in inputs}
    sweep_files = (dict(zip(sweeps(config), files(inputs, "sweeps", len(sweeps(config)))))
                   if sweeps(config) and "sweeps" in inputs else {})
    orbits = {k: pd.read_parquet(file(inputs, k)) for k in ("branches", "bifurcations") if k in inputs}
    train = study_train(config)

    def case(name):
        fig = train_figures(config)[name]
        t = figure_train(config, name)
        meshes = pd.DataFrame({"mesh": list(t.mesh_names), "mesh_hz": t.mesh_hz,
                               "backlash_m": [m.backlash_m for m in t.meshes]})
        meshes = meshes[meshes["mesh"].isin(t.figure_meshes())]
        return plots.train_case(pd.read_parquet(arrays["timeseries"][name]), pd.read_parquet(arrays["spectrum"][name]),
                                pd.read_parquet(arrays["poincare"][name]), meshes, title=fig["label"])

    draw = {
        "case": case,
        "train_regime_maps": lambda _: plots.train_regime_maps(table("cases"), config["grid"]),
        "train_speed_regimes": lambda _: plots.train_speed_regimes(
            _only(table("speed"), train.figure_meshes()), speed_body=train.speed_body),
        "train_bifurcation": lambda name: plots.train_bifurcation(pd.read_parquet(sweep_files[name])),
        "train_frequency_response": lambda run: plots.train_frequency_response(
            orbits["branches"], orbits["bifurcations"], run, speed_body=train.speed_body,
            backlash_m={m.name: m.backlash_m for m in train.meshes}),
        "train_atlas": lambda _: plots.train_atlas(table("atlas"), config["atlas"]["mesh"],
                                                   speed_rpm=train.speed_rpm, speed_body=train.speed_body),
        "convergence": lambda _: plots.convergence({n: pd.read_parquet(p) for n, p in arrays["convergence"].items()}),
    }
    return draw_figures(registry, by_name, formats, draw)
