"""Where growth rates cross zero: a one-axis sweep's critical values, a map's stability boundary.

Both are found by root-finding on the linearised model between grid points where the sign
changes (STUDY §5), not read off the grid (:mod:`calstudy.numerics.roots`: brentq, in the
logarithm on a log axis). A one-axis sweep follows each tracked mode to its first crossing
(:func:`critical_values`); a map traces ``max σ = 0`` on every grid line between two grid points
of opposite sign (:func:`stability_boundary`, all roots in one batch per iteration). A σ within
its round-off bound counts as zero (no spurious crossings).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from calstudy.data.axes import SweepSpec
from calstudy.numerics.roots import root_on_axis, roots_on_axes
from calstudy.physics.models import get_model
from calstudy.studies.sweep_points import BLOCK, eigen_block, premise_margins

__all__ = ["critical_values", "stability_boundary"]


def _tracked_sigma(spec: SweepSpec, values: Sequence[float], target: complex) -> float:
    """Growth rate at axis values, of the eigenvalue nearest ``target``."""
    model = get_model(spec.model)
    out = eigen_block(model, spec.parameters_at([np.asarray(v) for v in values]))
    lam = out["lam"]
    return float(lam[np.argmin(np.abs(lam - target))].real)


def _crossing(
    spec: SweepSpec, lam_a: complex, lam_b: complex, a: float, b: float, log: bool, depth: int = 3
) -> tuple[float, complex]:
    """Root of the growth rate of the tracked mode between grid values ``a`` and ``b``.

    The mode's eigenvalue is ``lam_a`` at ``a`` and ``lam_b`` at ``b`` (signs of σ differ). The
    root-finder follows the eigenvalue nearest the midpoint ``(lam_a + lam_b)/2``; near a veering
    or a coalescence another eigenvalue can be nearest at one end, and the bracket is lost. Then
    the mode is continued from ``a`` to ``b`` in small steps (nearest eigenvalue to the previous
    one) and the root is sought on the step where its σ changes sign. Returns the root and the
    eigenvalue the root-finder followed there.
    """
    target = 0.5 * (lam_a + lam_b)
    f = lambda x, t=target: _tracked_sigma(spec, [x], t)  # noqa: E731
    if f(a) * f(b) < 0 or depth == 0:
        return root_on_axis(f, a, b, log), target
    xs = np.geomspace(a, b, 33) if log else np.linspace(a, b, 33)
    out = eigen_block(get_model(spec.model), spec.parameters_at([xs]))
    path = [lam_a]
    for row in out["lam"][1:]:
        path.append(row[np.argmin(np.abs(row - path[-1]))])
    sigma = np.real(path)
    i = int(np.nonzero(sigma[:-1] * sigma[1:] <= 0)[0][0]) if np.any(sigma[:-1] * sigma[1:] <= 0) else 0
    return _crossing(spec, path[i], path[i + 1], float(xs[i]), float(xs[i + 1]), log, depth - 1)


def _signed(sigma: np.ndarray, tol: np.ndarray) -> np.ndarray:
    """Sign of σ, 0 where it is zero within round-off (no spurious crossings)."""
    return np.where(np.abs(sigma) <= tol, 0.0, np.sign(sigma))


def critical_values(spec: SweepSpec, lam: np.ndarray, tol: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per tracked mode of a one-axis sweep: critical value, frequency there, number of crossings
    and the smallest premise margin at the critical value (premises evaluated at the root itself).

    ``lam`` and ``tol`` are the tracked eigenvalues and their round-off bounds ``(point, mode)``;
    the critical value is the first crossing (:func:`_crossing`; NaN: none).
    """
    axis = spec.axes[0]
    n = lam.shape[-1]
    crit = np.full(n, np.nan)
    freq = np.full(n, np.nan)
    min_margin = np.full(n, np.nan)
    count = np.zeros(n, dtype=int)
    sigma = _signed(lam.real, tol)
    for j in range(n):
        changes = np.nonzero(sigma[:-1, j] * sigma[1:, j] < 0)[0]
        count[j] = len(changes)
        if len(changes) == 0:
            continue
        k = changes[0]
        a, b = axis.values[k], axis.values[k + 1]
        v, target = _crossing(spec, lam[k, j], lam[k + 1, j], a, b, axis.spacing == "log" and a > 0)
        crit[j] = v
        model = get_model(spec.model)
        p_root = spec.parameters_at([np.asarray(v)])
        out = eigen_block(model, p_root)
        freq[j] = float(out["lam"][np.argmin(np.abs(out["lam"] - target))].imag / (2 * math.pi))
        _, margin = premise_margins(model, p_root, frequencies_hz=np.array([abs(freq[j])]))
        min_margin[j] = float(np.min(margin))
    return crit, freq, count, min_margin


def _max_sigma_many(spec: SweepSpec, values0: np.ndarray, values1: np.ndarray) -> np.ndarray:
    """Largest growth rate at each point ``(values0[i], values1[i])`` of the two axes."""
    model = get_model(spec.model)
    out = np.empty(len(values0))
    for start in range(0, len(values0), BLOCK):
        sel = slice(start, start + BLOCK)
        out[sel] = eigen_block(model, spec.parameters_at([values0[sel], values1[sel]]))["lam"].real.max(axis=-1)
    return out


def stability_boundary(spec: SweepSpec, smax: np.ndarray, tol: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Boundary points max σ = 0 of a map by root-finding on every grid line between two grid points of opposite sign.

    ``smax`` is max σ on the grid, ``tol`` the round-off bound of the least stable mode there.
    First along the second axis (row by row), then along the first (column by column); each root
    as :func:`calstudy.numerics.roots.root_on_axis` finds it, all of them at once
    (:func:`calstudy.numerics.roots.roots_on_axes`: one batch of eigenanalyses per iteration).
    Returns the boundary points' values on the two axes (empty: no sign change).
    """
    a0, a1 = spec.axes
    signs = _signed(smax, tol)
    i_row, k_row = np.nonzero(signs[:, :-1] * signs[:, 1:] < 0)  # row i, between a1[k] and a1[k + 1]
    j_col, k_col = np.nonzero((signs[:-1, :] * signs[1:, :] < 0).T)  # column j, between a0[k] and a0[k + 1]
    fixed = np.concatenate([a0.values[i_row], a1.values[j_col]])
    lo = np.concatenate([a1.values[k_row], a0.values[k_col]])
    hi = np.concatenate([a1.values[k_row + 1], a0.values[k_col + 1]])
    along0 = np.r_[np.zeros(len(i_row), bool), np.ones(len(j_col), bool)]  # the root lies on axis 0
    log = np.where(along0, a0.spacing == "log", a1.spacing == "log")
    if not len(fixed):
        return np.empty(0), np.empty(0)

    def f(index: np.ndarray, x: np.ndarray) -> np.ndarray:
        return _max_sigma_many(spec, np.where(along0[index], x, fixed[index]), np.where(along0[index], fixed[index], x))

    roots = roots_on_axes(f, lo, hi, log)
    return np.where(along0, roots, fixed), np.where(along0, fixed, roots)
