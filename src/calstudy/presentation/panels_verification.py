"""Panels of the verification figure: the nonlinear growth rates and frequencies against the linear ones.

Each panel draws the verification table (:func:`calstudy.studies.verification.verify`, several
models concatenated along ``row``) on one axes: :func:`verification_growth_rate_panel` (σ_nl
against σ_lin), :func:`verification_absolute_panel` (the rows judged absolutely),
:func:`verification_relative_panel` (the relative growth-rate differences with their
uncertainty) and :func:`verification_frequency_panel` (the relative frequency differences), each
against its tolerance; :class:`VerificationRows` reads the columns once for all four. Rows that
fail a criterion are ringed (``"failing"``); differences below :data:`LOG_FLOOR` are drawn at it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr
from matplotlib.lines import Line2D
from matplotlib.ticker import LogLocator, NullFormatter
from matplotlib.transforms import blended_transform_factory

import calstudy.data  # noqa: F401  (registers ds.calstudy)
from calstudy.presentation import style

__all__ = [
    "LOG_FLOOR",
    "VerificationRows",
    "verification_absolute_panel",
    "verification_frequency_panel",
    "verification_growth_rate_panel",
    "verification_relative_panel",
]

#: Smallest value shown on the logarithmic difference axes (an exact zero is drawn there).
LOG_FLOOR = 1e-16
#: Height (axes fraction) of the marks of rows judged absolutely in the relative panel.
_BOTTOM = 0.04


def _col(table: xr.Dataset, key: str, dtype: Any = float) -> np.ndarray:
    return np.asarray(table[key].values).astype(dtype)


def _log_values(v: np.ndarray) -> np.ndarray:
    return np.maximum(np.abs(v), LOG_FLOOR)


@dataclass(frozen=True)
class VerificationRows:
    """The columns of a verification table that the panels draw, one entry per row (position)."""

    models: list[str]
    labels: list[str]
    s_lin: np.ndarray
    s_nl: np.ndarray
    u: np.ndarray
    f_rel: np.ndarray
    absolute: np.ndarray
    rel: np.ndarray
    rel_u: np.ndarray
    growth_rate_tolerance: float
    frequency_tolerance: float
    failed: list[list[str]]
    failing: np.ndarray
    order: list[str]
    colors: np.ndarray

    @classmethod
    def of(cls, table: xr.Dataset) -> VerificationRows:
        """Read the columns and the tolerances (``table.calstudy.tolerances``)."""
        n = table.sizes["row"]
        models = [str(m) for m in table["model"].values]
        cases = [str(c) for c in table["case"].values]
        modes = _col(table, "mode", int)
        s_lin, s_nl = _col(table, "growth_rate_linear"), _col(table, "growth_rate_nonlinear")
        u = _col(table, "growth_rate_uncertainty")
        absolute = _col(table, "growth_rate_judged_absolutely", int).astype(bool)
        from calstudy.text.summaries import failed_criteria  # here: the envelope figures need none of its imports

        failed = [failed_criteria(table, i) for i in range(n)]
        order = list(dict.fromkeys(models))
        tolerances = table.calstudy.tolerances
        return cls(
            models=models,
            labels=[f"{c}:{m}" for c, m in zip(cases, modes, strict=True)],
            s_lin=s_lin,
            s_nl=s_nl,
            u=u,
            f_rel=_col(table, "frequency_relative_difference"),
            absolute=absolute,
            rel=np.abs(s_nl - s_lin) / np.where(absolute, np.nan, np.abs(s_lin)),
            rel_u=u / np.where(absolute, np.nan, np.abs(s_lin)),
            growth_rate_tolerance=tolerances.growth_rate,
            frequency_tolerance=tolerances.frequency,
            failed=failed,
            failing=np.array([bool(f) for f in failed]),
            order=order,
            colors=np.array([style.model_color(m, order) for m in models]),
        )


def _rows(table: xr.Dataset | VerificationRows) -> VerificationRows:
    return table if isinstance(table, VerificationRows) else VerificationRows.of(table)


def _log_ticks(ax: Any) -> None:
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
        axis.set_minor_formatter(NullFormatter())


def verification_growth_rate_panel(ax: Any, table: xr.Dataset | VerificationRows) -> None:
    """``|σ_nl|`` against ``|σ_lin|`` (log–log) for the rows judged relatively, with the line ``σ_nl = σ_lin``.

    Circles: decaying modes (``σ_lin < 0``), triangles: growing ones; colour by model;
    rows failing a criterion ringed in :data:`~calstudy.presentation.style.FAIL_COLOR`.
    """
    r = _rows(table)
    rel_rows = ~r.absolute
    for k, model in enumerate(r.order):
        size = style.MODEL_POINT_SIZE * style.NESTED_SIZE_FACTOR**k
        for sign, marker in ((-1, "o"), (1, "^")):
            sel = rel_rows & (np.array(r.models) == model) & (np.sign(r.s_lin) == sign)
            if sel.any():
                ax.scatter(
                    _log_values(r.s_lin[sel]),
                    _log_values(r.s_nl[sel]),
                    color=style.model_color(model, r.order),
                    marker=marker,
                    s=size,
                    zorder=3 + 0.01 * k,
                    gid=f"sigma:{model}:{'growing' if sign > 0 else 'decaying'}",
                )
    if rel_rows.any():
        both = _log_values(np.r_[r.s_lin[rel_rows], r.s_nl[rel_rows]])
        lo, hi = float(np.min(both)), float(np.max(both))
        ax.plot([lo / 2, hi * 2], [lo / 2, hi * 2], label=r"$\sigma_{nl} = \sigma_{lin}$", gid="equality", **style.GUIDE_LINE)
        if (r.failing & rel_rows).any():
            sel = r.failing & rel_rows
            ax.scatter(_log_values(r.s_lin[sel]), _log_values(r.s_nl[sel]), gid="failing", **style.FAIL_RING)
    else:
        ax.text(0.5, 0.5, "no row judged relatively", ha="center", va="center", transform=ax.transAxes)
    _log_ticks(ax)
    ax.set_xscale("log")
    ax.set_yscale("log")
    _log_ticks(ax)
    ax.set_xlabel(r"linear growth rate $|\sigma_{lin}|$ [1/s]")
    ax.set_ylabel(r"nonlinear growth rate $|\sigma_{nl}|$ [1/s]")
    ax.set_title(r"(a) growth rates, rows judged relatively", fontsize=style.PANEL_TITLE_SIZE)
    handles = [Line2D([], [], color=style.model_color(m, r.order), marker="o", ls="none", label=m) for m in r.order]
    handles += [
        Line2D([], [], color=style.NEUTRAL_COLOR, marker="o", ls="none", mfc="none", label=r"$\sigma_{lin} < 0$ (decaying)"),
        Line2D([], [], color=style.NEUTRAL_COLOR, marker="^", ls="none", mfc="none", label=r"$\sigma_{lin} > 0$ (growing)"),
        Line2D([], [], color=style.FAIL_COLOR, marker="o", ms=11, mfc="none", ls="none", label="fails a criterion"),
        Line2D([], [], color=style.GUIDE_LINE["color"], ls=style.GUIDE_LINE["ls"], label=r"$\sigma_{nl} = \sigma_{lin}$"),
    ]
    ax.legend(handles=handles, fontsize=style.SMALL_LEGEND_SIZE, loc="upper left")


def verification_absolute_panel(ax: Any, table: xr.Dataset | VerificationRows) -> None:
    """Rows whose ``σ_lin`` is zero to working precision: ``|σ_nl - σ_lin|`` and the bound ``3 u`` per row (log)."""
    r = _rows(table)
    idx = np.flatnonzero(r.absolute)
    if idx.size:
        pos = np.arange(idx.size)
        diff = _log_values(r.s_nl[idx] - r.s_lin[idx])
        ax.scatter(pos, diff, c=list(r.colors[idx]), s=style.ROW_POINT_SIZE, zorder=3, gid="absolute:difference")
        ax.scatter(pos, _log_values(3.0 * r.u[idx]), zorder=2, gid="absolute:bound", **style.BOUND_MARKER)
        if r.failing[idx].any():
            sel = r.failing[idx]
            ax.scatter(pos[sel], diff[sel], gid="failing", **style.FAIL_RING)
        ax.set_xticks(pos, [r.labels[i] for i in idx], rotation=90, fontsize=style.TICK_LABEL_SIZE)
        for tick, i in zip(ax.get_xticklabels(), idx, strict=True):
            tick.set_color(r.colors[i])
        ax.set_xlim(-0.7, idx.size - 0.3)
        bound = style.BOUND_MARKER
        ax.legend(
            handles=[
                Line2D([], [], color=style.NEUTRAL_COLOR, marker="o", ls="none", label=r"$|\sigma_{nl} - \sigma_{lin}|$"),
                Line2D([], [], color=bound["color"], marker="_", ms=14, mew=bound["lw"], ls="none", label=r"bound $3u$"),
            ],
            fontsize=style.SMALL_LEGEND_SIZE,
            loc="best",
        )
    else:
        ax.text(0.5, 0.5, "no row judged absolutely", ha="center", va="center", transform=ax.transAxes)
        ax.set_xticks([])
    ax.set_yscale("log")
    ax.set_ylabel(r"$|\sigma_{nl} - \sigma_{lin}|$, $3u$ [1/s]")
    ax.set_title(r"(b) rows with $\sigma_{lin} = 0$ to working precision (judged absolutely)", fontsize=style.PANEL_TITLE_SIZE)


def verification_relative_panel(ax: Any, table: xr.Dataset | VerificationRows) -> None:
    """Per row (position): ``|σ_nl - σ_lin| / |σ_lin|`` with its tolerance, ``u / |σ_lin|`` with its limit.

    The limit is a tenth of the tolerance; rows judged absolutely are marked along the
    bottom; failing rows are ringed and the criteria they fail written above them.
    """
    r = _rows(table)
    g_tol = r.growth_rate_tolerance
    x = np.arange(len(r.models))
    rel_rows = ~r.absolute
    ax.scatter(
        x[rel_rows],
        _log_values(r.rel[rel_rows]),
        c=list(r.colors[rel_rows]),
        s=style.ROW_POINT_SIZE,
        zorder=3,
        gid="relative:difference",
    )
    ax.scatter(x[rel_rows], _log_values(r.rel_u[rel_rows]), zorder=2, gid="relative:uncertainty", **style.UNCERTAINTY_MARKER)
    ax.axhline(g_tol, gid="tolerance:growth_rate", **style.TOLERANCE_LINE)
    ax.axhline(0.1 * g_tol, gid="tolerance:uncertainty", **style.LIMIT_LINE)
    if r.absolute.any():
        bottom = blended_transform_factory(ax.transData, ax.transAxes)
        n_abs = int(r.absolute.sum())
        ax.scatter(x[r.absolute], np.full(n_abs, _BOTTOM), transform=bottom, gid="absolute:rows", **style.ABSOLUTE_ROW_MARKER)
        if (r.failing & r.absolute).any():
            sel = r.failing & r.absolute
            ax.scatter(x[sel], np.full(sel.sum(), _BOTTOM), transform=bottom, gid="failing:absolute", **style.FAIL_RING)
    if (r.failing & rel_rows).any():
        sel = r.failing & rel_rows
        ax.scatter(x[sel], _log_values(r.rel[sel]), gid="failing", **style.FAIL_RING)
    top = blended_transform_factory(ax.transData, ax.transAxes)
    for i in np.flatnonzero(r.failing):
        ax.text(
            i,
            0.97,
            "fails: " + ", ".join(r.failed[i]),
            transform=top,
            rotation=90,
            ha="center",
            va="top",
            fontsize=style.TICK_LABEL_SIZE,
            color=style.FAIL_COLOR,
        )
    ax.set_yscale("log")
    ax.set_ylabel(r"$|\sigma_{nl} - \sigma_{lin}| \,/\, |\sigma_{lin}|$ [1]")
    ax.set_title("(c) relative growth-rate difference per row", fontsize=style.PANEL_TITLE_SIZE)
    unc, tol, lim, mark = style.UNCERTAINTY_MARKER, style.TOLERANCE_LINE, style.LIMIT_LINE, style.ABSOLUTE_ROW_MARKER
    ax.legend(
        handles=[
            Line2D([], [], color=style.NEUTRAL_COLOR, marker="o", ls="none", label="relative difference"),
            Line2D(
                [],
                [],
                color=unc["color"],
                marker="_",
                ms=12,
                mew=unc["lw"],
                ls="none",
                label=r"relative uncertainty $u/|\sigma_{lin}|$",
            ),
            Line2D([], [], color=tol["color"], ls=tol["ls"], label=f"tolerance {100 * g_tol:g} %"),
            Line2D([], [], color=lim["color"], ls=lim["ls"], label=f"uncertainty limit {10 * g_tol:g} %"),
            Line2D([], [], color=mark["color"], marker=mark["marker"], ls="none", label="judged absolutely (panel b)"),
        ],
        fontsize=style.SMALL_LEGEND_SIZE,
        loc="center left",
        bbox_to_anchor=(1.0, 0.5),
    )


def verification_frequency_panel(ax: Any, table: xr.Dataset | VerificationRows) -> None:
    """Per row: the relative frequency difference ``|f_nl - f_lin| / f_lin`` with its tolerance; rows named below."""
    r = _rows(table)
    n = len(r.models)
    x = np.arange(n)
    ax.scatter(x, _log_values(r.f_rel), c=list(r.colors), s=style.ROW_POINT_SIZE, zorder=3, gid="frequency:difference")
    ax.axhline(r.frequency_tolerance, gid="tolerance:frequency", **style.TOLERANCE_LINE)
    if r.failing.any():
        ax.scatter(x[r.failing], _log_values(r.f_rel[r.failing]), gid="failing", **style.FAIL_RING)
    ax.set_yscale("log")
    ax.set_ylabel(r"$|f_{nl} - f_{lin}| \,/\, f_{lin}$ [1]")
    ax.set_title("(d) relative frequency difference per row", fontsize=style.PANEL_TITLE_SIZE)
    tol = style.TOLERANCE_LINE
    ax.legend(
        handles=[Line2D([], [], color=tol["color"], ls=tol["ls"], label=f"tolerance {100 * r.frequency_tolerance:g} %")],
        fontsize=style.SMALL_LEGEND_SIZE,
        loc="center left",
        bbox_to_anchor=(1.0, 0.5),
    )
    ax.set_xticks(x, r.labels, rotation=90, fontsize=style.TICK_LABEL_SIZE)
    ax.set_xlim(-0.7, n - 0.3)
    ax.set_xlabel("row (case:mode), coloured by model")
    for tick, i in zip(ax.get_xticklabels(), x, strict=True):
        tick.set_color(r.colors[i])
        if r.failing[i]:
            tick.set_fontweight("bold")
