# Simulation stages: every case of the grid, speed sweep, figure cases and bifurcation sweeps, the
# mesh-stiffness wave at the figure cases and the literature study. Each job gets only the config
# it reads: editing one sweep or one figure case reruns only that job. A section switched off
# (`grid: null`, `speed: null`, `bifurcation: {cm: null}`, ...) has no jobs.


rule simulate_grid:
    output:
        R + "/chunks/grid_{chunk}.parquet",
    params:
        cfg=stage_config("grid"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        L + "/simulate_grid_{chunk}.log",
    benchmark:
        L + "/benchmarks/simulate_grid_{chunk}.tsv"
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage grid --config {params.cfg:q} --chunk {wildcards.chunk} "
        "--out {output} 2> {log}"


rule speed_sweep:
    output:
        R + "/chunks/speed_{chunk}.parquet",
    params:
        cfg=stage_config("speed", "figures"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        L + "/speed_sweep_{chunk}.log",
    benchmark:
        L + "/benchmarks/speed_sweep_{chunk}.tsv"
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage speed --config {params.cfg:q} --chunk {wildcards.chunk} "
        "--out {output} 2> {log}"


rule figure_case:
    output:
        timeseries=R + "/figure_cases/{fig}_timeseries.parquet",
        spectrum=R + "/figure_cases/{fig}_spectrum.parquet",
        poincare=R + "/figure_cases/{fig}_poincare.parquet",
        convergence=R + "/figure_cases/{fig}_convergence.parquet",
        row=R + "/figure_cases/{fig}_row.parquet",
    params:
        cfg=lambda wc: stage_config("nolds", "verification", figures=wc.fig),
    conda:
        "../envs/gearstudy.yaml"
    log:
        L + "/figure_case_{fig}.log",
    benchmark:
        L + "/benchmarks/figure_case_{fig}.tsv"
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage figure-case --config {params.cfg:q} --name {wildcards.fig} "
        "--out {output.timeseries} {output.spectrum} {output.poincare} {output.convergence} {output.row} 2> {log}"


rule bifurcation:
    output:
        R + "/bifurcation/{sweep}.parquet",
    params:
        cfg=lambda wc: stage_config(bifurcation=wc.sweep),
    conda:
        "../envs/gearstudy.yaml"
    log:
        L + "/bifurcation_{sweep}.log",
    benchmark:
        L + "/benchmarks/bifurcation_{sweep}.tsv"
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage bifurcation --config {params.cfg:q} --name {wildcards.sweep} "
        "--out {output} 2> {log}"


rule km_var_cases:
    output:
        R + "/km_var_cases.parquet",
    params:
        cfg=stage_config("km_var", "figures"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        L + "/km_var_cases.log",
    benchmark:
        L + "/benchmarks/km_var_cases.tsv"
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage km-var --config {params.cfg:q} --out {output} 2> {log}"


rule literature_omega:
    output:
        R + "/literature/omega.parquet",
    params:
        cfg=stage_config("literature"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        L + "/literature_omega.log",
    benchmark:
        L + "/benchmarks/literature_omega.tsv"
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage literature-omega --config {params.cfg:q} --out {output} 2> {log}"


rule literature_portrait:
    output:
        timeseries=R + "/literature/portrait_timeseries.parquet",
        poincare=R + "/literature/portrait_poincare.parquet",
    params:
        cfg=stage_config("literature"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        L + "/literature_portrait.log",
    benchmark:
        L + "/benchmarks/literature_portrait.tsv"
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage literature-portrait --config {params.cfg:q} "
        "--out {output.timeseries} {output.poincare} 2> {log}"


rule literature_km_var:
    output:
        R + "/literature/km_var_speed.parquet",
    params:
        cfg=stage_config("literature"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        L + "/literature_km_var.log",
    benchmark:
        L + "/benchmarks/literature_km_var.tsv"
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage literature-km-var --config {params.cfg:q} --out {output} 2> {log}"
