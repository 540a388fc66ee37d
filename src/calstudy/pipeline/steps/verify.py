"""Step ``verify`` — nonlinear verification of one model: ``results/verification/<model>.nc`` and trajectories.

Stand-alone (``calstudy run verify``) the whole verification runs in one process; in the
workflow the rule merges the batch and refinement jobs (steps ``verification_batch`` and
``verification_refine``) into the same files. The job split and its proof are in
:mod:`calstudy.pipeline.verification_jobs`, the batch size and the refinement slots in
:mod:`calstudy.pipeline.verification_batches`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from calstudy.pipeline.declaration import Step, input_, output, wildcard
from calstudy.pipeline.provenance import Provenance
from calstudy.pipeline.verification_batches import by_round

__all__ = ["STEP", "run", "whole_verification"]


def whole_verification(values: Mapping[str, Any]) -> tuple[Step, dict[str, Any]]:
    """The stand-alone command that writes a model's whole table and trajectory folder (the parts' history)."""
    model = values["model"]
    return STEP, {
        "model": model,
        "output": f"results/verification/{model}.nc",
        "trajectories": f"results/trajectories/{model}",
    }


STEP = Step(
    "verify",
    "nonlinear verification of one model",
    (
        wildcard("model", "the model"),
        input_("tables", "the batches' tables (the workflow's batch jobs)", many=True, in_command=False),
        input_("parts", "the batches' trajectory folders", many=True, in_command=False),
        input_("rounds", "the refinement rounds' slot folders, round by round", many=True, in_command=False),
        output("output", "the verification table", key="table"),
        output("trajectories", "the trajectory folder"),
    ),
    settings="verify",
)


def run(
    *,
    model: str,
    cases: Mapping[str, Mapping[str, float]],
    periods: int,
    refinements: int,
    recordings: bool,
    tables: Sequence[str],
    parts: Sequence[str],
    rounds: Sequence[str],
    output: str,
    trajectories: str,
    provenance: Provenance,
) -> None:
    """Verify ``model`` at ``cases``: in one piece without ``tables``, else merge the batches and ``rounds``."""
    from calstudy.pipeline import verification_jobs as jobs

    settings = dict(model=model, cases=cases, periods=periods, refinements=refinements, recordings=recordings)
    if not tables:  # stand-alone, or a model of one batch: the whole verification (refinement included) here
        jobs.verify_whole(**settings, output=output, trajectories=trajectories, provenance=provenance)
        return
    jobs.merge(
        **settings,
        tables=tables,
        parts=parts,
        rounds=by_round(rounds),
        output=output,
        trajectories=trajectories,
        provenance=provenance,
    )
