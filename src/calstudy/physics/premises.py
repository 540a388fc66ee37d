"""The premises each nip model rests on, as named, vectorised checks (issue 8).

Every check returns a dimensionless *margin*: ``> 0`` where the premise holds, ``<= 0``
where it fails, broadcast over the parameters' batch shape and the leading (state) axes of
``q``/``q̇`` (default: the steady state ``q = q̇ = 0``). The limits are parameter keys of
every model (validated, ``--set``-able), their defaults justified in ``docs/premises.md``.

=======================  =====================================================================
premise                  margin
=======================  =====================================================================
stick_zone_friction      ``1 - max_s |τ(s)| / (µ F_bn(s))`` over the nip (sticking models:
                         the whole nip is a stick zone, τ = k_bx u, Eq. (27))
web_force_balance        ``1 - |Σ T_i| / web_tension_capacity``: the net force along the web
                         the rollers exert on the paper (single roller: twice its ``T``, the
                         symmetric other half of Sec. 2)
contact                  ``min(1 - h_min/h1, 1 - µ tan β_hat)``: compressed at the narrowest
                         point (Eqs. (2), (12)) and a positive normal line load over the nip
                         (``cos β - µ sin β > 0`` in Eqs. (6b), (19b); slip models only)
quasi_stationary_nip     ``T_mode / (ratio · t_transit) - 1`` for the judged mode (Sec. 2), ``t_transit = (s_hat - s_exit)/v``
nip_angle                ``1 - β_hat / max_nip_angle`` (largest over the rollers)
thin_paper               ``1 - (h1 / r_min) / max_thickness_ratio``
compression              ``h_min / h1``: the paper keeps a positive thickness, strain < 1
paper_shear              ``1 - (|u(0)| / layer) / shear_limit``: shear strain at the nip exit;
                         the sheared layer is ``h_min`` (Sec. 4's half thickness) for one
                         roller, ``h_min/2`` (each face) for two (sticking models)
regime                   the steady state's slip regime of every face holds at the state:
                         ``(c - 1)/w`` driven, ``(cos β_hat - c)/w`` driving,
                         ``min(c - cos β_hat, 1 - c)/w`` with a sticking point inside, where
                         ``c`` is the sticking condition's right-hand side (Eqs. (5), (18))
                         and ``w = 1 - cos β_hat`` (slip models)
=======================  =====================================================================

The slip models have no stick zone of finite length (the inextensible paper slips everywhere
but at the sticking point, Sec. 3), and in their slip zones the friction force sits at the
Coulomb limit by construction: ``stick_zone_friction`` does not apply to them. The sticking
models have no slip regime: ``regime`` does not apply to them.

Examples
--------
>>> from calstudy.physics.models import get_model
>>> model = get_model("two-roller")
>>> checks = premises(model, model.parameters())
>>> list(checks) == list(applicable_premises(model))
True
>>> valid, low = validity(checks)
>>> bool(low == min(float(c.margin) for c in checks.values()))
True
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from calstudy.physics.models import NipModel
from calstudy.physics.nip import bedding_line_load, stick_shear
from calstudy.physics.parameters import Parameters
from calstudy.physics.quadrature import reference_rule

__all__ = [
    "PREMISE_NAMES",
    "Premise",
    "applicable_premises",
    "premises",
    "quasi_stationary_margin",
    "transit_time",
    "validity",
]

PREMISE_NAMES: tuple[str, ...] = (
    "stick_zone_friction",
    "web_force_balance",
    "contact",
    "quasi_stationary_nip",
    "nip_angle",
    "thin_paper",
    "compression",
    "paper_shear",
    "regime",
)

_MEANING: dict[str, str] = {
    "stick_zone_friction": "largest |tangential| / normal line load over the stick zone against µ (1 - ratio/µ)",
    "web_force_balance": "net force of the rollers on the paper along the web against web_tension_capacity",
    "contact": "gap at the narrowest point against h1, and a positive normal line load over the nip",
    "quasi_stationary_nip": (
        "period of the judged mode (the least stable one) against quasi_stationary_ratio × the paper's transit time s_hat/v"
    ),
    "nip_angle": "nip angle β_hat against max_nip_angle",
    "thin_paper": "paper thickness per roller radius h1/r against max_thickness_ratio",
    "compression": "paper thickness at the narrowest point per entry thickness, h_min/h1 (strain below 1)",
    "paper_shear": "shear strain of the paper at the nip exit, |u| / sheared thickness, against shear_limit",
    "regime": "the steady state's slip direction over each face (driven / driving / sticking point inside)",
}

#: Points of the stick zone where the friction ratio is evaluated, as fractions of the nip
#: length: the nip exit and a 32-point Gauss–Legendre set (the ratio is smooth inside the nip;
#: at the entry both loads vanish and the nearest node is within 0.14 % of it).
_STICK_POINTS = np.concatenate([[0.0], 0.5 * (np.asarray(reference_rule(32)[0]) + 1.0)])


@dataclass(frozen=True)
class Premise:
    """One premise evaluated at a batch of points (and states).

    Attributes
    ----------
    name
        One of :data:`PREMISE_NAMES`.
    margin
        Dimensionless margin, ``> 0`` where the premise holds; the batch (and state) shape.
    meaning
        One line: what is compared with what.
    """

    name: str
    margin: np.ndarray
    meaning: str

    @property
    def holds(self) -> np.ndarray:
        """``margin > 0`` (bool array of the margin's shape)."""
        return np.asarray(self.margin) > 0.0


def applicable_premises(model: NipModel) -> tuple[str, ...]:
    """The premises that apply to ``model``, in :data:`PREMISE_NAMES` order.

    >>> from calstudy.physics.models import get_model
    >>> "regime" in applicable_premises(get_model("two-roller")), "paper_shear" in applicable_premises(get_model("two-roller"))
    (True, False)
    """
    skip = {"stick_zone_friction", "paper_shear"} if model.has_friction else {"regime"}
    return tuple(n for n in PREMISE_NAMES if n not in skip)


def _expand(value: np.ndarray | float, extra: int) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    return arr.reshape(arr.shape + (1,) * extra) if arr.ndim and extra > 0 else arr


def _radii(model: NipModel, p: Parameters) -> list[np.ndarray]:
    return [np.asarray(p[k], dtype=float) for k in model.radius_keys]


def transit_time(model: NipModel, p: Parameters, q: np.ndarray | None = None) -> np.ndarray:
    """Time a material point of the paper spends in the nip, ``s_hat / v`` (s), at state ``q``.

    The contact length is ``s_hat - s_exit``: a model whose nip state has an exit ``s_exit < 0``
    (the paper recovering elastically past the narrowest point, a variant) keeps the paper in
    contact over both halves; the faithful models leave it at ``s = 0``.
    """
    n = len(model.dofs)
    q = np.zeros((*p.shape, n)) if q is None else np.asarray(q, dtype=float)
    state = model.nip_state(p, q, np.zeros_like(q))
    v = _expand(p.v, np.ndim(state.s_hat) - len(p.shape))
    return _contact_length(state) / v


def _contact_length(state) -> np.ndarray:
    return np.asarray(state.s_hat) - np.asarray(getattr(state, "s_exit", 0.0))


def _bearing_frequency_hz(model: NipModel, p: Parameters) -> np.ndarray:
    k = np.stack(np.broadcast_arrays(*[np.asarray(v, float) for v in model._diag(p, "k")]), axis=-1)
    m = np.stack(np.broadcast_arrays(*[np.asarray(v, float) for v in model._diag(p, "m")]), axis=-1)
    return np.max(np.sqrt(k / m), axis=-1) / (2.0 * np.pi)


def _qs_margin(frequency_hz: np.ndarray, ratio: np.ndarray, transit: np.ndarray) -> np.ndarray:
    f = np.abs(np.asarray(frequency_hz, dtype=float))
    with np.errstate(divide="ignore", invalid="ignore"):
        out = 1.0 / (f * ratio * transit) - 1.0
    return np.where((f == 0.0) | (transit == 0.0), np.inf, out)


def quasi_stationary_margin(model: NipModel, p: Parameters, frequency_hz: np.ndarray | float) -> np.ndarray:
    """Per-mode margin of the quasi-stationary nip at the steady state (Sec. 2).

    ``margin = T / (ratio · t_transit) - 1`` with the mode's period ``T = 1/f``, the required
    ratio ``quasi_stationary_ratio`` and the transit time ``s_hat/v``. ``frequency_hz`` has the
    parameters' batch shape plus trailing mode axes (it broadcasts); a mode of zero frequency
    (divergence) and a lifted-off nip give ``+inf``.
    """
    f = np.asarray(frequency_hz, dtype=float)
    extra = max(f.ndim - len(p.shape), 0)
    transit = _expand(transit_time(model, p), extra)
    return _qs_margin(f, _expand(p.quasi_stationary_ratio, extra), transit)


def premises(
    model: NipModel,
    p: Parameters,
    q: np.ndarray | None = None,
    qdot: np.ndarray | None = None,
    *,
    frequencies_hz: np.ndarray | None = None,
) -> dict[str, Premise]:
    """Every applicable premise of ``model`` at parameters ``p`` and state ``(q, q̇)``.

    Parameters
    ----------
    model, p
        The model and a (batch of) parameter point(s).
    q, qdot
        States with the degrees of freedom last; leading axes broadcast against ``p.shape``
        (parameters first), as in :meth:`NipModel.nip_forces`. Default: the steady state.
    frequencies_hz
        Frequencies ``(..., modes)`` of the modes being judged, for ``quasi_stationary_nip``
        (the highest counts); the leading axes broadcast against the state shape. A statement
        about a point's stability judges its least stable mode
        (:func:`calstudy.numerics.eigen.least_stable_frequency_hz`); pass all modes to require
        every mode's period to be long enough. Without them the highest undamped bearing
        frequency ``sqrt(k/m)`` is used.

    Returns
    -------
    dict
        Name -> :class:`Premise`, in :func:`applicable_premises` order; every margin has the
        broadcast shape of the parameters and the state axes.
    """
    n = len(model.dofs)
    if q is None and qdot is None:
        q = np.zeros((*p.shape, n))
    q = np.zeros_like(np.asarray(qdot, float)) if q is None else np.asarray(q, dtype=float)
    qdot = np.zeros_like(q) if qdot is None else np.asarray(qdot, dtype=float)
    shape_q = np.broadcast_shapes(q.shape, qdot.shape)
    q, qdot = np.broadcast_to(q, shape_q), np.broadcast_to(qdot, shape_q)
    state = model.nip_state(p, q, qdot)
    shape = np.shape(state.s_hat)
    extra = len(shape) - len(p.shape)
    pa = p.expanded(extra) if extra > 0 and p.shape else p
    radii = [np.broadcast_to(r, shape) for r in _radii(model, pa)]
    h1 = np.asarray(pa.h1, dtype=float)
    h_min = np.broadcast_to(np.asarray(state.h_min, dtype=float), shape)
    s_hat = np.broadcast_to(np.asarray(state.s_hat, dtype=float), shape)
    contact_ok = np.asarray(state.in_contact)
    single = len(model.radius_keys) == 1
    out: dict[str, np.ndarray] = {}

    sin_hat = [np.clip(s_hat / r, 0.0, 1.0) for r in radii]
    beta_hat = np.max(np.stack([np.arcsin(x) for x in sin_hat]), axis=0)
    cos_hat = [np.sqrt(1.0 - np.square(x)) for x in sin_hat]

    # web force balance: the net force along the web (both halves of Sec. 2's symmetric nip)
    net = sum(np.asarray(f.tangential, float) for f in state.faces) * (2.0 if single else 1.0)
    out["web_force_balance"] = 1.0 - np.abs(net) / np.asarray(pa.web_tension_capacity)

    # contact: compressed at the narrowest point; Coulomb denominators positive over the nip
    contact = 1.0 - h_min / h1
    if model.has_friction:
        tan_hat = np.max(np.stack([s / c for s, c in zip(sin_hat, cos_hat, strict=True)]), axis=0)
        contact = np.minimum(contact, 1.0 - np.asarray(pa.mu) * tan_hat)
    out["contact"] = contact

    transit = np.broadcast_to(_contact_length(state), shape) / np.asarray(pa.v)
    if frequencies_hz is None:
        f = _bearing_frequency_hz(model, pa)[..., None]
    else:
        f = np.asarray(frequencies_hz, dtype=float)
        if p.shape and extra > 0 and f.shape[:-1] == p.shape:  # per parameter point: align with the state axes
            f = f.reshape(p.shape + (1,) * extra + f.shape[-1:])
    ratio = np.asarray(pa.quasi_stationary_ratio, dtype=float)
    out["quasi_stationary_nip"] = np.min(_qs_margin(f, ratio[..., None] if ratio.ndim else ratio, transit[..., None]), axis=-1)

    out["nip_angle"] = 1.0 - beta_hat / np.asarray(pa.max_nip_angle)
    r_min = np.min(np.stack(radii), axis=0)
    out["thin_paper"] = 1.0 - (h1 / r_min) / np.asarray(pa.max_thickness_ratio)
    out["compression"] = h_min / h1

    if model.has_friction:
        regime = []
        c0 = [1.0 / (1.0 + np.asarray(pa[k], float)) for k in model.slip_keys]  # Eq. (5)/(18) at q̇ = 0
        thresholds = [_expand(t, extra) for t in model.driving_threshold(p)]  # 1/cos β_hat,0 - 1
        for face, c_steady, thr, ch in zip(state.faces, c0, thresholds, cos_hat, strict=True):
            c = np.asarray(face.cos_beta_stick, float)
            width = 1.0 - ch
            cos_hat0 = 1.0 / (1.0 + thr)
            driven = c_steady >= 1.0
            driving = c_steady <= cos_hat0
            with np.errstate(divide="ignore", invalid="ignore"):
                m = np.where(driven, c - 1.0, np.where(driving, ch - c, np.minimum(c - ch, 1.0 - c))) / width
            regime.append(np.where(width > 0.0, m, np.inf))
        out["regime"] = np.min(np.stack(np.broadcast_arrays(*regime)), axis=0)
    else:
        mu = np.asarray(pa.mu, dtype=float)
        spins = model.spins(pa)
        kbx = np.asarray(pa.kbx, dtype=float)[..., None]
        friction, shear = [], []
        for i, (face_r, spin) in enumerate(zip(radii, spins, strict=True)):
            other = None if single else radii[1 - i]
            s = s_hat[..., None] * _STICK_POINTS
            load = bedding_line_load(pa.kby, h1 - h_min, face_r, other, s)
            u = stick_shear(r=face_r, s=s, s_hat=s_hat, v=pa.v, spin=spin)
            with np.errstate(divide="ignore", invalid="ignore"):
                ratio_s = np.where(load > 0.0, kbx * np.abs(u) / load, 0.0)
            friction.append(1.0 - np.max(ratio_s, axis=-1) / mu)
            layer = h_min if single else 0.5 * h_min
            u_exit = np.abs(u[..., 0])
            with np.errstate(divide="ignore", invalid="ignore"):
                gamma = np.where(layer > 0.0, u_exit / layer, np.inf)
            shear.append(1.0 - gamma / np.asarray(pa.shear_limit))
        out["stick_zone_friction"] = np.where(contact_ok, np.minimum.reduce(friction), 1.0)
        out["paper_shear"] = np.where(contact_ok, np.minimum.reduce(shear), 1.0)

    return {
        name: Premise(name, np.broadcast_to(np.asarray(out[name], dtype=float), shape).copy(), _MEANING[name])
        for name in applicable_premises(model)
    }


def validity(checks: Mapping[str, Premise]) -> tuple[np.ndarray, np.ndarray]:
    """``(valid, min_margin)``: every premise holds, and the smallest margin, per point."""
    margins = np.stack(np.broadcast_arrays(*[np.asarray(c.margin, float) for c in checks.values()]))
    low = np.min(margins, axis=0)
    return low > 0.0, low
