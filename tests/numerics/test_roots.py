"""Roots on an axis: the batch Brent is SciPy's brentq bracket by bracket; the log-axis convention."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from calstudy.numerics.roots import RTOL, axis_xtol, brentq_many, root_on_axis, roots_on_axes


def test_brentq_many_returns_scipy_brentq_bit_for_bit() -> None:
    """Each bracket gives exactly brentq's root (same steps), whatever else is solved in the batch."""
    funcs = [
        lambda x: x**3 - 2.0 * x - 5.0,
        lambda x: math.cos(x) - x,
        lambda x: math.exp(x) - 10.0,
        lambda x: math.tanh(50.0 * (x - 0.3)) + 1e-3,
        lambda x: (x - 1.0) ** 5,
        lambda x: x,
    ]
    brackets = [(2.0, 3.0), (0.0, 1.0), (0.0, 5.0), (-1.0, 1.0), (0.0, 1.7), (-1.0, 0.5)]
    xtols = [1e-12, 1e-14, 2e-12, 1e-9, 1e-12, 1e-12]
    expected = [brentq(f, a, b, xtol=t, rtol=1e-10) for f, (a, b), t in zip(funcs, brackets, xtols, strict=True)]
    calls: list[int] = []

    def batch(index: np.ndarray, x: np.ndarray) -> np.ndarray:
        calls.append(len(x))
        return np.array([funcs[i](v) for i, v in zip(index, x, strict=True)])

    lo, hi = zip(*brackets, strict=True)
    got = brentq_many(batch, lo, hi, xtols, 1e-10)
    assert [float(g) for g in got] == expected
    assert max(calls) == 2 * len(funcs)  # both ends of every bracket in the first batch
    with pytest.raises(ValueError, match="different signs"):
        brentq_many(batch, [3.0], [4.0], [1e-12], 1e-10)


def test_roots_on_axes_are_root_on_axis_bit_for_bit() -> None:
    """The batch and the one-bracket route find the same root, in the logarithm on a log axis."""
    targets = np.array([0.3, 2.5e-6, 7.0, 4.0e3])
    lower, upper = [0.0, 1e-8, 1.0, 1e2], [1.0, 1e-4, 10.0, 1e5]
    log = [False, True, False, True]

    def f(index: np.ndarray, x: np.ndarray) -> np.ndarray:
        return np.tanh(3.0 * (x / targets[index] - 1.0))

    got = roots_on_axes(f, lower, upper, log)
    for i in range(len(targets)):
        one = root_on_axis(lambda x, i=i: float(f(np.array([i]), np.array([x]))[0]), lower[i], upper[i], log[i])
        assert got[i] == one
        assert got[i] == pytest.approx(targets[i], rel=1e-9)


def test_tolerances_are_those_of_the_axis() -> None:
    assert axis_xtol(1e-8, 10.0, True) == 1e-12
    assert axis_xtol(-300.0, 2.0, False) == pytest.approx(3e-12) and axis_xtol(0.1, 0.2, False) == 1e-14
    assert RTOL == 1e-10


def test_find_root_and_brentq_find_different_roots_in_a_bracket_with_three() -> None:
    """SciPy's elementwise find_root (Chandrupatla) and brentq (Brent) agree where a bracket holds one
    root; where it holds three they converge to different ones. Why the sweeps keep brentq_many
    (tests/studies/test_dense_map.py shows it on a grid line of the default study's map)."""
    from scipy.optimize.elementwise import find_root

    def f(x: np.ndarray) -> np.ndarray:
        return (x - 0.2) * (x - 0.5) * (x - 0.9)

    one = find_root(lambda x: x**3 - 2.0 * x - 5.0, (2.0, 3.0), tolerances={"xatol": 1e-14, "xrtol": RTOL}).x
    assert float(one) == pytest.approx(brentq(lambda x: x**3 - 2.0 * x - 5.0, 2.0, 3.0, xtol=1e-14, rtol=RTOL), rel=1e-10)
    chandrupatla = float(find_root(f, (0.0, 0.95), tolerances={"xatol": 1e-14, "xrtol": RTOL}).x)
    brent = brentq_many(lambda index, x: f(x), [0.0], [0.95], [1e-14], RTOL)[0]
    assert {round(chandrupatla, 9), round(brent, 9)} <= {0.2, 0.5, 0.9}
    assert abs(chandrupatla - brent) > 0.1
