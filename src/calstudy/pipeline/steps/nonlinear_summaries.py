"""Step ``nonlinear_summaries`` — the report texts of the scans and of the mechanism analysis (Markdown)."""

from __future__ import annotations

from collections.abc import Sequence

from calstudy.pipeline.declaration import Step, input_, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "nonlinear_summaries",
    "the texts of the scans and the mechanism",
    (
        input_("scans", "the scan datasets", many=True),
        input_("contributions", "the coupling-contribution datasets", many=True),
        input_("sensitivities", "the elasticity datasets (in the order of the contributions)", many=True),
        output("scan_md", "the scan text"),
        output("mechanism_md", "the mechanism text"),
    ),
)


def run(
    *,
    scans: Sequence[str],
    contributions: Sequence[str],
    sensitivities: Sequence[str],
    scan_md: str,
    mechanism_md: str,
    provenance: Provenance,
) -> None:
    """Write the scan summary ``scan_md`` and the mechanism summary ``mechanism_md``."""
    from calstudy.data.netcdf import read_dataset
    from calstudy.pipeline.outputs import write_summary
    from calstudy.text.summaries import mechanism_summary, scan_summary

    write_summary(scan_md, scan_summary([read_dataset(p) for p in scans]), provenance)
    parts = [mechanism_summary(read_dataset(c), read_dataset(s)) for c, s in zip(contributions, sensitivities, strict=True)]
    write_summary(mechanism_md, "\n\n".join(parts), provenance)
    print(f"{scan_md}, {mechanism_md}")
