# Simulation stages: every case of the grid, speed sweep, figure cases and bifurcation sweeps, the
# mesh-stiffness wave at the figure cases and the literature study. Each job gets only the config
# it reads: editing one sweep or one figure case reruns only that job. A section switched off
# (`grid: null`, `speed: null`, `bifurcation: {cm: null}`, ...) has no jobs.


rule numba_warm:
    # compiles the kernels into numba's cache (beside the package) once; the simulation jobs wait
    # for it and load the cache instead of compiling side by side (ancient: its time never reruns them;
    # params.cache reruns it when the compiled code changes, so a results tree from before cannot skip it)
    output:
        NUMBA_WARM,
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("numba_warm"),
    benchmark:
        LAYOUT.benchmark("numba_warm")
    params:
        # the torque-ramp driver only where this study runs turbulent wind (a rerun when that changes)
        ramp="" if config.get("turbulence") else "--no-ramp",
        # the compiled modules and numba's version: a code change reruns this job (not the ones after it)
        cache=warm.cache_key(),
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy warm {params.ramp} 2> {log} && touch {output}"


rule simulate_grid:
    input:
        warm=ancient(NUMBA_WARM),
    output:
        LAYOUT.grid_chunk(),
    params:
        cfg=stage_config("grid"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("simulate_grid_{chunk}"),
    benchmark:
        LAYOUT.benchmark("simulate_grid_{chunk}")
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage grid --config {params.cfg:q} --chunk {wildcards.chunk} "
        "--out {output} 2> {log}"


rule speed_sweep:
    input:
        warm=ancient(NUMBA_WARM),
    output:
        LAYOUT.speed_chunk(),
    params:
        cfg=stage_config("speed", "figures"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("speed_sweep_{chunk}"),
    benchmark:
        LAYOUT.benchmark("speed_sweep_{chunk}")
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage speed --config {params.cfg:q} --chunk {wildcards.chunk} "
        "--out {output} 2> {log}"


rule figure_case:
    input:
        warm=ancient(NUMBA_WARM),
    output:
        **LAYOUT.figure_case(),
    params:
        cfg=lambda wc: stage_config("nolds", "verification", figures=wc.fig),
        out=lambda wc, output: named_args("--output", {k: [output[k]] for k in output.keys()}),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("figure_case_{fig}"),
    benchmark:
        LAYOUT.benchmark("figure_case_{fig}")
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage figure-case --config {params.cfg:q} --name {wildcards.fig} "
        "{params.out} 2> {log}"


rule bifurcation:
    input:
        warm=ancient(NUMBA_WARM),
    output:
        LAYOUT.sweep(),
    params:
        cfg=lambda wc: stage_config(bifurcation=wc.sweep),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("bifurcation_{sweep}"),
    benchmark:
        LAYOUT.benchmark("bifurcation_{sweep}")
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage bifurcation --config {params.cfg:q} --name {wildcards.sweep} "
        "--out {output} 2> {log}"


rule km_var_cases:
    input:
        warm=ancient(NUMBA_WARM),
    output:
        LAYOUT.km_var,
    params:
        cfg=stage_config("km_var", "figures"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("km_var_cases"),
    benchmark:
        LAYOUT.benchmark("km_var_cases")
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage km-var --config {params.cfg:q} --out {output} 2> {log}"


rule literature_omega:
    input:
        warm=ancient(NUMBA_WARM),
    output:
        LAYOUT.lit("omega"),
    params:
        cfg=stage_config("literature"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("literature_omega"),
    benchmark:
        LAYOUT.benchmark("literature_omega")
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage literature-omega --config {params.cfg:q} --out {output} 2> {log}"


rule literature_portrait:
    input:
        warm=ancient(NUMBA_WARM),
    output:
        timeseries=LAYOUT.lit("portrait_timeseries"),
        poincare=LAYOUT.lit("portrait_poincare"),
    params:
        cfg=stage_config("literature"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("literature_portrait"),
    benchmark:
        LAYOUT.benchmark("literature_portrait")
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage literature-portrait --config {params.cfg:q} "
        "--output timeseries {output.timeseries} --output poincare {output.poincare} 2> {log}"


rule literature_km_var:
    input:
        warm=ancient(NUMBA_WARM),
    output:
        LAYOUT.lit("km_var_speed"),
    params:
        cfg=stage_config("literature"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("literature_km_var"),
    benchmark:
        LAYOUT.benchmark("literature_km_var")
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage literature-km-var --config {params.cfg:q} --out {output} 2> {log}"


rule sanity:
    # the sanity panel of the pair and its contact resonances (no simulation): the report reads
    # these numbers instead of solving the eigenproblem while rendering
    output:
        LAYOUT.sanity,
    params:
        cfg=stage_config("continuation"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("sanity"),
    benchmark:
        LAYOUT.benchmark("sanity")
    shell:
        "gearstudy stage sanity --config {params.cfg:q} --output panel {output} 2> {log}"
