# Step 2 — linear stage: eigenanalysis over each grid, split into chunks (one job each, e.g. one
# cluster job per chunk), then merged: modes tracked through the sweep, critical values located.
# A sweep of one chunk (config chunks: 1) skips the chunk job: the merge computes it directly.
# A stability map (two axes) is split by rows: each chunk tracks the modes along its rows and keeps
# no mode shape per point; the merge reads the chunk files one at a time (calstudy.studies.sweep).
# A 10^6-point map in two chunks: config/dense_map.yaml, timed by scripts/bench_dense_map.py.


rule linear_chunk:
    input:
        grid="results/grid/{sweep}.nc",
    output:
        temp("results/linear/{sweep}/chunk_{chunk}.nc"),
    params:
        **step_params("linear_chunk"),
        chunks=lambda wildcards: PLAN.chunk_count(config, wildcards.sweep),
    log:
        "logs/linear/{sweep}/chunk_{chunk}.log",
    benchmark:
        "benchmarks/linear/{sweep}/chunk_{chunk}.tsv"
    resources:
        mem_mb=4000,
        runtime=60,
    script:
        "../scripts/step.py"


rule linear:
    input:
        grid="results/grid/{sweep}.nc",
        chunks=chunk_files,
    output:
        "results/linear/{sweep}.nc",
    params:
        **step_params("linear"),
    log:
        "logs/linear/{sweep}.log",
    benchmark:
        "benchmarks/linear/{sweep}.tsv"
    resources:
        mem_mb=8000,
        runtime=60,
    script:
        "../scripts/step.py"
