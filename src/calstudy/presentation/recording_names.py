"""What a recording is called: its name, its id, and the file name of a check run's reference recording.

A recording's name is the run, ``<model>/<case>/<mode>[/<variant>]`` (:func:`run_name`; the viewer lists
it); its id is a UUID derived from that name (:func:`recording_id`), so that a re-run is the same
recording to the viewer and two different runs never share one. A check run's recording names the
file of its reference run's recording, which holds the animation (:func:`reference_recording`).
"""

from __future__ import annotations

import uuid

import xarray as xr

from calstudy.data.trajectory import variant

__all__ = ["recording_id", "reference_recording", "run_name"]

_UUID_NAMESPACE = uuid.UUID("6f1c3d2a-9b7e-5c4f-8a1d-2e3b4c5d6e7f")


def run_name(trajectory: xr.Dataset) -> str:
    """The recording's name: ``<model>/<case>/<mode>``, and ``/<variant>`` for a non-reference run.

    >>> import xarray as xr
    >>> ds = xr.Dataset(attrs={"model": "two-roller", "case": "nominal", "mode": 2})
    >>> run_name(ds), run_name(ds.assign_attrs(variant="half-step"))
    ('two-roller/nominal/2', 'two-roller/nominal/2/half-step')
    """
    c = trajectory.calstudy
    name = f"{c.model}/{c.case}/{c.attr('mode')}"
    role = variant(trajectory)
    return name if role == "reference" else f"{name}/{role}"


def reference_recording(trajectory: xr.Dataset) -> str:
    """File name of the reference run's recording for a check run (the same folder), from its ``run_id``.

    The pipeline names a run's files ``<run_id>.nc`` and ``<run_id>.rrd``, and a check run's
    ``run_id`` is its reference run's with the last part ``__reference`` replaced by
    ``__<variant>`` (``calstudy.studies.verification.run_id``, ``calstudy.studies.beyond``).
    Without a ``run_id`` ending that way: the reference run named by model, case and mode.

    >>> import xarray as xr
    >>> ds = xr.Dataset(attrs={"model": "m", "case": "c", "mode": 1, "variant": "half-step", "run_id": "m__c__mode1__half-step"})
    >>> reference_recording(ds), reference_recording(ds.drop_attrs())
    ('m__c__mode1__reference.rrd', '')
    """
    role = str(trajectory.attrs.get("variant", "reference"))
    run = str(trajectory.attrs.get("run_id", ""))
    if run.endswith(f"__{role}"):
        return f"{run[: -len(role)]}reference.rrd"
    if {"model", "case", "mode"} <= set(trajectory.attrs):
        a = trajectory.attrs
        return f"the reference run of {a['model']}/{a['case']}/{a['mode']}"
    return ""


def recording_id(trajectory: xr.Dataset) -> str:
    """Deterministic recording id from the trajectory's ``model``, ``case`` and ``mode``.

    The same run always gets the same id, so the viewer shows a re-run as the
    same recording. A ``variant`` attribute other than ``"reference"`` (e.g.
    the half-step run of a convergence check, :mod:`calstudy.studies.simulation`) is
    part of the key, so that two different runs never share an id.

    >>> import xarray as xr
    >>> ds = xr.Dataset(attrs={"model": "two-roller", "case": "nominal", "mode": 2})
    >>> recording_id(ds) == recording_id(ds.assign_attrs(variant="reference")) != recording_id(ds.assign_attrs(mode=1))
    True
    """
    return str(uuid.uuid5(_UUID_NAMESPACE, run_name(trajectory)))
