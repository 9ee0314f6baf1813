"""Artifacts: polynomial text round trip, atomic writes, sidecars, inspect, provenance."""
import json
import os
import struct
import subprocess
import sys
import zlib

import pytest

from rpr3alg.__main__ import main
from rpr3alg.core.artifacts import read_poly, read_polys, write_atomic, write_poly, write_polys, write_sidecar
from rpr3alg.core.artifacts import sha256 as artifacts_sha256
from rpr3alg.core.errors import ArtifactError
from rpr3alg.workflow.inspection import summary
from rpr3alg.core.polys import DK, SLICE, from_text, to_text
from rpr3alg.workflow.provenance import source_hash, stage_sources

from ..helpers import ROOT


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
    with pytest.raises(ArtifactError, match="missing.csv: no such file"):
        summary(str(tmp_path / "missing.csv"))
    cli = subprocess.run([sys.executable, "-m", "rpr3alg", "inspect", str(tmp_path / "F1.poly")],
                         capture_output=True, text=True)
    assert cli.returncode == 0 and "terms: 50" in cli.stdout


def test_stage_sources_follow_imports():
    assert "core/balls.py" in stage_sources("steps.roots")
    assert "steps/derive.py" not in stage_sources("steps.roots")
    assert source_hash("steps.roots") != source_hash("steps.factor")


def test_stage_cli_reports_errors_without_traceback(tmp_path):
    p = subprocess.run([sys.executable, "-m", "rpr3alg", "resultant", "--derive-dir",
                        str(tmp_path), "--rho1", "abc", "--out", str(tmp_path / "r.poly")],
                       capture_output=True, text=True)
    assert p.returncode == 2
    assert "config key 'rho1'" in p.stderr and "Traceback" not in p.stderr


