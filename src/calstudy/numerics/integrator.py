"""Fixed-step time integration of the nonlinear equations of motion, batched over states.

Every model is integrated in first-order form ``z = [q, q̇]``,

    M q̈ = F_0 + Q(q, q̇) - D_b q̇ - K_b q,

i.e. the right-hand side of :meth:`calstudy.physics.models.NipModel.generalized_forces`
with the prestress ``F_0`` computed once (:class:`EquationsOfMotion`). Several
states (modes, amplitudes, time steps, even parameter points) are integrated
together in one ``(batch, 2n)`` state array, so that each evaluation of the
nip forces is one vectorised call for the whole batch; the cost of a call
hardly depends on the batch size (Python overhead dominates), which is where
the speed comes from — ``calstudy bench`` measures it (``docs/numerics.md``).

Method: fixed-step Dormand–Prince 8(5,3)
----------------------------------------
The 12-stage 8th-order solution of SciPy's :class:`scipy.integrate.DOP853`
(its public class attributes ``A``, ``B``, ``C``), without error control or
step adaption. The growth rates to be verified are small against the
frequencies (damping ratios ``ζ = |σ|/ω`` far below 1e-3). An amplitude error
``δ`` per step biases the growth rate by ``δ/h``; relative to ``σ`` that is
``δ/(θ ζ)`` with ``θ = ω h``. Error-controlled solvers with default tolerances
(and BDF or implicit Euler at any tolerance: they are strongly dissipative)
cannot meet that; a fixed step with an explicit high-order scheme can, and its
error is known in closed form for the linear part: for ``ż = iω z`` one step
multiplies by the stability function ``R(iθ)`` (:func:`stability_function`).
``1 - |R(iθ)|`` per step, the phase error and the imaginary-axis stability
interval follow from the tableau alone; ``docs/numerics.md`` tabulates them
for DOP853 and RK4 with the command that computes them, and
``tests/studies/test_simulation.py`` checks the order and the stability on
``0 < θ ≤ 5.5``.

A run's step is chosen by the study (:func:`calstudy.studies.simulation.modal_time_step`)
and capped so that ``ω_max h ≤`` :data:`STABILITY_THETA` keeps every mode of the
linearised system well inside the stability interval.

Examples
--------
One step of ``ż = iω z`` at ``θ = ω h = 2π/20`` loses far less than 1e-12 of the amplitude:

>>> import numpy as np
>>> bool(1 - abs(stability_function(2j * np.pi / 20)) < 1e-12)
True
>>> z = integrate_fixed_step(lambda z: -z, np.ones((1, 1)), 0.1, 10)
>>> bool(abs(z[-1, 0, 0] - np.exp(-1.0)) < 1e-12)
True
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable

import numpy as np
from scipy.integrate import DOP853

from calstudy.physics.models import NipModel, first_order_kernel
from calstudy.physics.parameters import Parameters

__all__ = [
    "DOP853_A",
    "DOP853_B",
    "DOP853_C",
    "INTEGRATOR",
    "STABILITY_THETA",
    "EquationsOfMotion",
    "integrate_fixed_step",
    "stability_function",
]

log = logging.getLogger(__name__)

#: Butcher tableau (``A``, weights ``B``, nodes ``C``) of the 8th-order solution of Dormand &
#: Prince's DOP853 (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.6), from the public class
#: attributes of :class:`scipy.integrate.DOP853` (``n_stages`` = 12 stages).
DOP853_A: np.ndarray = np.array(DOP853.A[: DOP853.n_stages, : DOP853.n_stages], dtype=float)
DOP853_B: np.ndarray = np.array(DOP853.B[: DOP853.n_stages], dtype=float)
DOP853_C: np.ndarray = np.array(DOP853.C[: DOP853.n_stages], dtype=float)
for _array in (DOP853_A, DOP853_B, DOP853_C):
    _array.setflags(write=False)
del _array

#: The method, as written into every trajectory's ``integrator`` attribute.
INTEGRATOR = "DOP853 8th-order Runge-Kutta (Dormand-Prince, 12 stages), fixed step, no error control"
#: Largest ``ω_max h`` allowed: well inside DOP853's imaginary-axis stability interval
#: (``docs/numerics.md`` gives the command that computes where the interval ends).
STABILITY_THETA = 3.0


def stability_function(z: np.ndarray | complex, a: np.ndarray = DOP853_A, b: np.ndarray = DOP853_B) -> np.ndarray:
    """``R(z) = 1 + z bᵀ (I - z A)⁻¹ 1`` of an explicit Runge–Kutta tableau.

    One step of ``ẏ = λ y`` multiplies ``y`` by ``R(λ h)``; ``|R(iθ)|`` is the
    amplitude error per step on an undamped oscillation.

    Parameters
    ----------
    z
        ``λ h``, any shape.
    a, b
        The tableau (default DOP853's 8th-order solution).

    Returns
    -------
    numpy.ndarray
        ``R(z)``, complex, the shape of ``z``.

    Examples
    --------
    >>> bool(abs(abs(stability_function(0.5j)) - 1.0) < 1e-10)
    True
    """
    z = np.asarray(z, dtype=complex)
    s = len(b)
    eye = np.eye(s)
    flat = z.reshape(-1)
    out = np.array([1.0 + zi * b @ np.linalg.solve(eye - zi * a, np.ones(s)) for zi in flat])
    return out.reshape(z.shape)


class EquationsOfMotion:
    """First-order right-hand side ``ż = f(z)`` of a model at fixed parameters.

    ``z = [q, q̇]`` with the degrees of freedom of ``model.dofs``; ``f`` is
    ``[q̇, M⁻¹ (F_0 + Q(q, q̇) - D_b q̇ - K_b q)]`` — the same as
    :meth:`NipModel.generalized_forces` with a precomputed prestress, with the
    (diagonal) bearing matrices also taken out of the loop.

    Parameters
    ----------
    model
        The nip model.
    p
        One parameter point (scalar values), or a batch of points (arrays of
        shape ``(B,)``, one per batch member).

    Attributes
    ----------
    evaluations
        Number of calls so far.
    states
        Number of states evaluated so far (calls times batch size).

    Examples
    --------
    >>> import numpy as np
    >>> from calstudy.physics.models import get_model
    >>> model = get_model("two-roller")
    >>> f = EquationsOfMotion(model, model.parameters())
    >>> bool(np.allclose(f(np.zeros((3, 8))), 0.0, atol=1e-9))    # the steady state
    True
    """

    def __init__(self, model: NipModel, p: Parameters) -> None:
        self.model = model
        self.p = p
        self.n = len(model.dofs)
        self.prestress = model.prestress(p)
        self.mass = np.diagonal(model.mass_matrix(p), axis1=-2, axis2=-1).copy()
        self.stiffness = np.diagonal(model.bearing_stiffness(p), axis1=-2, axis2=-1).copy()
        self.damping = np.diagonal(model.bearing_damping(p), axis1=-2, axis2=-1).copy()
        self.evaluations = 0
        self.states = 0
        # the faithful models' whole right-hand side in one compiled call (equal to the numpy route below
        # to 1e-12, tests/physics/test_kernels.py); None: a variant, a subclass, or CALSTUDY_KERNELS=0
        self._compiled = (
            first_order_kernel(model, p, self.prestress, self.stiffness, self.damping, self.mass)
            if type(self).forces is EquationsOfMotion.forces  # a subclass that adds forces keeps its own
            else None
        )

    def for_rows(self, rows: int) -> Callable[[np.ndarray], np.ndarray]:
        """``self`` as a function of ``rows`` states at a time, for a loop that calls it many times (the integrator's).

        The compiled route's call without its checks of each call's input: the states must be a
        C-contiguous float array of shape ``(rows, 2n)``, which :func:`integrate_fixed_step` makes
        sure of. Returns the same numbers as calling ``self``, and counts the calls the same way;
        without the compiled route (a variant, a subclass that adds forces), ``self``.
        """
        compiled = self._compiled
        if compiled is None:
            return self
        if compiled.batch is not None and rows != compiled.batch:
            raise ValueError(f"rows = {rows} is not allowed: the parameters are a batch of {compiled.batch} points")
        kernel, model_id, params = compiled.kernel, compiled.model_id, compiled.params
        bearing, rule = compiled.bearing, compiled.rule

        def rhs(z: np.ndarray) -> np.ndarray:
            self.evaluations += 1
            self.states += rows
            return kernel(model_id, params, z, bearing, rule)

        return rhs

    def forces(self, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
        """``F_0 + Q(q, q̇) - D_b q̇ - K_b q`` (N), dofs last."""
        return self.prestress + self.model.nip_forces(self.p, q, qdot) - self.stiffness * q - self.damping * qdot

    def __call__(self, z: np.ndarray) -> np.ndarray:
        """``ż`` for states ``z`` of shape ``(..., 2n)`` (batch axes first, matching ``p``)."""
        self.evaluations += 1
        self.states += z.size // z.shape[-1]
        if self._compiled is not None and z.ndim == 2:
            return self._compiled(z)
        q, qdot = z[..., : self.n], z[..., self.n :]
        return np.concatenate([qdot, self.forces(q, qdot) / self.mass], axis=-1)


def integrate_fixed_step(
    rhs: Callable[[np.ndarray], np.ndarray],
    z0: np.ndarray,
    h: np.ndarray | float,
    n_steps: int,
    *,
    store_every: int = 1,
    label: str = "",
    log_interval: float = 10.0,
) -> np.ndarray:
    """Integrate ``ż = rhs(z)`` (autonomous) with fixed-step DOP853.

    Parameters
    ----------
    rhs
        Right-hand side, vectorised over the leading axis.
    z0
        Initial states, shape ``(B, m)``.
    h
        Time step, scalar or one per batch member (shape ``(B,)``): the
        system is autonomous, so members may march at different steps.
    n_steps
        Number of steps (the same for every member: member ``b`` reaches
        ``t = n_steps h_b``).
    store_every
        Keep every ``store_every``-th state.
    label, log_interval
        Progress is logged (``logging``, INFO) about every ``log_interval``
        seconds of wall time.

    Returns
    -------
    numpy.ndarray
        States at ``t = k·store_every·h``, ``k = 0 .. n_steps // store_every``;
        shape ``(n_store, B, m)``.
    """
    z = np.array(z0, dtype=float, order="C")
    if z.ndim != 2:
        raise ValueError(f"z0 must have shape (batch, states), got {z.shape}")
    if n_steps < 0 or store_every < 1:
        raise ValueError(f"n_steps = {n_steps} must be >= 0 and store_every = {store_every} >= 1")
    hh = np.broadcast_to(np.asarray(h, dtype=float), (z.shape[0],))[:, None]
    if np.any(~np.isfinite(hh)) or np.any(hh <= 0):
        raise ValueError(f"time step h = {np.asarray(h)} must be finite and > 0")
    stages = len(DOP853_B)
    k = np.empty((stages, *z.shape))
    flat = k.reshape(stages, -1)  # a view: the stages as rows
    # Each stage's combination sum_j a_ij k_j is np.dot of the row a[i, :i] (as a 1 x i matrix) with the
    # stages as an i x (B m) matrix: exactly the product np.tensordot(a[i, :i], k[:i], axes=1) forms (same
    # shapes, same BLAS call, the same numbers to the last bit), without its per-call Python overhead.
    rows = [DOP853_A[i, :i].reshape(1, i) for i in range(stages)]
    weights = DOP853_B.reshape(1, stages)
    combined = np.empty((1, flat.shape[1]))
    increment = combined.reshape(z.shape)  # a view of the stage combination, as a state array
    stage = np.empty_like(z)  # the state a stage is evaluated at
    f = rhs.for_rows(z.shape[0]) if isinstance(rhs, EquationsOfMotion) and z.shape[1] == 2 * rhs.n else rhs
    out = np.empty((n_steps // store_every + 1, *z.shape))
    out[0] = z
    started = last = time.perf_counter()
    for step in range(1, n_steps + 1):
        k[0] = f(z)
        for i in range(1, stages):
            np.dot(rows[i], flat[:i], out=combined)
            np.multiply(hh, increment, out=stage)
            np.add(z, stage, out=stage)  # z + h·Σ a_ij k_j: the same operations as before, into a buffer
            k[i] = f(stage)
        np.dot(weights, flat, out=combined)
        z = z + hh * increment
        if step % store_every == 0:
            out[step // store_every] = z
        now = time.perf_counter()
        if now - last >= log_interval:
            last = now
            rate = step / (now - started)
            log.info(
                "%s step %d/%d (%.0f %%), %.0f s elapsed, %.0f steps/s, ~%.0f s left",
                label,
                step,
                n_steps,
                100 * step / n_steps,
                now - started,
                rate,
                (n_steps - step) / rate,
            )
    if n_steps:
        log.info("%s done: %d steps x %d states in %.1f s", label, n_steps, z.shape[0], time.perf_counter() - started)
    return out
