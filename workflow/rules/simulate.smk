# Step 3b — beyond the linear stage: nonlinear verification simulations of every mode (with their
# NetCDF trajectories and Rerun recordings), runs at growing amplitude, random stability scans and
# the coupling/parameter sensitivities. Each adds sections to the report (REPORT_EXTRA_INPUTS).


rule verify:
    output:
        table="results/verification/{model}.nc",
        trajectories=directory("results/trajectories/{model}"),
    params:
        cases=lambda wildcards: json.dumps(verification_cases(wildcards.model), sort_keys=True),
        periods=config["verification"]["periods"],
        refinements=config["verification"]["refinements"],
        recordings=config["verification"]["recordings"],
        configfiles=CONFIGFILES,
    log:
        "logs/verify/{model}.log",
    benchmark:
        "benchmarks/verify/{model}.tsv"
    resources:
        mem_mb=4000,
        runtime=60,
    script:
        "../scripts/verify.py"


rule verification_table:
    input:
        tables=expand("results/verification/{model}.nc", model=VERIFY_MODELS),
    output:
        csv=report("reports/verification.csv", caption="../report/verification.rst", category="3. Nonlinear verification"),
        nc="results/verification.nc",
        png=report("reports/verification.png", caption="../report/verification.rst", category="3. Nonlinear verification"),
        md="reports/verification.md",
    params:
        configfiles=CONFIGFILES,
    log:
        "logs/verify/table.log",
    benchmark:
        "benchmarks/verify/table.tsv"
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/verification_table.py"


rule beyond:
    output:
        dataset="results/beyond/{case}.nc",
        trajectories=directory("results/trajectories/beyond_{case}"),
        png=report("reports/beyond_{case}.png", caption="../report/beyond.rst", category="4. Beyond the linear range"),
        md="reports/beyond_{case}.md",
    params:
        case=lambda wildcards: json.dumps(config["beyond"]["cases"][wildcards.case], sort_keys=True),
        base=lambda wildcards: json.dumps(config["models"].get(config["beyond"]["cases"][wildcards.case]["model"], {})),
        recordings=config["verification"]["recordings"],
        configfiles=CONFIGFILES,
    log:
        "logs/beyond/{case}.log",
    benchmark:
        "benchmarks/beyond/{case}.tsv"
    resources:
        mem_mb=4000,
        runtime=60,
    script:
        "../scripts/beyond.py"


rule scan:
    output:
        "results/scan/{model}.nc",
    params:
        samples=config["scan"]["samples"],
        seed=config["scan"]["seed"],
        configfiles=CONFIGFILES,
    log:
        "logs/scan/{model}.log",
    benchmark:
        "benchmarks/scan/{model}.tsv"
    resources:
        mem_mb=4000,
        runtime=30,
    script:
        "../scripts/scan.py"


rule mechanism:
    output:
        contributions="results/mechanism/{model}_contributions.nc",
        sensitivities="results/mechanism/{model}_sensitivities.nc",
    params:
        overrides=lambda wildcards: json.dumps(config["models"].get(wildcards.model, {})),
        configfiles=CONFIGFILES,
    log:
        "logs/mechanism/{model}.log",
    benchmark:
        "benchmarks/mechanism/{model}.tsv"
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/mechanism.py"


rule nonlinear_summaries:
    input:
        scans=expand("results/scan/{model}.nc", model=SCAN_MODELS),
        contributions=expand("results/mechanism/{model}_contributions.nc", model=MECHANISM_MODELS),
        sensitivities=expand("results/mechanism/{model}_sensitivities.nc", model=MECHANISM_MODELS),
    output:
        scan_md="reports/scan.md",
        scan_png=report("reports/scan.png", caption="../report/scan.rst", category="5. Where the model self-excites"),
        mechanism_md="reports/mechanism.md",
    params:
        configfiles=CONFIGFILES,
    log:
        "logs/summaries/nonlinear.log",
    benchmark:
        "benchmarks/summaries/nonlinear.tsv"
    resources:
        mem_mb=2000,
        runtime=10,
    script:
        "../scripts/nonlinear_summaries.py"


REPORT_EXTRA_INPUTS.update(
    {
        "nonlinear_verification": "reports/verification.md",
        "verification_figure": "reports/verification.png",
        "verification_table": "reports/verification.csv",
        **{
            key: path
            for case in BEYOND_CASES
            for key, path in (
                (f"beyond_linear_{case}", f"reports/beyond_{case}.md"),
                (f"beyond_linear_{case}_figure", f"reports/beyond_{case}.png"),
            )
        },
        "mechanism": "reports/mechanism.md",
        "random_stability_scan": "reports/scan.md",
        "random_stability_scan_figure": "reports/scan.png",
    }
)
