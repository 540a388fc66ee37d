"""Step ``report`` — ``reports/index.html``: one self-contained page built from the stored results.

Sections: summary, nominal eigenvalue tables, Figures 6-8, the claims table, stability maps,
further sweeps, all sweeps at a glance, the further sections (verification, beyond-linear runs,
mechanism, scans, ...), the errata, provenance. Figure captions are the reST files in
``workflow/report/`` (also used by ``snakemake --report``). Its inputs are
:func:`calstudy.pipeline.layout.report_inputs` — the rule's and the stand-alone command's alike.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from calstudy.pipeline.declaration import Slot, Step, output
from calstudy.pipeline.provenance import Provenance


def _inputs(study: Any, **_: Any) -> dict[str, Any]:
    from calstudy.pipeline.layout import report_inputs

    return report_inputs(study)


STEP = Step(
    "report",
    "reports/index.html from the stored results (run in the study's directory)",
    (
        Slot(
            "inputs",
            "inputs",
            "every file the page reads (calstudy.pipeline.layout.report_inputs)",
            in_command=False,
            derive=_inputs,
        ),
        output("output", "the page", key=0),
    ),
    settings="report",
    settings_as="settings",
)


def run(*, settings: Mapping[str, Any], inputs: Mapping[str, Any], output: str, provenance: Provenance) -> None:
    """Read the results (``inputs``: :func:`calstudy.pipeline.layout.report_inputs`), write the page ``output``."""
    from calstudy.pipeline.layout import REPORT_FIXED_INPUTS
    from calstudy.pipeline.outputs import write_page
    from calstudy.pipeline.report_page import build_page

    page = build_page(
        settings=settings,
        nominal=list(inputs["nominal"]),
        linear=list(inputs["linear"]),
        grids=list(inputs["grids"]),
        paper_figures=list(inputs["figures"]),
        maps=list(inputs["maps"]),
        root_loci=list(inputs["root_loci"]),
        errata=str(inputs["errata"]),
        captions=list(inputs["captions"]),
        extras={key: str(path) for key, path in inputs.items() if key not in REPORT_FIXED_INPUTS},
        config=provenance.config or {},  # the provenance section only (its text and SHA-256)
        cli_configfiles=list(provenance.configfiles[1:]),  # after the base, config/config.yaml
    )
    write_page(output, page, provenance)
    print(f"{output}: {len(page) / 1e6:.2f} MB")
