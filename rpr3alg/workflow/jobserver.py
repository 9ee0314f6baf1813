"""A warm process for the short stage jobs of a local run (config ``job_server``, on by default).

Every job of the workflow is a new ``python -S -m rpr3alg <stage>`` process, and most of a short
stage's time went to starting Python and importing python-flint and the package (0.1 s of a
roots job's 0.15 s). With the job server, Snakemake's ``onstart`` starts one process that has
imported them, built the stages' command lines and read the package versions. A job's command
then only connects to it and hands over its arguments, working directory, environment and
standard streams (the log); the server forks a child that runs the stage exactly as the command
would (the same :func:`rpr3alg.workflow.cli.main`, the same limits: the address space, and the
runtime, which the server keeps for its children instead of a watchdog process each), and the
job exits with the child's status. The artifacts are the same bytes either way.

- The server runs the per-slice chain (:data:`SERVED`): jobs that come by the hundred and last
  well under a second. Any other stage runs in its job's own process, as without the server.
- A job that finds no server (none started, a cluster node, a server gone) runs the stage
  itself: the server only saves time, it is never needed.
- A job killed by Snakemake takes its child with it: the server kills a child whose job has
  hung up.
- The server ends with the Snakemake process that started it (``onsuccess``/``onerror``, or
  when it finds its parent gone).
- Snakemake's benchmark files time a served job rightly (the ``s`` column). Their memory
  columns never measured these stages (Snakemake samples a job's memory every 0.5 s, first at
  its start, when it is a shell); the job's log gives the stage's peak memory, with or
  without the server.

This module's client half (:func:`forward`) imports only the standard library's light modules:
it runs in every job.
"""
from __future__ import annotations

import os
import struct
import sys

ENV = "RPR3ALG_JOB_SERVER"        # the socket's path, in the jobs' environment
_HEADER = struct.Struct("!I")
_STATUS = struct.Struct("!i")
_FDS = struct.Struct("3i")        # the job's standard streams, as SCM_RIGHTS carries them
RUN_HERE = -(2 ** 31)             # the server's answer when it cannot take the job
MAX_PATH = 100                    # a Unix socket's path is limited to about 107 bytes
# The stages the server runs: the per-slice chain, the jobs that come by the hundred and take
# well under a second each (Snakemake's benchmark samples a job's memory every 0.5 s, so it
# never measured theirs; their logs give the peak). Every other stage (derive, the curves,
# modes, figures, trajectories, studies) runs in its job's own process, so that its benchmark
# file measures its memory, as without the server.
SERVED = ("resultant", "factor", "roots", "backsub", "cusps")


# --- the client: each job ----------------------------------------------------------------

def forward(path: str, argv: list[str]) -> int | None:
    """Run the command ``argv`` (``python -m rpr3alg`` arguments) in the server listening at
    ``path``: its exit status, or None when the job should run here (no server listens there,
    the request could not be sent whole, or the server cannot take it)."""
    # the C module, not socket.py: that imports enum and selectors, 8 ms of every job's start
    import _socket
    conn = _socket.socket(_socket.AF_UNIX, _socket.SOCK_STREAM)
    try:
        if conn.fileno() <= 2:          # a standard stream was closed: it cannot be handed on
            return None
        try:
            conn.connect(path)
            body = _request(os.getcwd(), argv, os.environb)
            conn.sendmsg([_HEADER.pack(len(body))],
                         [(_socket.SOL_SOCKET, _socket.SCM_RIGHTS, _FDS.pack(0, 1, 2))])
            conn.sendall(body)
        except OSError:                 # no server, a closed standard stream, a gone folder
            return None
        try:
            status = _receive(conn, _STATUS.size)
        except OSError:
            status = None
    finally:
        conn.close()
    if status is None:
        os.write(2, b"rpr3alg: the job server ended before the job did; run it again (or "
                    b"without the job server: config job_server: false)\n")
        return 1
    code = _STATUS.unpack(status)[0]
    if code == RUN_HERE:
        return None
    return 128 - code if code < 0 else code       # killed by a signal: as a shell reports it


def _request(cwd: str, argv: list[str], env) -> bytes:
    """A job's request: its folder, the number of its arguments, the arguments and its
    environment (``NAME=value``), separated by NUL bytes, which none of them can hold."""
    return b"\0".join([os.fsencode(cwd), str(len(argv)).encode(),
                        *(os.fsencode(a) for a in argv), *(k + b"=" + v for k, v in env.items())])


