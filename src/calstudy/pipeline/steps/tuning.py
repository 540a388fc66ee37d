"""Step ``tuning`` — critical values of one tuned sweep at its tuned point and detuned: ``results/validity/tuning_<sweep>.nc``."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from calstudy.pipeline.declaration import Step, output, wildcard
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "tuning",
    "critical values of one tuned sweep at its tuned point and detuned",
    (wildcard("sweep", "a one-axis sweep with a tune: entry"), output("output", "the tuning dataset", key=0)),
    settings="tuning",
)


def run(
    *, sweep: str, entry: Mapping[str, Any], base: Mapping[str, float], detuning: float, output: str, provenance: Provenance
) -> None:
    """Run :func:`calstudy.studies.tuning.tuned_sensitivity` for ``sweep`` and write ``output``."""
    from calstudy.pipeline.outputs import write_dataset
    from calstudy.studies.tuning import tuned_sensitivity

    ds = tuned_sensitivity(sweep, entry, base, detuning)
    write_dataset(ds, output, provenance)
    print(
        f"{output}: {ds.attrs['tuned_key']} = {float(ds['tuned_value'].values[1]):.10g}, boundary {ds['boundary_value'].values}"
    )
