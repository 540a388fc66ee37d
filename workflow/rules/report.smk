# Step 5 — reports/index.html (the Snakefile's target rule `reports` asks for it), one self-contained page (figures embedded) with the
# nominal eigenvalue tables, Figures 6-8, the claims table, the errata and the provenance.
# Later stages add inputs (and so report sections) through REPORT_EXTRA_INPUTS (common.smk).


rule report_html:
    input:
        unpack(report_inputs),
    output:
        "reports/index.html",
    params:
        config=json.dumps(config, sort_keys=True),
        config_sha256=CONFIG_SHA256,
        cli_configfiles=CLI_CONFIGFILES,
        configfiles=CONFIGFILES,
        extra=lambda wildcards: list(REPORT_EXTRA_INPUTS),  # insertion order = section order
    log:
        "logs/report/index.log",
    benchmark:
        "benchmarks/report/index.tsv"
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/report.py"
