"""The nip models with their formulation written as replaceable *slots* (issue 9).

:class:`FormulatedTwoRoller`, :class:`FormulatedTwoRollerStick`, :class:`FormulatedSingleSlip` and
:class:`FormulatedSingleStick` follow the faithful ``nip_state`` of :mod:`calstudy.physics.models`
step by step, but every choice the paper prints differently or leaves open is a field of
:class:`Slots`, whose defaults are the faithful forms:

==================  ==========================================  =====================================
slot                faithful form                               replaced by
==================  ==========================================  =====================================
``speed``           ``v = 800 m/min`` (Table 1)                 ``printed_speed`` (E1)
``tilt``            ``sin α0 = (x2 - x1)/D``                    ``printed_eq13`` (E3)
``thickness``       Eq. (14) in ``s`` (= corrected Eq. (15))    ``printed_eq15`` (E4)
``bedding``         ``F_bn = k_by (h1 - h)``                    ``printed_bedding`` (E5)
``measure``         ``ds = r_i cos(β_i) dβ_i``                  ``printed_eq21`` (E6)
``lower_velocity``  ``Ċ2 = (ẋ2, -ẏ2)``                          ``printed_eq17b`` (E8)
``tangent``         ``e_t = t ⟂ line of centres``               ``horizontal_tangent`` (E10)
``exit``            paper truncated at ``s = 0``                ``elastic_recovery``
``corrections``     the numerical Jacobians                     ``printed_eq9a``, ``printed_eq30``
==================  ==========================================  =====================================

With every slot at its default the formulated models give the faithful nip forces to round-off
(``tests/physics/test_variants_printed.py::test_formulated_defaults_reproduce_the_faithful_forces``); a
variant module's ``build`` returns a copy with its slot replaced (:func:`with_slot`), so two
variants that change different slots compose.

The nip integrals are taken in ``s`` over ``[s_lo, s_hi]`` (``s_lo = 0`` truncated, ``< 0`` with
elastic recovery), split at the ends of every face's *active* region (where the roller's surface
is faster along ``e_t`` than the paper: ``cos φ > c``, ``φ = β + δ`` the angle from ``e_t``'s
normal, ``c`` the sticking condition of Eqs. (5), (18)), each piece with the faithful
Gauss–Legendre rule: with the faithful slots the non-empty pieces, nodes and weights are exactly
those of :func:`calstudy.physics.nip.slip_two_faces` / :func:`~calstudy.physics.nip.slip_face_force`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from calstudy.physics.geometry import cap_depth, single_nip, two_roller_nip
from calstudy.physics.models import NipModel, NipState, SingleSlip, SingleStick, TwoRoller, TwoRollerStick
from calstudy.physics.nip import FaceForce, slip_tangent_ratio, stick_shear
from calstudy.physics.parameters import Parameters
from calstudy.physics.quadrature import DEFAULT_NODES, gauss_legendre

__all__ = [
    "BEDDING_FAITHFUL",
    "Formulated",
    "FormulatedNipState",
    "FormulatedSingleSlip",
    "FormulatedSingleStick",
    "FormulatedTwoRoller",
    "FormulatedTwoRollerStick",
    "Slots",
    "Thickness",
    "formulated",
    "with_slot",
]

Array = np.ndarray


def bedding_faithful(kby: Array, h1: Array, h0: Array, gap: Array) -> Array:
    """``F_bn = k_by (h1 - h)`` (Sec. 2), zero where the paper is not compressed; ``gap = h1 - h``."""
    return kby * np.maximum(gap, 0.0)


BEDDING_FAITHFUL = bedding_faithful


@dataclass(frozen=True)
class Thickness:
    """Paper thickness in the nip: ``h(s) - h_min`` as a function of the nip coordinate.

    Attributes
    ----------
    depth
        ``depth(r1, r2, s, sin_alpha0, cos_alpha0)``: ``h - h_min`` at ``s`` (``r2`` is ``None`` for one
        roller on the flat paper). ``None``: the faithful Eq. (14) (Eq. (1) for one roller).
    slope
        ``d depth/ds`` (for the Newton iteration on the nip ends); needed with ``depth``.
    """

    depth: Callable[..., Array] | None = None
    slope: Callable[..., Array] | None = None

    @property
    def faithful(self) -> bool:
        """Whether this is Eq. (14), whose nip ends are known in closed form."""
        return self.depth is None

    def of(self, r1: Array, r2: Array | None, s: Array, sa: Array, ca: Array) -> Array:
        """``h(s) - h_min``."""
        if self.depth is None:
            d = cap_depth(r1, s)
            return d if r2 is None else d + cap_depth(r2, s)
        return self.depth(r1, r2, s, sa, ca)

    def end(self, r1: Array, r2: Array | None, comp: Array, sa: Array, ca: Array, start: Array, iterations: int = 12) -> Array:
        """The nip end ``h(s) = h1`` next to ``start`` (Newton's method, safeguarded in ``|s| < r_min``)."""
        assert self.depth is not None and self.slope is not None
        r_min = r1 if r2 is None else np.minimum(r1, r2)
        s = np.asarray(start, dtype=float)
        for _ in range(iterations):
            g = self.depth(r1, r2, s, sa, ca) - comp
            dg = self.slope(r1, r2, s, sa, ca)
            with np.errstate(divide="ignore", invalid="ignore"):
                step = np.where(dg != 0.0, g / dg, 0.0)
            s = np.clip(s - step, -0.999 * r_min, 0.999 * r_min)
        return np.where(comp > 0.0, s, 0.0)


@dataclass(frozen=True)
class Slots:
    """The formulation of a nip model; every default is the faithful form (see the module table).

    Attributes
    ----------
    speed
        Default paper speed ``v`` (m/s).
    tilt
        ``tilt(nip) -> sin α0`` from the :class:`~calstudy.physics.geometry.TwoRollerNip`.
    thickness
        :class:`Thickness`.
    bedding
        ``bedding(kby, h1, h0, gap) -> F_bn`` with ``gap = h1 - h(s)``; it must vanish where ``gap <= 0``.
    measure
        ``measure(roller, s, r, sin α0, cos α0) -> ds'/ds`` (``roller`` 0 upper, 1 lower), or
        ``None`` for ``ds`` itself.
    lower_velocity
        Sign of ``ẏ2`` in the lower roller's centre velocity, ``Ċ2 = (ẋ2, sign ẏ2)``.
    tangent
        ``"line_of_centres"`` (``e_t = t``, ``e_n = n``) or ``"horizontal"`` (``e_t = e_x``, ``e_n = e_y``).
    exit
        ``"truncated"`` (paper leaves the rollers at ``s = 0``) or ``"recovery"`` (it recovers
        elastically until ``h = h1`` again past the narrowest point).
    corrections
        ``(p, dq, dqdot) -> (dq, dqdot)`` applied in order to the numerical Jacobians
        (:func:`calstudy.numerics.variant_linear.variant_linearize`).
    """

    speed: float | None = None
    tilt: Callable[[Any], Array] | None = None
    thickness: Thickness = field(default_factory=Thickness)
    bedding: Callable[[Array, Array, Array, Array], Array] = bedding_faithful
    measure: Callable[..., Array] | None = None
    lower_velocity: float = -1.0
    tangent: str = "line_of_centres"
    exit: str = "truncated"
    corrections: tuple[Callable[..., tuple[Array, Array]], ...] = ()


@dataclass(frozen=True)
class FormulatedNipState(NipState):
    """:class:`~calstudy.physics.models.NipState` plus the nip's exit and the sticking margins.

    Attributes
    ----------
    s_exit
        Where the paper leaves the rollers (``0`` truncated, ``< 0`` with elastic recovery).
    margins
        What :meth:`NipModel.stick_margins` returns (two per face; empty for the sticking models).
    """

    s_exit: Array = 0.0
    margins: Array = field(default_factory=lambda: np.zeros(0))


def _sorted_pieces(points: list[Array], nodes: int) -> tuple[Array, Array, Array, Array]:
    """Gauss nodes and weights on the pieces between the sorted ``points``: ``(s, w, lo, hi)``."""
    pts = np.sort(np.stack(np.broadcast_arrays(*points), axis=-1), axis=-1)
    lo, hi = pts[..., :-1], pts[..., 1:]
    s, w = gauss_legendre(lo, hi, nodes)  # (..., pieces, n)
    return s, w, lo, hi


class Formulated(NipModel):
    """Mix-in: a faithful model class whose ``nip_state`` reads its formulation from :class:`Slots`."""

    slots: Slots
    variants: tuple[str, ...]
    _two: bool = True

    def __init__(self, slots: Slots | None = None, variants: tuple[str, ...] = ()) -> None:
        self.slots = slots or Slots()
        self.variants = tuple(variants)
        if self.slots.speed is not None:
            self.specs = tuple(
                replace(s, default=self.slots.speed, description=f"{s.description} (as printed in Sec. 2: 800 m/s)")
                if s.key == "v"
                else s
                for s in type(self).specs
            )
        if self.slots.corrections:
            self.jacobian_correction = self._corrected

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name} variants={list(self.variants)}>"

    def _corrected(self, p: Parameters, dq: Array, dqdot: Array) -> tuple[Array, Array]:
        for fix in self.slots.corrections:
            dq, dqdot = fix(p, dq, dqdot)
        return dq, dqdot

    # -- shared pieces ------------------------------------------------------------
    def stick_margins(self, p: Parameters, q: Array, qdot: Array) -> Array:
        """Signed distances of each face's sticking point from the nip ends (see the faithful method).

        Per face: ``c - cos φ_near`` (the end of the nip nearest the direction of ``e_t``'s
        normal, ``φ = 0`` if the nip contains it: the active region vanishes there) and
        ``c - cos φ_far``; with the faithful slots these are the faithful ``c - 1`` and
        ``c - cos β_hat``.
        """
        q = np.asarray(q, float)
        qdot = np.asarray(qdot, float)
        return self.nip_state(p, q, qdot).margins

    def _geometry2(self, p: Parameters, q: Array) -> tuple[Any, Array, Array, Array, Array, Array]:
        """Two rollers: ``(nip, sin α0, cos α0, s_lo, s_hi, comp)`` with the tilt, thickness and exit slots."""
        nip = two_roller_nip(p.r1, p.r2, p.h0, p.h1, q[..., 0], q[..., 1], q[..., 2], q[..., 3])
        sa = nip.sin_alpha0 if self.slots.tilt is None else self.slots.tilt(nip)
        ca = nip.cos_alpha0
        comp = nip.compression
        th = self.slots.thickness
        if th.faithful:
            s_hi = nip.s_hat
            s_lo = -nip.s_hat if self.slots.exit == "recovery" else np.zeros_like(s_hi)
        else:
            s_hi = th.end(p.r1, p.r2, comp, sa, ca, nip.s_hat)
            s_lo = th.end(p.r1, p.r2, comp, sa, ca, -nip.s_hat) if self.slots.exit == "recovery" else np.zeros_like(s_hi)
            s_hi = np.maximum(s_hi, 0.0)
            s_lo = np.minimum(s_lo, 0.0)
        return nip, sa, ca, s_lo, s_hi, comp

    def _geometry1(self, p: Parameters, q: Array) -> tuple[Any, Array, Array, Array, Array, Array]:
        """One roller: the same tuple (``α0 = 0``)."""
        nip = single_nip(p.r, p.h0, p.h1, q[..., 1])
        zero = np.zeros_like(nip.s_hat)
        s_lo = -nip.s_hat if self.slots.exit == "recovery" else zero
        return nip, zero, zero + 1.0, s_lo, nip.s_hat, nip.compression

    def _load(self, p: Parameters, radii: tuple[Array, Array | None], s: Array, sa: Array, ca: Array, comp: Array) -> Array:
        extra = s.ndim - np.ndim(comp)
        exp = (Ellipsis,) + (None,) * extra
        r1 = np.asarray(radii[0])[exp]
        r2 = None if radii[1] is None else np.asarray(radii[1])[exp]
        depth = self.slots.thickness.of(r1, r2, s, np.asarray(sa)[exp], np.asarray(ca)[exp])
        gap = np.asarray(comp)[exp] - depth
        return self.slots.bedding(np.asarray(p.kby)[exp], np.asarray(p.h1)[exp], np.asarray(p.h0)[exp], gap)

    def _measure(self, roller: int, s: Array, r: Array, sa: Array, ca: Array) -> Array | None:
        if self.slots.measure is None:
            return None
        extra = s.ndim - np.ndim(sa)
        exp = (Ellipsis,) + (None,) * extra
        return self.slots.measure(roller, s, np.asarray(r)[exp], np.asarray(sa)[exp], np.asarray(ca)[exp])

    def _offsets(self, sa: Array, ca: Array, faces: int) -> list[tuple[Array, Array]]:
        """``(cos δ_i, sin δ_i)`` with ``φ_i = β_i + δ_i`` the angle from ``e_t``'s normal on face ``i``."""
        if self.slots.tangent == "line_of_centres":
            one, zero = np.ones_like(sa), np.zeros_like(sa)
            return [(one, zero)] * faces
        # e_t = e_x: the paper's angle from the vertical, α1 = β1 - α0, α2 = β2 + α0 (Eq. (16))
        return [(ca, -sa), (ca, sa)][:faces]

    def _slip_faces(
        self,
        p: Parameters,
        radii: tuple[Array, Array | None],
        c: list[Array],
        sa: Array,
        ca: Array,
        s_lo: Array,
        s_hi: Array,
        comp: Array,
        nodes: int,
    ) -> tuple[tuple[FaceForce, ...], Array]:
        """Coulomb slip on every face (Eqs. (6), (19)); returns the faces and the sticking margins."""
        rs = [np.asarray(radii[0], float)] + ([] if radii[1] is None else [np.asarray(radii[1], float)])
        offsets = self._offsets(sa, ca, len(rs))
        s_lo = np.broadcast_to(np.asarray(s_lo, float), np.shape(s_hi))
        ends: list[tuple[Array, Array]] = []
        for r, ci, (cd, sd) in zip(rs, c, offsets, strict=True):
            ci = np.asarray(ci, float)
            root = np.sqrt(np.clip(1.0 - np.square(ci), 0.0, None))
            # active where cos φ > c: φ in (-a, a), a = arccos c; β = φ - δ, s = r sin β
            p1 = r * (-root * cd - ci * sd)
            p2 = r * (root * cd - ci * sd)
            everywhere = ci <= 0.0
            p1 = np.where(everywhere, s_lo, np.clip(p1, s_lo, s_hi))
            p2 = np.where(everywhere, s_hi, np.minimum(np.maximum(p2, s_lo), s_hi))
            ends.append((p1, p2))
        s, w, lo, hi = _sorted_pieces([s_lo, s_hi] + [e for pair in ends for e in pair], nodes)
        load = self._load(p, radii, s, sa, ca, comp)
        faces: list[FaceForce] = []
        margins: list[Array] = []
        mu = np.asarray(p.mu)[..., None, None]
        mid = 0.5 * (lo + hi)
        normals: list[Array] = []
        for i, (r, ci, (cd, sd), (p1, p2)) in enumerate(zip(rs, c, offsets, ends, strict=True)):
            r_ = r[..., None, None]
            factor = self._measure(i, s, r, sa, ca)
            wl = w * load if factor is None else w * load * factor
            sign = np.where((mid >= p1[..., None]) & (mid <= p2[..., None]) & (hi > lo), 1.0, -1.0)[..., None]
            sin_b = s / r_
            cos_b = np.sqrt(np.square(r_) - np.square(s)) / r_ if len(rs) == 2 else np.sqrt(1.0 - np.square(sin_b))
            cd_, sd_ = np.asarray(cd)[..., None, None], np.asarray(sd)[..., None, None]
            sin_phi = sin_b * cd_ + cos_b * sd_
            cos_phi = cos_b * cd_ - sin_b * sd_
            ratio = slip_tangent_ratio(sin_phi, cos_phi, mu, sign)
            normal = np.sum(wl, axis=(-2, -1))
            normals.append(normal)
            tangential = np.sum(wl * ratio, axis=(-2, -1))
            s_stick = np.clip(p2, 0.0, s_hi)
            faces.append(FaceForce(normal=normal, tangential=tangential, s_stick=s_stick, cos_beta_stick=ci))
            margins += self._face_margins(r, ci, cd, sd, s_lo, s_hi)
        return tuple(faces), np.stack(np.broadcast_arrays(*margins), axis=-1)

    @staticmethod
    def _face_margins(r: Array, c: Array, cd: Array, sd: Array, s_lo: Array, s_hi: Array) -> list[Array]:
        def cos_phi(s_end: Array) -> Array:
            cb = np.sqrt(np.maximum(1.0 - np.square(s_end / r), 0.0))
            return cb * cd - (s_end / r) * sd

        def sin_phi(s_end: Array) -> Array:
            cb = np.sqrt(np.maximum(1.0 - np.square(s_end / r), 0.0))
            return (s_end / r) * cd + cb * sd

        c_lo, c_hi = cos_phi(s_lo), cos_phi(s_hi)
        contains_zero = (sin_phi(s_lo) < 0.0) & (sin_phi(s_hi) > 0.0)
        near = np.where(contains_zero, 1.0, np.maximum(c_lo, c_hi))
        return [c - near, c - np.minimum(c_lo, c_hi)]

    def _stick_faces(
        self,
        p: Parameters,
        radii: tuple[Array, Array | None],
        spins: tuple[Array, ...],
        sa: Array,
        ca: Array,
        s_lo: Array,
        s_hi: Array,
        comp: Array,
        nodes: int,
    ) -> tuple[FaceForce, ...]:
        """The paper sticks to every face (Eqs. (26)–(28)): shear ``k_bx u`` along ``e_t``."""
        rs = [np.asarray(radii[0], float)] + ([] if radii[1] is None else [np.asarray(radii[1], float)])
        s, w = gauss_legendre(s_lo, s_hi, 2 * nodes)
        offsets = self._offsets(sa, ca, len(rs))
        faces = []
        for i, (r, spin, (cd, sd)) in enumerate(zip(rs, spins, offsets, strict=True)):
            other = None if len(rs) == 1 else rs[1 - i]
            load = self._load(p, (r, other), s, sa, ca, comp)
            factor = self._measure(i, s, r, sa, ca)
            wm = w if factor is None else w * factor
            if self.slots.tangent == "line_of_centres":
                s_eff, s_hat_eff = s, s_hi
            else:
                rr = r[..., None]
                sin_b, cos_b = s / rr, np.sqrt(1.0 - np.square(s / rr))
                s_eff = rr * (sin_b * cd[..., None] + cos_b * sd[..., None])
                sh, ch = s_hi / r, np.sqrt(1.0 - np.square(s_hi / r))
                s_hat_eff = r * (sh * cd + ch * sd)
            shear = stick_shear(r=r, s=s_eff, s_hat=s_hat_eff, v=p.v, spin=spin)
            normal = np.sum(wm * load, axis=-1)
            tangential = np.asarray(p.kbx) * np.sum(wm * shear, axis=-1)
            tangential = np.where(np.asarray(comp) > 0.0, tangential, 0.0)
            faces.append(FaceForce(normal=normal, tangential=tangential, s_stick=np.full(np.shape(normal), np.nan)))
        return tuple(faces)

    def _generalized(self, state: NipState) -> np.ndarray:
        if not self._two:
            face = state.faces[0]
            return np.stack([face.tangential, face.normal], axis=-1)
        f1, f2 = state.faces
        if self.slots.tangent == "horizontal":
            # F1 = P1 e_y + T1 e_x, F2 = -P2 e_y + T2 e_x; y2 points down: Q_y2 = -F2 · e_y
            return np.stack(np.broadcast_arrays(f1.tangential, f1.normal, f2.tangential, f2.normal), axis=-1)
        # F1 = P1 n + T1 t, F2 = -P2 n + T2 t with n = (-sin α0, cos α0), t = (cos α0, sin α0)
        sa = state.sin_alpha0
        ca = np.sqrt(1.0 - np.square(sa))
        return np.stack(
            [
                -f1.normal * sa + f1.tangential * ca,
                f1.normal * ca + f1.tangential * sa,
                f2.normal * sa + f2.tangential * ca,
                f2.normal * ca - f2.tangential * sa,
            ],
            axis=-1,
        )


