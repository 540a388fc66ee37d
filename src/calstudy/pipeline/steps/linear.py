"""Step ``linear`` — merge a sweep's chunks: tracked modes, critical values: ``results/linear/<sweep>.nc``.

With ``compute`` (a sweep of one chunk) the eigenanalysis is done here in one piece. The chunk
files are read one at a time and the grid only in part (:func:`calstudy.data.netcdf.open_dataset`).
"""

from __future__ import annotations

from collections.abc import Sequence

from calstudy.data.netcdf import open_dataset, write_dataset
from calstudy.pipeline.provenance import Provenance
from calstudy.studies.sweep import assemble_linear, linear_chunk


def run(*, grid: str, chunks: Sequence[str], output: str, compute: bool, provenance: Provenance) -> None:
    """Merge ``chunks`` of ``grid`` (or compute the whole grid) and write the linear dataset ``output``."""
    with open_dataset(grid) as g:
        ds = assemble_linear(g, [linear_chunk(g, 0, 1)] if compute else list(chunks))
        config_hash = provenance.config_sha256 or g.attrs["config_sha256"]
    write_dataset(ds, output, config_hash=config_hash, history=provenance.history())
    print(f"{output}: {dict(ds.sizes)}")
