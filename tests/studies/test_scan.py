"""The random scan samples the bearing dampings (issue 10): counts that could fail, by independent re-evaluation."""

from __future__ import annotations

import numpy as np
import pytest

from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.linearization import linearize
from calstudy.physics.models import get_model
from calstudy.studies.damping_paradox import TABLE1_DAMPING
from calstudy.studies.scan import SCAN_BOX, random_stability_scan

DAMPINGS = ("d1x", "d1y", "d2x", "d2y")


@pytest.fixture(scope="module")
def scans():
    return {
        "damped": random_stability_scan("two-roller", samples=400, seed=2),
        "undamped": random_stability_scan("two-roller", samples=400, seed=2, damping_high=0.0),
    }


def test_dampings_sampled_in_range_with_zeros(scans):
    ds = scans["damped"]
    d = np.stack([ds[k].values for k in DAMPINGS])
    positive = d[d > 0]
    assert positive.min() >= 1e-4 * TABLE1_DAMPING and positive.max() <= 4.0 * TABLE1_DAMPING
    assert 0.1 < np.mean(d == 0) < 0.3  # zero_fraction 0.2, 1600 draws
    assert ds.attrs["damping_high"] == 4.0


def test_box_samples_are_those_of_the_undamped_scan(scans):
    for key in SCAN_BOX:
        if key in scans["undamped"]:
            np.testing.assert_array_equal(scans["damped"][key].values, scans["undamped"][key].values)
    assert all(np.all(scans["undamped"][k].values == 0) for k in DAMPINGS)
    assert int(scans["undamped"]["damping_only_unstable"].sum()) == 0


def test_box_samples_are_uniform_on_the_scan_axes(scans):
    """Each key is sampled uniformly on its axis (calstudy.data.axes.Axis): log-uniform on a log axis."""
    ds = scans["damped"]
    for key, axis in SCAN_BOX.items():
        values = np.abs(ds[key].values) if key.startswith("slip") else ds[key].values  # slips: a random sign
        u = axis.to_unit(values)
        assert np.all((u >= 0) & (u <= 1)), key
        assert abs(float(np.mean(u)) - 0.5) < 0.06, key  # 400 draws: standard error 0.014


def test_damping_only_samples_recomputed_without_damping(scans):
    """Each 'only with damping' sample is unstable as scanned and not unstable at zero damping (recomputed here)."""
    ds = scans["damped"]
    only = np.flatnonzero(ds["damping_only_unstable"].values == 1)
    unstable = (ds["flutter"].values == 1) | (ds["divergence"].values == 1)
    assert only.size > 0 and np.all(unstable[only])
    model = get_model("two-roller")
    keys = [k for k in ds.data_vars if k in {s.key for s in model.specs}]
    for i in only[:5]:
        point = {k: float(ds[k].values[i]) for k in keys}
        eig_d = eigenanalysis(linearize(model, model.parameters(point)))
        eig_0 = eigenanalysis(linearize(model, model.parameters({**point, **dict.fromkeys(DAMPINGS, 0.0)})))
        assert float(eig_d.growth_rate.max()) == pytest.approx(float(ds["max_growth_rate"].values[i]), rel=1e-6)
        assert np.all(eig_0.growth_rate <= eig_0.growth_rate_tolerance)
    assert ds.attrs["damping_only_count"] == only.size


def test_premises_per_sample(scans):
    ds = scans["damped"]
    assert ds["premise_margin"].dims == ("sample", "premise") and ds.sizes["premise"] > 0
    valid = ds["valid"].values
    np.testing.assert_array_equal(valid == 1, np.all(ds["premise_margin"].values > 0, axis=-1))


@pytest.mark.parametrize(
    ("kwargs", "key"),
    [
        ({"damping_high": -1.0}, "damping_high"),
        ({"damping_low": 5.0}, "damping_low"),
        ({"damping_zero_fraction": 2.0}, "damping_zero_fraction"),
    ],
)
def test_bad_damping_settings_are_refused_by_name(kwargs, key):
    with pytest.raises(ValueError, match=key):
        random_stability_scan("two-roller", samples=5, **kwargs)
