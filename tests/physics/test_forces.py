"""Nonlinear nip forces: quadrature, analytic limits, lift-off, balances, reductions."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import quad

from calstudy.physics.geometry import single_nip, two_roller_nip
from calstudy.physics.models import MODELS, get_model


def _quad(f, a: float, b: float) -> float:
    return quad(f, a, b, epsabs=0.0, epsrel=2e-14, limit=200)[0]


@pytest.mark.parametrize(("slip", "xdot"), [(-0.01, 0.0), (0.01, 0.0), (1e-4, 0.0), (-0.01, -0.14), (0.01, 3e-4)])
def test_single_slip_forces_against_adaptive_quadrature_in_alpha(slip: float, xdot: float) -> None:
    """Eq. (7) integrated in the angle with adaptive quadrature (the paper's own form)."""
    model = get_model("single-slip")
    p = model.parameters(slip=slip)
    y = -3e-6
    spin = (1 + slip) * p.v / p.r
    a_hat = math.acos(1 - (p.h1 - p.h0 - y) / p.r)
    c_st = (p.v - xdot) / (spin * p.r)
    a_st = 0.0 if c_st >= 1 else min(math.acos(c_st), a_hat)
    mu, r = p.mu, p.r

    def load(a: float) -> float:
        return p.kby * (p.h1 - (p.h0 + r * (1 - math.cos(a)) + y))

    def active(a: float) -> float:
        return load(a) / (math.cos(a) + mu * math.sin(a)) * (math.sin(a) - mu * math.cos(a)) * r * math.cos(a)

    def passive(a: float) -> float:
        return load(a) / (math.cos(a) - mu * math.sin(a)) * (math.sin(a) + mu * math.cos(a)) * r * math.cos(a)

    fx = _quad(active, 0, a_st) + _quad(passive, a_st, a_hat)
    fy = _quad(lambda a: load(a) * r * math.cos(a), 0, a_hat)
    q = model.nip_forces(p, np.array([0.0, y]), np.array([xdot, 0.0]))
    assert q[0] == pytest.approx(fx, rel=1e-12)
    assert q[1] == pytest.approx(fy, rel=1e-12)


@given(r=st.floats(0.1, 1.0), dh=st.floats(20e-6, 300e-6), y=st.floats(-10e-6, 10e-6))
def test_normal_force_closed_form_and_small_angle_limit(r: float, dh: float, y: float) -> None:
    """F_y = k_by ∫ (delta - r + sqrt(r² - s²)) ds in closed form, and ≈ (2/3) k_by delta s_hat."""
    model = get_model("single-stick")
    p = model.parameters(r=r, h0=10e-6, h1=10e-6 + dh)
    nip = single_nip(r, p.h0, p.h1, y)
    d, s = float(nip.compression), float(nip.s_hat)
    exact = p.kby * ((d - r) * s + 0.5 * (s * math.sqrt(r * r - s * s) + r * r * math.asin(s / r)))
    small = p.kby * 2.0 / 3.0 * d * s
    fy = float(model.nip_forces(p, np.array([0.0, y]), np.zeros(2))[1])
    assert fy == pytest.approx(exact, rel=1e-7)  # the closed form itself cancels to ~1e-9
    assert fy == pytest.approx(small, rel=2 * d / r)  # corrections are O(delta/r)


def test_zero_friction_limit_is_pure_geometry() -> None:
    """µ = 0: the tangential resultant is ∫ F_bn tan(beta) ds, the same for a driven and a driving roller."""
    model = get_model("single-slip")
    driven = model.parameters(mu=0.0, slip=-0.01)
    driving = model.parameters(mu=0.0, slip=0.01)
    q, z = np.array([0.0, 2e-6]), np.zeros(2)
    fa, fb = model.nip_forces(driven, q, z), model.nip_forces(driving, q, z)
    np.testing.assert_allclose(fa, fb, rtol=1e-14)
    nip = single_nip(driven.r, driven.h0, driven.h1, 2e-6)
    r, delta = driven.r, float(nip.compression)
    tx = _quad(
        lambda s: driven.kby * (delta - (r - math.sqrt(r * r - s * s))) * s / math.sqrt(r * r - s * s), 0, float(nip.s_hat)
    )
    assert fa[0] == pytest.approx(tx, rel=1e-12)
    assert fa[0] > 0  # the pressure on the inclined entry pushes the roller downstream


@pytest.mark.parametrize("name", list(MODELS))
def test_no_force_at_and_beyond_lift_off(name: str) -> None:
    model = get_model(name)
    p = model.parameters()
    n = len(model.dofs)
    gap = p.h1 - p.h0
    ys = np.array([gap, gap * 1.0000001, 2 * gap, 1.0])
    q = np.zeros((len(ys), n))
    q[:, 1] = ys  # upper roller lifted by at least the compression
    qdot = np.full((len(ys), n), 0.3)
    forces = model.nip_forces(p, q, qdot)
    assert np.all(forces == 0.0)
    # continuity: just before lift-off the force is tiny
    q_near = np.zeros(n)
    q_near[1] = gap * (1 - 1e-6)
    near = model.nip_forces(p, q_near, np.zeros(n))
    full = model.nip_forces(p, np.zeros(n), np.zeros(n))
    assert np.all(np.abs(near) < 1e-8 * np.abs(full).max())


@pytest.mark.parametrize("name", ["two-roller", "two-roller-stick"])
def test_normal_resultants_balance_across_the_paper(name: str) -> None:
    """The paper transmits F_bn between the rollers: F1·n + F2·n = 0 at any state."""
    model = get_model(name)
    p = model.parameters()
    rng = np.random.default_rng(1)
    q = rng.normal(scale=[1e-4, 2e-5, 1e-4, 2e-5], size=(50, 4))
    qdot = rng.normal(scale=0.2, size=(50, 4))
    state = model.nip_state(p, q, qdot)
    f1, f2 = state.faces
    np.testing.assert_allclose(f1.normal, f2.normal, rtol=1e-13, atol=1e-9)
    forces = model.nip_forces(p, q, qdot)
    sa = state.sin_alpha0
    ca = np.sqrt(1 - sa**2)
    n_force_1 = -forces[:, 0] * sa + forces[:, 1] * ca  # F1 · n
    n_force_2 = -(-forces[:, 2] * sa - forces[:, 3] * ca)  # -(F2 · n), F2y = -Q_y2
    np.testing.assert_allclose(n_force_1, n_force_2, rtol=1e-12)


def test_two_roller_reduces_to_single_slip_with_flat_immovable_lower_roller() -> None:
    """r2, m2 -> large: roller 1 on a flat paper web of full thickness is Sec. 2's model."""
    single, two = get_model("single-slip"), get_model("two-roller")
    ps = single.parameters(h1=150e-6, h0=20e-6, kby=8.5e11, slip=-0.01)
    q1, qd1 = np.array([4e-6, -7e-6]), np.array([0.02, -0.01])
    ref = single.nip_forces(ps, q1, qd1)
    errors = []
    for r2 in (1e3, 1e5, 1e7):
        pt = two.parameters(r2=r2, m2=1e12, slip1=-0.01, slip2=0.01)
        got = two.nip_forces(pt, np.array([*q1, 0.0, 0.0]), np.array([*qd1, 0.0, 0.0]))[:2]
        errors.append(np.max(np.abs(got - ref) / np.abs(ref)))
    assert errors[-1] < 1e-7
    assert errors[0] / errors[1] > 50 and errors[1] / errors[2] > 50  # converges like 1/r2


def test_sticking_point_moves_with_roller_velocity() -> None:
    """Eq. (5): ẋ + Ω r cos(alpha_st) = v."""
    model = get_model("single-slip")
    p = model.parameters(slip=-0.01)
    spin = 0.99 * p.v / p.r
    nip = single_nip(p.r, p.h0, p.h1, 0.0)
    xdot = np.linspace(0.132, 0.137, 21)  # around the 0.133 m/s slip speed (window ~2.5 mm/s)
    state = model.nip_state(p, np.zeros((21, 2)), np.stack([xdot, 0 * xdot], -1))
    s_st = state.faces[0].s_stick
    inside = (s_st > 0) & (s_st < nip.s_hat)
    assert inside.sum() >= 1
    a = np.arcsin(s_st[inside] / p.r)
    np.testing.assert_allclose(xdot[inside] + spin * p.r * np.cos(a), p.v, rtol=1e-12)
    assert np.all(s_st[xdot < 0.99 * 0.1334] == 0)  # still driven everywhere


def test_two_roller_line_of_centres_rotates_the_nip_force() -> None:
    """A sideways shift tilts the line of centres; the nip resultant turns with it."""
    model = get_model("two-roller-stick")
    p = model.parameters()
    dx = 1e-3
    q = np.array([dx, 0.0, 0.0, 0.0])
    state = model.nip_state(p, q, np.zeros(4))
    nip = two_roller_nip(p.r1, p.r2, p.h0, p.h1, *q)
    assert float(state.sin_alpha0) == pytest.approx(-dx / float(nip.distance))
    f = model.nip_forces(p, q, np.zeros(4))
    f0 = model.nip_forces(p, np.zeros(4), np.zeros(4))
    # the x-force on roller 1 changes by -P sin(alpha0) ~ +P dx/D (plus the change of the shear)
    assert f[0] - f0[0] == pytest.approx(float(state.faces[0].normal) * dx / float(nip.distance), rel=0.05)


def test_gauss_rule_is_converged() -> None:
    model = get_model("two-roller")
    p = model.parameters(slip1=1e-4)  # sticking point inside the nip of roller 1
    q = np.array([3e-6, -2e-6, -1e-6, 4e-6])
    qd = np.array([1e-3, 0, 0, 0])
    ref = model.nip_forces(p, q, qd, nodes=40)
    for nodes in (6, 8):
        np.testing.assert_allclose(model.nip_forces(p, q, qd, nodes=nodes), ref, rtol=1e-13)


def test_shared_nodes_of_both_faces_equal_separate_faces() -> None:
    """The two-roller hot path (one node set for both faces) equals two separate face integrals."""
    from calstudy.physics.nip import slip_face_force, slip_two_faces

    model = get_model("two-roller")
    rng = np.random.default_rng(3)
    for slip1, slip2 in [(-0.01, 0.01), (1e-4, 5e-5), (5e-5, 1e-4), (0.01, 0.01), (-0.01, -0.01)]:
        p = model.parameters(slip1=slip1, slip2=slip2)
        q = rng.normal(scale=[1e-6, 2e-6, 1e-6, 2e-6], size=(20, 4))
        nip = two_roller_nip(p.r1, p.r2, p.h0, p.h1, *q.T)
        c1 = rng.uniform(0.9998, 1.0001, 20)
        c2 = rng.uniform(0.9998, 1.0001, 20)
        common = dict(kby=p.kby, mu=p.mu, compression=nip.compression, s_hat=nip.s_hat)
        a1 = slip_face_force(r=p.r1, r_other=p.r2, cos_beta_stick=c1, **common)
        a2 = slip_face_force(r=p.r2, r_other=p.r1, cos_beta_stick=c2, **common)
        b1, b2 = slip_two_faces(r1=p.r1, r2=p.r2, cos_beta_stick1=c1, cos_beta_stick2=c2, **common)
        for a, b in ((a1, b1), (a2, b2)):
            np.testing.assert_allclose(b.normal, a.normal, rtol=1e-13)
            np.testing.assert_allclose(b.tangential, a.tangential, rtol=1e-12, atol=1e-9)
            np.testing.assert_array_equal(b.s_stick, a.s_stick)


@given(
    beta=st.floats(min_value=0.0, max_value=0.2),
    mu=st.floats(min_value=0.0, max_value=0.9),
    active=st.booleans(),
)
def test_slip_law_is_normal_pressure_plus_coulomb_friction(beta: float, mu: float, active: bool) -> None:
    """The one slip-law helper from its derivation: surface pressure N along the roller's normal, friction µN along
    the surface opposing the slip, N fixed by the compressive line load (n-component = F_bn, Eqs. (6), (19))."""
    from calstudy.physics.nip import slip_tangent_ratio

    sign = 1.0 if active else -1.0
    normal_dir = np.array([math.sin(beta), math.cos(beta)])  # (t, n) components of the surface normal
    surface_dir = np.array([math.cos(beta), -math.sin(beta)])  # along the surface, towards the nip exit
    per_pressure = normal_dir - sign * mu * surface_dir  # friction opposes the roller's slip over the paper
    force = per_pressure / per_pressure[1]  # N chosen so that the n-component is the line load (1 here)
    assert force[1] == pytest.approx(1.0, rel=1e-12)
    ratio = slip_tangent_ratio(np.sin(beta), np.cos(beta), mu, sign)
    assert float(ratio) == pytest.approx(force[0], rel=1e-12, abs=1e-15)


def test_both_slip_paths_use_the_one_slip_law(monkeypatch: pytest.MonkeyPatch) -> None:
    """slip_face_force and slip_two_faces both go through nip.slip_tangent_ratio: replacing it changes both."""
    from calstudy.physics import kernels, nip

    model = get_model("two-roller")
    p = model.parameters()
    q = np.array([1e-6, -1e-6, 0.0, 2e-6])
    single = get_model("single-slip")
    ps = single.parameters()
    qs = np.array([1e-6, -1e-6])
    calls = []

    def no_friction(sin_beta, cos_beta, mu, sign):
        calls.append(np.shape(sign))
        return sin_beta / cos_beta

    # the numpy route (the compiled kernel writes the same law in its own loops: tests/physics/test_kernels.py)
    with kernels.use_kernels(False):
        before = model.nip_forces(p, q, np.zeros(4)), single.nip_forces(ps, qs, np.zeros(2))
        monkeypatch.setattr(nip, "slip_tangent_ratio", no_friction)
        after = model.nip_forces(p, q, np.zeros(4)), single.nip_forces(ps, qs, np.zeros(2))
    assert len(calls) == 3  # two faces of the two-roller nip, one single face
    for b, a in zip(before, after, strict=True):
        assert not np.allclose(b, a, rtol=1e-6)
