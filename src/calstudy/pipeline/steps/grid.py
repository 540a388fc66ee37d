"""Step ``grid`` — the parameter grid of one declared sweep: ``results/grid/<sweep>.nc``.

Every grid point is checked here (``sweep_spec_from_config``), before anything is written: a
bad point stops the job with its config key, value and what is allowed.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from calstudy.pipeline.declaration import Step, output, wildcard
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "grid",
    "the parameter grid of one sweep",
    (wildcard("sweep", "name of the sweep (config sweeps:)"), output("output", "the grid dataset", key=0)),
    settings="grid",
    settings_as="settings",
)


def run(*, sweep: str, settings: Mapping[str, Any], output: str, provenance: Provenance) -> None:
    """Build and write the grid of sweep ``sweep``.

    Parameters
    ----------
    sweep
        The sweep's name (key under ``sweeps:``).
    settings
        :func:`calstudy.pipeline.settings.grid`: ``{"entry": ..., "base": ...}``.
    output
        NetCDF file to write.
    provenance
        Written into the dataset's attributes.
    """
    import json

    from calstudy.physics.parameters import ParameterError
    from calstudy.pipeline.outputs import write_dataset
    from calstudy.studies.sweep import grid_dataset, sweep_spec_from_config

    entry, base = settings["entry"], settings["base"]
    spec = sweep_spec_from_config(sweep, entry, base=base, check_points=False)
    try:
        ds = grid_dataset(spec)  # evaluates, and so checks, every point once
    except ParameterError:
        sweep_spec_from_config(sweep, entry, base=base)  # raises the error with its config location
        raise
    ds.attrs["sweep_config"] = json.dumps({"entry": entry, "base": base}, sort_keys=True)
    write_dataset(ds, output, provenance)
    print(f"{output}: sweep {sweep!r}, model {spec.model}, grid {spec.shape}")
