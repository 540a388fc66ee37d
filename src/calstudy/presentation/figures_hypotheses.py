"""Figures 6–8 for the best (or closest) hypothesis beside the faithful model, from ``results/hypotheses.nc``.

Three rows — Figure 6 (σ against the frequency while every bearing damping is scaled),
Figure 7 (σ against d/d0), Figure 8 (σ against k_by/k_by0) — and two columns: the faithful
combination and the chosen one (:func:`calstudy.text.hypotheses.chosen`). Drawn only from the
stored, tracked eigenvalues of the merged hypotheses dataset. Modes above
``side_panel_above_hz`` at Table 1 (the ~185 Hz pair the paper leaves out) are not drawn; the
candidate mode of each column is drawn thick. Line artists carry gids
``"<combination>:<figure>:mode<j>"`` so the drawn numbers can be read back.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from calstudy.presentation import style
from calstudy.studies.hypotheses import FAITHFUL
from calstudy.text.hypotheses import chosen, figure_title

__all__ = ["hypotheses_figure"]

#: (figure, sweep, x from the frequency?) per row.
_ROWS = (("figure6", "damping", True), ("figure7", "damping", False), ("figure8", "bedding", False))


def _axis_label(ds: xr.Dataset, sweep: str) -> str:
    a = ds[f"{sweep}_value"].attrs
    return f"{a.get('long_name', sweep)} [{a.get('units', '1')}]"


def _column(fig: Figure, grid, col: int, ds: xr.Dataset, combination: str, side_panel_above_hz: float) -> None:
    row = ds.sel(combination=combination)
    f1 = np.asarray(row["table1_frequency"].values, float)
    modes = [j for j in range(f1.size) if np.isfinite(f1[j]) and abs(f1[j]) <= side_panel_above_hz]
    candidate = int(row["candidate_mode"].values)
    for r, (figure, sweep, locus) in enumerate(_ROWS):
        ax = fig.add_subplot(grid[r, col])
        x = np.asarray(ds[f"{sweep}_value"].values, float)
        sigma = np.asarray(row[f"{sweep}_growth_rate"].values, float)
        freq = np.asarray(row[f"{sweep}_frequency"].values, float)
        for j in modes:
            width = 2.4 if j == candidate else 1.0
            kw = {"color": style.mode_color(j), "lw": width, "gid": f"{combination}:{figure}:mode{j}"}
            if locus:
                ax.plot(sigma[:, j], freq[:, j], marker=".", ms=2.5, **kw)
            else:
                ax.plot(x, sigma[:, j], label=f"{f1[j]:.1f} Hz", **kw)
        style.zero_line(ax, vertical=locus)
        if locus:
            ax.set_xlabel("Re λ [1/s]")
            ax.set_ylabel("Im λ / 2π [Hz]")
        else:
            ax.set_xlabel(_axis_label(ds, sweep))
            ax.set_ylabel("Re λ [1/s]")
            if r == 1:
                ax.legend(fontsize=style.SMALL_LEGEND_SIZE)
        name = figure.replace("figure", "Figure ")
        ax.set_title(f"{name}: {combination}", fontsize=style.PANEL_TITLE_SIZE)


def hypotheses_figure(ds: xr.Dataset, *, side_panel_above_hz: float = 100.0) -> Figure:
    """Figures 6–8 of the faithful combination (left) and the chosen one (right; absent if none was made)."""
    names = [str(c) for c in ds["combination"].values]
    if FAITHFUL not in names:
        raise ValueError(f"combination {FAITHFUL!r} is missing from the hypotheses dataset (combinations: {', '.join(names)})")
    other = chosen(ds)
    columns = [FAITHFUL] + ([other] if other and other != FAITHFUL else [])
    fig = style.new_figure((5.2 * len(columns), 9.0))
    grid = fig.add_gridspec(3, len(columns))
    for col, combination in enumerate(columns):
        _column(fig, grid, col, ds, combination, side_panel_above_hz)
    fig.suptitle(figure_title(columns[-1]).replace("`", ""), fontsize=style.LARGE_TITLE_SIZE)
    return fig
