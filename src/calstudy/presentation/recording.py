"""Rerun recordings (``.rrd``) of simulated trajectories, with an embedded layout: write one, read one back.

One file per simulation run (in the pipeline ``results/trajectories/<model>/<run_id>.rrd``): the run's
time series and an animation of the rollers and the nip, decimated for a viewer (the NetCDF trajectory
next to it keeps every sample), with the layout stored in the file. How to open one, what the viewer
shows, what exactly is stored and why: ``docs/recordings.md`` (the manual is there).

:func:`write_recording` writes a whole trajectory dataset atomically; the names below are the recording's
public interface, gathered here from the modules that hold them:

* :mod:`calstudy.data.trajectory` — the trajectory format (:func:`check_trajectory`,
  :class:`TrajectoryFormatError`) and the run's role (:func:`is_check_run`);
* :mod:`~calstudy.presentation.recording_writer` — :class:`RecordingWriter`, a run block by block
  (``calstudy simulate`` streams with it, :mod:`calstudy.presentation.streaming`), :data:`CHUNK_ROWS`;
* :mod:`~calstudy.presentation.decimation` — what a viewer needs of the samples
  (:func:`extrema_indices`, :data:`SERIES_BINS`, :data:`SCENE_RATE`);
* :mod:`~calstudy.presentation.recording_names` — name, id, reference recording
  (:func:`recording_id`, :func:`reference_recording`);
* :mod:`~calstudy.presentation.recording_blueprint` — the layout (:data:`PLAYBACK_SPEED`);
* :mod:`~calstudy.presentation.recording_entities` — what each entity holds and how it is logged;
* :mod:`~calstudy.presentation.rerun_columns` — the Arrow columns, the timeline :data:`TIMELINE`.

Examples
--------
Write a recording of a short simulated run, then read a time series back with
``rerun.chunk.RrdReader`` (rerun-sdk 0.41; ``rerun.dataframe`` does not exist there).
Each chunk holds one entity's rows; ``sim_time`` is in nanoseconds (the README's example is this code):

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

Open the file with ``rerun --web-viewer FILE.rrd`` (the native viewer needs a GPU).
"""

from __future__ import annotations

import os
import uuid
from pathlib import Path

import numpy as np
import rerun as rr
import xarray as xr

from calstudy.data.atomic import fsync_directory, fsync_file
from calstudy.data.trajectory import TrajectoryFormatError, check_trajectory, is_check_run
from calstudy.presentation.decimation import SCENE_RATE, SERIES_BINS, extrema_indices
from calstudy.presentation.recording_blueprint import PLAYBACK_SPEED
from calstudy.presentation.recording_names import recording_id, reference_recording
from calstudy.presentation.recording_writer import CHUNK_ROWS, RecordingWriter
from calstudy.presentation.rerun_columns import TIMELINE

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

    The :class:`RecordingWriter` with the whole trajectory as its one block. A failed write leaves no
    file (and keeps an older one): the recording goes to a temporary file in the target directory and
    is renamed into place after ``flush()`` and ``disconnect()`` (without the disconnect a forked
    worker can leave a file without footer).

    Parameters
    ----------
    trajectory
        A trajectory dataset (:mod:`calstudy.data.trajectory`; ``calstudy.studies.simulation``
        writes them: ``q``, ``qdot``, ``nip_force`` over ``(time, dof)``, ``s_stick_fraction`` over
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
