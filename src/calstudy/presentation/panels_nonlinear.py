"""Panels of the nonlinear-stage figures: each function draws one thing on one axes.

A panel is a function ``(ax, dataset, ...) -> None``; the figures of
:mod:`calstudy.presentation.figures_nonlinear` only lay them out. Nothing here computes
physics: the panels show the stored numbers.

* verification table (:func:`calstudy.studies.verification.verify`, several models
  concatenated along ``row``): :func:`verification_growth_rate_panel`,
  :func:`verification_absolute_panel`, :func:`verification_relative_panel`,
  :func:`verification_frequency_panel`;
* runs past the linear range (:func:`calstudy.studies.beyond.amplitude_study`), per
  excited mode: :func:`envelope_panel`, :func:`modal_amplitude_panel`, :func:`contact_panel`;
* random stability scans (:func:`calstudy.studies.scan.random_stability_scan`):
  :func:`scan_parameter_panel`, :func:`scan_slip_panel`.

Data artists carry a ``gid`` (e.g. ``"sigma:two-roller:decaying"``, ``"failing"``,
``"envelope:<amplitude index>"``, ``"scan:<class>"``) so that the plotted numbers can be
read back and checked. Colours, sizes and line styles come from
:mod:`calstudy.presentation.style`.

Examples
--------
>>> import numpy as np, xarray as xr
>>> from matplotlib.figure import Figure
>>> ds = xr.Dataset({"omega1": ("sample", [100.0, 200.0]), "omega2": ("sample", [100.0, 100.0]),
...                  "kby": ("sample", [1e9, 1e10]), "flutter": ("sample", np.array([1, 0], np.int8)),
...                  "divergence": ("sample", np.array([0, 0], np.int8)), "marginal": ("sample", np.array([0, 1], np.int8))})
>>> ax = Figure().add_subplot()
>>> scan_parameter_panel(ax, ds)
>>> [c.get_gid() for c in ax.collections]
['scan:marginal', 'scan:flutter']
"""

from __future__ import annotations

import math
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
    "beyond_legend_handles",
    "contact_panel",
    "envelope_panel",
    "modal_amplitude_panel",
    "scan_parameter_panel",
    "scan_slip_panel",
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


def _label(ds: xr.Dataset, key: str, fallback: str) -> str:
    """Axis label of ``key``: its stored symbol (else ``fallback``, its long_name being a sentence) and its units."""
    units = ds.calstudy.units(key)
    text = ds.calstudy.symbol(key) if ds[key].attrs.get("symbol") else fallback
    return f"{text} [{units}]" if units else text


# -- verification -------------------------------------------------------------------------------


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


# -- beyond the linear range ----------------------------------------------------------------------


