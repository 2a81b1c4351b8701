# Provenance (kept out of the data files), then one template, two outputs: a self-contained HTML
# file and an A4 PDF.


def _benchmarks():
    """The benchmark files of every job upstream of the report, in this study's logs directory."""
    files = (expand(L + "/benchmarks/simulate_grid_{chunk}.tsv", chunk=GRID_CHUNKS)
             + expand(L + "/benchmarks/speed_sweep_{chunk}.tsv", chunk=SPEED_CHUNKS)
             + expand(L + "/benchmarks/figure_case_{fig}.tsv", fig=FIGURES)
             + expand(L + "/benchmarks/bifurcation_{sweep}.tsv", sweep=SWEEPS)
             + [L + "/benchmarks/tables.tsv", L + "/benchmarks/figures.tsv"])
    if WANT_CLAIMS:
        files.append(L + "/benchmarks/claims.tsv")
    if HAS_KM_VAR:
        files.append(L + "/benchmarks/km_var_cases.tsv")
    if LITERATURE:
        files += [L + "/benchmarks/literature_omega.tsv", L + "/benchmarks/literature_portrait.tsv"]
    if HAS_LIT_KM_VAR:
        files.append(L + "/benchmarks/literature_km_var.tsv")
    if CONT_RUNS:
        files += expand(L + "/benchmarks/continuation_{run}.tsv", run=CONT_RUNS)
        files.append(L + "/benchmarks/continuation_tables.tsv")
    if ATLAS:
        files += expand(L + "/benchmarks/atlas_{chunk}.tsv", chunk=ATLAS_CHUNKS) + [L + "/benchmarks/atlas.tsv"]
    if LIT_BRANCHES:
        files.append(L + "/benchmarks/literature_continuation.tsv")
    if LIT_BASINS:
        files.append(L + "/benchmarks/literature_basins.tsv")
    return files


rule provenance:
    input:
        # timing comes from this study's benchmark files only: every job upstream of the report
        benchmarks=_benchmarks(),
    output:
        config=R + "/config.resolved.yaml",
        provenance=R + "/provenance.json",
    params:
        cfg=json.dumps(config, sort_keys=True),
    conda:
        "../envs/gearstudy.yaml"
    log:
        L + "/provenance.log",
    shell:
        "gearstudy stage provenance --config {params.cfg:q} --input benchmarks {input.benchmarks} "
        "--out {output.config} {output.provenance} 2> {log}"


rule report:
    input:
        cases=CASES,
        speed=SPEED,
        figure_cases=R + "/figure_cases.parquet",
        claims=CLAIMS,
        config=R + "/config.resolved.yaml",
        provenance=R + "/provenance.json",
        sweeps=SWEEP_FILES,
        km_var=KM_VAR,
        literature=LIT_FILES,
        literature_km_var=LIT_KM_VAR,
        branches=BRANCHES,
        atlas=ATLAS,
        literature_branches=LIT_BRANCHES,
        literature_basins=LIT_BASINS,
        arrays=[figure_case_files(kind) for kind in ARRAY_KINDS],
        figures=expand(R + "/figures/{name}.svg", name=FIGURE_FILES),
        template=REPORT_FILES["template"],
        style=REPORT_FILES["style"],
    output:
        html=REPORT_HTML,
        pdf=REPORT_PDF,
    params:
        optional=lambda wc, input: " ".join(a for a in (
            inputs_arg("cases", input.cases), inputs_arg("speed", input.speed),
            inputs_arg("claims", input.claims), inputs_arg("sweeps", input.sweeps),
            inputs_arg("km_var", input.km_var), inputs_arg("literature", input.literature),
            inputs_arg("literature_km_var", input.literature_km_var), inputs_arg("branches", input.branches),
            inputs_arg("atlas", input.atlas), inputs_arg("literature_branches", input.literature_branches),
            inputs_arg("literature_basins", input.literature_basins)) if a),
    conda:
        "../envs/gearstudy.yaml"
    log:
        L + "/report.log",
    benchmark:
        L + "/benchmarks/report.tsv"
    shell:
        "gearstudy stage report --config {input.config} {params.optional} "
        "--input figure_cases {input.figure_cases} "
        "--input config {input.config} --input provenance {input.provenance} "
        "--input arrays {input.arrays} --input figures {input.figures} "
        "--template {input.template} --style {input.style} --out {output.html} {output.pdf} 2> {log} "
        "&& echo 'report: {output.html}' && echo 'report: {output.pdf}'"
