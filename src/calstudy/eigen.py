"""Eigenanalysis of the linearised equations: ``det(λ² M + λ D + K + N) = 0``.

The first-order pencil ``A x = λ B x`` (:meth:`LinearSystem.first_order`) is
solved as a generalised eigenproblem (LAPACK ``ggev`` through
:func:`scipy.linalg.eig`, batched over parameter points) with right and left
eigenvectors; no inverse of ``M`` is formed.

Each eigenvalue gets the growth rate ``σ = Re λ`` (1/s), the frequency
``Im λ / 2π`` (Hz), the damping ratio ``ζ = -Re λ / |λ|`` and its condition
number ``κ = ‖y‖ ‖x‖ / |yᴴ B x|`` (Wilkinson's, for the pencil): near the
Jordan blocks of Sec. 2 (double eigenvalues) ``κ`` grows without bound and
eigenvalues become hypersensitive.

Examples
--------
>>> from calstudy.models import get_model
>>> from calstudy.linearization import linearize
>>> from calstudy.eigen import eigenanalysis
>>> model = get_model("two-roller")
>>> eig = eigenanalysis(linearize(model, model.parameters()))
>>> [round(float(f), 1) for f in eig.frequency_hz[eig.positive]]
[17.2, 27.4, 30.6, 185.2]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .linearization import LinearSystem

__all__ = ["Eigenanalysis", "eigenanalysis", "ordered_eigenvalues"]


@dataclass(frozen=True)
class Eigenanalysis:
    """Eigenvalues and eigenvectors of a linear system (one point or a grid).

    Eigenvalues are ordered per point: first those with ``Im λ >= 0`` in
    ascending frequency, then the rest (the complex conjugates) likewise.

    Attributes
    ----------
    eigenvalues
        ``λ`` (1/s), shape ``(..., 2n)``.
    right, left
        Right and left eigenvectors of the pencil as columns, ``(..., 2n, 2n)``:
        ``A x = λ B x``, ``yᴴ A = λ yᴴ B``. Right eigenvectors have unit norm
        and their largest displacement component real and positive; left
        eigenvectors are scaled so that ``yᴴ B x = 1``.
    condition
        Eigenvalue condition numbers ``‖y‖ ‖x‖ / |yᴴ B x|``.
    system
        The linear system analysed.
    """

    eigenvalues: np.ndarray
    right: np.ndarray
    left: np.ndarray
    condition: np.ndarray
    system: LinearSystem

    @property
    def growth_rate(self) -> np.ndarray:
        """``σ = Re λ`` (1/s); positive means self-excited vibration."""
        return self.eigenvalues.real

    @property
    def frequency_hz(self) -> np.ndarray:
        """``Im λ / 2π`` (Hz)."""
        return self.eigenvalues.imag / (2.0 * np.pi)

    @property
    def damping_ratio(self) -> np.ndarray:
        """``ζ = -Re λ / |λ|`` (negative for growing modes)."""
        return -self.eigenvalues.real / np.abs(self.eigenvalues)

    @property
    def positive(self) -> np.ndarray:
        """Index of the ``n`` eigenvalues with ``Im λ >= 0`` (the first ``n`` after ordering)."""
        return np.arange(len(self.system.dofs))

    @property
    def mode_shapes(self) -> np.ndarray:
        """Displacement part of the right eigenvectors, ``(..., n, 2n)``."""
        return self.right[..., : len(self.system.dofs), :]

    def table(self) -> list[dict[str, float]]:
        """One row per eigenvalue with ``Im λ >= 0`` in ascending frequency (single point)."""
        if self.eigenvalues.ndim != 1:
            raise ValueError("table() needs a single parameter point")
        return [
            {
                "growth_rate": float(self.growth_rate[i]),
                "frequency_hz": float(self.frequency_hz[i]),
                "damping_ratio": float(self.damping_ratio[i]),
                "condition_number": float(self.condition[i]),
            }
            for i in range(len(self.eigenvalues))
            if self.eigenvalues[i].imag >= 0.0
        ]


def ordered_eigenvalues(lam: np.ndarray) -> np.ndarray:
    """Index that orders each row: ``Im >= 0`` first, each group by ``|Im|`` then ``Re``."""
    key_group = (lam.imag < 0).astype(float)
    # lexsort: last key is primary
    return np.lexsort((lam.real, np.abs(lam.imag), key_group), axis=-1)


def eigenanalysis(system: LinearSystem) -> Eigenanalysis:
    """Solve the generalised eigenproblem of ``system`` with left and right eigenvectors."""
    a, b = system.first_order()
    lam, left, right = scipy.linalg.eig(a, b, left=True, right=True)
    order = ordered_eigenvalues(lam)
    lam = np.take_along_axis(lam, order, axis=-1)
    right = np.take_along_axis(right, order[..., None, :], axis=-1)
    left = np.take_along_axis(left, order[..., None, :], axis=-1)
    n = len(system.dofs)
    # normalise right vectors: unit norm, largest displacement component real positive
    right = right / np.linalg.norm(right, axis=-2, keepdims=True)
    idx = np.argmax(np.abs(right[..., :n, :]), axis=-2)[..., None, :]
    pivot = np.take_along_axis(right, idx, axis=-2)
    right = right * (np.abs(pivot) / pivot)
    bx = b.astype(complex) @ right
    ybx = np.sum(np.conj(left) * bx, axis=-2)  # yᴴ B x per column
    cond = np.linalg.norm(left, axis=-2) * np.linalg.norm(right, axis=-2) / np.abs(ybx)
    left = left / np.conj(ybx)[..., None, :]
    return Eigenanalysis(eigenvalues=lam, right=right, left=left, condition=cond, system=system)
