"""Shared test fixtures: hypothesis profiles; the ci study, run once per session in a copy of the repository.

The suite runs on both cores (pytest-xdist, ``-n 2`` in ``pyproject.toml``). The ci study is run
once for all workers: the first worker that asks for it runs it under a file lock in the
session's shared temporary folder, the others wait and use it. Tests that change the study
while they run (delete, damage or edit a file and put it back) are kept on one worker, one
after the other (the ``xdist_group`` added below); tests that only read the study's results
take :func:`ci_results`, a copy made before any of them could run, and run anywhere.
"""

from __future__ import annotations

import fcntl
import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

from tests.repository import Study, copy_repository

settings.register_profile("ci", max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", max_examples=30, deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")

#: The folders of a finished study that :func:`ci_results` copies (what the steps read and write).
RESULT_FOLDERS = ("results", "reports", "config", "docs", "workflow")


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    # every test that uses the live ci study runs on one worker (it may change the study and restore it)
    for item in items:
        if "ci_study" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.xdist_group("ci_study"))


def _shared_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The session's temporary folder that every xdist worker sees (the base folder itself without xdist)."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


@contextmanager
def _locked(path: Path) -> Iterator[None]:
    with open(path, "a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def _finished_ci_study(tmp_path_factory: pytest.TempPathFactory) -> tuple[Study, Path]:
    """The ci study and the copy of its results, made once per session (whichever worker comes first)."""
    shared = _shared_folder(tmp_path_factory)
    root, snapshot = shared / "ci_study" / "calstudy", shared / "ci_results"
    done, failed = shared / "ci_study.done", shared / "ci_study.failed"
    with _locked(shared / "ci_study.lock"):
        if failed.exists():
            pytest.fail(f"the ci study failed (in another worker):\n{failed.read_text()}")
        if not done.exists():
            study = Study(copy_repository(root))
            proc = study.snakemake("-j2", "reports", "--configfile", "config/ci.yaml")
            if proc.returncode != 0:
                failed.write_text(proc.stderr[-4000:])
                pytest.fail(f"the ci study failed:\n{proc.stderr[-4000:]}")
            for name in RESULT_FOLDERS:
                shutil.copytree(root / name, snapshot / name, symlinks=True)
            done.write_text("ok\n")
    return Study(root), snapshot


@pytest.fixture(scope="session")
def ci_study(tmp_path_factory: pytest.TempPathFactory) -> Study:
    """The ci study (``snakemake -j2 reports --configfile config/ci.yaml``), finished, in a temporary copy of the repository."""
    return _finished_ci_study(tmp_path_factory)[0]


@pytest.fixture(scope="session")
def ci_results(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A copy of the finished ci study's results, reports and the files they were made from; never changed by a test."""
    return _finished_ci_study(tmp_path_factory)[1]
