"""calstudy.presentation.figures: the figures show the stored numbers (read back from the matplotlib artists)."""

from __future__ import annotations

import io
import itertools
import json

import numpy as np
import pytest
import xarray as xr
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import QuadMesh
from matplotlib.colors import SymLogNorm, to_hex
from matplotlib.figure import Figure

from calstudy.data.schema import Axis, SweepSpec, encode_attribute
from calstudy.presentation import figures, panels, panels_map, style

FREQS = np.array([17.2, 27.4, 30.6, 185.2])


def spec(*axes: tuple[str, np.ndarray, str]) -> str:
    """A stored ``sweep_spec`` with ``axes`` (name, values, spacing)."""
    return encode_attribute(
        "sweep_spec",
        SweepSpec(
            name="s",
            model="two-roller",
            base={},
            axes=tuple(Axis(n, ("d1x",), np.asarray(v, float), True, "axis " + n, "1", sp) for n, v, sp in axes),
        ),
    )


def linear(axis="d_scale", x=None, sigma=None, freq=None, *, spacing="linear", critical=None, ref=1.0, symbols=True):
    """A linear dataset; ``symbols=False``: variables without a stored ``symbol`` (files written before it)."""
    x = np.linspace(0.0, 4.0, 9) if x is None else np.asarray(x, float)
    sigma = -np.outer(x, [0.031, 0.018, 0.0124, 0.0256]) if sigma is None else sigma
    freq = np.tile(FREQS, (len(x), 1)) if freq is None else freq
    sym = (lambda s: {"symbol": s}) if symbols else (lambda s: {})
    data = {
        "growth_rate": ((axis, "mode"), sigma, {"units": "1/s", "long_name": "growth rate σ = Re λ", **sym("Re λ")}),
        "frequency": ((axis, "mode"), freq, {"units": "Hz", "long_name": "frequency Im λ / 2π", **sym("f")}),
        "max_growth_rate": ((axis,), sigma.max(axis=1), {"units": "1/s", "long_name": "max σ"}),
        "mode_label": (("mode",), np.array([f"{f:.1f} Hz" for f in FREQS], dtype=object), {"units": "1", "long_name": "label"}),
    }
    if critical is not None:
        data["critical_value"] = (("mode",), np.asarray(critical[0], float), {"units": "1", "long_name": "crit"})
        data["critical_frequency"] = (("mode",), np.asarray(critical[1], float), {"units": "Hz", "long_name": "crit f"})
    ds = xr.Dataset(data, coords={axis: (axis, x, {"units": "1", "long_name": "bearing damping d/d0"}), "mode": np.arange(4)})
    ds.attrs.update(
        model="two-roller", sweep="damping", reference_point=json.dumps({axis: ref}), sweep_spec=spec((axis, x, spacing))
    )
    return ds


def by_gid(ax, gid: str):
    found = [a for a in [*ax.collections, *ax.lines] if a.get_gid() == gid]
    assert len(found) == 1, f"{gid}: {len(found)} artists"
    return found[0]


def gids(ax, prefix: str) -> list[str]:
    return [a.get_gid() for a in [*ax.lines, *ax.collections] if str(a.get_gid()).startswith(prefix)]


def xy(line) -> tuple[np.ndarray, np.ndarray]:
    return np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)


def test_figure7_plots_every_mode_with_the_high_pair_in_a_side_panel():
    ds = linear()
    fig = figures.figure7(ds)
    main, side = fig.axes[:2]
    assert gids(main, "growth_rate:") == ["growth_rate:0", "growth_rate:1", "growth_rate:2"]
    assert gids(side, "growth_rate:") == ["growth_rate:3"]
    for m, ax in ((0, main), (1, main), (2, main), (3, side)):
        x, y = xy(by_gid(ax, f"growth_rate:{m}"))
        np.testing.assert_array_equal(x, ds["d_scale"].values)
        np.testing.assert_array_equal(y, ds["growth_rate"].sel(mode=m).values)
    assert main.get_shared_y_axes().joined(main, side)
    # labels from the stored metadata: symbol and units, the sweep axis by its long_name
    assert main.get_ylabel() == "Re λ [1/s]" and side.get_ylabel() == ""
    assert main.get_xlabel() == "bearing damping d/d0 [1]"
    x_ref, _ = xy(by_gid(main, "reference"))
    assert x_ref[0] == 1.0


