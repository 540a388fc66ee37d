"""Snakemake's call of step ``nonlinear_summaries``; stand-alone: ``calstudy run nonlinear_summaries --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

from calstudy.pipeline.provenance import logged
from calstudy.pipeline.steps import nonlinear_summaries

sm = snakemake  # noqa: F821 - set by Snakemake
with logged(sm.log[0]):
    nonlinear_summaries.run(
        scans=list(sm.input.scans),
        contributions=list(sm.input.contributions),
        sensitivities=list(sm.input.sensitivities),
        scan_md=sm.output.scan_md,
        mechanism_md=sm.output.mechanism_md,
    )
