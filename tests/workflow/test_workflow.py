"""Real Snakemake runs of small configs in a temporary copy of the workflow."""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from rpr3alg.workflow.provenance import copy_workflow

from ..helpers import DATA, file_size_limit, workflow_artifacts

pytestmark = pytest.mark.workflow

SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def _workdir(tmp_path: Path) -> Path:
    return copy_workflow(tmp_path / "wf")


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
                 "couples.csv", "cusps.csv", "rejected.csv", "completeness.csv", "cusps.json"):
        assert (d / name).exists(), name
    # complete by proof: every candidate decided, every cusp from Q
    summary = json.loads((d / "cusps.json").read_text())["summary"]
    assert summary["complete"] == "proved" and summary["undecided"] == []
    assert set(cusps["factor"]) == {"Q"}
    assert set(pd.read_csv(d / "completeness.csv")["decided"]) == {"yes"}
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


def _runs_across_seeds_and_cores(tmp_path: Path, cfg_text: str, settings) -> tuple[list, Path]:
    """The workflow on ``cfg_text`` once per ``(cores, PYTHONHASHSEED, *more arguments)`` of
    ``settings``, each in its own folder: the artifacts of each run, and the last run's folder."""
    runs = []
    for k, (cores, seed, *more) in enumerate(settings):
        w = _workdir(tmp_path / f"run{k}")
        cfg = _write(w, "my.yaml", cfg_text)
        p = _run(w, "--cores", cores, "--configfile", cfg, *more, env={"PYTHONHASHSEED": seed})
        assert p.returncode == 0, p.stderr[-3000:]
        runs.append(workflow_artifacts(w))
    return runs, w


def test_byte_identical_across_hash_seeds_and_cores(tmp_path):
    cfg_text = ("geometries:\n" + PAPER_LINE + "method: kernel\nprecision_digits: 40\n"
                "slices:\n  - {geometry: paper, rho1: 17}\n  - {geometry: paper, rho1: 27}\n")
    # the first two runs hand their short stages to the job server (the default); the third
    # runs every job in its own process (--config as a user types it)
    runs, w = _runs_across_seeds_and_cores(tmp_path, cfg_text, (
        ("1", "1"), ("2", "12345"), ("2", "777", "--config", "job_server=false")))
    assert runs[0].keys() == runs[1].keys() and len(runs[0]) > 10
    assert runs[0] == runs[1] == runs[2]
    # with the server, the jobs of the slice chain ran in its children, the longer ones
    # (curves, modes, figures) by themselves; without it, every job by itself. Every log gives
    # its stage's peak memory.
    from rpr3alg.workflow.jobserver import SERVED
    for k, served in ((1, True), (2, False)):
        logs = {p: p.read_text() for p in
                (tmp_path / f"run{k}" / "wf" / "results/paper/logs").glob("rho1_*/*.log")}
        assert len(logs) > 10 and all("peak memory" in t for t in logs.values())
        for p, t in logs.items():
            assert ("in the job server's child" in t) == (served and p.stem in SERVED), p
    # every stage that depends on the route records it
    import json
    for stage in ("resultant", "factors", "roots", "couples", "cusps"):
        doc = json.loads(runs[0][f"results/paper/rho1_17/{stage}.json"])
        assert doc["parameters"]["method"] == "kernel", stage
    # rho1_27's cusps.csv and cusps.json copied into rho1_17, then --forcerun figures:
    # the figures of 17 were redrawn with the cusps of 27. The job refuses them, naming the file
    # and the parameter
    import shutil
    import time
    d17, d27 = w / "results/paper/rho1_17", w / "results/paper/rho1_27"
    for name in ("cusps.csv", "cusps.json"):
        shutil.copy2(d27 / name, d17 / name)
        os.utime(d17 / name, (time.time(), time.time()))   # newer than their inputs
    p = _run(w, "results/paper/rho1_17/joint.png", "--cores", "1", "--configfile", "my.yaml",
             "--forcerun", "figures")
    assert p.returncode != 0
    log = (w / "results/paper/logs/rho1_17/figures.log").read_text()
    assert ("input results/paper/rho1_17/cusps.csv was made for another job: its sidecar "
            "results/paper/rho1_17/cusps.json (stage cusps) records rho1 = 27 where this job has "
            "rho1 = 17") in log, log
    assert "Traceback" not in log and not (d17 / "joint.png").exists()


