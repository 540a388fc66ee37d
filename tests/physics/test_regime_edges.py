"""Linearisation right up to the nip ends (issue 11, item 2).

A sticking point at a nip end makes the slip models' forces non-differentiable
at the steady state; on either side they are smooth. At distances 1e-13 … 1e-4
(in slip ratio) from both ends, on both sides, in every model with such ends
(single-slip; two-roller, each roller), the linearisation must give the
derivative of the side the steady state lies on:

* single-slip: the closed forms, Eq. (8) inside the nip and Eq. (10)-(11)
  outside (``physics.closed_forms``);
* two-roller, outside the nip: the result far away on the same side (the slip
  models do not depend on the slip's size without a sticking point in the nip);
* two-roller, inside near the entry: the forces are C¹ across the entry, so the
  inside result tends to the outside one linearly in the distance;
* two-roller, inside near the exit: the damping grows as ``1/sin α_st``
  (Leibniz's rule, as Eq. (9a)), so ``D sin α_st`` tends to a constant.

Before this fix the refused band was 1e-9 relative to the window and just
outside it the step crossed the end: an undamped marginal model was reported
unstable and the 17 Hz mode replaced by a spurious real pair.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.linearization import linearize
from calstudy.physics import closed_forms as cf
from calstudy.physics.models import EXIT_BAND, get_model
from calstudy.physics.parameters import ParameterError

SLIP = get_model("single-slip")
TWO = get_model("two-roller")
EPS = float(np.finfo(float).eps)
DISTANCES = [10.0**k for k in range(-13, -3)]


def _threshold(model, key: str) -> float:
    i = model.slip_keys.index(key)
    return float(model.driving_threshold(model.parameters())[i])


def _nip(model, **kw):
    p = model.parameters(**kw)
    sys = linearize(model, p)
    return sys.D - model.bearing_damping(p), sys.stiffness, p


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


@pytest.mark.parametrize("d", DISTANCES)
@pytest.mark.parametrize(("edge", "side"), [("exit", "outside"), ("exit", "inside"), ("entry", "inside"), ("entry", "outside")])
def test_single_slip_matches_closed_forms_up_to_the_nip_ends(edge: str, side: str, d: float) -> None:
    thr = _threshold(SLIP, "slip")
    slip = {("exit", "outside"): -d, ("exit", "inside"): d, ("entry", "inside"): thr - d, ("entry", "outside"): thr + d}[
        (edge, side)
    ]
    if (edge, side) == ("exit", "inside") and slip <= EXIT_BAND:
        with pytest.raises(ParameterError, match="slip"):
            SLIP.parameters(slip=slip)
        return
    p = SLIP.parameters(slip=slip)
    sys = linearize(SLIP, p)
    _m, d_cf, k_cf = cf.single_slip_matrices(p)
    assert _rel(sys.stiffness, k_cf) < 1e-8
    m_omega = float(p.m) * math.sqrt(float(p.kx) / float(p.m))
    if (edge, side) == ("exit", "inside"):
        # the input's own resolution: c = 1/(1 + slip) is known to ε, the damping ∝ 1/sqrt(slip)
        assert sys.D[0, 0] == pytest.approx(d_cf[0, 0], rel=1e-6 + 200 * EPS / d)
    else:
        assert abs(sys.D[0, 0] - d_cf[0, 0]) <= 1e-8 * (m_omega + abs(d_cf[0, 0]))


@pytest.mark.parametrize("d", DISTANCES)
@pytest.mark.parametrize("key", ["slip1", "slip2"])
def test_two_roller_outside_the_nip_equals_the_far_side(key: str, d: float) -> None:
    thr = _threshold(TWO, key)
    for slip, far in ((-d, -0.01), (thr + d, 0.01)):
        dn, k, _p = _nip(TWO, **{key: slip})
        dn_far, k_far, p = _nip(TWO, **{key: far})
        assert _rel(k, k_far) < 1e-10
        assert np.max(np.abs(dn - dn_far)) <= 1e-8 * float(p.m1) * float(p.omega1)


@pytest.mark.parametrize("key", ["slip1", "slip2"])
def test_two_roller_inside_near_the_entry_tends_to_the_outside_linearly(key: str) -> None:
    """C¹ across the entry: (inside - outside)/d is the same at every distance."""
    thr = _threshold(TWO, key)
    slopes = []
    for d in DISTANCES[:-3]:
        dn_in, k_in, _ = _nip(TWO, **{key: thr - d})
        dn_out, k_out, _ = _nip(TWO, **{key: thr + d})
        slopes.append((np.max(np.abs(k_in - k_out)) / d, np.max(np.abs(dn_in - dn_out)) / d))
    slopes = np.array(slopes)
    assert np.all(slopes > 0)
    np.testing.assert_allclose(slopes, np.broadcast_to(slopes[-1], slopes.shape), rtol=0.1)


@pytest.mark.parametrize("key", ["slip1", "slip2"])
def test_two_roller_inside_near_the_exit_follows_the_leibniz_law(key: str) -> None:
    """D ∝ 1/sin α_st as α_st → 0 (Eq. (9a)'s structure): D sin α_st tends to a constant."""
    j = 2 * TWO.slip_keys.index(key)
    laws = []
    for d in [x for x in DISTANCES if EXIT_BAND < x <= 1e-7]:
        dn, _k, _p = _nip(TWO, **{key: d})
        c = 1.0 / (1.0 + d)
        laws.append(dn[j, j] * math.sqrt(1.0 - c * c))
    assert laws[0] > 0
    np.testing.assert_allclose(laws, laws[-1], rtol=2e-3)


@pytest.mark.parametrize("slip", [0.0, 1e-14, 1e-12, EXIT_BAND])
def test_sticking_point_at_the_exit_within_resolution_is_refused(slip: float) -> None:
    with pytest.raises(ParameterError, match=r"slip = .* not allowed.*nip exit"):
        SLIP.parameters(slip=slip)


def test_sticking_point_at_the_entry_within_round_off_is_refused() -> None:
    thr = _threshold(SLIP, "slip")
    with pytest.raises(ParameterError, match="nip entry"):
        SLIP.parameters(slip=thr)


def test_issue_examples_marginal_stays_marginal_and_17_hz_mode_survives() -> None:
    """The three inputs of issue 11: σ = 0 within round-off; the 17 Hz mode is not a spurious real pair."""
    eig = eigenanalysis(linearize(SLIP, SLIP.parameters(slip=0.000188441300911741)))
    assert np.all(np.abs(eig.growth_rate) <= eig.growth_rate_tolerance)
    for model, key in ((SLIP, "slip"), (TWO, "slip1")):
        far = eigenanalysis(linearize(model, model.parameters(**{key: -0.01})))
        value = -3.7688e-13 if key == "slip" else -4.4e-13
        near = eigenanalysis(linearize(model, model.parameters(**{key: value})))
        np.testing.assert_allclose(near.eigenvalues, far.eigenvalues, rtol=1e-8, atol=1e-9)
        assert np.min(np.abs(near.frequency_hz[near.representatives] - 17.3)) < 0.2
