"""Variant ``printed-bedding`` (erratum E5): the paper's line load as printed in Sec. 3, ``F_bn = -k_by (h - h0)``.

Sign convention. Sec. 3 defines ``F_bn`` as "the force in a paper element in ``e_n``-direction"
and builds the contact forces from it, ``N = F_bn/(cos ± µ sin)`` (Eq. (19)), which enter
Eq. (21) with the sign that pushes the upper roller up: a positive ``F_bn`` presses the rollers
apart. It calls the printed law "the stress in the paper" with no other convention stated, so
the variant takes the printed expression in that same convention, literally:

    F_bn(s) = -k_by (h(s) - h0)    where the paper is in the nip (h < h1), 0 outside,

with ``h0`` the parameter (the steady state's thickness at the narrowest point). It vanishes at
the narrowest point in the steady state and is a tension (``<= 0``) pulling the rollers together
over the rest of the nip, jumping to ``-k_by (h1 - h0)`` at the entry. The prestress
``F_0 = -Q(0, 0)`` (computed, as in every model) keeps ``q = 0`` a steady state. The faithful law
is ``k_by (h1 - h)``; the faithful minus the printed load is ``k_by (h1 - h0)`` at every point of the
nip, so the normal resultants satisfy ``P_faithful - P_printed = k_by (h1 - h0) s_hat`` at any state
(tested), and
``∂P/∂h_min = -k_by s_hat + k_by (h1 - h0) / h'(s_hat)`` (the jump at the moving entry) — about
half the faithful ``-k_by s_hat`` (tested against the numerical derivative).
"""

from __future__ import annotations

import numpy as np

from calstudy.physics.models import NipModel
from calstudy.physics.variants._formulated import with_slot

__all__ = ["build", "printed_bedding"]


def printed_bedding(kby: np.ndarray, h1: np.ndarray, h0: np.ndarray, gap: np.ndarray) -> np.ndarray:
    """``F_bn = -k_by (h - h0)`` where ``gap = h1 - h > 0`` (in the nip), else 0."""
    return np.where(gap > 0.0, -kby * ((h1 - h0) - gap), 0.0)


def build(model: NipModel) -> NipModel:
    """``model`` with the bedding law of Sec. 3 as printed."""
    return with_slot(model, "printed-bedding", bedding=printed_bedding)
