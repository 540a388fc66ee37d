"""The worked example of ``docs/pipeline.md`` ("Adding a step") is a test: one module and one rule make a step.

The two code blocks of the section are written into the finished ci study (a copy of the
repository) as the files they name; the new rule runs under Snakemake (alone: the nominal
datasets it reads are there), the new step has its ``calstudy run`` command, and the
command its output names reproduces the output byte for byte.
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from collections.abc import Iterator

import pytest

from tests.repository import REPO, Study

DOC = REPO / "docs" / "pipeline.md"


def _example() -> dict[str, str]:
    """File path -> content: each fenced code block of the section placed after the line naming its file."""
    text = DOC.read_text()
    section = text.split("\n## Adding a step\n", 1)[1].split("\n## ", 1)[0]
    files, start = {}, 0
    for match in re.finditer(r"```(python|snakemake)\n(.*?)```", section, re.S):
        named = re.findall(r"`((?:src|workflow)/[^`\s]+\.(?:py|smk))`", section[start : match.start()])
        if named:  # the last file the text before the block names
            files[named[-1]] = match.group(2)
        start = match.end()
    return files


def test_the_section_names_one_module_and_one_rule():
    files = _example()
    assert sorted(files) == ["src/calstudy/pipeline/steps/nominal_summary.py", "workflow/rules/nominal_summary.smk"]
    rule = files["workflow/rules/nominal_summary.smk"]
    assert len(rule.strip().splitlines()) <= 14, "a rule of a few lines"


@pytest.fixture
def example_study(ci_study: Study) -> Iterator[Study]:
    """The finished ci study with the example's two files added (and removed again, with what they made)."""
    added = [ci_study.root / name for name in _example()]
    made = [ci_study.root / "reports" / "nominal_summary.md", ci_study.root / "logs" / "nominal" / "summary.log"]
    try:
        for path, content in zip(added, _example().values(), strict=True):
            path.write_text(content)
        yield ci_study
    finally:
        for path in [*added, *made]:
            path.unlink(missing_ok=True)


@pytest.mark.slow
def test_the_worked_example_adds_a_step(example_study):
    study = example_study
    proc = study.snakemake("-j2", "reports/nominal_summary.md", "--configfile", "config/ci.yaml")
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "rule nominal_summary:" in proc.stdout + proc.stderr and "rule nominal:" not in proc.stdout + proc.stderr
    md = study.root / "reports" / "nominal_summary.md"
    text = md.read_text()
    assert sum(line.startswith("|") for line in text.splitlines()) == 6 and "| two-roller |" in text  # header, rule, 4 rows
    command = re.search(r"Regenerate: `([^`]*)`\s*$", text).group(1)
    assert command.startswith("calstudy run nominal_summary --datasets results/nominal/")
    help_ = subprocess.run(
        [sys.executable, "-m", "calstudy", "run", "nominal_summary", "--help"], capture_output=True, text=True, env=study.env()
    )
    assert help_.returncode == 0 and "--datasets" in help_.stdout and "--md" in help_.stdout, help_.stderr
    before = md.read_bytes()
    md.unlink()
    replay = [sys.executable, "-m", "calstudy", *shlex.split(command)[1:]]
    again = subprocess.run(replay, capture_output=True, text=True, cwd=study.root, env=study.env())
    assert again.returncode == 0, again.stderr
    assert md.read_bytes() == before
