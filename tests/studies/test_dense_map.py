"""Dense stability maps (issue 12): row tracking in the chunks, the streamed merge, batched boundary roots.

Each route is checked against an independent one: the row tracker against
:func:`calstudy.numerics.tracking.track_modes` row by row, the merged map against
:func:`calstudy.numerics.tracking.track_modes_2d` on every point's mode shapes (the route the
merge replaces), :func:`calstudy.studies.sweep.brentq_many` against SciPy's ``brentq`` itself.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from calstudy.data.netcdf import write_dataset
from calstudy.numerics.eigen import eigenanalysis, roundoff_tolerance
from calstudy.numerics.linearization import linearize
from calstudy.numerics.tracking import track_modes, track_modes_2d
from calstudy.physics.models import get_model
from calstudy.studies.sweep import (
    assemble_linear,
    brentq_many,
    grid_dataset,
    linear_chunk,
    sweep_spec_from_config,
    track_rows,
)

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


def test_row_tracking_of_random_spectra_is_track_modes() -> None:
    rng = np.random.default_rng(12)
    rows, steps, n = 6, 40, 4
    # slowly moving eigenvalues that cross and veer, shuffled per step as LAPACK would return them
    base = np.cumsum(rng.normal(scale=0.3, size=(rows, steps, n)) + 1j * rng.normal(scale=0.3, size=(rows, steps, n)), axis=1)
    shapes = rng.normal(size=(rows, steps, n, n)) + 1j * rng.normal(size=(rows, steps, n, n))
    shuffle = np.argsort(rng.random((rows, steps, n)), axis=-1)
    lam = np.take_along_axis(base, shuffle, axis=-1)
    shapes = np.take_along_axis(shapes, shuffle[:, :, None, :], axis=-1)
    perm = track_rows(lam, shapes)
    for i in range(rows):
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


def test_brentq_many_returns_scipy_brentq_bit_for_bit() -> None:
    """Each bracket gives exactly brentq's root (same steps), whatever else is solved in the batch."""
    funcs = [
        lambda x: x**3 - 2.0 * x - 5.0,
        lambda x: math.cos(x) - x,
        lambda x: math.exp(x) - 10.0,
        lambda x: math.tanh(50.0 * (x - 0.3)) + 1e-3,
        lambda x: (x - 1.0) ** 5,
        lambda x: x,
    ]
    brackets = [(2.0, 3.0), (0.0, 1.0), (0.0, 5.0), (-1.0, 1.0), (0.0, 1.7), (-1.0, 0.5)]
    xtols = [1e-12, 1e-14, 2e-12, 1e-9, 1e-12, 1e-12]
    expected = [brentq(f, a, b, xtol=t, rtol=1e-10) for f, (a, b), t in zip(funcs, brackets, xtols, strict=True)]
    calls: list[int] = []

    def batch(index: np.ndarray, x: np.ndarray) -> np.ndarray:
        calls.append(len(x))
        return np.array([funcs[i](v) for i, v in zip(index, x, strict=True)])

    lo, hi = zip(*brackets, strict=True)
    got = brentq_many(batch, lo, hi, xtols, 1e-10)
    assert [float(g) for g in got] == expected
    assert max(calls) == 2 * len(funcs)  # both ends of every bracket in the first batch
    with pytest.raises(ValueError, match="different signs"):
        brentq_many(batch, [3.0], [4.0], [1e-12], 1e-10)


def test_a_dense_map_figure_is_rasterised_and_hatches_exactly_the_invalid_cells(both_driving, monkeypatch) -> None:
    from matplotlib.path import Path

    from calstudy.presentation import figures, panels

    _, _, lin = both_driving
    monkeypatch.setattr(panels, "DENSE_MAP_CELLS", 10)  # the 9 x 8 map counts as dense
    monkeypatch.setattr(panels, "MAX_BOUNDARY_DOTS", 5)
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
