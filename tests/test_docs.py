"""The documentation: Sphinx builds it with warnings as errors, it covers every
config key and every artifact, and the tutorial notebook runs (its figure is the workflow's)."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from rpr3alg.workflow.config import CONTRACT
from rpr3alg.workflow.stages import STAGES

from .helpers import ROOT


def test_docs_build_with_warnings_as_errors_and_cover_every_key_and_artifact(tmp_path):
    out = tmp_path / "html"
    p = subprocess.run([sys.executable, "-m", "sphinx", "-W", "-q", "-b", "html",
                        str(ROOT / "docs"), str(out)], capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == 0, p.stderr[-3000:]
    config = (out / "config.html").read_text()
    for key in CONTRACT:
        assert f">{key}<" in config.replace("<span class=\"pre\">", "").replace("</span>", ""), key
    artifacts = (out / "artifacts.html").read_text().replace("<span class=\"pre\">", "").replace(
        "</span>", "")
    for stage in STAGES.values():
        for pattern in stage.outputs.values():
            assert pattern.replace("{", "{").split("/")[-1] in artifacts, pattern
    assert "Manipulator" in (out / "api.html").read_text()


def test_the_tutorial_notebook_runs(tmp_path):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    nb = nbformat.read(ROOT / "docs" / "tutorial.ipynb", as_version=4)
    # the kernel is this interpreter's (ipykernel's kernel.json runs "python" from PATH)
    os.environ["PATH"] = str(Path(sys.executable).parent) + os.pathsep + os.environ["PATH"]
    client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()                  # raises on the first cell that fails (its asserts too)
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert any("image/png" in o.get("data", {}) for o in outputs)
    # each figure shown once: the cells that draw one (plot(), plot_cspace()) have one image
    for c in nb.cells:
        if c.cell_type == "code":
            images = sum("image/png" in o.get("data", {}) for o in c.get("outputs", []))
            draws = c.source.count(".plot(") + c.source.count(".plot_cspace(")
            assert images == min(draws, 1), (c.source, images)
    # the stages' log lines are not printed in the cells
    streams = "".join(o.get("text", "") for o in outputs if o.get("output_type") == "stream")
    assert "digits_used" not in streams and "rpr3alg" not in streams.lower(), streams[:500]
