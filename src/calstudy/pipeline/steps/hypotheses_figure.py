"""Step ``hypotheses_figure`` — Figures 6–8 of the best (or closest) hypothesis beside the faithful model.

Writes ``reports/hypotheses.png`` and its SVG copy from ``results/hypotheses.nc``.
"""

from __future__ import annotations

from calstudy import __version__
from calstudy.data.netcdf import read_dataset
from calstudy.pipeline.provenance import write_figure
from calstudy.presentation.figures_hypotheses import hypotheses_figure


def run(*, dataset: str, png: str, vector: str, side_panel_above_hz: float) -> None:
    """Draw the figure from the merged hypotheses ``dataset``; write ``png`` and ``vector`` (SVG)."""
    ds = read_dataset(dataset)
    fig = hypotheses_figure(ds, side_panel_above_hz=side_panel_above_hz)
    source = f"{dataset} (config_sha256 {ds.attrs.get('config_sha256', '?')})"
    write_figure(png, fig, fmt="png", metadata={"Software": f"calstudy {__version__}", "Source": source})
    write_figure(vector, fig, fmt="svg", metadata={"Creator": f"calstudy {__version__}", "Description": source})
    print(f"{png}, {vector}: best {ds.attrs.get('best')!r}, closest {ds.attrs.get('closest')!r}")
