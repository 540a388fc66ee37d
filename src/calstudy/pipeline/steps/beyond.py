"""Step ``beyond`` — runs at growing amplitude for one case: ``results/beyond/<case>.nc`` and trajectories.

Simulation only; step ``beyond_figure`` draws and step ``beyond_summary`` describes the dataset.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from calstudy.pipeline.declaration import Step, output, wildcard
from calstudy.pipeline.provenance import Provenance

STEP = Step(
    "beyond",
    "runs at growing amplitude for one case",
    (
        wildcard("case", "a key of beyond.cases"),
        output("output", "the amplitude-study dataset", key="dataset"),
        output("trajectories", "the trajectory folder"),
    ),
    settings="beyond",
)


def run(
    *,
    case: str,
    entry: Mapping[str, Any],
    base: Mapping[str, float],
    recordings: bool,
    output: str,
    trajectories: str,
    provenance: Provenance,
) -> None:
    """Run the amplitude study of ``case`` (``entry``: its ``beyond.cases`` entry); write the dataset and trajectories."""
    from pathlib import Path

    from calstudy.physics.models import get_model
    from calstudy.pipeline.outputs import write_dataset
    from calstudy.presentation.recording import write_recording
    from calstudy.studies.beyond import amplitude_study

    model = get_model(entry["model"])
    p = model.parameters({**base, **entry["parameters"]})
    study = amplitude_study(
        model,
        p,
        amplitude_ratios=entry["amplitude_ratios"],
        duration=float(entry["duration"]),
        steps_per_period=float(entry["steps_per_period"]),
        case=case,
    )
    ds = study.dataset
    ds.attrs["description"] = entry.get("description", "")
    out_dir = Path(trajectories)
    out_dir.mkdir(parents=True, exist_ok=True)
    for traj in study.trajectories:
        run_id = traj.attrs["run_id"]
        write_dataset(traj, out_dir / f"{run_id}.nc", provenance)
        if recordings:
            write_recording(traj, out_dir / f"{run_id}.rrd", scene_every=4)
    write_dataset(ds, output, provenance)
    print(f"{output}: {len(study.trajectories)} runs in {study.wall_time:.1f} s")
