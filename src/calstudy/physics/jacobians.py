"""Analytic Jacobians ``∂Q/∂q``, ``∂Q/∂q̇`` of the nip forces of the four faithful models.

The nip forces (:mod:`calstudy.physics.nip`) are integrals over the nip whose integrand and
whose limits depend on the state: the line load ``F_bn = k_by (h1 - h(s))`` through the
compression ``δ = h1 - h_min``, the nip entry ``s_hat``, the sticking points ``s_st`` (slip
models, through the sticking conditions Eqs. (5), (18)) and, for two rollers, the tilt
``α0`` of the line of centres (Eqs. (12)–(16)). Differentiating under the integral sign
with Leibniz's rule:

* ``∂P/∂δ = k_by s_hat``: the integrand's derivative is ``k_by``; the entry's term vanishes
  because the line load vanishes at the entry (``h(s_hat) = h1``);
* slip models (Eqs. (6), (19)): ``T = ∫ F_bn g(s, ±) ds`` with the slip law
  ``g = τ/F_bn`` (:func:`calstudy.physics.nip.slip_tangent_ratio`), upper sign before the
  sticking point, lower after it. ``∂T/∂δ = k_by ∫ g ds``; the sticking point contributes
  the jump of the integrand across it, ``F_bn(s_st) [g(s_st, +) - g(s_st, -)] ∂s_st``
  (the origin of Eq. (9a)'s damping), with ``s_st = r sqrt(1 - c²)`` (``∂s_st/∂c = -r² c/s_st``)
  where it lies inside the nip and no term where it is clipped to a nip end (at the exit it
  does not move, at the entry the load vanishes);
* sticking models (Eq. (27)): the shear ``u(s)`` vanishes at the entry and
  ``∂u/∂s_hat = v/(Ω r cos β_hat) - 1``, the same at every ``s``, so
  ``∂T/∂s_hat = k_bx s_hat (v/(Ω r cos β_hat) - 1)``;
* two rollers: the generalised forces ``(-P sin α0 + T1 cos α0, P cos α0 + T1 sin α0, …)``
  by the product rule with the derivatives of ``α0``, ``δ`` and ``s_hat`` from Eq. (12)
  (``h_min = D - r1 - r2``, ``D`` the distance of the centres) and the closed form of the
  entry in :func:`calstudy.physics.geometry.two_roller_nip`.

The remaining integrals (``∫ g ds``) are taken with the same Gauss–Legendre rule as the
forces, on the pieces either side of each sticking point. The result is the derivative of
the integral; it differs from the derivative of the forces' quadrature sums only by the
quadrature's own error. ``tests/physics/test_jacobians.py`` checks it against the numerical route
(:func:`calstudy.numerics.linearization.numerical_jacobians`) at random states and parameters.

Only the exact classes of :data:`calstudy.physics.models.MODELS` have analytic Jacobians
(:func:`has_analytic_jacobians`): a subclass or a model carrying ``variants`` may change the
forces, so it goes through the numerical route.

Examples
--------
>>> import numpy as np
>>> from calstudy.physics.models import get_model
>>> model = get_model("single-slip")
>>> dq, dqdot = nip_force_jacobians(model, model.parameters())
>>> dq.shape, bool(dq[1, 0] == 0.0)     # one-sided coupling of Eq. (10): P does not depend on x
((2, 2), True)
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from calstudy.physics.geometry import single_nip, two_roller_nip
from calstudy.physics.models import NipModel, SingleSlip, SingleStick, TwoRoller, TwoRollerStick
from calstudy.physics.nip import bedding_line_load, slip_tangent_ratio, stick_face_force, sticking_point
from calstudy.physics.parameters import Parameters
from calstudy.physics.quadrature import DEFAULT_NODES, gauss_legendre

__all__ = ["has_analytic_jacobians", "nip_force_jacobians"]


def has_analytic_jacobians(model: NipModel) -> bool:
    """True for the exact classes of the faithful models without ``variants``; subclasses are excluded."""
    return type(model) in _ROUTES and not tuple(getattr(model, "variants", ()) or ())


def nip_force_jacobians(
    model: NipModel, p: Parameters, q: np.ndarray | None = None, qdot: np.ndarray | None = None, nodes: int = DEFAULT_NODES
) -> tuple[np.ndarray, np.ndarray]:
    """``∂Q/∂q`` and ``∂Q/∂q̇`` (shape ``broadcast(...) + (n, n)``, row = force, column = state).

    Parameters
    ----------
    model
        One of the faithful models (:func:`has_analytic_jacobians`).
    p
        Parameters (scalar or arrays); their shape leads, as in
        :meth:`~calstudy.physics.models.NipModel.nip_forces`.
    q, qdot
        The state (degrees of freedom last); default the steady state ``0``.
    nodes
        Gauss–Legendre nodes per piece, as in the forces.

    Raises
    ------
    TypeError
        For a model without analytic Jacobians (a variant or a subclass): use the numerical route.
    """
    if not has_analytic_jacobians(model):
        raise TypeError(f"model = {model.name!r} ({type(model).__name__}) has no analytic Jacobians: use the numerical route")
    n = len(model.dofs)
    zero = np.zeros((*p.shape, n))
    q = zero if q is None else np.asarray(q, dtype=float)
    qdot = zero if qdot is None else np.asarray(qdot, dtype=float)
    shape = np.broadcast_shapes(q.shape, qdot.shape)
    q = np.broadcast_to(q, shape)
    qdot = np.broadcast_to(qdot, shape)
    pa = model._align(p, q)
    return _ROUTES[type(model)](model, pa, q, qdot, nodes)


# -- pieces shared by the models ---------------------------------------------------------------


def _sticking_point_derivative(c: np.ndarray, r: np.ndarray, s_hat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``s_st`` (:func:`calstudy.physics.nip.sticking_point`) and ``∂s_st/∂c`` (0 where clipped to a nip end)."""
    st = sticking_point(c, r, s_hat)
    cos_hat = np.sqrt(np.maximum(1.0 - np.square(s_hat / r), 0.0))
    inside = (c < 1.0) & (c > cos_hat) & (st < s_hat)
    with np.errstate(divide="ignore", invalid="ignore"):
        dst = np.where(inside, -np.square(r) * c / np.where(inside, st, 1.0), 0.0)
    return st, dst


