"""The hypothesis table (calstudy.studies.hypotheses): signatures, tracking, rows that cannot be made, ranking.

The physics is checked by independent routes: the faithful row against the nominal dataset and
the linear stage's own tracking of the damping sweep (tracked from the sweep's start, not from
Table 1), and a fake variant (negative mass-proportional bearing damping -α M, injected into the
registry) against its first-order shift Δσ = α/2 of every lightly damped mode.
"""

from __future__ import annotations

import sys
import types

import numpy as np
import pytest

from calstudy.data.netcdf import read_dataset, write_dataset
from calstudy.data.schema import Axis, check_dataset
from calstudy.physics import variants as registry
from calstudy.physics.variants import Variant
from calstudy.pipeline.config import ConfigError, load_config
from calstudy.studies.hypotheses import (
    Criteria,
    combination_name,
    combinations,
    hypothesis_dataset,
    hypothesis_rows,
    merge_hypotheses,
    trend_holds,
    with_reference,
)
from calstudy.studies.sweep import assemble_linear, grid_dataset, linear_chunk, nominal_dataset, sweep_spec_from_config

CRITERIA = Criteria(band_hz=(25.0, 35.0), frequency_tolerance=0.01)
DAMPING = {"name": "d_scale", "keys": ["d1x", "d1y", "d2x", "d2y"], "relative": True, "start": 0.0, "stop": 4.0, "num": 9}
BEDDING = {"name": "kby_scale", "keys": ["kby"], "relative": True, "start": 0.25, "stop": 4.0, "num": 6}
ALPHA = 0.2  # 1/s: the fake variant's negative damping -α M shifts every σ by about +α/2


def _axis(entry: dict) -> Axis:
    return sweep_spec_from_config("s", {"model": "two-roller", "axes": [entry]}).axes[0]


def _row(combination: str, **kw) -> dict:
    ds = hypothesis_dataset(
        combination,
        model="two-roller",
        overrides={},
        damping_axis=_axis(DAMPING),
        bedding_axis=_axis(BEDDING),
        criteria=CRITERIA,
        **kw,
    )
    return ds, hypothesis_rows(ds)[0]


@pytest.fixture
def fake_variant(monkeypatch):
    """A variant ``fake-negative-damping`` (module injected): bearing damping D - α M on the two-roller model."""

    def build(model):
        base = type(model)

        class Fake(base):
            variants = (*getattr(model, "variants", ()), "fake-negative-damping")

            def bearing_damping(self, p):
                return base.bearing_damping(self, p) - ALPHA * self.mass_matrix(p)

        return Fake()

    module = types.ModuleType("calstudy.physics.variants.fake_negative_damping")
    module.build = build
    monkeypatch.setitem(sys.modules, module.__name__, module)
    entry = Variant("fake-negative-damping", "test only", None, "nowhere", "fake_negative_damping", ("two-roller",), "fake")
    twin = Variant("fake-twin", "test only", None, "nowhere", "fake_negative_damping", ("two-roller",), "fake")
    monkeypatch.setitem(registry.VARIANTS, entry.name, entry)
    monkeypatch.setitem(registry.VARIANTS, twin.name, twin)
    return entry.name


