"""The hypothesis stage's DAG: one job per combination, whose inputs are the sources of exactly its variants.

On the finished ci study (tests/conftest.py): editing one variant module schedules only the
combinations that apply it (and the merge); editing the hypotheses figure module schedules no
combination job.
"""

from __future__ import annotations

import pytest

from calstudy.pipeline import settings
from calstudy.pipeline.config import load_config
from tests.repository import Study, job_counts

TARGETS = ("results/hypotheses.nc", "reports/hypotheses.png")


def _dry(study: Study) -> dict[str, int]:
    proc = study.snakemake("-n", *TARGETS, "--configfile", "config/ci.yaml")
    assert proc.returncode == 0, proc.stderr[-3000:]
    return job_counts(proc.stdout + proc.stderr)


def _combinations(study: Study) -> list[str]:
    files = [study.root / "config" / "config.yaml", study.root / "config" / "ci.yaml"]
    return settings.hypothesis_combinations(load_config(files))


@pytest.mark.slow
def test_editing_one_variant_reruns_only_its_combinations(ci_study):
    assert _dry(ci_study) == {}
    combinations = _combinations(ci_study)
    applying = [c for c in combinations if "printed-eq13" in c.split("+")]
    assert applying and len(applying) < len(combinations) - 1  # the test can tell "only these" from "all"
    path = ci_study.root / "src" / "calstudy" / "physics" / "variants" / "printed_eq13.py"
    text = path.read_text()
    try:
        path.write_text(text + "\n# edited by tests/pipeline/test_hypotheses_dag.py\n")
        counts = _dry(ci_study)
    finally:
        path.write_text(text)
    assert counts.get("hypotheses") == len(applying)  # e.g. printed-eq13+printed-eq21, not faithful or the others
    assert counts.get("hypotheses_merge") == 1


@pytest.mark.slow
def test_editing_the_figure_module_reruns_no_combination(ci_study):
    path = ci_study.root / "src" / "calstudy" / "presentation" / "figures_hypotheses.py"
    text = path.read_text()
    try:
        path.write_text(text + "\n# edited\n")
        counts = _dry(ci_study)
    finally:
        path.write_text(text)
    assert counts == {"hypotheses_figure": 1}
