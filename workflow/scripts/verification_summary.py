"""Snakemake's call of step ``verification_summary``; stand-alone: ``calstudy run verification_summary --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import verification_summary

sm = snakemake  # noqa: F821 - set by Snakemake
tables = list(sm.input.tables)
args = [*tables, "--md", sm.output.md]
with logged(sm.log[0]):
    verification_summary.run(
        tables=tables,
        md=sm.output.md,
        provenance=Provenance.from_snakemake(sm, "verification_summary", args, uses_config=False),
    )
