"""Snakemake's call of step ``coincidence_figure``; stand-alone: ``calstudy run coincidence_figure --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

from calstudy.pipeline.provenance import logged
from calstudy.pipeline.steps import coincidence_figure

sm = snakemake  # noqa: F821 - set by Snakemake
with logged(sm.log[0]):
    coincidence_figure.run(datasets=list(sm.input.datasets), condition_png=sm.output.condition, secular_png=sm.output.secular)
