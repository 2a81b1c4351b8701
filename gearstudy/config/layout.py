"""The results layout: every file a study writes, named in one place.

The Snakemake rules (``workflow/rules/*.smk``), the list of benchmark files the provenance reads
(:meth:`Layout.benchmarks`) and the report's inputs (:meth:`Layout.report_inputs`, used by the
`report` rule and by :meth:`gearstudy.report.ReportInputs.from_results_dir`) all come from here,
so a file is renamed or moved by editing one line.  Paths are strings under the study's output
directories (config key ``output``: ``results``, ``logs``, ``report``); a section's files live in a
folder named after the section (``continuation/``, ``bifurcation/``, ``literature/``, …), so a
study's own output directory must not repeat it (``config/literature.yaml`` writes to
``results/free_shaft``, not ``results/literature``, whose literature tables would be
``results/literature/literature/``).

A method with a wildcard argument returns a Snakemake pattern when called without it
(``layout.grid_chunk()`` → ``results/chunks/grid_{chunk}.parquet``).  Multi-file products are
dicts by name (``figure_case("fig2")["spectrum"]``), passed to the stages by name
(``--output spectrum PATH``), never by position or by recognising a file name.
"""
from __future__ import annotations

from gearstudy.config import study as study_config

ARRAY_KINDS = ("timeseries", "spectrum", "poincare", "convergence")
FIGURE_CASE_FILES = ARRAY_KINDS + ("row",)
LITERATURE_FILES = ("omega", "portrait_timeseries", "portrait_poincare")
ORBIT_TABLES = ("branches", "bifurcations")
TABLE_FORMATS = ("parquet", "csv")

# the figures stage is split into these jobs (one per family, each with only its own inputs),
# so the two cores share the drawing and a family starts as soon as its tables exist
FIGURE_GROUPS = {
    "cases": ("case", "convergence", "km_var_cases"),
    "maps": ("regime_map", "lle_map", "motion_map", "amplitude_vs_backlash", "speed_regimes",
             "train_regime_maps", "train_speed_regimes"),
    "orbits": ("bifurcation", "frequency_response", "regime_atlas", "train_bifurcation",
               "train_frequency_response", "train_atlas"),
    "literature": ("literature_omega", "literature_portrait", "literature_km_var", "literature_continuation",
                   "literature_basins"),
}
# the config sections each figure group reads (beside the shared ones): editing a sweep redraws
# the orbits family only
FIGURE_GROUP_SECTIONS = {
    "cases": ("figures", "km_var"),
    "maps": ("figures", "grid", "speed"),
    "orbits": ("figures", "bifurcation", "continuation", "atlas", "speed"),
    "literature": ("figures", "literature"),
}
# the report inputs (by name) each figure group reads
FIGURE_GROUP_INPUTS = {
    "cases": ("timeseries", "spectrum", "poincare", "convergence", "km_var"),
    "maps": ("cases", "speed"),
    "orbits": ("sweeps", "branches", "bifurcations", "atlas", "speed"),
    "literature": ("literature", "literature_km_var", "literature_branches", "literature_bifurcations",
                   "literature_basins"),
}


def figure_group(kind: str) -> str:
    """The figures job that draws a figure of registry kind ``kind``.

    Parameters
    ----------
    kind : str
        A kind of :func:`gearstudy.config.study.figure_registry`.

    Returns
    -------
    str
        A key of ``FIGURE_GROUPS``: cases, maps, orbits or literature.

    Raises
    ------
    KeyError
        A kind in no group (a bug: every kind the registry makes has one).
    """
    for group, kinds in FIGURE_GROUPS.items():
        if kind in kinds:
            return group
    raise KeyError(f"figure kind {kind!r} is in no group of gearstudy.config.layout.FIGURE_GROUPS")


