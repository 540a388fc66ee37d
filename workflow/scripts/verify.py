"""Snakemake's call of step ``verify``: the merge of its batch and refinement jobs (``calstudy run verify --help``)."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

import json

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import verify

sm = snakemake  # noqa: F821 - set by Snakemake
args = ["--model", sm.wildcards.model, "--output", sm.output.table, "--trajectories", sm.output.trajectories]
settings = json.loads(sm.params.settings)
folders = list(sm.input.rounds)
slots = len(verify.SLOTS)
with logged(sm.log[0]):
    if not sm.input.tables:  # a model of one batch: the whole verification (refinement included) in this job
        verify.run(
            model=sm.wildcards.model,
            **settings,
            output=sm.output.table,
            trajectories=sm.output.trajectories,
            provenance=Provenance.from_snakemake(sm, "verify", args),
        )
    else:
        verify.merge(
            model=sm.wildcards.model,
            **settings,
            tables=list(sm.input.tables),
            parts=list(sm.input.parts),
            rounds=[folders[i : i + slots] for i in range(0, len(folders), slots)],
            output=sm.output.table,
            trajectories=sm.output.trajectories,
            provenance=Provenance.from_snakemake(sm, "verify", args),
        )
