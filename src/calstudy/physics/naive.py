"""Independent reference: the paper's nip integrals the way a user would write them, one state at a time.

**Independent reference, not the production route.** No result of the pipeline comes
from this module; it exists to be compared with (the two purposes below). It shares no code with the production
nip forces (:mod:`calstudy.physics.nip`, :mod:`calstudy.physics.geometry`,
:mod:`calstudy.physics.quadrature`): geometry, sticking points, the slip law and the
integrals are all written out again here, in the paper's angles. From
:mod:`calstudy.physics.models` it takes only the degrees of freedom and the bearing
matrices.

This module evaluates the nip forces the straightforward way — the paper's
integrals in the angle form, with :func:`scipy.integrate.quad`, root finding
(:func:`scipy.optimize.brentq`) for the nip entry and the sticking point, one
state per call — as the reference for two purposes:

* the **speed baseline** of ``calstudy bench`` (``rhs_naive_evals_per_s``),
* an **independent check** of the vectorised forces of
  :mod:`calstudy.physics.models` (Gauss–Legendre rules in the nip coordinate ``s``,
  closed-form nip entry and sticking point): ``tests/physics/test_naive.py`` compares
  the two at random states, sticking points inside the nip and lift-off
  included.

What is integrated (errata: ``docs/errata.md``):

* ``two-roller`` — Eq. (21) for the upper roller and its analogue for the
  lower one, in the global angles ``α1``, ``α2``, with the corrected tilt of
  the line of centres (E3: ``sin α0 = (x2 - x1)/(r1 + r2 + h_min)``, ``h_min``
  from Eq. (12)), the corrected thickness of Eq. (15) (E4:
  ``h = h_min + r1 (1 - cos(α1 + α0)) + r2 (1 - cos β2)`` with
  ``r1 sin(α1 + α0) = r2 sin β2``), the line load ``F_bn = k_by (h1 - h)`` (E5),
  the corrected measure ``ds = r1 cos(α1 + α0) dα1`` (E6) and Eq. (19)'s
  ``N``. The friction force switches sign at the sticking point, the root of
  Eq. (18) (``v_i(α_st) · e_t = v``, velocities of Eq. (17) with E8's sign of
  ``ẏ2``, ``e_t`` along the paper perpendicular to the line of centres, E10);
  the roller drives the paper where its surface is faster.

  Upper roller, ``-α0 <= α1 <= α̂1``::

      Q_x1 = ∫ N_1a (sin α1 - µ cos α1) ds  [active]  + ∫ N_1p (sin α1 + µ cos α1) ds  [passive]
      Q_y1 = ∫ N_1a (cos α1 + µ sin α1) ds            + ∫ N_1p (cos α1 - µ sin α1) ds

  Lower roller (``y2`` measured downwards), ``α0 <= α2 <= α̂2``,
  ``ds = r2 cos(α2 - α0) dα2``, the same forms with ``α2`` and Eq. (19c, d).
* ``single-slip`` — Eq. (7) in ``α`` (``ds = r cos α dα``).
* ``single-stick`` — Eq. (28).
* ``two-roller-stick`` — Eq. (28)'s shear ``k_bx u_i`` on each face along the
  paper and the normal line load along the line of centres, in the angles of
  each roller.

Examples
--------
>>> import numpy as np
>>> from calstudy.physics.models import get_model
>>> model = get_model("two-roller")
>>> p = model.parameters()
>>> q, qdot = np.array([2e-6, -1e-6, 0.0, 3e-6]), np.zeros(4)
>>> bool(np.allclose(naive_nip_forces(model, p, q, qdot), model.nip_forces(p, q, qdot), rtol=1e-9))
True
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq

from calstudy.physics.models import NipModel
from calstudy.physics.parameters import Parameters

__all__ = ["QUAD_OPTIONS", "naive_generalized_forces", "naive_nip_forces"]

#: Tolerances of every :func:`scipy.integrate.quad` call.
QUAD_OPTIONS = {"epsabs": 0.0, "epsrel": 1e-12, "limit": 100}
_XTOL = 1e-300  # root finding to the last bit (brentq's rtol governs)


def _quad(f: Callable[[float], float], a: float, b: float) -> float:
    if b <= a:
        return 0.0
    return quad(f, a, b, **QUAD_OPTIONS)[0]


def _entry_angle(thickness: Callable[[float], float], h1: float, start: float) -> float:
    """``α̂`` with ``h(α̂) = h1`` beyond ``start`` (where ``h < h1``)."""
    step = 1e-3
    end = start + step
    while thickness(end) < h1:
        step *= 2.0
        end = start + step
    return brentq(lambda a: thickness(a) - h1, start, end, xtol=_XTOL)


def _sticking_angle(surplus: Callable[[float], float], start: float, end: float) -> float:
    """Where the roller's surplus speed over the paper changes sign, clipped to ``[start, end]``.

    ``surplus`` decreases along the nip (the surface speed along the paper
    falls with the angle): ``surplus(start) <= 0`` means the roller is driven
    everywhere, ``surplus(end) >= 0`` that it drives everywhere.
    """
    g0, g1 = surplus(start), surplus(end)
    if g0 <= 0.0:
        return start
    if g1 >= 0.0:
        return end
    return brentq(surplus, start, end, xtol=_XTOL)


def _slip_face(
    *,
    kby: float,
    mu: float,
    h1: float,
    r: float,
    thickness: Callable[[float], float],
    beta: Callable[[float], float],
    start: float,
    surplus: Callable[[float], float],
) -> tuple[float, float]:
    """``(Q_x, Q_y)`` of one roller face in Coulomb slip, in its global angle ``α``.

    ``beta(α)`` is the angle from the line of centres (``α ± α0``),
    ``ds = r cos β dα``, ``Q_x``, ``Q_y`` the generalised forces (``y`` away from the paper).
    """
    entry = _entry_angle(thickness, h1, start)
    stick = _sticking_angle(surplus, start, entry)

    def load(a: float) -> float:
        return kby * (h1 - thickness(a))

    def active_n(a: float) -> float:
        b = beta(a)
        return load(a) / (math.cos(b) + mu * math.sin(b)) * r * math.cos(b)

    def passive_n(a: float) -> float:
        b = beta(a)
        return load(a) / (math.cos(b) - mu * math.sin(b)) * r * math.cos(b)

    qx = _quad(lambda a: active_n(a) * (math.sin(a) - mu * math.cos(a)), start, stick) + _quad(
        lambda a: passive_n(a) * (math.sin(a) + mu * math.cos(a)), stick, entry
    )
    qy = _quad(lambda a: active_n(a) * (math.cos(a) + mu * math.sin(a)), start, stick) + _quad(
        lambda a: passive_n(a) * (math.cos(a) - mu * math.sin(a)), stick, entry
    )
    return qx, qy


def _two_roller_geometry(p: Parameters, q: np.ndarray) -> tuple[float, float, float]:
    """``h_min`` from Eq. (12) and ``(sin α0, cos α0)`` with E3's sign."""
    x1, y1, x2, y2 = (float(v) for v in q)
    r1, r2 = float(p.r1), float(p.r2)
    length = r1 + r2 + float(p.h0) + y1 + y2
    distance = math.hypot(x2 - x1, length)
    h_min = distance - r1 - r2
    return h_min, (x2 - x1) / distance, length / distance


