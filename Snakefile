# calstudy — the study pipeline: config -> parameter grids -> eigenanalysis datasets -> figures -> report.
#
#   snakemake -j2 reports                              # the full default study (config/config.yaml)
#   snakemake -j2 reports --configfile config/ci.yaml  # the same study, coarse (CI)
#
# One .smk per stage under workflow/rules/; every rule runs workflow/scripts/step.py, which maps the
# job onto the declaration of the step its params name (calstudy.pipeline.steps: the same function
# and the same command as `calstudy run STEP`); the configuration schema is package data
# (workflow/schemas/config.schema.yaml links to it).
# Each rule's params hold a digest of the calstudy sources its step imports and the settings
# it needs: a code or config edit reruns exactly the jobs it affects.
# Paths to the repository's own files are resolved from this file's directory, so the
# workflow runs from any working directory (--directory/-d) and can be included from another
# Snakefile: results/, reports/, logs/ and benchmarks/ are written below the working directory.

import glob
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


# Every other .smk under workflow/rules/ is a stage: a new one is picked up without an edit here.
for _stage in sorted(glob.glob(os.path.join(workflow.current_basedir.get_path_or_uri(secret_free=True), "workflow", "rules", "*.smk"))):
    if os.path.basename(_stage) not in ("common.smk", "targets.smk"):

        include: _stage
