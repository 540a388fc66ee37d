"""The trajectory format: what a trajectory dataset holds, its check, and what its ``variant`` says about the run.

A trajectory dataset is one simulated run (written by :mod:`calstudy.studies.simulation`, the
schema's kind ``trajectory``, :data:`calstudy.data.schema.DATASETS`): the variables of
:data:`TRAJECTORY_VARIABLES` over ``time`` (strictly increasing), ``dof`` and ``roller``
(:data:`ROLLERS`, :data:`DOFS`: one roller or two), and the attributes of :data:`TRAJECTORY_ATTRS`.
Whoever reads a trajectory sample by sample (the Rerun recordings,
:mod:`calstudy.presentation.recording`) checks it first with :func:`check_trajectory`, which names
the offending item (:class:`TrajectoryFormatError`).

The optional attribute ``variant`` is the run's role in a convergence check: ``reference``,
``half-amplitude`` or ``half-step`` (:func:`variant`, :func:`is_check_run`).

>>> import numpy as np, xarray as xr
>>> ds = xr.Dataset(attrs={"model": "two-roller", "case": "nominal", "mode": 2})
>>> try:
...     check_trajectory(ds)
... except TrajectoryFormatError as exc:
...     print(exc)
trajectory has no variable 'q' (expected dims ('time', 'dof'))
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from calstudy.data.schema import DATASETS, DatasetFormatError

__all__ = [
    "DOFS",
    "ROLLERS",
    "TRAJECTORY_ATTRS",
    "TRAJECTORY_VARIABLES",
    "TrajectoryFormatError",
    "check_trajectory",
    "is_check_run",
    "variant",
]

#: Variables a trajectory dataset must hold and their dimensions (as the schema declares them for the kind
#: ``trajectory``; the premise margins it declares too are not required here).
TRAJECTORY_VARIABLES: dict[str, tuple[str, ...]] = {
    name: DATASETS["trajectory"][name].dims
    for name in ("q", "qdot", "nip_force", "s_stick_fraction", "in_contact", "h_min", "s_hat")
}
#: Attributes a trajectory dataset must hold.
TRAJECTORY_ATTRS = ("model", "case", "mode", "parameters")
#: The ``dof`` coordinate, by the number of rollers.
DOFS = {1: ("x", "y"), 2: ("x1", "y1", "x2", "y2")}
#: The ``roller`` coordinate, by the number of rollers.
ROLLERS = {1: ("roller",), 2: ("upper", "lower")}


class TrajectoryFormatError(DatasetFormatError):
    """A dataset that is not a trajectory dataset; the message names the offending item."""


def check_trajectory(trajectory: xr.Dataset) -> None:
    """Check the trajectory format (variables, dimensions, coordinates, attributes, finite times).

    Raises
    ------
    TrajectoryFormatError
        Naming the missing or malformed variable, coordinate or attribute.
    """
    for name, dims in TRAJECTORY_VARIABLES.items():
        if name not in trajectory.data_vars:
            raise TrajectoryFormatError(f"trajectory has no variable {name!r} (expected dims {dims})")
        if set(trajectory[name].dims) != set(dims):
            raise TrajectoryFormatError(f"trajectory variable {name!r} has dims {trajectory[name].dims}, expected {dims}")
    for name in TRAJECTORY_ATTRS:
        try:
            trajectory.calstudy.attr(name)
        except DatasetFormatError as exc:
            raise TrajectoryFormatError(f"trajectory: {exc}") from None
    rollers = tuple(str(r) for r in trajectory["roller"].values)
    k = len(rollers)
    if k not in ROLLERS or rollers != ROLLERS[k]:
        raise TrajectoryFormatError(
            f"trajectory coordinate 'roller' = {list(rollers)}: expected ['roller'] or ['upper', 'lower']"
        )
    dofs = tuple(str(d) for d in trajectory["dof"].values)
    if dofs != DOFS[k]:
        raise TrajectoryFormatError(
            f"trajectory coordinate 'dof' = {list(dofs)}: expected {list(DOFS[k])} for rollers {rollers}"
        )
    t = np.asarray(trajectory["time"].values, dtype=float)
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise TrajectoryFormatError(
            "trajectory coordinate 'time' must be finite and strictly increasing, with at least one value"
        )
    for name in ("q", "qdot"):
        if not np.all(np.isfinite(trajectory[name].values)):
            raise TrajectoryFormatError(f"trajectory variable {name!r} has non-finite values")


def variant(trajectory: xr.Dataset) -> str:
    """The run's ``variant`` attribute; ``"reference"`` without one."""
    return str(trajectory.calstudy.get("variant", "reference"))


def is_check_run(trajectory: xr.Dataset) -> bool:
    """Whether a trajectory is a convergence-check run: its ``variant`` attribute is there and not ``reference``.

    The verification and the beyond-linear study label their runs ``reference``, ``half-amplitude``
    or ``half-step`` (:mod:`calstudy.studies.verification`, :mod:`calstudy.studies.beyond`); a run
    without the attribute (any other trajectory) counts as a reference run.

    >>> import xarray as xr
    >>> ds = xr.Dataset(attrs={"model": "two-roller", "case": "nominal", "mode": 2})
    >>> is_check_run(ds), is_check_run(ds.assign_attrs(variant="reference")), is_check_run(ds.assign_attrs(variant="half-step"))
    (False, False, True)
    """
    return variant(trajectory) != "reference"
