"""Snakemake's call of step ``grid`` (calstudy.pipeline.steps.grid); stand-alone: ``calstudy run grid --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

import json

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import grid

sm = snakemake  # noqa: F821 - set by Snakemake
with logged(sm.log[0]):
    grid.run(
        sweep=sm.wildcards.sweep,
        settings=json.loads(sm.params.settings),
        output=sm.output[0],
        provenance=Provenance.from_snakemake(sm, "grid", ["--sweep", sm.wildcards.sweep, "--output", sm.output[0]]),
    )
