"""Progress lines of the long jobs (the nonlinear verification, the runs past the linear range)."""

from __future__ import annotations

import logging
import time
from collections.abc import Callable

__all__ = ["Progress"]

log = logging.getLogger(__name__)


class Progress:
    """Progress lines of a long job: ``<label>: <done>/<total> <what>, <elapsed> s elapsed, ~<left> s left``.

    Logged (INFO, on ``logger``) at the first item, then at most every ``interval`` seconds of wall
    time, and at the last; the remaining time is extrapolated from the mean time per item so far.

    >>> import logging, sys
    >>> demo = logging.getLogger("demo"); demo.addHandler(logging.StreamHandler(sys.stdout)); demo.setLevel("INFO")
    >>> ticks = iter([0.0, 1.0, 2.0, 4.0])
    >>> progress = Progress("verify two-roller", 3, "rows", logger=demo, clock=lambda: next(ticks))
    >>> for _ in range(3):
    ...     progress.step()
    verify two-roller: 1/3 rows, 1.0 s elapsed, ~2.0 s left
    verify two-roller: 3/3 rows, 4.0 s elapsed, ~0.0 s left
    """

    def __init__(
        self,
        label: str,
        total: int,
        what: str,
        *,
        logger: logging.Logger = log,
        interval: float = 10.0,
        clock: Callable[[], float] = time.perf_counter,
    ) -> None:
        self.label, self.total, self.what = label, int(total), what
        self.logger, self.interval, self.clock = logger, float(interval), clock
        self.done = 0
        self.started = clock()
        self.last: float | None = None

    def step(self, count: int = 1) -> None:
        """Count ``count`` items done; log a line when due."""
        self.done += count
        now = self.clock()
        if self.last is not None and now - self.last < self.interval and self.done < self.total:
            return
        self.last = now
        elapsed = now - self.started
        left = elapsed / self.done * (self.total - self.done) if self.done else float("nan")
        self.logger.info(
            "%s: %d/%d %s, %.1f s elapsed, ~%.1f s left", self.label, self.done, self.total, self.what, elapsed, left
        )
