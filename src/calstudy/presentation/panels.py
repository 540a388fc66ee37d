"""Panels of the linear-stage figures: each function draws one thing from a stored dataset on one axes.

A panel is a function ``(ax, dataset, ...) -> None``: it draws on the matplotlib axes
``ax`` from a dataset in the layout of :func:`calstudy.studies.sweep.assemble_linear`
(dims ``(axes..., mode, dof)``, variables ``growth_rate`` [1/s], ``frequency`` [Hz],
``max_growth_rate``, ``mode_label``, optionally ``growth_rate_tolerance``,
``critical_value``/``critical_frequency`` for one axis and ``boundary_<axis>`` for two)
and labels its axes from the stored metadata (:func:`axis_label`). Nothing here
computes physics: the panels show exactly the stored numbers. The figures of
:mod:`calstudy.presentation.figures` only lay panels out; compose your own the same way:

>>> import numpy as np, xarray as xr
>>> from matplotlib.figure import Figure
>>> d = np.linspace(0.0, 2.0, 5)
>>> ds = xr.Dataset(
...     {"growth_rate": (("d_scale", "mode"), -np.outer(d, [0.03, 0.02]), {"units": "1/s", "long_name": "growth rate"}),
...      "frequency": (("d_scale", "mode"), np.tile([17.0, 28.0], (5, 1)), {"units": "Hz", "long_name": "frequency"})},
...     coords={"d_scale": ("d_scale", d, {"units": "1", "long_name": "d/d0"}), "mode": [0, 1]})
>>> fig = Figure()
>>> left, right = fig.subplots(1, 2)
>>> root_locus_panel(left, ds)
>>> growth_rate_panel(right, ds, modes=[1])
>>> [ln.get_gid() for ln in right.lines if ln.get_gid().startswith("growth_rate")]
['growth_rate:1']

Every data artist carries a ``gid`` (``"growth_rate:<mode>"``, ``"frequency:<mode>"``,
``"locus:<mode>"``, ``"critical:<mode>"``, ``"reference:<mode>"``, ``"zero"``,
``"map"``, ``"boundary"``, ...), so the drawn numbers can be read back.

Conventions (colours, markers, line styles from :mod:`calstudy.presentation.style`):

* modes are coloured by their tracked identity (the ``mode`` coordinate, ordered by
  frequency at the sweep's reference point) with :func:`~calstudy.presentation.style.mode_color`;
* the zero line σ = 0 is drawn, critical values (σ crossing zero) are stars, the
  reference point is ringed (in a plane) or a dotted line (on a sweep axis);
* the valid domain (issue 8), when the dataset stores it — ``valid`` (sweep axes) int8,
  1 where every premise of the model holds, ``premise_margin`` (sweep axes, ``premise``)
  and ``critical_min_margin`` (``mode``): a map hatches the cells where a premise fails
  and draws its stability boundary solid inside the valid domain, dashed outside; a
  sweep axis gets a hatched grey band where a premise fails; a critical-value star is
  filled when every premise holds at the crossing (``critical_min_margin`` > 0), hollow
  when one fails. Datasets without these variables draw as before (boundary solid).
"""

from __future__ import annotations

import itertools
import math
import textwrap
from collections.abc import Sequence
from typing import Any

import contourpy
import numpy as np
import xarray as xr
from matplotlib import colors as mcolors
from matplotlib.collections import PolyCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import FixedLocator, MaxNLocator

from calstudy.data import schema
from calstudy.presentation import style

__all__ = [
    "SYMLOG_SPAN",
    "axis_label",
    "axis_spacing",
    "boundary_segments",
    "colorbar_ticks",
    "critical_valid",
    "deviation_label",
    "failing_premises",
    "few_ticks",
    "frequency_limits",
    "frequency_panel",
    "growth_rate_panel",
    "growth_rate_scale",
    "mode_label",
    "reference_index",
    "root_locus_panel",
    "split_modes",
    "stability_map_panel",
    "sweep_axes",
    "sweep_norm",
    "symbol",
    "valid_mask",
    "validity_handles",
]

#: A growth-rate axis switches to symlog when |σ| spans more than this ratio.
SYMLOG_SPAN = 1e3
#: A map of more cells is dense: its colour mesh and hatching are rasterised in vector output.
DENSE_MAP_CELLS = 10_000
#: At most this many root-found boundary points are marked on a map (evenly chosen in stored order).
MAX_BOUNDARY_DOTS = 400
#: Where a map's legend goes: centred below the axes (under the axis label), so it hides no cell, line or point.
MAP_LEGEND: dict[str, Any] = {"loc": "upper center", "bbox_to_anchor": (0.5, -0.12)}


# -- what the dataset says ------------------------------------------------------------------------


def sweep_axes(ds: xr.Dataset) -> list[str]:
    """The sweep axes (dims of ``growth_rate`` other than ``mode``), in stored order."""
    return [d for d in ds["growth_rate"].dims if d != "mode"]


