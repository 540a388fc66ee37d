"""Time integration: the DOP853 tableau, convergence order, batching, the linear limit, the dataset format."""

from __future__ import annotations

import cmath
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from calstudy.data.netcdf import check_cf
from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.integrator import (
    DOP853_A,
    DOP853_B,
    DOP853_C,
    STABILITY_THETA,
    EquationsOfMotion,
    integrate_fixed_step,
    stability_function,
)
from calstudy.numerics.linearization import linearize
from calstudy.physics.models import get_model
from calstudy.studies.simulation import (
    COORDINATES,
    Run,
    modal_initial_state,
    modal_run,
    modal_time_step,
    premise_failures,
    simulate,
    trajectory_dataset,
)


@pytest.fixture(scope="module")
def two_roller():
    model = get_model("two-roller")
    p = model.parameters()
    return model, p, eigenanalysis(linearize(model, p))


def test_stability_function_is_eighth_order() -> None:
    """R(z) - e^z = O(z^9): halving z divides the error by 2^9 (independent of the table in the docstring)."""
    z = np.array([0.4j, 0.2j, -0.4, -0.2])
    err = np.abs(stability_function(z) - np.exp(z))
    assert 2**8.5 < err[0] / err[1] < 2**9.5
    assert 2**8.5 < err[2] / err[3] < 2**9.5


def test_stable_on_the_imaginary_axis_up_to_the_cap_and_beyond_rk4() -> None:
    """|R(iθ)| <= 1 on 0 < θ <= 5.5, past STABILITY_THETA; RK4 is already unstable at θ = 3."""
    theta = np.linspace(0.01, 5.5, 200)
    assert np.all(np.abs(stability_function(1j * theta)) <= 1.0 + 1e-15)
    assert STABILITY_THETA < 5.5
    rk4 = 1 + 3j + (3j) ** 2 / 2 + (3j) ** 3 / 6 + (3j) ** 4 / 24
    assert abs(rk4) > 1.0


def test_documented_stability_table_is_the_tableau() -> None:
    """docs/numerics.md's table of 1 - |R(iθ)| (RK4, DOP853) and DOP853's phase error is what the tableaux give."""
    text = (Path(__file__).resolve().parents[2] / "docs" / "numerics.md").read_text()
    section = text.split("\n## 1.", 1)[1].split("\n## ", 1)[0]  # the DOP853 section only
    rows = [line for line in section.splitlines() if re.match(r"^\| [0-9.]+ ", line)]
    assert len(rows) >= 4
    rk4_a, rk4_b = np.diag([0.5, 0.5, 1.0], -1), np.array([1.0, 2.0, 2.0, 1.0]) / 6
    for row in rows:
        theta, rk4, dop, phase = (float(cell.split()[0]) for cell in row.strip("|").split("|"))
        r8 = complex(stability_function(1j * theta))
        assert 1 - abs(complex(stability_function(1j * theta, rk4_a, rk4_b))) == pytest.approx(rk4, rel=0.05)
        assert 1 - abs(r8) == pytest.approx(dop, rel=0.05)
        assert abs(cmath.phase(r8) - theta) / theta == pytest.approx(phase, rel=0.05)


def test_fixed_step_integration_converges_at_eighth_order() -> None:
    """A damped oscillator against expm: the global error falls by ~2^8 when h is halved."""
    a = np.array([[0.0, 1.0], [-((2 * math.pi * 30) ** 2), -0.5]])
    z0 = np.array([[1.0, 0.0]])
    t_end = 0.2
    exact = scipy.linalg.expm(a * t_end) @ z0[0]
    errors = []
    for n in (60, 120):
        z = integrate_fixed_step(lambda z: z @ a.T, z0, t_end / n, n)
        errors.append(np.max(np.abs(z[-1, 0] - exact)))
    assert errors[1] < 1e-7
    assert errors[0] / errors[1] > 2**7.5


def test_members_march_at_their_own_steps() -> None:
    """Autonomous batch: member b reaches n_steps * h_b; thinning keeps every store_every-th state."""
    lam = np.array([-1.0, -1.0])
    h = np.array([0.01, 0.02])
    z = integrate_fixed_step(lambda z: z * lam[:, None], np.ones((2, 1)), h, 50, store_every=10)
    assert z.shape == (6, 2, 1)
    np.testing.assert_allclose(z[-1, :, 0], np.exp(-50 * h), rtol=1e-13)
    np.testing.assert_allclose(z[1, :, 0], np.exp(-10 * h), rtol=1e-13)


