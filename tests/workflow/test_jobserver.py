"""The job server (config ``job_server: true``): a stage handed to it gives the same bytes, the
same errors and the same limits as the command run by itself; a job that finds no server runs
its stage itself; a killed job takes its child with it; the server ends with its parent."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from rpr3alg.workflow import jobserver

from ..helpers import PAPER, ROOT, stage_command

GEOMETRY = json.dumps({"name": "paper", **PAPER})


def _server(tmp_path, stages):
    path = jobserver.start(ROOT, ROOT, tmp_path / "server.log", stages=stages)
    assert path and len(path) < jobserver.MAX_PATH
    assert os.stat(os.path.dirname(path)).st_mode & 0o077 == 0       # this user's alone
    proc = jobserver._started[-1][0]
    yield path, proc
    jobserver.stop()
    assert proc.poll() is not None and not os.path.exists(os.path.dirname(path))


@pytest.fixture
def server(tmp_path):
    """A server of this process as a run starts it (the jobs import the package of the
    checkout): it runs the short slice stages."""
    yield from _server(tmp_path, jobserver.SERVED)


@pytest.fixture
def wide_server(tmp_path):
    """A server that also runs derive (a stage that can be given a small memory cap or runtime)
    and inspect (a command that can be made to block)."""
    yield from _server(tmp_path, (*jobserver.SERVED, "derive", "inspect"))


def _command(cwd: Path, argv: list[str], socket: str | None, **kw) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    env.pop(jobserver.ENV, None)
    if socket:
        env[jobserver.ENV] = socket
    return subprocess.Popen(argv, cwd=cwd, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kw)


def _run(cwd: Path, argv: list[str], socket: str | None) -> subprocess.CompletedProcess:
    cwd.mkdir(parents=True, exist_ok=True)
    p = _command(cwd, argv, socket)
    out, err = p.communicate(timeout=300)
    return subprocess.CompletedProcess(argv, p.returncode, out, err)


def _files(folder: Path) -> dict[str, bytes]:
    return {str(f.relative_to(folder)): f.read_bytes() for f in sorted(folder.rglob("*"))
            if f.is_file()}


def _slice_chain(cwd: Path, socket: str | None) -> list[subprocess.CompletedProcess]:
    """derive (sympy; not a served stage of a run) then the resultant at rho1 = 14.98 (served),
    with relative paths so that the sidecars of two folders can be compared; as the rules run
    them (``python -S``)."""
    d = stage_command("derive", "out", geometry=GEOMETRY)
    r = stage_command("resultant", "out", "--mem-mb", "1000", "--runtime", "10",
                      **{n: f"out/{n}.poly" for n in ("F1", "E1", "J", "K")},
                      rho1="14.98", method="paper")
    return [_run(cwd, [c[0], "-S", *c[1:]], socket) for c in (d, r)]


def test_stages_through_the_server_give_the_same_bytes_as_the_commands(tmp_path, server):
    socket, _proc = server
    direct = _slice_chain(tmp_path / "direct", None)
    served = _slice_chain(tmp_path / "served", socket)
    for p, q in zip(direct, served):
        assert p.returncode == 0 and q.returncode == 0, (p.stderr, q.stderr)
        assert "job server" not in p.stderr
        assert p.stdout == q.stdout
        # the log gives the peak memory of the stage's process, either way
        assert [float(x.split("(peak memory ")[1].split()[0]) > 10 for x in (p.stderr, q.stderr)
                ] == [True, True]
    # derive is not served: its job's own process (which its benchmark file measures) ran it
    assert "job server" not in served[0].stderr
    assert "in the job server's child" in served[1].stderr
    a, b = _files(tmp_path / "direct" / "out"), _files(tmp_path / "served" / "out")
    assert len(a) > 8 and a == b
    assert "resultant.poly" in a


def test_errors_and_limits_through_the_server_are_the_commands(tmp_path, wide_server):
    socket, _proc = wide_server
    bad = stage_command("roots", "out", Q="missing.poly", geometry=GEOMETRY, digits="30",
                        method="paper")
    p, q = _run(tmp_path / "a", bad, None), _run(tmp_path / "b", bad, socket)
    assert p.returncode == q.returncode == 2
    assert "input missing.poly is missing" in p.stderr
    assert p.stderr.splitlines()[-1] == q.stderr.splitlines()[-1]
    usage = [sys.executable, "-m", "rpr3alg", "roots", "--digits", "30"]
    p, q = _run(tmp_path / "a", usage, None), _run(tmp_path / "b", usage, socket)
    assert p.returncode == q.returncode == 2 and "the following arguments are required" in q.stderr
    # the child starts from the server's image (python-flint, the stage modules and here
    # sympy): 80 MB is too little for derive
    derive = stage_command("derive", "out", "--mem-mb", "80", geometry=GEOMETRY)
    q = _run(tmp_path / "c", derive, socket)
    assert q.returncode == 2 and "needs more memory than it declares (80 MB" in q.stderr
    assert not (tmp_path / "c" / "out" / "derive.json").exists()
    derive = stage_command("derive", "out", "--runtime", "0.005", geometry=GEOMETRY)
    q = _run(tmp_path / "d", derive, socket)
    assert q.returncode == 128 + signal.SIGKILL           # as a shell reports a killed command
    assert "ran longer than the runtime it declares (0.005 min" in q.stderr
    assert not (tmp_path / "d" / "out" / "derive.json").exists()
    # a command line not in the rules' form (the server cannot read its stage and limits):
    # the job runs by itself, with its own watchdog (killed: as Popen reports it)
    derive = [sys.executable, "-m", "rpr3alg", "--runtime=0.005",
              *stage_command("derive", "out", geometry=GEOMETRY)[3:]]
    q = _run(tmp_path / "e", derive, socket)
    assert q.returncode == -signal.SIGKILL, q.stderr
    assert "ran longer than the runtime it declares (0.005 min" in q.stderr
    assert "job server" not in q.stderr


def test_a_job_finding_no_server_runs_its_stage_itself(tmp_path):
    assert jobserver.forward(str(tmp_path / "none.sock"), ["--help"]) is None
    p = _slice_chain(tmp_path, str(tmp_path / "none.sock"))
    assert [x.returncode for x in p] == [0, 0], p[-1].stderr
    assert "job server" not in p[1].stderr and (tmp_path / "out" / "resultant.poly").exists()


def _children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def _wait(condition, seconds: float = 10.0) -> bool:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.05)
    return False


def test_a_killed_job_takes_its_child_with_it(tmp_path, wide_server):
    socket, proc = wide_server
    fifo = tmp_path / "never_written"
    os.mkfifo(fifo)                     # opening it blocks: a job that does not end by itself
    job = _command(tmp_path, [sys.executable, "-m", "rpr3alg", "inspect", str(fifo)], socket)
    assert _wait(lambda: _children(proc.pid)), "the server started no child"
    child = _children(proc.pid)[0]
    job.kill()
    job.communicate(timeout=30)
    assert _wait(lambda: not Path(f"/proc/{child}").exists()), "the child outlived its job"
    assert proc.poll() is None          # the server goes on serving


def test_a_killed_server_takes_its_children_and_a_bad_request_only_itself(tmp_path,
                                                                         wide_server):
    socket_path, proc = wide_server
    import socket
    for junk in (b"", b"\x00\x00\x00\x05hello", b"\xff" * 64):     # no fds, garbage
        with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as s:
            s.connect(socket_path)
            s.sendall(junk)
    p = _slice_chain(tmp_path / "after", socket_path)
    assert [x.returncode for x in p] == [0, 0] and "job server's child" in p[1].stderr
    fifo = tmp_path / "never_written"
    os.mkfifo(fifo)
    job = _command(tmp_path, [sys.executable, "-m", "rpr3alg", "inspect", str(fifo)],
                   socket_path)
    assert _wait(lambda: _children(proc.pid)), "the server started no child"
    child = _children(proc.pid)[0]
    proc.kill()                         # SIGKILL: no clean-up of its own
    _out, err = job.communicate(timeout=30)
    assert job.returncode == 1 and "the job server ended before the job did" in err
    assert _wait(lambda: not _alive(child)), "the child outlived the server"


def test_the_server_ends_with_the_process_that_started_it(tmp_path):
    code = ("import os, sys\nfrom rpr3alg.workflow import jobserver\n"
            f"path = jobserver.start({str(ROOT)!r}, {str(ROOT)!r}, "
            f"{str(tmp_path / 'server.log')!r})\n"
            "print(jobserver._started[-1][0].pid, path, flush=True)\nos._exit(0)\n")
    p = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                       timeout=120, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert p.returncode == 0, p.stderr
    pid, path = int(p.stdout.split()[0]), p.stdout.split()[1]
    # its parent gone without stopping it (as a killed Snakemake): it stops within seconds
    assert _wait(lambda: not _alive(pid), 15), "the server outlived its parent"
    assert not os.path.exists(os.path.dirname(path))    # its private folder too


def _alive(pid: int) -> bool:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def test_the_request_and_the_commands_limits_read_back():
    env = {b"PATH": b"/usr/bin", b"X": b"a=b", b"EMPTY": b""}
    argv = ["--mem-mb", "1000", "--runtime", "0.5", "roots", "--geometry", '{"a": "1 2"}']
    assert jobserver._parse_request(jobserver._request("/tmp/x y", argv, env)) == (
        "/tmp/x y", argv, env)
    from rpr3alg.workflow.cli import command_resources
    assert command_resources(argv) == ("roots", 1000, 0.5)
    assert command_resources(["inspect", "f"]) == ("inspect", None, None)
    assert command_resources(["--runtime", "x", "derive"]) == ("derive", None, None)
    for junk in (b"", b"cwd", b"cwd\0x\0a", b"cwd\x002\0a", b"cwd\x001\0a\0NOEQUALS"):
        with pytest.raises(ValueError):
            jobserver._parse_request(junk)