def test_labels_of_files_without_stored_symbols_come_from_the_schema():
    ds = linear(symbols=False)
    ax6 = figures.figure6(ds).axes[0]
    assert ax6.get_xlabel() == "Re λ [1/s]" and ax6.get_ylabel() == "f [Hz]"
    fig8 = figures.figure8(linear(axis="kby_scale", symbols=False))
    assert fig8.axes[0].get_ylabel() == "Re λ [1/s]"
    assert fig8.axes[1].get_ylabel() == "Re λ − Re λ(reference) [1/s]"


def test_figure8_deviation_row_is_the_change_from_the_reference_point():
    ds = linear(axis="kby_scale", ref=2.0)
    fig = figures.figure8(ds)
    deviation = fig.axes[1]
    ref = int(np.argmin(np.abs(ds["kby_scale"].values - 2.0)))
    for m in range(3):
        x, y = xy(by_gid(deviation, f"deviation:{m}"))
        sigma = ds["growth_rate"].sel(mode=m).values
        np.testing.assert_array_equal(x, ds["kby_scale"].values)
        np.testing.assert_array_equal(y, sigma - sigma[ref])
    assert fig.axes[0].get_xlabel() == "" and deviation.get_xlabel() == "bearing damping d/d0 [1]"


def test_sweep_figure_frequency_row_shows_the_stored_frequencies():
    freq = np.tile(FREQS, (9, 1)) + np.linspace(0.0, 1.0, 9)[:, None]
    ds = linear(freq=freq)
    fig = figures.sweep_figure(ds)
    freq_main = fig.axes[1]
    for m in range(3):
        x, y = xy(by_gid(freq_main, f"frequency:{m}"))
        np.testing.assert_array_equal(x, ds["d_scale"].values)
        np.testing.assert_array_equal(y, freq[:, m])
    assert freq_main.get_ylabel() == "f [Hz]"
    np.testing.assert_array_equal(xy(by_gid(fig.axes[3], "frequency:3"))[1], freq[:, 3])


def test_sigma_zero_line_and_critical_values_are_drawn():
    x = np.linspace(0.0, 2.0, 11)
    sigma = np.column_stack([0.01 - 0.02 * x, -0.01 - x * 0.01, -0.02 - 0 * x, -0.03 - 0 * x])
    ds = linear(x=x, sigma=sigma, critical=([0.5, np.nan, np.nan, np.nan], [17.2, np.nan, np.nan, np.nan]))
    ax = figures.figure7(ds).axes[0]
    zero = by_gid(ax, "zero")
    assert np.allclose(zero.get_ydata(), 0.0) and zero.get_linestyle() == "--"
    assert gids(ax, "critical:") == ["critical:0"]
    star = by_gid(ax, "critical:0")
    assert star.get_marker() == "*" and xy(star) == ([0.5], [0.0])
    assert to_hex(star.get_color()) == style.mode_color(0)
    # Figure 6: the critical point on Re λ = 0 at the critical frequency
    star6 = by_gid(figures.figure6(ds).axes[0], "critical:0")
    assert xy(star6) == ([0.0], [17.2])


def test_modes_keep_their_colour_across_figures():
    ds = linear()
    f6, f7, f8 = figures.figure6(ds), figures.figure7(ds), figures.figure8(linear(axis="kby_scale"))
    for fig, kind in ((f6, "locus"), (f7, "growth_rate"), (f8, "growth_rate"), (f8, "deviation")):
        seen = set()
        for ax in fig.axes:
            for gid in gids(ax, kind + ":"):
                mode = int(gid.split(":")[1])
                assert to_hex(by_gid(ax, gid).get_color()) == to_hex(figures.mode_color(mode))
                seen.add(mode)
        assert seen == {0, 1, 2, 3}


