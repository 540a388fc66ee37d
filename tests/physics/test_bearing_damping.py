"""The bearing dampings enter the equations of motion, never the nip forces — and what the linear stage saves by it.

``NipModel.bearing_damping_keys`` names them; ``numerical_jacobians`` evaluates the nip Jacobians
once per group of sweep points that differ only there. Both are checked here against the direct
routes: the forces themselves with the dampings changed, and the Jacobians point by point.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from calstudy.numerics import linearization
from calstudy.numerics.linearization import linearize, numerical_jacobians
from calstudy.physics.models import MODELS, get_model
from calstudy.physics.variants import VARIANTS, variant_model


def _models():
    out = [(name, ()) for name in MODELS]
    for name, v in VARIANTS.items():
        for model in v.models:
            out.append((model, (name,)))
    return out


def _build(model: str, variants: tuple[str, ...]):
    return variant_model(model, list(variants)) if variants else get_model(model)


@pytest.mark.parametrize(("model", "variants"), _models(), ids=lambda x: "+".join(x) if isinstance(x, tuple) else x)
@settings(max_examples=5, deadline=None)
@given(scale=st.floats(0.0, 10.0), seed=st.integers(0, 2**16))
def test_the_nip_forces_do_not_read_the_bearing_dampings(model, variants, scale, seed):
    m = _build(model, variants)
    assert m.bearing_damping_keys  # every model names them
    p = m.parameters()
    changed = m.parameters({k: scale * float(p[k]) + 1.0 for k in m.bearing_damping_keys})
    rng = np.random.default_rng(seed)
    dq, dv = m.state_scales(p)
    n = len(m.dofs)
    q, qdot = 1e-3 * float(dq) * rng.standard_normal(n), 1e-3 * float(dv) * rng.standard_normal(n)
    np.testing.assert_array_equal(m.nip_forces(changed, q, qdot), m.nip_forces(p, q, qdot))
    # and D_b does read them
    assert not np.array_equal(m.bearing_damping(changed), m.bearing_damping(p))


@pytest.mark.parametrize(
    ("model", "variants"),
    [("two-roller", ()), ("two-roller", ("printed-eq15",)), ("single-slip", ()), ("two-roller", ("free-spin",))],
)
def test_a_damping_sweep_gets_the_jacobians_of_its_points(model, variants, monkeypatch):
    m = _build(model, variants)
    p0 = m.parameters()
    d = np.array([0.1, 1.0, 1.0, 3.0, 0.1])  # repeats and a second nip-relevant value below
    kby = np.array([1.0, 1.0, 1.3, 1.3, 1.0]) * float(p0.kby)
    p = m.parameters({**{k: d * float(p0[k]) for k in m.bearing_damping_keys}, "kby": kby})
    fast = numerical_jacobians(m, p)
    monkeypatch.setattr(linearization, "_distinct_points", lambda model, p: None)
    direct = numerical_jacobians(m, p)
    for a, b in zip(fast, direct, strict=True):
        assert a.shape == b.shape
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12 * np.max(np.abs(b)))
    # point by point, as a single-point call computes them (its exponents: the sweep's first point's)
    exps = linearization._choose_exponents(m, m.parameters(p.point(0)), np.zeros(2 * len(m.dofs)))
    for i in range(len(d)):
        one = numerical_jacobians(m, m.parameters(p.point(i)), exponents=exps)
        np.testing.assert_allclose(fast[0][i], one[0], rtol=1e-12, atol=1e-12 * np.max(np.abs(one[0])))


def test_distinct_points_keep_the_first_occurrence_order():
    m = get_model("two-roller")
    p0 = m.parameters()
    kby = np.array([2.0, 1.0, 2.0, 3.0]) * float(p0.kby)
    p = m.parameters({"kby": kby, "d1x": np.array([1.0, 2.0, 3.0, 4.0]) * float(p0.d1x)})
    sub, inverse = linearization._distinct_points(m, p)
    np.testing.assert_array_equal(sub.kby, kby[[0, 1, 3]])
    np.testing.assert_array_equal(inverse, [0, 1, 0, 2])
    assert linearization._distinct_points(m, m.parameters({"kby": kby[[0, 1, 3]]})) is None  # all distinct
    # linearize still gets each point's own D_b: D = D_b - dQ/dq̇
    sys = linearize(m, p, method="numerical")
    dqdot = numerical_jacobians(m, p)[1]
    np.testing.assert_allclose(sys.D[:, 0, 0] + dqdot[:, 0, 0], np.asarray(p.d1x), rtol=1e-12)


def test_remembered_exponents_are_the_ones_the_convergence_test_finds(monkeypatch):
    # a damping sweep that starts at the nominal point reuses the nominal point's exponents
    m = variant_model("two-roller", ["printed-eq15"])
    p0 = m.parameters()
    sweep = m.parameters({k: np.array([1.0, 0.5, 2.0]) * float(p0[k]) for k in m.bearing_damping_keys})
    numerical_jacobians(m, p0)  # remembers the exponents at the nominal point
    assert linearization._steady_state_exponents(m, sweep.point(0)) is not None
    remembered = numerical_jacobians(m, sweep)
    monkeypatch.setattr(linearization, "_steady_state_exponents", lambda model, point: None)
    fresh = numerical_jacobians(m, sweep)
    for a, b in zip(remembered, fresh, strict=True):
        np.testing.assert_array_equal(a, b)
