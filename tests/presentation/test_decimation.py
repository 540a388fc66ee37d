"""Tests of calstudy.presentation.decimation: the samples kept for a viewer, whatever the blocks a run arrives in."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from calstudy.presentation.decimation import EqualValueRuns, SceneFrames, display_bins, extrema_indices


def test_extrema_indices_keep_every_bins_minimum_and_maximum_per_column():
    rng = np.random.default_rng(3)
    bins = np.sort(rng.integers(0, 40, size=500))
    values = rng.normal(size=(500, 3))
    keep = extrema_indices(bins, values)
    assert np.all(np.diff(keep) > 0)
    for b in np.unique(bins):
        members = np.flatnonzero(bins == b)
        kept = np.intersect1d(members, keep)
        if len(members) <= 2:
            assert np.array_equal(kept, members)
            continue
        for j in range(3):  # the kept samples reach the bin's extremes, independently of how they were found
            assert values[kept, j].max() == values[members, j].max()
            assert values[kept, j].min() == values[members, j].min()
        assert len(kept) <= 6


def _extrema_by_sorting(bins: np.ndarray, values: np.ndarray) -> np.ndarray:
    """extrema_indices by a stable sort per column (the writer's route before issue 12's write-time work)."""
    n = len(bins)
    values = values.reshape(n, -1)
    starts = np.flatnonzero(np.r_[True, bins[1:] != bins[:-1]])
    counts = np.diff(np.r_[starts, n])
    keep = np.repeat(counts <= 2, counts)
    for column in values.T:
        order = np.lexsort((column, bins))
        keep[order[starts]] = True
        keep[order[starts + counts - 1]] = True
    return np.flatnonzero(keep)


@pytest.mark.parametrize("seed", range(20))
def test_extrema_indices_pick_the_samples_a_stable_sort_picks_ties_included(seed):
    rng = np.random.default_rng(seed)
    n, m = int(rng.integers(1, 400)), int(rng.integers(1, 5))
    bins = np.sort(rng.integers(0, max(1, n // int(rng.integers(1, 30))), size=n))
    values = rng.integers(-3, 4, size=(n, m)).astype(float)  # many ties
    values[rng.random((n, m)) < 0.1] *= -0.0  # signed zeros compare equal
    assert np.array_equal(extrema_indices(bins, values), _extrema_by_sorting(bins, values))
    values[rng.random((n, m)) < 0.05] = np.nan  # the sorting route itself
    assert np.array_equal(extrema_indices(bins, values), _extrema_by_sorting(bins, values))


def test_display_bins_are_fixed_in_simulation_time():
    t = np.array([0.0, 0.09, 0.1, 0.25, 1.0])
    assert display_bins(t, 0.1).tolist() == [0, 0, 1, 2, 10]
    assert display_bins(t, 0.0).tolist() == [0, 1, 2, 3, 4]  # no width: a bin per sample, nothing decimated


def test_runs_of_equal_values_keep_their_ends_whatever_the_blocks():
    rng = np.random.default_rng(5)
    values = np.repeat(rng.integers(0, 3, size=(60, 2)).astype(float), rng.integers(1, 9, size=60), axis=0)
    t = np.arange(len(values), dtype=float)
    once_t, once_v = EqualValueRuns().filter("e", t, values, final=True)
    # independent route: a sample is dropped exactly when it equals both its neighbours
    same = np.all(values[1:] == values[:-1], axis=1)
    expected = np.flatnonzero(~(np.r_[False, same] & np.r_[same, False]))
    np.testing.assert_array_equal(once_t, t[expected])
    np.testing.assert_array_equal(once_v, values[expected])
    assert len(once_t) < len(t)
    for _ in range(5):  # cut into blocks (empty ones too): the same samples
        runs, cuts = EqualValueRuns(), np.sort(rng.integers(0, len(t), size=8))
        parts = [runs.filter("e", t[a:b], values[a:b], final=False) for a, b in itertools.pairwise([0, *cuts, len(t)])]
        parts.append(runs.filter("e", t[:0], values[:0], final=True))
        np.testing.assert_array_equal(np.concatenate([p[0] for p in parts]), once_t)


@pytest.mark.parametrize(("every", "rate"), [(1, 300.0), (3, 300.0), (4, None), (1, None), (2, 0.0)])
def test_scene_frames_are_the_first_sample_of_each_slot_whatever_the_blocks(every, rate):
    rng = np.random.default_rng(11)
    t = np.cumsum(rng.uniform(1e-4, 2e-3, size=2000))
    once = SceneFrames(every, rate).select(t)
    # independent route: every `every`-th sample, then the first of each slot floor(t * rate)
    candidates = np.arange(0, len(t), every)
    if rate:
        slots = np.floor(t[candidates] * rate)
        candidates = candidates[np.r_[True, slots[1:] != slots[:-1]]]
    np.testing.assert_array_equal(once, candidates)
    for _ in range(5):
        frames, cuts = SceneFrames(every, rate), np.sort(rng.integers(0, len(t), size=9))
        parts = [a + frames.select(t[a:b]) for a, b in itertools.pairwise([0, *cuts, len(t)])]
        np.testing.assert_array_equal(np.concatenate(parts), once)
