# Provenance (kept out of the data files), then one template, two outputs: a self-contained HTML
# file and an A4 PDF. The report's inputs are gearstudy.config.layout.Layout.report_inputs, by name.


rule provenance:
    input:
        # timing comes from this study's benchmark files only: every job upstream of the report
        benchmarks=upstream_benchmarks() + ENVELOPE_BENCHMARKS,
    output:
        config=LAYOUT.resolved_config,
        provenance=LAYOUT.provenance,
    params:
        cfg=json.dumps(config, sort_keys=True),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("provenance"),
    shell:
        "gearstudy stage provenance --config {params.cfg:q} --input benchmarks {input.benchmarks} "
        "--output config {output.config} --output provenance {output.provenance} 2> {log}"


rule report:
    input:
        **REPORT_INPUTS,
        envelope=ENVELOPE_REPORT_FILES,
        template=REPORT_FILES["template"],
        style=REPORT_FILES["style"],
    output:
        html=report(REPORT_HTML, caption="../report/report.rst", category="Report"),
        pdf=REPORT_PDF,
    params:
        inputs=lambda wc, input: named_args(
            "--input", {k: input[k] for k in input.keys() if k not in ("template", "style")}),
    conda:
        "../envs/gearstudy.yaml"
    log:
        LAYOUT.log("report"),
    benchmark:
        LAYOUT.benchmark("report")
    shell:
        "gearstudy stage report --config {input.config} {params.inputs} "
        "--template {input.template} --style {input.style} --output html {output.html} --output pdf {output.pdf} "
        "2> {log} && echo 'report: {output.html}' && echo 'report: {output.pdf}'"
