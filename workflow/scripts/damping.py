"""Snakemake's call of step ``damping``; stand-alone: ``calstudy run damping --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

import json

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import damping

sm = snakemake  # noqa: F821 - set by Snakemake
args = ["--case", sm.wildcards.damping_case, "--output", sm.output[0]]
with logged(sm.log[0]):
    damping.run(
        case=sm.wildcards.damping_case,
        **json.loads(sm.params.settings),
        output=sm.output[0],
        provenance=Provenance.from_snakemake(sm, "damping", args),
    )
