"""Step ``hypotheses_merge`` — the hypothesis table: ``results/hypotheses.nc`` and ``reports/hypotheses.csv``."""

from __future__ import annotations

from collections.abc import Sequence

from calstudy.pipeline.declaration import Step, input_, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "hypotheses_merge",
    "the hypothesis table (NetCDF and CSV), ranked",
    (
        input_("datasets", "the per-combination datasets results/hypotheses/<combination>.nc", many=True),
        output("nc", "the merged dataset"),
        output("csv_path", "the CSV table", key="csv"),
    ),
    settings="hypotheses_merge",
)


def table_csv(rows: Sequence[dict]) -> str:
    """The rows (:func:`calstudy.studies.hypotheses.hypothesis_rows`) as CSV text, ordered by rank when ranked."""
    import csv
    import io

    rows = sorted(rows, key=lambda r: r.get("rank", 0))
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (f"{v:.10g}" if isinstance(v, float) else v) for k, v in row.items()})
    return out.getvalue()


def run(*, datasets: Sequence[str], ranking: Sequence[str], nc: str, csv_path: str, provenance: Provenance) -> None:
    """Join the per-combination ``datasets``, rank them, write ``nc`` and ``csv_path``."""
    from calstudy.data.netcdf import read_dataset
    from calstudy.pipeline.outputs import write_dataset, write_table
    from calstudy.studies.hypotheses import hypothesis_rows, merge_hypotheses

    merged = merge_hypotheses([read_dataset(p) for p in datasets], ranking)
    write_dataset(merged, nc, provenance)
    write_table(csv_path, table_csv(hypothesis_rows(merged)))
    best, closest = merged.attrs["best"], merged.attrs["closest"]
    print(f"{nc}, {csv_path}: {merged.sizes['combination']} combinations; best {best!r}, closest {closest!r}")
