"""The compiled nip forces (calstudy.physics.kernels) against the numpy route they replace.

Both routes evaluate the same formulas; the kernel rounds differently only where it cancels a
radius (one division instead of three in the slip law) and sums the quadrature in another order.
The comparison is relative to the state's largest force: ``|kernel - numpy| <= 1e-12 max|numpy|``
component by component (a component near zero, e.g. a tangential force whose active and passive
parts cancel, is compared at the state's force scale), and exactly ``0`` where the numpy route
gives ``0`` everywhere (lift-off).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from calstudy.numerics.integrator import EquationsOfMotion, integrate_fixed_step
from calstudy.physics import kernels
from calstudy.physics.geometry import single_nip, two_roller_nip
from calstudy.physics.models import MODELS, SingleSlip, TwoRoller, first_order_kernel, get_model

RTOL = 1e-12
SLIP_MODELS = ("single-slip", "two-roller")
STICK_MODELS = ("single-stick", "two-roller-stick")


def _numpy_route(model, p, q, qdot, nodes=8):
    with kernels.use_kernels(False):
        return model.nip_forces(p, q, qdot, nodes)


def _kernel_route(model, p, q, qdot, nodes=8):
    with kernels.use_kernels(True):
        return model.nip_forces(p, q, qdot, nodes)


def assert_same_forces(kernel: np.ndarray, reference: np.ndarray) -> None:
    """Equal to RTOL of each state's largest force; exactly equal where that force is 0."""
    assert kernel.shape == reference.shape
    assert np.all(np.isfinite(reference))
    scale = np.max(np.abs(reference), axis=-1, keepdims=True)
    excess = np.abs(kernel - reference) - RTOL * scale
    worst = np.unravel_index(np.argmax(excess), excess.shape)
    assert np.all(excess <= 0.0), f"kernel {kernel[worst]!r} vs numpy {reference[worst]!r} at {worst}"


# -- strategies -------------------------------------------------------------------------------


def _regime_slip(model, base, regime: str, fraction: float) -> float:
    """A slip ratio in one regime of each roller: driven, sticking point inside the nip, driving."""
    threshold = float(model.driving_threshold(base)[0])
    if regime == "driven":
        return -0.2 * fraction - 1e-6
    if regime == "inside":
        return threshold * (0.02 + 0.96 * fraction)
    return threshold * (1.02 + 100.0 * fraction)


@st.composite
def slip_case(draw, name: str):
    """Parameters and a batch of states of a slip model: contact and lift-off, every regime."""
    model = get_model(name)
    base = model.parameters()
    overrides = {"kby": float(base.kby) * draw(st.floats(0.3, 3.0)), "mu": draw(st.floats(0.0, 0.9))}
    for key in model.slip_keys:
        overrides[key] = _regime_slip(model, base, draw(st.sampled_from(["driven", "inside", "driving"])), draw(st.floats(0, 1)))
    p = model.parameters(**overrides)
    dq, dv = (float(x) for x in model.state_scales(p))
    n = len(model.dofs)
    rows = draw(st.integers(1, 6))
    unit = st.floats(-1.0, 1.0, allow_nan=False)
    q = np.array([[draw(unit) * dq * (0.5 if k % 2 == 0 else 1.2) for k in range(n)] for _ in range(rows)])
    qdot = np.array([[draw(unit) * dv * draw(st.sampled_from([1e-3, 0.3, 1.0, 3.0])) for _ in range(n)] for _ in range(rows)])
    return model, p, q, qdot


@st.composite
def stick_case(draw, name: str):
    """Parameters and a batch of states of a sticking model: contact and lift-off, slips either way."""
    model = get_model(name)
    base = model.parameters()
    overrides = {"kby": float(base.kby) * draw(st.floats(0.3, 3.0)), "kbx": float(base.kbx) * draw(st.floats(0.1, 3.0))}
    for key in model.slip_keys:
        overrides[key] = draw(st.floats(-0.05, 0.05))
    p = model.parameters(**overrides)
    dq, dv = (float(x) for x in model.state_scales(p))
    n = len(model.dofs)
    rows = draw(st.integers(1, 6))
    unit = st.floats(-1.0, 1.0, allow_nan=False)
    q = np.array([[draw(unit) * dq * (0.5 if k % 2 == 0 else 1.2) for k in range(n)] for _ in range(rows)])
    qdot = np.array([[draw(unit) * dv for _ in range(n)] for _ in range(rows)])
    return model, p, q, qdot


