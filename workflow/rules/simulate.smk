# Step 3b — beyond the linear stage: nonlinear verification simulations of every mode (with their
# NetCDF trajectories and Rerun recordings), runs at growing amplitude, random stability scans and
# the coupling/parameter sensitivities. Simulating, drawing and summarising are separate rules:
# restyling a figure or rewording a summary reruns no simulation. Each adds sections to the
# report (calstudy.pipeline.layout.report_sections).


localrules:
    verification_table,
    verification_figure,
    verification_summary,
    beyond_figure,
    beyond_summary,
    mechanism,
    scan_figure,
    nonlinear_summaries,


# The verification of a model of more than BATCH_CASES cases runs as several jobs
# (calstudy.pipeline.verification_jobs): batches of cases (contiguous), then per refinement round two
# slot jobs (the reference and half-amplitude runs, and the half-step runs, of every row still short
# of its uncertainty target: the same length, so both cores finish together; nothing to refine, an
# empty folder), then the merge into the model's table and trajectory folder. A model of one batch
# is one job (its rows are all there: it refines them itself; three jobs would cost more than they
# save). Every job builds the same plan and the runs of a batch do not interact: the split changes
# no number (scripts/compare_results.py).
# `calstudy run verify` does the same work in one process.

from calstudy.pipeline.verification_batches import SLOTS, batch_count

#: Refinement jobs per round.
VERIFY_SLOTS = len(SLOTS)
VERIFY_BATCHES = {m: batch_count(PLAN.verification_cases[m]) for m in VERIFY_MODELS}
VERIFY_ROUNDS = int(config["verification"]["refinements"])


wildcard_constraints:
    batch=r"\d+",
    round=r"\d+",
    slot=r"\d+",


rule verification_batch:
    output:
        table=temp("results/verification/{model}/batch{batch}.nc"),
        trajectories=temp(directory("results/verification/{model}/batch{batch}")),
    params:
        **step_params("verification_batch"),
        batches=lambda wildcards: VERIFY_BATCHES[wildcards.model],
    log:
        "logs/verify/{model}/batch{batch}.log",
    benchmark:
        "benchmarks/verify/{model}/batch{batch}.tsv"
    resources:
        mem_mb=4000,
        runtime=30,
    script:
        "../scripts/step.py"


rule verification_refine:
    input:
        tables=verify_batch_tables,
        earlier=lambda wildcards: verify_round_folders(wildcards.model, range(1, int(wildcards.round))),
    output:
        trajectories=temp(directory("results/verification/{model}/round{round}_slot{slot}")),
    params:
        **step_params("verification_refine"),
    log:
        "logs/verify/{model}/round{round}_slot{slot}.log",
    benchmark:
        "benchmarks/verify/{model}/round{round}_slot{slot}.tsv"
    resources:
        mem_mb=4000,
        runtime=60,
    script:
        "../scripts/step.py"


rule verify:
    input:
        tables=verify_batch_tables,
        parts=lambda wildcards: [p[: -len(".nc")] for p in verify_batch_tables(wildcards)],
        rounds=lambda wildcards: (
            verify_round_folders(wildcards.model, range(1, VERIFY_ROUNDS + 1)) if VERIFY_BATCHES[wildcards.model] > 1 else []
        ),
    output:
        table="results/verification/{model}.nc",
        trajectories=directory("results/trajectories/{model}"),
    params:
        **step_params("verify"),
    log:
        "logs/verify/{model}.log",
    benchmark:
        "benchmarks/verify/{model}.tsv"
    resources:
        mem_mb=4000,
        runtime=10,
    script:
        "../scripts/step.py"


rule verification_table:
    input:
        tables=expand("results/verification/{model}.nc", model=VERIFY_MODELS),
    output:
        csv=report("reports/verification.csv", caption="../report/verification.rst", category="4. Nonlinear verification"),
        nc="results/verification.nc",
    params:
        **step_params("verification_table"),
    log:
        "logs/verify/table.log",
    benchmark:
        "benchmarks/verify/table.tsv"
    script:
        "../scripts/step.py"


