"""A warm process for the stage jobs of a local run (config ``job_server: true``).

Every job of the workflow is a new ``python -m rpr3alg <stage>`` process, and most of a short
stage's time goes to starting Python and importing python-flint and the package (0.1 s of a
roots job's 0.15 s). With the job server, Snakemake's ``onstart`` starts one process that has
imported them. A job's command then only connects to it and hands over its arguments, working
directory, environment and standard streams (the log); the server forks a child that runs the
stage exactly as the command would (the same :func:`rpr3alg.workflow.cli.main`, the same limits:
address space and watchdog), and the job exits with the child's status. The artifacts are the
same bytes either way.

- A job that finds no server (none started, a cluster node, a server gone) runs the stage
  itself: the server only saves time, it is never needed.
- A job killed by Snakemake takes its child with it: the server kills a child whose job has
  hung up.
- The server ends with the Snakemake process that started it (``onsuccess``/``onerror``, or
  when it finds its parent gone).
- Snakemake's benchmark files then time the job (the ``s`` column is right) but measure the
  memory of the job's own small process, not of the child; run without the server to measure
  a stage's memory.

This module's client half (:func:`forward`) imports only the standard library's light modules:
it runs in every job.
"""
from __future__ import annotations

import json
import os
import socket
import struct
import sys

ENV = "RPR3ALG_JOB_SERVER"        # the socket's path, in the jobs' environment
_HEADER = struct.Struct("!I")
_STATUS = struct.Struct("!i")


def socket_path(pid: int | None = None) -> str:
    """The server's socket for the Snakemake process ``pid`` (this one by default): short (a
    Unix socket's path is limited to about 100 bytes), in the temporary folder."""
    import tempfile
    return os.path.join(tempfile.gettempdir(),
                        f"rpr3alg-jobs-{os.getuid()}-{os.getpid() if pid is None else pid}.sock")


# --- the client: each job ----------------------------------------------------------------

def forward(path: str, argv: list[str]) -> int | None:
    """Run the command ``argv`` (``python -m rpr3alg`` arguments) in the server listening at
    ``path``: its exit status, or None when no server listens there (run it here then)."""
    conn = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        conn.connect(path)
    except OSError:
        conn.close()
        return None
    with conn:
        body = json.dumps({"argv": argv, "cwd": os.getcwd(), "env": dict(os.environ)}).encode()
        socket.send_fds(conn, [_HEADER.pack(len(body))], [0, 1, 2])
        conn.sendall(body)
        status = _receive(conn, _STATUS.size)
    if status is None:
        os.write(2, b"rpr3alg: the job server ended before the job did; run it again (or "
                    b"without the job server: config job_server: false)\n")
        return 1
    code = _STATUS.unpack(status)[0]
    return 128 - code if code < 0 else code       # killed by a signal: as a shell reports it


def _receive(conn: socket.socket, n: int) -> bytes | None:
    data = b""
    while len(data) < n:
        chunk = conn.recv(n - len(data))
        if not chunk:
            return None
        data += chunk
    return data


# --- the server ----------------------------------------------------------------------------

# the modules a stage job needs, imported once by the server: python-flint, the command line and
# the stage modules of the per-slice chain (the jobs that come by the hundred). Modules of
# other stages (sympy, pandas, matplotlib) are imported by their job's child as without the
# server, so that a child's address space (the job's memory limit) is what the job's own
# process would have.
PRELOAD = ("flint", "rpr3alg.workflow.cli", "rpr3alg.steps.resultant", "rpr3alg.steps.factor",
           "rpr3alg.steps.roots", "rpr3alg.steps.backsub", "rpr3alg.steps.cusps")


def serve(path: str, parent: int) -> None:
    """Listen at ``path`` and run each job that connects in a forked child, until the process
    ``parent`` (the Snakemake that started the server) is gone or SIGTERM comes."""
    import importlib
    import selectors
    import signal

    import gc

    for name in PRELOAD:
        importlib.import_module(name)
    from .cli import main
    gc.freeze()             # the children's collector leaves the preloaded objects (and pages) alone

    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    if os.path.exists(path):
        os.unlink(path)                         # a socket left by a killed run of this pid
    listener.bind(path + ".tmp")
    os.chmod(path + ".tmp", 0o600)
    listener.listen(64)
    os.rename(path + ".tmp", path)              # ready: jobs connect from now on
    wake_r, wake_w = socket.socketpair()        # SIGCHLD wakes the loop up
    wake_r.setblocking(False)
    wake_w.setblocking(False)
    signal.set_wakeup_fd(wake_w.fileno())
    signal.signal(signal.SIGCHLD, lambda *_: None)
    stopping = []
    signal.signal(signal.SIGTERM, lambda *_: stopping.append(True))
    sel = selectors.DefaultSelector()
    sel.register(listener, selectors.EVENT_READ)
    sel.register(wake_r, selectors.EVENT_READ)
    jobs: dict[int, socket.socket] = {}         # child pid -> its job's connection

    def others() -> list[socket.socket]:
        return [listener, wake_r, wake_w, *jobs.values()]

    try:
        while not stopping and os.getppid() == parent:
            for key, _ in sel.select(timeout=1.0):
                if key.fileobj is listener:
                    conn, _addr = listener.accept()
                    pid = _start(conn, main, others())
                    if pid is not None:
                        jobs[pid] = conn
                        sel.register(conn, selectors.EVENT_READ, pid)
                elif key.fileobj is wake_r:
                    try:
                        while wake_r.recv(512):
                            pass
                    except BlockingIOError:
                        pass
                else:                           # the job hung up (killed): kill its child
                    _kill(key.data)
            _reap(jobs, sel)
    finally:
        for pid in list(jobs):
            _kill(pid)
        if os.path.exists(path):
            os.unlink(path)


