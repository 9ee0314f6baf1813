"""A results folder belongs to one geometry; a run's folders must be writable."""
from __future__ import annotations

import pytest

from rpr3alg.core.errors import ConfigError
from rpr3alg.workflow.config import settings
from rpr3alg.workflow.folders import check_results_geometries

from ..helpers import PAPER, ROOT


def _cfg(**kw):
    base = {"geometries": {"paper": dict(PAPER)}, "slices": [{"geometry": "paper", "rho1": "14.98"}]}
    base.update(kw)
    return base


def test_results_of_another_geometry_are_refused(tmp_path):
    from rpr3alg.core.artifacts import write_sidecar
    st = settings(_cfg())
    derive = tmp_path / "paper" / "derive"
    derive.mkdir(parents=True)
    write_sidecar(derive / "derive.json", "derive", {"geometry": st.geometries["paper"].as_text()})
    check_results_geometries(st, tmp_path)                        # the same geometry: fine
    other = settings(_cfg(geometries={"paper": dict(PAPER, d1="17.05")}))
    with pytest.raises(ConfigError) as err:
        check_results_geometries(other, tmp_path)
    assert "d1 = 17.04 there, 17.05 here" in str(err.value) and "another name" in str(err.value)
    (derive / "derive.json").unlink()
    (tmp_path / "paper" / "rho1_17").mkdir()
    (tmp_path / "paper" / "rho1_17" / "roots.json").write_text("{}")
    with pytest.raises(ConfigError, match="no record of their geometry"):
        check_results_geometries(st, tmp_path)



def test_check_config_refuses_a_working_directory_it_cannot_write(tmp_path):
    """In a read-only checkout Snakemake stops with its own PermissionError
    traceback on .snakemake/. check-config says what the run needs to write, and where."""
    import subprocess
    import sys

    from ..helpers import read_only_folder
    work = tmp_path / "checkout"
    work.mkdir()
    argv = [sys.executable, "-m", "rpr3alg", "check-config", "--workflow-config",
            str(ROOT / "config" / "config.yaml")]
    with read_only_folder(work):
        q = subprocess.run(argv, cwd=work, capture_output=True, text=True)
    assert q.returncode == 2 and "Traceback" not in q.stderr, q.stderr
    assert q.stderr.startswith(f"rpr3alg check-config: error: {work}: cannot be written (")
    assert f"a run writes Snakemake's records in {work / '.snakemake'}" in q.stderr
    assert "from a writable copy" in q.stderr and q.stderr.count("\n") == 1
    q = subprocess.run(argv, cwd=work, capture_output=True, text=True)
    assert q.returncode == 0 and q.stdout.startswith("config OK"), q.stderr
