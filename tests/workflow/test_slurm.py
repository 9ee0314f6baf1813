"""The workflow on a real (one-node) SLURM cluster through snakemake-executor-plugin-slurm.

The test starts the cluster of scripts/slurm_cluster.sh (slurmctld and slurmd on localhost),
runs a small study locally and with ``--profile profiles/slurm``, checks that both give the
same artifacts byte for byte, and stops the cluster even when the run fails. One test function
only: there is one cluster per machine (its state folder and ports are fixed).
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest

from ..helpers import ROOT, workflow_artifacts

pytestmark = [pytest.mark.slurm, pytest.mark.slow]

SCRIPT = ROOT / "scripts" / "slurm_cluster.sh"
BINARIES = ("slurmctld", "slurmd", "munged", "sinfo", "sbatch", "squeue")


def _script(*args: str, timeout: float = 300, **env: str) -> subprocess.CompletedProcess:
    e = dict(os.environ)
    e.update(env)
    return subprocess.run(["bash", str(SCRIPT), *args], env=e, capture_output=True, text=True,
                          timeout=timeout)


def _installed() -> bool:
    return all(shutil.which(b) for b in BINARIES)


@pytest.fixture(scope="module")
def cluster():
    if not _installed():
        if os.geteuid() != 0 or not shutil.which("apt-get"):
            pytest.skip("slurm-wlm/munge are not installed and cannot be installed here "
                        "(needs root and apt-get): run scripts/slurm_cluster.sh install")
        p = _script("install", timeout=900)
        assert p.returncode == 0, p.stdout + p.stderr
    if os.geteuid() != 0:
        pytest.skip("the one-node cluster needs root (slurmd starts the jobs)")
    pytest.importorskip("snakemake_executor_plugin_slurm",
                        reason="pip install -e '.[slurm]' for the executor plugin")
    try:
        p = _script("start", timeout=120)
        assert p.returncode == 0, p.stdout + p.stderr
        yield
    finally:
        stop = _script("stop", timeout=120)
        assert stop.returncode == 0, stop.stdout + stop.stderr


def test_slurm_run_gives_the_artifacts_of_a_local_run(cluster, tmp_path):
    p = _script("study", str(tmp_path), timeout=600, PYTHON=sys.executable)
    assert p.returncode == 0, p.stdout + p.stderr + "\n" + (
        (tmp_path / "slurm.log").read_text() if (tmp_path / "slurm.log").exists() else "")
    assert "IDENTICAL" in p.stdout
    local = workflow_artifacts(tmp_path / "local")
    slurm = workflow_artifacts(tmp_path / "slurm")
    assert "results/paper/rho1_17/cusps.csv" in local and len(local) > 10
    assert local == slurm
    # the jobs really ran as SLURM jobs: the plugin kept their SLURM logs
    slurm_logs = tmp_path / "slurm" / ".snakemake" / "slurm_logs"
    for rule in ("derive", "resultant", "factor", "roots", "backsub", "cusps", "figures"):
        assert list((slurm_logs / f"rule_{rule}").rglob("*.log")), rule
    assert not (tmp_path / "local" / ".snakemake" / "slurm_logs").exists()
