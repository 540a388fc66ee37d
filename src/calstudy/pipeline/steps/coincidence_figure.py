"""Step ``coincidence_figure`` — condition number against the distance to the coincidence; envelope of x(t)."""

from __future__ import annotations

from collections.abc import Sequence

from calstudy.pipeline.declaration import Step, input_, output
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "coincidence_figure",
    "the figures of the coincidence study",
    (
        input_("datasets", "the per-model coincidence datasets", many=True),
        output("condition_png", "the condition-number figure", key="condition"),
        output("secular_png", "the secular-growth figure", key="secular"),
    ),
)


def run(*, datasets: Sequence[str], condition_png: str, secular_png: str, provenance: Provenance) -> None:
    """Draw both figures of the coincidence study from the per-model ``datasets``."""
    from calstudy.data.netcdf import read_dataset
    from calstudy.pipeline.outputs import write_figure
    from calstudy.presentation.figures_coincidence import condition_figure, secular_figure

    data = [read_dataset(p) for p in datasets]
    write_figure(condition_png, condition_figure(data), provenance)
    write_figure(secular_png, secular_figure(data), provenance)
    print(f"{condition_png}, {secular_png}: from {', '.join(datasets)}")
