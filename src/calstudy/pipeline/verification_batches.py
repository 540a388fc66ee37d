"""How a model's verification is cut into jobs: batches of cases, refinement slots.

Plain Python (no heavy imports): ``workflow/rules/simulate.smk`` reads it while it builds the
DAG, the step ``verify`` and the jobs (:mod:`calstudy.pipeline.verification_jobs`) cut by it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

__all__ = ["BATCH_CASES", "SLOTS", "batch_cases", "batch_count", "by_round"]

#: Cases per verification batch job (at most): a batch of a few cases keeps the per-call cost of the
#: right-hand side low and leaves jobs for both cores.
BATCH_CASES = 5
#: The refinement jobs of a round: which runs of each refined row each one integrates. The two
#: take the same number of steps (the half-step run covers half the time), so they take about as long.
SLOTS: tuple[tuple[str, ...], ...] = (("reference", "half-amplitude"), ("half-step",))


def batch_count(cases: Sequence[str] | Mapping[str, Any]) -> int:
    """Verification batch jobs of a model with ``cases``: one per :data:`BATCH_CASES` cases (at least one)."""
    return max(1, math.ceil(len(cases) / BATCH_CASES))


def batch_cases(cases: Sequence[str] | Mapping[str, Any], index: int, count: int) -> list[str]:
    """The cases of batch ``index`` of ``count``: contiguous, sizes differing by at most one.

    >>> batch_cases(["a", "b", "c", "d", "e"], 0, 2), batch_cases(["a", "b", "c", "d", "e"], 1, 2)
    (['a', 'b', 'c'], ['d', 'e'])
    """
    names = list(cases)
    if not 0 <= index < count:
        raise ValueError(f"index = {index} is not allowed: batch index must be in 0..{count - 1}")
    size, extra = divmod(len(names), count)
    start = index * size + min(index, extra)
    return names[start : start + size + (index < extra)]


def by_round(folders: Sequence[str]) -> list[list[str]]:
    """The refinement jobs' folders, given round by round and slot by slot (as the rules list them), one list per round.

    >>> by_round(["r1s0", "r1s1", "r2s0", "r2s1"])
    [['r1s0', 'r1s1'], ['r2s0', 'r2s1']]
    """
    return [list(folders[i : i + len(SLOTS)]) for i in range(0, len(folders), len(SLOTS))]
