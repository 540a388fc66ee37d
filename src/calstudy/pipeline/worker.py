"""A warm worker for the workflow's jobs: the imports paid once per run, not once per job.

Every job of the pipeline is a Python process that imports numpy, scipy, xarray, netCDF4,
matplotlib and loads the compiled nip-force kernels (about a second) before it does its work,
which is often shorter than that; a run of the default study has about 150 such jobs. So the
workflow starts one **server** per run (:func:`launch` while the DAG is built, :func:`ready` in
``onstart``), a process that imports
every calstudy module and loads the kernels once, and the workflow's one script
(``workflow/scripts/step.py``) begins with ``delegate(snakemake, __file__)``. :func:`delegate` hands the job to the server,
which forks; the fork takes the job's working directory, environment, standard streams (passed
as file descriptors) and ``snakemake`` object, runs the script's own code, and returns its exit
status, which becomes the job's. The job's process waits for it, so Snakemake sees the job as
before: its outputs, log, exit status and benchmark wall time (the fork is not a child of the
job's process, so a benchmark's CPU and memory columns no longer include the job's work).

The job runs in its own process, exactly as without a server, whenever

- no server is announced (:data:`ADDRESS_ENV` unset or ``0``: ``calstudy run``, ``--nohooks``,
  a dry run, any executor but the local one, e.g. SLURM — see ``workflow/rules/targets.smk``),
- the server cannot be reached, or it runs another interpreter or another calstudy package,
- a calstudy source file the server imported has changed on disk since (an edit during a run:
  the job must run the code that is there).

Forking is safe here because the server never starts a thread, a Rerun recording or a numba
parallel pool before it forks; it handles one connection at a time. A job that Snakemake
cancels closes its end of the connection; the fork notices and kills its process group.
``tests/pipeline/test_worker.py`` runs jobs through a real server; docs/pipeline.md says what it saves.
"""

from __future__ import annotations

import builtins
import contextlib
import os
import pickle
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = ["ADDRESS_ENV", "Server", "delegate", "launch", "ready", "serve", "start", "stop"]

#: Environment variable naming the server's socket (set for the jobs by :func:`start`); ``0`` disables.
ADDRESS_ENV = "CALSTUDY_WORKER"

_HEADER = struct.Struct("!Q")  # length of the pickled request that follows
_REPLY = struct.Struct("!ci")  # b"X" + exit status, or b"R" (refused: run the job yourself) + 0
_in_worker = False  # set in a fork: the script's own delegate() call then returns at once


def _package() -> str:
    import calstudy

    return str(Path(calstudy.__file__).resolve().parent)


def _recv_exactly(conn: socket.socket, n: int) -> bytes:
    buf = bytearray()
    while len(buf) < n:
        chunk = conn.recv(n - len(buf))
        if not chunk:
            raise ConnectionError("connection closed")
        buf += chunk
    return bytes(buf)


def delegate(sm: Any, script: str) -> None:
    """Run this job's script in the run's warm server and exit with its status; return if there is none.

    Called first thing by ``workflow/scripts/step.py`` (``sm`` is Snakemake's
    ``snakemake`` object, ``script`` the script's ``__file__``). Returning means: run the
    script here, as without a server.
    """
    address = os.environ.get(ADDRESS_ENV, "")
    if _in_worker or address in ("", "0"):
        return
    try:
        conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        conn.settimeout(5.0)
        conn.connect(address)
        request = {
            "script": str(Path(script).resolve()),
            "cwd": os.getcwd(),
            "env": dict(os.environ),
            "path": list(sys.path),
            "executable": sys.executable,
            "package": _package(),
            "snakemake": pickle.dumps(sm, protocol=pickle.HIGHEST_PROTOCOL),
        }
        payload = pickle.dumps(request, protocol=pickle.HIGHEST_PROTOCOL)
        for stream in (sys.stdout, sys.stderr):
            stream.flush()
        socket.send_fds(conn, [_HEADER.pack(len(payload))], [0, 1, 2])
        conn.sendall(payload)
        conn.settimeout(None)  # the job takes as long as it takes
        kind, status = _REPLY.unpack(_recv_exactly(conn, _REPLY.size))
    except (OSError, ConnectionError, pickle.PicklingError):
        return  # no server to be had: run here
    if kind == b"R":
        return
    sys.exit(status)


@dataclass
class Server:
    """A running server: its process and socket (see :func:`start`)."""

    process: subprocess.Popen
    address: str


