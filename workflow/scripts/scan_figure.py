"""Snakemake's call of step ``scan_figure``; stand-alone: ``calstudy run scan_figure --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

from calstudy.pipeline.provenance import logged
from calstudy.pipeline.steps import scan_figure

sm = snakemake  # noqa: F821 - set by Snakemake
with logged(sm.log[0]):
    scan_figure.run(scans=list(sm.input.scans), png=sm.output.png)
