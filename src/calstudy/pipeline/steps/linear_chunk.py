"""Step ``linear_chunk`` — eigenanalysis of one chunk of a sweep's grid: ``results/linear/<sweep>/chunk_<i>.nc``.

The flattened grid is split into ``count`` chunks of nearly equal size (one job each, so a
large sweep spreads over cluster jobs); step ``linear`` merges them.
"""

from __future__ import annotations

from calstudy.pipeline.declaration import Step, input_, output, param, wildcard
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "linear_chunk",
    "eigenanalysis of one chunk of a grid",
    (
        input_("grid", "the grid dataset"),
        wildcard("index", "chunk index, 0 <= index < count", key="chunk", type=int),
        param("count", "number of chunks", key="chunks", type=int),
        output("output", "the chunk dataset", key=0),
    ),
)


def run(*, grid: str, index: int, count: int, output: str, provenance: Provenance) -> None:
    """Eigenanalysis (Eq. (23)) of chunk ``index`` of ``count`` of the grid in ``grid``; write it to ``output``."""
    from calstudy.data.netcdf import open_dataset
    from calstudy.pipeline.outputs import write_dataset
    from calstudy.studies.sweep import linear_chunk

    with open_dataset(grid) as g:  # only this chunk's rows are read
        ds = linear_chunk(g, index=index, count=count)
        config_hash = provenance.config_sha256 or g.attrs["config_sha256"]
    write_dataset(ds, output, provenance, config_sha256=config_hash)
    print(f"{output}: chunk {index}/{count}, {ds.sizes['point']} points")
