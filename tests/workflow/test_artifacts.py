"""Artifacts as the workflow's stages meet them: the stage CLI (what a rule runs) reports errors
without a traceback and refuses an input that is truncated or changed after its stage made it."""
import json
import subprocess

import pytest

from rpr3alg.core.artifacts import read_poly, write_sidecar
from rpr3alg.core.errors import ArtifactError
from rpr3alg.core.polys import SLICE

from ..helpers import ROOT, file_size_limit, poly_file, stage_command


def test_stage_cli_reports_errors_without_traceback(tmp_path):
    p = subprocess.run(stage_command("resultant", tmp_path, rho1="abc", method="kernel",
                                     **{k: tmp_path / f"{k}.poly" for k in ("F1", "E1", "J", "K")}),
                       capture_output=True, text=True)
    assert p.returncode == 2
    assert "config key 'rho1'" in p.stderr and "Traceback" not in p.stderr


def test_truncated_Q_stops_the_roots_stage(analysed, paper, tmp_path):
    # before: 4 real roots of the truncated Q instead of 6, reported as a success. The stage
    # refuses it twice over: its checksum differs from its sidecar's, and (without a sidecar,
    # as the library reads it) its header's term count
    path = poly_file(tmp_path, analysed(paper, "14.98").Q)
    write_sidecar(tmp_path / "factors.json", "factor", {}, outputs=[path])
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:60]))
    geometry = json.dumps({"name": "paper", "A2x": "15.91", "A3x": "0", "A3y": "10",
                           "d1": "17.04", "d2": "16.54", "d3": "20.84"})
    p = subprocess.run(stage_command("roots", tmp_path, Q=path, geometry=geometry, digits=90,
                                     method="paper"),
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 2, p.stderr
    assert f"input {path} does not match its sidecar {tmp_path / 'factors.json'}" in p.stderr
    assert "Traceback" not in p.stderr and not (tmp_path / "roots.csv").exists()
    with pytest.raises(ArtifactError, match="truncated or damaged: its header says 225 term"):
        read_poly(path, SLICE)


def test_changed_Q_stops_a_forced_rerun_of_roots(analysed, paper, tmp_path):
    """The stage CLI (what a rule runs) checks every input before it reads it."""
    path = poly_file(tmp_path, analysed(paper, "14.98").Q)
    write_sidecar(tmp_path / "factors.json", "factor", {}, outputs=[path])
    text = path.read_text()
    k = text.index("\n", text.index("# exact")) + 1
    digit = next(i for i in range(k, len(text)) if text[i] in "123456789")
    path.write_text(text[:digit] + str(int(text[digit]) % 9 + 1) + text[digit + 1:])
    geometry = json.dumps({"name": "paper", "A2x": "15.91", "A3x": "0", "A3y": "10",
                           "d1": "17.04", "d2": "16.54", "d3": "20.84"})
    p = subprocess.run(stage_command("roots", tmp_path, Q=path, geometry=geometry, digits=90,
                                     method="paper"),
                       capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 2 and "does not match its sidecar" in p.stderr, p.stderr
    assert "Traceback" not in p.stderr and not (tmp_path / "roots.csv").exists()


def _derived_files(paper, paper_derived, folder):
    """The derive stage's F1, E1, J, K of the paper's manipulator in ``folder``, with their
    sidecar (as the resultant stage reads them)."""
    from rpr3alg.core.artifacts import write_poly
    paths = {}
    for name in ("F1", "E1", "J", "K"):
        paths[name] = folder / f"{name}.poly"
        write_poly(paths[name], name, getattr(paper_derived, name), "test")
    write_sidecar(folder / "derive.json", "derive", {"geometry": paper.as_text(),
                                                    "h2": str(paper.h2)},
                  outputs=list(paths.values()))
    return paths


def _resultant(inputs, out, **kw):
    return subprocess.run(stage_command("resultant", out, rho1="14.98", method="kernel",
                                        **inputs), capture_output=True, text=True, cwd=ROOT, **kw)


def test_a_file_size_limit_stops_a_stage_in_one_line_and_the_rerun_is_identical(
        paper, paper_derived, tmp_path):
    """Under ``ulimit -f`` a stage ended in a raw ``OSError`` traceback in its log.
    It is one line naming the file and the cause, no partial artifact is left, and the rerun
    without the limit writes the same bytes as a run that never met it."""
    inputs = _derived_files(paper, paper_derived, tmp_path / "derive")
    out = tmp_path / "rho1_14.98"
    out.mkdir()
    assert _resultant(inputs, out).returncode == 0
    reference = {p.name: p.read_bytes() for p in out.iterdir()}
    assert len(reference["resultant.poly"]) > 20_000
    for p in out.iterdir():
        p.unlink()
    p = _resultant(inputs, out, preexec_fn=file_size_limit(20_000))
    assert p.returncode == 2 and "Traceback" not in p.stderr, p.stderr
    assert p.stderr.splitlines()[-1] == (
        f"rpr3alg resultant: error: file too large writing {out / 'resultant.poly'}: the "
        "file-size limit of this process (ulimit -f) is below the file's size: raise it and rerun")
    assert list(out.iterdir()) == []                        # no partial file, no temporary one
    assert _resultant(inputs, out).returncode == 0
    assert {p.name: p.read_bytes() for p in out.iterdir()} == reference


def test_a_full_disk_stops_a_stage_in_one_line_and_the_rerun_is_identical(
        paper, paper_derived, tmp_path):
    """The same on a full file system: a 32 kB tmpfs for the slice's folder (root and mount(8)
    needed, else skipped: the file-size limit above is the portable case)."""
    import os
    import shutil
    if os.geteuid() != 0 or shutil.which("mount") is None:
        pytest.skip("mounting a tmpfs needs root")
    inputs = _derived_files(paper, paper_derived, tmp_path / "derive")
    out = tmp_path / "rho1_14.98"
    out.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=32k", "tmpfs", str(out)],
                      capture_output=True).returncode != 0:
        pytest.skip("mount is not allowed here")
    try:
        p = _resultant(inputs, out)
        assert p.returncode == 2 and "Traceback" not in p.stderr, p.stderr
        assert p.stderr.splitlines()[-1] == (f"rpr3alg resultant: error: no space left on device "
                                             f"writing {out / 'resultant.poly'}: free space and "
                                             "rerun")
        assert list(out.iterdir()) == []
        subprocess.run(["mount", "-o", "remount,size=1m", str(out)], check=True)   # freed
        assert _resultant(inputs, out).returncode == 0
        after = {p.name: p.read_bytes() for p in out.iterdir()}
    finally:
        subprocess.run(["umount", str(out)], check=True)
    assert _resultant(inputs, out).returncode == 0                  # the same, on the disk
    assert {p.name: p.read_bytes() for p in out.iterdir()} == after