class Layout:
    """The files of one study (``config``: the merged, validated config).

    Paths are strings under the study's output directories. A method with a wildcard argument
    returns the Snakemake pattern when called without it (``layout.grid_chunk()`` →
    ``results/chunks/grid_{chunk}.parquet``); multi-file products are dicts by name.

    Parameters
    ----------
    config : dict
        The merged, validated config.
    results : str, optional
        The results directory instead of the config's ``output.results`` (a results directory read by
        hand).
    resonance_speeds : list, optional
        The contact resonances if already known (results/sanity.json): not recomputed.

    Examples
    --------
    >>> from gearstudy.config import Layout, load_config
    >>> layout = Layout(load_config("config/config.yaml"))   # doctest: +SKIP
    >>> layout.figure_case("fig2")["spectrum"]                 # doctest: +SKIP
    'results/figure_cases/fig2_spectrum.parquet'
    """

    def __init__(self, config: dict, results: str | None = None, resonance_speeds: list | None = None):
        self.config = config
        self.resonance_speeds = resonance_speeds  # known already (results/sanity.json): not recomputed
        out = study_config.output_dirs(config)
        self.results = str(results).rstrip("/") if results is not None else out["results"]
        self.logs, self.report_dir = out["logs"], out["report"]
        self.train = study_config.is_train(config)
        self.figure_names = [f["name"] for f in config["figures"]]
        self.sweeps = list(study_config.sweeps(config))
        self.has_grid = bool(study_config.section(config, "grid"))
        self.has_speed = bool(study_config.section(config, "speed"))
        self.has_km_var = bool(study_config.section(config, "km_var"))
        self.literature = study_config.section(config, "literature")
        self.has_lit_km_var = bool(self.literature and self.literature.get("km_var"))
        self.lit_continuation = study_config.literature_continuation(config)
        self.has_lit_basins = bool(self.lit_continuation and self.lit_continuation.get("basins"))
        self.continuation_runs = list(study_config.continuation_runs(config))
        self.want_claims = study_config.claims_wanted(config)
        self.grid_chunks = range(study_config.grid_chunks(config))
        self.speed_chunks = range(study_config.speed_chunks(config))
        self.atlas_chunks = range(study_config.atlas_chunks(config))

    # ---------------------------------------------------------------- helpers
    def r(self, rel: str) -> str:
        """A path ``rel`` under the results directory."""
        return f"{self.results}/{rel}"

    def table(self, stem: str) -> dict[str, str]:
        """A table written as parquet and csv: {"parquet": …, "csv": …}.

        Parameters
        ----------
        stem : str
            The path under the results directory, without suffix.

        Returns
        -------
        dict of str to str
        """
        return {fmt: self.r(f"{stem}.{fmt}") for fmt in TABLE_FORMATS}

    def log(self, job: str) -> str:
        """The log file of a job: ``<logs>/<job>.log``."""
        return f"{self.logs}/{job}.log"

    def benchmark(self, job: str) -> str:
        """The Snakemake benchmark file of a job: ``<logs>/benchmarks/<job>.tsv``."""
        return f"{self.logs}/benchmarks/{job}.tsv"

    # ---------------------------------------------------------------- simulation products
    @property
    def numba_warm(self) -> str:
        """The marker of the numba warm-up job: ``<logs>/numba_warm.done``."""
        return f"{self.logs}/numba_warm.done"

    def grid_chunk(self, chunk="{chunk}") -> str:
        """One chunk of the backlash × damping grid (default: the pattern with ``{chunk}``)."""
        return self.r(f"chunks/grid_{chunk}.parquet")

    def speed_chunk(self, chunk="{chunk}") -> str:
        """One chunk of the speed cases (default: the pattern with ``{chunk}``)."""
        return self.r(f"chunks/speed_{chunk}.parquet")

    def atlas_chunk(self, chunk="{chunk}") -> str:
        """One chunk of the regime atlas (default: the pattern with ``{chunk}``)."""
        return self.r(f"chunks/atlas_{chunk}.parquet")

    def figure_case(self, fig="{fig}") -> dict[str, str]:
        """The files of one figure case by kind: timeseries, spectrum, poincare, convergence and row.

        Parameters
        ----------
        fig : str
            The figure case's name (default: the pattern with ``{fig}``).

        Returns
        -------
        dict of str to str
        """
        return {kind: self.r(f"figure_cases/{fig}_{kind}.parquet") for kind in FIGURE_CASE_FILES}

    def sweep(self, name="{sweep}") -> str:
        """The table of one bifurcation sweep, ``bifurcation/<name>.parquet`` (default: the pattern)."""
        return self.r(f"bifurcation/{name}.parquet")

    def continuation_chunk(self, run="{run}") -> dict[str, str]:
        """The branches and bifurcations tables of one continuation run (default: the pattern with ``{run}``)."""
        return {t: self.r(f"chunks/continuation_{run}_{t}.parquet") for t in ORBIT_TABLES}

    @property
    def km_var(self) -> str:
        """The table of the mesh-stiffness-wave cases."""
        return self.r("km_var_cases.parquet")

    def lit(self, name: str) -> str:
        """A table of the literature study, ``literature/<name>.parquet``."""
        return self.r(f"literature/{name}.parquet")

    @property
    def literature_files(self) -> dict[str, str]:
        """The literature study's tables by name (omega, portrait_timeseries, portrait_poincare)."""
        return {name: self.lit(name) for name in LITERATURE_FILES}

    @property
    def sanity(self) -> str:
        """The sanity panel of the study's pair and its contact resonances (JSON, stage `sanity`):
        the report reads these numbers instead of solving the eigenproblem while rendering."""
        return self.r("sanity.json")

    # ---------------------------------------------------------------- tables, figures, report
    @property
    def tables(self) -> dict[str, dict[str, str]]:
        """The merged case tables, each as {"parquet", "csv"}: figures, and cases (grid) and speed when on."""
        out = {"figures": self.table("figure_cases")}
        if self.has_grid:
            out["cases"] = self.table("cases")
        if self.has_speed:
            out["speed"] = self.table("speed")
        return out

    def orbit_tables(self, folder: str) -> dict[str, dict[str, str]]:
        """The branches and bifurcations tables of the continuation in ``folder``, each as {"parquet", "csv"}.

        Parameters
        ----------
        folder : str
            ``continuation`` or ``literature``.

        Returns
        -------
        dict of str to dict
        """
        return {t: self.table(f"{folder}/{t}") for t in ORBIT_TABLES}

    @property
    def claims(self) -> str:
        """The paper's claims (JSON)."""
        return self.r("claims.json")

    @property
    def atlas(self) -> dict[str, str]:
        """The regime atlas table, as {"parquet", "csv"}."""
        return self.table("atlas")

    @property
    def basins(self) -> dict[str, str]:
        """The literature study's basins table, as {"parquet", "csv"}."""
        return self.table("literature/basins")

    @property
    def resolved_config(self) -> str:
        """The config as the study ran it (YAML)."""
        return self.r("config.resolved.yaml")

    @property
    def provenance(self) -> str:
        """The provenance of the results (JSON)."""
        return self.r("provenance.json")

    def figure(self, name: str, ext: str = "svg") -> str:
        """One figure's file.

        Parameters
        ----------
        name : str
            The figure's base name (a key of :meth:`figure_registry`).
        ext : str
            ``svg`` (the HTML report's) or ``png`` (the PDF's).

        Returns
        -------
        str
        """
        return self.r(f"figures/{name}.{ext}")

    def figure_registry(self) -> dict[str, dict]:
        """The study's figures (:func:`gearstudy.config.study.figure_registry`), computed once."""
        if not hasattr(self, "_registry"):
            self._registry = study_config.figure_registry(self.config, self.resonance_speeds)
        return self._registry

    def figure_groups(self) -> dict[str, list[str]]:
        """{group: [figure names]} of the groups that have figures in this study."""
        out: dict[str, list[str]] = {}
        for name, spec in self.figure_registry().items():
            out.setdefault(figure_group(spec["kind"]), []).append(name)
        return out

    def figure_outputs(self, group: str) -> dict[str, list[str]]:
        """{figure name: [svg, png]} of one figures job."""
        return {name: [self.figure(name, ext) for ext in ("svg", "png")] for name in self.figure_groups()[group]}

    def figure_inputs(self, group: str) -> dict[str, list[str]]:
        """The named inputs of one figures job (the keys of FIGURE_GROUP_INPUTS[group] this study has)."""
        allowed = FIGURE_GROUP_INPUTS[group]
        return {k: v for k, v in self.report_inputs().items() if k in allowed and v}

    @property
    def report_html(self) -> str:
        """The HTML report."""
        return f"{self.report_dir}/report.html"

    @property
    def report_pdf(self) -> str:
        """The PDF report."""
        return f"{self.report_dir}/report.pdf"

    def report_inputs(self, every: bool = False) -> dict[str, list[str]]:
        """Every file the report reads, by name (lists: empty when the section is off).

        The keys are the fields of :class:`gearstudy.report.ReportInputs`.

        Parameters
        ----------
        every : bool
            Also the files of sections this config switches off (for a results directory read by hand,
            which keeps what exists).

        Returns
        -------
        dict of str to list of str
        """
        def on(flag):
            return bool(flag) or every

        cont = self.orbit_tables("continuation")
        lit_cont = self.orbit_tables("literature")
        return {
            "cases": [self.r("cases.parquet")] if on(self.has_grid) else [],
            "speed": [self.r("speed.parquet")] if on(self.has_speed) else [],
            "figure_cases": [self.r("figure_cases.parquet")],
            "claims": [self.claims] if on(self.want_claims) else [],
            "config": [self.resolved_config],
            "provenance": [self.provenance],
            "sanity": [self.sanity] if on(not self.train) else [],
            "sweeps": [self.sweep(s) for s in self.sweeps],
            "km_var": [self.km_var] if on(self.has_km_var) else [],
            "literature": list(self.literature_files.values()) if on(self.literature) else [],
            "literature_km_var": [self.lit("km_var_speed")] if on(self.has_lit_km_var) else [],
            "branches": [cont["branches"]["parquet"]] if on(self.continuation_runs) else [],
            "bifurcations": [cont["bifurcations"]["parquet"]] if on(self.continuation_runs) else [],
            "atlas": [self.atlas["parquet"]] if on(self.atlas_chunks) else [],
            "literature_branches": [lit_cont["branches"]["parquet"]] if on(self.lit_continuation) else [],
            "literature_bifurcations": [lit_cont["bifurcations"]["parquet"]] if on(self.lit_continuation) else [],
            "literature_basins": [self.basins["parquet"]] if on(self.has_lit_basins) else [],
            **{kind: [self.figure_case(f)[kind] for f in self.figure_names] for kind in ARRAY_KINDS},
            # the SVG for the HTML, the PNG for the PDF (WeasyPrint draws an SVG path by path)
            "figures": [self.figure(n, ext) for n in self.figure_registry() for ext in ("svg", "png")],
        }

    # ---------------------------------------------------------------- jobs
    def upstream_jobs(self) -> list[str]:
        """The job names (log and benchmark stems) of every job upstream of the provenance."""
        jobs = (["numba_warm"] + [f"simulate_grid_{c}" for c in self.grid_chunks]
                + [f"speed_sweep_{c}" for c in self.speed_chunks]
                + [f"figure_case_{f}" for f in self.figure_names]
                + [f"bifurcation_{s}" for s in self.sweeps] + ["tables"]
                + [f"figures_{g}" for g in self.figure_groups()])
        if not self.train:
            jobs.append("sanity")
        if self.want_claims:
            jobs.append("claims")
        if self.has_km_var:
            jobs.append("km_var_cases")
        if self.literature:
            jobs += ["literature_omega", "literature_portrait"]
        if self.has_lit_km_var:
            jobs.append("literature_km_var")
        if self.continuation_runs:
            jobs += [f"continuation_{r}" for r in self.continuation_runs] + ["continuation_tables"]
        if self.atlas_chunks:
            jobs += [f"atlas_{c}" for c in self.atlas_chunks] + ["atlas"]
        if self.lit_continuation:
            jobs.append("literature_continuation")
        if self.has_lit_basins:
            jobs.append("literature_basins")
        return jobs

    def benchmarks(self) -> list[str]:
        """The benchmark files of every job upstream of the report (the provenance's timing)."""
        return [self.benchmark(j) for j in self.upstream_jobs()]