def test_figure6_is_the_complex_plane_and_marks_the_reference_point():
    ds = linear()
    fig = figures.figure6(ds)
    ax, side = fig.axes[:2]
    ref = int(np.argmin(np.abs(ds["d_scale"].values - 1.0)))
    for m, panel in ((0, ax), (1, ax), (2, ax), (3, side)):
        s, f = ds["growth_rate"].sel(mode=m).values, ds["frequency"].sel(mode=m).values
        np.testing.assert_array_equal(xy(by_gid(panel, f"locus:{m}")), [s, f])
        shades = by_gid(panel, f"shades:{m}")
        np.testing.assert_array_equal(shades.get_offsets(), np.c_[s, f])
        np.testing.assert_array_equal(shades.get_array(), ds["d_scale"].values)  # shade = sweep value
        np.testing.assert_array_equal(by_gid(panel, f"reference:{m}").get_offsets(), [[s[ref], f[ref]]])
    assert ax.get_xlabel() == "Re λ [1/s]" and ax.get_ylabel() == "f [Hz]"
    assert np.allclose(by_gid(ax, "zero").get_xdata(), 0.0)


def test_frequencies_that_barely_change_are_not_magnified():
    freq = np.tile(FREQS, (9, 1)) + 1e-6 * np.arange(9)[:, None]
    ax_side = figures.figure6(linear(freq=freq)).axes[1]
    lo, hi = ax_side.get_ylim()
    assert hi - lo >= 0.1 * 185.2 * 0.99  # at least 10 % of the frequency, not the 1e-6 Hz spread


def test_log_axis_and_symlog_growth_rates_for_wide_ranges():
    x = np.geomspace(1e-8, 10.0, 10)
    ds = linear(x=x, sigma=-np.outer(x, [0.031, 0.018, 0.0124, 0.0256]), spacing="log")
    ax = figures.sweep_figure(ds).axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "symlog"
    assert ax.get_ylabel() == "Re λ [1/s] (symlog)"
    narrow = figures.figure7(linear()).axes[0]
    assert narrow.get_xscale() == "linear" and narrow.get_yscale() == "linear"


def test_panels_compose_into_a_users_figure():
    ds = linear()
    fig = Figure()
    left, right = fig.subplots(1, 2)
    panels.growth_rate_panel(left, ds, modes=[3])
    panels.frequency_panel(right, ds, modes=[0, 2])
    assert gids(left, "growth_rate:") == ["growth_rate:3"] and gids(right, "frequency:") == ["frequency:0", "frequency:2"]
    assert left.get_ylabel() == "Re λ [1/s]" and right.get_xlabel() == "bearing damping d/d0 [1]"


def test_split_modes_by_frequency_at_the_reference_point():
    assert figures.split_modes(linear(), 100.0) == ([0, 1, 2], [3])
    assert figures.split_modes(linear(), 500.0) == ([0, 1, 2, 3], [])
    assert figures.split_modes(linear(), 20.0) == ([0], [1, 2, 3])


def map_dataset(smax, *, found=True):
    d = np.geomspace(1e-6, 1.0, 5)
    k = np.geomspace(0.1, 10.0, 4)
    sig = np.repeat(smax[..., None], 2, axis=-1) - np.array([0.0, 0.01])
    ds = xr.Dataset(
        {
            "growth_rate": (("d_scale", "kby_scale", "mode"), sig, {"units": "1/s", "long_name": "σ"}),
            "max_growth_rate": (("d_scale", "kby_scale"), smax, {"units": "1/s", "long_name": "largest σ", "symbol": "max σ"}),
            "boundary_d_scale": (("boundary_point",), [1e-4, 2e-4], {"units": "1", "long_name": "b d"}),
            "boundary_kby_scale": (("boundary_point",), [1.0, 3.0], {"units": "1", "long_name": "b k"}),
        },
        coords={
            "d_scale": ("d_scale", d, {"units": "1", "long_name": "d/d0"}),
            "kby_scale": ("kby_scale", k, {"units": "1", "long_name": "k_by/k_by0"}),
            "mode": [0, 1],
        },
    )
    ds.attrs.update(
        boundary_found=int(found),
        sweep="map",
        model="two-roller",
        reference_point=json.dumps({"d_scale": 1.0, "kby_scale": 1.0}),
        sweep_spec=spec(("d_scale", d, "log"), ("kby_scale", k, "log")),
    )
    return ds