rule verification_figure:
    input:
        tables=expand("results/verification/{model}.nc", model=VERIFY_MODELS),
    output:
        png=report("reports/verification.png", caption="../report/verification.rst", category="4. Nonlinear verification"),
    params:
        **step_params("verification_figure"),
    log:
        "logs/verify/figure.log",
    benchmark:
        "benchmarks/verify/figure.tsv"
    script:
        "../scripts/step.py"


rule verification_summary:
    input:
        tables=expand("results/verification/{model}.nc", model=VERIFY_MODELS),
    output:
        md="reports/verification.md",
    params:
        **step_params("verification_summary"),
    log:
        "logs/verify/summary.log",
    benchmark:
        "benchmarks/verify/summary.tsv"
    script:
        "../scripts/step.py"


rule beyond:
    output:
        dataset="results/beyond/{case}.nc",
        trajectories=directory("results/trajectories/beyond_{case}"),
    params:
        **step_params("beyond"),
    log:
        "logs/beyond/{case}.log",
    benchmark:
        "benchmarks/beyond/{case}.tsv"
    resources:
        mem_mb=4000,
        runtime=60,
    script:
        "../scripts/step.py"


rule beyond_figure:
    input:
        dataset="results/beyond/{case}.nc",
    output:
        png=report("reports/beyond_{case}.png", caption="../report/beyond.rst", category="5. Beyond the linear range"),
    params:
        **step_params("beyond_figure"),
    log:
        "logs/beyond/{case}_figure.log",
    benchmark:
        "benchmarks/beyond/{case}_figure.tsv"
    script:
        "../scripts/step.py"


rule beyond_summary:
    input:
        dataset="results/beyond/{case}.nc",
    output:
        md="reports/beyond_{case}.md",
    params:
        **step_params("beyond_summary"),
    log:
        "logs/beyond/{case}_summary.log",
    benchmark:
        "benchmarks/beyond/{case}_summary.tsv"
    script:
        "../scripts/step.py"


rule scan:
    output:
        "results/scan/{model}.nc",
    params:
        **step_params("scan"),
    log:
        "logs/scan/{model}.log",
    benchmark:
        "benchmarks/scan/{model}.tsv"
    resources:
        mem_mb=4000,
        runtime=30,
    script:
        "../scripts/step.py"


rule mechanism:
    output:
        contributions="results/mechanism/{model}_contributions.nc",
        sensitivities="results/mechanism/{model}_sensitivities.nc",
    params:
        **step_params("mechanism"),
    log:
        "logs/mechanism/{model}.log",
    benchmark:
        "benchmarks/mechanism/{model}.tsv"
    script:
        "../scripts/step.py"


rule scan_figure:
    input:
        scans=expand("results/scan/{model}.nc", model=SCAN_MODELS),
    output:
        png=report("reports/scan.png", caption="../report/scan.rst", category="6. Where the model self-excites"),
    params:
        **step_params("scan_figure"),
    log:
        "logs/summaries/scan_figure.log",
    benchmark:
        "benchmarks/summaries/scan_figure.tsv"
    script:
        "../scripts/step.py"


rule nonlinear_summaries:
    input:
        scans=expand("results/scan/{model}.nc", model=SCAN_MODELS),
        contributions=expand("results/mechanism/{model}_contributions.nc", model=MECHANISM_MODELS),
        sensitivities=expand("results/mechanism/{model}_sensitivities.nc", model=MECHANISM_MODELS),
    output:
        scan_md="reports/scan.md",
        mechanism_md="reports/mechanism.md",
    params:
        **step_params("nonlinear_summaries"),
    log:
        "logs/summaries/nonlinear.log",
    benchmark:
        "benchmarks/summaries/nonlinear.tsv"
    script:
        "../scripts/step.py"