def _prepare(model: NipModel, p: Parameters, q: Array, qdot: Array) -> tuple[Parameters, Array, Array]:
    q = np.asarray(q, dtype=float)
    qdot = np.asarray(qdot, dtype=float)
    return model._align(p, np.broadcast_to(q, np.broadcast_shapes(q.shape, qdot.shape))), q, qdot


class FormulatedTwoRoller(Formulated, TwoRoller):
    """:class:`~calstudy.physics.models.TwoRoller` with its formulation in :class:`Slots`."""

    def nip_state(self, p: Parameters, q: Array, qdot: Array, nodes: int = DEFAULT_NODES) -> NipState:
        p, q, qdot = _prepare(self, p, q, qdot)
        nip, sa, ca, s_lo, s_hi, comp = self._geometry2(p, q)
        spin1, spin2 = self.spins(p)
        if self.slots.tangent == "horizontal":  # Eq. (18) with e_t = e_x
            c1 = (p.v - qdot[..., 0]) / (spin1 * p.r1)
            c2 = (p.v - qdot[..., 2]) / (spin2 * p.r2)
        else:  # Eq. (18): v_i · t = v, Ċ1 = (ẋ1, ẏ1), Ċ2 = (ẋ2, sign ẏ2)
            c1 = (p.v - qdot[..., 0] * ca - qdot[..., 1] * sa) / (spin1 * p.r1)
            c2 = (p.v - qdot[..., 2] * ca - self.slots.lower_velocity * qdot[..., 3] * sa) / (spin2 * p.r2)
        faces, margins = self._slip_faces(p, (p.r1, p.r2), [c1, c2], sa, ca, s_lo, s_hi, comp, nodes)
        return FormulatedNipState(nip.in_contact, nip.h_min, s_hi, sa, faces, s_exit=s_lo, margins=margins)


