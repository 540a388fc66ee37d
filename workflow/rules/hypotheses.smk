# Issue 9: the hypothesis table (calstudy.studies.hypotheses). The variant combination is a
# dimension of the linear stage: one job per combination, results/hypotheses/{combination}.nc,
# whose params carry a digest of the step's own import closure plus the sources of exactly the variant
# modules it applies (calstudy.pipeline.sources on calstudy.physics.variants.variant_module), so editing
# one variant reruns only its combinations (tests/pipeline/test_hypotheses_dag.py). Then the merge (NetCDF
# and CSV, ranked), the figure (Figures 6-8 of the best or closest beside the faithful model) and
# the report section (REPORT_EXTRA_INPUTS).

import re

HYPOTHESES = settings.hypothesis_combinations(config)


wildcard_constraints:
    combination="|".join(re.escape(c) for c in HYPOTHESES) or "(?!)",


localrules:
    hypotheses_summary,
    hypotheses_figure,


rule hypotheses:
    output:
        "results/hypotheses/{combination}.nc",
    params:
        **step_params("hypotheses", code=hypothesis_digest),
    log:
        "logs/hypotheses/{combination}.log",
    benchmark:
        "benchmarks/hypotheses/{combination}.tsv"
    resources:
        mem_mb=2000,
        runtime=30,
    script:
        "../scripts/step.py"


rule hypotheses_merge:
    input:
        datasets=expand("results/hypotheses/{combination}.nc", combination=HYPOTHESES),
    output:
        nc="results/hypotheses.nc",
        csv="reports/hypotheses.csv",
    params:
        **step_params("hypotheses_merge"),
    log:
        "logs/hypotheses/merge.log",
    benchmark:
        "benchmarks/hypotheses/merge.tsv"
    script:
        "../scripts/step.py"


rule hypotheses_figure:
    input:
        dataset="results/hypotheses.nc",
    output:
        png="reports/hypotheses.png",
        vector="reports/hypotheses.svg",
    params:
        **step_params("hypotheses_figure"),
    log:
        "logs/hypotheses/figure.log",
    benchmark:
        "benchmarks/hypotheses/figure.tsv"
    script:
        "../scripts/step.py"


rule hypotheses_summary:
    input:
        dataset="results/hypotheses.nc",
    output:
        md="reports/hypotheses.md",
    params:
        **step_params("hypotheses_summary"),
    log:
        "logs/hypotheses/summary.log",
    benchmark:
        "benchmarks/hypotheses/summary.tsv"
    script:
        "../scripts/step.py"

