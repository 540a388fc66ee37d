"""``ds.calstudy``: typed attributes that survive NetCDF, and errors that name the attribute and the file."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from calstudy.data.axes import SweepSpec
from calstudy.data.netcdf import read_dataset, write_dataset
from calstudy.data.schema import DatasetFormatError, ScanRange, Tolerances
from calstudy.physics.models import get_model
from calstudy.studies import sweep as sw
from calstudy.studies.beyond import amplitude_study
from calstudy.studies.scan import SCAN_BOX, random_stability_scan
from calstudy.studies.verification import FREQUENCY_TOLERANCE, GROWTH_RATE_TOLERANCE, verify


def _round_trip(ds: xr.Dataset, tmp_path, name: str) -> xr.Dataset:
    return read_dataset(write_dataset(ds, tmp_path / f"{name}.nc", config_hash="x", history="t"))


@pytest.fixture(scope="module")
def linear_2d() -> xr.Dataset:
    entry = {
        "model": "two-roller",
        "axes": [
            {"name": "d_scale", "keys": ["d1x", "d2x"], "relative": True, "start": 0.0, "stop": 2.0, "num": 5},
            {"name": "kby_value", "keys": ["kby"], "start": 1e9, "stop": 1e11, "num": 4, "spacing": "log"},
        ],
    }
    grid = sw.grid_dataset(sw.sweep_spec_from_config("two_axes", entry))
    return sw.assemble_linear(grid, [sw.linear_chunk(grid)])


def test_sweep_spec_axes_and_reference_point_round_trip(linear_2d, tmp_path) -> None:
    back = _round_trip(linear_2d, tmp_path, "linear")
    spec = back.calstudy.sweep_spec
    assert isinstance(spec, SweepSpec)
    before = linear_2d.calstudy.sweep_spec
    assert (spec.name, spec.model, spec.base) == (before.name, before.model, before.base) == ("two_axes", "two-roller", {})
    for a, b in zip(spec.axes, before.axes, strict=True):
        assert (a.name, a.keys, a.relative, a.long_name, a.units, a.spacing) == (
            b.name,
            b.keys,
            b.relative,
            b.long_name,
            b.units,
            b.spacing,
        )
        np.testing.assert_array_equal(a.values, b.values)
    assert back.calstudy.axis_names == ("d_scale", "kby_value")
    assert back.calstudy.axis("kby_value").keys == ("kby",)
    assert back.calstudy.spacing("kby_value") == "log" and back.calstudy.spacing("d_scale") == "linear"
    assert back.calstudy.reference_point == linear_2d.calstudy.reference_point
    ref = back.calstudy.reference_point
    assert ref["d_scale"] == 1.0  # relative axis: the base point
    i, j = back.calstudy.reference_index
    assert back["d_scale"].values[i] == 1.0
    assert back["kby_value"].values[j] == ref["kby_value"]
    assert back.calstudy.boundary_found is bool(linear_2d.attrs["boundary_found"])
    assert back.calstudy.model == "two-roller" and back.calstudy.sweep == "two_axes" and back.calstudy.kind == "linear"
    assert back.calstudy.source.endswith("linear.nc")
    assert set(back.calstudy.package_versions) >= {"python", "numpy", "xarray"}


def test_nominal_parameters_and_regime_round_trip(tmp_path) -> None:
    ds = sw.nominal_dataset("two-roller", {"mu": 0.3})
    back = _round_trip(ds, tmp_path, "nominal")
    params = back.calstudy.parameters
    assert params == get_model("two-roller").parameters({"mu": 0.3}).as_floats()
    assert all(isinstance(v, float) for v in params.values())
    assert back.calstudy.regime == ds.calstudy.regime and set(back.calstudy.regime) == {"roller 1", "roller 2"}
    assert back.calstudy.title == get_model("two-roller").title


def test_verification_tolerances_round_trip(tmp_path) -> None:
    model = get_model("single-slip")
    table = verify(model, {"damped": model.parameters(dx=400.0, dy=400.0)}, modes=[0], periods=4).table
    back = _round_trip(table, tmp_path, "verification")
    assert back.calstudy.tolerances == Tolerances(growth_rate=GROWTH_RATE_TOLERANCE, frequency=FREQUENCY_TOLERANCE)
    assert back.calstudy.attr("steps") == table.calstudy.attr("steps") > 0


def test_beyond_slip_speeds_and_compression_round_trip(tmp_path) -> None:
    model = get_model("two-roller")
    p = model.parameters()
    res = amplitude_study(model, p, modes=[3], amplitude_ratios=[1e-3], duration=0.01, steps_per_period=8, step_checks=0)
    back = _round_trip(res.dataset, tmp_path, "beyond")
    speeds = back.calstudy.slip_speeds
    assert set(speeds) == {"upper", "lower"}
    assert speeds["upper"] == pytest.approx(abs(float(p[model.slip_keys[0]])) * float(p.v))
    assert back.calstudy.attr("lift_off_compression") == pytest.approx(float(p.h1 - p.h0))
    assert back.calstudy.attr("impact_refinement") == res.dataset.calstudy.attr("impact_refinement")
    traj = _round_trip(res.trajectories[0], tmp_path, "trajectory")
    assert traj.calstudy.attr("mode") == 3 and traj.calstudy.case == res.dataset.calstudy.case
    assert traj.calstudy.parameters == p.as_floats()


def test_scan_box_round_trips(tmp_path) -> None:
    back = _round_trip(random_stability_scan("two-roller", samples=10, seed=2), tmp_path, "scan")
    box = back.calstudy.box
    kby = SCAN_BOX["kby"]
    assert box["kby"] == ScanRange(kby.start, kby.stop, kby.log) and box["kby"].log is True
    assert set(box) == set(SCAN_BOX) | {"d1x", "d1y", "d2x", "d2y"}  # the bearing dampings are sampled too (issue 10)
    assert back.calstudy.attr("seed") == 2


def test_missing_attribute_names_attribute_and_file(tmp_path) -> None:
    ds = sw.nominal_dataset("single-slip")
    del ds.attrs["regime"]
    back = _round_trip(ds, tmp_path, "no_regime")
    with pytest.raises(DatasetFormatError, match=r"no_regime\.nc: attribute 'regime' .* is missing"):
        _ = back.calstudy.regime
    assert back.calstudy.get("regime", {}) == {}


@pytest.mark.parametrize(
    ("name", "value", "prop"),
    [
        ("parameters", "{not json", "parameters"),
        ("parameters", '["m1", 1.0]', "parameters"),
        ("reference_point", '{"d_scale": "one"}', "reference_point"),
        ("sweep_spec", '{"name": "x"}', "sweep_spec"),
        ("box", '{"kby": [1.0]}', "box"),
        ("boundary_found", 2, "boundary_found"),
        ("mode", "two", None),
    ],
)
def test_malformed_attribute_names_attribute_and_file(tmp_path, name, value, prop) -> None:
    ds = xr.Dataset({"growth_rate": ("mode", np.zeros(2), {"units": "1/s", "long_name": "σ"})}, attrs={name: value})
    path = tmp_path / "bad.nc"
    ds.to_netcdf(path)
    back = read_dataset(path)
    with pytest.raises(DatasetFormatError, match=rf"bad\.nc: attribute '{name}' .*malformed"):
        getattr(back.calstudy, prop) if prop else back.calstudy.attr(name)


def test_in_memory_dataset_is_described_by_kind_and_model() -> None:
    ds = random_stability_scan("single-slip", samples=3)
    del ds.attrs["box"]
    with pytest.raises(DatasetFormatError, match=r"dataset \(calstudy_dataset 'scan', model 'single-slip'\): attribute 'box'"):
        _ = ds.calstudy.box


def test_axis_names_and_reference_index_without_a_spec() -> None:
    """Hand-made sweeps (tests, notebooks): axes from growth_rate's dims, the middle as reference."""
    d = np.geomspace(0.1, 10.0, 5)
    ds = xr.Dataset(
        {"growth_rate": (("d_scale", "mode"), np.zeros((5, 2)))},
        coords={"d_scale": ("d_scale", d, {"units": "1", "long_name": "d/d0"})},
    )
    assert ds.calstudy.axis_names == ("d_scale",)
    assert ds.calstudy.reference_index == (2,)
    assert ds.calstudy.spacing("d_scale") == "log"
    assert ds.calstudy.boundary_found is False
    with pytest.raises(DatasetFormatError, match="'sweep_spec'"):
        _ = ds.calstudy.axes
    assert ds.calstudy.label("d_scale") == "d/d0 [1]" and math.isnan(ds.calstudy.get("amplitude", math.nan))