def test_code_change_reruns_the_stages_it_affects(tmp_path):
    w = _workdir(tmp_path)
    cfg = _write(w, "my.yaml", "geometries:\n" + PAPER_LINE + "method: kernel\n"
                 "precision_digits: 30\nslices:\n  - {geometry: paper, rho1: 17}\n")
    assert _run(w, "--cores", "2", "--configfile", cfg).returncode == 0
    with open(w / "rpr3alg" / "steps" / "cusps.py", "a") as f:
        f.write("\n# a change\n")
    p = _run(w, "--cores", "1", "--configfile", cfg, "-n")
    stats = (p.stdout + p.stderr).split("Job stats:")[1].split("\n\n")[0]
    jobs = {w[0]: int(w[1]) for w in (line.split() for line in stats.splitlines())
            if len(w) == 2 and w[1].isdigit()}
    # cusps reruns, and figures, which reads cusps.csv; derive, resultant, ..., curves and modes
    # do not
    assert jobs == {"cusps": 1, "figures": 1, "all": 1, "total": 3}


def test_killed_run_restarts_and_completes(tmp_path):
    """SIGKILL in the middle of a run (Snakemake cannot clean up: its lock stays, as after a
    power loss), ``--unlock``, then the same command again: it completes, rerunning the jobs left
    incomplete, and every artifact is byte-identical to that of an uninterrupted run."""
    import signal
    import time
    cfg_text = ("geometries:\n" + PAPER_LINE + "method: kernel\nprecision_digits: 30\nslices:\n"
                + "".join(f"  - {{geometry: paper, rho1: {r}}}\n" for r in (2, 17, 31)))
    w = _workdir(tmp_path / "killed")
    cfg = _write(w, "my.yaml", cfg_text)
    proc = subprocess.Popen(SNAKEMAKE + ["--cores", "1", "--configfile", cfg], cwd=w,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    deadline = time.time() + 120
    while time.time() < deadline and not list((w / "results").rglob("resultant.poly")):
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (w / "results/paper/rho1_31/cusps.csv").exists()  # it was stopped midway
    assert _run(w, "--unlock", "--configfile", cfg).returncode == 0
    again = _run(w, "--cores", "2", "--configfile", cfg)
    assert again.returncode == 0, again.stderr
    clean = _workdir(tmp_path / "clean")
    _write(clean, "my.yaml", cfg_text)
    assert _run(clean, "--cores", "2", "--configfile", "my.yaml").returncode == 0
    got = {k: v for k, v in workflow_artifacts(w).items()}
    assert got == workflow_artifacts(clean)


GOOD = {"A2x": "15.91", "A3x": "0", "A3y": "10", "d1": "17.04", "d2": "16.54", "d3": "20.84"}


def _geometry_line(name="paper", **over):
    vals = dict(GOOD, **over)
    return f"  {name}: {{" + ", ".join(f"{k}: {v}" for k, v in vals.items()) + "}\n"


BAD_INPUTS = {
    "non-numeric": ("geometries:\n" + _geometry_line(d1="abc") + "slices: []\n",
                    "geometries.paper.d1", "not a decimal"),
    "nan": ("geometries:\n" + _geometry_line(A2x=".nan") + "slices: []\n",
            "geometries.paper.A2x", "not a decimal"),
    "inf": ("geometries:\n" + _geometry_line(d2=".inf") + "slices: []\n",
            "geometries.paper.d2", "not a decimal"),
    "negative length": ("geometries:\n" + _geometry_line(d2="-16.54") + "slices: []\n",
                        "geometries.paper.d2", "positive length"),
    "zero length": ("geometries:\n" + _geometry_line(d3="0") + "slices: []\n",
                    "geometries.paper.d3", "positive length"),
    "triangle inequality": ("geometries:\n" + _geometry_line(d1="40") + "slices: []\n",
                            "geometries.paper.d1", "triangle inequality"),
    "collinear base": ("geometries:\n" + _geometry_line(A3y="0") + "slices: []\n",
                       "geometries.paper.A3y", "collinear"),
    "coincident base points": ("geometries:\n" + _geometry_line(A2x="0") + "slices: []\n",
                               "geometries.paper.A2x", "coincide"),
    "rho1 zero": ("slices:\n  - {geometry: paper, rho1: 0}\n", "slices[0].rho1", "positive"),
    "rho1 negative": ("slices:\n  - {geometry: paper, rho1: -3}\n", "slices[0].rho1", "positive"),
    "unknown geometry": ("slices:\n  - {geometry: papr, rho1: 3}\n", "slices[0].geometry",
                         "names no geometry"),
    "precision too low": ("precision_digits: 3\n", "precision_digits", "out of range"),
    "precision too high": ("precision_digits: 100000\n", "precision_digits", "out of range"),
    "unknown key": ("rho_1: 3\n", "rho_1", "not a config key"),
    "unknown slice key": ("slices:\n  - {geometry: paper, rho_1: 3}\n", "slices[0].rho_1",
                          "not a slice key"),
    "unknown method": ("method: fastest\n", "method", "one of paper, kernel"),
    "sweep step zero": ("sweeps:\n  - {geometry: paper, rho1: {from: 1, to: 2, step: 0}}\n",
                        "sweeps[0].rho1.step", "must be positive"),
    "sweep step negative": ("sweeps:\n  - {geometry: paper, rho1: {from: 1, to: 2, step: -1}}\n",
                            "sweeps[0].rho1.step", "must be positive"),
    "sweep from above to": ("sweeps:\n  - {geometry: paper, rho1: {from: 3, to: 2, step: 0.1}}\n",
                            "sweeps[0].rho1.from", "must be below to"),
    "conjecture size not a number": ("conjecture: {geometries: many}\n",
                                     "conjecture.geometries", "whole number"),
    "conjecture unknown key": ("conjecture: {pairs: 10}\n", "conjecture.pairs",
                               "not a key of conjecture"),
    "max_cusps unknown geometry": ("max_cusps: {include: [papr]}\n", "max_cusps.include[0]",
                                   "names no geometry"),
    "max_cusps empty range": ("max_cusps: {from: 30, to: 20}\n", "max_cusps.from",
                              "must be below to"),
    "reserved geometry name": ("geometries:\n" + _geometry_line("studies") + "slices: []\n",
                               "geometries.studies", "reserved"),
    # what passed validation and then failed in Snakemake or the file system
    "name Snakemake takes for periodic": ("geometries:\n" + _geometry_line("p" + "a" * 20) +
                                          "slices: []\n", "geometries.p" + "a" * 20,
                                          "repeated 20 times"),
    "name too long for a folder": ("geometries:\n" + _geometry_line("g" * 300) + "slices: []\n",
                                   "geometries." + "g" * 20 + "...(300 characters)",
                                   "give at most 64"),
    "a boolean for a length": ("geometries:\n" + _geometry_line(d1="true") + "slices: []\n",
                               "geometries.paper.d1", "is a boolean, not a number"),
    "a boolean for digits": ("precision_digits: yes\n", "precision_digits", "is a boolean"),
    "resolution not whole": ("modes: {resolution: 20.5}\n", "modes.resolution",
                             "whole number of pixels per side"),
    "a key twice": ("method: kernel\nmethod: paper\n", "bad.yaml", "defines the key 'method' twice"),
    # joint points of the planner
    "connect point outside strokes": ("connect:\n  - {geometry: paper, rho1: 14.98, rho2: 20, "
                                      "rho3: 35, limits: [10, 30]}\n", "connect[0].rho3",
                                      "strictly inside the strokes"),
    "connect joint without strokes": ("connect:\n  - {geometry: paper, rho1: 14.98, rho2: 20, "
                                      "rho3: 20, motion: joint}\n", "connect[0].limits",
                                      "for motion: joint"),
    "connect strokes reversed": ("connect:\n  - {geometry: paper, rho1: 14.98, rho2: 20, "
                                 "rho3: 20, limits: [30, 10]}\n", "connect[0].limits",
                                 "0 <= rho_min < rho_max"),
    "too many slices": ("slices:\n" + "".join(f"  - {{geometry: paper, rho1: {k + 1}.5}}\n"
                                              for k in range(5001)), "slices", "use sweeps"),
}


@pytest.mark.parametrize("case", sorted(BAD_INPUTS))
def test_bad_input_stops_before_any_job(tmp_path, case):
    text, key, rule = BAD_INPUTS[case]
    w = _workdir(tmp_path)
    (w / "results").mkdir()
    (w / "results" / "keep.txt").write_text("untouched")
    cfg = _write(w, "bad.yaml", text)
    p = _run(w, "--cores", "2", "--configfile", cfg)
    assert p.returncode != 0
    assert (f"config key '{key}'" in p.stderr
            or ("config file '" in p.stderr and f"/{key}', line" in p.stderr)), p.stderr[-2000:]
    assert rule in p.stderr, p.stderr[-2000:]
    assert "Traceback" not in p.stderr
    assert [x.name for x in (w / "results").iterdir()] == ["keep.txt"]


def test_sweep_counts_agree_with_section_5(tmp_path):
    """A certified sweep through the workflow, batched into a few jobs; its counts at the
    paper's values are those of Section 5."""
    w = _workdir(tmp_path)
    cfg = _write(w, "sweep.yaml", "slices: []\nsweep_batches: 3\nsweeps:\n"
                 "  - {geometry: paper, rho1: {from: 0.05, to: 31, step: 0.05}}\n")
    # the sweep and its counts (the explorer and the surface of 620 slices are tested apart)
    p = _run(w, "results/paper/sweep.csv", "results/paper/sweep_counts.png", "--cores", "2",
             "--configfile", cfg)
    assert p.returncode == 0, p.stderr[-3000:]
    sweep = pd.read_csv(w / "results/paper/sweep.csv", dtype=str)
    assert len(sweep) == 620
    counts = dict(zip(sweep["rho1"], sweep["cusps"].astype(int)))
    expected = {"0.05": 0, "2": 2, "2.8": 4, "6": 6, "27": 8, "31": 4}
    expected.update({str(r): 6 for r in range(8, 27, 2)})
    assert {k: counts[k] for k in expected} == expected
    assert len(list((w / "results/paper/sweep").glob("batch_*.csv"))) == 3
    cusps = pd.read_csv(w / "results/paper/sweep_cusps.csv", dtype=str)
    assert (cusps.groupby("rho1").size().reindex(sweep["rho1"], fill_value=0).to_numpy()
            == sweep["cusps"].astype(int).to_numpy()).all()
    assert (w / "results/paper/sweep_counts.png").exists()


def test_degenerate_geometries_through_the_workflow(tmp_path):
    """The flat platform gives its cusps; a platform similar to the base stops its job with the
    specific message in the log, no traceback, and no artifact of the failed stage; a platform
    congruent to the base is analysed."""
    w = _workdir(tmp_path)
    cfg = _write(w, "deg.yaml", "geometries:\n"
                 "  similar: {A2x: 4, A3x: 0, A3y: 3, d1: 2, d2: 2.5, d3: 1.5}\n"
                 "  congruent: {A2x: 4, A3x: 0, A3y: 3, d1: 4, d2: 5, d3: 3}\n"
                 "method: kernel\nprecision_digits: 40\ntrajectories: []\n"
                 "slices:\n  - {geometry: second, rho1: 5}\n  - {geometry: similar, rho1: 1}\n"
                 "  - {geometry: congruent, rho1: 2}\n")
    p = _run(w, "--cores", "2", "--configfile", cfg, "--keep-going")
    assert p.returncode != 0
    flat = pd.read_csv(w / "results/second/rho1_5/cusps.csv")
    assert len(flat) == 4 and set(flat["multiplicity"]) == {3}
    log = (w / "results/similar/logs/rho1_1/backsub.log").read_text()
    assert "singular curve splits" in log and "similar base and platform" in log
    assert "Traceback" not in log
    assert not (w / "results/similar/rho1_1/couples.csv").exists()
    # congruent base and platform: analysed, not refused (its spurious double root alpha = 0 of
    # the direct kinematics deflated exactly, the singular lines taken out of the curves): the
    # modes and the couples are written, and the derivation says it is degenerate
    assert (w / "results/congruent/rho1_2/modes.csv").exists()
    assert (w / "results/congruent/rho1_2/couples.csv").exists()
    assert "degenerate design" in (w / "results/congruent/derive/derive.json").read_text()


def test_studies_run_batched_and_print_their_verdicts(tmp_path):
    """The conjecture and maximum-cusp studies through the workflow: a few batch jobs each, the
    verdicts printed on the run's output, the tables and the proving cusps as artifacts."""
    w = _workdir(tmp_path)
    cfg = _write(w, "studies.yaml", "conjecture: {seed: 5, geometries: 2, slices: 1, batches: 2}\n"
                 "max_cusps: {geometries: 0, include: [paper], from: 28, to: 28.2, batches: 1}\n"
                 "slices: []\nsweeps: []\ntrajectories: []\n")
    p = _run(w, "--cores", "2", "--configfile", cfg)
    assert p.returncode == 0, p.stderr[-3000:]
    out = p.stdout + p.stderr
    verdict = (w / "results/studies/conjecture/verdict.txt").read_text().strip()
    assert verdict in out and "2 geometry-slice pairs over 2 random geometries" in verdict
    assert "VERDICT: the conjecture holds" in verdict
    factors = pd.read_csv(w / "results/studies/conjecture/factors.csv")
    assert sorted(factors["pair"].unique()) == [0, 1] and factors["is_Q"].sum() == 2
    maximum = (w / "results/studies/max_cusps/verdict.txt").read_text().strip()
    assert maximum in out and "maximum 10 cusps" in maximum
    proving = pd.read_csv(w / "results/studies/max_cusps/proving_cusps.csv")
    assert len(proving) == 10 and set(proving["multiplicity"]) == {3}
    assert len(list((w / "results/studies/max_cusps/batch_0.csv").parent.glob("batch_*.csv"))) == 1
    again = _run(w, "--cores", "2", "--configfile", cfg, "-n")
    assert "Nothing to be done" in again.stdout + again.stderr


def test_unusual_rho1_values_reach_their_jobs(tmp_path):
    """A rho1 ending in 20 repeated digits, or 1e20 (20 zeros), used to die in Snakemake's check
    for periodic wildcards: their folders are written in scientific form."""
    w = _workdir(tmp_path)
    cfg = _write(w, "odd.yaml", "slices:\n  - {geometry: paper, rho1: 14.33333333333333333333}\n"
                 "  - {geometry: paper, rho1: 1e20}\ntrajectories: []\n")
    p = _run(w, "-n", "--cores", "1", "--configfile", cfg)
    assert p.returncode == 0, p.stderr[-2000:]
    out = p.stdout + p.stderr
    assert "rho1_1.433333333333333333333e1/cusps.csv" in out and "rho1_1e20/cusps.csv" in out


def test_a_redefined_geometry_does_not_mix_with_its_old_results(tmp_path):
    """results/paper/ made with d1 = 17.04; a study that redefines paper with d1 = 17.05 is
    refused before any job, naming the geometry and both values; nothing is touched. (And
    first under a file-size limit, ``ulimit -f``, below E1.poly's size: the derive job's log
    says so in one line instead of an OSError traceback, and leaves no derive/ file.)"""
    w = _workdir(tmp_path)
    e = dict(os.environ)
    p = subprocess.run(SNAKEMAKE + ["--cores", "1", "results/paper/derive/F1.poly"], cwd=w,
                       env=e, capture_output=True, text=True, timeout=600,
                       preexec_fn=file_size_limit(200_000))
    assert p.returncode != 0
    log = (w / "results/paper/logs/derive.log").read_text()
    assert log.splitlines()[-1] == (
        "rpr3alg derive: error: file too large writing results/paper/derive/E1.poly: the "
        "file-size limit of this process (ulimit -f) is below the file's size: raise it and "
        "rerun"), log
    assert not list((w / "results/paper").glob("derive/*"))
    assert _run(w, "--cores", "1", "results/paper/derive/F1.poly").returncode == 0
    before = workflow_artifacts(w)
    cfg = _write(w, "other.yaml", "geometries:\n" + _geometry_line(d1="17.05") +
                 "slices:\n  - {geometry: paper, rho1: 17}\n")
    p = _run(w, "--cores", "2", "--configfile", cfg)
    assert p.returncode != 0 and "Traceback" not in p.stderr
    assert "config key 'geometries.paper'" in p.stderr
    assert "d1 = 17.04 there, 17.05 here" in p.stderr
    assert workflow_artifacts(w) == before


def test_a_changed_intermediate_is_refused_on_a_forced_rerun(tmp_path):
    """One digit of Q.poly changed (modification time kept), then roots forced to rerun: the
    job stops, naming the file and what to do, instead of computing from it."""
    w = _workdir(tmp_path)
    cfg = _write(w, "k.yaml", "method: kernel\nprecision_digits: 30\ntrajectories: []\n"
                 "slices:\n  - {geometry: paper, rho1: 17}\n")
    d = w / "results/paper/rho1_17"
    assert _run(w, "--cores", "2", f"{d.relative_to(w)}/roots.csv", "--configfile", cfg
                ).returncode == 0
    q = d / "Q.poly"
    st = q.stat()
    text = q.read_text()
    q.write_text(text.replace("+ 1", "+ 2", 1) if "+ 1" in text else text.replace("1", "2", 1))
    os.utime(q, ns=(st.st_atime_ns, st.st_mtime_ns))
    p = _run(w, "--cores", "1", f"{d.relative_to(w)}/roots.csv", "--forcerun", "roots",
             "--configfile", cfg)
    assert p.returncode != 0
    log = (w / "results/paper/logs/rho1_17/roots.log").read_text()
    assert f"input {q.relative_to(w)} does not match its sidecar" in log, log
    assert "Traceback" not in log and not (d / "roots.csv").exists()


def test_completeness_entry_proves_a_range_without_a_sweep(tmp_path):
    """A ``completeness:`` entry runs the range proof alone (Q with rho1 symbolic, no sweep
    batches): the paper's second manipulator over [0.05, 5], every rho1 proved."""
    w = _workdir(tmp_path)
    cfg = _write(w, "c.yaml", "geometries:\n  second: {A2x: 3, A3x: 1.1, A3y: 2.7, d1: 1.3, "
                 "d2: 0.9, d3: 0.4}\nslices: []\ntrajectories: []\n"
                 "completeness:\n  - {geometry: second, from: 0.05, to: 5}\n")
    p = _run(w, "--cores", "2", "--configfile", cfg)
    assert p.returncode == 0, p.stderr[-2000:]
    d = w / "results" / "second"
    summary = json.loads((d / "completeness.json").read_text())["summary"]
    assert summary["complete"] == "proved for every rho1 of the range"
    assert (summary["from"], summary["to"]) == ("0.05", "5")
    table = pd.read_csv(d / "completeness_rho1.csv", dtype=str)
    assert set(table["decided"]) <= {"yes"}
    assert not (d / "sweep.csv").exists()


def test_connect_entries_run_aspects_and_planner_byte_identically(tmp_path):
    """``connect:`` entries of a listed slice (the second manipulator at rho1 = 5, a point with
    four modes): aspects, pairs and motions, the same bytes whatever the hash seed and cores;
    a motion's table re-verified from the file alone."""
    from fractions import Fraction

    from ..helpers import verify_motion_table
    from rpr3alg.core.checks import Limits
    from rpr3alg.core.geometry import Geometry
    text = ("geometries:\n  second: {A2x: 3, A3x: 1.1, A3y: 2.7, d1: 1.3, d2: 0.9, d3: 0.4}\n"
            "slices:\n  - {geometry: second, rho1: 5}\ntrajectories: []\nconnect:\n"
            "  - {geometry: second, rho1: 5, rho2: 5.491, rho3: 2.518}\n"
            "  - {geometry: second, rho1: 5, rho2: 5.491, rho3: 2.518, limits: [2, 7]}\n"
            "  - {geometry: second, rho1: 5, rho2: 5.491, rho3: 2.518, limits: [2, 7], "
            "motion: joint}\n")
    runs, w = _runs_across_seeds_and_cores(tmp_path, text, (("1", "3"), ("2", "4242")))
    assert runs[0] == runs[1]
    d = w / "results" / "second" / "rho1_5"
    pairs = pd.read_csv(d / "connectivity.csv")
    modes = pd.read_csv(d / "connect_modes.csv")
    assert set(pairs["point"]) == {1, 2, 3} and len(modes) == 12
    assert set(pairs["connected"]) <= {"yes", "no"}
    assert (pd.read_csv(d / "aspects.csv")["separated"] == "proved").all()
    g = Geometry.from_text("second", {"A2x": "3", "A3x": "1.1", "A3y": "2.7", "d1": "1.3",
                                      "d2": "0.9", "d3": "0.4"})
    rho = (Fraction(5), Fraction("5.491"), Fraction("2.518"))
    for row in pairs[pairs.connected == "yes"].itertuples():
        tab = pd.read_csv(d / row.path, dtype=str)
        sign = 1 if modes[(modes.point == row.point) & (modes["mode"] == row.mode_i)
                          ].det_sign.iloc[0] == "+" else -1
        limits = None if row.point == 1 else Limits(Fraction(2), Fraction(7))
        assert verify_motion_table(g, tab, rho, limits, sign, row.motion == "joint") > 0
    assert (d / "connect.gif").stat().st_size > 1000
    assert (w / "results/second/benchmarks/rho1_5/connect.tsv").exists()
    # every file the stages wrote is listed by a sidecar, the motions of connect/ by
    # connect.json; inspect and verify follow the sidecar's paths
    def rpr3alg(*args):
        return subprocess.run([sys.executable, "-m", "rpr3alg", *args], cwd=w, text=True,
                              capture_output=True)
    # (Snakemake marks the folder with a hidden .snakemake_timestamp of its own)
    motions = sorted(p for p in (d / "connect").iterdir() if not p.name.startswith("."))
    assert motions and len(motions) == (pairs.connected == "yes").sum()
    q = rpr3alg("inspect", "results/second/rho1_5/connect.json")
    assert q.returncode == 0 and f"outputs: {len(motions) + 7} listed; all match" in q.stdout
    q = rpr3alg("verify", "results")
    assert q.returncode == 0 and q.stdout.startswith("verified: "), q.stdout + q.stderr
    motion = f"results/second/rho1_5/connect/{motions[0].name}"
    text = (w / motion).read_text()
    k = text.index("\n") + 1                      # the first digit of the first row, hand-edited
    (w / motion).write_text(text[:k] + ("8" if text[k] == "9" else "9") + text[k + 1:])
    for command in ("inspect", "verify"):
        q = rpr3alg(command, motion if command == "inspect" else "results")
        assert q.returncode == 2 and "Traceback" not in q.stderr
        assert (f"{motion}: does not match the sidecar results/second/rho1_5/connect.json"
                in q.stderr), q.stderr


def test_a_connect_entry_runs_without_its_slice_listed(tmp_path):
    """A connect entry whose slice is not among the slices was dropped without a word
    (exit 0, "Nothing to be done"). It runs, with what it needs (the slice's curve and modes,
    not its cusps); the entries the workflow's own config gives run at a study's listed slices
    only, so that a study runs what it lists."""
    w = _workdir(tmp_path)
    cfg = _write(w, "c.yaml", "slices:\n  - {geometry: paper, rho1: 14.98}\ntrajectories: []\n"
                 "connect:\n  - {geometry: paper, rho1: 17, rho2: 20, rho3: 20, limits: [10, 30]}\n")
    p = _run(w, "-n", "--cores", "1", "--configfile", cfg)
    out = p.stdout + p.stderr
    assert p.returncode == 0, out[-2000:]
    for planned in ("rho1_17/connectivity.csv", "rho1_17/aspects.csv", "rho1_14.98/cusps.csv"):
        assert f"results/paper/{planned}" in out, planned
    assert "results/paper/rho1_17/cusps.csv" not in out
    assert "results/paper/rho1_14.98/connectivity.csv" not in out       # the default's entries
    cfg = _write(w, "s.yaml", "slices:\n  - {geometry: paper, rho1: 17}\ntrajectories: []\n")
    p = _run(w, "-n", "--cores", "1", "--configfile", cfg)
    assert p.returncode == 0 and "connectivity.csv" not in p.stdout + p.stderr


def test_a_read_only_checkout_is_refused_in_one_message(tmp_path):
    """In a read-only checkout Snakemake stopped with its own PermissionError
    traceback on .snakemake/. The workflow says what it needs to write before that."""
    from ..helpers import read_only_folder
    w = _workdir(tmp_path)
    with read_only_folder(w):
        p = _run(w, "-n", "--cores", "1")
    out = p.stdout + p.stderr
    assert p.returncode != 0
    assert (f"{w}: cannot be written (" in out and "a run writes Snakemake's records in "
            f"{w / '.snakemake'}" in out), out[-2000:]
    assert "PermissionError" not in out and "OSError" not in out and "Traceback" not in out


def test_connect_entries_settle_thin_walls_and_passages(tmp_path):
    """The issue's cases through ``connect:`` entries of slices not otherwise listed: the
    paper's manipulator at rho1 = 27 within [15, 35] has 6 aspects (count proved) and modes 1
    and 3 of (16, 19.6) are apart (a wall); a design's modes 1 and 4 are joined through a
    passage about 1.5 degrees wide (a motion re-verified from its table alone)."""
    from fractions import Fraction

    from ..helpers import verify_motion_table
    from rpr3alg.core.checks import Limits
    from rpr3alg.core.geometry import Geometry
    w = _workdir(tmp_path)
    cfg = _write(w, "three.yaml", "geometries:\n" + PAPER_LINE +
                 "  narrow: {A2x: 14.11, A3x: 3.03, A3y: 5.95, d1: 19.99, d2: 13.35, d3: 8.4}\n"
                 "slices: []\ntrajectories: []\nconnect:\n"
                 "  - {geometry: paper, rho1: 27, rho2: 16, rho3: 19.6, limits: [15, 35]}\n"
                 "  - {geometry: narrow, rho1: 16, rho2: 18, rho3: 15, limits: [8, 26]}\n")
    p = _run(w, "--cores", "2", "--configfile", cfg)
    assert p.returncode == 0, p.stderr
    d = w / "results" / "paper" / "rho1_27"
    side = json.loads((d / "aspects.json").read_text())["summary"]["15..35"]
    assert side["count"] == 6 and side["count_proved"] is True
    pairs = pd.read_csv(d / "connectivity.csv")
    row = pairs[(pairs.mode_i == 1) & (pairs.mode_j == 3)].iloc[0]
    assert row.connected == "no" and "wall of" in row.reason
    assert "undecided" not in set(pairs.connected)
    d = w / "results" / "narrow" / "rho1_16"
    pairs = pd.read_csv(d / "connectivity.csv")
    modes = pd.read_csv(d / "connect_modes.csv")
    row = pairs[(pairs.mode_i == 1) & (pairs.mode_j == 4)].iloc[0]
    assert row.connected == "yes" and "undecided" not in set(pairs.connected)
    g = Geometry.from_text("narrow", {"A2x": "14.11", "A3x": "3.03", "A3y": "5.95",
                                      "d1": "19.99", "d2": "13.35", "d3": "8.4"})
    sign = 1 if modes[modes["mode"] == 1].det_sign.iloc[0] == "+" else -1
    tab = pd.read_csv(d / row.path, dtype=str)
    assert verify_motion_table(g, tab, (Fraction(16), Fraction(18), Fraction(15)),
                               Limits(Fraction(8), Fraction(26)), sign, False) > 0



def test_a_design_map_runs_in_batches_and_labels_its_holes(tmp_path):
    """A design map through the workflow: its designs in two batch jobs, the boundaries' jobs,
    the merge; designs that cannot be built are holes of the map, not a failed run; a second
    run has nothing to do."""
    w = _workdir(tmp_path)
    cfg = _write(w, "map.yaml", "design_maps:\n  - {name: holes, geometry: paper, vary: {d3: "
                 "[0, 50, 2], A3y: [0, 2, 3]}, rho1: [0.05, 50], batches: 2}\n"
                 "slices: []\nsweeps: []\ntrajectories: []\nconnect: []\n")
    p = _run(w, "--cores", "2", "--configfile", cfg)
    assert p.returncode == 0, p.stderr[-3000:]
    folder = w / "results/design/holes"
    rows = pd.read_csv(folder / "map.csv", dtype=str, keep_default_na=False)
    assert len(rows) == 6 and set(rows["status"]) == {"hole"}
    assert sorted(p.name for p in (folder / "batches").glob("grid_*.csv")) == \
        ["grid_0.csv", "grid_1.csv"]
    summary = json.loads((folder / "map.json").read_text())["summary"]
    assert summary["holes"] == 6 and summary["verdict"] in p.stdout + p.stderr
    assert (folder / "logs/design_map.log").exists()
    again = _run(w, "--cores", "2", "--configfile", cfg, "-n")
    assert "Nothing to be done" in again.stdout + again.stderr
