"""The printed-form and open-choice variants (issue 9, docs/variants.md), each against an independent route.

* With every slot at its default, the formulated models give the faithful nip forces (property test).
* Each variant reduces to the faithful forces where its change vanishes (``x1 = x2`` for the tilt,
  thickness, measure, lower-velocity and tangent variants).
* Each variant's change is checked by a route that does not use its code: closed-form Jacobian
  differences (Eqs. (13), (21)), closed-form resultants (bedding), the faithful model's mirrored
  quadrature (elastic recovery), the printed velocity of Eq. (17a) at the sticking point
  (horizontal tangent), the printed closed forms (Eqs. (9a), (30)).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from calstudy.numerics.variant_linear import variant_eigenanalysis, variant_linearize
from calstudy.physics import closed_forms
from calstudy.physics.geometry import thickness_two_roller, two_roller_nip
from calstudy.physics.models import MODELS, get_model
from calstudy.physics.premises import applicable_premises, premises
from calstudy.physics.variants import VARIANTS, combination_problem, variant_model
from calstudy.physics.variants._formulated import formulated

DYNAMIC = ("free-spin", "transit-lag")  # another module's (docs/variants-dynamic.md)
MINE = tuple(n for n in VARIANTS if n not in DYNAMIC)
SETTINGS = settings(max_examples=25, deadline=None)


def _applicable(name: str) -> list[str]:
    return [m for m in MODELS if combination_problem(m, [name]) is None]


def _states(model, p, rng, n=16, scale=0.3, x_equal=False, vel=1.0):
    """Random states around the steady state: displacements ~ scale (h1 - h0), velocities that move sticking points."""
    dq, dv = model.state_scales(p)
    q = rng.normal(size=(n, len(model.dofs))) * scale * float(dq)
    qdot = rng.normal(size=(n, len(model.dofs))) * vel * float(dv)
    if x_equal:
        q[:, 2] = q[:, 0]
    return q, qdot


def _rel(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def _jacobian(model, p):
    """``∂Q/∂q`` at the steady state from the linear entry point (numerical route for the formulated models)."""
    return model.bearing_stiffness(p) - variant_linearize(model, p).stiffness


def _slip_in_band(model, p, which=0, fraction=0.5):
    """A slip ratio that puts roller ``which``'s sticking point inside the nip (``fraction`` of the band)."""
    return fraction * float(model.driving_threshold(p)[which])


# --------------------------------------------------------------------------- the formulated models


@SETTINGS
@given(
    seed=st.integers(0, 2**31 - 1),
    kby=st.floats(0.5, 2.0),
    mu=st.floats(0.0, 0.8),
    r_scale=st.floats(0.7, 1.5),
    slip=st.sampled_from([-0.01, 0.3, 0.7, 0.01]),
    name=st.sampled_from(list(MODELS)),
)
def test_formulated_defaults_reproduce_the_faithful_forces(seed, kby, mu, r_scale, slip, name):
    """No slot replaced: the formulated model's nip forces and sticking margins are the faithful ones to 1e-13."""
    base = get_model(name)
    p0 = base.parameters()
    over = {"kby": float(p0.kby) * kby}
    if base.has_friction:
        over["mu"] = mu
    for rk in base.radius_keys:
        over[rk] = float(p0[rk]) * r_scale
    p = base.parameters(over)
    for i, sk in enumerate(base.slip_keys):  # slips inside the band are fractions of it, the others as given
        over[sk] = slip * float(base.driving_threshold(p)[i]) if 0.0 < slip < 1.0 else slip
    p = base.parameters(over)
    model = formulated(base)
    q, qdot = _states(base, p, np.random.default_rng(seed), n=32, vel=0.5)
    fa = base.nip_forces(p, q, qdot)
    fb = model.nip_forces(p, q, qdot)
    scale = np.max(np.abs(fa), axis=-1, keepdims=True)
    assert np.all(np.abs(fb - fa) <= 1e-13 * scale)
    np.testing.assert_array_equal(model.stick_margins(p, q, qdot), base.stick_margins(p, q, qdot))
    assert model.name == base.name and model.variants == ()


