"""Step ``hypotheses`` — one combination of variants through the paper's signatures: ``results/hypotheses/<combination>.nc``."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from calstudy.pipeline.declaration import Step, output, wildcard
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "hypotheses",
    "one combination of variants through the paper's three signatures",
    (
        wildcard("combination", "faithful, a variant, or variants joined by + (registry order)"),
        output("output", "the combination's dataset", key=0),
    ),
    settings="hypotheses",
)


def run(
    *,
    combination: str,
    model: str,
    overrides: Mapping[str, float],
    damping_axis: Mapping[str, Any],
    bedding_axis: Mapping[str, Any],
    criteria: Mapping[str, Any],
    output: str,
    provenance: Provenance,
) -> None:
    """Evaluate ``combination`` (settings of :func:`calstudy.pipeline.settings.hypotheses`) and write ``output``."""
    from calstudy.data.schema import Axis
    from calstudy.pipeline.outputs import write_dataset
    from calstudy.studies.hypotheses import Criteria, hypothesis_dataset

    ds = hypothesis_dataset(
        combination,
        model=model,
        overrides=overrides,
        damping_axis=Axis.from_dict(damping_axis),
        bedding_axis=Axis.from_dict(bedding_axis),
        criteria=Criteria(
            band_hz=tuple(criteria["band_hz"]),
            frequency_tolerance=float(criteria["frequency_tolerance"]),
            trend=criteria["trend"],
        ),
    )
    write_dataset(ds, output, provenance)
    flags = "".join(str(int(ds[k].values[0])) for k in ("s1", "s2", "s3"))
    problem = str(ds["problem"].values[0])
    print(f"{output}: {combination}: " + (f"cannot be made: {problem}" if problem else f"S1 S2 S3 = {flags}"))