def test_bad_steps_are_refused() -> None:
    with pytest.raises(ValueError, match="time step"):
        integrate_fixed_step(lambda z: z, np.ones((1, 2)), -1e-3, 3)
    with pytest.raises(ValueError, match="n_steps"):
        integrate_fixed_step(lambda z: z, np.ones((1, 2)), 1e-3, -1)


@pytest.mark.parametrize("name", ["two-roller", "single-slip", "two-roller-stick"])
def test_equations_of_motion_match_generalized_forces(name: str) -> None:
    """The batched right-hand side equals M^-1 generalized_forces, also with one parameter point per member."""
    model = get_model(name)
    n = len(model.dofs)
    rng = np.random.default_rng(4)
    pts = [model.parameters().as_floats(), model.parameters(kby=1.1 * model.parameters().kby).as_floats()]
    pb = model.parameters({k: np.array([pt[k] for pt in pts]) for k in pts[0]})
    f = EquationsOfMotion(model, pb)
    z = rng.normal(scale=1e-7, size=(2, 2 * n))
    zdot = f(z)
    for i, pt in enumerate(pts):
        p = model.parameters(pt)
        acc = model.generalized_forces(p, z[i, :n], z[i, n:]) / np.diagonal(model.mass_matrix(p))
        np.testing.assert_allclose(zdot[i, n:], acc, rtol=1e-12, atol=1e-12 * np.max(np.abs(acc)))
        np.testing.assert_array_equal(zdot[i, :n], z[i, n:])
    assert f.evaluations == 1 and f.states == 2


def test_modal_initial_state_excites_one_pair_only(two_roller) -> None:
    """Re x_j has modal coordinates 1/2 (x_j) and its conjugate only; max |q| = amplitude."""
    model, _, eig = two_roller
    n = len(model.dofs)
    _, b = eig.system.first_order()
    for j in range(n):
        z0 = modal_initial_state(eig, j, 1e-8)
        assert np.max(np.abs(z0[:n])) == pytest.approx(1e-8, rel=1e-14)
        eta = np.conj(eig.left).T @ (b @ z0)
        others = np.delete(np.abs(eta), [j, j + n])
        assert np.all(others < 1e-10 * np.abs(eta[j]))
        assert abs(eta[j]) == pytest.approx(abs(eta[j + n]), rel=1e-9)
    with pytest.raises(ValueError, match="mode = 9"):
        modal_initial_state(eig, 9, 1e-8)
    with pytest.raises(ValueError, match="amplitude = -1"):
        modal_initial_state(eig, 0, -1.0)


def test_time_step_tied_to_mode_and_capped_by_highest_frequency(two_roller) -> None:
    _, _, eig = two_roller
    omega = np.abs(eig.eigenvalues[:4].imag)
    assert modal_time_step(eig, 3) == pytest.approx(2 * math.pi / (20 * omega[3]))
    assert modal_time_step(eig, 0) == pytest.approx(3.0 / omega[3])  # 20 steps per 17 Hz period would be unstable


def test_small_amplitude_motion_is_the_linear_solution(two_roller) -> None:
    """Nonlinear trajectory → exp(A t) z0 of the linearised system, with an error ∝ amplitude² (quadratic terms)."""
    model, p, eig = two_roller
    a, b = eig.system.first_order()
    gen = scipy.linalg.solve(b, a)
    gap = p.h1 - p.h0
    runs = [modal_run(model, p, eig, 3, eps * gap, case="t") for eps in (1e-3, 5e-4)]
    out = simulate(model, runs, 120)
    n = len(model.dofs)
    rel = []
    for run, ds in zip(runs, out, strict=True):
        t = ds["time"].values[::7]
        lin = np.stack([scipy.linalg.expm(gen * ti) @ run.z0 for ti in t])[:, :n]
        q = ds["q"].values[::7]
        rel.append(np.max(np.abs(q - lin)) / np.max(np.abs(lin)))
    assert rel[0] < 2e-3
    assert rel[0] / rel[1] == pytest.approx(2.0, rel=0.1)  # the deviation is nonlinear, not numerical


