"""Variant ``transit-lag``: the nip forces lag the motion by the paper's transit time (issue 9).

The faithful models take the nip as quasi-stationary (Sec. 2): the forces follow the current
state. Here the nip's *dynamic* force follows the state one transit time earlier,

    M q̈(t) + D_b q̇(t) + K_b q(t) = F_0 + Q(q(t - τ), q̇(t - τ)),    F_0 = -Q(0, 0),

with ``Q`` the wrapped model's quasi-stationary nip forces (of every degree of freedom it has,
the free roller's torque included when ``free-spin`` is applied first) and a constant delay

    τ = lag_factor · s_hat / v

taken at the steady state (``s_hat/v``: the time a material point of the paper spends in the
nip, :func:`calstudy.physics.premises.transit_time`). The prestress ``F_0`` is not delayed (it
is constant), nor are the bearings. ``lag_factor = 0`` is the quasi-stationary (wrapped) model;
the key lets one ask which delay destabilises.

Linearised, ``det(λ² M + λ D_b + K_b - e^{-λτ}(J_q + λ J_q̇)) = 0`` with ``J_q = ∂Q/∂q``,
``J_q̇ = ∂Q/∂q̇``: a transcendental characteristic equation, solved by the route ``"delay"`` of
:mod:`calstudy.numerics.variant_routes`; the nonlinear delay equations are integrated by
:mod:`calstudy.numerics.delay_integrator`.

Examples
--------
>>> from calstudy.physics.variants import variant_model
>>> model = variant_model("two-roller", ["transit-lag"])
>>> p = model.parameters()
>>> round(float(model.delay(p)) * 1e3, 3)      # ms: s_hat/v at Table 1
0.542
>>> float(model.delay(model.parameters(lag_factor=0.0)))
0.0
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from calstudy.physics.models import NipModel, NipState
from calstudy.physics.parameters import ParameterError, Parameters, ParameterSpec
from calstudy.physics.premises import transit_time
from calstudy.physics.quadrature import DEFAULT_NODES

__all__ = ["LAG_KEY", "TransitLag", "build"]

#: The parameter key of the delay per transit time.
LAG_KEY = "lag_factor"


def build(model: NipModel) -> NipModel:
    """``model`` with its nip forces lagged by the transit time: :class:`TransitLag`.

    Raises
    ------
    ParameterError
        For a model with a freely spinning roller: lagging its Coulomb friction torque by the
        transit time closes a delayed loop ``J θ̈(t) = Γ(θ̇(t - τ))`` with ``|∂Γ/∂θ̇| τ / J`` ≈ 90
        at Table 1 (the torque follows the spin within microseconds, not a transit time); its
        roots leave the range the continuation and the collocation resolve
        (``docs/variants-dynamic.md``).
    """
    if "free-spin" in getattr(model, "variants", ()):
        raise ParameterError(
            "variant",
            "free-spin+transit-lag",
            "transit-lag does not combine with free-spin: the lagged friction torque of the free roller is a delayed "
            "loop far beyond what the delay routes resolve (|dΓ/dΩ| τ / J ≈ 90 at Table 1)",
        )
    return TransitLag(model)


class TransitLag(NipModel):
    """A nip model whose dynamic nip forces act one transit time late.

    :meth:`nip_forces` and :meth:`nip_state` are the wrapped model's quasi-stationary ones
    (evaluated at the *delayed* state by the delay integrator); :meth:`delay` gives ``τ``.

    Parameters
    ----------
    base
        The model to wrap (faithful, or already changed by variants applied before this one).
    """

    eigen_route = "delay"

    def __init__(self, base: NipModel) -> None:
        self.base = base
        self.name = base.name
        self.title = f"{base.title}; nip forces lagged by the transit time"
        self.variants = (*getattr(base, "variants", ()), "transit-lag")
        self.dofs = base.dofs
        self.radius_keys = base.radius_keys
        self.slip_keys = base.slip_keys
        self.has_friction = base.has_friction
        self.premise_keys = base.premise_keys
        lag = ParameterSpec(
            LAG_KEY,
            "1",
            "delay of the nip forces per transit time s_hat/v of the steady state (0: quasi-stationary nip)",
            1.0,
            lower=0.0,
            lower_open=False,
        )
        self.specs = (*base.specs, lag)

    def parameters(self, overrides: Mapping[str, Any] | None = None, /, **kwargs: Any) -> Parameters:
        """The wrapped model's parameters plus ``lag_factor`` (default 1: one transit time).

        Raises
        ------
        ParameterError
            For a negative or non-finite ``lag_factor`` and everything the wrapped model refuses.
        """
        merged = dict(overrides or {})
        merged.update(kwargs)
        lag = merged.pop(LAG_KEY, 1.0)
        pb = self.base.parameters(merged)
        values = dict(pb.items())
        values[LAG_KEY] = lag
        try:
            return Parameters(self.name, self.specs, values)
        except ParameterError as err:
            if err.key == "parameters":  # shapes: name the lag if it is the array that does not fit
                raise ParameterError(LAG_KEY, lag, f"{LAG_KEY} must be a number or share the shape {pb.shape}") from None
            raise

    def _check(self, p: Parameters) -> None:
        self.base._check(p)

    def delay(self, p: Parameters) -> np.ndarray:
        """``τ = lag_factor · s_hat/v`` at the steady state (s)."""
        return np.asarray(p[LAG_KEY], dtype=float) * transit_time(self.base, p)

    # -- the wrapped model's quasi-stationary nip, unchanged ------------------
    def nip_state(self, p: Parameters, q: np.ndarray, qdot: np.ndarray, nodes: int = DEFAULT_NODES) -> NipState:
        """The wrapped model's nip state at ``(q, q̇)`` (the delayed state when integrating)."""
        return self.base.nip_state(p, q, qdot, nodes)

    def _generalized(self, state: NipState) -> np.ndarray:  # pragma: no cover - nip_forces is overridden
        raise NotImplementedError("TransitLag takes its forces from the wrapped model")

    def nip_forces(self, p: Parameters, q: np.ndarray, qdot: np.ndarray, nodes: int = DEFAULT_NODES) -> np.ndarray:
        """Quasi-stationary ``Q(q, q̇)`` of the wrapped model (acting at ``t + τ``)."""
        return self.base.nip_forces(p, q, qdot, nodes)

    def prestress(self, p: Parameters) -> np.ndarray:
        """The wrapped model's ``F_0`` (constant: not delayed)."""
        return self.base.prestress(p)

    def stick_margins(self, p: Parameters, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
        """The wrapped model's margins."""
        return self.base.stick_margins(p, q, qdot)

    def state_scales(self, p: Parameters) -> tuple[np.ndarray, np.ndarray]:
        """The wrapped model's scales."""
        return self.base.state_scales(p)

    @property
    def bearing_damping_keys(self) -> tuple[str, ...]:  # type: ignore[override]
        """The base model's: the variant's nip forces read no bearing damping either."""
        return self.base.bearing_damping_keys

    def _diag(self, p: Parameters, kind: str) -> list[Any]:
        return self.base._diag(p, kind)
