"""Loading the files the report reads: tables, claims, provenance, resolved config, figures.

The pipeline passes every file explicitly (:class:`ReportInputs`, built from the `report` rule's
declared inputs); :meth:`ReportInputs.from_results_dir` finds the same files in a results
directory of the usual layout, for use by hand. Nothing here runs the solver.
"""
from __future__ import annotations

import base64
import json
import re
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd
import yaml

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
# the arrays of one figure case: results/figure_cases/<slug>_<kind>.parquet
ARRAY_COLUMNS = {
    "timeseries": ("t_s", "dte_m", "dte_rate_m_s"),
    "spectrum": ("freq_hz", "order", "amp_m"),
    "poincare": ("dte_m", "dte_rate_m_s"),
    "convergence": ("t_s", "residual_m"),
}
SWEEP_ORDER = ("backlash_m", "cm", "speed_rpm")


@dataclass(frozen=True)
class ReportInputs:
    """The files the report reads.

    Every file the report reads, by name (the names of :meth:`gearstudy.config.layout.Layout.report_inputs`).
    ``sweeps``: ``<name>.parquet`` per bifurcation sweep; ``arrays``: ``<slug>_<kind>.parquet`` per
    figure case; ``figures``: ``<name>.svg|png``.

    A study may switch the grid, speed, sweeps, claims, km_var and literature sections off: only
    ``figure_cases``, ``provenance`` and ``config`` are required (REQUIRED).

    Attributes
    ----------
    cases : pathlib.Path or None
        ``cases.parquet``: the backlash × damping grid.
    figure_cases : pathlib.Path
        ``figure_cases.parquet``: one row per figure case with the verification columns.
    claims : pathlib.Path or None
        ``claims.json``.
    provenance : pathlib.Path
        ``provenance.json``.
    config : pathlib.Path
        ``config.resolved.yaml``.
    speed : pathlib.Path or None
        ``speed.parquet``: the speed grid.
    sweeps : tuple of pathlib.Path
        ``<name>.parquet`` per bifurcation sweep.
    arrays : tuple of pathlib.Path
        ``<slug>_<kind>.parquet`` per figure case (timeseries, spectrum, poincare, convergence).
    figures : tuple of pathlib.Path
        ``<name>.svg|png``.
    km_var : pathlib.Path or None
        ``km_var_cases.parquet``.
    literature : tuple of pathlib.Path
        ``omega.parquet``, ``portrait_timeseries.parquet``, ``portrait_poincare.parquet``.
    literature_km_var : pathlib.Path or None
        The km_var speed sweeps of the literature study.
    branches, bifurcations : pathlib.Path or None
        ``continuation/branches.parquet``, ``continuation/bifurcations.parquet``.
    atlas : pathlib.Path or None
        The regime atlas.
    literature_branches, literature_bifurcations, literature_basins : pathlib.Path or None
        The literature pair's continuation tables and basins.
    envelope : tuple of pathlib.Path
        ``envelope/…``: tables and figures of the envelope study (issue 21).
    sanity : pathlib.Path or None
        ``sanity.json`` (stage `sanity`): the pair's modes and resonances.
    """

    cases: Path | None
    figure_cases: Path
    claims: Path | None
    provenance: Path
    config: Path
    speed: Path | None = None
    sweeps: tuple[Path, ...] = ()
    arrays: tuple[Path, ...] = ()
    figures: tuple[Path, ...] = field(default=())
    km_var: Path | None = None
    literature: tuple[Path, ...] = ()   # omega.parquet, portrait_timeseries.parquet, portrait_poincare.parquet
    literature_km_var: Path | None = None
    branches: Path | None = None        # continuation/branches.parquet
    bifurcations: Path | None = None    # continuation/bifurcations.parquet
    atlas: Path | None = None
    literature_branches: Path | None = None
    literature_bifurcations: Path | None = None
    literature_basins: Path | None = None
    envelope: tuple[Path, ...] = ()    # envelope/…: tables and figures of the envelope study (issue 21)
    sanity: Path | None = None          # sanity.json (stage `sanity`): the pair's modes and resonances

    # a study may switch the grid, speed, sweeps, claims, km_var and literature sections off
    REQUIRED = ("figure_cases", "provenance", "config")
    SINGLE = ("cases", "figure_cases", "claims", "provenance", "config", "speed", "km_var", "literature_km_var",
              "branches", "bifurcations", "atlas", "literature_branches", "literature_bifurcations",
              "literature_basins", "sanity")
    MANY = ("sweeps", "figures", "literature", "envelope")

    @classmethod
    def from_named(cls, named: dict) -> "ReportInputs":
        """The inputs from named lists of paths.

        From {name: [paths]} (the `report` rule's named inputs, or a layout's); the figure-case
        arrays come as one list per kind (timeseries, spectrum, ...) or as ``arrays``.

        Parameters
        ----------
        named : dict
            Input name → list of paths (a name of SINGLE: at most one).

        Returns
        -------
        ReportInputs
            The inputs.

        Raises
        ------
        ValueError
            An unknown input name, or more than one file for a single input.
        """
        from gearstudy.config.layout import ARRAY_KINDS

        def one(key):
            paths = list(named.get(key) or ())
            if len(paths) > 1:
                raise ValueError(f"report input {key!r}: expected one file, got {len(paths)}")
            return Path(paths[0]) if paths else None

        unknown = set(named) - set(cls.SINGLE) - set(cls.MANY) - set(ARRAY_KINDS) - {"arrays"}
        if unknown:
            raise ValueError(f"unknown report inputs {sorted(unknown)}")
        arrays = [Path(p) for key in ("arrays", *ARRAY_KINDS) for p in named.get(key) or ()]
        return cls(**{k: one(k) for k in cls.SINGLE}, **{k: tuple(map(Path, named.get(k) or ())) for k in cls.MANY},
                   arrays=tuple(arrays))

    @classmethod
    def from_results_dir(cls, results_dir) -> "ReportInputs":
        """The inputs found in a results directory.

        The files of a results directory in the pipeline's layout (:mod:`gearstudy.config.layout`, for
        the study of its config.resolved.yaml; optional files only if present).

        Parameters
        ----------
        results_dir : str or path
            The results directory (with ``config.resolved.yaml``).

        Returns
        -------
        ReportInputs
            The inputs; required files are named even when missing (:meth:`check` says so).

        Raises
        ------
        FileNotFoundError
            No ``config.resolved.yaml`` in ``results_dir``.
        """
        from gearstudy.config.layout import Layout
        from gearstudy.config.study import normalize_numbers

        res = Path(results_dir)
        config = normalize_numbers(yaml.safe_load((res / "config.resolved.yaml").read_text(encoding="utf-8")) or {})
        sanity = res / "sanity.json"  # the contact resonances (how many frequency responses), if written
        resonances = (json.loads(sanity.read_text(encoding="utf-8"))["resonance_speeds_rpm"]
                      if sanity.is_file() else None)
        named = Layout(config, results=str(res), resonance_speeds=resonances).report_inputs(every=True)
        named = {k: [p for p in v if k in cls.REQUIRED or Path(p).is_file()] for k, v in named.items()}
        return cls.from_named(named)

    def check(self) -> None:
        """Check that the required files exist.

        Raises
        ------
        FileNotFoundError
            Naming the required files (REQUIRED) that are missing.
        """
        missing = [str(getattr(self, k)) for k in self.REQUIRED if not Path(getattr(self, k)).is_file()]
        if missing:
            raise FileNotFoundError(f"report inputs missing: {', '.join(missing)}")


