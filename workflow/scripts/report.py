"""Snakemake's call of step ``report``; stand-alone: ``calstudy run report --help``."""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # noqa: F821 - in the run's warm worker if there is one (calstudy.pipeline.worker)

import json
import os

from calstudy.pipeline.provenance import CONFIGFILES_ENV, logged
from calstudy.pipeline.steps import report

sm = snakemake  # noqa: F821 - set by Snakemake
with logged(sm.log[0]):
    report.run(
        settings=json.loads(sm.params.settings),
        nominal=list(sm.input.nominal),
        linear=list(sm.input.linear),
        grids=list(sm.input.grids),
        paper_figures=list(sm.input.figures),
        maps=list(sm.input.maps),
        root_loci=list(sm.input.root_loci),
        errata=sm.input.errata,
        captions=list(sm.input.captions),
        extras={key: sm.input[key] for key in sm.params.extra},
        output=sm.output[0],
        config=sm.config,  # the provenance section only (its text and SHA-256)
        cli_configfiles=json.loads(os.environ.get(CONFIGFILES_ENV, "[]"))[1:],  # after config/config.yaml
    )
