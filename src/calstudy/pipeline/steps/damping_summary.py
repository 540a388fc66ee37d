"""Step ``damping_summary`` — the report text of the damping-paradox study (Markdown)."""

from __future__ import annotations

from collections.abc import Sequence

from calstudy.pipeline.declaration import Step, input_, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "damping_summary",
    "the text of the damping-paradox study",
    (input_("datasets", "the per-case damping datasets", many=True), output("md", "the Markdown file")),
)


def run(*, datasets: Sequence[str], md: str, provenance: Provenance) -> None:
    """Summarise the per-case damping ``datasets`` into ``md``."""
    from calstudy.data.netcdf import read_dataset
    from calstudy.pipeline.outputs import write_summary
    from calstudy.text.damping import damping_summary

    write_summary(md, damping_summary([read_dataset(p) for p in datasets]), provenance)
    print(f"{md}: from {', '.join(datasets)}")