def launch(log: str | os.PathLike[str] | None = None) -> Server | None:
    """Start a server process for this process's jobs without waiting for it (:func:`ready` waits).

    The server imports every calstudy module and loads the compiled kernels before it listens;
    launched while Snakemake still builds the DAG, that happens on the other core. ``log``
    receives its output. None if :data:`ADDRESS_ENV` is ``0``.
    """
    if os.environ.get(ADDRESS_ENV) == "0":
        return None
    folder = tempfile.mkdtemp(prefix="calstudy-worker-")  # short: a socket path has ~100 characters at most
    address = os.path.join(folder, "socket")
    out = open(log, "w") if log else subprocess.DEVNULL
    env = {k: v for k, v in os.environ.items() if k != ADDRESS_ENV}
    process = subprocess.Popen(
        [sys.executable, "-m", "calstudy.pipeline.worker", address, str(os.getpid())],
        stdin=subprocess.DEVNULL,
        stdout=out,
        stderr=subprocess.STDOUT,
        env=env,
    )
    if log:
        out.close()
    return Server(process, address)


def ready(server: Server | None, timeout: float = 120.0) -> Server | None:
    """Wait until ``server`` listens and announce it in :data:`ADDRESS_ENV`; None (and stopped) if it did not come up."""
    if server is None:
        return None
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and server.process.poll() is None:
        if os.path.exists(server.address):
            os.environ[ADDRESS_ENV] = server.address
            return server
        time.sleep(0.02)
    with contextlib.suppress(ProcessLookupError):
        server.process.kill()
    server.process.wait()
    _cleanup(server.address)
    return None


def start(log: str | os.PathLike[str] | None = None, timeout: float = 120.0) -> Server | None:
    """:func:`launch` and :func:`ready`: a listening server announced in :data:`ADDRESS_ENV`, or None."""
    return ready(launch(log), timeout)


def stop(server: Server | None) -> None:
    """Stop ``server`` (jobs started afterwards run in their own processes)."""
    if server is None:
        return
    if os.environ.get(ADDRESS_ENV) == server.address:
        del os.environ[ADDRESS_ENV]
    server.process.terminate()
    try:
        server.process.wait(timeout=10)
    except subprocess.TimeoutExpired:
        server.process.kill()
        server.process.wait()
    _cleanup(server.address)


def _cleanup(address: str) -> None:
    with contextlib.suppress(OSError):
        os.unlink(address)
    with contextlib.suppress(OSError):
        os.rmdir(os.path.dirname(address))


def _preload() -> dict[str, int]:
    """Import every calstudy module, load the compiled kernels; the loaded source files' mtimes."""
    import importlib
    import pkgutil

    from snakemake import iocontainers  # noqa: F401 - what unpickling a job's `snakemake` needs

    import calstudy

    for info in pkgutil.walk_packages(calstudy.__path__, "calstudy."):
        if info.name not in ("calstudy.__main__", __name__):
            importlib.import_module(info.name)
    import matplotlib.pyplot  # noqa: F401 - font cache and backend, once

    from calstudy.physics import kernels

    if kernels.enabled():
        kernels.warm_up()
        _warm_eigen()
    return _sources()


def _warm_eigen() -> None:
    """Load the eigen stage's compiled vector pass (numba) once: a batch of two points of each faithful model."""
    import numpy as np

    from calstudy.numerics.eigen import eigenanalysis
    from calstudy.numerics.linearization import linearize
    from calstudy.physics.models import MODELS, get_model

    for name in MODELS:
        model = get_model(name)
        p = model.parameters()
        eigenanalysis(linearize(model, model.parameters(kby=np.array([1.0, 1.1]) * float(p.kby))))


def _sources() -> dict[str, int]:
    package = _package()
    out: dict[str, int] = {}
    for module in list(sys.modules.values()):
        path = getattr(module, "__file__", None)
        if path and path.startswith(package):
            with contextlib.suppress(OSError):
                out[path] = os.stat(path).st_mtime_ns
    return out


def _stale(loaded: dict[str, int]) -> bool:
    for path, mtime in loaded.items():
        try:
            if os.stat(path).st_mtime_ns != mtime:
                return True
        except OSError:
            return True
    return False