def test_stability_map_shows_max_growth_rate_on_a_centred_diverging_scale():
    rng = np.random.default_rng(1)
    smax = rng.normal(size=(5, 4)) * np.logspace(-6, -1, 5)[:, None]
    fig = figures.stability_map(map_dataset(smax))
    ax = fig.axes[0]
    d, k = map_dataset(smax)["d_scale"].values, map_dataset(smax)["kby_scale"].values
    mesh = by_gid(ax, "map")
    assert isinstance(mesh, QuadMesh)
    np.testing.assert_array_equal(np.asarray(mesh.get_array()).reshape(4, 5), smax.T)
    norm = mesh.norm
    assert isinstance(norm, SymLogNorm) and norm.vmin == -norm.vmax == -np.abs(smax).max()
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    np.testing.assert_array_equal(xy(by_gid(ax, "boundary")), [[1e-4, 2e-4], [1.0, 3.0]])
    np.testing.assert_allclose(by_gid(ax, "reference_point").get_offsets(), [[d[4], k[1]]])
    assert ax.get_xlabel() == "d/d0 [1]" and ax.get_ylabel() == "k_by/k_by0 [1]"
    assert fig.axes[1].get_ylabel().startswith("max σ [1/s]")  # the colour bar


def test_stability_map_without_boundary_says_so():
    fig = figures.stability_map(map_dataset(-np.full((5, 4), 0.01), found=False))
    texts = " ".join(t.get_text() for t in fig.axes[0].texts)
    assert "no stability boundary" in texts and "stable" in texts
    assert gids(fig.axes[0], "boundary") == []


@pytest.mark.parametrize("fmt, magic", [("png", b"\x89PNG"), ("svg", b"<?xml")])
def test_figures_render(fmt, magic):
    buf = io.BytesIO()
    figures.figure8(linear()).savefig(buf, format=fmt)
    assert buf.getvalue().startswith(magic)


# -- the valid domain (issue 8) and issue 11's figure items ---------------------------------------


def with_validity(ds: xr.Dataset, valid: np.ndarray, names=("stick_zone_friction", "contact")) -> xr.Dataset:
    """``ds`` with a stored validity: ``valid`` over the sweep axes; the first premise's margin ±1 accordingly."""
    axes = panels.sweep_axes(ds)
    valid = np.asarray(valid, bool)
    margin = np.stack([np.where(valid, 1.0, -1.0), np.full(valid.shape, 0.5)], axis=-1)
    ds = ds.assign_coords(premise=("premise", list(names)))
    ds["premise_margin"] = ((*axes, "premise"), margin, {"units": "1"})
    ds["valid"] = (tuple(axes), valid.astype(np.int8), {"units": "1"})
    return ds


def crossing_map(valid_from: float = 0.5) -> xr.Dataset:
    """A map whose max σ changes sign on the line log10 k = log10 d + 0.1; premises fail for log10 d > ``valid_from``.

    σ = sinh(3 (log10 d − log10 k + 0.1)) is not linear between grid points, so linear
    interpolation alone would miss the line: the boundary must go through the root-found points.
    """
    d = np.geomspace(1e-2, 1e2, 9)
    k = np.geomspace(1e-2, 1e2, 7)
    smax = np.sinh(3.0 * (np.log10(d)[:, None] - np.log10(k)[None, :] + 0.1))
    ds = map_dataset_on(d, k, smax)
    return with_validity(ds, np.broadcast_to((np.log10(d) <= valid_from)[:, None], smax.shape))


