# Step 1 — parameter grids: every model parameter at every point of a declared sweep.


rule grid:
    output:
        "results/grid/{sweep}.nc",
    params:
        sweep=sweep_entry,
        configfiles=CONFIGFILES,
    log:
        "logs/grid/{sweep}.log",
    benchmark:
        "benchmarks/grid/{sweep}.tsv"
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/grid.py"
