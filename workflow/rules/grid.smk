# Step 1 — parameter grids: every model parameter at every point of a declared sweep
# (calstudy.pipeline.steps.grid; every point is checked there before anything is written).


rule grid:
    output:
        "results/grid/{sweep}.nc",
    params:
        code=step_digest("grid"),
        settings=lambda wildcards: settings.as_json(settings.grid(config, wildcards.sweep)),
    threads: 1
    log:
        "logs/grid/{sweep}.log",
    benchmark:
        "benchmarks/grid/{sweep}.tsv"
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/grid.py"
