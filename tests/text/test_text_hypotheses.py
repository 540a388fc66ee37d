"""calstudy.text.hypotheses: the wording of the section "What reproduces the paper's Figures 6-8", asserted.

Built on a merged table of real rows (faithful, a row that cannot be made, and a fake variant
injected as in tests/studies/test_hypotheses.py), with flags set by hand for the "best" case.
"""

from __future__ import annotations

import pytest

from calstudy.studies.hypotheses import hypothesis_rows, merge_hypotheses
from calstudy.text import hypotheses as text
from calstudy.text.report import section_title
from tests.studies.test_hypotheses import _row, fake_variant  # noqa: F401  (the fixture)

RANKING = ["signatures", "valid", "band", "growth_rate"]


def test_the_section_title():
    assert section_title("hypotheses") == "What reproduces the paper's Figures 6-8"
    assert section_title("hypotheses_figure") == "What reproduces the paper's Figures 6-8"


def test_changes_and_printed_lines():
    assert text.changes("faithful") == "none (the faithful model)"
    assert text.changes("printed-eq13+printed-eq21") == "Eq. (13) (E3), Eq. (21) (E6)"
    assert text.changes("elastic-recovery") == "Sec. 2 (truncation at the narrowest point) (open choice)"
    assert text.printed_line("printed-eq13") == (
        "tilt of the line of centres with the printed sign, sin α0 = (x1 - x2)/D, Eq. (13) (E3)"
    )


def test_the_table_and_the_conclusion_when_none_passes(fake_variant):  # noqa: F811
    merged = merge_hypotheses([_row(c)[0] for c in ("faithful", "printed-eq9a", fake_variant)], RANKING)
    md = text.hypotheses_summary(merged, "Regenerate: `x`")
    lines = md.splitlines()
    assert lines[0].startswith("Every combination below is the two-roller model at Table 1")
    assert "within 25–35 Hz" in lines[0] and "within 1 % of its Table 1 value" in lines[0]
    assert "d1x, d1y, d2x, d2y × 0 … 4, 9 points" in lines[0]
    table = [line for line in lines if line.startswith("| ")]
    assert len(table) == 1 + 3
    assert (
        "| 3 | `printed-eq9a` | Eq. (9a) (E2) | — |" in md and "cannot be made: printed-eq9a does not apply to two-roller" in md
    )
    assert "| `faithful` | none (the faithful model) | fail | pass | fail |" in md
    made = [r for r in hypothesis_rows(merged) if r["made"]]
    n = {k: sum(r[k] for r in made) for k in ("s1", "s2", "s3", "passes")}
    assert (
        f"2 of 3 combinations could be made; {n['s1']} pass S1, {n['s2']} pass S2, {n['s3']} pass S3, "
        f"{n['passes']} pass all three." in md
    )
    assert md.endswith("Regenerate: `x`\n")
    rows = {r["combination"]: r for r in hypothesis_rows(merged)}
    if merged.attrs["closest"]:
        conclusion = text.conclusion(merged)
        assert conclusion.startswith("**Conclusion.** No combination passes S1, S2 and S3. The closest under the ranking")
        assert (
            "(most signatures passed, then Table 1 valid, then candidate nearest the band's centre, then largest candidate σ)"
            in conclusion
        )
        assert f"`{fake_variant}` (test only, nowhere (a modelling choice the paper leaves open))" in conclusion
        r = rows[fake_variant]
        assert "It misses S3 (σ does not rise along the k_by sweep: net change" in conclusion
        assert r["s3"] == 0


def test_the_conclusion_names_the_best_and_its_printed_line():
    ds, _ = _row("printed-eq13")
    for key in ("s1", "s2", "s3", "passes"):
        ds[key].values[:] = 1
    ds["signatures_passed"].values[:] = 3
    merged = merge_hypotheses([_row("faithful")[0], ds], RANKING)
    assert merged.attrs["best"] == "printed-eq13"
    conclusion = text.conclusion(merged)
    assert conclusion.startswith("**Conclusion.** `printed-eq13` reproduces the paper's three signatures: its mode at 30.")
    assert (
        "It corresponds to tilt of the line of centres with the printed sign, sin α0 = (x1 - x2)/D, Eq. (13) (E3)." in conclusion
    )
    assert "Table 1 lies inside the model's valid domain for it." in conclusion
    assert conclusion.endswith("The figure below draws Figures 6-8 for it beside the faithful model.")


def test_what_a_row_misses():
    criteria = {"band_hz": [25.0, 35.0], "frequency_tolerance": 0.01}
    row = {
        "s1": 0,
        "s2": 0,
        "s3": 1,
        "candidate_in_band": 0,
        "candidate_frequency": 17.25,
        "candidate_growth_rate": 0.5,
        "damping_trend": 1,
        "damping_frequency_change": 0.031,
        "damping_growth_rate_change": -0.2,
        "bedding_growth_rate_change": 0.1,
    }
    assert text.missed(row, criteria) == (
        "S1 (the candidate lies at 17.25 Hz, outside 25–35 Hz) and S2 (its frequency moves by 3.1 %, more than 1 %)"
    )


@pytest.mark.parametrize("limit", [100.0, 150.0])
def test_the_figure_caption(limit):
    assert f"modes above {limit:g} Hz at Table 1 are left out, as in the paper" in text.figure_caption(limit)


def test_a_faster_instability_elsewhere_is_named():
    """The conclusion names a least stable mode that is not the candidate and grows faster; none otherwise."""
    row = {
        "least_stable_growth_rate": 293.0,
        "candidate_growth_rate": 0.0087,
        "least_stable_frequency": 164.6,
        "candidate_frequency": 27.42,
    }
    assert text.elsewhere(row) == (
        " Its least stable mode at Table 1 is another one, though: 164.6 Hz with σ = 293 1/s, "
        "an instability the paper does not report."
    )
    assert text.elsewhere({**row, "least_stable_frequency": 27.42, "least_stable_growth_rate": 0.0087}) == ""
    assert text.elsewhere({**row, "least_stable_growth_rate": -0.01, "candidate_growth_rate": -0.02}) == ""
