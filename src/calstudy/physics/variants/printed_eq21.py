"""Variant ``printed-eq21`` (erratum E6): the nip integrals with the printed measure ``r_i cos(α_i) dα_i``.

Eq. (21) as printed integrates the line loads of Eq. (19) with ``r1 cos(α1) dα1`` over
``-α0 <= α1 <= α_hat1``. The loads are per unit length in the frame of the line of centres, whose
length element is ``ds = r1 cos(α1 + α0) dα1`` (Eq. (16a)), which the faithful models use. With
``β1 = α1 + α0`` the printed measure is ``ds · cos(β1 - α0)/cos β1 = ds (cos α0 + sin α0 tan β1)``.
The lower roller's equations have "a similar form" (not printed): by the same reading its measure
is ``r2 cos(α2) dα2 = ds (cos α0 - sin α0 tan β2)`` (``β2 = α2 - α0``). The normal resultants on the
two rollers then differ; each roller's own one is used. Every integral of the nip (normal and
tangential, both rollers) takes the factor; the integration range is unchanged. At ``α0 = 0``
(``x1 = x2``) the factor is 1 (tested); to first order it changes the stiffness with respect to
``x1 - x2`` by ``± ∫ F_bn tan β ds / D`` (tested against the numerical Jacobian).
"""

from __future__ import annotations

import numpy as np

from calstudy.physics.models import NipModel
from calstudy.physics.variants._formulated import with_slot

__all__ = ["build", "printed_measure"]


def printed_measure(roller: int, s: np.ndarray, r: np.ndarray, sa: np.ndarray, ca: np.ndarray) -> np.ndarray:
    """``ds'/ds``: ``cos α0 + sin α0 tan β1`` (upper roller, ``roller = 0``), ``cos α0 - sin α0 tan β2`` (lower)."""
    tan_b = s / np.sqrt(np.square(r) - np.square(s))
    return ca + sa * tan_b if roller == 0 else ca - sa * tan_b


def build(model: NipModel) -> NipModel:
    """``model`` with the printed measure of Eq. (21)."""
    return with_slot(model, "printed-eq21", measure=printed_measure)
