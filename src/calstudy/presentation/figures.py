"""Figures drawn from stored datasets: the paper's Figures 6–8, stability maps, further sweeps.

Every function takes a dataset in the layout written by the linear stage
(:func:`calstudy.studies.sweep.assemble_linear`) and returns a matplotlib
:class:`~matplotlib.figure.Figure`. The functions here only lay out panels: what is
drawn, and how it is labelled, is in :mod:`calstudy.presentation.panels`; colours,
sizes, fonts and line styles in :mod:`calstudy.presentation.style`.

Layout conventions:

* modes above ``side_panel_above_hz`` at the reference point (the high-frequency pair the
  paper leaves out "for presentation purposes") go to a side panel, never dropped;
* panels side by side share the growth-rate axis; only the outer axes are labelled.

Examples
--------
>>> import numpy as np, xarray as xr
>>> d = np.linspace(0.0, 2.0, 5)
>>> sigma = -np.outer(d, [0.03, 0.02])
>>> ds = xr.Dataset(
...     {"growth_rate": (("d_scale", "mode"), sigma, {"units": "1/s", "long_name": "growth rate"}),
...      "frequency": (("d_scale", "mode"), np.tile([17.0, 185.0], (5, 1)), {"units": "Hz", "long_name": "frequency"})},
...     coords={"d_scale": ("d_scale", d, {"units": "1", "long_name": "d/d0"}), "mode": [0, 1]})
>>> fig = figure7(ds)
>>> len(fig.axes)          # main panel and the side panel for the 185 Hz mode
2
"""

from __future__ import annotations

from typing import Any

import xarray as xr
from matplotlib.cm import ScalarMappable
from matplotlib.figure import Figure

from calstudy.presentation import style
from calstudy.presentation.panels import (
    axis_label,
    axis_spacing,
    few_ticks,
    frequency_panel,
    growth_rate_panel,
    growth_rate_scale,
    reference_index,
    root_locus_panel,
    split_modes,
    sweep_axes,
    sweep_norm,
)
from calstudy.presentation.panels_map import stability_map_panel
from calstudy.presentation.style import MODE_COLORS, mode_color

__all__ = [
    "MODE_COLORS",
    "axis_spacing",
    "figure6",
    "figure7",
    "figure8",
    "growth_rate_figure",
    "mode_color",
    "reference_index",
    "split_modes",
    "stability_map",
    "sweep_figure",
]


def _mode_panels(ds: xr.Dataset, side_panel_above_hz: float) -> tuple[list[list[int]], bool]:
    low, high = split_modes(ds, side_panel_above_hz)
    return ([low, high] if high else [low]), bool(high)


def _split_title(ax: Any, k: int, side_panel_above_hz: float) -> None:
    ax.set_title(f"{'≤' if k == 0 else '>'} {side_panel_above_hz:g} Hz", fontsize=style.SMALL_TITLE_SIZE, loc="left")


def _axis_name(ds: xr.Dataset, axis: str) -> str:
    return ds.calstudy.long_name(axis)


def figure6(ds: xr.Dataset, *, side_panel_above_hz: float = 100.0) -> Figure:
    """Paper's Figure 6: eigenvalues in the complex plane while the bearing damping is scaled.

    One :func:`~calstudy.presentation.panels.root_locus_panel` for the modes up to
    ``side_panel_above_hz`` and one for those above; one shade bar for the sweep value.
    """
    (axis,) = sweep_axes(ds)
    panels, split = _mode_panels(ds, side_panel_above_hz)
    width, height = style.FIGURE_SIZES["root_locus"]
    fig = style.new_figure((width, height))
    gs = fig.add_gridspec(1, len(panels), width_ratios=list(style.SIDE_PANEL_RATIOS[: len(panels)]))
    norm = sweep_norm(ds)
    for k, modes in enumerate(panels):
        ax = fig.add_subplot(gs[0, k])
        root_locus_panel(ax, ds, modes, norm=norm)
        if split:
            _split_title(ax, k, side_panel_above_hz)
        if k:
            ax.set_ylabel("")
            few_ticks(ax, anchor=0.0)
    shade_bar = ScalarMappable(norm=norm, cmap=style.shades(style.SHADE_BAR_COLOR))
    bar = fig.colorbar(shade_bar, ax=fig.axes, **style.SHADE_BAR)
    bar.set_label(axis_label(ds, axis) + " (shade: light → dark)")
    fig.suptitle(
        f"Figure 6 — eigenvalues for varying {_axis_name(ds, axis)} ({ds.calstudy.get('model', '')}; ringed: reference point)",
        fontsize=style.TITLE_SIZE,
    )
    return fig


