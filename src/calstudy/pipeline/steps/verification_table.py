"""Step ``verification_table`` — the per-model verification tables joined: ``reports/verification.csv`` and NetCDF."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from calstudy.pipeline.declaration import Step, input_, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "verification_table",
    "the verification tables joined (CSV, NetCDF)",
    (
        input_("tables", "the per-model tables results/verification/<model>.nc", many=True),
        output("csv_path", "the CSV table", key="csv"),
        output("nc", "the joined dataset"),
    ),
    uses_config=True,
)


def join(tables: Sequence[str]) -> Any:
    """The per-model verification tables (files) as one table, rows renumbered.

    The summary and the figure are drawn from this table, the same as the stored
    ``results/verification.nc`` (strings are written at their own width: see
    ``calstudy.data.netcdf.write_dataset``).
    """
    import xarray as xr

    from calstudy.data.netcdf import read_dataset

    parts = [read_dataset(p) for p in tables]
    table = xr.concat(parts, dim="row", combine_attrs="drop_conflicts")
    return table.assign_coords(row=("row", range(table.sizes["row"]), {"long_name": "table row", "units": "1"}))


def run(*, tables: Sequence[str], csv_path: str, nc: str, provenance: Provenance) -> None:
    """Concatenate the per-model ``tables``; write the CSV ``csv_path`` and the dataset ``nc``."""
    import csv
    import io

    from calstudy.pipeline.outputs import write_dataset, write_table
    from calstudy.studies.verification import table_records

    table = join(tables)
    records = table_records(table)
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(records[0]))
    writer.writeheader()
    writer.writerows(records)
    write_table(csv_path, buf.getvalue())
    write_dataset(table, nc, provenance)
    print(f"{csv_path}: {len(records)} rows")
