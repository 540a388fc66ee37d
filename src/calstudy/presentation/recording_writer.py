"""The recording writer: one trajectory, block by block, to a file, a running viewer, or both.

:class:`RecordingWriter` sets a recording up from the run's first block (its name and id,
:mod:`~calstudy.presentation.recording_names`; the layout, :mod:`~calstudy.presentation.recording_blueprint`;
the static entities, :mod:`~calstudy.presentation.recording_entities`) and logs every block as it comes,
decimated for the viewer (:mod:`~calstudy.presentation.decimation`): what a block leaves open (a display
bin, the end of a run of equal values) waits for the next block, so the result does not depend on how a
run is cut into blocks. ``calstudy simulate`` streams with it (:mod:`calstudy.presentation.streaming`);
:func:`calstudy.presentation.recording.write_recording` is the writer with the whole trajectory as one block.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
import rerun as rr
import xarray as xr

from calstudy.data.trajectory import TrajectoryFormatError, check_trajectory, is_check_run
from calstudy.presentation.decimation import SCENE_RATE, SERIES_BINS, EqualValueRuns, SceneFrames, display_bins, extrema_indices
from calstudy.presentation.recording_blueprint import check_blueprint, full_blueprint
from calstudy.presentation.recording_entities import ROLLER_COLOURS, log_frames, log_orbit, log_static, scene_rows, series_style
from calstudy.presentation.recording_names import recording_id, run_name
from calstudy.presentation.rerun_columns import send_scalars
from calstudy.presentation.scene import RollerLayout, Scene, default_exaggeration, layout_from_trajectory, scene

__all__ = ["CHUNK_ROWS", "RecordingWriter"]

#: Frames per chunk of the 2D entities: ``rerun rrd verify`` takes a time that grows with the square of
#: a line-strip chunk's rows (``docs/recordings.md``), so long runs are sent in chunks of this many frames.
CHUNK_ROWS = 256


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


class RecordingWriter:
    """A Rerun recording of one trajectory, written block by block (to a file, a viewer, or both).

    The first :meth:`write_block` sets the recording up (blueprint, the exaggeration and the
    thickness scale if not given, static geometry, properties) from the first block; every
    block is then logged as it comes, decimated for the viewer:

    * **time series**: display bins of width ``duration / series_bins`` from ``t = 0``; a bin
      with more than two samples keeps, per entity, the samples holding each series' minimum
      and maximum (:func:`~calstudy.presentation.decimation.extrema_indices`; the values are the dataset's, bit for bit, at the
      dataset's times). A bin that a block leaves unfinished waits for the next block, so the
      result does not depend on how the run is cut into blocks.
    * **2D views**: every ``scene_every``-th sample, at most one per ``1/scene_rate`` seconds of
      simulation time (the first sample of each slot), sent in chunks of at most
      :data:`CHUNK_ROWS` frames.
    * the orbit (thin lines in the rollers view) is the path of the drawn centres, logged on
      :meth:`close`.
    * a **check recording** (``scene=False``; by default for a convergence-check run, a first block
      whose ``variant`` attribute is not ``reference``, :func:`~calstudy.data.trajectory.is_check_run`):
      the state and the regime as above (no nip forces, no nip geometry: they follow from the state),
      the properties with ``variant`` and ``reference_recording``
      (:func:`~calstudy.presentation.recording_names.reference_recording`) instead of the exaggeration
      and thickness scale, a layout of those time-series views only (the first one's title names the
      reference recording), no 2D entity: the check run's animation cannot be told from its reference
      run's, whose recording holds it.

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
        As in :func:`~calstudy.presentation.recording.write_recording`; ``exaggeration=None`` is chosen
        from the first block, ``scene=None`` from the first block's ``variant`` (the attribute
        :attr:`scene` then says which).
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
        self._frames = SceneFrames(scene_every, scene_rate)
        self._exaggeration = exaggeration
        self._thickness_scale = thickness_scale
        self._scene_option = scene
        self.scene: bool | None = scene  # decided by the first block when None
        self._rec: rr.RecordingStream | None = None
        self._layout: RollerLayout | None = None
        self._pending: _Samples | None = None  # samples of the display bin the last block left open
        self._orbit: list[np.ndarray] = []
        self._first_scene: Scene | None = None  # the scene of the first block, until its frames are logged
        self._styled: set[str] = set()
        self._runs = EqualValueRuns()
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
            blueprint = full_blueprint(block, sc)
        else:
            sc, blueprint = None, check_blueprint(block)
        rec = rr.RecordingStream(self._application_id, recording_id=recording_id(block), send_properties=False)
        self._rec = rec
        rec.set_sinks(*self._sinks, default_blueprint=blueprint)
        rec.send_recording_name(run_name(block))
        log_static(rec, block, sc)

    def write_block(self, block: xr.Dataset, *, last: bool = False) -> None:
        """Log the next samples of the run (a trajectory dataset whose times follow the previous block's).

        ``last=True``: the run ends with this block (its open display bin is logged with it, not as
        a chunk of its own on :meth:`close`).
        """
        self._write_block(block, last=last)

    def _write_block(self, block: xr.Dataset, *, last: bool, checked: bool = False) -> None:
        """:meth:`write_block`; ``checked``: ``block`` has passed :func:`~calstudy.data.trajectory.check_trajectory`."""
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
        bins = display_bins(joined.t, self._bin_width)
        open_from = len(bins) if last else int(np.searchsorted(bins, bins[-1]))
        done, self._pending = joined.take(slice(0, open_from)), joined.take(slice(open_from, None))
        self._log_series(rec, done, bins[:open_from], final=last)
        # -- 2D views --------------------------------------------------------------------------
        candidates = self._frames.select(samples.t) if self.scene else np.zeros(0, dtype=np.int64)
        first_scene, self._first_scene = self._first_scene, None
        if len(candidates):
            if first_scene is not None:  # the first block's scene, drawn by _start: its rows are the frames' scenes
                sc = scene_rows(first_scene, candidates)
            else:
                frames = block.isel(time=candidates)
                sc = scene(frames, exaggeration=self._exaggeration, thickness_scale=self._thickness_scale)
            for a in range(0, len(candidates), CHUNK_ROWS):
                log_frames(rec, sc, slice(a, a + CHUNK_ROWS))
            self._orbit.append(sc.rollers.centres)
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
            send_scalars(rec, entity, t, values)

        send("q", s.q)
        send("qdot", s.qdot)
        if self.scene:  # a check recording holds the state and the regime only (docs/recordings.md)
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
                series_style(rec, entity, [f"s_stick/s_hat {r}"], [ROLLER_COLOURS[r]])
                self._styled.add(entity)
            send(entity, s.s_stick_fraction[:, i : i + 1], present)
        # contact is a step signal (drawn StepAfter): logged where it changes and at each block's end, which is exact
        if len(s.t):
            contact = s.in_contact.astype(np.float64)
            changed = contact != np.r_[self._contact_before, contact[:-1]]
            changed[-1] = True
            self._contact_before = float(contact[-1])
            send_scalars(rec, "regime/in_contact", s.t[changed], contact[changed][:, None])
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
            b = display_bins(pending.t, self._bin_width)
            self._log_series(rec, pending, b, final=True)  # the open display bin and what runs held back
            self._pending = None
            if self._orbit:
                log_orbit(rec, np.concatenate(self._orbit), self._layout.names)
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
