"""Variant ``printed-eq13`` (erratum E3): the tilt of the line of centres with the printed sign.

Eq. (13) as printed: ``sin α0 = (x1 - x2)/(r1 + r2 + h_min)``; the faithful models use
``sin α0 = (x2 - x1)/D`` (``calstudy.physics.geometry.two_roller_nip``), the sign under which the
narrowest point lies on the line of centres. This variant takes the printed ``sin α0`` (``cos α0``
unchanged, ``= L/D``) wherever the tilt enters: the nip frame ``n = (-sin α0, cos α0)``,
``t = (cos α0, sin α0)`` in which the resultants are projected (Eq. (21)), the sticking conditions
(Eq. (18)) and, combined with them, the printed Eqs. (15) and (21). The printed ``tan α0`` of
Eq. (13) contradicts the printed ``sin α0`` in sign (and has ``y1 - y2``); the ``sin`` is taken.

The gap (Eq. (12)) and the nip length do not depend on the sign, so the forces equal the faithful
ones wherever ``x1 = x2``; to first order the change is the preload's geometric stiffness
``∂Q_x/∂x`` and the coupling ``∂Q_y/∂x`` with the opposite sign (``±2P/D``, ``±2T_i/D``), tested in
``tests/physics/test_variants_printed.py``.
"""

from __future__ import annotations

import numpy as np

from calstudy.physics.geometry import TwoRollerNip
from calstudy.physics.models import NipModel
from calstudy.physics.variants._formulated import with_slot

__all__ = ["build", "printed_tilt"]


def printed_tilt(nip: TwoRollerNip) -> np.ndarray:
    """Eq. (13) as printed: ``sin α0 = (x1 - x2)/D``, the negative of the faithful tilt."""
    return -np.asarray(nip.sin_alpha0)


def build(model: NipModel) -> NipModel:
    """``model`` with the printed sign of ``sin α0``."""
    return with_slot(model, "printed-eq13", tilt=printed_tilt)