def read_table(path: Path, columns, what: str) -> pd.DataFrame:
    """A parquet table with the columns the report reads.

    Parameters
    ----------
    path : pathlib.Path
        The parquet file.
    columns : iterable of str
        Columns it must have.
    what : str
        What the table is, for the error message.

    Returns
    -------
    pandas.DataFrame
        The table.

    Raises
    ------
    ValueError
        Naming the missing columns.
    """
    df = pd.read_parquet(path)
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ValueError(f"{path}: {what} is missing columns {missing}")
    return df


def load_results(inputs) -> dict:
    """Read every file the report uses.

    Read every file the report uses (``inputs``: :class:`ReportInputs` or a results directory).
    Raises FileNotFoundError naming the required files that are missing; optional files (speed,
    sweeps, arrays, figures) may be absent.

    Parameters
    ----------
    inputs : ReportInputs or path
        The files, or a results directory.

    Returns
    -------
    dict
        ``cases``, ``figure_cases``, ``speed``, ``km_var``, ``literature_km_var`` (DataFrames or
        None), ``claims`` (list), ``literature`` ({stem: DataFrame}), ``provenance``, ``config``,
        ``sanity`` (dicts), ``orbits``, ``lit_orbits`` (:func:`load_orbits`), ``atlas``,
        ``lit_basins``, ``envelope`` (:func:`load_envelope`), ``sweeps`` ({name: DataFrame}, in
        SWEEP_ORDER), ``arrays`` ({slug: {kind: DataFrame or None}}) and ``figures``
        ({name: {ext: path}}).

    Raises
    ------
    FileNotFoundError
        A required file is missing.
    ValueError
        A table without its columns (CASE_COLUMNS, FIGURE_CASE_COLUMNS, SWEEP_COLUMNS,
        ARRAY_COLUMNS), claims that are not a list, or only one of the two continuation tables.
    """
    if not isinstance(inputs, ReportInputs):
        inputs = ReportInputs.from_results_dir(inputs)
    inputs.check()
    out = {
        "cases": read_table(Path(inputs.cases), CASE_COLUMNS, "the case grid") if inputs.cases else None,
        "figure_cases": read_table(Path(inputs.figure_cases), FIGURE_CASE_COLUMNS, "the figure cases"),
        "speed": read_table(Path(inputs.speed), CASE_COLUMNS, "the speed grid") if inputs.speed else None,
        "claims": json.loads(Path(inputs.claims).read_text(encoding="utf-8")) if inputs.claims else [],
        "km_var": read_table(Path(inputs.km_var), CASE_COLUMNS + ("km_var", "figure"), "the km_var cases")
        if inputs.km_var else None,
        "literature": {Path(p).stem: pd.read_parquet(p) for p in inputs.literature},
        "literature_km_var": read_table(Path(inputs.literature_km_var), CASE_COLUMNS + ("km_var",),
                                         "the km_var speed sweeps") if inputs.literature_km_var else None,
        "provenance": json.loads(Path(inputs.provenance).read_text(encoding="utf-8")),
        "config": yaml.safe_load(Path(inputs.config).read_text(encoding="utf-8")) or {},
        "orbits": load_orbits(inputs.branches, inputs.bifurcations),
        "atlas": pd.read_parquet(inputs.atlas) if inputs.atlas else None,
        "lit_orbits": load_orbits(inputs.literature_branches, inputs.literature_bifurcations),
        "sanity": json.loads(Path(inputs.sanity).read_text(encoding="utf-8")) if inputs.sanity else None,
        "lit_basins": pd.read_parquet(inputs.literature_basins) if inputs.literature_basins else None,
        "envelope": load_envelope(inputs.envelope),
        "sweeps": {},
        "arrays": {},
        "figures": {},
    }
    if not isinstance(out["claims"], list):
        raise ValueError(f"{inputs.claims}: expected a list of claims")
    sweeps = {Path(p).stem: Path(p) for p in inputs.sweeps}
    for name in [n for n in SWEEP_ORDER if n in sweeps] + sorted(n for n in sweeps if n not in SWEEP_ORDER):
        out["sweeps"][name] = read_table(sweeps[name], SWEEP_COLUMNS, f"sweep {name}")
    arrays = {Path(p).stem: Path(p) for p in inputs.arrays}
    for slug in (case_slug(r) for r in out["figure_cases"].itertuples(index=False)):
        out["arrays"][slug] = {kind: read_table(arrays[f"{slug}_{kind}"], cols, kind)
                               if f"{slug}_{kind}" in arrays else None
                               for kind, cols in ARRAY_COLUMNS.items()}
    for p in inputs.figures:
        p = Path(p)
        out["figures"].setdefault(p.stem, {})[p.suffix.lstrip(".")] = p
    return out


