"""Step ``figure`` — one figure of the linear stage from a stored linear dataset: PNG plus an SVG vector copy.

Kinds: ``figure6`` (root locus in the complex plane), ``figure7``/``figure8`` (growth rates
against the sweep axis), ``stability_map`` (2-D sweep), ``sweep`` (a further 1-D sweep). The
rules ``paper_figure``, ``stability_map`` and ``root_locus`` run it, each with its ``kind``.
"""

from __future__ import annotations

from typing import Any

from calstudy.pipeline.declaration import Step, input_, output, param
from calstudy.pipeline.provenance import Provenance

KINDS = ("figure6", "figure7", "figure8", "stability_map", "sweep")

STEP = Step(
    "figure",
    "one figure of the linear stage (PNG and SVG)",
    (
        param("kind", "which figure", choices=KINDS),
        input_("linear", "the linear dataset"),
        output("png", "the PNG file"),
        output("vector", "the SVG file"),
    ),
    settings="figure",
)


def draw(kind: str, ds: Any, side_panel_above_hz: float) -> Any:
    """The matplotlib figure of ``kind`` drawn from the linear dataset ``ds``."""
    from calstudy.presentation import figures

    if kind == "stability_map":
        return figures.stability_map(ds)
    draw_kind = {
        "figure6": figures.figure6,
        "figure7": figures.figure7,
        "figure8": figures.figure8,
        "sweep": figures.sweep_figure,
    }
    return draw_kind[kind](ds, side_panel_above_hz=side_panel_above_hz)


def run(*, kind: str, linear: str, png: str, vector: str, side_panel_above_hz: float, provenance: Provenance) -> None:
    """Draw ``kind`` from the dataset ``linear`` and write ``png`` (150 dpi) and ``vector`` (SVG)."""
    from calstudy.data.netcdf import open_dataset
    from calstudy.pipeline.outputs import write_figure

    if kind not in KINDS:
        raise ValueError(f"kind = {kind!r} is not allowed: one of {', '.join(KINDS)}")
    with open_dataset(linear) as ds:  # a figure reads only the variables it draws (a dense map's dataset is large)
        fig = draw(kind, ds, side_panel_above_hz)
        source = f"{linear} (config_sha256 {ds.attrs.get('config_sha256', '?')})"
    write_figure(png, fig, provenance, source=source, fmt="png")
    # the SVG keeps the layout the PNG's draw made: no layout engine, so savefig neither solves the constrained
    # layout again nor makes the extra draw it needs for that
    fig.set_layout_engine(None)
    write_figure(vector, fig, provenance, source=source, fmt="svg")
    print(f"{png}, {vector}: {kind} from {linear}")
