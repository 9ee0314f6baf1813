"""Command line: ``rpr3alg <stage> ...`` runs one stage (the Snakemake rules call these, as
``python -m rpr3alg``), ``rpr3alg inspect PATH`` summarises any artifact, ``rpr3alg verify
FOLDER`` checks every artifact under a folder against its sidecar, ``rpr3alg check-config
FILE...`` checks config files as a run would, ``rpr3alg --version`` prints the version.

The stage commands are generated from the stage registry (:mod:`rpr3alg.workflow.stages`): one
option per input, parameter and output, named as the keyword of the stage's ``run()``
(``--config-regions`` for ``config_regions``), which receives them converted.
"""
from __future__ import annotations

import argparse
import errno
import functools
import os
import signal
import sys
import time
from collections.abc import Iterable

from .. import __version__
from ..core.artifacts import job_parameters, use_version_reader, versions, write_error
from ..core.errors import ConfigError, Rpr3algError
from . import resources
from .stages import STAGES, check_stage_inputs, is_many, stage_runner
from .startup import installed_version

# the stage commands read the installed versions their sidecars record the quick way
use_version_reader(installed_version)

TOOLS = ("inspect", "verify", "check-config")   # commands that are not stages of the workflow


def _flag(name: str) -> str:
    return "--" + name.replace("_", "-")


def command_resources(argv: list[str]) -> tuple[str | None, int | None, float | None]:
    """A command line as the rules write it, ``--mem-mb N --runtime M <command> ...``: the
    command word (None if there is none after those options) and the two limits (None where
    not given in that form, or not numbers; the whole parser then reads them)."""
    k, given = 0, {}
    while k + 1 < len(argv) and argv[k] in ("--mem-mb", "--runtime"):
        given[argv[k]] = argv[k + 1]
        k += 2
    mb = given.get("--mem-mb")
    try:
        runtime = float(given["--runtime"]) if "--runtime" in given else None
    except ValueError:
        runtime = None
    return (argv[k] if k < len(argv) and argv[k] not in ("--mem-mb", "--runtime") else None,
            int(mb) if mb is not None and mb.isdigit() else None, runtime)


def command_of(argv: list[str]) -> str | None:
    """The command of a plain command line (:func:`command_resources`); None for any other (help,
    ``--mem-mb=N``, an abbreviated option, an unknown command), which the whole parser reads."""
    word = command_resources(argv)[0]
    return word if word in STAGES or word in TOOLS else None


