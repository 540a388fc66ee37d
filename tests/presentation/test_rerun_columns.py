"""Tests of calstudy.presentation.rerun_columns: the writer's own Arrow columns against rerun's (issue 12: write time)."""

from __future__ import annotations

import numpy as np
import pyarrow as pa
import pytest
import rerun as rr

from calstudy.presentation.rerun_columns import TIMELINE, Column, strips_array, time_index, vec2_array


def _arrow(columns) -> list[tuple[str, pa.Array]]:
    return [(str(c.component_descriptor()), c.as_arrow_array()) for c in columns]


def test_arrow_columns_equal_reruns_own_conversion():
    rng = np.random.default_rng(7)
    counts = np.array([2, 0, 1, 3])  # points per row, an empty row included
    points = rng.normal(size=(int(counts.sum()), 2))
    ours = Column(rr.Points2D.descriptor_positions(), vec2_array(points), counts)
    assert _arrow([ours]) == _arrow(rr.Points2D.columns(positions=points).partition(counts))

    lengths = np.array([3, 1, 5, 2, 2])  # points per strip; rows of 2 and 3 strips
    strip_points = rng.normal(size=(int(lengths.sum()), 2))
    strips = np.split(strip_points, np.cumsum(lengths)[:-1])
    ours = Column(rr.LineStrips2D.descriptor_strips(), strips_array(strip_points, lengths), [2, 3])
    assert _arrow([ours]) == _arrow(rr.LineStrips2D.columns(strips=strips).partition([2, 3]))

    values = rng.normal(size=(4, 3))
    ours = Column(rr.Scalars.descriptor_scalars(), pa.array(values.reshape(-1)), 3)
    assert _arrow([ours]) == _arrow(rr.Scalars.columns(scalars=values.reshape(-1)).partition([3] * 4))


def test_row_lengths_that_do_not_add_up_are_refused():
    with pytest.raises(ValueError, match="row lengths sum to 4, the batch has 3 items"):
        Column(rr.Scalars.descriptor_scalars(), pa.array([1.0, 2.0, 3.0]), [2, 2])


def test_times_are_rounded_to_the_nearest_nanosecond():
    t = np.array([0.0, 1e-9 * 2.6, 0.1 + 0.2, 35.3])
    column = time_index(t)
    assert column.timeline_name() == TIMELINE
    ns = column.as_arrow_array().cast(pa.int64()).to_numpy()
    np.testing.assert_array_equal(ns, [0, 3, 300_000_000, 35_300_000_000])
    assert np.max(np.abs(ns * 1e-9 - t)) <= 0.5e-9
