"""Snakemake's call of step ``tuning``; stand-alone: ``calstudy run tuning --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

import json

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import tuning

sm = snakemake  # noqa: F821 - set by Snakemake
with logged(sm.log[0]):
    tuning.run(
        sweep=sm.wildcards.sweep,
        **json.loads(sm.params.settings),
        output=sm.output[0],
        provenance=Provenance.from_snakemake(sm, "tuning", ["--sweep", sm.wildcards.sweep, "--output", sm.output[0]]),
    )
