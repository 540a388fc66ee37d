"""Size and ``rerun rrd verify`` time of Rerun recordings, and the speed of a streamed run (issue 12, items 6 and 7).

Usage (from the repository root)::

    .venv/bin/python scripts/bench_recordings.py                       # representative runs, chunk demo, streaming
    .venv/bin/python scripts/bench_recordings.py --results results     # also: every trajectory of a finished study

What it prints:

1. **chunks** — why ``rerun rrd verify`` was slow: one ``LineStrips2D`` entity of N frames (20 points each) sent
   as one chunk and as chunks of ``CHUNK_ROWS`` frames; verify time against N (it grows with N² in one chunk).
2. **runs** — representative trajectories simulated here with :mod:`calstudy.studies.simulation` (two-roller
   and single-roller, short and long: the longest has the sample count of the default study's largest run),
   each written with :func:`calstudy.presentation.recording.write_recording`: samples, file size, write time,
   verify time.
3. **study** (``--results DIR``) — every ``DIR/trajectories/**/*.nc`` rewritten as the pipeline writes it
   (``scene_every=4`` for the ``beyond_*`` runs) into a scratch folder (``DIR`` is only read): count, total size,
   totals of the reference runs and of the convergence-check runs (check recordings), the largest file, the
   slowest verify, the write time per recording, where the bytes go (:func:`parts`: blueprint, footer, static,
   time series, 2D) and the size of a recording of a 2-sample run, reference and check (the cost of a file
   before any data).
4. **streaming** — ``python -m calstudy.cli_simulate`` in a subprocess: time from the process start until the
   file holds its first data, and the blocks/s it reports.

Timings depend on the machine and its load; the numbers are for reading, nothing asserts them.
"""

from __future__ import annotations

import argparse
import os
import struct
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
import pyarrow as pa
import rerun as rr
import xarray as xr

from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.linearization import linearize
from calstudy.physics.models import get_model
from calstudy.presentation import recording
from calstudy.presentation.recording import write_recording
from calstudy.studies.simulation import modal_run, simulate

RERUN = Path(sys.executable).with_name("rerun")
ENV = {**os.environ, "CI": "1"}


def verify_seconds(path: Path) -> float:
    """Wall time of ``rerun rrd verify path`` (s); raises if it fails."""
    started = time.perf_counter()
    subprocess.run([str(RERUN), "rrd", "verify", str(path)], check=True, capture_output=True, env=ENV)
    return time.perf_counter() - started


def _varint(b: bytes, i: int) -> tuple[int, int]:
    value = shift = 0
    while True:
        c = b[i]
        i += 1
        value |= (c & 0x7F) << shift
        shift += 7
        if c < 0x80:
            return value, i


def _fields(b: bytes) -> list[tuple[int, int | bytes]]:
    """Top-level fields of a protobuf message (number, value)."""
    i, out = 0, []
    while i < len(b):
        key, i = _varint(b, i)
        number, wire = key >> 3, key & 7
        if wire == 0:
            value, i = _varint(b, i)
        elif wire == 2:
            n, i = _varint(b, i)
            value, i = b[i : i + n], i + n
        else:
            size = {1: 8, 5: 4}[wire]
            value, i = b[i : i + size], i + size
        out.append((number, value))
    return out


def _lz4_block(src: bytes) -> bytes:
    """Decompress one LZ4 block (the RRD payload compression)."""
    dst, i = bytearray(), 0
    while i < len(src):
        token = src[i]
        i += 1
        for shift, is_literal in ((4, True), (0, False)):
            n = (token >> shift) & 15
            if n == 15:
                while True:
                    c = src[i]
                    i += 1
                    n += c
                    if c != 255:
                        break
            if is_literal:
                dst += src[i : i + n]
                i += n
                if i >= len(src):
                    return bytes(dst)
                offset = src[i] | src[i + 1] << 8
                i += 2
            else:
                start = len(dst) - offset
                for k in range(n + 4):
                    dst.append(dst[start + k])
    return bytes(dst)


