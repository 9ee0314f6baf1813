"""``rpr3alg inspect``: summaries of artifacts, what is not one, checksums against sidecars."""
import json
import struct
import subprocess
import sys
import zlib
from pathlib import Path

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


def _connect_run(root):
    """A connect stage's outputs as a Snakemake run leaves them (paths relative to ``root``):
    its tables beside the sidecar, the motions in ``connect/``."""
    import os
    rel = "results/paper/rho1_14.98"
    cwd = os.getcwd()
    os.chdir(root)
    try:
        write_atomic(f"{rel}/connectivity.csv", "point,mode_i,mode_j,connected,path\n"
                     "1,1,5,yes,connect/connect_1_1_5.csv\n1,2,3,yes,connect/connect_1_2_3.csv\n")
        for name in ("connect_1_1_5.csv", "connect_1_2_3.csv"):
            write_atomic(f"{rel}/connect/{name}", "rho1,rho2,rho3\n14.98,20,20\n14.98,20,20\n")
        write_sidecar(f"{rel}/connect.json", "connect", {"rho1": "14.98"},
                      outputs=[f"{rel}/connectivity.csv", f"{rel}/connect/connect_1_1_5.csv",
                               f"{rel}/connect/connect_1_2_3.csv"])
    finally:
        os.chdir(cwd)
    return root / rel


def test_inspect_follows_the_sidecar_to_the_motions_of_connect(capsys, tmp_path):
    """A hand-edited connect/connect_1_1_5.csv was reported with exit 0 and
    "no sidecar lists it", and ``inspect connect.json`` said its motions were missing although
    they were in connect/. inspect follows the sidecar's paths."""
    import os
    d = _connect_run(tmp_path)
    status, out, err = _inspect(capsys, d / "connect.json")
    assert status == 0, err
    assert "outputs: 3 listed; all match their checksums" in out
    motion = d / "connect" / "connect_1_1_5.csv"
    status, out, _ = _inspect(capsys, motion)
    assert status == 0 and out.rstrip().endswith(f"checksum: matches its sidecar {d / 'connect.json'}")
    os.chdir(d / "connect")                   # a relative path, from inside the subfolder
    try:
        status, out, _ = _inspect(capsys, "connect_1_1_5.csv")
    finally:
        os.chdir(ROOT)
    assert status == 0 and "checksum: matches its sidecar ../connect.json" in out
    motion.write_text(motion.read_text().replace("14.98,20,20\n", "14.98,20,21\n", 1))
    status, out, err = _inspect(capsys, motion)
    assert status == 2 and out == ""
    assert err == (f"rpr3alg inspect: error: {motion}: does not match the sidecar "
                   f"{d / 'connect.json'} (changed or damaged after it was made): delete it and "
                   "rerun the stage that made it\n")
    (d / "connect" / "connect_1_2_3.csv").unlink()
    status, out, _ = _inspect(capsys, d / "connect.json")
    assert status == 0 and ("outputs: 3 listed; changed since: connect/connect_1_1_5.csv; "
                            "missing: connect/connect_1_2_3.csv") in out


def _results(root):
    """A small results folder as the workflow leaves it: a geometry's record and one of its
    files, a slice with a stage's outputs and a sidecar that records the geometry, the motions
    of connect/, Snakemake's log."""
    import os

    from rpr3alg.core.geometry import Geometry

    from ..helpers import PAPER
    g = Geometry.from_text("paper", PAPER)
    a, t, h, r = SLICE.gens()
    cwd = os.getcwd()
    os.chdir(root)
    try:
        write_poly("results/paper/derive/F1.poly", "F1", t**2 * r + h - 1, "test")
        write_sidecar("results/paper/derive/derive.json", "derive",
                      {"geometry": g.as_text(), "name": "paper", "h2": str(g.h2)},
                      outputs=["results/paper/derive/F1.poly"])
        for rho1 in ("14.98", "17"):
            rel = f"results/paper/rho1_{rho1}"
            write_atomic(f"{rel}/cusps.csv", f"cusp,rho1\nA,{rho1}\n")
            write_sidecar(f"{rel}/cusps.json", "cusps", {"geometry": g.as_text(), "rho1": rho1,
                                                          "method": "paper"},
                          inputs=["results/paper/derive/F1.poly"], outputs=[f"{rel}/cusps.csv"])
        write_atomic("results/paper/logs/rho1_17/cusps.log", "rpr3alg cusps: done\n")
        write_atomic("results/README.md", "# results/\n")
    finally:
        os.chdir(cwd)
    _connect_run(root)
    return root / "results"


def _verify(capsys, path):
    status = main(["verify", str(path)])
    out, err = capsys.readouterr()
    return status, out, err


