"""Analytic Jacobians of the nip forces against the numerical route and the closed forms.

The analytic route (:mod:`calstudy.physics.jacobians`, Leibniz's rule) and the numerical one
(:func:`calstudy.numerics.linearization.numerical_jacobians`, Richardson-extrapolated
differences of the nonlinear forces) share only the forces' building blocks; they must agree
to 1e-8 of the matrix scale at any state and parameter set, with sticking points anywhere.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from calstudy.numerics.linearization import jacobian_method, linearize, nip_jacobians, numerical_jacobians
from calstudy.physics import closed_forms as cf
from calstudy.physics.jacobians import has_analytic_jacobians, nip_force_jacobians
from calstudy.physics.models import MODELS, TwoRoller, get_model
from calstudy.physics.parameters import ParameterError

TOL = 1e-8
#: Sticking points closer to the exit than this (``(1 - c)/(1 - cos β_hat)``, ≈ (s_st/s_hat)²: 30 % of the nip)
#: are compared with the closed forms instead of the numerical route, whose steps are capped there (at
#: EDGE_STEP_FRACTION of the distance to the exit) and whose truncation grows towards it (docs/numerics.md).
NEAR_EXIT = 0.3**2


def _force_scale_errors(model, p, q, qdot) -> tuple[float, float]:
    """Largest difference of both routes in force units, ``|ΔJ_q| Δq`` and ``|ΔJ_q̇| Δv``, over the force scale.

    The numerical route at three steps, 1e-3, 10^-3.5 and 1e-4 of the natural scales ``Δq``, ``Δv``:
    Richardson's truncation (~h⁴) rules at the larger, the forces' round-off at the smaller (they resolve a
    sticking point only to ε/sin² β_st, which the step divides); the best of them counts. Its own step search is made for the
    steady state: off it, a column that is zero (µ = 0) or weak (ẏ through a small tilt sin α0) is resolved
    only to the forces' round-off over its step.
    """
    dq_a, dv_a = nip_force_jacobians(model, p, q, qdot)
    n = len(model.dofs)
    assert dq_a.shape == dv_a.shape == (n, n)
    sq, sv = (float(s) for s in model.state_scales(p))
    errors = []
    for k in (3.0, 3.5, 4.0):
        dq_n, dv_n, _, _ = numerical_jacobians(model, p, np.concatenate([q, qdot]), exponents=np.full(2 * n, k))
        scale = max(np.max(np.abs(dq_n)) * sq, np.max(np.abs(dv_n)) * sv)
        errors.append((float(np.max(np.abs(dq_a - dq_n)) * sq / scale), float(np.max(np.abs(dv_a - dv_n)) * sv / scale)))
    return min(errors, key=max)


def _slip_inside(model, key: str, fraction: float) -> float:
    """Slip ratio that puts the sticking point of ``key``'s roller at ``fraction`` of the nip (at rest)."""
    i = model.slip_keys.index(key)
    threshold = float(model.driving_threshold(model.parameters())[i])
    # c = 1/(1 + slip) = cos β_st; the window is 0 < slip < threshold
    cos_hat = 1.0 / (1.0 + threshold)
    beta = fraction * math.acos(cos_hat)
    return 1.0 / math.cos(beta) - 1.0


slip_regime = st.one_of(
    st.floats(-0.5, -1e-4),  # driven over the whole nip
    st.floats(0.02, 0.9).map(lambda f: ("inside", f)),  # sticking point inside, fraction of the nip
    st.floats(1e-3, 0.5),  # driving over the whole nip
)


def _slip_value(model, key: str, regime) -> float:
    return _slip_inside(model, key, regime[1]) if isinstance(regime, tuple) else float(regime)