def parts(path: Path) -> dict[str, int]:
    """Bytes of an ``.rrd`` file by part: blueprint (chunks and footer), recording footer, static, series, 2D, other.

    Reads the RRD v2 framing (a 12-byte header, then messages of kind, length, protobuf payload; kind 2
    carries a chunk, kind 0 the footer with each store's schema and manifest). A chunk's entity path is in
    its Arrow schema.
    """
    data = path.read_bytes()
    out = dict.fromkeys(("blueprint", "footer", "static", "series", "2D", "other"), 0)
    i = 12
    while i < len(data):
        kind, n = struct.unpack_from("<QQ", data, i)
        payload = data[i + 16 : i + 16 + n]
        i += 16 + n
        if kind == 0:
            for number, store in _fields(payload):
                if number == 1:  # one store's schema and manifest
                    blueprint = dict(_fields(dict(_fields(store))[1])).get(1) == 2
                    out["blueprint" if blueprint else "footer"] += len(store)
            out["other"] += n + 16 - sum(len(v) for f, v in _fields(payload) if f == 1)
            out["other"] += len(data) - i
            break
        if kind != 2:
            out["other"] += n + 16
            continue
        msg = dict(_fields(payload))
        if dict(_fields(msg[1])).get(1) == 2:
            out["blueprint"] += n + 16
            continue
        body = msg[5] if msg.get(2) != 2 else _lz4_block(msg[5])
        schema = pa.ipc.open_stream(body).schema
        meta = {k.decode(): v.decode() for k, v in (schema.metadata or {}).items()}
        entity = meta.get("rerun:entity_path", "")
        if "sim_time" not in schema.names:
            out["static"] += n + 16
        elif entity.startswith(("/rollers", "/nip/")):
            out["2D"] += n + 16
        else:
            out["series"] += n + 16
    return out


def _data(kind: str, rng: np.random.Generator, n: int) -> np.ndarray:
    return rng.random({"LineStrips2D": (n, 20, 2), "Ellipses2D": (n, 2, 2), "Scalars": (n, 4)}[kind])


def _columns(kind: str, data: np.ndarray) -> list:
    n = len(data)
    if kind == "LineStrips2D":
        return rr.LineStrips2D.columns(strips=data)
    if kind == "Ellipses2D":
        return rr.Ellipses2D.columns(centers=data.reshape(-1, 2)).partition([2] * n)
    return rr.Scalars.columns(scalars=data.reshape(-1)).partition([4] * n)


