"""Compiled nip forces of the four faithful models: the numpy route's twin, state by state.

The nip forces ``Q(q, q̇)`` of :mod:`calstudy.physics.models` are written with numpy over whole
batches (:mod:`calstudy.physics.geometry`, :mod:`calstudy.physics.nip`): fast for hundreds of
states, but one state per call pays numpy's per-operation overhead some hundred times. This
module evaluates the very same formulas — the same geometry (Eqs. (2), (4), (12), (16)), the same
sticking conditions (Eqs. (5), (18)), the same Gauss–Legendre pieces and integrands (Eqs. (7),
(19)–(21), (27)–(28)), the same assembly into generalised forces — one state at a time in a loop
compiled by numba, so that a single state costs about what one numpy operation does.

Scope and switch
----------------
This module knows the models by name only and imports nothing of :mod:`calstudy.physics.models`.
Whether a model takes its compiled route is the model's decision,
:meth:`calstudy.physics.models.NipModel.takes_compiled_route` (the faithful classes themselves,
``type(model) is TwoRoller``, never a subclass or wrapper, without ``variants``, and only while
:func:`enabled`: environment variable ``CALSTUDY_KERNELS=0`` or :func:`use_kernels` switch it
off); ``NipModel.nip_forces`` and :func:`calstudy.physics.models.first_order_kernel` ask it,
then call :func:`compiled_nip_forces` or build a :class:`FirstOrderKernel`. The numpy route
stays the reference: ``tests/physics/test_kernels.py`` checks that both agree to 1e-12 (relative
to the state's largest force) over lift-off, sticking points inside the nip and at its ends,
for all four models.

Compilation
-----------
numba is imported and the kernels compiled on the first call only, with ``cache=True``
(numba's on-disk cache, next to this file or in the user's cache directory when that is not
writable), so a process that never evaluates a faithful model's forces pays nothing and a
later one loads the machine code instead of compiling it (``docs/kernels.md`` gives the
measured costs and the command). ``error_model="numpy"`` (a division by zero gives ``inf`` or
``nan`` as in numpy, no exception) and no ``fastmath``: IEEE arithmetic, operation for
operation as the numpy route writes it.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np

from calstudy.physics.parameters import Parameters
from calstudy.physics.quadrature import reference_rule

__all__ = [
    "ENV_VAR",
    "PARAMETER_KEYS",
    "FirstOrderKernel",
    "compiled_nip_forces",
    "enabled",
    "use_kernels",
    "warm_up",
]

#: ``CALSTUDY_KERNELS=0`` (or ``off``, ``no``, ``false``, ``numpy``) keeps every model on the numpy route.
ENV_VAR = "CALSTUDY_KERNELS"
_OFF = frozenset({"0", "off", "no", "false", "numpy"})

#: Parameters each kernel reads, in the order of its parameter vector.
PARAMETER_KEYS: dict[str, tuple[str, ...]] = {
    "single-slip": ("r", "h0", "h1", "kby", "mu", "v", "slip"),
    "two-roller": ("r1", "r2", "h0", "h1", "kby", "mu", "v", "slip1", "slip2"),
    "single-stick": ("r", "h0", "h1", "kby", "kbx", "v", "slip"),
    "two-roller-stick": ("r1", "r2", "h0", "h1", "kby", "kbx", "v", "slip1", "slip2"),
}
_DOFS = {"single-slip": 2, "two-roller": 4, "single-stick": 2, "two-roller-stick": 4}
#: The sticking models' forces do not depend on q̇ (the numpy route broadcasts over q only).
_USES_QDOT = {"single-slip": True, "two-roller": True, "single-stick": False, "two-roller-stick": False}

_switch: list[bool] = [os.environ.get(ENV_VAR, "1").strip().lower() not in _OFF]


def enabled() -> bool:
    """Whether the faithful models' nip forces take the compiled route (see :func:`use_kernels`)."""
    return _switch[0]


@contextmanager
def use_kernels(on: bool) -> Iterator[None]:
    """Switch the compiled route on or off inside a ``with`` block (tests compare both routes).

    Examples
    --------
    >>> with use_kernels(False):
    ...     enabled()
    False
    """
    before = _switch[0]
    _switch[0] = bool(on)
    try:
        yield
    finally:
        _switch[0] = before


