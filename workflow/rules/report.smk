# Provenance (kept out of the data files), then one template, two outputs: a self-contained HTML
# file and an A4 PDF.


rule provenance:
    input:
        # timing comes from this run's benchmark files only: every job upstream of the report
        benchmarks=expand("logs/benchmarks/simulate_grid_{chunk}.tsv", chunk=GRID_CHUNKS)
        + expand("logs/benchmarks/speed_sweep_{chunk}.tsv", chunk=SPEED_CHUNKS)
        + expand("logs/benchmarks/figure_case_{fig}.tsv", fig=FIGURES)
        + expand("logs/benchmarks/bifurcation_{sweep}.tsv", sweep=SWEEPS)
        + ["logs/benchmarks/tables.tsv", "logs/benchmarks/claims.tsv", "logs/benchmarks/figures.tsv"],
    output:
        config="results/config.resolved.yaml",
        provenance="results/provenance.json",
    params:
        cfg=json.dumps(config, sort_keys=True),
    conda:
        "../envs/gearstudy.yaml"
    log:
        "logs/provenance.log",
    shell:
        "gearstudy stage provenance --config {params.cfg:q} --input benchmarks {input.benchmarks} "
        "--out {output.config} {output.provenance} 2> {log}"


rule report:
    input:
        cases="results/cases.parquet",
        speed="results/speed.parquet",
        figure_cases="results/figure_cases.parquet",
        claims="results/claims.json",
        config="results/config.resolved.yaml",
        provenance="results/provenance.json",
        sweeps=SWEEP_FILES,
        arrays=[figure_case_files(kind) for kind in ARRAY_KINDS],
        figures=expand("results/figures/{name}.svg", name=FIGURE_FILES),
        template=REPORT_FILES["template"],
        style=REPORT_FILES["style"],
    output:
        html=REPORT_HTML,
        pdf=REPORT_PDF,
    conda:
        "../envs/gearstudy.yaml"
    log:
        "logs/report.log",
    benchmark:
        "logs/benchmarks/report.tsv"
    shell:
        "gearstudy stage report --config {input.config} --input cases {input.cases} --input speed {input.speed} "
        "--input figure_cases {input.figure_cases} --input claims {input.claims} "
        "--input config {input.config} --input provenance {input.provenance} --input sweeps {input.sweeps} "
        "--input arrays {input.arrays} --input figures {input.figures} "
        "--template {input.template} --style {input.style} --out {output.html} {output.pdf} 2> {log} "
        "&& echo 'report: {output.html}' && echo 'report: {output.pdf}'"
