"""`gearstudy …` command line: thin wrappers over the package (one line of error on bad input).

Exit status: 0 ok, 2 bad input (an :class:`~gearstudy.core.errors.InputError`: one line
``gearstudy: error: …`` on stderr naming the key and its allowed range), 3 numerical failure,
4 a case that did not converge (the JSON and the text are printed as for any case), 130
interrupted (Ctrl-C: nothing half-written); anything else is a bug and shows its traceback (exit 1).
"""
from __future__ import annotations

import argparse
import contextlib
import dataclasses
import functools
import json
import math
import os
import re
import sys
from pathlib import Path

import numpy as np

from gearstudy.core.errors import InputError

OK, BAD_INPUT, NUMERICAL_FAILURE, NOT_CONVERGED, INTERRUPTED = 0, 2, 3, 4, 130  # exit statuses (docs/cli.md)
TABLE_SUFFIXES = (".parquet", ".csv")
PLOT_SUFFIXES = (".png", ".svg", ".pdf")
# options that take a list of numbers (space- or comma-separated, negatives allowed)
LIST_OPTIONS = ("--x0", "--dimensionless")
DIMENSIONLESS_KEYS = ("zeta", "load_F", "er_over_b", "Omega")
# parameters --dimensionless sets itself (nondim.from_dimensionless)
DIMENSIONLESS_SETS = ("cm", "backlash_m", "er", "speed_rpm", "kt1", "kt2", "ct1", "ct2", "mesh_damping")
SOLVER_HELP = {
    "samples_per_period": "sample steps per mesh period (raised automatically for slow meshes)",
    "rtol": "steady when the Poincaré points repeat to rtol·max(e_r, b)",
    "max_transient_s": "give up (not converged) after this much simulated time (s)",
    "window_periods": "recorded steady window in mesh periods (rounded up to whole orbit periods; "
                      "default 64, 256 with --plot)",
    "lyapunov_window_s": "first Benettin averaging window (s), doubled until converged",
    "lyapunov_max_s": "Benettin's time cap (s): the averaging stops there if the precision target is not met",
    "lyapunov_rel_error": "Benettin's precision target: the window doubles until λ1's batch-means error is below "
                          "this fraction of |λ1| (or the time cap --lyapunov-max-s)",
    "lyapunov_exponents": "Benettin (non-periodic responses, the long-window fallback): how many leading "
                          "exponents it follows; periodic orbits get all of them from Floquet",
    "lyapunov": "Lyapunov exponents and Floquet multipliers (--no-lyapunov: skip them)",
    "shooting": "Newton shooting for periodic orbits (--no-shooting: brute-force integration only)",
    "benettin_check": "also run Benettin on periodic orbits (cross-check of the Floquet exponents)",
    "repeat_orbit": "periodic: record one orbit period and repeat it over the window",
    "long_transient_s": "a train whose T0 is too long for shooting (long-window fallback): transient (s)",
    "long_window_s": "a train whose T0 is too long for shooting: the classified window (s)",
}

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?(?:inf|infinity|nan)"
_NEGATIVE = re.compile(rf"^-(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$|^-(?:inf|infinity|nan)$", re.IGNORECASE)
_NUMBER_LIST = re.compile(rf"^(?:{_NUM})(?:,(?:{_NUM}))*,?$", re.IGNORECASE)


def plain_text(doc: str) -> str:
    """A docstring as terminal text: Sphinx roles and reST literals without their markup
    (``:class:`~gearstudy.core.errors.InputError``` → InputError, ````x```` → x)."""
    doc = re.sub(r":[a-z]+:`~?([\w.]+)`", lambda m: m.group(1).rsplit(".", 1)[-1] if "~" in m.group(0)
                 else m.group(1), doc)
    return doc.replace("``", "")


def count(text: str) -> int:
    """A whole number of things, written as a whole number or in exponent form (``1e6``)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (math.isfinite(value) and value.is_integer()):
        raise argparse.ArgumentTypeError(f"{text} is not a whole number")
    return int(value)


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one line (``gearstudy: error: …``), exit status 2."""

    def error(self, message):
        self.exit(2, f"gearstudy: error: {message} (see `{self.prog} --help`)\n")


