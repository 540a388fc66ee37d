"""The configuration of a run and what is derived from it, as the steps' declarations take them."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import cached_property
from typing import Any

__all__ = ["Study"]


class Study:
    """The configuration of a run, its files (as the stand-alone command names them) and its plan.

    The plan (:func:`calstudy.pipeline.config.plan`: each sweep's shape, the verification cases)
    is computed when first asked for, or given (the workflow's, already checked).
    """

    def __init__(self, config: Mapping[str, Any], configfiles: Sequence[str] = (), *, plan: Any = None) -> None:
        self.config = config
        self.configfiles = list(configfiles)
        if plan is not None:
            self.__dict__["plan"] = plan

    @cached_property
    def plan(self) -> Any:
        from calstudy.pipeline.config import plan

        return plan(self.config)

    @classmethod
    def from_files(cls, files: Sequence[str]) -> Study:
        """The study of the configuration files ``files``, merged in order, validated and checked."""
        from calstudy.pipeline.config import load_config

        return cls(load_config(files), files)
