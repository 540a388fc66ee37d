"""Time one 1000 × 1000 stability map through the pipeline and measure its memory (issue 12, item 2).

    .venv/bin/python scripts/bench_dense_map.py [--rev REV] [--base ci|default] [--cold] [--keep]

Clones this repository at ``REV`` (default ``HEAD``: committed files only) into a scratch
directory and runs there, from an empty results folder, with the clone's own sources first on
``PYTHONPATH`` and this repository's ``.venv/bin`` first on ``PATH``::

    snakemake -j2 reports/stability_map_dense_map.png --configfile config/ci.yaml config/dense_map.yaml

(``--base default``: config/config.yaml alone under the overlay). That builds the map's grid, its
linear_chunk jobs (``chunks`` in config/dense_map.yaml), the merge and the figure, nothing else.
Prints the wall time of the snakemake command, the peak resident memory of its whole process
tree (the sum over snakemake and every job running at the same time, sampled every 50 ms with
psutil) and of its largest single process, each job's wall time and peak memory from the
clone's ``benchmarks/`` files (Snakemake's ``benchmark:`` directive), the sizes of the files
written and the load average before and after (on a shared machine the figures are upper bounds).

The compiled kernels (numba, ``cache=True``) are cached next to the clone's sources: by default
they are compiled before the clock starts (one small map chunk, as any earlier use of an
installed environment would have done); ``--cold`` times them compiling inside the jobs.
``--keep`` keeps the clone (its path is printed), e.g. to compare results of two revisions.
"""

from __future__ import annotations

import argparse
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import psutil

REPO = Path(__file__).resolve().parents[1]
TARGET = "reports/stability_map_dense_map.png"
#: A small map through linear_chunk: compiles and caches every kernel a map job uses.
WARM_UP = """
from calstudy.studies.sweep import assemble_linear, grid_dataset, linear_chunk, sweep_spec_from_config
import yaml
entry = yaml.safe_load(open("config/dense_map.yaml"))["sweeps"]["dense_map"]
for axis in entry["axes"]:
    axis["num"] = 4
grid = grid_dataset(sweep_spec_from_config("warm_up", entry))
assemble_linear(grid, [linear_chunk(grid, 0, 2), linear_chunk(grid, 1, 2)])
"""


def tree_rss(proc: psutil.Process) -> tuple[int, int]:
    """Memory of ``proc`` and all its descendants (bytes): the sum of their PSS and the largest single RSS.

    PSS (proportional set size) counts a page shared by k processes 1/k in each, so the sum is
    the memory the tree holds: the run's warm worker (calstudy.pipeline.worker) and its forks
    share the pages of everything the worker imported, which summed RSS would count once per fork.
    """
    total, largest = 0, 0
    for p in [proc, *proc.children(recursive=True)]:
        try:
            full = p.memory_full_info()
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            continue
        total += getattr(full, "pss", full.rss)
        largest = max(largest, full.rss)
    return total, largest


def run_measured(cmd: list[str], cwd: Path, env: dict[str, str], log: Path) -> tuple[int, float, int, int]:
    """Run ``cmd``; return its exit status, wall time (s), peak tree PSS and peak single-process RSS (bytes)."""
    peak_total, peak_single = 0, 0
    with open(log, "w") as out:
        start = time.perf_counter()
        proc = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=out, stderr=subprocess.STDOUT)
        watched = psutil.Process(proc.pid)
        while proc.poll() is None:
            total, single = tree_rss(watched)
            peak_total, peak_single = max(peak_total, total), max(peak_single, single)
            time.sleep(0.05)
        wall = time.perf_counter() - start
    return proc.returncode, wall, peak_total, peak_single


def job_table(root: Path) -> list[tuple[str, float, float]]:
    """``(job, wall time s, max RSS MB)`` from every ``benchmarks/**/*.tsv`` of the run."""
    rows = []
    for tsv in sorted((root / "benchmarks").rglob("*.tsv")):
        with open(tsv) as fh:
            for row in csv.DictReader(fh, delimiter="\t"):
                rss = float(row["max_rss"]) if row.get("max_rss") not in (None, "", "NA", "-") else float("nan")
                rows.append((str(tsv.relative_to(root / "benchmarks").with_suffix("")), float(row["s"]), rss))
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rev", default="HEAD", help="revision to clone (default HEAD)")
    parser.add_argument("--base", choices=("ci", "default"), default="ci", help="the study config under the overlay")
    parser.add_argument("--cold", action="store_true", help="do not compile the kernels before the clock starts")
    parser.add_argument("--keep", action="store_true", help="keep the scratch clone")
    args = parser.parse_args(argv)
    venv_bin = REPO / ".venv" / "bin"
    work = Path(tempfile.mkdtemp(prefix="calstudy-dense-map."))
    subprocess.run(["git", "clone", "--quiet", str(REPO), str(work)], check=True)
    subprocess.run(["git", "-C", str(work), "checkout", "--quiet", "--detach", args.rev], check=True)
    rev = subprocess.run(["git", "-C", str(work), "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    env = {**os.environ, "PYTHONPATH": str(work / "src"), "PATH": f"{venv_bin}{os.pathsep}{os.environ.get('PATH', '')}"}
    python = str(venv_bin / "python")
    print(f"clone: {work} at {rev} ({args.rev})")
    print(f"load average before: {' '.join(open('/proc/loadavg').read().split()[:3])} on {os.cpu_count()} cores")
    if not args.cold:
        start = time.perf_counter()
        subprocess.run([python, "-c", WARM_UP], cwd=work, env=env, check=True)
        print(f"kernels compiled before the clock: {time.perf_counter() - start:.1f} s")
    configs = (["config/ci.yaml"] if args.base == "ci" else []) + ["config/dense_map.yaml"]
    cmd = [python, "-m", "snakemake", "-j2", TARGET, "--configfile", *configs]
    print("command:", " ".join(["snakemake", *cmd[3:]]))
    status, wall, peak_total, peak_single = run_measured(cmd, work, env, work / "bench.log")
    print(f"load average after: {' '.join(open('/proc/loadavg').read().split()[:3])}")
    if status != 0:
        print(f"snakemake failed (exit {status}); the end of its log {work / 'bench.log'}:")
        print("\n".join((work / "bench.log").read_text().splitlines()[-40:]))
        return 1
    print(f"wall time: {wall:.1f} s")
    print(
        f"peak memory of the process tree: {peak_total / 2**20:.0f} MB, sum of PSS"
        f" (largest single process {peak_single / 2**20:.0f} MB RSS)"
    )
    print("jobs (Snakemake benchmark files):")
    for job, seconds, rss in job_table(work):
        print(f"  {job:40s} {seconds:7.1f} s  max RSS {rss:7.0f} MB")
    print("files:")
    for name in ("results/grid/dense_map.nc", "results/linear/dense_map.nc", TARGET, TARGET.replace(".png", ".svg")):
        path = work / name
        print(f"  {name:40s} {path.stat().st_size / 1e6:8.1f} MB" if path.exists() else f"  {name}: missing")
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
