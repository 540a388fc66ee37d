"""Snakemake's call of step ``beyond`` (simulation only); stand-alone: ``calstudy run beyond --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

import json

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import beyond

sm = snakemake  # noqa: F821 - set by Snakemake
args = ["--case", sm.wildcards.case, "--output", sm.output.dataset, "--trajectories", sm.output.trajectories]
with logged(sm.log[0]):
    beyond.run(
        name=sm.wildcards.case,
        **json.loads(sm.params.settings),
        output=sm.output.dataset,
        trajectories=sm.output.trajectories,
        provenance=Provenance.from_snakemake(sm, "beyond", args),
    )
