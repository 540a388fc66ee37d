# Step 1 — parameter grids: every model parameter at every point of a declared sweep
# (calstudy.pipeline.steps.grid; every point is checked there before anything is written).


rule grid:
    output:
        "results/grid/{sweep}.nc",
    params:
        **step_params("grid"),
    log:
        "logs/grid/{sweep}.log",
    benchmark:
        "benchmarks/grid/{sweep}.tsv"
    script:
        "../scripts/step.py"
