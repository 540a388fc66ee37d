"""Snakemake's call of step ``hypotheses_summary``; stand-alone: ``calstudy run hypotheses_summary --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import hypotheses_summary

sm = snakemake  # noqa: F821 - set by Snakemake
args = ["--dataset", sm.input.dataset, "--md", sm.output.md]
with logged(sm.log[0]):
    hypotheses_summary.run(
        dataset=sm.input.dataset,
        md=sm.output.md,
        provenance=Provenance.from_snakemake(sm, "hypotheses_summary", args, uses_config=False),
    )
