"""Snakemake's call of step ``mechanism``; stand-alone: ``calstudy run mechanism --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

import json

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import mechanism

sm = snakemake  # noqa: F821 - set by Snakemake
args = ["--model", sm.wildcards.model, "--contributions", sm.output.contributions, "--sensitivities", sm.output.sensitivities]
with logged(sm.log[0]):
    mechanism.run(
        model=sm.wildcards.model,
        **json.loads(sm.params.settings),
        contributions=sm.output.contributions,
        sensitivities=sm.output.sensitivities,
        provenance=Provenance.from_snakemake(sm, "mechanism", args),
    )