@functools.lru_cache(maxsize=None)   # built once a process (argparse's formatters, gettext)
def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The command line; ``only``: the one command to read (:func:`command_of`), the others'
    parsers left out (a parser for each of 25 stages is 7 ms of every job's start). Usage and
    messages read the same either way."""
    ap = argparse.ArgumentParser(prog="rpr3alg", description=__doc__.split("\n\n")[0])
    ap.add_argument("--version", action="version", version=f"rpr3alg {__version__}")
    ap.add_argument("--mem-mb", type=int, help="memory the job declares (MB): a hard limit")
    ap.add_argument("--runtime", type=float, help="runtime the job declares (minutes): the "
                    "job is stopped after it")
    # with one command added, the usage still names them all, as argparse would
    sub = ap.add_subparsers(dest="stage", required=True, **(
        {} if only is None else {"metavar": "{" + ",".join([*STAGES, "check-config", "inspect",
                                                            "verify"]) + "}"}))
    for name, st in STAGES.items():
        if only is not None and name != only:
            continue
        p = sub.add_parser(name, help=st.help, description=st.help)
        for arg in st.inputs:
            p.add_argument(_flag(arg), dest=arg, required=True, nargs="+" if is_many(name, arg)
                           else None, help=f"input: {st.inputs[arg][1]} of stage "
                           f"{st.inputs[arg][0]}")
        for arg, par in st.params.items():
            p.add_argument(_flag(arg), dest=arg, required=True, nargs="+" if par.many else None,
                           help=par.help)
        for arg in st.outputs:
            p.add_argument(_flag(arg), dest=arg, required=True, help=f"output: {st.outputs[arg]}")

    if only in (None, "check-config"):
        p = sub.add_parser("check-config", help="check config files as a run would, naming the "
                           "file, the line and the key at fault")
        p.add_argument("files", nargs="*", help="the files given to --configfile")
        p.add_argument("--workflow-config", default="config/config.yaml",
                       help="the workflow's own config, read first (default: %(default)s)")
    if only in (None, "inspect"):
        p = sub.add_parser("inspect", help="print a short summary of an artifact")
        p.add_argument("path")
    if only in (None, "verify"):
        p = sub.add_parser("verify", help="check every artifact under a folder against its "
                           "sidecar (checksums, parameters, the geometry record); exit status 2 "
                           "on the first it cannot vouch for")
        p.add_argument("path", nargs="?", default="results",
                       help="a results folder (default: %(default)s) or one artifact")
    return ap


def warm(stages: Iterable[str]) -> None:
    """Do once what every job of ``stages`` does first: import the stage's module, build its
    parser, read the package versions its sidecar records. The job server does this before it
    forks the jobs' children (25 ms of each small job)."""
    for stage in stages:
        build_parser(stage)
        stage_runner(stage)
    versions()


def stage_arguments(args: argparse.Namespace) -> dict:
    """The keyword arguments of the stage's ``run()``: parameters converted (the values first,
    so that a wrong rho1 is said as such), then every input checked against the sidecar that
    made it, its checksum and the job's parameters (geometry, rho1, route) it records
    (:func:`rpr3alg.workflow.stages.check_stage_inputs`)."""
    st = STAGES[args.stage]
    kw = {}
    for arg, par in st.params.items():
        raw = getattr(args, arg)
        try:
            kw[arg] = [par.convert(x) for x in raw] if par.many else par.convert(raw)
        except ValueError as exc:
            raise ConfigError(arg, raw, f"is not a valid value ({exc})") from None
    job = job_parameters(kw)
    kw.update({arg: getattr(args, arg) for arg in st.inputs})
    check_stage_inputs(args.stage, kw, job)
    kw.update({arg: getattr(args, arg) for arg in st.outputs})
    return kw


def run(args: argparse.Namespace) -> object:
    """Run the command ``args.stage``; its result is printed to the log."""
    if args.stage == "check-config":
        from .config import check_config_files
        st = check_config_files(args.files, args.workflow_config)
        print(f"config OK: {len(st.geometries)} geometr{'y' if len(st.geometries) == 1 else 'ies'}"
              f" ({', '.join(sorted(st.geometries))}), {len(st.slices)} slice(s), "
              f"{len(st.sweeps)} sweep(s), {len(st.completeness)} completeness range(s), "
              f"{len(st.trajectories)} trajectory(ies), "
              f"{len(st.panels)} panel(s), route {st.route}, {st.precision_digits} digits")
        return None
    if args.stage == "inspect":
        from .inspection import summary
        print(summary(args.path))
        return None
    if args.stage == "verify":
        from .inspection import verify
        print(verify(args.path))
        return None
    return stage_runner(args.stage)(**stage_arguments(args))


# errors only a write meets: a full disk, a quota, a file-size limit, a read-only file system
_WRITE_ERRNOS = (errno.ENOSPC, errno.EDQUOT, errno.EFBIG, errno.EROFS)


def main(argv: list[str] | None = None, where: str = "", watchdog: bool = True) -> int:
    """``python -m rpr3alg``: the command ``argv``, its exit status; ``where`` tells the log
    where it runs (the job server's child); ``watchdog=False`` leaves the runtime limit to the
    caller (the job server keeps its children's deadlines itself). Output to a reader that went
    away (``inspect curves.csv | head -1``) ends the command quietly, as Unix tools end."""
    try:
        return _main(argv, where, watchdog)
    except BrokenPipeError:
        return _broken_pipe()


def _broken_pipe() -> int:
    """The exit of a command whose output pipe was closed: no traceback, and none from Python's
    final flush of the standard streams (pointed at /dev/null); the status of a command ended
    by SIGPIPE, 128 + 13, as the shell reports ``grep ... | head -1``."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    for stream in (sys.stdout, sys.stderr):
        try:
            os.dup2(devnull, stream.fileno())
        except (OSError, ValueError, AttributeError):
            pass
    os.close(devnull)
    return 128 + signal.SIGPIPE


def _main(argv: list[str] | None, where: str, watchdog: bool) -> int:
    argv = sys.argv[1:] if argv is None else argv
    args = build_parser(command_of(argv)).parse_args(argv)
    t0 = time.perf_counter()
    use_watchdog, watchdog = watchdog, None
    quiet = args.stage in TOOLS
    if not quiet:
        declared = ", ".join(x for x in (f"{args.mem_mb} MB" if args.mem_mb else "",
                                         f"{args.runtime:g} min" if args.runtime else "") if x)
        print(f"rpr3alg {args.stage}: started{where}" +
              (f" (limits: {declared})" if declared else ""),
              file=sys.stderr, flush=True)
    try:
        if args.runtime and use_watchdog:
            watchdog = resources.start_watchdog(args.stage, args.runtime)
        if args.mem_mb:
            resources.limit_memory(args.mem_mb)
        try:
            result = run(args)
            sys.stdout.flush()          # a closed pipe is met here, not at the exit
        except MemoryError:
            raise resources.memory_error(args.stage, args.mem_mb) from None
        except BrokenPipeError:
            raise
        except OSError as exc:
            # a write outside the artifact writer (a folder made by a stage): said as it says it
            if exc.errno in _WRITE_ERRNOS:
                raise write_error(exc, exc.filename or f"an output of {args.stage}") from None
            raise
        except Exception:
            # a C extension out of memory may fail without a MemoryError (SystemError, say):
            # at the address-space cap, that is the limit too
            if args.mem_mb and resources.at_memory_cap():
                raise resources.memory_error(args.stage, args.mem_mb) from None
            raise
    except Rpr3algError as exc:
        print(f"rpr3alg {args.stage}: error: {exc}", file=sys.stderr)
        return 2
    finally:
        resources.stop_watchdog(watchdog)
    if not quiet:
        print(f"rpr3alg {args.stage}: done in {time.perf_counter() - t0:.2f} s (peak memory "
              f"{resources.peak_memory_mb():.0f} MB): {result}", file=sys.stderr, flush=True)
    return 0
