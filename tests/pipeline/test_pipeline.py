"""The study pipeline end to end (config/ci.yaml in a temporary copy of the repository), checked by independent routes.

* the data behind Figures 6-8 against the library called directly (``linearize`` + ``eigenanalysis``
  at every grid point, parameters built here from the config, not by ``calstudy.studies.sweep``);
* the report's nominal tables against ``calstudy eig --format json``;
* provenance and CF attributes of every dataset; ``calstudy run STEP`` on its own gives the same data;
* ``snakemake --lint``, ``snakemake --report``, a no-op rerun, invalid configurations, and a dry
  run of a chunked sweep with the SLURM profile.
"""

from __future__ import annotations

import base64
import json
import os
import re
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from snakemake.utils import update_config, validate

from calstudy.data.netcdf import config_sha256, read_dataset
from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.linearization import linearize
from calstudy.physics.models import MODELS, get_model
from calstudy.studies.claims import evaluate_claims
from tests.repository import job_counts

REPO = Path(__file__).resolve().parents[2]
CI = REPO / "config" / "ci.yaml"

pytestmark = pytest.mark.slow


def snakemake(workdir: Path, *args: str, timeout: float = 600, snakefile: Path | None = None) -> subprocess.CompletedProcess[str]:
    snakefile = snakefile or REPO / "Snakefile"
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(snakefile), "--directory", str(workdir), *args]
    return subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=timeout)


def expected_config() -> dict:
    """The configuration the run sees: config.yaml with ci.yaml merged over it, validated (defaults filled).

    Merged and validated by Snakemake's own functions, independently of calstudy.pipeline.config.
    """
    config: dict = {}
    for path in (REPO / "config" / "config.yaml", CI):
        update_config(config, yaml.safe_load(path.read_text()))
    validate(config, str(REPO / "workflow" / "schemas" / "config.schema.yaml"))
    return config


@pytest.fixture(scope="module")
def run(ci_study) -> Path:
    """The finished ci study (the session's copy of the repository, see conftest.py)."""
    return ci_study.root


# -- the figure data against the library -----------------------------------------------------------


def axis_values(axis: dict) -> np.ndarray:
    space = np.geomspace if axis["spacing"] == "log" else np.linspace
    return space(axis["start"], axis["stop"], axis["num"])


def direct_eigenvalues(sweep: dict, base: dict) -> tuple[np.ndarray, np.ndarray]:
    """σ and f of every grid point of a 1-D sweep, straight from the library, ascending frequency."""
    model = get_model(sweep["model"])
    (axis,) = sweep["axes"]
    x = axis_values(axis)
    overrides = {**base, **sweep.get("parameters", {})}
    nominal = model.parameters(overrides)
    sigma, freq = [], []
    for value in x:
        point = dict(overrides)
        for key in axis["keys"]:
            point[key] = nominal[key] * value if axis["relative"] else value
        eig = eigenanalysis(linearize(model, model.parameters(point)))
        n = len(model.dofs)
        sigma.append(eig.growth_rate[:n])
        freq.append(eig.frequency_hz[:n])
    return np.array(sigma), np.array(freq)


@pytest.mark.parametrize("figure", ["figure6", "figure7", "figure8"])
def test_figure_data_match_the_library(run, figure):
    config = expected_config()
    name = config["figures"][figure]
    sweep = config["sweeps"][name]
    ds = read_dataset(run / "results" / "linear" / f"{name}.nc")
    (axis,) = sweep["axes"]
    np.testing.assert_allclose(ds[axis["name"]].values, axis_values(axis), rtol=1e-12)
    sigma, freq = direct_eigenvalues(sweep, config["models"].get(sweep["model"], {}))
    stored_sigma = ds["growth_rate"].transpose(axis["name"], "mode").values
    stored_freq = ds["frequency"].transpose(axis["name"], "mode").values
    for i in range(len(sigma)):  # tracked modes, matched to the direct ones by frequency
        order = np.argsort(stored_freq[i])
        np.testing.assert_allclose(stored_freq[i][order], freq[i], rtol=1e-8)
        np.testing.assert_allclose(stored_sigma[i][order], sigma[i], rtol=1e-6, atol=1e-10)


