# Tidy tables from the chunks, and the paper's claims tested against them (only for the paper's
# pair, or when `report: {claims: always}` asks; see gearstudy.config.claims_wanted).


rule tables:
    input:
        grid=GRID_CHUNK_FILES,
        speed=SPEED_CHUNK_FILES,
        figures=expand(f"{R}/figure_cases/{{fig}}_row.parquet", fig=FIGURES),
    output:
        cases=multiext(f"{R}/cases", ".parquet", ".csv") if HAS_GRID else [],
        speed=multiext(f"{R}/speed", ".parquet", ".csv") if HAS_SPEED else [],
        figures=multiext(f"{R}/figure_cases", ".parquet", ".csv"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        f"{L}/tables.log",
    benchmark:
        f"{L}/benchmarks/tables.tsv"
    shell:
        tables_command()


rule claims:
    input:
        cases=f"{R}/cases.parquet",
        speed=f"{R}/speed.parquet",
        figure_cases=f"{R}/figure_cases.parquet",
        branches=BRANCHES,
    output:
        f"{R}/claims.json",
    params:
        cfg=stage_config("grid", "figures", "continuation"),
        optional=lambda wc, input: inputs_arg("branches", input.branches),
    conda:
        "../envs/gearstudy.yaml"
    log:
        f"{L}/claims.log",
    benchmark:
        f"{L}/benchmarks/claims.tsv"
    shell:
        "gearstudy stage claims --config {params.cfg:q} --input cases {input.cases} --input speed {input.speed} "
        "--input figure_cases {input.figure_cases} {params.optional} --out {output} 2> {log}"