def _join_values(argv: list[str]) -> list[str]:
    """Let option values be negative numbers: ``--backlash -1e-5`` becomes ``--backlash=-1e-5``
    (argparse would take '-1e-5' for an option), ``--x0 1e-4 -2e-5 0 0`` becomes ``--x0=1e-4,-2e-5,0,0``."""
    out, i = [], 0
    while i < len(argv):
        tok = argv[i]
        if tok.startswith("--") and "=" not in tok:
            if tok in LIST_OPTIONS:
                j = i + 1
                while j < len(argv) and _NUMBER_LIST.match(argv[j]):
                    j += 1
                if j > i + 1:
                    out.append(f"{tok}=" + ",".join(v.strip(",") for v in argv[i + 1:j]))
                    i = j
                    continue
            elif i + 1 < len(argv) and _NEGATIVE.match(argv[i + 1]):
                out.append(f"{tok}={argv[i + 1]}")
                i += 2
                continue
        out.append(tok)
        i += 1
    return out


def _numbers(text: str, what: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise InputError(f"{what} must be numbers separated by commas or spaces, got {text!r}") from None


def _output_path(text: str | None, option: str, suffixes) -> Path | None:
    """An output file: allowed suffix, existing directory (nothing is created silently)."""
    if text is None:
        return None
    path = Path(text)
    if path.suffix.lower() not in suffixes:
        raise InputError(f"{option} {text!r}: allowed suffixes {', '.join(suffixes)}")
    parent = path.parent
    if not parent.is_dir():
        raise InputError(f"{option} {text!r}: directory '{parent}' does not exist (create it first)")
    return path


def _overrides(args) -> dict:
    from gearstudy.gearbox.params import parse_override

    values = dict(parse_override(text) for text in args.set)
    if args.backlash is not None:
        values["backlash_m"] = args.backlash
    if args.speed_rpm is not None:
        values["speed_rpm"] = args.speed_rpm
    if getattr(args, "mesh_damping", None):
        values["mesh_damping"] = args.mesh_damping
    return values


def _pair(args):
    from gearstudy.gearbox.params import GearPair, load_pair

    base = load_pair(args.config) if getattr(args, "config", None) else GearPair()
    return base.replace(**_overrides(args))


def _train(args):
    """The train of --train FILE with --set <mesh>.<key>=V / <body>.inertia=V, --speed-rpm, --mesh-damping."""
    from gearstudy.gearbox.train_file import load_train, parse_override

    if args.backlash is not None:
        raise InputError("--backlash is the pair's: for a train give --set <mesh>.backlash_m=VALUE")
    if getattr(args, "config", None):
        raise InputError("--config is a pair file: a train is given by --train FILE alone")
    if getattr(args, "dimensionless", None) is not None:
        raise InputError("--dimensionless sets up the pair: it does not apply to --train")
    train = load_train(args.train)
    for text in args.set:
        try:
            train = train.with_value(*parse_override(text))
        except InputError as exc:  # the override is the culprit, not the file: name it
            message = str(exc).removeprefix(f"{train.source}: ")
            raise InputError(f"--set {text}: {message}") from None
    if args.speed_rpm is not None:
        train = train.with_value("speed_rpm", args.speed_rpm)
    if getattr(args, "mesh_damping", None):
        train = train.with_value("mesh_damping", args.mesh_damping)
    return train


def _dimensionless_pair(args):
    """(pair, the given (ζ, F, ε, Ω)) for --dimensionless, or (None, None)."""
    from gearstudy.gearbox.nondim import from_dimensionless
    from gearstudy.gearbox.params import GearPair, load_pair

    if getattr(args, "dimensionless", None) is None:
        return None, None
    values = _numbers(args.dimensionless, "--dimensionless")
    if len(values) != 4:
        raise InputError(f"--dimensionless needs 4 numbers ZETA,F,EPS,OMEGA (ζ, F_m/(k_m b), e_r/b, ω/ω_n), "
                         f"got {len(values)}")
    overrides = _overrides(args)
    clash = sorted(set(overrides) & set(DIMENSIONLESS_SETS))
    if clash:
        raise InputError(f"--dimensionless sets {', '.join(DIMENSIONLESS_SETS)} itself: do not also give "
                         f"{', '.join(clash)}")
    given = dict(zip(DIMENSIONLESS_KEYS, values))
    base = load_pair(args.config) if getattr(args, "config", None) else GearPair()
    return from_dimensionless(*values, base=base.replace(**overrides)), given


def _solver_options(args):
    from gearstudy.dynamics.solver import SolverOptions

    values = {f.name: getattr(args, f.name) for f in dataclasses.fields(SolverOptions)
              if getattr(args, f.name, None) is not None}
    return values


def _finite_or_none(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _jsonable(obj):
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist())
    if isinstance(obj, (list, tuple)):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, (np.floating, np.integer)):
        return _finite_or_none(obj.item())
    return _finite_or_none(obj)


