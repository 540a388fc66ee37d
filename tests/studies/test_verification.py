"""Nonlinear verification of the linear eigenvalues: the table, its criteria, batching, the amplitude criterion."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from calstudy.data.netcdf import check_cf, read_dataset, write_dataset
from calstudy.physics.models import get_model
from calstudy.studies.verification import AMPLITUDE_RATIO, COLUMNS, table_records, verify

CONTRACT = (
    "model",
    "case",
    "mode",
    "frequency_linear_hz",
    "frequency_nonlinear_hz",
    "growth_rate_linear",
    "growth_rate_nonlinear",
    "growth_rate_uncertainty",
)


@pytest.fixture(scope="module")
def nominal():
    model = get_model("two-roller")
    return verify(model, {"nominal": model.parameters()}, periods=6)


def test_two_roller_nominal_meets_every_target(nominal) -> None:
    table = nominal.table
    check_cf(table)
    assert table.sizes["row"] == 4
    for key in ("frequency_pass", "growth_rate_pass", "uncertainty_pass", "step_converged", "amplitude_linear"):
        assert np.all(table[key].values == 1), key
    assert np.all(table["growth_rate_judged_absolutely"].values == 0)
    sigma_lin = table["growth_rate_linear"].values
    np.testing.assert_allclose(table["growth_rate_nonlinear"].values, sigma_lin, rtol=1e-5)  # far inside 0.5 %
    assert np.all(sigma_lin < 0)  # Table 1 is stable
    np.testing.assert_allclose(table["frequency_linear_hz"].values, [17.21, 27.42, 30.58, 185.2], rtol=1e-3)
    assert np.all(table["growth_rate_uncertainty"].values < 5e-4 * np.abs(sigma_lin))


def test_trajectories_behind_the_rows(nominal) -> None:
    assert len(nominal.trajectories) == 12 == len(nominal.fits)
    variants = sorted({ds.attrs["variant"] for ds in nominal.trajectories})
    assert variants == ["half-amplitude", "half-step", "reference"]
    ids = [ds.attrs["run_id"] for ds in nominal.trajectories]
    assert len(set(ids)) == 12
    for ds in nominal.trajectories:
        check_cf(ds)
    ref = [ds for ds in nominal.trajectories if ds.attrs["variant"] == "reference"]
    gap = 130e-6
    for ds in ref:
        assert ds.attrs["amplitude"] == pytest.approx(AMPLITUDE_RATIO * gap)
        assert np.max(np.abs(ds["q"].values[0])) == pytest.approx(AMPLITUDE_RATIO * gap)
    half = [ds for ds in nominal.trajectories if ds.attrs["variant"] == "half-step"]
    for ds_h, ds_r in zip(half, ref, strict=True):
        assert ds_h.attrs["time_step"] == pytest.approx(0.5 * ds_r.attrs["time_step"])
        assert ds_h["time"].values[-1] == pytest.approx(0.5 * ds_r["time"].values[-1])


def test_table_round_trips_through_csv_and_netcdf(nominal, tmp_path) -> None:
    records = table_records(nominal.table)
    assert list(records[0]) == list(COLUMNS)
    assert set(CONTRACT) <= set(COLUMNS)
    path = tmp_path / "verification.csv"
    with path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(COLUMNS))
        writer.writeheader()
        writer.writerows(records)
    with path.open() as fh:
        back = list(csv.DictReader(fh))
    assert [row["model"] for row in back] == ["two-roller"] * 4
    assert float(back[2]["growth_rate_nonlinear"]) == pytest.approx(records[2]["growth_rate_nonlinear"], rel=1e-15)
    nc = write_dataset(nominal.table, tmp_path / "verification.nc", config_hash="test", history="test")
    ds = read_dataset(nc)
    np.testing.assert_array_equal(ds["growth_rate_nonlinear"].values, nominal.table["growth_rate_nonlinear"].values)
    assert list(ds["case"].values) == ["nominal"] * 4


def test_undamped_single_roller_is_judged_absolutely() -> None:
    """σ_lin = 0 exactly (no damping, Eq. (10)): no relative difference, |σ_nl| <= 3 u, and u is tiny."""
    model = get_model("single-slip")
    result = verify(model, {"nominal": model.parameters(), "damped": model.parameters(dx=400.0, dy=400.0)}, periods=6)
    t = result.table
    undamped = t["case"].values == "nominal"
    assert np.all(t["growth_rate_linear"].values[undamped] == 0.0)
    assert np.all(t["growth_rate_judged_absolutely"].values == undamped.astype(int))
    assert np.all(np.isnan(t["growth_rate_relative_difference"].values[undamped]))
    assert np.all(t["growth_rate_pass"].values == 1) and np.all(t["frequency_pass"].values == 1)
    assert np.all(np.abs(t["growth_rate_nonlinear"].values[undamped]) < 1e-7)
    assert "3 x uncertainty" in t.attrs["absolute_judgement"]
    # damped: bearing damping d/(2m) = 400/(2·6447) per direction
    np.testing.assert_allclose(t["growth_rate_nonlinear"].values[~undamped], -400 / (2 * 6447.0), rtol=1e-6)


def test_batched_cases_equal_separate_runs() -> None:
    model = get_model("two-roller")
    cases = {"nominal": model.parameters(), "stiff": model.parameters(kby=1.5 * 8.5e11)}
    together = verify(model, cases, modes=[3], periods=4).table
    for i, (name, p) in enumerate(cases.items()):
        alone = verify(model, {name: p}, modes=[3], periods=4).table
        for key in ("growth_rate_nonlinear", "frequency_nonlinear_hz", "growth_rate_linear"):
            assert together[key].values[i] == pytest.approx(alone[key].values[0], rel=1e-9)
    assert together["growth_rate_linear"].values[1] != pytest.approx(together["growth_rate_linear"].values[0], rel=1e-3)


def test_amplitude_criterion() -> None:
    """At 1e-3 (h1 - h0) the response is linear; the nonlinear frequency shift grows like A² from there to 1e-1.

    The stated criterion: halving the amplitude changes σ by less than 3 combined
    uncertainties. Far above it the verification fails (frequency shift > 0.01 %).
    """
    model = get_model("two-roller")
    p = model.parameters()
    shifts = {}
    for ratio in (AMPLITUDE_RATIO, 3e-2, 1e-1):
        row = table_records(verify(model, {"n": p}, modes=[3], periods=6, amplitude_ratio=ratio).table)[0]
        shifts[ratio] = row["frequency_relative_difference"]
        if ratio == AMPLITUDE_RATIO:
            assert row["amplitude_linear"] == 1 and row["growth_rate_pass"] == 1 and row["frequency_pass"] == 1
            assert abs(row["growth_rate_amplitude_change"]) < 1e-6 * abs(row["growth_rate_linear"])
        if ratio == 1e-1:
            assert row["frequency_pass"] == 0 and row["uncertainty_pass"] == 0
    assert shifts[1e-1] / shifts[3e-2] == pytest.approx((1e-1 / 3e-2) ** 2, rel=0.1)
    assert shifts[AMPLITUDE_RATIO] / shifts[3e-2] == pytest.approx((AMPLITUDE_RATIO / 3e-2) ** 2, rel=0.2)
    assert abs(shifts[AMPLITUDE_RATIO]) < 1e-6


def test_non_oscillatory_mode_is_skipped() -> None:
    """A sticking point inside the upper nip: f_d overdamps the x1 mode (real eigenvalues), which has no frequency."""
    model = get_model("two-roller")
    result = verify(model, {"sticking": model.parameters(slip1=1e-4)}, modes=[0, 3], periods=4)
    assert result.table.attrs["skipped_modes"] == "sticking:0"
    assert list(result.table["mode"].values) == [3]
    assert result.table["growth_rate_pass"].values[0] == 1


def test_bad_input() -> None:
    model = get_model("single-stick")
    with pytest.raises(ValueError, match="mode = 5"):
        verify(model, {"n": model.parameters()}, modes=[5])
    with pytest.raises(ValueError, match="cases"):
        verify(model, {})
    with pytest.raises(ValueError, match="periods = 2"):
        verify(model, {"n": model.parameters()}, periods=2)
    with pytest.raises(ValueError, match="single parameter point"):
        verify(model, {"n": model.parameters(kby=np.array([1e12, 2e12]))})


def test_refinement_lengthens_runs_that_miss_the_uncertainty_target() -> None:
    """A weakly damped 212 Hz nip mode over 4 periods cannot resolve σ to 0.05 %; one refinement,
    lengthened by the T^(-1/2) law, does — and the growth rate still agrees with the linear one."""
    from calstudy.physics.models import get_model
    from calstudy.studies.verification import UNCERTAINTY_TARGET, verify

    model = get_model("single-slip")
    case = {"weak": model.parameters(dx=10.0, dy=10.0)}
    short = verify(model, case, [1], periods=4, refinements=0).table
    assert int(short["uncertainty_pass"][0]) == 0
    refined = verify(model, case, [1], periods=4, refinements=1).table
    assert int(refined["periods"][0]) > 4 * 4
    assert float(refined["growth_rate_relative_uncertainty"][0]) <= UNCERTAINTY_TARGET
    assert int(refined["uncertainty_pass"][0]) == 1 and int(refined["growth_rate_pass"][0]) == 1


def test_rows_say_whether_the_premises_hold_along_the_reference_run(nominal) -> None:
    """Each row's premise columns are those of its reference trajectory, evaluated directly (the
    quasi-stationary premise with the row's linear frequency)."""
    from calstudy.physics.premises import premises

    model = get_model("two-roller")
    p = model.parameters()
    table = nominal.table
    assert list(COLUMNS)[-3:] == ["premises_hold", "first_premise_failure_s", "failed_premises"]
    assert table["premises_hold"].dtype == np.int8
    for row in range(table.sizes["row"]):
        mode = int(table["mode"].values[row])
        (ref,) = [t for t in nominal.trajectories if t.attrs["mode"] == mode and t.attrs["variant"] == "reference"]
        f = float(table["frequency_linear_hz"].values[row])
        checks = premises(model, p, ref["q"].values, ref["qdot"].values, frequencies_hz=np.array([f]))
        fails = np.stack([np.broadcast_to(~(np.asarray(c.margin) > 0), ref["time"].shape) for c in checks.values()])
        any_time = np.any(fails, axis=0)
        assert int(table["premises_hold"].values[row]) == int(not np.any(any_time))
        failed = [name for name, f_ in zip(checks, np.any(fails, axis=1), strict=True) if f_]
        assert str(table["failed_premises"].values[row]) == ",".join(failed)
        if np.any(any_time):
            assert table["first_premise_failure_s"].values[row] == ref["time"].values[np.argmax(any_time)]
        else:
            assert np.isnan(table["first_premise_failure_s"].values[row])


