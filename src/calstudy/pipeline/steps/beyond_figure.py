"""Step ``beyond_figure`` — the envelopes of one amplitude-study case drawn from ``results/beyond/<case>.nc``."""

from __future__ import annotations

from calstudy.pipeline.declaration import Step, input_, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "beyond_figure",
    "the figure of one amplitude-study case",
    (input_("dataset", "the amplitude-study dataset"), output("png", "the PNG file")),
)


def run(*, dataset: str, png: str, provenance: Provenance) -> None:
    """Draw the amplitude study ``dataset`` into ``png``."""
    from calstudy.data.netcdf import read_dataset
    from calstudy.pipeline.outputs import write_figure
    from calstudy.presentation.figures_nonlinear import beyond_figure

    write_figure(png, beyond_figure(read_dataset(dataset)), provenance, source=dataset)
    print(f"{png}: from {dataset}")
