"""The section "What reproduces the paper's Figures 6–8": the hypothesis table and its conclusion.

Fills the ``hypotheses.*`` templates of :mod:`calstudy.text.templates` from the merged
dataset of :func:`calstudy.studies.hypotheses.merge_hypotheses` (``results/hypotheses.nc``):
the criteria, one table row per combination (S1/S2/S3, the least stable mode, validity at
Table 1 and why not), the counts, and the conclusion — the best combination and the printed
line it corresponds to, or, when none passes, the closest (by the ranking fixed in config)
and what it misses.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

import numpy as np
import xarray as xr

from calstudy.physics.variants import VARIANTS
from calstudy.studies.hypotheses import FAITHFUL, hypothesis_rows
from calstudy.text.formatting import g, pct
from calstudy.text.templates import render

__all__ = [
    "changes",
    "chosen",
    "conclusion",
    "counts",
    "criteria_intro",
    "figure_caption",
    "figure_title",
    "hypotheses_summary",
    "missed",
    "printed_line",
    "table_lines",
]


def _names(combination: str) -> list[str]:
    return [] if combination == FAITHFUL else combination.split("+")


def changes(combination: str) -> str:
    """The equations a combination changes, with their errata: ``Eq. (13) (E3), Eq. (21) (E6)``."""
    names = _names(combination)
    if not names:
        return render("hypotheses.faithful")
    out = []
    for name in names:
        v = VARIANTS[name]
        if v.erratum:
            out.append(render("hypotheses.change", equation=v.equation, erratum=v.erratum))
        else:
            out.append(render("hypotheses.change_open", equation=v.equation))
    return ", ".join(out)


def printed_line(combination: str) -> str:
    """What the combination computes instead of the faithful model, and the printed line (equation, erratum) it takes."""
    names = _names(combination)
    if not names:
        return render("hypotheses.printed_faithful")
    parts = []
    for name in names:
        v = VARIANTS[name]
        if v.erratum:
            parts.append(render("hypotheses.printed", description=v.description, equation=v.equation, erratum=v.erratum))
        else:
            parts.append(render("hypotheses.printed_open", description=v.description, equation=v.equation))
    return render("hypotheses.printed_join").join(parts)


def _axis(axis: Mapping[str, Any]) -> str:
    values = axis["values"]
    key = "hypotheses.axis" if axis["relative"] else "hypotheses.axis_absolute"
    return render(key, keys=", ".join(axis["keys"]), start=g(values[0], ".4g"), stop=g(values[-1], ".4g"), num=len(values))


def _ranking(ranking: str) -> str:
    keys = {
        "signatures": "hypotheses.ranking_signatures",
        "valid": "hypotheses.ranking_valid",
        "band": "hypotheses.ranking_band",
        "growth_rate": "hypotheses.ranking_growth_rate",
    }
    return render("hypotheses.ranking_join").join(render(keys[k]) for k in ranking.split(",") if k)


def _band(band: list[float]) -> str:
    return render("hypotheses.band", low=g(band[0], ".4g"), high=g(band[1], ".4g"))


def criteria_intro(ds: xr.Dataset) -> str:
    """The paragraph that states the model, the point, the signatures and their criteria."""
    c = json.loads(ds.attrs["hypothesis_criteria"])
    trend = render("hypotheses.trend_monotone") if c["trend"] == "monotone" else render("hypotheses.trend_ends")
    return render(
        "hypotheses.intro",
        model=str(ds.attrs["model"]),
        point=render("hypotheses.point_table1"),
        band=_band(c["band_hz"]),
        damping=_axis(json.loads(ds.attrs["damping_axis"])),
        bedding=_axis(json.loads(ds.attrs["bedding_axis"])),
        tolerance=pct(c["frequency_tolerance"]),
        trend=trend,
    )


def _flag(value: int) -> str:
    return render("hypotheses.pass") if int(value) == 1 else render("hypotheses.fail")


def _valid(row: Mapping[str, Any]) -> str:
    if int(row["valid"]) == 1:
        return render("hypotheses.valid_yes")
    if int(row["valid"]) == 0:
        return render("hypotheses.valid_no", failed=", ".join(str(row["failed_premises"]).split(",")))
    return render("hypotheses.valid_unknown")


def table_lines(ds: xr.Dataset) -> list[str]:
    """The Markdown table: heading, rule and one row per combination in rank order."""
    rows = sorted(hypothesis_rows(ds), key=lambda r: r.get("rank", 0))
    header = render("hypotheses.header")
    lines = [header, "|" + "---|" * (header.count("|") - 1)]
    for r in rows:
        common = {"rank": str(r.get("rank", "")), "combination": r["combination"], "changes": changes(str(r["combination"]))}
        if int(r["made"]) != 1:
            lines.append(render("hypotheses.row_not_made", **common, problem=str(r["problem"]).replace("|", "/")))
            continue
        lines.append(
            render(
                "hypotheses.row",
                **common,
                s1=_flag(r["s1"]),
                s2=_flag(r["s2"]),
                s3=_flag(r["s3"]),
                sigma=g(r["least_stable_growth_rate"], ".4g"),
                frequency=g(r["least_stable_frequency"], ".4g"),
                valid=_valid(r),
                candidate_sigma=g(r["candidate_growth_rate"], ".4g"),
                candidate_frequency=g(r["candidate_frequency"], ".4g"),
                frequency_change=_change(r),
            )
        )
    return lines


def _change(row: Mapping[str, Any]) -> str:
    change = pct(row["damping_frequency_change"])
    count = int(row.get("failed_points", 0))
    return render("hypotheses.failed_points", change=change, count=count) if count else change


def _validity(row: Mapping[str, Any]) -> str:
    if int(row["valid"]) == 1:
        return render("hypotheses.inside")
    if int(row["valid"]) == 0:
        return render("hypotheses.outside", failed=", ".join(str(row["failed_premises"]).split(",")))
    return render("hypotheses.unknown")


def missed(row: Mapping[str, Any], criteria: Mapping[str, Any]) -> str:
    """The signatures a row misses, each with the number that misses it."""
    items = []
    if int(row["s1"]) != 1:
        if int(row["candidate_in_band"]) != 1:
            reason = render(
                "hypotheses.s1_outside", frequency=g(row["candidate_frequency"], ".4g"), band=_band(criteria["band_hz"])
            )
        else:
            reason = render("hypotheses.s1_decays", sigma=g(row["candidate_growth_rate"], ".4g"))
        items.append(render("hypotheses.missed_s1", reason=reason))
    if int(row["s2"]) != 1:
        if int(row["damping_trend"]) != 1:
            items.append(render("hypotheses.missed_s2_trend", change=g(row["damping_growth_rate_change"], ".3g")))
        else:
            items.append(
                render(
                    "hypotheses.missed_s2_frequency",
                    change=pct(row["damping_frequency_change"]),
                    tolerance=pct(criteria["frequency_tolerance"]),
                )
            )
    if int(row["s3"]) != 1:
        items.append(render("hypotheses.missed_s3", change=g(row["bedding_growth_rate_change"], ".3g")))
    return render("hypotheses.missed_join").join(items)


def chosen(ds: xr.Dataset) -> str:
    """The combination drawn beside the faithful one: the best, else the closest ("" if none was made)."""
    return str(ds.attrs.get("best") or ds.attrs.get("closest") or "")


_CONCLUSION = "**Conclusion.**"


def elsewhere(row: Mapping[str, Any]) -> str:
    """A sentence when the least stable mode is not the candidate and grows faster than it ("" otherwise)."""
    ls, cand = float(row["least_stable_growth_rate"]), float(row["candidate_growth_rate"])
    f_ls, f_c = float(row["least_stable_frequency"]), float(row["candidate_frequency"])
    if not (np.isfinite(ls) and ls > 0.0 and ls > cand) or np.isclose(f_ls, f_c, rtol=1e-9, atol=0.0):
        return ""
    return " " + render("hypotheses.elsewhere", frequency=g(f_ls, ".4g"), sigma=g(ls, ".4g")).lstrip()


def conclusion(ds: xr.Dataset) -> str:
    """The one-paragraph conclusion: the best combination and its printed line, or the closest and what it misses."""
    rows = {str(r["combination"]): r for r in hypothesis_rows(ds)}
    criteria = json.loads(ds.attrs["hypothesis_criteria"])
    name = chosen(ds)
    if not name or int(rows[name]["made"]) != 1:
        return render("hypotheses.none_made")
    r = rows[name]
    if ds.attrs.get("best"):
        return render(
            "hypotheses.best",
            combination=name,
            frequency=g(r["candidate_frequency"], ".4g"),
            sigma=g(r["candidate_growth_rate"], ".4g"),
            frequency_change=pct(r["damping_frequency_change"]),
            printed=printed_line(name),
            validity=_validity(r),
            elsewhere=elsewhere(r),
        )
    return render(
        "hypotheses.none",
        ranking=_ranking(str(ds.attrs["ranking"])),
        combination=name,
        printed=printed_line(name),
        frequency=g(r["candidate_frequency"], ".4g"),
        sigma=g(r["candidate_growth_rate"], ".4g"),
        validity=_validity(r),
        missed=missed(r, criteria),
        elsewhere=elsewhere(r),
        figure=render("hypotheses.figure_faithful" if name == FAITHFUL else "hypotheses.figure_note"),
    )


def summary_pointer(section_md: str) -> str:
    """The report summary's paragraph on the hypothesis table: its conclusion, pointing to the section ("" if none).

    ``section_md`` is the section as :func:`hypotheses_summary` wrote it; its conclusion paragraph
    is taken as it stands (one sentence source) and introduced.
    """
    paragraph = next((line for line in section_md.splitlines() if line.startswith(_CONCLUSION)), "")
    if not paragraph:
        return ""
    for note in ("hypotheses.figure_note", "hypotheses.figure_faithful"):  # the figure is in the section, not here
        paragraph = paragraph.replace(render(note), "")
    return render("hypotheses.summary_pointer", conclusion=paragraph[len(_CONCLUSION) :].strip())


def counts(ds: xr.Dataset) -> str:
    """How many combinations were made and how many pass each signature."""
    rows = hypothesis_rows(ds)
    made = [r for r in rows if int(r["made"]) == 1]
    return render(
        "hypotheses.counts",
        made=len(made),
        total=len(rows),
        s1=sum(int(r["s1"]) for r in made),
        s2=sum(int(r["s2"]) for r in made),
        s3=sum(int(r["s3"]) for r in made),
        all=sum(int(r["passes"]) for r in made),
    )


def figure_title(combination: str) -> str:
    """Title of the side-by-side figure."""
    return render("hypotheses.figure_title", combination=combination)


def figure_caption(side_panel_above_hz: float = 100.0) -> str:
    """Caption of the side-by-side figure (plain text)."""
    return render("hypotheses.figure_caption", limit=g(side_panel_above_hz, ".4g"))


def hypotheses_summary(ds: xr.Dataset, regenerate: str = "") -> str:
    """The section as Markdown: criteria, the table, the counts, the conclusion (and a ``Regenerate:`` line)."""
    lines = [criteria_intro(ds), "", *table_lines(ds), "", counts(ds), "", conclusion(ds)]
    if regenerate:
        lines += ["", regenerate]
    return "\n".join(lines) + "\n"
