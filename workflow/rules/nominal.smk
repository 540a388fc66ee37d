# Step 3 — nominal eigenvalue tables: every model at its base parameters (config models.<model>),
# results/nominal/<model>.nc. One job for all models (each table is a single eigenanalysis).


localrules:
    nominal,


rule nominal:
    output:
        [f"results/nominal/{m}.nc" for m in NOMINAL_MODELS],
    params:
        **step_params("nominal"),
    log:
        "logs/nominal/nominal.log",
    benchmark:
        "benchmarks/nominal/nominal.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/step.py"