@pytest.mark.parametrize("name", MINE)
def test_every_variant_builds_keeps_the_steady_state_and_its_premises(name):
    """On every model it applies to: base name kept, variant recorded, q = 0 steady, every premise evaluates."""
    for model_name in _applicable(name):
        model = variant_model(model_name, [name])
        assert model.name == model_name and model.variants == (name,)
        p = model.parameters()
        zero = np.zeros(len(model.dofs))
        assert np.max(np.abs(model.generalized_forces(p, zero, zero))) <= 1e-9 * np.max(np.abs(model.prestress(p)))
        checks = premises(model, p)
        assert list(checks) == list(applicable_premises(model))
        assert all(np.isfinite(c.margin) or np.isinf(c.margin) for c in checks.values())
        rows = variant_eigenanalysis(model, p).table()
        assert len(rows) == len(model.dofs) and all(math.isfinite(r["growth_rate"]) for r in rows)


def test_pairs_of_variants_compose_and_keep_the_steady_state():
    """Every applicable pair builds (different slots), records both, keeps q = 0 steady."""
    for model_name in MODELS:
        for a, b in itertools.combinations(MINE, 2):
            if combination_problem(model_name, [a, b]) is not None:
                continue
            model = variant_model(model_name, [b, a])
            assert model.variants == (a, b)  # registry order whatever the given order
            p = model.parameters()
            zero = np.zeros(len(model.dofs))
            assert np.max(np.abs(model.generalized_forces(p, zero, zero))) <= 1e-9 * np.max(np.abs(model.prestress(p)))


# --------------------------------------------------------------------------- limits: x1 = x2


@SETTINGS
@given(
    seed=st.integers(0, 2**31 - 1),
    name=st.sampled_from(["printed-eq13", "printed-eq15", "printed-eq21", "printed-eq17b", "horizontal-tangent"]),
    band=st.booleans(),
)
def test_tilt_variants_equal_the_faithful_forces_without_tilt(seed, name, band):
    """With ``x1 = x2`` (``α0 = 0``) the printed Eqs. (13), (15), (21), (17b) and ``e_t = e_x`` are the faithful forms."""
    for model_name in _applicable(name):
        base = get_model(model_name)
        p = base.parameters()
        if band and base.has_friction:  # sticking points inside the nip
            p = base.parameters(slip1=_slip_in_band(base, p, 0), slip2=_slip_in_band(base, p, 1, 0.3))
        model = variant_model(model_name, [name])
        q, qdot = _states(base, p, np.random.default_rng(seed), x_equal=True, vel=0.3)
        assert _rel(model.nip_forces(p, q, qdot), base.nip_forces(p, q, qdot)) <= 1e-12


# --------------------------------------------------------------------------- E3: printed tilt


def test_printed_eq13_flips_the_geometric_stiffness_of_the_nip_frame():
    """∂Q/∂x changes by the closed form (2/D)(∓1)·(-P, T1, P, -T2) (the frame's tilt with the opposite sign)."""
    for model_name in _applicable("printed-eq13"):
        base = get_model(model_name)
        p = base.parameters()
        model = variant_model(model_name, ["printed-eq13"])
        zero = np.zeros(4)
        state = base.nip_state(p, zero, zero)
        f1, f2 = state.faces
        d = float(two_roller_nip(p.r1, p.r2, p.h0, p.h1, 0, 0, 0, 0).distance)
        col = np.array([-float(f1.normal), float(f1.tangential), float(f1.normal), -float(f2.tangential)]) * 2.0 / d
        expected = np.zeros((4, 4))
        expected[:, 0], expected[:, 2] = col, -col
        diff = _jacobian(model, p) - _jacobian(formulated(base), p)
        assert np.max(np.abs(diff - expected)) <= 1e-5 * np.max(np.abs(expected))


# --------------------------------------------------------------------------- E4: printed thickness


def test_printed_eq15_differs_at_second_order_in_the_tilt_only():
    """The first-order change 2 α0 (r2 sin β2 - r1 sin β1) vanishes: halving x1 - x2 quarters the difference."""
    base = get_model("two-roller")
    p = base.parameters()
    model = variant_model("two-roller", ["printed-eq15"])
    dq, _ = base.state_scales(p)
    diffs = []
    for dx in (0.4, 0.2, 0.1):
        q = np.array([dx, 0.1, -dx, 0.05]) * float(dq)
        diffs.append(np.abs(model.nip_forces(p, q, np.zeros(4)) - base.nip_forces(p, q, np.zeros(4)))[1])
    assert diffs[0] > 0.0
    np.testing.assert_allclose(np.array(diffs[:-1]) / np.array(diffs[1:]), 4.0, rtol=0.02)
    np.testing.assert_allclose(_jacobian(model, p), _jacobian(formulated(base), p), rtol=0, atol=1e-7 * float(p.kby))


