"""Snakemake's call of step ``hypotheses_figure``; stand-alone: ``calstudy run hypotheses_figure --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

import json

from calstudy.pipeline.provenance import logged
from calstudy.pipeline.steps import hypotheses_figure

sm = snakemake  # noqa: F821 - set by Snakemake
with logged(sm.log[0]):
    hypotheses_figure.run(dataset=sm.input.dataset, png=sm.output.png, vector=sm.output.vector, **json.loads(sm.params.settings))