# -- equality over states ----------------------------------------------------------------------


@pytest.mark.parametrize("name", SLIP_MODELS)
@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_slip_models_equal_the_numpy_route(name: str, data) -> None:
    model, p, q, qdot = data.draw(slip_case(name))
    assert_same_forces(_kernel_route(model, p, q, qdot), _numpy_route(model, p, q, qdot))


@pytest.mark.parametrize("name", STICK_MODELS)
@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_stick_models_equal_the_numpy_route(name: str, data) -> None:
    model, p, q, qdot = data.draw(stick_case(name))
    assert_same_forces(_kernel_route(model, p, q, qdot), _numpy_route(model, p, q, qdot))


def _end_condition(where: str, cos_hat: float, ulps: int) -> float:
    """Right-hand side ``c`` of the sticking condition at a nip end, ``ulps`` steps of 1 away."""
    c = 1.0 if where == "exit" else cos_hat
    for _ in range(abs(ulps)):
        c = math.nextafter(c, math.inf if ulps > 0 else -math.inf)
    return c


@settings(max_examples=100, deadline=None)
@given(
    where=st.sampled_from(["exit", "entry"]),
    ulps=st.integers(-3, 3),
    y=st.floats(-20e-6, 40e-6),
    slip=st.sampled_from([-0.01, 1e-4, 0.01]),
)
def test_single_slip_sticking_point_at_the_nip_ends(where: str, ulps: int, y: float, slip: float) -> None:
    """Eq. (5) solved for ẋ so that the sticking point sits at the exit or the entry, to a few ulp either side."""
    model = get_model("single-slip")
    p = model.parameters(slip=slip)
    nip = single_nip(p.r, p.h0, p.h1, y)
    cos_hat = math.sqrt(max(1.0 - (float(nip.s_hat) / p.r) ** 2, 0.0))
    (spin,) = model.spins(p)
    xdot = float(p.v - _end_condition(where, cos_hat, ulps) * float(spin) * p.r)
    q, qdot = np.array([[0.0, y]]), np.array([[xdot, 0.0]])
    assert_same_forces(_kernel_route(model, p, q, qdot), _numpy_route(model, p, q, qdot))


@settings(max_examples=100, deadline=None)
@given(
    where1=st.sampled_from(["exit", "entry", "inside"]),
    where2=st.sampled_from(["exit", "entry", "inside", "same"]),
    ulps=st.integers(-3, 3),
    fraction=st.floats(0.0, 1.0),
    x=st.floats(-3e-5, 3e-5),
    y=st.floats(-2e-5, 4e-5),
)
def test_two_roller_sticking_points_at_the_ends_and_on_top_of_each_other(
    where1: str, where2: str, ulps: int, fraction: float, x: float, y: float
) -> None:
    """Eq. (18) solved for ẋ1, ẋ2: sticking points at the exit, the entry, inside, or both at one place."""
    model = get_model("two-roller")
    p = model.parameters()
    q = np.array([x, y, -x, 0.3 * y])
    nip = two_roller_nip(p.r1, p.r2, p.h0, p.h1, *q)
    s_hat, ca = float(nip.s_hat), float(nip.cos_alpha0)
    spins = [float(s) for s in model.spins(p)]
    qdot = np.zeros(4)
    s_inside = fraction * s_hat
    for k, (where, r) in enumerate(((where1, p.r1), (where2, p.r2))):
        cos_hat = math.sqrt(max(1.0 - (s_hat / r) ** 2, 0.0))
        if where in ("inside", "same"):
            c = math.sqrt(1.0 - (s_inside / r) ** 2)
        else:
            c = _end_condition(where, cos_hat, ulps)
        qdot[2 * k] = (p.v - c * spins[k] * r) / ca
    assert_same_forces(_kernel_route(model, p, q[None], qdot[None]), _numpy_route(model, p, q[None], qdot[None]))


