"""``calstudy run STEP``: every workflow step on the command line, through the function Snakemake calls."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import xarray as xr

from calstudy.data.netcdf import config_sha256, read_dataset
from calstudy.pipeline.config import load_config
from calstudy.pipeline.steps import step_names
from calstudy.studies.sweep import nominal_dataset

REPO = Path(__file__).resolve().parents[1]


def _calstudy(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "calstudy", *args], capture_output=True, text=True, cwd=cwd, timeout=300)


def test_every_step_has_a_command():
    import argparse

    from calstudy.cli import build_parser

    parser = build_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    (steps,) = [a for a in sub.choices["run"]._actions if isinstance(a, argparse._SubParsersAction)]
    assert sorted(steps.choices) == step_names() and len(step_names()) > 30
    proc = _calstudy("run", "grid", "--help", cwd=REPO)
    assert proc.returncode == 0 and "--sweep" in proc.stdout and "--configfile" in proc.stdout, proc.stderr


def test_run_nominal_writes_the_step_output_with_its_command_in_the_history(tmp_path):
    config = REPO / "config" / "config.yaml"
    from calstudy.physics.models import MODELS

    outputs = [f"{m}.nc" for m in MODELS]
    proc = _calstudy("run", "nominal", "--configfile", str(config), "--outputs", *outputs, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    ds = read_dataset(tmp_path / "two-roller.nc")
    cfg = load_config([config])
    direct = nominal_dataset("two-roller", cfg["models"].get("two-roller", {}))
    xr.testing.assert_equal(ds.drop_attrs(), direct.drop_attrs())
    assert ds.attrs["config_sha256"] == config_sha256(cfg)
    assert ds.attrs["history"].endswith(f"calstudy run nominal --configfile {config} --outputs {' '.join(outputs)}"), (
        ds.attrs["history"]
    )


def test_run_refuses_an_invalid_config_naming_the_key(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("scan: {samples: -1}\n")
    proc = _calstudy(
        "run", "scan", "--configfile", str(REPO / "config" / "config.yaml"), "--configfile", str(bad), "--model", "two-roller",
        "--output", str(tmp_path / "s.nc"), cwd=tmp_path,
    )  # fmt: skip
    assert proc.returncode == 2 and "config.scan.samples = -1 is not allowed" in proc.stderr, proc.stderr
    assert not (tmp_path / "s.nc").exists()


def test_eig_json_carries_the_premises_and_keeps_its_keys(tmp_path):
    """Issue 8's contract: 'validity' with one check per premise of the model; the old keys stay."""
    import json

    from calstudy.physics.models import get_model
    from calstudy.physics.premises import applicable_premises

    proc = _calstudy("eig", "two-roller", "--set", "slip1=0.01", "--format", "json", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert {"model", "parameters", "eigenvalues", "regime", "calstudy_version", "validity"} <= set(out)
    checks = out["validity"]["checks"]
    assert [c["name"] for c in checks] == list(applicable_premises(get_model("two-roller")))
    assert all(set(c) == {"name", "margin", "holds", "meaning"} for c in checks)
    web = next(c for c in checks if c["name"] == "web_force_balance")
    assert web["margin"] < 0 and web["holds"] is False and out["validity"]["valid"] is False
    table = _calstudy("eig", "two-roller", "--set", "slip1=0.01", cwd=tmp_path)
    assert table.returncode == 0 and "premises violated: " in table.stdout and "web_force_balance" in table.stdout


def test_bench_prints_before_and_after_figures_of_the_linear_stage(tmp_path):
    """``calstudy bench``: the default routes, the reference routes (before issue 12) and the numpy recipe, in one run.

    Figures only, no timing asserted: every rate is positive and each ratio is the quotient of the figures it names.
    """
    import json

    out = _calstudy("bench", "--format", "json", "--quick", "--points", "40", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    for key in (
        "linear_points_per_s",
        "linear_reference_points_per_s",
        "numpy_eig_points_per_s",
        "eig_only_points_per_s",
        "jacobian_points_per_s",
        "jacobian_reference_points_per_s",
    ):
        assert data[key] > 0, key
    linear = data["linear_points_per_s"]
    assert data["linear_fraction_of_numpy_eig"] == linear / data["numpy_eig_points_per_s"]
    assert data["linear_fraction_of_eig_only"] == linear / data["eig_only_points_per_s"]
    assert data["linear_speedup_over_reference"] == linear / data["linear_reference_points_per_s"]
    assert data["linear_fraction_of_numpy_eig_cpu"] > 0
    assert data["pencil_fraction"] == 0.0  # Table 1's k_by sweep has no Jordan block