def test_split_jobs_give_the_table_and_trajectories_of_one_run(tmp_path) -> None:
    """The workflow's jobs (two batches, a refinement round's two slots, the merge) write the same
    table and trajectory files as step ``verify`` in one process, value for value (issue 12)."""
    from calstudy.pipeline import verification_jobs as step
    from calstudy.pipeline.provenance import Provenance
    from calstudy.pipeline.verification_batches import SLOTS

    # the weakly damped 212 Hz mode misses its uncertainty target over 4 periods: a refinement round runs
    cases = {"weak": {"dx": 10.0, "dy": 10.0}, "nominal": {}, "stiff": {"dx": 10.0, "dy": 10.0, "kby": 1.2e12}}
    settings = dict(model="single-slip", cases=cases, periods=4, refinements=1, recordings=False)
    prov = Provenance("", "test")
    step.verify_whole(**settings, output=str(tmp_path / "one.nc"), trajectories=str(tmp_path / "one"), provenance=prov)
    tables, parts = [], []
    for i in range(2):
        tables.append(str(tmp_path / f"batch{i}.nc"))
        parts.append(str(tmp_path / f"batch{i}"))
        step.run_batch(**settings, index=i, count=2, output=tables[-1], trajectories=parts[-1], provenance=prov)
    slots = [str(tmp_path / f"round1_slot{s}") for s in range(len(SLOTS))]
    for s, folder in enumerate(slots):
        step.run_refinement(**settings, round_index=1, slot=s, tables=tables, earlier=[], trajectories=folder, provenance=prov)
    assert all(any(Path(f).iterdir()) for f in slots)  # both slots had runs to do
    step.merge(
        **settings,
        tables=tables,
        parts=parts,
        rounds=[slots],
        output=str(tmp_path / "split.nc"),
        trajectories=str(tmp_path / "split"),
        provenance=prov,
    )
    one, split = read_dataset(tmp_path / "one.nc"), read_dataset(tmp_path / "split.nc")
    assert int(one["periods"].max()) > 4 * 4  # refined
    assert set(one.variables) == set(split.variables)

    def same(a, b) -> bool:
        return all(np.array_equal(a[v].values, b[v].values, equal_nan=a[v].dtype.kind == "f") for v in a.variables)

    assert same(one, split)
    volatile = ("wall_time_s", "trajectories", "history")
    kept = [{k: v for k, v in t.attrs.items() if k not in volatile} for t in (one, split)]
    assert kept[0] == kept[1]
    files = sorted(p.name for p in (tmp_path / "one").iterdir())
    assert files == sorted(p.name for p in (tmp_path / "split").iterdir()) and len(files) == 3 * 2 * len(cases)
    for name in files:
        a, b = read_dataset(tmp_path / "one" / name), read_dataset(tmp_path / "split" / name)
        assert same(a, b), name


