"""Snakemake's call of step ``hypotheses``; stand-alone: ``calstudy run hypotheses --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

import json

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import hypotheses

sm = snakemake  # noqa: F821 - set by Snakemake
args = ["--combination", sm.wildcards.combination, "--output", sm.output[0]]
with logged(sm.log[0]):
    hypotheses.run(
        **json.loads(sm.params.settings),
        output=sm.output[0],
        provenance=Provenance.from_snakemake(sm, "hypotheses", args),
    )
