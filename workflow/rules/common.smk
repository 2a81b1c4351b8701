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
FIGURES = [f["name"] for f in config["figures"]]
SWEEPS = list(config["bifurcation"])
FIGURE_FILES = study_config.figure_names(config)


def stage_config(*sections):
    """JSON of the config sections a stage reads: a change elsewhere does not rerun it."""
    shared = ("params", "speed_rpm", "mesh_damping", "solver")
    return json.dumps({k: config[k] for k in shared + sections if k in config}, sort_keys=True)
