# Tidy tables from the chunks, and the paper's claims tested against them.


rule tables:
    input:
        grid=GRID_CHUNK_FILES,
        speed=SPEED_CHUNK_FILES,
        figures=expand("results/figure_cases/{fig}_row.parquet", fig=FIGURES),
    output:
        cases=multiext("results/cases", ".parquet", ".csv"),
        speed=multiext("results/speed", ".parquet", ".csv"),
        figures=multiext("results/figure_cases", ".parquet", ".csv"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        "logs/tables.log",
    benchmark:
        "logs/benchmarks/tables.tsv"
    shell:
        "(gearstudy stage tables --config '{{}}' --input chunks {input.grid} --out {output.cases} && "
        "gearstudy stage tables --config '{{}}' --input chunks {input.speed} --out {output.speed} && "
        "gearstudy stage tables --config '{{}}' --input chunks {input.figures} --out {output.figures}) 2> {log}"


rule claims:
    input:
        cases="results/cases.parquet",
        speed="results/speed.parquet",
        figure_cases="results/figure_cases.parquet",
    output:
        "results/claims.json",
    params:
        cfg=stage_config("grid"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        "logs/claims.log",
    benchmark:
        "logs/benchmarks/claims.tsv"
    shell:
        "gearstudy stage claims --config {params.cfg:q} --input cases {input.cases} --input speed {input.speed} "
        "--input figure_cases {input.figure_cases} --out {output} 2> {log}"
