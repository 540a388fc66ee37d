"""Following modes through a parameter sweep (STUDY §5).

LAPACK returns eigenvalues in no particular order, and nearby modes veer
(approach and repel, exchanging their shapes) or cross (pass through each
other with their shapes intact). Sorting by frequency swaps labels at every
crossing; following shapes alone swaps them at every veering. Here each step
is matched to the previous one by optimal assignment
(:func:`scipy.optimize.linear_sum_assignment`) on the cost

    c_ij = (|λ̃_i - λ_j| / δ_i)² + w (1 - MAC_ij)

where ``λ̃_i`` is mode ``i``'s eigenvalue linearly extrapolated from the two
previous steps, ``δ_i`` its distance to the nearest other eigenvalue of the
previous step (so jumping to a neighbour costs about 1), and ``MAC`` the modal
assurance criterion of the mode shapes. Within a veering the eigenvalue term
keeps each label on its continuous branch; at a crossing, where both
assignments are equally close in λ, the shapes decide.

:func:`track_modes` follows one path of steps; :func:`track_modes_2d` a grid (the first column,
then every row); :func:`track_rows` every row of a grid at once, minimising the same cost over
every assignment at once for a few modes (a stability map's chunk, :mod:`calstudy.studies.sweep`).

Examples
--------
>>> import numpy as np
>>> lam = np.array([[1j, 2j], [2.1j, 0.9j]])
>>> shapes = np.array([[[1, 0], [0, 1]], [[0, 1], [1, 0]]], dtype=complex)
>>> track_modes(lam, shapes)[1].tolist()
[1, 0]
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy.optimize import linear_sum_assignment

__all__ = ["ALL_ASSIGNMENTS_MAX_MODES", "SHAPE_WEIGHT", "mac_matrix", "track_modes", "track_modes_2d", "track_rows"]

#: Weight of the shape term against the eigenvalue term.
SHAPE_WEIGHT = 1.0
#: Modes up to which :func:`track_rows` tries every assignment at once (n! of them) instead of one
#: :func:`scipy.optimize.linear_sum_assignment` per step.
ALL_ASSIGNMENTS_MAX_MODES = 6


def mac_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Modal assurance criterion between the columns of ``a`` and of ``b`` (``(..., ndof, n)`` each).

    ``MAC_ij = |a_iᴴ b_j|² / (|a_i|² |b_j|²)`` in [0, 1], over the leading axes at once.
    """
    num = np.abs(np.conj(a).swapaxes(-1, -2) @ b) ** 2
    den = np.sum(np.abs(a) ** 2, axis=-2)[..., :, None] * np.sum(np.abs(b) ** 2, axis=-2)[..., None, :]
    return num / np.where(den > 0, den, 1.0)


def _nearest_gap(lam: np.ndarray) -> np.ndarray:
    """Distance of each eigenvalue to the nearest other one on the last axis (``|λ|`` where none is apart)."""
    d = np.abs(lam[..., :, None] - lam[..., None, :])
    n = lam.shape[-1]
    d[..., np.arange(n), np.arange(n)] = np.inf
    gap = d.min(axis=-1)
    fallback = np.maximum(np.abs(lam), 1e-300)
    return np.where(np.isfinite(gap) & (gap > 0), gap, fallback)


def track_modes(eigenvalues: np.ndarray, shapes: np.ndarray, weight: float = SHAPE_WEIGHT) -> np.ndarray:
    """Permutations that make column ``j`` the same physical mode at every step.

    Parameters
    ----------
    eigenvalues
        ``(steps, n)`` eigenvalues per step (one per mode, e.g. those with Im λ >= 0).
    shapes
        ``(steps, ndof, n)`` mode shapes as columns.
    weight
        Weight ``w`` of the MAC term.

    Returns
    -------
    numpy.ndarray
        ``perm`` of shape ``(steps, n)``: the tracked mode ``j`` at step ``k`` is
        raw column ``perm[k, j]``; ``perm[0]`` is the identity.
    """
    steps, n = eigenvalues.shape
    perm = np.empty((steps, n), dtype=int)
    perm[0] = np.arange(n)
    for k in range(1, steps):
        prev = eigenvalues[k - 1, perm[k - 1]]
        pred = prev if k < 2 else 2.0 * prev - eigenvalues[k - 2, perm[k - 2]]
        gap = _nearest_gap(prev)
        cur = eigenvalues[k]
        dist = (np.abs(pred[:, None] - cur[None, :]) / gap[:, None]) ** 2
        mac = mac_matrix(shapes[k - 1][:, perm[k - 1]], shapes[k])
        rows, cols = linear_sum_assignment(dist + weight * (1.0 - mac))
        perm[k, rows] = cols
    return perm


