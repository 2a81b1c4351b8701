# One template, two outputs: a self-contained HTML file and an A4 PDF.


rule report:
    input:
        "results/cases.parquet",
        "results/speed.parquet",
        "results/figure_cases.parquet",
        "results/claims.json",
        expand("results/bifurcation/{sweep}.parquet", sweep=SWEEPS),
        expand("results/figures/{name}.svg", name=FIGURE_FILES),
        template="report/template.html.j2",
        style="report/style.css",
    output:
        html=REPORT_HTML,
        pdf=REPORT_PDF,
    params:
        cfg=json.dumps(config, sort_keys=True),
    conda:
        "../envs/gearstudy.yaml"
    log:
        "logs/report.log",
    benchmark:
        "logs/benchmarks/report.tsv"
    shell:
        "gearstudy stage report --config {params.cfg:q} --inputs results --out {output.html} {output.pdf} 2> {log} "
        "&& echo 'report: {output.html}' && echo 'report: {output.pdf}'"