def _parse_request(body: bytes) -> tuple[str, list[str], dict[bytes, bytes]]:
    """The inverse of :func:`_request`; a ValueError for anything else."""
    parts = body.split(b"\0")
    n = int(parts[1]) if len(parts) > 1 and parts[1].isdigit() else -1
    if n < 1 or len(parts) < 2 + n or any(b"=" not in e for e in parts[2 + n:]):
        raise ValueError("not a job's request")
    env = dict(e.split(b"=", 1) for e in parts[2 + n:])
    return os.fsdecode(parts[0]), [os.fsdecode(a) for a in parts[2:2 + n]], env


def _receive(conn, n: int) -> bytes | None:
    data = b""
    while len(data) < n:
        chunk = conn.recv(n - len(data))
        if not chunk:
            return None
        data += chunk
    return data


# --- the server ----------------------------------------------------------------------------

# what a stage job needs, imported once by the server: python-flint, the command line and the
# modules of the served stages. Modules of other stages (sympy, pandas, matplotlib) are never
# imported here, so that a child's address space (the job's memory limit) is what the job's
# own process would have.
PRELOAD = ("flint", "rpr3alg.workflow.cli")     # the stage modules: cli.warm


def serve(path: str, parent: int, stages: tuple[str, ...] = SERVED) -> None:
    """Listen at ``path`` and run each job of ``stages`` that connects in a forked child (a job
    of another command runs by itself), until the process ``parent`` (the Snakemake that started
    the server) is gone or SIGTERM comes. A request that fails (cut short, garbage, a fork
    refused) concerns its job alone."""
    import gc
    import importlib
    import selectors
    import signal
    import socket
    import time

    for name in PRELOAD:
        importlib.import_module(name)
    from .cli import main, warm
    from .stages import STAGES
    warm([s for s in stages if s in STAGES])
    die_with_parent = _parent_death_signal()
    gc.freeze()             # the children's collector leaves the preloaded objects (and pages) alone

    # Ctrl-C in a terminal reaches Snakemake and the jobs; the server (a session of its own)
    # is stopped by Snakemake's onerror, or sees its parent gone
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind(path + ".tmp")
    listener.listen(64)
    os.rename(path + ".tmp", path)              # ready: jobs connect from now on
    wake_r, wake_w = socket.socketpair()        # SIGCHLD wakes the loop up
    wake_r.setblocking(False)
    wake_w.setblocking(False)
    signal.set_wakeup_fd(wake_w.fileno(), warn_on_full_buffer=False)
    signal.signal(signal.SIGCHLD, lambda *_: None)
    stopping = []
    signal.signal(signal.SIGTERM, lambda *_: stopping.append(True))
    sel = selectors.DefaultSelector()
    sel.register(listener, selectors.EVENT_READ)
    sel.register(wake_r, selectors.EVENT_READ)
    jobs: dict[int, socket.socket | None] = {}  # child pid -> its job's connection (None: gone)
    # child pid -> (its deadline, its job's standard error, what to write there at the
    # deadline): the server keeps the runtime limits, so that no child forks a watchdog
    deadlines: dict[int, tuple[float, int, bytes]] = {}
    server = os.getpid()

    try:
        while not stopping and os.getppid() == parent:
            now = time.monotonic()
            wait = min([1.0] + [max(0.0, t - now) for t, _fd, _msg in deadlines.values()])
            for key, _ in sel.select(timeout=wait):
                if key.fileobj is listener:
                    try:
                        conn, _addr = listener.accept()
                    except OSError as exc:      # out of descriptors: the job waits, retried
                        print(f"rpr3alg job server: accept failed: {exc}", file=sys.stderr)
                        continue
                    others = [listener, wake_r, wake_w, *(c for c in jobs.values() if c)]
                    started = _start(conn, main, stages, others, server, die_with_parent)
                    if started is not None:
                        pid, deadline = started
                        jobs[pid] = conn
                        sel.register(conn, selectors.EVENT_READ, pid)
                        if deadline is not None:
                            deadlines[pid] = deadline
                elif key.fileobj is wake_r:
                    try:
                        while wake_r.recv(512):
                            pass
                    except BlockingIOError:
                        pass
                else:                           # the job hung up (killed): kill its child
                    sel.unregister(key.fileobj)
                    key.fileobj.close()
                    jobs[key.data] = None
                    _kill(key.data)
            now = time.monotonic()
            for pid, (t, fd, message) in list(deadlines.items()):
                if now >= t and jobs.get(pid) is not None:     # overdue: as a watchdog does
                    try:
                        os.write(fd, message)
                    except OSError:
                        pass
                    _kill(pid)
                    deadlines[pid] = (float("inf"), fd, message)
            _reap(jobs, sel, deadlines)
    finally:
        for pid in list(jobs):
            _kill(pid)
        if os.path.exists(path):
            os.unlink(path)
        try:
            os.rmdir(os.path.dirname(path))     # its private folder (start() made it)
        except OSError:
            pass