class FormulatedTwoRollerStick(Formulated, TwoRollerStick):
    """:class:`~calstudy.physics.models.TwoRollerStick` with its formulation in :class:`Slots`."""

    def nip_state(self, p: Parameters, q: Array, qdot: Array, nodes: int = DEFAULT_NODES) -> NipState:
        p, q, qdot = _prepare(self, p, q, qdot)
        nip, sa, ca, s_lo, s_hi, comp = self._geometry2(p, q)
        faces = self._stick_faces(p, (p.r1, p.r2), self.spins(p), sa, ca, s_lo, s_hi, comp, nodes)
        return FormulatedNipState(nip.in_contact, nip.h_min, s_hi, sa, faces, s_exit=s_lo, margins=np.zeros((*np.shape(s_hi), 0)))


class FormulatedSingleSlip(Formulated, SingleSlip):
    """:class:`~calstudy.physics.models.SingleSlip` with its formulation in :class:`Slots`."""

    _two = False

    def nip_state(self, p: Parameters, q: Array, qdot: Array, nodes: int = DEFAULT_NODES) -> NipState:
        p, q, qdot = _prepare(self, p, q, qdot)
        nip, sa, ca, s_lo, s_hi, comp = self._geometry1(p, q)
        (spin,) = self.spins(p)
        c = (p.v - qdot[..., 0]) / (spin * p.r)  # Eq. (5)
        faces, margins = self._slip_faces(p, (p.r, None), [c], sa, ca, s_lo, s_hi, comp, nodes)
        return FormulatedNipState(nip.in_contact, nip.h_min, s_hi, sa, faces, s_exit=s_lo, margins=margins)


