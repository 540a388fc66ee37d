"""The valid-domain search: it finds a planted valid maximum, respects the constraint, and reports on the models."""

from __future__ import annotations

import numpy as np
import pytest

from calstudy.data.axes import Axis, box_from_config
from calstudy.studies.valid_search import search_box, valid_search

BOX = {
    "a": Axis.between("a", ("a",), 0.0, 1.0),
    "b": Axis.between("b", ("b",), 1e-2, 1e2, spacing="log", relative=True),
}


def _toy(values):
    # unconstrained peak at (a, log10 b) = (0.9, 1); constraint a < 0.5 -> constrained peak at a -> 0.5, b = 10
    a, lb = values["a"], np.log10(values["b"])
    sigma = 1.0 - (a - 0.9) ** 2 - (lb - 1.0) ** 2
    return {"sigma": sigma, "tolerance": np.zeros_like(a), "margin": 0.5 - a}


def test_search_finds_the_constrained_maximum_and_respects_the_constraint():
    r = search_box(_toy, BOX, samples=512, seed=3, refine_rounds=4, refine_samples=200)
    assert r.margin[r.best] > 0 and np.all(r.valid == (r.margin > 0))
    assert abs(r.values["a"][r.best] - 0.5) < 0.02 and abs(np.log10(r.values["b"][r.best]) - 1.0) < 0.05
    exact = 1.0 - 0.4**2
    assert exact - 1e-3 < r.sigma[r.best] <= exact
    assert r.sigma[r.best_any] > exact  # the invalid part of the box is less stable, and not picked


def test_search_is_seeded():
    a = search_box(_toy, BOX, samples=64, seed=5, refine_rounds=1, refine_samples=16)
    b = search_box(_toy, BOX, samples=64, seed=5, refine_rounds=1, refine_samples=16)
    assert np.array_equal(a.sigma, b.sigma)


def test_no_valid_point():
    r = search_box(lambda v: {**_toy(v), "margin": -np.ones_like(v["a"])}, BOX, samples=32, seed=0, refine_rounds=2)
    assert r.best == -1 and r.best_any >= 0


def test_box_errors_name_the_key():
    with pytest.raises(ValueError, match=r"validity\.search\.boxes\.two-roller\.k\.keys = 'nope'"):
        box_from_config("two-roller", {"k": {"keys": ["nope"], "low": 0.1, "high": 1.0}})
    with pytest.raises(ValueError, match="low"):
        box_from_config("two-roller", {"k": {"keys": ["kby"], "low": 0.0, "high": 1.0}})


def test_planted_valid_instability_in_the_faithful_model():
    """A box whose base is the tuned both-driving flutter: unstable with Table 1 damping; the search reports
    the least stable valid sample or, if the flutter point breaks a premise, a sample that is valid."""
    pytest.importorskip("calstudy.physics.premises")
    from calstudy.studies.tuning import Tune, resolve_tune

    omega1 = resolve_tune(
        "two-roller",
        {"slip1": 0.01},
        Tune.from_config({"key": "omega1", "target": "frequency_ratio", "modes": ["x1", "x2"], "value": 1.0}),
    ).value
    box = {"d_scale": {"keys": ["d1x", "d1y", "d2x", "d2y"], "low": 0.5, "high": 1.0}}
    ds = valid_search(
        "two-roller", box, base={"slip1": 0.01, "omega1": omega1}, samples=16, seed=0, refine_rounds=1, refine_samples=8
    )
    sigma = ds["max_growth_rate"].values
    assert np.nanmax(sigma) > 0  # the planted instability is found by the scan
    valid = ds["valid"].values.astype(bool)
    assert np.all(valid == (ds["min_margin"].values > 0))
    if ds.attrs["best_sample"] >= 0:
        assert valid[ds.attrs["best_sample"]]
        assert ds.attrs["best_max_growth_rate"] == np.max(sigma[valid])
    assert ds.attrs["valid_instability_found"] == int(bool(np.any(valid & (sigma > ds["growth_rate_tolerance"].values))))