def axis_spacing(ds: xr.Dataset, axis: str) -> str:
    """``"log"`` or ``"linear"``: from the stored sweep spec, else guessed from the values (``ds.calstudy.spacing``)."""
    return ds.calstudy.spacing(axis)


def reference_index(ds: xr.Dataset) -> tuple[int, ...]:
    """Grid index of the sweep's reference point (nearest grid value per axis), else the middle (``ds.calstudy``)."""
    return ds.calstudy.reference_index


def split_modes(ds: xr.Dataset, side_panel_above_hz: float = 100.0) -> tuple[list[int], list[int]]:
    """Modes below and above ``side_panel_above_hz`` at the reference point."""
    f = np.asarray(ds["frequency"].values)[reference_index(ds)]
    modes = [int(m) for m in ds["mode"].values]
    low = [m for i, m in enumerate(modes) if not f[i] > side_panel_above_hz]
    high = [m for i, m in enumerate(modes) if f[i] > side_panel_above_hz]
    if not low:  # nothing below the threshold: no side panel
        return high, []
    return low, high


def symbol(ds: xr.Dataset, name: str) -> str:
    """Short symbol of the stored variable ``name`` for an axis label (``"Re λ"``).

    The variable's ``symbol`` attribute; for files written before symbols were stored,
    the symbol the schema declares for the variable (:data:`calstudy.data.schema.DATASETS`);
    else its long_name.
    """
    if ds[name].attrs.get("symbol"):
        return ds.calstudy.symbol(name)
    declared = schema.DATASETS.get(ds.calstudy.kind or "linear", {}).get(name)
    return declared.symbol if declared is not None and declared.symbol else ds.calstudy.symbol(name)


def axis_label(ds: xr.Dataset, name: str) -> str:
    """``"<symbol> [<units>]"`` of the stored variable ``name`` (:func:`symbol`; no brackets without units)."""
    units = ds.calstudy.units(name)
    return f"{symbol(ds, name)} [{units}]" if units else symbol(ds, name)


def deviation_label(ds: xr.Dataset, name: str) -> str:
    """``"<symbol> − <symbol>(reference) [<units>]"``: the change of ``name`` from the reference point."""
    units = ds.calstudy.units(name)
    text = f"{symbol(ds, name)} − {symbol(ds, name)}(reference)"
    return f"{text} [{units}]" if units else text


def mode_label(ds: xr.Dataset, mode: int) -> str:
    """Legend entry of ``mode``: the stored ``mode_label``, else its frequency at the reference point."""
    if "mode_label" in ds:
        return str(ds["mode_label"].sel(mode=mode).values)
    f = float(np.asarray(ds["frequency"].sel(mode=mode).values)[reference_index(ds)])
    return f"mode {mode} ({f:.1f} Hz)"


def _tolerance(ds: xr.Dataset) -> np.ndarray:
    if "growth_rate_tolerance" in ds:
        return np.asarray(ds["growth_rate_tolerance"].values, float)
    return np.zeros(ds["growth_rate"].shape)


def growth_rate_scale(ds: xr.Dataset) -> tuple[bool, float]:
    """Whether the growth-rate axis is symlog (|σ| over all modes spans more than :data:`SYMLOG_SPAN`), and its linthresh.

    Values zero within round-off (``|σ| <= growth_rate_tolerance``) are ignored.
    """
    mag = np.abs(np.asarray(ds["growth_rate"].values, float))
    sig = mag[(mag > _tolerance(ds)) & np.isfinite(mag)]
    if sig.size == 0:
        return False, 1.0
    lo, hi = float(sig.min()), float(sig.max())
    if hi / lo <= SYMLOG_SPAN:
        return False, 1.0
    return True, 10.0 ** math.floor(math.log10(lo))


def sweep_norm(ds: xr.Dataset) -> mcolors.Normalize:
    """Normalisation of the (single) sweep axis onto the light → dark shades of a root locus."""
    (axis,) = sweep_axes(ds)
    x = np.asarray(ds[axis].values, float)
    return mcolors.Normalize(vmin=float(x.min()), vmax=float(x.max()))


def _critical(ds: xr.Dataset, mode: int) -> tuple[float, float]:
    if "critical_value" not in ds:
        return math.nan, math.nan
    cv = float(ds["critical_value"].sel(mode=mode))
    cf = float(ds["critical_frequency"].sel(mode=mode)) if "critical_frequency" in ds else math.nan
    return cv, cf


def valid_mask(ds: xr.Dataset, axes: Sequence[str] | None = None) -> np.ndarray | None:
    """Where every premise of the model holds (the stored ``valid``), as bool over ``axes`` (default: the sweep axes).

    ``None`` when the dataset does not store ``valid`` (files written before issue 8).
    """
    if "valid" not in ds:
        return None
    axes = list(sweep_axes(ds) if axes is None else axes)
    v = ds["valid"]
    extra = [d for d in v.dims if d not in axes]
    if extra:  # further sweep axes beyond the drawn ones: valid where every point of them is
        v = v.min(extra)
    return np.asarray(v.transpose(*axes).values).astype(int) == 1


