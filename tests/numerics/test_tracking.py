"""Mode tracking through veerings and crossings (STUDY §5); all rows of a grid at once."""

from __future__ import annotations

import numpy as np
import pytest

from calstudy.numerics import tracking
from calstudy.numerics.tracking import mac_matrix, track_modes, track_modes_2d, track_rows


def _family(coupling: float, k2: np.ndarray, shuffle: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Undamped 2-dof oscillator K = [[1, c], [c, k2]] (M = I): λ = i sqrt(eig K), in random order."""
    rng = np.random.default_rng(7)
    lams, shapes = [], []
    for k in k2:
        w2, vec = np.linalg.eigh(np.array([[1.0, coupling], [coupling, k]]))
        lam = 1j * np.sqrt(w2)
        order = rng.permutation(2) if shuffle else np.arange(2)
        lams.append(lam[order])
        shapes.append(vec[:, order].astype(complex) * np.exp(1j * rng.uniform(0, 2 * np.pi, 2)))  # arbitrary phase
    return np.array(lams), np.array(shapes)


def test_crossing_keeps_each_shape() -> None:
    """No coupling: the frequencies cross at k2 = 1 and each label keeps its shape."""
    k2 = np.linspace(0.5, 1.5, 41)
    lam, shapes = _family(0.0, k2)
    perm = track_modes(lam, shapes)
    tracked = np.take_along_axis(shapes, perm[:, None, :], axis=-1)
    first = tracked[0]
    for k in range(len(k2)):
        mac = mac_matrix(first, tracked[k])
        assert np.all(np.diag(mac) > 0.999)
    f = np.take_along_axis(lam, perm, axis=-1).imag
    # the labels do cross in frequency: sorting would have swapped them
    assert np.sign(f[0, 0] - f[0, 1]) != np.sign(f[-1, 0] - f[-1, 1])


def test_veering_keeps_each_branch() -> None:
    """Weak coupling: the eigenvalues veer (gap ~2c) and each label stays on its branch."""
    k2 = np.linspace(0.5, 1.5, 101)
    lam, shapes = _family(0.03, k2)
    perm = track_modes(lam, shapes)
    f = np.take_along_axis(lam, perm, axis=-1).imag
    lower = f[0].argmin()
    assert np.all(f[:, lower] < f[:, 1 - lower])  # never swapped
    # and the shapes did exchange across the veering: the tracked mode's shape rotated
    tracked = np.take_along_axis(shapes, perm[:, None, :], axis=-1)
    assert mac_matrix(tracked[0], tracked[-1])[lower, lower] < 0.05


@pytest.mark.parametrize("coupling", [0.0, 0.03])
def test_tracking_is_independent_of_lapack_order(coupling: float) -> None:
    k2 = np.linspace(0.5, 1.5, 61)
    a = _family(coupling, k2, shuffle=True)
    b = _family(coupling, k2, shuffle=False)
    fa = np.take_along_axis(a[0], track_modes(*a), axis=-1).imag
    fb = np.take_along_axis(b[0], track_modes(*b), axis=-1).imag
    # same set of curves, possibly with the labels of the first point exchanged
    if not np.allclose(fa[0], fb[0]):
        fb = fb[:, ::-1]
    np.testing.assert_allclose(fa, fb)


def test_two_dimensional_tracking_is_consistent_along_both_axes() -> None:
    k2 = np.linspace(0.5, 1.5, 31)
    rows = [_family(0.0, k2 + shift) for shift in np.linspace(0.0, 0.2, 5)]
    lam = np.stack([r[0] for r in rows])
    shapes = np.stack([r[1] for r in rows])
    perm = track_modes_2d(lam, shapes)
    tracked = np.take_along_axis(shapes, perm[..., None, :], axis=-1)
    ref = tracked[0, 0]
    for i in range(5):
        for k in range(31):
            assert np.all(np.diag(mac_matrix(ref, tracked[i, k])) > 0.999)


def _random_rows(rows: int, steps: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Slowly moving eigenvalues that cross and veer, shuffled per step as LAPACK would return them."""
    rng = np.random.default_rng(12)
    base = np.cumsum(rng.normal(scale=0.3, size=(rows, steps, n)) + 1j * rng.normal(scale=0.3, size=(rows, steps, n)), axis=1)
    shapes = rng.normal(size=(rows, steps, n, n)) + 1j * rng.normal(size=(rows, steps, n, n))
    shuffle = np.argsort(rng.random((rows, steps, n)), axis=-1)
    return np.take_along_axis(base, shuffle, axis=-1), np.take_along_axis(shapes, shuffle[:, :, None, :], axis=-1)


def test_row_tracking_of_random_spectra_is_track_modes() -> None:
    lam, shapes = _random_rows(6, 40, 4)
    perm = track_rows(lam, shapes)
    for i in range(len(lam)):
        np.testing.assert_array_equal(perm[i], track_modes(lam[i], shapes[i]))


def test_row_tracking_of_many_modes_calls_track_modes_per_row(monkeypatch: pytest.MonkeyPatch) -> None:
    """Above ALL_ASSIGNMENTS_MAX_MODES the rows are tracked one by one, to the same permutations."""
    lam, shapes = _random_rows(3, 20, 4)
    every = track_rows(lam, shapes)
    monkeypatch.setattr(tracking, "ALL_ASSIGNMENTS_MAX_MODES", 3)
    np.testing.assert_array_equal(track_rows(lam, shapes), every)


def test_mac_of_a_stack_is_the_mac_of_each_matrix() -> None:
    rng = np.random.default_rng(3)
    a = rng.normal(size=(5, 4, 3)) + 1j * rng.normal(size=(5, 4, 3))
    b = rng.normal(size=(5, 4, 3)) + 1j * rng.normal(size=(5, 4, 3))
    stacked = mac_matrix(a, b)
    for k in range(5):
        np.testing.assert_array_equal(stacked[k], mac_matrix(a[k], b[k]))
    assert np.all((0 <= stacked) & (stacked <= 1 + 1e-15))