@pytest.mark.parametrize("name", list(MODELS))
def test_lift_off_gives_exactly_zero_on_both_routes(name: str) -> None:
    model = get_model(name)
    p = model.parameters()
    n = len(model.dofs)
    q = np.zeros((3, n))
    q[:, 1] = float(p.h1 - p.h0) * np.array([1.0, 1.5, 10.0])  # the roller(s) pulled off the paper
    qdot = np.full((3, n), 1e-3)
    kernel = _kernel_route(model, p, q, qdot)
    assert np.all(kernel == 0.0)
    assert np.all(_numpy_route(model, p, q, qdot) == 0.0)


# -- the contract of nip_forces: shapes, broadcasting, nodes, prestress --------------------------


@pytest.mark.parametrize("name", list(MODELS))
def test_shapes_and_broadcasting_as_the_numpy_route(name: str) -> None:
    """One state (1-D), a parameter sweep with k states per point, q̇ broadcast against q."""
    model = get_model(name)
    n = len(model.dofs)
    rng = np.random.default_rng(7)
    p1 = model.parameters()
    dq, dv = (float(x) for x in model.state_scales(p1))
    one_q, one_qd = rng.normal(scale=0.2 * dq, size=n), rng.normal(scale=dv, size=n)
    assert_same_forces(_kernel_route(model, p1, one_q, one_qd), _numpy_route(model, p1, one_q, one_qd))
    sweep = model.parameters(kby=np.linspace(0.5, 2.0, 5) * float(p1.kby))
    q = rng.normal(scale=0.2 * dq, size=(5, 3, n))
    qdot = rng.normal(scale=dv, size=(5, 3, n))
    assert_same_forces(_kernel_route(model, sweep, q, qdot), _numpy_route(model, sweep, q, qdot))
    assert_same_forces(_kernel_route(model, sweep, q, qdot[:, :1]), _numpy_route(model, sweep, q, qdot[:, :1]))
    assert_same_forces(_kernel_route(model, sweep, q[:, 0], qdot[:, 0]), _numpy_route(model, sweep, q[:, 0], qdot[:, 0]))
    strided = np.concatenate([q, qdot], axis=-1)  # the integrator's views: not contiguous
    assert_same_forces(_kernel_route(model, sweep, strided[..., :n], strided[..., n:]), _numpy_route(model, sweep, q, qdot))


@pytest.mark.parametrize("name", list(MODELS))
@pytest.mark.parametrize("nodes", [2, 5, 20])
def test_other_quadrature_rules(name: str, nodes: int) -> None:
    model = get_model(name)
    p = model.parameters()
    dq, dv = (float(x) for x in model.state_scales(p))
    rng = np.random.default_rng(nodes)
    q = rng.normal(scale=0.2 * dq, size=(4, len(model.dofs)))
    qdot = rng.normal(scale=dv, size=q.shape)
    assert_same_forces(_kernel_route(model, p, q, qdot, nodes), _numpy_route(model, p, q, qdot, nodes))


@pytest.mark.parametrize("name", list(MODELS))
def test_prestress_and_generalized_forces(name: str) -> None:
    """``F_0 = -Q(0, 0)`` is the same on both routes, and the steady state stays one."""
    model = get_model(name)
    p = model.parameters()
    n = len(model.dofs)
    with kernels.use_kernels(False):
        f0_numpy = model.prestress(p)
    f0 = model.prestress(p)
    assert_same_forces(f0, f0_numpy)
    rest = model.generalized_forces(p, np.zeros(n), np.zeros(n))
    assert np.max(np.abs(rest)) <= 1e-12 * np.max(np.abs(f0))


# -- where the kernel is used --------------------------------------------------------------------


