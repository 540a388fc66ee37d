"""Step ``validity_summary`` — ``reports/validity.md`` and ``reports/validity.png`` from the searches and the tuning runs."""

from __future__ import annotations

from collections.abc import Sequence

from calstudy.pipeline.declaration import Step, input_, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "validity_summary",
    "the validity section and figure",
    (
        input_("searches", "the valid-domain searches", many=True),
        input_("tunings", "the tuning datasets", many=True),
        output("md", "the Markdown file"),
        output("png", "the PNG file"),
    ),
)


def run(*, searches: Sequence[str], tunings: Sequence[str], md: str, png: str, provenance: Provenance) -> None:
    """Write the validity section (Markdown) and its figure."""
    from calstudy.data.netcdf import read_dataset
    from calstudy.pipeline.outputs import write_figure, write_summary
    from calstudy.presentation.figures_validity import validity_figure
    from calstudy.text.validity import validity_summary

    search_ds = [read_dataset(p) for p in searches]
    tuning_ds = [read_dataset(p) for p in tunings]
    write_summary(md, validity_summary(search_ds, tuning_ds), provenance)
    write_figure(png, validity_figure(search_ds), provenance)
    print(f"{md}, {png}: {len(search_ds)} searches, {len(tuning_ds)} tuned sweeps")
