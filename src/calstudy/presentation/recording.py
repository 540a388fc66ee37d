"""Rerun recordings (``.rrd``) of simulated trajectories, with an embedded layout.

Opening a recording
-------------------
Each simulation run has one file ``….rrd``. Open it offline with the Rerun
viewer that comes with calstudy (``rerun-sdk``, pinned: a file is read by the
viewer version that wrote it and the next one; the version is stated in the
file)::

    rerun results/…/run.rrd
    rerun --web-viewer --bind 127.0.0.1 results/…/run.rrd   # no display: open the printed URL

(The viewer asks to collect anonymous usage data; ``rerun analytics disable``
switches that off, and it is skipped when ``CI`` is set.)

The layout is stored in the file: 2D views on the left, time series on the
right, timeline ``sim_time`` (simulation time, s; playback slowed down 20×
so the 17–30 Hz vibrations can be followed by eye).

* **rollers** — both rollers as circles at true size, their centres moved
  by the displacements *multiplied by the exaggeration factor E* stated in
  the view's title and in the recording's properties: a drawn centre displacement of
  E µm is a true displacement of 1 µm. By default E draws the largest centre
  displacement of the run as 5 % of the smaller radius (rounded down to two
  digits). Grey: the steady state; thin lines: the path of each centre over
  the whole run (the mode shape's orbit); red: the line of centres; the
  paper is drawn as its mid-plane.
* **nip** — the nip at true geometry (true displacements, no exaggeration of
  the motion) with heights stretched by the thickness scale in its title:
  the paper enters from the left with thickness h1, is compressed between
  the roller surfaces over the nip length s_hat (~7 mm), leaves with h_min;
  red marks: nip entry and narrowest point; dots: each roller's sticking
  point (vanishing relative velocity). Lift-off and the travel of the
  sticking points show here; micrometre motions show in the rollers view
  and the time series. (One view cannot do both: the rollers are ~0.4 m,
  the nip ~7 mm × tens of µm.)
* **time series** — displacements q and velocities q̇ per degree of freedom
  (m, m/s; x along the paper's travel, each roller's y away from the paper,
  from the prestressed steady state); the generalised nip forces Q(q, q̇)
  (N, total including the steady part; one degree of freedom at a time, so
  the small dynamic part is visible: the legend switches to another); the regime: sticking-point position
  s_stick/s_hat per roller (0: driven by the paper over the whole nip,
  1: drives it over the whole nip, between: sticking point inside the nip;
  absent for the sticking models) and contact (1 pressed, 0 lifted off);
  the nip geometry h_min and s_hat (one at a time, as the forces).

Run (the recording's name, ``<model>/<case>/<mode>[/<variant>]``), amplitude, integrator, time
step, coordinates, exaggeration, calstudy version: the recording's properties (``calstudy``; the
viewer shows them when the recording is selected, the rerun-sdk version as "Source RRD version").

A convergence-check run (``variant`` ``half-amplitude`` or ``half-step``, :func:`is_check_run`) gets a
*check recording*: the state q, q̇ (what the check's growth-rate fit reads) and the regime (the
premises along the run: sticking points, contact), decimated as in the full recording, in one
column of those three views (the first one's title names the reference run's recording),
properties naming the variant and the reference recording (:func:`reference_recording`); no 2D
entity or view — its animation cannot be told from its reference run's, whose recording holds it —
and no nip forces or nip geometry, which follow from the state through the model (the NetCDF
trajectory keeps them at every sample; ``docs/recordings.md``).

What is stored, and how exactly
-------------------------------
Entities: ``q``, ``qdot``, ``nip_force`` (one series per degree of freedom),
``regime/s_stick_fraction/<roller>`` (at the times the
quantity exists only: absent while a roller is lifted off, and for the sticking
models), ``regime/in_contact`` (where it changes, and at the end: a step line),
``nip_geometry`` (series h_min, s_hat); 2D: ``rollers/steady`` (circles
and paper), ``rollers/circles`` (moving circles and the line of centres),
``rollers/orbit``, ``nip/lines`` (per frame: paper outline, roller surfaces, nip
entry, narrowest point), ``nip/sticking``; recording property
``calstudy`` (amplitude, integrator, time step, coordinates, exaggeration, thickness scale
— a check recording: variant and reference recording instead —, calstudy version, parameters JSON).
Time series are float64 in the dataset's SI units, bit-identical to the dataset's
values at the dataset's times (a recording holds no NaN: ``rerun rrd compare`` of a file with
itself passes); times are int64 nanoseconds, ``round(t · 1e9)`` (exact to 0.5 ns);
2D geometry is float32 (Rerun's positions). The recording id is a UUID
derived from model, case and mode (and a non-reference ``variant``).

What a viewer needs, not every sample (the NetCDF trajectory keeps every sample):
the time series keep, per display bin (:data:`SERIES_BINS` bins over the run),
the samples holding each series' minimum and maximum (:func:`extrema_indices`;
a bin of at most two samples keeps both), and of a run of equal values only its
first and last sample (:class:`_Runs`: the line drawn is the same); the
2D views are drawn at most :data:`SCENE_RATE` times per second of simulation time,
in chunks of at most :data:`CHUNK_ROWS` frames. ``docs/recordings.md`` says why
(``rerun rrd verify`` took minutes on a long run: its time grows with the square
of a line-strip chunk's rows) and gives the command that measures sizes and
verify times (``scripts/bench_recordings.py``).

One writer, :class:`RecordingWriter`, takes a run block by block (``calstudy
simulate`` streams with it, :mod:`calstudy.presentation.streaming`);
:func:`write_recording` is that writer with the whole trajectory as one block,
and the result does not depend on how a run is cut into blocks.

A failed write leaves no file (and keeps an older one): the recording goes
to a temporary file in the target directory and is renamed into place after
``flush()`` and ``disconnect()`` (without the disconnect a forked worker
can leave a file without footer).

Examples
--------
Write a recording of a short simulated run, then read a time series back with
``rerun.chunk.RrdReader`` (rerun-sdk 0.41; ``rerun.dataframe`` does not exist there).
Each chunk holds one entity's rows; ``sim_time`` is in nanoseconds:

>>> import tempfile, pathlib
>>> import numpy as np, pyarrow as pa
>>> from rerun.chunk import RrdReader
>>> from calstudy.numerics.eigen import eigenanalysis
>>> from calstudy.numerics.linearization import linearize
>>> from calstudy.physics.models import get_model
>>> from calstudy.studies.simulation import modal_run, simulate
>>> model = get_model("two-roller"); p = model.parameters()
>>> run = modal_run(model, p, eigenanalysis(linearize(model, p)), mode=2, amplitude=1e-6, case="nominal")
>>> (trajectory,) = simulate(model, [run], n_steps=20)
>>> path = pathlib.Path(tempfile.mkdtemp()) / "mode2.rrd"
>>> factor = write_recording(trajectory, path)
>>> times, q = [], []
>>> for chunk in RrdReader(path).store().stream():
...     batch = chunk.to_record_batch()
...     if str(chunk.entity_path) == "/q" and "sim_time" in batch.schema.names:  # not the static series names
...         times += batch.column("sim_time").cast(pa.int64()).to_pylist()
...         q += batch.column("Scalars:scalars").to_pylist()
>>> order = np.argsort(times)
>>> t_s, q = np.array(times)[order] * 1e-9, np.array(q)[order]   # seconds; one column per degree of freedom
>>> q.shape == trajectory["q"].shape and bool(np.all(q == trajectory["q"].values))
True

In the pipeline, ``results/trajectories/<model>/*.rrd`` are written this way; open one with
``rerun --web-viewer FILE.rrd`` (the native viewer needs a GPU).
"""