def test_trajectory_dataset_format(two_roller) -> None:
    model, p, eig = two_roller
    run = modal_run(model, p, eig, 1, 1e-8, case="nominal")
    (ds,) = simulate(model, [run], 30, store_every=3)
    check_cf(ds)
    assert ds["q"].dims == ("time", "dof") and list(ds["dof"].values) == list(model.dofs)
    assert list(ds["roller"].values) == ["upper", "lower"]
    assert ds.sizes["time"] == 11
    np.testing.assert_allclose(np.diff(ds["time"].values), 3 * run.time_step)
    for key in ("model", "case", "mode", "amplitude", "parameters", "integrator", "time_step", "coordinates"):
        assert key in ds.attrs
    assert ds.attrs["coordinates"] == COORDINATES
    assert json.loads(ds.attrs["parameters"])["kby"] == p.kby
    assert ds["in_contact"].dtype == np.int8 and np.all(ds["in_contact"].values == 1)
    # nominal regime: upper roller driven over the whole nip (0), lower drives it (1)
    np.testing.assert_array_equal(ds["s_stick_fraction"].values, np.array([[0.0, 1.0]] * 11))
    np.testing.assert_allclose(ds["nip_force"].values, model.nip_forces(p, ds["q"].values, ds["qdot"].values))


def test_lift_off_and_stick_models_in_the_dataset() -> None:
    """Lifted off: in_contact 0 and NaN sticking points; a stick model: NaN sticking points while in contact."""
    model = get_model("single-slip")
    p = model.parameters()
    gap = p.h1 - p.h0
    z0 = np.array([0.0, 1.5 * gap, 0.0, 0.0])
    (ds,) = simulate(model, [Run("lifted", p.as_floats(), z0, 1e-4)], 3)
    assert ds["in_contact"].values[0] == 0 and np.isnan(ds["s_stick_fraction"].values[0, 0])
    assert np.all(ds["nip_force"].values[0] == 0.0)
    stick = get_model("single-stick")
    ps = stick.parameters()
    (dst,) = simulate(stick, [Run("c", ps.as_floats(), np.zeros(4), 1e-4)], 2)
    assert np.all(dst["in_contact"].values == 1) and np.all(np.isnan(dst["s_stick_fraction"].values))
    assert list(dst["roller"].values) == ["roller"]


def test_dop853_tableau_satisfies_the_order_conditions() -> None:
    """SciPy's public DOP853 tableau: explicit, consistent (A 1 = c), and bᵀ A^k 1 = 1/(k+1)! for k < 8.

    The last is the linear-order part of the order-8 conditions: R(z) agrees with e^z up to z^8;
    the quadrature conditions bᵀ c^k = 1/(k+1), k < 8, are the bushy-tree part.
    """
    a, b, c = DOP853_A, DOP853_B, DOP853_C
    assert a.shape == (12, 12) and b.shape == (12,) and c.shape == (12,)
    assert np.all(np.triu(a) == 0.0)
    np.testing.assert_allclose(a.sum(axis=1), c, atol=1e-14)
    power = np.ones(12)
    for k in range(8):
        assert b @ power == pytest.approx(1.0 / math.factorial(k + 1), rel=1e-12)
        assert b @ c**k == pytest.approx(1.0 / (k + 1), rel=1e-12)
        power = a @ power
    assert abs(b @ power - 1.0 / math.factorial(9)) > 1e-3 / math.factorial(9)  # order 8, not 9
    with pytest.raises(ValueError):
        DOP853_A[1, 0] = 0.0  # read-only


# -- premises along a trajectory (issue 8) ------------------------------------------------------------


def _growing_states(eig, mode: int, amplitude: float, sigma: float, t: np.ndarray) -> np.ndarray:
    """``z(t) = a e^{σt} Re(x e^{iωt})`` with ``[q, q̇]`` consistent: a mode made to grow at rate σ."""
    n = len(eig.system.dofs)
    x = eig.right[:n, mode] / np.max(np.abs(np.real(eig.right[:n, mode])))
    s = sigma + 1j * eig.eigenvalues[mode].imag
    q = amplitude * np.real(np.exp(np.outer(t, [s])) * x)
    qdot = amplitude * np.real(s * np.exp(np.outer(t, [s])) * x)
    return np.concatenate([q, qdot], axis=1)


