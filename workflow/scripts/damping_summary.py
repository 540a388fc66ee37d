"""Snakemake's call of step ``damping_summary``; stand-alone: ``calstudy run damping_summary --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import damping_summary

sm = snakemake  # noqa: F821 - set by Snakemake
args = [*sm.input.datasets, "--md", sm.output.md]
with logged(sm.log[0]):
    damping_summary.run(
        datasets=list(sm.input.datasets),
        md=sm.output.md,
        provenance=Provenance.from_snakemake(sm, "damping_summary", args, uses_config=False),
    )
