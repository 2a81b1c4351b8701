# Figures read tables only (PNG for a quick look and the PDF, SVG for the HTML report); the list of
# figures is gearstudy.config.study.figure_registry, split into one job per family
# (gearstudy.config.layout.FIGURE_GROUPS: the figure cases, the maps, the orbits, the literature pair), each
# with only its own inputs, so the two cores share the drawing and a family starts as soon as its
# tables exist. Every figure is registered for `snakemake --report` (captions in workflow/report/).

for _group, _names in FIGURE_GROUPS.items():

    rule:
        name:
            f"figures_{_group}"
        input:
            **LAYOUT.figure_inputs(_group),
        output:
            **{name: [report(svg, caption=f"../report/figures_{_group}.rst", category="Figures",
                             subcategory=_group, labels={"figure": name}), png]
               for name, (svg, png) in LAYOUT.figure_outputs(_group).items()},
        params:
            cfg=stage_config(*FIGURE_GROUP_SECTIONS[_group]),
            inputs=lambda wc, input: named_args("--input", {k: input[k] for k in input.keys()}),
            outputs=lambda wc, output: named_args("--output", {k: output[k] for k in output.keys()}),
        conda:
            "../envs/gearstudy.yaml"
        log:
            LAYOUT.log(f"figures_{_group}"),
        benchmark:
            LAYOUT.benchmark(f"figures_{_group}")
        localrule: True
        shell:
            "gearstudy stage figures --config {params.cfg:q} {params.inputs} {params.outputs} 2> {log}"


rule figures:
    # every figure (`snakemake figures`)
    input:
        [p for group in FIGURE_GROUPS for paths in LAYOUT.figure_outputs(group).values() for p in paths],