def _parent_death_signal():
    """A function that makes the calling process receive SIGKILL when its parent dies (Linux's
    ``prctl(PR_SET_PDEATHSIG)``), or None where there is none: a child is then still killed when
    its job hangs up, but not when the server itself is killed."""
    try:
        import ctypes
        import signal
        prctl = ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None
    return lambda: prctl(1, signal.SIGKILL) == 0       # PR_SET_PDEATHSIG = 1


class _NotServed(Exception):
    """A request for a command the server does not run (not one of its stages)."""


def _start(conn, main, stages: tuple[str, ...], others: list, server: int, die_with_parent):
    """Read a job's request from ``conn`` and fork its child if it runs one of ``stages``: the
    child's pid and its deadline (None without a runtime limit), or None (the connection
    answered or closed) for a job that runs by itself or a request that fails."""
    import socket
    import time

    from .cli import command_resources
    from .resources import runtime_message
    fds: list[int] = []
    try:
        conn.settimeout(2.0)                # a stalled client must not stop the server
        head, fds, _flags, _addr = socket.recv_fds(conn, _HEADER.size, 3)
        size = _HEADER.unpack(head)[0] if len(head) == _HEADER.size else 0
        if not 0 < size <= 1 << 24 or len(fds) != 3:
            raise ValueError("not a job's request")
        body = _receive(conn, size)
        if body is None:
            raise ValueError("a request cut short")
        request = _parse_request(body)
        conn.settimeout(None)
        stage, mb, runtime = command_resources(request[1])
        if stage not in stages:
            raise _NotServed(stage)
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
    except _NotServed:                      # a long stage: its own process (its benchmark)
        _answer(conn, RUN_HERE)
        pid = None
    except OSError as exc:                  # a fork refused, a request that timed out
        print(f"rpr3alg job server: a job runs by itself ({exc})", file=sys.stderr)
        _answer(conn, RUN_HERE)
        pid = None
    except ValueError as exc:               # garbage: not a job of this workflow
        print(f"rpr3alg job server: a request refused ({exc})", file=sys.stderr)
        conn.close()
        pid = None
    if pid == 0:
        _child(request, (stage, mb, runtime), fds, main, [conn, *others], server,
               die_with_parent)
    deadline = None
    if pid is not None and runtime is not None:
        deadline = (time.monotonic() + runtime * 60, os.dup(fds[2]),
                    runtime_message(stage, runtime).encode())
    for fd in fds:
        os.close(fd)
    return None if pid is None else (pid, deadline)


def _answer(conn, code: int) -> None:
    try:
        conn.settimeout(5.0)
        conn.sendall(_STATUS.pack(code))
    except OSError:
        pass
    conn.close()


def _child(request: tuple[str, list[str], dict[bytes, bytes]],
           command: tuple[str, int | None, float | None], fds: list[int], main,
           sockets: list, server: int, die_with_parent) -> None:
    """The job, in the forked child: the job's streams, folder and environment, then the stage
    as ``python -m rpr3alg`` runs it (``command``: its stage and limits as the server read them);
    never returns."""
    import signal

    from . import resources
    code = 1
    # said without allocating if the job fails at its memory cap (then even a traceback may not
    # print): the stage and the limit from the command, as cli.main would say them
    cwd, argv, env = request
    stage, mb, runtime = command
    at_cap = (f"rpr3alg {stage}: error: {resources.memory_error(stage, mb)}\n".encode()
              if mb is not None else None)
    try:
        if die_with_parent is not None and not (die_with_parent() and os.getppid() == server):
            os._exit(1)                         # the server died before the child was set up
        signal.set_wakeup_fd(-1)
        for sig in (signal.SIGCHLD, signal.SIGTERM):
            signal.signal(sig, signal.SIG_DFL)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        for s in sockets:                       # the server's: the job must not keep them open
            s.close()
        for i, fd in enumerate(fds):
            os.dup2(fd, i)
            os.close(fd)
        os.chdir(cwd)
        os.environb.clear()
        os.environb.update(env)
        _environment_read()
        sys.argv = ["python -m rpr3alg", *argv]
        try:
            # the server keeps the deadline it read; without one, the child's own watchdog
            # keeps any runtime the whole parser finds, as without the server (a command not
            # in the rules' form is not served at all: its stage is not read)
            code = main(argv, where=f" in the job server's child {os.getpid()}",
                        watchdog=runtime is None)
        except SystemExit as exc:               # argparse's errors, as the command exits
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
            if not isinstance(exc.code, (int, type(None))):
                print(exc.code, file=sys.stderr)
    except KeyboardInterrupt:
        code = 130
    except BaseException:                       # noqa: BLE001 - the job's traceback, its log
        try:
            capped = at_cap is not None and resources.at_memory_cap()
        except BaseException:                   # noqa: BLE001 - out of memory even for this
            capped = at_cap is not None
        if capped:
            os.write(2, at_cap)
            code = 2
        else:
            try:
                import traceback
                traceback.print_exc()
            finally:
                code = 1
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        except BaseException:                   # noqa: BLE001 - as Python exits on a failed flush
            code = 120
        os._exit(code if isinstance(code, int) else 1)


