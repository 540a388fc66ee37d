"""Step ``coincidence`` — coincident frequencies, Jordan blocks and secular growth of one single-roller model."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from calstudy.pipeline.declaration import Step, output, wildcard
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "coincidence",
    "coincident frequencies, Jordan block, secular growth of one model",
    (wildcard("model", "a key of coincidence.models"), output("output", "the coincidence dataset", key=0)),
    settings="coincidence",
)


def _logspace(spec: Mapping[str, float]) -> Any:
    import numpy as np

    low, high, count = float(spec["low"]), float(spec["high"]), int(spec["count"])
    if not 0 < low < high:
        raise ValueError(f"low = {low!r}, high = {high!r} are not allowed: need 0 < low < high")
    return np.logspace(np.log10(low), np.log10(high), count)


def run(
    *,
    model: str,
    cases: Mapping[str, Mapping[str, float]],
    detunings: Mapping[str, float],
    perturbations: Mapping[str, float],
    amplitude_ratio: float,
    periods: int,
    output: str,
    provenance: Provenance,
) -> None:
    """Write ``results/coincidence/<model>.nc`` (dataset kind ``coincidence``) for ``model``'s ``cases``."""
    from calstudy.physics.models import get_model
    from calstudy.pipeline.outputs import write_dataset
    from calstudy.studies.coincidence import coincidence_dataset

    ds = coincidence_dataset(
        get_model(model),
        cases,
        detunings=_logspace(detunings),
        perturbations=_logspace(perturbations),
        amplitude_ratio=amplitude_ratio,
        periods=periods,
    )
    write_dataset(ds, output, provenance)
    print(f"{output}: {', '.join(cases)}")