def serve(address: str, parent: int) -> None:
    """The server's loop: fork one child per job until stopped or until ``parent`` (Snakemake) is gone."""
    t0 = time.perf_counter()
    loaded = _preload()
    package = _package()
    signal.signal(signal.SIGCHLD, signal.SIG_IGN)  # children reap themselves; each reports to its job
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    partial = address + ".partial"
    listener.bind(partial)
    listener.listen(16)
    os.rename(partial, address)  # the socket appears only once it accepts: start() waits for it
    listener.settimeout(1.0)
    print(
        f"calstudy worker {os.getpid()}: {len(loaded)} sources loaded in {time.perf_counter() - t0:.2f} s, on {address}",
        flush=True,
    )
    served = 0
    try:
        while os.getppid() == parent:
            try:
                conn, _ = listener.accept()
            except TimeoutError:
                continue
            try:
                conn.settimeout(10.0)
                header, fds, _flags, _addr = socket.recv_fds(conn, _HEADER.size, 3)
                (size,) = _HEADER.unpack(header)
                request = pickle.loads(_recv_exactly(conn, size))
            except (OSError, ConnectionError, struct.error, pickle.UnpicklingError) as exc:
                print(f"calstudy worker: bad request ({exc})", flush=True)
                conn.close()
                continue
            refusal = None
            if request.get("executable") != sys.executable or request.get("package") != package:
                refusal = "another interpreter or package"
            elif len(fds) != 3:
                refusal = "no standard streams"
            elif _stale(loaded):
                refusal = "calstudy sources changed since the server started"
            if refusal:
                print(f"calstudy worker: refused {request.get('script')}: {refusal}", flush=True)
                conn.sendall(_REPLY.pack(b"R", 0))
                conn.close()
                for fd in fds:
                    os.close(fd)
                continue
            sys.stdout.flush()
            sys.stderr.flush()
            pid = os.fork()
            if pid == 0:
                listener.close()
                _child(conn, fds, request)  # never returns
            served += 1
            conn.close()
            for fd in fds:
                os.close(fd)
    finally:
        listener.close()
        _cleanup(address)
        print(f"calstudy worker {os.getpid()}: stopped after {served} jobs", flush=True)


def _child(conn: socket.socket, fds: list[int], request: dict[str, Any]) -> None:
    """Run one job's script in this fork and report its exit status; exits the process."""
    global _in_worker
    status = 1
    try:
        _in_worker = True
        os.setpgid(0, 0)  # the job's own process group: killed as a whole if the job is cancelled
        for sig in (signal.SIGCHLD, signal.SIGTERM):
            signal.signal(sig, signal.SIG_DFL)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        for target, fd in zip((0, 1, 2), fds, strict=True):
            os.dup2(fd, target)
            os.close(fd)
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["env"])
        os.environ[ADDRESS_ENV] = "0"  # nothing this job starts delegates again
        sys.path[:] = request["path"]
        sys.argv[:] = [request["script"]]
        conn.settimeout(None)
        threading.Thread(target=_watch, args=(conn,), daemon=True).start()
        status = _run(request)
    except BaseException:
        traceback.print_exc()
        status = 1
    finally:
        with contextlib.suppress(BaseException):
            sys.stdout.flush()
            sys.stderr.flush()
        with contextlib.suppress(OSError):
            conn.sendall(_REPLY.pack(b"X", status))
        os._exit(status)


def _run(request: dict[str, Any]) -> int:
    """Execute the script as Snakemake would (``__main__``, with ``snakemake`` defined); its exit status."""
    script = request["script"]
    code = compile(Path(script).read_text(), script, "exec")
    namespace = {"__name__": "__main__", "__file__": script, "__builtins__": builtins}
    namespace["snakemake"] = pickle.loads(request["snakemake"])
    try:
        exec(code, namespace)
    except SystemExit as exc:
        if exc.code is None:
            return 0
        if isinstance(exc.code, int):
            return exc.code
        print(exc.code, file=sys.stderr)
        return 1
    except BaseException:
        traceback.print_exc()
        return 1
    return 0


def _watch(conn: socket.socket) -> None:
    """Kill this job's process group when its job process goes away (Snakemake cancelled it)."""
    with contextlib.suppress(OSError):
        conn.recv(1)
    os.killpg(0, signal.SIGKILL)


if __name__ == "__main__":  # python -m calstudy.pipeline.worker SOCKET PARENT_PID (started by start())
    # through the package's module, not this __main__ copy: the forks' _in_worker flag must be the
    # one the scripts' delegate() reads
    from calstudy.pipeline import worker

    worker.serve(sys.argv[1], int(sys.argv[2]))