def _check_phase(phase: float, pair, samples_per_period: int | None) -> None:
    """The Poincaré phase lies on the sample grid (checked before the simulation)."""
    from gearstudy.dynamics import kernel
    from gearstudy.dynamics.solver import SolverOptions

    requested = samples_per_period or SolverOptions().samples_per_period
    N = kernel.samples_per_T0_for(pair, requested)
    m = phase * N
    if not (math.isfinite(phase) and 0.0 <= phase < 1.0) or abs(m - round(m)) > 1e-9 * N:
        raise InputError(f"--poincare-phase = {phase!r} is out of range: allowed k/{N} for k = 0..{N - 1} "
                         f"(the sample grid of {N} samples per mesh period; --samples-per-period sets it)")


def _case_figure(pair, res, phase, path: Path) -> None:
    """The paper's three-panel case figure (Figs. 2–4) of this case, as the figure-case stage draws it."""
    import pandas as pd

    from gearstudy import plots
    from gearstudy.analysis import spectra

    ts = pd.DataFrame({"t_s": res.t_s, "dte_m": res.dte_m, "dte_rate_m_s": res.dte_rate_m_s})
    dt = res.t_s[1] - res.t_s[0]
    spec = spectra.amplitude_spectrum(res.dte_m, dt, pair.mesh_hz, window="rectangular" if res.period else "hann")
    delta, rate = res.section_dte(pair, phase)
    poincare = pd.DataFrame({"dte_m": delta, "dte_rate_m_s": rate})
    title = (f"b = {pair.backlash_m * 1e6:g} µm, n1 = {pair.speed_rpm:g} rpm: {res.regime}, {res.motion}"
             + (f" (Poincaré phase {phase:g} T)" if phase else ""))
    fig = plots.figure_case(ts, spec, poincare, pair.backlash_m, pair.mesh_hz, title=title,
                            max_phase_points=64 * res.samples_per_period)
    plots.save(fig, path.with_suffix(""), formats=(path.suffix.lstrip(".").lower(),))


def cmd_case(args) -> int:
    if args.train:
        return _train_case(args)
    from gearstudy.analysis.rows import case_row
    from gearstudy.analysis.sanity import format_panel, sanity_panel
    from gearstudy.dynamics.solver import SolverOptions, simulate
    from gearstudy.gearbox import model
    from gearstudy.gearbox.nondim import dimensionless

    timeseries = _output_path(args.timeseries, "--timeseries", TABLE_SUFFIXES)
    plot = _output_path(args.plot, "--plot", PLOT_SUFFIXES)
    pair, given = _dimensionless_pair(args)
    if pair is None:
        pair = _pair(args)
    options = _solver_options(args)
    if plot is not None and "window_periods" not in options:
        options["window_periods"] = 256  # as the figure-case stage: a finer spectrum
    opts = SolverOptions.from_mapping(options)
    phase = 0.0 if args.poincare_phase is None else args.poincare_phase
    _check_phase(phase, pair, opts.samples_per_period)
    x0 = None if args.x0 is None else np.array(_numbers(args.x0, "--x0"))
    res = simulate(pair, opts, x0=x0)

    out = res.summary(pair)
    overrides = _overrides(args)
    source = ("dimensionless" if given else "option" if "speed_rpm" in overrides else "assumption (default)")
    out.update(backlash_m=pair.backlash_m, speed_rpm=pair.speed_rpm, speed_rpm_source=source)
    for key, value in case_row(pair, res).items():
        out.setdefault(key, value)
    kind = model.state_kind(pair)
    start = x0 if x0 is not None else model.static_equilibrium(pair)
    out.update(state_kind=kind, state_names=list(model.STATE_NAMES[kind]), start_state=start,
               final_state=res.final_state, poincare_phase=phase)
    if res.status != "failed":
        delta, rate = res.section_dte(pair, phase)
        if res.period:
            delta, rate = delta[:res.period], rate[:res.period]
        out.update(poincare_dte_m=delta, poincare_dte_rate_m_s=rate)
    else:
        out.update(poincare_dte_m=[], poincare_dte_rate_m_s=[])
    out["options"] = dataclasses.asdict(opts)
    out["dimensionless"] = dimensionless(pair)
    if given:
        out["dimensionless_input"] = given
    panel = sanity_panel(pair, res)
    out["sanity"] = panel

    if _case_outputs(args, out, res, timeseries, lambda: res.timeseries(pair), plot,
                     lambda: _case_figure(pair, res, phase, plot)):
        return NUMERICAL_FAILURE
    if not args.json:
        print(f"{res.status}: {res.regime}, {res.motion}, DTE {res.dte_min_m:.4g} … {res.dte_max_m:.4g} m, "
              f"impacts/period drive {out['impacts_per_period']['drive']:g} back "
              f"{out['impacts_per_period']['back']:g}, {_lle_text(res, opts)}, "
              f"transient {res.transient_s:.3g} s, mesh {res.mesh_hz:g} Hz")
        print(f"DTE mean {res.dte_mean_m:.4g} m, RMS {res.dte_rms_m:.4g} m (total), {res.dte_rms_osc_m:.4g} m "
              f"(oscillation); mesh force mean {out['force_mean_N']:.4g} N, RMS of the oscillation "
              f"{out['force_rms_osc_N']:.4g} N, peak total {res.force_max_N:.4g} N")
        print(format_panel(panel))
        for label, path in (("timeseries", timeseries), ("plot", plot)):
            if path is not None:
                print(f"{label}: {path}")
    if res.status != "ok":
        print(f"gearstudy: not converged: {res.message}", file=sys.stderr)
    return _exit_status(res)