def failing_premises(ds: xr.Dataset) -> list[str]:
    """Names of the premises that fail somewhere in the dataset (``premise_margin`` <= 0), in stored order."""
    if "premise_margin" not in ds or "premise" not in ds["premise_margin"].dims:
        return []
    m = ds["premise_margin"]
    fails = (m <= 0).any([d for d in m.dims if d != "premise"])
    return [str(n) for n, f in zip(ds["premise"].values, np.asarray(fails.values), strict=True) if f]


def critical_valid(ds: xr.Dataset, mode: int) -> bool | None:
    """Whether every premise holds at ``mode``'s critical value (``critical_min_margin`` > 0); ``None``: not stored."""
    if "critical_min_margin" not in ds:
        return None
    margin = float(ds["critical_min_margin"].sel(mode=mode))
    return None if math.isnan(margin) else margin > 0


def validity_handles(ds: xr.Dataset, *, band: bool = True, stars: Sequence[bool | None] = ()) -> list[Any]:
    """Legend entries that say what the validity marks mean (empty when the dataset has none).

    ``band``: the hatched range of a sweep axis where a premise fails is drawn;
    ``stars``: validity of the drawn critical values (one entry per star kind present).
    """
    handles: list[Any] = []
    mask = valid_mask(ds)
    if band and mask is not None and not mask.all():
        names = failing_premises(ds)
        label = "a premise fails" + (f" ({', '.join(names)})" if names else "")
        label = "\n".join(textwrap.wrap(label, 44, subsequent_indent="  "))  # narrow side panels
        b = style.INVALID_BAND
        handles.append(Patch(facecolor=b["facecolor"], edgecolor=b["edgecolor"], hatch=b["hatch"], lw=0.0, label=label))
    star = {k: v for k, v in style.CRITICAL_MARKER.items() if k != "zorder"}
    if True in stars:
        handles.append(Line2D([], [], color=style.NEUTRAL_COLOR, label="critical value, every premise holds", **star))
    if False in stars:
        hollow = {**star, **style.CRITICAL_MARKER_INVALID, "mec": style.NEUTRAL_COLOR}
        handles.append(Line2D([], [], color=style.NEUTRAL_COLOR, label="critical value, a premise fails", **hollow))
    return handles


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """Index ranges ``[i, j]`` (inclusive) of consecutive True entries of ``mask``."""
    idx = np.flatnonzero(np.diff(np.r_[0, mask.astype(int), 0]))
    return [(int(a), int(b) - 1) for a, b in zip(idx[::2], idx[1::2], strict=True)]


def _invalid_band(ax: Any, ds: xr.Dataset, axis: str) -> None:
    """Hatched grey bands over the sweep-axis ranges where a premise fails (cells around the grid points, within the sweep)."""
    mask = valid_mask(ds, [axis])
    if mask is None or mask.all():
        return
    x = np.asarray(ds[axis].values, float)
    edges = np.clip(_edges(x, axis_spacing(ds, axis) == "log" and bool((x > 0).all())), np.min(x), np.max(x))
    for i, j in _runs(~mask):
        ax.axvspan(edges[i], edges[j + 1], gid="invalid", **style.INVALID_BAND)


def _modes(ds: xr.Dataset, modes: Sequence[int] | None) -> list[int]:
    return [int(m) for m in (ds["mode"].values if modes is None else modes)]


def frequency_limits(ax: Any, values: np.ndarray) -> None:
    """Y limits of a frequency axis: the data with 10 % padding, but never narrower than 10 % of the mean.

    Frequencies that change by 1e-6 Hz must look constant, not fill the panel; no offset notation.
    """
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return
    lo, hi = float(v.min()), float(v.max())
    mid = 0.5 * (lo + hi)
    half = max(0.6 * (hi - lo), 0.05 * abs(mid), 0.5)
    ax.set_ylim(mid - half, mid + half)
    ax.ticklabel_format(axis="y", useOffset=False, style="plain")


def few_ticks(ax: Any, anchor: float | None = None) -> None:
    """Few major ticks on a linear x axis (narrow side panels), one of them at ``anchor`` (e.g. the reference value).

    The ticks are ``anchor + k·step`` with a round step (1, 2, 2.5 or 5 times a power of
    ten) giving at most four intervals over the view; without ``anchor``, at most three
    intervals wherever matplotlib puts them.
    """
    if ax.get_xscale() != "linear":
        return
    if anchor is None or not math.isfinite(anchor):
        ax.xaxis.set_major_locator(MaxNLocator(nbins=3))
        return
    lo, hi = sorted(ax.get_xlim())
    lo, hi = min(lo, anchor), max(hi, anchor)
    ticks = MaxNLocator(nbins=4, steps=[1, 2, 2.5, 5, 10]).tick_values(lo, hi)
    step = float(np.min(np.diff(ticks))) if len(ticks) > 1 else max(hi - lo, 1.0)
    k = np.arange(math.floor((lo - anchor) / step), math.ceil((hi - anchor) / step) + 1)
    values = anchor + k * step
    values = np.where(np.abs(values) < 1e-9 * step, 0.0, values)
    ax.xaxis.set_major_locator(FixedLocator(values))


