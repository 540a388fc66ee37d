"""Dense stability maps (issue 12): row tracking in the chunks, the streamed merge, batched boundary roots.

Each route is checked against an independent one: the row tracker against
:func:`calstudy.numerics.tracking.track_modes` row by row on a map (random spectra:
``tests/numerics/test_tracking.py``), the merged map against
:func:`calstudy.numerics.tracking.track_modes_2d` on every point's mode shapes (the route the
merge replaces); the boundary roots are roots, and SciPy's ``find_root`` would move one of them
(why the batch Brent stays, :mod:`calstudy.numerics.roots`).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from calstudy.data.netcdf import write_dataset
from calstudy.numerics.eigen import eigenanalysis, roundoff_tolerance
from calstudy.numerics.linearization import linearize
from calstudy.numerics.roots import RTOL, axis_xtol, brentq_many
from calstudy.numerics.tracking import track_modes, track_modes_2d, track_rows
from calstudy.physics.models import get_model
from calstudy.studies.sweep import assemble_linear, grid_dataset, linear_chunk, sweep_spec_from_config

#: Both rollers driving, ω1 tuned through ω2 (config.yaml's both_driving, coarse): a map with a boundary.
BOTH_DRIVING = {
    "model": "two-roller",
    "parameters": {"slip1": 0.01},
    "axes": [
        {"name": "omega1_scale", "keys": ["omega1"], "relative": True, "spacing": "linear", "start": 1.6, "stop": 1.95, "num": 9},
        {
            "name": "d_scale",
            "keys": ["d1x", "d1y", "d2x", "d2y"],
            "relative": True,
            "spacing": "log",
            "start": 1.0e-4,
            "stop": 10.0,
            "num": 8,
        },
    ],
}


@pytest.fixture(scope="module")
def both_driving():
    spec = sweep_spec_from_config("both_driving", BOTH_DRIVING)
    grid = grid_dataset(spec)
    return spec, grid, assemble_linear(grid, [linear_chunk(grid, 0, 1)])


def _point_eigen(spec, grid):
    """Every point's eigenvalues, condition numbers and mode shapes (columns), as the 1-D route stores them."""
    model = get_model(spec.model)
    eig = eigenanalysis(linearize(model, model.parameters({s.key: grid[s.key].values for s in model.specs})))
    n = len(model.dofs)
    return eig.eigenvalues[..., :n], eig.condition[..., :n], eig.mode_shapes[..., :n]


def test_row_tracking_is_track_modes_on_each_row(both_driving) -> None:
    spec, grid, _ = both_driving
    lam, _, shapes = _point_eigen(spec, grid)
    perm = track_rows(lam, shapes)
    for i in range(lam.shape[0]):
        np.testing.assert_array_equal(perm[i], track_modes(lam[i], shapes[i]))


def test_map_equals_tracking_on_every_points_mode_shapes(both_driving) -> None:
    """The merged map is what track_modes_2d gives with every point's shapes (the route it replaces)."""
    spec, grid, lin = both_driving
    lam, cond, shapes = _point_eigen(spec, grid)
    perm = track_modes_2d(lam, shapes)
    lam, cond = np.take_along_axis(lam, perm, axis=-1), np.take_along_axis(cond, perm, axis=-1)
    ref = lin.calstudy.reference_index  # modes ordered by frequency there
    order = np.argsort(lam[ref].imag, kind="stable")
    lam, cond = lam[..., order], cond[..., order]
    np.testing.assert_allclose(lin["growth_rate"].values, lam.real, rtol=1e-12, atol=0)
    np.testing.assert_allclose(lin["frequency"].values, lam.imag / (2 * math.pi), rtol=1e-12)
    np.testing.assert_allclose(lin["condition_number"].values, cond, rtol=1e-9)
    np.testing.assert_allclose(lin["growth_rate_tolerance"].values, roundoff_tolerance(lam, cond), rtol=1e-9)
    assert "mode_shape_real" not in lin and "mode_shape_imag" not in lin  # no shapes per map point