def _lle_text(res, opts) -> str:
    """'LLE −8.418 ± 0 1/s' (with the Benettin cross-check where asked), or 'LLE not computed'."""
    if not opts.lyapunov:
        return "LLE not computed (--no-lyapunov)"
    text = f"LLE {res.lle_per_s:.4g} ± {res.lle_error_per_s:.2g} 1/s"
    if res.lyapunov_stop == "time cap" and not res.period:
        text += (f" (the {opts.lyapunov_max_s:g} s time cap stopped it, the error above the "
                 f"{100 * opts.lyapunov_rel_error:g} % target)")
    elif res.lyapunov_stop == "error target" and not res.period:
        text += f" (to the {100 * opts.lyapunov_rel_error:g} % target)"
    if opts.benettin_check and res.period and math.isfinite(res.benettin_lle_per_s):
        text += f" (Benettin {res.benettin_lle_per_s:.4g} ± {res.benettin_error_per_s:.2g} 1/s)"
    return text


@contextlib.contextmanager
def progress_bar(label: str):
    """``progress(done, total)`` drawing one bar with rate and ETA on stderr (tqdm), closed on exit."""
    from tqdm import tqdm

    bar = None

    def progress(done: int, total: int) -> None:
        nonlocal bar
        if bar is None:
            bar = tqdm(total=total, desc=label, unit="case", file=sys.stderr, dynamic_ncols=True, leave=True)
        bar.update(done - bar.n)

    try:
        yield progress
    finally:
        if bar is not None:
            bar.close()


def _exit_status(res) -> int:
    """0 ok, 4 a case that did not converge (a failed one exits 3 before)."""
    return OK if res.status == "ok" else NOT_CONVERGED


def _case_outputs(args, out, res, timeseries, table, plot, draw) -> bool:
    """The outputs of `gearstudy case` (pair or train): a numerical failure is reported (JSON or a
    line, then the error on stderr: True, exit 3) and writes nothing; otherwise the time series,
    the figure and the JSON object."""
    from gearstudy.core.io import write_table

    if res.status == "failed":
        print(json.dumps(_jsonable(out), allow_nan=False) if args.json else f"failed: {res.message}")
        print(f"gearstudy: error: numerical failure: {res.message}", file=sys.stderr)
        return True
    if timeseries is not None:
        write_table(table(), timeseries)
    if plot is not None:
        draw()
    if args.json:
        print(json.dumps(_jsonable(out), allow_nan=False))
    return False


