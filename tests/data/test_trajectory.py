"""Tests of calstudy.data.trajectory: the trajectory format, checked on the producer's datasets, and the run's role."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from calstudy.data.schema import DATASETS, DatasetFormatError
from calstudy.data.trajectory import (
    DOFS,
    ROLLERS,
    TRAJECTORY_ATTRS,
    TRAJECTORY_VARIABLES,
    TrajectoryFormatError,
    check_trajectory,
    is_check_run,
    variant,
)


@pytest.fixture(scope="module", params=["two-roller", "single-slip"])
def simulated(request) -> xr.Dataset:
    """A short run in the producer's own format (calstudy.studies.simulation)."""
    from calstudy.numerics.eigen import eigenanalysis
    from calstudy.numerics.linearization import linearize
    from calstudy.physics.models import get_model
    from calstudy.studies.simulation import modal_run, simulate

    model = get_model(request.param)
    p = model.parameters()
    (ds,) = simulate(model, [modal_run(model, p, eigenanalysis(linearize(model, p)), mode=0, amplitude=1e-6, case="nominal")],
                     n_steps=10)
    return ds


def test_the_producers_trajectories_pass_the_check(simulated):
    check_trajectory(simulated)
    k = simulated.sizes["roller"]
    assert tuple(simulated["roller"].values) == ROLLERS[k] and tuple(simulated["dof"].values) == DOFS[k]
    assert set(TRAJECTORY_ATTRS) <= set(simulated.attrs)


def test_the_required_variables_are_the_schemas_trajectory_variables():
    declared = DATASETS["trajectory"]
    assert all(declared[name].dims == dims for name, dims in TRAJECTORY_VARIABLES.items())
    assert set(TRAJECTORY_VARIABLES) < set(declared)  # the premise margins are not required


@pytest.mark.parametrize(
    ("edit", "named"),
    [
        (lambda ds: ds.drop_vars("nip_force"), "'nip_force'"),
        (lambda ds: ds.assign(h_min=ds["q"]), "'h_min'"),
        (lambda ds: ds.assign_attrs(parameters="{not json"), "parameters"),
        (lambda ds: ds.drop_attrs(deep=False), "model"),
        (lambda ds: ds.assign_coords(roller=[f"r{i}" for i in range(ds.sizes["roller"])]), "roller"),
        (lambda ds: ds.assign_coords(dof=[f"d{i}" for i in range(ds.sizes["dof"])]), "dof"),
        (lambda ds: ds.isel(time=[1, 0, 2]), "time"),
        (lambda ds: ds.isel(time=slice(0, 0)), "time"),
        (lambda ds: ds.assign(qdot=ds["qdot"].where(ds["time"] < ds["time"][3])), "'qdot'"),
    ],
)
def test_a_malformed_trajectory_is_refused_by_name(simulated, edit, named):
    with pytest.raises(TrajectoryFormatError, match=named) as info:
        check_trajectory(edit(simulated))
    assert isinstance(info.value, DatasetFormatError)


def test_check_run_role_from_the_variant_attribute():
    ds = xr.Dataset(attrs={"model": "two-roller", "case": "nominal", "mode": 2})
    assert variant(ds) == "reference" and not is_check_run(ds)
    assert not is_check_run(ds.assign_attrs(variant="reference"))
    assert [is_check_run(ds.assign_attrs(variant=v)) for v in ("half-amplitude", "half-step")] == [True, True]
    assert variant(ds.assign_attrs(variant="half-step")) == "half-step"


def test_non_finite_times_are_refused(simulated):
    t = simulated["time"].values.copy()
    t[-1] = np.inf
    with pytest.raises(TrajectoryFormatError, match="time"):
        check_trajectory(simulated.assign_coords(time=t))
