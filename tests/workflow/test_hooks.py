"""The Snakefile's hooks (rpr3alg/workflow/hooks.py): at the end of a run the scheduler's
pending wake-ups are cancelled (Python would wait for them before it exits), and only those."""
import os
import threading

from rpr3alg.workflow import hooks, jobserver


class JobScheduler:
    """Stands for Snakemake's: its re-evaluation timer's function is a lambda of a method."""

    def __init__(self):
        self.woken = threading.Event()

    def _schedule_reevalutation(self, delay):
        t = threading.Timer(delay, lambda: self.woken.set())
        t.start()
        return t


def test_the_end_of_a_run_cancels_the_schedulers_wakeups_and_only_those():
    scheduler = JobScheduler()
    pending = scheduler._schedule_reevalutation(30)
    other_fired = threading.Event()
    other = threading.Timer(30, other_fired.set)     # not the scheduler's: left alone
    other.start()
    try:
        assert hooks.run_ended() == 1
        pending.join(5)
        assert not pending.is_alive() and not scheduler.woken.is_set()
        assert other.is_alive()
    finally:
        other.cancel()
    assert jobserver.ENV not in os.environ


def test_the_start_of_a_run_without_the_server_starts_none(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv(jobserver.ENV, raising=False)
    started = list(jobserver._started)
    hooks.run_started(tmp_path, job_server=False)
    assert jobserver._started == started and jobserver.ENV not in os.environ
