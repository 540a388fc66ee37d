"""Beyond the linear range: sticking points entering the nips, lift-off, envelopes, the linear limit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from calstudy.data.netcdf import check_cf
from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.integrator import stability_function
from calstudy.numerics.linearization import linearize
from calstudy.physics.models import get_model
from calstudy.studies.beyond import amplitude_study, classify_motion, thresholds

RATIOS = (1e-3, 0.3, 1.5, 10.0)


@pytest.fixture(scope="module")
def study():
    model = get_model("two-roller")
    p = model.parameters()
    result = amplitude_study(
        model, p, modes=[2, 3], amplitude_ratios=RATIOS, duration=0.1, steps_per_period=8, step_checks=1, impact_refinement=2
    )
    return model, p, result


def _trajectory(result, mode: int, ratio: float, variant: str = "reference"):
    for ds in result.trajectories:
        if ds.attrs["mode"] == mode and ds.attrs["variant"] == variant and ds.attrs["amplitude"] == pytest.approx(ratio * 130e-6):
            return ds
    raise LookupError((mode, ratio, variant))


def test_dataset_format(study) -> None:
    _, _, result = study
    ds = result.dataset
    check_cf(ds)
    assert ds["envelope"].dims == ("mode", "amplitude", "window", "dof")
    assert ds["first_stick_time"].dims == ("mode", "amplitude", "roller")
    np.testing.assert_allclose(ds["amplitude_ratio"].values, RATIOS)
    checked = np.isfinite(ds["envelope_step_change"].values)
    assert np.array_equal(checked, np.array([[False, False, False, True]] * 2))
    assert len(result.trajectories) == 2 * (len(RATIOS) + 1)
    for traj in result.trajectories:
        check_cf(traj)


def test_small_amplitude_end_is_linear(study) -> None:
    """σ from the smallest run = linear σ plus DOP853's known amplitude error ln|R(iωh)|/h (8 steps per 185 Hz period here)."""
    _, _, result = study
    ds = result.dataset.isel(amplitude=0)
    for i in range(2):
        fit, lin = float(ds["growth_rate_fit"][i]), float(ds["growth_rate_linear"][i])
        h = float(ds["time_step"][i])
        omega = 2 * math.pi * float(ds["frequency_linear_hz"][i])
        bias = math.log(abs(complex(stability_function(1j * omega * h)))) / h
        assert fit == pytest.approx(lin + bias, rel=1e-5)
        assert str(ds["motion"].values[i]).startswith("linear")
        assert np.all(np.isnan(ds["first_stick_time"].values[i])) and math.isnan(float(ds["first_lift_off_time"][i]))


def test_sticking_point_enters_at_the_slip_speed(study) -> None:
    """Mode 2 (lower roller sliding along x) at 10 (h1 - h0): the lower nip's sticking point enters when
    the roller's velocity along the paper reaches the slip speed slip2·v, as Eq. (18) says; then friction damps."""
    model, p, result = study
    ds = result.dataset.sel(mode=2)
    t_stick = float(ds["first_stick_time"].sel(roller="lower").isel(amplitude=3))
    assert math.isfinite(t_stick) and math.isnan(float(ds["first_stick_time"].sel(roller="upper").isel(amplitude=3)))
    assert np.all(np.isnan(ds["first_stick_time"].isel(amplitude=slice(0, 3)).values))  # 1.5 (h1-h0): below the slip speed
    traj = _trajectory(result, 2, 10.0)
    k = int(np.argmin(np.abs(traj["time"].values - t_stick)))
    # Eq. (18b): inside the nip iff -slip2 v < ẋ2 cos α0 - ẏ2 sin α0 < -slip2 v + (1 + slip2) v (1 - cos β_hat2)
    q, qd = traj["q"].values, traj["qdot"].values
    state = model.nip_state(p, q, qd)
    sa = state.sin_alpha0
    along = qd[:, 2] * np.sqrt(1 - sa**2) - qd[:, 3] * sa
    width = (1 + p.slip2) * p.v * (1 - np.sqrt(1 - (traj["s_hat"].values / p.r2) ** 2))
    low = -p.slip2 * p.v
    assert low < along[k] < low + width[k]
    assert np.all(along[:k] >= low + width[:k])  # never inside (or beyond) before
    assert traj["s_stick_fraction"].sel(roller="lower").values[k] == pytest.approx(
        float(np.sqrt(1 - ((p.v - along[k]) / ((1 + p.slip2) * p.v)) ** 2) * p.r2 / traj["s_hat"].values[k]), rel=1e-6
    )
    assert float(ds["envelope_ratio"].isel(amplitude=3)) < 0.9  # friction at the sticking point removes energy quickly
    lower = thresholds(model, p, eigenanalysis(linearize(model, p)), 2)["stick_lower"]
    assert 1.5 * 130e-6 < lower < 10 * 130e-6


def test_lift_off(study) -> None:
    """Mode 3 (the rollers against each other) loses the compression beyond its threshold; contact is h_min < h1."""
    _, p, result = study
    ds = result.dataset.sel(mode=3)
    lift = float(ds["threshold_lift_off"])
    assert 0.3 * 130e-6 < 0.5 * lift and 1.5 * 130e-6 > lift
    assert math.isnan(float(ds["first_lift_off_time"].isel(amplitude=1)))
    assert float(ds["contact_fraction_total"].isel(amplitude=1)) == 1.0
    assert math.isfinite(float(ds["first_lift_off_time"].isel(amplitude=2)))
    assert 0.2 < float(ds["contact_fraction_total"].isel(amplitude=2)) < 1.0
    traj = _trajectory(result, 3, 1.5)
    np.testing.assert_array_equal(traj["in_contact"].values == 1, traj["h_min"].values < p.h1)
    assert np.all(traj["nip_force"].values[traj["in_contact"].values == 0] == 0.0)
    assert np.max(ds["gap_max"].isel(amplitude=2).values[np.isfinite(ds["gap_max"].isel(amplitude=2).values)]) >= p.h1
    assert "lifted off" in str(ds["motion"].isel(amplitude=2).values)
    assert float(ds["time_step"].isel(amplitude=2)) == pytest.approx(0.5 * float(ds["time_step"].isel(amplitude=1)))


