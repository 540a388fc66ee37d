"""Tests of calstudy.presentation.recording_entities: the 2D frames and colours the writer logs."""

from __future__ import annotations

import numpy as np
import rerun as rr

from calstudy.presentation.recording_entities import ROLLER_COLOURS, scene_rows, screen
from calstudy.presentation.scene import scene
from tests.presentation.test_scene import synthetic_trajectory


def test_sticking_point_colours_are_reruns_rgba():
    """The colours packed by the writer (0xRRGGBBAA) read back as rerun's own conversion of the same RGB triples."""
    rgb = np.array([ROLLER_COLOURS[r] for r in ("upper", "lower")], dtype=np.uint8)
    ours = (rgb.astype(np.uint32) @ np.array([1 << 24, 1 << 16, 1 << 8], dtype=np.uint32)) | np.uint32(255)
    theirs = rr.components.ColorBatch(rgb).as_arrow_array().to_numpy()
    assert np.array_equal(ours, theirs)


def test_rows_of_a_scene_are_the_scene_of_those_rows():
    """The first block's frames are taken from the scene of the whole block (RecordingWriter._start)."""
    for model in ("two-roller", "single-slip", "two-roller-stick"):
        ds = synthetic_trajectory(model, amplitude=250e-6, duration=0.03, growth=-1.0)
        rows = np.arange(0, ds.sizes["time"], 7)
        whole = scene_rows(scene(ds, exaggeration=50.0), rows)
        direct = scene(ds.isel(time=rows), exaggeration=50.0)
        assert np.array_equal(whole.time, direct.time)
        for view, names in (("rollers", ("centres", "line_of_centres")), ("nip", ("paper", "surfaces", "nip_marks", "sticking"))):
            for name in names:
                a, b = getattr(getattr(whole, view), name), getattr(getattr(direct, view), name)
                assert np.array_equal(a, b, equal_nan=True), (model, view, name)


def test_screen_flips_y_and_stretches_heights_without_touching_its_input():
    points = np.array([[1.0, 2.0], [-3.0, -0.5]])
    assert screen(points, 4.0).tolist() == [[1.0, -8.0], [-3.0, 2.0]]
    assert points.tolist() == [[1.0, 2.0], [-3.0, -0.5]]
