"""Step ``coincidence_summary`` — the report text of the coincidence study (Markdown)."""

from __future__ import annotations

from collections.abc import Sequence

from calstudy.pipeline.declaration import Step, input_, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "coincidence_summary",
    "the text of the coincidence study",
    (input_("datasets", "the per-model coincidence datasets", many=True), output("md", "the Markdown file")),
)


def run(*, datasets: Sequence[str], md: str, provenance: Provenance) -> None:
    """Summarise the per-model coincidence ``datasets`` into ``md``."""
    from calstudy.data.netcdf import read_dataset
    from calstudy.pipeline.outputs import write_summary
    from calstudy.text.coincidence import coincidence_summary

    write_summary(md, coincidence_summary([read_dataset(p) for p in datasets]), provenance)
    print(f"{md}: from {', '.join(datasets)}")