def _train_case(args) -> int:
    """`gearstudy case --train FILE …`: one train case (the JSON contract of issue 19)."""
    from gearstudy.analysis.sanity import format_train_panel, train_panel
    from gearstudy.dynamics.solver import SolverOptions, simulate
    from gearstudy.gearbox import model

    timeseries = _output_path(args.timeseries, "--timeseries", TABLE_SUFFIXES)
    plot = _output_path(args.plot, "--plot", PLOT_SUFFIXES)
    train = _train(args)
    system = model.system_of(train)
    options = _solver_options(args)
    if plot is not None and "window_periods" not in options:
        options["window_periods"] = 256  # as for the pair: a finer spectrum
    opts = SolverOptions.from_mapping(options)
    phase = 0.0 if args.poincare_phase is None else args.poincare_phase
    _check_phase(phase, system, opts.samples_per_period)
    x0 = None if args.x0 is None else np.array(_numbers(args.x0, "--x0"))
    res = simulate(system, opts, x0=x0)
    out = res.train_summary()
    out["natural_frequencies_hz"] = [float(f) for f in model.natural_frequencies_hz(system)]
    out["speed_rpm"] = train.speed_rpm
    out["speeds_rpm"] = {b: float(n) for b, n in zip(train.body_names, train.speeds_rpm)}
    out["harmonics"] = list(train.harmonics)
    out.update(state_kind=system.kind, state_names=list(system.state_names()),
               start_state=x0 if x0 is not None else model.static_equilibrium(system), poincare_phase=phase)
    if res.status != "failed":
        delta, rate = res.section_dtes(system, phase)
        k = res.period or len(delta)
        for j, mesh in enumerate(out["meshes"]):
            mesh.update(poincare_dte_m=delta[:k, j], poincare_dte_rate_m_s=rate[:k, j])
    out["options"] = dataclasses.asdict(opts)
    panel = train_panel(train, res)
    out["sanity"] = panel
    geometry = {r["mesh"]: r["geometry"] for r in panel["iso6336"] if "geometry" in r}
    for mesh in out["meshes"]:
        if mesh["name"] in geometry:
            mesh["geometry"] = geometry[mesh["name"]]
    if _case_outputs(args, out, res, timeseries, lambda: res.timeseries(system), plot,
                     lambda: _train_case_figure(system, res, phase, plot)):
        return NUMERICAL_FAILURE
    if not args.json:
        print(f"{res.status}: {res.motion}, fundamental {res.fundamental_hz:.6g} Hz, {_lle_text(res, opts)}, "
              f"transient {res.transient_s:.3g} s ({res.method})")
        for m in res.meshes:
            print(f"  {m.name}: {m.regime}, mesh {m.mesh_hz:.6g} Hz, DTE {m.dte_min_m:.4g} … {m.dte_max_m:.4g} m, "
                  f"impacts/mesh period drive {m.impacts_per_period['drive']:g} back {m.impacts_per_period['back']:g}, "
                  f"force RMS {m.force_rms_N:.4g} N")
        print(format_train_panel(panel))
        for label, path in (("timeseries", timeseries), ("plot", plot)):
            if path is not None:
                print(f"{label}: {path}")
    if res.status != "ok":
        print(f"gearstudy: not converged: {res.message}", file=sys.stderr)
    return _exit_status(res)


def _train_case_figure(system, res, phase, path: Path) -> None:
    """The three-panel case figure, one row per mesh (as the train study's figure-case stage draws it)."""
    from gearstudy import plots
    from gearstudy.gearbox.train import group_meshes
    from gearstudy.stages.train import case_tables

    tables = case_tables(system, res, phase)
    title = (f"{system.train.source}: {res.motion}, "
             + ", ".join(f"{label} {regime}" for label, regime in group_meshes((m.name, m.regime) for m in res.meshes))
             + (f" (Poincaré phase {phase:g} T0)" if phase else ""))
    meshes = tables["meshes"][tables["meshes"]["mesh"].isin(system.train.figure_meshes())]
    fig = plots.train_case(tables["timeseries"], tables["spectrum"], tables["poincare"], meshes, title=title)
    plots.save(fig, path.with_suffix(""), formats=(path.suffix.lstrip(".").lower(),))


def cmd_sweep(args) -> int:
    from gearstudy.analysis.bifurcation import sweep
    from gearstudy.core.io import write_table

    out = _output_path(args.out, "--out", TABLE_SUFFIXES)
    if not (args.points >= 2):
        raise InputError(f"--points = {args.points}: allowed >= 2")
    if not args.start < args.stop:
        raise InputError(f"--from {args.start:g} must be smaller than --to {args.stop:g}")
    values = np.linspace(args.start, args.stop, args.points)
    system = _train(args) if args.train else _pair(args)
    with progress_bar(f"sweep {args.param}") as progress:
        df = sweep(system, args.param, values, args.direction, progress=progress, **_solver_options(args))
    write_table(df, out)
    print(args.out)
    return 0


def cmd_continue(args) -> int:
    from gearstudy.analysis.continuation import continue_study, to_json

    system = _train(args) if args.train else _pair(args)
    param = "backlash_m" if args.param == "backlash" and not args.train else args.param
    branches, events = continue_study(system, param, args.start, args.stop, seed_points=args.seeds,
                                      max_period=args.max_period, **_solver_options(args))
    out = to_json(param, branches, events, train=bool(args.train))
    if args.json:
        print(json.dumps(_jsonable(out), allow_nan=False))
    else:
        for br in out["branches"]:
            stable = sum(p["stable"] for p in br["points"])
            print(f"branch {br['id']}: period {br['period']}, {len(br['points'])} points ({stable} stable)")
        for ev in out["bifurcations"]:
            print(f"{ev['type']} on branch {ev['branch']} at {out['param']} = {ev[out['param']]:.10g} "
                  f"(± {ev['tolerance']:.2g})")
    return 0


