"""Snakemake's call of one batch of step ``verify`` (``verify.run_batch``); stand-alone: ``calstudy run verify --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

import json

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import verify

sm = snakemake  # noqa: F821 - set by Snakemake
model = sm.wildcards.model
# the stand-alone command that writes the same trajectories (and the whole table)
args = ["--model", model, "--output", f"results/verification/{model}.nc", "--trajectories", f"results/trajectories/{model}"]
with logged(sm.log[0]):
    verify.run_batch(
        model=model,
        **json.loads(sm.params.settings),
        index=int(sm.wildcards.batch),
        count=int(sm.params.batches),
        output=sm.output.table,
        trajectories=sm.output.trajectories,
        provenance=Provenance.from_snakemake(sm, "verify", args),
    )
