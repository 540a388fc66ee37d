"""What the tests that run the workflow share: the repository, copies of it, a study run in a copy."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def copy_repository(dest: Path) -> Path:
    """Copy the repository's files (tracked and untracked, not ignored; the working tree versions) to ``dest``."""
    listed = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=REPO, capture_output=True, check=True
    ).stdout.decode()
    for name in filter(None, listed.split("\0")):
        src = REPO / name
        if not (src.exists() or src.is_symlink()):
            continue  # deleted in the working tree
        target = dest / name
        target.parent.mkdir(parents=True, exist_ok=True)
        if src.is_symlink():
            target.symlink_to(os.readlink(src))
        else:
            shutil.copy2(src, target)
    return dest


@dataclass(frozen=True)
class Study:
    """A copy of the repository that is also the study's working directory; its own ``src`` is the package imported."""

    root: Path

    def env(self) -> dict[str, str]:
        """The environment of a run: the copy's package first on the path."""
        return {**os.environ, "PYTHONPATH": str(self.root / "src")}

    def snakemake(self, *args: str, timeout: float = 900) -> subprocess.CompletedProcess[str]:
        """``python -m snakemake --snakefile <root>/Snakefile --directory <root> ARGS`` in the copy."""
        snakefile = str(self.root / "Snakefile")
        cmd = [sys.executable, "-m", "snakemake", "--snakefile", snakefile, "--directory", str(self.root), *args]
        return subprocess.run(cmd, cwd=self.root, capture_output=True, text=True, timeout=timeout, env=self.env())


def job_counts(out: str) -> dict[str, int]:
    """The "Job stats" table of a snakemake run or dry run: jobs per rule (empty when there is nothing to do)."""
    if "Job stats:" not in out:
        return {}
    lines = out[out.index("Job stats:") :].splitlines()[3:]
    counts = {}
    for line in lines:
        parts = line.split()
        if len(parts) != 2 or not parts[1].isdigit():
            break
        counts[parts[0]] = int(parts[1])
    counts.pop("total", None)
    return counts
