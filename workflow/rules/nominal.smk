# Step 3 — nominal eigenvalue tables: every model at its base parameters (config models.<model>),
# results/nominal/<model>.nc. One job for all models (each table is a single eigenanalysis).


rule nominal:
    output:
        [f"results/nominal/{m}.nc" for m in NOMINAL_MODELS],
    params:
        models=NOMINAL_MODELS,
        overrides=json.dumps({m: config["models"].get(m, {}) for m in NOMINAL_MODELS}, sort_keys=True),
        configfiles=CONFIGFILES,
    log:
        "logs/nominal/nominal.log",
    benchmark:
        "benchmarks/nominal/nominal.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/nominal.py"