from __future__ import annotations

import functools
import json
import math
import os
import uuid
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import rerun as rr
import rerun.blueprint as rrb
import xarray as xr

from calstudy import __version__
from calstudy.data.atomic import fsync_directory, fsync_file
from calstudy.data.schema import DatasetFormatError
from calstudy.presentation.scene import RollerLayout, Scene, default_exaggeration, layout_from_trajectory, scene

__all__ = [
    "CHUNK_ROWS",
    "PLAYBACK_SPEED",
    "SCENE_RATE",
    "SERIES_BINS",
    "TIMELINE",
    "RecordingWriter",
    "TrajectoryFormatError",
    "check_trajectory",
    "extrema_indices",
    "is_check_run",
    "recording_id",
    "reference_recording",
    "write_recording",
]

#: Name of the simulation-time timeline.
TIMELINE = "sim_time"
#: Playback speed of the embedded time panel (slow motion).
PLAYBACK_SPEED = 0.05
#: Display bins of each time series over a run: a bin keeps each series' minimum and maximum sample.
SERIES_BINS = 1000
#: 2D frames per second of simulation time, at most: 15 frames per second of playback at PLAYBACK_SPEED.
SCENE_RATE = 300.0
#: Frames per chunk of the 2D entities: ``rerun rrd verify`` takes a time that grows with the square of
#: a line-strip chunk's rows (``docs/recordings.md``), so long runs are sent in chunks of this many frames.
CHUNK_ROWS = 256
#: Variables of a trajectory dataset and their dimensions.
TRAJECTORY_VARIABLES: dict[str, tuple[str, ...]] = {
    "q": ("time", "dof"),
    "qdot": ("time", "dof"),
    "nip_force": ("time", "dof"),
    "s_stick_fraction": ("time", "roller"),
    "in_contact": ("time",),
    "h_min": ("time",),
    "s_hat": ("time",),
}
TRAJECTORY_ATTRS = ("model", "case", "mode", "parameters")
_DOFS = {1: ("x", "y"), 2: ("x1", "y1", "x2", "y2")}
_ROLLERS = {1: ("roller",), 2: ("upper", "lower")}
_UUID_NAMESPACE = uuid.UUID("6f1c3d2a-9b7e-5c4f-8a1d-2e3b4c5d6e7f")

_DOF_COLOURS = {
    "x": (31, 119, 180),
    "y": (214, 39, 40),
    "x1": (31, 119, 180),
    "y1": (214, 39, 40),
    "x2": (44, 160, 44),
    "y2": (255, 127, 14),
}
_ROLLER_COLOURS = {"roller": (31, 119, 180), "upper": (31, 119, 180), "lower": (44, 160, 44)}
_PAPER = (222, 184, 135)
_STEADY = (160, 160, 160)
_NIP = (200, 30, 30)
_THIN = rr.components.Radius.ui_points(0.75)
_LINE = rr.components.Radius.ui_points(1.5)
_DOT = rr.components.Radius.ui_points(5.0)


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
    if k not in _ROLLERS or rollers != _ROLLERS[k]:
        raise TrajectoryFormatError(
            f"trajectory coordinate 'roller' = {list(rollers)}: expected ['roller'] or ['upper', 'lower']"
        )
    dofs = tuple(str(d) for d in trajectory["dof"].values)
    if dofs != _DOFS[k]:
        raise TrajectoryFormatError(
            f"trajectory coordinate 'dof' = {list(dofs)}: expected {list(_DOFS[k])} for rollers {rollers}"
        )
    t = np.asarray(trajectory["time"].values, dtype=float)
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise TrajectoryFormatError(
            "trajectory coordinate 'time' must be finite and strictly increasing, with at least one value"
        )
    for name in ("q", "qdot"):
        if not np.all(np.isfinite(trajectory[name].values)):
            raise TrajectoryFormatError(f"trajectory variable {name!r} has non-finite values")


def _run_name(trajectory: xr.Dataset) -> str:
    c = trajectory.calstudy
    name = f"{c.model}/{c.case}/{c.attr('mode')}"
    variant = c.get("variant", "reference")
    return name if variant == "reference" else f"{name}/{variant}"