def chunk_demo(folder: Path) -> None:
    print("== chunks: one entity of N rows (LineStrips2D: 20 points per row; Ellipses2D: 2; Scalars: 4 values) ==")
    print(f"{'archetype':<13} {'rows':>5} {'rows/chunk':>10} {'chunks':>6} {'size kB':>8} {'verify s':>8}")
    rng = np.random.default_rng(0)
    cases = [("LineStrips2D", n, per) for n in (1000, 2000, 4000) for per in (n, recording.CHUNK_ROWS)]
    cases += [("Ellipses2D", 4000, 4000), ("Scalars", 8000, 8000)]
    for kind, n, per in cases:
        path = folder / f"{kind}_{n}_{per}.rrd"
        rec = rr.RecordingStream("bench", recording_id=kind, send_properties=False)
        rec.save(path)
        data = _data(kind, rng, n)
        for a in range(0, n, per):
            b = min(a + per, n)
            t = rr.TimeColumn("sim_time", duration=(np.arange(a, b) * 1000).astype("timedelta64[ns]"))
            rec.send_columns("entity", indexes=[t], columns=_columns(kind, data[a:b]))
        rec.flush()
        rec.disconnect()
        chunks = -(-n // per)
        print(f"{kind:<13} {n:>5} {per:>10} {chunks:>6} {path.stat().st_size / 1e3:>8.0f} {verify_seconds(path):>8.2f}")


def representative_runs() -> list[tuple[str, xr.Dataset]]:
    """Two-roller and single-roller runs, short and long (the long two-roller run has 21603 samples)."""
    out = []
    for name, mode, overrides, steps in (
        ("two-roller", 2, {}, 549),
        ("two-roller", 2, {}, 21602),
        ("single-slip", 0, {"dx": 400.0, "dy": 400.0}, 310),
        ("single-slip", 0, {"dx": 400.0, "dy": 400.0}, 5000),
    ):
        model = get_model(name)
        p = model.parameters(overrides)
        run = modal_run(model, p, eigenanalysis(linearize(model, p)), mode=mode, amplitude=1e-6, case="bench")
        (ds,) = simulate(model, [run], n_steps=steps)
        out.append((f"{name} mode {mode}, {steps} steps", ds))
    return out


def bench_runs(folder: Path) -> None:
    print("== runs: write_recording of simulated trajectories ==")
    print(f"{'run':<36} {'samples':>7} {'duration s':>10} {'size kB':>8} {'write s':>7} {'verify s':>8}")
    for i, (label, ds) in enumerate(representative_runs()):
        path = folder / f"run{i}.rrd"
        started = time.perf_counter()
        write_recording(ds, path)
        wrote = time.perf_counter() - started
        size = path.stat().st_size / 1e3
        duration = float(ds["time"][-1])
        print(f"{label:<36} {ds.sizes['time']:>7} {duration:>10.3f} {size:>8.0f} {wrote:>7.2f} {verify_seconds(path):>8.2f}")


def bench_study(results: Path, folder: Path) -> None:
    print(f"== study: every trajectory under {results / 'trajectories'} rewritten into a scratch folder ==")
    total = reference = checks = 0
    largest = (0, "")
    slowest = (0.0, "")
    writes: list[float] = []
    by_part: dict[str, int] = {}
    first: dict[bool, Path] = {}
    ncs = sorted((results / "trajectories").rglob("*.nc"))
    started = time.perf_counter()
    for nc in ncs:
        ds = xr.load_dataset(nc)
        path = folder / "study" / nc.parent.name / nc.with_suffix(".rrd").name
        began = time.perf_counter()
        write_recording(ds, path, scene_every=4 if nc.parent.name.startswith("beyond") else 1)
        writes.append(time.perf_counter() - began)
        size = path.stat().st_size
        total += size
        first.setdefault(recording.is_check_run(ds), nc)
        if recording.is_check_run(ds):
            checks += size
        else:
            reference += size
        largest = max(largest, (size, nc.name))
        slowest = max(slowest, (verify_seconds(path), nc.name))
        for key, value in parts(path).items():
            by_part[key] = by_part.get(key, 0) + value
    old = sum(p.stat().st_size for p in (results / "trajectories").rglob("*.rrd"))
    print(f"recordings: {len(ncs)} (written and verified in {time.perf_counter() - started:.0f} s)")
    print(f"total: {total / 1e6:.1f} MB (the .rrd files now in {results}: {old / 1e6:.1f} MB)")
    print(f"reference runs only: {reference / 1e6:.1f} MB; convergence-check runs only (check recordings): {checks / 1e6:.1f} MB")
    print(f"largest: {largest[0] / 1e6:.2f} MB ({largest[1]})")
    print(f"slowest rrd verify: {slowest[0]:.2f} s ({slowest[1]})")
    print(f"write time per recording: median {np.median(writes):.3f} s, largest {max(writes):.3f} s, total {sum(writes):.1f} s")
    print("bytes by part: " + ", ".join(f"{k} {v / 1e6:.1f} MB" for k, v in by_part.items()))
    for nc in first.values():  # the first reference run and the first check run
        empty = folder / "two-samples.rrd"
        write_recording(xr.load_dataset(nc).isel(time=slice(0, 2)), empty)
        print(f"a 2-sample run of {nc.name}: {empty.stat().st_size} bytes ({parts(empty)})")


def bench_streaming(folder: Path) -> None:
    print("== streaming: calstudy simulate two-roller --mode 2 --amplitude 1e-6 --duration 2 --rrd FILE ==")
    path = folder / "streamed.rrd"
    cmd = [sys.executable, "-m", "calstudy.cli_simulate", "two-roller", "--mode", "2", "--amplitude", "1e-6"]
    cmd += ["--duration", "2", "--rrd", str(path), "--quiet"]
    started = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV)
    first = float("nan")
    from rerun.chunk import RrdReader

    warnings.filterwarnings("ignore", message="RRD file has no footer")  # the file is still being written
    while proc.poll() is None and np.isnan(first):
        if path.exists() and path.stat().st_size > 0:
            try:
                if any(str(c.entity_path) == "/q" for c in RrdReader(path).stream()):
                    first = time.perf_counter() - started
            except Exception:  # a file being written may end mid-message
                pass
        time.sleep(0.02)
    out, err = proc.communicate(timeout=600)
    if proc.returncode != 0:
        raise RuntimeError(err)
    print(out.strip())
    print(f"first data in the file {first:.2f} s after the process started (Python start-up and imports included)")


def main(argv: list[str] | None = None) -> int:
    """Run the benchmarks; see the module docstring."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--results", type=Path, help="a finished study's results folder (rewrite its trajectories)")
    parser.add_argument("--skip", nargs="*", default=[], choices=["chunks", "runs", "streaming"], help="parts to skip")
    args = parser.parse_args(argv)
    print(f"rerun-sdk {rr.__version__}; CHUNK_ROWS {recording.CHUNK_ROWS}, SERIES_BINS {recording.SERIES_BINS}, "
          f"SCENE_RATE {recording.SCENE_RATE:g}/s; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        if "chunks" not in args.skip:
            chunk_demo(folder)
        if "runs" not in args.skip:
            bench_runs(folder)
        if args.results is not None:
            bench_study(args.results, folder)
        if "streaming" not in args.skip:
            bench_streaming(folder)
    return 0


if __name__ == "__main__":
    sys.exit(main())
