"""Eigenanalysis: known limits, eigenvector relations, condition numbers near Jordan blocks."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg

from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.linearization import linearize
from calstudy.physics.closed_forms import nip_entry_angle
from calstudy.physics.models import get_model

SLIP = get_model("single-slip")


def test_one_sided_coupling_keeps_the_diagonal_frequencies() -> None:
    """Eq. (10): triangular stiffness, no damping: λ = ±i sqrt(k_x/m), ±i sqrt((k_y + k_by r sin α̂)/m)."""
    p = SLIP.parameters()
    eig = eigenanalysis(linearize(SLIP, p))
    w_x = math.sqrt(p.kx / p.m)
    w_y = math.sqrt((p.ky + p.kby * p.r * math.sin(nip_entry_angle(p.r, p.h0, p.h1))) / p.m)
    got = eig.eigenvalues[eig.representatives]
    np.testing.assert_allclose(got.imag, [w_x, w_y], rtol=1e-9)
    np.testing.assert_allclose(got.real, 0.0, atol=1e-9 * w_y)


def test_right_and_left_eigenvectors_satisfy_the_pencil() -> None:
    model = get_model("two-roller")
    eig = eigenanalysis(linearize(model, model.parameters()))
    a, b = eig.system.first_order()
    for j, lam in enumerate(eig.eigenvalues):
        x, y = eig.right[:, j], eig.left[:, j]
        np.testing.assert_allclose(a @ x, lam * (b @ x), atol=1e-9 * np.abs(lam) * np.linalg.norm(b))
        np.testing.assert_allclose(np.conj(y) @ a, lam * (np.conj(y) @ b), atol=1e-9 * np.abs(lam) * np.linalg.norm(b))
        assert np.conj(y) @ b @ x == pytest.approx(1.0, rel=1e-10)
    # bi-orthogonality for distinct eigenvalues
    gram = np.conj(eig.left).T @ b @ eig.right
    np.testing.assert_allclose(gram, np.eye(8), atol=1e-8)


def test_growth_rate_frequency_damping_ratio_of_a_known_oscillator() -> None:
    """Bearing damping on an uncoupled mode: λ = -d/2m ± i sqrt(k/m - (d/2m)²)."""
    p = SLIP.parameters(dx=3000.0, mu=0.0)
    eig = eigenanalysis(linearize(SLIP, p))
    sigma = -3000.0 / (2 * p.m)
    wd = math.sqrt(p.kx / p.m - sigma**2)
    i = int(np.argmin(np.abs(eig.frequency_hz[eig.representatives] - wd / (2 * math.pi))))
    assert eig.growth_rate[i] == pytest.approx(sigma, rel=1e-9)
    assert eig.frequency_hz[i] == pytest.approx(wd / (2 * math.pi), rel=1e-12)
    assert eig.damping_ratio[i] == pytest.approx(-sigma / math.sqrt(p.kx / p.m), rel=1e-9)


def test_condition_number_blows_up_at_the_jordan_block() -> None:
    """Sec. 2: equal diagonal stiffness gives a double eigenvalue (Jordan block) in Eq. (10)."""
    p0 = SLIP.parameters()
    k_nip = p0.kby * p0.r * math.sin(nip_entry_angle(p0.r, p0.h0, p0.h1))
    conds = []
    for gap in (1e-2, 1e-4, 1e-6):
        kx = (p0.ky + k_nip) * (1 + gap)
        eig = eigenanalysis(linearize(SLIP, SLIP.parameters(kx=kx)))
        conds.append(eig.condition[eig.representatives].max())
    assert conds[0] < conds[1] < conds[2]
    assert conds[2] / conds[0] > 1e3  # ~ 1/sqrt(gap) growth of a defective pair


def test_sweep_eigenanalysis_is_batched() -> None:
    model = get_model("two-roller")
    d = np.array([0.5, 1.0, 2.0]) * 400
    p = model.parameters(d1x=d, d1y=d, d2x=d, d2y=d)
    eig = eigenanalysis(linearize(model, p))
    assert eig.eigenvalues.shape == (3, 8)
    one = eigenanalysis(linearize(model, model.parameters(d1x=800.0, d1y=800.0, d2x=800.0, d2y=800.0)))
    np.testing.assert_allclose(eig.eigenvalues[2], one.eigenvalues, rtol=1e-10)
    # Im >= 0 first, ascending
    f = eig.frequency_hz[:, :4]
    assert np.all(f >= 0) and np.all(np.diff(f, axis=-1) >= 0)


def test_representatives_are_one_eigenvalue_per_mode_and_the_rest_their_partners() -> None:
    """Oscillating modes: Im λ > 0 represents, the conjugate is the partner; a diverging pair (negative
    stiffness, two real λ): the larger represents. Batched, in ascending frequency."""
    from dataclasses import replace

    model = get_model("single-slip")
    system = linearize(model, model.parameters())
    # make the y-mode diverge: stiffness -k on y only, bearing damping keeps the x-mode oscillating
    k = np.array(system.K, copy=True)
    k[1, 1] = -k[1, 1]
    d = np.array(system.D, copy=True)
    d[0, 0] += 10.0
    eig = eigenanalysis(replace(system, K=k, D=d))
    rep = eig.eigenvalues[eig.representatives]
    rest = np.delete(eig.eigenvalues, eig.representatives)
    assert len(rep) == len(model.dofs) == 2
    assert rep[0].imag == 0.0 and rest[0].imag == 0.0 and rep[0].real > 0 > rest[0].real  # the diverging pair
    assert rep[1].imag > 0 and rest[1] == pytest.approx(np.conj(rep[1]), rel=1e-12)
    two = get_model("two-roller")
    batch = eigenanalysis(linearize(two, two.parameters(kby=np.array([8e11, 1.2e12]))))
    lam = batch.eigenvalues[:, batch.representatives]
    partners = np.delete(batch.eigenvalues, batch.representatives, axis=-1)
    assert np.all(lam.imag > 0) and np.all(np.diff(lam.imag, axis=-1) > 0)
    np.testing.assert_allclose(np.sort_complex(partners), np.sort_complex(np.conj(lam)), rtol=1e-12)


def test_table_prints_one_line_per_eigenvalue_and_keeps_the_rows() -> None:
    """``print(eig.table())`` is a table (heading, one line per ``Im λ >= 0`` eigenvalue), still a list of dicts."""
    model = get_model("two-roller")
    eig = eigenanalysis(linearize(model, model.parameters()))
    table = eig.table()
    assert isinstance(table, list) and all(isinstance(row, dict) for row in table)
    upper = eig.eigenvalues[eig.eigenvalues.imag >= 0]
    assert len(table) == len(upper) == 4
    lines = str(table).splitlines()
    assert len(lines) == 1 + len(table)
    assert "f [Hz]" in lines[0] and "sigma [1/s]" in lines[0]
    assert "{" not in str(table)  # not the repr of a list of dicts
    # each line shows its row's frequency and growth rate (read back from the text)
    for line, row, lam in zip(lines[1:], table, upper[np.argsort(upper.imag)], strict=True):
        f, sigma = (float(x) for x in line.split()[:2])
        assert f == pytest.approx(lam.imag / (2 * np.pi), abs=5e-5)
        assert sigma == pytest.approx(lam.real, rel=1e-5)
        assert row["frequency_hz"] == pytest.approx(f, abs=5e-5)


# -- the two routes (issue 12): standard eigenproblem of B⁻¹A, ggev pencil for ill-conditioned points -------------


def _assert_same_analysis(fast, ref, rtol: float) -> None:
    """Eigenvalues relative to |λ|, vectors and condition numbers relative to their size, per point."""
    scale = np.abs(ref.eigenvalues)
    assert np.all(np.abs(fast.eigenvalues - ref.eigenvalues) <= rtol * scale)
    for key in ("right", "left"):
        x, y = getattr(fast, key), getattr(ref, key)
        size = np.max(np.abs(y), axis=-2, keepdims=True)
        assert np.all(np.abs(x - y) <= rtol * size), key
    np.testing.assert_allclose(fast.condition, ref.condition, rtol=rtol)


@pytest.mark.parametrize(
    ("name", "overrides"),
    [
        ("two-roller", {"kby": np.linspace(4e11, 1.6e12, 40)}),
        ("two-roller", {"d1x": np.linspace(0.0, 3000.0, 20), "slip1": 1e-4}),
        ("single-slip", {"dx": np.array([0.0, 50.0, 500.0]), "slip": 1e-4}),
        ("single-stick", {"slip": np.array([-0.05, 0.0, 0.03])}),
        ("two-roller-stick", {"kby": np.array([4e11, 8.5e11, 1.6e12])}),
    ],
)
def test_standard_route_equals_the_pencil_route(name: str, overrides: dict) -> None:
    """Away from Jordan blocks the standard route keeps every point and agrees with ggev to 1e-10."""
    model = get_model(name)
    system = linearize(model, model.parameters(**overrides))
    fast = eigenanalysis(system)
    ref = eigenanalysis(system, method="pencil")
    assert not np.any(fast.pencil_points) and np.all(ref.pencil_points)
    _assert_same_analysis(fast, ref, 1e-10)


def test_compiled_vector_pass_equals_the_numpy_one(monkeypatch: pytest.MonkeyPatch) -> None:
    """The standard route's normalisation: compiled kernel and numpy version agree to 1e-12."""
    from calstudy.numerics import eigen
    from calstudy.physics.kernels import use_kernels

    model = get_model("two-roller")
    system = linearize(model, model.parameters(kby=np.linspace(4e11, 1.6e12, 30), slip2=5e-5))
    threshold = 1_500_000
    monkeypatch.setattr(eigen, "COMPILED_FINISH_MIN_SIZE", threshold)  # a threshold above this batch
    plain_small = eigenanalysis(system)  # a small batch: below the threshold
    calls = []
    compiled_finish = eigen._finish_compiled
    monkeypatch.setattr(eigen, "_finish_compiled", lambda *a: calls.append(1) or compiled_finish(*a))
    assert eigenanalysis(system).eigenvalues.shape == (30, 8) and not calls  # the numpy pass
    block = eigenanalysis(system, batch_points=-(-threshold // 64))  # a block of a large grid
    assert calls == [1]
    monkeypatch.setattr(eigen, "COMPILED_FINISH_MIN_SIZE", 30 * 8 * 8)
    compiled = eigenanalysis(system)
    assert calls == [1, 1]  # the compiled pass from this batch size on
    with use_kernels(False):
        plain = eigenanalysis(system)
    assert calls == [1, 1]
    _assert_same_analysis(compiled, plain, 1e-12)
    _assert_same_analysis(block, compiled, 0.0)
    _assert_same_analysis(plain_small, plain, 0.0)
    monkeypatch.setattr(eigen, "COMPILED_FINISH_MIN_SIZE", 0)  # the default: every batch compiled
    _assert_same_analysis(eigenanalysis(system), compiled, 0.0)
    assert calls == [1, 1, 1]


def _flutter_pair(gap: np.ndarray):
    """A 2-dof circulatory system ``m q̈ + [[k1, c], [-c, k2]] q = 0`` with ``c = (1 - gap)(k2 - k1)/2``.

    At ``gap = 0`` the stiffness matrix has a defective double eigenvalue: ``λ`` is a double,
    non-semisimple pair (a Jordan block, the coalescence of Sec. 2's flutter).
    """
    from calstudy.numerics.linearization import LinearSystem

    gap = np.asarray(gap, dtype=float)
    m, k1, k2 = 1000.0, 1.0e6, 2.0e6
    c = (1.0 - gap) * (k2 - k1) / 2.0
    zero = np.zeros_like(gap)
    stiffness = np.stack([np.stack([k1 + zero, c], -1), np.stack([-c, k2 + zero], -1)], -2)
    sym = 0.5 * (stiffness + np.swapaxes(stiffness, -1, -2))
    eye = np.broadcast_to(np.eye(2), stiffness.shape)
    return LinearSystem(
        "flutter pair", ("a", "b"), m * eye, 10.0 * eye, sym, stiffness - sym, np.zeros((*gap.shape, 2, 2, 2)), None
    )


def test_jordan_block_is_handed_over_to_the_pencil_route() -> None:
    """At the Jordan block the right-vector matrix is nearly singular: κ' passes the bound and ggev decides.

    There the standard route alone differs from ggev by far more than 1e-10 (both are only accurate to
    ~sqrt(ε) at a defective eigenvalue; ggev is the reference); a batch hands over only that point.
    """
    from calstudy.numerics.eigen import STANDARD_MAX_CONDITION, _standard_route

    at = _flutter_pair(0.0)
    kappa = _standard_route(at)[-1]
    assert kappa > STANDARD_MAX_CONDITION
    auto = eigenanalysis(at)
    ref = eigenanalysis(at, method="pencil")
    assert bool(auto.pencil_points)
    for key in ("eigenvalues", "right", "left", "condition"):
        np.testing.assert_array_equal(getattr(auto, key), getattr(ref, key))
    standard = eigenanalysis(at, method="standard")
    assert np.max(np.abs(standard.eigenvalues - ref.eigenvalues) / np.abs(ref.eigenvalues)) > 1e-10
    # a batch around the block: the far points stay on the standard route, the block goes to ggev
    gaps = np.array([1e-2, 1e-4, 0.0, 1e-4, 1e-2])
    batch = eigenanalysis(_flutter_pair(gaps))
    np.testing.assert_array_equal(batch.pencil_points, [False, False, True, False, False])
    np.testing.assert_array_equal(batch.eigenvalues[2], ref.eigenvalues)
    far = eigenanalysis(_flutter_pair(gaps[[0, 1, 3, 4]]), method="pencil")
    kept = batch.eigenvalues[[0, 1, 3, 4]]
    assert np.all(np.abs(kept - far.eigenvalues) <= 1e-10 * np.abs(far.eigenvalues))


def test_bad_eigen_method_names_the_key_and_value() -> None:
    from calstudy.physics.parameters import ParameterError

    model = get_model("single-slip")
    with pytest.raises(ParameterError, match=r"method.*qz"):
        eigenanalysis(linearize(model, model.parameters()), method="qz")


def test_full_mass_matrix_takes_the_general_standard_route() -> None:
    """A non-diagonal M (not in the paper's models; a variant might have one): M is solved for, same results as ggev."""
    from dataclasses import replace

    model = get_model("two-roller")
    system = linearize(model, model.parameters(kby=np.array([6e11, 1.2e12])))
    coupling = np.zeros((4, 4))
    coupling[0, 2] = coupling[2, 0] = 0.1 * 6447.0  # a mass coupling of the rollers' x
    full = replace(system, M=system.M + coupling)
    fast = eigenanalysis(full)
    assert not np.any(fast.pencil_points)
    _assert_same_analysis(fast, eigenanalysis(full, method="pencil"), 1e-10)


def test_singular_right_vectors_are_handed_over(monkeypatch) -> None:
    """Where LAPACK finds the right-vector matrix exactly singular, κ' is infinite: that point goes to ggev."""
    model = get_model("two-roller")
    system = linearize(model, model.parameters(kby=np.array([6e11, 8.5e11, 1.2e12])))
    inv = np.linalg.inv
    calls = []

    def failing_inv(a):
        calls.append(np.shape(a))
        if np.ndim(a) > 2 or len(calls) == 3:  # the batch, and the second point on its own
            raise np.linalg.LinAlgError("Singular matrix")
        return inv(a)

    monkeypatch.setattr(np.linalg, "inv", failing_inv)
    got = eigenanalysis(system)
    monkeypatch.setattr(np.linalg, "inv", inv)
    np.testing.assert_array_equal(got.pencil_points, [False, True, False])
    _assert_same_analysis(got, eigenanalysis(system, method="pencil"), 1e-10)


def test_batched_ggev_equals_scipy_eig_pencil_by_pencil() -> None:
    """The pencil route's LAPACK loop against scipy.linalg.eig: eigenvalues bit for bit, vectors to rounding."""
    from calstudy.numerics.eigen import _ggev

    rng = np.random.default_rng(3)
    a = rng.standard_normal((7, 6, 6))
    a[0] = np.diag([3.0, -1.0, 2.0, 0.5, -4.0, 1.5])  # a real spectrum: no complex pairs
    b = np.eye(6) + 0.1 * rng.standard_normal((7, 6, 6))
    lam, left, right = _ggev(a.reshape(7, 1, 6, 6), b.reshape(7, 1, 6, 6))
    assert lam.shape == (7, 1, 6) and left.shape == right.shape == (7, 1, 6, 6)
    assert np.any(lam.imag != 0)
    for k in range(7):
        ref_lam, ref_left, ref_right = scipy.linalg.eig(a[k], b[k], left=True, right=True)
        assert np.array_equal(lam[k, 0], ref_lam)
        np.testing.assert_allclose(right[k, 0], ref_right, rtol=0, atol=1e-14)
        np.testing.assert_allclose(left[k, 0], ref_left, rtol=0, atol=1e-14)
    a[3, 1, 2] = np.nan
    with pytest.raises(ValueError, match="infs or NaNs"):
        _ggev(a, b)