def test_printed_eq15_nip_entry_solves_the_printed_thickness():
    """The entry found by the variant satisfies the printed Eq. (15) with h = h1 (written out here in the angles)."""
    base = get_model("two-roller")
    p = base.parameters()
    model = variant_model("two-roller", ["printed-eq15"])
    dq, _ = base.state_scales(p)
    q = np.array([0.5, 0.2, -0.3, 0.1]) * float(dq)
    state = model.nip_state(p, q, np.zeros(4))
    nip = two_roller_nip(p.r1, p.r2, p.h0, p.h1, *q)
    a0 = math.atan2(float(nip.sin_alpha0), float(nip.cos_alpha0))
    s = float(state.s_hat)
    a1 = math.asin(s / p.r1) - a0  # Eq. (16a)
    a2 = math.asin(s / p.r2) + a0  # Eq. (16b)
    h = float(nip.h_min) + p.r1 * (1 - math.cos(a1 - a0)) + p.r2 * (1 - math.cos(a2 + a0))
    assert abs(h - p.h1) <= 1e-12 * p.h1


# --------------------------------------------------------------------------- E5: printed bedding


@SETTINGS
@given(seed=st.integers(0, 2**31 - 1), name=st.sampled_from(list(MODELS)))
def test_printed_bedding_and_faithful_normal_resultants_differ_by_the_closed_form(seed, name):
    """k(h1 - h) - (-k(h - h0)) = k(h1 - h0) over the nip: P_faithful - P_printed = k_by (h1 - h0) s_hat at any state."""
    base = get_model(name)
    p = base.parameters()
    model = variant_model(name, ["printed-bedding"])
    q, qdot = _states(base, p, np.random.default_rng(seed))
    a = model.nip_state(p, q, qdot)
    b = base.nip_state(p, q, qdot)
    total = np.asarray(b.faces[0].normal) - np.asarray(a.faces[0].normal)
    expected = p.kby * (p.h1 - p.h0) * np.asarray(b.s_hat)
    np.testing.assert_allclose(total, expected, rtol=1e-11)
    tension = np.asarray(b.in_contact) & (np.asarray(b.h_min) >= p.h0)  # h >= h0 over the nip: -k(h - h0) <= 0
    assert np.all(np.asarray(a.faces[0].normal)[tension] < 0.0)


def test_printed_bedding_normal_stiffness_has_the_entry_jump():
    """∂P/∂h_min = -k_by s_hat + k_by (h1 - h0)/h'(s_hat) (printed) against -k_by s_hat (faithful), numerically."""
    base = get_model("two-roller")
    p = base.parameters()
    s_hat = float(base.nip_state(p, np.zeros(4), np.zeros(4)).s_hat)
    slope = s_hat / math.sqrt(p.r1**2 - s_hat**2) + s_hat / math.sqrt(p.r2**2 - s_hat**2)  # h'(s_hat), Eq. (14)
    printed = -p.kby * s_hat + p.kby * (p.h1 - p.h0) / slope
    faithful = -p.kby * s_hat
    model = variant_model("two-roller", ["printed-bedding"])
    assert _jacobian(model, p)[1, 1] == pytest.approx(printed, rel=1e-6)
    assert _jacobian(formulated(base), p)[1, 1] == pytest.approx(faithful, rel=1e-6)
    assert 0.4 < printed / faithful < 0.6


# --------------------------------------------------------------------------- E6: printed measure


