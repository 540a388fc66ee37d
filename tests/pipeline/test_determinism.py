"""Determinism: two ci runs give identical data apart from ``history`` and wall times (issue 11).

The session's ci study (conftest.py) is the first run; a second copy of the repository runs the same
study from scratch. Every dataset under results/ (every data variable and coordinate, bit for bit,
NaN where NaN; every global and variable attribute except ``history`` and ``wall_time_s``) and the
verification CSV must agree, and every recording compares equal under ``rerun rrd compare``
(which holds only because a recording logs no NaN). Costs one more ci study (about 60-150 s on two cores).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from tests.repository import Study, copy_repository

pytestmark = pytest.mark.slow

#: Global attributes that may differ between runs: the command line and the wall-clock time.
VOLATILE_ATTRIBUTES = ("history", "wall_time_s")


def dataset_differences(a: xr.Dataset, b: xr.Dataset) -> list[str]:
    """What differs between two datasets, apart from :data:`VOLATILE_ATTRIBUTES` (empty: identical)."""
    out = []
    if set(a.variables) != set(b.variables):
        out.append(f"variables {sorted(set(a.variables) ^ set(b.variables))}")
    for name in sorted(set(a.variables) & set(b.variables)):
        va, vb = a[name], b[name]
        if va.dims != vb.dims or va.shape != vb.shape:
            out.append(f"{name}: dims {va.dims}{va.shape} vs {vb.dims}{vb.shape}")
        elif va.dtype.kind in "fc":
            if not np.array_equal(va.values, vb.values, equal_nan=True):
                out.append(f"{name}: values differ (max |diff| {np.nanmax(np.abs(va.values - vb.values)):.3g})")
        elif not np.array_equal(va.values, vb.values):
            out.append(f"{name}: values differ")
        if va.attrs != vb.attrs:
            out.append(f"{name}: attributes differ")
    attrs_a = {k: v for k, v in a.attrs.items() if k not in VOLATILE_ATTRIBUTES}
    attrs_b = {k: v for k, v in b.attrs.items() if k not in VOLATILE_ATTRIBUTES}
    for key in sorted(set(attrs_a) | set(attrs_b)):
        if str(attrs_a.get(key)) != str(attrs_b.get(key)):
            out.append(f"attribute {key}")
    return out


def study_differences(first: Path, second: Path) -> list[str]:
    """Differences between the results of two study directories (datasets, and the verification CSV)."""
    files_a = sorted(p.relative_to(first) for p in (first / "results").rglob("*.nc"))
    files_b = sorted(p.relative_to(second) for p in (second / "results").rglob("*.nc"))
    out = [f"only in one run: {sorted(set(files_a) ^ set(files_b))}"] if files_a != files_b else []
    for rel in files_a:
        if rel in files_b:
            with xr.open_dataset(first / rel) as a, xr.open_dataset(second / rel) as b:
                out += [f"{rel}: {d}" for d in dataset_differences(a.load(), b.load())]
    csv = Path("reports/verification.csv")
    if (first / csv).read_bytes() != (second / csv).read_bytes():
        out.append(f"{csv}: differs")
    return out


def test_dataset_differences_sees_a_changed_value_and_ignores_history():
    a = xr.Dataset({"x": ("i", [1.0, np.nan, 3.0])}, attrs={"history": "run 1", "wall_time_s": 1.0, "model": "m"})
    b = a.copy(deep=True)
    b.attrs.update(history="run 2", wall_time_s=2.0)
    assert dataset_differences(a, b) == []
    b["x"][2] = np.nextafter(3.0, 4.0)
    assert dataset_differences(a, b) == ["x: values differ (max |diff| 4.44e-16)"]
    b = a.copy(deep=True)
    b.attrs["model"] = "n"
    assert dataset_differences(a, b) == ["attribute model"]


def test_two_ci_runs_give_identical_data(ci_study, tmp_path_factory):
    second = Study(copy_repository(tmp_path_factory.mktemp("determinism") / "calstudy"))
    proc = second.snakemake("-j2", "reports", "--configfile", "config/ci.yaml")
    assert proc.returncode == 0, proc.stderr[-4000:]
    datasets = list((ci_study.root / "results").rglob("*.nc"))
    assert len(datasets) > 50
    assert study_differences(ci_study.root, second.root) == []
    recordings = sorted(p.relative_to(ci_study.root) for p in (ci_study.root / "results").rglob("*.rrd"))
    assert recordings == sorted(p.relative_to(second.root) for p in (second.root / "results").rglob("*.rrd"))
    rerun = Path(sys.executable).with_name("rerun")
    differ = []
    for rel in recordings:
        cmd = [str(rerun), "rrd", "compare", "--unordered", str(ci_study.root / rel), str(second.root / rel)]
        if subprocess.run(cmd, capture_output=True, env={**os.environ, "CI": "1"}, timeout=120).returncode != 0:
            differ.append(str(rel))
    assert differ == []
