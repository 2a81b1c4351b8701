# Figures read tables only (PNG for a quick look, SVG for the report); the list of figures is
# gearstudy.config.figure_registry (FIGURE_FILES).


rule figures:
    input:
        cases="results/cases.parquet",
        speed="results/speed.parquet",
        timeseries=figure_case_files("timeseries"),
        spectrum=figure_case_files("spectrum"),
        poincare=figure_case_files("poincare"),
        convergence=figure_case_files("convergence"),
        sweeps=SWEEP_FILES,
    output:
        expand("results/figures/{name}.{ext}", name=FIGURE_FILES, ext=["svg", "png"]),
    params:
        cfg=stage_config("figures", "grid", "bifurcation"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        "logs/figures.log",
    benchmark:
        "logs/benchmarks/figures.tsv"
    shell:
        "gearstudy stage figures --config {params.cfg:q} --input cases {input.cases} --input speed {input.speed} "
        "--input timeseries {input.timeseries} --input spectrum {input.spectrum} "
        "--input poincare {input.poincare} --input convergence {input.convergence} "
        "--input sweeps {input.sweeps} --out {output} 2> {log}"
