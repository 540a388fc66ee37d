"""calstudy: self-excited vibrations of paper calenders as a stability problem.

Implements the models of Spelsberg-Korspeter, Hochlenert and Hagedorn,
*Self-Excitation Mechanisms in Paper Calenders Formulated as a Stability
Problem* (Technische Mechanik): nonlinear nip forces, their linearisation,
eigenanalysis, sweeps and nonlinear verification simulations.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("calstudy")
except PackageNotFoundError:  # pragma: no cover - running from a source tree
    __version__ = "0+unknown"

__all__ = ["__version__"]