# -- panels ---------------------------------------------------------------------------------------


def root_locus_panel(
    ax: Any, ds: xr.Dataset, modes: Sequence[int] | None = None, *, norm: mcolors.Normalize | None = None, legend: bool = True
) -> None:
    """Eigenvalues of ``modes`` (default: all) in the complex plane while the single sweep axis varies (paper's Figure 6).

    x: growth rate σ = Re λ, y: frequency Im λ / 2π. Each mode is a line in its colour
    with points shaded light → dark by the sweep value (``norm``, default
    :func:`sweep_norm`), the reference point ringed, the span of the frequency over
    the sweep written beside it and the critical value (σ = 0) starred (hollow where a
    premise fails there). Points at sweep values where a premise fails (``valid`` = 0)
    are boxed (``"invalid:<mode>"``).
    """
    (axis,) = sweep_axes(ds)
    modes = _modes(ds, modes)
    x = np.asarray(ds[axis].values, float)
    ref = reference_index(ds)
    norm = norm or sweep_norm(ds)
    mask = valid_mask(ds, [axis])
    stars: list[bool | None] = []
    for m in modes:
        s = np.asarray(ds["growth_rate"].sel(mode=m).values, float)
        f = np.asarray(ds["frequency"].sel(mode=m).values, float)
        c = style.mode_color(m)
        ax.plot(s, f, color=c, label=mode_label(ds, m), gid=f"locus:{m}", **style.LOCUS_LINE)
        ax.scatter(
            s, f, c=x, cmap=style.shades(c), norm=norm, s=style.LOCUS_POINT_SIZE, edgecolors="none", zorder=3, gid=f"shades:{m}"
        )
        style.reference_marker(ax, s[ref], f[ref], gid=f"reference:{m}")
        span = float(np.nanmax(f) - np.nanmin(f))
        ax.annotate(
            f"Δf = {span:.2g} Hz",
            (float(np.nanmin(s)), float(np.nanmean(f))),
            textcoords="offset points",
            xytext=(0, 7),
            fontsize=style.ANNOTATION_SIZE,
            color=c,
        )
        if mask is not None and not mask.all():
            ax.scatter(s[~mask], f[~mask], gid=f"invalid:{m}", **style.INVALID_POINT)
        cv, cf = _critical(ds, m)
        if np.isfinite(cv):
            ok = critical_valid(ds, m)
            stars.append(ok)
            style.critical_marker(ax, 0.0, cf, c, valid=ok is not False, gid=f"critical:{m}")
            ax.annotate(
                f"{axis} = {cv:.3g}", (0.0, cf), textcoords="offset points", xytext=(6, -12), fontsize=style.ANNOTATION_SIZE
            )
    style.zero_line(ax, vertical=True, gid="zero")
    ax.set_xlabel(axis_label(ds, "growth_rate"))
    ax.set_ylabel(axis_label(ds, "frequency"))
    ax.grid(**style.GRID)
    frequency_limits(ax, np.asarray(ds["frequency"].sel(mode=modes).values))
    if legend:
        handles, _ = ax.get_legend_handles_labels()
        handles += validity_handles(ds, band=False, stars=stars)
        if mask is not None and not mask.all():
            names = failing_premises(ds)
            p = style.INVALID_POINT
            label = "a premise fails" + (f" ({', '.join(names)})" if names else "")
            handles.append(
                Line2D([], [], ls="none", marker=p["marker"], mfc="none", mec=p["edgecolors"], mew=p["linewidths"], label=label)
            )
        ax.legend(handles=handles, loc="best", fontsize=style.LEGEND_SIZE, framealpha=style.LEGEND_FRAME_ALPHA)


