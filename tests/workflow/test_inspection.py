"""``rpr3alg inspect``: summaries of artifacts, what is not one, checksums against sidecars."""
import json
import struct
import subprocess
import sys
import zlib

import pytest

from rpr3alg.__main__ import main
from rpr3alg.core.artifacts import write_atomic, write_poly, write_sidecar
from rpr3alg.core.artifacts import sha256 as artifacts_sha256
from rpr3alg.core.errors import ArtifactError
from rpr3alg.core.polys import SLICE
from rpr3alg.workflow.inspection import summary

from ..helpers import ROOT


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
