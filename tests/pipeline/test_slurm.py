"""The ci study through a real SLURM (``--profile profiles/slurm``), compared with the local run.

Marked ``slurm`` and run only when asked for (``python -m pytest -m slurm``): it starts a
single-node SLURM on this machine with ``scripts/slurm/start-local-slurm.sh`` (root; Debian
packages through apt-get when SLURM is not installed), which the default run must not do.
The local run is the session's ci study (``tests/conftest.py``); the SLURM run is the same study
in another copy of the repository, every job that is not a ``localrules:`` rule submitted with
``sbatch`` by snakemake-executor-plugin-slurm. Independent route: the same code run by two
executors must give the same numbers, so every data variable of every ``results/**/*.nc`` and
every row of ``reports/verification.csv`` are compared exactly. See docs/slurm.md.
"""

from __future__ import annotations

import csv
import os
import re
import shutil
import subprocess

import pytest
import xarray as xr

from tests.repository import REPO, Study, copy_repository, job_counts

pytestmark = [
    pytest.mark.slurm,
    pytest.mark.slow,
    # a mark, not a fixture: evaluated before any fixture (the session's ci study included) is set up
    pytest.mark.skipif(
        "'slurm' not in (config.option.markexpr or '')",
        reason="starts a single-node SLURM as root: run it with `python -m pytest -m slurm`",
    ),
]

SCRIPT = REPO / "scripts" / "slurm" / "start-local-slurm.sh"
PROFILE = REPO / "profiles" / "slurm"


@pytest.fixture(scope="module")
def local_slurm() -> None:
    """A running single-node SLURM (started by the repository's script; stopped again if it was not running)."""
    if os.geteuid() != 0:
        pytest.skip("scripts/slurm/start-local-slurm.sh needs root (it installs packages and starts munged, slurmctld, slurmd)")
    if shutil.which("sbatch") is None and shutil.which("apt-get") is None:
        pytest.skip("SLURM is not installed and there is no apt-get to install it")
    was_up = subprocess.run([str(SCRIPT), "status"], capture_output=True, text=True).stdout.count(": running") == 3
    proc = subprocess.run([str(SCRIPT), "start"], capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-4000:]
    again = subprocess.run([str(SCRIPT), "start"], capture_output=True, text=True, timeout=120)
    assert again.returncode == 0, again.stderr[-4000:]
    assert "starting" not in again.stderr, again.stderr  # idempotent: nothing started twice
    assert re.search(r"^\S+ compute\* idle 2 ", again.stdout, re.M), again.stdout
    yield
    if not was_up:
        subprocess.run([str(SCRIPT), "stop"], capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def slurm_study(local_slurm, tmp_path_factory) -> tuple[Study, str]:
    """The ci study run through ``--profile profiles/slurm`` in a fresh copy of the repository, and its log."""
    study = Study(copy_repository(tmp_path_factory.mktemp("slurm") / "calstudy"))
    proc = study.snakemake(
        "reports",
        "--configfile",
        "config/ci.yaml",
        "--profile",
        str(PROFILE),
        "--workflow-profile",
        "none",
        # the plugin's first status check comes 40 s after a submission by default; jobs here take seconds
        "--slurm-init-seconds-before-status-checks",
        "2",
        # the profile's 16 GB merge jobs (for 10^6-point sweeps) would run one at a time on this node
        "--set-resources",
        "linear:mem_mb=4000",
        timeout=1800,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-6000:]
    return study, out


def test_jobs_ran_as_slurm_jobs(slurm_study):
    _, out = slurm_study
    submitted = re.findall(r"has been submitted with SLURM jobid (\d+)", out)
    counts = job_counts(out)
    localrules = set(re.findall(r"localrule (\w+):", out))
    remote = sum(n for rule, n in counts.items() if rule not in localrules)
    assert remote > 0 and len(submitted) == remote, (len(submitted), counts, localrules)
    assert "Slurm accounting storage is disabled" not in out
    states = subprocess.run(
        ["squeue", "--states=all", "--noheader", "--format=%i|%T", "--jobs", ",".join(submitted)],
        capture_output=True,
        text=True,
    ).stdout
    seen = dict(line.split("|") for line in states.split())
    assert set(seen.values()) <= {"COMPLETED"}, seen  # every job SLURM still remembers (MinJobAge) completed


def test_every_dataset_equals_the_local_run(ci_study, slurm_study):
    study, _ = slurm_study
    local = sorted(p.relative_to(ci_study.root) for p in (ci_study.root / "results").rglob("*.nc"))
    remote = sorted(p.relative_to(study.root) for p in (study.root / "results").rglob("*.nc"))
    assert local and local == remote
    for name in local:
        with xr.open_dataset(ci_study.root / name) as a, xr.open_dataset(study.root / name) as b:
            assert sorted(a.data_vars) == sorted(b.data_vars), name
            for var in a.data_vars:
                xr.testing.assert_identical(a[var].load(), b[var].load())  # values, dims, coordinates and attributes


def test_verification_rows_equal_the_local_run(ci_study, slurm_study):
    study, _ = slurm_study
    with open(ci_study.root / "reports" / "verification.csv", newline="") as f:
        local = list(csv.reader(f))
    with open(study.root / "reports" / "verification.csv", newline="") as f:
        remote = list(csv.reader(f))
    assert len(local) > 1 and local == remote
