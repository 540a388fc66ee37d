"""Variant ``printed-eq30`` (erratum E7): the coupling ``f_k3`` of Eq. (30) with the printed sign (single-stick only).

Eq. (30)'s printed result, ``f_k3 = 1 - (h1 - h0)/r - v/(Ω r)``, is the negative of what its own
definition evaluates to (the faithful ``calstudy.physics.closed_forms.f_k3``). It is a closed-form
linearisation only: this variant has **no nonlinear counterpart** — a nonlinear simulation uses
the faithful forces. Through the linear entry point
(:func:`calstudy.numerics.variant_linear.variant_linearize`, hook ``jacobian_correction``) the
entry ``∂Q_x/∂y = -k_bx r f_k3`` of the numerical Jacobian is replaced by ``-k_bx r f_k3`` with the
printed ``f_k3`` (:func:`calstudy.physics.closed_forms.f_k3_printed`); the rest is unchanged
(tested). The eigenvalues of Eq. (29) do not depend on the sign of this one-sided coupling; the
eigenvectors do.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from calstudy.physics.closed_forms import f_k3_printed
from calstudy.physics.models import NipModel
from calstudy.physics.parameters import Parameters
from calstudy.physics.variants._formulated import with_slot

__all__ = ["build", "printed_coupling_correction"]


def printed_coupling_correction(p: Parameters, dq: np.ndarray, dqdot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``∂Q_x/∂y`` set to ``-k_bx r f_k3`` with Eq. (30)'s printed ``f_k3``."""
    dq = np.array(dq, dtype=float, copy=True)
    points = [((), p)] if not p.shape else [(i, SimpleNamespace(**p.point(i))) for i in np.ndindex(p.shape)]
    for idx, point in points:
        dq[(*idx, 0, 1)] = -point.kbx * point.r * f_k3_printed(point)
    return dq, np.asarray(dqdot, float)


def build(model: NipModel) -> NipModel:
    """``model`` whose linearisation takes the printed Eq. (30)."""
    return with_slot(model, "printed-eq30", corrections=(printed_coupling_correction,))
