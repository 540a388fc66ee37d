"""The models' premises (calstudy.physics.premises): each check holds somewhere and fails
somewhere, and the failing margin is recomputed by an independent route (the paper's
formulas with scipy quadrature or root-finding, closed forms, the roller torques)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad
from scipy.optimize import brentq

from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.linearization import linearize
from calstudy.physics.models import MODELS, get_model
from calstudy.physics.premises import (
    PREMISE_NAMES,
    applicable_premises,
    premises,
    quasi_stationary_margin,
    validity,
)

SOFT = {"slip1": 0.02, "slip2": 0.02, "kby": 5.0e9, "omega2": 96.13}  # config: soft_paper_flutter
BOTH_DRIVING = {"slip1": 0.01, "slip2": 0.01}


def _margins(name: str, q=None, qdot=None, frequencies=None, **overrides) -> dict[str, float]:
    model = get_model(name)
    p = model.parameters(overrides)
    return {k: float(v.margin) for k, v in premises(model, p, q, qdot, frequencies_hz=frequencies).items()}


def _frequencies(name: str, **overrides) -> np.ndarray:
    model = get_model(name)
    eig = eigenanalysis(linearize(model, model.parameters(overrides)))
    lam = eig.eigenvalues[: len(model.dofs)]
    return np.abs(lam.imag) / (2 * np.pi)


def _s_hat_two(p) -> float:
    """Nip length from Eq. (14), h(s_hat) = h1, by root-finding (steady state)."""
    h = lambda s: p.h0 + p.r1 + p.r2 - math.sqrt(p.r1**2 - s**2) - math.sqrt(p.r2**2 - s**2) - p.h1  # noqa: E731
    return brentq(h, 0.0, 0.5 * min(p.r1, p.r2), xtol=1e-16, rtol=1e-15)


def test_names_and_applicability():
    for model in MODELS.values():
        names = applicable_premises(model)
        assert set(names) <= set(PREMISE_NAMES) and list(names) == [n for n in PREMISE_NAMES if n in names]
        assert ("stick_zone_friction" in names) == (not model.has_friction) == ("paper_shear" in names)
        assert ("regime" in names) == model.has_friction
        checks = premises(model, model.parameters())
        assert list(checks) == list(names) and all(c.meaning for c in checks.values())


# -- stick-zone friction ---------------------------------------------------------------------
def _stick_ratio_small_angle(p, r: float) -> float:
    """Largest k_bx |u| / F_bn over the nip in the small-angle closed form.

    With β ≈ s/r, h - h_min ≈ s²/(2 R) (ŝ² = 2 R δ) and Eq. (27)'s shear
    u ≈ -a (ŝ - s) + (ŝ³ - s³)/(6 r²), a = 1 - v/(Ω r) = slip/(1 + slip), the ratio is
    (k_bx/k_by)(ŝ²/δ) |-a + (ŝ² + ŝ s + s²)/(6 r²)| / (ŝ + s).
    """
    delta = p.h1 - p.h0
    s_hat = math.sqrt(2 * delta * p.r1 * p.r2 / (p.r1 + p.r2))
    slip = p.slip1 if r == p.r1 else p.slip2
    a = slip / (1 + slip)
    s = np.linspace(0.0, s_hat, 20001)
    ratio = (p.kbx / p.kby) * (s_hat**2 / delta) * np.abs(-a + (s_hat**2 + s_hat * s + s**2) / (6 * r**2)) / (s_hat + s)
    return float(ratio.max())


@pytest.mark.parametrize("overrides", [{}, {"slip1": 0.02, "slip2": 0.02}, SOFT])
def test_stick_zone_friction_matches_the_small_angle_closed_form(overrides):
    model = get_model("two-roller-stick")
    p = model.parameters(overrides)
    expected = 1.0 - max(_stick_ratio_small_angle(p, p.r1), _stick_ratio_small_angle(p, p.r2)) / p.mu
    got = _margins("two-roller-stick", **overrides)["stick_zone_friction"]
    assert got == pytest.approx(expected, rel=3e-3, abs=3e-3)
    assert (got > 0) == (overrides == {})  # Table 1 at zero slip holds; 2 % slip and soft paper fail


def test_soft_paper_case_is_invalid_by_the_friction_limit():
    """Issue 8: k_by = 5e9 with the stiff default k_bx — the tangential nip force ≈ 100 × the normal one."""
    model = get_model("two-roller-stick")
    p = model.parameters(SOFT)
    state = model.nip_state(p, np.zeros(4), np.zeros(4))
    resultant_ratio = max(abs(float(f.tangential)) / float(f.normal) for f in state.faces)
    assert 80 < resultant_ratio < 130
    checks = premises(model, p)
    assert not checks["stick_zone_friction"].holds
    assert 1 - float(checks["stick_zone_friction"].margin) > resultant_ratio / p.mu  # pointwise ≥ resultant ratio
    # k_bx scaled with k_by (what soft paper means): the friction limit holds again at zero slip
    scaled = model.parameters({**SOFT, "slip1": 0.0, "slip2": 0.0, "kbx": 5e9 / 1.3})
    assert premises(model, scaled)["stick_zone_friction"].holds


# -- web force balance -----------------------------------------------------------------------
def _web_force_two_roller(p) -> tuple[float, float]:
    """Net force on the rollers along the web, and the rollers' torques / r, from Eq. (19) by quad.

    On each face N = F_bn/(cos β ± µ sin β); the normal force has the component N sin β along
    the web, the friction µN the component ∓µN cos β and the moment ∓µ r N about the axis
    (upper sign where the roller drives the paper).
    """
    s_hat = _s_hat_two(p)
    f_bn = lambda s: p.kby * (p.h1 - (p.h0 + p.r1 + p.r2 - math.sqrt(p.r1**2 - s**2) - math.sqrt(p.r2**2 - s**2)))  # noqa: E731
    total, torques = 0.0, 0.0
    for r, slip in ((p.r1, p.slip1), (p.r2, p.slip2)):
        assert slip < 0 or slip > 0.01 - 1e-12  # whole nip driven or driving here
        sign = 1.0 if slip > 0 else -1.0
        n = lambda s, r=r, sign=sign: f_bn(s) / (math.sqrt(1 - (s / r) ** 2) + sign * p.mu * s / r)  # noqa: E731
        along = lambda s, r=r, sign=sign, n=n: n(s) * (s / r - sign * p.mu * math.sqrt(1 - (s / r) ** 2))  # noqa: E731
        total += quad(along, 0.0, s_hat, epsabs=0, epsrel=1e-12)[0]
        torques += -sign * p.mu * quad(n, 0.0, s_hat, epsabs=0, epsrel=1e-12)[0]
    return total, torques


@pytest.mark.parametrize("overrides", [{}, BOTH_DRIVING])
def test_web_force_balance_from_the_paper_forces_and_torques(overrides):
    model = get_model("two-roller")
    p = model.parameters(overrides)
    net, torques = _web_force_two_roller(p)
    got = _margins("two-roller", **overrides)["web_force_balance"]
    assert got == pytest.approx(1.0 - abs(net) / p.web_tension_capacity, rel=1e-7)
    if overrides:
        # both rollers drive: the friction dominates, the net force is the rollers' torques / r
        # within the normal forces' share, and about 2 µ P (issue 8: 98 %)
        assert got < -40 and net == pytest.approx(torques, rel=0.05)
        normal = float(model.nip_state(p, np.zeros(4), np.zeros(4)).faces[0].normal)
        assert 0.95 < abs(net) / (2 * p.mu * normal) < 1.0
    else:
        assert got > 0  # one driven, one driving: the friction forces nearly cancel


def test_web_force_of_the_sticking_model_from_eq_27():
    model = get_model("single-stick")
    for slip, holds in ((0.0, True), (0.02, False)):
        p = model.parameters(slip=slip)
        spin = (1 + slip) * p.v / p.r
        a_hat = math.acos(1 - (p.h1 - p.h0) / p.r)  # Eq. (4)
        u = lambda a, p=p, spin=spin, a_hat=a_hat: p.r * (math.sin(a) - math.sin(a_hat)) + p.v * (a_hat - a) / spin  # noqa: E731
        t = quad(lambda a, u=u, p=p: p.kbx * u(a) * p.r * math.cos(a), 0.0, a_hat, epsabs=0, epsrel=1e-10)[0]  # Eq. (28a)
        got = _margins("single-stick", slip=slip)["web_force_balance"]
        assert got == pytest.approx(1 - 2 * abs(t) / p.web_tension_capacity, rel=1e-6, abs=1e-9)
        assert (got > 0) == holds


# -- contact and compression -----------------------------------------------------------------
@pytest.mark.parametrize("name", ["two-roller", "two-roller-stick"])
def test_contact_and_compression_from_eq_12(name):
    model = get_model(name)
    p = model.parameters()
    for q, contact_holds, compression_holds in (
        (np.zeros(4), True, True),
        (np.array([1e-3, 100e-6, -2e-3, 50e-6]), False, True),  # the gap opens beyond h1: lift-off
        (np.array([0.0, -15e-6, 0.0, -15e-6]), True, False),  # squeezed through the paper
    ):
        h_min = math.hypot(q[2] - q[0], p.r1 + p.r2 + p.h0 + q[1] + q[3]) - p.r1 - p.r2  # Eq. (12)
        m = _margins(name, q=q)
        expected = 1 - h_min / p.h1
        if model.has_friction and h_min < p.h1:
            s_hat = math.sqrt(2 * (p.h1 - h_min) * p.r1 * p.r2 / (p.r1 + p.r2))
            expected = min(expected, 1 - p.mu * s_hat / p.r1)
        assert m["contact"] == pytest.approx(expected, rel=1e-4)
        assert m["compression"] == pytest.approx(h_min / p.h1, rel=1e-6)
        assert (m["contact"] > 0, m["compression"] > 0) == (contact_holds, compression_holds)


# -- quasi-stationary nip --------------------------------------------------------------------
def test_quasi_stationary_nip_from_the_transit_time():
    model = get_model("two-roller")
    for v, holds in ((800 / 60, None), (1.0, False)):
        p = model.parameters(v=v)
        f = _frequencies("two-roller", v=v)
        transit = _s_hat_two(p) / v
        expected = 1 / (f * 10 * transit) - 1
        np.testing.assert_allclose(quasi_stationary_margin(model, p, f), expected, rtol=1e-9)
        got = _margins("two-roller", frequencies=f, v=v)["quasi_stationary_nip"]
        assert got == pytest.approx(expected.min(), rel=1e-9)
        low = f < 100.0
        slow = _margins("two-roller", frequencies=f[low], v=v)["quasi_stationary_nip"]
        if holds is False:
            assert slow < 0  # 1 m/s: the paper crawls through the nip, every mode fails
        else:
            # Table 1: the modes below 100 Hz hold by a factor 5 or more (Sec. 2's "about seventy
            # times" at 30 Hz); the ~185 Hz nip mode sits at the paper's own limit of ten
            assert slow > 4.0 and -0.01 < got < 0.0
    # without frequencies: the highest undamped bearing frequency (30.6 Hz)
    p = model.parameters()
    default = _margins("two-roller")["quasi_stationary_nip"]
    assert default == pytest.approx(1 / (30.6 * 10 * _s_hat_two(p) / p.v) - 1, rel=1e-9)


# -- geometry: nip angle, thin paper ---------------------------------------------------------
def test_nip_angle_and_thin_paper_from_eq_4():
    p = get_model("single-slip").parameters()
    a_hat = math.acos(1 - (p.h1 - p.h0) / p.r)  # Eq. (4)
    m = _margins("single-slip")
    assert m["nip_angle"] == pytest.approx(1 - a_hat / 0.1, rel=1e-9) and m["nip_angle"] > 0
    assert m["thin_paper"] == pytest.approx(1 - (p.h1 / p.r) / 0.01, rel=1e-12) and m["thin_paper"] > 0
    tight = _margins("single-slip", max_nip_angle=0.01, max_thickness_ratio=1e-4)
    assert tight["nip_angle"] == pytest.approx(1 - a_hat / 0.01, rel=1e-9) and tight["nip_angle"] < 0
    assert tight["thin_paper"] == pytest.approx(1 - (p.h1 / p.r) / 1e-4, rel=1e-12) and tight["thin_paper"] < 0
    two = get_model("two-roller").parameters()
    assert _margins("two-roller")["thin_paper"] == pytest.approx(1 - two.h1 / min(two.r1, two.r2) / 0.01, rel=1e-12)


# -- paper shear -----------------------------------------------------------------------------
@pytest.mark.parametrize(("slip", "holds"), [(0.0, True), (0.02, False)])
def test_paper_shear_at_the_nip_exit_from_eq_27(slip, holds):
    p = get_model("single-stick").parameters(slip=slip)
    spin = (1 + slip) * p.v / p.r
    a_hat = math.acos(1 - (p.h1 - p.h0) / p.r)
    u_exit = p.r * (0.0 - math.sin(a_hat)) + p.v * a_hat / spin  # Eq. (27) at α = 0
    got = _margins("single-stick", slip=slip)["paper_shear"]
    assert got == pytest.approx(1 - abs(u_exit) / p.h0 / p.shear_limit, rel=1e-6)
    assert (got > 0) == holds


# -- regime ----------------------------------------------------------------------------------
def test_regime_from_eq_5():
    model = get_model("single-slip")
    p = model.parameters()  # driven by the paper over the whole nip
    a_hat = math.acos(1 - (p.h1 - p.h0) / p.r)
    spin = (1 + p.slip) * p.v / p.r
    for xdot, holds in ((0.0, True), (0.02 * p.v, False)):  # the roller centre runs ahead: now it drives
        c = (p.v - xdot) / (spin * p.r)  # Eq. (5)
        got = _margins("single-slip", qdot=np.array([xdot, 0.0]))["regime"]
        assert got == pytest.approx((c - 1) / (1 - math.cos(a_hat)), rel=1e-6)
        assert (got > 0) == holds


# -- the cases and Table 1 -----------------------------------------------------------
def test_both_driving_is_invalid_by_the_web_force_only():
    m = _margins("two-roller", frequencies=_frequencies("two-roller", **BOTH_DRIVING)[:3], **BOTH_DRIVING)
    assert [k for k, v in m.items() if v <= 0] == ["web_force_balance"]


@pytest.mark.parametrize("name", list(MODELS))
def test_table1_premises(name):
    """Table 1 holds every premise but two findings stated in docs/premises.md: the ~200 Hz nip
    mode sits at the quasi-stationary limit of ten, and Sec. 2's symmetric single roller, driven
    by the paper on both faces, needs a web force far beyond the capacity."""
    f = _frequencies(name)
    m = _margins(name, frequencies=f[f < 100.0])
    failing = [k for k, v in m.items() if v <= 0]
    assert failing == (["web_force_balance"] if name == "single-slip" else [])
    assert -0.07 < _margins(name, frequencies=f)["quasi_stationary_nip"] < 0.0


# -- vectorisation ---------------------------------------------------------------------------
@settings(max_examples=15, deadline=None)
@given(
    st.lists(st.floats(1e9, 2e12), min_size=3, max_size=3),
    st.lists(st.floats(-0.05, 0.05), min_size=3, max_size=3),
    st.sampled_from(["two-roller-stick", "single-stick"]),
)
def test_batch_equals_point_by_point(kby, slip, name):
    model = get_model(name)
    keys = ("slip1", "slip2") if name.startswith("two") else ("slip",)
    over = {"kby": np.array(kby), **{k: np.array(slip) for k in keys}}
    p = model.parameters(over)
    batch = premises(model, p)
    for i in range(3):
        point = premises(model, model.parameters({k: float(v[i]) for k, v in over.items()}))
        for name_ in batch:
            assert float(batch[name_].margin[i]) == pytest.approx(float(point[name_].margin), rel=1e-12, abs=1e-12)
    valid, low = validity(batch)
    assert valid.shape == (3,) and np.all(valid == np.all([c.holds for c in batch.values()], axis=0))
    assert np.allclose(low, np.min([c.margin for c in batch.values()], axis=0))


def test_states_batch_equals_state_by_state():
    model = get_model("two-roller")
    p = model.parameters(kby=np.array([8.5e11, 1.2e12]))
    rng = np.random.default_rng(1)
    q = rng.normal(scale=2e-5, size=(2, 5, 4))
    qdot = rng.normal(scale=1e-3, size=(2, 5, 4))
    f = np.array([[17.0, 30.0], [18.0, 31.0]])
    batch = premises(model, p, q, qdot, frequencies_hz=f)
    for i in range(2):
        pi = model.parameters(kby=float(p.kby[i]))
        for j in range(5):
            point = premises(model, pi, q[i, j], qdot[i, j], frequencies_hz=f[i])
            for name in batch:
                assert float(batch[name].margin[i, j]) == pytest.approx(float(point[name].margin), rel=1e-12)