def test_critical_values_agree_with_sign_changes_of_the_direct_growth_rates(run):
    config = expected_config()
    for figure in ("figure7", "figure8"):
        name = config["figures"][figure]
        sweep = config["sweeps"][name]
        ds = read_dataset(run / "results" / "linear" / f"{name}.nc")
        (axis,) = sweep["axes"]
        x = axis_values(axis)
        sigma, _ = direct_eigenvalues(sweep, config["models"].get(sweep["model"], {}))
        tol = ds["growth_rate_tolerance"].values.max()
        crossing = np.any((sigma[:-1] > tol) & (sigma[1:] < -tol) | (sigma[:-1] < -tol) & (sigma[1:] > tol), axis=0)
        crit = ds["critical_value"].values
        assert np.isfinite(crit).sum() == crossing.sum(), (name, crit, crossing)
        for c in crit[np.isfinite(crit)]:
            assert x.min() <= c <= x.max()


def test_modes_are_tracked_smoothly_through_the_damping_sweep(run):
    ds = read_dataset(run / "results" / "linear" / f"{expected_config()['figures']['figure7']}.nc")
    f = ds["frequency"].values
    gaps = np.diff(np.sort(f[0]))
    assert np.abs(np.diff(f, axis=0)).max() < 0.01 * gaps.min()  # no mode jumps to another one


# -- datasets: CF, provenance, stand-alone scripts ----------------------------------------------------------


def test_every_dataset_is_cf_complete_with_provenance(run):
    files = sorted((run / "results").rglob("*.nc"))
    config = expected_config()
    assert {p.parent.name for p in files} >= {"grid", "linear", "nominal"}
    assert not list((run / "results" / "linear").glob("*/chunk_*.nc")), "temporary chunks left behind"
    for path in files:
        with xr.open_dataset(path) as ds:
            for name, var in [*ds.data_vars.items(), *ds.coords.items()]:
                assert "units" in var.attrs and "long_name" in var.attrs, (path.name, name)
            assert ds.attrs["config_sha256"] == config_sha256(config), path
            assert ds.attrs["calstudy_version"] and "snakemake rule " in ds.attrs["history"], path
            assert " calstudy run " in ds.attrs["history"], path  # the stand-alone command
            assert "numpy" in json.loads(ds.attrs["package_versions"])


def test_calstudy_run_on_its_own_passes_a_step_the_settings_the_workflow_passes(run, tmp_path):
    # valid_search draws one Sobol' dimension per parameter of a mapping: the mapping's order is
    # part of the result, and the workflow hands the step its settings as canonical (sorted) JSON
    out = tmp_path / "valid_search.nc"
    cmd = [sys.executable, "-m", "calstudy", "run", "valid_search", "--configfile", str(REPO / "config" / "config.yaml")]
    cmd += ["--configfile", str(CI), "--model", "two-roller", "--output", str(out)]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert proc.returncode == 0, proc.stderr
    alone, piped = read_dataset(out), read_dataset(run / "results" / "validity" / "two-roller.nc")
    xr.testing.assert_identical(alone.drop_attrs(), piped.drop_attrs())