class FormulatedSingleStick(Formulated, SingleStick):
    """:class:`~calstudy.physics.models.SingleStick` with its formulation in :class:`Slots`."""

    _two = False

    def nip_state(self, p: Parameters, q: Array, qdot: Array, nodes: int = DEFAULT_NODES) -> NipState:
        p, q, qdot = _prepare(self, p, q, qdot)
        nip, sa, ca, s_lo, s_hi, comp = self._geometry1(p, q)
        faces = self._stick_faces(p, (p.r, None), self.spins(p), sa, ca, s_lo, s_hi, comp, nodes)
        return FormulatedNipState(nip.in_contact, nip.h_min, s_hi, sa, faces, s_exit=s_lo, margins=np.zeros((*np.shape(s_hi), 0)))


_FAMILY: dict[str, type[Formulated]] = {
    "two-roller": FormulatedTwoRoller,
    "two-roller-stick": FormulatedTwoRollerStick,
    "single-slip": FormulatedSingleSlip,
    "single-stick": FormulatedSingleStick,
}


def formulated(model: NipModel) -> Formulated:
    """``model`` as a formulated model: itself if it is one, else the faithful formulation of its family."""
    if isinstance(model, Formulated):
        return model
    if type(model) not in (TwoRoller, TwoRollerStick, SingleSlip, SingleStick):
        raise TypeError(f"cannot reformulate {model!r}: the printed-form variants apply before the dynamic ones")
    return _FAMILY[model.name]()


def with_slot(model: NipModel, variant: str, **changes: Any) -> Formulated:
    """A copy of ``formulated(model)`` with the slots ``changes`` replaced and ``variant`` recorded."""
    base = formulated(model)
    slots = base.slots
    if "corrections" in changes:
        changes["corrections"] = slots.corrections + tuple(changes["corrections"])
    return type(base)(replace(slots, **changes), (*base.variants, variant))
