"""The explorer page: built by the workflow after a sweep, self-contained (plotly.js inlined,
nothing loaded from outside), and checked in a real headless browser (Debian's chromium; the
test is skipped, saying so, where it is missing): the page loads without errors, holds every
slice of the sweep, each slice draws the sweep's cusp count, a click draws as many assembly
modes as the certified direct kinematics finds there, the hover readout gives the mode count
of the certified direct kinematics and the nearest certified cusp, play visits every slice,
and a screenshot shows the page drawn."""
from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from fractions import Fraction

import numpy as np
import pandas as pd
import pytest

from rpr3alg.core.errors import CertificationError
from rpr3alg.core.geometry import Geometry
from rpr3alg.core.scale import default_box
from rpr3alg.maps.explorer import (PIXEL_BUDGET, POINT_BUDGET, browse, chromium, page,
                                   plotly_js, slider_values, thinning)
from rpr3alg.steps.direct_kinematics import count_assembly_modes
from rpr3alg.workflow.provenance import copy_workflow

from ..helpers import SECOND


def test_the_page_embeds_plotly_and_its_data_and_loads_nothing_from_outside():
    html = page({"geometry": {}, "counts": [], "critical": [], "slices": [], "sweep_slices": 0})
    assert '"sweep_slices":0' in html and "Plotly" in html and len(html) > 1_000_000
    js = plotly_js().replace("</script", "<\\/script")
    assert html.count(js) == 1                       # plotly.js inlined once, as shipped
    ours = html.replace(js, "")                      # (its code holds links, never loaded)
    assert not re.search(r"<script[^>]*\bsrc=", ours) and "<link" not in ours
    assert not re.search(r"(src|href)=\"(https?:)?//", ours) and "http" not in ours
    assert page({"slices": []}) == page({"slices": []})          # the same bytes each time


def test_every_slice_of_a_sweep_is_kept_and_long_sweeps_are_thinned():
    rho1s = [Fraction(k, 7) for k in range(1000, 0, -1)]
    assert slider_values(rho1s) == sorted(rho1s)                  # all 1000, in order
    last = None
    for n in (1, 10, 40, 41, 200, 1000, 10_000):
        side, points = thinning(n)
        assert 16 <= side <= 64 and 60 <= points <= 600
        assert side * side * n <= PIXEL_BUDGET or side == 16
        assert points * 4 * n <= POINT_BUDGET or points == 60
        if last is not None:
            assert side <= last[0] and points <= last[1]            # never finer for more
        last = (side, points)


def _hover_fields(status: str) -> dict:
    """The hover readout of the status line: rho2, rho3, modes, nearest cusp."""
    m = re.search(r"hover: rho2 = (\S+), rho3 = (\S+), modes = ([^,]+), nearest cusp = "
                  r"([^ ,]+)", status)
    assert m, status
    return dict(zip(("rho2", "rho3", "modes", "nearest cusp"), m.groups()))


@pytest.mark.workflow
def test_explorer_in_a_headless_browser(tmp_path):
    if chromium() is None:
        pytest.skip("chromium is not installed (.ci/run installs Debian's chromium when it can)")
    w = copy_workflow(tmp_path / "wf")
    (w / "sw.yaml").write_text(
        "geometries:\n  second: {A2x: 3, A3x: 1.1, A3y: 2.7, d1: 1.3, d2: 0.9, d3: 0.4}\n"
        "slices: []\ntrajectories: []\nconnect: []\nsweeps:\n"
        "  - {geometry: second, rho1: {from: 0.5, to: 5, step: 0.5}}\nsweep_batches: 2\n")
    p = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "2", "--configfile",
                        "sw.yaml"], cwd=w, capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr[-2000:]
    check_page(w / "results/second", Geometry.from_text("second", SECOND))


def check_page(folder, g: Geometry) -> None:
    """The explorer page of ``folder`` (a geometry's results after a sweep) in headless
    chromium, one page load a slice (a browser start is slow on a busy machine): the slice's
    cusps, a click's modes and a hover's readout, then play and a screenshot."""
    html = folder / "explorer.html"
    side = json.loads((folder / "explorer.json").read_text())["summary"]["raster"]
    sweep = pd.read_csv(folder / "sweep.csv", dtype={"rho1": str})
    cusps = pd.read_csv(folder / "sweep_cusps.csv", dtype={"rho1": str})
    rho1s = slider_values([Fraction(x) for x in sweep["rho1"]])
    assert len(rho1s) == len(sweep)                               # every slice
    counts = dict(zip((Fraction(x) for x in sweep["rho1"]), sweep["cusps"]))
    clicks = (("2.5", "3"), ("4", "4.5"), ("5.5", "2.5"))
    nodes = ((side // 3, side // 2), (side // 2, side // 4), (2 * side // 3, side // 3))
    hovered = 0
    for n_k, k in enumerate((0, len(rho1s) // 2, len(rho1s) - 1)):
        r2, r3 = clicks[n_k]
        # hover on a node of the raster: its count is the certified count there (a second
        # route); the nearest cusp is the nearest of the sweep's certified cusps of the slice
        lo2, hi2, lo3, hi3 = (float(x) for x in default_box(g, rho1s[k]))
        i, j = nodes[n_k]
        x2 = lo2 + (hi2 - lo2) * j / (side - 1)
        x3 = lo3 + (hi3 - lo3) * i / (side - 1)
        status, log = browse(html, f"slice={k}&hover={x2!r},{x3!r}&click={r2},{r3}")
        assert status.startswith(f"slice {k}:"), (status, log[-1500:])
        assert f"cusps drawn = {counts[rho1s[k]]}" in status, status
        assert "Uncaught" not in log and "error" not in status, log[-1500:]
        # the click: the page's modes against the certified count at the same point
        try:
            n = count_assembly_modes(g, rho1s[k], Fraction(r2), Fraction(r3))
            assert status.endswith(f"modes = {n}"), (rho1s[k], r2, r3, status)
        except CertificationError:
            pass                                          # on a singular curve: no verdict
        got = _hover_fields(status)
        assert float(got["rho2"]) == pytest.approx(x2, abs=1e-4)
        mine = cusps[[Fraction(x) == rho1s[k] for x in cusps["rho1"]]]
        if len(mine):
            d = np.hypot(mine["rho2"].astype(float) - x2, mine["rho3"].astype(float) - x3)
            assert got["nearest cusp"].strip() == str(mine["cusp"].iloc[int(np.argmin(d))])
        try:
            n = count_assembly_modes(g, rho1s[k], Fraction(x2), Fraction(x3))
        except CertificationError:
            continue
        assert int(got["modes"]) == n, (x2, x3, status)
        hovered += 1
    assert hovered
    # play: every slice visited, ending on the last
    status, log = browse(html, "slice=0&play=1", budget_ms=4000 + 250 * len(rho1s))
    assert f"played {len(rho1s)} slices" in status and status.startswith(
        f"slice {len(rho1s) - 1}:"), (status, log[-1500:])
    # the screenshot (docs/explorer.png is one, taken the same way): drawn, not blank
    import matplotlib.image as mpimg
    shot = folder / "explorer_screenshot.png"
    browse(html, f"slice={len(rho1s) // 2}&click=2.5,3", screenshot_png=shot)
    img = mpimg.imread(shot)
    assert img.shape[0] > 800 and img.shape[1] > 1000
    assert len(np.unique(img.reshape(-1, img.shape[2]), axis=0)) > 50 and math.isfinite(
        float(img.std())) and float(img.std()) > 0.05