def test_batches_are_contiguous_and_cover_every_case() -> None:
    from calstudy.pipeline.verification_batches import BATCH_CASES, batch_cases, batch_count

    names = [f"c{i}" for i in range(18)]
    count = batch_count(names)
    assert count == -(-18 // BATCH_CASES)
    parts = [batch_cases(names, i, count) for i in range(count)]
    assert [n for part in parts for n in part] == names and max(map(len, parts)) - min(map(len, parts)) <= 1
    assert batch_count(["one"]) == 1
    with pytest.raises(ValueError, match="index = 2"):
        batch_cases(names, 2, 2)


def test_the_integrators_unchecked_calls_give_the_checked_calls_numbers() -> None:
    from calstudy.numerics.integrator import EquationsOfMotion, integrate_fixed_step

    model = get_model("two-roller")
    points = model.parameters(d1x=np.array([300.0, 400.0, 500.0]))
    z0 = np.random.default_rng(7).normal(scale=1e-7, size=(3, 8))
    rhs = EquationsOfMotion(model, points)
    fast = rhs.for_rows(3)
    assert fast is not rhs  # the faithful model takes the compiled route
    np.testing.assert_array_equal(fast(z0), rhs(z0))
    assert (rhs.evaluations, rhs.states) == (2, 6)
    with pytest.raises(ValueError, match="rows = 2"):
        rhs.for_rows(2)
    # the integrator's loop (unchecked calls) against the same loop through the checked call, bit for bit
    h = np.array([2e-4, 1e-4, 5e-5])
    checked = EquationsOfMotion(model, points)
    np.testing.assert_array_equal(integrate_fixed_step(rhs, z0, h, 30), integrate_fixed_step(lambda z: checked(z), z0, h, 30))
    assert rhs.evaluations - 2 == checked.evaluations == 30 * 12 and rhs.states - 6 == checked.states