def test_write_atomic_removes_the_temporary_file_of_a_killed_write(tmp_path):
    from rpr3alg.core.artifacts import write_atomic
    (tmp_path / ".cusps.csv.abc123.tmp").write_text("half a file")   # as SIGKILL leaves it
    (tmp_path / ".other.csv.abc123.tmp").write_text("another artifact's")
    write_atomic(tmp_path / "cusps.csv", "cusp\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == [".other.csv.abc123.tmp", "cusps.csv"]


def test_several_polynomials_round_trip(tmp_path):
    from rpr3alg.core.artifacts import read_polys, write_polys
    from rpr3alg.core.polys import SLICE
    a, t, h, r = SLICE.gens()
    ps = [t**2 * r - 3 * h / 7 + 1, t + 1, 806560000 * h**2 + 141310583569]
    write_polys(tmp_path / "c.poly", "cofactor", ps, "test")
    assert read_polys(tmp_path / "c.poly", SLICE) == ps
    write_polys(tmp_path / "none.poly", "cofactor", [], "test")
    assert read_polys(tmp_path / "none.poly", SLICE) == []
    write_poly(tmp_path / "zero.poly", "zero", SLICE.from_dict({}), "test")
    assert read_poly(tmp_path / "zero.poly", SLICE) == 0


def _poly_file(tmp_path, p, name="Q.poly"):
    path = tmp_path / name
    write_poly(path, name.split(".")[0], p, "test")
    return path


def test_read_poly_rejects_a_truncated_file(paper_derived, tmp_path):
    path = _poly_file(tmp_path, paper_derived.F1, "F1.poly")
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:len(lines) // 2]))           # cut at a line end
    with pytest.raises(ArtifactError, match=r"F1.poly: truncated .* says 50 term\(s\) but it "
                                            r"holds 2[0-9] term line"):
        read_poly(path, SLICE)
    text = "".join(lines)
    path.write_text(text[:len(text) - 5])                          # cut inside the last term
    with pytest.raises(ArtifactError, match="F1.poly: truncated: its last line is cut short"):
        read_poly(path, SLICE)
    path.write_text(text.replace("# terms: 50\n", ""))            # no term count to check
    with pytest.raises(ArtifactError, match="F1.poly: no '# terms: N' header line"):
        read_poly(path, SLICE)
    path.write_text(text)
    with pytest.raises(ArtifactError, match=r"F1.poly: a polynomial in \(a, t, h, r\), not in "
                                            r"\(a, h, R1, R2, R3\)"):
        read_poly(path, DK)


def test_read_poly_names_the_line_that_does_not_parse(paper_derived, tmp_path):
    path = _poly_file(tmp_path, paper_derived.F1, "F1.poly")
    lines = path.read_text().splitlines(keepends=True)
    lines[9] = "+ 3*a^2*q\n"
    path.write_text("".join(lines))
    with pytest.raises(ArtifactError, match=r"F1.poly, line 10: not a term .*'\+ 3\*a\^2\*q'"):
        read_poly(path, SLICE)


def test_truncated_Q_stops_the_roots_stage(analysed, paper, tmp_path):
    # before: 4 real roots of the truncated Q instead of 6, reported as a success. The stage
    # refuses it twice over: its checksum differs from its sidecar's, and (without a sidecar,
    # as the library reads it) its header's term count
    path = _poly_file(tmp_path, analysed(paper, "14.98").Q)
    write_sidecar(tmp_path / "factors.json", "factor", {}, outputs=[path])
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:60]))
    geometry = json.dumps({"name": "paper", "A2x": "15.91", "A3x": "0", "A3y": "10",
                           "d1": "17.04", "d2": "16.54", "d3": "20.84"})
    p = subprocess.run([sys.executable, "-m", "rpr3alg", "roots", "--Q", str(path), "--geometry",
                        geometry, "--out", str(tmp_path / "roots.csv")],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 2, p.stderr
    assert f"input {path} does not match its sidecar {tmp_path / 'factors.json'}" in p.stderr
    assert "Traceback" not in p.stderr and not (tmp_path / "roots.csv").exists()
    with pytest.raises(ArtifactError, match="truncated or damaged: its header says 225 term"):
        read_poly(path, SLICE)


def test_read_polys_rejects_a_truncated_file(tmp_path):
    a, t, h, r = SLICE.gens()
    ps = [t**2 * r - 3 * h / 7 + 1, t + 1, 806560000 * h**2 + 141310583569]
    path = tmp_path / "c.poly"
    write_polys(path, "cofactor", ps, "test")
    text = path.read_text()
    path.write_text(text[:text.index("# --- polynomial 3")])      # a whole polynomial lost
    with pytest.raises(ArtifactError, match=r"c.poly: truncated .* says 3 polynomial\(s\) but it "
                                            "holds 2"):
        read_polys(path, SLICE)
    path.write_text(text[:text.rindex("+ 141310583569")])          # a term of the last lost
    with pytest.raises(ArtifactError, match=r"c.poly: truncated .* says 2 term\(s\) but it "
                                            r"holds 1 term line"):
        read_polys(path, SLICE)


def _png(w, h):
    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff))
    raw = b"".join(b"\x00" + b"\x00\x00\x00" * w for _ in range(h))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def _inspect(capsys, path):
    status = main(["inspect", str(path)])
    out, err = capsys.readouterr()
    return status, out, err


NOT_ARTIFACTS = [
    ("missing.csv", None, "missing.csv: no such file"),
    ("figures", "dir", "figures: is a directory, not an artifact: inspect one of its 2 entries: "
                       "a.csv, sub/"),
    ("joint.png", _png(30, 20), "joint.png: a figure (PNG image, 30 x 20 pixels, "),
    ("anim.gif", b"GIF89a" + struct.pack("<HH", 72, 64) + b"\x00" * 20,
     "anim.gif: a figure (GIF image or animation, 72 x 64 pixels"),
    ("joint.svg", b'<?xml version="1.0"?>\n<svg width="460pt" height="345pt" '
                  b'xmlns="http://www.w3.org/2000/svg"></svg>\n',
     "joint.svg: a figure (SVG image, 460pt x 345pt"),
    ("blob.dat", b"\x00\x01\x02binary", "blob.dat: a binary file of unknown kind (9 bytes)"),
    ("cusps.csv", b"", "cusps.csv: empty table (no header line"),
    ("latin.csv", "cusp,note\nA,d\xe9j\xe0\n".encode("latin-1"),
     "latin.csv: not UTF-8 text (byte 0xe9 at offset 13)"),
    ("equations.txt", b"caf\xe9\n", "equations.txt: not UTF-8 text"),
    ("roots.json", b'{"stage": "roots",\n  "outputs": {\n}\n', "roots.json: not valid JSON "
                   "(line 4, column 1: Expecting ',' delimiter)"),
    ("Q.poly", "truncated", "Q.poly: truncated or damaged: its header says 3 term(s) but it "
                            "holds 2 term line(s): delete it and rerun the stage that made it"),
]