@given(
    name=st.sampled_from(["single-slip", "two-roller"]),
    kby=st.floats(0.3, 3.0),
    mu=st.floats(0.0, 0.6),
    slips=st.tuples(slip_regime, slip_regime),
    q_frac=st.lists(st.floats(-0.3, 0.3), min_size=4, max_size=4),
    v_frac=st.lists(st.floats(-0.3, 0.3), min_size=4, max_size=4),
)
def test_slip_models_analytic_equals_numerical_at_any_state(name, kby, mu, slips, q_frac, v_frac) -> None:
    """Slip models: states with the sticking points anywhere (moved by q̇), the line of centres tilted (x1 ≠ x2)."""
    model = get_model(name)
    base = model.parameters()
    over = {"kby": kby * float(base.kby), "mu": mu}
    over.update({k: _slip_value(model, k, r) for k, r in zip(model.slip_keys, slips, strict=False)})
    p = model.parameters(**over)
    n = len(model.dofs)
    sq, sv = (float(s) for s in model.state_scales(p))
    q = np.asarray(q_frac[:n]) * sq
    qdot = np.asarray(v_frac[:n]) * sv
    exit_margin, entry_margin = np.reshape(model.stick_margins(p, q, qdot), (-1, 2)).T  # c - 1, c - cos β_hat per face
    window = entry_margin - exit_margin  # 1 - cos β_hat
    # Sticking points at a nip end are not differentiable; near the exit see NEAR_EXIT (the analytic route is
    # checked there against the closed forms by test_single_slip_against_closed_forms).
    assume(np.all(np.abs(exit_margin) >= NEAR_EXIT * window) and np.all(np.abs(entry_margin) >= 1e-6 * window))
    err_q, err_v = _force_scale_errors(model, p, q, qdot)
    assert err_q < TOL
    assert err_v < TOL


@given(
    name=st.sampled_from(["single-stick", "two-roller-stick"]),
    kby=st.floats(0.3, 3.0),
    kbx=st.floats(0.1, 3.0),
    slips=st.tuples(st.floats(-0.2, 0.2), st.floats(-0.2, 0.2)),
    q_frac=st.lists(st.floats(-0.3, 0.3), min_size=4, max_size=4),
    v_frac=st.lists(st.floats(-0.3, 0.3), min_size=4, max_size=4),
)
def test_sticking_models_analytic_equals_numerical_at_any_state(name, kby, kbx, slips, q_frac, v_frac) -> None:
    """Sticking models (Eq. (27)): the shear's dependence on the moving nip entry, the tilted line of centres."""
    model = get_model(name)
    base = model.parameters()
    over = {"kby": kby * float(base.kby), "kbx": kbx * float(base.kbx)}
    over.update(dict(zip(model.slip_keys, slips, strict=False)))
    p = model.parameters(**over)
    n = len(model.dofs)
    sq, sv = (float(s) for s in model.state_scales(p))
    err_q, err_v = _force_scale_errors(model, p, np.asarray(q_frac[:n]) * sq, np.asarray(v_frac[:n]) * sv)
    assert err_q < TOL
    assert err_v < TOL


@pytest.mark.parametrize("name", list(MODELS))
def test_steady_state_sweep_batched_equals_numerical_route(name: str) -> None:
    """``linearize`` over a sweep: the analytic route against the numerical one, point by point."""
    model = get_model(name)
    base = model.parameters()
    kby = np.array([0.4, 1.0, 2.5]) * float(base.kby)
    p = model.parameters(kby=kby)
    fast = linearize(model, p)
    ref = linearize(model, p, method="numerical")
    assert fast.jacobian_method == "analytic" and ref.jacobian_method == "numerical"
    for i in range(len(kby)):
        scale = np.max(np.abs(ref.stiffness[i] - model.bearing_stiffness(p)[i]))
        assert np.max(np.abs(fast.stiffness[i] - ref.stiffness[i])) < TOL * scale
        sq, sv = (float(s) for s in model.state_scales(model.parameters(kby=kby[i])))
        assert np.max(np.abs(fast.D[i] - ref.D[i])) * sv < TOL * scale * sq


