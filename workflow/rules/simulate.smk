# Simulation stages: every case of the grid, speed sweep, figure cases and bifurcation sweeps.
# Each job gets only the config it reads: editing one sweep or one figure case reruns only that job.


rule simulate_grid:
    output:
        "results/chunks/grid_{chunk}.parquet",
    params:
        cfg=stage_config("grid"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        "logs/simulate_grid_{chunk}.log",
    benchmark:
        "logs/benchmarks/simulate_grid_{chunk}.tsv"
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage grid --config {params.cfg:q} --chunk {wildcards.chunk} "
        "--out {output} 2> {log}"


rule speed_sweep:
    output:
        "results/chunks/speed_{chunk}.parquet",
    params:
        cfg=stage_config("speed", "figures"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        "logs/speed_sweep_{chunk}.log",
    benchmark:
        "logs/benchmarks/speed_sweep_{chunk}.tsv"
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage speed --config {params.cfg:q} --chunk {wildcards.chunk} "
        "--out {output} 2> {log}"


rule figure_case:
    output:
        timeseries="results/figure_cases/{fig}_timeseries.parquet",
        spectrum="results/figure_cases/{fig}_spectrum.parquet",
        poincare="results/figure_cases/{fig}_poincare.parquet",
        convergence="results/figure_cases/{fig}_convergence.parquet",
        row="results/figure_cases/{fig}_row.parquet",
    params:
        cfg=lambda wc: stage_config("nolds", "verification", figures=wc.fig),
    conda:
        "../envs/gearstudy.yaml"
    log:
        "logs/figure_case_{fig}.log",
    benchmark:
        "logs/benchmarks/figure_case_{fig}.tsv"
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage figure-case --config {params.cfg:q} --name {wildcards.fig} "
        "--out {output.timeseries} {output.spectrum} {output.poincare} {output.convergence} {output.row} 2> {log}"


rule bifurcation:
    output:
        "results/bifurcation/{sweep}.parquet",
    params:
        cfg=lambda wc: stage_config(bifurcation=wc.sweep),
    conda:
        "../envs/gearstudy.yaml"
    log:
        "logs/bifurcation_{sweep}.log",
    benchmark:
        "logs/benchmarks/bifurcation_{sweep}.tsv"
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage bifurcation --config {params.cfg:q} --name {wildcards.sweep} "
        "--out {output} 2> {log}"
