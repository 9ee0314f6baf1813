"""Start-up tricks, kept here and nowhere else: what shortens every job's start, at the price of
knowing how other code works inside. Each has a test that fails when what it relies on changes
(tests/workflow/test_startup.py).

- :func:`installed_version`: a package's version read from its ``.dist-info`` folder, as
  ``importlib.metadata`` reads it in the plain case, without importing ``importlib.metadata``
  (with ``email`` and ``zipfile``, 20 ms of every job's start); the stage commands install it
  (:func:`rpr3alg.core.artifacts.use_version_reader`).
- :func:`cancel_scheduler_wakeups`: at the end of a run, Snakemake's pending scheduler
  wake-ups (its job rate limiter, ``--max-jobs-per-timespan``, starts a ``threading.Timer`` of
  one timespan at every scheduling step from ``JobScheduler._schedule_reevalutation``, and
  Python waits for these threads before it exits: up to a second after the last job of every
  run, 1.2 s of a 10.6 s run of 100 jobs, measured).
"""
from __future__ import annotations

import os
import re
import sys
import threading

_SEPARATORS = re.compile(r"[-_.]+")


def _normalized(name: str) -> str:
    """A distribution name as ``importlib.metadata`` matches it (``python-flint`` and the
    folder ``python_flint-0.9.0.dist-info`` both ``python_flint``)."""
    return _SEPARATORS.sub("-", name).lower().replace("-", "_")


_HEADER_NAME = re.compile(r"[\x21-\x39\x3b-\x7e]+")     # what the email parser takes as one


def _header_version(folder: str) -> str | None:
    """The ``Version:`` of a ``.dist-info`` / ``.egg-info`` folder's METADATA (else PKG-INFO),
    as ``importlib.metadata`` reads it; None when neither file is there or its headers are not
    plain (``importlib.metadata`` decides those)."""
    for name in ("METADATA", "PKG-INFO"):
        try:
            with open(os.path.join(folder, name), encoding="utf-8") as f:
                text = f.read()
        except OSError:
            continue
        if not text:
            continue                           # an empty file counts as missing there too
        lines = text.replace("\r\n", "\n").replace("\r", "\n").split("\n")  # its line ends
        for k, line in enumerate(lines):
            key, sep, value = line.partition(":")
            if not sep or not _HEADER_NAME.fullmatch(key):
                return None                    # the end of the headers, or not a plain one
            if key.lower() == "version":
                if lines[k + 1:k + 2] and lines[k + 1][:1] in (" ", "\t"):
                    return None                # a folded header
                return value.lstrip(" \t")
        return None
    return None


def installed_version(pkg: str) -> str | None:
    """``importlib.metadata.version(pkg)`` in the plain case, without importing
    ``importlib.metadata`` (with ``email`` and ``zipfile``, 20 ms of every job's start): the
    first ``.dist-info`` or ``.egg-info`` folder of ``pkg`` on ``sys.path``, searched as its
    path finder searches (path order, then listing order). None when the case is not plain (a
    zip or an egg on the path, another finder of distributions, no such folder, unusual
    metadata): then ``importlib.metadata`` itself answers."""
    from importlib.machinery import PathFinder
    if [f for f in sys.meta_path if hasattr(f, "find_distributions")] != [PathFinder]:
        return None
    want = _normalized(pkg)
    for entry in sys.path:
        if not isinstance(entry, str):
            return None
        root = entry or "."
        if not os.path.isdir(root) or root.lower().endswith(".egg"):
            if os.path.exists(root):
                return None
            continue                           # a missing path entry holds nothing
        try:
            children = os.listdir(root)
        except OSError:
            return None
        for child in children:
            low = child.lower()
            if (low.endswith((".dist-info", ".egg-info"))
                    and _normalized(low.rpartition(".")[0].partition("-")[0]) == want):
                return _header_version(os.path.join(root, child))
    return None


def cancel_scheduler_wakeups() -> int:
    """Cancel the scheduler's pending wake-ups (once ``onsuccess``/``onerror`` runs, no
    scheduling step is left for them to wake), and only those; the number cancelled."""
    cancelled = 0
    for timer in threading.enumerate():
        # only the scheduler's (JobScheduler._schedule_reevalutation): its own lambda
        if isinstance(timer, threading.Timer) and getattr(
                timer.function, "__qualname__", "").startswith("JobScheduler."):
            timer.cancel()
            cancelled += 1
    return cancelled
