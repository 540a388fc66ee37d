"""The run's warm worker (calstudy.pipeline.worker): a delegated job behaves as the job in its own process.

Each test starts a real server (it imports all of calstudy first, a few seconds) and runs a job
script the way Snakemake's preamble does: a ``snakemake`` object, ``__file__`` the script, then
the script's code, whose first statement is ``delegate(snakemake, __file__)``.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from calstudy.pipeline import worker

SCRIPT = textwrap.dedent(
    """
    from calstudy.pipeline.worker import delegate

    delegate(snakemake, __file__)

    import os
    import sys
    import time

    with open(snakemake.output, "w") as f:
        f.write(f"{os.getpid()} {os.getppid()} {os.getcwd()} {os.environ.get('MARK')}")
    print("out:", snakemake.output)
    print("err:", snakemake.output, file=sys.stderr)
    time.sleep(snakemake.sleep)
    if snakemake.fail:
        raise RuntimeError("the job failed")
    sys.exit(snakemake.status)
    """
)

# what Snakemake's preamble amounts to: a `snakemake` object, __file__ = the script, its code
RUNNER = textwrap.dedent(
    """
    import sys, types
    script, output, status, fail, sleep = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4] == "1", float(sys.argv[5])
    snakemake = types.SimpleNamespace(output=output, status=status, fail=fail, sleep=sleep)
    __file__ = script
    exec(compile(open(script).read(), script, "exec"))
    """
)


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    saved = os.environ.get(worker.ADDRESS_ENV)
    os.environ.pop(worker.ADDRESS_ENV, None)
    log = tmp_path_factory.mktemp("worker") / "worker.log"
    srv = worker.start(log=log)
    assert srv is not None, log.read_text()
    yield srv
    worker.stop(srv)
    if saved is None:
        os.environ.pop(worker.ADDRESS_ENV, None)
    else:
        os.environ[worker.ADDRESS_ENV] = saved
    assert srv.process.poll() is not None
    assert not os.path.exists(srv.address)


def _job(tmp_path: Path, address: str | None, *, status: int = 0, fail: bool = False, sleep: float = 0.0, wait: bool = True):
    script = tmp_path / "job.py"
    script.write_text(SCRIPT)
    runner = tmp_path / "runner.py"
    runner.write_text(RUNNER)
    env = {**os.environ, "MARK": "the job's environment"}
    env.pop(worker.ADDRESS_ENV, None)
    if address is not None:
        env[worker.ADDRESS_ENV] = address
    output = tmp_path / "output.txt"
    args = [sys.executable, str(runner), str(script), str(output), str(status), "1" if fail else "0", str(sleep)]
    proc = subprocess.Popen(args, cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if not wait:
        return proc, output
    out, err = proc.communicate(timeout=60)
    return proc, output, out, err


def test_a_delegated_job_runs_in_a_fork_of_the_server_with_the_jobs_cwd_env_and_streams(server, tmp_path):
    proc, output, out, err = _job(tmp_path, server.address)
    assert proc.returncode == 0, err
    pid, ppid, cwd, mark = output.read_text().split(" ", 3)
    assert int(pid) != proc.pid  # not the job's own process ...
    assert int(ppid) == server.process.pid  # ... but a fork of the server
    assert Path(cwd) == tmp_path
    assert mark == "the job's environment"
    assert out == f"out: {output}\n"  # the job's stdout and stderr, not the server's
    assert err.endswith(f"err: {output}\n")


def test_without_a_server_the_job_runs_in_its_own_process(tmp_path):
    proc, output, _out, err = _job(tmp_path, None)
    assert proc.returncode == 0, err
    assert int(output.read_text().split(" ")[0]) == proc.pid
    proc, output, _, err = _job(tmp_path, "0")
    assert int(output.read_text().split(" ")[0]) == proc.pid


def test_an_unreachable_server_falls_back_to_the_jobs_own_process(tmp_path):
    proc, output, _, err = _job(tmp_path, str(tmp_path / "no-such-socket"))
    assert proc.returncode == 0, err
    assert int(output.read_text().split(" ")[0]) == proc.pid


@pytest.mark.parametrize(("status", "fail", "expected"), [(0, False, 0), (3, False, 3), (0, True, 1)])
def test_the_scripts_exit_status_is_the_jobs(server, tmp_path, status, fail, expected):
    proc, output, _, err = _job(tmp_path, server.address, status=status, fail=fail)
    assert proc.returncode == expected
    assert int(output.read_text().split(" ")[1]) == server.process.pid
    if fail:
        assert "RuntimeError: the job failed" in err  # the traceback reaches the job's stderr


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return Path(f"/proc/{pid}").exists() and "zombie" not in Path(f"/proc/{pid}/status").read_text().lower()


def test_cancelling_the_job_kills_its_fork(server, tmp_path):
    proc, output = _job(tmp_path, server.address, sleep=60.0, wait=False)
    for _ in range(200):
        if output.exists() and output.read_text():
            break
        time.sleep(0.05)
    fork = int(output.read_text().split(" ")[0])
    assert _alive(fork)
    proc.send_signal(signal.SIGTERM)  # what Snakemake does to a job it cancels
    proc.wait(timeout=10)
    for _ in range(100):
        if not _alive(fork):
            break
        time.sleep(0.05)
    assert not _alive(fork)
    assert server.process.poll() is None  # the server serves on


def test_a_server_of_another_package_refuses_and_the_job_runs_itself(server, tmp_path, monkeypatch):
    monkeypatch.setattr(worker, "_package", lambda: "/somewhere/else/calstudy")
    monkeypatch.setenv(worker.ADDRESS_ENV, server.address)
    import types

    sm = types.SimpleNamespace(output=str(tmp_path / "x"))
    assert worker.delegate(sm, str(tmp_path / "job.py")) is None  # refused: returned, did not exit


def test_stale_sources_are_detected(tmp_path):
    source = tmp_path / "module.py"
    source.write_text("x = 1\n")
    loaded = {str(source): source.stat().st_mtime_ns}
    assert not worker._stale(loaded)
    os.utime(source, ns=(source.stat().st_atime_ns, source.stat().st_mtime_ns + 1_000_000))
    assert worker._stale(loaded)
    source.unlink()
    assert worker._stale(loaded)


def test_the_server_stops_when_its_parent_goes(tmp_path):
    # a parent that starts a server and is killed: the server must not outlive it
    code = textwrap.dedent(
        f"""
        import os, sys, time
        os.environ.pop({worker.ADDRESS_ENV!r}, None)
        from calstudy.pipeline import worker
        srv = worker.start()
        print(srv.process.pid, flush=True)
        time.sleep(600)
        """
    )
    parent = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    pid = int(parent.stdout.readline())
    assert _alive(pid)
    parent.kill()
    parent.wait()
    for _ in range(100):
        if not _alive(pid):
            break
        time.sleep(0.05)
    assert not _alive(pid)
