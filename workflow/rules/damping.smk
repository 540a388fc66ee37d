# What small damping does near the coincidence (issue 10, items 2-3; Sec. 2 after Eq. (11)): maps of
# max σ over the bearing dampings and the detuning, the boundary by root-finding, Ziegler's pendulum as
# the reference, the two-roller damping-distribution search (calstudy.studies.damping_paradox).
# Computing, drawing and summarising are separate rules. The summary and figure belong to the report
# section "Coincident frequencies and damping (Sec. 2)", after the coincidence part (coincidence.smk).

DAMPING_CASES = list(config["damping"]["cases"])


wildcard_constraints:
    damping_case="|".join(DAMPING_CASES) or "(?!)",


localrules:
    damping_figure,
    damping_summary,


rule damping:
    output:
        "results/damping/{damping_case}.nc",
    params:
        **step_params("damping"),
    log:
        "logs/damping/{damping_case}.log",
    benchmark:
        "benchmarks/damping/{damping_case}.tsv"
    script:
        "../scripts/step.py"


rule damping_figure:
    input:
        datasets=expand("results/damping/{damping_case}.nc", damping_case=DAMPING_CASES),
    output:
        png=report("reports/damping.png", caption="../report/damping.rst", category="8. Sec. 2: coincidence and damping"),
    params:
        **step_params("damping_figure"),
    log:
        "logs/damping/figure.log",
    benchmark:
        "benchmarks/damping/figure.tsv"
    script:
        "../scripts/step.py"


rule damping_summary:
    input:
        datasets=expand("results/damping/{damping_case}.nc", damping_case=DAMPING_CASES),
    output:
        md="reports/damping.md",
    params:
        **step_params("damping_summary"),
    log:
        "logs/damping/summary.log",
    benchmark:
        "benchmarks/damping/summary.tsv"
    script:
        "../scripts/step.py"

