"""What small damping does to the paper's circulatory systems (issue 10, items 2–3; Sec. 2 after Eq. (11)).

One idea: what small damping does to the paper's circulatory systems — one map code for every
system, the reference system it is checked on, the paper's single- and two-roller systems, the
confirmation by simulation, and the study's dataset of them (:func:`damping_study`).

Sec. 2 argues that the single-roller models (Eq. (10), Eq. (29)) are unstable only where the two
diagonal stiffnesses coincide (a double eigenvalue, a Jordan block), and that "additional small
coupling of the equations of motion by damping [...] can instantaneously cause instability". For
systems with circulatory stiffness small damping can indeed destabilise (Ziegler's
destabilisation paradox; Bottema; Kirillov). This module measures what it does here:

* **one map code for every system.** :class:`SecondOrder` holds ``M, D, K + N`` (batched) and
  gives ``max σ`` through :func:`calstudy.numerics.eigen.eigenanalysis`;
  :func:`growth_rate_map` evaluates any builder ``(**axes) -> SecondOrder`` on a grid and
  :func:`stability_boundary` locates ``max σ = 0`` along one axis by root-finding (Brent).
* **the reference.** :func:`ziegler_pendulum`: Ziegler's double pendulum under a follower load
  in its linear form (equal joint springs ``k`` and dampers ``c``, masses ``2m`` and ``m``). Its
  undamped flutter load is :data:`ZIEGLER_UNDAMPED_LOAD` ``= (7 - 2√2)/2 · k/l`` (double
  frequency, from ``det(K + N - ω² M) = 0``), while the damped flutter load tends to
  :data:`ZIEGLER_DAMPED_LIMIT` ``= 41/28 · k/l`` as ``c → 0`` (Ziegler 1952; the Routh–Hurwitz
  condition's limit, :func:`hurwitz_limit_load`).
* **single-roller models.** :func:`single_roller_system` linearises the model once (the nip
  Jacobians do not depend on the bearing matrices: the steady state is prestressed,
  :meth:`calstudy.physics.models.NipModel.prestress`) and adds bearing stiffness and damping:
  the detuning ``δ = k_x/k_x,c - 1`` from the coincidence ``k_x,c = k_y + k_by r sin α̂_0``
  (Eq. (10); the same form for Eq. (29)), diagonal dampings ``d_x, d_y`` and an *inclined*
  dashpot ``d_c n nᵀ`` along ``n = (cos θ, sin θ)``. With diagonal damping the matrices stay
  upper triangular (Eq. (10)'s one-sided coupling), the characteristic polynomial factors into
  ``(m s² + d_x s + k_x)(m s² + d_y s + k_y + k_by r sin α̂_0)`` and damping cannot
  destabilise; an inclined dashpot couples ``ẋ`` into the ``y`` equation and does.
* **two-roller models.** :func:`two_roller_system` with each of the four bearing dampings set
  independently; :func:`damping_distribution_search` samples them (seeded, log-uniform with zeros).
* :func:`confirm_by_simulation`: the growth rate of a destabilised point from the nonlinear
  equations of motion (modal fit) against the linear one.

Examples
--------
>>> sigma = ziegler_pendulum(load=np.array([1.0, 2.5]), damping=np.array([0.0, 0.0])).max_growth_rate()[0]
>>> bool(abs(sigma[0]) < 1e-12), bool(sigma[1] > 0)
(True, True)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import brentq

from calstudy.numerics.eigen import Eigenanalysis, eigenanalysis, least_stable_frequency_hz
from calstudy.numerics.integrator import EquationsOfMotion, integrate_fixed_step
from calstudy.numerics.linearization import LinearSystem, linearize
from calstudy.numerics.modal_fit import fit_modal_signal, modal_coordinate
from calstudy.physics.models import TABLE1, NipModel
from calstudy.physics.parameters import Parameters

__all__ = [
    "TABLE1_DAMPING",
    "ZIEGLER_DAMPED_LIMIT",
    "ZIEGLER_UNDAMPED_LOAD",
    "SecondOrder",
    "coincidence_stiffness",
    "confirm_by_simulation",
    "damping_distribution_search",
    "fit_power_law",
    "growth_rate_map",
    "hurwitz_limit_load",
    "premise_check",
    "single_roller_system",
    "stability_boundary",
    "two_roller_system",
    "ziegler_pendulum",
]

#: Table 1's bearing damping d0 (N s/m): the scale of the dampings searched.
TABLE1_DAMPING = TABLE1["d0"]
#: Ziegler's undamped flutter load (units k/l): double root of 2λ² + (2p - 7)λ + 1 = 0.
ZIEGLER_UNDAMPED_LOAD = (7.0 - 2.0 * math.sqrt(2.0)) / 2.0
#: Ziegler's flutter load in the limit of vanishing equal joint damping (units k/l).
ZIEGLER_DAMPED_LIMIT = 41.0 / 28.0


@dataclass(frozen=True)
class SecondOrder:
    """``M q̈ + D q̇ + S q = 0`` with ``S = K + N``, batched: arrays of shape ``(..., n, n)``."""

    M: np.ndarray
    D: np.ndarray
    S: np.ndarray
    dofs: tuple[str, ...]
    name: str = "second-order system"

    def linear_system(self) -> LinearSystem:
        """The same matrices as a :class:`calstudy.numerics.linearization.LinearSystem`."""
        shape = np.broadcast_shapes(self.M.shape, self.D.shape, self.S.shape)
        m, d, s = (np.broadcast_to(a, shape).astype(float) for a in (self.M, self.D, self.S))
        k = 0.5 * (s + np.swapaxes(s, -1, -2))
        err = np.zeros((*shape[:-2], 2, *shape[-2:]))
        return LinearSystem(model=self.name, dofs=self.dofs, M=m, D=d, K=k, N=s - k, jacobian_error=err, parameters=None)  # type: ignore[arg-type]

    def eigenanalysis(self) -> Eigenanalysis:
        """Eigenvalues of the pencil (scaled LAPACK ``ggev``, :func:`calstudy.numerics.eigen.eigenanalysis`)."""
        return eigenanalysis(self.linear_system())

    def max_growth_rate(self) -> tuple[np.ndarray, np.ndarray]:
        """``max σ`` over the eigenvalues (1/s, or 1/time unit) and the round-off bound at that eigenvalue."""
        eig = self.eigenanalysis()
        i = np.argmax(eig.growth_rate, axis=-1)[..., None]
        return (
            np.take_along_axis(eig.growth_rate, i, -1)[..., 0],
            np.take_along_axis(eig.growth_rate_tolerance, i, -1)[..., 0],
        )


def growth_rate_map(build: Callable[..., SecondOrder], **axes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``max σ`` and its round-off bound on the grid spanned by ``axes`` (``indexing="ij"``, in order)."""
    grids = np.meshgrid(*[np.asarray(v, float) for v in axes.values()], indexing="ij")
    return build(**dict(zip(axes, grids, strict=True))).max_growth_rate()


