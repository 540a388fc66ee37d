"""Provenance of a step's outputs, and the log every job writes.

A :class:`Provenance` carries what is written into the outputs only (never into a rule's
``params``): the configuration's SHA-256, the Snakemake rule (when run by Snakemake) and the
stand-alone command ``calstudy run STEP ...`` that reproduces the output, made from the step's
declaration (:mod:`calstudy.pipeline.declaration`). The writers that put it into each kind of
output are in :mod:`calstudy.pipeline.outputs`.

Under Snakemake the configuration files of the run are read from the environment variable
:data:`CONFIGFILES_ENV` (set by ``workflow/rules/common.smk`` while the workflow is read), so
that the stand-alone command names them without the rule carrying paths.
"""

from __future__ import annotations

import contextlib
import logging
import os
import sys
import traceback
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

__all__ = ["CONFIGFILES_ENV", "Provenance", "configfile_args", "display", "logged"]

#: Environment variable holding the run's configuration files (a JSON list), set while the workflow is read.
CONFIGFILES_ENV = "CALSTUDY_CONFIGFILES"

log = logging.getLogger("calstudy.pipeline")


def display(path: str | os.PathLike[str]) -> str:
    """``path`` relative to the working directory when below it, else as given."""
    p = Path(path)
    try:
        return str(p.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(p)


def configfile_args(paths: Sequence[str | os.PathLike[str]]) -> list[str]:
    """``--configfile A --configfile B`` for a stand-alone command line."""
    out: list[str] = []
    for p in paths:
        out += ["--configfile", display(p)]
    return out


@dataclass(frozen=True)
class Provenance:
    """What a step writes about its own run into its outputs.

    Built by :func:`calstudy.pipeline.declaration.call` from the step's declaration, the same way
    under Snakemake and stand-alone.

    Attributes
    ----------
    config_sha256
        SHA-256 of the merged, validated configuration (empty when the step reads none).
    command
        The stand-alone command that reproduces the outputs.
    rule
        The Snakemake rule, or None for a stand-alone run.
    config
        The configuration (for a step that reads one), e.g. for the report's provenance section.
    configfiles
        The configuration files merged, as the command names them.
    """

    config_sha256: str
    command: str
    rule: str | None = None
    config: Mapping[str, Any] | None = field(default=None, compare=False, repr=False)
    configfiles: tuple[str, ...] = ()

    def history(self) -> str:
        """The ``history`` attribute: a UTC time stamp, the rule (under Snakemake) and the command."""
        stamp = datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
        return f"{stamp} {'snakemake rule ' + self.rule + ': ' if self.rule else ''}{self.command}"


@contextlib.contextmanager
def logged(path: str | None) -> Iterator[logging.Logger]:
    """Log to ``path`` (the rule's log file) or to stderr; a failure's traceback ends up in the log."""
    root = logging.getLogger()
    handler: logging.Handler = logging.FileHandler(path, mode="w") if path else logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s"))
    root.addHandler(handler)
    root.setLevel(logging.INFO)
    logging.captureWarnings(True)
    try:
        yield log
    except BaseException:
        log.error("failed:\n%s", traceback.format_exc())
        raise
    finally:
        root.removeHandler(handler)
        handler.close()