def load_envelope(paths) -> dict | None:
    """The envelope study's files by stem (tables read, figures as paths), or None.

    Parameters
    ----------
    paths : iterable of path
        The envelope study's files (``.parquet`` tables, figure files).

    Returns
    -------
    dict or None
        ``{"tables": {stem: DataFrame}, "figures": {stem: {ext: path}}}``; None for no files.
    """
    if not paths:
        return None
    out = {"tables": {}, "figures": {}}
    for p in map(Path, paths):
        if p.suffix == ".parquet":
            out["tables"][p.stem] = pd.read_parquet(p)
        else:
            out["figures"].setdefault(p.stem, {})[p.suffix.lstrip(".")] = p
    return out


def load_orbits(branches, bifurcations) -> dict | None:
    """{"branches": DataFrame, "bifurcations": DataFrame} from the two continuation tables, or None.

    Parameters
    ----------
    branches, bifurcations : path or None
        The two parquet tables.

    Returns
    -------
    dict or None
        None when neither is given.

    Raises
    ------
    ValueError
        Only one of the two is given.
    """
    if branches is None and bifurcations is None:
        return None
    if branches is None or bifurcations is None:
        raise ValueError("continuation tables: both branches and bifurcations are needed")
    return {"branches": pd.read_parquet(branches), "bifurcations": pd.read_parquet(bifurcations)}


