"""One module per workflow step, each with one entry function ``run`` taking explicit inputs, outputs and settings.

Snakemake's scripts (``workflow/scripts/<step>.py``) and ``calstudy run STEP`` call the same
function. A step module imports only what its step runs: the workflow makes the sources of
that import closure a digest in the rule's params (:func:`calstudy.pipeline.sources.step_digest`).

This ``__init__`` imports nothing.
"""

#: The steps, in workflow order (module names under this package).
STEPS = (
    "grid",
    "linear_chunk",
    "linear",
    "nominal",
    "figure",
    "verify",
    "verification_table",
    "verification_figure",
    "verification_summary",
    "beyond",
    "beyond_figure",
    "beyond_summary",
    "scan",
    "mechanism",
    "scan_figure",
    "nonlinear_summaries",
    "coincidence",
    "coincidence_figure",
    "coincidence_summary",
    "valid_search",
    "tuning",
    "validity_summary",
    "damping",
    "damping_figure",
    "damping_summary",
    "hypotheses",
    "hypotheses_merge",
    "hypotheses_figure",
    "hypotheses_summary",
    "report",
)
