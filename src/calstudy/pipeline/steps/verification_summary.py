"""Step ``verification_summary`` — the report text of the nonlinear verification (Markdown), from the per-model tables."""

from __future__ import annotations

from collections.abc import Sequence

from calstudy.pipeline.declaration import Step, input_, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "verification_summary",
    "the verification text",
    (input_("tables", "the per-model tables results/verification/<model>.nc", many=True), output("md", "the Markdown file")),
)


def run(*, tables: Sequence[str], md: str, provenance: Provenance) -> None:
    """Summarise the verification tables ``tables`` (one per model) into ``md``."""
    from calstudy.pipeline.outputs import write_summary
    from calstudy.pipeline.steps.verification_table import join
    from calstudy.text.summaries import verification_summary

    write_summary(md, verification_summary(join(tables)), provenance)
    print(f"{md}: from {len(tables)} tables")
