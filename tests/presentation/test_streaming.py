"""Tests of calstudy.presentation.streaming and ``calstudy simulate`` (calstudy.cli_simulate): a run streamed block by block."""

from __future__ import annotations

import argparse
import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest
import rerun as rr
from rerun.chunk import RrdReader

from calstudy import cli_simulate
from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.linearization import linearize
from calstudy.physics.models import get_model
from calstudy.presentation import recording
from calstudy.presentation.recording import RecordingWriter
from calstudy.presentation.streaming import stream_modal_run
from calstudy.studies.simulation import modal_run, simulate

RERUN = Path(sys.executable).with_name("rerun")
ENV = {**os.environ, "CI": "1"}


def _series(path: Path, entity: str = "/q") -> tuple[np.ndarray, np.ndarray]:
    """Times (ns) and values of a scalar entity, read chunk by chunk (works without a footer)."""
    times, values = [], []
    for chunk in RrdReader(path).stream():
        batch = chunk.to_record_batch()
        if str(chunk.entity_path) == entity and "sim_time" in batch.schema.names:
            times += batch.column("sim_time").cast(pa.int64()).to_pylist()
            values += batch.column("Scalars:scalars").to_pylist()
    order = np.argsort(times, kind="stable")
    return np.array(times, dtype=np.int64)[order], np.array(values, dtype=float)[order]


def _verify(path: Path, *flags: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(RERUN), "rrd", "verify", *flags, str(path)], capture_output=True, text=True, env=ENV, timeout=120)


def test_streamed_states_are_the_one_shot_simulation_bit_for_bit(tmp_path):
    # Integrating block by block is the same arithmetic as one call: an independent route (simulate()).
    model = get_model("two-roller")
    p = model.parameters()
    path = tmp_path / "run.rrd"
    with RecordingWriter(rr.FileSink(str(path)), duration=0.2) as writer:
        streamed = stream_modal_run(model, p, mode=2, amplitude=1e-6, duration=0.2, writer=writer, block_steps=17)
    eig = eigenanalysis(linearize(model, p))
    run = modal_run(model, p, eig, mode=2, amplitude=1e-6, case="x")
    assert streamed.time_step == run.time_step
    (ds,) = simulate(model, [run], n_steps=streamed.steps)
    np.testing.assert_array_equal(streamed.z[:, :4], ds["q"].values)
    assert streamed.blocks == -(-streamed.steps // 17) and streamed.time[-1] >= 0.2
    # what the file holds: samples of that run at their times, up to the end
    times, q = _series(path)
    index = np.round(times * 1e-9 / run.time_step).astype(int)
    np.testing.assert_array_equal(np.round(ds["time"].values[index] * 1e9).astype(np.int64), times)
    np.testing.assert_array_equal(q, ds["q"].values[index])
    assert index[0] == 0 and index[-1] == streamed.steps
    assert _verify(path).returncode == 0


def test_bad_arguments_are_named():
    model = get_model("single-slip")
    p = model.parameters()
    for kwargs, named in (({"mode": 2}, "mode"), ({"duration": 0.0}, "duration"), ({"block_steps": 0}, "block_steps")):
        args = {"mode": 0, "amplitude": 1e-7, "duration": 0.01, "block_steps": 5, **kwargs}
        with pytest.raises(ValueError, match=named):
            stream_modal_run(model, p, writer=RecordingWriter(duration=0.01), **args)


def _cli(*args: str, **kwargs) -> subprocess.Popen[str]:
    cmd = [sys.executable, "-m", "calstudy.cli_simulate", *args]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV, **kwargs)


