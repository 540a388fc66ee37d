"""Variant ``horizontal-tangent`` (erratum E10, an open choice): the paper travels along ``e_x``.

Sec. 3 says the paper's velocity is ``v e_t`` without defining ``e_t`` (Figure 4 is not
available); the faithful models take ``e_t = t``, perpendicular to the line of centres, the frame
of Eqs. (14), (16), (19). This variant takes the global horizontal, ``e_t = e_x``, and with it
``e_n = e_y`` for the direction of the paper's line load:

* sticking condition (Eq. (18)): ``v_i(α_st) · e_x = v`` with the surface velocity of Eq. (17),
  ``ẋ_i + Ω_i r_i cos α_i = v``, ``α1 = β1 - α0``, ``α2 = β2 + α0`` (Eq. (16)): the active region is
  ``|α_i| < arccos c_i``, which need not reach the narrowest point when the nip is tilted;
* force balance of a paper element along ``e_y``: ``N (cos α_i ± µ sin α_i) = F_bn`` (Eq. (19)
  with the paper's angles), so each roller receives ``±P e_y + T_i e_x`` with
  ``T_i = ∫ F_bn (sin α_i ∓ µ cos α_i)/(cos α_i ± µ sin α_i) ds``;
* sticking models: the mid-surface travels at ``v`` along ``e_x``, the shear of Eq. (27) in the
  angle ``α_i`` acts along ``e_x``.

The nip's geometry (gap, ``s``, entry, truncation at ``s = 0``) is unchanged. At ``x1 = x2`` the two
frames coincide and so do the forces (tested).
"""

from __future__ import annotations

from calstudy.physics.models import NipModel
from calstudy.physics.variants._formulated import with_slot

__all__ = ["build"]


def build(model: NipModel) -> NipModel:
    """``model`` with ``e_t = e_x`` (and ``e_n = e_y``)."""
    return with_slot(model, "horizontal-tangent", tangent="horizontal")