def _first_failure_directly(model, p, ds, frequency_hz: float) -> tuple[float, set[str]]:
    from calstudy.physics.premises import premises

    q, qdot = ds["q"].values, ds["qdot"].values
    checks = premises(model, p, q, qdot, frequencies_hz=np.array([frequency_hz]))
    fails = np.stack([np.broadcast_to(~(np.asarray(c.margin) > 0), q.shape[:1]) for c in checks.values()], axis=-1)
    any_time = np.any(fails, axis=-1)
    first = float(ds["time"].values[np.argmax(any_time)]) if np.any(any_time) else math.nan
    return first, {name for name, f in zip(checks, np.any(fails, axis=0), strict=True) if f}


def test_growth_until_the_stick_zone_friction_limit_is_reported_when_it_fails() -> None:
    """The two-roller sticking model, both surfaces 0.01 % fast, µ set 5 % above the steady state's
    largest tangential/normal load ratio (every premise holds at the steady state): its
    nip-squeezing mode grown until the tangential load exceeds µ·normal in the stick zone. The
    trajectory's margins are the direct evaluation, and the failure reported is the first time a
    directly evaluated margin is not positive: the friction limit, before lift-off."""
    from calstudy.physics.premises import premises

    model = get_model("two-roller-stick")
    # only the friction limit is at stake here: the quasi-stationary requirement relaxed from 10 to 5
    # transit times per period (the ~185 Hz squeezing mode is close to it) and the shear limit raised
    # tenfold (the exit shear strain grows as the squeeze thins the paper)
    shear_limit = 10.0 * float(model.parameters()["shear_limit"])
    slips = {"slip1": 1e-4, "slip2": 1e-4, "quasi_stationary_ratio": 5.0, "shear_limit": shear_limit}
    ratio = (1.0 - float(premises(model, model.parameters(mu=0.5, **slips))["stick_zone_friction"].margin)) * 0.5
    p = model.parameters(mu=1.05 * ratio, **slips)
    assert all(float(c.margin) > 0 for c in premises(model, p).values())
    eig = eigenanalysis(linearize(model, p))
    dofs = list(model.dofs)
    shapes = eig.right[:4, :4]
    mode = int(np.argmax(np.abs(shapes[dofs.index("y1")] + shapes[dofs.index("y2")]) / np.max(np.abs(shapes), axis=0)))
    f = abs(float(eig.eigenvalues[mode].imag)) / (2 * math.pi)
    t = np.linspace(0.0, 1.0, 2001)
    z = _growing_states(eig, mode, 1e-9, 15.0, t)  # from 1 nm to 3 mm: through the friction limit and lift-off
    ds = trajectory_dataset(model, p, t, z, case="grown", mode=mode, amplitude=1e-9, time_step=t[1], frequency_hz=f)
    check_cf(ds)
    checks = premises(model, p, ds["q"].values, ds["qdot"].values, frequencies_hz=np.array([f]))
    for name in ds["premise"].values:
        np.testing.assert_allclose(
            ds["premise_margin"].sel(premise=name).values, np.broadcast_to(checks[str(name)].margin, t.shape), rtol=1e-12
        )
    hold, first, failed = premise_failures(ds)
    expected_first, expected_failed = _first_failure_directly(model, p, ds, f)
    assert hold == 0 and 0.0 < first < 1.0
    assert first == expected_first and set(failed.split(",")) == expected_failed
    at_first = ds["premise_margin"].sel(time=first)
    assert [str(n) for n in ds["premise"].values if not float(at_first.sel(premise=n)) > 0] == ["stick_zone_friction"]
    assert np.all(ds["in_contact"].sel(time=first).values == 1)  # still on the paper


def test_small_run_holds_every_premise_and_reports_none(two_roller) -> None:
    model, p, eig = two_roller
    run = modal_run(model, p, eig, 2, 1e-8, case="nominal")
    (ds,) = simulate(model, [run], 40)
    assert ds["premise_margin"].dims == ("time", "premise")
    hold, first, failed = premise_failures(ds)
    expected_first, expected_failed = _first_failure_directly(model, p, ds, run.frequency_hz)
    assert (hold, failed) == (int(not expected_failed), ",".join(n for n in ds["premise"].values if n in expected_failed))
    assert (math.isnan(first) and math.isnan(expected_first)) or first == expected_first
