"""Step ``damping_figure`` — the figure of the damping-paradox study (PNG)."""

from __future__ import annotations

from collections.abc import Sequence

from calstudy.pipeline.declaration import Step, input_, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "damping_figure",
    "the figure of the damping-paradox study",
    (input_("datasets", "the per-case damping datasets", many=True), output("png", "the PNG file")),
)


def run(*, datasets: Sequence[str], png: str, provenance: Provenance) -> None:
    """Draw the per-case damping ``datasets`` into ``png``."""
    from calstudy.data.netcdf import read_dataset
    from calstudy.pipeline.outputs import write_figure
    from calstudy.presentation.figures_damping import damping_figure

    write_figure(png, damping_figure([read_dataset(p) for p in datasets]), provenance, dpi=120)
    print(f"{png}: from {', '.join(datasets)}")