def _environment_read() -> None:
    """What Python and its modules read from the environment once and cached, read again from
    the job's: the temporary folder (Snakemake's per job) and the time zone."""
    import time
    if "tempfile" in sys.modules:
        sys.modules["tempfile"].tempdir = None
    time.tzset()


def _kill(pid: int) -> None:
    import signal
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def _reap(jobs: dict, sel, deadlines: dict) -> None:
    """Send each ended child's status to its job."""
    while jobs:
        try:
            pid, status = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            return
        if pid == 0:
            return
        if pid in deadlines:
            os.close(deadlines.pop(pid)[1])
        if pid not in jobs:
            continue
        conn = jobs.pop(pid)
        if conn is None:                        # its job hung up: no one to tell
            continue
        sel.unregister(conn)
        try:
            conn.sendall(_STATUS.pack(os.waitstatus_to_exitcode(status)))
        except OSError:
            pass
        conn.close()


# --- starting and stopping it (Snakemake's onstart / onsuccess / onerror) ---------------------

_started: list = []


def start(cwd, pythonpath, log, wait_s: float = 30.0,
          stages: tuple[str, ...] = SERVED) -> str | None:
    """Start a server for this process that runs the jobs of ``stages``, importing the package
    as the jobs do (from their working folder ``cwd``, with ``pythonpath`` first on the path),
    its own messages to ``log``: its socket's path (in a new private folder) once it listens,
    or None (the jobs then run their stages themselves) when it did not start within ``wait_s``
    seconds. With ``wait_s = 0`` the path comes at once: the jobs that start before the server
    listens (its imports take a tenth of a second) run their stages themselves."""
    import shutil
    import subprocess
    import tempfile
    import time
    folder = tempfile.mkdtemp(prefix="rpr3alg-jobs-")          # mode 0700: this user's alone
    path = os.path.join(folder, "s")
    if len(path) + 4 > MAX_PATH:
        shutil.rmtree(folder, ignore_errors=True)
        folder = tempfile.mkdtemp(prefix="rpr3alg-jobs-", dir="/tmp")
        path = os.path.join(folder, "s")
    env = dict(os.environ)
    env.pop(ENV, None)
    env["PYTHONPATH"] = os.pathsep.join(
        [str(pythonpath)] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    with open(log, "ab") as out:
        proc = subprocess.Popen([sys.executable, "-m", "rpr3alg.workflow.jobserver", path,
                                 str(os.getpid()), *stages], cwd=cwd, env=env,
                                stdin=subprocess.DEVNULL, stdout=out, stderr=out,
                                start_new_session=True)
    _started.append((proc, folder, log))
    if wait_s <= 0:
        return path
    deadline = time.monotonic() + wait_s
    while time.monotonic() < deadline:
        if os.path.exists(path):
            return path
        if proc.poll() is not None:
            break
        time.sleep(0.01)
    stop()
    return None


def stop() -> None:
    """Stop the servers :func:`start` started (their running children are killed)."""
    import shutil
    while _started:
        proc, folder, log = _started.pop()
        if proc.poll() not in (None, 0):
            print(f"rpr3alg: the job server had stopped (exit status {proc.returncode}; see its "
                  f"log, {log}): the jobs ran their stages themselves", file=sys.stderr)
        if proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout=10)
            except Exception:                   # noqa: BLE001 - never keep Snakemake waiting
                proc.kill()
                proc.wait()
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    serve(sys.argv[1], int(sys.argv[2]), tuple(sys.argv[3:]) or SERVED)
