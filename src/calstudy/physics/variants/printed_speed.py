"""Variant ``printed-speed`` (erratum E1): the paper speed of Sec. 2 taken literally, ``v = 800 m/s``.

Sec. 2 states "a paper velocity of 800 m/s"; Table 1 gives ``v = 800 m/min``, which the faithful
models use (``calstudy.physics.models.PAPER_SPEED``). This variant changes only the *default* of
the parameter ``v`` (slot ``speed``); a ``v`` given explicitly is used as given. Nothing else
changes: with no sticking point in the nip the slip models' forces do not depend on ``v`` at all
(the spins follow from the slip ratios), the sticking models' shear does (Eq. (27)), and so does
the quasi-stationary premise (transit time ``s_hat/v``).
"""

from __future__ import annotations

from calstudy.physics.models import NipModel
from calstudy.physics.variants._formulated import with_slot

__all__ = ["PRINTED_SPEED", "build"]

#: Sec. 2 as printed: 800 m/s.
PRINTED_SPEED = 800.0


def build(model: NipModel) -> NipModel:
    """``model`` with the default paper speed ``v = 800 m/s``."""
    return with_slot(model, "printed-speed", speed=PRINTED_SPEED)
