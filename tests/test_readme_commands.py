"""Every command the README shows, run as shown (issue 11): read from its code blocks, not copied here.

* ``calstudy …`` lines run for real in a scratch folder (pipes included; ``calstudy bench`` with
  ``--quick``; a ``--rrd FILE`` is written there; ``--connect`` streams to a headless Rerun server
  started for it);
* the benchmark scripts (``python scripts/….py``, ``bash scripts/….sh``): they exist, a Python one
  answers ``--help``, a shell one parses (``bash -n``) — they run for minutes and print timings;
* ``snakemake …`` lines run as dry runs (``-n`` added) in a copy of the repository, with the README's
  ``my.yaml`` block written there under the file name its first comment gives (also as the cluster
  command's ``my-large-study.yaml``); after the ci study, without ``-n`` they have nothing to do;
* the Python block runs, and ``print(eig.table())`` prints a table;
* the recording commands: the file exists after the ci study, ``rerun --web-viewer`` serves it,
  ``rerun --serve-web`` serves a page (the native viewer needs a display and is not started);
* the install lines: the files and extras they name exist; ``pytest`` is this suite.

A command of a kind not listed here fails the test, so a new README command gets a check.
"""

from __future__ import annotations

import os
import re
import shlex
import signal
import socket
import subprocess
import sys
import time
import tomllib
import urllib.request
from pathlib import Path

import pytest

from tests.repository import copy_repository

REPO = Path(__file__).resolve().parents[1]
README = REPO / "README.md"
BIN = Path(sys.executable).parent
ENV = {**os.environ, "CI": "1"}


def code_blocks(text: str) -> list[tuple[str, str]]:
    """The README's fenced code blocks: (info string, body)."""
    return [(m.group(1).strip(), m.group(2)) for m in re.finditer(r"^```([^\n]*)\n(.*?)^```", text, flags=re.S | re.M)]


def _strip_comment(line: str) -> str:
    """``line`` without a trailing shell comment (a ``#`` outside quotes, at the start or after a blank)."""
    quote = None
    for i, ch in enumerate(line):
        if quote:
            quote = None if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (i == 0 or line[i - 1].isspace()):
            return line[:i].rstrip()
    return line.rstrip()


def shell_commands(text: str) -> list[str]:
    """Each command line of the bash and untyped blocks, comments removed, ``&&`` chains split."""
    out = []
    for info, body in code_blocks(text):
        if info not in ("bash", "sh", ""):
            continue
        for line in map(_strip_comment, body.splitlines()):
            if not line or (info == "" and not line.startswith((".venv/", "snakemake", "python", "calstudy", "rerun"))):
                continue  # blank, or an untyped block of output (an error message), not a command
            out += [part.strip() for part in line.split(" && ")]
    return out


def named_yaml_files(text: str) -> dict[str, tuple[str, str]]:
    """YAML blocks whose first line is ``# <file> — <command>``: file -> (body, command)."""
    files = {}
    for info, body in code_blocks(text):
        first = body.splitlines()[0] if body else ""
        m = re.match(r"#\s*(\S+\.ya?ml)\s+[—-]+\s+(.+)$", first)
        if info == "yaml" and m:
            files[m.group(1)] = (body, m.group(2).strip())
    return files


TEXT = README.read_text()
COMMANDS = shell_commands(TEXT)
YAML_FILES = named_yaml_files(TEXT)


def _kind(command: str) -> str:
    words = shlex.split(command)
    head = words[0].removeprefix(".venv/bin/")
    if (head in ("python3", "python") and words[1:3] == ["-m", "venv"]) or head == "pip":
        return "install"
    if head in ("python3", "python") and words[1:3] == ["-m", "pytest"]:
        return "pytest"
    if head in ("snakemake", "calstudy", "rerun"):
        return head
    if head in ("python3", "python", "bash") and len(words) > 1 and words[1].startswith("scripts/"):
        return "script"
    return "unknown"


def _in_venv(command: str) -> str:
    """The command with ``.venv/bin/`` and ``python3`` pointing at this interpreter's environment."""
    command = command.replace(".venv/bin/", f"{BIN}/")
    return re.sub(r"(^|\| *)python3 ", rf"\g<1>{sys.executable} ", command)


