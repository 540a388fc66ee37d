"""The nonlinear verification's sentences (``verification.*``).

Filled by :mod:`calstudy.text.verification` (the summary) and :mod:`calstudy.presentation.report`
(the report's verification section). Markdown.
"""

from __future__ import annotations

__all__ = ["TEMPLATES"]

TEMPLATES: dict[str, str] = {
    # -- the verification summary (Markdown) --------------------------------------------------------
    "verification.empty": "The verification table has no rows.",
    "verification.compact_intro": (
        "One row per case and mode: σ and f of the linear model against the nonlinear simulation, the growth-rate "
        "uncertainty of the fit, the worst relative difference (frequency, and growth rate where it is judged "
        "relatively) and whether every criterion is met. Every column of every row: [{csv}]({csv})."
    ),
    "verification.compact_header": (
        "| model | case | mode | f linear [Hz] | σ linear [1/s] | σ nonlinear [1/s] | σ uncertainty [1/s] "
        "| worst relative difference | criteria | premises along the run |"
    ),
    "verification.compact_row": (
        "| {model} | {case} | {mode} | {frequency} | {sigma_linear} | {sigma_nonlinear} | {uncertainty} "
        "| {worst} | {verdict} | {premises} |"
    ),
    "verification.compact_pass": "pass",
    "verification.compact_fail": "**fail**: {failed}",
    "verification.compact_premises_hold": "hold",
    "verification.head": (
        "The nonlinear simulations were compared with the linear eigenvalues in **{rows} rows** (one per model, "
        "parameter point and mode): {per_model}; points: {points}."
    ),
    "verification.model_rows": "`{model}` {rows}",
    "verification.point": "`{case}`",
    "verification.criteria_met": "Criteria met",
    "verification.name.frequency_pass": "frequency",
    "verification.name.growth_rate_pass": "growth rate",
    "verification.name.uncertainty_pass": "uncertainty",
    "verification.name.step_converged": "step halving",
    "verification.name.amplitude_linear": "amplitude linearity",
    "verification.criterion.frequency_pass": "within {tolerance} % of the linear frequency",
    "verification.criterion.growth_rate_pass": (
        "within {tolerance} % of the linear growth rate; the {absolute} rows whose σ_lin is zero to working precision "
        "are judged absolutely, against {coverage} × their uncertainty"
    ),
    "verification.criterion.uncertainty_pass": "growth-rate uncertainty below {limit} % of |σ_lin| (a tenth of the tolerance)",
    "verification.criterion.step_converged": "halving the time step changes σ by less than {tolerance} %",
    "verification.criterion.amplitude_linear": (
        "halving the initial amplitude changes σ by at most {coverage} × the combined uncertainty"
    ),
    "verification.criterion_line": "- **{name}** (`{key}`, {text}): {passed} of {rows} rows",
    "verification.some_pass": "**{passed} of {rows} rows meet every criterion.**",
    "verification.all_pass": "**All {rows} rows meet every criterion.**",
    "verification.worst_rows": "Worst rows",
    "verification.worst_header": (
        "| quantity | value | limit | model | case | mode | f_lin [Hz] | σ_lin [1/s] | σ_nl [1/s] | u [1/s] |"
    ),
    "verification.worst.growth_rate": "growth rate: largest relative difference (σ_nl − σ_lin)/abs(σ_lin)",
    "verification.worst.frequency": "frequency: largest relative difference (f_nl − f_lin)/f_lin",
    "verification.worst.uncertainty": "uncertainty: largest u/abs(σ_lin)",
    "verification.worst.absolute": "rows judged absolutely: largest abs(σ_nl − σ_lin)/({coverage} u)",
    "verification.premises": "Premises along the trajectories",
    "verification.premises_all_hold": (
        "In all {rows} rows every premise of the model holds at every stored time of the reference run: the "
        "comparisons lie inside the valid domain."
    ),
    "verification.premises_some_fail": (
        "In {hold} of {rows} rows every premise holds at every stored time of the reference run; in the others a "
        "premise fails along the trajectory (those comparisons leave the valid domain):"
    ),
    "verification.premises_row": (
        "- `{model}`, point `{case}`, mode {mode} ({frequency} Hz, σ_lin = {sigma} 1/s): {failed} first fails at t = {time} s"
    ),
    "verification.premises_not_stored": "The table stores no premise checks: the validity of the runs is not known.",
    "verification.failing": "Rows failing a criterion",
    "verification.none_failing": "None.",
    "verification.failing_row": "- `{model}`, point `{case}`, mode {mode} ({frequency} Hz): {reasons}",
    "verification.reason": "**{name}**: {why}",
    "verification.why.frequency_pass": "relative frequency difference {difference}, tolerance ±{tolerance}",
    "verification.why.growth_rate_pass_absolute": "σ_nl − σ_lin = {difference} 1/s, beyond {coverage} u = {bound} 1/s",
    "verification.why.growth_rate_pass": "σ_nl − σ_lin = {difference} 1/s, {percent} of |σ_lin| (tolerance {tolerance} %)",
    "verification.why.uncertainty_pass": "u = {u} 1/s is {percent} of |σ_lin| (limit {limit} %)",
    "verification.why.step_converged_absolute": "halving the step changed σ by {change} 1/s (limit {limit} 1/s)",
    "verification.why.step_converged": "halving the step changed σ by {percent} (limit {limit} %)",
    "verification.why.amplitude_linear": (
        "halving the initial amplitude changed σ by {change} 1/s, {ratio} times the bound {coverage} sqrt(u1² + u2²) = "
        "{bound} 1/s (u1, u2: fit uncertainties of the two runs)"
    ),
    "verification.judged": "How the rows were judged",
    "verification.from_attributes": "From the table's attributes:",
    "verification.attr.integrator": "integrator",
    "verification.attr.steps_per_period": "steps per period of the excited mode",
    "verification.attr.amplitude_criterion": "amplitude",
    "verification.attr.absolute_judgement": "growth rates zero to working precision",
    "verification.attr.step_criterion": "step halving",
    "verification.attr.uncertainty_method": "uncertainty",
    "verification.attribute": "- **{name}**: {value}",
    "verification.attribute_missing": "- **{name}**: not recorded in the table's attributes (it may differ between the models)",
    "verification.tolerances": "- **tolerances**: frequency {frequency} (relative), growth rate {growth_rate} (relative)",
}
