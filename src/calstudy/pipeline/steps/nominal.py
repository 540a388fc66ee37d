"""Step ``nominal`` — the eigenvalues of each model at its base parameters: ``results/nominal/<model>.nc``.

The same numbers: ``calstudy eig <model> [--set KEY=VALUE for each override] --format json``.
One job for all models (each is a fraction of a second).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from calstudy.physics.models import MODELS
from calstudy.pipeline.declaration import Step, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "nominal",
    "the eigenvalues of every model at its base parameters",
    (output("outputs", f"one dataset per model, in the order {', '.join(MODELS)}", key="*", many=True),),
    settings="nominal",
)


def run(*, outputs: Sequence[str], overrides: Mapping[str, Mapping[str, float]], provenance: Provenance) -> None:
    """Eigenanalysis of each model at its ``overrides`` (empty: the paper's values); write ``outputs``."""
    from calstudy.pipeline.outputs import write_dataset
    from calstudy.studies.sweep import nominal_dataset

    if len(outputs) != len(MODELS):
        raise ValueError(f"outputs: {len(outputs)} given, one per model needed ({', '.join(MODELS)})")
    for model, path in zip(MODELS, outputs, strict=True):
        over = dict(overrides[model])
        ds = nominal_dataset(model, over)
        cli = " ".join(["calstudy", "eig", model, *[f"--set {k}={v!r}" for k, v in over.items()], "--format", "json"])
        ds.attrs["equivalent_command"] = cli
        write_dataset(ds, path, provenance)
        print(f"{path}: {model}, overrides {over}")
