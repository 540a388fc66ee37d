"""Panels of the runs past the linear range: the envelope, the excited mode's amplitude, the time in contact.

Each panel draws one excited mode of an amplitude study (:func:`calstudy.studies.beyond.amplitude_study`)
on one axes, one colour per initial amplitude ``A0``: :func:`envelope_panel` (the largest ``|q|`` per
envelope window, against ``A0 exp(σ_lin t)``, with the first lift-off and sticking events),
:func:`modal_amplitude_panel` (the excited mode's amplitude) and :func:`contact_panel` (the time in
contact); :func:`beyond_legend_handles` gives the legend they share.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import xarray as xr
from matplotlib.lines import Line2D

import calstudy.data  # noqa: F401  (registers ds.calstudy)
from calstudy.presentation import style

__all__ = ["beyond_legend_handles", "contact_panel", "envelope_panel", "modal_amplitude_panel"]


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