def growth_rate_panel(
    ax: Any,
    ds: xr.Dataset,
    modes: Sequence[int] | None = None,
    *,
    deviation: bool = False,
    scale: tuple[bool, float] | None = None,
    legend: bool = True,
) -> None:
    """Growth rates σ of ``modes`` (default: all) against the single sweep axis (paper's Figures 7 and 8).

    With ``deviation``, ``σ − σ(reference)`` per mode (small trends), on a linear scale.
    ``scale`` is (symlog?, linthresh), default :func:`growth_rate_scale` over all modes,
    so that panels of one figure share it. Critical values are starred on σ = 0 (hollow
    where a premise fails at the crossing); the reference point is a dotted line; a
    log-spaced sweep axis is drawn logarithmic; the ranges where a premise fails are a
    hatched grey band (``"invalid"``).
    """
    (axis,) = sweep_axes(ds)
    modes = _modes(ds, modes)
    symlog, linthresh = scale or growth_rate_scale(ds)
    x = np.asarray(ds[axis].values, float)
    ref = reference_index(ds)[0]
    _invalid_band(ax, ds, axis)
    stars: list[bool | None] = []
    for m in modes:
        s = np.asarray(ds["growth_rate"].sel(mode=m).values, float)
        c = style.mode_color(m)
        y = s - s[ref] if deviation else s
        gid = f"{'deviation' if deviation else 'growth_rate'}:{m}"
        ax.plot(x, y, color=c, label=mode_label(ds, m), gid=gid, **style.SERIES_LINE)
        cv, _ = _critical(ds, m)
        if np.isfinite(cv) and not deviation:
            ok = critical_valid(ds, m)
            stars.append(ok)
            style.critical_marker(ax, cv, 0.0, c, valid=ok is not False, gid=f"critical:{m}")
            ax.annotate(
                f"{cv:.4g}", (cv, 0.0), textcoords="offset points", xytext=(5, 6), fontsize=style.ANNOTATION_SIZE, color=c
            )
    style.reference_line(ax, x[ref], gid="reference")
    style.zero_line(ax, gid="zero")
    if axis_spacing(ds, axis) == "log":
        ax.set_xscale("log")
    ax.set_xlabel(axis_label(ds, axis))
    if deviation:
        ax.set_ylabel(deviation_label(ds, "growth_rate"))
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 3))
    else:
        if symlog:
            ax.set_yscale("symlog", linthresh=linthresh)
        ax.set_ylabel(axis_label(ds, "growth_rate") + (" (symlog)" if symlog else ""))
    ax.grid(**style.GRID)
    if legend:
        handles, _ = ax.get_legend_handles_labels()
        handles += validity_handles(ds, stars=stars)
        ax.legend(handles=handles, loc="best", fontsize=style.LEGEND_SIZE, framealpha=style.LEGEND_FRAME_ALPHA)


def frequency_panel(ax: Any, ds: xr.Dataset, modes: Sequence[int] | None = None) -> None:
    """Frequencies Im λ / 2π of ``modes`` (default: all) against the single sweep axis (hatched where a premise fails)."""
    (axis,) = sweep_axes(ds)
    modes = _modes(ds, modes)
    x = np.asarray(ds[axis].values, float)
    _invalid_band(ax, ds, axis)
    for m in modes:
        f = np.asarray(ds["frequency"].sel(mode=m).values, float)
        ax.plot(x, f, color=style.mode_color(m), lw=style.SERIES_LINE["lw"], label=mode_label(ds, m), gid=f"frequency:{m}")
    if axis_spacing(ds, axis) == "log":
        ax.set_xscale("log")
    ax.set_xlabel(axis_label(ds, axis))
    ax.set_ylabel(axis_label(ds, "frequency"))
    ax.grid(**style.GRID)
    frequency_limits(ax, np.asarray(ds["frequency"].sel(mode=modes).values))


def _edges(v: np.ndarray, log: bool) -> np.ndarray:
    if len(v) == 1:
        return np.array([v[0] * 0.9, v[0] * 1.1]) if log else np.array([v[0] - 0.5, v[0] + 0.5])
    u = np.log(v) if log else v
    mid = 0.5 * (u[1:] + u[:-1])
    e = np.concatenate([[u[0] - (mid[0] - u[0])], mid, [u[-1] + (u[-1] - mid[-1])]])
    return np.exp(e) if log else e


def colorbar_ticks(norm: mcolors.SymLogNorm, min_gap: float) -> np.ndarray:
    """Ticks of a symmetric-log colour bar: 0 and ±10^k, at least ``min_gap`` apart along the bar (fraction of its length).

    Every ``n``-th decade from the largest down, ``n`` the fewest that keeps neighbouring
    decades ``min_gap`` apart; a decade closer than ``min_gap`` to 0 is left out (its
    label would overprint 0's).
    """
    vmax = float(norm.vmax)
    linthresh = float(norm.linthresh)
    kmax, kmin = math.floor(math.log10(vmax)), math.ceil(math.log10(linthresh))
    ticks = [0.0]
    if kmax < kmin:
        return np.array(ticks)
    width = float(norm(10.0**kmax) - norm(10.0 ** (kmax - 1))) if kmax > kmin else 1.0
    step = max(1, math.ceil(min_gap / width - 1e-9)) if width > 0 else 1
    zero = float(norm(0.0))
    for k in range(kmax, kmin - 1, -step):
        if float(norm(10.0**k)) - zero >= min_gap:
            ticks += [10.0**k, -(10.0**k)]
    return np.array(sorted(ticks))


def _transform(v: np.ndarray, log: bool) -> np.ndarray:
    return np.log10(v) if log else np.asarray(v, float)


def _untransform(u: np.ndarray, log: bool) -> np.ndarray:
    return 10.0**u if log else u


