"""Step ``hypotheses_summary`` — the report section "What reproduces the paper's Figures 6–8": ``reports/hypotheses.md``."""

from __future__ import annotations

from calstudy.pipeline.declaration import Step, input_, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "hypotheses_summary",
    "the text of the hypothesis table",
    (input_("dataset", "the merged hypothesis dataset"), output("md", "the Markdown file")),
)


def run(*, dataset: str, md: str, provenance: Provenance) -> None:
    """Write the section (Markdown) from the merged hypotheses ``dataset``."""
    from calstudy.data.netcdf import read_dataset
    from calstudy.pipeline.outputs import write_summary
    from calstudy.text.hypotheses import hypotheses_summary

    ds = read_dataset(dataset)
    write_summary(md, hypotheses_summary(ds), provenance)
    print(f"{md}: {ds.sizes['combination']} combinations")
