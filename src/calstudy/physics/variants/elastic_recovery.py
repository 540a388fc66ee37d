"""Variant ``elastic-recovery`` (open choice): the paper recovers elastically past the narrowest point.

The faithful models truncate the nip at the narrowest point (``0 <= s <= s_hat``, Sec. 2: the
paper deforms plastically and leaves the rollers there). The paper does not justify the choice;
this variant lets the paper follow the rollers past it with the same bedding law until its
thickness is ``h1`` again: the nip is ``-s_exit <= s <= s_hat`` with ``h(-s_exit) = h1``
(``s_exit = s_hat`` for the faithful thickness, Newton's method for the printed Eq. (15)). All
nip integrals (normal, friction, shear) run over the whole nip; in the slip models the roller
drives the paper where its surface is faster, ``|β| < β_st`` (both sides of the narrowest point),
and is driven elsewhere; the sticking models' shear (Eq. (27)) continues past ``s = 0``.

With the faithful thickness the line load is even in ``s``: the normal resultant doubles and the
tangential resultant of a roller without a sticking point in the nip is the odd part's
cancellation ``∫_{-s_hat}^{s_hat}``: tested against the faithful model's quadrature of the mirrored
half (``tests/physics/test_variants_printed.py``). The transit time through the nip doubles too; the
premises (``calstudy.physics.premises``) still use ``s_hat/v``.
"""

from __future__ import annotations

from calstudy.physics.models import NipModel
from calstudy.physics.variants._formulated import with_slot

__all__ = ["build"]


def build(model: NipModel) -> NipModel:
    """``model`` with the paper recovering elastically past the narrowest point."""
    return with_slot(model, "elastic-recovery", exit="recovery")