def _variant(trajectory: xr.Dataset) -> str:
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
    return _variant(trajectory) != "reference"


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
    variant = str(trajectory.attrs.get("variant", "reference"))
    run = str(trajectory.attrs.get("run_id", ""))
    if run.endswith(f"__{variant}"):
        return f"{run[: -len(variant)]}reference.rrd"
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
    return str(uuid.uuid5(_UUID_NAMESPACE, _run_name(trajectory)))


def _screen(points: np.ndarray, y_scale: float = 1.0) -> np.ndarray:
    """Drawing frame (y up) to Rerun's 2D frame (y down), heights multiplied by ``y_scale``."""
    out = np.array(points, dtype=float, copy=True)
    out[..., 1] *= -y_scale
    return out


def _bounds(x_range: tuple[float, float], y_range: tuple[float, float], y_scale: float = 1.0) -> rrb.VisualBounds2D:
    return rrb.VisualBounds2D(x_range=list(x_range), y_range=[-y_scale * y_range[1], -y_scale * y_range[0]])


def _only(j: int, m: int) -> list:
    """View defaults that show series ``j`` of an entity of ``m`` series (one plot per series of one entity)."""
    return [rr.SeriesLines.from_fields(visible_series=[i == j for i in range(m)])]


def _series_views(dofs: list[str], first_title: str = "displacement q (m)", *, check: bool = False) -> list[rrb.TimeSeriesView]:
    """The time-series views; ``check``: those of a check recording (the state and the regime only)."""
    forces = ", ".join(f"Q_{d}" for d in dofs)
    state = [
        rrb.TimeSeriesView(name=first_title, origin="q"),
        rrb.TimeSeriesView(name="velocity q̇ (m/s)", origin="qdot"),
    ]
    regime = rrb.TimeSeriesView(name="regime (s_stick/s_hat; contact 1, lifted off 0)", origin="regime")
    if check:
        return [*state, regime]
    return [
        *state,
        rrb.TimeSeriesView(name=f"nip force (N): {forces}; one at a time, click the legend", origin="nip_force",
                           defaults=_only(0, len(dofs))),
        regime,
        rrb.TimeSeriesView(name="nip geometry (m): h_min, s_hat; click the legend", origin="nip_geometry",
                           defaults=_only(0, 2)),
    ]


def _blueprint(trajectory: xr.Dataset, sc: Scene) -> rrb.Blueprint:
    """The full layout of a reference run: 2D views left, time series right."""
    dofs = [str(d) for d in trajectory["dof"].values]
    e, y = sc.rollers.exaggeration, sc.nip.thickness_scale
    spatial = rrb.Vertical(
        rrb.Spatial2DView(
            name=f"rollers (displacements × {e:g})",
            origin="rollers",
            visual_bounds=_bounds(sc.rollers.x_range, sc.rollers.y_range),
        ),
        rrb.Spatial2DView(
            name=f"nip (true geometry, heights × {y:g})",
            origin="nip",
            visual_bounds=_bounds(sc.nip.x_range, sc.nip.y_range, y),
        ),
    )
    series = rrb.Vertical(*_series_views(dofs), row_shares=[2, 2, 2, 2, 1])
    return rrb.Blueprint(
        rrb.Horizontal(spatial, series),  # equal columns: the default, no shares stored
        rrb.TimePanel(timeline=TIMELINE, playback_speed=PLAYBACK_SPEED),
        collapse_panels=False,
    )


def _check_blueprint(trajectory: xr.Dataset) -> rrb.Blueprint:
    """The layout of a check recording: the time series only, one column; the first title names the reference."""
    dofs = [str(d) for d in trajectory["dof"].values]
    first = f"displacement q (m) — {_variant(trajectory)} check run; rollers and nip: {reference_recording(trajectory)}"
    # equal rows (the default, no shares stored); no time panel state: sim_time is the only timeline,
    # and the slow motion serves the 2D animation, which a check recording does not have
    return rrb.Blueprint(rrb.Vertical(*_series_views(dofs, first, check=True)), collapse_panels=False)


