# gearstudy: nonlinear dynamics of a backlash spur-gear pair (eq. (6)), Figs. 2-4 and parameter studies.
# Run: snakemake --cores 2   (report: report/output/report.html and .pdf)
# The profile profiles/default/ next to this file applies to every local run.
from snakemake.utils import min_version

min_version("9.0")

# Snakemake's own report (`snakemake --report report.zip`): the figures and tables, with captions
report: "workflow/report/workflow.rst"


# the default study; a gear-train study's config (`train:` set) is complete and not merged over it
if not config.get("train"):

    configfile: "config/config.yaml"



include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/orbits.smk"
include: "workflow/rules/analyse.smk"
include: "workflow/rules/figures.smk"


# the operating-envelope study (issue 21), of a pair or a train: only with `envelope:` / `tolerances:`
ENVELOPE_REPORT_FILES, ENVELOPE_BENCHMARKS = [], []
if config.get("envelope") or config.get("tolerances"):

    include: "workflow/rules/envelope.smk"


include: "workflow/rules/report.smk"


localrules:
    all,
    tables,
    claims,
    figures,
    sanity,
    continuation_tables,
    atlas,
    provenance,
    report,


rule all:
    input:
        REPORT_HTML,
        REPORT_PDF,
    default_target: True
