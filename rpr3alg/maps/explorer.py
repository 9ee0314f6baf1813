"""Stage ``explorer``: after a sweep, one self-contained HTML page to explore it
(``results/{geometry}/explorer.html``: no network, no external file, works from the file
system).

A slider over the sweep's values of ``rho1`` (every one, or evenly spaced ones when the sweep
has more than :data:`SLIDER_SLICES`) shows each slice's singular curves (traced at a coarse
tolerance), its cusps (the sweep's certified cusps) and its regions of assembly modes (a float
raster); a chart shows the cusp count over the whole sweep with the exact critical values; a
click on the joint slice draws the manipulator's assembly modes there (solved in the page in
floating point, for display: the certified modes are ``Slice.modes_at``). The data are embedded
as JSON; the drawing is plain JavaScript on canvases.
"""
from __future__ import annotations

import json
import math
from fractions import Fraction

import numpy as np
import pandas as pd

from ..core.artifacts import read_poly, write_atomic, write_sidecar
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from ..core.polys import DK as DK_RING, SLICE
from ..core.scale import default_box
from .curves import joint_coordinates, trace_singular_curve
from .modes import count_modes_float

SLIDER_SLICES = 40        # slices of the slider at most (evenly spaced over the sweep)
RASTER = 64               # pixels per side of each slice's mode raster
CURVE_POINTS = 600        # points per traced branch at most


def slider_values(rho1s: list[Fraction], cap: int = SLIDER_SLICES) -> list[Fraction]:
    """The sweep's values, or ``cap`` of them evenly spaced (the first and the last kept).

    >>> slider_values([Fraction(k) for k in range(1, 11)], 4)
    [Fraction(1, 1), Fraction(4, 1), Fraction(7, 1), Fraction(10, 1)]
    """
    if len(rho1s) <= cap:
        return list(rho1s)
    idx = sorted({round(k * (len(rho1s) - 1) / (cap - 1)) for k in range(cap)})
    return [rho1s[i] for i in idx]


