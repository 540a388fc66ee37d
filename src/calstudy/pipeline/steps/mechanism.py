"""Step ``mechanism`` — coupling contributions and parameter elasticities of one model at its base point."""

from __future__ import annotations

from collections.abc import Mapping

from calstudy.pipeline.declaration import Step, output, wildcard
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "mechanism",
    "coupling contributions and elasticities of one model",
    (
        wildcard("model", "the model"),
        output("contributions", "the coupling contributions"),
        output("sensitivities", "the parameter elasticities"),
    ),
    settings="mechanism",
)


def run(*, model: str, overrides: Mapping[str, float], contributions: str, sensitivities: str, provenance: Provenance) -> None:
    """Write both mechanism datasets of ``model`` at ``overrides``."""
    from calstudy.physics.models import get_model
    from calstudy.pipeline.outputs import write_dataset
    from calstudy.studies.mechanism import coupling_contributions, parameter_sensitivities

    m = get_model(model)
    p = m.parameters(dict(overrides))
    write_dataset(coupling_contributions(m, p), contributions, provenance)
    write_dataset(parameter_sensitivities(m, p), sensitivities, provenance)
    print(f"{contributions}, {sensitivities}")