def test_chunks_and_chunk_files_give_the_one_job_map(both_driving, tmp_path) -> None:
    """Any split of the rows (more chunks than rows: empty ones), as datasets or as files read one at a time."""
    _, grid, one = both_driving
    for count in (2, 4, 11):
        paths = []
        for i in range(count):
            path = tmp_path / f"chunk_{count}_{i}.nc"
            write_dataset(linear_chunk(grid, i, count), path, config_hash="", history="")
            paths.append(path)
        merged = assemble_linear(grid, paths)
        for name in one.data_vars:
            assert merged[name].equals(one[name]), (count, name)


def test_missing_or_duplicated_rows_are_refused(both_driving) -> None:
    _, grid, _ = both_driving
    parts = [linear_chunk(grid, i, 3) for i in range(3)]
    with pytest.raises(ValueError, match=r"chunks cover .* of 72 grid points"):
        assemble_linear(grid, parts[:2])
    with pytest.raises(ValueError, match=r"chunks cover .* of 72 grid points"):
        assemble_linear(grid, [*parts, parts[1]])


def test_a_one_axis_sweep_keeps_its_mode_shapes() -> None:
    entry = {"model": "two-roller", "axes": [BOTH_DRIVING["axes"][1]]}
    grid = grid_dataset(sweep_spec_from_config("d", entry))
    lin = assemble_linear(grid, [linear_chunk(grid, 0, 2), linear_chunk(grid, 1, 2)])
    assert lin["mode_shape_real"].dims == ("d_scale", "mode", "dof")


def test_boundary_points_are_roots_of_the_largest_growth_rate(both_driving) -> None:
    spec, _, lin = both_driving
    assert lin.attrs["boundary_found"]
    model = get_model(spec.model)
    for x0, x1 in zip(lin["boundary_omega1_scale"].values, lin["boundary_d_scale"].values, strict=True):
        lam = eigenanalysis(linearize(model, spec.parameters_at([np.asarray(x0), np.asarray(x1)]))).eigenvalues
        assert abs(float(lam.real.max())) < 1e-6 * float(np.abs(lam).max())


#: The stick_soft_paper map of config.yaml: on its grid line k_by/k_by0 = 10^(-1/12) (row 35 of 37)
#: max σ crosses zero three times between ω2/ω2,0 = 0.55 and 0.575 (grid points 10 and 11 of 49).
SOFT_PAPER = {
    "model": "two-roller-stick",
    "parameters": {"slip1": 0.02, "slip2": 0.02},
    "axes": [
        {"name": "omega2_scale", "keys": ["omega2"], "relative": True, "spacing": "linear", "start": 0.3, "stop": 1.5, "num": 49},
        {"name": "kby_scale", "keys": ["kby"], "relative": True, "spacing": "log", "start": 1.0e-3, "stop": 1.0, "num": 37},
    ],
}


def test_find_root_would_move_a_boundary_point_where_a_grid_line_crosses_three_times() -> None:
    """Why the boundary keeps the batch Brent (:func:`calstudy.numerics.roots.brentq_many`) rather than
    :func:`scipy.optimize.elementwise.find_root`: on a grid line of the default study's stick_soft_paper
    map with three roots between two grid points, Chandrupatla's method (find_root) converges to the
    first, Brent's to the third; the stored boundary point would move by more than 1 % (far beyond the
    1e-10 of scripts/compare_results.py). Both are roots; the batch Brent is kept because the stored maps
    were made with it, and it is the brentq of every other root on an axis."""
    from scipy.optimize.elementwise import find_root

    spec = sweep_spec_from_config("soft", SOFT_PAPER)
    model = get_model(spec.model)
    lo, hi = (float(v) for v in spec.axes[0].values[10:12])
    fixed = spec.axes[1].values[35]
    xtol = axis_xtol(lo, hi, False)

    def smax(x: np.ndarray) -> np.ndarray:
        p = spec.parameters_at([np.asarray(x, float), np.full(np.shape(x), fixed)])
        return eigenanalysis(linearize(model, p)).eigenvalues.real.max(axis=-1)

    s = smax(np.linspace(lo, hi, 201))
    assert np.count_nonzero(np.sign(s[:-1]) != np.sign(s[1:])) == 3  # three roots in the bracket
    brent = brentq_many(lambda index, x: smax(x), [lo], [hi], [xtol], RTOL)[0]
    chandrupatla = float(find_root(smax, (lo, hi), tolerances={"xatol": xtol, "xrtol": RTOL}).x)
    for root in (brent, chandrupatla):
        assert abs(float(smax(np.array([root]))[0])) < 1e-6
    assert abs(brent - 0.5657) < 1e-3 and abs(chandrupatla - 0.5580) < 1e-3
    assert abs(brent - chandrupatla) / brent > 1e-2