def test_lifted_off_roller_has_zero_jacobians() -> None:
    """No contact (y beyond the compression): no force, no derivative, on both routes."""
    for name in MODELS:
        model = get_model(name)
        p = model.parameters()
        n = len(model.dofs)
        q = np.zeros(n)
        q[1] = 2.0 * float(p.h1 - p.h0)
        dq, dv = nip_force_jacobians(model, p, q, np.zeros(n))
        assert np.all(dq == 0.0) and np.all(dv == 0.0)


@pytest.mark.parametrize(
    ("kind", "value"),
    [
        ("slip", -0.01),
        ("slip", 0.01),
        ("slip", 1e-6),
        ("fraction", 0.02),
        ("fraction", 0.0625),
        ("fraction", 0.5),
        ("fraction", 0.97),
    ],
)
def test_single_slip_against_closed_forms(kind: str, value: float) -> None:
    """Eqs. (8)–(11) by adaptive quadrature in the angle (an independent route) against Leibniz's rule.

    A slip ratio, or the sticking point at a fraction of the nip, close to the exit too (the damping grows as
    1/sin α_st there; slip 1e-6 is 0.3 % of the nip from the exit).
    """
    model = get_model("single-slip")
    value = _slip_inside(model, "slip", value) if kind == "fraction" else value
    p = model.parameters(slip=value)
    system = linearize(model, p)
    _m, d, k = cf.single_slip_matrices(p)
    assert np.max(np.abs(system.stiffness - k)) < TOL * np.max(np.abs(k))
    scale = float(p.m) * math.sqrt(float(p.kx) / float(p.m)) + abs(d[0, 0])
    assert np.max(np.abs(system.D - d)) < TOL * scale


@pytest.mark.parametrize("slip", [-0.05, 0.0, 0.03])
def test_single_stick_against_closed_forms(slip: float) -> None:
    """Eqs. (29)–(30) against the derivative of Eq. (27)'s shear through the moving nip entry."""
    model = get_model("single-stick")
    p = model.parameters(slip=slip)
    _m, _d, k = cf.single_stick_matrices(p)
    assert np.max(np.abs(linearize(model, p).stiffness - k)) < TOL * np.max(np.abs(k))


def test_dispatch_on_the_exact_class_and_on_variants() -> None:
    """Subclasses and models with variants may change the forces: numerical route only."""

    class Stiffer(TwoRoller):
        def nip_forces(self, p, q, qdot, nodes=8):
            return 1.1 * super().nip_forces(p, q, qdot, nodes)

    class Tagged(TwoRoller):
        variants = ("some-variant",)

    faithful = get_model("two-roller")
    assert has_analytic_jacobians(faithful) and jacobian_method(faithful) == "analytic"
    for model in (Stiffer(), Tagged()):
        assert not has_analytic_jacobians(model)
        assert jacobian_method(model) == "numerical"
        assert linearize(model, model.parameters()).jacobian_method == "numerical"
        with pytest.raises(ParameterError, match="method"):
            linearize(model, model.parameters(), method="analytic")
        with pytest.raises(TypeError, match="numerical route"):
            nip_force_jacobians(model, model.parameters())
    # the subclass's forces are 1.1 times the faithful ones: so is its (numerical) Jacobian
    p = faithful.parameters()
    dq_sub = nip_jacobians(Stiffer(), p)[0]
    dq = nip_jacobians(faithful, p)[0]
    assert np.max(np.abs(dq_sub - 1.1 * dq)) < TOL * np.max(np.abs(dq))


def test_bad_method_names_the_key_and_value() -> None:
    model = get_model("two-roller")
    with pytest.raises(ParameterError, match=r"method.*symbolic"):
        linearize(model, model.parameters(), method="symbolic")
    with pytest.raises(ParameterError, match="exponents"):
        nip_jacobians(model, model.parameters(), exponents=np.full(8, 5.0), method="analytic")