def track_modes_2d(eigenvalues: np.ndarray, shapes: np.ndarray, weight: float = SHAPE_WEIGHT) -> np.ndarray:
    """Tracking on a 2-D grid: along the first axis at ``[:, 0]``, then along the second axis of every row.

    ``eigenvalues`` ``(n0, n1, n)``, ``shapes`` ``(n0, n1, ndof, n)``; returns ``perm`` ``(n0, n1, n)``.
    """
    n0, n1, n = eigenvalues.shape
    perm = np.empty((n0, n1, n), dtype=int)
    first = track_modes(eigenvalues[:, 0], shapes[:, 0], weight)
    for i in range(n0):
        lam_row = eigenvalues[i].copy()
        shp_row = shapes[i].copy()
        # start each row in the labelling of the first column
        lam_row[0] = lam_row[0, first[i]]
        shp_row[0] = shp_row[0][:, first[i]]
        row = track_modes(lam_row, shp_row, weight)
        perm[i, 0] = first[i]
        perm[i, 1:] = row[1:]
    return perm


def track_rows(eigenvalues: np.ndarray, shapes: np.ndarray, weight: float = SHAPE_WEIGHT) -> np.ndarray:
    """:func:`track_modes` along the second axis of every row, all rows at once.

    Parameters
    ----------
    eigenvalues
        ``(rows, steps, n)``.
    shapes
        ``(rows, steps, ndof, n)``, mode shapes as columns.
    weight
        Weight of the MAC term.

    Returns
    -------
    numpy.ndarray
        ``perm`` ``(rows, steps, n)``: ``perm[r]`` is ``track_modes(eigenvalues[r], shapes[r])``.
        The same cost (extrapolated-eigenvalue distance over the nearest gap, plus ``weight``
        (1 - MAC)) is minimised over every one of the ``n!`` assignments at once, for up to
        :data:`ALL_ASSIGNMENTS_MAX_MODES` modes (the optimum
        :func:`scipy.optimize.linear_sum_assignment` finds, unless two assignments cost exactly
        the same); more modes: one call of :func:`track_modes` per row.
    """
    rows, steps, n = eigenvalues.shape
    if n > ALL_ASSIGNMENTS_MAX_MODES:
        perm = np.empty((rows, steps, n), dtype=int)
        for r in range(rows):
            perm[r] = track_modes(eigenvalues[r], shapes[r], weight)
        return perm
    assignments = np.array(list(itertools.permutations(range(n))), dtype=int)  # (P, n)
    picks = np.zeros((n * n, len(assignments)))  # picks[i n + j, p] = 1 where assignment p maps mode i to column j
    picks[np.arange(n)[None, :] * n + assignments, np.arange(len(assignments))[:, None]] = 1.0
    lam = np.ascontiguousarray(np.swapaxes(eigenvalues, 0, 1))  # (steps, rows, n): each step contiguous
    vec = np.ascontiguousarray(np.swapaxes(shapes, 0, 1))
    perm = np.empty((steps, rows, n), dtype=int)
    perm[0] = np.arange(n)
    for k in range(1, steps):
        prev = np.take_along_axis(lam[k - 1], perm[k - 1], axis=-1)
        pred = prev if k < 2 else 2.0 * prev - np.take_along_axis(lam[k - 2], perm[k - 2], axis=-1)
        gap = _nearest_gap(prev)
        dist = (np.abs(pred[:, :, None] - lam[k][:, None, :]) / gap[:, :, None]) ** 2
        mac = mac_matrix(np.take_along_axis(vec[k - 1], perm[k - 1][:, None, :], axis=-1), vec[k])
        cost = dist + weight * (1.0 - mac)
        total = cost.reshape(rows, n * n) @ picks  # (rows, P): the cost of every assignment
        perm[k] = assignments[np.argmin(total, axis=-1)]
    return np.ascontiguousarray(np.swapaxes(perm, 0, 1))
