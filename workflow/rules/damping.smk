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
        code=step_digest("damping"),
        settings=lambda wildcards: settings.as_json(settings.damping(config, wildcards.damping_case)),
    threads: 1
    log:
        "logs/damping/{damping_case}.log",
    benchmark:
        "benchmarks/damping/{damping_case}.tsv"
    resources:
        mem_mb=2000,
        runtime=20,
    script:
        "../scripts/damping.py"


rule damping_figure:
    input:
        datasets=expand("results/damping/{damping_case}.nc", damping_case=DAMPING_CASES),
    output:
        png=report("reports/damping.png", caption="../report/damping.rst", category="8. Sec. 2: coincidence and damping"),
    params:
        code=step_digest("damping_figure"),
    threads: 1
    log:
        "logs/damping/figure.log",
    benchmark:
        "benchmarks/damping/figure.tsv"
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/damping_figure.py"


rule damping_summary:
    input:
        datasets=expand("results/damping/{damping_case}.nc", damping_case=DAMPING_CASES),
    output:
        md="reports/damping.md",
    params:
        code=step_digest("damping_summary"),
    threads: 1
    log:
        "logs/damping/summary.log",
    benchmark:
        "benchmarks/damping/summary.tsv"
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/damping_summary.py"


REPORT_EXTRA_INPUTS.update(
    {
        "damping": "reports/damping.md",
        "damping_figure": "reports/damping.png",
    }
)
