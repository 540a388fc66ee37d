"""Snakemake's call of step ``valid_search``; stand-alone: ``calstudy run valid_search --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

import json

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import valid_search

sm = snakemake  # noqa: F821 - set by Snakemake
with logged(sm.log[0]):
    valid_search.run(
        model=sm.wildcards.model,
        **json.loads(sm.params.settings),
        output=sm.output[0],
        provenance=Provenance.from_snakemake(sm, "valid_search", ["--model", sm.wildcards.model, "--output", sm.output[0]]),
    )
