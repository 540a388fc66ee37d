"""Snakemake's call of every step: the rule's ``params.step`` names the step, its declaration maps the job onto it.

One script for every rule (``calstudy.pipeline.declaration.run_job``): the step's ``run`` gets the
job's wildcards, params, inputs and outputs under the names its declaration gives them, its
settings from the rule's params and the provenance whose command is ``calstudy run STEP ...``.
"""

from calstudy.pipeline.worker import delegate

delegate(snakemake, __file__)  # in the run's warm worker if there is one (calstudy.pipeline.worker)

from calstudy.pipeline.declaration import run_job
from calstudy.pipeline.steps import declared

run_job(declared(snakemake.params.step), snakemake)
