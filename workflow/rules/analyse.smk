# Tidy tables from the chunks, and the paper's claims tested against them (only for the paper's
# pair, or when `report: {claims: always}` asks; see gearstudy.config.study.claims_wanted).
# Paths: gearstudy.config.layout. The tables are registered for `snakemake --report` (captions in
# workflow/report/).
TABLE_INPUTS = {"cases": [LAYOUT.grid_chunk(c) for c in LAYOUT.grid_chunks],
                "speed": [LAYOUT.speed_chunk(c) for c in LAYOUT.speed_chunks],
                "figures": [LAYOUT.figure_case(f)["row"] for f in FIGURES]}


rule tables:
    input:
        **{k: v for k, v in TABLE_INPUTS.items() if k in LAYOUT.tables},
    output:
        **{product: reported_table(product, paths) for product, paths in LAYOUT.tables.items()},
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("tables"),
    benchmark:
        LAYOUT.benchmark("tables")
    shell:
        # one call per product: its chunks in, its parquet and csv out
        "(" + " && ".join(f"gearstudy stage tables --config '{{{{}}}}' --input chunks {{input.{k}}} --out {{output.{k}}}"
                          for k in LAYOUT.tables) + ") 2> {log}"


rule claims:
    input:
        cases=REPORT_INPUTS["cases"],
        speed=REPORT_INPUTS["speed"],
        figure_cases=REPORT_INPUTS["figure_cases"],
        branches=REPORT_INPUTS["branches"],
        bifurcations=REPORT_INPUTS["bifurcations"],
    output:
        report(LAYOUT.claims, caption="../report/claims.rst", category="Tables"),
    params:
        cfg=stage_config("grid", "figures", "continuation"),
        inputs=lambda wc, input: named_args("--input", {k: input[k] for k in input.keys()}),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("claims"),
    benchmark:
        LAYOUT.benchmark("claims")
    shell:
        "gearstudy stage claims --config {params.cfg:q} {params.inputs} --out {output} 2> {log}"
