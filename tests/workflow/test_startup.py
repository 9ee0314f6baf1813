"""The start-up tricks and what they rely on: the quick version reader agrees with
importlib.metadata, and Snakemake's scheduler still makes its wake-ups the way the end of a run
cancels them (this test fails when Snakemake changes that)."""
from __future__ import annotations

import inspect

import pytest



def test_versions_are_those_importlib_metadata_reads():
    from importlib import metadata

    from rpr3alg.workflow.startup import installed_version
    for pkg in ("rpr3alg", "sympy", "python-flint", "Python_Flint", "pandas", "numpy", "pip"):
        assert installed_version(pkg) == metadata.version(pkg)
    assert installed_version("no-such-package-here") is None


@pytest.mark.parametrize("metadata_text, fast", [
    ("Metadata-Version: 2.1\nName: demo-pkg\nVersion: 1.2.3\n\nbody\n", "1.2.3"),
    ("Metadata-Version: 2.1\nName: demo-pkg\nVersion:  4.5 \r\n", "4.5 "),
    ("Metadata-Version: 2.1\nName: demo-pkg\n\nVersion: 9\n", None),          # in the body
    ("Metadata-Version: 2.1\nVersion: 1\n continued\n", None),                # folded
    ("", None),                                                               # empty
])
def test_versions_of_an_unusual_metadata_file(tmp_path, monkeypatch, metadata_text, fast):
    """A distribution's version as importlib.metadata reads it: the quick reader answers the
    plain files, importlib.metadata the others, and both agree."""
    from importlib import metadata

    from rpr3alg.workflow.startup import installed_version
    (tmp_path / "demo_pkg-0.0.dist-info").mkdir()
    (tmp_path / "demo_pkg-0.0.dist-info" / "METADATA").write_text(metadata_text, newline="")
    monkeypatch.syspath_prepend(str(tmp_path))
    assert installed_version("demo-pkg") == fast
    if fast is not None:
        assert metadata.version("demo-pkg") == fast


def test_snakemake_still_schedules_its_wakeups_as_the_end_of_a_run_expects():
    """cancel_scheduler_wakeups knows Snakemake's JobScheduler: its re-evaluation is a
    threading.Timer of a function defined in the class (its qualname starts with
    'JobScheduler.'). If Snakemake renames or rewrites it, this fails (and the end of a run
    would again wait up to a second for the timers)."""
    from snakemake.scheduling.job_scheduler import JobScheduler
    method = JobScheduler._schedule_reevalutation
    source = inspect.getsource(method)
    assert "threading.Timer(" in source and "lambda" in source, source
    assert method.__qualname__.startswith("JobScheduler.")
