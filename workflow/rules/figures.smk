# Figures read tables only (PNG for a quick look, SVG for the report).


rule figures:
    input:
        "results/cases.parquet",
        "results/speed.parquet",
        expand("results/figure_cases/{fig}_{part}.parquet", fig=FIGURES,
               part=["timeseries", "spectrum", "poincare", "convergence"]),
        expand("results/bifurcation/{sweep}.parquet", sweep=SWEEPS),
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
        "gearstudy stage figures --config {params.cfg:q} --inputs results --out {output} 2> {log}"
