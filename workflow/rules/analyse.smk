# Tidy tables from the chunks, and the paper's claims tested against them.


rule tables:
    input:
        grid=expand("results/chunks/grid_{chunk}.parquet", chunk=GRID_CHUNKS),
        speed=expand("results/chunks/speed_{chunk}.parquet", chunk=SPEED_CHUNKS),
        figures=expand("results/figure_cases/{fig}_row.parquet", fig=FIGURES),
    output:
        cases=multiext("results/cases", ".parquet", ".csv"),
        speed=multiext("results/speed", ".parquet", ".csv"),
        figures=multiext("results/figure_cases", ".parquet", ".csv"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        "logs/tables.log",
    shell:
        "(gearstudy stage tables --config '{{}}' --inputs {input.grid} --out {output.cases} && "
        "gearstudy stage tables --config '{{}}' --inputs {input.speed} --out {output.speed} && "
        "gearstudy stage tables --config '{{}}' --inputs {input.figures} --out {output.figures}) 2> {log}"


rule claims:
    input:
        "results/cases.parquet",
        "results/speed.parquet",
        "results/figure_cases.parquet",
        expand("results/bifurcation/{sweep}.parquet", sweep=SWEEPS),
    output:
        "results/claims.json",
    params:
        cfg=stage_config("figures", "grid", "speed", "bifurcation"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        "logs/claims.log",
    shell:
        "gearstudy stage claims --config {params.cfg:q} --inputs results --out {output} 2> {log}"
