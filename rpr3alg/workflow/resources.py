"""A job stays inside the memory and the time it declares (a rule's ``mem_mb`` and ``runtime``).

A stage started with ``python -m rpr3alg --mem-mb N --runtime M <stage> ...`` (every rule
passes its ``resources``) gets an address-space
limit of ``N`` MB (an allocation beyond it fails: Python raises ``MemoryError``, reported as a
:class:`LimitError`), and a watchdog process that stops it after ``M`` minutes, writing why to the
job's log. A runaway job thus fails fast with a message instead of taking the machine; the
watchdog is a separate process because a long computation inside python-flint does not return to
the interpreter, where a signal handler or a thread would run.
"""
from __future__ import annotations

import os
import resource
import signal
import time

from ..core.errors import LimitError


def limit_memory(mem_mb: int) -> None:
    """Cap the address space of this process at ``mem_mb`` MB (never above the current cap)."""
    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    cap = mem_mb * 1024 * 1024
    if hard != resource.RLIM_INFINITY:
        cap = min(cap, hard)
    resource.setrlimit(resource.RLIMIT_AS, (cap, hard))


def at_memory_cap() -> bool:
    """Whether this process's address space came within reach of its cap (the peak within a
    quarter of the cap, at most 64 MB, below it): a failure there is the memory limit's."""
    soft, _hard = resource.getrlimit(resource.RLIMIT_AS)
    if soft == resource.RLIM_INFINITY:
        return False
    try:
        with open("/proc/self/status") as f:
            peak = next(int(line.split()[1]) * 1024 for line in f if line.startswith("VmPeak:"))
    except (OSError, StopIteration, ValueError, IndexError):
        return False
    return peak >= soft - min(64 << 20, soft // 4)


def peak_memory_mb() -> float:
    """The peak resident memory of this process (MB): what a job's log records, since
    Snakemake's benchmark file samples a job's memory only every 0.5 s (and a job that the job
    server runs in a child is not the process it measures)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024     # KiB on Linux


def start_watchdog(stage: str, runtime_min: float) -> int:
    """Fork a process that kills this one (SIGKILL) once ``runtime_min`` minutes have passed,
    after writing the reason to standard error (the job's log). Returns its pid; it exits by
    itself when this process ends."""
    parent = os.getpid()
    deadline = time.monotonic() + runtime_min * 60
    pid = os.fork()
    if pid:
        return pid
    try:                                    # the watchdog: no imports, nothing but waiting
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        while time.monotonic() < deadline:
            if os.getppid() != parent:      # the job ended (its parent is gone)
                os._exit(0)
            time.sleep(min(1.0, max(0.01, deadline - time.monotonic())))
        os.write(2, runtime_message(stage, runtime_min).encode())
        os.kill(parent, signal.SIGKILL)
    finally:
        os._exit(0)


def runtime_message(stage: str, runtime_min: float) -> str:
    """What the job's log says when the job is stopped at its declared runtime."""
    return (f"rpr3alg {stage}: stopped: the job ran longer than the runtime it declares "
            f"({runtime_min:g} min, the rule's resources.runtime). Give it more (snakemake "
            "--set-resources RULE:runtime=MINUTES) or a smaller problem\n")


def stop_watchdog(pid: int | None) -> None:
    if pid:
        try:
            os.kill(pid, signal.SIGTERM)
            os.waitpid(pid, 0)
        except (ProcessLookupError, ChildProcessError):
            pass


def memory_error(stage: str, mem_mb: int | None) -> LimitError:
    """The error for a ``MemoryError`` under a declared memory limit."""
    if mem_mb is None:
        return LimitError(f"{stage} ran out of memory")
    return LimitError(f"the job needs more memory than it declares ({mem_mb} MB, the rule's "
                      "resources.mem_mb); give it more (snakemake --set-resources "
                      "RULE:mem_mb=MB) or a smaller problem (a coarser raster, fewer slices "
                      "per batch)")