@pytest.mark.parametrize("name, content, message", NOT_ARTIFACTS, ids=[c[0] for c in NOT_ARTIFACTS])
def test_inspect_reports_what_is_not_an_artifact(capsys, tmp_path, name, content, message):
    path = tmp_path / name
    if content == "dir":
        path.mkdir()
        (path / "a.csv").write_text("x\n1\n")
        (path / "sub").mkdir()
    elif content == "truncated":
        a, t, h, r = SLICE.gens()
        write_poly(path, "Q", t**2 + 3 * t * h - 1, "test")
        path.write_text("".join(path.read_text().splitlines(keepends=True)[:-1]))
    elif content is not None:
        path.write_bytes(content)
    status, out, err = _inspect(capsys, path)
    assert status == 2 and out == ""
    assert err.startswith(f"rpr3alg inspect: error: {path}: ")
    assert message in err and err.count("\n") == 1 and "Traceback" not in err


def test_inspect_checks_the_sidecar_checksum(capsys, tmp_path):
    d = tmp_path / "results/paper/rho1_14.98"
    a, t, h, r = SLICE.gens()
    write_poly(d / "Q.poly", "Q", t**2 + 3 * t * h - 1, "test")
    write_atomic(d / "cusps.csv", "cusp,alpha_deg\nA,1.5\n")
    write_sidecar(d / "factors.json", "factor", {}, outputs=[d / "Q.poly"])
    # the outputs as a Snakemake run writes them: relative to the workflow's directory
    (d / "cusps.json").write_text(json.dumps({"stage": "cusps", "outputs": {
        "results/paper/rho1_14.98/cusps.csv": artifacts_sha256(d / "cusps.csv")}}))
    (d / "broken.json").write_text("{")      # another sidecar, damaged: not in the way
    for name, sidecar in (("Q.poly", "factors.json"), ("cusps.csv", "cusps.json")):
        status, out, err = _inspect(capsys, d / name)
        assert status == 0, err
        assert out.rstrip().endswith(f"checksum: matches its sidecar {d / sidecar}")
    status, out, _ = _inspect(capsys, d / "factors.json")
    assert status == 0 and "outputs: 1 listed; all match their checksums" in out
    # changed after the stage made it: still well formed, but not what the stage wrote
    (d / "cusps.csv").write_text("cusp,alpha_deg\nA,1.6\n")
    (d / "Q.poly").write_text((d / "Q.poly").read_text().replace("+ 3*t*h", "- 3*t*h"))
    for name, sidecar in (("Q.poly", "factors.json"), ("cusps.csv", "cusps.json")):
        status, out, err = _inspect(capsys, d / name)
        assert status == 2 and out == ""
        assert err == (f"rpr3alg inspect: error: {d / name}: does not match the sidecar "
                       f"{d / sidecar} (changed or damaged after it was made): delete it and "
                       "rerun the stage that made it\n")
    status, out, _ = _inspect(capsys, d / "factors.json")
    assert status == 0 and "outputs: 1 listed; changed since: Q.poly" in out
    (tmp_path / "lone.csv").write_text("x\n1\n")
    status, out, _ = _inspect(capsys, tmp_path / "lone.csv")
    assert status == 0 and "checksum: no sidecar in its directory lists it" in out


