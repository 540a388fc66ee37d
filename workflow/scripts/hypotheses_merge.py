"""Snakemake's call of step ``hypotheses_merge``; stand-alone: ``calstudy run hypotheses_merge --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

import json

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import hypotheses_merge

sm = snakemake  # noqa: F821 - set by Snakemake
datasets = list(sm.input.datasets)
args = [*datasets, "--nc", sm.output.nc, "--csv", sm.output.csv]
with logged(sm.log[0]):
    hypotheses_merge.run(
        datasets=datasets,
        **json.loads(sm.params.settings),
        nc=sm.output.nc,
        csv_path=sm.output.csv,
        provenance=Provenance.from_snakemake(sm, "hypotheses_merge", args),
    )