def test_printed_eq21_changes_the_tilt_stiffness_by_the_closed_form():
    """ΔJ[:, x1] = -ΔJ[:, x2] = -(1/D)(B1, A1, -B2, -A2), A_i = ∫ F_bn tan β_i ds, B_i = ∫ F_bn τ_i/F_bn tan β_i ds (quad)."""
    base = get_model("two-roller")
    p = base.parameters()
    model = variant_model("two-roller", ["printed-eq21"])
    s_hat = float(base.nip_state(p, np.zeros(4), np.zeros(4)).s_hat)

    def load(s):
        return p.kby * (p.h1 - float(thickness_two_roller(p.r1, p.r2, p.h0, s)))

    def ratio(s, r, sign):  # Eq. (19): sign +1 driving (lower roller), -1 driven (upper roller)
        b = math.asin(s / r)
        return (math.sin(b) - sign * p.mu * math.cos(b)) / (math.cos(b) + sign * p.mu * math.sin(b))

    def tan(s, r):
        return s / math.sqrt(r * r - s * s)

    opts = dict(epsabs=0.0, epsrel=1e-12)
    a1 = quad(lambda s: load(s) * tan(s, p.r1), 0.0, s_hat, **opts)[0]
    a2 = quad(lambda s: load(s) * tan(s, p.r2), 0.0, s_hat, **opts)[0]
    b1 = quad(lambda s: load(s) * ratio(s, p.r1, -1.0) * tan(s, p.r1), 0.0, s_hat, **opts)[0]
    b2 = quad(lambda s: load(s) * ratio(s, p.r2, 1.0) * tan(s, p.r2), 0.0, s_hat, **opts)[0]
    d = float(two_roller_nip(p.r1, p.r2, p.h0, p.h1, 0, 0, 0, 0).distance)
    col = -np.array([b1, a1, -b2, -a2]) / d
    expected = np.zeros((4, 4))
    expected[:, 0], expected[:, 2] = col, -col
    diff = _jacobian(model, p) - _jacobian(formulated(base), p)
    assert np.max(np.abs(diff - expected)) <= 1e-3 * np.max(np.abs(expected))


# --------------------------------------------------------------------------- E8: printed lower velocity


def test_printed_eq17b_changes_only_the_lower_sticking_condition_by_minus_2_y2dot_sin_alpha0():
    """c2 changes by -2 ẏ2 sin α0 /(Ω2 r2) (tilted, lower sticking point inside); the linearisation not at all."""
    base = get_model("two-roller")
    p0 = base.parameters()
    p = base.parameters(slip2=_slip_in_band(base, p0, 1))
    model = variant_model("two-roller", ["printed-eq17b"])
    dq, dv = base.state_scales(p)
    q = np.array([0.5, 0.0, -0.5, 0.0]) * float(dq)
    qdot = np.array([0.0, 0.0, 0.0, 0.2]) * float(dv)
    a = model.nip_state(p, q, qdot)
    b = base.nip_state(p, q, qdot)
    spin2 = base.spins(p)[1]
    expected = -2.0 * qdot[3] * float(b.sin_alpha0) / (float(spin2) * p.r2)
    change = float(a.faces[1].cos_beta_stick - b.faces[1].cos_beta_stick)
    assert change == pytest.approx(expected, rel=1e-6)  # a difference of two O(1) numbers
    assert float(a.faces[0].cos_beta_stick) == float(b.faces[0].cos_beta_stick)
    assert not np.allclose(model.nip_forces(p, q, qdot), base.nip_forces(p, q, qdot), rtol=1e-12, atol=0)
    ja = variant_linearize(model, p)
    jb = variant_linearize(formulated(base), p)
    np.testing.assert_allclose(ja.D, jb.D, rtol=0, atol=1e-9 * np.max(np.abs(jb.D)))
    np.testing.assert_allclose(ja.stiffness, jb.stiffness, rtol=0, atol=1e-9 * np.max(np.abs(jb.stiffness)))


# --------------------------------------------------------------------------- E10: horizontal tangent