def _start(conn: socket.socket, main, others: list[socket.socket]) -> int | None:
    """Read a job's request from ``conn`` and fork its child; the child's pid, or None (and
    the connection closed) for a request cut short."""
    try:
        head, fds, _flags, _addr = socket.recv_fds(conn, _HEADER.size, 3)
        body = _receive(conn, _HEADER.unpack(head)[0]) if len(head) == _HEADER.size else None
    except OSError:
        body, fds = None, []
    if body is None or len(fds) != 3:
        for fd in fds:
            os.close(fd)
        conn.close()
        return None
    request = json.loads(body)
    sys.stdout.flush()
    sys.stderr.flush()
    pid = os.fork()
    if pid == 0:
        _child(request, fds, main, [conn, *others])
    for fd in fds:
        os.close(fd)
    return pid


def _child(request: dict, fds: list[int], main, sockets: list[socket.socket]) -> None:
    """The job, in the forked child: the job's streams, folder and environment, then the stage
    as ``python -m rpr3alg`` runs it; never returns."""
    import signal
    code = 1
    try:
        signal.set_wakeup_fd(-1)
        for sig in (signal.SIGCHLD, signal.SIGTERM):
            signal.signal(sig, signal.SIG_DFL)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        for s in sockets:                       # the server's: the job must not keep them open
            s.close()
        for i, fd in enumerate(fds):
            os.dup2(fd, i)
            os.close(fd)
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["env"])
        sys.argv = ["python -m rpr3alg", *request["argv"]]
        try:
            code = main(request["argv"], where=f" in the job server's child {os.getpid()}")
        except SystemExit as exc:               # argparse's errors, as the command exits
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
            if not isinstance(exc.code, (int, type(None))):
                print(exc.code, file=sys.stderr)
    except BaseException:                       # noqa: BLE001 - the job's traceback, its log
        import traceback
        traceback.print_exc()
        code = 1
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(code if isinstance(code, int) else 1)


def _kill(pid: int) -> None:
    import signal
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def _reap(jobs: dict[int, socket.socket], sel) -> None:
    """Send each ended child's status to its job."""
    while jobs:
        try:
            pid, status = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            return
        if pid == 0:
            return
        conn = jobs.pop(pid, None)
        if conn is None:
            continue
        sel.unregister(conn)
        try:
            conn.sendall(_STATUS.pack(os.waitstatus_to_exitcode(status)))
        except OSError:
            pass
        conn.close()


# --- starting and stopping it (Snakemake's onstart / onsuccess / onerror) ---------------------

_started: list = []


def start(path: str, cwd, pythonpath, log, wait_s: float = 30.0) -> bool:
    """Start the server of this process at ``path``, importing the package as the jobs do (from
    their working folder ``cwd``, with ``pythonpath`` first on the path), its own messages
    to ``log``; True once it listens, False (the jobs then run their stages themselves) when it
    did not start within ``wait_s`` seconds."""
    import subprocess
    import time
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(pythonpath)] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    with open(log, "ab") as out:
        proc = subprocess.Popen([sys.executable, "-m", "rpr3alg.workflow.jobserver", path,
                                 str(os.getpid())], cwd=cwd, env=env, stdin=subprocess.DEVNULL,
                                stdout=out, stderr=out)
    _started.append((proc, path))
    deadline = time.monotonic() + wait_s
    while time.monotonic() < deadline:
        if os.path.exists(path):
            return True
        if proc.poll() is not None:
            return False
        time.sleep(0.01)
    return False


def stop() -> None:
    """Stop the servers :func:`start` started (their running children are killed)."""
    while _started:
        proc, path = _started.pop()
        if proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout=10)
            except Exception:                   # noqa: BLE001 - never keep Snakemake waiting
                proc.kill()
        if os.path.exists(path):
            os.unlink(path)


if __name__ == "__main__":
    serve(sys.argv[1], int(sys.argv[2]))
