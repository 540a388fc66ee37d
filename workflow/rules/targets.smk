# What the target `reports` (in the Snakefile) asks for, and the check that runs before any job.

import atexit

from calstudy.data.netcdf import damaged_datasets
from calstudy.pipeline import worker
from calstudy.pipeline.layout import study_outputs as layout_study_outputs

# the run's warm worker, launched while the DAG is built and awaited in onstart (below); stopped
# with the run, and at exit should the run end before onstart (nothing to do)
WORKER: dict = {}
atexit.register(lambda: worker.stop(WORKER.pop("server", None)))


def _launch_worker(force: bool = False):
    """Start the run's warm worker (calstudy.pipeline.worker) without waiting: its imports overlap the DAG build.

    Called from the target's input function (the executor is known by then) for a local run that
    executes jobs; onstart waits for it (or starts it, for another target). A run with nothing to
    do never reaches onstart: the worker then exits with Snakemake (it watches its parent).
    """
    if "server" in WORKER and not force:
        return WORKER["server"]
    if force or (workflow.local_exec and workflow.is_main_process and not workflow.dryrun and not workflow.touch):
        os.makedirs("logs", exist_ok=True)
        WORKER["server"] = worker.launch(log="logs/worker.log")
        return WORKER["server"]
    return None


def reports_inputs(wildcards) -> dict:
    """The target's inputs (:func:`study_outputs`); asked for while the DAG is built, it also launches the worker."""
    _launch_worker()
    return study_outputs(wildcards)


def study_outputs(wildcards) -> dict:
    """Every file of the study the README documents, by kind (calstudy.pipeline.layout.study_outputs)."""
    return layout_study_outputs(STUDY, REPO)


# A damaged dataset (cut short by a crash or a full disk) stops the run before any job starts,
# naming the file: once a job starts, Snakemake deletes its old outputs, and a job reading the
# file would fail only then. Reads each file's first bytes only (calstudy.data.netcdf.damage).
onstart:
    _outputs = [[group] if isinstance(group, str) else group for group in study_outputs(None).values()]
    _damaged = damaged_datasets(path for group in _outputs for path in group)
    if _damaged:
        raise WorkflowError(
            "damaged datasets, nothing was run or deleted:\n  "
            + "\n  ".join(_damaged)
            + "\ndelete them and run the workflow again: Snakemake rebuilds them (and what depends on them)"
        )
    # The run's warm worker (calstudy.pipeline.worker): the jobs' imports paid once. Local runs only:
    # a SLURM job must run where SLURM put it, so with any other executor the jobs start cold.
    if workflow.local_exec and workflow.is_main_process:
        WORKER["server"] = worker.ready(WORKER.get("server") or _launch_worker(force=True))


# The worker stops with the run (and by itself should Snakemake be killed).
onsuccess:
    worker.stop(WORKER.pop("server", None))


onerror:
    worker.stop(WORKER.pop("server", None))
