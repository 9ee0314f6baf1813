"""Stage ``explorer``: after a sweep, one self-contained HTML page to explore it
(``results/{geometry}/explorer.html``: no network, no external file, works from the file
system). It is drawn with plotly, whose JavaScript (``plotly.min.js``, about 4.8 MB) is inlined.

What the page shows, for every slice of the sweep (none left out: a long sweep gets coarser
rasters and thinner curves, :func:`thinning`):

* the joint slice ``(rho2, rho3)`` in length units: regions shaded by the number of assembly
  modes (a float raster, for display), the singular curves (traced at a coarse tolerance), the
  sweep's certified cusps circled and labelled; hovering reads ``rho2, rho3``, the mode count
  and the nearest cusp; zoom and pan with the mouse, double-click to reset;
* a slider and a play button over every slice of the sweep;
* a click on the joint slice marks the point and draws the manipulator's assembly modes there
  (solved in the page in floating point, for display: the certified modes are
  ``Slice.modes_at``);
* the chart of the cusp count over ``rho1`` with each exact critical value drawn and labelled
  (its value and the counts before and after); a click on it goes to the nearest slice;
* every chart downloads as PNG from its tool bar (the camera icon).

URL parameters (for links and for the tests):

``?slice=K``
    open on slice ``K`` (0-based, in the sweep's order of ``rho1``);
``click=R2,R3``
    as if the joint slice were clicked at ``(rho2, rho3) = (R2, R3)``;
``hover=R2,R3``
    write the hover readout of that point in the status line;
``play=1``
    play through every slice once, from the one shown.

The status line at the bottom (``<pre id="status">``) says what is drawn:
``slice K: rho1 = ..., cusps drawn = N[, modes = M]`` and, after a hover or a play, what it read.
"""
from __future__ import annotations

import json
import math
import shutil
import subprocess
from fractions import Fraction
from pathlib import Path

import numpy as np
import pandas as pd

from ..core.artifacts import read_poly, write_atomic, write_sidecar
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from ..core.polys import DK as DK_RING, SLICE
from ..core.scale import default_box
from .curves import joint_coordinates, trace_singular_curve
from .modes import count_modes_float

RASTER = 64               # pixels per side of each slice's mode raster, at most
CURVE_POINTS = 600        # points per traced branch, at most
#: What the page holds over all its slices at most: raster pixels and curve points (a long
#: sweep keeps every slice, each drawn coarser).
PIXEL_BUDGET = 40 * RASTER ** 2
POINT_BUDGET = 40 * 4 * CURVE_POINTS


