# Tidy tables from the chunks, and the paper's claims tested against them (only for the paper's
# pair, or when `report: {claims: always}` asks; see gearstudy.config.claims_wanted).


def _tables_command():
    parts = []
    if HAS_GRID:
        parts.append("gearstudy stage tables --config '{{}}' --input chunks {input.grid} --out {output.cases}")
    if HAS_SPEED:
        parts.append("gearstudy stage tables --config '{{}}' --input chunks {input.speed} --out {output.speed}")
    parts.append("gearstudy stage tables --config '{{}}' --input chunks {input.figures} --out {output.figures}")
    return "(" + " && ".join(parts) + ") 2> {log}"


rule tables:
    input:
        grid=GRID_CHUNK_FILES,
        speed=SPEED_CHUNK_FILES,
        figures=expand(R + "/figure_cases/{fig}_row.parquet", fig=FIGURES),
    output:
        cases=multiext(R + "/cases", ".parquet", ".csv") if HAS_GRID else [],
        speed=multiext(R + "/speed", ".parquet", ".csv") if HAS_SPEED else [],
        figures=multiext(R + "/figure_cases", ".parquet", ".csv"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        L + "/tables.log",
    benchmark:
        L + "/benchmarks/tables.tsv"
    shell:
        _tables_command()


rule claims:
    input:
        cases=R + "/cases.parquet",
        speed=R + "/speed.parquet",
        figure_cases=R + "/figure_cases.parquet",
        branches=BRANCHES,
    output:
        R + "/claims.json",
    params:
        cfg=stage_config("grid", "figures", "continuation"),
        optional=lambda wc, input: inputs_arg("branches", input.branches),
    conda:
        "../envs/gearstudy.yaml"
    log:
        L + "/claims.log",
    benchmark:
        L + "/benchmarks/claims.tsv"
    shell:
        "gearstudy stage claims --config {params.cfg:q} --input cases {input.cases} --input speed {input.speed} "
        "--input figure_cases {input.figure_cases} {params.optional} --out {output} 2> {log}"
