"""The nonlinear verification of one model as the workflow's jobs, and in one piece.

Every oscillating mode of every case (nominal, sweep ends, config cases) is simulated three times
(reference, half amplitude, half step) with the full nonlinear nip forces; the table compares the
extracted frequencies and growth rates with the linear eigenvalues
(:mod:`calstudy.studies.verification`). Each simulation is also written as a NetCDF trajectory
and, if asked, a Rerun recording under ``results/trajectories/<model>/``.

:func:`verify_whole` does all of it in one process (``calstudy run verify``). The workflow splits
the same work into jobs that give the same files (``workflow/rules/simulate.smk``):

* :func:`run_batch` (step ``verification_batch``) — batch ``i`` of
  :func:`calstudy.pipeline.verification_batches.batch_count`: the runs of a contiguous share of the cases,
  their rows (a partial table) and trajectories;
* :func:`run_refinement` (step ``verification_refine``) — one refinement round's runs of one slot
  (:data:`calstudy.pipeline.verification_batches.SLOTS`: the reference and half-amplitude runs, or the
  half-step runs, each over the whole run length) of every row that the rows so far send to
  refinement (:func:`calstudy.studies.verification.refinement_request` needs every batch's rows:
  the factor follows the worst row of the model); nothing to do, an empty folder;
* :func:`merge` (step ``verify`` given the parts) — the rows of the batches with every round's
  refined rows in their place, the table and the trajectory folder (hard links of the parts'
  files, the refined runs' files replacing the first ones).

Every job builds the same plan (:func:`calstudy.studies.verification.plan_verification`: the cases'
eigenanalyses and the common run length), and the runs of a batch do not interact, so the split
changes no number.
"""

from __future__ import annotations

import os
import shutil
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import xarray as xr

from calstudy.data.netcdf import read_dataset
from calstudy.physics.models import get_model
from calstudy.pipeline.outputs import write_dataset
from calstudy.pipeline.provenance import Provenance
from calstudy.pipeline.verification_batches import SLOTS, batch_cases
from calstudy.studies.verification import (
    VerificationPlan,
    plan_verification,
    refinement_plan,
    refinement_request,
    replace_rows,
    run_id,
    simulate_runs,
    table_records,
    verification_rows,
    verification_table,
    verify,
)

__all__ = ["merge", "run_batch", "run_refinement", "verify_whole"]


def _plan(model: str, cases: Mapping[str, Mapping[str, float]], periods: int) -> VerificationPlan:
    return plan_verification(get_model(model), {k: dict(v) for k, v in cases.items()}, periods=periods)


def _write_trajectories(trajectories: Sequence[xr.Dataset], out_dir: Path, recordings: bool, provenance: Provenance) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    if recordings and trajectories:  # rerun is imported only by a job that writes recordings
        from calstudy.presentation.recording import write_recording
    for ds in trajectories:
        name = ds.attrs["run_id"]
        write_dataset(ds, out_dir / f"{name}.nc", provenance)
        if recordings:
            write_recording(ds, out_dir / f"{name}.rrd")


def verify_whole(
    *,
    model: str,
    cases: Mapping[str, Mapping[str, float]],
    periods: int,
    refinements: int,
    recordings: bool,
    output: str,
    trajectories: str,
    provenance: Provenance,
) -> None:
    """Verify ``model`` at ``cases`` and write the table ``output``, the trajectories and the recordings."""
    result = verify(get_model(model), {k: dict(v) for k, v in cases.items()}, periods=periods, refinements=refinements)
    out_dir = Path(trajectories)
    _write_trajectories(result.trajectories, out_dir, recordings, provenance)
    table = result.table
    table.attrs["trajectories"] = str(out_dir)
    write_dataset(table, output, provenance)
    _report(output, table, len(result.trajectories), result.wall_time)


def _report(output: str, table: xr.Dataset, runs: int, wall: float) -> None:
    passed = int(table["growth_rate_pass"].sum()), int(table["frequency_pass"].sum())
    print(
        f"{output}: {table.sizes['row']} rows, growth rate pass {passed[0]}, frequency pass {passed[1]}, "
        f"{runs} trajectories in {wall:.1f} s"
    )


def run_batch(
    *,
    model: str,
    cases: Mapping[str, Mapping[str, float]],
    periods: int,
    refinements: int,
    recordings: bool,
    index: int,
    count: int,
    output: str,
    trajectories: str,
    provenance: Provenance,
) -> None:
    """Batch ``index`` of ``count``: simulate its cases' runs, write their trajectories and their rows (``output``)."""
    del refinements  # the refinement jobs read it
    started = time.perf_counter()
    plan = _plan(model, cases, periods)
    names = batch_cases(cases, index, count)
    simulated = simulate_runs(plan, plan.case_runs(names))
    rows, _ = verification_rows(plan, simulated)
    _write_trajectories(simulated, Path(trajectories), recordings, provenance)
    wall = time.perf_counter() - started
    table = verification_table(plan, rows, wall)
    write_dataset(table, output, provenance)
    print(f"{output}: batch {index + 1}/{count} ({', '.join(names)}), {table.sizes['row']} rows, {len(simulated)} runs")


