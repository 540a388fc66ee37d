# Step 3 — nominal eigenvalue tables: every model at its base parameters (config models.<model>),
# results/nominal/<model>.nc. One job for all models (each table is a single eigenanalysis).


localrules:
    nominal,


rule nominal:
    output:
        [f"results/nominal/{m}.nc" for m in NOMINAL_MODELS],
    params:
        code=step_digest("nominal"),
        models=NOMINAL_MODELS,
        settings=settings.as_json(settings.nominal(config, NOMINAL_MODELS)),
    threads: 1
    log:
        "logs/nominal/nominal.log",
    benchmark:
        "benchmarks/nominal/nominal.tsv"
    resources:
        mem_mb=1000,
        runtime=10,
    script:
        "../scripts/nominal.py"
