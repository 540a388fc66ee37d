# Step 5 — reports/index.html (the Snakefile's target rule `reports` asks for it), one
# self-contained page (figures embedded) with the nominal eigenvalue tables, Figures 6-8, the
# claims table, the errata and the provenance (calstudy.pipeline.steps.report). Later stages add
# inputs (and so report sections) through REPORT_EXTRA_INPUTS (common.smk). The whole config is
# not a param: the step reads it from the job for the provenance section only.


localrules:
    report_html,


rule report_html:
    input:
        unpack(report_inputs),
    output:
        "reports/index.html",
    params:
        code=step_digest("report"),
        settings=settings.as_json(settings.report(config)),
        extra=lambda wildcards: list(REPORT_EXTRA_INPUTS),  # ordered by the step (SECTION_ORDER)
    threads: 1
    log:
        "logs/report/index.log",
    benchmark:
        "benchmarks/report/index.tsv"
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/report.py"
