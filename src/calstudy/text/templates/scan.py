"""The random stability scan's sentences (``scan.*``), filled by :mod:`calstudy.text.scan`. Markdown."""

from __future__ import annotations

__all__ = ["TEMPLATES"]

TEMPLATES: dict[str, str] = {
    # -- the random-scan summary (Markdown) ---------------------------------------------------------
    "scan.intro": (
        "Random parameter points of the linearised models; the bearing dampings are sampled too (zero damping is not "
        "the most unstable case of a circulatory system: see the damping section), every other parameter at its "
        "default. Each sample is classified by its "
        "eigenvalues: **flutter** a growing oscillation (Im λ ≠ 0), **divergence** a growing real eigenvalue, "
        "**marginal** nothing grows and some σ is zero within round-off, **stable** every σ negative beyond round-off. "
        "The classes are exclusive: a sample with both kinds of growth is counted under 'flutter and divergence'."
    ),
    "scan.unknown": "?",
    "scan.counts": "Counts",
    "scan.counts_header": "| model | samples | seed | {classes} | largest σ [1/s] |",
    "scan.box": "The sampled box",
    "scan.box_header": "| parameter | low | high | sampling |",
    "scan.uniform": "uniform",
    "scan.log_uniform": "log-uniform",
    "scan.random_sign": ", random sign",
    "scan.box_note": "A model samples only the parameters it has.",
    "scan.slip_signs": "Flutter and divergence by slip signs",
    "scan.slip_signs_note": "Counts include the samples with both kinds of growth.",
    "scan.slip_signs_header": "| model | slip signs | samples | flutter | divergence |",
    "scan.both_positive": "same: both > 0",
    "scan.both_negative": "same: both < 0",
    "scan.first_positive": "opposite: slip1 > 0 > slip2",
    "scan.first_negative": "opposite: slip1 < 0 < slip2",
    "scan.slip_signs_line": (
        "- `{model}`: flutter in {same_flutter} of {same} samples with slips of the same sign and in {opposite_flutter} "
        "of {opposite} with opposite signs."
    ),
    "scan.frequency_ratio": "Flutter and the frequency ratio",
    "scan.frequency_ratio_note": "Ratio ω1/ω2 of the uncoupled roller frequencies (suspension alone):",
    "scan.frequency_ratio_line": "- `{model}`: flutter samples {flutter} ({samples} samples); all samples {all}.",
    "scan.spread": "median {median}, 90 % between {low} and {high}",
    "scan.spread_empty": "—",
    "scan.reproduce": "Reproduce",
    "scan.reproduce_line": (
        "- `{command}` prints `{flutter} {divergence}` (samples with flutter, with divergence; {samples} samples)"
    ),
    "scan.damping": "Unstable because of damping? Inside the valid domain?",
    "scan.damping_note": (
        "Every unstable sample is re-evaluated with its bearing dampings set to 0: 'only with damping' counts the "
        "samples that are stable or marginal without them (destabilised by damping). 'valid' counts the unstable "
        "samples at which every premise of the model holds (calstudy.physics.premises); {note}"
    ),
    "scan.damping_header": (
        "| model | unstable | only with damping | largest σ of those [1/s] | unstable and valid | unstable, premises fail |"
    ),
    "scan.damping_rule": "|---|---|---|---|---|---|",
    "scan.damping_row": "| {model} | {unstable} | {only} | {sigma} | {valid} | {invalid} |",
    "scan.premises_missing": "'—': premises not evaluated.",
    "scan.premises_evaluated": "premises evaluated at the steady state of each sample.",
}
