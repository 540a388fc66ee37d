"""Step ``scan_figure`` — the random stability scans drawn in one figure."""

from __future__ import annotations

from collections.abc import Sequence

from calstudy.pipeline.declaration import Step, input_, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "scan_figure",
    "the figure of the random scans",
    (input_("scans", "the scan datasets", many=True), output("png", "the PNG file")),
)


def run(*, scans: Sequence[str], png: str, provenance: Provenance) -> None:
    """Draw the scan datasets ``scans`` into ``png``."""
    from calstudy.data.netcdf import read_dataset
    from calstudy.pipeline.outputs import write_figure
    from calstudy.presentation.figures_nonlinear import scan_figure

    write_figure(png, scan_figure([read_dataset(p) for p in scans]), provenance)
    print(f"{png}: from {len(scans)} scans")
