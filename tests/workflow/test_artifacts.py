"""Artifacts as the workflow's stages meet them: the stage CLI (what a rule runs) reports errors
without a traceback and refuses an input that is truncated or changed after its stage made it."""
import json
import subprocess

import pytest

from rpr3alg.core.artifacts import read_poly, write_sidecar
from rpr3alg.core.errors import ArtifactError
from rpr3alg.core.polys import SLICE

from ..helpers import ROOT, poly_file, stage_command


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
