"""Snakemake's call of step ``validity_summary``; stand-alone: ``calstudy run validity_summary --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

from calstudy.pipeline.provenance import logged
from calstudy.pipeline.steps import validity_summary

sm = snakemake  # noqa: F821 - set by Snakemake
with logged(sm.log[0]):
    validity_summary.run(searches=list(sm.input.searches), tunings=list(sm.input.tunings), md=sm.output.md, png=sm.output.png)
