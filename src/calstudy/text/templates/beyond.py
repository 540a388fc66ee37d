"""The beyond-linear (amplitude) study's sentences (``beyond.*``), filled by :mod:`calstudy.text.beyond`. Markdown."""

from __future__ import annotations

__all__ = ["TEMPLATES"]

TEMPLATES: dict[str, str] = {
    # -- the beyond-linear summary (Markdown) -------------------------------------------------------
    "beyond.head": (
        "Model `{model}`, point `{case}`. Each run starts from the steady state displaced along the mode (real part of "
        "the eigenvector) with the initial amplitude A0 = max abs(q(0)), given as a multiple of the compression "
        "h1 − h0 = {gap} µm, the compression a lift-off has to undo. Integrator: {integrator}; time step {step} s"
        "{impacting}; simulated time {duration} s (see the run column)."
    ),
    "beyond.unknown": "?",
    "beyond.not_recorded": "not recorded",
    "beyond.impacting_step": " ({step} s for the runs expected to lift off)",
    "beyond.slip_speeds": (
        " A sticking point enters a nip when the roller's tangential velocity reaches the slip speed: {speeds}."
    ),
    "beyond.slip_speed": "{roller} {speed} m/s",
    "beyond.no_slip": " This model has no slip (the paper sticks to the rollers): no sticking-point events.",
    "beyond.classification": "How the motion is classified: {classification}.",
    "beyond.mode": "Mode {mode}: {frequency} Hz, σ_lin = {sigma} 1/s (the linear model {kind})",
    "beyond.decays": "decays",
    "beyond.grows": "grows",
    "beyond.neither": "neither grows nor decays",
    "beyond.thresholds": "Thresholds (linear estimates of A0 from the mode shape): {items}.",
    "beyond.threshold_lift_off": "lift-off {value}",
    "beyond.threshold_stick": "sticking point in the {roller} nip {value}",
    "beyond.threshold_none": "none in this model",
    "beyond.threshold_never": "never (the mode has no such motion)",
    "beyond.threshold": "{ratio} (h1 − h0)",
    "beyond.column.amplitude": "A0 [h1 − h0]",
    "beyond.column.run": "run [s]",
    "beyond.column.stick": "first sticking point, {roller} nip [s]",
    "beyond.column.lift_off": "first lift-off [s]",
    "beyond.column.contact": "time in contact",
    "beyond.column.envelope": "envelope last/first window",
    "beyond.column.linear": "linear model exp(σ Δt)",
    "beyond.column.late": "late envelope rate [1/s]",
    "beyond.column.fit": "σ modal fit [1/s]",
    "beyond.column.premises": "premises along the run",
    "beyond.premises_hold": "all hold",
    "beyond.premises_fail": "{failed} from t = {time} s",
    "beyond.premises_unknown": "not evaluated",
    "beyond.never": "never",
    "beyond.at_start": "0 (at the start)",
    "beyond.estimate": "{value} ± {uncertainty}",
    "beyond.run_too_short": "— (run too short)",
    "beyond.no_fit": "— (no fit)",
    "beyond.what_each_run_does": "What each run does:",
    "beyond.motion": "- A0 = {ratio} (h1 − h0): {motion}",
    "beyond.smallest": (
        "At the smallest amplitude (A0 = {ratio} (h1 − h0)) the modal fit gives σ = {fit} ± {uncertainty} 1/s against "
        "σ_lin = {sigma} 1/s: difference {difference} 1/s{relative}."
    ),
    "beyond.relative": " ({value} relative)",
    "beyond.step_check": "Step-halving check",
    "beyond.no_step_check": ("No run was repeated with half the time step: convergence past the thresholds is not shown here."),
    "beyond.step_checked": (
        "The runs below were repeated with half the time step over the first half of the run; the value is the largest "
        "relative change of max abs(q) per degree of freedom:"
    ),
    "beyond.step_change": "- mode {mode}, A0 = {ratio} (h1 − h0): {change}",
    "beyond.largest_step_change": (
        "Largest change: {percent} (mode {mode}, A0 = {ratio} (h1 − h0)); {checked} of {runs} runs were checked."
    ),
}
