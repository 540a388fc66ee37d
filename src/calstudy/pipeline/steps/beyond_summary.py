"""Step ``beyond_summary`` — the report text of one amplitude-study case (Markdown)."""

from __future__ import annotations

from calstudy.pipeline.declaration import Step, input_, output, wildcard
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "beyond_summary",
    "the text of one amplitude-study case",
    (
        wildcard("case", "a key of beyond.cases"),
        input_("dataset", "the amplitude-study dataset"),
        output("md", "the Markdown file"),
    ),
    settings="beyond_summary",
)


def run(*, case: str, model: str, description: str, dataset: str, md: str, provenance: Provenance) -> None:
    """Summarise case ``case`` (of ``model``) from ``dataset`` into ``md``."""
    from calstudy.data.netcdf import read_dataset
    from calstudy.pipeline.outputs import write_summary
    from calstudy.text.report import beyond_case_line
    from calstudy.text.summaries import beyond_summary

    head = beyond_case_line(case, model, description)
    write_summary(md, f"{head}\n\n{beyond_summary(read_dataset(dataset))}", provenance)
    print(f"{md}: from {dataset}")