def test_the_map_boundary_is_found_by_brentq_on_each_grid_line(both_driving) -> None:
    """Every boundary point of the map is the root scipy's brentq finds on its grid line (the batch changes no root)."""
    from scipy.optimize import brentq

    spec, _, lin = both_driving
    model = get_model(spec.model)
    a0, a1 = spec.axes
    b0, b1 = lin[f"boundary_{a0.name}"].values, lin[f"boundary_{a1.name}"].values
    k = len(b0) // 2  # one point, along whichever axis it was found

    def smax(x0: float, x1: float) -> float:
        return float(eigenanalysis(linearize(model, spec.parameters_at([np.asarray(x0), np.asarray(x1)]))).eigenvalues.real.max())

    on_grid0 = np.isclose(b0[k], a0.values, rtol=0, atol=0).any()
    axis, value, other = (a1, b1[k], b0[k]) if on_grid0 else (a0, b0[k], b1[k])
    j = int(np.searchsorted(axis.values, value))
    lo, hi = axis.values[j - 1], axis.values[j]
    if axis is a1:
        g = lambda u: smax(other, math.exp(u))  # noqa: E731  (a1 is the log axis d_scale)
        root = math.exp(brentq(g, math.log(lo), math.log(hi), xtol=axis_xtol(lo, hi, True), rtol=RTOL))
    else:
        root = brentq(lambda x: smax(x, other), lo, hi, xtol=axis_xtol(lo, hi, False), rtol=RTOL)
    assert root == pytest.approx(value, rel=1e-9)


def test_a_dense_map_figure_is_rasterised_and_hatches_exactly_the_invalid_cells(both_driving, monkeypatch) -> None:
    from matplotlib.path import Path

    from calstudy.presentation import figures, panels_map

    _, _, lin = both_driving
    monkeypatch.setattr(panels_map, "DENSE_MAP_CELLS", 10)  # the 9 x 8 map counts as dense
    monkeypatch.setattr(panels_map, "MAX_BOUNDARY_DOTS", 5)
    valid = np.random.default_rng(5).random(lin["valid"].shape) > 0.3
    ds = lin.assign(valid=(lin["valid"].dims, valid.astype(np.int8), lin["valid"].attrs))
    ax = figures.stability_map(ds).axes[0]
    (mesh,) = [c for c in ax.collections if c.get_gid() == "map"]
    (hatch,) = [c for c in ax.collections if c.get_gid() == "invalid"]
    assert mesh.get_rasterized() and hatch.get_rasterized()
    # every cell centre (geometric on the log axis) lies in a hatched rectangle exactly where a premise fails
    x, y = ds["omega1_scale"].values, ds["d_scale"].values
    rects = [Path(p.vertices[:4]) for p in hatch.get_paths()]
    assert len(rects) < np.count_nonzero(~valid)  # merged, not one per cell
    for i, j in np.ndindex(valid.shape):
        inside = sum(r.contains_point((x[i], y[j])) for r in rects)
        assert inside == (0 if valid[i, j] else 1), (i, j)
    (dots,) = [line for line in ax.lines if line.get_gid() == "boundary"]
    step = math.ceil(ds.sizes["boundary_point"] / 5)
    np.testing.assert_array_equal(dots.get_xdata(), ds["boundary_omega1_scale"].values[::step])
    assert ax.get_legend().get_bbox_to_anchor().y0 < ax.get_window_extent().y0  # below the axes


def test_the_dense_map_overlay_is_a_valid_study_of_one_million_points() -> None:
    from pathlib import Path

    from calstudy.pipeline.config import check_config, load_config

    root = Path(__file__).resolve().parents[2] / "config"
    config = load_config([root / "config.yaml", root / "ci.yaml", root / "dense_map.yaml"])
    plan = check_config(config)
    assert plan.sweeps["dense_map"].points == 1000 * 1000
    assert plan.chunk_count(config, "dense_map") == 2
    assert "dense_map" in config["figures"]["stability_maps"]