def test_horizontal_tangent_sticking_point_has_the_papers_speed_along_e_x():
    """At the variant's sticking point the surface velocity of Eq. (17a), v1 · e_x, equals v (and v1 · t for the faithful)."""
    base = get_model("two-roller")
    p0 = base.parameters()
    p = base.parameters(slip1=_slip_in_band(base, p0, 0), slip2=_slip_in_band(base, p0, 1))
    dq, dv = base.state_scales(p)
    q = np.array([0.6, 0.1, -0.6, 0.05]) * float(dq)
    qdot = np.array([0.05, 0.1, -0.05, 0.1]) * float(dv)
    spin1 = float(base.spins(p)[0])
    for model, along_x in ((variant_model("two-roller", ["horizontal-tangent"]), True), (base, False)):
        state = model.nip_state(p, q, qdot)
        s_st = float(state.faces[0].s_stick)
        assert 0.0 < s_st < float(state.s_hat)
        sa = float(two_roller_nip(p.r1, p.r2, p.h0, p.h1, *q).sin_alpha0)
        a0 = math.asin(sa)
        alpha1 = math.asin(s_st / p.r1) - a0  # Eq. (16a)
        # Eq. (17a): v1 = ẋ1 e_x + ẏ1 e_y + Ω1 e_z × r1 (-sin α1 e_x - cos α1 e_y)
        v1 = np.array([qdot[0] + spin1 * p.r1 * math.cos(alpha1), qdot[1] - spin1 * p.r1 * math.sin(alpha1)])
        direction = np.array([1.0, 0.0]) if along_x else np.array([math.cos(a0), sa])
        assert float(v1 @ direction) == pytest.approx(float(p.v), rel=1e-12)


def test_horizontal_tangent_frictionless_forces_by_quadrature():
    """µ = 0: Q = (∫F_bn tan α1 ds, P, ∫F_bn tan α2 ds, P) with the paper's angles α_i (Eq. (16)), by scipy quad."""
    base = get_model("two-roller")
    p = base.parameters(mu=0.0)
    model = variant_model("two-roller", ["horizontal-tangent"])
    dq, _ = base.state_scales(p)
    q = np.array([0.7, 0.1, -0.5, 0.05]) * float(dq)
    nip = two_roller_nip(p.r1, p.r2, p.h0, p.h1, *q)
    a0 = math.asin(float(nip.sin_alpha0))
    h_min, s_hat = float(nip.h_min), float(nip.s_hat)

    def load(s):
        return p.kby * (p.h1 - float(thickness_two_roller(p.r1, p.r2, h_min, s)))

    opts = dict(epsabs=0.0, epsrel=1e-12)
    big_p = quad(load, 0.0, s_hat, **opts)[0]
    t1 = quad(lambda s: load(s) * math.tan(math.asin(s / p.r1) - a0), 0.0, s_hat, **opts)[0]
    t2 = quad(lambda s: load(s) * math.tan(math.asin(s / p.r2) + a0), 0.0, s_hat, **opts)[0]
    expected = np.array([t1, big_p, t2, big_p])
    np.testing.assert_allclose(model.nip_forces(p, q, np.zeros(4)), expected, rtol=1e-10, atol=1e-10 * big_p)


# --------------------------------------------------------------------------- elastic recovery


@SETTINGS
@given(seed=st.integers(0, 2**31 - 1), name=st.sampled_from(["two-roller", "single-slip"]))
def test_elastic_recovery_is_the_faithful_nip_plus_its_mirror_image(seed, name):
    """Even load: P doubles; a roller with one regime over the nip gets T(regime) - T(other regime) (mirrored half)."""
    base = get_model(name)
    p = base.parameters()
    model = variant_model(name, ["elastic-recovery"])
    q, _ = _states(base, p, np.random.default_rng(seed))
    zero = np.zeros_like(q)
    flipped = base.parameters({k: -float(p[k]) for k in base.slip_keys})  # driven <-> driving
    a = model.nip_state(p, q, zero)
    b = base.nip_state(p, q, zero)
    c = base.nip_state(flipped, q, zero)
    np.testing.assert_allclose(a.faces[0].normal, 2.0 * np.asarray(b.faces[0].normal), rtol=1e-12)
    for fa, fb, fc in zip(a.faces, b.faces, c.faces, strict=True):
        expected = np.asarray(fb.tangential) - np.asarray(fc.tangential)
        np.testing.assert_allclose(fa.tangential, expected, rtol=1e-9, atol=1e-12 * np.max(np.abs(fb.normal)))