# -- the kernels: plain Python, compiled by numba on first use (_build) -------------------------
# Every expression follows the numpy route's order of operations (geometry.py, nip.py, models.py).


def _sticking_point(c: float, r: float, s_hat: float) -> float:
    """:func:`calstudy.physics.nip.sticking_point` for one roller and one state."""
    ratio = s_hat / r
    cos_hat = math.sqrt(max(1.0 - ratio * ratio, 0.0))
    if c >= 1.0:
        return 0.0
    if c <= cos_hat:
        return s_hat
    return min(r * math.sqrt(max(1.0 - c * c, 0.0)), s_hat)


def _slip_ratio(s: float, root: float, mu_signed: float) -> float:
    """:func:`calstudy.physics.nip.slip_tangent_ratio` (Eqs. (6), (19)), ``µ`` times the sign.

    With ``sin β = s/r`` and ``cos β = sqrt(r² - s²)/r`` the radius cancels:
    ``(s - µ± root)/(root + µ± s)``, one division instead of three (rounding differs from
    the numpy route's by a few ulp).
    """
    return (s - mu_signed * root) / (root + mu_signed * s)


def _beta_minus_sin(beta: float) -> float:
    """``β - sin β`` as in :mod:`calstudy.physics.nip` (Taylor series below 0.1 rad)."""
    b2 = beta * beta
    if abs(beta) < 0.1:
        return beta * b2 / 6.0 * (1.0 - b2 / 20.0 * (1.0 - b2 / 42.0 * (1.0 - b2 / 72.0 * (1.0 - b2 / 110.0))))
    return beta - math.sin(beta)


def _two_roller_geometry(r1: float, r2: float, h0: float, h1: float, q: np.ndarray) -> tuple[float, float, float, float]:
    """:func:`calstudy.physics.geometry.two_roller_nip` (Eqs. (12), (16)): compression, ``s_hat``, ``sin α0``, ``cos α0``."""
    dx = q[0] - q[2]
    length = r1 + r2 + h0 + q[1] + q[3]
    distance = math.hypot(dx, length)
    h_min = h0 + (q[1] + q[3]) + dx * dx / (distance + length)
    delta = h1 - h_min
    d = max(delta, 0.0)
    depth1 = d * (2.0 * r2 - d) / (2.0 * (distance - h1))
    s_hat = math.sqrt(max(depth1 * (2.0 * r1 - depth1), 0.0))
    return delta, s_hat, -dx / distance, length / distance


def _stick_face(
    kby: float, kbx: float, r: float, r_other: float, comp: float, s_hat: float, v: float, spin: float, rule: np.ndarray
) -> tuple[float, float]:
    """:func:`calstudy.physics.nip.stick_face_force` (Eqs. (26)–(28)); ``r_other <= 0``: flat paper (Sec. 4)."""
    half = 0.5 * (s_hat - 0.0)
    beta_hat = math.asin(s_hat / r)
    lead = v / spin - r
    normal = 0.0
    shear = 0.0
    for j in range(rule.shape[1]):
        s = 0.0 + half * rule[0, j]
        w = half * rule[1, j]
        s2 = s * s
        depth = s2 / (r + math.sqrt(r * r - s2))
        if r_other > 0.0:
            depth = depth + s2 / (r_other + math.sqrt(r_other * r_other - s2))
        normal += w * (kby * max(comp - depth, 0.0))
        beta = math.asin(s / r)
        shear += w * (lead * (beta_hat - beta) + r * (_beta_minus_sin(beta_hat) - _beta_minus_sin(beta)))
    tangential = kbx * shear
    return normal, (tangential if comp > 0.0 else 0.0)