def test_inspect_cli_missing_file_exit_status(tmp_path):
    # before: "no such artifact" on stdout and exit status 0
    p = subprocess.run([sys.executable, "-m", "rpr3alg", "inspect", str(tmp_path / "cusps.csv")],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 2 and p.stdout == "" and "Traceback" not in p.stderr
    assert f"{tmp_path / 'cusps.csv'}: no such file" in p.stderr


UMASK_PROBE = """
import os, stat, sys
os.umask(int(sys.argv[1], 8))
from rpr3alg import artifacts
if sys.argv[2] == "fallback":
    artifacts._PROC_STATUS = "/nonexistent/status"
artifacts.write_atomic(sys.argv[3] + "/a.txt", "text")
artifacts.write_atomic(sys.argv[3] + "/b.bin", b"bytes")
print(oct(os.umask(0)), *(oct(stat.S_IMODE(os.stat(sys.argv[3] + n).st_mode)) for n in ("/a.txt", "/b.bin")))
"""


@pytest.mark.parametrize("umask, mode", [("022", "0o644"), ("077", "0o600"), ("002", "0o664")])
@pytest.mark.parametrize("source", ["proc", "fallback"])
def test_write_atomic_respects_the_umask(tmp_path, umask, mode, source):
    # before: every artifact 0o600 (mkstemp's mode), whatever the umask
    if source == "proc" and not os.path.exists("/proc/self/status"):
        pytest.skip("no /proc/self/status on this system")
    p = subprocess.run([sys.executable, "-c", UMASK_PROBE, umask, source, str(tmp_path)],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    # the umask is left as it was, and the files have the mode open() would give
    assert p.stdout.split() == [oct(int(umask, 8)), mode, mode]


def test_stage_inputs_are_checked_against_their_sidecars(tmp_path):
    """A stage refuses an input that is missing, has no sidecar, or was changed after its stage
    made it (one digit, modification time kept), naming the file and what to do."""
    from rpr3alg.core.artifacts import check_input
    a, t, h, r = SLICE.gens()
    path = tmp_path / "Q.poly"
    write_poly(path, "Q", 3 * t**2 - 17 * h + 1, "test")
    write_sidecar(tmp_path / "factors.json", "factor", {}, outputs=[path])
    assert check_input(path) == path
    stat = path.stat()
    path.write_text(path.read_text().replace("17", "18"))
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))         # mtime kept
    with pytest.raises(ArtifactError, match=rf"input {path} does not match its sidecar "
                                            rf"{tmp_path / 'factors.json'} \(stage factor\)"):
        check_input(path)
    (tmp_path / "factors.json").unlink()
    with pytest.raises(ArtifactError, match="has no sidecar"):
        check_input(path)
    with pytest.raises(ArtifactError, match="is missing"):
        check_input(tmp_path / "roots.csv")


def test_changed_Q_stops_a_forced_rerun_of_roots(analysed, paper, tmp_path):
    """The stage CLI (what a rule runs) checks every input before it reads it."""
    path = _poly_file(tmp_path, analysed(paper, "14.98").Q)
    write_sidecar(tmp_path / "factors.json", "factor", {}, outputs=[path])
    text = path.read_text()
    k = text.index("\n", text.index("# exact")) + 1
    digit = next(i for i in range(k, len(text)) if text[i] in "123456789")
    path.write_text(text[:digit] + str(int(text[digit]) % 9 + 1) + text[digit + 1:])
    geometry = json.dumps({"name": "paper", "A2x": "15.91", "A3x": "0", "A3y": "10",
                           "d1": "17.04", "d2": "16.54", "d3": "20.84"})
    p = subprocess.run([sys.executable, "-m", "rpr3alg", "roots", "--Q", str(path), "--geometry",
                        geometry, "--out", str(tmp_path / "roots.csv")],
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 2 and "does not match its sidecar" in p.stderr, p.stderr
    assert "Traceback" not in p.stderr and not (tmp_path / "roots.csv").exists()