@pytest.fixture
def kernel_calls(monkeypatch):
    calls: list[str] = []
    original = kernels.compiled_nip_forces

    def counting(name, *args):
        calls.append(name)
        return original(name, *args)

    monkeypatch.setattr(kernels, "compiled_nip_forces", counting)
    return calls


def test_the_faithful_classes_take_the_kernel(kernel_calls) -> None:
    for name, model in MODELS.items():
        n = len(model.dofs)
        model.nip_forces(model.parameters(), np.zeros(n), np.zeros(n))
        assert kernel_calls[-1] == name


def test_subclasses_and_models_with_variants_keep_the_numpy_route(kernel_calls) -> None:
    class Changed(TwoRoller):
        """A variant written as a subclass: its nip_state may differ, so it must not take the kernel."""

    class Tagged(SingleSlip):
        variants = ("some-variant",)

    tagged_instance = SingleSlip()
    tagged_instance.variants = ("another",)  # type: ignore[attr-defined]
    for model in (Changed(), Tagged(), tagged_instance):
        n = len(model.dofs)
        model.nip_forces(model.parameters(), np.zeros(n), np.zeros(n))
    assert kernel_calls == []


def test_switched_off_by_use_kernels(kernel_calls) -> None:
    model = get_model("two-roller")
    with kernels.use_kernels(False):
        model.nip_forces(model.parameters(), np.zeros(4), np.zeros(4))
    assert kernel_calls == []


@pytest.mark.parametrize(("value", "on"), [("0", False), ("off", False), ("numpy", False), ("1", True), ("", True)])
def test_switched_off_by_the_environment(value: str, on: bool) -> None:
    """``CALSTUDY_KERNELS`` is read when the module is imported (a fresh interpreter)."""
    import os
    import subprocess
    import sys

    env = {**os.environ, kernels.ENV_VAR: value}
    code = "from calstudy.physics import kernels; print(kernels.enabled())"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    assert out.strip() == str(on)


def test_a_wrong_last_axis_still_raises_the_numpy_routes_error() -> None:
    model = get_model("two-roller")
    with pytest.raises(IndexError):
        model.nip_forces(model.parameters(), np.zeros(3), np.zeros(3))


# -- a trajectory: the integrator on both routes ------------------------------------------------


@pytest.mark.parametrize("name", list(MODELS))
def test_a_trajectory_is_the_same_on_both_routes(name: str) -> None:
    """400 DOP853 steps from a displaced state: the kernel's rounding does not grow into the result."""
    model = get_model(name)
    p = model.parameters()
    dq, _ = (float(x) for x in model.state_scales(p))
    n = len(model.dofs)
    z0 = np.zeros((2, 2 * n))
    z0[0, 1] = 0.05 * dq
    z0[1, 0] = 0.05 * dq
    h = 2e-4
    with kernels.use_kernels(True):
        fast = integrate_fixed_step(EquationsOfMotion(model, p), z0, h, 400, store_every=400)
    with kernels.use_kernels(False):
        slow = integrate_fixed_step(EquationsOfMotion(model, p), z0, h, 400, store_every=400)
    scale = np.max(np.abs(slow), axis=-1, keepdims=True)
    assert np.all(np.abs(fast - slow) <= 1e-10 * scale)


# -- the fused first-order right-hand side ---------------------------------------------------------


@pytest.mark.parametrize("name", list(MODELS))
def test_first_order_kernel_equals_the_integrators_numpy_route(name: str) -> None:
    """models.first_order_kernel against EquationsOfMotion on the numpy route: one point and a batch of points."""
    model = get_model(name)
    n = len(model.dofs)
    rng = np.random.default_rng(3)
    for p in (model.parameters(), model.parameters(kby=np.linspace(0.5, 2.0, 6) * float(model.parameters().kby))):
        dq, dv = (float(x) for x in model.state_scales(model.parameters()))
        z = np.concatenate([rng.normal(scale=0.3 * dq, size=(6, n)), rng.normal(scale=dv, size=(6, n))], axis=-1)
        z[0, 1] = 2.0 * float(np.max(p.h1 - p.h0))  # one state lifted off
        with kernels.use_kernels(False):
            eom = EquationsOfMotion(model, p)
            reference = eom(z)
        fused = first_order_kernel(model, p, eom.prestress, eom.stiffness, eom.damping, eom.mass)
        assert fused is not None
        assert_same_forces(fused(z)[:, n:], reference[:, n:])
        assert np.array_equal(fused(z)[:, :n], z[:, n:])


