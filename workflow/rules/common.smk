# Config loading and validation only: a bad config fails here, before any job starts.
import json

from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

from gearstudy import config as study_config


validate(config, schema="../schemas/config.schema.yaml")
try:
    study_config.check_config(config)
except ValueError as exc:
    raise WorkflowError(f"config error: {exc}")

REPORT_HTML = "report/output/report.html"
REPORT_PDF = "report/output/report.pdf"
GRID_CHUNKS = range(study_config.grid_chunks(config))
SPEED_CHUNKS = range(study_config.speed_chunks(config))
REPORT_FILES = study_config.report_files()  # template + stylesheet, package data of gearstudy
GRID_CHUNK_FILES = expand("results/chunks/grid_{chunk}.parquet", chunk=GRID_CHUNKS)
SPEED_CHUNK_FILES = expand("results/chunks/speed_{chunk}.parquet", chunk=SPEED_CHUNKS)
FIGURES = [f["name"] for f in config["figures"]]
SWEEPS = list(config["bifurcation"])
SWEEP_FILES = expand("results/bifurcation/{sweep}.parquet", sweep=SWEEPS)
FIGURE_FILES = study_config.figure_names(config)  # the one figure registry (gearstudy.config)
ARRAY_KINDS = ["timeseries", "spectrum", "poincare", "convergence"]


def figure_case_files(kind):
    """One file of `kind` per figure case, in config order."""
    return expand("results/figure_cases/{fig}_{kind}.parquet", fig=FIGURES, kind=kind)


def stage_config(*sections, **only):
    """JSON of the config a stage reads (shared sections, `sections`, and `only={section: key}`
    for a single sweep or figure case): a change elsewhere does not rerun it."""
    return json.dumps(study_config.stage_config(config, *sections, **only), sort_keys=True)