def test_the_faithful_row_matches_the_nominal_dataset_and_the_linear_stage():
    ds, row = _row("faithful")
    nominal = nominal_dataset("two-roller")
    np.testing.assert_allclose(ds["table1_growth_rate"].values[0], nominal["growth_rate"].values, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(ds["table1_frequency"].values[0], nominal["frequency"].values, rtol=1e-12)
    assert row["valid"] == int(nominal["valid"])
    # the linear stage tracks the damping sweep from its start (d = 0); here from Table 1 (d = 1) outwards
    spec = sweep_spec_from_config("damping", {"model": "two-roller", "axes": [DAMPING]})
    grid = grid_dataset(spec)
    lin = assemble_linear(grid, [linear_chunk(grid)])
    j = int(np.argmin(np.abs(lin["frequency"].sel(d_scale=1.0).values - row["candidate_frequency"])))
    np.testing.assert_allclose(
        ds["damping_candidate_growth_rate"].values[0], lin["growth_rate"].values[:, j], rtol=1e-9, atol=1e-12
    )
    np.testing.assert_allclose(ds["damping_candidate_frequency"].values[0], lin["frequency"].values[:, j], rtol=1e-12)


def test_the_faithful_model_decays_at_table_1_so_s1_fails():
    _, row = _row("faithful")
    assert row["made"] == 1 and row["problem"] == ""
    assert row["candidate_growth_rate"] < 0 and row["s1"] == 0 and row["passes"] == 0
    assert row["s2"] == int(row["damping_trend"] == 1 and row["damping_frequency_change"] < 0.01)


def test_a_fake_destabilising_variant_shifts_sigma_by_alpha_over_two_and_passes_s1(fake_variant):
    _, faithful = _row("faithful")
    ds, row = _row(fake_variant)
    f, d = hypothesis_rows(_row("faithful")[0])[0], row
    assert d["made"] == 1
    # first-order perturbation of lightly damped modes: Δσ = -φᵀ ΔD φ / 2 = α/2 (mass-normalised φ)
    shift = np.asarray(ds["table1_growth_rate"].values[0]) - np.asarray(_row("faithful")[0]["table1_growth_rate"].values[0])
    np.testing.assert_allclose(shift, ALPHA / 2, rtol=1e-2)
    assert d["candidate_growth_rate"] > 0 and 25.0 <= d["candidate_frequency"] <= 35.0
    assert d["s1"] == 1 and f["s1"] == 0
    # more bearing damping still stabilises it, at an unchanged frequency: S2 as for the faithful model
    assert d["s2"] == faithful["s2"] == 1


def test_a_combination_that_cannot_be_made_is_a_row_with_its_reason(fake_variant, tmp_path):
    for combination in ("printed-eq9a", f"{fake_variant}+fake-twin"):
        ds, row = _row(combination)
        assert row["made"] == 0 and row["problem"], combination
        assert row["s1"] == row["s2"] == row["s3"] == 0
        assert np.isnan(row["least_stable_growth_rate"])
    write_dataset(ds, tmp_path / "x.nc", config_hash="0" * 64, history="test")
    check_dataset(read_dataset(tmp_path / "x.nc"), undeclared_attributes=True)
    assert "same part" in hypothesis_rows(ds)[0]["problem"]


def test_merge_ranks_and_names_the_closest_when_none_passes(fake_variant, tmp_path):
    parts = [_row(c)[0] for c in ("faithful", "printed-eq9a", fake_variant)]
    merged = merge_hypotheses(parts, ["signatures", "valid", "band", "growth_rate"])
    rows = {r["combination"]: r for r in hypothesis_rows(merged)}
    assert rows["printed-eq9a"]["rank"] == 3  # not made: last
    assert merged.sizes["mode"] == parts[0].sizes["mode"]
    if rows[fake_variant]["passes"]:
        assert merged.attrs["best"] == fake_variant and merged.attrs["closest"] == ""
    else:
        assert merged.attrs["best"] == "" and merged.attrs["closest"] == fake_variant
        assert rows[fake_variant]["signatures_passed"] > rows["faithful"]["signatures_passed"]
    write_dataset(merged, tmp_path / "m.nc", config_hash="0" * 64, history="test")
    back = read_dataset(tmp_path / "m.nc")
    assert [str(c) for c in back["combination"].values] == ["faithful", "printed-eq9a", fake_variant]


def test_the_reference_point_is_always_on_the_axis():
    axis = _axis({**DAMPING, "start": 0.0, "stop": 4.0, "num": 4})  # 0, 4/3, 8/3, 4: no 1
    assert 1.0 in with_reference(axis, 1.0).values
    assert np.all(np.diff(with_reference(axis, 1.0).values) > 0)


def test_trends():
    assert trend_holds(np.array([1.0, 0.5, 0.0]), np.zeros(3), -1, "monotone")
    assert not trend_holds(np.array([1.0, 0.5, 0.0]), np.zeros(3), +1, "monotone")
    assert trend_holds(np.array([0.0, 1e-17, 0.5]), np.full(3, 1e-15), +1, "monotone")  # a round-off step does not break it
    assert not trend_holds(np.array([0.0, 1e-17]), np.full(2, 1e-15), +1, "ends")  # a net change within round-off is none
    assert not trend_holds(np.array([0.0, np.nan, 1.0]), np.zeros(3), +1, "ends")


def test_combination_lists():
    assert combination_name([]) == "faithful"
    listed = combinations("two-roller", ["printed-eq21", "printed-eq9a", "printed-eq13"], pairs=True)
    assert listed == ["faithful", "printed-eq9a", "printed-eq13", "printed-eq21", "printed-eq13+printed-eq21"]
    assert combinations("two-roller", ["printed-eq13"], pairs=False) == ["faithful", "printed-eq13"]


@pytest.mark.parametrize(
    ("overlay", "needle"),
    [
        ({"combinations": ["printed-eq21+printed-eq13"]}, "registry order"),
        ({"variants": ["no-such-variant"]}, "known variants"),
        ({"damping_sweep": "damping_bedding"}, "one axis"),
        ({"band_hz": [35.0, 25.0]}, "low < high"),
    ],
)
def test_config_refuses_bad_hypotheses(tmp_path, overlay, needle):
    import yaml

    path = tmp_path / "o.yaml"
    path.write_text(yaml.safe_dump({"hypotheses": overlay}))
    with pytest.raises(ConfigError, match=r"config\.hypotheses") as info:
        load_config(["config/config.yaml", path])
    assert needle in str(info.value)


@pytest.mark.parametrize("variant", ["free-spin", "transit-lag"])
def test_a_sweep_of_a_model_with_its_own_route_is_solved_at_once_as_point_by_point(variant):
    """The batch route along a sweep gives the roots that one call per point gives (to Newton's tolerance)."""
    from calstudy.numerics.variant_linear import variant_eigenanalysis
    from calstudy.physics.variants import variant_model
    from calstudy.studies.hypotheses import _along

    model = variant_model("two-roller", [variant])
    base = model.parameters()
    axis = _axis({**BEDDING, "num": 4})
    lam, _, _, ok = _along(model, base, {}, axis)
    assert ok.all()
    for i, x in enumerate(axis.values):
        one = variant_eigenanalysis(model, model.parameters({"kby": float(base["kby"]) * x}))
        reps = one.representatives
        np.testing.assert_allclose(lam[i], one.eigenvalues[..., reps], rtol=1e-10)
