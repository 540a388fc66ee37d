"""Snakemake's call of step ``beyond_figure``; stand-alone: ``calstudy run beyond_figure --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

from calstudy.pipeline.provenance import logged
from calstudy.pipeline.steps import beyond_figure

sm = snakemake  # noqa: F821 - set by Snakemake
with logged(sm.log[0]):
    beyond_figure.run(dataset=sm.input.dataset, png=sm.output.png)
