"""The fast delay route (issue 12) against the reference route and against independent counts.

:func:`calstudy.numerics.variant_routes.delay_eigenanalysis` continues every root on its own homotopy
schedule by batched elimination on ``det P(λ)`` and screens for missed roots by the argument principle;
:func:`delay_eigenanalysis_reference` is the route before (LAPACK, the batch's step count, collocation at
every point). Checked here: the same roots and flags as the reference along sweeps and delays, the
elimination against LAPACK, ``det P`` against ``det Δ`` and a finite difference, the root count against
the collocation's roots, and that a root the continuation misses (a genuine one at a long delay, and a
planted one: two paths merged) is found by the collocation where the count sends it.

``.venv/bin/python tests/numerics/test_delay_route.py`` prints the numbers quoted in ``docs/variants-dynamic.md``.
"""

from __future__ import annotations

import numpy as np
import pytest

from calstudy.numerics import delay_roots
from calstudy.numerics import variant_routes as vr
from calstudy.numerics.variant_routes import (
    delay_collocation_eigenvalues,
    delay_eigenanalysis,
    delay_eigenanalysis_reference,
    delay_system,
    root_count,
)
from calstudy.physics.variants import variant_model

DAMPING_KEYS = ("d1x", "d1y", "d2x", "d2y")


def _model():
    return variant_model("two-roller", ["transit-lag"])


def _sweeps(model, step: float = 0.25) -> dict[str, object]:
    """Coarse versions of the study's two sweeps (d/d0 from 0 to 4, k_by/k_by0 from 0.25 to 4) and a delay sweep."""
    p0 = model.parameters()
    d = np.arange(0.0, 4.0 + 1e-9, step)
    kby = np.arange(0.25, 4.0 + 1e-9, step)
    return {
        "damping": model.parameters({k: float(p0[k]) * d for k in DAMPING_KEYS}),
        "bedding": model.parameters(kby=float(p0["kby"]) * kby),
        "lag": model.parameters(lag_factor=np.array([0.0, 0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 40.0])),
    }


def _compare(fast, ref) -> dict[str, float]:
    """Largest relative differences of the roots (to ``|λ|``), condition numbers and collocated untracked roots."""
    lam = np.abs(fast.eigenvalues - ref.eigenvalues) / np.abs(ref.eigenvalues)
    cond = np.abs(fast.condition - ref.condition) / ref.condition
    ran = np.isnan(np.asarray(fast.untracked_bound))
    both = ran & np.isfinite(ref.untracked_growth_rate)
    untracked = np.abs(np.asarray(fast.untracked_eigenvalue)[both] - np.asarray(ref.untracked_eigenvalue)[both])
    return {
        "roots": float(lam.max()),
        "condition": float(cond.max()),
        "untracked": float(np.max(untracked / np.abs(np.asarray(ref.untracked_eigenvalue)[both]), initial=0.0)),
        "collocated_points": int(np.count_nonzero(ran & (np.asarray(fast.delay) > 0))),
        "points": int(np.asarray(fast.delay).size),
    }


@pytest.mark.parametrize("sweep", ["damping", "bedding", "lag"])
def test_fast_route_equals_the_reference_route(sweep):
    model = _model()
    p = _sweeps(model)[sweep]
    fast, ref = delay_eigenanalysis(model, p), delay_eigenanalysis_reference(model, p)
    diff = _compare(fast, ref)
    assert diff["roots"] < 1e-10
    assert diff["condition"] < 1e-6
    # where the count sent the point to the collocation, the same untracked root as the reference
    ran = np.isnan(np.asarray(fast.untracked_bound))
    assert np.array_equal(np.isfinite(fast.untracked_growth_rate[ran]), np.isfinite(ref.untracked_growth_rate[ran]))
    assert diff["untracked"] < 1e-10
    # where it did not, the reference's collocation (at every point) finds no untracked root right of the line
    screened = np.isfinite(np.asarray(fast.untracked_bound))
    assert np.all(ref.untracked_growth_rate[screened] < fast.untracked_bound[screened])
    assert np.all(fast.untracked_growth_rate[screened] == -np.inf)
    # the line is left of the least stable continued root (and of every one at these points)
    delayed = screened & (fast.delay > 0)
    assert np.all(fast.untracked_bound[delayed] < fast.growth_rate[delayed].min(axis=-1))


