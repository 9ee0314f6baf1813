"""Artifacts: polynomial text round trip, atomic writes, sidecars, inspect, provenance."""
import json
import subprocess
import sys

import pytest

from rpr3alg.artifacts import read_poly, write_atomic, write_poly, write_sidecar
from rpr3alg.inspection import summary
from rpr3alg.polys import DK, SLICE, from_text, to_text
from rpr3alg.provenance import source_hash, stage_sources


def test_polynomial_text_round_trip(paper_derived, tmp_path):
    for p, ctx in ((paper_derived.E1, SLICE), (paper_derived.DK, DK)):
        assert from_text(to_text(p), ctx) == p
    path = tmp_path / "E1.poly"
    write_poly(path, "E1", paper_derived.E1, "McAree")
    assert read_poly(path, SLICE) == paper_derived.E1
    text = path.read_text()
    assert "# degrees: a 12, t 12, h 6" in text and "# terms: 5841" in text


def test_atomic_write_leaves_no_partial_file(tmp_path):
    target = tmp_path / "x.txt"
    write_atomic(target, "first")
    with pytest.raises(TypeError):
        write_atomic(target, 12345)  # not text: fails inside, before the rename
    assert target.read_text() == "first"
    assert [p.name for p in tmp_path.iterdir()] == ["x.txt"]


def test_sidecar_records_parameters_versions_and_checksums(tmp_path):
    out = tmp_path / "a.txt"
    write_atomic(out, "x")
    write_sidecar(tmp_path / "a.json", "demo", {"rho1": "17"}, outputs=[out])
    doc = json.loads((tmp_path / "a.json").read_text())
    assert doc["parameters"] == {"rho1": "17"}
    assert {"python", "sympy", "python-flint", "rpr3alg"} <= set(doc["versions"])
    assert len(doc["outputs"][str(out)]) == 64


def test_inspect_summaries(paper_derived, tmp_path):
    write_poly(tmp_path / "F1.poly", "F1", paper_derived.F1, "singular curve")
    s = summary(str(tmp_path / "F1.poly"))
    assert "degrees: a 4, t 4, h 1" in s and "terms: 50" in s
    (tmp_path / "t.csv").write_text("cusp,alpha_deg,a\nA,1.5,[1 +/- 0]\n")
    s = summary(str(tmp_path / "t.csv"))
    assert "1 row(s)" in s and "not shown: a" in s
    assert "no such artifact" in summary(str(tmp_path / "missing.csv"))
    cli = subprocess.run([sys.executable, "-m", "rpr3alg", "inspect", str(tmp_path / "F1.poly")],
                         capture_output=True, text=True)
    assert cli.returncode == 0 and "terms: 50" in cli.stdout


def test_stage_sources_follow_imports():
    assert "balls.py" in stage_sources("roots")
    assert "derive.py" not in stage_sources("roots")
    assert source_hash("roots") != source_hash("factor")


def test_stage_cli_reports_errors_without_traceback(tmp_path):
    p = subprocess.run([sys.executable, "-m", "rpr3alg", "resultant", "--derive-dir",
                        str(tmp_path), "--rho1", "abc", "--out", str(tmp_path / "r.poly")],
                       capture_output=True, text=True)
    assert p.returncode == 2
    assert "config key 'rho1'" in p.stderr and "Traceback" not in p.stderr


def test_write_atomic_removes_the_temporary_file_of_a_killed_write(tmp_path):
    from rpr3alg.artifacts import write_atomic
    (tmp_path / ".cusps.csv.abc123.tmp").write_text("half a file")   # as SIGKILL leaves it
    (tmp_path / ".other.csv.abc123.tmp").write_text("another artifact's")
    write_atomic(tmp_path / "cusps.csv", "cusp\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == [".other.csv.abc123.tmp", "cusps.csv"]


def test_several_polynomials_round_trip(tmp_path):
    from rpr3alg.artifacts import read_polys, write_polys
    from rpr3alg.polys import SLICE
    a, t, h, r = SLICE.gens()
    ps = [t**2 * r - 3 * h / 7 + 1, t + 1, 806560000 * h**2 + 141310583569]
    write_polys(tmp_path / "c.poly", "cofactor", ps, "test")
    assert read_polys(tmp_path / "c.poly", SLICE) == ps
    write_polys(tmp_path / "none.poly", "cofactor", [], "test")
    assert read_polys(tmp_path / "none.poly", SLICE) == []
