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