def test_elimination_gives_lapacks_determinant_and_trace():
    rng = np.random.default_rng(12)
    a = rng.normal(size=(50, 4, 4)) + 1j * rng.normal(size=(50, 4, 4))
    a[0, :, 0] = 0.0  # needs the pivoting: a zero first column
    a[0, :, 0] = [0.0, 0.0, 1e-3, 2.0]
    b = rng.normal(size=(50, 4, 4)) + 1j * rng.normal(size=(50, 4, 4))
    det, trace = delay_roots._det_and_trace(a, b)
    assert np.allclose(det, np.linalg.det(a), rtol=1e-12, atol=0)
    assert np.allclose(trace, np.trace(np.linalg.solve(a, b), axis1=-2, axis2=-1), rtol=1e-11, atol=0)
    singular = np.array([[[1.0, 2.0], [2.0, 4.0]]], complex)
    det0, trace0 = delay_roots._det_and_trace(singular, np.eye(2)[None] + 0j)
    assert det0[0] == 0 and not np.isfinite(trace0[0])


@pytest.mark.parametrize("variants", [["transit-lag"], ["free-spin"]])
def test_quasi_polynomial_determinant_is_that_of_the_first_order_form(variants):
    """``λ^{k-n} det P(λ) = det Δ(λ)`` (also with a cyclic coordinate, k < n) and its log-derivative."""
    model = variant_model("two-roller", variants)
    p = model.parameters()
    ds = delay_system(model, p, delay=5.4e-4)  # the free roller's angle is cyclic: k = n - 1
    mech = delay_roots._Mechanical.of(ds)
    assert mech.deficit == (1 if "free-spin" in variants else 0)
    lam = np.array([-30.0 + 200.0j, 150.0 + 1000.0j, -2000.0 + 5000.0j, 40.0])
    det, dlog = mech.log_derivative(np.zeros(lam.size, int), lam)
    delta, _ = ds.characteristic(lam)
    assert np.allclose(det, np.linalg.det(delta), rtol=1e-10, atol=0)
    h = 1e-4 * np.abs(lam)
    up, _ = ds.characteristic(lam + h)
    down, _ = ds.characteristic(lam - h)
    numerical = (np.linalg.det(up) - np.linalg.det(down)) / (2 * h) / np.linalg.det(delta)
    assert np.allclose(dlog, numerical, rtol=1e-6)


@pytest.mark.parametrize("lag", [0.5, 1.0])
def test_root_count_agrees_with_the_collocation_roots(lag):
    """The argument principle's count right of a line = the collocation's roots (48 nodes) right of it."""
    model = _model()
    p = model.parameters(lag_factor=lag)
    ds = delay_system(model, p)
    tau = float(ds.tau)
    roots = delay_collocation_eigenvalues(model, p, nodes=48)
    roots = roots[np.abs(roots) * tau < 12.0]  # resolved; the lines below keep ρ(s) τ under 12
    re = np.sort(np.unique(np.round(roots.real, 6)))
    lines = 0.5 * (re[:-1] + re[1:])  # between distinct real parts: no root on the contour
    lines = np.append(lines[(lines > -1.5 / tau) & (np.diff(re) > 1e-3)], [-1.2 / tau, 1.5 * re.max()])
    assert lines.size >= 5
    for s in lines:
        assert delay_roots._root_radius(ds, np.array([s]))[0] * 1.1 * tau < 12.0
        assert float(root_count(ds, s)) == np.count_nonzero(roots.real > s)