def figure_number(label) -> int:
    """The first number in a figure label ("Fig. 3" → 3), 10⁶ if it has none (sorts last).

    Parameters
    ----------
    label : str
        A figure label.

    Returns
    -------
    int
        The number.
    """
    digits = re.findall(r"\d+", str(label))
    return int(digits[0]) if digits else 10**6


def case_slug(row) -> str:
    """File stem and section id of a figure case.

    File stem and section id of a figure case: its case_id (= the config figure name, e.g.
    "fig2", which names results/figure_cases/fig2_*.parquet and figures/fig2.svg).

    Parameters
    ----------
    row : namedtuple
        A figure-case row (``case_id``, ``figure``).

    Returns
    -------
    str
        The case_id if it is a valid slug, else one made from the figure label ("fig" + its
        number).
    """
    cid = str(getattr(row, "case_id", "") or "")
    return cid if re.fullmatch(r"[A-Za-z][\w-]*", cid) else _slug(row.figure)


def _slug(figure_label) -> str:
    digits = re.findall(r"\d+", str(figure_label))
    return "fig" + digits[0] if digits else re.sub(r"[^a-z0-9]+", "-", str(figure_label).lower()).strip("-")


def _data_uri(figures: dict, name: str, ext: str) -> str | None:
    p = figures.get(name, {}).get(ext)
    if p is not None and Path(p).is_file() and Path(p).stat().st_size > 0:
        mime = "image/svg+xml" if ext == "svg" else "image/png"
        return f"data:{mime};base64,{base64.b64encode(Path(p).read_bytes()).decode('ascii')}"
    return None


def embed_figure(figures: dict, name: str, alt: str) -> dict:
    """A figure as a data: URI for the report.

    Embed figure NAME (SVG preferred, PNG fallback) as a data: URI; a note if neither exists.
    ``print_src``: the PNG (the same figure file the pipeline wrote), which the PDF uses: WeasyPrint
    spends most of the report's time drawing dense SVG scatter plots path by path.

    Parameters
    ----------
    figures : dict
        ``{name: {ext: path}}`` (:func:`load_results`'s ``figures``).
    name : str
        The figure's name.
    alt : str
        Its alternative text.

    Returns
    -------
    dict
        ``name``, ``src`` (data: URI or None), ``print_src``, ``format`` (svg, png or None),
        ``alt``, ``missing`` and, when missing, ``note``.
    """
    for ext in ("svg", "png"):
        src = _data_uri(figures, name, ext)
        if src is not None:
            return {"name": name, "src": src, "format": ext, "alt": alt, "missing": False,
                    "print_src": _data_uri(figures, name, "png") if ext == "svg" else src}
    return {"name": name, "src": None, "print_src": None, "format": None, "alt": alt, "missing": True,
            "note": f"Figure not available: neither figures/{name}.svg nor figures/{name}.png exists."}