def test_lift_off_threshold_estimate() -> None:
    """The linear estimate of the lift-off amplitude brackets the simulated onset (0.7x: on the paper; 1.3x: off)."""
    model = get_model("single-slip")
    p = model.parameters()
    eig = eigenanalysis(linearize(model, p))
    lift = thresholds(model, p, eig, 1)["lift_off"]
    gap = p.h1 - p.h0
    res = amplitude_study(
        model,
        p,
        modes=[1],
        amplitude_ratios=[0.7 * lift / gap, 1.3 * lift / gap],
        duration=0.012,
        steps_per_period=8,
        step_checks=0,
        impact_refinement=1,
    )
    first = res.dataset["first_lift_off_time"].values[0]
    assert math.isnan(first[0]) and math.isfinite(first[1])


def test_classify_motion() -> None:
    assert classify_motion(0.99, 0.99, (-0.0124, 1e-4), -0.0124, False, False) == "linear: decays at the linear rate"
    words = classify_motion(0.5, 0.99, (-0.0124, 1e-4), -0.0124, True, False)
    assert words.startswith("falls short of the linear prediction (size ×0.5 ")
    assert "then decays at the linear rate" in words and "sticking point" in words
    assert "constant size" in classify_motion(1.0, 0.5, (0.0, 1e-3), -1.0, False, True)
    assert classify_motion(3.0, 1.0, (2.0, 0.01), 0.5, False, False).endswith("then grows")
    assert "not told apart" in classify_motion(1.0, 0.99, (0.0, 1.0), -0.0124, False, True)


def test_bad_input() -> None:
    model = get_model("two-roller")
    p = model.parameters()
    with pytest.raises(ValueError, match="must increase"):
        amplitude_study(model, p, modes=[2], amplitude_ratios=[1.0, 0.1])
    with pytest.raises(ValueError, match="mode = 7"):
        amplitude_study(model, p, modes=[7])
    with pytest.raises(ValueError, match="duration"):
        amplitude_study(model, p, modes=[2], duration=-1.0)


def test_short_run_round_trips_through_netcdf(tmp_path) -> None:
    """Shorter than a period of mode 2: rates and fits that cannot be resolved are NaN, and the dataset is writable."""
    from calstudy.data.netcdf import read_dataset, write_dataset

    model = get_model("two-roller")
    result = amplitude_study(
        model, model.parameters(), modes=[2, 3], amplitude_ratios=[1e-3, 2.0], duration=0.03, steps_per_period=8, step_checks=1
    )
    ds = result.dataset
    assert math.isnan(float(ds["growth_rate_fit"].sel(mode=2).isel(amplitude=0)))  # < 2 periods of 30.6 Hz
    assert math.isfinite(float(ds["growth_rate_fit"].sel(mode=3).isel(amplitude=0)))
    back = read_dataset(write_dataset(ds, tmp_path / "beyond.nc", config_hash="t", history="t"))
    assert list(back["motion"].values.ravel()) == list(ds["motion"].values.ravel())
    np.testing.assert_array_equal(back["first_lift_off_time"].values, ds["first_lift_off_time"].values)


def test_premise_failures_per_run_match_the_trajectories(study) -> None:
    """Each run's premise record is the first time a directly evaluated margin is not positive; past
    lift-off the contact premise fails no later than the rollers leave the paper."""
    from calstudy.physics.premises import premises

    model, p, result = study
    ds = result.dataset
    assert ds["premises_hold"].dims == ("mode", "amplitude") and ds["failed_premises"].dims == ("mode", "amplitude")
    for mode in ds["mode"].values:
        for ratio in RATIOS:
            traj = _trajectory(result, int(mode), ratio)
            f = float(ds["frequency_linear_hz"].sel(mode=mode))
            checks = premises(model, p, traj["q"].values, traj["qdot"].values, frequencies_hz=np.array([f]))
            fails = np.stack([np.broadcast_to(~(np.asarray(c.margin) > 0), traj["time"].shape) for c in checks.values()])
            any_time = np.any(fails, axis=0)
            row = ds.sel(mode=mode).isel(amplitude=RATIOS.index(ratio))
            assert int(row["premises_hold"]) == int(not np.any(any_time))
            if np.any(any_time):
                assert float(row["first_premise_failure_s"]) == float(traj["time"].values[np.argmax(any_time)])
                failed = {n for n, f_ in zip(checks, np.any(fails, axis=1), strict=True) if f_}
                assert set(str(row["failed_premises"].values).split(",")) == failed
            else:
                assert np.isnan(float(row["first_premise_failure_s"])) and str(row["failed_premises"].values) == ""
            lift = float(row["first_lift_off_time"])
            if math.isfinite(lift):
                assert "contact" in str(row["failed_premises"].values).split(",")
                assert float(row["first_premise_failure_s"]) <= lift
    # the linear end keeps the steady state's validity (the state hardly moves)
    for mode in ds["mode"].values:
        f = np.array([float(ds["frequency_linear_hz"].sel(mode=mode))])
        steady = all(float(c.margin) > 0 for c in premises(model, p, frequencies_hz=f).values())
        assert int(ds["premises_hold"].sel(mode=mode).isel(amplitude=0)) == int(steady)