def cmd_nondim(args) -> int:
    from gearstudy.gearbox.nondim import DESCRIPTIONS, dimensionless

    if args.train:
        raise InputError("--train: the dimensionless form is the pair's (a single mesh); use gearstudy case --train")
    pair, given = _dimensionless_pair(args)
    if pair is None:
        pair = _pair(args)
    out = dimensionless(pair)
    out["free_shafts"] = pair.free_shafts
    notes = []
    if not pair.free_shafts:
        notes.append("grounded shafts: these numbers describe the mesh alone (kt1, kt2 > 0 add modes); "
                     "the equation x'' + 2ζx' + f(x) = F + εΩ² sin(Ωτ + φ) holds for kt1 = kt2 = ct1 = ct2 = 0")
    if pair.backlash_m == 0:
        notes.append("b = 0: F and ε (scaled by b) are infinite")
    out["note"] = "; ".join(notes)
    if given:
        out["parameters"] = {k: getattr(pair, k) for k in ("cm", "backlash_m", "er", "speed_rpm", "kt1", "kt2",
                                                           "ct1", "ct2")}
        out["parameters"]["mesh_hz"] = pair.mesh_hz
    if args.json:
        print(json.dumps(_jsonable(out), allow_nan=False))
        return 0
    labels = {**DESCRIPTIONS, "omega_n_rad_s": "mesh natural frequency ω_n = √(k_m/m_e) (rad/s)",
              "effective_mass_kg": "effective mass m_e, 1/m_e = rb1²/I1 + rb2²/I2 (kg)",
              "mean_mesh_force_N": "mean mesh force F_m = m_e (rb1 T1/I1 + rb2 T2/I2) (N)"}
    for key, label in labels.items():
        print(f"{key:<18} {out[key]:<12.6g} {label}")
    for key, value in out.get("parameters", {}).items():
        print(f"{key:<18} {value:<12.6g} (physical)")
    if out["note"]:
        print(f"note: {out['note']}")
    return 0


def cmd_dictionary(args) -> int:
    from gearstudy.config.dictionary import data_dictionary_markdown
    from gearstudy.core.io import write_text

    text = data_dictionary_markdown()
    if args.out is None:
        sys.stdout.write(text)
    else:
        write_text(text, _output_path(args.out, "--out", (".md",)))
        print(args.out)
    return 0


def cmd_stage(args) -> int:
    from gearstudy.stages.run import run_stage

    inputs, outputs = {}, {}
    for key, *paths in args.input:
        inputs.setdefault(key, []).extend(paths)
    for key, *paths in args.output:
        outputs.setdefault(key, []).extend(paths)
    if not (args.out or outputs):
        raise InputError("stage: give the outputs as --output KEY PATH ... (or --out PATH ...)")
    run_stage(args.stage, args.config, args.out or [p for ps in outputs.values() for p in ps], chunk=args.chunk,
                    name=args.name, inputs=inputs, outputs=outputs, template=args.template, style=args.style)
    return 0


def _parameter_help() -> str:
    """Every parameter key with unit, default, allowed range and source (from params.SPEC)."""
    from gearstudy.core.checks import range_text
    from gearstudy.gearbox.params import MESH_DAMPING, SPEC

    lines = ["parameters (--set KEY=VALUE; SI units):",
             f"  {'KEY':<14}{'unit':<11}{'default':<10}{'allowed':<22}description (source)"]
    for key, (default, unit, text, source, lower, inclusive, *upper) in SPEC.items():
        allowed = range_text(lower, inclusive, *upper) if key != "km_var" else ">= 0 and < 1/(ε − 1)"
        lines.append(f"  {key:<14}{unit:<11}{default:<10g}{allowed:<22}{text} ({source})")
    lines.append(f"  {'mesh_damping':<14}{'-':<11}{'always':<10}{' | '.join(MESH_DAMPING):<22}"
                 "mesh damping law: always (eq. (6)) or only in contact (assumption)")
    return "\n".join(lines)