def growth_rate_figure(
    ds: xr.Dataset, *, title: str, side_panel_above_hz: float = 100.0, deviation_row: bool = False, frequency_row: bool = False
) -> Figure:
    """Growth rates σ of every tracked mode against the (single) sweep axis.

    Modes above ``side_panel_above_hz`` go to a side panel with the same y axis, its
    few ticks placed so that one is the reference value (the dotted line). With
    ``deviation_row``, a second row shows ``σ − σ(reference)`` per mode (small trends);
    with ``frequency_row``, a row of frequencies.
    """
    panels, split = _mode_panels(ds, side_panel_above_hz)
    scale = growth_rate_scale(ds)
    rows = 1 + int(deviation_row) + int(frequency_row)
    width, height = style.FIGURE_SIZES["growth_rate"]
    fig = style.new_figure((width, height + style.FIGURE_SIZES["growth_rate_row"] * (rows - 1)))
    gs = fig.add_gridspec(rows, len(panels), width_ratios=list(style.SIDE_PANEL_RATIOS[: len(panels)]))
    (axis,) = sweep_axes(ds)
    reference_value = float(ds[axis].values[reference_index(ds)[0]])
    first = None
    for k, modes in enumerate(panels):
        ax = fig.add_subplot(gs[0, k], sharey=first)
        first = first or ax
        growth_rate_panel(ax, ds, modes, scale=scale)
        if split:
            _split_title(ax, k, side_panel_above_hz)
        column = [ax]
        if deviation_row:
            column.append(fig.add_subplot(gs[len(column), k], sharex=ax))
            growth_rate_panel(column[-1], ds, modes, deviation=True, scale=scale, legend=False)
        if frequency_row:
            column.append(fig.add_subplot(gs[len(column), k], sharex=ax))
            frequency_panel(column[-1], ds, modes)
        for a in column:
            if a is not column[-1]:
                a.set_xlabel("")
            if k:
                a.set_ylabel("")
                few_ticks(a, anchor=reference_value)
    fig.suptitle(title, fontsize=style.TITLE_SIZE)
    return fig


def figure7(ds: xr.Dataset, *, side_panel_above_hz: float = 100.0) -> Figure:
    """Paper's Figure 7: Re λ against the bearing damping d/d0."""
    (axis,) = sweep_axes(ds)
    return growth_rate_figure(
        ds,
        title=f"Figure 7 — real parts of the eigenvalues against {_axis_name(ds, axis)} "
        f"({ds.calstudy.get('model', '')}; dotted: reference point)",
        side_panel_above_hz=side_panel_above_hz,
    )


def figure8(ds: xr.Dataset, *, side_panel_above_hz: float = 100.0) -> Figure:
    """Paper's Figure 8: Re λ against the bedding stiffness k_by/k_by0 (second row: change from k_by0)."""
    (axis,) = sweep_axes(ds)
    return growth_rate_figure(
        ds,
        title=f"Figure 8 — real parts of the eigenvalues against {_axis_name(ds, axis)} "
        f"({ds.calstudy.get('model', '')}; dotted: reference point)",
        side_panel_above_hz=side_panel_above_hz,
        deviation_row=True,
    )


def sweep_figure(ds: xr.Dataset, *, side_panel_above_hz: float = 100.0) -> Figure:
    """A further 1-D sweep: growth rates (top) and frequencies (bottom) of every tracked mode."""
    (axis,) = sweep_axes(ds)
    return growth_rate_figure(
        ds,
        title=f"Sweep '{ds.calstudy.get('sweep', '')}' — {_axis_name(ds, axis)} ({ds.calstudy.get('model', '')})",
        side_panel_above_hz=side_panel_above_hz,
        frequency_row=True,
    )


def stability_map(ds: xr.Dataset) -> Figure:
    """Largest growth rate over a 2-D sweep with the traced stability boundary.

    One :func:`~calstudy.presentation.panels_map.stability_map_panel` with its colour bar.
    """
    fig = style.new_figure(style.FIGURE_SIZES["stability_map"])
    ax = fig.add_subplot(1, 1, 1)
    stability_map_panel(ax, ds)
    ax.set_title(f"Stability map '{ds.calstudy.get('sweep', '')}' ({ds.calstudy.get('model', '')})", fontsize=style.TITLE_SIZE)
    return fig
