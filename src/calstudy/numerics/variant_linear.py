"""Linear stability of any model, faithful or with variants (issue 9): one entry for callers.

:func:`variant_eigenanalysis` is what the CLI and the hypothesis study call for a model built
by :func:`calstudy.physics.variants.variant_model`. It follows the model's own route:

* the default: the numerical linearisation of :mod:`calstudy.numerics.linearization` (Eq. (23)),
  then :func:`variant_linearize` applies the model's ``jacobian_correction`` if it has one — the
  hook by which a variant that exists only as a printed closed form (Eq. (9a), Eq. (30)) replaces
  the derived entry of the Jacobians by the printed one — and
  :func:`calstudy.numerics.eigen.eigenanalysis` solves the pencil;
* a model with an ``eigen_route`` attribute (e.g. ``"delay"`` for forces lagged by the transit
  time, whose characteristic equation is transcendental) is solved by the function of that name
  in :data:`calstudy.numerics.variant_routes.ROUTES`.

For a faithful model both functions are exactly ``linearize`` and ``eigenanalysis``.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from calstudy.numerics.eigen import Eigenanalysis, eigenanalysis
from calstudy.numerics.linearization import LinearSystem, linearize
from calstudy.physics.models import NipModel
from calstudy.physics.parameters import Parameters

__all__ = ["variant_eigenanalysis", "variant_linearize"]


def variant_linearize(model: NipModel, p: Parameters) -> LinearSystem:
    """``linearize(model, p)``, with the model's ``jacobian_correction`` applied if it has one.

    ``model.jacobian_correction(p, dq, dqdot) -> (dq, dqdot)`` receives the numerical
    ``∂Q/∂q`` and ``∂Q/∂q̇`` (shape ``p.shape + (n, n)``) and returns the ones to use.
    """
    system = linearize(model, p)
    correct = getattr(model, "jacobian_correction", None)
    if correct is None:
        return system
    dq = model.bearing_stiffness(p) - system.stiffness
    dqdot = model.bearing_damping(p) - system.D
    dq, dqdot = correct(p, dq, dqdot)
    stiffness = model.bearing_stiffness(p) - np.asarray(dq, float)
    sym = 0.5 * (stiffness + np.swapaxes(stiffness, -1, -2))
    return replace(system, D=model.bearing_damping(p) - np.asarray(dqdot, float), K=sym, N=stiffness - sym)


def variant_eigenanalysis(model: NipModel, p: Parameters) -> Eigenanalysis:
    """Eigenvalues and eigenvectors of ``model`` linearised about its steady state at ``p``."""
    route = getattr(model, "eigen_route", None)
    if route is None:
        return eigenanalysis(variant_linearize(model, p))
    from calstudy.numerics.variant_routes import ROUTES  # only the variants that need it

    return ROUTES[route](model, p)