def map_dataset_on(d, k, smax, *, ref=(1.0, 1.0)):
    sig = np.repeat(smax[..., None], 2, axis=-1) - np.array([0.0, 0.01])
    # roots of σ on the grid lines (closed form k = d·10^0.1), inside the map
    b0 = np.r_[d, k / 10.0**0.1]
    b1 = np.r_[d * 10.0**0.1, k]
    keep = (b0 >= d[0]) & (b0 <= d[-1]) & (b1 >= k[0]) & (b1 <= k[-1])
    b0, b1 = b0[keep], b1[keep]
    ds = xr.Dataset(
        {
            "growth_rate": (("d_scale", "kby_scale", "mode"), sig, {"units": "1/s", "long_name": "σ"}),
            "max_growth_rate": (("d_scale", "kby_scale"), smax, {"units": "1/s", "long_name": "largest σ", "symbol": "max σ"}),
            "boundary_d_scale": (("boundary_point",), np.asarray(b0), {"units": "1", "long_name": "b d"}),
            "boundary_kby_scale": (("boundary_point",), np.asarray(b1), {"units": "1", "long_name": "b k"}),
        },
        coords={
            "d_scale": ("d_scale", d, {"units": "1", "long_name": "d/d0"}),
            "kby_scale": ("kby_scale", k, {"units": "1", "long_name": "k_by/k_by0"}),
            "mode": [0, 1],
        },
    )
    ds.attrs.update(
        boundary_found=1,
        sweep="map",
        model="two-roller",
        reference_point=json.dumps({"d_scale": ref[0], "kby_scale": ref[1]}),
        sweep_spec=spec(("d_scale", d, "log"), ("kby_scale", k, "log")),
    )
    return ds


def rendered(fig):
    """Draw ``fig`` on an Agg canvas (the final constrained layout) and return its renderer."""
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return canvas.get_renderer()