def _single_slip(pr: np.ndarray, qi: np.ndarray, qdi: np.ndarray, rule: np.ndarray, out: np.ndarray) -> None:
    """``[T, P]`` of :class:`calstudy.physics.models.SingleSlip` (Eqs. (1)–(7)) at one state, into ``out``."""
    r, h0, h1, kby, mu, v, slip = pr[0], pr[1], pr[2], pr[3], pr[4], pr[5], pr[6]
    delta = h1 - (h0 + qi[1])  # Eq. (2)
    d = max(delta, 0.0)
    s_hat = math.sqrt(d * (2.0 * r - d))  # Eq. (4)
    spin = (1.0 + slip) * v / r
    s_st = _sticking_point((v - qdi[0]) / (spin * r), r, s_hat)  # Eq. (5)
    normal = 0.0
    tangential = 0.0
    for piece in range(2):  # active [0, s_st] (upper signs), passive [s_st, s_hat]
        lo = 0.0 if piece == 0 else s_st
        hi = s_st if piece == 0 else s_hat
        mu_signed = mu if piece == 0 else -mu
        half = 0.5 * (hi - lo)
        for j in range(rule.shape[1]):
            s = lo + half * rule[0, j]
            s2 = s * s
            root = math.sqrt(r * r - s2)
            wl = half * rule[1, j] * (kby * max(delta - s2 / (r + root), 0.0))
            normal += wl
            tangential += wl * _slip_ratio(s, root, mu_signed)
    out[0] = tangential
    out[1] = normal


def _two_roller(pr: np.ndarray, qi: np.ndarray, qdi: np.ndarray, rule: np.ndarray, out: np.ndarray) -> None:
    """Generalised nip forces of :class:`calstudy.physics.models.TwoRoller` (Eqs. (12)–(21)) at one state."""
    r1, r2, h0, h1, kby, mu, v, slip1, slip2 = pr[0], pr[1], pr[2], pr[3], pr[4], pr[5], pr[6], pr[7], pr[8]
    comp, s_hat, sa, ca = _two_roller_geometry(r1, r2, h0, h1, qi)
    spin1 = (1.0 + slip1) * v / r1
    spin2 = (1.0 + slip2) * v / r2
    # Eq. (18) for each roller, y2 pointing down
    st1 = _sticking_point((v - qdi[0] * ca - qdi[1] * sa) / (spin1 * r1), r1, s_hat)
    st2 = _sticking_point((v - qdi[2] * ca + qdi[3] * sa) / (spin2 * r2), r2, s_hat)
    a = min(st1, st2)
    b = max(st1, st2)
    first_drives = st1 >= st2
    normal = 0.0
    t1 = 0.0
    t2 = 0.0
    for piece in range(3):  # [0, a] both drive, [a, b] the farther sticking point drives, [b, s_hat] both driven
        if piece == 0:
            lo, hi, sign1, sign2 = 0.0, a, 1.0, 1.0
        elif piece == 1:
            lo, hi = a, b
            sign1 = 1.0 if first_drives else -1.0
            sign2 = -1.0 if first_drives else 1.0
        else:
            lo, hi, sign1, sign2 = b, s_hat, -1.0, -1.0
        half = 0.5 * (hi - lo)
        for j in range(rule.shape[1]):
            s = lo + half * rule[0, j]
            s2 = s * s
            root1 = math.sqrt(r1 * r1 - s2)
            root2 = math.sqrt(r2 * r2 - s2)
            wl = half * rule[1, j] * (kby * max(comp - s2 / (r1 + root1) - s2 / (r2 + root2), 0.0))
            normal += wl
            t1 += wl * _slip_ratio(s, root1, mu * sign1)
            t2 += wl * _slip_ratio(s, root2, mu * sign2)
    _assemble_two(out, normal, t1, t2, sa)


def _assemble_two(out: np.ndarray, normal: float, t1: float, t2: float, sa: float) -> None:
    """``F1 = P n + T1 t``, ``F2 = -P n + T2 t`` as generalised forces (``_TwoRollers._generalized``)."""
    ca = math.sqrt(1.0 - sa * sa)
    out[0] = -normal * sa + t1 * ca
    out[1] = normal * ca + t1 * sa
    out[2] = normal * sa + t2 * ca
    out[3] = normal * ca - t2 * sa


def _single_stick(pr: np.ndarray, qi: np.ndarray, qdi: np.ndarray, rule: np.ndarray, out: np.ndarray) -> None:
    """``[T, P]`` of :class:`calstudy.physics.models.SingleStick` (Eqs. (24)–(28)) at one state."""
    r, h0, h1, kby, kbx, v, slip = pr[0], pr[1], pr[2], pr[3], pr[4], pr[5], pr[6]
    delta = h1 - (h0 + qi[1])
    d = max(delta, 0.0)
    s_hat = math.sqrt(d * (2.0 * r - d))
    normal, tangential = _stick_face(kby, kbx, r, -1.0, delta, s_hat, v, (1.0 + slip) * v / r, rule)
    out[0] = tangential
    out[1] = normal


