"""Tuned points: the resolved key satisfies its ratio, agrees with a dense grid, and the pipeline uses it."""

from __future__ import annotations

import numpy as np
import pytest

from calstudy.physics.parameters import ParameterError
from calstudy.pipeline import settings
from calstudy.pipeline.config import load_config, plan
from calstudy.studies.tuning import Tune, frequency_ratio, resolve_sweep_entry, resolve_tune

TUNE = {"key": "omega1", "target": "frequency_ratio", "modes": ["x1", "x2"], "value": 1.0}
BASE = {"slip1": 0.01}


def test_tuned_point_satisfies_its_ratio():
    point = resolve_tune("two-roller", BASE, Tune.from_config(TUNE))
    ratio = float(frequency_ratio("two-roller", {**BASE, "omega1": point.value}, ("x1", "x2")))
    assert abs(ratio - 1.0) < 1e-10


def test_root_agrees_with_dense_grid():
    point = resolve_tune("two-roller", BASE, Tune.from_config(TUNE))
    grid = np.linspace(0.9 * point.value, 1.1 * point.value, 2001)
    r = frequency_ratio("two-roller", {**BASE, "omega1": grid}, ("x1", "x2"))
    i = int(np.flatnonzero(np.diff(np.sign(r - 1.0)))[0])
    crossing = grid[i] + (1.0 - r[i]) * (grid[i + 1] - grid[i]) / (r[i + 1] - r[i])
    assert abs(crossing - point.value) < 1e-3 * (grid[1] - grid[0])


def test_uncoupled_ratio_closed_form_without_nip_x_stiffness():
    # independent route: the nip adds little x-stiffness, so x1 and x2 tuned together means omega1 ≈ omega2 (within 1 %)
    point = resolve_tune("two-roller", BASE, Tune.from_config(TUNE))
    from calstudy.physics.models import get_model

    p = get_model("two-roller").parameters(BASE)
    assert abs(point.value / float(p.omega2) - 1.0) < 1e-2


def test_other_ratio_and_unreachable_target():
    half = resolve_tune("two-roller", BASE, Tune.from_config({**TUNE, "value": 0.5}))
    assert abs(float(frequency_ratio("two-roller", {**BASE, "omega1": half.value}, ("x1", "x2"))) - 0.5) < 1e-10
    with pytest.raises(ParameterError, match=r"tune\.value"):
        resolve_tune("two-roller", BASE, Tune.from_config({**TUNE, "value": 100.0}))
    with pytest.raises(ValueError, match=r"tune\.modes"):
        Tune.from_config({**TUNE, "modes": ["x1", "x1"]})


def test_config_resolves_tuned_points_everywhere():
    config = load_config(["config/config.yaml"])
    point = resolve_tune("two-roller", BASE, Tune.from_config(TUNE)).value
    for sweep in ("tuned_damping", "tuned_bedding"):
        assert "tune" in config["sweeps"][sweep] and "omega1" not in config["sweeps"][sweep]["parameters"]
        assert settings.grid(config, sweep)["entry"]["parameters"]["omega1"] == point
    case = plan(config).verification_cases["two-roller"]["both_driving_near_coalescence"]
    assert "tune" not in case and abs(float(frequency_ratio("two-roller", case, ("x1", "x2"))) - 1.0) < 1e-10
    assert resolve_sweep_entry({"model": "two-roller", "axes": []}) == {"model": "two-roller", "axes": []}


def test_renamed_case_is_referenced_nowhere_by_its_old_name():
    from pathlib import Path

    old = "both_driving_" + "coalesced"
    roots = [Path(p) for p in ("config", "src", "workflow", "docs", "tests", "README.md")]
    hits = []
    for root in roots:
        files = (
            [root]
            if root.is_file()
            else [f for f in root.rglob("*") if f.is_file() and f.suffix in {".py", ".yaml", ".md", ".smk", ".rst"}]
        )
        hits += [str(f) for f in files if old in f.read_text(errors="ignore")]
    assert hits == []
