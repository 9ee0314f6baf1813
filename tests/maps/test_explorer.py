"""The explorer page: built by the workflow after a sweep, self-contained, and
checked in a real headless browser (Debian's chromium; the test is skipped, saying so, where it
is missing): the page loads without errors, the slider's slice draws the sweep's cusp count, a
click draws as many assembly modes as the certified direct kinematics finds there."""
from __future__ import annotations

import re
import shutil
import subprocess
import sys
from fractions import Fraction

import pandas as pd
import pytest

from rpr3alg.core.errors import CertificationError
from rpr3alg.core.geometry import Geometry
from rpr3alg.maps.explorer import page, slider_values
from rpr3alg.steps.direct_kinematics import count_assembly_modes
from rpr3alg.workflow.provenance import copy_workflow

from ..helpers import SECOND

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def test_the_page_embeds_its_data_and_loads_nothing_from_outside():
    html = page({"geometry": {}, "counts": [], "critical": [], "slices": [], "sweep_slices": 0})
    assert '"sweep_slices":0' in html
    assert not re.search(r"(src|href)=\"(https?:)?//", html)
    assert "http://" not in html and "https://" not in html
    assert len(slider_values([Fraction(k) for k in range(1000)])) == 40


def _browse(path, query: str) -> tuple[str, str]:
    p = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu",
                        "--enable-logging=stderr", "--v=0", "--virtual-time-budget=5000",
                        "--dump-dom", f"file://{path}?{query}"], capture_output=True, text=True,
                       timeout=120)
    m = re.search(r'<pre id="status">([^<]*)</pre>', p.stdout)
    return (m.group(1) if m else ""), p.stderr


@pytest.mark.workflow
def test_explorer_in_a_headless_browser(tmp_path):
    if CHROMIUM is None:
        pytest.skip("chromium is not installed (.ci/run installs Debian's chromium when it can)")
    w = copy_workflow(tmp_path / "wf")
    (w / "sw.yaml").write_text(
        "geometries:\n  second: {A2x: 3, A3x: 1.1, A3y: 2.7, d1: 1.3, d2: 0.9, d3: 0.4}\n"
        "slices: []\ntrajectories: []\nconnect: []\nsweeps:\n"
        "  - {geometry: second, rho1: {from: 0.5, to: 5, step: 0.5}}\nsweep_batches: 2\n")
    p = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "2", "--configfile",
                        "sw.yaml"], cwd=w, capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr[-2000:]
    html = w / "results/second/explorer.html"
    sweep = pd.read_csv(w / "results/second/sweep.csv", dtype={"rho1": str})
    rho1s = slider_values([Fraction(x) for x in sweep["rho1"]])
    counts = dict(zip((Fraction(x) for x in sweep["rho1"]), sweep["cusps"]))
    g = Geometry.from_text("second", SECOND)
    for k in (0, len(rho1s) // 2, len(rho1s) - 1):
        status, log = _browse(html, f"slice={k}")
        assert status.startswith(f"slice {k}:"), (status, log[-1500:])
        assert f"cusps drawn = {counts[rho1s[k]]}" in status, status
        assert "Uncaught" not in log and "error" not in status, log[-1500:]
        # a click: the page's modes against the certified count at the same point
        for r2, r3 in (("2.5", "3"), ("4", "4.5"), ("5.5", "2.5")):
            try:
                n = count_assembly_modes(g, rho1s[k], Fraction(r2), Fraction(r3))
            except CertificationError:
                continue                                  # on a singular curve: no verdict
            status, _ = _browse(html, f"slice={k}&click={r2},{r3}")
            assert status.endswith(f"modes = {n}"), (rho1s[k], r2, r3, status)