def stability_boundary(sigma: Callable[[float], float], low: float, high: float, xtol: float = 1e-14) -> float:
    """The root of ``sigma`` (``max σ = 0``) in ``[low, high]`` by Brent's method; NaN if no sign change."""
    a, b = sigma(low), sigma(high)
    if not (np.isfinite(a) and np.isfinite(b)) or a * b > 0:
        return math.nan
    return float(brentq(sigma, low, high, xtol=xtol, rtol=4 * np.finfo(float).eps))


def fit_power_law(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """Least-squares ``y = a x^p`` on the finite positive points: ``(p, a)``."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    if ok.sum() < 2:
        return math.nan, math.nan
    p, log_a = np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)
    return float(p), float(math.exp(log_a))


# -- the reference: Ziegler's double pendulum ---------------------------------------------------


def ziegler_pendulum(load: np.ndarray, damping: np.ndarray, damping_ratio: float = 1.0) -> SecondOrder:
    """Ziegler's double pendulum, linear, in units ``m l² = k = 1`` (load in ``k/l``, damping in ``l √(k m)``).

    Absolute angles ``φ1, φ2`` of the two bars (length ``l``), masses ``2m`` at the middle hinge and
    ``m`` at the tip, springs ``k`` at both hinges, joint dampers ``c1 = damping`` (base) and
    ``c2 = damping_ratio · damping`` (middle), follower load ``P = load`` at the tip:
    ``M = [[3, 1], [1, 1]]``, ``K = [[2, -1], [-1, 1]]``, the load's circulatory term
    ``P [[-1, 1], [0, 0]]``, ``D = [[c1 + c2, -c2], [-c2, c2]]``.
    """
    load, damping = np.asarray(load, float), np.asarray(damping, float)
    shape = np.broadcast_shapes(load.shape, damping.shape)
    load, damping = np.broadcast_to(load, shape), np.broadcast_to(damping, shape)
    m = np.broadcast_to(np.array([[3.0, 1.0], [1.0, 1.0]]), (*shape, 2, 2))
    s = np.array([[2.0, -1.0], [-1.0, 1.0]]) + load[..., None, None] * np.array([[-1.0, 1.0], [0.0, 0.0]])
    c1, c2 = damping, damping_ratio * damping
    d = np.stack([np.stack([c1 + c2, -c2], -1), np.stack([-c2, c2], -1)], -2)
    return SecondOrder(m, d, s, ("phi1", "phi2"), "Ziegler's double pendulum")


def hurwitz_limit_load(damping_ratio: float = 1.0) -> float:
    """Ziegler's flutter load as the damping → 0, from the Routh–Hurwitz condition (independent of the eigen-solver).

    With ``D = ε D̂`` the characteristic polynomial ``a0 s⁴ + ε a1 s³ + a2 s² + ε a3 s + a4`` is stable
    iff ``ε² (a1 a2 a3 - a0 a3² - a1² a4) + O(ε⁴) > 0``; the limit load is the smallest root of the
    bracket in the load (polynomial coefficients computed exactly from the 2×2 matrices).
    """

    def bracket(p: float) -> float:
        sys = ziegler_pendulum(np.array(p), np.array(1.0), damping_ratio)
        m, d, s = sys.M, sys.D, sys.S
        a0 = np.linalg.det(m)
        a4 = np.linalg.det(s)
        a1 = m[0, 0] * d[1, 1] + m[1, 1] * d[0, 0] - m[0, 1] * d[1, 0] - m[1, 0] * d[0, 1]
        a3 = d[0, 0] * s[1, 1] + d[1, 1] * s[0, 0] - d[0, 1] * s[1, 0] - d[1, 0] * s[0, 1]
        a2 = m[0, 0] * s[1, 1] + m[1, 1] * s[0, 0] - m[0, 1] * s[1, 0] - m[1, 0] * s[0, 1]
        return float(a1 * a2 * a3 - a0 * a3**2 - a1**2 * a4)

    return float(brentq(bracket, 0.0, ZIEGLER_UNDAMPED_LOAD, xtol=1e-15))


# -- the nip models -----------------------------------------------------------------------------


def coincidence_stiffness(model: NipModel, p: Parameters, system: LinearSystem | None = None) -> float:
    """``k_x`` at which the diagonal stiffnesses of a single-roller model coincide (equal masses).

    ``(K + N)_xx = k_x`` and ``(K + N)_yy = k_y + k_by r sin α̂_0`` (Eq. (10); Eq. (29) alike): the
    coincidence is ``k_x = (K + N)_yy - ((K + N)_xx - k_x)``, from the linearisation.
    """
    if len(model.dofs) != 2:
        raise ValueError(f"model = {model.name!r} is not allowed here: the coincidence is defined for the single-roller models")
    s = (system or linearize(model, p)).stiffness
    return float(s[1, 1] - (s[0, 0] - float(p.kx)))


@dataclass(frozen=True)
class NipLinearisation:
    """A model's nip Jacobians at one point, to which bearing matrices are added (:func:`single_roller_system`)."""

    model: NipModel
    parameters: Parameters
    system: LinearSystem

    @property
    def nip_stiffness(self) -> np.ndarray:
        """``-∂Q/∂q`` (N/m)."""
        return self.system.stiffness - self.model.bearing_stiffness(self.parameters)

    @property
    def nip_damping(self) -> np.ndarray:
        """``-∂Q/∂q̇`` (N s/m)."""
        return self.system.D - self.model.bearing_damping(self.parameters)


def nip_linearisation(model: NipModel, p: Parameters) -> NipLinearisation:
    """Linearise ``model`` at the single point ``p``."""
    return NipLinearisation(model, p, linearize(model, p))


def single_roller_system(
    lin: NipLinearisation,
    detuning: np.ndarray = 0.0,
    dx: np.ndarray = 0.0,
    dy: np.ndarray = 0.0,
    inclined: np.ndarray = 0.0,
    angle: float = math.pi / 4,
) -> SecondOrder:
    """A single-roller model near its coincidence: ``k_x = k_x,c (1 + detuning)``, dampings added.

    Parameters
    ----------
    lin
        The nip linearisation (:func:`nip_linearisation`) of a single-roller model.
    detuning
        ``δ = k_x/k_x,c - 1`` (``k_y`` stays at ``lin``'s value).
    dx, dy
        Bearing dampings along x and y (N s/m).
    inclined
        An inclined dashpot (N s/m) along ``n = (cos angle, sin angle)``: ``D += inclined · n nᵀ``.
    angle
        Its inclination from x (rad).
    """
    p = lin.parameters
    kc = coincidence_stiffness(lin.model, p, lin.system)
    arrays = [np.asarray(a, float) for a in (detuning, dx, dy, inclined)]
    shape = np.broadcast_shapes(*(a.shape for a in arrays))
    det, ddx, ddy, dinc = (np.broadcast_to(a, shape) for a in arrays)
    s = np.broadcast_to(lin.nip_stiffness, (*shape, 2, 2)).copy()
    s[..., 0, 0] += kc * (1.0 + det)
    s[..., 1, 1] += float(p.ky)
    n = np.array([math.cos(angle), math.sin(angle)])
    d = np.broadcast_to(lin.nip_damping, (*shape, 2, 2)) + dinc[..., None, None] * np.outer(n, n)
    d = d.copy()
    d[..., 0, 0] += ddx
    d[..., 1, 1] += ddy
    m = np.broadcast_to(lin.model.mass_matrix(p), (*shape, 2, 2))
    return SecondOrder(m, d, s, lin.model.dofs, lin.model.name)


def two_roller_system(lin: NipLinearisation, dampings: np.ndarray) -> SecondOrder:
    """A two-roller model with bearing dampings ``dampings[..., i]`` on ``x1, y1, x2, y2`` (N s/m)."""
    d_b = np.asarray(dampings, float)
    shape = d_b.shape[:-1]
    n = len(lin.model.dofs)
    d = np.broadcast_to(lin.nip_damping, (*shape, n, n)) + d_b[..., :, None] * np.eye(n)
    s = np.broadcast_to(lin.system.stiffness, (*shape, n, n))
    m = np.broadcast_to(lin.system.M, (*shape, n, n))
    return SecondOrder(m, d, s, lin.model.dofs, lin.model.name)


def damping_distribution_search(
    lin: NipLinearisation, samples: int, seed: int, high: float, low: float, zero_fraction: float
) -> np.ndarray:
    """Seeded bearing dampings ``(samples, 4)``: log-uniform in ``[low, high]``, each zero with ``zero_fraction``."""
    rng = np.random.default_rng(seed)
    n = len(lin.model.dofs)
    d = np.exp(rng.uniform(math.log(low), math.log(high), (samples, n)))
    d[rng.uniform(size=(samples, n)) < zero_fraction] = 0.0
    return d


# -- premises -----------------------------------------------------------------------------------


def premise_check(model: NipModel, p: Parameters, frequencies_hz: np.ndarray | None = None) -> tuple[tuple[str, ...], np.ndarray]:
    """The model's applicable premises and their margins at ``p`` (:mod:`calstudy.physics.premises`);
    ``frequencies_hz``: the judged modes (a point's least stable one)."""
    from calstudy.physics import premises as pm

    checks = pm.premises(model, p, frequencies_hz=frequencies_hz)
    names = tuple(n for n in pm.applicable_premises(model) if n in checks)
    margins = [np.broadcast_to(np.asarray(checks[n].margin, float), p.shape) for n in names]
    return names, np.stack(margins, -1) if margins else np.zeros((*p.shape, 0))


# -- nonlinear confirmation ---------------------------------------------------------------------


class _WithExtraDamping(EquationsOfMotion):
    """The nonlinear equations of motion with an extra (full) bearing damping matrix ``D_extra``."""

    def __init__(self, model: NipModel, p: Parameters, extra: np.ndarray) -> None:
        super().__init__(model, p)
        self.extra = np.asarray(extra, float)

    def forces(self, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
        return super().forces(q, qdot) - qdot @ self.extra.T


def confirm_by_simulation(
    model: NipModel,
    p: Parameters,
    extra_damping: np.ndarray,
    *,
    amplitude_ratio: float = 1e-3,
    periods: float = 40.0,
    steps_per_period: int = 40,
) -> dict[str, Any]:
    """σ of the least stable mode from a nonlinear simulation against the linear σ.

    ``p`` holds the model's own (diagonal) bearing matrices; ``extra_damping`` (``(n, n)``, N s/m)
    is added to them in both the linearisation and the nonlinear right-hand side. The run starts
    along the mode with ``max |q(0)| = amplitude_ratio (h1 - h0)`` and is fitted (modal
    coordinate, :func:`calstudy.numerics.modal_fit.fit_modal_signal`).
    """
    lin = linearize(model, p)
    system = LinearSystem(lin.model, lin.dofs, lin.M, lin.D + extra_damping, lin.K, lin.N, lin.jacobian_error, p)
    eig = eigenanalysis(system)
    n = len(model.dofs)
    mode = int(np.argmax(eig.growth_rate[:n]))
    omega = float(abs(eig.eigenvalues[mode].imag))
    h = min(2 * math.pi / (steps_per_period * omega), 0.5 / float(np.max(np.abs(eig.eigenvalues))))
    steps = math.ceil(periods * 2 * math.pi / omega / h)
    shape = np.real(eig.right[:, mode])
    z0 = amplitude_ratio * float(p.h1 - p.h0) * shape / np.max(np.abs(shape[:n]))
    rhs = _WithExtraDamping(model, p, extra_damping)
    z = integrate_fixed_step(rhs, z0[None, :], np.array([h]), steps, label=f"{model.name}: damping paradox")[:, 0, :]
    t = np.arange(z.shape[0]) * h
    eta = modal_coordinate(eig, mode, z[:, :n], z[:, n:])
    fit = fit_modal_signal(t, eta)
    return {
        "growth_rate_linear": float(eig.growth_rate[mode]),
        "frequency_linear_hz": float(eig.frequency_hz[mode]),
        "growth_rate_nonlinear": fit.growth_rate,
        "growth_rate_nonlinear_uncertainty": fit.growth_rate_uncertainty,
        "time_step": h,
        "duration": float(t[-1]),
    }


def as_floats(values: Mapping[str, Any] | Sequence[float]) -> Any:
    """Plain floats (for attributes)."""
    if isinstance(values, Mapping):
        return {k: float(v) for k, v in values.items()}
    return [float(v) for v in values]


# -- the study: one dataset per case --------------------------------------------------------------

#: Dimensions of the bearing-damping axis of the two-roller search.
_BEARINGS = ("x1", "y1", "x2", "y2")


def _axis(top: float, num: int, decades: float) -> np.ndarray:
    """``0`` then ``num - 1`` log-spaced values from ``top · 10^-decades`` to ``top``."""
    return np.concatenate([[0.0], np.geomspace(top * 10.0**-decades, top, num - 1)])


#: The bracketing grid of :func:`_nearest_root`: ``|δ|`` from 1e-9 to 1.
_ROOT_GRID = np.geomspace(1e-9, 1.0, 181)


def _nearest_root(sigma: Callable[[float], float], side: float, scanned: np.ndarray | None = None) -> float:
    """``|δ|`` of the sign change of ``sigma`` nearest to ``δ = 0`` on one side (NaN: stable at 0 or none up to 1).

    Brackets on ``±geomspace(1e-9, 1)`` (:data:`_ROOT_GRID`) first, so that a farther root (e.g. at
    ``k_x → 0``) is not taken. ``scanned``: ``sigma`` at ``0`` and at ``side · _ROOT_GRID`` evaluated
    beforehand as one batch (each point's eigenproblem is solved alone either way: the same values as
    point by point); without it the grid is walked point by point up to the first ``sigma <= 0``.
    """
    if scanned is None:
        if not sigma(0.0) > 0:
            return math.nan
        prev = 0.0
        for x in _ROOT_GRID:
            if sigma(side * x) <= 0:
                return abs(stability_boundary(sigma, side * prev, side * x))
            prev = x
        return math.nan
    if not scanned[0] > 0:
        return math.nan
    hits = np.flatnonzero(scanned[1:] <= 0)
    if not hits.size:
        return math.nan
    k = int(hits[0])
    prev = float(_ROOT_GRID[k - 1]) if k else 0.0
    return abs(stability_boundary(sigma, side * prev, side * float(_ROOT_GRID[k])))


def damping_study(
    case: str,
    model: NipModel | None,
    overrides: Mapping[str, Any],
    *,
    damping_max: float,
    num: int,
    decades: float,
    detuning_max: float,
    detuning_num: int,
    angle: float,
    samples: int,
    seed: int,
    zero_fraction: float,
    simulate: bool = True,
) -> Any:
    """The dataset (kind ``damping``) of one case: a single-roller model, a two-roller model or ``model=None`` (Ziegler).

    Parameters
    ----------
    case
        Case name (stored as the ``case`` attribute).
    model, overrides
        The nip model and its base parameters; ``None``: Ziegler's pendulum.
    damping_max, num, decades
        Damping axes: 0 and ``num - 1`` log-spaced values up to ``damping_max`` (N s/m; for Ziegler in
        units ``l √(k m)`` it is taken relative to d0, i.e. ``damping_max / d0``) over ``decades``.
    detuning_max, detuning_num
        Detuning axis ``δ ∈ [-detuning_max, detuning_max]`` (odd ``detuning_num`` includes ``δ = 0``).
    angle
        Inclination of the inclined dashpot from x (rad).
    samples, seed, zero_fraction
        The two-roller damping-distribution search (:func:`damping_distribution_search`).
    simulate
        Confirm the least stable point of the inclined map by a nonlinear simulation.
    """
    from calstudy.data.schema import build_dataset

    data: dict[str, Any] = {}
    coords: dict[str, Any] = {}
    attrs: dict[str, Any] = {"case": case}
    d_axis = _axis(damping_max, num, decades)
    if model is None:
        c_axis = d_axis / TABLE1_DAMPING
        load = np.linspace(0.0, 3.0, 4 * num + 1)
        sigma, tol = growth_rate_map(lambda load, c: ziegler_pendulum(load, c), load=load, c=c_axis)
        crit = [
            stability_boundary(
                lambda x, c=c: float(ziegler_pendulum(np.array(x), np.array(c)).max_growth_rate()[0]) - (1e-9 if c == 0 else 0.0),
                0.5,
                3.0,
            )
            for c in c_axis
        ]
        coords.update(load=load, joint_damping=c_axis)
        data.update(
            growth_rate_ziegler=sigma,
            critical_load=np.asarray(crit),
            undamped_critical_load=crit[0],
            undamped_critical_load_reference=ZIEGLER_UNDAMPED_LOAD,
            damped_limit_critical_load=hurwitz_limit_load(),
            damped_limit_critical_load_reference=ZIEGLER_DAMPED_LIMIT,
        )
        return build_dataset("damping", data, coords, attrs)
    p = model.parameters(dict(overrides))
    attrs.update(model=model.name, parameters=p.as_floats(), regime=model.regime(p))
    lin = nip_linearisation(model, p)
    # premises where the instability is: at the coincidence for the single-roller models, else at p
    at = model.parameters({**dict(overrides), "kx": coincidence_stiffness(model, p, lin.system)}) if len(model.dofs) == 2 else p
    eig0 = eigenanalysis(linearize(model, at) if at is not p else lin.system)
    names, margins = premise_check(model, at, least_stable_frequency_hz(eig0.eigenvalues[: len(model.dofs)])[None])
    coords["premise"] = np.array(names, dtype=str)
    data["premise_margin"] = margins
    data["valid"] = np.int8(bool(np.all(margins > 0))) if len(names) else np.int8(-1)
    if len(model.dofs) == 2:
        kc = coincidence_stiffness(model, p, lin.system)
        det = np.linspace(-detuning_max, detuning_max, detuning_num)
        s_eq, _ = growth_rate_map(lambda detuning, d: single_roller_system(lin, detuning, dx=d, dy=d), detuning=det, d=d_axis)
        s_un, _ = growth_rate_map(lambda dx, dy: single_roller_system(lin, 0.0, dx=dx, dy=dy), dx=d_axis, dy=d_axis)
        d_ref = TABLE1_DAMPING
        s_in, _ = growth_rate_map(
            lambda detuning, c: single_roller_system(lin, detuning, dx=d_ref, dy=d_ref, inclined=c, angle=angle),
            detuning=det,
            c=d_axis,
        )
        # the bracketing scans of every damping and both sides as one batch: (damping, side, 0 then the grid)
        sides = np.array([+1.0, -1.0])
        scan_det = np.concatenate([np.zeros((2, 1)), sides[:, None] * _ROOT_GRID], axis=1)
        scanned, _ = single_roller_system(lin, scan_det[None, :, :], d_ref, d_ref, d_axis[:, None, None], angle).max_growth_rate()
        low, high = [], []
        for c, scan_c in zip(d_axis, scanned, strict=True):

            def sigma(x: float, c: float = c) -> float:
                return float(single_roller_system(lin, np.array(x), d_ref, d_ref, np.array(c), angle).max_growth_rate()[0])

            high.append(_nearest_root(sigma, +1.0, scan_c[0]))
            low.append(_nearest_root(sigma, -1.0, scan_c[1]))
        width = 0.5 * (np.asarray(low) + np.asarray(high))
        # the wedge's law: above the onset (first interval dropped), well below the diagonal damping d0
        finite = np.flatnonzero(np.isfinite(width) & (d_axis <= 0.1 * d_ref))
        exponent, prefactor = fit_power_law(d_axis[finite[1:]], width[finite[1:]])
        coords.update(detuning=det, damping=d_axis, damping_x=d_axis, damping_y=d_axis, inclined_damping=d_axis)
        data.update(
            growth_rate_equal=s_eq,
            growth_rate_unequal=s_un,
            growth_rate_inclined=s_in,
            boundary_detuning_low=-np.asarray(low),
            boundary_detuning_high=np.asarray(high),
            coincidence_kx=kc,
            default_detuning=float(p.kx) / kc - 1.0,
            max_growth_rate_diagonal=float(max(s_eq.max(), s_un.max())),
            nip_damping_xx=float(lin.nip_damping[0, 0]),
            nip_lower_coupling=float(np.max(np.abs([lin.nip_stiffness[1, 0], lin.nip_damping[1, 0], lin.nip_damping[0, 1]]))),
            boundary_exponent=exponent,
            boundary_prefactor=prefactor,
            inclination=angle,
        )
        s_default, _ = single_roller_system(lin, float(p.kx) / kc - 1.0, d_ref, d_ref, d_ref, angle).max_growth_rate()
        data["growth_rate_inclined_default"] = float(s_default)
        if simulate:
            c = d_ref
            n = np.array([math.cos(angle), math.sin(angle)])
            extra = np.diag([d_ref, d_ref]) + c * np.outer(n, n)
            point = model.parameters({**dict(overrides), "kx": kc})
            conf = confirm_by_simulation(model, point, extra)
            data.update(
                {k: conf[k] for k in ("growth_rate_linear", "growth_rate_nonlinear", "growth_rate_nonlinear_uncertainty")}
            )
            data["simulated_inclined_damping"] = c
        return build_dataset("damping", data, coords, attrs)
    d_s = damping_distribution_search(lin, samples, seed, damping_max, damping_max * 10.0**-decades, zero_fraction)
    sigma, tol = two_roller_system(lin, d_s).max_growth_rate()
    single = np.zeros((len(_BEARINGS), num, len(_BEARINGS)))
    for i in range(len(_BEARINGS)):
        single[i, :, i] = d_axis
    s_single, _ = two_roller_system(lin, single).max_growth_rate()
    best = int(np.argmax(sigma))
    s_table1, _ = two_roller_system(lin, np.full(len(_BEARINGS), TABLE1_DAMPING)).max_growth_rate()
    coords.update(sample=np.arange(samples), bearing=np.array(_BEARINGS, dtype=str), damping=d_axis)
    data.update(
        sampled_damping=d_s,
        growth_rate_sample=sigma,
        growth_rate_sample_tolerance=tol,
        growth_rate_single=s_single,
        least_stable_damping=d_s[best],
        max_growth_rate_found=float(sigma[best]),
        unstable_samples=int(np.sum(sigma > tol)),
        growth_rate_table1=float(s_table1),
    )
    attrs["seed"] = seed
    return build_dataset("damping", data, coords, attrs)
