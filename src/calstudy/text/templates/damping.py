"""The damping-paradox study's sentences (``damping.*``), filled by :mod:`calstudy.text.damping`. Markdown."""

from __future__ import annotations

__all__ = ["TEMPLATES"]

TEMPLATES: dict[str, str] = {
    # -- the damping-paradox study (calstudy.text.damping; Markdown) -------------------------------
    "damping.heading": "What small damping does near the coincidence",
    "damping.intro": (
        'Sec. 2 expects that near the coincidence of the two frequencies "additional small coupling of the '
        'equations of motion by damping [...] can instantaneously cause instability". The maps below give max σ '
        "of the linearised equations M q̈ + D q̇ + (K + N) q = 0 over the bearing dampings and the detuning "
        "δ = k_x/k_x,c − 1 from the coincidence k_x,c = k_y + k_by r sin α̂0 (Eq. (10); k_y held), computed by "
        "the same code as for Ziegler's pendulum below (calstudy.studies.damping_paradox)."
    ),
    "damping.reference": "The reference: Ziegler's double pendulum",
    "damping.ziegler": (
        "Ziegler's double pendulum under a follower load (linear, m l² = k = 1): undamped flutter load {undamped} k/l "
        "by root-finding (closed form (7 − 2√2)/2 = {undamped_ref}); with equal joint dampers c the flutter load is "
        "{smallest} k/l at c = {c}, and the Routh–Hurwitz limit as c → 0 is {limit} k/l (Ziegler's 41/28 = "
        "{limit_ref}). Vanishing damping lowers the flutter load by {drop}: the destabilisation paradox, reproduced."
    ),
    "damping.single": "Single-roller models: diagonal and inclined bearing damping",
    "damping.single_note": (
        "The nip's stiffness is upper triangular ((K + N)_yx = {lower}: Eq. (10)'s one-sided coupling) and bearing "
        "damping along x and y is diagonal, so the characteristic polynomial factors into "
        "(m s² + d_x s + k_x)(m s² + d_y s + k_y + k_by r sin α̂0): diagonal damping, equal or unequal, cannot "
        "destabilise. An inclined dashpot d_c along θ = {angle}° from x couples ẋ into the y equation and can. "
        "Columns: max σ over the maps with d_x, d_y ∈ [0, {dmax}] N s/m and |δ| ≤ {detuning}; the half-width "
        "of the unstable detuning interval around δ = 0 with d_x = d_y = d0 = {d0} N s/m plus d_c = d0 (root-finding), "
        "and its fit ∝ d_c^p over d_c ≤ d0/10 above the onset ('—': fewer than two points); "
        "max σ at the model's own k_x (δ = {own}) with d_x = d_y = d_c = d0; σ of the simulated "
        "point (δ = 0, d_x = d_y = d_c = d0) linear and nonlinear."
    ),
    "damping.single_header": (
        "| case | regime | k_x,c [N/m] | max σ, diagonal damping [1/s] | half-width at d_c = d0 | p | max σ at own k_x [1/s] "
        "| σ linear / nonlinear [1/s] | premises hold |"
    ),
    "damping.single_rule": "|---|---|---|---|---|---|---|---|---|",
    "damping.single_row": "| {case} | {regime} | {kc} | {diag} | {width} | {p} | {own} | {linear} / {nonlinear} | {valid} |",
    "damping.single_verdict_stable": (
        "- `{case}`: diagonal damping does not destabilise (max σ = {diag} 1/s); an inclined dashpot does not either "
        "at d_c = d0 (the nip's own damping of the sticking point, {nip} N s/m, dominates). Premises at the "
        "coincidence hold: {valid}."
    ),
    "damping.single_verdict": (
        "- `{case}`: diagonal damping does not destabilise (max σ = {diag} 1/s); an inclined dashpot d_c = d0 does, "
        "in |δ| < {width} around the coincidence (σ = {sigma} 1/s at δ = 0, confirmed by the nonlinear simulation: "
        "{nonlinear} 1/s), and the interval grows as d_c^{p}; at the model's own k_x (δ = {own}) max σ = {own_sigma} 1/s. "
        "Premises at the coincidence hold: {valid}."
    ),
    "damping.two": "Two-roller models: each bearing damping independently",
    "damping.two_note": (
        "{samples} seeded damping distributions (d1x, d1y, d2x, d2y each log-uniform in [{low}, {high}] N s/m, zero "
        "with probability {zero}) at Table 1's design; 'one damping' varies a single bearing damping from 0 to "
        "{high} N s/m with the others 0. A sample counts as unstable where max σ exceeds its round-off bound."
    ),
    "damping.two_header": (
        "| model | max σ, all d = d0 [1/s] | unstable samples | max σ found [1/s] | at d1x, d1y, d2x, d2y [N s/m] "
        "| max σ, one damping: x1 / y1 / x2 / y2 [1/s] | premises hold |"
    ),
    "damping.two_rule": "|---|---|---|---|---|---|---|",
    "damping.two_row": "| {model} | {table1} | {unstable} | {sigma} | {where} | {single} | {valid} |",
    "damping.two_verdict": (
        "- `{model}`: {verdict}; the largest growth rate found, {sigma} 1/s, is an e-folding time of {time}. "
        "Premises at Table 1's design hold: {valid}."
    ),
    "damping.two_yes": "some damping distributions destabilise Table 1's design",
    "damping.two_no": "no damping distribution searched destabilises Table 1's design",
    "damping.premises_yes": "yes",
    "damping.premises_no": "no ({failed})",
    "damping.premises_missing": "not evaluated",
    "damping.reproduce": "Reproduce",
    "damping.reproduce_line": "- `{command}`",
}