def hatched_cells(collection, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """How many hatched rectangles of a PolyCollection hold each grid point ``(x[i], y[j])``; shape ``(len(x), len(y))``."""
    from matplotlib.path import Path

    rects = [Path(p.vertices[:4]) for p in collection.get_paths()]
    return np.array([[sum(r.contains_point((xi, yj)) for r in rects) for yj in y] for xi in x])


def test_stability_map_hatches_exactly_the_cells_where_a_premise_fails():
    rng = np.random.default_rng(3)
    smax = rng.normal(size=(5, 4)) * 0.01
    valid = rng.random((5, 4)) > 0.4
    valid[1:4, 1:3] = False  # a block of six cells: fewer rectangles than cells
    ds = with_validity(map_dataset(smax), valid)
    ax = figures.stability_map(ds).axes[0]
    hatch = by_gid(ax, "invalid")
    assert hatch.get_hatch() == style.INVALID_HATCH["hatch"]
    # every grid point (a cell's centre) lies in one hatched rectangle where a premise fails, in none where all hold
    np.testing.assert_array_equal(hatched_cells(hatch, ds["d_scale"].values, ds["kby_scale"].values), (~valid).astype(int))
    assert len(hatch.get_paths()) < np.count_nonzero(~valid)
    # the rectangles' edges are the cell edges (geometric midpoints of the log grid), within the map
    d, k = ds["d_scale"].values, ds["kby_scale"].values
    ed, ek = np.sqrt(d[1:] * d[:-1]), np.sqrt(k[1:] * k[:-1])
    for path in hatch.get_paths():
        v = np.asarray(path.vertices[:4], float)
        for value, edges, grid in ((v[:, 0], ed, d), (v[:, 1], ek, k)):
            inner = value[(value > grid[0]) & (value < grid[-1])]
            assert all(np.isclose(edges, e, rtol=1e-12).any() for e in inner)
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("stick_zone_friction" in t and "contact" not in t for t in legend)  # only the failing premise is named


def test_stability_map_legend_is_below_the_axes_and_hides_no_mark():
    ds = crossing_map(valid_from=0.5)
    fig = figures.stability_map(ds)
    renderer = rendered(fig)
    ax = fig.axes[0]
    legend = ax.get_legend().get_window_extent(renderer)
    assert legend.y1 < ax.get_window_extent(renderer).y0  # wholly below the axes: over no cell, line or point
    assert legend.y1 < ax.xaxis.label.get_window_extent(renderer).y0  # and below the axis label


def test_stability_map_without_validity_draws_no_hatching_and_a_solid_boundary():
    ax = figures.stability_map(crossing_map().drop_vars(["valid", "premise_margin", "premise"])).axes[0]
    assert gids(ax, "invalid") == [] and gids(ax, "boundary_line:invalid") == []
    assert by_gid(ax, "boundary_line").get_linestyle() == "-"


def test_boundary_is_solid_inside_the_valid_domain_and_dashed_outside():
    ds = crossing_map(valid_from=0.5)
    ax = figures.stability_map(ds).axes[0]
    solid, dashed = by_gid(ax, "boundary_line"), by_gid(ax, "boundary_line:invalid")
    assert solid.get_linestyle() == "-" and dashed.get_linestyle() == "--"
    d = ds["d_scale"].values
    edge = np.sqrt(d[5] * d[6])  # the cell edge between the last valid grid value (log10 d = 0.5) and the next
    xs, _ = xy(solid)
    xd, _ = xy(dashed)
    xs, xd = xs[np.isfinite(xs)], xd[np.isfinite(xd)]
    assert xs.size and xd.size
    assert xs.max() == pytest.approx(edge, rel=1e-12) and xd.min() == pytest.approx(edge, rel=1e-12)  # split on the edge
    # the boundary runs through the root-found points: every vertex on σ = 0, i.e. log10 k = log10 d + 0.1
    for line in (solid, dashed):
        x, y = xy(line)
        ok = np.isfinite(x)
        np.testing.assert_allclose(np.log10(y[ok]), np.log10(x[ok]) + 0.1, atol=1e-12)
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("every premise holds" in t for t in legend) and any(t.endswith("a premise fails") for t in legend)


def test_map_colour_bar_tick_labels_do_not_overlap():
    # |σ| from 6.6e-3 to 18 on both sides (as on the stick_soft_paper map of the ci study: the symlog norm's linear
    # range reaches past 10^-3, and matplotlib's own ticks ±10^-3 overprinted 0)
    d = np.geomspace(1e-2, 1e2, 9)
    k = np.geomspace(1e-2, 1e2, 7)
    smax = np.sign(np.log10(d)[:, None] - np.log10(k)[None, :] + 0.1) * np.geomspace(6.6e-3, 18.0, 63).reshape(9, 7)
    fig = figures.stability_map(map_dataset_on(d, k, smax))
    renderer = rendered(fig)
    bar = fig.axes[1]
    labels = [t for t in bar.yaxis.get_ticklabels() if t.get_visible() and t.get_text()]
    assert len(labels) >= 3 and 0.0 in bar.get_yticks()
    boxes = sorted((t.get_window_extent(renderer) for t in labels), key=lambda b: b.y0)
    for lower, upper in itertools.pairwise(boxes):
        assert lower.y1 <= upper.y0, f"overlap: {lower} {upper}"


@pytest.mark.parametrize("ref", [(1e2, 1e2), (1e-2, 1e-2), (1e2, 1e-2)])
def test_reference_marker_lies_inside_the_axes(ref):
    d = np.geomspace(1e-2, 1e2, 49)
    k = np.geomspace(1e-2, 1e2, 37)
    smax = np.log10(d)[:, None] - np.log10(k)[None, :] + 0.1
    fig = figures.stability_map(map_dataset_on(d, k, smax, ref=ref))
    renderer = rendered(fig)
    ax = fig.axes[0]
    ring = by_gid(ax, "reference_point")
    np.testing.assert_allclose(ring.get_offsets(), [ref])
    inside = ax.get_window_extent(renderer)
    # the ring's extent in pixels: its centre, its radius sqrt(s)/2 points and half its line width
    cx, cy = ax.transData.transform(ring.get_offsets()[0])
    points = np.sqrt(ring.get_sizes()[0]) / 2 + ring.get_linewidths()[0] / 2
    r = points * fig.dpi / 72.0
    assert inside.x0 <= cx - r and cx + r <= inside.x1 and inside.y0 <= cy - r and cy + r <= inside.y1


def test_side_panel_ticks_include_the_reference_value():
    for ref in (1.25, 0.75, 2.75):  # grid 0.25, 0.75, ..., 4.25: the reference off the default ticks
        fig = figures.figure7(linear(x=np.linspace(0.25, 4.25, 9), ref=ref))
        side = fig.axes[1]
        lo, hi = side.get_xlim()
        ticks = [t for t in side.get_xticks() if lo <= t <= hi]
        assert np.isclose(ticks, ref).any(), (ref, ticks)
        assert 2 <= len(ticks) <= 5
        x_ref, _ = xy(by_gid(side, "reference"))
        assert x_ref[0] == ref  # the dotted line is at a labelled tick


def test_sweep_band_covers_exactly_the_invalid_sweep_values():
    ds = linear()
    x = ds["d_scale"].values
    valid = np.ones(len(x), bool)
    valid[[2, 3, 8]] = False  # 1.0, 1.5 and the last value 4.0
    fig = figures.sweep_figure(with_validity(ds, valid))
    for ax in fig.axes:
        bands = [p for p in ax.patches if p.get_gid() == "invalid"]
        spans = sorted((float(b.get_x()), float(b.get_x() + b.get_width())) for b in bands)
        assert spans == [(0.75, 1.75), (3.75, 4.0)]  # cells half-way between grid points, within the sweep
        inside = np.zeros(len(x), bool)
        for lo, hi in spans:
            inside |= (x >= lo) & (x <= hi)
        np.testing.assert_array_equal(inside, ~valid)
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "a premise fails (stick_zone_friction)" in legend


def test_critical_value_stars_are_filled_where_premises_hold_and_hollow_where_not():
    x = np.linspace(0.0, 2.0, 11)
    sigma = np.column_stack([0.01 - 0.02 * x, 0.03 - 0.02 * x, -0.02 - 0 * x, -0.03 - 0 * x])
    ds = linear(x=x, sigma=sigma, critical=([0.5, 1.5, np.nan, np.nan], [17.2, 27.4, np.nan, np.nan]))
    ds["critical_min_margin"] = (("mode",), np.array([0.3, -0.2, np.nan, np.nan]), {"units": "1"})
    for fig, pos in ((figures.figure7(ds), lambda cv, cf: ([cv], [0.0])), (figures.figure6(ds), lambda cv, cf: ([0.0], [cf]))):
        ax = fig.axes[0]
        filled, hollow = by_gid(ax, "critical:0"), by_gid(ax, "critical:1")
        assert xy(filled) == pos(0.5, 17.2) and xy(hollow) == pos(1.5, 27.4)
        assert to_hex(filled.get_markerfacecolor()) == style.mode_color(0)
        assert hollow.get_markerfacecolor() == "none" and to_hex(hollow.get_markeredgecolor()) == style.mode_color(1)
        legend = [t.get_text() for t in ax.get_legend().get_texts()]
        assert "critical value, every premise holds" in legend and "critical value, a premise fails" in legend
    # without critical_min_margin: filled as before
    del ds["critical_min_margin"]
    star = by_gid(figures.figure7(ds).axes[0], "critical:1")
    assert to_hex(star.get_markerfacecolor()) == style.mode_color(1)


def test_root_locus_boxes_the_points_where_a_premise_fails():
    ds = linear()
    valid = ds["d_scale"].values <= 2.0
    ax = figures.figure6(with_validity(ds, valid)).axes[0]
    for m in range(3):
        s, f = ds["growth_rate"].sel(mode=m).values, ds["frequency"].sel(mode=m).values
        np.testing.assert_array_equal(by_gid(ax, f"invalid:{m}").get_offsets(), np.c_[s[~valid], f[~valid]])


def test_colorbar_ticks_keep_their_distance():
    norm = SymLogNorm(linthresh=1e-9, vmin=-10.0, vmax=10.0, base=10)
    for gap in (0.01, 0.05, 0.2):
        t = panels_map.colorbar_ticks(norm, gap)
        pos = np.sort(norm(t))
        assert 0.0 in t and np.all(np.diff(pos) >= gap - 1e-12)
        np.testing.assert_array_equal(t, -t[::-1])  # symmetric
