"""The hypothesis table's sentences (issue 9): its heading ``section.hypotheses`` and ``hypotheses.*``.

Filled by :mod:`calstudy.text.hypotheses` (the heading by :mod:`calstudy.text.report`). Markdown.
"""

from __future__ import annotations

__all__ = ["TEMPLATES"]

TEMPLATES: dict[str, str] = {
    # -- the hypothesis table (issue 9, calstudy.text.hypotheses) ----------------------------------
    "section.hypotheses": "What reproduces the paper's Figures 6-8",
    "hypotheses.intro": (
        "Every combination below is the {model} model at {point} with the faithful formulation, one variant "
        "(a printed equation taken as printed, or an open modelling choice; `calstudy variants` lists them) or "
        "a pair. The criteria were fixed in config (`hypotheses:`) before any result was looked at. The "
        "*candidate* is the least stable mode within {band} at Table 1, or the least stable mode if none lies "
        "there. **S1**: the candidate grows (σ above round-off) within {band} at d/d0 = 1. **S2**: along the "
        "damping sweep ({damping}) the candidate, tracked from Table 1 and never re-picked, has σ falling "
        "and its frequency within {tolerance} of its Table 1 value. **S3**: along the k_by sweep ({bedding}) "
        "its σ rises. Falling and rising are judged {trend}. *Valid* says whether Table 1 lies inside the "
        "model's valid domain (every premise holds, the quasi-stationary one judged with the least stable mode)."
    ),
    "hypotheses.trend_monotone": "step by step (no step the wrong way beyond round-off, and a net change beyond round-off)",
    "hypotheses.trend_ends": "by the net change from the first to the last point of the sweep",
    "hypotheses.point_table1": "Table 1",
    "hypotheses.axis": "{keys} × {start} … {stop}, {num} points",
    "hypotheses.axis_absolute": "{keys} = {start} … {stop}, {num} points",
    "hypotheses.header": (
        "| rank | combination | changes | S1 | S2 | S3 | least stable σ [1/s] | its f [Hz] | Table 1 valid "
        "| candidate σ [1/s] | candidate f [Hz] | max frequency change along the damping sweep |"
    ),
    "hypotheses.row": (
        "| {rank} | `{combination}` | {changes} | {s1} | {s2} | {s3} | {sigma} | {frequency} | {valid} "
        "| {candidate_sigma} | {candidate_frequency} | {frequency_change} |"
    ),
    "hypotheses.row_not_made": (
        "| {rank} | `{combination}` | {changes} | — | — | — | — | — | — | — | — | cannot be made: {problem} |"
    ),
    "hypotheses.faithful": "none (the faithful model)",
    "hypotheses.failed_points": "{change}; the eigen route failed at {count} sweep points (NaN there: S2, S3 fail)",
    "hypotheses.change": "{equation} ({erratum})",
    "hypotheses.change_open": "{equation} (open choice)",
    "hypotheses.pass": "pass",
    "hypotheses.fail": "fail",
    "hypotheses.valid_yes": "yes",
    "hypotheses.valid_no": "no: {failed} fail",
    "hypotheses.valid_unknown": "not evaluated",
    "hypotheses.counts": (
        "{made} of {total} combinations could be made; {s1} pass S1, {s2} pass S2, {s3} pass S3, {all} pass all three."
    ),
    "hypotheses.best": (
        "**Conclusion.** `{combination}` reproduces the paper's three signatures: its mode at {frequency} Hz grows "
        "at σ = {sigma} 1/s at Table 1, its growth rate falls along the damping sweep while its frequency moves by "
        "{frequency_change}, and it rises with k_by. It corresponds to {printed}. Table 1 lies {validity} for it.{elsewhere} "
        "The figure below draws Figures 6-8 for it beside the faithful model."
    ),
    "hypotheses.none": (
        "**Conclusion.** No combination passes S1, S2 and S3. The closest under the ranking fixed in config "
        "({ranking}) is `{combination}` ({printed}): its candidate mode at {frequency} Hz has σ = {sigma} 1/s "
        "at Table 1, and Table 1 lies {validity}. It misses {missed}.{elsewhere}{figure}"
    ),
    "hypotheses.summary_pointer": (
        "The printed equations taken as printed and the modelling choices the paper leaves open, each alone and "
        "in pairs (section *What reproduces the paper's Figures 6-8*): {conclusion}"
    ),
    "hypotheses.elsewhere": (
        " Its least stable mode at Table 1 is another one, though: {frequency} Hz with σ = {sigma} 1/s, "
        "an instability the paper does not report."
    ),
    "hypotheses.figure_note": " The figure below draws Figures 6-8 for it beside the faithful model.",
    "hypotheses.figure_faithful": " The figure below draws Figures 6-8 of the faithful model from the same data.",
    "hypotheses.none_made": "**Conclusion.** No combination could be made: nothing was evaluated.",
    "hypotheses.printed": "{description}, {equation} ({erratum})",
    "hypotheses.printed_open": "{description}, {equation} (a modelling choice the paper leaves open)",
    "hypotheses.printed_faithful": "the faithful model, with no printed form taken as printed",
    "hypotheses.printed_join": "; ",
    "hypotheses.inside": "inside the model's valid domain",
    "hypotheses.outside": "outside the model's valid domain ({failed} fail)",
    "hypotheses.unknown": "where the premises were not evaluated",
    "hypotheses.missed_s1": "S1 (the candidate {reason})",
    "hypotheses.s1_outside": "lies at {frequency} Hz, outside {band}",
    "hypotheses.s1_decays": "decays, σ = {sigma} 1/s",
    "hypotheses.missed_s2_trend": "S2 (σ does not fall along the damping sweep: net change {change} 1/s)",
    "hypotheses.missed_s2_frequency": "S2 (its frequency moves by {change}, more than {tolerance})",
    "hypotheses.missed_s3": "S3 (σ does not rise along the k_by sweep: net change {change} 1/s)",
    "hypotheses.missed_join": " and ",
    "hypotheses.ranking_join": ", then ",
    "hypotheses.band": "{low}–{high} Hz",
    "hypotheses.ranking_signatures": "most signatures passed",
    "hypotheses.ranking_valid": "Table 1 valid",
    "hypotheses.ranking_band": "candidate nearest the band's centre",
    "hypotheses.ranking_growth_rate": "largest candidate σ",
    "hypotheses.figure_title": "Figures 6-8 for `{combination}` (right) beside the faithful model (left)",
    "hypotheses.figure_caption": (
        "Rows: the paper's Figure 6 (eigenvalues in the complex plane while every bearing damping is scaled), "
        "Figure 7 (Re λ against d/d0) and Figure 8 (Re λ against k_by/k_by0). Left the faithful model, right the "
        "best combination, or the closest when none passes (named in the conclusion above). The candidate mode is "
        "drawn thick; modes above {limit} Hz at Table 1 are left out, as in the paper. Drawn from results/hypotheses.nc."
    ),
}