def test_a_root_the_continuation_misses_at_a_long_delay_is_found():
    """At 20 transit times a root that is no quasi-stationary one grows; the count sends the point to the collocation."""
    model = _model()
    p = model.parameters(lag_factor=20.0)
    fast = delay_eigenanalysis(model, p)
    assert np.isnan(fast.untracked_bound)  # the count did not match the continued roots
    assert fast.untracked_growth_rate > 0.0
    assert fast.untracked_growth_rate > fast.growth_rate.min()
    ref = delay_eigenanalysis_reference(model, p)
    assert fast.untracked_eigenvalue == pytest.approx(ref.untracked_eigenvalue, rel=1e-12)
    # it is a root of det Δ that no continued root is
    lam = np.array([fast.untracked_eigenvalue])
    delta, _ = delay_system(model, p).characteristic(lam)
    assert np.linalg.cond(delta[0]) > 1e10
    assert np.min(np.abs(fast.eigenvalues - lam[0])) > 1e-3 * abs(lam[0])


def test_a_planted_missed_root_is_found(monkeypatch):
    """Continuation paths merged onto other roots (the nip mode's pair lost): the screen refuses, the collocation finds it."""
    model = _model()
    p = model.parameters()
    homotopy = vr._homotopy

    def merged(ds, lam0):
        lam = homotopy(ds, lam0).copy()
        growing = np.argsort(lam.real)[-2:]  # the nip mode's pair: both paths merged onto other roots
        merged.missed = lam[growing]
        lam[growing] = lam[np.argsort(lam.real)[:2]]
        return lam

    monkeypatch.setattr(vr, "_homotopy", merged)
    eig = delay_eigenanalysis(model, p)
    assert np.isnan(eig.untracked_bound)
    assert eig.untracked_growth_rate > eig.growth_rate.max()  # the least stable root is the missed one
    assert np.min(np.abs(merged.missed - eig.untracked_eigenvalue)) < 1e-12 * abs(eig.untracked_eigenvalue)
    # and the count alone, with the tracked set short of that root, differs
    ds = delay_system(model, p)
    true = homotopy(ds, vr._pencil_roots(ds)[0])
    _, ok = vr._screen(ds, true)
    assert bool(ok)
    _, ok = vr._screen(ds, np.delete(true, np.argmax(true.real * (true.imag > 0))))
    assert not bool(ok)


def _numbers() -> None:
    """Print the comparison with the reference route on the study's sweeps (step 0.01) and the delay sweep."""
    import time

    model = _model()
    for name, p in _sweeps(model, step=0.01).items():
        t0 = time.process_time()
        fast = delay_eigenanalysis(model, p)
        t1 = time.process_time()
        ref = delay_eigenanalysis_reference(model, p)
        t2 = time.process_time()
        diff = _compare(fast, ref)
        print(
            f"{name}: {diff['points']} points, CPU fast {t1 - t0:.2f} s, reference {t2 - t1:.2f} s; largest relative "
            f"difference: roots {diff['roots']:.1e}, condition {diff['condition']:.1e}, untracked {diff['untracked']:.1e}; "
            f"collocation at {diff['collocated_points']} points; line s in "
            f"[{np.nanmin(fast.untracked_bound):.4g}, {np.nanmax(fast.untracked_bound):.4g}] 1/s"
        )
    for lag in (1.0, 20.0):
        p = model.parameters(lag_factor=lag)
        fast, ref = delay_eigenanalysis(model, p), delay_eigenanalysis_reference(model, p)
        print(
            f"lag_factor {lag:g}: fast untracked_bound {float(fast.untracked_bound):.4g}, untracked root "
            f"{complex(fast.untracked_eigenvalue):.6g}; reference untracked root {complex(ref.untracked_eigenvalue):.6g}"
        )


if __name__ == "__main__":
    _numbers()
