"""Snakemake's call of step ``coincidence_summary``; stand-alone: ``calstudy run coincidence_summary --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import coincidence_summary

sm = snakemake  # noqa: F821 - set by Snakemake
args = [*sm.input.datasets, "--md", sm.output.md]
with logged(sm.log[0]):
    coincidence_summary.run(
        datasets=list(sm.input.datasets),
        md=sm.output.md,
        provenance=Provenance.from_snakemake(sm, "coincidence_summary", args, uses_config=False),
    )
