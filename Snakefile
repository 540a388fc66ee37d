# calstudy — the study pipeline: config -> parameter grids -> eigenanalysis datasets -> figures -> report.
#
#   snakemake -j2 reports                              # the full default study (config/config.yaml)
#   snakemake -j2 reports --configfile config/ci.yaml  # the same study, coarse (CI)
#
# One .smk per step under workflow/rules/; each workflow/scripts/<step>.py is a few lines that
# call the step's function in calstudy.pipeline.steps (the same function as `calstudy run STEP`);
# the configuration schema is package data (workflow/schemas/config.schema.yaml links to it).
# Each rule's params hold a digest of the calstudy sources its step imports and the settings
# it needs: a code or config edit reruns exactly the jobs it affects.
# Paths to the repository's own files are resolved from this file's directory, so the
# workflow runs from any working directory (--directory/-d) and can be included from another
# Snakefile: results/, reports/, logs/ and benchmarks/ are written below the working directory.

import os

from snakemake.utils import min_version

min_version("9.0")


configfile: os.path.join(workflow.current_basedir.get_path_or_uri(secret_free=True), "config", "config.yaml")


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"


include: "workflow/rules/targets.smk"


# The target. It lives here, not in an included file: the default target must be the first rule
# of the main Snakefile (`default_target:` inside an included file is lost, e.g. for --report).
# It asks for every documented output (study_outputs), not only the page: a deleted file is rebuilt.
rule reports:
    input:
        "reports/index.html",
        unpack(reports_inputs),


include: "workflow/rules/report.smk"
include: "workflow/rules/grid.smk"
include: "workflow/rules/linear.smk"
include: "workflow/rules/nominal.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/validity.smk"
include: "workflow/rules/coincidence.smk"
include: "workflow/rules/damping.smk"
include: "workflow/rules/hypotheses.smk"
