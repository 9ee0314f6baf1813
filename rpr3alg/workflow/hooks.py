"""What the Snakefile's ``onstart``, ``onsuccess`` and ``onerror`` do (``rules/common.smk``).

- At the start of a run: the package's bytecode is written once, before the first job (every
  job imports the package anew, and containers often set ``PYTHONDONTWRITEBYTECODE``); the job
  server is started for a local run (:mod:`rpr3alg.workflow.jobserver`).
- At its end: the job server is stopped, and the scheduler's pending wake-ups are cancelled.
  Snakemake's job rate limiter (``--max-jobs-per-timespan``, 100 jobs a second by default)
  starts a ``threading.Timer`` of one timespan at every scheduling step, and Python waits for
  these threads before it exits: up to a second after the last job of every run (1.2 s of a
  10.6 s run of 100 jobs, measured). Once ``onsuccess``/``onerror`` runs, no scheduling step is
  left for them to wake.
"""
from __future__ import annotations

import os
import threading
from pathlib import Path

from . import jobserver
from .provenance import compile_package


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
    cancelled = 0
    for timer in threading.enumerate():
        # only the scheduler's (JobScheduler._schedule_reevalutation): its own lambda
        if isinstance(timer, threading.Timer) and getattr(
                timer.function, "__qualname__", "").startswith("JobScheduler."):
            timer.cancel()
            cancelled += 1
    return cancelled
