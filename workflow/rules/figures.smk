# Step 4 — figures, drawn only from the stored datasets (calstudy.pipeline.steps.figure): the
# paper's Figures 6-8 (one wildcard rule, n = 6|7|8), the stability maps and the further root
# loci; PNG plus an SVG vector copy. Cheap: run on the submitting host (localrules).


localrules:
    paper_figure,
    stability_map,
    root_locus,


rule paper_figure:
    input:
        linear=paper_figure_data,
    output:
        png=report("reports/figure{n}.png", caption="../report/paper_figure.rst", category="1. The paper's Figures 6-8"),
        vector="reports/figure{n}.svg",
    params:
        **step_params("figure"),
        kind=lambda wildcards: f"figure{wildcards.n}",
    log:
        "logs/figures/figure{n}.log",
    benchmark:
        "benchmarks/figures/figure{n}.tsv"
    script:
        "../scripts/step.py"


rule stability_map:
    input:
        linear="results/linear/{sweep}.nc",
    output:
        png=report(
            "reports/stability_map_{sweep}.png",
            caption="../report/stability_map.rst",
            category="2. Stability maps",
            subcategory="{sweep}",
        ),
        vector="reports/stability_map_{sweep}.svg",
    params:
        **step_params("figure"),
        kind="stability_map",
    log:
        "logs/figures/stability_map_{sweep}.log",
    benchmark:
        "benchmarks/figures/stability_map_{sweep}.tsv"
    script:
        "../scripts/step.py"


rule root_locus:
    input:
        linear="results/linear/{sweep}.nc",
    output:
        png=report(
            "reports/sweep_{sweep}.png",
            caption="../report/sweep.rst",
            category="3. Further sweeps",
            subcategory="{sweep}",
        ),
        vector="reports/sweep_{sweep}.svg",
    params:
        **step_params("figure"),
        kind="sweep",
    log:
        "logs/figures/sweep_{sweep}.log",
    benchmark:
        "benchmarks/figures/sweep_{sweep}.tsv"
    script:
        "../scripts/step.py"
