"""The validity sentences: where a point lies relative to the models' valid domain, and the search for a valid instability.

Two parts: where a point lies (``validity.inside`` … ``validity.short_unknown`` and the summary's
list of instabilities ``summary.validity_*``; the premises of :mod:`calstudy.physics.premises`),
filled by :mod:`calstudy.text.report` and :mod:`calstudy.text.claims`; the valid-domain search and
the tuned points (``validity.intro`` … ``validity.tuning_note``), filled by
:mod:`calstudy.text.validity`. Markdown inline.
"""

from __future__ import annotations

__all__ = ["TEMPLATES"]

TEMPLATES: dict[str, str] = {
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
}
