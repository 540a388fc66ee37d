"""Snakemake's call of step ``verification_table``; stand-alone: ``calstudy run verification_table --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import verification_table

sm = snakemake  # noqa: F821 - set by Snakemake
tables = list(sm.input.tables)
args = [*tables, "--csv", sm.output.csv, "--nc", sm.output.nc]
with logged(sm.log[0]):
    verification_table.run(
        tables=tables,
        csv_path=sm.output.csv,
        nc=sm.output.nc,
        provenance=Provenance.from_snakemake(sm, "verification_table", args),
    )
