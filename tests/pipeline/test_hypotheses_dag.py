"""The hypothesis stage's DAG: one job per combination, whose inputs are the sources of exactly its variants.

In a copy of the repository (tests/conftest.py): the hypothesis jobs of four combinations run,
then editing one variant module schedules only the combinations that apply it (and the merge);
editing the hypotheses figure module schedules no combination job.
"""

from __future__ import annotations

import pytest
import yaml

from tests.repository import Study, copy_repository, job_counts

COMBINATIONS = ["faithful", "printed-eq13", "printed-eq21", "printed-eq13+printed-eq21"]


@pytest.fixture(scope="module")
def hypothesis_study(tmp_path_factory) -> Study:
    study = Study(copy_repository(tmp_path_factory.mktemp("hyp") / "calstudy"))
    (study.root / "four.yaml").write_text(yaml.safe_dump({"hypotheses": {"combinations": COMBINATIONS}}))
    proc = study.snakemake(
        "-j2", "results/hypotheses.nc", "reports/hypotheses.png", "--configfile", "config/ci.yaml", "four.yaml"
    )
    assert proc.returncode == 0, proc.stderr[-4000:]
    return study


def _dry(study: Study) -> dict[str, int]:
    proc = study.snakemake("-n", "results/hypotheses.nc", "reports/hypotheses.png", "--configfile", "config/ci.yaml", "four.yaml")
    assert proc.returncode == 0, proc.stderr[-3000:]
    return job_counts(proc.stdout + proc.stderr)


@pytest.mark.slow
def test_editing_one_variant_reruns_only_its_combinations(hypothesis_study):
    assert _dry(hypothesis_study) == {}
    path = hypothesis_study.root / "src" / "calstudy" / "physics" / "variants" / "printed_eq13.py"
    text = path.read_text()
    try:
        path.write_text(text + "\n# edited by tests/pipeline/test_hypotheses_dag.py\n")
        counts = _dry(hypothesis_study)
    finally:
        path.write_text(text)
    assert counts.get("hypotheses") == 2  # printed-eq13 and printed-eq13+printed-eq21, not faithful or printed-eq21
    assert counts.get("hypotheses_merge") == 1


@pytest.mark.slow
def test_editing_the_figure_module_reruns_no_combination(hypothesis_study):
    path = hypothesis_study.root / "src" / "calstudy" / "presentation" / "figures_hypotheses.py"
    text = path.read_text()
    try:
        path.write_text(text + "\n# edited\n")
        counts = _dry(hypothesis_study)
    finally:
        path.write_text(text)
    assert counts == {"hypotheses_figure": 1}
