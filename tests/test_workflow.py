"""Real Snakemake runs of small configs in a temporary copy of the workflow."""
from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from .conftest import DATA, ROOT

pytestmark = pytest.mark.workflow

SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def _workdir(tmp_path: Path) -> Path:
    w = tmp_path / "wf"
    w.mkdir(parents=True)
    for name in ("Snakefile", "rules", "config", "envs", "rpr3alg"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, w / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy(src, w / name)
    return w


def _run(w: Path, *args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    e = dict(os.environ)
    e.update(env or {})
    return subprocess.run(SNAKEMAKE + list(args), cwd=w, env=e, capture_output=True, text=True,
                          timeout=600)


def _write(w: Path, name: str, text: str) -> str:
    (w / name).write_text(text)
    return name


PAPER_LINE = "  paper: {A2x: 15.91, A3x: 0, A3y: 10, d1: 17.04, d2: 16.54, d3: 20.84}\n"


def test_small_config_gives_table_1_and_second_run_has_nothing_to_do(tmp_path):
    w = _workdir(tmp_path)
    cfg = _write(w, "my.yaml", "geometries:\n" + PAPER_LINE +
                 "slices:\n  - {geometry: paper, rho1: 14.980}\n")
    p = _run(w, "--cores", "2", "--configfile", cfg)
    assert p.returncode == 0, p.stderr
    # exactly the slices of my.yaml (the default config's rho1 = 17 is not run)
    assert sorted(d.name for d in (w / "results" / "paper").glob("rho1_*")) == ["rho1_14.98"]
    cusps = pd.read_csv(w / "results/paper/rho1_14.98/cusps.csv")
    table = pd.read_csv(DATA / "paper_table1.csv")
    assert len(cusps) == 6 and list(cusps["multiplicity"]) == [3] * 6
    assert list(cusps["theta1_deg"]) == sorted(cusps["theta1_deg"])
    for row in table.itertuples():
        hit = cusps[(abs(cusps.alpha_deg - row.alpha_deg) <= 0.01)
                    & (abs(cusps.theta1_deg - row.theta1_deg) <= 0.01)
                    & (abs(cusps.rho2 - row.rho2) <= 0.01) & (abs(cusps.rho3 - row.rho3) <= 0.01)]
        assert len(hit) == 1
        assert math.trunc(hit.rho2.iloc[0] * 100) / 100 == row.rho2
    # every stage left its artifact, sidecar, log and benchmark
    d = w / "results/paper/rho1_14.98"
    for name in ("resultant.poly", "resultant.json", "factors.csv", "Q.poly", "roots.csv",
                 "couples.csv", "cusps.csv", "rejected.csv", "cusps.json"):
        assert (d / name).exists(), name
    assert (w / "results/paper/logs/rho1_14.98/cusps.log").read_text().strip()
    assert (w / "results/paper/benchmarks/rho1_14.98/resultant.tsv").exists()
    again = _run(w, "--cores", "2", "--configfile", cfg, "-n")
    assert "Nothing to be done" in again.stdout + again.stderr


def test_bad_config_fails_before_any_job(tmp_path):
    w = _workdir(tmp_path)
    cfg = _write(w, "bad.yaml", "geometries:\n  paper: {A2x: 15.91, A3x: 0, A3y: 10, d1: 17.04,"
                 " d2: 16.54, d3: 40}\nslices:\n  - {geometry: paper, rho1: 14.98}\n")
    p = _run(w, "--cores", "2", "--configfile", cfg)
    assert p.returncode != 0
    assert "geometries.paper.d3" in p.stderr and "triangle inequality" in p.stderr
    assert not (w / "results").exists()


def _artifacts(w: Path) -> dict[str, bytes]:
    out = {}
    for p in sorted((w / "results").rglob("*")):
        rel = p.relative_to(w)
        if p.is_file() and "logs" not in rel.parts and "benchmarks" not in rel.parts:
            out[str(rel)] = p.read_bytes()
    return out


def test_byte_identical_across_hash_seeds_and_cores(tmp_path):
    cfg_text = ("geometries:\n" + PAPER_LINE + "method: kernel\nprecision_digits: 40\n"
                "slices:\n  - {geometry: paper, rho1: 17}\n  - {geometry: paper, rho1: 27}\n")
    runs = []
    for k, (cores, seed) in enumerate((("1", "1"), ("2", "12345"))):
        w = _workdir(tmp_path / f"run{k}")
        cfg = _write(w, "my.yaml", cfg_text)
        p = _run(w, "--cores", cores, "--configfile", cfg, env={"PYTHONHASHSEED": seed})
        assert p.returncode == 0, p.stderr
        runs.append(_artifacts(w))
    assert runs[0].keys() == runs[1].keys() and len(runs[0]) > 10
    assert runs[0] == runs[1]


def test_code_change_reruns_the_stages_it_affects(tmp_path):
    w = _workdir(tmp_path)
    cfg = _write(w, "my.yaml", "geometries:\n" + PAPER_LINE + "method: kernel\n"
                 "precision_digits: 30\nslices:\n  - {geometry: paper, rho1: 17}\n")
    assert _run(w, "--cores", "2", "--configfile", cfg).returncode == 0
    with open(w / "rpr3alg" / "cusps.py", "a") as f:
        f.write("\n# a change\n")
    p = _run(w, "--cores", "1", "--configfile", cfg, "-n")
    stats = (p.stdout + p.stderr).split("Job stats:")[1].split("\n\n")[0]
    jobs = {w[0]: int(w[1]) for w in (line.split() for line in stats.splitlines())
            if len(w) == 2 and w[1].isdigit()}
    assert jobs == {"cusps": 1, "all": 1, "total": 2}
