"""The eigen stage's vector pass, numpy against compiled, in a fresh process (docs/numerics.md).

    .venv/bin/python scripts/bench_eigen_finish.py POINTS numpy|compiled

Times one call of ``calstudy.numerics.eigen``'s pass that normalises and orders the right and
left vectors of ``POINTS`` random 8 × 8 first-order systems (4 degrees of freedom), wall and CPU.
Run it once per route in a new process each: the compiled route's time then includes numba's
first call (import and cache load), which is what decides ``COMPILED_FINISH_MIN_SIZE``.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from calstudy.numerics import eigen


def main() -> None:
    points, route = int(sys.argv[1]), sys.argv[2]
    if route not in ("numpy", "compiled"):
        raise SystemExit(f"route must be numpy or compiled, not {route!r}")
    rng = np.random.default_rng(0)
    size, dofs = 8, 4
    system = rng.standard_normal((points, size, size))
    lam, vec = np.linalg.eig(system)
    lam, vec = lam.astype(complex), vec.astype(complex)
    inv = np.linalg.inv(vec)
    order = eigen.ordered_eigenvalues(lam)
    weights, masses = rng.uniform(1, 2, points), rng.uniform(1, 2, (points, dofs))
    t0, c0 = time.perf_counter(), time.process_time()
    if route == "numpy":
        eigen._finish_numpy(lam, vec, inv, order, weights, None, masses)
    else:
        eigen._finish_compiled(lam, vec, inv, order, weights, masses)
    print(f"{points} points, {route}: {time.perf_counter() - t0:.3f} s wall, {time.process_time() - c0:.3f} s CPU")
    print(f"points x (2n)^2 = {points * size**2:.3g} (COMPILED_FINISH_MIN_SIZE = {eigen.COMPILED_FINISH_MIN_SIZE:.3g})")


if __name__ == "__main__":
    main()
