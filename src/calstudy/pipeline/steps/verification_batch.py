"""Step ``verification_batch`` — one batch of a model's verification runs (a part of step ``verify``).

Its outputs are temporary parts of ``results/verification/<model>.nc`` and its trajectory
folder; their history names the command that writes the whole (``calstudy run verify``).
"""

from __future__ import annotations

from collections.abc import Mapping

from calstudy.pipeline.declaration import Step, output, param, wildcard
from calstudy.pipeline.provenance import Provenance
from calstudy.pipeline.steps.verify import whole_verification

STEP = Step(
    "verification_batch",
    "one batch of the verification runs of a model (a part of step verify)",
    (
        wildcard("model", "the model"),
        wildcard("index", "batch index, 0 <= index < count", key="batch", type=int),
        param("count", "number of batches", key="batches", type=int),
        output("output", "the batch's rows", key="table"),
        output("trajectories", "the batch's trajectory folder"),
    ),
    settings="verify",
    replay=whole_verification,
)


def run(
    *,
    model: str,
    cases: Mapping[str, Mapping[str, float]],
    periods: int,
    refinements: int,
    recordings: bool,
    index: int,
    count: int,
    output: str,
    trajectories: str,
    provenance: Provenance,
) -> None:
    """Simulate batch ``index`` of ``count`` (:func:`calstudy.pipeline.verification_jobs.run_batch`)."""
    from calstudy.pipeline.verification_jobs import run_batch

    run_batch(
        model=model,
        cases=cases,
        periods=periods,
        refinements=refinements,
        recordings=recordings,
        index=index,
        count=count,
        output=output,
        trajectories=trajectories,
        provenance=provenance,
    )
