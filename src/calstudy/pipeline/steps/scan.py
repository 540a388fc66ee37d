"""Step ``scan`` — a random stability scan of one model (bearing dampings sampled too): ``results/scan/<model>.nc``."""

from __future__ import annotations

from calstudy.pipeline.declaration import Step, output, wildcard
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "scan",
    "a random stability scan of one model",
    (wildcard("model", "the model"), output("output", "the scan dataset", key=0)),
    settings="scan",
)


def run(*, model: str, samples: int, seed: int, output: str, provenance: Provenance, **damping: float) -> None:
    """Scan ``model`` at ``samples`` random points (``seed``; ``damping``: the damping sampling) and write ``output``."""
    from calstudy.pipeline.outputs import write_dataset
    from calstudy.studies.scan import random_stability_scan

    ds = random_stability_scan(model, samples=samples, seed=seed, **damping)
    write_dataset(ds, output, provenance)
    counts = {k: ds.attrs[f"{k}_count"] for k in ("flutter", "divergence", "damping_only")}
    print(f"{output}: {samples} samples, " + ", ".join(f"{k} {v}" for k, v in counts.items()))