def extrema_indices(bins: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Indices of the samples a viewer needs: per display bin, each column's minimum and maximum sample.

    ``bins`` (``(T,)``, non-decreasing integers) assigns each sample to a display bin; ``values``
    is ``(T,)`` or ``(T, m)``. A bin with at most two samples keeps all of them; otherwise the
    samples holding each column's minimum and maximum in the bin are kept (the union over the
    columns, so that the rows of one entity share their times). Returns the sorted indices.

    >>> extrema_indices(np.array([0, 0, 0, 0, 1, 1, 2]), np.array([3.0, 1.0, 4.0, 2.0, 5.0, 9.0, 2.0]))
    array([1, 2, 4, 5, 6])
    """
    bins = np.asarray(bins)
    n = len(bins)
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    values = np.asarray(values, dtype=float).reshape(n, -1)
    starts = np.flatnonzero(np.r_[True, bins[1:] != bins[:-1]])
    counts = np.diff(np.r_[starts, n])
    keep = np.repeat(counts <= 2, counts)
    if np.all(np.isfinite(values)):
        # per bin and column: the first sample holding the minimum, the last holding the maximum (what a stable
        # sort by value puts first and last, below), all columns at once
        index = np.arange(n)[:, None]
        low = np.repeat(np.minimum.reduceat(values, starts, axis=0), counts, axis=0)
        high = np.repeat(np.maximum.reduceat(values, starts, axis=0), counts, axis=0)
        keep[np.minimum.reduceat(np.where(values == low, index, n), starts, axis=0).ravel()] = True
        keep[np.maximum.reduceat(np.where(values == high, index, -1), starts, axis=0).ravel()] = True
        return np.flatnonzero(keep)
    last = starts + counts - 1
    for column in values.T:  # NaN or inf: a stable sort orders them
        order = np.lexsort((column, bins))  # bins first, then the value: each bin's samples in value order
        keep[order[starts]] = True
        keep[order[last]] = True
    return np.flatnonzero(keep)


@dataclass
class _Samples:
    """The recorded variables of consecutive samples, numpy arrays with time first."""

    t: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    nip_force: np.ndarray
    s_stick_fraction: np.ndarray
    in_contact: np.ndarray
    h_min: np.ndarray
    s_hat: np.ndarray

    @classmethod
    def of(cls, ds: xr.Dataset) -> _Samples:
        v = ds.variables  # xarray Variables: their transpose is cheaper than a DataArray's
        return cls(
            t=np.asarray(v["time"].values, dtype=float),
            q=v["q"].transpose("time", "dof").values,
            qdot=v["qdot"].transpose("time", "dof").values,
            nip_force=v["nip_force"].transpose("time", "dof").values,
            s_stick_fraction=v["s_stick_fraction"].transpose("time", "roller").values,
            in_contact=np.asarray(v["in_contact"].values),
            h_min=np.asarray(v["h_min"].values, dtype=float),
            s_hat=np.asarray(v["s_hat"].values, dtype=float),
        )

    @classmethod
    def empty(cls, rollers: int) -> _Samples:
        n = 2 * rollers
        z = np.zeros((0, n))
        return cls(np.zeros(0), z, z, z, np.zeros((0, rollers)), np.zeros(0, dtype=bool), np.zeros(0), np.zeros(0))

    def take(self, index: np.ndarray | slice) -> _Samples:
        return _Samples(**{f.name: getattr(self, f.name)[index] for f in fields(self)})

    @staticmethod
    def join(a: _Samples | None, b: _Samples) -> _Samples:
        if a is None or len(a.t) == 0:
            return b
        return _Samples(**{f.name: np.concatenate([getattr(a, f.name), getattr(b, f.name)]) for f in fields(b)})


class _Runs:
    """Per entity, drop the samples inside runs of equal values: each run keeps its first and last sample.

    A series is drawn as straight lines between its samples, so a sample equal to both its neighbours
    lies on the line between them and draws nothing of its own (a sticking point that stays at the nip's
    end holds one value for most of a run). A sample equal to the one before it may be the end of a run:
    it is held back until the next sample (or the run's end, ``final``) decides. The result does not
    depend on how the samples arrive in blocks.
    """

    def __init__(self) -> None:
        self._held: dict[str, tuple[np.ndarray, np.ndarray]] = {}  # entity -> (t (1,), values (1, m)) held back
        self._before: dict[str, np.ndarray] = {}  # entity -> values of the last sample sent

    def filter(self, entity: str, t: np.ndarray, values: np.ndarray, *, final: bool) -> tuple[np.ndarray, np.ndarray]:
        """The samples of ``t``, ``values`` ``(T, m)`` (after those held back) that are to be sent now."""
        held = self._held.pop(entity, None)
        if held is not None:
            t, values = np.concatenate([held[0], t]), np.concatenate([held[1], values])
        if len(t) == 0:
            return t, values
        before = self._before.get(entity)
        previous = np.concatenate([before[None, :] if before is not None else np.full_like(values[:1], np.nan), values[:-1]])
        same_as_previous = np.all(values == previous, axis=1)
        same_as_next = np.r_[np.all(values[1:] == values[:-1], axis=1), False]
        keep = ~(same_as_previous & same_as_next)
        if same_as_previous[-1] and not final:  # the end of a run, or inside it: decided by the next sample
            keep[-1] = False
            self._held[entity] = (t[-1:], values[-1:])
        if np.any(keep):
            self._before[entity] = values[np.flatnonzero(keep)[-1]]
        return t[keep], values[keep]


def _time_index(t: np.ndarray) -> rr.TimeColumn:
    """``sim_time`` column, ``round(t · 1e9)`` ns (Rerun's own float conversion truncates)."""
    ns = np.round(np.asarray(t, dtype=float) * 1e9).astype(np.int64)
    return rr.TimeColumn(TIMELINE, duration=ns.astype("timedelta64[ns]"))


class _Column:
    """A component column built as an Arrow array here (``rr.send_columns`` reads these two methods only).

    Rerun's own conversion (``rr.LineStrips2D.columns`` and the like) goes strip by strip through Python;
    these columns hold the same Arrow data types (rerun's component batch types, listed per row as
    ``rr.ComponentColumn`` does), built from whole numpy arrays at once (``tests/presentation/test_recording.py``
    compares them with rerun's own columns).
    """

    def __init__(self, descriptor: rr.ComponentDescriptor, batch: pa.Array, row_lengths: np.ndarray | int | None = None) -> None:
        n = len(batch)
        if row_lengths is None:
            offsets = np.arange(n + 1, dtype=np.int32)
        elif isinstance(row_lengths, int | np.integer):
            offsets = np.arange(0, n + 1, int(row_lengths), dtype=np.int32)
        else:
            offsets = np.r_[0, np.cumsum(row_lengths)].astype(np.int32)
        if offsets[-1] != n:
            raise ValueError(f"row lengths sum to {offsets[-1]}, the batch has {n} items")
        self._descriptor = descriptor
        self._array = pa.ListArray.from_arrays(pa.array(offsets, type=pa.int32()), batch)

    def component_descriptor(self) -> rr.ComponentDescriptor:
        return self._descriptor

    def as_arrow_array(self) -> pa.Array:
        return self._array


_VEC2 = rr.components.Position2DBatch._ARROW_DATATYPE
_STRIP2 = rr.components.LineStrip2DBatch._ARROW_DATATYPE


def _vec2_array(points: np.ndarray) -> pa.Array:
    """Arrow array of 2D points ``(..., 2)`` as float32 (Rerun's ``Vec2D``: ``Position2D``, ``LineStrip2D``'s points)."""
    flat = np.ascontiguousarray(points, dtype=np.float32).reshape(-1)
    return pa.FixedSizeListArray.from_arrays(pa.array(flat, type=pa.float32()), type=_VEC2)


def _strips_array(points: np.ndarray, lengths: np.ndarray) -> pa.Array:
    """Arrow ``LineStrip2D`` batch: the points ``(N, 2)`` cut into strips of ``lengths`` points."""
    offsets = np.r_[0, np.cumsum(lengths)].astype(np.int32)
    return pa.ListArray.from_arrays(pa.array(offsets, type=pa.int32()), _vec2_array(points), type=_STRIP2)


def _send_scalars(rec: rr.RecordingStream, entity: str, t: np.ndarray, values: np.ndarray) -> None:
    """Log ``values`` ``(T, m)`` (float64, as given) at times ``t`` as ``m`` series of one entity."""
    values = np.asarray(values, dtype=np.float64)
    if len(t) == 0:
        return
    m = values.shape[1]
    column = _Column(rr.Scalars.descriptor_scalars(), pa.array(values.reshape(-1), type=pa.float64()), m)
    rec.send_columns(entity, indexes=[_time_index(t)], columns=[column])


class RecordingWriter:
    """A Rerun recording of one trajectory, written block by block (to a file, a viewer, or both).

    The first :meth:`write_block` sets the recording up (blueprint, the exaggeration and the
    thickness scale if not given, static geometry, properties) from the first block; every
    block is then logged as it comes, decimated for the viewer:

    * **time series**: display bins of width ``duration / series_bins`` from ``t = 0``; a bin
      with more than two samples keeps, per entity, the samples holding each series' minimum
      and maximum (:func:`extrema_indices`; the values are the dataset's, bit for bit, at the
      dataset's times). A bin that a block leaves unfinished waits for the next block, so the
      result does not depend on how the run is cut into blocks.
    * **2D views**: every ``scene_every``-th sample, at most one per ``1/scene_rate`` seconds of
      simulation time (the first sample of each slot), sent in chunks of at most
      :data:`CHUNK_ROWS` frames.
    * the orbit (thin lines in the rollers view) is the path of the drawn centres, logged on
      :meth:`close`.
    * a **check recording** (``scene=False``; by default for a convergence-check run, a first block
      whose ``variant`` attribute is not ``reference``, :func:`is_check_run`): the time series as
      above, the properties with ``variant`` and ``reference_recording`` (:func:`reference_recording`)
      instead of the exaggeration and thickness scale, a layout of the five time-series views only
      (the first one's title names the reference recording), no 2D entity: the check run's
      animation cannot be told from its reference run's, whose recording holds it.

    After each block the stream is flushed: a file then holds every block written so far (a
    killed run leaves the blocks before the kill, without the footer that :meth:`close` writes).

    Parameters
    ----------
    sinks
        Where to write: ``rr.FileSink(path)``, ``rr.GrpcSink(url)`` (a running viewer), or both.
    duration
        Simulation time the run will cover (s): sets the display bins; ``None``: no decimation
        of the time series.
    exaggeration, thickness_scale, scene_every, application_id, scene
        As in :func:`write_recording`; ``exaggeration=None`` is chosen from the first block, ``scene=None``
        from the first block's ``variant`` (the attribute :attr:`scene` then says which).
    series_bins, scene_rate
        Display bins over ``duration``; 2D frames per second of simulation time at most
        (``None``: every ``scene_every``-th sample).
    """

    def __init__(
        self,
        *sinks: Any,
        duration: float | None,
        exaggeration: float | None = None,
        thickness_scale: float | None = None,
        scene_every: int = 1,
        series_bins: int = SERIES_BINS,
        scene_rate: float | None = SCENE_RATE,
        application_id: str = "calstudy",
        scene: bool | None = None,
    ) -> None:
        if scene is not None and not isinstance(scene, bool):
            raise ValueError(f"scene = {scene!r}: must be True, False or None")
        for key, value in (("scene_every", scene_every), ("series_bins", series_bins)):
            if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
                raise ValueError(f"{key} = {value!r}: must be an integer >= 1")
        for key, value in (("duration", duration), ("scene_rate", scene_rate)):
            if value is not None and not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"{key} = {value!r}: must be a finite number >= 0 (s, 1/s) or None")
        self._sinks = sinks
        self._application_id = application_id
        self._bin_width = duration / series_bins if duration else 0.0
        self._scene_every = int(scene_every)
        self._scene_rate = scene_rate or None
        self._exaggeration = exaggeration
        self._thickness_scale = thickness_scale
        self._scene_option = scene
        self.scene: bool | None = scene  # decided by the first block when None
        self._rec: rr.RecordingStream | None = None
        self._layout: RollerLayout | None = None
        self._pending: _Samples | None = None  # samples of the display bin the last block left open
        self._next_index = 0  # sample number of the next block's first sample
        self._last_slot = -1  # frame slot of the last 2D frame
        self._orbit: list[np.ndarray] = []
        self._first_scene: Scene | None = None  # the scene of the first block, until its frames are logged
        self._styled: set[str] = set()
        self._runs = _Runs()
        self._contact_before = math.nan  # contact at the last sample logged
        self._closed = False
        self.blocks = 0
        self.last_time = math.nan

    @property
    def exaggeration(self) -> float:
        """The exaggeration factor of the rollers view (known after the first block)."""
        if self._exaggeration is None:
            raise RuntimeError("the exaggeration factor is chosen from the first block: write a block first")
        return float(self._exaggeration)

    def _start(self, block: xr.Dataset, samples: _Samples) -> None:
        self._layout = layout_from_trajectory(block)
        if self._exaggeration is None:  # from every sample of the first block, also when the scene is thinned out
            self._exaggeration = default_exaggeration(self._layout, samples.q)
        self.scene = not is_check_run(block) if self._scene_option is None else self._scene_option
        if self.scene:
            sc: Scene | None = scene(block, exaggeration=self._exaggeration, thickness_scale=self._thickness_scale)
            self._thickness_scale = sc.nip.thickness_scale
            self._first_scene = sc
            blueprint = _blueprint(block, sc)
        else:
            sc, blueprint = None, _check_blueprint(block)
        rec = rr.RecordingStream(self._application_id, recording_id=recording_id(block), send_properties=False)
        self._rec = rec
        rec.set_sinks(*self._sinks, default_blueprint=blueprint)
        rec.send_recording_name(_run_name(block))
        _log_static(rec, block, sc)

    def write_block(self, block: xr.Dataset, *, last: bool = False) -> None:
        """Log the next samples of the run (a trajectory dataset whose times follow the previous block's).

        ``last=True``: the run ends with this block (its open display bin is logged with it, not as
        a chunk of its own on :meth:`close`).
        """
        self._write_block(block, last=last)

    def _write_block(self, block: xr.Dataset, *, last: bool, checked: bool = False) -> None:
        """:meth:`write_block`; ``checked``: ``block`` has passed :func:`check_trajectory`."""
        if self._closed:
            raise RuntimeError("write_block after close()")
        if not checked:
            check_trajectory(block)
        samples = _Samples.of(block)
        if self._rec is None:
            self._start(block, samples)
        elif not samples.t[0] > self.last_time:
            raise TrajectoryFormatError(
                f"block starts at time {samples.t[0]!r} s, not after the previous block's last time {self.last_time!r} s"
            )
        rec = self._rec
        assert rec is not None and self._layout is not None
        # -- time series: complete display bins now, the open one with the next block ------------
        joined = _Samples.join(self._pending, samples)
        bins = np.floor(joined.t / self._bin_width).astype(np.int64) if self._bin_width else np.arange(len(joined.t))
        open_from = len(bins) if last else int(np.searchsorted(bins, bins[-1]))
        done, self._pending = joined.take(slice(0, open_from)), joined.take(slice(open_from, None))
        self._log_series(rec, done, bins[:open_from], final=last)
        # -- 2D views --------------------------------------------------------------------------
        index = self._next_index + np.arange(len(samples.t))
        candidates = np.flatnonzero(index % self._scene_every == 0) if self.scene else index[:0]
        if self._scene_rate:
            slots = np.floor(samples.t[candidates] * self._scene_rate).astype(np.int64)
            first = np.r_[True, slots[1:] != slots[:-1]] & (slots > self._last_slot)
            candidates, slots = candidates[first], slots[first]
            if len(slots):
                self._last_slot = int(slots[-1])
        first_scene, self._first_scene = self._first_scene, None
        if len(candidates):
            if first_scene is not None:  # the first block's scene, drawn by _start: its rows are the frames' scenes
                sc = _scene_rows(first_scene, candidates)
            else:
                frames = block.isel(time=candidates)
                sc = scene(frames, exaggeration=self._exaggeration, thickness_scale=self._thickness_scale)
            for a in range(0, len(candidates), CHUNK_ROWS):
                _log_frames(rec, sc, slice(a, a + CHUNK_ROWS))
            self._orbit.append(sc.rollers.centres)
        self._next_index += len(samples.t)
        self.last_time = float(samples.t[-1])
        self.blocks += 1
        rec.flush()

    def _log_series(self, rec: rr.RecordingStream, s: _Samples, bins: np.ndarray, *, final: bool = False) -> None:
        """Log the samples of complete display bins; ``final``: the run ends here (log what is held back too)."""

        def send(entity: str, values: np.ndarray, present: np.ndarray | None = None) -> None:
            t, b = s.t, bins
            values = values.reshape(len(t), values.shape[1] if values.ndim == 2 else 1)
            if present is not None:
                t, b, values = t[present], b[present], values[present]
            keep = extrema_indices(b, values)
            t, values = self._runs.filter(entity, t[keep], values[keep], final=final)
            _send_scalars(rec, entity, t, values)

        send("q", s.q)
        send("qdot", s.qdot)
        if self.scene:  # a check recording holds the state and the regime only (module docstring)
            send("nip_force", s.nip_force)
        # s_stick/s_hat exists only while the roller touches the paper (NaN in the dataset otherwise, and
        # always for the sticking models): logged per roller at those times only, so that a recording holds
        # no NaN (`rerun rrd compare` counts NaN != NaN as a difference, even against the same file).
        for i, r in enumerate(self._layout.names):
            present = np.isfinite(s.s_stick_fraction[:, i])
            entity = f"regime/s_stick_fraction/{r}"
            if not np.any(present):
                if final:
                    send(entity, s.s_stick_fraction[:, i : i + 1], present)  # what a run of equal values held back
                continue
            if entity not in self._styled:
                _series_style(rec, entity, [f"s_stick/s_hat {r}"], [_ROLLER_COLOURS[r]])
                self._styled.add(entity)
            send(entity, s.s_stick_fraction[:, i : i + 1], present)
        # contact is a step signal (drawn StepAfter): logged where it changes and at each block's end, which is exact
        if len(s.t):
            contact = s.in_contact.astype(np.float64)
            changed = contact != np.r_[self._contact_before, contact[:-1]]
            changed[-1] = True
            self._contact_before = float(contact[-1])
            _send_scalars(rec, "regime/in_contact", s.t[changed], contact[changed][:, None])
        if self.scene:
            send("nip_geometry", np.column_stack([s.h_min, s.s_hat]))

    def close(self) -> None:
        """Log the open display bin and the orbit, flush, write the footer and disconnect."""
        if self._closed:
            return
        self._closed = True
        rec = self._rec
        if rec is None:
            return
        try:
            pending = self._pending if self._pending is not None else _Samples.empty(len(self._layout.names))
            b = np.floor(pending.t / self._bin_width).astype(np.int64) if self._bin_width else np.arange(len(pending.t))
            self._log_series(rec, pending, b, final=True)  # the open display bin and what runs held back
            self._pending = None
            if self._orbit:
                centres = np.concatenate(self._orbit)
                k = centres.shape[1]
                colours = [_ROLLER_COLOURS[r] for r in self._layout.names]
                rec.log(
                    "rollers/orbit",
                    rr.LineStrips2D([_screen(centres[:, i, :]) for i in range(k)], colors=colours, radii=_THIN),
                    static=True,
                )
            rec.flush()
        finally:
            rec.disconnect()

    def abort(self) -> None:
        """Disconnect without logging what is still open (after an error)."""
        self._closed = True
        if self._rec is not None:
            self._rec.disconnect()

    def __enter__(self) -> RecordingWriter:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()


def _series_style(rec: rr.RecordingStream, entity: str, names: list[str], colours: list, **style) -> None:
    rec.log(entity, _series_lines(tuple(names), tuple(colours), tuple(sorted(style.items()))), static=True)


# The static archetypes depend on the degrees of freedom, the rollers and the radii only: built once per process
# (rerun converts each archetype's fields to Arrow when it is constructed; logging one reads those arrays).
@functools.lru_cache(maxsize=64)
def _series_lines(names: tuple[str, ...], colours: tuple, style: tuple) -> rr.SeriesLines:
    return rr.SeriesLines(names=list(names), colors=list(colours), **dict(style))


@functools.lru_cache(maxsize=16)
def _moving_styles(radii: tuple[float, ...], rollers: tuple[str, ...]) -> tuple[rr.Ellipses2D, rr.LineStrips2D]:
    """Styles of ``rollers/circles``: the moving circles (true size) and the line of centres."""
    half = np.repeat(np.array(radii)[:, None], 2, axis=1)
    colours = [_ROLLER_COLOURS[r] for r in rollers]
    return (
        rr.Ellipses2D.from_fields(half_sizes=half, colors=colours, line_radii=_LINE, labels=list(rollers)),
        rr.LineStrips2D.from_fields(colors=[_NIP], radii=_THIN),
    )


@functools.lru_cache(maxsize=16)
def _nip_styles(rollers: tuple[str, ...]) -> tuple[rr.LineStrips2D, rr.Points2D]:
    """Styles of ``nip/lines`` (its strips in a fixed order: paper outline, roller surfaces, nip marks), ``nip/sticking``."""
    k = len(rollers)
    labels = ["paper", *rollers, "nip entry", "narrowest point"]
    colours = [_ROLLER_COLOURS[r] for r in rollers]
    radii = [_LINE] * (1 + k) + [_THIN] * 2
    lines = rr.LineStrips2D.from_fields(colors=[_PAPER, *colours, _NIP, _NIP], radii=radii, labels=labels)
    return lines, rr.Points2D.from_fields(radii=_DOT)


def _log_static(rec: rr.RecordingStream, trajectory: xr.Dataset, sc: Scene | None) -> None:
    """Everything that does not change along the run: properties, series styles, steady geometry (``sc``).

    ``sc is None``: a check recording (no 2D views); its properties name the variant and the reference
    run's recording instead of the exaggeration and the thickness scale.
    """
    dofs = [str(d) for d in trajectory["dof"].values]
    rollers = [str(r) for r in trajectory["roller"].values]
    k = len(rollers)
    c = trajectory.calstudy
    drawing = (
        {"exaggeration": float(sc.rollers.exaggeration), "thickness_scale": float(sc.nip.thickness_scale)}
        if sc is not None
        else {"variant": _variant(trajectory), "reference_recording": reference_recording(trajectory)}
    )
    # (model, case, mode: in the recording's name; the rerun-sdk version: in the file's store info)
    rec.send_property(
        "calstudy",
        rr.AnyValues(
            amplitude=c.get("amplitude", math.nan),
            integrator=str(c.get("integrator", "")),
            time_step=float(c.get("time_step", math.nan)),
            coordinates=str(c.get("coordinates", "")),
            **drawing,
            calstudy_version=__version__,
            parameters=json.dumps(c.parameters),
        ),
    )
    # q and q̇: one entity per quantity, one series per degree of freedom; nip forces: one entity
    # per degree of freedom (each gets its own plot, since the steady part dwarfs the dynamic one).
    minmax = rr.components.AggregationPolicy.MinMax
    for var, prefix in (("q", ""), ("qdot", "d/dt ")):
        _series_style(rec, var, [f"{prefix}{d}" for d in dofs], [_DOF_COLOURS[d] for d in dofs], aggregation_policy=minmax)
    # (s_stick/s_hat: styled with its first value, RecordingWriter._log_series)
    step = rr.components.InterpolationMode.StepAfter
    _series_style(rec, "regime/in_contact", ["in contact"], [(0, 0, 0)], interpolation_mode=step)
    if sc is None:  # a check recording: no nip forces, no nip geometry (derived from the state; module docstring)
        return
    _series_style(rec, "nip_force", [f"Q_{d}" for d in dofs], [_DOF_COLOURS[d] for d in dofs], aggregation_policy=minmax)
    _series_style(rec, "nip_geometry", ["h_min", "s_hat"], [_NIP, _NIP])

    # rollers view: steady circles and the paper (static); moving circles with the line of centres (styles)
    rv = sc.rollers
    half = np.repeat(rv.radii[:, None], 2, axis=1)
    rec.log(
        "rollers/steady",
        rr.Ellipses2D(centers=_screen(rv.steady_centres), half_sizes=half, colors=[_STEADY] * k, line_radii=_THIN),
        rr.LineStrips2D([_screen(rv.paper)], colors=[_PAPER], radii=_LINE),
        static=True,
    )
    rec.log("rollers/circles", *_moving_styles(tuple(float(r) for r in rv.radii), tuple(rollers)), static=True)
    lines, sticking = _nip_styles(tuple(rollers))
    rec.log("nip/lines", lines, static=True)
    rec.log("nip/sticking", sticking, static=True)


def _scene_rows(sc: Scene, rows: np.ndarray) -> Scene:
    """The scene at the samples ``rows`` of ``sc``: what :func:`~calstudy.presentation.scene.scene` draws from them.

    A scene is drawn sample by sample (each frame from that sample's values; only the views' bounds, not
    logged per frame, depend on all samples), so rows of a scene are the scene of those rows
    (``tests/presentation/test_recording.py`` compares both).
    """
    rv, nv = sc.rollers, sc.nip
    return replace(
        sc,
        time=sc.time[rows],
        rollers=replace(rv, centres=rv.centres[rows], line_of_centres=rv.line_of_centres[rows]),
        nip=replace(nv, paper=nv.paper[rows], surfaces=nv.surfaces[rows], nip_marks=nv.nip_marks[rows],
                    sticking=nv.sticking[rows]),
    )


def _log_frames(rec: rr.RecordingStream, sc: Scene, rows: slice) -> None:
    """Send the 2D frames ``rows`` of a scene (one chunk per entity)."""
    times = sc.time[rows]
    n_t = len(times)
    if n_t == 0:
        return
    index = _time_index(times)
    rv, nv = sc.rollers, sc.nip
    k = rv.centres.shape[1]
    y = nv.thickness_scale
    rec.send_columns(
        "rollers/circles",
        indexes=[index],
        columns=[
            _Column(rr.Ellipses2D.descriptor_centers(), _vec2_array(_screen(rv.centres[rows])), k),
            _Column(rr.LineStrips2D.descriptor_strips(), _strips_array(_screen(rv.line_of_centres[rows]).reshape(-1, 2),
                                                                       np.full(n_t, rv.line_of_centres.shape[2]))),
        ],
    )
    # per frame, the strips in the order of the static labels: paper outline, roller surfaces, nip entry, narrowest point
    paper = _screen(nv.paper[rows], y)  # (T, P, 2)
    surfaces = _screen(nv.surfaces[rows], y)  # (T, k, A, 2)
    marks = _screen(nv.nip_marks[rows], y)  # (T, 2, 2, 2)
    points = np.concatenate([paper.reshape(n_t, -1, 2), surfaces.reshape(n_t, -1, 2), marks.reshape(n_t, -1, 2)], axis=1)
    lengths = [paper.shape[1]] + [surfaces.shape[2]] * k + [marks.shape[2]] * marks.shape[1]
    rec.send_columns(
        "nip/lines",
        indexes=[index],
        columns=[_Column(rr.LineStrips2D.descriptor_strips(), _strips_array(points.reshape(-1, 2), np.tile(lengths, n_t)),
                         len(lengths))],
    )
    points = nv.sticking[rows]  # (T, k, 2), NaN where a roller has no sticking point
    present = np.all(np.isfinite(points), axis=-1)
    if np.any(present):
        rgb = np.array([_ROLLER_COLOURS[r] for r in sc.layout.names], dtype=np.uint32)
        rgba = (rgb[:, 0] << 24) | (rgb[:, 1] << 16) | (rgb[:, 2] << 8) | np.uint32(255)  # Rerun's Color: 0xRRGGBBAA
        counts = present.sum(axis=1)
        rec.send_columns(
            "nip/sticking",
            indexes=[index],
            columns=[
                _Column(rr.Points2D.descriptor_positions(), _vec2_array(_screen(points[present], y)), counts),
                _Column(rr.Points2D.descriptor_colors(),
                        pa.array(np.broadcast_to(rgba, (n_t, k))[present], type=rr.components.ColorBatch._ARROW_DATATYPE),
                        counts),
            ],
        )


def write_recording(
    trajectory: xr.Dataset,
    path: str | os.PathLike[str],
    *,
    exaggeration: float | None = None,
    application_id: str = "calstudy",
    thickness_scale: float | None = None,
    scene_every: int = 1,
    series_bins: int = SERIES_BINS,
    scene_rate: float | None = SCENE_RATE,
    scene: bool | None = None,
) -> float:
    """Write a Rerun recording of a whole trajectory dataset to ``path`` (atomically); return the exaggeration.

    The :class:`RecordingWriter` with the whole trajectory as its one block.

    Parameters
    ----------
    trajectory
        A trajectory dataset (``calstudy.studies.simulation``'s format: ``q``, ``qdot``,
        ``nip_force`` over ``(time, dof)``, ``s_stick_fraction`` over
        ``(time, roller)``, ``in_contact``, ``h_min``, ``s_hat`` over ``time``;
        attributes ``model``, ``case``, ``mode``, ``parameters``).
    path
        Target ``.rrd`` file; its directory is created if needed.
    exaggeration
        Factor on the displacements in the rollers view; ``None``: the largest
        centre displacement is drawn as 5 % of the smaller radius (rounded
        down to two significant digits).
    application_id
        Rerun application id (the viewer groups recordings by it).
    thickness_scale
        Vertical stretch of the nip view; ``None``: ``h1`` drawn as 1/5 of
        the steady nip length.
    scene_every
        Draw the 2D views at every ``scene_every``-th sample only (then at most ``scene_rate``
        frames per second of simulation time).
    series_bins
        Display bins of the time series over the run (:class:`RecordingWriter`).
    scene_rate
        2D frames per second of simulation time at most; ``None``: every ``scene_every``-th sample.
    scene
        Draw the 2D views (rollers, nip); ``None``: for a reference run only, a convergence-check run
        (:func:`is_check_run`) gets a *check recording* (:class:`RecordingWriter`).

    Returns
    -------
    float
        The exaggeration factor used (also stated in the recording; a check recording draws
        nothing exaggerated, the factor is the one its rollers view would have).

    Raises
    ------
    TrajectoryFormatError
        If ``trajectory`` lacks a variable, coordinate or attribute (named in
        the message); no file is written.
    """
    check_trajectory(trajectory)
    t = np.asarray(trajectory["time"].values, dtype=float)
    writer_options = {
        "duration": float(t[-1] - min(t[0], 0.0)),
        "exaggeration": exaggeration,
        "thickness_scale": thickness_scale,
        "scene_every": scene_every,
        "series_bins": series_bins,
        "scene_rate": scene_rate,
        "application_id": application_id,
        "scene": scene,
    }
    target = Path(path)
    # Rerun creates the file itself (normal permissions); the name is unique to this call.
    tmp = target.with_name(f".{target.name}.{uuid.uuid4().hex}.tmp")
    writer = RecordingWriter(rr.FileSink(str(tmp)), **writer_options)  # checks the options before any file exists
    target.parent.mkdir(parents=True, exist_ok=True)
    try:
        writer._write_block(trajectory, last=True, checked=True)  # checked above
        writer.close()
        fsync_file(tmp)  # the data on disk before the rename, the rename on disk after it
        os.replace(tmp, target)
        fsync_directory(target.parent)
    except BaseException:
        writer.abort()
        Path(tmp).unlink(missing_ok=True)
        raise
    return writer.exaggeration
