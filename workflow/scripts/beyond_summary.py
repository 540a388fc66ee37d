"""Snakemake's call of step ``beyond_summary``; stand-alone: ``calstudy run beyond_summary --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

import json

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import beyond_summary

sm = snakemake  # noqa: F821 - set by Snakemake
args = ["--case", sm.wildcards.case, "--dataset", sm.input.dataset, "--md", sm.output.md]
with logged(sm.log[0]):
    beyond_summary.run(
        name=sm.wildcards.case,
        **json.loads(sm.params.settings),
        dataset=sm.input.dataset,
        md=sm.output.md,
        provenance=Provenance.from_snakemake(sm, "beyond_summary", args),
    )
