"""Linearisation against the paper's closed forms (Eqs. (8)–(11), (29)–(30)), on both routes.

``METHODS``: the default (analytic Jacobians, :mod:`calstudy.physics.jacobians`) and the
numerical reference; ``tests/physics/test_jacobians.py`` compares the two with each other.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from calstudy.numerics.linearization import linearize, nip_jacobians
from calstudy.physics import closed_forms as cf
from calstudy.physics.models import MODELS, get_model

SLIP = get_model("single-slip")
STICK = get_model("single-stick")
METHODS = ["auto", "numerical"]


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


@pytest.mark.parametrize(
    ("slip", "regime"),
    [(-0.01, "driven"), (-0.3, "driven"), (0.01, "drives"), (0.5, "drives")],
)
@pytest.mark.parametrize("method", METHODS)
def test_eq10_without_sticking_point_both_signs(slip: float, regime: str, method: str) -> None:
    p = SLIP.parameters(slip=slip, dx=50.0, dy=20.0)
    assert regime in SLIP.regime(p)["roller"]
    sys = linearize(SLIP, p, method=method)
    m, d, k = cf.single_slip_matrices(p)
    assert _rel(sys.stiffness, k) < 1e-6
    np.testing.assert_array_equal(sys.M, m)
    np.testing.assert_allclose(sys.D, d, rtol=0, atol=1e-9)  # no ẋ dependence: only bearings
    assert sys.stiffness[1, 0] == pytest.approx(0.0, abs=1e-6 * k[1, 1])  # one-sided coupling


@pytest.mark.parametrize("fraction", [0.15, 0.4, 0.7, 0.9])
@pytest.mark.parametrize("method", METHODS)
def test_eq8_with_sticking_point_damping_and_coupling(fraction: float, method: str) -> None:
    """Sticking point at several positions in the nip: f_d (Leibniz) and f_k1."""
    (thr,) = SLIP.driving_threshold(SLIP.parameters())
    # cos(alpha_st) = 1/(1 + slip): place alpha_st at the given fraction of alpha_hat
    a_hat = cf.nip_entry_angle(0.345, 10e-6, 75e-6)
    slip = 1.0 / math.cos(fraction * a_hat) - 1.0
    assert 0 < slip < float(thr)
    p = SLIP.parameters(slip=slip)
    a_st = cf.sticking_angle(p)
    assert a_st == pytest.approx(fraction * a_hat, rel=1e-9)
    sys = linearize(SLIP, p, method=method)
    _m, d, k = cf.single_slip_matrices(p)
    assert _rel(sys.stiffness, k) < 1e-6
    assert sys.D[0, 0] == pytest.approx(d[0, 0], rel=1e-6)
    assert d[0, 0] > 0  # positive semidefinite damping from the moving sticking point


@pytest.mark.parametrize("method", METHODS)
def test_eq9a_printed_form_is_refuted_where_it_differs(method: str) -> None:
    """A wide nip (small roller, thick paper) separates the derived f_d from the printed one."""
    p = SLIP.parameters(r=0.01, h1=1.1e-3, h0=0.1e-3, mu=0.5, slip=0.05)
    a_st = cf.sticking_angle(p)
    assert a_st is not None
    numeric = linearize(SLIP, p, method=method).D[0, 0]
    derived = cf.damping_fd(p, a_st)
    printed = cf.damping_fd_printed(p, a_st)
    assert numeric == pytest.approx(derived, rel=1e-6)
    assert abs(printed - numeric) / numeric > 1e-2


@pytest.mark.parametrize("method", METHODS)
def test_eq30_sign_of_printed_result(method: str) -> None:
    """f_k3 from its defining derivative (Eq. (30), first line) is the negative of the printed result."""
    for slip in (-0.05, 0.0, 0.03):
        p = STICK.parameters(slip=slip)
        sys = linearize(STICK, p, method=method)
        _m, _d, k = cf.single_stick_matrices(p)
        assert _rel(sys.stiffness, k) < 1e-6
        assert cf.f_k3(p) == pytest.approx(-cf.f_k3_printed(p), rel=1e-12)
        assert sys.stiffness[0, 1] == pytest.approx(p.kbx * p.r * cf.f_k3(p), rel=1e-6)


def test_slip_models_do_not_depend_on_slip_size_without_sticking_point() -> None:
    """STUDY §2: while no sticking point is in the nip, Ω drops out of the linearised model."""
    model = get_model("two-roller")
    base = linearize(model, model.parameters())
    for s1, s2 in [(-0.001, 0.001), (-0.2, 0.3), (-0.9, 2.0)]:
        other = linearize(model, model.parameters(slip1=s1, slip2=s2))
        assert _rel(other.stiffness, base.stiffness) < 1e-9
        np.testing.assert_allclose(other.D, base.D, atol=1e-6)


def test_sticking_model_depends_on_spin() -> None:
    model = get_model("two-roller-stick")
    a = linearize(model, model.parameters())
    b = linearize(model, model.parameters(slip1=0.01))
    assert _rel(a.stiffness, b.stiffness) > 1e-4


@pytest.mark.parametrize("name", list(MODELS))
def test_step_halving_does_not_change_the_jacobian(name: str) -> None:
    model = get_model(name)
    p = model.parameters()
    dq, dqd, eq, _eqd = nip_jacobians(model, p, method="numerical")
    from calstudy.numerics.linearization import _choose_exponents

    exps = _choose_exponents(model, p, np.zeros(2 * len(model.dofs)))
    dq2, dqd2, _, _ = nip_jacobians(model, p, exponents=exps + math.log10(2.0), method="numerical")
    scale = np.max(np.abs(dq))
    assert np.max(np.abs(dq2 - dq)) < 1e-8 * scale
    assert np.max(np.abs(dqd2 - dqd)) < 1e-8 * max(np.max(np.abs(dqd)), 1.0)
    assert np.max(eq) < 1e-8 * scale


@pytest.mark.parametrize("method", METHODS)
def test_vectorised_sweep_equals_pointwise(method: str) -> None:
    model = get_model("two-roller")
    kby = np.array([4e11, 8.5e11, 1.6e12])
    swept = linearize(model, model.parameters(kby=kby), method=method)
    for i, value in enumerate(kby):
        single = linearize(model, model.parameters(kby=value), method=method)
        assert _rel(swept.stiffness[i], single.stiffness) < 1e-9
    ds = swept.to_xarray()
    assert ds["K"].dims == ("point_0", "dof", "dof_col") and ds["K"].attrs["units"] == "N/m"
    assert list(ds["dof"].values) == ["x1", "y1", "x2", "y2"]


def test_circulatory_part_exists_even_without_friction() -> None:
    """Sec. 2: the asymmetry of the stiffness matrix holds even for µ = 0."""
    p = SLIP.parameters(mu=0.0)
    sys = linearize(SLIP, p)
    assert abs(sys.N[0, 1]) > 1e-3 * abs(sys.K[1, 1])