def test_the_readme_shows_commands_of_every_kind():
    kinds = [_kind(c) for c in COMMANDS]
    assert [c for c, k in zip(COMMANDS, kinds, strict=True) if k == "unknown"] == []
    assert {"install", "pytest", "snakemake", "calstudy", "rerun", "script"} <= set(kinds)
    assert "my.yaml" in YAML_FILES


@pytest.mark.parametrize("command", [c for c in COMMANDS if _kind(c) == "install"])
def test_install_lines_name_files_that_exist(command):
    words = shlex.split(command)
    if "-r" in words:
        assert (REPO / words[words.index("-r") + 1]).is_file()
    extras = re.findall(r"\.\[(\w+)\]", command)
    optional = tomllib.loads((REPO / "pyproject.toml").read_text())["project"].get("optional-dependencies", {})
    assert set(extras) <= set(optional), extras


def _headless_server(port: int, save: Path) -> subprocess.Popen:
    """A Rerun server without a viewer that saves what it receives (stands in for ``rerun --serve-web``)."""
    server = subprocess.Popen(
        [str(BIN / "rerun"), "--port", str(port), "--save", str(save)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=ENV,
        start_new_session=True,  # `rerun` is a wrapper that starts the server binary: stop its whole group
    )
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        with socket.socket() as sock:
            if sock.connect_ex(("127.0.0.1", port)) == 0:
                return server
        time.sleep(0.2)
    _stop(server)
    raise AssertionError("the headless Rerun server did not start")


def _stop(proc: subprocess.Popen) -> None:
    os.killpg(proc.pid, signal.SIGTERM)
    try:
        proc.wait(timeout=30)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()


@pytest.mark.parametrize("command", [c for c in COMMANDS if _kind(c) == "calstudy"])
def test_calstudy_commands_run(command, tmp_path):
    words = shlex.split(command)
    if words[1] == "bench":
        command += " --quick"
    server = None
    if "--connect" in words:
        assert words[-1] == "--connect", "the test appends the server's URL to a trailing --connect"
        port = _free_port()
        server = _headless_server(port, tmp_path / "received.rrd")
        command += f" rerun+http://127.0.0.1:{port}/proxy"
    try:
        proc = subprocess.run(_in_venv(command), shell=True, cwd=tmp_path, capture_output=True, text=True, env=ENV, timeout=600)
    finally:
        if server is not None:
            _stop(server)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert proc.stdout.strip() or "--rrd" in words or server is not None
    assert "Traceback" not in proc.stderr
    if "--rrd" in words:
        recording = tmp_path / words[words.index("--rrd") + 1]
        verify = subprocess.run([str(BIN / "rerun"), "rrd", "verify", str(recording)], capture_output=True, text=True, env=ENV)
        assert verify.returncode == 0, verify.stderr[-2000:]


@pytest.mark.parametrize("command", [c for c in COMMANDS if _kind(c) == "script"])
def test_benchmark_scripts_exist_and_parse(command):
    words = shlex.split(command)
    script = REPO / words[1]
    assert script.is_file(), script
    if words[0].removeprefix(".venv/bin/") == "bash":
        proc = subprocess.run(["bash", "-n", str(script)], capture_output=True, text=True)
    else:
        proc = subprocess.run([sys.executable, str(script), "--help"], capture_output=True, text=True, env=ENV, timeout=120)
        assert "usage" in proc.stdout.lower(), proc.stdout[-2000:]
    assert proc.returncode == 0, proc.stderr[-2000:]


def test_python_example_prints_a_table():
    (body,) = [body for info, body in code_blocks(TEXT) if info == "python" and "eig.table()" in body]
    proc = subprocess.run([sys.executable, "-c", body], cwd=REPO, capture_output=True, text=True, env=ENV, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    lines = proc.stdout.strip().splitlines()
    assert "{" not in proc.stdout and "f [Hz]" in lines[0]
    assert len(lines) == 1 + 4  # the two-roller model: four modes, one line each
    assert all(len(line.split()) == len(lines[1].split()) for line in lines[1:])


@pytest.fixture(scope="module")
def repository(tmp_path_factory) -> Path:
    """A copy of the repository with the README's named YAML files written into it."""
    root = copy_repository(tmp_path_factory.mktemp("readme") / "calstudy")
    for name, (body, _) in YAML_FILES.items():
        (root / name).write_text(body)
    if "my-large-study.yaml" in " ".join(COMMANDS) and "my-large-study.yaml" not in YAML_FILES:
        (root / "my-large-study.yaml").write_text(YAML_FILES["my.yaml"][0])  # the cluster command's study
    return root


def _snakemake(command: str, root: Path, *, dry_run: bool = True) -> subprocess.CompletedProcess[str]:
    words = shlex.split(command)
    assert words[0].removeprefix(".venv/bin/") == "snakemake", command
    args = words[1:]
    if dry_run and "-n" not in args and "--dry-run" not in args:
        args = ["-n", *args]
    cmd = [sys.executable, "-m", "snakemake", *args]
    env = {**ENV, "PYTHONPATH": str(root / "src")}
    return subprocess.run(cmd, cwd=root, capture_output=True, text=True, env=env, timeout=600)


SNAKEMAKE_COMMANDS = [c for c in COMMANDS if _kind(c) == "snakemake"] + [cmd for _, cmd in YAML_FILES.values()]


@pytest.mark.slow
@pytest.mark.parametrize("command", SNAKEMAKE_COMMANDS)
def test_snakemake_commands_dry_run(command, repository):
    proc = _snakemake(command, repository)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-3000:]
    assert "reports" in out and "Job stats:" in out  # the whole study is planned, up to the target


@pytest.mark.slow
def test_snakemake_commands_have_nothing_to_do_after_the_ci_study(ci_study):
    """The plain local commands against the finished ci study (the target and the profile are the README's)."""
    local = [c for c in COMMANDS if _kind(c) == "snakemake" and "profiles/slurm" not in c]
    assert local
    for command in local:
        proc = _snakemake(f"{command} --configfile config/ci.yaml", ci_study.root)
        assert proc.returncode == 0, (command, proc.stderr[-3000:])
        assert "Nothing to be done" in proc.stdout + proc.stderr, command


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.slow
@pytest.mark.parametrize("command", [c for c in COMMANDS if _kind(c) == "rerun"])
def test_recording_commands(command, ci_study):
    words = [w for w in shlex.split(command) if w != "&"]  # a viewer started in the background
    files = [w for w in words if w.endswith(".rrd")]
    if "--serve-web" not in words:
        assert files and all((ci_study.root / f).is_file() for f in files), files
    if "--web-viewer" not in words and "--serve-web" not in words:
        return  # the native viewer needs a display
    web, grpc = _free_port(), _free_port()
    cmd = [*shlex.split(_in_venv(shlex.join(words))), "--web-viewer-port", str(web), "--port", str(grpc)]
    # `rerun` is a wrapper that starts the viewer binary: a session of its own, so that the whole group
    # is stopped (a SIGTERM to the wrapper alone left the server serving at ~70 % of a core)
    proc = subprocess.Popen(
        cmd, cwd=ci_study.root, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=ENV, start_new_session=True
    )
    try:
        deadline, status = time.monotonic() + 60, None
        while time.monotonic() < deadline and proc.poll() is None:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{web}/", timeout=2) as response:
                    status = response.status
                break
            except OSError:
                time.sleep(0.5)
        assert status == 200, proc.poll()
    finally:
        _stop(proc)
    gone = time.monotonic() + 10
    while time.monotonic() < gone and _serving(web):
        time.sleep(0.2)
    assert not _serving(web), "the viewer still serves after its process group was stopped"


def _serving(port: int) -> bool:
    with socket.socket() as sock:
        return sock.connect_ex(("127.0.0.1", port)) == 0


@pytest.mark.slow
def test_python_example_reads_a_recording(ci_study):
    """The README's RrdReader example reads the displacement series back: as many samples as the
    trajectory's NetCDF has stored times, one value per degree of freedom."""
    (body,) = [body for info, body in code_blocks(TEXT) if info == "python" and "RrdReader" in body]
    check = (
        "\nimport xarray as xr\n"
        "ds = xr.open_dataset('results/trajectories/two-roller/two-roller__nominal__mode2__reference.nc')\n"
        "assert q.shape == (ds.sizes['time'], ds.sizes['dof']), (q.shape, dict(ds.sizes))\n"
        "assert abs(t_s[-1] - float(ds['time'][-1])) < 1e-6\n"
        "print('ok')\n"
    )
    proc = subprocess.run([sys.executable, "-c", body + check], cwd=ci_study.root, capture_output=True, text=True, env=ENV)
    assert proc.returncode == 0 and proc.stdout.strip().endswith("ok"), proc.stderr[-3000:]
