"""Rerun component columns built as Arrow arrays from whole numpy arrays (for ``rr.send_columns``).

Rerun's own conversion (``rr.LineStrips2D.columns`` and the like) goes strip by strip through Python;
:class:`Column` holds the same Arrow data types (rerun's component batch types, listed per row as
``rr.ComponentColumn`` does), built at once (``tests/presentation/test_rerun_columns.py`` compares
them with rerun's own columns; issue 12's write time).

How exactly values are stored: time series as float64, the values given (:func:`send_scalars`);
times on the timeline :data:`TIMELINE` as int64 nanoseconds, ``round(t · 1e9)`` (:func:`time_index`,
exact to 0.5 ns); 2D geometry as float32 (Rerun's positions, :func:`vec2_array`).
"""

from __future__ import annotations

import numpy as np
import pyarrow as pa
import rerun as rr

__all__ = ["TIMELINE", "Column", "send_scalars", "strips_array", "time_index", "vec2_array"]

#: Name of the simulation-time timeline.
TIMELINE = "sim_time"

_VEC2 = rr.components.Position2DBatch._ARROW_DATATYPE
_STRIP2 = rr.components.LineStrip2DBatch._ARROW_DATATYPE


def time_index(t: np.ndarray) -> rr.TimeColumn:
    """``sim_time`` column, ``round(t · 1e9)`` ns (Rerun's own float conversion truncates)."""
    ns = np.round(np.asarray(t, dtype=float) * 1e9).astype(np.int64)
    return rr.TimeColumn(TIMELINE, duration=ns.astype("timedelta64[ns]"))


class Column:
    """A component column built as an Arrow array here (``rr.send_columns`` reads these two methods only).

    Parameters
    ----------
    descriptor
        The component (``rr.Points2D.descriptor_positions()`` and the like).
    batch
        The items of all rows, one Arrow array of the component's batch type.
    row_lengths
        Items per row: one number for every row, one per row, or ``None`` (one item a row).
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


def vec2_array(points: np.ndarray) -> pa.Array:
    """Arrow array of 2D points ``(..., 2)`` as float32 (Rerun's ``Vec2D``: ``Position2D``, ``LineStrip2D``'s points)."""
    flat = np.ascontiguousarray(points, dtype=np.float32).reshape(-1)
    return pa.FixedSizeListArray.from_arrays(pa.array(flat, type=pa.float32()), type=_VEC2)


def strips_array(points: np.ndarray, lengths: np.ndarray) -> pa.Array:
    """Arrow ``LineStrip2D`` batch: the points ``(N, 2)`` cut into strips of ``lengths`` points."""
    offsets = np.r_[0, np.cumsum(lengths)].astype(np.int32)
    return pa.ListArray.from_arrays(pa.array(offsets, type=pa.int32()), vec2_array(points), type=_STRIP2)


def send_scalars(rec: rr.RecordingStream, entity: str, t: np.ndarray, values: np.ndarray) -> None:
    """Log ``values`` ``(T, m)`` (float64, as given) at times ``t`` as ``m`` series of one entity."""
    values = np.asarray(values, dtype=np.float64)
    if len(t) == 0:
        return
    m = values.shape[1]
    column = Column(rr.Scalars.descriptor_scalars(), pa.array(values.reshape(-1), type=pa.float64()), m)
    rec.send_columns(entity, indexes=[time_index(t)], columns=[column])
