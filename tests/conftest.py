"""Shared test fixtures: hypothesis profiles; the ci study, run once per session in a copy of the repository."""

from __future__ import annotations

import os

import pytest
from hypothesis import HealthCheck, settings

from tests.repository import Study, copy_repository

settings.register_profile("ci", max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("dev", max_examples=30, deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")


@pytest.fixture(scope="session")
def ci_study(tmp_path_factory) -> Study:
    """The ci study (``snakemake -j2 reports --configfile config/ci.yaml``), finished, in a temporary copy of the repository."""
    study = Study(copy_repository(tmp_path_factory.mktemp("study") / "calstudy"))
    proc = study.snakemake("-j2", "reports", "--configfile", "config/ci.yaml")
    assert proc.returncode == 0, proc.stderr[-4000:]
    return study
