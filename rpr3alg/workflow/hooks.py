"""What the Snakefile's ``onstart``, ``onsuccess`` and ``onerror`` do (``rules/common.smk``).

- At the start of a run: the package's bytecode is written once, before the first job (every
  job imports the package anew, and containers often set ``PYTHONDONTWRITEBYTECODE``); the job
  server is started for a local run (:mod:`rpr3alg.workflow.jobserver`).
- At its end: the job server is stopped, and the scheduler's pending wake-ups are cancelled
  (:func:`rpr3alg.workflow.startup.cancel_scheduler_wakeups`).
"""
from __future__ import annotations

import os
from pathlib import Path

from . import jobserver
from .provenance import compile_package
from .startup import cancel_scheduler_wakeups


def run_started(basedir: Path, job_server: bool) -> None:
    """``onstart``: the bytecode, and the job server if ``job_server`` (a local run whose jobs
    run this Python); its socket reaches the jobs in the environment."""
    compile_package()
    if job_server:
        log = Path(".snakemake/rpr3alg_job_server.log")
        # not waiting for it: the first jobs run by themselves while it imports
        socket = jobserver.start(Path.cwd(), basedir, log, wait_s=0)
        if socket:
            os.environ[jobserver.ENV] = socket


def run_ended() -> int:
    """``onsuccess`` and ``onerror``: stop the job server and cancel the scheduler's pending
    wake-ups; the number cancelled."""
    jobserver.stop()
    os.environ.pop(jobserver.ENV, None)
    return cancel_scheduler_wakeups()
