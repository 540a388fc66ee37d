"""The damping paradox (issue 10): the map code against Ziegler's closed forms, the nip models against Eq. (10)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.linearization import linearize
from calstudy.physics.closed_forms import single_slip_matrices, single_stick_matrices
from calstudy.physics.models import get_model
from calstudy.studies.damping_paradox import (
    _ROOT_GRID,
    TABLE1_DAMPING,
    ZIEGLER_DAMPED_LIMIT,
    ZIEGLER_UNDAMPED_LOAD,
    _nearest_root,
    coincidence_stiffness,
    confirm_by_simulation,
    damping_study,
    fit_power_law,
    growth_rate_map,
    hurwitz_limit_load,
    nip_linearisation,
    single_roller_system,
    stability_boundary,
    two_roller_system,
    ziegler_pendulum,
)

SINGLE_CASES = [("single-slip", {"slip": -0.01}), ("single-slip", {"slip": 0.01}), ("single-stick", {})]


def _ziegler_load(c: float) -> float:
    offset = 1e-9 if c == 0 else 0.0  # undamped: σ = 0 below the flutter load, > 0 above
    return stability_boundary(lambda p: float(ziegler_pendulum(np.array(p), np.array(c)).max_growth_rate()[0]) - offset, 0.5, 3.0)


def test_ziegler_undamped_flutter_load_is_the_double_root():
    # det(K + N - λ M) = 2λ² + (2p - 7)λ + 1: a double root at p = (7 - 2√2)/2
    assert ZIEGLER_UNDAMPED_LOAD == pytest.approx(3.5 - math.sqrt(2.0), abs=1e-15)
    assert _ziegler_load(0.0) == pytest.approx(ZIEGLER_UNDAMPED_LOAD, abs=1e-8)


@pytest.mark.parametrize("c", [1e-3, 1e-5])
def test_ziegler_vanishing_damping_limit(c):
    """The damped flutter load by the map code tends to 41/28, not to the undamped 2.086 (the paradox)."""
    load = _ziegler_load(c)
    assert load == pytest.approx(ZIEGLER_DAMPED_LIMIT, abs=50 * c**2 + 1e-9)
    assert ZIEGLER_UNDAMPED_LOAD - load > 0.6


def test_ziegler_hurwitz_limit_is_41_over_28():
    """The Routh–Hurwitz route (polynomial coefficients, no eigen-solver) gives Ziegler's 41/28."""
    assert hurwitz_limit_load() == pytest.approx(41.0 / 28.0, abs=1e-13)
    # a different damper ratio moves the limit: it is a property of the damping's shape, not its size
    assert abs(hurwitz_limit_load(0.2) - 41.0 / 28.0) > 1e-3


def test_growth_rate_map_is_the_pointwise_value():
    loads, cs = np.array([1.0, 2.0, 2.5]), np.array([0.0, 0.1])
    sigma, _ = growth_rate_map(lambda load, c: ziegler_pendulum(load, c), load=loads, c=cs)
    assert sigma.shape == (3, 2)
    for i, p in enumerate(loads):
        for j, c in enumerate(cs):
            assert sigma[i, j] == pytest.approx(float(ziegler_pendulum(np.array(p), np.array(c)).max_growth_rate()[0]))


@pytest.mark.parametrize(("name", "overrides"), SINGLE_CASES)
def test_coincidence_against_the_closed_forms(name, overrides):
    """k_x,c from the numerical linearisation equals k_y + k_by r sin α̂0 of Eqs. (10)/(29) to 1e-8."""
    model = get_model(name)
    p = model.parameters(overrides)
    closed = single_slip_matrices(p) if name == "single-slip" else single_stick_matrices(p)
    k = closed[2]
    assert coincidence_stiffness(model, p) == pytest.approx(k[1, 1], rel=1e-8)


