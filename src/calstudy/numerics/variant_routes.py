"""Eigen routes of the dynamic variants (issue 9): the free spin and the delayed nip.

:func:`calstudy.numerics.variant_linear.variant_eigenanalysis` hands a model with an
``eigen_route`` attribute to ``ROUTES[model.eigen_route](model, p)``:

``"free-spin"`` (:func:`free_spin_eigenanalysis`)
    The model's rotation angle ``θ`` is *cyclic*: its bearing stiffness is zero and no force
    depends on it, so the first-order pencil of the full state ``[q, θ, q̇, θ̇]`` has an exact
    zero eigenvalue whose eigenvector is a pure rotation — not a vibration, and a trap for
    "least stable mode" searches. The route drops the displacement row and column of every
    cyclic coordinate (found, not assumed: zero bearing stiffness and an exactly zero column of
    ``∂Q/∂q``) and solves the reduced pencil of ``[q, q̇, θ̇]``; the eigenvectors are mapped back
    to the full state (``θ = θ̇/λ`` in the right ones, ``0`` in the left ones, which is what the
    full pencil's eigenvectors are for ``λ ≠ 0``), so that
    :func:`calstudy.numerics.modal_fit.modal_coordinate` works on full trajectories.

``"delay"`` (:func:`delay_eigenanalysis`)
    ``B ż = A0 z + A1 z(t - τ)`` (bearings undelayed, the nip's Jacobians delayed): the roots of
    ``det Δ(λ) = 0``, ``Δ(λ) = λ B - A0 - e^{-λτ} A1``, continued from the quasi-stationary
    eigenvalues (``τ = 0``) by Newton's method on ``det Δ`` (step ``-1/tr(Δ⁻¹ Δ')``) along a
    homotopy ``τ_k = k τ/K``. ``det Δ = λ^{k-n} det P`` with the ``n × n`` quasi-polynomial matrix
    ``P(λ) = λ² M + λ (D_b - e^{-λτ} J_q̇) + K_b - e^{-λτ} J_q``; the fast route iterates on it, by
    Gaussian elimination vectorised over every root of every point. The eigenvectors are the null
    vectors of ``Δ(λ)``; the left ones are scaled so that ``yᴴ Δ'(λ) x = 1`` (``Δ' = B + τ e^{-λτ} A1``,
    which is ``B`` at ``τ = 0``), and ``κ = ‖y‖ ‖x‖ / |yᴴ Δ' x|`` is the condition number of a simple
    root of the nonlinear eigenproblem. A delay equation has infinitely many roots: the continued
    ones are those that exist at ``τ = 0``. The roots the continuation misses are screened for at
    every point: :func:`root_count` counts *all* roots with ``Re λ > s`` (argument principle; a bound
    confines them to a disc), ``s`` left of the continued roots (``untracked_bound``); where the
    count equals the continued roots right of ``s`` none is missed there, elsewhere
    :func:`delay_collocation_eigenvalues` (Chebyshev collocation of the infinitesimal generator, an
    independent route) runs and the route records in :attr:`DelayEigenanalysis.untracked_growth_rate`
    the largest ``Re λ`` of the collocation roots that are not continued ones (polished by Newton).
    :func:`delay_eigenanalysis_reference` is the route before (collocation at every point), kept as
    the reference (``docs/variants-dynamic.md``: the two agree to round-off).

Both routes differentiate the nip forces with :func:`calstudy.numerics.linearization.nip_jacobians`
(the edge handling at a sticking point inside the nip included).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from calstudy.numerics.eigen import Eigenanalysis, _ggev
from calstudy.numerics.linearization import LinearSystem, linearize
from calstudy.physics.models import NipModel
from calstudy.physics.parameters import Parameters

__all__ = [
    "COLLOCATION_NODES",
    "ROUTES",
    "DelayEigenanalysis",
    "DelaySystem",
    "delay_collocation_eigenvalues",
    "delay_eigenanalysis",
    "delay_eigenanalysis_reference",
    "delay_modal_coordinate",
    "delay_system",
    "free_spin_eigenanalysis",
    "root_count",
]

#: Chebyshev nodes of the collocation route (per delay interval), at least.
COLLOCATION_NODES = 24
#: Newton's relative step below which a root counts as converged.
NEWTON_TOLERANCE = 1e-13


@dataclass(frozen=True)
class DelaySystem:
    """The linearised (delay) system in reduced first-order form ``B ż = A0 z + A1 z(t - τ)``.

    ``z = [q_kept, q̇]``: the displacements of the non-cyclic coordinates (``kept``) and every
    velocity. ``A0`` holds the bearings, ``A1`` the nip's Jacobians; the quasi-stationary
    system is ``B ż = (A0 + A1) z``. Shapes ``p.shape + (m, m)``.
    """

    A0: np.ndarray
    A1: np.ndarray
    B: np.ndarray
    tau: np.ndarray
    kept: tuple[int, ...]
    system: LinearSystem

    @property
    def size(self) -> int:
        """``m``, the reduced state's length."""
        return self.B.shape[-1]

    def characteristic(self, lam: np.ndarray, tau: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``Δ(λ)`` and ``Δ'(λ)`` for ``lam`` of shape ``p.shape + (k,)``: ``(..., k, m, m)``."""
        tau = self.tau if tau is None else tau
        lam = np.asarray(lam, dtype=complex)[..., None, None]
        e = np.exp(-lam * np.asarray(tau)[..., None, None, None])
        a0, a1, b = (x[..., None, :, :] for x in (self.A0, self.A1, self.B))
        return lam * b - a0 - e * a1, b + np.asarray(tau)[..., None, None, None] * e * a1


def delay_system(model: NipModel, p: Parameters, delay: np.ndarray | float | None = None) -> DelaySystem:
    """The reduced first-order matrices of ``model`` at ``p`` (``delay``: default ``model.delay(p)``, else 0)."""
    system = linearize(model, p)
    n = len(model.dofs)
    kb = model.bearing_stiffness(p)
    db = model.bearing_damping(p)
    jq = kb - system.stiffness  # ∂Q/∂q
    jqd = db - system.D  # ∂Q/∂q̇
    cyclic = [
        j for j in range(n) if np.all(kb[..., :, j] == 0.0) and np.all(jq[..., :, j] == 0.0) and np.all(kb[..., j, :] == 0.0)
    ]
    kept = tuple(j for j in range(n) if j not in cyclic)
    k = len(kept)
    shape = system.shape
    zero = np.zeros((*shape, k, k))
    sel = np.zeros((*shape, k, n))
    sel[..., np.arange(k), list(kept)] = 1.0
    a0 = np.concatenate([np.concatenate([zero, sel], axis=-1), np.concatenate([-kb[..., :, kept], -db], axis=-1)], axis=-2)
    a1 = np.concatenate([np.zeros((*shape, k, k + n)), np.concatenate([jq[..., :, kept], jqd], axis=-1)], axis=-2)
    b = np.zeros((*shape, k + n, k + n))
    b[..., np.arange(k), np.arange(k)] = 1.0
    b[..., k:, k:] = system.M
    if delay is None:
        delay = getattr(model, "delay", lambda _p: 0.0)(p)
    tau = np.broadcast_to(np.asarray(delay, dtype=float), shape)
    return DelaySystem(A0=a0, A1=a1, B=b, tau=tau, kept=kept, system=system)


def _scaling(ds: DelaySystem) -> tuple[np.ndarray, np.ndarray]:
    """Row and column scalings ``L``, ``R`` (as :mod:`calstudy.numerics.eigen`): ``v = q̇/ω``, rows by ``ω``, ``ω² m``."""
    n = len(ds.system.dofs)
    k = len(ds.kept)
    m = np.trace(ds.system.M, axis1=-2, axis2=-1) / n
    stiff = np.abs(np.trace(ds.system.stiffness, axis1=-2, axis2=-1))
    omega = np.sqrt(np.where(stiff > 0, stiff, m) / (m * n))
    col = np.concatenate([np.ones((*omega.shape, k)), np.repeat(omega[..., None], n, -1)], axis=-1)
    row = np.concatenate([np.repeat((1.0 / omega)[..., None], k, -1), np.repeat((1.0 / (omega**2 * m))[..., None], n, -1)], -1)
    return row, col


def _order(lam: np.ndarray) -> np.ndarray:
    """Representatives first (``Im λ > 0``, then the larger half of the real ones, rounded up), then partners."""
    real = lam.imag == 0.0
    re_key = np.where(real, -lam.real, np.inf)
    rank = np.argsort(np.argsort(re_key, axis=-1), axis=-1)
    n_real = real.sum(axis=-1, keepdims=True)
    representative = (lam.imag > 0) | (real & (rank < (n_real + 1) // 2))
    return np.lexsort((lam.real, np.abs(lam.imag), (~representative).astype(float)), axis=-1)


def _finish(
    ds: DelaySystem, lam: np.ndarray, right: np.ndarray, left: np.ndarray, derivative: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Order, map to the full state, normalise (see the module docstring) and wrap as :class:`Eigenanalysis`."""
    order = _order(lam)
    lam = np.take_along_axis(lam, order, -1)
    right = np.take_along_axis(right, order[..., None, :], -1)
    left = np.take_along_axis(left, order[..., None, :], -1)
    derivative = np.take_along_axis(derivative, order[..., None, None], -3)
    n = len(ds.system.dofs)
    kept = list(ds.kept)
    k = len(kept)
    shape = lam.shape[:-1]
    full_r = np.zeros((*shape, 2 * n, lam.shape[-1]), dtype=complex)
    full_l = np.zeros_like(full_r)
    full_r[..., kept, :] = right[..., :k, :]
    full_r[..., n:, :] = right[..., k:, :]
    full_l[..., kept, :] = left[..., :k, :]
    full_l[..., n:, :] = left[..., k:, :]
    cyclic = [j for j in range(n) if j not in kept]
    with np.errstate(divide="ignore", invalid="ignore"):
        for j in cyclic:  # θ = θ̇/λ
            full_r[..., j, :] = right[..., k + j, :] / lam
    scale = np.linalg.norm(full_r, axis=-2, keepdims=True)
    full_r, right = full_r / scale, right / scale
    idx = np.argmax(np.abs(full_r[..., :n, :]), axis=-2)[..., None, :]
    pivot = np.take_along_axis(full_r, idx, axis=-2)
    phase = np.abs(pivot) / pivot
    full_r, right = full_r * phase, right * phase
    dx = np.einsum("...kij,...jk->...ik", derivative, right)  # Δ'(λ_k) x_k
    ydx = np.sum(np.conj(left) * dx, axis=-2)
    cond = np.linalg.norm(left, axis=-2) * np.linalg.norm(right, axis=-2) / np.abs(ydx)
    full_l = full_l / np.conj(ydx)[..., None, :]
    return lam, full_r, full_l, cond


def _pencil_roots(ds: DelaySystem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Quasi-stationary eigenvalues of the reduced pencil ``((A0 + A1), B)``, with right and left vectors."""
    row, col = _scaling(ds)
    a = row[..., :, None] * (ds.A0 + ds.A1) * col[..., None, :]
    b = row[..., :, None] * ds.B * col[..., None, :]
    # a stack of pencils: one ggev call each without scipy's per-pencil wrapper (eigen._ggev: the same eigenvalues)
    lam, left, right = _ggev(a, b) if a.ndim > 2 else scipy.linalg.eig(a, b, left=True, right=True)
    return lam, col[..., :, None] * right, row[..., :, None] * left


def free_spin_eigenanalysis(model: NipModel, p: Parameters) -> Eigenanalysis:
    """Eigenvalues of a model with cyclic coordinates, without their spurious zero eigenvalues.

    ``2N - c`` eigenvalues for ``N`` degrees of freedom of which ``c`` are cyclic (the free
    roller's angle); one representative per mode first (:attr:`Eigenanalysis.representatives`:
    the ``N`` first, the spin's real eigenvalue among them), then the partners. The eigenvectors
    live in the full state ``[q, q̇]`` of ``model.dofs``.
    """
    ds = delay_system(model, p, delay=0.0)
    lam, right, left = _pencil_roots(ds)
    derivative = np.broadcast_to(ds.B[..., None, :, :], (*lam.shape, ds.size, ds.size))
    lam, full_r, full_l, cond = _finish(ds, lam, right, left, derivative)
    return Eigenanalysis(eigenvalues=lam, right=full_r, left=full_l, condition=cond, system=ds.system)


@dataclass(frozen=True)
class DelayEigenanalysis(Eigenanalysis):
    """:class:`Eigenanalysis` of a delayed system, with what the continued roots may miss.

    Attributes
    ----------
    delay
        ``τ`` (s).
    quasi_stationary
        The eigenvalues at ``τ = 0`` each root was continued from (same order).
    untracked_growth_rate
        Largest ``Re λ`` among the collocation route's roots that are not continued ones, where the
        collocation ran (the points ``untracked_bound`` is NaN); ``-inf``: none found there in the
        resolved part of the spectrum, or (``untracked_bound`` finite) no root other than the continued
        ones has ``Re λ > untracked_bound``. A value above the largest growth rate of
        :attr:`eigenvalues` means the least stable root is one of those.
    untracked_eigenvalue
        That root (Newton-polished), ``nan`` if none.
    untracked_bound
        ``s``: the argument principle (:func:`root_count`) proved that the continued roots are all the
        roots with ``Re λ > s`` (``s`` lies left of the least stable continued root and, down to
        ``-SCREEN_DEPTH/τ``, of every one: :func:`_screening_line`);
        NaN where it did not (then the collocation ran) and in the reference route, ``-inf`` at ``τ = 0``.
    bearing_stiffness, bearing_damping
        ``K_b``, ``D_b`` (the undelayed part; ``system`` holds the quasi-stationary matrices).
    """

    delay: np.ndarray = np.nan
    quasi_stationary: np.ndarray | None = None
    untracked_growth_rate: np.ndarray = -np.inf
    untracked_eigenvalue: np.ndarray = np.nan
    untracked_bound: np.ndarray = np.nan
    bearing_stiffness: np.ndarray | None = None
    bearing_damping: np.ndarray | None = None


def _newton_steps(d: np.ndarray, dd: np.ndarray) -> np.ndarray:
    """``-1/tr(Δ⁻¹ Δ')`` per root; ``0`` for a root where ``Δ`` is exactly singular (already on the root)."""
    try:
        return -1.0 / np.trace(np.linalg.solve(d, dd), axis1=-2, axis2=-1)
    except np.linalg.LinAlgError:  # one Δ exactly singular in the batch: go root by root
        flat_d = d.reshape(-1, *d.shape[-2:])
        flat_dd = dd.reshape(-1, *dd.shape[-2:])
        out = np.zeros(flat_d.shape[0], dtype=complex)
        for i in range(flat_d.shape[0]):
            try:
                out[i] = -1.0 / np.trace(np.linalg.solve(flat_d[i], flat_dd[i]))
            except np.linalg.LinAlgError:
                out[i] = 0.0
        return out.reshape(d.shape[:-2])


def _newton(ds: DelaySystem, lam: np.ndarray, tau: np.ndarray, iterations: int = 40) -> np.ndarray:
    """Newton's method on ``det Δ(λ)``: ``λ ← λ - 1/tr(Δ⁻¹ Δ')`` for every root (``(..., k)``)."""
    row, col = _scaling(ds)
    lam = np.array(lam, dtype=complex)
    for _ in range(iterations):
        d, dd = ds.characteristic(lam, tau)
        d = row[..., None, :, None] * d * col[..., None, None, :]
        dd = row[..., None, :, None] * dd * col[..., None, None, :]
        step = _newton_steps(d, dd)
        lam = lam + step
        if np.all(np.abs(step) <= NEWTON_TOLERANCE * np.maximum(np.abs(lam), 1.0)):
            return lam
    raise RuntimeError(f"delay route: Newton did not converge (last relative step {np.max(np.abs(step) / np.abs(lam)):.2g})")


def _null_vectors(ds: DelaySystem, lam: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Right and left null vectors of ``Δ(λ_k)`` (columns) and ``Δ'(λ_k)``, ``(..., m, k)`` and ``(..., k, m, m)``."""
    row, col = _scaling(ds)
    d, dd = ds.characteristic(lam)
    u, _, vh = np.linalg.svd(row[..., None, :, None] * d * col[..., None, None, :])
    right = col[..., :, None] * np.swapaxes(np.conj(vh[..., -1, :]), -1, -2)
    left = row[..., :, None] * np.swapaxes(u[..., :, -1], -1, -2)
    return right, left, dd


def delay_eigenanalysis(model: NipModel, p: Parameters, *, collocation_nodes: int = COLLOCATION_NODES) -> DelayEigenanalysis:
    """Roots of the delayed characteristic equation continued from the quasi-stationary ones.

    See the module docstring. Per point, the homotopy takes ``K = 8 + ⌈16 max|λ0| τ⌉`` steps in ``τ``
    (:func:`_homotopy`); Newton's method must converge at every one. The roots it misses are screened
    for by the argument principle on ``Re λ ≥ s`` (:func:`_screen`, ``s`` in ``untracked_bound``); the
    collocation (:func:`delay_collocation_eigenvalues`, ``collocation_nodes``) runs only at the points
    where the count differs from the continued roots (or is not resolved), and finds them there.
    """
    ds = delay_system(model, p)
    row, col = _scaling(ds)
    lam0 = scipy.linalg.eigvals(
        row[..., :, None] * (ds.A0 + ds.A1) * col[..., None, :], row[..., :, None] * ds.B * col[..., None, :]
    )
    tau = ds.tau
    lam = _homotopy(ds, lam0)
    right, left, dd = _null_vectors(ds, lam)
    lam_o, full_r, full_l, cond = _finish(ds, lam, right, left, dd)
    lam0_o = np.take_along_axis(lam0, _order(lam), -1)
    untracked = np.full(tau.shape, -np.inf)
    untracked_lam = np.full(tau.shape, np.nan, dtype=complex)
    bound = np.full(tau.shape, -np.inf)
    delayed = tau > 0
    if np.any(delayed):
        line, screened = _screen(ds, lam)
        line, screened = line.reshape(tau.shape), screened.reshape(tau.shape)
        bound = np.where(delayed, np.where(screened, line, np.nan), -np.inf)
        for idx in map(tuple, np.argwhere(delayed & ~screened)):
            extra = _untracked(ds, idx, lam[idx], collocation_nodes)
            if extra is not None:
                untracked[idx], untracked_lam[idx] = extra.real, extra
    return DelayEigenanalysis(
        eigenvalues=lam_o,
        right=full_r,
        left=full_l,
        condition=cond,
        system=ds.system,
        delay=np.asarray(tau),
        quasi_stationary=lam0_o,
        untracked_growth_rate=untracked if untracked.shape else float(untracked),
        untracked_eigenvalue=untracked_lam if untracked_lam.shape else complex(untracked_lam),
        untracked_bound=bound if bound.shape else float(bound),
        bearing_stiffness=model.bearing_stiffness(p),
        bearing_damping=model.bearing_damping(p),
    )


def delay_eigenanalysis_reference(
    model: NipModel, p: Parameters, *, collocation_nodes: int = COLLOCATION_NODES
) -> DelayEigenanalysis:
    """The reference route (the route before issue 12): homotopy and collocation at every point, LAPACK throughout.

    The homotopy uses ``K = 8 + ⌈16 max|λ0| τ⌉`` steps in ``τ`` with the largest ``|λ0| τ`` of the
    whole batch, Newton's method (``_newton``) converged to :data:`NEWTON_TOLERANCE` at every step; the
    collocation (:func:`delay_collocation_eigenvalues`) runs at every point with ``τ > 0``. Kept to
    test :func:`delay_eigenanalysis` against (``tests/numerics/test_delay_route.py``); ``untracked_bound`` is NaN.
    """
    ds = delay_system(model, p)
    lam0, _, _ = _pencil_roots(ds)
    tau = ds.tau
    steps = 8 + int(np.ceil(16.0 * float(np.max(np.abs(lam0) * tau[..., None])))) if np.any(tau > 0) else 0
    lam = np.array(lam0)
    for k in range(1, steps + 1):
        try:
            lam = _newton(ds, lam, tau * (k / steps))
        except RuntimeError:  # a real root meeting another one (a double root): leave the real axis
            lam = _newton(ds, lam + 1e-3j * np.abs(lam) * np.where(lam.imag >= 0, 1.0, -1.0), tau * (k / steps))
    right, left, dd = _null_vectors(ds, lam)
    lam_o, full_r, full_l, cond = _finish(ds, lam, right, left, dd)
    lam0_o = np.take_along_axis(lam0, _order(lam), -1)
    untracked = np.full(ds.tau.shape, -np.inf)
    untracked_lam = np.full(ds.tau.shape, np.nan, dtype=complex)
    if np.any(tau > 0):
        for idx in np.ndindex(ds.tau.shape):
            if not tau[idx] > 0:  # no delay: no other roots (the route before divided by zero here)
                continue
            extra = _untracked(ds, idx, lam[idx], collocation_nodes)
            if extra is not None:
                untracked[idx], untracked_lam[idx] = extra.real, extra
    return DelayEigenanalysis(
        eigenvalues=lam_o,
        right=full_r,
        left=full_l,
        condition=cond,
        system=ds.system,
        delay=np.asarray(tau),
        quasi_stationary=lam0_o,
        untracked_growth_rate=untracked if untracked.shape else float(untracked),
        untracked_eigenvalue=untracked_lam if untracked_lam.shape else complex(untracked_lam),
        bearing_stiffness=model.bearing_stiffness(p),
        bearing_damping=model.bearing_damping(p),
    )


# -- the fast route: the quasi-polynomial det P(λ) by batched elimination, screening by the argument principle ---------

#: Relative Newton step after which an intermediate homotopy step counts as converged (the last step uses
#: :data:`NEWTON_TOLERANCE`): the intermediate roots only have to stay on their path, and Newton's error
#: after a step of relative size ``δ`` is of order ``δ² |λ|/d`` (``d``: distance to the nearest other root).
HOMOTOPY_TOLERANCE = 1e-3
#: The screening line lies this fraction of the smallest tracked ``|λ|`` left of the leftmost tracked root ...
SCREEN_MARGIN = 0.1
#: ... and no further left than ``-SCREEN_DEPTH/τ`` (where ``|e^{-λτ}| ≤ e^{SCREEN_DEPTH}`` keeps the bound small).
SCREEN_DEPTH = 2.0
#: Largest phase change of ``det Δ`` and largest ``|Δλ| |f'/f|`` accepted on one contour interval.
SCREEN_PHASE = np.pi / 4
SCREEN_LIPSCHITZ = 1.0
#: Contour points before refinement, and bisection levels before a point falls back to the collocation.
SCREEN_NODES = 32
SCREEN_LEVELS = 40


@dataclass(frozen=True)
class _Mechanical:
    """``P(λ) = λ² M + λ (D_b - e J_q̇) + K_b - e J_q`` (``e = e^{-λτ}``; cyclic columns of ``K_b``, ``J_q`` zero).

    ``det Δ(λ) = λ^{k-n} det P(λ)`` for the reduced first-order ``Δ`` of :class:`DelaySystem` (the Schur
    complement of its ``λ I_k`` block), so both have the same roots; flat over the parameter points:
    shapes ``(points, n, n)``.
    """

    M: np.ndarray
    D: np.ndarray
    K: np.ndarray
    Jd: np.ndarray
    J: np.ndarray
    tau: np.ndarray
    deficit: int  # n - k: the order of the pole λ^{k-n}

    @classmethod
    def of(cls, ds: DelaySystem) -> _Mechanical:
        k = len(ds.kept)
        m = ds.size
        n = m - k
        pts = int(np.prod(ds.tau.shape, dtype=int))

        def flat(x: np.ndarray) -> np.ndarray:
            return np.ascontiguousarray(np.broadcast_to(x, (*ds.tau.shape, *x.shape[-2:])).reshape(pts, *x.shape[-2:]))

        a0, a1 = flat(ds.A0), flat(ds.A1)
        kb = np.zeros((pts, n, n))
        jq = np.zeros((pts, n, n))
        kb[..., list(ds.kept)] = -a0[:, k:, :k]
        jq[..., list(ds.kept)] = a1[:, k:, :k]
        return cls(flat(ds.B)[:, k:, k:], -a0[:, k:, k:], kb, a1[:, k:, k:], jq, ds.tau.reshape(pts), n - k)

    def log_derivative(self, point: np.ndarray, lam: np.ndarray, tau: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``det P(λ) λ^{k-n}`` (``= det Δ``) and ``d/dλ log det Δ`` at ``lam`` (flat, entry ``i`` of point ``point[i]``)."""
        tau = self.tau[point] if tau is None else tau
        lam = np.asarray(lam, complex)
        e = np.exp(-lam * tau)[:, None, None]
        x = lam[:, None, None]
        m, d, jd, j = self.M[point], self.D[point], self.Jd[point], self.J[point]
        lagged = j + x * jd  # J_q + λ J_q̇
        p = self.K[point] + x * (d + x * m) - e * lagged
        dp = d + 2.0 * x * m - e * jd + (tau[:, None, None] * e) * lagged
        det, trace = _det_and_trace(p, dp)
        if self.deficit:
            with np.errstate(divide="ignore", invalid="ignore"):
                det, trace = det * lam ** (-self.deficit), trace - self.deficit / lam
        return det, trace


def _det_and_trace(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``det A`` and ``tr(A⁻¹ B)`` of a batch ``(N, n, n)``: Gaussian elimination with partial pivoting, vectorised.

    For the small ``n`` here this is many times faster than LAPACK called matrix by matrix; an exactly
    singular ``A`` gives ``det = 0`` and a non-finite trace.
    """
    count, n = a.shape[0], a.shape[-1]
    w = np.concatenate([a, b], axis=-1).astype(complex)
    rows = np.arange(count)
    det = np.ones(count, complex)
    with np.errstate(divide="ignore", invalid="ignore"):
        for j in range(n):
            piv = j + np.argmax(np.abs(w[:, j:, j]), axis=1)
            swap = piv != j
            if np.any(swap):
                r = rows[swap]
                top = w[r, j].copy()
                w[r, j] = w[r, piv[swap]]
                w[r, piv[swap]] = top
                det[swap] = -det[swap]
            pivot = w[:, j, j]
            det = det * pivot
            if j < n - 1:
                factor = w[:, j + 1 :, j] / pivot[:, None]
                w[:, j + 1 :, j:] -= factor[:, :, None] * w[:, None, j, j:]
        x = np.zeros((count, n, n), complex)
        for i in range(n - 1, -1, -1):
            rhs = w[:, i, n:] - np.einsum("bl,blc->bc", w[:, i, i + 1 : n], x[:, i + 1 :, :])
            x[:, i, :] = rhs / w[:, i, i][:, None]
    return det, np.trace(x, axis1=-2, axis2=-1)


def _newton_flat(
    mech: _Mechanical, point: np.ndarray, lam: np.ndarray, tau: np.ndarray, tol: np.ndarray, iterations: int = 40
) -> tuple[np.ndarray, np.ndarray]:
    """Newton's method ``λ ← λ - 1/(d/dλ log det Δ)`` per entry until its own relative step is ``≤ tol`` (per entry).

    Returns the roots and a mask of the entries that converged within ``iterations``.
    """
    lam = np.array(lam, complex)
    todo = np.arange(lam.size)
    for _ in range(iterations):
        if todo.size == 0:
            break
        _, trace = mech.log_derivative(point[todo], lam[todo], tau[todo])
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(np.isfinite(trace) & (trace != 0), -1.0 / trace, 0.0)
        lam[todo] += step
        todo = todo[~(np.abs(step) <= tol[todo] * np.maximum(np.abs(lam[todo]), 1.0))]
    done = np.ones(lam.size, bool)
    done[todo] = False
    return lam, done


def _homotopy(ds: DelaySystem, lam0: np.ndarray) -> np.ndarray:
    """The roots continued from ``lam0`` (``τ = 0``) along ``τ_k = k τ/K_j``, ``K_j = 8 + ⌈16 |λ0_j| τ⌉`` per root.

    The reference route (:func:`delay_eigenanalysis_reference`) takes the largest ``K_j`` of the whole
    batch for every root; here each root takes its own (the step rule applied to the root it moves),
    with a secant predictor, intermediate steps converged to :data:`HOMOTOPY_TOLERANCE` (they only have
    to stay on the path: after a Newton step below it the error is of order its square) and the last step to
    :data:`NEWTON_TOLERANCE`. A root whose Newton iteration fails leaves the real axis as in the
    reference (a real root meeting another one); ``RuntimeError`` if it fails again.
    """
    mech = _Mechanical.of(ds)
    shape = lam0.shape
    n_roots = shape[-1]
    start = np.asarray(lam0, complex).reshape(-1)
    point = np.repeat(np.arange(mech.tau.size), n_roots)
    tau = mech.tau[point]
    steps = np.where(tau > 0, 8 + np.ceil(16.0 * np.abs(start) * tau), 0).astype(int)
    lam, prev = start.copy(), start.copy()
    for k in range(1, int(steps.max(initial=0)) + 1):
        active = np.nonzero(steps >= k)[0]
        guess = lam[active] + (lam[active] - prev[active] if k > 1 else 0.0)
        tol = np.where(steps[active] == k, NEWTON_TOLERANCE, HOMOTOPY_TOLERANCE)
        tau_k = tau[active] * k / steps[active]
        new, done = _newton_flat(mech, point[active], guess, tau_k, tol)
        previous = lam[active]
        if not np.all(done):  # a real root meeting another one (a double root): leave the real axis
            bad = ~done
            kick = previous[bad] + 1e-3j * np.abs(previous[bad]) * np.where(previous[bad].imag >= 0, 1.0, -1.0)
            retry, ok = _newton_flat(mech, point[active][bad], kick, tau_k[bad], tol[bad])
            if not np.all(ok):
                raise RuntimeError("delay route: Newton did not converge (also after leaving the real axis)")
            new[bad] = retry
            previous[bad] = retry  # no secant across the jump off the axis
        prev[active], lam[active] = previous, new
    return lam.reshape(shape)


def _screening_line(lam: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """The line ``Re λ = s`` per point (flat): left of the least stable tracked root and, down to ``-SCREEN_DEPTH/τ``, of all.

    ``s = min(max(min Re λ - SCREEN_MARGIN min|λ|, -SCREEN_DEPTH/τ), max Re λ - SCREEN_MARGIN min|λ|)``: a root
    the continuation missed and the count does not see is more damped than every continued root (or than
    ``SCREEN_DEPTH/τ`` and the least stable one), so it cannot be the least stable.
    """
    margin = SCREEN_MARGIN * np.min(np.abs(lam), axis=-1)
    with np.errstate(divide="ignore"):
        deepest = -SCREEN_DEPTH / tau
    return np.minimum(np.maximum(np.min(lam.real, axis=-1) - margin, deepest), np.max(lam.real, axis=-1) - margin)


def _root_radius(ds: DelaySystem, line: np.ndarray) -> np.ndarray:
    """``ρ(s) = ‖B⁻¹A0‖ + e^{-sτ} ‖B⁻¹A1‖`` (scaled, 2-norms) per point (flat): every root with ``Re λ ≥ s`` has ``|λ| ≤ ρ``.

    A root is an eigenvalue of ``B⁻¹(A0 + e^{-λτ} A1)`` and ``|e^{-λτ}| ≤ e^{-sτ}`` there.
    """
    row, col = _scaling(ds)
    b = row[..., :, None] * ds.B * col[..., None, :]
    c0 = np.linalg.solve(b, row[..., :, None] * ds.A0 * col[..., None, :])
    c1 = np.linalg.solve(b, row[..., :, None] * ds.A1 * col[..., None, :])
    norm0 = np.linalg.norm(c0, ord=2, axis=(-2, -1)).reshape(-1)
    norm1 = np.linalg.norm(c1, ord=2, axis=(-2, -1)).reshape(-1)
    return norm0 + np.exp(-line * ds.tau.reshape(-1)) * norm1


def _contour(line: np.ndarray, radius: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The upper half of the boundary of ``{Re λ ≥ s, |λ| ≤ r}`` at ``t ∈ [0, 1]``: from ``s`` up the line, then the arc to ``r``.

    For ``s ≤ -r`` the whole upper half circle from ``-r`` to ``r``.
    """
    inside = line > -radius
    top = np.where(inside, np.sqrt(np.maximum(radius**2 - line**2, 0.0)), 0.0)
    start = np.where(inside, np.arctan2(top, line), np.pi)
    arc = radius * start
    split = top / (top + arc)
    on_line = t < split
    with np.errstate(divide="ignore", invalid="ignore"):
        seg = line + 1j * top * np.where(split > 0, t / split, 0.0)
        angle = start * (1.0 - np.where(split < 1, (t - split) / (1.0 - split), 0.0))
    return np.where(on_line, seg, radius * np.exp(1j * angle))


def root_count(ds: DelaySystem, line: np.ndarray | float) -> np.ndarray:
    """The number of roots of ``det Δ`` with ``Re λ > s`` (``s = line``, per point), by the argument principle.

    The roots with ``Re λ ≥ s`` lie in ``|λ| ≤ ρ(s)`` (:func:`_root_radius`), so the winding number of
    ``det Δ`` along the boundary of ``{Re λ ≥ s, |λ| ≤ 1.1 ρ}`` counts *all* of them. ``det Δ(λ̄)`` is
    the conjugate of ``det Δ(λ)`` (real matrices), so the upper half of the contour suffices:
    ``Z = -Δarg/π`` from ``s`` to ``r``. Each interval of the contour is bisected until the phase change
    across it is below :data:`SCREEN_PHASE` and ``|Δλ| max|f'/f|`` below :data:`SCREEN_LIPSCHITZ`
    (``f'/f = Σ 1/(λ - λ_j)``: a root at distance ``d`` from an end forces ``|Δλ| ≤ d``, so no root's
    swing of the phase by ``π`` fits unseen between two samples). NaN where the contour meets a root
    (``det Δ = 0``), the bisection does not resolve it in :data:`SCREEN_LEVELS` levels, or the count is
    not an integer. Shape ``ds.tau.shape``.
    """
    mech = _Mechanical.of(ds)
    pts = mech.tau.size
    line = np.broadcast_to(np.asarray(line, float), ds.tau.shape).reshape(pts)
    radius = 1.1 * _root_radius(ds, line)
    total = np.zeros(pts)
    failed = np.zeros(pts, bool)
    grid = np.linspace(0.0, 1.0, SCREEN_NODES + 1)
    point = np.repeat(np.arange(pts), SCREEN_NODES + 1)
    t = np.tile(grid, pts)
    z = _contour(line[point], radius[point], t)
    f, g = mech.log_derivative(point, z)
    left = np.nonzero(np.arange(point.size) % (SCREEN_NODES + 1) != SCREEN_NODES)[0]  # intervals [j, j + 1] of one point
    iv = {"p": point[left], "ta": t[left], "tb": t[left + 1], "za": z[left], "zb": z[left + 1]}
    iv |= {"fa": f[left], "fb": f[left + 1], "ga": g[left], "gb": g[left + 1]}
    for _ in range(SCREEN_LEVELS):
        with np.errstate(divide="ignore", invalid="ignore"):
            phase = np.angle(iv["fb"] / iv["fa"])
            slope = np.abs(iv["zb"] - iv["za"]) * np.maximum(np.abs(iv["ga"]), np.abs(iv["gb"]))
        singular = ~(np.isfinite(phase) & np.isfinite(slope) & (iv["fa"] != 0) & (iv["fb"] != 0))
        failed[iv["p"][singular]] = True
        good = ~singular & (np.abs(phase) <= SCREEN_PHASE) & (slope <= SCREEN_LIPSCHITZ)
        np.add.at(total, iv["p"][good], phase[good])
        split = ~good & ~failed[iv["p"]]
        if not np.any(split):
            break
        iv = {key: value[split] for key, value in iv.items()}
        tm = 0.5 * (iv["ta"] + iv["tb"])
        zm = _contour(line[iv["p"]], radius[iv["p"]], tm)
        fm, gm = mech.log_derivative(iv["p"], zm)
        iv = {
            "p": np.concatenate([iv["p"], iv["p"]]),
            "ta": np.concatenate([iv["ta"], tm]),
            "tb": np.concatenate([tm, iv["tb"]]),
            "za": np.concatenate([iv["za"], zm]),
            "zb": np.concatenate([zm, iv["zb"]]),
            "fa": np.concatenate([iv["fa"], fm]),
            "fb": np.concatenate([fm, iv["fb"]]),
            "ga": np.concatenate([iv["ga"], gm]),
            "gb": np.concatenate([gm, iv["gb"]]),
        }
    else:
        failed[iv["p"]] = True
    count = -total / np.pi
    count = np.where(failed | (np.abs(count - np.round(count)) > 0.25), np.nan, np.round(count))
    return count.reshape(ds.tau.shape)


def _screen(ds: DelaySystem, lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Whether the continued roots ``lam`` are all the roots with ``Re λ > s`` (:func:`_screening_line`), per point.

    ``True`` where the continued roots right of ``s`` are distinct (relative ``1e-8``) and their number
    equals :func:`root_count`: then they *are* those roots, and no root the continuation missed has
    ``Re λ > s``. ``False`` where the count differs (a missed root, or two paths merged onto one root),
    is not resolved, or two continued roots coincide. Returns ``s`` and the mask, shape ``ds.tau.shape``.
    """
    flat = lam.reshape(-1, lam.shape[-1])
    line = _screening_line(flat, ds.tau.reshape(-1))
    right = flat.real > line[:, None]
    expected = np.sum(right, axis=-1)
    gap = np.where(np.eye(flat.shape[-1], dtype=bool), np.inf, np.abs(flat[:, :, None] - flat[:, None, :]))
    distinct = ~np.any(gap <= 1e-8 * np.abs(flat)[:, :, None], axis=(-2, -1))
    count = root_count(ds, line.reshape(ds.tau.shape)).reshape(-1)
    return line.reshape(ds.tau.shape), (distinct & (count == expected)).reshape(ds.tau.shape)


def _point(ds: DelaySystem, idx: tuple[int, ...]) -> DelaySystem:
    sub = ds.system
    if idx:
        sub = LinearSystem(
            model=sub.model,
            dofs=sub.dofs,
            M=sub.M[idx],
            D=sub.D[idx],
            K=sub.K[idx],
            N=sub.N[idx],
            jacobian_error=sub.jacobian_error[idx],
            parameters=sub.parameters,
        )
    return DelaySystem(A0=ds.A0[idx], A1=ds.A1[idx], B=ds.B[idx], tau=ds.tau[idx], kept=ds.kept, system=sub)


def _untracked(ds: DelaySystem, idx: tuple[int, ...], tracked: np.ndarray, nodes: int) -> complex | None:
    """The rightmost collocation root (polished) that is none of the ``tracked`` ones, or ``None``."""
    one = _point(ds, idx)
    roots = _collocation(one, nodes)
    tol = 1e-6 * np.maximum(np.abs(roots), 1.0)
    new = roots[np.all(np.abs(roots[:, None] - tracked[None, :]) > tol[:, None], axis=1)]
    # keep the resolved part of the spectrum: |λ| τ within the nodes' reach
    new = new[np.abs(new) * float(one.tau) < 0.5 * nodes]
    if new.size == 0:
        return None
    best = new[np.argmax(new.real)]
    try:
        polished = complex(_newton(one, np.array([best]), one.tau)[0])
    except RuntimeError:
        return complex(best)
    return polished if np.all(np.abs(polished - tracked) > 1e-8 * abs(polished)) else None


def _chebyshev(nodes: int) -> tuple[np.ndarray, np.ndarray]:
    """Chebyshev points ``x_j = cos(jπ/N)`` and their differentiation matrix (Trefethen, *Spectral Methods*, cheb)."""
    x = np.cos(np.pi * np.arange(nodes + 1) / nodes)
    c = np.hstack([2.0, np.ones(nodes - 1), 2.0]) * (-1.0) ** np.arange(nodes + 1)
    dx = x[:, None] - x[None, :]
    d = np.outer(c, 1.0 / c) / (dx + np.eye(nodes + 1))
    return x, d - np.diag(np.sum(d, axis=1))


def _collocation(ds: DelaySystem, nodes: int) -> np.ndarray:
    """Eigenvalues of the collocated infinitesimal generator (one parameter point)."""
    tau = float(ds.tau)
    row, col = _scaling(ds)
    b = row[:, None] * ds.B * col[None, :]
    a0 = np.linalg.solve(b, row[:, None] * ds.A0 * col[None, :])
    a1 = np.linalg.solve(b, row[:, None] * ds.A1 * col[None, :])
    m = ds.size
    _, d = _chebyshev(nodes)
    gen = np.kron(d * (2.0 / tau), np.eye(m))  # θ_j = τ (x_j - 1)/2, d/dθ = (2/τ) d/dx
    gen[:m, :] = 0.0
    gen[:m, :m] = a0
    gen[:m, -m:] = a1
    return np.linalg.eigvals(gen)


def delay_collocation_eigenvalues(model: NipModel, p: Parameters, nodes: int = COLLOCATION_NODES) -> np.ndarray:
    """Rightmost roots of the delayed characteristic equation by Chebyshev collocation (one point).

    The independent route: the history ``z(t + θ)``, ``-τ ≤ θ ≤ 0``, is collocated at
    ``nodes + 1`` Chebyshev points; the generator ``d/dθ`` with the boundary row
    ``B ż(t) = A0 z(t) + A1 z(t - τ)`` has eigenvalues that converge spectrally to the roots with
    ``|λ| τ`` well below ``nodes`` (Breda, Maset & Vermiglio, SIAM J. Sci. Comput. 27, 2005).
    Sorted by decreasing real part.
    """
    ds = delay_system(model, p)
    if ds.tau.shape:
        raise ValueError("delay_collocation_eigenvalues needs a single parameter point")
    if not float(ds.tau) > 0.0:
        raise ValueError(f"delay = {float(ds.tau)} is not allowed: the collocation route needs a delay > 0")
    roots = _collocation(ds, nodes)
    return roots[np.argsort(-roots.real)]


def delay_modal_coordinate(eig: Eigenanalysis, mode: int, t: np.ndarray, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
    """Modal coordinate of a delayed system: the spectral projection with its history term.

    ``η(t) = yᴴ [B z(t) + ∫_{-τ}^0 e^{-λ(θ + τ)} A1 z(t + θ) dθ]`` (Hale's bilinear form) with the
    left vector ``y`` scaled to ``yᴴ Δ'(λ) x = 1``: ``η = e^{λt}`` along the mode, and the other
    roots drop out. ``q``, ``qdot`` are ``(time, N)`` on the uniform grid ``t``; the integral is
    taken by the trapezoidal rule on that grid, so ``τ`` must be a multiple of the grid step.
    Returns ``η`` at the samples with a full history (``t >= t[0] + τ``) and those times.
    """
    if not isinstance(eig, DelayEigenanalysis):
        raise TypeError("delay_modal_coordinate needs the DelayEigenanalysis of the delay route")
    system = eig.system
    n = len(system.dofs)
    tau = float(eig.delay)
    lam = complex(eig.eigenvalues[mode])
    y = np.asarray(eig.left)[:, mode]
    h = float(t[1] - t[0])
    lag = round(tau / h)
    if lag and abs(lag * h - tau) > 1e-9 * tau:
        raise ValueError(f"delay {tau} is not a multiple of the grid step {h}")
    z = np.concatenate([np.asarray(q, float), np.asarray(qdot, float)], axis=-1)
    # full-state B and A1 (the nip's Jacobians in the velocity rows)
    jq = (eig.bearing_stiffness - system.stiffness, eig.bearing_damping - system.D)  # ∂Q/∂q, ∂Q/∂q̇
    bz = np.concatenate([z[:, :n], z[:, n:] @ system.M.T], axis=-1)
    a1z = np.concatenate([np.zeros((len(t), n)), z[:, :n] @ jq[0].T + z[:, n:] @ jq[1].T], axis=-1)
    weights = np.exp(-lam * (np.arange(-lag, 1) * h + tau)) * h
    weights[[0, -1]] *= 0.5
    out = []
    for i in range(lag, len(t)):
        hist = weights @ a1z[i - lag : i + 1]
        out.append(np.conj(y) @ (bz[i] + hist))
    return np.asarray(out), np.asarray(t[lag:])


ROUTES: dict[str, Callable[[NipModel, Parameters], Eigenanalysis]] = {
    "free-spin": free_spin_eigenanalysis,
    "delay": delay_eigenanalysis,
}
