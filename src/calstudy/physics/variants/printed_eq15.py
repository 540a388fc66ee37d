"""Variant ``printed-eq15`` (erratum E4): the paper thickness in the angles with the printed signs of ``α0``.

Eq. (15) as printed, ``h = h_min + r1(1 - cos(α1 - α0) + r2(1 - cos(α2 + α0)))``, closes its
parenthesis after the ``r2`` term: that puts ``r1 r2`` (an area) next to a length and cannot be
meant. The reading closest to the print that is dimensionally sound moves the parenthesis only:

    h = h_min + r1 (1 - cos(α1 - α0)) + r2 (1 - cos(α2 + α0)),

with the printed signs of ``α0``. With Eq. (16) (``β1 = α1 + α0``, ``β2 = α2 - α0``, ``s = r_i sin β_i``)
this is ``h_min + r1 (1 - cos(β1 - 2α0)) + r2 (1 - cos(β2 + 2α0))``; the faithful form (Eq. (14))
has ``β1``, ``β2``. The nip entry solves ``h(s_hat) = h1`` (Newton's method from the faithful
entry); the paper is still truncated at ``s = 0``, where the printed form is not ``h_min`` when the
line of centres is tilted. At ``α0 = 0`` it is Eq. (14); the first-order change in ``α0``,
``2 α0 (r2 sin β2 - r1 sin β1)``, vanishes identically since ``r1 sin β1 = r2 sin β2 = s``: the
variant changes the forces at second order in ``x1 - x2`` only (both tested).
"""

from __future__ import annotations

import numpy as np

from calstudy.physics.models import NipModel
from calstudy.physics.variants._formulated import Thickness, with_slot

__all__ = ["PRINTED_THICKNESS", "build", "printed_depth", "printed_slope"]


def _angles(r1: np.ndarray, r2: np.ndarray, s: np.ndarray, sa: np.ndarray, ca: np.ndarray):
    alpha0 = np.arctan2(sa, ca)
    return np.arcsin(s / r1) - 2.0 * alpha0, np.arcsin(s / r2) + 2.0 * alpha0


def printed_depth(r1: np.ndarray, r2: np.ndarray, s: np.ndarray, sa: np.ndarray, ca: np.ndarray) -> np.ndarray:
    """``h - h_min = r1 (1 - cos(α1 - α0)) + r2 (1 - cos(α2 + α0))`` at ``s``, as ``2 r sin²(·/2)``."""
    a1, a2 = _angles(r1, r2, s, sa, ca)
    return 2.0 * r1 * np.square(np.sin(0.5 * a1)) + 2.0 * r2 * np.square(np.sin(0.5 * a2))


def printed_slope(r1: np.ndarray, r2: np.ndarray, s: np.ndarray, sa: np.ndarray, ca: np.ndarray) -> np.ndarray:
    """``d(h - h_min)/ds`` of :func:`printed_depth` (``dβ_i/ds = 1/(r_i cos β_i)``)."""
    a1, a2 = _angles(r1, r2, s, sa, ca)
    return np.sin(a1) / np.sqrt(1.0 - np.square(s / r1)) + np.sin(a2) / np.sqrt(1.0 - np.square(s / r2))


PRINTED_THICKNESS = Thickness(depth=printed_depth, slope=printed_slope)


def build(model: NipModel) -> NipModel:
    """``model`` with the printed Eq. (15) (parenthesis after the ``r1`` term) as the paper thickness."""
    return with_slot(model, "printed-eq15", thickness=PRINTED_THICKNESS)
