# Periodic orbits (issue 13): continuation in speed around both contact resonances at each
# continued backlash (one job per backlash, both windows), merged into tidy branch and bifurcation
# tables; the regime atlas over speed x backlash (chunks of backlash rows); the literature pair
# continued in Omega and the basins of its coexisting orbits. Sections switched off have no jobs.
# Paths: gearstudy.config.layout; several outputs go to the stage by name (--output KEY PATH...).


rule continuation:
    input:
        warm=ancient(NUMBA_WARM),
    output:
        **LAYOUT.continuation_chunk(),
    params:
        cfg=stage_config("continuation", "figures"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("continuation_{run}"),
    benchmark:
        LAYOUT.benchmark("continuation_{run}")
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage continuation --config {params.cfg:q} --name {wildcards.run} "
        "--output branches {output.branches} --output bifurcations {output.bifurcations} 2> {log}"


rule continuation_tables:
    input:
        branches=[LAYOUT.continuation_chunk(run)["branches"] for run in CONT_RUNS],
        bifurcations=[LAYOUT.continuation_chunk(run)["bifurcations"] for run in CONT_RUNS],
    output:
        branches=list(LAYOUT.orbit_tables("continuation")["branches"].values()),
        bifurcations=list(LAYOUT.orbit_tables("continuation")["bifurcations"].values()),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("continuation_tables"),
    benchmark:
        LAYOUT.benchmark("continuation_tables")
    shell:
        "gearstudy stage continuation-tables --config '{{}}' --input branches {input.branches} "
        "--input bifurcations {input.bifurcations} --output branches {output.branches} "
        "--output bifurcations {output.bifurcations} 2> {log}"


rule atlas_chunk:
    input:
        warm=ancient(NUMBA_WARM),
    output:
        LAYOUT.atlas_chunk(),
    params:
        cfg=stage_config("atlas"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("atlas_{chunk}"),
    benchmark:
        LAYOUT.benchmark("atlas_{chunk}")
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage atlas --config {params.cfg:q} --chunk {wildcards.chunk} "
        "--out {output} 2> {log}"


rule atlas:
    input:
        [LAYOUT.atlas_chunk(c) for c in LAYOUT.atlas_chunks],
    output:
        list(LAYOUT.atlas.values()),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("atlas"),
    benchmark:
        LAYOUT.benchmark("atlas")
    shell:
        "gearstudy stage tables --config '{{}}' --input chunks {input} --out {output} 2> {log}"


rule literature_continuation:
    input:
        warm=ancient(NUMBA_WARM),
    output:
        branches=list(LAYOUT.orbit_tables("literature")["branches"].values()),
        bifurcations=list(LAYOUT.orbit_tables("literature")["bifurcations"].values()),
    params:
        cfg=stage_config("literature"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("literature_continuation"),
    benchmark:
        LAYOUT.benchmark("literature_continuation")
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage literature-continuation --config {params.cfg:q} "
        "--output branches {output.branches} --output bifurcations {output.bifurcations} 2> {log}"


rule literature_basins:
    input:
        warm=ancient(NUMBA_WARM),
        branches=LAYOUT.orbit_tables("literature")["branches"]["parquet"],
    output:
        list(LAYOUT.basins.values()),
    params:
        cfg=stage_config("literature"),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("literature_basins"),
    benchmark:
        LAYOUT.benchmark("literature_basins")
    threads: 1
    shell:
        "NUMBA_NUM_THREADS={threads} gearstudy stage literature-basins --config {params.cfg:q} "
        "--input branches {input.branches} --out {output} 2> {log}"