def test_first_order_kernel_refuses_what_the_nip_forces_refuse() -> None:
    class Changed(TwoRoller):
        pass

    p = TwoRoller().parameters()
    parts = (np.zeros(4), np.ones(4), np.ones(4), np.ones(4))
    assert first_order_kernel(Changed(), p, *parts) is None
    with kernels.use_kernels(False):
        assert first_order_kernel(get_model("two-roller"), p, *parts) is None
    fused = first_order_kernel(get_model("two-roller"), p, *parts)
    with pytest.raises(ValueError, match=r"\(rows, 8\)"):
        fused(np.zeros((2, 4)))


def test_the_model_alone_decides_both_compiled_routes(monkeypatch, kernel_calls) -> None:
    """``NipModel.takes_compiled_route`` is the one decision: ``nip_forces`` and ``first_order_kernel`` both follow it."""
    model = get_model("two-roller")
    p = model.parameters()
    parts = (np.zeros(4), np.ones(4), np.ones(4), np.ones(4))
    assert model.takes_compiled_route()
    with kernels.use_kernels(False):
        assert not model.takes_compiled_route()
    monkeypatch.setattr(TwoRoller, "takes_compiled_route", lambda self: False)
    model.nip_forces(p, np.zeros(4), np.zeros(4))
    assert kernel_calls == []
    assert first_order_kernel(model, p, *parts) is None


def test_first_order_kernel_takes_one_point_or_a_1d_batch() -> None:
    model = get_model("two-roller")
    kby = float(model.parameters().kby)
    parts = (np.zeros(4), np.ones(4), np.ones(4), np.ones(4))
    assert first_order_kernel(model, model.parameters(kby=np.full(3, kby)), *parts) is not None
    assert first_order_kernel(model, model.parameters(kby=np.full((2, 3), kby)), *parts) is None


def test_read_only_and_strided_states_take_the_kernel_and_match_numpy() -> None:
    """States that are read-only or not C-contiguous (views the integrators hand over) still give the numpy forces."""
    model = get_model("two-roller")
    p = model.parameters()
    rng = np.random.default_rng(7)
    q = 1e-6 * rng.standard_normal((5, 4))
    qdot = 1e-4 * rng.standard_normal((5, 4))
    with kernels.use_kernels(False):
        expected = model.nip_forces(p, q, qdot)
    frozen, frozen_dot = q.copy(), qdot.copy()
    frozen.setflags(write=False)
    frozen_dot.setflags(write=False)
    strided = np.asfortranarray(q)
    for a, b in ((frozen, frozen_dot), (strided, qdot)):
        got = model.nip_forces(p, a, b)
        assert np.allclose(got, expected, rtol=0.0, atol=1e-12 * np.max(np.abs(expected)))


def test_a_subclass_that_adds_forces_is_not_bypassed_by_the_compiled_right_hand_side() -> None:
    """EquationsOfMotion uses the fused kernel only where its own ``forces`` is the one evaluated."""

    class Extra(EquationsOfMotion):
        def forces(self, q, qdot):
            return super().forces(q, qdot) - 1e3 * qdot

    model = get_model("single-slip")
    p = model.parameters()
    z = np.zeros((1, 4))
    z[0, 2] = 1e-3  # a velocity: the extra damping force shows
    plain, extra = EquationsOfMotion(model, p), Extra(model, p)
    assert plain._compiled is not None and extra._compiled is None
    assert extra(z)[0, 2] == pytest.approx(plain(z)[0, 2] - 1e3 * 1e-3 / p.m, rel=1e-9)
