"""Step ``hypotheses_figure`` — Figures 6–8 of the best (or closest) hypothesis beside the faithful model.

Writes ``reports/hypotheses.png`` and its SVG copy from ``results/hypotheses.nc``.
"""

from __future__ import annotations

from calstudy.pipeline.declaration import Step, input_, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "hypotheses_figure",
    "Figures 6-8 of the best or closest hypothesis beside the faithful model",
    (input_("dataset", "the merged hypothesis dataset"), output("png", "the PNG file"), output("vector", "the SVG file")),
    settings="figure",
)


def run(*, dataset: str, png: str, vector: str, side_panel_above_hz: float, provenance: Provenance) -> None:
    """Draw the figure from the merged hypotheses ``dataset``; write ``png`` and ``vector`` (SVG)."""
    from calstudy.data.netcdf import read_dataset
    from calstudy.pipeline.outputs import write_figure
    from calstudy.presentation.figures_hypotheses import hypotheses_figure

    ds = read_dataset(dataset)
    fig = hypotheses_figure(ds, side_panel_above_hz=side_panel_above_hz)
    source = f"{dataset} (config_sha256 {ds.attrs.get('config_sha256', '?')})"
    write_figure(png, fig, provenance, source=source, fmt="png")
    write_figure(vector, fig, provenance, source=source, fmt="svg")
    print(f"{png}, {vector}: best {ds.attrs.get('best')!r}, closest {ds.attrs.get('closest')!r}")