def test_elastic_recovery_sticking_models_double_the_normal_resultant():
    """Sticking models: the even load gives twice the normal resultant at any state."""
    for name in ("single-stick", "two-roller-stick"):
        base = get_model(name)
        p = base.parameters()
        q, qdot = _states(base, p, np.random.default_rng(3))
        a = variant_model(name, ["elastic-recovery"]).nip_state(p, q, qdot)
        b = base.nip_state(p, q, qdot)
        np.testing.assert_allclose(a.faces[0].normal, 2.0 * np.asarray(b.faces[0].normal), rtol=1e-12)
        assert np.all(np.asarray(a.s_exit) == -np.asarray(a.s_hat))


# --------------------------------------------------------------------------- E2, E7: printed closed forms


def test_printed_eq9a_replaces_only_the_sticking_point_damping():
    """Sticking point in the nip: D[x, x] = d_x + f_d as printed (closed form); everything else as without the variant."""
    base = get_model("single-slip")
    p0 = base.parameters()
    model = variant_model("single-slip", ["printed-eq9a"])
    ref = formulated(base)
    for slip, inside in ((_slip_in_band(base, p0, 0, 0.5), True), (-0.01, False)):
        p = base.parameters(slip=slip)
        a, b = variant_linearize(model, p), variant_linearize(ref, p)
        alpha_st = closed_forms.sticking_angle(p)
        assert (alpha_st is not None) == inside
        if inside:
            assert a.D[0, 0] == pytest.approx(p.dx + closed_forms.damping_fd_printed(p, alpha_st), rel=1e-14)
            assert b.D[0, 0] == pytest.approx(p.dx + closed_forms.damping_fd(p, alpha_st), rel=1e-6)
        else:
            assert a.D[0, 0] == b.D[0, 0]
        mask = np.ones((2, 2), bool)
        mask[0, 0] = False
        np.testing.assert_array_equal(a.D[mask], b.D[mask])
        np.testing.assert_allclose(a.stiffness, b.stiffness, rtol=1e-15)


def test_printed_eq30_flips_the_one_sided_coupling_only():
    """K[x, y] = k_bx r f_k3 as printed (= minus the derived one); eigenvalues unchanged (one-sided coupling)."""
    base = get_model("single-stick")
    p = base.parameters(slip=0.002)
    model = variant_model("single-stick", ["printed-eq30"])
    ref = formulated(base)
    a, b = variant_linearize(model, p), variant_linearize(ref, p)
    assert a.stiffness[0, 1] == pytest.approx(p.kbx * p.r * closed_forms.f_k3_printed(p), rel=1e-14)
    assert b.stiffness[0, 1] == pytest.approx(p.kbx * p.r * closed_forms.f_k3(p), rel=1e-6)
    mask = np.ones((2, 2), bool)
    mask[0, 1] = False
    np.testing.assert_allclose(a.stiffness[mask], b.stiffness[mask], rtol=1e-15)
    np.testing.assert_array_equal(a.D, b.D)
    la = variant_eigenanalysis(model, p).eigenvalues  # both in ordered_eigenvalues' order (real parts ±1e-14 undamped)
    lb = variant_eigenanalysis(ref, p).eigenvalues
    np.testing.assert_allclose(la, lb, rtol=1e-9)


def test_printed_eq9a_and_eq30_have_no_nonlinear_counterpart():
    """Their nonlinear forces are the faithful ones (the printed forms exist only as linearisations)."""
    for model_name, name in (("single-slip", "printed-eq9a"), ("single-stick", "printed-eq30")):
        base = get_model(model_name)
        p = base.parameters()
        q, qdot = _states(base, p, np.random.default_rng(5))
        forces = variant_model(model_name, [name]).nip_forces(p, q, qdot)
        np.testing.assert_array_equal(forces, formulated(base).nip_forces(p, q, qdot))


# --------------------------------------------------------------------------- E1: printed speed


def test_printed_speed_changes_the_default_of_v_only():
    """Default v = 800 m/s; an explicit v is used as given, and then the forces are the faithful ones."""
    for model_name in MODELS:
        base = get_model(model_name)
        model = variant_model(model_name, ["printed-speed"])
        assert float(model.parameters().v) == 800.0 and float(base.parameters().v) == pytest.approx(800.0 / 60.0)
        p = base.parameters(v=800.0)
        assert float(model.parameters(v=800.0).v) == 800.0
        q, qdot = _states(base, p, np.random.default_rng(7))
        assert _rel(model.nip_forces(p, q, qdot), base.nip_forces(p, q, qdot)) <= 1e-13
