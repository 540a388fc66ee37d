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
        code=step_digest("valid_search"),
        settings=lambda wildcards: settings.as_json(settings.valid_search(config, wildcards.model)),
    threads: 1
    log:
        "logs/validity/{model}.log",
    benchmark:
        "benchmarks/validity/{model}.tsv"
    resources:
        mem_mb=4000,
        runtime=30,
    script:
        "../scripts/valid_search.py"


rule tuning:
    output:
        "results/validity/tuning_{sweep}.nc",
    params:
        code=step_digest("tuning"),
        settings=lambda wildcards: settings.as_json(settings.tuning(config, wildcards.sweep)),
    threads: 1
    log:
        "logs/validity/tuning_{sweep}.log",
    benchmark:
        "benchmarks/validity/tuning_{sweep}.tsv"
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/tuning.py"


rule validity_summary:
    input:
        searches=expand("results/validity/{model}.nc", model=VALIDITY_MODELS),
        tunings=expand("results/validity/tuning_{sweep}.nc", sweep=TUNED_SWEEPS),
    output:
        md="reports/validity.md",
        png=report("reports/validity.png", caption="../report/validity.rst", category="7. Validity"),
    params:
        code=step_digest("validity_summary"),
    threads: 1
    log:
        "logs/validity/summary.log",
    benchmark:
        "benchmarks/validity/summary.tsv"
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/validity_summary.py"


REPORT_EXTRA_INPUTS.update(
    {
        "valid_domain_search": "reports/validity.md",
        "valid_domain_search_figure": "reports/validity.png",
    }
)