def _two_roller_stick(pr: np.ndarray, qi: np.ndarray, qdi: np.ndarray, rule: np.ndarray, out: np.ndarray) -> None:
    """Generalised nip forces of :class:`calstudy.physics.models.TwoRollerStick` at one state."""
    r1, r2, h0, h1, kby, kbx, v, slip1, slip2 = pr[0], pr[1], pr[2], pr[3], pr[4], pr[5], pr[6], pr[7], pr[8]
    comp, s_hat, sa, _ = _two_roller_geometry(r1, r2, h0, h1, qi)
    normal, t1 = _stick_face(kby, kbx, r1, r2, comp, s_hat, v, (1.0 + slip1) * v / r1, rule)
    _, t2 = _stick_face(kby, kbx, r2, r1, comp, s_hat, v, (1.0 + slip2) * v / r2, rule)
    _assemble_two(out, normal, t1, t2, sa)


def _state_forces(model: int, pr: np.ndarray, qi: np.ndarray, qdi: np.ndarray, rule: np.ndarray, out: np.ndarray) -> None:
    if model == 0:
        _single_slip(pr, qi, qdi, rule, out)
    elif model == 1:
        _two_roller(pr, qi, qdi, rule, out)
    elif model == 2:
        _single_stick(pr, qi, qdi, rule, out)
    else:
        _two_roller_stick(pr, qi, qdi, rule, out)


def _nip_forces(model: int, params: np.ndarray, q: np.ndarray, qdot: np.ndarray, rule: np.ndarray) -> np.ndarray:
    """``Q`` for each row; ``params``, ``q``, ``qdot`` have one row per state or a single row for all."""
    n_rows = max(params.shape[0], q.shape[0], qdot.shape[0])
    out = np.empty((n_rows, q.shape[1]))
    for i in range(n_rows):
        pr = params[i if params.shape[0] > 1 else 0]
        qi = q[i if q.shape[0] > 1 else 0]
        qdi = qdot[i if qdot.shape[0] > 1 else 0]
        _state_forces(model, pr, qi, qdi, rule, out[i])
    return out


def _first_order(model: int, params: np.ndarray, z: np.ndarray, bearing: np.ndarray, rule: np.ndarray) -> np.ndarray:
    """``ż = [q̇, (F_0 + Q - K_b q - D_b q̇)/M]`` for each row of ``z``, in the order of
    :class:`calstudy.numerics.integrator.EquationsOfMotion`; ``bearing`` is ``(4, rows or 1, n)``:
    ``F_0``, the diagonals of ``K_b``, ``D_b`` and ``M``."""
    n = z.shape[1] // 2
    out = np.empty_like(z)
    force = np.empty(n)
    for i in range(z.shape[0]):
        pr = params[i if params.shape[0] > 1 else 0]
        b = i if bearing.shape[1] > 1 else 0
        _state_forces(model, pr, z[i, :n], z[i, n:], rule, force)
        for k in range(n):
            qdk = z[i, n + k]
            out[i, k] = qdk
            out[i, n + k] = (bearing[0, b, k] + force[k] - bearing[1, b, k] * z[i, k] - bearing[2, b, k] * qdk) / bearing[3, b, k]
    return out


_HELPERS = (
    "_sticking_point",
    "_slip_ratio",
    "_beta_minus_sin",
    "_two_roller_geometry",
    "_stick_face",
    "_assemble_two",
    "_single_slip",
    "_two_roller",
    "_single_stick",
    "_two_roller_stick",
    "_state_forces",
)
_MODEL_IDS = {"single-slip": 0, "two-roller": 1, "single-stick": 2, "two-roller-stick": 3}
_compiled: dict[str, Any] = {}