def _two_roller_thickness(p: Parameters, h_min: float) -> tuple[Callable[[float], float], Callable[[float], float]]:
    """Corrected Eq. (15) as functions of ``β1 = α1 + α0`` and of ``β2 = α2 - α0``."""
    r1, r2 = float(p.r1), float(p.r2)

    def from_beta1(b1: float) -> float:
        b2 = math.asin(r1 * math.sin(b1) / r2)
        return h_min + r1 * (1.0 - math.cos(b1)) + r2 * (1.0 - math.cos(b2))

    def from_beta2(b2: float) -> float:
        b1 = math.asin(r2 * math.sin(b2) / r1)
        return h_min + r1 * (1.0 - math.cos(b1)) + r2 * (1.0 - math.cos(b2))

    return from_beta1, from_beta2


def _two_roller(p: Parameters, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
    h_min, sa, ca = _two_roller_geometry(p, q)
    h1 = float(p.h1)
    if h_min >= h1:
        return np.zeros(4)
    a0 = math.asin(sa)
    r1, r2, v = float(p.r1), float(p.r2), float(p.v)
    spin1, spin2 = ((1.0 + float(p[k])) * v / float(p[r]) for k, r in (("slip1", "r1"), ("slip2", "r2")))
    xd1, yd1, xd2, yd2 = (float(c) for c in qdot)
    th1, th2 = _two_roller_thickness(p, h_min)
    common = dict(kby=float(p.kby), mu=float(p.mu), h1=h1)
    # Eq. (17a), (18a): v1(α1)·e_t = ẋ1 cos α0 + ẏ1 sin α0 + Ω1 r1 cos(α1 + α0)
    qx1, qy1 = _slip_face(
        r=r1,
        thickness=lambda a: th1(a + a0),
        beta=lambda a: a + a0,
        start=-a0,
        surplus=lambda a: xd1 * ca + yd1 * sa + spin1 * r1 * math.cos(a + a0) - v,
        **common,
    )
    # Eq. (17b) with E8, (18b): v2(α2)·e_t = ẋ2 cos α0 - ẏ2 sin α0 + Ω2 r2 cos(α2 - α0)
    qx2, qy2 = _slip_face(
        r=r2,
        thickness=lambda a: th2(a - a0),
        beta=lambda a: a - a0,
        start=a0,
        surplus=lambda a: xd2 * ca - yd2 * sa + spin2 * r2 * math.cos(a - a0) - v,
        **common,
    )
    return np.array([qx1, qy1, qx2, qy2])


def _single_slip(p: Parameters, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
    r, h0, h1, v = float(p.r), float(p.h0), float(p.h1), float(p.v)
    y = float(q[1])
    h_min = h0 + y  # Eq. (2)
    if h_min >= h1:
        return np.zeros(2)
    spin = (1.0 + float(p.slip)) * v / r
    xd = float(qdot[0])
    qx, qy = _slip_face(
        kby=float(p.kby),
        mu=float(p.mu),
        h1=h1,
        r=r,
        thickness=lambda a: h_min + r * (1.0 - math.cos(a)),  # Eq. (3)
        beta=lambda a: a,
        start=0.0,
        surplus=lambda a: xd + spin * r * math.cos(a) - v,  # Eq. (5)
    )
    return np.array([qx, qy])


def _stick_shear(r: float, v: float, spin: float, beta_hat: float) -> Callable[[float], float]:
    """Eq. (27): ``u(β) = r (sin β - sin β̂) + v (β̂ - β)/Ω``."""
    return lambda b: r * (math.sin(b) - math.sin(beta_hat)) + v * (beta_hat - b) / spin


def _single_stick(p: Parameters, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
    r, h0, h1, v = float(p.r), float(p.h0), float(p.h1), float(p.v)
    h_min = h0 + float(q[1])
    if h_min >= h1:
        return np.zeros(2)
    spin = (1.0 + float(p.slip)) * v / r

    def thickness(a: float) -> float:
        return h_min + r * (1.0 - math.cos(a))

    a_hat = _entry_angle(thickness, h1, 0.0)
    shear = _stick_shear(r, v, spin, a_hat)
    qx = _quad(lambda a: float(p.kbx) * shear(a) * r * math.cos(a), 0.0, a_hat)  # Eq. (28a)
    qy = _quad(lambda a: float(p.kby) * (h1 - thickness(a)) * r * math.cos(a), 0.0, a_hat)  # Eq. (28b)
    return np.array([qx, qy])


def _two_roller_stick(p: Parameters, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
    h_min, sa, ca = _two_roller_geometry(p, q)
    h1, v = float(p.h1), float(p.v)
    if h_min >= h1:
        return np.zeros(4)
    a0 = math.asin(sa)
    r1, r2 = float(p.r1), float(p.r2)
    kby, kbx = float(p.kby), float(p.kbx)
    spin1, spin2 = ((1.0 + float(p[k])) * v / float(p[r]) for k, r in (("slip1", "r1"), ("slip2", "r2")))
    th1, th2 = _two_roller_thickness(p, h_min)
    out = []
    for r, spin, th, beta, start, side in (
        (r1, spin1, th1, lambda a: a + a0, -a0, 1.0),
        (r2, spin2, th2, lambda a: a - a0, a0, -1.0),
    ):
        entry = _entry_angle(lambda a, th=th, beta=beta: th(beta(a)), h1, start)
        shear = _stick_shear(r, v, spin, beta(entry))

        def ds(a: float, r: float = r, beta: Callable[[float], float] = beta) -> float:
            return r * math.cos(beta(a))

        normal = _quad(lambda a, th=th, beta=beta, ds=ds: kby * (h1 - th(beta(a))) * ds(a), start, entry)
        tangential = _quad(lambda a, shear=shear, beta=beta, ds=ds: kbx * shear(beta(a)) * ds(a), start, entry)
        # face force: side * P n + T t, n = (-sin α0, cos α0), t = (cos α0, sin α0); y2 points down
        fx = -side * normal * sa + tangential * ca
        fy = side * normal * ca + tangential * sa
        out += [fx, fy if side > 0 else -fy]
    return np.array(out)


_NAIVE: dict[str, Callable[[Parameters, np.ndarray, np.ndarray], np.ndarray]] = {
    "two-roller": _two_roller,
    "single-slip": _single_slip,
    "single-stick": _single_stick,
    "two-roller-stick": _two_roller_stick,
}


def naive_nip_forces(model: NipModel, p: Parameters, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
    """Generalised nip forces ``Q(q, q̇)`` (N) of one state, by adaptive quadrature of the paper's integrals.

    Parameters
    ----------
    model
        Any of the four models.
    p
        One parameter point (scalar values).
    q, qdot
        One state, shape ``(n,)`` each, dofs in ``model.dofs`` order.
    """
    if p.shape:
        raise ValueError(f"p has shape {p.shape}: the naive evaluation takes one parameter point")
    q = np.asarray(q, dtype=float)
    qdot = np.asarray(qdot, dtype=float)
    n = len(model.dofs)
    if q.shape != (n,) or qdot.shape != (n,):
        raise ValueError(f"q and qdot must have shape ({n},) for {model.name}, got {q.shape} and {qdot.shape}")
    return _NAIVE[model.name](p, q, qdot)


def naive_generalized_forces(
    model: NipModel, p: Parameters, q: np.ndarray, qdot: np.ndarray, prestress: np.ndarray | None = None
) -> np.ndarray:
    """``F_0 + Q(q, q̇) - D_b q̇ - K_b q`` (N) of one state, the naive way.

    ``prestress`` defaults to ``-Q(0, 0)`` evaluated naively (pass it in a loop).
    """
    n = len(model.dofs)
    f0 = -naive_nip_forces(model, p, np.zeros(n), np.zeros(n)) if prestress is None else np.asarray(prestress, dtype=float)
    k = np.diagonal(model.bearing_stiffness(p))
    d = np.diagonal(model.bearing_damping(p))
    q = np.asarray(q, dtype=float)
    qdot = np.asarray(qdot, dtype=float)
    return f0 + naive_nip_forces(model, p, q, qdot) - k * q - d * qdot