def _cell(u: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """Index of the grid cell (around each grid value, edges half-way) that each of ``u`` lies in."""
    mid = 0.5 * (grid[1:] + grid[:-1])
    return np.clip(np.searchsorted(mid, u), 0, len(grid) - 1)


def boundary_segments(ds: xr.Dataset) -> list[tuple[np.ndarray, bool]]:
    """The stability boundary max σ = 0 of a map as polylines, each with the validity of the cells it runs through.

    The zero contour of ``max_growth_rate`` over the first two sweep axes, in the axes'
    own spacing (log axes in log10): its vertices lie on the grid lines between two grid
    points of opposite sign, and each is moved onto the boundary point located there by
    root-finding (``boundary_<axis>``) when the dataset has one, else kept where linear
    interpolation puts it. Grid points whose σ is zero within round-off
    (``growth_rate_tolerance``) are left out, so only strict sign changes count (as in
    the root-finding). Each
    contour is split where it passes from a cell where every premise holds into one
    where a premise fails (``valid`` of the grid cell each piece lies in; cells reach
    half-way to the neighbouring grid values, so the split is on a cell edge); without
    ``valid``, every piece counts as valid. Returns
    ``[(points (n, 2) in data units, valid), ...]``.
    """
    a0, a1 = sweep_axes(ds)[:2]
    smax = np.asarray(ds["max_growth_rate"].transpose(a0, a1).values, float)
    x, y = np.asarray(ds[a0].values, float), np.asarray(ds[a1].values, float)
    if len(x) < 2 or len(y) < 2:
        return []
    logx, logy = axis_spacing(ds, a0) == "log" and bool((x > 0).all()), axis_spacing(ds, a1) == "log" and bool((y > 0).all())
    if "growth_rate_tolerance" in ds:
        tol = np.asarray(ds["growth_rate_tolerance"].transpose(a0, a1, "mode").values, float).max(axis=-1)
    else:
        tol = np.zeros_like(smax)
    z = np.ma.masked_array(smax.T, mask=~np.isfinite(smax.T) | (np.abs(smax.T) <= tol.T))
    if z.count() == 0 or not (z.min() < 0 < z.max()):
        return []
    u, v = _transform(x, logx), _transform(y, logy)
    lines = contourpy.contour_generator(u, v, z, line_type="Separate").lines(0.0)
    b0, b1 = f"boundary_{a0}", f"boundary_{a1}"
    if ds.calstudy.boundary_found and b0 in ds and b1 in ds and ds.sizes.get("boundary_point", 0):
        roots = np.c_[_transform(np.asarray(ds[b0].values, float), logx), _transform(np.asarray(ds[b1].values, float), logy)]
        lines = [_onto_roots(np.asarray(line, float), roots, u, v) for line in lines]
    mask = valid_mask(ds, [a0, a1])
    out: list[tuple[np.ndarray, bool]] = []
    for line in lines:
        pts = np.asarray(line, float)
        if len(pts) < 2:
            continue
        if mask is not None:
            pts = _split_at_cell_edges(pts, u, v)
        mid = 0.5 * (pts[1:] + pts[:-1])
        ok = np.ones(len(mid), bool) if mask is None else mask[_cell(mid[:, 0], u), _cell(mid[:, 1], v)]
        for i, j in _runs(ok) + _runs(~ok):
            piece = pts[i : j + 2]
            out.append((np.c_[_untransform(piece[:, 0], logx), _untransform(piece[:, 1], logy)], bool(ok[i])))
    return out


def _onto_roots(pts: np.ndarray, roots: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Move each contour vertex on a grid line onto the root-found boundary point of the same grid edge."""
    out = pts.copy()
    du, dv = 1e-9 * max(np.ptp(u), 1e-300), 1e-9 * max(np.ptp(v), 1e-300)
    for k, (pu, pv) in enumerate(pts):
        for along, fixed, grid_along, tol in ((1, 0, v, du), (0, 1, u, dv)):  # vertical edge (u fixed), horizontal edge
            if np.min(np.abs(u - pu) if fixed == 0 else np.abs(v - pv)) > tol:
                continue
            p_along = pv if along == 1 else pu
            j = int(np.clip(np.searchsorted(grid_along, p_along), 1, len(grid_along) - 1))
            lo, hi = grid_along[j - 1], grid_along[j]
            fixed_value = pu if fixed == 0 else pv
            same = (np.abs(roots[:, fixed] - fixed_value) <= tol) & (roots[:, along] >= lo) & (roots[:, along] <= hi)
            if same.any():
                c = np.flatnonzero(same)
                out[k, along] = roots[c[np.argmin(np.abs(roots[c, along] - p_along))], along]
                break
    return out


def _split_at_cell_edges(pts: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Insert a vertex wherever the polyline ``pts`` crosses a cell edge (half-way between grid values)."""
    eu, ev = 0.5 * (u[1:] + u[:-1]), 0.5 * (v[1:] + v[:-1])
    out = [pts[:1]]
    for p, q in itertools.pairwise(pts):
        t = []
        for k, edges in ((0, eu), (1, ev)):
            if q[k] != p[k]:
                tk = (edges - p[k]) / (q[k] - p[k])
                t.extend(tk[(tk > 1e-12) & (tk < 1 - 1e-12)])
        t = np.sort(np.asarray(t, float))
        out.append(p + t[:, None] * (q - p))
        out.append(q[None, :])
    return np.concatenate(out)


def _joined(pieces: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """One polyline of several, NaN between them (one artist per line style)."""
    pts = np.concatenate([np.vstack([p, [np.nan, np.nan]]) for p in pieces])[:-1]
    return pts[:, 0], pts[:, 1]


def _pad_for_marker(lo: float, hi: float, at: float, fraction: float) -> tuple[float, float]:
    """Widen ``[lo, hi]`` so that ``at`` lies at least ``fraction`` of the new span inside it."""
    if at - lo < fraction * (hi - lo):
        lo = (at - fraction * hi) / (1.0 - fraction)
    if hi - at < fraction * (hi - lo):
        hi = (at - fraction * lo) / (1.0 - fraction)
    return lo, hi


def _cell_rectangles(cells: np.ndarray) -> list[tuple[int, int, int, int]]:
    """Rectangles ``(i0, i1, j0, j1)`` (inclusive index ranges) that together cover exactly the True cells of ``cells``.

    Runs of True along the second index in each row, a run continued over the following rows
    that have the same run: a region of a dense map is a few rectangles, not one per cell.

    >>> _cell_rectangles(np.array([[1, 1, 0], [1, 1, 0], [0, 1, 1]], bool))
    [(0, 1, 0, 1), (2, 2, 1, 2)]
    """
    done: list[tuple[int, int, int, int]] = []
    open_: dict[tuple[int, int], int] = {}  # run -> first row of the rectangle it continues
    for i, row in enumerate(np.asarray(cells, bool)):
        runs = set(_runs(row))
        for run in [r for r in open_ if r not in runs]:
            done.append((open_.pop(run), i - 1, *run))
        for run in runs:
            open_.setdefault(run, i)
    done += [(i0, len(cells) - 1, *run) for run, i0 in open_.items()]
    return sorted(done)


def stability_map_panel(ax: Any, ds: xr.Dataset, *, colorbar: bool = True) -> None:
    """Largest growth rate over the first two sweep axes, with the stability boundary, the valid domain and a colour bar.

    Diverging colours (:data:`~calstudy.presentation.style.STABILITY_CMAP`) centred at
    σ = 0 (red: unstable) on a symmetric-log norm since σ spans orders of magnitude
    (colour-bar ticks :func:`colorbar_ticks`, never overprinting); log axes where the
    axis is log-spaced. The stability boundary max σ = 0 interpolated between grid
    points (:func:`boundary_segments`) is a black line, solid where every premise holds
    (``"boundary_line"``), dashed where one fails (``"boundary_line:invalid"``); black
    dots: the boundary points located by root-finding (``boundary_<axis>``, ``"boundary"``);
    hatched cells (``"invalid"``): a premise fails there (stored ``valid`` = 0). The
    (white-filled) ring is the reference point, kept inside the axes. Without a
    boundary, a note says where the map is stable. The legend says what each mark means.
    The hatching is a few rectangles that cover exactly the cells where a premise fails
    (:func:`_cell_rectangles`); the legend is below the axes (:data:`MAP_LEGEND`). A dense
    map (more than :data:`DENSE_MAP_CELLS` cells) rasterises its colour mesh and hatching
    in vector output.
    """
    a0, a1 = sweep_axes(ds)[:2]
    smax = np.asarray(ds["max_growth_rate"].transpose(a0, a1).values, float)
    x, y = np.asarray(ds[a0].values, float), np.asarray(ds[a1].values, float)
    logx, logy = axis_spacing(ds, a0) == "log", axis_spacing(ds, a1) == "log"
    if "growth_rate_tolerance" in ds:
        tol_max = np.asarray(ds["growth_rate_tolerance"].transpose(a0, a1, "mode").values, float).max(axis=-1)
    else:
        tol_max = np.zeros_like(smax)
    mag = np.abs(smax)[np.abs(smax) > tol_max]  # |σ_max| not zero within round-off
    vmax = float(np.nanmax(np.abs(smax))) if np.isfinite(smax).any() else 1.0
    vmax = vmax if vmax > 0 else 1.0
    linthresh = float(mag.min()) if mag.size else vmax * 1e-3
    linthresh = min(max(linthresh, vmax * 1e-12), vmax)
    norm = mcolors.SymLogNorm(linthresh=linthresh, vmin=-vmax, vmax=vmax, base=10)
    ex, ey = _edges(x, logx), _edges(y, logy)
    dense = smax.size > DENSE_MAP_CELLS
    mesh = ax.pcolormesh(ex, ey, smax.T, cmap=style.STABILITY_CMAP, norm=norm, shading="flat", gid="map", rasterized=dense)
    handles: list[Any] = []
    mask = valid_mask(ds, [a0, a1])
    if mask is not None and not mask.all():
        # a few rectangles that cover the cells, not one polygon per cell (thousands on a fine map, slow to draw)
        blocks = _cell_rectangles(~mask)
        cells = [[(ex[a], ey[c]), (ex[b + 1], ey[c]), (ex[b + 1], ey[d + 1]), (ex[a], ey[d + 1])] for a, b, c, d in blocks]
        ax.add_collection(PolyCollection(cells, gid="invalid", rasterized=dense, **style.INVALID_HATCH), autolim=False)
        names = failing_premises(ds)
        h = style.INVALID_HATCH
        label = "a premise fails" + (f": {', '.join(names)}" if names else "")
        handles.append(Patch(facecolor="white", edgecolor=h["edgecolors"], hatch=h["hatch"], lw=0.0, label=label))
    if colorbar:
        cb = ax.figure.colorbar(mesh, ax=ax, pad=0.01)
        cb.set_label(axis_label(ds, "max_growth_rate") + " (symlog; red: unstable)")
        fig_h = float(ax.figure.get_size_inches()[1]) * 72.0
        label_pt = 1.7 * float(cb.ax.yaxis.get_ticklabels()[0].get_fontsize()) if cb.ax.yaxis.get_ticklabels() else 17.0
        cb.set_ticks(colorbar_ticks(norm, label_pt / (0.85 * ax.get_position().height * fig_h)))
    pieces = boundary_segments(ds)
    kinds = ((True, "boundary_line", style.BOUNDARY_LINE), (False, "boundary_line:invalid", style.BOUNDARY_LINE_INVALID))
    for ok, gid, line_style in kinds:
        chosen = [p for p, v in pieces if v is ok]
        if chosen:
            what = "" if mask is None else (", every premise holds" if ok else ", a premise fails")
            (line,) = ax.plot(*_joined(chosen), gid=gid, label=f"stability boundary max σ = 0{what}", **line_style)
            handles.append(line)
    b0, b1 = f"boundary_{a0}", f"boundary_{a1}"
    found = ds.calstudy.boundary_found and b0 in ds and b1 in ds
    if found:
        label = "boundary points (root-finding on grid lines)"
        step = max(1, math.ceil(ds.sizes["boundary_point"] / MAX_BOUNDARY_DOTS))  # a dense map's dots would hide the line
        if step > 1:
            label = f"boundary points (root-finding on grid lines; 1 in {step} of {ds.sizes['boundary_point']} shown)"
        (dots,) = ax.plot(ds[b0].values[::step], ds[b1].values[::step], label=label, gid="boundary", **style.BOUNDARY_MARKER)
        handles.append(dots)
    else:
        where = "stable (max σ < 0)" if np.nanmax(smax) < 0 else "unstable (max σ > 0)" if np.nanmin(smax) > 0 else "mixed"
        ax.text(
            0.02,
            0.02,
            f"no stability boundary in the map: {where} everywhere\n"
            f"max σ from {np.nanmin(smax):.3g} to {np.nanmax(smax):.3g} 1/s",
            transform=ax.transAxes,
            fontsize=style.SMALL_TITLE_SIZE,
            bbox=dict(style.TEXT_BOX),
        )
    ref = reference_index(ds)
    handles.append(
        style.reference_marker(
            ax, x[ref[0]], y[ref[1]], label="reference point", gid="reference_point", **style.REFERENCE_MARKER_ON_MAP
        )
    )
    if mask is not None and mask.all():
        handles.append(Patch(facecolor="none", edgecolor="none", label="every premise holds in the map"))
    # below the axes, never over the map: loc="best" tests every vertex of every hatched cell at every draw
    # (thousands of cells on a fine map, at each of the draws a PNG and an SVG make)
    ax.legend(handles=handles, fontsize=style.LEGEND_SIZE, framealpha=style.LEGEND_FRAME_ALPHA, **MAP_LEGEND)
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    # keep the reference ring inside the axes: its radius (points) over the axes size, with room for the layout
    ring = style.REFERENCE_MARKER
    radius = 0.5 * math.sqrt(float(ring["s"])) + float(ring["linewidths"])
    w_in, h_in = ax.figure.get_size_inches()
    pos = ax.get_position()
    for log, edges, at, size, setter in (
        (logx, ex, x[ref[0]], pos.width * w_in * 72.0, ax.set_xlim),
        (logy, ey, y[ref[1]], pos.height * h_in * 72.0, ax.set_ylim),
    ):
        lo, hi = _transform(np.array([edges[0], edges[-1]]), log)
        lo, hi = _pad_for_marker(float(lo), float(hi), float(_transform(np.array([at]), log)[0]), 1.6 * radius / max(size, 1.0))
        setter(*_untransform(np.array([lo, hi]), log))
    ax.set_xlabel(axis_label(ds, a0))
    ax.set_ylabel(axis_label(ds, a1))
