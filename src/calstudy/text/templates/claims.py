"""The claims' sentences: statement, source and evidence of each of the paper's claims (``claim.*``).

Filled by :mod:`calstudy.text.claims` (the statements also by the summary of
:mod:`calstudy.text.report`). Plain text: the report escapes it.
"""

from __future__ import annotations

__all__ = ["TEMPLATES"]

TEMPLATES: dict[str, str] = {
    # -- the claims (plain text) -------------------------------------------------------------------
    "claim.1.statement": "Higher damping in the bearings has a stabilizing effect.",
    "claim.1.source": "Sec. 3, Figures 6 and 7",
    "claim.2.statement": "When the bearing damping is varied, the eigenfrequencies of the system remain almost unchanged.",
    "claim.2.source": "Sec. 3, Figures 6 and 7",
    "claim.3.statement": "Higher paper bedding stiffness k_by has a destabilizing effect.",
    "claim.3.source": "Sec. 3, Figure 8",
    "claim.4.statement": "The system is self-excited at the Table 1 values; the unstable mode lies near 30 Hz.",
    "claim.4.source": 'Sec. 2 ("the resulting unstable mode of approximately 30 Hz") and Sec. 3',
    "claim.5.statement": "A further pair of complex conjugate eigenvalues in the range of 200 Hz has a negative real part.",
    "claim.5.source": "Sec. 3 (omitted from Figures 6-8)",
    "claim.growth_rate": "{value} 1/s",
    "claim.growth_rate_zero": "0 ({value} 1/s, zero within round-off)",
    "claim.crossing": "{label} at {value} ({frequency} Hz)",
    "claim.crossing_where": "{crossing}, {validity}",
    "claim.reference": "The reference point lies {validity}.",
    "claim.unstable_split": "Of the {unstable} unstable grid points {valid} lie inside the valid domain, {invalid} outside.",
    "claim.4.sweep_split": " {valid} of the unstable points lie inside the valid domain{largest}.",
    "claim.4.sweep_largest_valid": " (largest σ there {sigma})",
    "claim.reason.reference_outside_valid_domain": (
        "The point the claim is judged at breaks a premise of the model: the verdict is at best 'partly'."
    ),
    "claim.reason.instability_outside_valid_domain": (
        "The instability the claim rests on lies only where a premise of the model fails: the verdict is at best 'partly'."
    ),
    "claim.reason.crossing_outside_valid_domain": "A critical value lies outside the valid domain.",
    "claim.1.sigma_max": "The largest growth rate σ_max goes from {first} at {axis} = {x_first} to {last} at {x_last}{trend}.",
    "claim.1.monotone": " and never rises in between",
    "claim.1.not_monotone": ", not monotonically",
    "claim.1.slopes": "Per mode (least-squares slope dσ/d({axis}) in 1/s): {items}.",
    "claim.1.slope": "{label}: {slope}{note}",
    "claim.1.does_not_fall": " (does not fall throughout)",
    "claim.1.points": (
        "{unstable} of {points} grid points are unstable (σ_max above round-off), {marginal} marginal "
        "(σ_max zero within round-off, e.g. undamped bearings)."
    ),
    "claim.1.crossings": "σ crosses zero: {items}.",
    "claim.1.no_crossing": "No growth rate crosses zero inside the sweep.",
    "claim.1.nothing_unstable": (
        "More damping does stabilise, as the paper says, but there is nothing unstable to stabilise: the model is "
        "stable at every damping > 0 of the sweep (see claim 4)."
    ),
    "claim.2.changes": (
        "Largest change of each frequency from its value at the reference point over {axis} ∈ [{lo}, {hi}]: {items}. "
        "Criterion: every mode within {tolerance} %."
    ),
    "claim.2.change": "{label}: {absolute} Hz ({relative} %)",
    "claim.3.sigma_max": (
        "Over {axis} ∈ [{x_first}, {x_last}] the largest growth rate σ_max (the least stable mode at the reference "
        "point: {label}) goes from {first} to {last} 1/s: {direction} of {change} 1/s, {relative} % of |σ_max| at the "
        "reference point ({significance}: criterion {criterion} %)."
    ),
    "claim.3.rise": "a rise",
    "claim.3.fall": "a fall",
    "claim.3.unchanged": "no change beyond round-off",
    "claim.3.significant": "significant",
    "claim.3.negligible": "negligible",
    "claim.3.modes": "Per mode, σ at the end minus σ at the start: {items}.",
    "claim.3.mode": "{label}: {change} 1/s ({relative} %)",
    "claim.3.points": "{unstable} of {points} grid points are unstable.",
    "claim.4.nominal": "At the nominal point ({model}, config models.{model}) the growth rates are {items}.",
    "claim.4.mode": "{label}: {sigma} 1/s",
    "claim.4.unstable": "Unstable: {labels}.",
    "claim.4.none_unstable": (
        "No growth rate is positive: there is no unstable mode. The least stable mode is {label} at {frequency} Hz "
        "(σ = {sigma} 1/s), {where} the band {lo}–{hi} Hz."
    ),
    "claim.4.inside": "inside",
    "claim.4.outside": "outside",
    "claim.4.bearings": "For comparison, the decay rates the bearings alone would give, -d/(2m) per bearing: {items}.",
    "claim.4.bearing": "{bearing}: {rate} 1/s",
    "claim.4.sweep": "Sweep '{name}': {unstable} of {points} points unstable (largest σ {sigma}).",
    "claim.5.none_in_band": "No mode lies in {lo}–{hi} Hz: frequencies {frequencies} Hz.",
    "claim.5.in_band": "In the band {lo}–{hi} Hz: {items}: {state}.",
    "claim.5.mode": "{label} ({frequency} Hz), σ = {sigma} 1/s",
    "claim.5.stable": "stable",
    "claim.5.not_stable": "not stable",
    "claim.5.sweep": "Sweep '{name}': this mode's σ lies in [{lo}, {hi}] 1/s, negative at {negative} of {points} points.",
}