def _valid(t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ok = np.isfinite(t) & np.isfinite(y)
    return t[ok], y[ok]


def _log_limits(ax: Any, lows: list[float], highs: list[float]) -> None:
    if lows:  # the data, not the linear references, set the range
        lo, hi = min(lows), max(highs)
        margin = max(1.3, (hi / lo) ** 0.06) if lo > 0 else 1.3
        ax.set_ylim(lo / margin, hi * margin)


def _envelope(ds: xr.Dataset, im: int, ia: int) -> tuple[np.ndarray, np.ndarray]:
    """Envelope ``max |q|`` over the dofs per valid window, preceded by ``(0, A0)``."""
    env = np.asarray(ds["envelope"].values[im, ia], float)
    t_w = np.asarray(ds["window_time"].values[im, ia], float)
    size = np.max(np.where(np.isfinite(env), env, -np.inf), axis=-1)
    t, y = _valid(t_w, np.where(np.isfinite(size), size, np.nan))
    return np.r_[0.0, t], np.r_[float(ds["amplitude"].values[ia]), y]


def _run_end(ds: xr.Dataset, im: int) -> float:
    """Time of the last valid envelope window over every amplitude of mode position ``im``."""
    return max([0.0] + [float(_envelope(ds, im, ia)[0][-1]) for ia in range(ds.sizes["amplitude"])])


def _mode_position(ds: xr.Dataset, mode: int) -> int:
    return [int(m) for m in ds["mode"].values].index(int(mode))


def envelope_panel(ax: Any, ds: xr.Dataset, mode: int) -> None:
    """Envelope ``max |q|`` (log) of the runs exciting ``mode``, one colour per initial amplitude ``A0``.

    Each curve starts at ``(0, A0)``, then one point per envelope window (at its centre);
    dashed in the same colour the linear model ``A0 exp(σ_lin t)``; markers at the first
    lift-off and at the first entry of a sticking point into each roller's nip, on the
    curve at the event time; dotted the compression ``h1 - h0`` a lift-off has to undo.
    """
    im = _mode_position(ds, mode)
    amplitudes = np.asarray(ds["amplitude"].values, float)
    shades = style.amplitude_colors(len(amplitudes))
    rollers = [str(r) for r in ds["roller"].values]
    sigma = float(ds["growth_rate_linear"].values[im])
    freq = float(ds["frequency_linear_hz"].values[im])
    gap = ds.calstudy.get("lift_off_compression", math.nan)
    lows, highs = [], []
    lift_marker, lift_size = style.LIFT_OFF_MARKER
    for ia in range(len(amplitudes)):
        t, y = _envelope(ds, im, ia)
        lows.append(float(np.min(y)))
        highs.append(float(np.max(y)))
        ax.plot(t, y, "-", color=shades[ia], gid=f"envelope:{ia}", **style.TIME_SERIES_LINE)
        ax.plot(t, amplitudes[ia] * np.exp(sigma * t), color=shades[ia], gid=f"linear:{ia}", **style.LINEAR_MODEL_LINE)
        lift = float(ds["first_lift_off_time"].values[im, ia])
        if math.isfinite(lift):
            ax.plot(
                [lift],
                [np.interp(lift, t, y)],
                lift_marker,
                color=shades[ia],
                ms=lift_size,
                gid=f"lift_off:{ia}",
                **style.EVENT_MARKER,
            )
        for ir, roller in enumerate(rollers):
            ts = float(ds["first_stick_time"].values[im, ia, ir])
            if math.isfinite(ts):
                ax.plot(
                    [ts],
                    [np.interp(ts, t, y)],
                    style.STICK_MARKERS[ir % len(style.STICK_MARKERS)],
                    color=shades[ia],
                    ms=style.STICK_MARKER_SIZE,
                    gid=f"stick:{roller}:{ia}",
                    **style.EVENT_MARKER,
                )
    if math.isfinite(gap):
        ax.axhline(gap, gid="compression", **style.THRESHOLD_LINE)
    _log_limits(ax, lows, highs)
    ax.set_yscale("log")
    ax.set_ylabel("envelope: largest |q| [m]")
    ax.set_title(f"mode {mode}: {freq:.2f} Hz, " + r"$\sigma_{lin}$" + f" = {sigma:.4g} 1/s", fontsize=style.PANEL_TITLE_SIZE)


def modal_amplitude_panel(ax: Any, ds: xr.Dataset, mode: int) -> None:
    """The excited mode's amplitude ``max |η| / |η(0)|`` per window (log), from 1; dashed black ``exp(σ_lin t)``."""
    im = _mode_position(ds, mode)
    shades = style.amplitude_colors(ds.sizes["amplitude"])
    sigma = float(ds["growth_rate_linear"].values[im])
    lows, highs = [], []
    for ia in range(ds.sizes["amplitude"]):
        t_w = np.asarray(ds["window_time"].values[im, ia], float)
        tm, m = _valid(t_w, np.asarray(ds["modal_amplitude"].values[im, ia], float))
        tm, m = np.r_[0.0, tm], np.r_[1.0, m]
        lows.append(float(np.min(m)))
        highs.append(float(np.max(m)))
        ax.plot(tm, m, "-", color=shades[ia], gid=f"modal:{ia}", **style.THIN_SERIES_LINE)
    grid = np.linspace(0.0, _run_end(ds, im), 200)
    ax.plot(grid, np.exp(sigma * grid), color="black", gid="linear:modal", **{**style.LINEAR_MODEL_LINE, "lw": 1.0})
    _log_limits(ax, lows, highs)
    ax.set_yscale("log")
    ax.set_ylabel(r"excited mode $\max|\eta| / |\eta(0)|$ [1]")


def contact_panel(ax: Any, ds: xr.Dataset, mode: int) -> None:
    """The fraction of each envelope window with the rollers on the paper, against time."""
    im = _mode_position(ds, mode)
    shades = style.amplitude_colors(ds.sizes["amplitude"])
    for ia in range(ds.sizes["amplitude"]):
        t_w = np.asarray(ds["window_time"].values[im, ia], float)
        tc, c = _valid(t_w, np.asarray(ds["contact_fraction"].values[im, ia], float))
        ax.plot(tc, c, "-", color=shades[ia], gid=f"contact:{ia}", **style.THIN_SERIES_LINE)
    t_end = _run_end(ds, im)
    ax.set_ylim(-0.03, 1.05)
    ax.set_xlim(-0.015 * t_end, 1.015 * t_end)
    ax.set_xlabel("time [s] (points: envelope windows, at their centres)")
    ax.set_ylabel("time in contact [1]")


def beyond_legend_handles(ds: xr.Dataset) -> list[Line2D]:
    """Legend entries of the beyond-linear panels: amplitudes, the linear model, events, the compression."""
    ratios = np.asarray(ds["amplitude_ratio"].values, float)
    shades = style.amplitude_colors(len(ratios))
    rollers = [str(r) for r in ds["roller"].values]
    gap = ds.calstudy.get("lift_off_compression", math.nan)
    lw = style.TIME_SERIES_LINE["lw"]
    lift_marker, lift_size = style.LIFT_OFF_MARKER
    event = {"color": style.EVENT_LEGEND_COLOR, "mec": style.EVENT_MARKER["mec"], "ls": "none"}
    handles = [Line2D([], [], color=shades[k], lw=lw, label=f"$A_0$ = {r:g} (h1 − h0)") for k, r in enumerate(ratios)]
    handles += [
        Line2D([], [], color=style.NEUTRAL_COLOR, label=r"linear model, $\exp(\sigma_{lin} t)$", **style.LINEAR_MODEL_LINE),
        Line2D([], [], marker=lift_marker, ms=lift_size, label="first lift-off", **event),
    ]
    handles += [
        Line2D(
            [],
            [],
            marker=style.STICK_MARKERS[ir % len(style.STICK_MARKERS)],
            ms=style.STICK_MARKER_SIZE,
            label=f"sticking point enters the {roller} nip",
            **event,
        )
        for ir, roller in enumerate(rollers)
    ]
    if math.isfinite(gap):
        line = style.THRESHOLD_LINE
        handles.append(Line2D([], [], color=line["color"], ls=line["ls"], label=f"compression h1 − h0 = {gap * 1e6:.4g} µm"))
    return handles


# -- random stability scans -----------------------------------------------------------------------


def _scan_valid(ds: xr.Dataset) -> np.ndarray | None:
    """Per sample: every premise of the model holds (the scan's ``valid``); ``None`` for scans without it."""
    return np.asarray(ds["valid"].values).astype(int) == 1 if "valid" in ds else None


def _scatter_classes(ax: Any, x: np.ndarray, y: np.ndarray, classes: np.ndarray, valid: np.ndarray | None = None) -> None:
    """Samples by class; with ``valid``, the unstable classes split: filled where every premise holds, hollow where one fails."""
    from calstudy.studies.scan import SCAN_CLASSES  # here: the envelope figures need none of its imports (scipy)

    for name in SCAN_CLASSES:  # stable and marginal first, the growing classes on top
        sel = classes == name
        if not sel.any():
            continue
        big = name not in ("stable", "marginal")
        size = style.SCAN_POINT_SIZE["growing" if big else "quiet"]
        color = style.CLASS_COLORS[name]
        if not big or valid is None:
            ax.scatter(
                x[sel],
                y[sel],
                s=size,
                color=color,
                zorder=3 if big else 2,
                lw=0,
                gid=f"scan:{name}",
                label=f"{name} ({int(sel.sum())})",
            )
            continue
        inside, outside = sel & valid, sel & ~valid
        if inside.any():
            label = f"{name}, premises hold ({int(inside.sum())})"
            ax.scatter(x[inside], y[inside], s=size, color=color, zorder=3.5, lw=0, gid=f"scan:{name}", label=label)
        if outside.any():
            label = f"{name}, a premise fails ({int(outside.sum())})"
            ax.scatter(
                x[outside],
                y[outside],
                s=size,
                edgecolors=color,
                zorder=3,
                gid=f"scan:{name}:invalid",
                label=label,
                **style.SCAN_INVALID,
            )


def scan_parameter_panel(ax: Any, ds: xr.Dataset) -> None:
    """Scan samples by class over ``ω1/ω2`` (log) and ``k_by`` (log), with ω1 = ω2 dashed.

    Flutter needs two modes close in frequency. A scan without ``omega1``, ``omega2`` or
    ``kby`` shows its first two varied parameters instead. Points coloured by class
    (:func:`calstudy.studies.scan.scan_classes`); with the scan's ``valid``, unstable
    samples are filled where every premise holds and hollow where one fails.
    """
    from calstudy.studies.scan import scan_classes

    classes = scan_classes(ds)
    if all(key in ds for key in ("omega1", "omega2", "kby")):
        x = np.asarray(ds["omega1"].values, float) / np.asarray(ds["omega2"].values, float)
        y = np.asarray(ds["kby"].values, float)
        xl = r"$\omega_1/\omega_2$, ratio of the uncoupled roller frequencies [1]"
        yl = _label(ds, "kby", r"bedding stiffness $k_{by}$")
        ax.axvline(1.0, gid="equal_frequencies", **style.GUIDE_LINE)
        ax.set_xscale("log")
        ax.set_yscale("log")
    else:
        skip = ("flutter", "divergence", "marginal", "max_growth_rate", "valid", "damping_only_unstable")
        keys = [v for v in ds.data_vars if ds[v].dims == ("sample",) and v not in skip and np.ptp(ds[v].values) > 0]
        x, y = np.asarray(ds[keys[0]].values, float), np.asarray(ds[keys[1]].values, float)
        xl, yl = _label(ds, keys[0], str(keys[0])), _label(ds, keys[1], str(keys[1]))
    _scatter_classes(ax, x, y, classes, _scan_valid(ds))
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    ax.legend(fontsize=style.SMALL_LEGEND_SIZE, loc="best", markerscale=2.0)


def scan_slip_panel(ax: Any, ds: xr.Dataset) -> None:
    """Scan samples by class over the two slips (symmetric log, linear within ±1e-3); the quadrants are the sign combinations.

    The title counts flutter among same-sign and opposite-sign samples.
    """
    from calstudy.studies.scan import scan_classes

    classes = scan_classes(ds)
    s1, s2 = np.asarray(ds["slip1"].values, float), np.asarray(ds["slip2"].values, float)
    _scatter_classes(ax, s1, s2, classes, _scan_valid(ds))
    ax.set_xscale("symlog", linthresh=1e-3)
    ax.set_yscale("symlog", linthresh=1e-3)
    style.zero_line(ax, gid="zero:slip2")
    style.zero_line(ax, vertical=True, gid="zero:slip1")
    ax.set_xlabel(_label(ds, "slip1", r"upper roller slip ratio slip1 = $\Omega_1 r_1/v - 1$"))
    ax.set_ylabel(_label(ds, "slip2", r"lower roller slip ratio slip2 = $\Omega_2 r_2/v - 1$"))
    fl = np.asarray(ds["flutter"].values).astype(bool)
    same, opp = s1 * s2 > 0, s1 * s2 < 0
    model = ds.calstudy.get("model", "scan")
    valid = _scan_valid(ds)
    where = "" if valid is None else f"\n{int((fl & valid).sum())} of {int(fl.sum())} flutter samples where every premise holds"
    ax.set_title(
        f"{model}: flutter in {int((fl & same).sum())} of {int(same.sum())} same-sign samples\n"
        f"(top right, bottom left), in {int((fl & opp).sum())} of {int(opp.sum())} opposite-sign samples{where}",
        fontsize=style.SMALL_TITLE_SIZE,
    )