def _build() -> None:
    """Compile the kernels (numba imported here, on first use): helpers first, so the kernels call machine code.

    One signature per kernel: C-contiguous parameter rows and rule, any layout for the states
    (the integrator passes column slices of its state array), so no call compiles anew.
    """
    import numba

    options = {"cache": True, "error_model": "numpy", "nogil": True}
    module = globals()
    for name in _HELPERS:
        if not hasattr(module[name], "py_func"):  # not compiled yet
            module[name] = numba.njit(**options)(module[name])
    c2, a2, c3 = numba.float64[:, ::1], numba.float64[:, :], numba.float64[:, :, ::1]
    _compiled["nip_forces"] = numba.njit(c2(numba.int64, c2, a2, a2, c2), **options)(_nip_forces)
    _compiled["first_order"] = numba.njit(c2(numba.int64, c2, c2, c3, c2), **options)(_first_order)


_rules: dict[tuple[str, int], np.ndarray] = {}


def _rule(name: str, nodes: int) -> np.ndarray:
    """``[x + 1, w]`` of the Gauss–Legendre rule on [-1, 1] the model integrates with, shape ``(2, m)``.

    ``m = nodes`` per piece for the slip models, ``2 nodes`` over the whole nip for the sticking models.
    """
    rule = _rules.get((name, nodes))
    if rule is None:
        x, w = reference_rule(2 * nodes if name in ("single-stick", "two-roller-stick") else nodes)
        rule = _rules[name, nodes] = np.ascontiguousarray(np.stack([x + 1.0, w]))
    return rule


_point_rows: dict[tuple[str, int], tuple[Parameters, np.ndarray]] = {}


def _point_row(name: str, p: Parameters) -> np.ndarray:
    """The parameter vector ``(1, k)`` of one parameter point, cached by the identity of ``p``."""
    hit = _point_rows.get((name, id(p)))
    if hit is not None and hit[0] is p:
        return hit[1]
    row = np.array([[float(p[k]) for k in PARAMETER_KEYS[name]]])
    if len(_point_rows) >= 64:
        _point_rows.clear()
    _point_rows[name, id(p)] = (p, row)  # holds p, so its id is not reused while cached
    return row


def _parameter_rows(name: str, p: Parameters, shape: tuple[int, ...]) -> np.ndarray:
    """One parameter vector per state, ``(prod(shape), k)``, the parameters aligned as ``NipModel._align`` does."""
    keys = PARAMETER_KEYS[name]
    extra = len(shape) - len(p.shape)
    aligned = p.shape + (1,) * extra if extra > 0 else p.shape
    rows = np.empty((*shape, len(keys)))
    for j, key in enumerate(keys):
        value = np.asarray(p[key], dtype=float)
        rows[..., j] = np.reshape(value, aligned) if value.ndim else value
    return rows.reshape(-1, len(keys))


def _state_rows(x: np.ndarray, shape: tuple[int, ...], n: int) -> np.ndarray:
    if x.shape[:-1] == shape or x.size == n:
        return x.reshape(-1, n)
    return np.broadcast_to(x, (*shape, n)).reshape(-1, n)


def _kernel(which: str) -> Any:
    kernel = _compiled.get(which)
    if kernel is None:
        _build()
        kernel = _compiled[which]
    return kernel


def compiled_nip_forces(name: str, p: Parameters, q: np.ndarray, qdot: np.ndarray, nodes: int) -> np.ndarray | None:
    """Generalised nip forces ``Q(q, q̇)`` of the faithful model ``name`` through its compiled kernel.

    The same contract as :meth:`calstudy.physics.models.NipModel.nip_forces` (``q``, ``qdot``
    float arrays with the degrees of freedom last, leading axes broadcast against the
    parameters' shape, parameters first). Returns ``None`` where the kernel does not apply
    (a last axis that is not the model's degrees of freedom, an empty batch): the caller then
    takes the numpy route, which raises its own errors.
    """
    kernel = _kernel("nip_forces")
    n = _DOFS[name]
    # the kernels have explicit writable C-array signatures: copy read-only or strided input only
    q = q if q.flags.writeable and q.flags.c_contiguous else np.array(q, dtype=float, order="C")
    qdot = qdot if qdot.flags.writeable and qdot.flags.c_contiguous else np.array(qdot, dtype=float, order="C")
    if not p.shape and q.shape == qdot.shape:  # one parameter point, states as the integrator passes them
        if q.ndim == 2 and q.shape[1] == n and q.shape[0]:
            return kernel(_MODEL_IDS[name], _point_row(name, p), q, qdot, _rule(name, nodes))
        if q.ndim == 1 and q.shape[0] == n:
            return kernel(_MODEL_IDS[name], _point_row(name, p), q[None], qdot[None], _rule(name, nodes))[0]
    if q.ndim == 0 or qdot.ndim == 0 or q.shape[-1] != n or qdot.shape[-1] != n or q.size == 0 or qdot.size == 0:
        return None
    uses_qdot = _USES_QDOT[name]
    states = np.broadcast_shapes(q.shape[:-1], qdot.shape[:-1]) if uses_qdot else q.shape[:-1]
    extra = len(states) - len(p.shape)
    shape = np.broadcast_shapes(p.shape + (1,) * extra if extra > 0 else p.shape, states)
    params = _point_row(name, p) if not p.shape else _parameter_rows(name, p, shape)
    rows_q = _state_rows(q, shape, n)
    rows_qdot = _state_rows(qdot, shape, n) if uses_qdot else rows_q
    return kernel(_MODEL_IDS[name], params, rows_q, rows_qdot, _rule(name, nodes)).reshape((*shape, n))


