"""Variant ``printed-eq17b`` (erratum E8): the lower roller's centre velocity with the printed ``+ ẏ2 e_y``.

Eq. (17b) as printed: ``v2 = ẋ2 e_x + ẏ2 e_y - ...``. ``y2`` is measured downwards (Eq. (12)'s
``y1 + y2``), so the faithful models use ``Ċ2 = (ẋ2, -ẏ2)``. The velocity enters only the lower
roller's sticking condition (Eq. (18)), ``c2 = (v - Ċ2 · t)/(Ω2 r2)``, through ``ẏ2 sin α0``:
the variant changes the forces only where the line of centres is tilted *and* the lower roller's
sticking point lies inside the nip, and the linearisation about the steady state (``α0 = 0``) not
at all (both tested). The sticking models do not depend on the centre velocities (Eq. (27)), so
the variant applies to ``two-roller`` only.
"""

from __future__ import annotations

from calstudy.physics.models import NipModel
from calstudy.physics.variants._formulated import with_slot

__all__ = ["build"]


def build(model: NipModel) -> NipModel:
    """``model`` with ``Ċ2 = (ẋ2, +ẏ2)`` in the lower roller's sticking condition."""
    return with_slot(model, "printed-eq17b", lower_velocity=1.0)
