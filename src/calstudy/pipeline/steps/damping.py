"""Step ``damping`` — one damping-paradox case (:mod:`calstudy.studies.damping_paradox`): ``results/damping/<case>.nc``."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from calstudy.pipeline.declaration import Step, output, wildcard
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "damping",
    "one damping-paradox case: maps of max σ over the dampings and the detuning",
    (wildcard("case", "a key of damping.cases", key="damping_case"), output("output", "the damping dataset", key=0)),
    settings="damping",
)


def run(*, case: str, model: str, overrides: Mapping[str, Any], output: str, provenance: Provenance, **settings: Any) -> None:
    """Compute case ``case`` (``model``: a nip model or ``ziegler``) with the map ``settings`` and write ``output``."""
    from calstudy.physics.models import get_model
    from calstudy.pipeline.outputs import write_dataset
    from calstudy.studies.damping_paradox import damping_study

    nip = None if model == "ziegler" else get_model(model)
    ds = damping_study(case, nip, overrides, **settings)
    write_dataset(ds, output, provenance)
    print(f"{output}: case {case} ({model})")
