"""Snakemake's call of one refinement job of step ``verify`` (``verify.run_refinement``; ``calstudy run verify``)."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

import json

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import verify

sm = snakemake  # noqa: F821 - set by Snakemake
model = sm.wildcards.model
# the stand-alone command that writes the same trajectories (and the whole table)
args = ["--model", model, "--output", f"results/verification/{model}.nc", "--trajectories", f"results/trajectories/{model}"]
folders = list(sm.input.earlier)
slots = len(verify.SLOTS)
with logged(sm.log[0]):
    verify.run_refinement(
        model=model,
        **json.loads(sm.params.settings),
        round_index=int(sm.wildcards.round),
        slot=int(sm.wildcards.slot),
        tables=list(sm.input.tables),
        earlier=[folders[i : i + slots] for i in range(0, len(folders), slots)],
        trajectories=sm.output.trajectories,
        provenance=Provenance.from_snakemake(sm, "verify", args),
    )
