"""Step ``valid_search`` — search one model's box for an instability inside its valid domain: ``results/validity/<model>.nc``."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from calstudy.pipeline.declaration import Step, output, wildcard
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "valid_search",
    "search a model's box for an instability inside its valid domain",
    (wildcard("model", "a key of validity.search.boxes"), output("output", "the search dataset", key=0)),
    settings="valid_search",
)


def run(
    *,
    model: str,
    box: Mapping[str, Mapping[str, Any]],
    base: Mapping[str, float],
    samples: int,
    seed: int,
    refine_rounds: int,
    refine_samples: int,
    refine_shrink: float,
    output: str,
    provenance: Provenance,
) -> None:
    """Search ``model`` (settings of :func:`calstudy.pipeline.settings.valid_search`) and write ``output``."""
    from calstudy.pipeline.outputs import write_dataset
    from calstudy.studies.valid_search import valid_search

    ds = valid_search(
        model,
        box,
        base=base,
        samples=samples,
        seed=seed,
        refine_rounds=refine_rounds,
        refine_samples=refine_samples,
        refine_shrink=refine_shrink,
    )
    write_dataset(ds, output, provenance)
    print(
        f"{output}: {ds.attrs['sample_count']} samples, {ds.attrs['valid_count']} valid, "
        f"{ds.attrs['unstable_valid_count']} valid and unstable; "
        f"least stable valid max σ = {ds.attrs['best_max_growth_rate']:.6g} 1/s"
    )
