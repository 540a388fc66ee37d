"""Panels of the random stability scans: the samples by class over the parameters and over the slips.

Each panel draws the samples of a scan (:func:`calstudy.studies.scan.random_stability_scan`) on one
axes, coloured by class (:data:`calstudy.studies.scan.SCAN_CLASSES`; the growing classes filled
where every premise holds and hollow where one fails): :func:`scan_parameter_panel` over
``ω1/ω2`` and ``k_by``, :func:`scan_slip_panel` over the two rollers' slips.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

import calstudy.data  # noqa: F401  (registers ds.calstudy)
from calstudy.presentation import style

__all__ = ["scan_parameter_panel", "scan_slip_panel"]


def _label(ds: xr.Dataset, key: str, fallback: str) -> str:
    """Axis label of ``key``: its stored symbol (else ``fallback``, its long_name being a sentence) and its units."""
    units = ds.calstudy.units(key)
    text = ds.calstudy.symbol(key) if ds[key].attrs.get("symbol") else fallback
    return f"{text} [{units}]" if units else text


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
