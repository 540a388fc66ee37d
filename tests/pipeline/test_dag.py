"""The code-aware, path-free DAG, on the finished ci study in a copy of the repository (conftest.py).

* the import closure of a step (calstudy.pipeline.sources) is what the step module imports;
* editing a physics module schedules the grid, linear, nonlinear, figure and report jobs;
  editing presentation/figures.py only figure jobs and the report;
* the same config under another path, a second config file that changes nothing, and the
  study moved to another folder give "Nothing to be done".
"""

from __future__ import annotations

import contextlib
import os
import shutil
import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest

from calstudy.pipeline.config import load_config
from calstudy.pipeline.sources import display_path, module_imports, module_sources, step_sources
from tests.repository import Study, job_counts

COMPUTE = {"grid", "linear", "linear_chunk", "nominal", "verify", "beyond", "scan", "mechanism"}
FIGURES = {"paper_figure", "stability_map", "root_locus", "verification_figure", "beyond_figure", "scan_figure"}


# -- the import closure -----------------------------------------------------------------------------------


def _names(paths: list[Path]) -> set[str]:
    import calstudy

    root = Path(calstudy.__file__).resolve().parent
    return {str(p.relative_to(root)) for p in paths}


def test_the_closure_follows_imports_transitively_with_their_packages():
    files = _names(module_sources("calstudy.pipeline.steps.figure"))
    assert {"pipeline/steps/figure.py", "presentation/figures.py", "presentation/__init__.py", "__init__.py"} <= files
    assert "data/netcdf.py" in files  # imported by the step, read_dataset
    # what the figure step does not run is not an input: no report, no simulation, no config handling
    for absent in ("presentation/report.py", "studies/verification.py", "pipeline/config.py", "pipeline/run.py", "cli.py"):
        assert absent not in files, absent


def test_the_closure_counts_lazy_imports(tmp_path, monkeypatch):
    """An import inside a function is part of the closure (it runs when the function does)."""
    assert "calstudy.pipeline.config" in module_imports("calstudy.pipeline.study")  # imported inside Study.plan
    files = _names(module_sources("calstudy.pipeline.run"))
    assert "pipeline/config.py" in files and "studies/sweep.py" in files  # config.plan imports sweep lazily


def test_step_sources_are_relative_below_the_working_directory(tmp_path, monkeypatch):
    import calstudy

    package = Path(calstudy.__file__).resolve().parent
    monkeypatch.chdir(package.parent)
    assert all(not os.path.isabs(p) and p.startswith("calstudy/") for p in step_sources("grid"))
    monkeypatch.chdir(tmp_path)
    assert all(os.path.isabs(p) for p in step_sources("grid"))
    assert display_path(tmp_path / "a" / "b.txt") == os.path.join("a", "b.txt")


# -- the DAG on the finished study ----------------------------------------------------------------------


def dry_run(study: Study, *args: str, root: Path | None = None) -> tuple[dict[str, int], str]:
    proc = study.snakemake("-n", "reports", *args) if root is None else Study(root).snakemake("-n", "reports", *args)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-3000:]
    return job_counts(out), out


@contextlib.contextmanager
def edited(path: Path, extra: str) -> Iterator[None]:
    """Append ``extra`` to ``path``; restore its content and times afterwards (the study stays finished)."""
    text, stat = path.read_text(), path.stat()
    path.write_text(text + extra)
    try:
        yield
    finally:
        path.write_text(text)
        os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))


@pytest.mark.slow
def test_a_finished_study_has_nothing_to_do(ci_study):
    counts, out = dry_run(ci_study, "--configfile", "config/ci.yaml")
    assert "Nothing to be done" in out and counts == {}


@pytest.mark.slow
def test_editing_a_physics_module_reruns_the_linear_nonlinear_figure_and_report_jobs(ci_study):
    with edited(ci_study.root / "src" / "calstudy" / "physics" / "nip.py", "\n# an edit of the nip forces\n"):
        counts, _ = dry_run(ci_study, "--configfile", "config/ci.yaml")
    config = load_config([ci_study.root / "config" / "config.yaml", ci_study.root / "config" / "ci.yaml"])
    assert counts["grid"] == counts["linear"] == len(config["sweeps"])
    assert counts["verify"] == len(config["verification"]["models"]) and counts["beyond"] == len(config["beyond"]["cases"])
    for rule in ("scan", "mechanism", "nominal", "stability_map", "root_locus", "report_html"):
        assert counts.get(rule, 0) >= 1, (rule, counts)
    assert counts["paper_figure"] == 3


@pytest.mark.slow
def test_touching_a_source_without_changing_it_reruns_nothing(ci_study):
    # the rules carry a digest of their sources' contents (params `code`), not the files' times
    path = ci_study.root / "src" / "calstudy" / "physics" / "nip.py"
    stat = path.stat()
    os.utime(path)  # newer than every output
    try:
        counts, out = dry_run(ci_study, "--configfile", "config/ci.yaml")
    finally:
        os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert "Nothing to be done" in out and counts == {}


@pytest.mark.slow
def test_editing_the_figure_module_reruns_only_figure_jobs_and_the_report(ci_study):
    with edited(ci_study.root / "src" / "calstudy" / "presentation" / "figures.py", "\n# a restyled figure\n"):
        counts, _ = dry_run(ci_study, "--configfile", "config/ci.yaml")
    assert counts, "nothing scheduled"
    assert set(counts) <= FIGURES | {"report_html", "reports"}, counts
    assert counts["paper_figure"] == 3 and counts["report_html"] == 1
    assert not set(counts) & COMPUTE, counts


@pytest.mark.slow
def test_the_same_config_under_another_path_has_nothing_to_do(ci_study):
    other = ci_study.root / "other"
    other.mkdir(exist_ok=True)
    shutil.copy(ci_study.root / "config" / "ci.yaml", other / "ci_copy.yaml")
    (other / "same.yaml").write_text("scan: {samples: 300}\nverification: {periods: 8}\n")  # what ci.yaml says already
    counts, out = dry_run(ci_study, "--configfile", "other/ci_copy.yaml")
    assert "Nothing to be done" in out and counts == {}
    counts, out = dry_run(ci_study, "--configfile", "config/ci.yaml", "other/same.yaml")
    assert "Nothing to be done" in out and counts == {}


@pytest.mark.slow
def test_a_config_change_reruns_exactly_the_affected_jobs(ci_study):
    (ci_study.root / "other").mkdir(exist_ok=True)
    (ci_study.root / "other" / "scan.yaml").write_text("scan: {seed: 1}\n")
    counts, _ = dry_run(ci_study, "--configfile", "config/ci.yaml", "other/scan.yaml")
    assert counts["scan"] == 2 and set(counts) <= {"scan", "scan_figure", "nonlinear_summaries", "report_html", "reports"}, counts


@pytest.mark.slow
def test_the_study_moved_to_another_folder_has_nothing_to_do(ci_study, tmp_path):
    moved = tmp_path / "elsewhere" / "calstudy"
    moved.parent.mkdir(parents=True)
    subprocess.run(["cp", "-a", str(ci_study.root), str(moved)], check=True)
    counts, out = dry_run(ci_study, "--configfile", "config/ci.yaml", root=moved)
    assert "Nothing to be done" in out and counts == {}
