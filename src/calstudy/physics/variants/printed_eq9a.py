"""Variant ``printed-eq9a`` (erratum E2): the damping ``f_d`` of Eq. (9a) as printed (single-slip only).

Eq. (9a) exists only as a closed-form linearisation: the printed ``f_d`` is not the derivative of
any nonlinear force the paper writes down, so this variant has **no nonlinear counterpart** — a
nonlinear simulation of the model uses the faithful forces. It acts through the linear entry
point only (:func:`calstudy.numerics.variant_linear.variant_linearize`, hook
``jacobian_correction``): where the steady state has a sticking point inside the nip, the entry
``∂Q_x/∂ẋ = -f_d`` of the numerical Jacobian is replaced by ``-f_d`` as printed
(:func:`calstudy.physics.closed_forms.damping_fd_printed` at the sticking angle of Eq. (5));
everything else, and every point without a sticking point in the nip, is unchanged (tested).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from calstudy.physics.closed_forms import damping_fd_printed, sticking_angle
from calstudy.physics.models import NipModel
from calstudy.physics.parameters import Parameters
from calstudy.physics.variants._formulated import with_slot

__all__ = ["build", "printed_damping_correction"]


def _points(p: Parameters):
    if not p.shape:
        yield (), p
        return
    for idx in np.ndindex(p.shape):
        yield idx, SimpleNamespace(**p.point(idx))


def printed_damping_correction(p: Parameters, dq: np.ndarray, dqdot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``∂Q_x/∂ẋ`` set to ``-f_d`` of Eq. (9a) as printed wherever a sticking point lies in the nip."""
    dqdot = np.array(dqdot, dtype=float, copy=True)
    for idx, point in _points(p):
        alpha_st = sticking_angle(point)
        if alpha_st is not None:
            dqdot[(*idx, 0, 0)] = -damping_fd_printed(point, alpha_st)
    return np.asarray(dq, float), dqdot


def build(model: NipModel) -> NipModel:
    """``model`` whose linearisation takes the printed Eq. (9a)."""
    return with_slot(model, "printed-eq9a", corrections=(printed_damping_correction,))
