"""Method-of-steps integration of the delayed equations of motion (variant ``transit-lag``, issue 9).

The delayed model (:mod:`calstudy.physics.variants.transit_lag`)

    M q̈(t) = F_0 + Q(q(t - τ), q̇(t - τ)) - D_b q̇(t) - K_b q(t)

is integrated in first-order form ``z = [q, q̇]`` with the fixed-step DOP853 tableau of
:mod:`calstudy.numerics.integrator`. The step is ``h = τ/k`` with an integer ``k >= 4``: the
delayed time of stage ``i`` of step ``n``, ``t_n + c_i h - τ``, then lies in the step
``[t_{n-k}, t_{n-k+1}]``, and the delayed state is the degree-7 Lagrange interpolant of the eight
stored states ``z_{n-k-3} … z_{n-k+4}`` (all known when ``k >= 4``; interpolation error
``O((ω h)^8)``, the order of the scheme). As the nip forces depend on the past only, the twelve
stages' forces of a step are one batched call of the nip forces; the bearing terms (the present
state) are linear and taken stage by stage. The history ``z(t)``, ``t <= 0``, is given as a
function.

Examples
--------
``ẋ = -e^{-1} x(t - 1)`` has the solution ``x = e^{-t}`` (given as the history on ``t <= 0``):

>>> import numpy as np
>>> lag = LinearDelay(np.zeros((1, 1)), -np.exp(-1.0) * np.ones((1, 1)), 1.0)
>>> t, z = integrate_delay(lag, lambda t: np.exp(-t)[:, None, None], 1.0, 8, 24)
>>> bool(abs(z[-1, 0, 0] - np.exp(-3.0)) < 1e-9)
True
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from calstudy.numerics.integrator import DOP853_A, DOP853_B, DOP853_C
from calstudy.physics.models import NipModel
from calstudy.physics.parameters import Parameters

__all__ = ["INTERPOLATION_NODES", "DelayedEquationsOfMotion", "LinearDelay", "integrate_delay"]

#: Stored states the delayed state is interpolated from (offsets from the delayed step's start).
INTERPOLATION_NODES = np.arange(-3, 5)


@dataclass
class LinearDelay:
    """``ż = A0 z + A1 z(t - τ)``: a linear delay equation (for tests and checks).

    ``delayed(z)`` gives the delayed term ``A1 z`` for a batch of delayed states, ``present(z, f)``
    combines it with the present state.
    """

    A0: np.ndarray
    A1: np.ndarray
    tau: float

    def delayed(self, z: np.ndarray) -> np.ndarray:
        """``A1 z`` for states ``(..., m)``."""
        return z @ self.A1.T

    def present(self, z: np.ndarray, forcing: np.ndarray) -> np.ndarray:
        """``A0 z + forcing``."""
        return z @ self.A0.T + forcing


class DelayedEquationsOfMotion:
    """The delayed model's right-hand side split into its delayed and its present part.

    ``delayed(z_τ) = F_0 + Q(q_τ, q̇_τ)`` (the nip, at the delayed state); ``present(z, F)`` is
    ``[q̇, (F - K_b q - D_b q̇)/M]``. ``tau`` is ``model.delay(p)``.

    Parameters
    ----------
    model
        A model with a ``delay(p)`` method (:class:`calstudy.physics.variants.transit_lag.TransitLag`).
    p
        One parameter point.
    """

    def __init__(self, model: NipModel, p: Parameters) -> None:
        self.model = model
        self.p = p
        self.n = len(model.dofs)
        self.tau = float(model.delay(p))
        self.prestress = model.prestress(p)
        self.mass = np.diagonal(model.mass_matrix(p)).copy()
        self.stiffness = np.diagonal(model.bearing_stiffness(p)).copy()
        self.damping = np.diagonal(model.bearing_damping(p)).copy()
        self.evaluations = 0

    def delayed(self, z: np.ndarray) -> np.ndarray:
        """``F_0 + Q`` (N) at delayed states ``(..., 2n)``."""
        self.evaluations += 1
        return self.prestress + self.model.nip_forces(self.p, z[..., : self.n], z[..., self.n :])

    def present(self, z: np.ndarray, forcing: np.ndarray) -> np.ndarray:
        """``ż`` from the present state and the delayed force."""
        q, qdot = z[..., : self.n], z[..., self.n :]
        return np.concatenate([qdot, (forcing - self.stiffness * q - self.damping * qdot) / self.mass], axis=-1)


def _lagrange_weights(c: np.ndarray) -> np.ndarray:
    """Weights ``(stages, 8)`` of the interpolant at ``c`` (in steps) from the nodes :data:`INTERPOLATION_NODES`."""
    nodes = INTERPOLATION_NODES.astype(float)
    w = np.ones((len(c), len(nodes)))
    for j, xj in enumerate(nodes):
        for m, xm in enumerate(nodes):
            if m != j:
                w[:, j] *= (c - xm) / (xj - xm)
    return w


def integrate_delay(
    rhs: DelayedEquationsOfMotion | LinearDelay,
    history: Callable[[np.ndarray], np.ndarray],
    tau: float,
    steps_per_delay: int,
    n_steps: int,
    *,
    store_every: int = 1,
) -> tuple[np.ndarray, np.ndarray]:
    """Integrate the delay equation over ``n_steps`` steps of ``h = tau/steps_per_delay``.

    Parameters
    ----------
    rhs
        The split right-hand side (:class:`DelayedEquationsOfMotion` or :class:`LinearDelay`).
    history
        ``history(t)`` for times ``t <= 0`` (1-D): states ``(len(t), B, m)``.
    tau
        The delay (s), > 0.
    steps_per_delay
        ``k >= 4``.
    n_steps, store_every
        Steps to take; keep every ``store_every``-th state.

    Returns
    -------
    tuple
        Times ``(n_store,)`` and states ``(n_store, B, m)``, from ``t = 0``.
    """
    k = int(steps_per_delay)
    if k < 4 or k != steps_per_delay:
        raise ValueError(f"steps_per_delay = {steps_per_delay} is not allowed: must be an integer >= 4")
    if not (np.isfinite(tau) and tau > 0.0):
        raise ValueError(f"tau = {tau} is not allowed: the delay must be finite and > 0")
    if n_steps < 0 or store_every < 1:
        raise ValueError(f"n_steps = {n_steps} must be >= 0 and store_every = {store_every} >= 1")
    h = tau / k
    back = k + 3  # stored states before t = 0 that the first steps interpolate from
    t_hist = -h * np.arange(back, -1, -1)
    z_hist = np.asarray(history(t_hist), dtype=float)
    grid = np.empty((back + 1 + n_steps, *z_hist.shape[1:]))
    grid[: back + 1] = z_hist
    weights = _lagrange_weights(DOP853_C)  # (stages, 8)
    a, b = DOP853_A, DOP853_B
    stages = len(b)
    kk = np.empty((stages, *z_hist.shape[1:]))
    for step in range(n_steps):
        i_now = back + step  # index of t_n
        start = i_now - k + INTERPOLATION_NODES[0]
        nodes = grid[start : start + len(INTERPOLATION_NODES)]  # (8, B, m)
        delayed_states = np.tensordot(weights, nodes, axes=1)  # (stages, B, m)
        forcing = rhs.delayed(delayed_states)
        z = grid[i_now]
        for i in range(stages):
            zi = z + h * np.tensordot(a[i, :i], kk[:i], axes=1) if i else z
            kk[i] = rhs.present(zi, forcing[i])
        grid[i_now + 1] = z + h * np.tensordot(b, kk, axes=1)
    out = grid[back::store_every]
    return h * store_every * np.arange(len(out)), out
