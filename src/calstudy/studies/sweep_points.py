"""The linearised model at a batch of a sweep's points: its modes, its premises, each mode's validity.

The stages of a sweep (:mod:`calstudy.studies.sweep`, :mod:`calstudy.studies.critical`) and a
simulation's premises (:mod:`calstudy.studies.simulation`) evaluate points through these:
:func:`eigen_block` (eigenvalues, condition numbers and mode shapes of the modes, Im λ >= 0),
:func:`premise_margins` (the model's premises, :mod:`calstudy.physics.premises`, stacked on a
last axis) and :func:`mode_validity` (each mode judged with its own period); on a sweep's grid,
block by block (:func:`grid_blocks`, :func:`grid_premise_margins`, :func:`grid_mode_validity`);
the grid's reference point (:func:`reference_index`) and a mode's label (:func:`mode_label`).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence

import numpy as np

from calstudy.data.axes import SweepSpec
from calstudy.numerics.eigen import eigenanalysis, least_stable_frequency_hz
from calstudy.numerics.linearization import linearize
from calstudy.physics.models import NipModel, get_model
from calstudy.physics.parameters import Parameters
from calstudy.physics.premises import applicable_premises, premises, quasi_stationary_margin

__all__ = [
    "BLOCK",
    "eigen_block",
    "grid_blocks",
    "grid_mode_validity",
    "grid_premise_margins",
    "mode_label",
    "mode_validity",
    "premise_margins",
    "reference_index",
]

#: Grid points linearised at once (bounds the memory of the vectorised stage).
BLOCK = 2048


def premise_margins(
    model: NipModel,
    p: Parameters,
    q: np.ndarray | None = None,
    qdot: np.ndarray | None = None,
    *,
    frequencies_hz: np.ndarray | None = None,
) -> tuple[tuple[str, ...], np.ndarray]:
    """The model's premises and their margins, stacked on a last axis (one entry per premise).

    Parameters
    ----------
    model, p
        The model and a parameter point or batch (shape ``B``).
    q, qdot
        States (leading axes ``S``, last axis the dofs); default the steady state.
    frequencies_hz
        Modal frequencies ``(..., modes)`` for the quasi-stationary premise
        (:func:`calstudy.physics.premises.premises`).

    Returns
    -------
    names, margins
        :func:`calstudy.physics.premises.applicable_premises` of the model, and the margins
        (dimensionless, > 0: holds) with shape ``(*broadcast(B, S), len(names))``.
    """
    names = applicable_premises(model)
    checks = premises(model, p, q, qdot, frequencies_hz=frequencies_hz)
    arrays = [np.asarray(checks[name].margin, float) for name in names]
    shape = np.broadcast_shapes(*(a.shape for a in arrays))
    return tuple(names), np.stack([np.broadcast_to(a, shape) for a in arrays], axis=-1)


def mode_validity(
    model: NipModel, p: Parameters, names: Sequence[str], margin: np.ndarray, frequencies_hz: np.ndarray
) -> np.ndarray:
    """Per mode: every premise but the quasi-stationary one holds (``margin``, from
    :func:`premise_margins`) and the mode's own period satisfies the quasi-stationary premise.

    ``frequencies_hz`` has ``p``'s batch shape plus a trailing mode axis; returns int8 of that shape.
    """
    others = [i for i, name in enumerate(names) if name != "quasi_stationary_nip"]
    rest = np.all(margin[..., others] > 0, axis=-1)
    if "quasi_stationary_nip" not in names:
        return np.broadcast_to(rest[..., None], np.shape(frequencies_hz)).astype(np.int8)
    own = quasi_stationary_margin(model, p, np.asarray(frequencies_hz, float))
    return (rest[..., None] & (own > 0)).astype(np.int8)


def eigen_block(model: NipModel, p: Parameters, batch_points: int | None = None) -> dict[str, np.ndarray]:
    """Eigenvalues, condition numbers and mode shapes of the modes at ``p``: one block of ``batch_points`` in all."""
    eig = eigenanalysis(linearize(model, p), batch_points=batch_points)
    n = len(model.dofs)
    lam = eig.eigenvalues[..., :n]
    shapes = eig.mode_shapes[..., :n]  # (..., ndof, n)
    return {
        "lam": lam,
        "cond": eig.condition[..., :n],
        "shapes": np.swapaxes(shapes, -1, -2),  # (..., mode, dof)
    }


def mode_label(frequency_hz: float, shape: np.ndarray, dofs: Sequence[str]) -> str:
    """Describe a mode: frequency and dominant degrees of freedom.

    For two rollers with both ``y`` large, says whether the rollers move
    together (``y1`` and ``y2`` of opposite sign, since ``y2`` points down)
    or squeeze the nip.
    """
    w = np.abs(shape) ** 2
    w = w / w.sum()
    dominant = [d for d, wi in zip(dofs, w, strict=True) if wi > 0.1] or [dofs[int(np.argmax(w))]]
    text = f"{frequency_hz:.1f} Hz, " + "+".join(dominant)
    if {"y1", "y2"} <= set(dominant):
        i1, i2 = list(dofs).index("y1"), list(dofs).index("y2")
        together = np.real(shape[i1] * np.conj(shape[i2])) < 0
        text += " (rollers moving together)" if together else " (squeezing the nip)"
    return text


def reference_index(spec: SweepSpec) -> tuple[int, ...]:
    """Grid index nearest the base point: axis value 1 for relative axes, the base value of
    the axis's first key for absolute ones (the middle of the axis if the base lies outside)."""
    base = get_model(spec.model).parameters(spec.base)
    idx = []
    for a in spec.axes:
        target = 1.0 if a.relative else float(base[a.keys[0]])
        if a.values.min() <= target <= a.values.max():
            if a.spacing == "log" and target > 0:
                idx.append(int(np.argmin(np.abs(np.log(a.values / target)))))
            else:
                idx.append(int(np.argmin(np.abs(a.values - target))))
        else:
            idx.append(len(a.values) // 2)
    return tuple(idx)


def grid_blocks(spec: SweepSpec, block: int = BLOCK) -> Iterator[tuple[slice, Parameters]]:
    """``(slice, parameters)`` over the flattened grid in blocks of ``block`` points."""
    mesh = [m.ravel() for m in np.meshgrid(*[a.values for a in spec.axes], indexing="ij")]
    for start in range(0, mesh[0].size, block):
        sl = slice(start, start + block)
        yield sl, spec.parameters_at([v[sl] for v in mesh])


def grid_mode_validity(spec: SweepSpec, model: NipModel, names: Sequence[str], margin: np.ndarray, lam: np.ndarray) -> np.ndarray:
    """:func:`mode_validity` on the grid ``(*shape, mode)`` of the tracked modes."""
    flat_margin = margin.reshape((-1, margin.shape[-1]))
    flat_f = np.abs(lam.reshape((-1, lam.shape[-1])).imag) / (2 * math.pi)
    out = np.empty(flat_f.shape, np.int8)
    for sl, p in grid_blocks(spec):
        out[sl] = mode_validity(model, p, names, flat_margin[sl], flat_f[sl])
    return out.reshape(lam.shape)


def grid_premise_margins(spec: SweepSpec, model: NipModel, lam: np.ndarray) -> tuple[tuple[str, ...], np.ndarray]:
    """Premise margins on the grid ``(*shape, premise)``, each point judged with its least stable
    mode (no tracking needed); ``lam`` are the grid's eigenvalues ``(*shape, mode)``."""
    names = applicable_premises(model)
    flat_f = least_stable_frequency_hz(lam.reshape((-1, lam.shape[-1])))[:, None]
    margin = np.empty((flat_f.shape[0], len(names)))
    for sl, p in grid_blocks(spec):
        _, m = premise_margins(model, p, frequencies_hz=flat_f[sl])
        margin[sl] = np.broadcast_to(m, (flat_f[sl].shape[0], len(names)))
    return tuple(names), margin.reshape((*spec.shape, len(names)))
