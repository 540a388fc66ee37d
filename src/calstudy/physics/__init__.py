"""Physics layer: the paper's nip models as pure functions and small classes.

Parameters (validated, SI units), nip geometry, quadrature rules, the nonlinear nip forces and
the models that assemble them into generalised forces (Eqs. (1)–(30)). The independent
references live here too and are marked as such: ``closed_forms`` (the paper's closed-form
linearisations, Eqs. (8)–(11), (29)–(30)) and ``naive`` (per-state adaptive quadrature of the
paper's integrals), used only to cross-check the production route and sharing none of its
code. May import: numpy, scipy, numba (only ``calstudy.physics.kernels``, on first use), the
standard library and modules of this layer — nothing else of calstudy (it is the bottom layer).
No file I/O.
"""
