"""Snakemake's call of step ``nominal``, once per model; stand-alone: ``calstudy run nominal --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

import json

from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import nominal

sm = snakemake  # noqa: F821 - set by Snakemake
overrides = json.loads(sm.params.settings)["overrides"]
with logged(sm.log[0]):
    for model, path in zip(sm.params.models, sm.output, strict=True):
        prov = Provenance.from_snakemake(sm, "nominal", ["--model", model, "--output", path])
        nominal.run(model=model, overrides=overrides[model], output=path, provenance=prov)
