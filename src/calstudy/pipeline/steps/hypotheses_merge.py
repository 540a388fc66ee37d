"""Step ``hypotheses_merge`` — the hypothesis table: ``results/hypotheses.nc`` and ``reports/hypotheses.csv``."""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence

from calstudy.data.netcdf import read_dataset, write_dataset
from calstudy.pipeline.provenance import Provenance, atomic_write
from calstudy.studies.hypotheses import hypothesis_rows, merge_hypotheses


def table_csv(rows: Sequence[dict]) -> str:
    """The rows (:func:`calstudy.studies.hypotheses.hypothesis_rows`) as CSV text, ordered by rank when ranked."""
    rows = sorted(rows, key=lambda r: r.get("rank", 0))
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (f"{v:.10g}" if isinstance(v, float) else v) for k, v in row.items()})
    return out.getvalue()


def run(*, datasets: Sequence[str], ranking: Sequence[str], nc: str, csv_path: str, provenance: Provenance) -> None:
    """Join the per-combination ``datasets``, rank them, write ``nc`` and ``csv_path``."""
    merged = merge_hypotheses([read_dataset(p) for p in datasets], ranking)
    write_dataset(merged, nc, config_hash=provenance.config_sha256, history=provenance.history())
    atomic_write(csv_path, table_csv(hypothesis_rows(merged)))
    best, closest = merged.attrs["best"], merged.attrs["closest"]
    print(f"{nc}, {csv_path}: {merged.sizes['combination']} combinations; best {best!r}, closest {closest!r}")