def test_verify_vouches_for_a_folder_or_names_what_it_cannot(capsys, tmp_path):
    """``verify results/`` checks every artifact under it against
    its sidecar (checksums, parameters, the geometry record), exit 0 with a one-line summary,
    or exit 2 naming the first it cannot vouch for."""
    import shutil
    res = _results(tmp_path)
    status, out, err = _verify(capsys, res)
    assert (status, err) == (0, "")
    assert out.startswith(f"verified: 10 artifact(s) under {res}, 4 sidecar(s): ") and \
        out.count("\n") == 1
    for sub in ("paper/rho1_14.98", "paper/rho1_14.98/connect", "paper/derive/F1.poly"):
        assert _verify(capsys, res / sub)[0] == 0, sub
    copy = tmp_path / "copy"                 # a results folder copied from elsewhere: the same
    shutil.copytree(res, copy / "results")
    assert _verify(capsys, copy / "results")[0] == 0

    def refused(change, message):
        work = tmp_path / "case"
        shutil.rmtree(work, ignore_errors=True)
        shutil.copytree(res, work / "results")
        change(work / "results")
        status, out, err = _verify(capsys, work / "results")
        assert status == 2 and out == "", err
        assert err.startswith("rpr3alg verify: error: ") and err.count("\n") == 1
        assert message.format(r=work / "results") in err, err

    def flip(r):                            # one digit, its modification time kept
        import os
        f = r / "paper/rho1_17/cusps.csv"
        st = f.stat()
        f.write_text(f.read_text().replace("17", "18"))
        os.utime(f, ns=(st.st_atime_ns, st.st_mtime_ns))
    refused(flip, "{r}/paper/rho1_17/cusps.csv: does not match the sidecar "
                  "{r}/paper/rho1_17/cusps.json (changed or damaged after it was made)")
    refused(lambda r: (r / "paper/rho1_14.98/connect/connect_1_1_5.csv").write_text("x\n"),
            "{r}/paper/rho1_14.98/connect/connect_1_1_5.csv: does not match the sidecar "
            "{r}/paper/rho1_14.98/connect.json")
    refused(lambda r: (r / "paper/rho1_14.98/connect/connect_1_2_3.csv").unlink(),
            "{r}/paper/rho1_14.98/connect.json: lists {r}/paper/rho1_14.98/connect/"
            "connect_1_2_3.csv, which is missing")
    refused(lambda r: (r / "paper/rho1_17/extra.csv").write_text("x\n1\n"),
            "{r}/paper/rho1_17/extra.csv: no sidecar lists it, so nothing vouches for it")
    refused(lambda r: (r / "paper/rho1_17/cusps.json").write_text("{"),
            "{r}/paper/rho1_17/cusps.json: not valid JSON")

    def copied(r):                          # item 6: rho1_17's cusps.csv and cusps.json in 14.98
        for name in ("cusps.csv", "cusps.json"):
            shutil.copy2(r / "paper/rho1_17" / name, r / "paper/rho1_14.98" / name)
    refused(copied, "{r}/paper/rho1_14.98/cusps.json: made for another slice or geometry: it "
                    "records rho1 = 17 where its folder {r}/paper/rho1_14.98 has rho1 = 14.98")

    def other_geometry(r):                  # the geometry record says d1 = 17.05
        doc = json.loads((r / "paper/derive/derive.json").read_text())
        doc["parameters"]["geometry"]["d1"] = "341/20"
        (r / "paper/derive/derive.json").write_text(json.dumps(doc))
    refused(other_geometry, "records d1 = 17.04 where the geometry record "
                            "{r}/paper/derive/derive.json has d1 = 17.05")

    def stale_input(r):                     # F1.poly and its record remade, cusps.json not
        import os
        cwd = os.getcwd()
        os.chdir(r.parent)
        try:
            a, t, h, rr = SLICE.gens()
            write_poly("results/paper/derive/F1.poly", "F1", t**2 * rr + h - 2, "test")
            doc = json.loads(Path("results/paper/derive/derive.json").read_text())
            write_sidecar("results/paper/derive/derive.json", "derive", doc["parameters"],
                          outputs=["results/paper/derive/F1.poly"])
        finally:
            os.chdir(cwd)
    refused(stale_input, "{r}/paper/rho1_14.98/cusps.json: made from another version of "
                         "{r}/paper/derive/F1.poly")
    refused(lambda r: shutil.rmtree(r / "paper/derive"),
            "{r}/paper/rho1_14.98/connect.json: cannot be matched with a geometry")
    status, _, err = _verify(capsys, tmp_path / "nowhere")
    assert status == 2 and "nowhere: no such file or folder" in err