def test_calstudy_run_on_its_own_gives_the_same_grid_and_writes_its_command(run, tmp_path):
    out = tmp_path / "grid.nc"
    cmd = [
        sys.executable,
        "-m",
        "calstudy",
        "run",
        "grid",
        "--configfile",
        str(REPO / "config" / "config.yaml"),
        "--configfile",
        str(CI),
        "--sweep",
        "bedding",
        "--output",
        str(out),
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert proc.returncode == 0, proc.stderr
    alone, piped = read_dataset(out), read_dataset(run / "results" / "grid" / "bedding.nc")
    xr.testing.assert_identical(alone.drop_attrs(), piped.drop_attrs())
    assert alone.attrs["config_sha256"] == piped.attrs["config_sha256"]
    # the pipeline's dataset names the stand-alone command that reproduces it
    assert "snakemake rule grid: calstudy run grid --configfile config/config.yaml --configfile config/ci.yaml" in (
        piped.attrs["history"]
    )
    assert "--sweep bedding --output results/grid/bedding.nc" in piped.attrs["history"]


# -- the report ---------------------------------------------------------------------------------------------


class ReportParser(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.table: str | None = None
        self.values: dict[str, dict[str, list[float]]] = {}
        self.images: list[str] = []
        self.verdicts: list[str] = []
        self._verdict = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table":
            self.table = a.get("id")
        elif tag == "img":
            self.images.append(a["src"])
        elif tag == "td" and a.get("data-key") and self.table and self.table.startswith("nominal-"):
            self.values.setdefault(self.table.removeprefix("nominal-"), {}).setdefault(a["data-key"], []).append(
                float(a["data-value"])
            )
        elif tag == "span" and "verdict" in (a.get("class") or "") and self.table == "claims-table":
            self._verdict = True

    def handle_data(self, data):
        if self._verdict:
            self.verdicts.append(data)
            self._verdict = False


@pytest.fixture(scope="module")
def report(run) -> ReportParser:
    p = ReportParser()
    p.feed((run / "reports" / "index.html").read_text())
    return p


@pytest.mark.parametrize("model", list(MODELS))
def test_report_nominal_table_matches_calstudy_eig(run, report, model):
    overrides = expected_config()["models"].get(model, {})
    args = [f"--set={k}={v!r}" for k, v in overrides.items()]
    proc = subprocess.run(
        [sys.executable, "-m", "calstudy", "eig", model, *args, "--format", "json"], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 0, proc.stderr
    rows = json.loads(proc.stdout)["eigenvalues"]
    table = report.values[model]
    assert len(table["growth_rate"]) == len(rows)
    for key in ("growth_rate", "frequency_hz", "damping_ratio", "condition_number"):
        np.testing.assert_allclose(table[key], [r[key] for r in rows], rtol=1e-9, atol=1e-12, err_msg=key)


def test_report_embeds_the_figures_and_judges_the_stored_data(run, report):
    images = [base64.b64decode(src.split(",", 1)[1]) for src in report.images]
    for name in ("figure6.png", "figure7.png", "figure8.png"):
        png = (run / "reports" / name).read_bytes()
        assert png in images, name
        assert (run / "reports" / name.replace(".png", ".svg")).read_text().lstrip().startswith("<?xml")
    config = expected_config()
    maps = [run / "reports" / f"stability_map_{s}.png" for s in config["figures"]["stability_maps"]]
    assert all(p.read_bytes() in images for p in maps)
    lin = {k: read_dataset(run / "results" / "linear" / f"{config['figures'][k]}.nc") for k in ("figure7", "figure8")}
    nominal = read_dataset(run / "results" / "nominal" / f"{config['claims']['nominal_model']}.nc")
    claims = evaluate_claims(lin["figure7"], lin["figure8"], nominal, config["claims"])
    assert report.verdicts == [c.verdict for c in claims]
    html = (run / "reports" / "index.html").read_text()
    for needle in ('id="errata"', "E11", 'id="provenance"', config_sha256(config), "snakemake reports -j2"):
        assert needle in html, needle


# -- snakemake itself -----------------------------------------------------------------------------------------


def test_rerun_has_nothing_to_do(ci_study):
    proc = ci_study.snakemake("-n", "reports", "--configfile", "config/ci.yaml")
    assert proc.returncode == 0 and "Nothing to be done" in proc.stdout + proc.stderr


def _dry_run_jobs(out: str) -> dict[str, list[str]]:
    """The jobs a dry run schedules: rule name -> its ``output:`` lines (the target rule: its ``input:``)."""
    jobs: dict[str, list[str]] = {}
    rule = None
    for line in out.splitlines():
        if line.startswith(("rule ", "localrule ")):
            rule = line.split()[1].rstrip(":")
            jobs.setdefault(rule, [])
        elif rule and line.strip().startswith(("output:", "input:")):
            key = line.strip().split(":", 1)[0]
            if key == "output" or rule == "reports":
                jobs[rule] += [p.strip() for p in line.split(":", 1)[1].split(",")]
    return jobs


def test_target_asks_for_every_output_of_the_dag(ci_study):
    """Every non-temporary file the DAG produces (``snakemake --summary``) is an input of the target ``reports``."""
    summary = ci_study.snakemake("--summary", "reports", "--configfile", "config/ci.yaml")
    assert summary.returncode == 0, summary.stderr[-3000:]
    rows = [line.split("\t") for line in summary.stdout.splitlines()[1:] if "\t" in line]
    produced = {row[0] for row in rows if row[4] != "removed temp file"}
    assert any(row[4] == "removed temp file" for row in rows), "the ci study has temporary outputs (chunks)"
    assert len(produced) > 50 and "reports/index.html" in produced
    forced = ci_study.snakemake("-n", "-R", "reports", "reports", "--configfile", "config/ci.yaml")
    asked = set(_dry_run_jobs(forced.stdout)["reports"])
    assert produced - asked == set()


def _move_aside(root: Path, names: list[str], store: Path) -> list[tuple[Path, Path]]:
    moved = []
    for name in names:
        src = root / name
        dest = store / name.replace("/", "__")
        os.replace(src, dest)  # a rename keeps the file's mtime: putting it back restores the study
        moved.append((src, dest))
    return moved


def test_deleted_outputs_are_rebuilt(ci_study, tmp_path):
    """Delete one file of each kind the README documents: a dry run of ``reports`` schedules the job of each."""
    root = ci_study.root
    names = [
        "reports/figure7.png",
        "reports/stability_map_both_driving.svg",
        "reports/verification.csv",
        "reports/damping.md",
        *(
            str(p.relative_to(root))
            for kind in ("nominal", "grid", "verification", "beyond", "scan", "mechanism", "coincidence", "damping", "validity")
            for p in sorted((root / "results" / kind).glob("*.nc"))[:1]
        ),
        "results/verification.nc",
    ]
    assert len(names) == 14, names
    moved = _move_aside(root, names, tmp_path)
    try:
        proc = ci_study.snakemake("-n", "reports", "--configfile", "config/ci.yaml")
    finally:
        for src, dest in moved:
            os.replace(dest, src)
    assert proc.returncode == 0, proc.stderr[-3000:]
    scheduled = {path for outputs in _dry_run_jobs(proc.stdout).values() for path in outputs}
    assert [n for n in names if n not in scheduled] == []
    # the sweep behind the deleted grid is recomputed too (it was the file that stayed missing)
    grid = next(n for n in names if n.startswith("results/grid/"))
    assert grid.replace("/grid/", "/linear/") in scheduled


def test_a_truncated_dataset_stops_the_run_before_any_job_naming_the_file(ci_study, tmp_path):
    """A grid file cut in half: the run refuses before any job (nothing deleted or rewritten), naming the file."""
    root = ci_study.root
    grid = sorted((root / "results" / "grid").glob("*.nc"))[0]
    linear = root / "results" / "linear" / grid.name
    before = {p: p.stat().st_mtime_ns for p in (root / "results").rglob("*") if p.is_file()}
    [(_, original)] = _move_aside(root, [str(grid.relative_to(root))], tmp_path)
    try:
        data = original.read_bytes()
        grid.write_bytes(data[: len(data) // 2])
        proc = ci_study.snakemake("-j1", "reports", "--configfile", "config/ci.yaml")
        grid.unlink()
    finally:
        os.replace(original, grid)
    out = proc.stdout + proc.stderr
    assert proc.returncode != 0
    assert f"results/grid/{grid.name}: truncated" in out and "nothing was run or deleted" in out
    assert "Execute" not in out  # no job started
    assert linear.exists()
    after = {p: p.stat().st_mtime_ns for p in (root / "results").rglob("*") if p.is_file()}
    assert after == before


def test_logs_report_progress_and_no_empty_shell_commands(ci_study):
    """No "Shell command: None" per job; the long jobs log done/total with elapsed and remaining time, ending at total/total."""
    proc = ci_study.snakemake("-n", "-R", "paper_figure", "reports", "--configfile", "config/ci.yaml")
    assert proc.returncode == 0 and "paper_figure" in proc.stdout
    assert "Shell command" not in proc.stdout + proc.stderr
    progress = re.compile(r": (\d+)/(\d+) (runs fitted|amplitude runs analysed), [\d.]+ s elapsed, ~[\d.]+ s left$")
    config = expected_config()
    logs_root = ci_study.root / "logs"
    # the verification fits in its batch jobs (logs/verify/<model>/batch<i>.log) or, one batch without
    # refinement, in its one job (logs/verify/<model>.log); the amplitude study in one job per case
    verify_logs = [
        sorted((logs_root / "verify" / name).glob("batch*.log")) or [logs_root / "verify" / f"{name}.log"]
        for name in config["verification"]["models"]
    ]
    beyond_logs = [[logs_root / "beyond" / f"{name}.log"] for name in config["beyond"]["cases"]]
    for per_name in (verify_logs, beyond_logs):
        logs = [path for paths in per_name for path in paths]
        assert per_name and all(per_name) and all(path.exists() for path in logs), per_name
        for path in logs:
            lines = [m for m in map(progress.search, path.read_text().splitlines()) if m]
            assert lines, path
            done, total = int(lines[-1].group(1)), int(lines[-1].group(2))
            assert done == total > 0, (path, lines[-1].group(0))


def test_snakemake_report_with_captions(ci_study):
    out = ci_study.root / "snakemake-report.html"
    proc = ci_study.snakemake("--configfile", "config/ci.yaml", "--report", str(out))
    assert proc.returncode == 0, proc.stderr[-3000:]
    text = out.read_text()
    assert "Stability map over two parameters" in text
    for n in (6, 7, 8):  # one caption template for the wildcard rule of Figures 6-8
        assert f"Figure {n} of the paper, rebuilt" in text, n


def test_lint_finds_only_the_documented_software_deployment_lint(tmp_path):
    """`snakemake --lint` is clean except one finding by design (README, "The study pipeline").

    Every rule gets "Specify a conda environment or container": the project pins one Python
    environment in requirements-lock.txt instead of per-rule conda/container environments.
    """
    proc = snakemake(tmp_path, "--lint")
    out = proc.stdout + proc.stderr
    rules = [line.split()[3] for line in out.splitlines() if line.startswith("Lints for rule")]
    titles = {line.strip()[2:] for line in out.splitlines() if line.startswith("    * ")}
    assert "Lints for snakefile" not in out
    assert titles == {"Specify a conda environment or container for each rule.:"}, titles
    assert {"grid", "linear", "linear_chunk", "nominal", "paper_figure", "report_html"} <= set(rules)


@pytest.mark.parametrize(
    ("text", "needles"),
    [
        (  # a bad value: k_by scaled by 0
            "sweeps:\n  bedding:\n    axes:\n"
            "      - {name: kby_scale, keys: [kby], relative: true, start: 0.0, stop: 4.0, num: 5}\n",
            ["sweeps.bedding", "kby = 0.0", "must be > 0"],
        ),
        (  # a bad key
            "sweeps:\n  damping:\n    axes:\n      - {name: d_scale, keys: [d1x], start: 0.0, stop: 4.0, num: 5, colour: red}\n",
            ["sweeps.damping.axes[0].colour", "'red'", "unknown key"],
        ),
    ],
    ids=["bad-value", "bad-key"],
)
def test_invalid_config_stops_before_any_job(tmp_path, text, needles):
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    proc = snakemake(tmp_path, "--configfile", str(CI), str(bad), "-j2", "reports", timeout=120)
    assert proc.returncode != 0
    for needle in needles:
        assert needle in proc.stderr, (needle, proc.stderr[-2000:])
    for folder in ("results", "reports", "logs", "benchmarks"):
        assert not (tmp_path / folder).exists(), folder


def test_chunked_sweep_dry_run_with_the_slurm_profile(tmp_path):
    (tmp_path / "chunked.yaml").write_text("chunks: 4\n")
    proc = snakemake(
        tmp_path, "--configfile", str(CI), str(tmp_path / "chunked.yaml"), "--profile", str(REPO / "profiles" / "slurm"), "-n"
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = proc.stdout + proc.stderr
    counts = job_counts(out)
    entries = expected_config()["sweeps"]
    sweeps = len(entries)
    own = {name: entry["chunks"] for name, entry in entries.items() if entry.get("chunks") is not None}
    chunks = sum(own.get(name, 4) for name in entries)  # a sweep's own chunks win over the global 4
    assert own and chunks != 4 * sweeps
    assert counts["linear_chunk"] == chunks and counts["linear"] == sweeps and counts["grid"] == sweeps
    assert "slurm_partition=compute" in out and "mem_mb=4000" in out  # the profile's per-rule resources


CONTRACT_COLUMNS = (
    "model",
    "case",
    "mode",
    "frequency_linear_hz",
    "frequency_nonlinear_hz",
    "growth_rate_linear",
    "growth_rate_nonlinear",
    "growth_rate_uncertainty",
)


def _csv_rows(path: Path) -> list[dict[str, str]]:
    import csv

    with path.open() as fh:
        return list(csv.DictReader(fh))


def test_verification_csv_contract_and_nonlinear_agrees_with_calstudy_eig(run):
    """reports/verification.csv: the contract's columns; every model's nominal rows, whose nonlinear
    frequencies and growth rates agree with `calstudy eig` (an independent process) within the targets."""
    rows = _csv_rows(run / "reports" / "verification.csv")
    assert rows and set(CONTRACT_COLUMNS) <= set(rows[0])
    config = expected_config()
    for model in config["verification"]["models"]:
        nominal = [r for r in rows if r["model"] == model and r["case"] == "nominal"]
        assert nominal, model
        eig = _eig_json(model, config["models"].get(model, {}))
        for r in nominal:
            ref = eig[int(r["mode"])]
            f_nl, s_nl = float(r["frequency_nonlinear_hz"]), float(r["growth_rate_nonlinear"])
            assert abs(f_nl - ref["frequency_hz"]) <= 1e-4 * ref["frequency_hz"], (model, r)
            if abs(ref["growth_rate"]) > 1e-8 * 2 * np.pi * ref["frequency_hz"]:
                assert abs(s_nl - ref["growth_rate"]) <= 5e-3 * abs(ref["growth_rate"]), (model, r)
            else:  # zero to round-off (undamped single-roller models): judged against the uncertainty
                assert abs(s_nl - ref["growth_rate"]) <= 3 * float(r["growth_rate_uncertainty"]) + 1e-9, (model, r)


def _eig_json(model: str, overrides: dict) -> list[dict]:
    args = [sys.executable, "-m", "calstudy", "eig", model, "--format", "json"]
    for key, value in overrides.items():
        args += ["--set", f"{key}={value!r}"]
    out = subprocess.run(args, capture_output=True, text=True, check=True)
    return json.loads(out.stdout)["eigenvalues"]


def test_every_recording_verifies_and_one_matches_its_trajectory(run):
    """One .rrd per simulation, `rerun rrd verify` passes on all of them, and a recording's values are its NetCDF's."""
    from rerun.chunk import RrdReader

    rrds = sorted((run / "results" / "trajectories").rglob("*.rrd"))
    ncs = sorted((run / "results" / "trajectories").rglob("*.nc"))
    assert len(rrds) == len(ncs) > 0
    rerun = Path(sys.executable).with_name("rerun")
    proc = subprocess.run(
        [str(rerun), "rrd", "verify", *map(str, rrds)], capture_output=True, text=True, env={**os.environ, "CI": "1"}
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    path = next(p for p in rrds if "two-roller__nominal__mode2__reference" in p.name)
    traj = read_dataset(path.with_suffix(".nc"))
    q = {}
    for chunk in RrdReader(path).store().stream():
        entity = str(chunk.entity_path).lstrip("/")
        batch = chunk.to_record_batch()
        if entity == "q" and "sim_time" in batch.schema.names:
            times = batch.column("sim_time").cast("int64").to_pylist()
            values = batch.column("Scalars:scalars").to_pylist()
            q.update(zip(times, values, strict=True))
    t_ns = np.round(traj["time"].values * 1e9).astype(np.int64)
    # the recording holds a subset of the samples (every one for a short run; each display bin's extremes
    # for a long one: calstudy.presentation.recording), each one's values bit for bit, both ends included
    ts = sorted(q)
    index = np.searchsorted(t_ns, ts)
    assert np.array_equal(t_ns[index], ts) and index[0] == 0 and index[-1] == len(t_ns) - 1
    np.testing.assert_array_equal(np.array([q[t] for t in ts]), traj["q"].transpose("time", "dof").values[index])


def test_report_has_the_nonlinear_sections(run, report):
    html = (run / "reports" / "index.html").read_text()
    studies = ("nonlinear_verification", "mechanism", "random_stability_scan", "coincidence", "damping", "valid_domain_search")
    for section in studies:
        assert f'<section id="{section}">' in html, section
    assert html.index('id="nonlinear_verification"') < html.index('id="errata"')
    # the verification figure and its table are part of the verification section (one section per study)
    verification = html.split('<section id="nonlinear_verification">')[1].split("</section>")[0]
    assert "data:image/png;base64," in verification and 'href="verification.csv"' in verification
    assert html.count("<section id=") == len(set(re.findall(r'<section id="([^"]+)">', html)))