def test_a_killed_run_leaves_a_readable_recording_up_to_its_last_block(tmp_path):
    path = tmp_path / "killed.rrd"
    args = ["two-roller", "--mode", "2", "--amplitude", "1e-6", "--duration", "100", "--block-steps", "40"]
    proc = _cli(*args, "--rrd", str(path))
    done = 0
    try:
        deadline = time.monotonic() + 120
        while done < 3 * 40 and time.monotonic() < deadline:  # three blocks reported written
            line = proc.stderr.readline()
            m = re.match(r"step (\d+)/(\d+)", line)
            if m:
                done = int(m.group(1))
        assert done >= 120, "the run did not report three blocks"
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.communicate(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    # A SIGKILLed process writes no footer: the default verify refuses the file for that reason only,
    # and accepts it without the footer check.
    strict = _verify(path)
    assert strict.returncode != 0 and "footer" in (strict.stdout + strict.stderr).lower()
    relaxed = _verify(path, "--check-footers", "false")
    assert relaxed.returncode == 0, relaxed.stderr
    printed = subprocess.run([str(RERUN), "rrd", "print", str(path)], capture_output=True, text=True, env=ENV, timeout=120)
    assert printed.returncode == 0 and "/rollers/circles" in printed.stdout
    # The time range covers (at least) the blocks reported before the kill: the 2D frames up to the last
    # frame slot, the time series up to the display bin still open (1/SERIES_BINS of the 100 s run).
    model = get_model("two-roller")
    h = modal_run(model, model.parameters(), eigenanalysis(linearize(model, model.parameters())), 2, 1e-6, case="x").time_step
    end_ns = done * h * 1e9
    times, q = _series(path)
    assert times[0] == 0 and times[-1] >= end_ns - 100e9 / recording.SERIES_BINS - 1
    assert np.all(np.diff(times) > 0) and np.all(np.isfinite(q))
    frames = [
        t
        for chunk in RrdReader(path).stream()
        if str(chunk.entity_path) == "/rollers/circles" and "sim_time" in chunk.to_record_batch().schema.names
        for t in chunk.to_record_batch().column("sim_time").cast(pa.int64()).to_pylist()
    ]
    assert min(frames) == 0 and max(frames) >= end_ns - 1e9 / recording.SCENE_RATE - 1


def test_a_finished_run_has_its_footer_and_reports_its_speed(tmp_path):
    path = tmp_path / "done.rrd"
    proc = _cli("single-slip", "--set", "dx=400", "--mode", "0", "--amplitude", "1e-7", "--duration", "0.05", "--rrd", str(path))
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    assert re.search(r"blocks/s\), first block after [0-9.]+ s", out)
    assert _verify(path).returncode == 0
    assert RrdReader(path).store().summary()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_connect_streams_to_a_running_server(tmp_path):
    # A headless Rerun server that saves what it receives stands in for `rerun --serve-web`.
    port = _free_port()
    received = tmp_path / "received.rrd"
    server = subprocess.Popen(
        [str(RERUN), "--port", str(port), "--save", str(received)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=ENV,
        start_new_session=True,  # `rerun` is a wrapper that starts the server binary: stop its whole group
    )
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            with socket.socket() as s:
                if s.connect_ex(("127.0.0.1", port)) == 0:
                    break
            time.sleep(0.2)
        url = f"rerun+http://127.0.0.1:{port}/proxy"
        args = ["single-slip", "--set", "dx=400", "--mode", "0", "--amplitude", "1e-7", "--duration", "0.05"]
        proc = _cli(*args, "--connect", url)
        _, err = proc.communicate(timeout=120)
        assert proc.returncode == 0, err
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and not (received.exists() and _series(received)[0].size):
            time.sleep(0.2)
    finally:
        os.killpg(server.pid, signal.SIGTERM)
        try:
            server.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(server.pid, signal.SIGKILL)
            server.wait()
    times, _ = _series(received)
    assert times[0] == 0 and times[-1] >= 0.05e9


def test_cli_refuses_bad_input_by_name(tmp_path, capsys):
    run = ["--amplitude", "1e-6", "--duration", "0.1"]
    assert cli_simulate.main(["two-roller", "--mode", "9", *run, "--rrd", str(tmp_path / "a.rrd")]) == 2
    assert "mode = 9" in capsys.readouterr().err
    assert cli_simulate.main(["two-roller", "--set", "kby=-1", "--mode", "1", *run, "--rrd", str(tmp_path / "b.rrd")]) == 2
    assert "kby" in capsys.readouterr().err
    assert cli_simulate.main(["two-roller", "--mode", "1", *run]) == 2
    assert "--rrd" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())


def test_add_simulate_parser_registers_the_subcommand():
    parser = argparse.ArgumentParser(prog="calstudy")
    sub = parser.add_subparsers(dest="command", required=True)
    cli_simulate.add_simulate_parser(sub)
    args = parser.parse_args(["simulate", "two-roller", "--mode", "2", "--amplitude", "1e-6", "--duration", "1", "--connect"])
    assert args.func is cli_simulate.simulate and args.connect == cli_simulate.DEFAULT_URL and args.rrd is None


def test_connect_without_a_viewer_is_a_clear_error(capsys):
    url = f"rerun+http://127.0.0.1:{_free_port()}/proxy"  # nothing listens there
    args = ["single-slip", "--set", "dx=400", "--mode", "0", "--amplitude", "1e-7", "--duration", "0.01", "--quiet"]
    assert cli_simulate.main([*args, "--connect", url]) == 1
    err = capsys.readouterr().err
    assert url in err and "rerun --serve-web" in err
