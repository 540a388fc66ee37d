"""Gauss–Legendre quadrature on many intervals at once.

The nip integrands of Eqs. (7), (21) and (28) are analytic between the nip
ends and a sticking point, so the integrals are split there and each piece is
integrated with a fixed Gauss–Legendre rule. At Table 1 values the nip is about
one degree wide (``s_hat/r`` of a few per cent, :func:`calstudy.physics.geometry.two_roller_nip`),
so the nearest singularity of the integrand (the branch point of ``sqrt(r² − s²)``
at ``s = r``) lies tens of nip lengths away and a handful of nodes already reaches
machine precision; the default of 8 nodes per piece has a wide margin (tested
against adaptive quadrature and against 40 nodes in ``tests/physics/test_forces.py``).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

__all__ = ["DEFAULT_NODES", "gauss_legendre", "reference_rule"]

DEFAULT_NODES = 8


@lru_cache(maxsize=16)
def reference_rule(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights of the ``n``-point Gauss–Legendre rule on [-1, 1]."""
    x, w = np.polynomial.legendre.leggauss(n)
    x.setflags(write=False)
    w.setflags(write=False)
    return x, w


def gauss_legendre(a: np.ndarray | float, b: np.ndarray | float, n: int = DEFAULT_NODES) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights mapping the rule onto ``[a, b]`` (broadcast over ``a``, ``b``).

    Returns arrays of shape ``broadcast(a, b).shape + (n,)``; an empty interval
    (``a == b``) gets zero weights, so a piece of the nip that does not exist
    (no sticking point) contributes nothing.

    >>> s, w = gauss_legendre(0.0, 2.0, 4)
    >>> round(float(np.sum(w * s**3)), 12)
    4.0
    """
    x, w = reference_rule(n)
    a = np.asarray(a, dtype=float)[..., None]
    b = np.asarray(b, dtype=float)[..., None]
    half = 0.5 * (b - a)
    return a + half * (x + 1.0), half * w
