"""The figure of the damping-paradox study (:mod:`calstudy.studies.damping_paradox`).

Four panels from the per-case datasets (kind ``damping``):

* (a) Ziegler's pendulum: the flutter load against the joint damping, with the undamped load and
  the Routh–Hurwitz limit as horizontal lines (``gid`` ``"ziegler:critical_load"``);
* (b) the first single-roller case: max σ over the detuning and the inclined dashpot d_c
  (d_x = d_y = d0), with the root-found boundary (``"inclined:<case>"``, ``"boundary:<case>"``);
* (c) every single-roller case: the half-width of the unstable detuning interval against d_c
  (log-log, ``"width:<case>"``);
* (d) the two-roller models: max σ with one bearing damped at a time (``"single:<model>:<bearing>"``).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr
from matplotlib.colors import TwoSlopeNorm
from matplotlib.figure import Figure

from calstudy.presentation import style

__all__ = ["damping_figure"]


def _ziegler(ax, ds: xr.Dataset) -> None:
    c = ds["joint_damping"].values
    pos = c > 0
    ax.semilogx(c[pos], ds["critical_load"].values[pos], "o-", gid="ziegler:critical_load", color=style.mode_color(0))
    ax.axhline(float(ds["undamped_critical_load"].values), ls="--", color="k", lw=0.8, gid="ziegler:undamped")
    ax.axhline(float(ds["damped_limit_critical_load"].values), ls=":", color="k", lw=0.8, gid="ziegler:limit")
    ax.set_xlabel("joint damping c [l √(k m)]")
    ax.set_ylabel("flutter load P_cr l/k [1]")
    ax.set_title("(a) Ziegler's pendulum", loc="left")


def _inclined(ax, ds: xr.Dataset) -> None:
    case = str(ds.attrs.get("case", "?"))
    dc = ds["inclined_damping"].values
    det = ds["detuning"].values
    sigma = ds["growth_rate_inclined"].values
    pos = dc > 0
    lim = max(float(np.nanmax(np.abs(sigma))), 1e-12)
    mesh = ax.pcolormesh(det, dc[pos], sigma[:, pos].T, cmap="RdBu_r", norm=TwoSlopeNorm(0.0, -lim, lim), shading="nearest")
    mesh.set_gid(f"inclined:{case}")
    ax.set_yscale("log")
    ax.plot(ds["boundary_detuning_low"].values[pos], dc[pos], "k-", gid=f"boundary:{case}")
    ax.plot(ds["boundary_detuning_high"].values[pos], dc[pos], "k-")
    ax.figure.colorbar(mesh, ax=ax, label="max σ [1/s]")
    ax.set_xlabel("detuning δ = k_x/k_x,c − 1 [1]")
    ax.set_ylabel("inclined dashpot d_c [N s/m]")
    ax.set_title(f"(b) {case}: d_x = d_y = d0", loc="left")


def _widths(ax, single: Sequence[xr.Dataset]) -> None:
    for k, ds in enumerate(single):
        case = str(ds.attrs.get("case", "?"))
        dc = ds["inclined_damping"].values
        w = 0.5 * (ds["boundary_detuning_high"].values - ds["boundary_detuning_low"].values)
        ok = np.isfinite(w) & (dc > 0)
        if ok.any():
            ax.loglog(dc[ok], w[ok], "o-", color=style.mode_color(k), label=case, gid=f"width:{case}")
    ax.set_xlabel("inclined dashpot d_c [N s/m]")
    ax.set_ylabel("half-width of the unstable δ interval [1]")
    ax.set_title("(c) unstable interval around δ = 0", loc="left")
    if ax.lines:
        ax.legend(fontsize="small")


def _two(ax, two: Sequence[xr.Dataset]) -> None:
    styles = ("-", "--", ":", "-.")
    for ds in two:
        model = str(ds.attrs.get("model", "?"))
        d = ds["damping"].values
        for b, ls in zip(range(ds.sizes["bearing"]), styles, strict=False):
            name = str(ds["bearing"].values[b])
            ax.plot(
                d[1:], ds["growth_rate_single"].values[b, 1:], ls, color=style.model_color(model), gid=f"single:{model}:{name}"
            )
            ax.plot([], [], ls, color="0.4", label=f"{model}: d_{name} only")
    ax.set_xscale("log")
    ax.set_yscale("symlog", linthresh=1e-10)
    style.zero_line(ax)
    ax.set_xlabel("the one bearing damping [N s/m]")
    ax.set_ylabel("max σ [1/s]")
    ax.set_title("(d) two rollers: one bearing damped", loc="left")
    if ax.lines:
        ax.legend(fontsize="x-small")


def damping_figure(datasets: Sequence[xr.Dataset]) -> Figure:
    """The four panels (module docstring)."""
    fig = style.new_figure((11.0, 8.0))
    axes = fig.subplots(2, 2)
    ziegler = [ds for ds in datasets if "critical_load" in ds]
    single = [ds for ds in datasets if "coincidence_kx" in ds]
    two = [ds for ds in datasets if "growth_rate_sample" in ds]
    if ziegler:
        _ziegler(axes[0, 0], ziegler[0])
    if single:
        _inclined(axes[0, 1], single[0])
        _widths(axes[1, 0], single)
    if two:
        _two(axes[1, 1], two)
    return fig
