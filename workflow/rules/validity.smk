# Issue 8: an instability inside each model's valid domain (calstudy.studies.valid_search) and the
# sensitivity of tuned sweeps' critical values to the tuned key (calstudy.studies.tuning). Searching,
# detuning and summarising are separate rules; the summary is a report section (REPORT_EXTRA_INPUTS).

VALIDITY_MODELS = list(config["validity"]["search"]["boxes"])
TUNED_SWEEPS = settings.tuned_sweeps(config)


localrules:
    validity_summary,


rule valid_search:
    output:
        "results/validity/{model}.nc",
    params:
        **step_params("valid_search"),
    log:
        "logs/validity/{model}.log",
    benchmark:
        "benchmarks/validity/{model}.tsv"
    resources:
        mem_mb=4000,
        runtime=30,
    script:
        "../scripts/step.py"


rule tuning:
    output:
        "results/validity/tuning_{sweep}.nc",
    params:
        **step_params("tuning"),
    log:
        "logs/validity/tuning_{sweep}.log",
    benchmark:
        "benchmarks/validity/tuning_{sweep}.tsv"
    script:
        "../scripts/step.py"


rule validity_summary:
    input:
        searches=expand("results/validity/{model}.nc", model=VALIDITY_MODELS),
        tunings=expand("results/validity/tuning_{sweep}.nc", sweep=TUNED_SWEEPS),
    output:
        md="reports/validity.md",
        png=report("reports/validity.png", caption="../report/validity.rst", category="7. Validity"),
    params:
        **step_params("validity_summary"),
    log:
        "logs/validity/summary.log",
    benchmark:
        "benchmarks/validity/summary.tsv"
    script:
        "../scripts/step.py"

