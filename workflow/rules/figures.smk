# Figures read tables only (PNG for a quick look, SVG for the report); the list of figures is
# gearstudy.config.figure_registry (FIGURE_FILES). Inputs of switched-off sections are absent.


rule figures:
    input:
        cases=CASES,
        speed=SPEED,
        timeseries=figure_case_files("timeseries"),
        spectrum=figure_case_files("spectrum"),
        poincare=figure_case_files("poincare"),
        convergence=figure_case_files("convergence"),
        sweeps=SWEEP_FILES,
        km_var=KM_VAR,
        literature=LIT_FILES,
        literature_km_var=LIT_KM_VAR,
        branches=BRANCHES,
        atlas=ATLAS,
        literature_branches=LIT_BRANCHES,
        literature_basins=LIT_BASINS,
    output:
        expand(f"{R}/figures/{{name}}.{{ext}}", name=FIGURE_FILES, ext=["svg", "png"]),
    params:
        cfg=stage_config("figures", "grid", "speed", "bifurcation", "km_var", "literature", "continuation", "atlas"),
        optional=lambda wc, input: " ".join(a for a in (
            inputs_arg("cases", input.cases), inputs_arg("speed", input.speed),
            inputs_arg("sweeps", input.sweeps), inputs_arg("km_var", input.km_var),
            inputs_arg("literature", input.literature),
            inputs_arg("literature_km_var", input.literature_km_var), inputs_arg("branches", input.branches),
            inputs_arg("atlas", input.atlas), inputs_arg("literature_branches", input.literature_branches),
            inputs_arg("literature_basins", input.literature_basins)) if a),
    conda:
        "../envs/gearstudy.yaml"
    log:
        f"{L}/figures.log",
    benchmark:
        f"{L}/benchmarks/figures.tsv"
    shell:
        "gearstudy stage figures --config {params.cfg:q} {params.optional} "
        "--input timeseries {input.timeseries} --input spectrum {input.spectrum} "
        "--input poincare {input.poincare} --input convergence {input.convergence} "
        "--out {output} 2> {log}"
