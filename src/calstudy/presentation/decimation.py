"""Decimation: the samples of a run that a viewer needs, not every sample (the NetCDF trajectory keeps every one).

* **time series** — per display bin (:data:`SERIES_BINS` bins over the run, :func:`display_bins`), the
  samples holding each series' minimum and maximum (:func:`extrema_indices`; a bin of at most two
  samples keeps both), and of a run of equal values only its first and last sample
  (:class:`EqualValueRuns`: the line drawn is the same). The samples kept are the dataset's, bit for bit.
* **2D views** — every ``every``-th sample, at most :data:`SCENE_RATE` frames per second of simulation
  time (:class:`SceneFrames`).

Each works on a run cut into blocks, with the same result as on the whole run
(:class:`~calstudy.presentation.recording_writer.RecordingWriter` holds back what a block leaves open).
Why these rules and what they save: ``docs/recordings.md``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["SCENE_RATE", "SERIES_BINS", "EqualValueRuns", "SceneFrames", "display_bins", "extrema_indices"]

#: Display bins of each time series over a run: a bin keeps each series' minimum and maximum sample.
SERIES_BINS = 1000
#: 2D frames per second of simulation time, at most: 15 frames per second of playback at the embedded
#: slow motion (:data:`calstudy.presentation.recording_blueprint.PLAYBACK_SPEED`).
SCENE_RATE = 300.0


def display_bins(t: np.ndarray, width: float) -> np.ndarray:
    """The display bin of each time ``t``: bins of ``width`` seconds from ``t = 0``; ``width == 0``: a bin per sample."""
    return np.floor(t / width).astype(np.int64) if width else np.arange(len(t))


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


class EqualValueRuns:
    """Per entity, drop the samples inside runs of equal values: each run keeps its first and last sample.

    A series is drawn as straight lines between its samples, so a sample equal to both its neighbours
    lies on the line between them and draws nothing of its own (a sticking point that stays at the nip's
    end holds one value for most of a run). A sample equal to the one before it may be the end of a run:
    it is held back until the next sample (or the run's end, ``final``) decides. The result does not
    depend on how the samples arrive in blocks.

    >>> runs = EqualValueRuns()
    >>> t, v = runs.filter("s", np.arange(6.0), np.array([[1.0], [2.0], [2.0], [2.0], [2.0], [3.0]]), final=True)
    >>> t
    array([0., 1., 4., 5.])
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


class SceneFrames:
    """The samples drawn as 2D frames: every ``every``-th sample of the run, at most one per ``1/rate`` seconds.

    Of the samples in one slot ``floor(t · rate)`` the first is drawn; ``rate=None``: every ``every``-th
    sample. Blocks of a run are given in order (:meth:`select`); the frames do not depend on the cuts.

    >>> frames = SceneFrames(every=1, rate=10.0)
    >>> frames.select(np.array([0.0, 0.04, 0.12, 0.15])), frames.select(np.array([0.18, 0.21]))
    (array([0, 2]), array([1]))
    """

    def __init__(self, every: int = 1, rate: float | None = SCENE_RATE) -> None:
        self.every = int(every)
        self.rate = rate or None
        self._next_index = 0  # sample number of the next block's first sample
        self._last_slot = -1  # frame slot of the last frame

    def select(self, t: np.ndarray) -> np.ndarray:
        """Indices into the block's times ``t`` (the run's next samples) of the samples to draw."""
        index = self._next_index + np.arange(len(t))
        self._next_index += len(t)
        frames = np.flatnonzero(index % self.every == 0)
        if self.rate:
            slots = np.floor(t[frames] * self.rate).astype(np.int64)
            first = np.r_[True, slots[1:] != slots[:-1]] & (slots > self._last_slot)
            frames, slots = frames[first], slots[first]
            if len(slots):
                self._last_slot = int(slots[-1])
        return frames
