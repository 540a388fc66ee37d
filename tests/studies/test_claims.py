"""calstudy.studies.claims: each verdict, its reason codes and numbers on hand-built datasets known by construction.

The claims carry no words; their sentences are tested in ``tests/text/test_text.py``.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from calstudy.studies.claims import (
    NOT_REPRODUCED,
    PARTLY,
    REASONS,
    REPRODUCED,
    VERDICTS,
    ClaimSettings,
    damping_barely_moves_frequencies,
    damping_stabilises,
    evaluate_claims,
    high_pair_stable,
    stiffness_destabilises,
    unstable_mode_near_30hz,
)

FREQS = np.array([17.2, 27.4, 30.6, 185.2])
LABELS = ["17.2 Hz, x1", "27.4 Hz, y1/y2", "30.6 Hz, x2", "185.2 Hz, nip"]


def sweep(axis: str, x: np.ndarray, sigma: np.ndarray, freq: np.ndarray | None = None, *, tol: float | None = None, ref=1.0):
    """A 1-D linear-stage dataset in the documented layout."""
    n = sigma.shape[1]
    freq = np.tile(FREQS[:n], (len(x), 1)) if freq is None else freq
    data = {
        "growth_rate": ((axis, "mode"), sigma, {"units": "1/s", "long_name": "growth rate"}),
        "frequency": ((axis, "mode"), freq, {"units": "Hz", "long_name": "frequency"}),
        "max_growth_rate": ((axis,), sigma.max(axis=1), {"units": "1/s", "long_name": "max growth rate"}),
        "mode_label": (("mode",), np.array(LABELS[:n], dtype=object), {"units": "1", "long_name": "label"}),
    }
    if tol is not None:
        data["growth_rate_tolerance"] = ((axis, "mode"), np.full(sigma.shape, tol), {"units": "1/s", "long_name": "tol"})
    ds = xr.Dataset(data, coords={axis: (axis, x, {"units": "1", "long_name": axis}), "mode": np.arange(n)})
    ds.attrs["reference_point"] = json.dumps({axis: ref})
    return ds


def nominal(sigma, freq=FREQS, tol=None):
    sigma = np.asarray(sigma, float)
    data = {
        "growth_rate": (("mode",), sigma, {"units": "1/s", "long_name": "growth rate"}),
        "frequency": (("mode",), np.asarray(freq, float), {"units": "Hz", "long_name": "frequency"}),
        "mode_label": (("mode",), np.array(LABELS[: len(sigma)], dtype=object), {"units": "1", "long_name": "label"}),
    }
    if tol is not None:
        data["growth_rate_tolerance"] = (("mode",), np.full(sigma.shape, tol), {"units": "1/s", "long_name": "tol"})
    return xr.Dataset(data, coords={"mode": np.arange(len(sigma))}, attrs={"model": "two-roller"})


D = np.linspace(0.0, 4.0, 9)
RATES = np.array([0.031, 0.018, 0.0124, 0.0256])


# -- claim 1 -----------------------------------------------------------------------------------


def test_damping_that_lowers_every_sigma_stabilises():
    claim = damping_stabilises(sweep("d_scale", D, -np.outer(D, RATES)))
    assert claim.verdict == REPRODUCED
    assert claim.numbers["slopes"] == pytest.approx(-RATES)
    assert claim.numbers["monotone"] is True
    assert claim.numbers["mode_falls"] == [True] * 4
    # σ_max = 0 at d = 0 (zero tolerance: marginal), negative elsewhere: nothing to stabilise
    assert claim.reasons == ("sigma_max_falls", "monotone", "every_mode_falls", "nothing_unstable")
    assert (claim.numbers["unstable_points"], claim.numbers["marginal_points"], claim.numbers["points"]) == (0, 1, 9)
    assert (claim.numbers["axis"], claim.numbers["axis_first"], claim.numbers["axis_last"]) == ("d_scale", 0.0, 4.0)
    assert claim.numbers["crossings"] == []


def test_damping_that_raises_sigma_is_not_stabilising():
    claim = damping_stabilises(sweep("d_scale", D, -0.05 + np.outer(D, RATES) * 0.1))
    assert claim.verdict == NOT_REPRODUCED
    assert claim.reasons == ("sigma_max_does_not_fall", "not_monotone", "no_mode_falls")  # σ_max rises


def test_damping_with_one_mode_rising_is_partly():
    sigma = -np.outer(D, RATES)
    sigma[:, 3] = -0.2 + 0.01 * D  # far below the others, rises with damping
    claim = damping_stabilises(sweep("d_scale", D, sigma))
    assert claim.verdict == PARTLY
    assert claim.numbers["mode_falls"] == [True, True, True, False]
    assert claim.reasons[2] == "some_modes_fall"


def test_damping_with_a_bump_in_sigma_max_is_partly():
    sigma = -np.outer(D, RATES)
    sigma[4, :] += 0.02  # sigma_max rises at one point, falls overall
    claim = damping_stabilises(sweep("d_scale", D, sigma))
    assert claim.verdict == PARTLY
    assert claim.numbers["monotone"] is False
    assert claim.reasons[:2] == ("sigma_max_falls", "not_monotone")


def test_roundoff_tolerance_decides_what_counts_as_unstable():
    sigma = -np.outer(D, RATES)
    sigma[0, 0] = 1e-15  # undamped: zero to working precision
    marginal = damping_stabilises(sweep("d_scale", D, sigma, tol=1e-10))
    assert marginal.numbers["unstable_points"] == 0 and marginal.numbers["marginal_points"] == 1
    strict = damping_stabilises(sweep("d_scale", D, sigma, tol=0.0))
    assert strict.numbers["unstable_points"] == 1


# -- claim 2 -----------------------------------------------------------------------------------


def test_constant_frequencies_are_almost_unchanged():
    claim = damping_barely_moves_frequencies(sweep("d_scale", D, -np.outer(D, RATES)))
    assert claim.verdict == REPRODUCED
    assert claim.numbers["relative_change"] == pytest.approx([0, 0, 0, 0], abs=1e-15)
    assert claim.reasons == ("every_mode_within",) and claim.numbers["within"] == [True] * 4


def test_frequency_drift_is_measured_against_the_reference_point():
    freq = np.tile(FREQS, (len(D), 1))
    freq[:, 2] = FREQS[2] * (1.0 + 0.05 * (D - 1.0) / 3.0)  # +5 % at d/d0 = 4, exact at d/d0 = 1
    claim = damping_barely_moves_frequencies(sweep("d_scale", D, -np.outer(D, RATES), freq))
    assert claim.verdict == PARTLY
    assert claim.numbers["relative_change"][2] == pytest.approx(0.05)
    assert claim.numbers["absolute_change_hz"][2] == pytest.approx(0.05 * FREQS[2])
    assert claim.numbers["within"] == [True, True, False, True] and claim.reasons == ("some_modes_within",)
    loose = damping_barely_moves_frequencies(
        sweep("d_scale", D, -np.outer(D, RATES), freq), ClaimSettings(frequency_tolerance=0.1)
    )
    assert loose.verdict == REPRODUCED


def test_every_frequency_drifting_is_not_reproduced():
    freq = np.outer(1.0 + 0.1 * D, FREQS)
    claim = damping_barely_moves_frequencies(sweep("d_scale", D, -np.outer(D, RATES), freq))
    assert claim.verdict == NOT_REPRODUCED


# -- claim 3 -----------------------------------------------------------------------------------

K = np.linspace(0.25, 4.0, 16)


def test_stiffness_raising_sigma_max_a_lot_destabilises():
    sigma = np.tile(-RATES, (len(K), 1))
    sigma[:, 2] = -0.0124 + 0.005 * (K - 1.0)  # crosses zero at k = 3.48
    claim = stiffness_destabilises(sweep("kby_scale", K, sigma))
    assert claim.verdict == REPRODUCED
    assert claim.numbers["unstable_points"] > 0
    assert claim.reasons == ("sigma_max_rises", "monotone", "significant", "becomes_unstable", "some_mode_rises_significantly")
    assert claim.numbers["change"] == pytest.approx(claim.numbers["sigma_max_last"] - claim.numbers["sigma_max_first"])
    assert claim.numbers["least_stable_label"] == LABELS[2]


def test_stiffness_raising_sigma_max_negligibly_is_partly():
    sigma = np.tile(-RATES, (len(K), 1))
    sigma[:, 2] = -0.0124 + 1e-6 * K  # 0.03 % of |σ|
    claim = stiffness_destabilises(sweep("kby_scale", K, sigma))
    assert claim.verdict == PARTLY
    assert claim.numbers["relative_change"] == pytest.approx(1e-6 * (K[-1] - K[0]) / (0.0124 - 1e-6 * K[3]), rel=1e-6)
    assert claim.reasons == ("sigma_max_rises", "monotone", "negligible")


def test_stiffness_lowering_sigma_max_is_not_destabilising():
    sigma = np.tile(-RATES, (len(K), 1))
    sigma[:, 2] = -0.0124 - 1e-5 * K
    claim = stiffness_destabilises(sweep("kby_scale", K, sigma))
    assert claim.verdict == NOT_REPRODUCED
    assert claim.reasons[0] == "sigma_max_falls"


def test_stiffness_destabilising_one_mode_significantly_is_partly():
    sigma = np.tile(-RATES, (len(K), 1))
    sigma[:, 2] = -0.0124 - 1e-5 * K  # the least stable mode gets more stable
    sigma[:, 1] = -0.018 + 0.001 * K  # another one loses ~20 % of its damping
    claim = stiffness_destabilises(sweep("kby_scale", K, sigma))
    assert claim.verdict == PARTLY
    assert claim.numbers["mode_change"][1] == pytest.approx(0.001 * (K[-1] - K[0]))


# -- claims 4 and 5 --------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("sigma", "verdict"),
    [
        ([-0.03, -0.018, +0.002, -0.025], REPRODUCED),  # unstable at 30.6 Hz
        ([+0.004, -0.018, -0.012, -0.025], PARTLY),  # unstable, but at 17.2 Hz
        ([-0.031, -0.018, -0.0124, -0.025], NOT_REPRODUCED),  # nothing unstable (least stable at 30.6 Hz)
        ([-0.001, -0.018, -0.0124, -0.025], NOT_REPRODUCED),  # nothing unstable; least stable at 17.2 Hz
    ],
)
def test_unstable_mode_near_30hz(sigma, verdict):
    claim = unstable_mode_near_30hz(nominal(sigma))
    assert claim.verdict == verdict
    assert claim.numbers["least_stable_mode"] == int(np.argmax(sigma))
    assert claim.numbers["unstable_modes"] == [j for j, s in enumerate(sigma) if s > 0]
    assert claim.numbers["band"] == (25.0, 35.0)


def test_growth_rate_inside_roundoff_is_not_an_unstable_mode():
    claim = unstable_mode_near_30hz(nominal([-0.03, -0.018, 1e-14, -0.025], tol=1e-9))
    assert claim.numbers["unstable_modes"] == []
    assert claim.verdict == NOT_REPRODUCED


def test_unstable_points_in_the_sweeps_are_counted():
    sigma = -np.outer(D, RATES)
    sigma[:3, 2] = 1e-3  # three unstable points
    claim = unstable_mode_near_30hz(nominal(-RATES), sweeps={"damping": sweep("d_scale", D, sigma)})
    assert claim.numbers["sweeps"]["damping"]["unstable_points"] == 3
    assert claim.numbers["sweeps"]["damping"]["points"] == len(D)
    assert claim.numbers["sweeps"]["damping"]["sigma_max"] == pytest.approx(1e-3)


def test_bearing_decay_rates_come_from_the_nominal_parameters():
    ds = nominal(-RATES).assign_coords(dof=["x1", "y1", "x2", "y2"])
    ds.attrs["parameters"] = json.dumps({"m1": 1000.0, "m2": 4000.0, "d1x": 20.0, "d1y": 20.0, "d2x": 40.0, "d2y": 40.0})
    rates = unstable_mode_near_30hz(ds).numbers["bearing_decay_rates"]
    assert rates == pytest.approx({"x1 bearing": -0.01, "y1 bearing": -0.01, "x2 bearing": -0.005, "y2 bearing": -0.005})


@pytest.mark.parametrize(
    ("sigma", "freq", "verdict"),
    [
        ([-0.03, -0.018, -0.012, -0.0256], FREQS, REPRODUCED),
        ([-0.03, -0.018, -0.012, +0.0256], FREQS, NOT_REPRODUCED),
        ([-0.03, -0.018, -0.012, -0.0256], [17.2, 27.4, 30.6, 95.0], NOT_REPRODUCED),  # no pair near 200 Hz
    ],
)
def test_high_pair_stable(sigma, freq, verdict):
    claim = high_pair_stable(nominal(sigma, freq))
    assert claim.verdict == verdict
    assert claim.numbers["modes_in_band"] == ([3] if freq[3] > 150 else [])
    assert claim.numbers["all_frequency_hz"] == list(np.asarray(freq, float))


def test_high_pair_in_the_sweeps():
    sigma = -np.outer(D, RATES)
    claim = high_pair_stable(nominal(-RATES), sweeps={"damping": sweep("d_scale", D, sigma)})
    (entry,) = claim.numbers["sweeps"]  # only the 185.2 Hz mode lies in 150-250 Hz
    assert entry["sweep"] == "damping" and entry["mode"] == 3
    assert entry["sigma_min"] == pytest.approx(-4 * RATES[3]) and entry["sigma_max"] == 0.0
    assert (entry["negative_points"], entry["points"]) == (len(D) - 1, len(D))  # σ = 0 at d = 0 is not negative


def test_settings_from_the_config_section():
    s = ClaimSettings.from_mapping({"nominal_model": "two-roller", "frequency_tolerance": 0.02, "high_pair_band_hz": [100, 300]})
    assert s.frequency_tolerance == 0.02 and s.high_pair_band_hz == (100.0, 300.0)
    assert s.significant_change == ClaimSettings().significant_change


def test_evaluate_claims_uses_the_configured_bands():
    damping = sweep("d_scale", D, -np.outer(D, RATES))
    bedding = sweep("kby_scale", K, np.tile(-RATES, (len(K), 1)))
    claims = evaluate_claims(damping, bedding, nominal(-RATES), {"high_pair_band_hz": [190.0, 210.0]})
    assert [c.number for c in claims] == [1, 2, 3, 4, 5]
    assert claims[4].verdict == NOT_REPRODUCED  # 185.2 Hz lies outside 190-210 Hz
    assert claims[4].reasons == ("no_mode_in_band",) and claims[4].numbers["band"] == (190.0, 210.0)
    for c in claims:
        assert c.verdict in VERDICTS
        assert c.reasons and set(c.reasons) <= set(REASONS[c.number])


def test_nonlinearity_of_sigma_in_the_damping():
    linear = damping_stabilises(sweep("d_scale", D, -np.outer(D, RATES)))
    curved = damping_stabilises(sweep("d_scale", D, -np.outer(D**2, RATES)))
    assert linear.numbers["nonlinearity"] < 1e-12
    assert curved.numbers["nonlinearity"] > 0.01


# -- validity of the cited points (issue 8) ----------------------------------------------------------

PREMISES = ["stick_zone_friction", "contact"]


def with_validity(ds: xr.Dataset, margin: np.ndarray) -> xr.Dataset:
    """``ds`` with ``premise_margin`` (points..., premise) and ``valid`` as the linear stage stores them."""
    dims = tuple(d for d in ds["growth_rate"].dims if d != "mode")
    margin = np.asarray(margin, float)
    out = ds.assign_coords(premise=("premise", PREMISES))
    out["premise_margin"] = ((*dims, "premise"), margin)
    out["valid"] = (dims, np.all(margin > 0, axis=-1).astype(np.int8))
    return out


def test_unstable_nominal_outside_the_valid_domain_is_not_reproduced():
    sigma = [-0.03, -0.018, +0.002, -0.025]  # unstable at 30.6 Hz: "reproduced" when the premises hold
    valid = unstable_mode_near_30hz(with_validity(nominal(sigma), [0.4, 0.9]))
    assert valid.verdict == REPRODUCED and valid.reasons == ("unstable_mode_in_band",)
    assert valid.numbers["valid_at_reference"] is True
    assert valid.numbers["min_margin_at_reference"] == pytest.approx(0.4)
    invalid = unstable_mode_near_30hz(with_validity(nominal(sigma), [-99.0, 0.9]))
    assert invalid.verdict == PARTLY
    assert invalid.reasons == ("unstable_mode_in_band", "instability_outside_valid_domain", "reference_outside_valid_domain")
    assert invalid.numbers["valid_at_reference"] is False
    assert invalid.numbers["min_margin_at_reference"] == pytest.approx(-99.0)
    assert invalid.numbers["failed_premises_at_reference"] == ["stick_zone_friction"]
    assert set(invalid.reasons) <= set(REASONS[4])


def test_datasets_without_validity_leave_the_verdicts_as_before():
    claim = unstable_mode_near_30hz(nominal([-0.03, -0.018, +0.002, -0.025]))
    assert claim.verdict == REPRODUCED
    assert claim.numbers["valid_at_reference"] is None and claim.numbers["failed_premises_at_reference"] == []


def test_unstable_sweep_points_are_split_by_validity():
    sigma = -np.outer(D, RATES)
    sigma[:3, 2] = 1e-3  # three unstable points, the first two outside the valid domain
    margin = np.ones((len(D), 2))
    margin[:2, 0] = -1.0
    ds = with_validity(sweep("d_scale", D, sigma), margin)
    claim = unstable_mode_near_30hz(nominal(-RATES), sweeps={"damping": ds})
    numbers = claim.numbers["sweeps"]["damping"]
    assert (numbers["unstable_points"], numbers["unstable_valid_points"], numbers["unstable_invalid_points"]) == (3, 1, 2)
    assert numbers["valid_points"] == len(D) - 2
    assert numbers["sigma_max_valid"] == pytest.approx(1e-3)
    d1 = damping_stabilises(ds)
    assert (d1.numbers["unstable_valid_points"], d1.numbers["unstable_invalid_points"]) == (1, 2)


def test_stiffness_claim_resting_on_an_invalid_instability_is_partly():
    sigma = np.tile(-RATES, (len(K), 1))
    sigma[:, 2] = -0.0124 + 0.005 * (K - 1.0)  # crosses zero at k = 3.48: "reproduced" when the premises hold
    margin = np.ones((len(K), 2))
    assert stiffness_destabilises(with_validity(sweep("kby_scale", K, sigma), margin)).verdict == REPRODUCED
    margin[K > 3.0, 0] = -0.5  # every unstable point breaks the friction limit
    claim = stiffness_destabilises(with_validity(sweep("kby_scale", K, sigma), margin))
    assert claim.verdict == PARTLY
    assert claim.reasons[-1] == "instability_outside_valid_domain" and "becomes_unstable" in claim.reasons
    assert claim.numbers["unstable_valid_points"] == 0
    assert claim.numbers["unstable_invalid_points"] == claim.numbers["unstable_points"] > 0
    assert claim.numbers["valid_at_reference"] is True
    assert set(claim.reasons) <= set(REASONS[3])


def test_reference_point_outside_the_valid_domain_is_said_but_does_not_cap_a_trend():
    margin = np.ones((len(D), 2))
    margin[:, 1] = -0.1  # contact lost everywhere
    damping = with_validity(sweep("d_scale", D, -np.outer(D, RATES)), margin)
    for claim in (damping_stabilises(damping), damping_barely_moves_frequencies(damping)):
        assert claim.verdict == REPRODUCED
        assert claim.reasons[-1] == "reference_outside_valid_domain"
        assert claim.numbers["failed_premises_at_reference"] == ["contact"]
    high = high_pair_stable(with_validity(nominal(-RATES), [1.0, -0.1]))
    assert high.verdict == REPRODUCED and high.reasons == ("every_mode_in_band_stable", "reference_outside_valid_domain")


def test_an_instability_is_judged_by_its_own_mode():
    """The point's ``valid`` fails through one mode (e.g. the ~185 Hz mode's quasi-stationary margin);
    an unstable 30 Hz mode that is valid itself still reproduces the claim."""
    sigma = [-0.03, -0.018, +0.002, -0.025]
    ds = with_validity(nominal(sigma), [0.5, -0.01])
    ds["mode_valid"] = (("mode",), np.array([1, 1, 1, 0], dtype=np.int8))
    claim = unstable_mode_near_30hz(ds)
    assert claim.verdict == REPRODUCED
    assert claim.reasons == ("unstable_mode_in_band", "reference_outside_valid_domain")
    assert claim.numbers["unstable_valid_modes"] == [2] and claim.numbers["mode_valid"] == [True, True, True, False]
    ds["mode_valid"] = (("mode",), np.array([1, 1, 0, 1], dtype=np.int8))  # now the unstable mode itself fails
    claim = unstable_mode_near_30hz(ds)
    assert claim.verdict == PARTLY and "instability_outside_valid_domain" in claim.reasons
    assert claim.numbers["unstable_valid_modes"] == []


def test_crossings_carry_the_validity_at_the_critical_value():
    ds = sweep("d_scale", D, -np.outer(D - 1.0, RATES))  # every mode crosses zero at d = 1
    ds["critical_value"] = (("mode",), np.ones(4))
    ds["critical_min_margin"] = (("mode",), np.array([0.3, -0.2, 0.3, 0.3]))
    claim = damping_stabilises(ds)
    assert [c["valid"] for c in claim.numbers["crossings"]] == [True, False, True, True]
    assert claim.numbers["crossings"][1]["min_margin"] == pytest.approx(-0.2)
    assert "crossing_outside_valid_domain" in claim.reasons


def _reversed(ds: xr.Dataset) -> xr.Dataset:
    axis = next(d for d in ds["growth_rate"].dims if d != "mode")
    return ds.isel({axis: slice(None, None, -1)})


def test_every_claim_is_invariant_under_reversing_the_sweeps():
    """Issue 11 item 1: `start: 4.0, stop: 0.0` (same points) gives the same verdicts, reasons and numbers."""
    d = np.linspace(0.0, 4.0, 17)
    k = np.linspace(0.5, 2.0, 9)
    rng = np.random.default_rng(11)
    damping = sweep("d_scale", d, -np.outer(d, [0.03, 0.01, 0.02, 0.05]) + 1e-3 * rng.standard_normal((17, 4)), ref=1.0)
    bedding = sweep("kby_scale", k, np.outer(k - 1.0, [0.02, -0.01, 0.04, -0.03]), ref=1.0)
    nom = nominal([-0.02, 0.01, -0.01, -0.03])
    forward = evaluate_claims(damping, bedding, nom)
    backward = evaluate_claims(_reversed(damping), _reversed(bedding), nom)
    assert [c.verdict for c in forward] == [c.verdict for c in backward]
    assert [c.reasons for c in forward] == [c.reasons for c in backward]
    for a, b in zip(forward, backward, strict=True):
        assert json.dumps(a.numbers, sort_keys=True, default=str) == json.dumps(b.numbers, sort_keys=True, default=str)
    assert forward[0].verdict != NOT_REPRODUCED  # a sweep that falls is judged the same, not flipped
    assert all(s < 0 for s in forward[0].numbers["slopes"])


@pytest.mark.parametrize("x", [np.array([1.0]), np.array([1.0, 1.0, 1.0])], ids=["num_1", "start_equals_stop"])
def test_degenerate_sweep_is_not_judged_from_a_rank_deficient_fit(x):
    ds = sweep("d_scale", x, -0.01 * np.ones((len(x), 2)))
    for claim in (damping_stabilises, damping_barely_moves_frequencies, stiffness_destabilises):
        with pytest.raises(ValueError, match="distinct value"):
            claim(ds)
