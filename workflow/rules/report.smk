# Step 5 — reports/index.html (the Snakefile's target rule `reports` asks for it), one
# self-contained page (figures embedded) with the nominal eigenvalue tables, Figures 6-8, the
# claims table, the errata and the provenance (calstudy.pipeline.steps.report). Its inputs, the later
# stages' sections included, are calstudy.pipeline.layout.report_inputs (the stand-alone command's too). The whole config is
# not a param: the step reads it from the job for the provenance section only.


localrules:
    report_html,


rule report_html:
    input:
        unpack(report_inputs),
    output:
        "reports/index.html",
    params:
        **step_params("report"),
    log:
        "logs/report/index.log",
    benchmark:
        "benchmarks/report/index.tsv"
    script:
        "../scripts/step.py"
