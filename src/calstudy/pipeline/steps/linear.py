"""Step ``linear`` — merge a sweep's chunks: tracked modes, critical values: ``results/linear/<sweep>.nc``.

Without chunks (a sweep of one chunk, or the stand-alone command) the eigenanalysis is done here
in one piece. The chunk files are read one at a time and the grid only in part
(:func:`calstudy.data.netcdf.open_dataset`). The history names the command without chunks: the
chunks are temporary, and the whole computed in one piece is the same dataset.
"""

from __future__ import annotations

from collections.abc import Sequence

from calstudy.pipeline.declaration import Step, input_, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "linear",
    "the eigenanalysis of a sweep: its chunks merged, or the whole grid computed",
    (
        input_("grid", "the grid dataset"),
        input_("chunks", "chunk datasets (the workflow's chunk jobs)", many=True, in_command=False),
        output("output", "the linear dataset", key=0),
    ),
)


def run(*, grid: str, chunks: Sequence[str], output: str, provenance: Provenance) -> None:
    """Merge ``chunks`` of ``grid`` (none: compute the whole grid) and write the linear dataset ``output``."""
    from calstudy.data.netcdf import open_dataset
    from calstudy.pipeline.outputs import write_dataset
    from calstudy.studies.sweep import assemble_linear, linear_chunk

    with open_dataset(grid) as g:
        ds = assemble_linear(g, list(chunks) if chunks else [linear_chunk(g, 0, 1)])
        config_hash = provenance.config_sha256 or g.attrs["config_sha256"]
    write_dataset(ds, output, provenance, config_sha256=config_hash)
    print(f"{output}: {dict(ds.sizes)}")