class FirstOrderKernel:
    """``ż = [q̇, M⁻¹ (F_0 + Q(q, q̇) - D_b q̇ - K_b q)]`` in one compiled call (the integrator's hot loop).

    The same arithmetic, in the same order, as :class:`calstudy.numerics.integrator.EquationsOfMotion`
    on the compiled nip forces, without numpy's per-operation cost around them. Built by
    :func:`calstudy.physics.models.first_order_kernel`, which asks the model whether it may use it.

    Parameters
    ----------
    name
        A faithful model's name.
    p
        One parameter point, or a batch of shape ``(B,)`` (one per state row).
    prestress, stiffness, damping, mass
        ``F_0`` and the diagonals of ``K_b``, ``D_b``, ``M``: shape ``(n,)`` or ``(B, n)``.
    nodes
        Gauss–Legendre nodes per piece, as :meth:`calstudy.physics.models.NipModel.nip_forces`.
    """

    def __init__(
        self,
        name: str,
        p: Parameters,
        prestress: np.ndarray,
        stiffness: np.ndarray,
        damping: np.ndarray,
        mass: np.ndarray,
        nodes: int = 8,
    ) -> None:
        n = _DOFS[name]
        parts = [np.asarray(x, dtype=float) for x in (prestress, stiffness, damping, mass)]
        rows = max(x.reshape(-1, n).shape[0] for x in parts)
        self.model_id = _MODEL_IDS[name]
        self.n = n
        self.batch = p.shape[0] if p.shape else None
        self.params = _point_row(name, p) if not p.shape else _parameter_rows(name, p, p.shape)
        self.bearing = np.ascontiguousarray(np.stack([np.broadcast_to(x.reshape(-1, n), (rows, n)) for x in parts]))
        self.rule = _rule(name, nodes)
        self.kernel = _kernel("first_order")

    def __call__(self, z: np.ndarray) -> np.ndarray:
        """``ż`` for states ``z`` of shape ``(rows, 2n)`` (one row per batch member for a batch ``p``)."""
        z = np.ascontiguousarray(z, dtype=float)
        if z.ndim != 2 or z.shape[1] != 2 * self.n or (self.batch is not None and z.shape[0] != self.batch):
            raise ValueError(f"z has shape {z.shape}: needs (rows, {2 * self.n}) with one row per parameter point")
        return self.kernel(self.model_id, self.params, z, self.bearing, self.rule)


def warm_up() -> float:
    """Compile (or load from numba's cache) both kernels for all four models now; returns the seconds it took."""
    import time

    t0 = time.perf_counter()
    for name, keys in PARAMETER_KEYS.items():
        n = _DOFS[name]
        one = np.zeros((1, n))
        params = np.full((1, len(keys)), 0.1)
        _kernel("nip_forces")(_MODEL_IDS[name], params, one, one, _rule(name, 1))
        _kernel("first_order")(_MODEL_IDS[name], params, np.zeros((1, 2 * n)), np.ones((4, 1, n)), _rule(name, 1))
    return time.perf_counter() - t0
