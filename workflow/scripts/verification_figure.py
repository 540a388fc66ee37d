"""Snakemake's call of step ``verification_figure``; stand-alone: ``calstudy run verification_figure --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

from calstudy.pipeline.provenance import logged
from calstudy.pipeline.steps import verification_figure

sm = snakemake  # noqa: F821 - set by Snakemake
with logged(sm.log[0]):
    verification_figure.run(tables=list(sm.input.tables), png=sm.output.png)
