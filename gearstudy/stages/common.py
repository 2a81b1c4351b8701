"""What every study's stages share: their files, their outputs, their progress, and the one path
a family of cases takes (chunk → vary → simulate → rows → write).

A stage reads exactly the files its rule declares (``--input KEY PATH…``, :func:`files`) and writes
its declared outputs (``--output KEY PATH…``, :func:`named_outputs`) atomically
(:mod:`gearstudy.core.io`).
"""
from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from gearstudy.core.errors import InputError


def progress(label: str, every: int = 20):
    """A progress printer for a run of cases.

    ``report(done, total)``: a line ``label: done/total done, rate /s, ETA`` on stderr, about
    ``every`` times over a run (the one progress printer of the stages).

    Parameters
    ----------
    label : str
        Starts each line.
    every : int
        About how many lines over a run.

    Returns
    -------
    callable
        ``report(done, total)``.
    """
    start = time.perf_counter()

    def report(done: int, total: int) -> None:
        if done == total or done % max(1, total // every) == 0:
            elapsed = time.perf_counter() - start
            rate = done / elapsed if elapsed > 0 else math.inf
            eta = (total - done) / rate if rate > 0 and math.isfinite(rate) else math.nan
            print(f"{label}: {done}/{total} done, {rate:.3g} /s, ETA {eta:.0f} s", file=sys.stderr, flush=True)
    return report


def files(inputs: dict, key: str, count: int | None = None) -> list[Path]:
    """The files given as ``--input KEY …``; ``count`` checks how many (one per config entry).

    Parameters
    ----------
    inputs : dict
        ``{key: [paths]}``: the rule's named inputs.
    key : str
        The input wanted.
    count : int, optional
        How many files it must have.

    Returns
    -------
    list of pathlib.Path
        Its files.

    Raises
    ------
    InputError
        ``key`` not given, or not ``count`` files.
    """
    if key not in inputs:
        raise InputError(f"missing input {key!r} (give it as --input {key} PATH ...)")
    paths = [Path(p) for p in inputs[key]]
    if count is not None and len(paths) != count:
        raise InputError(f"input {key!r}: expected {count} files, got {len(paths)}")
    return paths


def file(inputs: dict, key: str) -> Path:
    """The one file given as ``--input KEY PATH``.

    Parameters
    ----------
    inputs : dict
        ``{key: [paths]}``: the rule's named inputs.
    key : str
        The input wanted.

    Returns
    -------
    pathlib.Path
        Its file.

    Raises
    ------
    InputError
        ``key`` not given, or not exactly one file.
    """
    return files(inputs, key, 1)[0]


def named_outputs(out, job_outputs: dict | None, names) -> dict[str, list[Path]]:
    """The outputs of a stage, by product name.

    The outputs of a stage that writes several products, by name: the rule's ``--output KEY
    PATH…`` (``job_outputs``), or (a call from Python) a list with one path per name in order.

    Parameters
    ----------
    out : list of path
        The outputs in order (used without ``job_outputs``; an equal number of paths per name).
    job_outputs : dict or None
        ``{key: [paths]}``: the rule's named outputs.
    names : sequence of str
        The products, in order.

    Returns
    -------
    dict
        ``{name: [paths]}``.

    Raises
    ------
    InputError
        Named outputs missing or unknown, or a number of paths that is not a multiple of the
        products.
    """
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


def frame(rows: list[dict], keys, columns) -> pd.DataFrame:
    """Rows as a sorted table with given columns.

    Rows as a table sorted by ``keys`` (stable), with every column of ``columns`` present
    (an empty run still writes a table with its columns).

    Parameters
    ----------
    rows : list of dict
        The rows.
    keys : sequence of str
        Sort keys (those present).
    columns : sequence of str
        Columns the table must have (added empty where missing).

    Returns
    -------
    pandas.DataFrame
        The table, index reset.
    """
    df = pd.DataFrame(rows, columns=None if rows else columns)
    for c in columns:
        if c not in df.columns:
            df[c] = pd.Series(dtype=object)
    return df.sort_values([k for k in keys if k in df.columns], kind="stable").reset_index(drop=True)


def chunk_of(values, chunk: int, size: int):
    """Entries [chunk·size, (chunk+1)·size) of ``values``: one job's share of an axis.

    Parameters
    ----------
    values : sequence
        The axis.
    chunk : int
        The job's chunk index.
    size : int
        Entries per chunk.

    Returns
    -------
    sequence
        The slice (shorter, or empty, at the end).
    """
    return values[chunk * size:(chunk + 1) * size]


def simulate_cases(cases, options, rows_of, label: str) -> list[dict]:
    """Simulate a family of independent cases and tabulate them.

    The one path of a family of independent cases: each ``(system, labels)`` of ``cases`` is
    simulated with ``options`` (a dict of :class:`~gearstudy.dynamics.solver.SolverOptions` fields)
    and turned into rows by ``rows_of(system, result, **labels)`` (one row for a pair, one per mesh
    for a train), with a progress line about 20 times.

    Parameters
    ----------
    cases : iterable of tuple
        ``(system, labels)``: a pair or train and the labels (dict) of its rows.
    options : dict
        :class:`~gearstudy.dynamics.solver.SolverOptions` fields.
    rows_of : callable
        ``rows_of(system, result, **labels)`` → list of dict (e.g.
        :func:`gearstudy.analysis.rows.pair_rows`, :func:`gearstudy.analysis.rows.train_rows`).
    label : str
        Of the progress lines.

    Returns
    -------
    list of dict
        The rows of every case, in order.
    """
    from gearstudy.dynamics.solver import simulate

    cases = list(cases)
    report = progress(label)
    rows = []
    for done, (system, labels) in enumerate(cases, 1):
        rows += rows_of(system, simulate(system, **options), **labels)
        report(done, len(cases))
    return rows


def figure_targets(config, out, outputs, registry) -> tuple[dict, dict]:
    """The files and formats of the figures one figures job draws.

    ({name: base path}, {name: [formats]}) of the figures one figures job draws: the named
    outputs ``--output NAME PATH.svg PATH.png`` (a group of gearstudy.config.layout.FIGURE_GROUPS),
    or a list of paths from Python. Every name must be in ``registry``.

    Parameters
    ----------
    config : dict
        The study's config.
    out : list of path
        The figure files (a call from Python: the stem names the figure).
    outputs : dict or None
        ``{name: [paths]}``: the rule's named outputs.
    registry : dict
        The figures of the study (:func:`gearstudy.config.study.figure_registry`).

    Returns
    -------
    tuple of dict
        ({name: base path}, {name: [formats]}).

    Raises
    ------
    InputError
        No figure, or one not in ``registry``.
    """
    targets: dict = {}
    pairs = ((name, map(Path, paths)) for name, paths in outputs.items()) if outputs else \
        ((Path(p).stem, [Path(p)]) for p in out)
    for name, paths in pairs:
        for path in paths:
            targets.setdefault(name, (path.with_suffix(""), []))[1].append(path.suffix.lstrip("."))
    unknown = sorted(set(targets) - set(registry))
    if unknown or not targets:
        raise InputError(f"figures: outputs {sorted(targets)} are not figures of the registry {sorted(registry)}")
    return {n: t[0] for n, t in targets.items()}, {n: t[1] for n, t in targets.items()}


def draw_figures(registry: dict, by_name: dict, formats: dict, draw: dict) -> list[Path]:
    """Draw and save the figures of ``registry`` named in ``by_name`` (``draw[kind](subject)``).

    Parameters
    ----------
    registry : dict
        ``{name: {"kind", "subject"}}``: the figures of the study.
    by_name : dict
        ``{name: base path}`` (:func:`figure_targets`).
    formats : dict
        ``{name: [formats]}``.
    draw : dict
        ``{kind: callable(subject) -> Figure}``.

    Returns
    -------
    list of pathlib.Path
        The files written (:func:`gearstudy.plots.save`).
    """
    from gearstudy import plots  # matplotlib: only the figures jobs pay for it

    made = []
    for name, spec in registry.items():
        if name in by_name:
            made.extend(plots.save(draw[spec["kind"]](spec["subject"]), by_name[name], formats=formats[name]))
    return made


def plain(obj):
    """numpy scalars and arrays as JSON numbers and lists.

    Parameters
    ----------
    obj : object
        Nested dicts, lists, tuples, arrays and scalars.

    Returns
    -------
    object
        The same with str keys, lists for sequences and arrays, and Python bool, int, float.
    """
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple, np.ndarray)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    return obj
