"""Snakemake's call of step ``linear``; stand-alone: ``calstudy run linear --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import linear

sm = snakemake  # noqa: F821 - set by Snakemake
chunks, compute = list(sm.input.chunks), bool(sm.params.compute)
sources = ["--compute"] if compute else [a for c in chunks for a in ("--chunk", c)]
args = ["--grid", sm.input.grid, *sources, "--output", sm.output[0]]
with logged(sm.log[0]):
    linear.run(
        grid=sm.input.grid,
        chunks=chunks,
        output=sm.output[0],
        compute=compute,
        provenance=Provenance.from_snakemake(sm, "linear", args, uses_config=False),
    )