def _rounds(
    plan: VerificationPlan, tables: Sequence[str], rounds: Sequence[Sequence[str]]
) -> tuple[list[dict[str, Any]], int, list[tuple[int, dict[str, list[int]]]]]:
    """The rows after the batches and the refinement rounds done (their folders, by round), the periods, each round's request."""
    rows = [rec for path in tables for rec in table_records(read_dataset(path))]
    periods = plan.periods
    requests = []
    for folders in rounds:
        periods, wanted = refinement_request(rows, periods)
        requests.append((periods, wanted))
        if not wanted:
            break
        for case, modes in wanted.items():
            again = refinement_plan(plan, case, modes, periods)
            found = {}
            for run in again.runs:
                name = f"{run_id(plan.model, run)}.nc"
                paths = [Path(folder) / name for folder in folders if (Path(folder) / name).exists()]
                if not paths:
                    raise FileNotFoundError(f"refinement trajectory {name} is in none of {', '.join(map(str, folders))}")
                found[name] = read_dataset(paths[0])
            new_rows, _ = verification_rows(again, list(found.values()))
            rows = replace_rows(rows, new_rows)
    return rows, periods, requests


def run_refinement(
    *,
    model: str,
    cases: Mapping[str, Mapping[str, float]],
    periods: int,
    refinements: int,
    recordings: bool,
    round_index: int,
    slot: int,
    tables: Sequence[str],
    earlier: Sequence[Sequence[str]],
    trajectories: str,
    provenance: Provenance,
) -> None:
    """Refinement round ``round_index`` (1-based), slot ``slot``: simulate its runs of the rows still short.

    ``tables`` are the batches' partial tables, ``earlier`` the folders of the rounds before
    (one list of slot folders per round). Writes the runs' trajectories into ``trajectories``
    (an empty folder if no row needs this round).
    """
    if not 1 <= round_index <= refinements:
        raise ValueError(f"round_index = {round_index} is not allowed: must be in 1..{refinements} (verification.refinements)")
    if not 0 <= slot < len(SLOTS):
        raise ValueError(f"slot = {slot} is not allowed: must be in 0..{len(SLOTS) - 1}")
    out_dir = Path(trajectories)
    out_dir.mkdir(parents=True, exist_ok=True)
    # the first round needs the batches' rows only: no plan (eigenanalyses) when nothing is short
    first = [rec for path in tables for rec in table_records(read_dataset(path))]
    if not refinement_request(first, periods)[1]:
        print(f"{trajectories}: round {round_index}: every row meets its uncertainty target")
        return
    plan = _plan(model, cases, periods)
    rows, done_periods, requests = _rounds(plan, tables, earlier)
    if requests and not requests[-1][1]:
        print(f"{trajectories}: round {round_index}: nothing left to refine")
        return
    new_periods, wanted = refinement_request(rows, done_periods)
    if not wanted:
        print(f"{trajectories}: round {round_index}: every row meets its uncertainty target")
        return
    for case, modes in wanted.items():
        again = refinement_plan(plan, case, modes, new_periods)
        simulated = simulate_runs(again, again.case_runs([case], SLOTS[slot]))
        _write_trajectories(simulated, out_dir, recordings, provenance)
    print(f"{trajectories}: round {round_index} slot {slot}: {dict(wanted)} over {new_periods} periods")


def _link(src: Path, dest: Path) -> None:
    if dest.exists():
        dest.unlink()
    try:
        os.link(src, dest)
    except OSError:  # another file system: copy
        shutil.copy2(src, dest)


def merge(
    *,
    model: str,
    cases: Mapping[str, Mapping[str, float]],
    periods: int,
    refinements: int,
    recordings: bool,
    tables: Sequence[str],
    parts: Sequence[str],
    rounds: Sequence[Sequence[str]],
    output: str,
    trajectories: str,
    provenance: Provenance,
) -> None:
    """The table ``output`` and trajectory folder from the batches (``tables``, ``parts``) and the refinement ``rounds``."""
    del recordings
    started = time.perf_counter()
    if len(rounds) != refinements:
        raise ValueError(f"rounds: {len(rounds)} given, verification.refinements = {refinements} needs one list per round")
    plan = _plan(model, cases, periods)
    rows, _, _ = _rounds(plan, tables, rounds)
    out_dir = Path(trajectories)
    out_dir.mkdir(parents=True, exist_ok=True)
    for folder in [*parts, *(f for folders in rounds for f in folders)]:  # later rounds replace earlier files
        for src in sorted(Path(folder).iterdir()):
            _link(src, out_dir / src.name)
    count = len(list(out_dir.glob("*.nc")))
    wall = time.perf_counter() - started + sum(float(read_dataset(t).attrs.get("wall_time_s", 0.0)) for t in tables)
    table = verification_table(plan, rows, wall)
    table.attrs["trajectories"] = str(out_dir)
    write_dataset(table, output, provenance)
    _report(output, table, count, wall)
