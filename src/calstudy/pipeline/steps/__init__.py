"""One module per workflow step: an entry function ``run`` and its declaration ``STEP`` beside it.

The declaration (:class:`calstudy.pipeline.declaration.Step`) is the only place a step's inputs,
outputs, wildcards, params and settings are named: the rules run every step through one script
(``workflow/scripts/step.py``), ``calstudy run STEP`` builds its arguments from it, and every
output's ``history`` is the command it makes. A step module imports its heavy dependencies inside
``run`` (the workflow reads all declarations while it builds the DAG); the workflow makes the
sources of its import closure a digest in the rule's params
(:func:`calstudy.pipeline.sources.step_digest`).

A step's name is its module's name. Adding one: ``docs/pipeline.md`` ("Adding a step").
"""

from __future__ import annotations

import importlib
import pkgutil
from functools import cache
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from calstudy.pipeline.declaration import Step

__all__ = ["declared", "step_names"]


def step_names() -> list[str]:
    """The steps' names (the modules of this package), sorted."""
    return sorted(m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_"))


@cache
def declared(name: str) -> Step:
    """The declaration of step ``name`` (``calstudy.pipeline.steps.<name>.STEP``; the module's full name works too)."""
    name = name.removeprefix(f"{__name__}.")
    if name not in step_names():
        raise KeyError(f"step = {name!r} is not a step: one of {', '.join(step_names())}")
    module = importlib.import_module(f"{__name__}.{name}")
    step = module.STEP
    if step.name != name:
        raise ValueError(f"{module.__name__}.STEP is named {step.name!r}: a step's name is its module's")
    return step
