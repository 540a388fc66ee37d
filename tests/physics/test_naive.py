"""The naive per-state quadrature of the paper's integrals against the vectorised nip forces."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.integrate import IntegrationWarning

from calstudy.physics.models import get_model
from calstudy.physics.naive import naive_generalized_forces, naive_nip_forces


def _random_states(model, p, rng, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Displacements up to ~2x the compression (lift-off included), velocities around the slip speed."""
    n = len(model.dofs)
    gap = p.h1 - p.h0
    q = rng.normal(scale=gap, size=(count, n))
    q[:, 0::2] *= 30.0  # x moves tilt the line of centres
    qdot = rng.normal(scale=0.15, size=(count, n))  # |slip| v = 0.133 m/s: sticking points enter the nips
    return q, qdot


def _sticking_velocities(p, rng, count: int) -> np.ndarray:
    """Roller velocities that put each sticking point inside its nip: ẋ_i ≈ v - Ω_i r_i cos β_st, 0 < β_st < β_hat."""
    u = rng.uniform(0.05, 0.95, size=(count, 2))
    xd1 = -p.slip1 * p.v + (1 + p.slip1) * p.v * u[:, 0] * 2.2e-4  # 1 - cos β_hat1 = 2.2e-4 at Table 1
    xd2 = -p.slip2 * p.v + (1 + p.slip2) * p.v * u[:, 1] * 1.1e-4  # 1 - cos β_hat2 = 1.1e-4
    return np.stack([xd1, np.zeros(count), xd2, np.zeros(count)], axis=-1)


def test_two_roller_agrees_with_the_vectorised_forces() -> None:
    """Random states with sticking points inside both nips and lift-off: agreement to 1e-9 relative."""
    model = get_model("two-roller")
    p = model.parameters()
    rng = np.random.default_rng(7)
    q, qdot = _random_states(model, p, rng, 40)
    q[20:] *= 0.05  # in contact
    qdot[20:] = _sticking_velocities(p, rng, 20)
    state = model.nip_state(p, q, qdot)
    frac = np.stack([f.s_stick / np.where(state.s_hat > 0, state.s_hat, 1.0) for f in state.faces], -1)
    inside = state.in_contact[:, None] & (frac > 0) & (frac < 1)
    assert inside[:, 0].sum() >= 3 and inside[:, 1].sum() >= 3  # the sample covers sticking points in both nips
    assert (~state.in_contact).sum() >= 3  # and lift-off
    vectorised = model.nip_forces(p, q, qdot)
    for i in range(len(q)):
        naive = naive_nip_forces(model, p, q[i], qdot[i])
        if not state.in_contact[i]:
            assert np.all(naive == 0.0)
            continue
        np.testing.assert_allclose(naive, vectorised[i], rtol=1e-9, atol=1e-9 * np.max(np.abs(vectorised[i])))


@pytest.mark.parametrize("slips", [(1e-4, 0.01), (-0.01, 1e-4), (-0.01, 0.01)])
def test_two_roller_steady_sticking_points(slips: tuple[float, float]) -> None:
    """Sticking points inside the nip at rest (small slips) and the nominal regime, tilted line of centres."""
    model = get_model("two-roller")
    p = model.parameters(slip1=slips[0], slip2=slips[1])
    q = np.array([3e-5, -4e-6, -2e-5, 6e-6])
    qdot = np.array([1e-3, 2e-3, -1e-3, 0.0])
    np.testing.assert_allclose(naive_nip_forces(model, p, q, qdot), model.nip_forces(p, q, qdot), rtol=1e-9)


@pytest.mark.parametrize(("name", "rtol"), [("single-slip", 1e-9), ("single-stick", 1e-8), ("two-roller-stick", 1e-8)])
def test_other_models_agree(name: str, rtol: float) -> None:
    """The stick models' shear r(sin β - sin β̂) + v(β̂ - β)/Ω cancels to ~1e-4 near rolling: the naive form loses digits."""
    model = get_model(name)
    p = model.parameters()
    rng = np.random.default_rng(3)
    q, qdot = _random_states(model, p, rng, 15)
    vectorised = model.nip_forces(p, q, qdot)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IntegrationWarning)
        for i in range(len(q)):
            naive = naive_nip_forces(model, p, q[i], qdot[i])
            np.testing.assert_allclose(naive, vectorised[i], rtol=rtol, atol=rtol * np.max(np.abs(vectorised[i])))


def test_generalized_forces_and_steady_state() -> None:
    model = get_model("two-roller")
    p = model.parameters()
    f0 = -naive_nip_forces(model, p, np.zeros(4), np.zeros(4))
    np.testing.assert_allclose(f0, model.prestress(p), rtol=1e-10)
    assert np.max(np.abs(naive_generalized_forces(model, p, np.zeros(4), np.zeros(4), prestress=f0))) == 0.0
    q, qdot = np.array([1e-6, 2e-6, -1e-6, 3e-6]), np.array([1e-3, 0.0, 2e-3, -1e-3])
    ref = model.generalized_forces(p, q, qdot)
    np.testing.assert_allclose(naive_generalized_forces(model, p, q, qdot), ref, atol=1e-8 * np.max(np.abs(f0)))


def test_bad_input() -> None:
    model = get_model("two-roller")
    with pytest.raises(ValueError, match="shape"):
        naive_nip_forces(model, model.parameters(), np.zeros(2), np.zeros(2))
    with pytest.raises(ValueError, match="one parameter point"):
        naive_nip_forces(model, model.parameters(kby=np.array([8e11, 9e11])), np.zeros(4), np.zeros(4))


@pytest.mark.parametrize("module", ["naive", "closed_forms"])
def test_independent_references_share_no_code_with_the_production_route(module: str) -> None:
    """The references are independent: they import none of the production nip code, nor anything above physics."""
    import ast
    import importlib

    source = importlib.import_module(f"calstudy.physics.{module}").__file__
    tree = ast.parse(open(source, encoding="utf-8").read())
    imported = {node.module for node in ast.walk(tree) if isinstance(node, ast.ImportFrom) and node.module}
    imported |= {a.name for node in ast.walk(tree) if isinstance(node, ast.Import) for a in node.names}
    ours = {m for m in imported if m.startswith("calstudy")}
    assert ours <= {"calstudy.physics.models", "calstudy.physics.parameters"}, ours
    assert not {"calstudy.physics.nip", "calstudy.physics.geometry", "calstudy.physics.quadrature"} & ours
