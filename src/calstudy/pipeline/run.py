"""``calstudy run STEP ...``: one workflow step on its own, through the same function Snakemake calls.

The arguments of each step are made from its declaration (:mod:`calstudy.pipeline.declaration`),
the same one the workflow maps a job onto, so the command written into every output's
``history`` is a command of this parser. Steps that read the configuration take
``--configfile`` (repeatable, merged in order; default ``config/config.yaml`` of the working
directory) and get their settings from it exactly as the workflow does, e.g.::

    calstudy run grid --configfile config/config.yaml --sweep damping --output results/grid/damping.nc
    calstudy run figure --configfile config/config.yaml --kind figure6 --linear results/linear/damping.nc \\
        --png reports/figure6.png --vector reports/figure6.svg
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from calstudy.pipeline import declaration
from calstudy.pipeline.provenance import logged
from calstudy.pipeline.steps import declared, step_names
from calstudy.pipeline.study import Study

__all__ = ["add_run_parser", "run_step"]

DEFAULT_CONFIG = Path("config") / "config.yaml"


def add_run_parser(sub: Any) -> None:
    """Add ``run STEP ...`` to the ``calstudy`` sub-command parsers ``sub``, one sub-command per declared step."""
    run = sub.add_parser("run", help="run one workflow step on its own (the function Snakemake calls)")
    steps = run.add_subparsers(dest="step", required=True, metavar="STEP")
    for name in step_names():
        step = declared(name)
        p = steps.add_parser(name, help=step.help, description=step.help)
        declaration.add_arguments(step, p, str(DEFAULT_CONFIG))


def run_step(args: argparse.Namespace) -> int:
    """Run the step chosen on the command line (``args`` from :func:`add_run_parser`); return 0."""
    step = declared(args.step)
    with logged(None):
        study = Study.from_files(args.configfile or [str(DEFAULT_CONFIG)]) if step.reads_config else None
        values = declaration.values_from_args(step, args, study)
        settings = declaration.settings_of(step, study, values) if study is not None else None
        declaration.call(step, values, study, settings)
    return 0
