"""Linearisation ``M q̈ + D q̇ + (K + N) q = 0`` (Eq. (23)) from the nonlinear forces.

Two routes to the nip forces' Jacobians ``∂Q/∂q``, ``∂Q/∂q̇`` (``method``):

* ``"analytic"``: :func:`calstudy.physics.jacobians.nip_force_jacobians`, the quadrature
  differentiated under the integral sign (Leibniz's rule for the moving nip ends and
  sticking points). Available for the exact classes of the four faithful models
  (:func:`calstudy.physics.jacobians.has_analytic_jacobians`).
* ``"numerical"``, the reference: the nip forces differentiated numerically (below). Every
  model, including the variant models of :mod:`calstudy.physics.variants` and any subclass,
  which may change the forces.

``"auto"`` (the default) takes the analytic route where it exists and the numerical one
otherwise. ``docs/numerics.md`` gives the size of their difference (the numerical route's
truncation) and the command that measures it.

The numerical route: central differences with
Richardson extrapolation, the step of every column chosen by a convergence
test (the step, as a power of ten of the state's natural scale, where
successive estimates agree best). Near a nip end the slip models' forces are
smooth only on either side of the state where the sticking point reaches that
end (not differentiable there). Where a column's step would come within
:data:`EDGE_STEP_FRACTION` of the distance, along that column, to such a state
(found from the smooth margins of
:meth:`~calstudy.physics.models.NipModel.stick_margins`), the difference is
one-sided, away from it; only before a nip exit seen from inside the nip, a
square-root branch point (Eq. (9a)'s ``1/sin α_st``), the step is capped
instead. No difference straddles the end: the result is the derivative of the
side the steady state lies on, right up to the nip end. No closed form is used in
either route: :mod:`calstudy.physics.closed_forms` implements the paper's Eqs. (8)–(11) and
(29)–(30) independently and the tests compare them.

Examples
--------
>>> from calstudy.physics.models import get_model
>>> from calstudy.numerics.linearization import linearize
>>> model = get_model("single-slip")
>>> sys = linearize(model, model.parameters())
>>> sys.dofs, sys.jacobian_method
(('x', 'y'), 'analytic')
>>> bool(abs(sys.N[0, 1]) > 0)     # the one-sided coupling of Eq. (10)
True
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np
import xarray as xr

from calstudy.physics.jacobians import has_analytic_jacobians, nip_force_jacobians
from calstudy.physics.models import NipModel
from calstudy.physics.parameters import ParameterError, Parameters

__all__ = [
    "ANALYTIC_ROUNDOFF",
    "CANDIDATE_EXPONENTS",
    "EDGE_STEP_FRACTION",
    "JACOBIAN_METHODS",
    "EdgeSteps",
    "LinearSystem",
    "edge_steps",
    "jacobian_method",
    "linearize",
    "nip_jacobians",
    "numerical_jacobians",
]

#: Steps tried by the convergence test: natural scale × 10^-k.
CANDIDATE_EXPONENTS = tuple(range(1, 10))
#: Largest step as a fraction of the distance to the nearest non-differentiable state
#: (a sticking point at a nip end): the Richardson error then scales as this fraction⁴.
EDGE_STEP_FRACTION = 1e-2
#: Values of ``method``: ``"auto"`` picks the analytic route where the model has one.
JACOBIAN_METHODS = ("auto", "analytic", "numerical")
#: Error estimate of the analytic route, per point: this many ε times the largest entry of the
#: matrix (round-off of the sums; the quadrature's error is below it, ``docs/numerics.md``).
ANALYTIC_ROUNDOFF = 64.0 * float(np.finfo(float).eps)


@dataclass(frozen=True)
class LinearSystem:
    """Coefficient matrices of Eq. (23), labelled with their degrees of freedom.

    Attributes
    ----------
    model, dofs
        Model name and degrees of freedom (rows and columns of every matrix).
    M, D
        Mass and damping matrices (bearing damping plus the nip's ``-∂Q/∂q̇``).
    K, N
        Symmetric and skew-symmetric parts of the stiffness ``K_b - ∂Q/∂q``
        (``N`` is the circulatory part).
    jacobian_error
        Estimated absolute error of every entry of ``D`` and ``K + N`` (shape
        ``(..., 2, n, n)``: damping, stiffness): from the Richardson step on the
        numerical route, :data:`ANALYTIC_ROUNDOFF` times the matrix's largest entry on the
        analytic one.
    parameters
        The parameter set the matrices belong to.
    jacobian_method
        ``"analytic"`` or ``"numerical"``: the route the nip Jacobians took.
    """

    model: str
    dofs: tuple[str, ...]
    M: np.ndarray
    D: np.ndarray
    K: np.ndarray
    N: np.ndarray
    jacobian_error: np.ndarray
    parameters: Parameters
    jacobian_method: str = "numerical"

    @property
    def stiffness(self) -> np.ndarray:
        """``K + N``."""
        return self.K + self.N

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the parameter grid (``()`` for one point)."""
        return self.M.shape[:-2]

    def first_order(self) -> tuple[np.ndarray, np.ndarray]:
        """Pencil ``(A, B)`` of ``B ż = A z`` with ``z = [q, q̇]``.

        ``A = [[0, I], [-(K+N), -D]]``, ``B = [[I, 0], [0, M]]``: the
        generalised eigenproblem ``A x = λ B x`` needs no inverse of ``M``.
        """
        n = len(self.dofs)
        shape = self.shape
        eye = np.broadcast_to(np.eye(n), (*shape, n, n))
        zero = np.zeros((*shape, n, n))
        a = np.block([[zero, eye], [-self.stiffness, -self.D]])
        b = np.block([[eye, zero], [zero, self.M]])
        return a, b

    def to_xarray(self) -> xr.Dataset:
        """The matrices as a Dataset with dimensions ``(..., dof, dof_col)``."""
        lead = [f"point_{i}" for i in range(len(self.shape))]
        dims = (*lead, "dof", "dof_col")
        coords = {"dof": list(self.dofs), "dof_col": list(self.dofs)}
        attrs = {
            "M": ("mass matrix", "kg"),
            "D": ("damping matrix (bearings and nip)", "N s/m"),
            "K": ("symmetric part of the stiffness matrix", "N/m"),
            "N": ("skew-symmetric (circulatory) part of the stiffness matrix", "N/m"),
        }
        data = {key: xr.Variable(dims, getattr(self, key), {"long_name": ln, "units": u}) for key, (ln, u) in attrs.items()}
        ds = xr.Dataset(data, coords=coords)
        ds["dof"].attrs.update(long_name="degree of freedom (row)", units="1")
        ds["dof_col"].attrs.update(long_name="degree of freedom (column)", units="1")
        ds.attrs["model"] = self.model
        return ds


@dataclass(frozen=True)
class EdgeSteps:
    """Where, along every state column, the nip forces stop being smooth (sticking point at a nip end).

    Attributes
    ----------
    near, far
        Distance (state units, shape ``(..., 2n)``) to the nearest such state on
        the nearer and on the farther side of the steady state (``inf``: none).
    direction
        ``+1`` or ``-1``: the side of the farther one.
    singular
        The nearer one is a nip exit seen from inside the nip: the forces have a
        square-root branch point there (Eq. (9a)'s ``1/sin α_st``), so steps must
        stay well inside ``near`` on both sides. At the other ends the forces on
        the steady state's side continue analytically past the end.
    """

    near: np.ndarray
    far: np.ndarray
    direction: np.ndarray
    singular: np.ndarray


def edge_steps(model: NipModel, p: Parameters, z0: np.ndarray) -> EdgeSteps:
    """Distances along every state column from ``z0`` to the states with a sticking point at a nip end.

    The margins of :meth:`~calstudy.physics.models.NipModel.stick_margins` are
    smooth in the state; each one's zero lies, to first order, ``-m / (∂m/∂z_j)``
    away along column ``j``.
    """
    n = len(model.dofs)
    shape = np.broadcast_shapes(z0.shape, (*p.shape, 2 * n))
    m0 = model.stick_margins(p, z0[..., :n], z0[..., n:])
    if m0.shape[-1] == 0:
        inf = np.full(shape, np.inf)
        return EdgeSteps(inf, inf, np.ones(shape), np.zeros(shape, dtype=bool))
    eye = np.eye(2 * n)
    delta = _scales(model, p) * 1e-6
    z = z0[..., None, :] + np.concatenate([eye, -eye], axis=0) * delta[..., None, :]
    mp, mm = np.split(model.stick_margins(p, z[..., :n], z[..., n:]), 2, axis=-2)  # (..., 2n, F)
    slope = (mp - mm) / (2.0 * delta[..., :, None])
    m = np.broadcast_to(m0[..., None, :], slope.shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(slope != 0.0, -m / slope, np.inf)  # signed step to each zero
    up = np.min(np.where(t > 0.0, t, np.inf), axis=-1)
    down = np.min(np.where(t < 0.0, -t, np.inf), axis=-1)
    down = np.where(np.any(t == 0.0, axis=-1), 0.0, down)
    near_idx = np.argmin(np.abs(t), axis=-1)
    # exit margins (even index, c - 1) are negative inside the nip
    exit_inside = (near_idx % 2 == 0) & (np.take_along_axis(m, near_idx[..., None], -1)[..., 0] < 0.0)
    near = np.minimum(up, down)
    return EdgeSteps(
        near=near,
        far=np.maximum(up, down),
        direction=np.where(up >= down, 1.0, -1.0),
        singular=exit_inside & np.isfinite(near),
    )


def _central(
    model: NipModel, p: Parameters, z0: np.ndarray, steps: np.ndarray, edges: EdgeSteps | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Richardson-extrapolated differences of Q at ``z0``.

    ``steps`` has shape ``p.shape + (2n,)`` (one step per state column).
    Central differences (``±h, ±h/2``) where they stay within
    :data:`EDGE_STEP_FRACTION` of ``edges.near``; otherwise one-sided ones
    (``h, h/2, h/4`` towards ``edges.far``, at most half of it), or, before a
    singular exit, central ones with the step capped. Returns the Jacobian
    ``∂Q/∂z`` and its error estimate, shape ``(..., n, 2n)``.
    """
    n = len(model.dofs)
    one_sided = None
    if edges is not None:
        cap = EDGE_STEP_FRACTION * edges.near
        crossing = steps > cap
        one_sided = crossing & ~edges.singular
        steps_os = np.minimum(steps, 0.5 * edges.far) * edges.direction
        steps = np.where(crossing & edges.singular, cap, steps)
    eye = np.eye(2 * n)
    # perturbations (+h, -h, +h/2, -h/2) of every column: shape (..., 8n, 2n)
    offsets = np.concatenate([eye, -eye, 0.5 * eye, -0.5 * eye], axis=0)
    z = z0[..., None, :] + offsets * steps[..., None, :]
    f = model.nip_forces(p, z[..., :n], z[..., n:])
    fp, fm, fp2, fm2 = np.split(f, 4, axis=-2)  # (..., 2n, n): row = perturbed column
    h = steps[..., :, None]
    j1 = (fp - fm) / (2.0 * h)
    j2 = (fp2 - fm2) / h
    jac = j2 + (j2 - j1) / 3.0
    err = np.abs(j2 - j1) / 3.0
    if one_sided is not None and np.any(one_sided):
        jac_os, err_os = _one_sided(model, p, z0, steps_os)
        jac = np.where(one_sided[..., :, None], jac_os, jac)
        err = np.where(one_sided[..., :, None], err_os, err)
    return np.swapaxes(jac, -1, -2), np.swapaxes(err, -1, -2)


def _one_sided(model: NipModel, p: Parameters, z0: np.ndarray, steps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Richardson-extrapolated one-sided differences (signed ``steps``; ``h, h/2, h/4``), rows = columns.

    With ``F(h) = (Q(z0 + h) - Q(z0))/h = Q' + c1 h + c2 h² + …``:
    ``R(h) = 2 F(h/2) - F(h)`` and ``(4 R(h/2) - R(h))/3``, error ``O(h³)``.
    """
    n = len(model.dofs)
    eye = np.eye(2 * n)
    offsets = np.concatenate([np.zeros((1, 2 * n)), eye, 0.5 * eye, 0.25 * eye], axis=0)
    z = z0[..., None, :] + offsets * steps[..., None, :]
    f = model.nip_forces(p, z[..., :n], z[..., n:])
    f0 = f[..., :1, :]
    f1, f2, f4 = np.split(f[..., 1:, :], 3, axis=-2)
    h = steps[..., :, None]
    d1 = (f1 - f0) / h
    d2 = (f2 - f0) / (0.5 * h)
    d4 = (f4 - f0) / (0.25 * h)
    r1 = 2.0 * d2 - d1
    r2 = 2.0 * d4 - d2
    return r2 + (r2 - r1) / 3.0, np.abs(r2 - r1) / 3.0


def _scales(model: NipModel, p: Parameters) -> np.ndarray:
    dq, dv = model.state_scales(p)
    n = len(model.dofs)
    return np.concatenate([np.repeat(np.asarray(dq)[..., None], n, -1), np.repeat(np.asarray(dv)[..., None], n, -1)], -1)


def _choose_exponents(model: NipModel, p: Parameters, z0: np.ndarray) -> np.ndarray:
    """Convergence test: per column, the exponent whose estimate changes least when refined."""
    scale = _scales(model, p)
    edges = edge_steps(model, p, z0)
    estimates = []
    for k in CANDIDATE_EXPONENTS:
        jac, _ = _central(model, p, z0, scale * 10.0**-k, edges)
        estimates.append(jac)
    est = np.stack(estimates)  # (K, n, m)
    change = np.linalg.norm(np.diff(est, axis=0), axis=-2)  # (K-1, m)
    norms = np.linalg.norm(est, axis=-2)  # (K, m)
    size = norms[1:] + 1e-300
    rel = change / size
    all_zero = np.all(norms == 0.0, axis=0)
    # a column that vanishes at some steps only: the perturbation fell below round-off there (e.g. ẏ through a
    # small tilt sin α0 off the steady state); two such zeros "agree" without resolving anything
    vanished = (norms[1:] == 0.0) | (norms[:-1] == 0.0)
    rel = np.where(vanished & ~all_zero, np.inf, rel)
    best = np.argmin(rel, axis=0)
    exps = np.asarray(CANDIDATE_EXPONENTS, dtype=float)[1:][best]
    return np.where(all_zero, 6.0, exps)


def numerical_jacobians(
    model: NipModel, p: Parameters, z0: np.ndarray | None = None, exponents: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The numerical route: ``∂Q/∂q``, ``∂Q/∂q̇`` at the state ``z0 = [q, q̇]`` and their error estimates.

    ``z0`` (default the steady state, ``0``) has shape ``p.shape + (2n,)`` or ``(2n,)``.
    For a sweep (array parameters) the convergence test runs at the first
    point and its exponents are used at every point with that point's own
    natural scales (each capped by that point's own distance to a nip end,
    :func:`edge_steps`); the returned error estimates are per point.
    """
    n = len(model.dofs)
    shape = p.shape
    at_steady_state = z0 is None
    z0 = np.zeros((*shape, 2 * n)) if z0 is None else np.broadcast_to(np.asarray(z0, dtype=float), (*shape, 2 * n))
    if exponents is None:
        point = p.point((0,) * len(shape)) if shape else p.as_floats()
        ref = model.parameters(point) if shape else p
        exponents = _steady_state_exponents(model, point) if at_steady_state else None
        if exponents is None:
            exponents = _choose_exponents(model, ref, z0[(0,) * len(shape)])
            if at_steady_state:
                _remember_exponents(model, point, exponents)
    distinct = _distinct_points(model, p) if at_steady_state else None
    if distinct is not None:  # points that differ in the bearing damping only: one evaluation each
        sub, inverse = distinct
        dq, dqdot, eq, eqdot = numerical_jacobians(model, sub, exponents=exponents)
        return tuple(np.reshape(a[inverse], (*shape, *a.shape[1:])) for a in (dq, dqdot, eq, eqdot))  # type: ignore[return-value]
    steps = _scales(model, p) * 10.0 ** -np.asarray(exponents)
    jac, err = _central(model, p, z0, steps, edge_steps(model, p, z0))
    return jac[..., :n], jac[..., n:], err[..., :n], err[..., n:]


#: The convergence test's exponents at the steady state, per model object and nip point (the point's
#: values but its bearing dampings): a damping sweep starts where the nominal point is, and a study
#: linearises both with one model (calstudy.studies.hypotheses); the test is ~9 Jacobians at a point.
_EXPONENTS: weakref.WeakKeyDictionary[NipModel, dict[tuple, np.ndarray]] = weakref.WeakKeyDictionary()


def _nip_point_key(model: NipModel, point: dict[str, float]) -> tuple:
    return tuple(sorted((k, v) for k, v in point.items() if k not in model.bearing_damping_keys))


def _steady_state_exponents(model: NipModel, point: dict[str, float]) -> np.ndarray | None:
    found = _EXPONENTS.get(model, {}).get(_nip_point_key(model, point))
    return None if found is None else found.copy()


def _remember_exponents(model: NipModel, point: dict[str, float], exponents: np.ndarray) -> None:
    try:
        _EXPONENTS.setdefault(model, {})[_nip_point_key(model, point)] = np.array(exponents)
    except TypeError:  # a model that cannot be weakly referenced: no memory
        pass


def _distinct_points(model: NipModel, p: Parameters) -> tuple[Parameters, np.ndarray] | None:
    """The points of a sweep that differ in more than the bearing damping, and each point's index among them.

    The nip forces do not read the bearing dampings (:attr:`NipModel.bearing_damping_keys`), so
    their Jacobians at the steady state are the same at points that differ only there (a damping
    sweep: one point). Returns the distinct points (flat, in order of first occurrence) and the
    flat index of each point's distinct one; None if every point is distinct.
    """
    if not p.shape or not model.bearing_damping_keys:
        return None
    size = int(np.prod(p.shape))
    flat = {k: np.broadcast_to(np.asarray(p[k], dtype=float), p.shape).reshape(size) for k in p}
    rows = np.stack([v for k, v in flat.items() if k not in model.bearing_damping_keys], axis=-1)
    _, first, inverse = np.unique(rows, axis=0, return_index=True, return_inverse=True)
    if len(first) == size:
        return None
    order = np.argsort(first)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    picks = first[order]
    sub = model.parameters({k: (v[picks] if np.ndim(p[k]) else p[k]) for k, v in flat.items()})
    return sub, rank[np.ravel(inverse)]


def jacobian_method(model: NipModel, method: str = "auto", exponents: np.ndarray | None = None) -> str:
    """The route ``method`` resolves to for ``model``: ``"analytic"`` or ``"numerical"``.

    ``"auto"`` is analytic where :func:`~calstudy.physics.jacobians.has_analytic_jacobians`
    holds (the exact faithful model classes, no ``variants``) and no ``exponents`` are given
    (they are the numerical route's steps).

    Raises
    ------
    ParameterError
        ``method`` not one of :data:`JACOBIAN_METHODS`, or ``"analytic"`` for a model without
        analytic Jacobians or together with ``exponents``.
    """
    if method not in JACOBIAN_METHODS:
        raise ParameterError("method", method, f"method must be one of {', '.join(JACOBIAN_METHODS)}")
    analytic = has_analytic_jacobians(model)
    if method == "analytic" and not analytic:
        why = f"model {model.name!r} ({type(model).__name__}) has no analytic Jacobians: use 'numerical' or 'auto'"
        raise ParameterError("method", method, why)
    if method == "analytic" and exponents is not None:
        raise ParameterError("method", method, "exponents are the numerical route's steps: use method='numerical' with them")
    if method == "auto":
        return "analytic" if analytic and exponents is None else "numerical"
    return method


def nip_jacobians(
    model: NipModel, p: Parameters, exponents: np.ndarray | None = None, *, method: str = "auto"
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``∂Q/∂q``, ``∂Q/∂q̇`` at the steady state and their error estimates.

    The route follows :func:`jacobian_method`; see :func:`numerical_jacobians` for the
    numerical one (``exponents``: its steps) and :data:`ANALYTIC_ROUNDOFF` for the analytic
    route's error estimate.
    """
    if jacobian_method(model, method, exponents) == "numerical":
        return numerical_jacobians(model, p, exponents=exponents)
    dq, dqdot = nip_force_jacobians(model, p)
    return dq, dqdot, _roundoff(dq), _roundoff(dqdot)


def _roundoff(jac: np.ndarray) -> np.ndarray:
    size = np.max(np.abs(jac), axis=(-2, -1), keepdims=True)
    return np.broadcast_to(ANALYTIC_ROUNDOFF * size, jac.shape)


def linearize(model: NipModel, p: Parameters, exponents: np.ndarray | None = None, *, method: str = "auto") -> LinearSystem:
    """Linearise ``model`` about its steady state at parameters ``p`` (Eq. (23)).

    ``D = D_b - ∂Q/∂q̇`` and ``K + N = K_b - ∂Q/∂q``, split into symmetric
    ``K`` and skew-symmetric ``N``. ``method`` (``"auto"``, ``"analytic"``,
    ``"numerical"``) chooses the route to the nip Jacobians (:func:`jacobian_method`).
    """
    route = jacobian_method(model, method, exponents)
    dq, dqdot, eq, eqdot = nip_jacobians(model, p, exponents, method=route)
    stiffness = model.bearing_stiffness(p) - dq
    damping = model.bearing_damping(p) - dqdot
    sym = 0.5 * (stiffness + np.swapaxes(stiffness, -1, -2))
    return LinearSystem(
        model=model.name,
        dofs=model.dofs,
        M=model.mass_matrix(p),
        D=damping,
        K=sym,
        N=stiffness - sym,
        jacobian_error=np.stack([eqdot, eq], axis=-3),
        parameters=p,
        jacobian_method=route,
    )
