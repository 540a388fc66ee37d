"""Roots on a parameter axis: Brent's method, one bracket at a time or many brackets in one batch.

Where a growth rate crosses zero between two grid points (STUDY §5) the root is found on the
linearised model, not read off the grid. Every such root is found with the same convention
(:func:`axis_xtol`, :data:`RTOL`): Brent's method (:func:`scipy.optimize.brentq`), in the
logarithm of the axis value on a log axis. :func:`root_on_axis` finds one root;
:func:`roots_on_axes` finds many at once with :func:`brentq_many`, which runs the steps of
SciPy's ``brentq`` for every bracket and gathers the function evaluations of all of them into
one call per iteration (one batch of eigenanalyses), each root bit for bit the one ``brentq``
returns.

Why not :func:`scipy.optimize.elementwise.find_root`, which brackets many roots at once too: it is
Chandrupatla's method, not Brent's, and where a bracket holds more than one root the two
methods converge to different ones (a grid line of the ``stick_soft_paper`` map crosses
``max σ = 0`` three times between two grid points); the stored boundaries would move
(``tests/numerics/test_roots.py``, ``tests/studies/test_dense_map.py``).

Examples
--------
>>> round(root_on_axis(lambda x: x * x - 2.0, 1.0, 2.0, log=False), 12)
1.414213562373
>>> roots_on_axes(lambda index, x: x - np.array([2.0, 30.0])[index], [1.0, 10.0], [3.0, 100.0], [False, True]).round(9).tolist()
[2.0, 30.0]
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from typing import Any

import numpy as np
from scipy.optimize import brentq

__all__ = ["RTOL", "axis_xtol", "brentq_many", "root_on_axis", "roots_on_axes"]

#: Relative tolerance of every root on an axis (of its logarithm on a log axis).
RTOL = 1e-10


def axis_xtol(a: float, b: float, log: bool) -> float:
    """Absolute tolerance of a root between axis values ``a`` and ``b``: ``1e-12`` in the
    logarithm on a log axis, else ``1e-14`` of the bracket's scale (at least 1)."""
    return 1e-12 if log else 1e-14 * max(abs(a), abs(b), 1.0)


def root_on_axis(f: Callable[[float], float], a: float, b: float, log: bool) -> float:
    """The root of ``f`` between axis values ``a`` and ``b`` (signs of ``f`` differ): brentq,
    in the logarithm of the axis value where ``log``."""
    if log:
        return math.exp(brentq(lambda u: f(math.exp(u)), math.log(a), math.log(b), xtol=1e-12, rtol=RTOL))
    return brentq(f, a, b, xtol=axis_xtol(a, b, False), rtol=RTOL)


def roots_on_axes(
    f: Callable[[np.ndarray, np.ndarray], np.ndarray], lower: Sequence[float], upper: Sequence[float], log: Sequence[bool]
) -> np.ndarray:
    """:func:`root_on_axis` on many brackets at once: ``f(index, x)`` gets the indices of the
    brackets still iterating and one axis value each, and returns their function values."""
    log = np.asarray(log, bool)
    lo_u = np.array([math.log(v) if lg else float(v) for v, lg in zip(lower, log, strict=True)])
    hi_u = np.array([math.log(v) if lg else float(v) for v, lg in zip(upper, log, strict=True)])
    xtol = np.array([axis_xtol(a, b, lg) for a, b, lg in zip(lower, upper, log, strict=True)])

    def g(index: np.ndarray, u: np.ndarray) -> np.ndarray:
        return f(index, np.array([math.exp(v) if lg else v for v, lg in zip(u, log[index], strict=True)]))

    u = brentq_many(g, lo_u, hi_u, xtol, RTOL)
    return np.array([math.exp(v) if lg else v for v, lg in zip(u, log, strict=True)])


def brentq_many(
    f: Any, lower: Sequence[float], upper: Sequence[float], xtol: Sequence[float], rtol: float, maxiter: int = 100
) -> np.ndarray:
    """:func:`scipy.optimize.brentq` on many brackets at once, ``f`` evaluated for all of them in one batch.

    Each bracket runs the steps of SciPy's ``brentq`` (``scipy/optimize/Zeros/brentq.c``, Brent's
    method: inverse quadratic extrapolation, secant or bisection) in the same floating-point
    operations, so each root is the one ``brentq(g, a, b, xtol=..., rtol=...)`` returns for the
    same values of its function; only the calls are gathered: ``f(index, x)`` gets the indices
    of the brackets still iterating and one abscissa each and returns their function values.

    Raises
    ------
    ValueError
        ``f(a)`` and ``f(b)`` of a bracket have the same sign, or ``f`` returned NaN (as brentq).
    RuntimeError
        A bracket did not converge within ``maxiter`` iterations.
    """
    count = len(lower)
    steps = [_brent_steps(float(lower[i]), float(upper[i]), float(xtol[i]), float(rtol), maxiter) for i in range(count)]
    roots = np.full(count, np.nan)
    pending = {i: next(steps[i]) for i in range(count)}
    while pending:
        idx = np.fromiter(pending, dtype=int, count=len(pending))
        xs = [pending[i] for i in idx]
        sizes = [len(x) if isinstance(x, tuple) else 1 for x in xs]
        flat = np.array([v for x in xs for v in (x if isinstance(x, tuple) else (x,))], float)
        values = np.asarray(f(np.repeat(idx, sizes), flat), float)
        if np.isnan(values).any():
            raise ValueError(f"The function value at x={flat[np.isnan(values)][0]:f} is NaN; solver cannot continue.")
        pending = {}
        offsets = np.cumsum([0, *sizes])
        for j, i in enumerate(idx):
            v = values[offsets[j] : offsets[j + 1]]
            sent = (float(v[0]), float(v[1])) if sizes[j] == 2 else float(v[0])
            try:
                pending[int(i)] = steps[i].send(sent)
            except StopIteration as done:
                roots[i] = done.value
    return roots


def _brent_steps(xa: float, xb: float, xtol: float, rtol: float, maxiter: int) -> Iterator[Any]:
    """The steps of SciPy's C ``brentq`` for one bracket as a generator: yields abscissae, is sent their values."""
    xpre, xcur = xa, xb
    xblk, fblk, spre, scur = 0.0, 0.0, 0.0, 0.0
    fpre, fcur = yield (xpre, xcur)
    if fpre * fcur > 0:
        raise ValueError("f(a) and f(b) must have different signs")
    if fpre == 0:
        return xpre
    if fcur == 0:
        return xcur
    for _ in range(maxiter):
        if fpre != 0 and fcur != 0 and (math.copysign(1.0, fpre) < 0) != (math.copysign(1.0, fcur) < 0):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # interpolate
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:  # extrapolate
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):  # good short step
                spre, scur = scur, stry
            else:  # bisect
                spre = scur = sbis
        else:  # bisect
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0 else -delta)
        fcur = yield xcur
    raise RuntimeError(f"Failed to converge after {maxiter} iterations, value is {xcur}")
