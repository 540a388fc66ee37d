"""Snakemake's call of step ``linear_chunk``; stand-alone: ``calstudy run linear_chunk --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import linear_chunk

sm = snakemake  # noqa: F821 - set by Snakemake
index, count = int(sm.wildcards.chunk), int(sm.params.chunks)
args = ["--grid", sm.input.grid, "--index", index, "--count", count, "--output", sm.output[0]]
with logged(sm.log[0]):
    linear_chunk.run(
        grid=sm.input.grid,
        index=index,
        count=count,
        output=sm.output[0],
        provenance=Provenance.from_snakemake(sm, "linear_chunk", args, uses_config=False),
    )
