"""Variant ``free-spin``: the upper roller spins freely, its rotation a degree of freedom (issue 9).

The faithful models prescribe every roller's spin (Sec. 3: "the speed of rotation of the rollers
is prescribed by Ω1 and Ω2"). Here the upper roller (the only roller of ``single-slip``) has no
drive: its rotation angle ``θ`` is a generalised coordinate with the roller's polar moment of
inertia ``J``, and the nip's friction torque ``Γ`` is its generalised force,

    J θ̈ = Γ(q, q̇, θ̇),    Γ = r ∫ R ds    (R the signed friction line load of Eqs. (6), (19)),

with ``θ̇ = Ω - Ω0``, positive where the roller's surface in the nip moves with the paper (the
sense of Eqs. (5), (18)). Nothing depends on ``θ`` itself (it is cyclic): its bearing stiffness
and damping are zero, and no drive torque acts (the prestress of ``θ`` is zero).

Torque from the model interface
-------------------------------
Only the friction line load has a moment about the roller's centre: the normal load ``N`` is
radial. The model interface gives the resultant along the paper, ``T = ∫ N (sin β ∓ µ cos β) ds``
(:class:`calstudy.physics.nip.FaceForce`), which also holds the normal load's component
``∫ N sin β ds``. With ``N = F_bn/(cos β ± µ sin β)`` one has exactly

    T(µ) - T(µ = 0) = ∫ R / cos β ds,

so ``Γ = r [T(µ) - T(µ = 0)]`` (both evaluated through the wrapped model, whatever variant it
is) is the friction torque up to the weight ``1/cos β`` of the line load, a relative error
below ``1 - cos β_hat`` (2e-4 at Table 1). Using ``r T`` instead (the normal load's component
included) would move the torque-free sticking point by several per cent of the slip ratio
(``docs/variants-dynamic.md``).

Steady state
------------
Torque balance, ``Γ = 0`` at ``q = q̇ = 0``, fixes the spin: the slip ratio of the free roller is
no longer a parameter but the root of ``Γ(slip) = 0``, found by bisection in the sticking
point's position between the nip exit (driven over the whole nip, ``Γ > 0``) and the entry
(driving over the whole nip, ``Γ < 0``). A sticking point settles inside the nip; the prestress
of ``q`` follows as in the faithful model, ``F_0 = -Q(0, 0)`` at that spin.

Examples
--------
>>> from calstudy.physics.variants import variant_model
>>> model = variant_model("two-roller", ["free-spin"])
>>> model.dofs, model.variants
(('x1', 'y1', 'x2', 'y2', 'theta1'), ('free-spin',))
>>> p = model.parameters()
>>> model.regime(p)["roller 1"].startswith("sticking point inside the nip")
True
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from calstudy.physics.models import NipModel, NipState
from calstudy.physics.parameters import ParameterError, Parameters, ParameterSpec
from calstudy.physics.quadrature import DEFAULT_NODES

__all__ = ["BISECTION_STEPS", "SLIP_TOLERANCE", "FreeSpin", "build"]

#: Bisection steps for the torque-free sticking point (its position as a fraction of the nip
#: length, halved each step: 2^-60 is below double precision).
BISECTION_STEPS = 60
#: Relative difference within which a given slip ratio counts as the torque-free one.
SLIP_TOLERANCE = 1e-9


def build(model: NipModel) -> NipModel:
    """``model`` with its upper roller (index 0) free to spin: :class:`FreeSpin`."""
    return FreeSpin(model)


class FreeSpin(NipModel):
    """A nip model whose first roller spins freely under the nip's friction torque.

    The degrees of freedom are the wrapped model's plus the roller's rotation angle
    (``theta1``; ``theta`` for a single roller). Every force of the wrapped model is taken from
    it, at the spin ``Ω0 + θ̇``; see the module docstring for the torque and the steady state.

    Parameters
    ----------
    base
        The model to wrap (faithful, or already changed by variants applied before this one).
    """

    eigen_route = "free-spin"

    def __init__(self, base: NipModel) -> None:
        if not base.has_friction:
            raise ParameterError("variant", "free-spin", f"free-spin needs a slip model, not {base.name}")
        self.base = base
        self.name = base.name
        self.title = f"{base.title}; upper roller spinning freely (torque balance)"
        self.variants = (*getattr(base, "variants", ()), "free-spin")
        single = len(base.radius_keys) == 1
        self.angle = "theta" if single else "theta1"
        self.inertia_key = "J" if single else "J1"
        self.dofs = (*base.dofs, self.angle)
        self.radius_keys = base.radius_keys
        self.slip_keys = base.slip_keys
        self.has_friction = True
        self.premise_keys = base.premise_keys
        self.radius_key = base.radius_keys[0]
        self.slip_key = base.slip_keys[0]
        mass_key = "m" if single else "m1"
        which = "roller" if single else "upper roller"
        inertia = ParameterSpec(
            self.inertia_key,
            "kg m^2",
            f"{which}'s polar moment of inertia (default m r²/2: a solid cylinder of its mass and radius)",
            lambda p, m=mass_key, r=self.radius_key: 0.5 * p[m] * p[r] ** 2,
            lower=0.0,
        )
        specs = []
        for spec in base.specs:
            if spec.key == self.slip_key:
                spec = ParameterSpec(
                    spec.key,
                    spec.unit,
                    f"{which} slip ratio, set by torque balance (free-spin: not a parameter)",
                    spec.default,
                    lower=spec.lower,
                )
            specs.append(spec)
            if spec.key == self.radius_key:
                specs.append(inertia)
        self.specs = tuple(specs)

    # -- parameters ---------------------------------------------------------
    def parameters(self, overrides: Mapping[str, Any] | None = None, /, **kwargs: Any) -> Parameters:
        """Resolve the parameters; the free roller's slip ratio is the torque-free one.

        Raises
        ------
        ParameterError
            For a given slip ratio of the free roller other than the torque-free one (within
            :data:`SLIP_TOLERANCE`: re-resolving a resolved set is allowed), for a
            friction coefficient of zero (no torque: every spin is torque-free), and for
            everything the wrapped model refuses.
        """
        merged = dict(overrides or {})
        merged.update(kwargs)
        given_slip = merged.pop(self.slip_key, None)
        given_j = {k: merged.pop(k) for k in [self.inertia_key] if k in merged}
        pb = self.base.parameters(merged)
        if np.any(np.asarray(pb.mu) == 0.0):
            raise ParameterError("mu", pb.mu, "free-spin needs mu > 0: without friction no torque sets the spin")
        slip = self.torque_free_slip(pb)
        if given_slip is not None and not np.allclose(given_slip, slip, rtol=SLIP_TOLERANCE, atol=0.0):
            raise ParameterError(
                self.slip_key,
                given_slip,
                f"free-spin sets {self.slip_key} by torque balance of the freely spinning roller "
                f"({self.slip_key} = {_fmt(slip)} here; a resolved parameter set may repeat it): "
                f"set {self.inertia_key} (its inertia), not the spin",
            )
        values = dict(pb.items())
        values[self.slip_key] = slip
        values.update(given_j)
        p = Parameters(self.name, self.specs, {k: v for k, v in values.items()})
        self._check(p)
        return p

    def _check(self, p: Parameters) -> None:
        self.base._check(p)

    def spin_parameters(self, p: Parameters, spin_change: np.ndarray | float) -> Parameters:
        """``p`` with the free roller spinning at ``Ω0 + spin_change`` (shape: ``p.shape`` + state axes).

        Built directly (no checks): the values are ``p``'s, checked already, with the slip
        ratio ``slip0 + spin_change r/v``; array values are broadcast to one common shape.
        """
        dw = np.asarray(spin_change, dtype=float)
        if not np.any(dw):
            return p
        extra = max(dw.ndim - len(p.shape), 0)
        pa = self._align(p, np.empty((*dw.shape, 1))) if extra else p
        slip = np.asarray(pa[self.slip_key]) + dw * np.asarray(pa[self.radius_key]) / np.asarray(pa.v)
        shape = np.shape(slip)
        values = {k: (np.array(np.broadcast_to(v, shape)) if np.ndim(v) else v) for k, v in pa.items()}
        values[self.slip_key] = slip
        out = object.__new__(Parameters)
        out.model, out._specs, out._values, out._shape = p.model, p.specs, values, shape
        return out

    def torque_free_slip(self, p: Parameters) -> np.ndarray | float:
        """Slip ratio of the free roller at which the friction torque vanishes at ``q = q̇ = 0``.

        Bisection in the sticking point's position ``u = s_st/s_hat`` between the nip exit
        (``u = 0``, driven by the paper: ``Γ > 0``) and the nip entry (``u = 1``: ``Γ < 0``),
        with ``slip = 1/cos β_st - 1`` (Eqs. (5), (18) at rest).
        """
        n = len(self.base.dofs)
        zero = np.zeros((*p.shape, n))
        s_hat = np.asarray(self.base.nip_state(p, zero, zero).s_hat, dtype=float)
        r = np.asarray(p[self.radius_key], dtype=float)
        normal_part = self._tangential(self._with(p, mu=0.0), zero, zero)

        def torque(u: np.ndarray) -> np.ndarray:
            return self._tangential(self._with(p, **{self.slip_key: _slip_at(u * s_hat / r)}), zero, zero) - normal_part

        lo, hi = np.zeros(p.shape), np.ones(p.shape)
        t_lo, t_hi = torque(np.full(p.shape, 1e-9)), torque(np.full(p.shape, 1.0 - 1e-9))
        if np.any(~((t_lo > 0.0) & (t_hi < 0.0))):
            raise ParameterError(
                self.slip_key,
                "torque balance",
                "free-spin found no sign change of the friction torque between the nip exit and entry",
            )
        for _ in range(BISECTION_STEPS):
            mid = 0.5 * (lo + hi)
            positive = torque(mid) > 0.0
            lo = np.where(positive, mid, lo)
            hi = np.where(positive, hi, mid)
        slip = _slip_at(0.5 * (lo + hi) * s_hat / r)
        return float(slip) if np.ndim(slip) == 0 else slip

    def _with(self, p: Parameters, **values: Any) -> Parameters:
        merged = {k: v for k, v in p.items() if k in {s.key for s in self.base.specs}}
        merged.update(values)
        return Parameters(self.base.name, self.base.specs, merged)

    def _tangential(self, p: Parameters, q: np.ndarray, qdot: np.ndarray, nodes: int = DEFAULT_NODES) -> np.ndarray:
        return np.asarray(self.base.nip_state(p, q, qdot, nodes).faces[0].tangential, dtype=float)

    # -- forces -------------------------------------------------------------
    def _split(self, p: Parameters, q: np.ndarray, qdot: np.ndarray) -> tuple[Parameters, np.ndarray, np.ndarray]:
        q = np.asarray(q, dtype=float)
        qdot = np.asarray(qdot, dtype=float)
        shape = np.broadcast_shapes(q.shape, qdot.shape)
        qdot = np.broadcast_to(qdot, shape)
        q = np.broadcast_to(q, shape)
        # contiguous copies: the faithful models' compiled kernels refuse read-only views
        return self.spin_parameters(p, qdot[..., -1]), np.array(q[..., :-1]), np.array(qdot[..., :-1])

    def nip_state(self, p: Parameters, q: np.ndarray, qdot: np.ndarray, nodes: int = DEFAULT_NODES) -> NipState:
        """The wrapped model's nip state at the spin ``Ω0 + θ̇`` (``θ`` itself enters nothing)."""
        ps, qq, qd = self._split(p, q, qdot)
        return self.base.nip_state(ps, qq, qd, nodes)

    def _generalized(self, state: NipState) -> np.ndarray:  # pragma: no cover - nip_forces is overridden
        raise NotImplementedError("FreeSpin computes its forces in nip_forces")

    def friction_torque(self, p: Parameters, q: np.ndarray, qdot: np.ndarray, nodes: int = DEFAULT_NODES) -> np.ndarray:
        """``Γ = r [T(µ) - T(µ = 0)]`` on the free roller (N m) at states ``(q, q̇)`` incl. ``θ, θ̇``."""
        ps, qq, qd = self._split(p, q, qdot)
        pa = self._align(ps, np.broadcast_to(qq, np.broadcast_shapes(qq.shape, qd.shape)))
        t_mu = self._tangential(ps, qq, qd, nodes)
        t_0 = self._tangential(self._without_friction(ps), qq, qd, nodes)
        return np.asarray(pa[self.radius_key]) * (t_mu - t_0)

    def _without_friction(self, p: Parameters) -> Parameters:
        out = object.__new__(Parameters)
        values = dict(p.items())
        values["mu"] = np.zeros(np.shape(values["mu"])) if np.ndim(values["mu"]) else 0.0
        out.model, out._specs, out._values, out._shape = p.model, p.specs, values, p.shape
        return out

    def nip_forces(self, p: Parameters, q: np.ndarray, qdot: np.ndarray, nodes: int = DEFAULT_NODES) -> np.ndarray:
        """The wrapped model's ``Q`` at spin ``Ω0 + θ̇``, and the friction torque as the force of ``θ``."""
        ps, qq, qd = self._split(p, q, qdot)
        forces = self.base.nip_forces(ps, qq, qd, nodes)
        torque = self.friction_torque(p, q, qdot, nodes)
        return np.concatenate([forces, np.broadcast_to(torque, forces.shape[:-1])[..., None]], axis=-1)

    def prestress(self, p: Parameters) -> np.ndarray:
        """``F_0 = -Q(0, 0)`` of the wrapped model at the torque-free spin; no drive torque on ``θ``."""
        n = len(self.base.dofs)
        zero = np.zeros((*p.shape, n))
        f0 = -self.base.nip_forces(p, zero, zero)
        return np.concatenate([f0, np.zeros((*p.shape, 1))], axis=-1)

    def stick_margins(self, p: Parameters, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
        """The wrapped model's margins at spin ``Ω0 + θ̇``."""
        ps, qq, qd = self._split(p, q, qdot)
        return self.base.stick_margins(ps, qq, qd)

    def state_scales(self, p: Parameters) -> tuple[np.ndarray, np.ndarray]:
        """The wrapped model's scales (also used, per radian and rad/s, for ``θ`` and ``θ̇``)."""
        return self.base.state_scales(p)

    @property
    def bearing_damping_keys(self) -> tuple[str, ...]:  # type: ignore[override]
        """The base model's: the variant's nip forces read no bearing damping either."""
        return self.base.bearing_damping_keys

    def _diag(self, p: Parameters, kind: str) -> list[Any]:
        extra = {"m": p[self.inertia_key], "k": 0.0, "d": 0.0}[kind]
        return [*self.base._diag(p, kind), extra]


def _slip_at(sin_beta: np.ndarray) -> np.ndarray:
    """``1/cos β - 1`` without cancellation: ``(1 - c)/c`` with ``1 - c = sin²β/(1 + c)``."""
    s2 = np.square(np.asarray(sin_beta, dtype=float))
    c = np.sqrt(1.0 - s2)
    return s2 / ((1.0 + c) * c)


def _fmt(value: Any) -> str:
    arr = np.asarray(value, dtype=float)
    return f"{float(arr):.10g}" if arr.ndim == 0 else f"[{arr.min():.10g} .. {arr.max():.10g}]"
