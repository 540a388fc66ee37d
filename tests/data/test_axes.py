"""Parameter axes: one type and one parser for a sweep's axes and a search box's dimensions."""

from __future__ import annotations

import numpy as np
import pytest

from calstudy.data.axes import (
    BOX_DIMENSION,
    SWEEP_AXIS,
    Axis,
    SweepSpec,
    axes_from_config,
    box_from_config,
    sweep_spec_from_config,
)
from calstudy.physics.models import get_model

MODEL = get_model("two-roller")


def _sweep_axis(**entry) -> Axis:
    (axis,) = axes_from_config(MODEL, [entry], "sweeps.s.axes", SWEEP_AXIS)
    return axis


def _box_dimension(name: str, **entry) -> Axis:
    (axis,) = axes_from_config(MODEL, {name: entry}, "validity.search.boxes.two-roller", BOX_DIMENSION)
    return axis


def test_a_sweep_axis_and_a_box_dimension_are_one_type_with_their_layouts_defaults() -> None:
    sweep = _sweep_axis(name="kby_scale", keys=["kby"], relative=True, spacing="log", start=0.1, stop=10.0, num=5)
    box = _box_dimension("kby_scale", keys=["kby"], low=0.1, high=10.0)  # box defaults: log, relative
    assert (sweep.start, sweep.stop, sweep.log, sweep.relative) == (box.start, box.stop, box.log, box.relative)
    np.testing.assert_array_equal(sweep.values, np.geomspace(0.1, 10.0, 5))
    np.testing.assert_array_equal(box.values, [0.1, 10.0])
    u = np.linspace(0.0, 1.0, 7)
    np.testing.assert_array_equal(sweep.from_unit(u), box.from_unit(u))
    base = MODEL.parameters()
    assert sweep.overrides(base, 2.0)["kby"] == box.overrides(base, 2.0)["kby"] == 2.0 * base["kby"]
    plain = _sweep_axis(keys=["mu", "kby"], start=0.1, stop=0.4, num=4)  # sweep defaults: linear, absolute, name from keys
    assert (plain.name, plain.spacing, plain.relative, plain.units, plain.long_name) == ("mu_kby", "linear", False, "1", "mu/kby")
    np.testing.assert_array_equal(plain.values, np.linspace(0.1, 0.4, 4))
    assert plain.overrides(base, np.array([0.2]))["mu"].tolist() == [0.2]


@pytest.mark.parametrize("spacing", ["linear", "log"])
def test_unit_interval_maps_to_the_ends_and_back(spacing: str) -> None:
    axis = Axis.between("a", ("d1x",), 1e-3, 10.0, spacing=spacing)
    u = np.array([0.0, 0.25, 0.5, 1.0])
    values = axis.from_unit(u)
    assert values[0] == pytest.approx(1e-3, rel=1e-14) and values[-1] == pytest.approx(10.0, rel=1e-14)
    np.testing.assert_allclose(axis.to_unit(values), u, atol=1e-15)
    if spacing == "log":
        assert values[2] == pytest.approx(0.1, rel=1e-14)  # the middle of the log axis


def test_stored_forms_round_trip() -> None:
    spec = sweep_spec_from_config(
        "s",
        {
            "model": "two-roller",
            "axes": [{"name": "d_scale", "keys": ["d1x", "d1y"], "relative": True, "start": 0.5, "stop": 2.0, "num": 3}],
        },
    )
    back = SweepSpec.from_dict(spec.to_dict())
    assert back.to_dict() == spec.to_dict() and back.axes[0].keys == ("d1x", "d1y")
    box = box_from_config(
        "two-roller", {"mu_value": {"keys": ["mu"], "low": 0.05, "high": 0.9, "spacing": "linear", "relative": False}}
    )
    assert box["mu_value"].range_dict() == {"keys": ["mu"], "low": 0.05, "high": 0.9, "spacing": "linear", "relative": False}
    with pytest.raises(ValueError, match="spacing"):
        Axis.from_dict({**spec.axes[0].to_dict(), "spacing": "cubic"})