def thinning(slices: int) -> tuple[int, int]:
    """The raster side and the points per branch of each of ``slices`` slices: the finest
    within the page's budgets, never below 16 pixels and 60 points.

    >>> thinning(10), thinning(40), thinning(1000)
    ((64, 600), (64, 600), (16, 60))
    """
    n = max(1, slices)
    side = int(min(RASTER, max(16, math.isqrt(PIXEL_BUDGET // n))))
    points = int(min(CURVE_POINTS, max(60, POINT_BUDGET // (4 * n))))
    return side, points


def slider_values(rho1s: list[Fraction]) -> list[Fraction]:
    """The slices of the page: every value of the sweep, in order (none left out).

    >>> slider_values([Fraction(3), Fraction(1), Fraction(2)])
    [Fraction(1, 1), Fraction(2, 1), Fraction(3, 1)]
    """
    return sorted(rho1s)


def slice_data(g: Geometry, F1, DKpoly, rho1: Fraction, cusps: pd.DataFrame, count: int,
               raster: int = RASTER, points: int = CURVE_POINTS) -> dict:
    """What the page draws for one slice: box, curves, cusps (labels and points), mode
    raster of ``raster`` pixels a side, at most ``points`` points a branch."""
    box = default_box(g, rho1)
    size = max(box[1] - box[0], box[3] - box[2])
    curves = []
    # the tracing's tolerance follows the points a branch keeps (a long sweep: coarser curves,
    # about half the time a slice)
    for b in trace_singular_curve(F1, g, rho1, size / max(20, min(200, points // 3))):
        r2, r3 = joint_coordinates(g, float(rho1), b.alpha, b.theta)
        step = max(1, -(-len(r2) // points))
        pts = np.column_stack([r2[::step], r3[::step]])
        if b.closed:
            pts = np.vstack([pts, pts[:1]])
        curves.append(np.round(pts, 4).tolist())
    lo2, hi2, lo3, hi3 = (float(x) for x in box)
    u2 = np.linspace(lo2, hi2, raster)
    u3 = np.linspace(lo3, hi3, raster)
    U2, U3 = np.meshgrid(u2, u3)
    modes = count_modes_float(DKpoly, g, rho1, U2, U3)
    labels = [str(x) for x in cusps["cusp"]] if "cusp" in cusps.columns else \
        [str(k + 1) for k in range(len(cusps))]
    return {"rho1": float(rho1), "rho1_text": canonical_decimal(rho1), "cusps": count,
            "box": [lo2, hi2, lo3, hi3], "curves": curves, "cusp_labels": labels,
            "cusp_points": np.round(cusps[["rho2", "rho3"]].to_numpy(float), 6).tolist(),
            "modes": "".join(str(int(m)) for m in modes.ravel())}


def plotly_js() -> str:
    """plotly.js as the installed plotly package ships it (inlined: the page works offline)."""
    from plotly.offline import get_plotlyjs
    return get_plotlyjs()


def plotly_version() -> str:
    import plotly
    return plotly.__version__


def page(data: dict) -> str:
    """The HTML page with ``data`` and plotly.js embedded."""
    js = plotly_js().replace("</script", "<\\/script")
    return (HTML.replace("__PLOTLY__", js)
            .replace("__DATA__", json.dumps(data, sort_keys=True, separators=(",", ":"))))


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
    chosen = slider_values(rho1s)
    side, points = thinning(len(chosen))
    cusp_rho1 = [Fraction(x) for x in every["rho1"]]
    slices = []
    step = max(1, len(chosen) // 20)       # about 20 progress lines, whatever the sweep
    for k, r in enumerate(chosen, 1):
        rows = every[[x == r for x in cusp_rho1]]
        slices.append(slice_data(g, F1p, DKp, r, rows, int(counts[r]), side, points))
        if k % step == 0 or k == len(chosen):
            print(f"explorer: slice {k}/{len(chosen)} (rho1 = {canonical_decimal(r)})",
                  flush=True)
    data = {"geometry": {"name": g.name, "A2x": float(g.A2x), "A3x": float(g.A3x),
                         "A3y": float(g.A3y), "d1": float(g.d1), "p": float(g.p),
                         "h": math.sqrt(float(g.h2))},
            "counts": [[float(r), int(c)] for r, c in sorted(zip(rho1s, table["cusps"]))],
            "critical": [[float(Fraction(a)), float(Fraction(b)), int(x), int(y)] for a, b, x, y in
                         zip(crit["rho1_lo"], crit["rho1_hi"], crit["cusps_before"],
                             crit["cusps_after"])],
            "critical_text": [canonical_decimal((Fraction(a) + Fraction(b)) / 2)
                              if Fraction(a) != Fraction(b) else canonical_decimal(Fraction(a))
                              for a, b in zip(crit["rho1_lo"], crit["rho1_hi"])],
            "slices": slices, "sweep_slices": len(rho1s)}
    write_atomic(html, page(data).encode())
    summary = {"slices": len(slices), "sweep_slices": len(rho1s),
               "critical_values": len(crit), "raster": side, "curve_points": points,
               "bytes": Path(html).stat().st_size}
    write_sidecar(sidecar, "explorer", {"geometry": g.as_text(), "raster": side,
                                        "curve_points": points,
                                        "plotly": plotly_version()},
                  inputs=[sweep, cusps, critical, F1, DK], outputs=[html], summary=summary)
    return summary


def chromium() -> str | None:
    """The headless browser the tests and :func:`screenshot` use (Debian's ``chromium``)."""
    return shutil.which("chromium") or shutil.which("chromium-browser")


def browse(html, query: str = "", budget_ms: int = 8000, screenshot_png=None,
           size: tuple[int, int] = (1280, 1180)) -> tuple[str, str]:
    """Open the page ``html`` with ``query`` in headless chromium: the text of its status line
    and the browser's log; with ``screenshot_png``, a screenshot of ``size`` pixels instead of
    the page's DOM (status then empty)."""
    exe = chromium()
    if exe is None:
        raise FileNotFoundError("chromium is not installed (apt-get install chromium)")
    url = f"file://{Path(html).resolve()}" + (f"?{query}" if query else "")
    argv = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
            "--enable-logging=stderr", "--v=0", f"--virtual-time-budget={budget_ms}",
            f"--window-size={size[0]},{size[1]}"]
    argv += [f"--screenshot={Path(screenshot_png).resolve()}"] if screenshot_png else \
        ["--dump-dom"]
    p = subprocess.run(argv + [url], capture_output=True, text=True, timeout=600)
    import re
    m = re.search(r'<pre id="status">([^<]*)</pre>', p.stdout)
    return (m.group(1) if m else ""), p.stderr


HTML = r"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>rpr3alg explorer</title>
<style>
body { font-family: sans-serif; margin: 12px; color: #222; }
#row { display: flex; gap: 8px; flex-wrap: wrap; }
#controls { display: flex; gap: 10px; align-items: center; margin: 6px 0; }
#status { background: #f4f4f4; padding: 4px; white-space: pre-wrap; }
#readout { font-family: monospace; font-size: 13px; min-height: 1.4em; }
.small { font-size: 12px; color: #555; max-width: 1240px; }
</style>
<script>__PLOTLY__</script>
</head>
<body>
<h2 id="title">rpr3alg explorer</h2>
<div id="controls"><button id="play" type="button">&#9654; play</button>
<input id="slider" type="range" min="0" value="0" step="1" style="width: 720px">
<span id="label"></span></div>
<div id="readout">hover over the joint slice to read rho2, rho3, the modes, the nearest cusp</div>
<div id="row"><div id="joint" style="width: 660px; height: 600px"></div>
<div id="manip" style="width: 560px; height: 600px"></div></div>
<div id="chart" style="width: 1230px; height: 300px"></div>
<div class="small">Joint slice: regions shaded by the number of assembly modes (a float raster,
for display: white 0, light grey 2, dark grey 4, black 6), singular curves in red, the sweep's
certified cusps circled. Click a point to draw its assembly modes (solved in the page in floating
point). Chart: the certified cusp count of every slice of the sweep over rho1; dotted lines: the
exact critical values, where the count changes. Tool bars: zoom, pan, reset, PNG download.
URL parameters: ?slice=K, click=R2,R3, hover=R2,R3, play=1 (see the module docstring).</div>
<pre id="status">loading</pre>
<script>
"use strict";
const DATA = __DATA__;
const status = document.getElementById("status");
window.onerror = function (msg) { window.__error = msg; status.textContent = "error: " + msg; };
const G = DATA.geometry, S = DATA.slices;
const GREYS = [[0, "#ffffff"], [0.25, "#ffffff"], [0.25, "#d0d0d0"], [0.5, "#d0d0d0"],
               [0.5, "#7a7a7a"], [0.75, "#7a7a7a"], [0.75, "#101010"], [1, "#101010"]];
const CONFIG = {responsive: false, displaylogo: false, scrollZoom: true,
                toImageButtonOptions: {format: "png", scale: 2},
                modeBarButtonsToRemove: ["lasso2d", "select2d", "autoScale2d",
                                         "toggleSpikelines", "hoverClosestCartesian",
                                         "hoverCompareCartesian"]};
const slider = document.getElementById("slider");
slider.max = S.length - 1;
document.getElementById("title").textContent = "rpr3alg explorer: " + G.name + " (" +
  S.length + " slices, every slice of the sweep's " + DATA.sweep_slices + ")";
let current = 0, drawnCusps = 0, lastModes = null, clicked = null, note = "", timer = null;

function axis(title, extra) {
  return Object.assign({title: {text: title}, ticks: "outside", showline: true, mirror: true,
                        linecolor: "#444", zeroline: false}, extra || {});
}
function raster(s) {
  const n = Math.round(Math.sqrt(s.modes.length)), z = [];
  for (let i = 0; i < n; i++) {
    const row = [];
    for (let j = 0; j < n; j++) row.push(Number(s.modes.charAt(i * n + j)));
    z.push(row);
  }
  const [lo2, hi2, lo3, hi3] = s.box, xs = [], ys = [];
  for (let j = 0; j < n; j++) xs.push(lo2 + (hi2 - lo2) * j / (n - 1));
  for (let i = 0; i < n; i++) ys.push(lo3 + (hi3 - lo3) * i / (n - 1));
  return {z: z, x: xs, y: ys, n: n};
}
function modeAt(s, r2, r3) {         // the raster's count at a point (nearest pixel)
  const R = raster(s), [lo2, hi2, lo3, hi3] = s.box;
  const j = Math.round((r2 - lo2) / (hi2 - lo2) * (R.n - 1));
  const i = Math.round((r3 - lo3) / (hi3 - lo3) * (R.n - 1));
  if (i < 0 || j < 0 || i >= R.n || j >= R.n) return null;
  return R.z[i][j];
}
function nearestCusp(s, r2, r3) {
  let best = null;
  s.cusp_points.forEach((p, k) => {
    const d = Math.hypot(p[0] - r2, p[1] - r3);
    if (best === null || d < best.d) best = {d: d, label: s.cusp_labels[k], p: p};
  });
  return best;
}
function readout(r2, r3) {
  const s = S[current], m = modeAt(s, r2, r3), c = nearestCusp(s, r2, r3);
  return "rho2 = " + r2.toFixed(4) + ", rho3 = " + r3.toFixed(4) + ", modes = " +
    (m === null ? "outside the raster" : m) + ", nearest cusp = " + (c === null ? "none" :
    c.label + " (" + c.p[0].toFixed(4) + ", " + c.p[1].toFixed(4) + ") at distance " +
    c.d.toFixed(4));
}
function jointTraces(s) {
  const R = raster(s), cx = [], cy = [];
  for (const br of s.curves) { for (const p of br) { cx.push(p[0]); cy.push(p[1]); }
                               cx.push(null); cy.push(null); }
  const traces = [
    {type: "heatmap", x: R.x, y: R.y, z: R.z, zmin: 0, zmax: 6, colorscale: GREYS,
     showscale: false, name: "modes",
     hovertemplate: "rho2 = %{x:.4f}<br>rho3 = %{y:.4f}<br>modes = %{z}<extra></extra>"},
    {type: "scatter", mode: "lines", x: cx, y: cy, name: "singular curves",
     line: {color: "#c0392b", width: 1.4}, hoverinfo: "skip"},
    {type: "scatter", mode: "markers+text", name: "cusps",
     x: s.cusp_points.map(p => p[0]), y: s.cusp_points.map(p => p[1]), text: s.cusp_labels,
     textposition: "top right", textfont: {color: "#1f4e9c", size: 13},
     marker: {size: 13, color: "rgba(0,0,0,0)", line: {color: "#1f4e9c", width: 2}},
     hovertemplate: "cusp %{text}<br>rho2 = %{x:.6f}<br>rho3 = %{y:.6f}<extra></extra>"}];
  traces.push({type: "scatter", mode: "markers", name: "clicked point",
               x: clicked ? [clicked[0]] : [], y: clicked ? [clicked[1]] : [],
               marker: {symbol: "x-thin", size: 16, line: {color: "#e67e22", width: 3}},
               hovertemplate: "clicked<br>rho2 = %{x:.4f}<br>rho3 = %{y:.4f}<extra></extra>"});
  return traces;
}
function drawJoint() {
  const s = S[current], [lo2, hi2, lo3, hi3] = s.box;
  const layout = {title: {text: "joint slice, rho1 = " + s.rho1_text + ": " +
                          s.cusp_points.length + " cusps", x: 0.02, xanchor: "left"},
                  margin: {l: 70, r: 20, t: 50, b: 60}, showlegend: false, uirevision: "joint",
                  xaxis: axis("rho2 (length units)", {range: [lo2, hi2]}),
                  yaxis: axis("rho3 (length units)", {range: [lo3, hi3], scaleanchor: "x"}),
                  hovermode: "closest"};
  Plotly.react("joint", jointTraces(s), layout, CONFIG);
  drawnCusps = s.cusp_points.length;
  document.getElementById("label").textContent =
    "slice " + (current + 1) + " of " + S.length + ": rho1 = " + s.rho1_text + ", " +
    drawnCusps + " cusps";
}
function drawChart() {
  const xs = DATA.counts.map(p => p[0]), ys = DATA.counts.map(p => p[1]);
  const top = Math.max(2, ...ys) + 1, shapes = [], notes = [], cx = [], cy = [], ct = [];
  // each critical value: a dotted line, a short label (staggered over four rows above the
  // chart, so that close values stay readable) and the exact value on hover
  DATA.critical.forEach((cr, k) => {
    const x = (cr[0] + cr[1]) / 2;
    shapes.push({type: "line", x0: x, x1: x, y0: 0, y1: top, line: {color: "#3b6fb6",
                 width: 1, dash: "dot"}});
    notes.push({x: x, y: 1, yref: "paper", yshift: 4 + 13 * (k % 4), showarrow: false,
                yanchor: "bottom", font: {size: 9, color: "#3b6fb6"},
                text: Number(x.toPrecision(5)) + ": " + cr[2] + "\u2192" + cr[3]});
    for (let y = 0; y <= top; y += 0.5) {
      cx.push(x); cy.push(y);
      ct.push("critical rho1 = " + DATA.critical_text[k] + "<br>cusps " + cr[2] + " \u2192 " +
              cr[3]);
    }
  });
  const s = S[current];
  const traces = [
    {type: "scatter", mode: "lines+markers", x: xs, y: ys, line: {shape: "hv", color: "#222"},
     marker: {size: 4}, name: "cusps",
     hovertemplate: "rho1 = %{x}<br>cusps = %{y}<extra></extra>"},
    {type: "scatter", mode: "markers", x: [s.rho1], y: [s.cusps], name: "this slice",
     marker: {size: 12, color: "#e67e22"}, hoverinfo: "skip"},
    {type: "scatter", mode: "markers", x: cx, y: cy, text: ct, name: "critical values",
     marker: {size: 8, opacity: 0}, hovertemplate: "%{text}<extra></extra>"}];
  Plotly.react("chart", traces, {
    margin: {l: 60, r: 20, t: 80, b: 50}, showlegend: false, shapes: shapes, annotations: notes,
    xaxis: axis("rho1 (length units)"), yaxis: axis("cusps", {range: [0, top], dtick: 2}),
    uirevision: "chart"}, CONFIG);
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
const COLOURS = ["#e67e22", "#2980b9", "#27ae60", "#8e44ad", "#c0392b", "#16a085"];
function drawManipulator() {
  const A = [[0, 0], [G.A2x, 0], [G.A3x, G.A3y]], traces = [];
  traces.push({type: "scatter", mode: "lines+markers", fill: "toself", name: "base",
               x: [A[0][0], A[1][0], A[2][0], A[0][0]], y: [A[0][1], A[1][1], A[2][1], A[0][1]],
               line: {color: "#000"}, fillcolor: "#dddddd", hovertemplate: "base<extra></extra>"});
  let title = "click on the joint slice to draw its assembly modes";
  if (clicked) {
    const s = S[current], ms = modesAt(s.rho1, clicked[0], clicked[1]);
    lastModes = ms.length;
    ms.forEach((m, k) => {
      const B = [[m.x, m.y], [m.x + G.d1 * Math.cos(m.alpha), m.y + G.d1 * Math.sin(m.alpha)],
                 [m.x + G.p * Math.cos(m.alpha) - G.h * Math.sin(m.alpha),
                  m.y + G.p * Math.sin(m.alpha) + G.h * Math.cos(m.alpha)]];
      const lx = [], ly = [];
      for (let i = 0; i < 3; i++) {
        lx.push(A[i][0], B[i][0], null); ly.push(A[i][1], B[i][1], null);
      }
      const name = "mode " + (k + 1) + ", alpha = " + (m.alpha * 180 / Math.PI).toFixed(2) + " deg";
      traces.push({type: "scatter", mode: "lines", x: lx, y: ly, name: name,
                   line: {color: COLOURS[k % 6], width: 2},
                   hovertemplate: name + "<extra></extra>"});
      traces.push({type: "scatter", mode: "lines", fill: "toself", name: name,
                   x: [B[0][0], B[1][0], B[2][0], B[0][0]], y: [B[0][1], B[1][1], B[2][1], B[0][1]],
                   line: {color: COLOURS[k % 6], width: 2}, fillcolor: COLOURS[k % 6] + "44",
                   hovertemplate: name + "<extra></extra>"});
    });
    title = ms.length + " assembly modes at (rho2, rho3) = (" + clicked[0].toFixed(3) + ", " +
      clicked[1].toFixed(3) + ")";
  }
  Plotly.react("manip", traces, {title: {text: title, font: {size: 14}, x: 0.02,
                                  xanchor: "left"}, showlegend: false,
    margin: {l: 60, r: 20, t: 50, b: 60}, xaxis: axis("x (length units)"),
    yaxis: axis("y (length units)", {scaleanchor: "x"}), hovermode: "closest"}, CONFIG);
}
function report() {
  if (window.__error) return;
  status.textContent = "slice " + current + ": rho1 = " + S[current].rho1_text +
    ", cusps drawn = " + drawnCusps + (note ? "; " + note : "") +
    (lastModes === null ? "" : ", modes = " + lastModes);
}
function show(k) {
  current = Math.max(0, Math.min(S.length - 1, k)); slider.value = current;
  lastModes = null;
  drawJoint(); drawChart(); drawManipulator(); report();
}
function click(r2, r3) { clicked = [r2, r3]; show(current); }
function play(done) {
  const button = document.getElementById("play");
  if (timer !== null) {
    clearInterval(timer); timer = null; button.innerHTML = "&#9654; play"; return;
  }
  let k = current === S.length - 1 ? 0 : current, seen = 0;
  button.innerHTML = "&#10074;&#10074; pause";
  show(k); seen = 1;
  timer = setInterval(() => {
    if (k >= S.length - 1) {
      clearInterval(timer); timer = null; button.innerHTML = "&#9654; play";
      note = "played " + seen + " slices"; report(); if (done) done(); return;
    }
    k += 1; seen += 1; show(k);
  }, 120);
}
slider.addEventListener("input", () => show(Number(slider.value)));
document.getElementById("play").addEventListener("click", () => play());
const q = new URLSearchParams(window.location.search);
show(Number(q.get("slice") || 0));
const jointDiv = document.getElementById("joint"), chartDiv = document.getElementById("chart");
jointDiv.on("plotly_click", ev => { const p = ev.points[0]; click(p.x, p.y); });
jointDiv.on("plotly_hover", ev => {
  const p = ev.points[0]; document.getElementById("readout").textContent = readout(p.x, p.y); });
chartDiv.on("plotly_click", ev => {
  const x = ev.points[0].x; let best = 0;
  S.forEach((s, k) => { if (Math.abs(s.rho1 - x) < Math.abs(S[best].rho1 - x)) best = k; });
  show(best); });
if (q.get("click")) { const [a, b] = q.get("click").split(",").map(Number); click(a, b); }
if (q.get("hover")) {
  const [a, b] = q.get("hover").split(",").map(Number);
  const text = readout(a, b);
  document.getElementById("readout").textContent = text; note = "hover: " + text; report();
}
if (q.get("play")) play();
</script>
</body></html>
"""
