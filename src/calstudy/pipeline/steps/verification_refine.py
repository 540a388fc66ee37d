"""Step ``verification_refine`` — one refinement round's runs of one slot (a part of step ``verify``).

Its output folder is a temporary part of ``results/trajectories/<model>``; its history names the
command that writes the whole (``calstudy run verify``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from calstudy.pipeline.declaration import Step, input_, output, wildcard
from calstudy.pipeline.provenance import Provenance
from calstudy.pipeline.steps.verify import whole_verification
from calstudy.pipeline.verification_batches import SLOTS, by_round

STEP = Step(
    "verification_refine",
    "one refinement round's runs of one slot (a part of step verify)",
    (
        wildcard("model", "the model"),
        wildcard("round_index", "refinement round, 1-based", key="round", type=int),
        wildcard("slot", f"slot, 0 <= slot < {len(SLOTS)}", type=int),
        input_("tables", "the batches' tables", many=True),
        input_("earlier", "the slot folders of the rounds before, round by round", many=True),
        output("trajectories", "the slot's trajectory folder"),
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
    round_index: int,
    slot: int,
    tables: Sequence[str],
    earlier: Sequence[str],
    trajectories: str,
    provenance: Provenance,
) -> None:
    """Simulate the runs of round ``round_index``, slot ``slot`` (:func:`calstudy.pipeline.verification_jobs.run_refinement`)."""
    from calstudy.pipeline.verification_jobs import run_refinement

    run_refinement(
        model=model,
        cases=cases,
        periods=periods,
        refinements=refinements,
        recordings=recordings,
        round_index=round_index,
        slot=slot,
        tables=tables,
        earlier=by_round(earlier),
        trajectories=trajectories,
        provenance=provenance,
    )
