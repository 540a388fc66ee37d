"""Step ``verification_figure`` — the verification figure drawn from the per-model verification tables."""

from __future__ import annotations

from collections.abc import Sequence

from calstudy.pipeline.declaration import Step, input_, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "verification_figure",
    "the verification figure",
    (input_("tables", "the per-model tables results/verification/<model>.nc", many=True), output("png", "the PNG file")),
)


def run(*, tables: Sequence[str], png: str, provenance: Provenance) -> None:
    """Draw the verification tables ``tables`` (one per model) into ``png``."""
    from calstudy.pipeline.outputs import write_figure
    from calstudy.pipeline.steps.verification_table import join
    from calstudy.presentation.figures_nonlinear import verification_figure

    write_figure(png, verification_figure(join(tables)), provenance)
    print(f"{png}: from {len(tables)} tables")