def _slip_face_terms(
    kby: np.ndarray,
    mu: np.ndarray,
    r: np.ndarray,
    r_other: np.ndarray | None,
    compression: np.ndarray,
    s_hat: np.ndarray,
    st: np.ndarray,
    nodes: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``P``, ``T``, ``∫ g ds`` over both pieces and the jump ``F_bn(s_st) [g(+) - g(-)]`` of one face."""
    st = np.asarray(st, dtype=float)
    s_hat = np.broadcast_to(np.asarray(s_hat, dtype=float), st.shape)
    lo = np.stack([np.zeros_like(st), st], axis=-1)
    hi = np.stack([st, s_hat], axis=-1)
    s, w = gauss_legendre(lo, hi, nodes)  # (..., 2, nodes): active piece, passive piece
    s = s.reshape((*st.shape, 2 * nodes))
    w = w.reshape((*st.shape, 2 * nodes))
    r_ = np.asarray(r)[..., None]
    sin_b = s / r_
    cos_b = np.sqrt(1.0 - np.square(sin_b))
    ratio = slip_tangent_ratio(sin_b, cos_b, np.asarray(mu)[..., None], np.repeat([1.0, -1.0], nodes))
    load = bedding_line_load(kby, compression, r, r_other, s)
    normal = np.sum(w * load, axis=-1)
    tangential = np.sum(w * load * ratio, axis=-1)
    integral = np.sum(w * ratio, axis=-1)
    sin_st = st / np.asarray(r)
    cos_st = np.sqrt(1.0 - np.square(sin_st))
    load_st = bedding_line_load(kby, compression, r, r_other, st[..., None])[..., 0]
    jump = load_st * (slip_tangent_ratio(sin_st, cos_st, mu, 1.0) - slip_tangent_ratio(sin_st, cos_st, mu, -1.0))
    return normal, tangential, integral, jump


def _slip_two_faces_terms(
    p: Parameters, compression: np.ndarray, s_hat: np.ndarray, st1: np.ndarray, st2: np.ndarray, nodes: int
) -> tuple[np.ndarray, tuple[np.ndarray, ...], tuple[np.ndarray, ...]]:
    """``P`` and, per roller, ``T``, ``∫ g ds`` and the jump at its sticking point, on one set of nodes.

    The pieces of :func:`calstudy.physics.nip.slip_two_faces` (split at both sticking points), so the
    line load is evaluated once: each roller's slip law takes the upper sign before its own sticking
    point and the lower one after it.
    """
    a = np.minimum(st1, st2)
    b = np.maximum(st1, st2)
    s_hat = np.broadcast_to(np.asarray(s_hat, dtype=float), a.shape)
    first = np.where(st1 >= st2, 1.0, -1.0)  # middle piece: the roller with the farther sticking point drives
    ones = np.ones_like(a)
    pieces = [(np.zeros_like(a), a, ones, ones), (a, b, first, -first), (b, s_hat, -ones, -ones)]
    # a piece that is empty at every point adds only zeros (zero weights): leave it out
    pieces = [piece for piece in pieces if np.any(piece[1] > piece[0])] or pieces[1:2]
    lo, hi, sign1, sign2 = (np.stack(parts, axis=-1) for parts in zip(*pieces, strict=True))
    s, w = gauss_legendre(lo, hi, nodes)  # (..., pieces, nodes)
    shape = (*a.shape, len(pieces) * nodes)
    s, w = s.reshape(shape), w.reshape(shape)
    load = bedding_line_load(p.kby, compression, p.r1, p.r2, s)
    wl = w * load
    normal = np.sum(wl, axis=-1)
    mu = np.asarray(p.mu, dtype=float)
    faces = []
    for r, r_other, st, sign in ((p.r1, p.r2, st1, sign1), (p.r2, p.r1, st2, sign2)):
        r_ = np.asarray(r, dtype=float)
        sin_b = s / r_[..., None]
        sign = np.repeat(sign, nodes, axis=-1)
        ratio = slip_tangent_ratio(sin_b, np.sqrt(1.0 - np.square(sin_b)), mu[..., None], sign)
        sin_st = st / r_
        cos_st = np.sqrt(1.0 - np.square(sin_st))
        load_st = bedding_line_load(p.kby, compression, r, r_other, st[..., None])[..., 0]
        jump = load_st * (slip_tangent_ratio(sin_st, cos_st, mu, 1.0) - slip_tangent_ratio(sin_st, cos_st, mu, -1.0))
        faces.append((np.sum(wl * ratio, axis=-1), np.sum(w * ratio, axis=-1), jump))
    return normal, faces[0], faces[1]


def _stick_slope(kbx: np.ndarray, r: np.ndarray, s_hat: np.ndarray, v: np.ndarray, spin: np.ndarray) -> np.ndarray:
    """``∂T/∂s_hat = k_bx s_hat (v/(Ω r cos β_hat) - 1)`` of Eq. (27)'s shear (``u(s_hat) = 0``)."""
    cos_hat = np.sqrt(1.0 - np.square(s_hat / r))
    return kbx * s_hat * (v / (spin * r * cos_hat) - 1.0)


def _outer(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., :, None] * b[..., None, :]


# -- single roller (Sec. 2, Sec. 4) ------------------------------------------------------------


def _single_slip(model: NipModel, p: Parameters, q: np.ndarray, qdot: np.ndarray, nodes: int) -> tuple[np.ndarray, np.ndarray]:
    nip = single_nip(p.r, p.h0, p.h1, q[..., 1])
    (spin,) = model.spins(p)
    r = np.broadcast_to(np.asarray(p.r, dtype=float), nip.s_hat.shape)
    c = (p.v - qdot[..., 0]) / (spin * r)  # Eq. (5)
    st, dst = _sticking_point_derivative(c, r, nip.s_hat)
    _, _, integral, jump = _slip_face_terms(p.kby, p.mu, r, None, nip.compression, nip.s_hat, st, nodes)
    contact = nip.in_contact
    kby = np.asarray(p.kby, dtype=float)
    dq = np.zeros((*nip.s_hat.shape, 2, 2))
    dqdot = np.zeros_like(dq)
    # δ = h1 - h0 - y: ∂/∂y = -∂/∂δ
    dq[..., 0, 1] = np.where(contact, -kby * integral, 0.0)
    dq[..., 1, 1] = np.where(contact, -kby * nip.s_hat, 0.0)
    dqdot[..., 0, 0] = np.where(contact, jump * dst * (-1.0 / (spin * r)), 0.0)
    return dq, dqdot


def _single_stick(model: NipModel, p: Parameters, q: np.ndarray, qdot: np.ndarray, nodes: int) -> tuple[np.ndarray, np.ndarray]:
    nip = single_nip(p.r, p.h0, p.h1, q[..., 1])
    (spin,) = model.spins(p)
    contact = nip.in_contact
    s_hat = nip.s_hat
    r = np.asarray(p.r, dtype=float)
    delta = nip.compression
    with np.errstate(divide="ignore", invalid="ignore"):
        dshat_ddelta = np.where(contact, (r - delta) / np.where(contact, s_hat, 1.0), 0.0)  # s_hat² = δ (2r - δ)
    slope = _stick_slope(np.asarray(p.kbx, float), r, s_hat, np.asarray(p.v, float), spin)
    dq = np.zeros((*s_hat.shape, 2, 2))
    dq[..., 0, 1] = np.where(contact, -slope * dshat_ddelta, 0.0)
    dq[..., 1, 1] = np.where(contact, -np.asarray(p.kby, float) * s_hat, 0.0)
    return dq, np.zeros_like(dq)


# -- two rollers (Sec. 3) ----------------------------------------------------------------------


class _TwoRollerGeometry:
    """Eq. (12)'s geometry and its derivatives with respect to ``q = (x1, y1, x2, y2)`` (last axis)."""

    def __init__(self, p: Parameters, q: np.ndarray) -> None:
        self.nip = two_roller_nip(p.r1, p.r2, p.h0, p.h1, q[..., 0], q[..., 1], q[..., 2], q[..., 3])
        dx = q[..., 0] - q[..., 2]
        length = p.r1 + p.r2 + p.h0 + q[..., 1] + q[..., 3]
        dist = self.nip.distance
        ones = np.ones_like(dist)
        # ∂D/∂q; h_min = D - r1 - r2, δ = h1 - h_min
        d_dist = np.stack([dx / dist, length / dist, -dx / dist, length / dist], axis=-1) * ones[..., None]
        self.d_delta = -d_dist
        d3 = dist**3
        # sin α0 = -dx/D, cos α0 = L/D
        self.d_sin = np.stack([-(length**2) / d3, dx * length / d3, length**2 / d3, dx * length / d3], axis=-1)
        self.d_cos = np.stack([-length * dx / d3, dx**2 / d3, length * dx / d3, dx**2 / d3], axis=-1)
        self.d_dist = d_dist

    def d_s_hat(self, p: Parameters) -> np.ndarray:
        """``∂s_hat/∂q`` from ``depth1 = δ (2 r2 - δ)/(2 (D - h1))``, ``s_hat² = depth1 (2 r1 - depth1)``."""
        nip = self.nip
        contact = nip.in_contact[..., None]
        delta = nip.compression[..., None]
        chord = (nip.distance - p.h1)[..., None]
        r1 = np.asarray(p.r1, float)[..., None]
        r2 = np.asarray(p.r2, float)[..., None]
        depth1 = delta * (2.0 * r2 - delta) / (2.0 * chord)
        d_depth1 = (r2 - delta) * self.d_delta / chord - depth1 * self.d_dist / chord
        s_hat = nip.s_hat[..., None]
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(contact, (r1 - depth1) * d_depth1 / np.where(contact, s_hat, 1.0), 0.0)


def _compose_two(
    geo: _TwoRollerGeometry,
    forces: tuple[np.ndarray, np.ndarray, np.ndarray],
    d_forces: tuple[np.ndarray, np.ndarray, np.ndarray],
    velocity: bool = False,
) -> np.ndarray:
    """``∂/∂z`` of ``(-P s + T1 c, P c + T1 s, P s + T2 c, P c - T2 s)`` (``s, c`` of α0; ``_generalized``)."""
    normal, t1, t2 = (f[..., None] for f in forces)
    dp, dt1, dt2 = d_forces
    sa = geo.nip.sin_alpha0[..., None]
    ca = geo.nip.cos_alpha0[..., None]
    ds, dc = geo.d_sin, geo.d_cos
    if velocity:  # α0 depends on q only
        ds = dc = np.zeros_like(dp)
    rows = [
        -dp * sa - normal * ds + dt1 * ca + t1 * dc,
        dp * ca + normal * dc + dt1 * sa + t1 * ds,
        dp * sa + normal * ds + dt2 * ca + t2 * dc,
        dp * ca + normal * dc - dt2 * sa - t2 * ds,
    ]
    contact = geo.nip.in_contact[..., None, None]
    return np.where(contact, np.stack(rows, axis=-2), 0.0)


def _two_roller(model: NipModel, p: Parameters, q: np.ndarray, qdot: np.ndarray, nodes: int) -> tuple[np.ndarray, np.ndarray]:
    geo = _TwoRollerGeometry(p, q)
    nip = geo.nip
    spin1, spin2 = model.spins(p)
    sa, ca = nip.sin_alpha0, nip.cos_alpha0
    zero = np.zeros_like(sa)
    rs1 = spin1 * p.r1
    rs2 = spin2 * p.r2
    # Eq. (18): c1 = (v - ẋ1 cos α0 - ẏ1 sin α0)/(Ω1 r1), c2 = (v - ẋ2 cos α0 + ẏ2 sin α0)/(Ω2 r2)
    c1 = (p.v - qdot[..., 0] * ca - qdot[..., 1] * sa) / rs1
    c2 = (p.v - qdot[..., 2] * ca + qdot[..., 3] * sa) / rs2
    dc1_dq = -(qdot[..., 0, None] * geo.d_cos + qdot[..., 1, None] * geo.d_sin) / np.asarray(rs1)[..., None]
    dc2_dq = (-qdot[..., 2, None] * geo.d_cos + qdot[..., 3, None] * geo.d_sin) / np.asarray(rs2)[..., None]
    dc1_dv = np.stack([-ca, -sa, zero, zero], axis=-1) / np.asarray(rs1)[..., None]
    dc2_dv = np.stack([zero, zero, -ca, sa], axis=-1) / np.asarray(rs2)[..., None]
    kby = np.asarray(p.kby, float)[..., None]
    d_normal = kby * nip.s_hat[..., None] * geo.d_delta
    r1 = np.broadcast_to(np.asarray(p.r1, dtype=float), c1.shape)
    r2 = np.broadcast_to(np.asarray(p.r2, dtype=float), c2.shape)
    st1, dst1 = _sticking_point_derivative(c1, r1, nip.s_hat)
    st2, dst2 = _sticking_point_derivative(c2, r2, nip.s_hat)
    normal, (t1, int1, jump1), (t2, int2, jump2) = _slip_two_faces_terms(p, nip.compression, nip.s_hat, st1, st2, nodes)
    out = []
    for dc_a, dc_b, with_delta in ((dc1_dq, dc2_dq, True), (dc1_dv, dc2_dv, False)):
        dt1 = (jump1 * dst1)[..., None] * dc_a
        dt2 = (jump2 * dst2)[..., None] * dc_b
        dp = d_normal if with_delta else np.zeros_like(dt1)
        if with_delta:
            dt1 = dt1 + kby * int1[..., None] * geo.d_delta
            dt2 = dt2 + kby * int2[..., None] * geo.d_delta
        out.append(_compose_two(geo, (normal, t1, t2), (dp, dt1, dt2), velocity=not with_delta))
    return out[0], out[1]


def _two_roller_stick(
    model: NipModel, p: Parameters, q: np.ndarray, qdot: np.ndarray, nodes: int
) -> tuple[np.ndarray, np.ndarray]:
    geo = _TwoRollerGeometry(p, q)
    nip = geo.nip
    spin1, spin2 = model.spins(p)
    common = dict(kby=p.kby, kbx=p.kbx, compression=nip.compression, s_hat=nip.s_hat, v=p.v, nodes=nodes)
    f1 = stick_face_force(r=p.r1, r_other=p.r2, spin=spin1, **common)
    f2 = stick_face_force(r=p.r2, r_other=p.r1, spin=spin2, **common)
    d_s_hat = geo.d_s_hat(p)
    kbx = np.asarray(p.kbx, float)
    v = np.asarray(p.v, float)
    dt1 = _stick_slope(kbx, np.asarray(p.r1, float), nip.s_hat, v, spin1)[..., None] * d_s_hat
    dt2 = _stick_slope(kbx, np.asarray(p.r2, float), nip.s_hat, v, spin2)[..., None] * d_s_hat
    d_normal = np.asarray(p.kby, float)[..., None] * nip.s_hat[..., None] * geo.d_delta
    dq = _compose_two(geo, (f1.normal, f1.tangential, f2.tangential), (d_normal, dt1, dt2))
    return dq, np.zeros_like(dq)


_ROUTES: dict[type, Callable[..., tuple[np.ndarray, np.ndarray]]] = {
    SingleSlip: _single_slip,
    TwoRoller: _two_roller,
    SingleStick: _single_stick,
    TwoRollerStick: _two_roller_stick,
}
