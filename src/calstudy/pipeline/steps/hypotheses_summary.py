"""Step ``hypotheses_summary`` — the report section "What reproduces the paper's Figures 6–8": ``reports/hypotheses.md``."""

from __future__ import annotations

from calstudy.data.netcdf import read_dataset
from calstudy.pipeline.provenance import Provenance, atomic_write
from calstudy.text.hypotheses import hypotheses_summary
from calstudy.text.report import regenerate_line


def run(*, dataset: str, md: str, provenance: Provenance) -> None:
    """Write the section (Markdown) from the merged hypotheses ``dataset``."""
    ds = read_dataset(dataset)
    atomic_write(md, hypotheses_summary(ds, regenerate_line(provenance.command)))
    print(f"{md}: {ds.sizes['combination']} combinations")
