"""The coincidence study's sentences (``coincidence.*``), filled by :mod:`calstudy.text.coincidence`. Markdown."""

from __future__ import annotations

__all__ = ["TEMPLATES"]

TEMPLATES: dict[str, str] = {
    # -- the coincidence study (calstudy.text.coincidence; Markdown) -------------------------------
    "coincidence.heading": "The coincidence of the two frequencies, its Jordan block and secular growth",
    "coincidence.intro": (
        "The linearised single-roller equations (8), (10) and (29) have a one-sided stiffness matrix S "
        "(S_yx = 0): their undamped frequencies are √(S_xx/m) and √(S_yy/m). Brent's method on (S_xx − S_yy)/m of "
        "the linearisation (derivatives of the nonlinear nip forces) locates the bearing stiffness k_x* where they "
        "coincide, k_y held; the closed forms give k_x* = k_y + k_by r sin α̂0 (`tests/studies/test_coincidence.py` "
        "compares the two). κ is the larger condition number of the two nearly coincident eigenvalues; "
        "δ = k_x/k_x* − 1 detunes within the paper's equations (S stays triangular); ε adds a generic lower "
        "coupling S_yx = −ε S_xy at δ = 0, the *small coupling by neglected effects* of Sec. 2."
    ),
    "coincidence.table_header": (
        "| model | case | regime | k_x*/k_y | f* [Hz] | S_xy [N/m] | S_yx [N/m] | f_d [N s/m] | Jordan block | "
        "rank of P(λ*) | κ ~ δ^b: b | κ ~ ε^b: b | max σ ~ ε^b: b |"
    ),
    "coincidence.table_rule": "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    "coincidence.table_row": (
        "| `{model}` | {case} | {regime} | {ratio} | {frequency} | {coupling} | {lower} | {damping} | {jordan} | "
        "{rank} of {n} | {b_detuning} | {b_perturbation} | {b_growth} |"
    ),
    "coincidence.yes": "yes",
    "coincidence.no": "no",
    "coincidence.findings": "Findings",
    "coincidence.jordan_line": (
        "- `{model}` {case}: at k_x* the eigenvalue i ω* is double and P(λ*) = λ*² M + λ* D + S has rank {rank} of "
        "{n} (singular values {sv_min} and {sv_max} of ‖S‖): one eigenvector, a Jordan block. κ grows from "
        "{kappa_first} at δ = {d_last} to {kappa_last} at δ = {d_first} (exponent {b}: the eigenvalues split "
        "linearly in δ, exponent {b_separation}); the angle between the two eigenvectors falls to {angle} rad "
        "(exponent {b_angle}). A generic coupling splits the double eigenvalue like ε^{b_split} and κ grows like "
        "ε^{b_perturbation}: the signature of a 2×2 Jordan block (exponent −1/2)."
    ),
    "coincidence.no_jordan_line": (
        "- `{model}` {case}: the sticking point adds the damping f_d = {damping} N s/m to the x equation (Eq. (8)). "
        "det P(λ) = (m λ² + f_d λ + k_x)(m λ² + S_yy) still factorises, so at k_x* the eigenvalues stay apart "
        "(abs(λ1 − λ2) = {separation} 1/s) and κ stays at {kappa} (exponent {b} in δ, {b_perturbation} in ε): no "
        "double eigenvalue, no Jordan block."
    ),
    "coincidence.perturbation_jordan": (
        "- `{model}` {case}: S_yx = −ε S_xy at δ = 0 makes max σ = {sigma} 1/s at ε = {eps} (exponent {b} in ε; the "
        "first-order Jordan split √ε abs(S_xy)/(2 m ω*) gives {first_order} 1/s)."
    ),
    "coincidence.perturbation_regular": (
        "- `{model}` {case}: S_yx = −ε S_xy at δ = 0 makes max σ = {sigma} 1/s at ε = {eps} (exponent {b} in ε: a "
        "regular first-order perturbation, no √ε split)."
    ),
    "coincidence.perturbation_note": (
        "These growth rates come from a coupling added to the linear matrices, not from a parameter point of the "
        "model: at k_x* itself every growth rate is zero within round-off (the largest κ there is {kappa}, the "
        "round-off split of the double eigenvalue {separation} 1/s)."
    ),
    "coincidence.secular_heading": "Secular growth at the coincidence",
    "coincidence.secular_intro": (
        "Nonlinear simulation (fixed-step DOP853, {periods} periods of ω*) from q(0) = (0, y(0)), q̇(0) = 0 with "
        "y(0) = {ratio} (h1 − h0); the envelope slope of x(t) is fitted by least squares, "
        "x ≈ (a + b t) cos ω* t + (c + d t) sin ω* t, to the nonlinear run and to the linear system's solution for "
        "the same initial state (matrix exponential). The Jordan chain predicts the slope abs(S_xy) y(0)/(2 m ω*)."
    ),
    "coincidence.secular_header": (
        "| model | case | y(0) [m] | slope, nonlinear [m/s] | slope, linear [m/s] | Jordan chain [m/s] | "
        "(nonlinear − linear)/linear | max abs(x)/y(0), nonlinear |"
    ),
    "coincidence.secular_rule": "|---|---|---|---|---|---|---|---|",
    "coincidence.secular_row": ("| `{model}` | {case} | {amplitude} | {nonlinear} | {linear} | {jordan} | {error} | {growth} |"),
    "coincidence.secular_none": "no secular growth (no Jordan block)",
    "coincidence.premises_heading": "Premises at the coincidence",
    "coincidence.premises_intro": (
        "The models' premises (`calstudy.physics.premises`) at each coincidence point, the quasi-stationary nip "
        "judged at f*: a double eigenvalue, or a growth rate brought by the added coupling, where a premise fails "
        "is a statement about the model's limits, not about calenders."
    ),
    "coincidence.premises_hold": "- `{model}` {case}: every premise holds (smallest margin {margin}).",
    "coincidence.premises_fail": "- `{model}` {case}: outside the valid domain; failing: {failed}.",
    "coincidence.premise_item": "{name} (margin {margin})",
}