@functools.cache
def _parser() -> argparse.ArgumentParser:
    """The command line's parser, built once a process (an in-process caller runs main() many times;
    building it costs milliseconds of argparse and gettext)."""
    from gearstudy import __version__

    parser = _Parser(prog="gearstudy", description=plain_text(__doc__),
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"gearstudy {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    epilog = _parameter_help()

    def pair_options(p):
        p.add_argument("--backlash", type=float, help="backlash b (m), half-width of the dead zone")
        p.add_argument("--speed-rpm", type=float, help="input speed n1 (rpm); default 1500 (assumption)")
        p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                       help="override a parameter by the paper's symbol (the keys are listed below)")
        p.add_argument("--mesh-damping", choices=("always", "contact"))
        p.add_argument("--train", metavar="FILE.yaml", help="a gear train file instead of the pair (docs/trains.md): "
                       "--set then takes <mesh>.<key>=VALUE, <body>.inertia=VALUE and <body>.torque=VALUE")
        p.add_argument("--config", metavar="PAIR.yaml", help="the pair's parameters from a file (keys as --set takes "
                       "them: backlash_m: 3.2e-5, speed_rpm: 240, ...); --set and the options override it")

    def solver_options(p):
        from gearstudy.dynamics.solver import SolverOptions

        g = p.add_argument_group("solver options (default: SolverOptions)")
        for f in dataclasses.fields(SolverOptions):
            flag = "--" + f.name.replace("_", "-")
            if f.type in (bool, "bool"):
                g.add_argument(flag, dest=f.name, action=argparse.BooleanOptionalAction, default=None,
                               help=f"{SOLVER_HELP[f.name]} (default {'on' if f.default else 'off'})")
            else:
                kind = count if f.type in (int, "int", "int | None") else float
                default = "all" if f.default is None else f"{f.default:g}"
                g.add_argument(flag, dest=f.name, type=kind, default=None,
                               metavar="N" if kind is count else "FLOAT",
                               help=f"{SOLVER_HELP[f.name]} (default {default})")

    def dimensionless_option(p, what):
        p.add_argument("--dimensionless", metavar="ZETA,F,EPS,OMEGA",
                       help=f"{what}: the free-shaft pair (kt = ct = 0) with mesh damping ratio ζ, mean load "
                            "F = F_m/(k_m b), excitation ε = e_r/b and frequency ratio Ω = ω/ω_n "
                            "(gearstudy.gearbox.nondim.from_dimensionless; sets cm, backlash, er, speed; inertias, radii, "
                            "k_m, torques from the other options)")

    p = sub.add_parser("case", help="simulate one case and print its steady state", epilog=epilog,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    pair_options(p)
    dimensionless_option(p, "set up a published case")
    p.add_argument("--x0", metavar="X", help="start state at t = 0, as many numbers as the model's state "
                   "(grounded: θ1 θ2 θ̇1 θ̇2 in rad, rad/s; free shafts: y θ̇1 θ̇2; also ct1 = ct2 = 0: y ẏ, "
                   "y = rb1 θ1 − rb2 θ2 in m); default the static equilibrium of the mean load")
    p.add_argument("--poincare-phase", type=float, metavar="PHASE",
                   help="Poincaré section t = (j + PHASE)·T, PHASE in [0, 1) on the sample grid (k/samples per "
                        "period); default 0 (the stroboscopic points)")
    p.add_argument("--json", action="store_true", help="print one JSON object (docs/data_dictionary.md)")
    p.add_argument("--timeseries", metavar="FILE.csv",
                   help="write the steady window, one row per sample: t_s, theta1_rad, theta2_rad, dtheta1_rad_s, "
                        "dtheta2_rad_s, dte_m, dte_rate_m_s, mesh_force_N, contact_state (.csv or .parquet)")
    p.add_argument("--plot", metavar="FILE.png|FILE.svg",
                   help="write the three-panel case figure (time history, spectrum, phase diagram with the "
                        "Poincaré points) as in the paper's Figs. 2–4 (.png, .svg or .pdf)")
    solver_options(p)
    p.set_defaults(func=cmd_case)

    p = sub.add_parser("sweep", help="bifurcation sweep with continuation", epilog=epilog,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    pair_options(p)
    p.add_argument("--param", required=True, help="pair: backlash_m, cm, speed_rpm, damping_scale; train: speed_rpm, "
                   "<mesh>.<key>, <body>.inertia, <body>.torque")
    p.add_argument("--from", dest="start", type=float, required=True)
    p.add_argument("--to", dest="stop", type=float, required=True)
    p.add_argument("--points", type=count, required=True, help="points per direction (a whole number, 1e3 allowed)")
    p.add_argument("--direction", default="both", choices=("up", "down", "both"))
    p.add_argument("--out", required=True, help="output table (.parquet or .csv; lists as JSON arrays in CSV)")
    solver_options(p)
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("continue", help="periodic-orbit continuation: stable and unstable branches, folds, "
                       "period doublings, Neimark-Sacker points, grazing", epilog=epilog,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    pair_options(p)
    from gearstudy.analysis.continuation import CONTINUATION_PARAMS
    p.add_argument("--param", required=True, help="pair: " + ", ".join(CONTINUATION_PARAMS) + "; train: speed_rpm, "
                   "<mesh>.<key>, <body>.inertia, <body>.torque")
    p.add_argument("--from", dest="start", type=float, required=True)
    p.add_argument("--to", dest="stop", type=float, required=True)
    p.add_argument("--seeds", type=count, default=6, help="parameter values seeded by brute-force sweeps (>= 1; "
                   "default 6)")
    p.add_argument("--max-period", type=count, default=4, help="longest orbit period followed (1 to 16; default 4)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    solver_options(p)
    p.set_defaults(func=cmd_continue)

    p = sub.add_parser("nondim", help="the pair's dimensionless form (ζ, F, ε, Ω, ω_n, m_e, F_m), or with "
                       "--dimensionless the physical parameters of a dimensionless case", epilog=epilog,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    pair_options(p)
    dimensionless_option(p, "the other way round")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=cmd_nondim)

    p = sub.add_parser("dictionary", help="the data dictionary (every output column and JSON key) as Markdown")
    p.add_argument("--out", default=None, help="write it here (e.g. docs/data_dictionary.md) instead of stdout")
    p.set_defaults(func=cmd_dictionary)

    p = sub.add_parser("warm", help="compile the numba kernels into numba's on-disk cache (the pipeline's first job)")
    p.add_argument("--no-ramp", action="store_true",
                   help="leave out the torque-ramp driver of the turbulent runs (a study without them)")
    p.set_defaults(func=lambda args: __import__("gearstudy.warm", fromlist=["main"]).main(
        ["--no-ramp"] if args.no_ramp else []))

    p = sub.add_parser("stage", help="one workflow stage driven by a config file (used by Snakemake)")
    p.add_argument("stage")
    p.add_argument("--config", required=True)
    p.add_argument("--out", nargs="+", default=None, help="output files, in the stage's order (prefer --output)")
    p.add_argument("--output", nargs="+", action="append", default=[], metavar=("KEY", "PATH"),
                   help="named outputs: --output KEY PATH [PATH ...] (repeatable; the rule's named outputs)")
    p.add_argument("--chunk", type=int, default=None, help="chunk index (grid, speed)")
    p.add_argument("--name", default=None, help="figure case or bifurcation parameter")
    p.add_argument("--input", nargs="+", action="append", default=[], metavar=("KEY", "PATH"),
                   help="named upstream files: --input KEY PATH [PATH ...] (repeatable; the rule's named inputs)")
    p.add_argument("--template", default=None, help="report template (report stage)")
    p.add_argument("--style", default=None, help="report stylesheet (report stage)")
    p.set_defaults(func=cmd_stage)
    return parser


def main(argv=None) -> int:
    """Run the ``gearstudy`` command line: parse the arguments and run the subcommand.

    Subcommands: ``case``, ``sweep``, ``continue``, ``nondim``, ``dictionary``, ``warm`` and
    ``stage`` (``gearstudy COMMAND --help``). Option values may be negative numbers
    (``--backlash -1e-5``), and ``--x0`` and ``--dimensionless`` take several numbers;
    ``--param backlash`` means ``backlash_m``.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0 ok (or the subcommand's own status), 2 bad input (an
        :class:`~gearstudy.core.errors.InputError` or a file that cannot be read or written: one
        line ``gearstudy: error: …`` on stderr), 3 numerical failure (LinAlgError,
        FloatingPointError, OverflowError, ZeroDivisionError). A usage error exits with status 2
        (SystemExit); anything else is a bug and raises, with its traceback.
    """
    args = _parser().parse_args(_join_values(list(sys.argv[1:] if argv is None else argv)))
    if getattr(args, "param", None) == "backlash":
        args.param = "backlash_m"
    try:
        return args.func(args)
    except KeyboardInterrupt:  # every output is written atomically: nothing half-written is left
        print("gearstudy: interrupted", file=sys.stderr)
        return INTERRUPTED
    except BrokenPipeError:  # the reader went away (`gearstudy case | head -1`): not an error of ours
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - Python flushes stdout at exit
        return OK
    except InputError as exc:  # bad input: one line naming the key; anything else is a bug and shows its traceback
        print(f"gearstudy: error: {exc}", file=sys.stderr)
        return BAD_INPUT
    except OSError as exc:  # a file that cannot be read or written
        print(f"gearstudy: error: {exc}", file=sys.stderr)
        return BAD_INPUT
    except (np.linalg.LinAlgError, FloatingPointError, OverflowError, ZeroDivisionError, ArithmeticError) as exc:
        print(f"gearstudy: error: numerical failure: {exc}", file=sys.stderr)
        return NUMERICAL_FAILURE


if __name__ == "__main__":
    sys.exit(main())
