"""The stage command line: the parser of the one command named reads as the whole one."""
import argparse

import pytest

from rpr3alg.workflow.cli import build_parser, command_of

RESULTANT = ["--mem-mb", "1000", "--runtime", "10", "resultant", "--F1", "F1.poly", "--E1",
             "E1.poly", "--J", "J.poly", "--K", "K.poly", "--rho1", "14.98", "--method", "paper",
             "--poly", "r.poly", "--sidecar", "r.json"]


def test_command_of_a_plain_command_line():
    assert command_of(RESULTANT) == "resultant"
    assert command_of(["inspect", "x.poly"]) == "inspect"
    for other in (["--help"], [], ["bogus"], ["--mem-mb=1000", "resultant"],
                  ["--mem", "1000", "resultant"]):
        assert command_of(other) is None


def test_the_parser_of_one_command_reads_as_the_whole():
    assert build_parser("resultant").parse_args(RESULTANT) == build_parser().parse_args(RESULTANT)
    assert build_parser("resultant").format_usage() == build_parser().format_usage()


@pytest.mark.parametrize("argv", [RESULTANT[:6], ["--mem-mb", "x"] + RESULTANT[2:]])
def test_errors_read_the_same(argv, capsys):
    messages = []
    for parser in (build_parser(command_of(argv)), build_parser()):
        with pytest.raises(SystemExit):
            parser.parse_args(argv)
        messages.append(capsys.readouterr().err)
    assert messages[0] == messages[1] and "error:" in messages[0]
    assert isinstance(build_parser(), argparse.ArgumentParser)


def _closed_pipe_run(argv, stream, cwd):
    """``python -m rpr3alg argv`` with ``stream`` (stdout or stderr) a pipe whose reader has
    gone (``| head -1`` after its line): the exit status and the other stream."""
    import os
    import subprocess
    import sys
    r, w = os.pipe()
    os.close(r)
    other = "stderr" if stream == "stdout" else "stdout"
    try:
        p = subprocess.run([sys.executable, "-m", "rpr3alg", *argv], cwd=cwd, text=True,
                           **{stream: w, other: subprocess.PIPE}, timeout=120)
    finally:
        os.close(w)
    return p.returncode, getattr(p, other)


@pytest.mark.parametrize("command, stream", [("inspect", "stdout"), ("verify", "stdout"),
                                             ("check-config", "stdout"), ("resultant", "stderr")])
def test_a_closed_output_pipe_ends_every_command_quietly(tmp_path, command, stream):
    """``rpr3alg inspect curves.csv | head -1`` ended in a ``BrokenPipeError``
    traceback. Every command (the tools and the stages, whose log is standard error) stops
    quietly with the status of a command ended by SIGPIPE, as Unix tools do."""
    from rpr3alg.core.artifacts import write_atomic, write_sidecar

    from ..helpers import ROOT
    table = tmp_path / "curves.csv"
    write_atomic(table, "branch,point\n" + "".join(f"1,{k}\n" for k in range(5000)))
    write_sidecar(tmp_path / "curves.json", "curves", {}, outputs=[table])
    argv = {"inspect": ["inspect", str(table)], "verify": ["verify", str(tmp_path)],
            "check-config": ["check-config"], "resultant": RESULTANT}[command]
    status, other = _closed_pipe_run(argv, stream, ROOT if command == "check-config" else tmp_path)
    assert status == 141 and other == "", other


def test_version_and_usage_name_the_installed_command():
    import subprocess
    import sys
    import tomllib

    from ..helpers import ROOT
    declared = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    p = subprocess.run([sys.executable, "-m", "rpr3alg", "--version"], capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 0 and p.stdout.strip() == f"rpr3alg {declared}", p.stdout + p.stderr
    assert build_parser().format_usage().startswith("usage: rpr3alg ")


def test_the_library_and_the_commands_need_no_snakemake():
    """``pip install rpr3alg`` (no workflow extra) gives the notebook API and the stage
    commands: nothing of them imports Snakemake (an import of it fails here)."""
    import subprocess
    import sys
    code = ("import sys; sys.modules['snakemake'] = None\n"
            "import rpr3alg, rpr3alg.notebook, rpr3alg.workflow.cli, rpr3alg.steps.pipeline\n"
            "from rpr3alg.workflow.cli import build_parser\n"
            "assert rpr3alg.Manipulator is rpr3alg.notebook.Manipulator\n"
            "assert build_parser().parse_args(['inspect', 'x.csv']).stage == 'inspect'\n")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
