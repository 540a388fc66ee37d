# Sec. 2 after Eq. (11), tested: where the two frequencies of the single-roller models coincide, the
# Jordan block there (condition numbers, eigenvector defect) and the secular growth t·e^{iωt} of a
# nonlinear simulation started at the coincidence (calstudy.studies.coincidence). Computing, drawing
# and summarising are separate rules. The summary and figures open the report section
# "Coincident frequencies and damping (Sec. 2)" (REPORT_EXTRA_INPUTS keys with the prefix
# "coincidence"); the damping half is registered by workflow/rules/damping.smk.

COINCIDENCE_MODELS = list(config["coincidence"]["models"])


localrules:
    coincidence_figure,
    coincidence_summary,


rule coincidence:
    output:
        "results/coincidence/{model}.nc",
    params:
        **step_params("coincidence"),
    log:
        "logs/coincidence/{model}.log",
    benchmark:
        "benchmarks/coincidence/{model}.tsv"
    script:
        "../scripts/step.py"


rule coincidence_figure:
    input:
        datasets=expand("results/coincidence/{model}.nc", model=COINCIDENCE_MODELS),
    output:
        condition=report("reports/coincidence_condition.png", caption="../report/coincidence.rst", category="8. Sec. 2: coincidence and damping"),
        secular=report("reports/coincidence_secular.png", caption="../report/coincidence.rst", category="8. Sec. 2: coincidence and damping"),
    params:
        **step_params("coincidence_figure"),
    log:
        "logs/coincidence/figure.log",
    benchmark:
        "benchmarks/coincidence/figure.tsv"
    script:
        "../scripts/step.py"


rule coincidence_summary:
    input:
        datasets=expand("results/coincidence/{model}.nc", model=COINCIDENCE_MODELS),
    output:
        md="reports/coincidence.md",
    params:
        **step_params("coincidence_summary"),
    log:
        "logs/coincidence/summary.log",
    benchmark:
        "benchmarks/coincidence/summary.tsv"
    script:
        "../scripts/step.py"

