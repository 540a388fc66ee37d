"""The mechanism study's sentences (``mechanism.*``), filled by :mod:`calstudy.text.mechanism`. Markdown."""

from __future__ import annotations

__all__ = ["TEMPLATES"]

TEMPLATES: dict[str, str] = {
    # -- the mechanism summary (Markdown) -----------------------------------------------------------
    "mechanism.heading": "Mechanism: {model}",
    "mechanism.unknown": "?",
    "mechanism.intro": (
        "First-order analysis at one parameter point. **Re c** of a matrix entry is the change of σ if that entry "
        "doubled; positive: the entry destabilises. The contributions add up to the eigenvalue as λ = Σ c(D) + "
        "2 Σ c(K+N). Entry [i, j] is the term of equation i (row) in displacement or velocity j (column). The "
        "**elasticity** p ∂σ/∂p is the change of σ per 100 % change of the parameter p, all others (stiffnesses "
        "included) held; negative: raising p stabilises."
    ),
    "mechanism.not_perturbed": " Not perturbed: {parameters} (zero, or only setting default stiffnesses).",
    "mechanism.parameter": "`{name}`",
    "mechanism.point": " The analysed point lies {validity}.",
    "mechanism.close_modes": (
        " Modes {a} and {b} have frequencies within {percent} % of each other: near such a coincidence the eigenvalues "
        "are hypersensitive, and first-order shares hold only for small changes."
    ),
    "mechanism.mode": "Mode {mode}: {frequency} Hz, σ = {sigma} 1/s ({state})",
    "mechanism.zero": "zero to working precision",
    "mechanism.decaying": "decaying",
    "mechanism.growing": "growing",
    "mechanism.entries_header": "| rank | entry | value | transposed entry | Re c [1/s] | doubling it |",
    "mechanism.raises": "raises σ (destabilising)",
    "mechanism.lowers": "lowers σ (stabilising)",
    "mechanism.no_effect": "no first-order effect",
    "mechanism.parameters_header": "| rank | parameter | value | p ∂σ/∂p [1/s] | raising it |",
    "mechanism.destabilises": "destabilises (σ rises)",
    "mechanism.stabilises": "stabilises (σ falls)",
}
