"""Every sentence of the report, as a named template filled with numbers.

A template is a :meth:`str.format` string whose fields are filled by :func:`render`,
which refuses a missing or an unknown field, so no sentence leaves a placeholder
unfilled and no number is silently dropped. Numbers are formatted by the callers
(:mod:`calstudy.text.claims`, :mod:`calstudy.text.report`) and passed as strings.

Two kinds of text:

* ``claim.*`` — the claims' statements, sources and evidence: plain text (the report
  escapes it);
* every other key — Markdown inline (`` `code` ``, ``**bold**``, ``*italics*``,
  ``[link](#anchor)``), rendered by :func:`calstudy.presentation.report.markdown_inline`;
  ``workflow.*`` lines end up in Markdown files.

Examples
--------
>>> render("claim.crossing", label="x2", value="2.5", frequency="30.6")
'x2 at 2.5 (30.6 Hz)'
>>> render("claim.crossing", label="x2")
Traceback (most recent call last):
...
KeyError: "template 'claim.crossing' needs ['frequency', 'label', 'value'] (given: ['label'])"
"""

from __future__ import annotations

from string import Formatter
from typing import Any

__all__ = ["TEMPLATES", "fields", "render"]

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
    # -- the report page (Markdown inline) ---------------------------------------------------------
    "report.title": "calstudy — self-excited vibrations of paper calenders: the study report",
    "report.subtitle": (
        "Reproduction of Spelsberg-Korspeter, Hochlenert, Hagedorn, *Self-Excitation Mechanisms in Paper Calenders "
        "Formulated as a Stability Problem*. calstudy {version}, config SHA-256 `{sha}…`."
    ),
    "section.summary": "Summary: what is reproduced",
    "section.nominal": "Nominal eigenvalues of every model",
    "section.figures": "The paper's Figures 6-8, rebuilt from the faithful model",
    "section.claims": "The paper's claims, point by point",
    "section.maps": "Stability maps",
    "section.further": "Further sweeps (beyond the paper)",
    "section.sweeps": "All sweeps at a glance",
    "section.errata": "Errata: the paper's printed equations and the forms used",
    "section.provenance": "Provenance",
    "section.valid": "Searching for an instability inside the valid domain",
    "section.validity": "Searching for an instability inside the valid domain",
    "section.tuning": "Tuned points and how sensitive the critical values are to them",
    "section.tuned": "Tuned points and how sensitive the critical values are to them",
    "section.coincidence": "Coincident frequencies and damping (Sec. 2): the coincidence and its Jordan block",
    "section.damping": "Coincident frequencies and damping (Sec. 2): what small damping does",
    "section.mechanism": "Mechanism: which coupling terms make up each growth rate",
    "section.random_stability_scan": "Random stability scan",
    "section.nonlinear_verification": "Nonlinear verification of the linear eigenvalues",
    "figure.figure6": "Figure 6 — eigenvalues in the complex plane, bearing damping varied",
    "figure.figure7": "Figure 7 — growth rates against the bearing damping",
    "figure.figure8": "Figure 8 — growth rates against the bedding stiffness",
    "figure.stability_map": "Stability map '{name}': {description}",
    "figure.sweep": "Sweep '{name}': {description}",
    "figures.intro": (
        "Drawn only from the stored datasets (linked below each figure); the SVG vector copies sit next to this page."
    ),
    "extra.intro": "From `{path}`.",
    "summary.head": (
        "Of the paper's {claims} statements about Figures 6–8: {reproduced} reproduced, {partly} partly, "
        "{not_reproduced} not reproduced{not_judged} (details and evidence in [the claims table](#claims))."
    ),
    "summary.not_judged": ", {count} not judged",
    "summary.item": "claim {number}: {statement}",
    "crossings.intro": (
        "Beyond the paper's parameter point, a growth rate crosses zero (critical values by root-finding on the "
        "linearised model) in these sweeps:"
    ),
    "crossings.item": (
        "`{name}` ({model}): {label} — {side} {axis} = {value} (at {frequency} Hz); the crossing lies {validity}. {description}"
    ),
    "crossings.map_item": (
        "`{name}` ({model}, stability map over {axes}): an unstable region of {unstable} of {points} grid points, "
        "{inside} of them inside the valid domain (largest σ {sigma} 1/s); its boundary is traced by root-finding "
        "at {boundary} points. {description}"
    ),
    "crossings.map_inside_unknown": "an unknown number (premises not evaluated)",
    "crossings.unstable_above": "unstable above",
    "crossings.unstable_below": "unstable below",
    "crossings.none": "No growth rate crosses zero in any sweep or stability map of this study.",
    "findings.stable": (
        "At the nominal point the faithful model is **stable**: no growth rate is positive; the least stable mode is "
        "the one at {frequency} Hz (σ = {sigma} 1/s); the point lies {validity}."
    ),
    "findings.bearings": " The growth rates are close to the decay rates the bearings alone give, −d/(2m) = {items}.",
    "findings.bearing": "{rate} 1/s ({bearing})",
    "findings.marginal": (
        " Over the damping sweep every growth rate {falls}, and with undamped bearings it is zero within round-off "
        "(σ_max = {sigma_undamped} 1/s against the round-off bound {tolerance_undamped} 1/s: marginally stable), not "
        "positive: the nonconservative nip forces do not make the undamped system grow."
    ),
    "findings.one_sided": (
        " Their coupling is one-sided: in the linearised stiffness K + N at the nominal point the largest "
        "∂F_y/∂x is {ratio} times the largest ∂F_x/∂y ({yx} against {xy} N/m) — the x forces depend on the nip "
        "compression, the y forces on x only through the small tilt of the line of centres."
    ),
    "findings.two_sided": (
        " In the linearised stiffness K + N at the nominal point the largest ∂F_y/∂x is {ratio} times the largest "
        "∂F_x/∂y ({yx} against {xy} N/m)."
    ),
    "findings.falls_linearly": "falls linearly with the bearing damping",
    "findings.falls": "falls with the bearing damping",
    "findings.not_reproduced": (
        " The self-excitation near 30 Hz that the paper reads off Figures 6–8 is therefore not reproduced; the model "
        "was not adjusted to produce it."
    ),
    "findings.bedding": (
        "The bedding stiffness changes the largest growth rate by {percent} % over the Figure 8 sweep; its effect on "
        "individual modes is listed under claim 3."
    ),
    "nominal.intro": (
        "Every model at its base parameters (config `models:`; empty = the paper's values). σ = Re λ is the growth "
        "rate (positive: self-excited), f = Im λ/2π; ζ = −σ/|λ|; κ is the eigenvalue condition number; |σ| below the "
        "round-off bound 100 ε κ |λ| is zero to working precision."
    ),
    "nominal.model": "{title}. {regime}.",
    "nominal.regime": "{key}: {value}",
    "nominal.parameters": "parameters (SI units)",
    "nominal.unstable": "unstable",
    "nominal.stable": "stable",
    "nominal.marginal": "marginal",
    "nominal.premises": "Premises at this point: {verdict}.",
    "nominal.holds": "holds",
    "nominal.fails": "fails",
    "columns.nominal": "mode | description | σ [1/s] | f [Hz] | ζ [1] | κ [1] | stability",
    "columns.claims": "# | the paper says | verdict | evidence",
    "columns.sweeps": (
        "sweep | model | question | grid | min σ_max [1/s] | max σ_max [1/s] | unstable points | unstable points "
        "inside the valid domain | critical values (validity at the crossing)"
    ),
    "columns.commands": "what | command (from the repository root)",
    "columns.premises": "premise | margin [1] | holds",
    "columns.datasets": "file | config_sha256 | history",
    "claims.intro": (
        "Each statement the paper makes about Figures 6–8, judged from the stored datasets (the data behind the figures above)."
    ),
    "claims.criteria": (
        "Criteria (config `claims:`, fixed before looking at the results): {items}. A growth rate below its round-off "
        "bound counts as zero."
    ),
    "claims.criterion": "`{key}` = {value}",
    "sweeps.intro": (
        "Every declared sweep (config `sweeps:`), with the largest growth rate σ_max over its grid, the number of "
        "unstable grid points (σ above round-off) and where a growth rate crosses zero (root-finding between grid "
        "points, not read off the grid)."
    ),
    "sweeps.critical": "{label}: {value} ({validity})",
    "sweeps.valid_count": "{valid} / {unstable}",
    "sweeps.no_crossing": "none",
    "sweeps.boundary_traced": "boundary traced",
    "sweeps.no_boundary": "no boundary (one sign everywhere)",
    "errata.intro": "From `docs/errata.md`; each entry names the test that decides it.",
    "provenance.head": (
        "calstudy {version}; configuration SHA-256 `{sha}` (canonical JSON of the validated configuration, "
        "`calstudy.data.netcdf.config_sha256`)."
    ),
    "provenance.regenerate": "Regenerate",
    "provenance.datasets": "Datasets",
    "provenance.datasets_note": (
        "Every NetCDF file carries units and long_name on every variable and the global attributes calstudy_version, "
        "config_sha256, history (the command that wrote it) and package_versions."
    ),
    "provenance.stale": " (an earlier config with the same inputs for this file)",
    "provenance.versions": "Package versions",
    "provenance.configuration": "configuration (validated, defaults filled in)",
    "command.report": "this report, every figure and dataset (from a clean results/)",
    "command.nominal": "nominal table of {model}",
    "command.dataset": "any one dataset",
    "command.dataset_how": "the command in the dataset's history attribute (table below)",
    # -- validity: the models' premises (issue 8; calstudy.physics.premises) -----------------------
    "validity.inside": "inside the valid domain (every premise holds; smallest margin {margin}, {premise})",
    "validity.outside": "outside the valid domain ({items})",
    "validity.failed": "{premise} fails, margin {margin}",
    "validity.inside_margin": "inside the valid domain (smallest premise margin {margin})",
    "validity.outside_margin": "outside the valid domain (smallest premise margin {margin})",
    "validity.outside_names": "outside the valid domain ({names} fail; smallest premise margin {margin})",
    "validity.unknown": "where the premises were not evaluated (no premise margins stored)",
    "validity.all_hold": "every premise holds",
    "validity.violated": "violated — {items}",
    "validity.short_inside": "valid",
    "validity.short_outside": "invalid",
    "validity.short_unknown": "validity unknown",
    "summary.validity_intro": (
        "Every instability at the nominal points and in the sweeps of this study, with its validity (the models' "
        "premises, `calstudy.physics.premises`: a margin > 0 means the premise holds; a point is inside the valid "
        "domain when every premise holds). The search for an instability inside the valid domain and the random "
        "scan, which also vary the parameters the sweeps hold fixed (the four bearing dampings independently among "
        "them), report theirs in their own sections below:"
    ),
    "summary.validity_nominal": "nominal point of `{model}`: {state}; it lies {validity}",
    "summary.validity_sweep": (
        "sweep `{name}` ({model}): {unstable} of {points} grid points unstable — {valid} inside the valid domain, "
        "{invalid} outside{largest}"
    ),
    "summary.validity_largest": "; largest σ inside the valid domain {sigma} 1/s",
    "summary.validity_largest_invalid": "; largest σ {sigma} 1/s, at a point outside the valid domain",
    "summary.validity_unknown_sweep": (
        "sweep `{name}` ({model}): {unstable} of {points} grid points unstable, of unknown validity (no premise margins stored)"
    ),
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
    # -- validity: valid_search and tuning (calstudy.text.validity) ------------------------------
    "validity.intro": (
        "Each model's box around its base point (Table 1) searched for an instability where every premise "
        "of the model holds: {method}. A scan finds every unstable window wider than its spacing; the least "
        "stable valid design is a lower bound on the box's largest valid growth rate."
    ),
    "validity.search_header": (
        "| model | samples | refused | valid | unstable | valid and unstable | least stable valid: max σ [1/s] "
        "| f [Hz] | min margin | least stable of all: max σ [1/s] | its validity |"
    ),
    "validity.found": (
        "**{model}**: an instability inside the valid domain: max σ = {sigma} 1/s at {frequency} Hz, "
        "smallest premise margin {margin}; from the base point: {distance}."
    ),
    "validity.none_found": (
        "**{model}**: no instability inside the valid domain in this box: the least stable of {valid} valid "
        "samples has max σ = {sigma} 1/s (at {frequency} Hz), within round-off of zero or below; from the base point: {distance}."
    ),
    "validity.no_valid": "**{model}**: no sample of the box satisfies every premise.",
    "validity.any_valid": "valid",
    "validity.any_invalid": "invalid: {failed}",
    "validity.distance_item": "{key} × {ratio}",
    "validity.distance_absolute": "{key} = {value}",
    "validity.box_title": "Searched boxes",
    "validity.box_header": "| model | dimension | keys | low | high | spacing |",
    "validity.box_relative": "× base",
    "validity.box_absolute": "SI value",
    "validity.tuning_title": "Tuned points and the sensitivity of their critical values",
    "validity.tuning_intro": (
        "A tuned sweep's {key} is not typed in but resolved by root-finding so that {target} = {value} "
        "(uncoupled frequencies sqrt(S_ii/M_ii) of Eq. (23)'s stiffness; the coupled frequencies veer and "
        "never coincide). The sweep is then rerun with {key} detuned by ±{detuning}."
    ),
    "validity.tuning_header": (
        "| sweep | tuned {key} [{units}] | × untuned | closest coupled frequencies [Hz] | max σ at reference, −δ / 0 / +δ [1/s] "
        "| stability boundary, −δ / 0 / +δ | d boundary / d ln {key} | largest relative change |"
    ),
    "validity.tuning_note": (
        "A boundary that moves by {change} of itself under a {detuning} detuning is a property of the tuning, "
        "not of the design: quoted critical values of tuned points hold only at the tuned value above."
    ),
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
    # -- lines the workflow steps write into Markdown files ----------------------------------------
    "workflow.regenerate": "Regenerate: `{command}`",
    "workflow.beyond_case": "**Case `{name}`** ({model}): {description}",
}


def fields(key: str) -> set[str]:
    """The placeholder names of template ``key``."""
    return {name for _, name, _, _ in Formatter().parse(TEMPLATES[key]) if name}


def render(key: str, /, **values: Any) -> str:
    """Template ``key`` filled with ``values`` (every placeholder, and nothing else).

    Raises
    ------
    KeyError
        If ``key`` is not a template, or a placeholder is missing or a value unknown.
    """
    if key not in TEMPLATES:
        raise KeyError(f"no template {key!r}")
    need = fields(key)
    if need != set(values):
        raise KeyError(f"template {key!r} needs {sorted(need)} (given: {sorted(values)})")
    return TEMPLATES[key].format(**values)