@pytest.mark.parametrize(("name", "overrides"), SINGLE_CASES)
def test_builder_equals_a_full_linearisation(name, overrides):
    """Bearing matrices added to the nip Jacobians = linearising the model with those bearing values."""
    model = get_model(name)
    lin = nip_linearisation(model, model.parameters(overrides))
    kc = coincidence_stiffness(model, lin.parameters, lin.system)
    built = single_roller_system(lin, detuning=np.array(0.003), dx=np.array(250.0), dy=np.array(70.0))
    full = linearize(model, model.parameters({**overrides, "kx": kc * 1.003, "dx": 250.0, "dy": 70.0}))
    np.testing.assert_allclose(built.S, full.stiffness, rtol=1e-9, atol=1e-9 * kc)
    np.testing.assert_allclose(built.D, full.D, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize(("name", "overrides"), SINGLE_CASES)
def test_diagonal_damping_gives_the_factorised_roots(name, overrides):
    """Upper-triangular K + N, diagonal D: max σ is that of (m s² + d_x s + S_xx)(m s² + d_y s + S_yy)."""
    model = get_model(name)
    lin = nip_linearisation(model, model.parameters(overrides))
    rng = np.random.default_rng(3)
    det = rng.uniform(-0.02, 0.02, 20)
    det[0] = 0.0  # the coincidence itself
    dx, dy = rng.uniform(0, 5 * TABLE1_DAMPING, (2, 20))
    dx[1] = 0.0
    sys = single_roller_system(lin, det, dx, dy)
    sigma, _ = sys.max_growth_rate()
    m = float(lin.parameters.m)
    for i in range(20):
        roots = np.concatenate([np.roots([m, sys.D[i, 0, 0], sys.S[i, 0, 0]]), np.roots([m, sys.D[i, 1, 1], sys.S[i, 1, 1]])])
        assert sigma[i] == pytest.approx(roots.real.max(), abs=1e-9 + 1e-9 * abs(roots.real.max()))
        assert sigma[i] <= 1e-9


@pytest.mark.parametrize("c", [0.0, 1.0, 400.0])
def test_nearest_root_from_a_batched_scan_is_the_point_by_point_walk(c):
    """The bracketing scan of :func:`damping_study` as one batch: each point's value as alone, the same roots as the walk."""
    model = get_model("single-slip")
    lin = nip_linearisation(model, model.parameters({"slip": 0.01}))

    def sigma(x: float) -> float:
        return float(single_roller_system(lin, np.array(x), TABLE1_DAMPING, TABLE1_DAMPING, np.array(c)).max_growth_rate()[0])

    found = []
    for side in (+1.0, -1.0):
        scan = np.concatenate([[0.0], side * _ROOT_GRID])
        scanned, _ = single_roller_system(lin, scan, TABLE1_DAMPING, TABLE1_DAMPING, np.array(c)).max_growth_rate()
        assert [sigma(x) for x in scan[::15]] == list(scanned[::15])  # bit for bit
        walked, batched = _nearest_root(sigma, side), _nearest_root(sigma, side, scanned)
        assert (math.isnan(walked) and math.isnan(batched)) or walked == batched
        found.append(walked)
    if c > 0:  # the inclined dashpot destabilises the coincidence: a root on each side
        for side, root in zip((+1.0, -1.0), found, strict=True):
            assert 0 < root < 1 and sigma(side * root * (1 - 1e-6)) > 0 > sigma(side * root * (1 + 1e-6))
    else:  # diagonal damping only: stable at the coincidence, no root
        assert all(math.isnan(r) for r in found)


def test_inclined_dashpot_at_the_coincidence_grows_as_its_square_root():
    """At the Jordan block a coupling of size ε moves the double eigenvalue by O(√ε) (σ ∝ d_c^½)."""
    model = get_model("single-slip")
    lin = nip_linearisation(model, model.parameters())
    # small enough for the O(√ε) law, large enough that the split pair is resolved in double precision
    dc = np.geomspace(1e-2, 1e1, 7)
    sys = single_roller_system(lin, 0.0, inclined=dc)
    sigma, _ = sys.max_growth_rate()
    m = float(lin.parameters.m)
    for i in range(dc.size):
        (a, e), (_, b) = sys.D[i]
        (k, c), (_, k2) = sys.S[i]
        # det = (m s² + a s + k)(m s² + b s + k2) - e s (e s + c) with s = ω0 z (O(1) coefficients)
        w = math.sqrt(k / m)
        a, b, e, c, k2 = a / (m * w), b / (m * w), e / (m * w), c / (m * w**2), k2 / (m * w**2)
        quartic = np.polysub(np.polymul([1.0, a, 1.0], [1.0, b, k2]), np.polymul([e, 0.0], [e, c]))
        assert sigma[i] == pytest.approx(w * np.roots(quartic).real.max(), rel=1e-4)
    p, _ = fit_power_law(dc, sigma)
    assert p == pytest.approx(0.5, abs=0.01)


def test_two_roller_single_damping_first_order_perturbation():
    """max σ with only d2y = d matches the first-order eigenvalue shift -λ y_vᴴ E q from the undamped vectors."""
    model = get_model("two-roller")
    p = model.parameters(d1x=0.0, d1y=0.0, d2x=0.0, d2y=0.0)
    lin = nip_linearisation(model, p)
    eig = eigenanalysis(lin.system)
    n = 4
    e = np.zeros((n, n))
    e[3, 3] = 1.0
    x, y = eig.right, eig.left
    shift = np.array([-eig.eigenvalues[j] * np.conj(y[n:, j]) @ e @ x[:n, j] for j in range(2 * n)])
    d = 10.0
    dampings = np.zeros(n)
    dampings[3] = d
    sys = two_roller_system(lin, dampings)
    moved = sys.eigenanalysis().eigenvalues
    predicted = eig.eigenvalues + d * shift
    j = int(np.argmax(predicted.real))
    assert predicted.real[j] > 0  # the first-order theory says d2y alone destabilises one mode
    assert float(moved.real.max()) == pytest.approx(float(predicted.real[j]), rel=1e-3)


def test_nonlinear_simulation_confirms_a_destabilised_point():
    model = get_model("single-slip")
    p0 = model.parameters()
    kc = coincidence_stiffness(model, p0)
    p = model.parameters(kx=kc, dx=TABLE1_DAMPING, dy=TABLE1_DAMPING)
    n = np.array([math.cos(math.pi / 4), math.sin(math.pi / 4)])
    out = confirm_by_simulation(model, p, TABLE1_DAMPING * np.outer(n, n), periods=20)
    assert out["growth_rate_linear"] > 0
    assert out["growth_rate_nonlinear"] == pytest.approx(out["growth_rate_linear"], rel=1e-6)


def test_damping_study_datasets():
    kw = dict(
        damping_max=2000.0,
        num=5,
        decades=4,
        detuning_max=0.02,
        detuning_num=5,
        angle=math.pi / 4,
        samples=50,
        seed=1,
        zero_fraction=0.25,
        simulate=False,
    )
    zds = damping_study("ziegler", None, {}, **kw)
    assert float(zds["undamped_critical_load"]) == pytest.approx(ZIEGLER_UNDAMPED_LOAD, abs=1e-8)
    sds = damping_study("single-slip", get_model("single-slip"), {}, **kw)
    assert float(sds["max_growth_rate_diagonal"]) <= 1e-9
    assert float(sds["nip_lower_coupling"]) == 0.0
    assert sds["growth_rate_equal"].dims == ("detuning", "damping")
    # the root-found boundary is where the map changes sign
    j = int(np.flatnonzero(np.isfinite(sds["boundary_detuning_high"].values))[-1])
    hi = float(sds["boundary_detuning_high"].values[j])
    lin = nip_linearisation(get_model("single-slip"), get_model("single-slip").parameters())
    c = float(sds["inclined_damping"].values[j])
    s_in, _ = single_roller_system(lin, np.array([0.99 * hi, 1.01 * hi]), TABLE1_DAMPING, TABLE1_DAMPING, c).max_growth_rate()
    assert s_in[0] > 0 > s_in[1]
    assert sds.sizes["premise"] > 0 and int(sds["valid"]) in (0, 1)
    tds = damping_study("two-roller", get_model("two-roller"), {}, **kw)
    assert tds["sampled_damping"].shape == (50, 4)
    assert float(tds["growth_rate_table1"]) < 0
    assert float(tds["max_growth_rate_found"]) == pytest.approx(float(tds["growth_rate_sample"].max()))