def test_parameters_at_sets_every_key_of_every_axis() -> None:
    spec = sweep_spec_from_config(
        "s",
        {
            "model": "two-roller",
            "parameters": {"kby": 9e11},
            "axes": [
                {"name": "d_scale", "keys": ["d1x", "d2y"], "relative": True, "start": 0.5, "stop": 2.0, "num": 3},
                {"name": "mu_value", "keys": ["mu"], "start": 0.1, "stop": 0.3, "num": 2},
            ],
        },
    )
    p = spec.parameters_at([np.array(2.0), np.array(0.3)])
    base = MODEL.parameters(kby=9e11)
    assert float(p["d1x"]) == 2.0 * float(base["d1x"]) and float(p["d2y"]) == 2.0 * float(base["d2y"])
    assert float(p["mu"]) == 0.3 and float(p["kby"]) == 9e11 and float(p["d1y"]) == float(base["d1y"])


@pytest.mark.parametrize(
    ("entries", "where", "message"),
    [
        ([{"keys": [], "start": 0.0, "stop": 1.0}], "sweeps.s.axes[0].keys = [] is not allowed", "at least one"),
        ([{"keys": ["kby"], "start": 1.0}], "sweeps.s.axes[0].stop is missing", "start and stop"),
        ([{"keys": ["kby"], "start": 1.0, "stop": float("inf")}], "sweeps.s.axes[0].stop = inf is not allowed", "finite"),
        ([{"keys": ["kby"], "start": 1.0, "stop": 2.0, "num": 0}], "sweeps.s.axes[0].num = 0 is not allowed", ">= 1"),
        ([{"name": "kby", "keys": ["kby"], "start": 1.0, "stop": 2.0}], "sweeps.s.axes[0].name = 'kby'", "'kby_value'"),
        (
            [{"name": "a", "keys": ["kby"], "start": 1.0, "stop": 2.0}, {"name": "a", "keys": ["mu"], "start": 0.1, "stop": 0.2}],
            "sweeps.s.axes[1].name = 'a' is not allowed",
            "must differ",
        ),
        (
            [
                {"name": "a", "keys": ["kby"], "start": 1.0, "stop": 2.0},
                {"name": "b", "keys": ["kby"], "start": 0.1, "stop": 0.2},
            ],
            "sweeps.s.axes[1].keys = 'kby' is not allowed",
            "already set by sweeps.s.axes[0]",
        ),
    ],
)
def test_sweep_axis_errors_name_the_location(entries: list, where: str, message: str) -> None:
    with pytest.raises(ValueError) as info:
        axes_from_config(MODEL, entries, "sweeps.s.axes", SWEEP_AXIS)
    assert where in str(info.value) and message in str(info.value), str(info.value)


@pytest.mark.parametrize(
    ("box", "where", "message"),
    [
        ({"k": {"keys": ["nope"], "low": 0.1, "high": 1.0}}, "boxes.two-roller.k.keys = 'nope'", "not a parameter key"),
        ({"k": {"keys": ["kby"], "low": 2.0, "high": 1.0}}, "boxes.two-roller.k.low = 2.0 is not allowed", "low < high"),
        ({"k": {"keys": ["kby"], "low": 0.0, "high": 1.0}}, "boxes.two-roller.k.low = 0.0 is not allowed", "log spacing"),
        ({"k": {"keys": ["kby"], "low": 0.1, "high": 1.0, "spacing": "cubic"}}, "boxes.two-roller.k.spacing = 'cubic'", "'log'"),
        ({"kby": {"keys": ["kby"], "low": 0.1, "high": 1.0}}, "boxes.two-roller.kby = 'kby' is not allowed", "'kby_scale'"),
        ({"1k": {"keys": ["kby"], "low": 0.1, "high": 1.0}}, "boxes.two-roller.1k = '1k' is not allowed", "identifier"),
        ({}, "validity.search.boxes.two-roller = {} is not allowed", "at least one dimension"),
    ],
)
def test_box_errors_name_the_location(box: dict, where: str, message: str) -> None:
    with pytest.raises(ValueError) as info:
        box_from_config("two-roller", box)
    assert where in str(info.value) and message in str(info.value), str(info.value)