def slice_data(g: Geometry, F1, DKpoly, rho1: Fraction, cusps: pd.DataFrame, count: int) -> dict:
    """What the page draws for one slice: box, curves, cusps, mode raster."""
    box = default_box(g, rho1)
    size = max(box[1] - box[0], box[3] - box[2])
    curves = []
    for b in trace_singular_curve(F1, g, rho1, size / 200):
        r2, r3 = joint_coordinates(g, float(rho1), b.alpha, b.theta)
        step = max(1, len(r2) // CURVE_POINTS)
        pts = np.column_stack([r2[::step], r3[::step]])
        if b.closed:
            pts = np.vstack([pts, pts[:1]])
        curves.append(np.round(pts, 4).tolist())
    lo2, hi2, lo3, hi3 = (float(x) for x in box)
    u2 = np.linspace(lo2, hi2, RASTER)
    u3 = np.linspace(lo3, hi3, RASTER)
    U2, U3 = np.meshgrid(u2, u3)
    modes = count_modes_float(DKpoly, g, rho1, U2, U3)
    return {"rho1": float(rho1), "rho1_text": canonical_decimal(rho1), "cusps": count,
            "box": [lo2, hi2, lo3, hi3], "curves": curves,
            "cusp_points": np.round(cusps[["rho2", "rho3"]].to_numpy(float), 6).tolist(),
            "modes": "".join(str(int(m)) for m in modes.ravel())}


def page(data: dict) -> str:
    """The HTML page with ``data`` embedded."""
    return HTML.replace("__DATA__", json.dumps(data, sort_keys=True, separators=(",", ":")))


def run(sweep: str, cusps: str, critical: str, F1: str, DK: str, geometry: Geometry,
        html: str, sidecar: str) -> dict:
    """The stage: the explorer page of a geometry's sweep."""
    g = geometry
    table = pd.read_csv(sweep, dtype={"rho1": str})
    every = pd.read_csv(cusps, dtype={"rho1": str})
    crit = pd.read_csv(critical, dtype={"rho1_lo": str, "rho1_hi": str})
    F1p, DKp = read_poly(F1, SLICE), read_poly(DK, DK_RING)
    table = table[pd.to_numeric(table["cusps"], errors="coerce").notna()]   # decided slices
    crit = crit[pd.to_numeric(crit["cusps_before"], errors="coerce").notna()
                & pd.to_numeric(crit["cusps_after"], errors="coerce").notna()]
    rho1s = [Fraction(x) for x in table["rho1"]]
    counts = dict(zip(rho1s, table["cusps"]))
    slices = []
    chosen = slider_values(rho1s)
    for k, r in enumerate(chosen, 1):
        rows = every[[Fraction(x) == r for x in every["rho1"]]]
        slices.append(slice_data(g, F1p, DKp, r, rows, int(counts[r])))
        print(f"explorer: slice {k}/{len(chosen)} (rho1 = {canonical_decimal(r)})", flush=True)
    data = {"geometry": {"name": g.name, "A2x": float(g.A2x), "A3x": float(g.A3x),
                         "A3y": float(g.A3y), "d1": float(g.d1), "p": float(g.p),
                         "h": math.sqrt(float(g.h2))},
            "counts": [[float(r), int(c)] for r, c in zip(rho1s, table["cusps"])],
            "critical": [[float(Fraction(a)), float(Fraction(b)), int(x), int(y)] for a, b, x, y in
                         zip(crit["rho1_lo"], crit["rho1_hi"], crit["cusps_before"],
                             crit["cusps_after"])],
            "slices": slices, "sweep_slices": len(rho1s)}
    write_atomic(html, page(data).encode())
    summary = {"slider_slices": len(slices), "sweep_slices": len(rho1s),
               "critical_values": len(crit)}
    write_sidecar(sidecar, "explorer", {"geometry": g.as_text(), "slider_slices": SLIDER_SLICES,
                                        "raster": RASTER},
                  inputs=[sweep, cusps, critical, F1, DK], outputs=[html], summary=summary)
    return summary


HTML = r"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>rpr3alg explorer</title>
<style>
body { font-family: sans-serif; margin: 12px; color: #222; }
#row { display: flex; gap: 12px; flex-wrap: wrap; }
canvas { border: 1px solid #bbb; }
#status { background: #f4f4f4; padding: 4px; }
.small { font-size: 12px; color: #555; }
</style></head>
<body>
<h2 id="title">rpr3alg explorer</h2>
<div><input id="slider" type="range" min="0" value="0" step="1" style="width: 640px">
<span id="label"></span></div>
<div id="row">
<div><canvas id="joint" width="520" height="520"></canvas>
<div class="small">Joint slice (rho2, rho3): regions shaded by the number of assembly modes
(float raster; white 0, light grey 2, dark grey 4, black 6), singular curves in red, certified
cusps circled. Click to draw the assembly modes of a point.</div></div>
<div><canvas id="manip" width="420" height="420"></canvas>
<div class="small" id="modes">Click on the joint slice.</div></div>
</div>
<canvas id="chart" width="960" height="220"></canvas>
<div class="small">Cusps of the sweep's slices over rho1 (certified); blue lines: the exact
critical values, where the count changes; orange: the slider's slice.</div>
<pre id="status">loading</pre>
<script>
"use strict";
const DATA = __DATA__;
const status = document.getElementById("status");
window.onerror = function (msg) { window.__error = msg; status.textContent = "error: " + msg; };
const G = DATA.geometry;
const GREYS = {0: "#ffffff", 2: "#d9d9d9", 4: "#8c8c8c", 6: "#262626"};
const slider = document.getElementById("slider");
slider.max = DATA.slices.length - 1;
document.getElementById("title").textContent =
  "rpr3alg explorer: " + G.name + " (" + DATA.slices.length + " of the sweep's " +
  DATA.sweep_slices + " slices)";
let current = 0, drawnCusps = 0, lastModes = null;

function toPixel(s, c, x, y) {
  const [lo2, hi2, lo3, hi3] = s.box;
  return [(x - lo2) / (hi2 - lo2) * c.width, c.height - (y - lo3) / (hi3 - lo3) * c.height];
}
function drawJoint() {
  const s = DATA.slices[current], c = document.getElementById("joint"), g = c.getContext("2d");
  const n = Math.round(Math.sqrt(s.modes.length));
  const w = c.width / n, h = c.height / n;
  for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) {
    g.fillStyle = GREYS[s.modes.charAt(i * n + j)] || "#ffffff";
    g.fillRect(j * w, c.height - (i + 1) * h, w + 0.5, h + 0.5);
  }
  g.strokeStyle = "#c0392b"; g.lineWidth = 1.2;
  for (const br of s.curves) {
    g.beginPath();
    br.forEach((p, k) => { const [x, y] = toPixel(s, c, p[0], p[1]);
                           if (k === 0) g.moveTo(x, y); else g.lineTo(x, y); });
    g.stroke();
  }
  g.strokeStyle = "#e74c3c"; g.lineWidth = 2;
  drawnCusps = 0;
  for (const p of s.cusp_points) {
    const [x, y] = toPixel(s, c, p[0], p[1]);
    g.beginPath(); g.arc(x, y, 7, 0, 2 * Math.PI); g.stroke(); drawnCusps += 1;
  }
  document.getElementById("label").textContent =
    "rho1 = " + s.rho1_text + ": " + drawnCusps + " cusps";
}
function drawChart() {
  const c = document.getElementById("chart"), g = c.getContext("2d");
  g.clearRect(0, 0, c.width, c.height);
  const xs = DATA.counts.map(p => p[0]), ys = DATA.counts.map(p => p[1]);
  const x0 = Math.min(...xs), x1 = Math.max(...xs), y1 = Math.max(2, ...ys);
  const X = x => 40 + (x - x0) / ((x1 - x0) || 1) * (c.width - 60);
  const Y = y => c.height - 25 - y / y1 * (c.height - 45);
  g.strokeStyle = "#888"; g.beginPath(); g.moveTo(40, Y(0)); g.lineTo(c.width - 20, Y(0));
  g.stroke();
  g.fillStyle = "#222"; g.font = "11px sans-serif";
  for (let y = 0; y <= y1; y += 2) g.fillText(String(y), 20, Y(y) + 4);
  g.fillText(String(x0), 40, c.height - 8); g.fillText(String(x1), c.width - 50, c.height - 8);
  g.strokeStyle = "#3b6fb6"; g.lineWidth = 1;
  for (const cr of DATA.critical) {
    if (cr[0] < x0 || cr[0] > x1) continue;
    g.beginPath(); g.moveTo(X(cr[0]), Y(0)); g.lineTo(X(cr[0]), Y(y1)); g.stroke();
  }
  g.strokeStyle = "#222"; g.lineWidth = 1.5; g.beginPath();
  DATA.counts.forEach((p, k) => { if (k === 0) g.moveTo(X(p[0]), Y(p[1]));
                                  else { g.lineTo(X(p[0]), Y(DATA.counts[k - 1][1]));
                                         g.lineTo(X(p[0]), Y(p[1])); } });
  g.stroke();
  const s = DATA.slices[current];
  g.fillStyle = "#e67e22"; g.beginPath(); g.arc(X(s.rho1), Y(s.cusps), 5, 0, 2 * Math.PI);
  g.fill();
}
// assembly modes of (rho1, rho2, rho3): B1 on the circle of radius rho1, B2 = B1 + d1 e(alpha)
// on the circle of radius rho2 around A2; the sign changes of |B3 - A3|^2 - rho3^2 over alpha
function modesAt(r1, r2, r3) {
  const N = 7200, out = [];
  function branch(al, sgn) {
    const cx = G.A2x - G.d1 * Math.cos(al), cy = -G.d1 * Math.sin(al);
    const d = Math.hypot(cx, cy);
    if (d === 0 || d > r1 + r2 || d < Math.abs(r1 - r2)) return null;
    const a = (r1 * r1 - r2 * r2 + d * d) / (2 * d), hh = Math.sqrt(Math.max(r1 * r1 - a * a, 0));
    const bx = a * cx / d - sgn * hh * cy / d, by = a * cy / d + sgn * hh * cx / d;
    const b3x = bx + G.p * Math.cos(al) - G.h * Math.sin(al) - G.A3x;
    const b3y = by + G.p * Math.sin(al) + G.h * Math.cos(al) - G.A3y;
    return {f: b3x * b3x + b3y * b3y - r3 * r3, x: bx, y: by};
  }
  for (const sgn of [1, -1]) {
    let prev = null, prevAl = 0;
    for (let k = 0; k <= N; k++) {
      const al = -Math.PI + 2 * Math.PI * k / N, v = branch(al, sgn);
      if (v && prev && prev.f * v.f < 0) {
        let lo = prevAl, hi = al, flo = prev.f;
        for (let it = 0; it < 50; it++) {
          const mid = (lo + hi) / 2, m = branch(mid, sgn);
          if (!m) break;
          if (flo * m.f <= 0) hi = mid; else { lo = mid; flo = m.f; }
        }
        const m = branch((lo + hi) / 2, sgn);
        if (m) out.push({alpha: (lo + hi) / 2, x: m.x, y: m.y});
      }
      prev = v; prevAl = al;
    }
  }
  return out;
}
function drawModes(r2, r3) {
  const s = DATA.slices[current], ms = modesAt(s.rho1, r2, r3);
  lastModes = ms.length;
  const c = document.getElementById("manip"), g = c.getContext("2d");
  g.clearRect(0, 0, c.width, c.height);
  const A = [[0, 0], [G.A2x, 0], [G.A3x, G.A3y]];
  const pts = A.slice();
  const poses = ms.map(m => { const B1 = [m.x, m.y];
    const B2 = [m.x + G.d1 * Math.cos(m.alpha), m.y + G.d1 * Math.sin(m.alpha)];
    const B3 = [m.x + G.p * Math.cos(m.alpha) - G.h * Math.sin(m.alpha),
                m.y + G.p * Math.sin(m.alpha) + G.h * Math.cos(m.alpha)];
    pts.push(B1, B2, B3); return [B1, B2, B3]; });
  const xs = pts.map(p => p[0]), ys = pts.map(p => p[1]);
  const lo = [Math.min(...xs), Math.min(...ys)], span = Math.max(Math.max(...xs) - lo[0],
                                                                 Math.max(...ys) - lo[1]) || 1;
  const P = p => [20 + (p[0] - lo[0]) / span * (c.width - 40),
                  c.height - 20 - (p[1] - lo[1]) / span * (c.height - 40)];
  g.fillStyle = "#dddddd"; g.strokeStyle = "#000"; g.beginPath();
  A.forEach((p, k) => { const q = P(p); if (k === 0) g.moveTo(...q); else g.lineTo(...q); });
  g.closePath(); g.fill(); g.stroke();
  const colours = ["#e67e22", "#2980b9", "#27ae60", "#8e44ad", "#c0392b", "#16a085"];
  poses.forEach((B, k) => {
    g.strokeStyle = colours[k % 6]; g.lineWidth = 2;
    for (let i = 0; i < 3; i++) { g.beginPath(); g.moveTo(...P(A[i])); g.lineTo(...P(B[i]));
                                  g.stroke(); }
    g.fillStyle = colours[k % 6] + "55"; g.beginPath();
    B.forEach((p, i) => { const q = P(p); if (i === 0) g.moveTo(...q); else g.lineTo(...q); });
    g.closePath(); g.fill(); g.stroke();
  });
  document.getElementById("modes").textContent = ms.length + " assembly modes at (rho2, rho3) = ("
    + r2.toFixed(3) + ", " + r3.toFixed(3) + ") (solved in the page, for display)";
  report();
}
function report() {
  if (window.__error) return;
  status.textContent = "slice " + current + ": rho1 = " + DATA.slices[current].rho1_text +
    ", cusps drawn = " + drawnCusps + (lastModes === null ? "" : ", modes = " + lastModes);
}
function show(k) { current = k; slider.value = k; drawJoint(); drawChart(); report(); }
slider.addEventListener("input", () => show(Number(slider.value)));
document.getElementById("joint").addEventListener("click", ev => {
  const s = DATA.slices[current], c = ev.target, r = c.getBoundingClientRect();
  const [lo2, hi2, lo3, hi3] = s.box;
  drawModes(lo2 + (ev.clientX - r.left) / c.width * (hi2 - lo2),
            lo3 + (c.height - (ev.clientY - r.top)) / c.height * (hi3 - lo3));
});
const q = new URLSearchParams(window.location.search);
show(Math.min(Number(q.get("slice") || 0), DATA.slices.length - 1));
if (q.get("click")) { const [a, b] = q.get("click").split(",").map(Number); drawModes(a, b); }
</script>
</body></html>
"""
