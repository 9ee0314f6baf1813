"""Stage ``surface``: the joint-space singularity surface (the paper's Fig. 6) as a mesh.

For ``rho1`` on a grid, the singular curve of each slice is traced (:mod:`rpr3alg.maps.curves`) and
mapped to ``(rho1, rho2, rho3)``; consecutive slices whose closed branches match (same number,
nearest centroids) are stitched by triangles between their branches, resampled by arc length
from matching starting points. Where the topology of the slices changes (at a critical value)
the two slices are not stitched, leaving a seam. Every vertex is a traced point, on the surface
(``F1 = 0``) to the corrector's tolerance. The curve swept by the cusps is exported as
polylines (nearest-neighbour chains of the certified cusps of the sweep).

Writes ``surface.ply`` (ASCII PLY: vertices and triangles), ``cusp_curve.csv`` and rendered views
``surface.png``.
"""
from __future__ import annotations

import math
from fractions import Fraction
from pathlib import Path

import numpy as np
import pandas as pd

from ..core.artifacts import read_poly, write_atomic, write_sidecar, write_table
from ..core.geometry import Geometry
from ..core.polys import SLICE
from ..plot import CURVE_COLOUR, mpl, save
from .curves import joint_coordinates, trace_singular_curve


def _resample(xy: np.ndarray, n: int) -> np.ndarray:
    """``n`` points equally spaced by arc length along a closed polyline."""
    closed = np.vstack([xy, xy[:1]])
    seg = np.hypot(*np.diff(closed, axis=0).T)
    s = np.concatenate([[0], np.cumsum(seg)])
    target = np.linspace(0, s[-1], n, endpoint=False)
    return np.column_stack([np.interp(target, s, closed[:, 0]), np.interp(target, s, closed[:, 1])])


def _rings(F1, g: Geometry, rho1: Fraction, n: int, tol: float):
    """The closed branches of a slice as rings of ``n`` points of ``(rho2, rho3)`` and of the
    configuration, with their traced vertices."""
    branches = trace_singular_curve(F1, g, rho1, tol, seeds_per_axis=120)
    rings = []
    for b in branches:
        if not b.closed or len(b.alpha) < 8:
            continue
        r2, r3 = joint_coordinates(g, float(rho1), b.alpha, b.theta)
        idx = np.linspace(0, len(b.alpha), n, endpoint=False).astype(int)
        rings.append(np.column_stack([r2[idx], r3[idx]]))
    return rings


def _align(prev: np.ndarray, ring: np.ndarray) -> np.ndarray:
    """Rotate and orient ``ring`` to follow ``prev`` point by point."""
    best, best_d = ring, math.inf
    for cand in (ring, ring[::-1]):
        k = int(np.argmin(np.hypot(*(cand - prev[0]).T)))
        rolled = np.roll(cand, -k, axis=0)
        d = np.hypot(*(rolled - prev).T).mean()
        if d < best_d:
            best, best_d = rolled, d
    return best


def build_mesh(F1, g: Geometry, rho1s: list[Fraction], n: int = 96, tol: float = 0.25):
    """Vertices ``(rho1, rho2, rho3)`` and triangles of the singularity surface."""
    verts: list[np.ndarray] = []
    faces: list[tuple[int, int, int]] = []
    prev = None           # (rings, vertex offsets) of the previous slice
    for r in rho1s:
        rings = _rings(F1, g, r, n, tol)
        offsets = []
        for ring in rings:
            offsets.append(len(verts))
            verts += [np.array([float(r), x, y]) for x, y in ring]
        if prev is not None and len(prev[0]) == len(rings) and rings:
            pc = [p.mean(axis=0) for p in prev[0]]
            used = set()
            for ring, off in zip(rings, offsets):
                c = ring.mean(axis=0)
                j = min((k for k in range(len(pc)) if k not in used),
                        key=lambda k: np.hypot(*(pc[k] - c)))
                used.add(j)
                aligned = _align(prev[0][j], ring)
                # re-write this ring's vertices in the aligned order
                for i, (x, y) in enumerate(aligned):
                    verts[off + i] = np.array([float(r), x, y])
                ring[:] = aligned
                po = prev[1][j]
                for i in range(n):
                    a, b = po + i, po + (i + 1) % n
                    c0, d0 = off + i, off + (i + 1) % n
                    faces += [(a, b, c0), (b, d0, c0)]
        prev = (rings, offsets)
    return np.array(verts), faces


def write_ply(path, verts: np.ndarray, faces) -> None:
    lines = ["ply", "format ascii 1.0", "comment rpr3alg joint-space singularity surface",
             "comment vertex x = rho1, y = rho2, z = rho3",
             f"element vertex {len(verts)}", "property float x", "property float y",
             "property float z", f"element face {len(faces)}",
             "property list uchar int vertex_indices", "end_header"]
    lines += [f"{x:.17g} {y:.17g} {z:.17g}" for x, y, z in verts]
    lines += [f"3 {a} {b} {c}" for a, b, c in faces]
    write_atomic(path, "\n".join(lines) + "\n")


def read_ply(path) -> tuple[np.ndarray, np.ndarray]:
    """A minimal ASCII PLY reader (vertices, triangles)."""
    with open(path) as f:
        lines = f.read().splitlines()
    nv = nf = 0
    for i, line in enumerate(lines):
        if line.startswith("element vertex"):
            nv = int(line.split()[-1])
        if line.startswith("element face"):
            nf = int(line.split()[-1])
        if line == "end_header":
            body = lines[i + 1:]
            break
    v = np.array([[float(x) for x in line.split()] for line in body[:nv]])
    fa = np.array([[int(x) for x in line.split()[1:]] for line in body[nv:nv + nf]], dtype=int)
    return v, fa


def cusp_polylines(sweep_cusps) -> list[np.ndarray]:
    """Chains of cusps of consecutive slices (nearest neighbour within a distance)."""
    by = {}
    for row in sweep_cusps.itertuples():
        by.setdefault(float(Fraction(row.rho1)), []).append((float(row.rho2), float(row.rho3)))
    keys = sorted(by)
    chains: list[list[tuple[float, float, float]]] = []
    open_ends: list[int] = []
    for k1 in keys:
        pts = by[k1]
        new_open = []
        taken = set()
        for ci in open_ends:
            last = chains[ci][-1]
            d = [math.hypot(p[0] - last[1], p[1] - last[2]) for p in pts]
            if not d:
                continue
            j = int(np.argmin(d))
            if j not in taken and d[j] < 2.0:
                taken.add(j)
                chains[ci].append((k1, *pts[j]))
                new_open.append(ci)
        for j, p in enumerate(pts):
            if j not in taken:
                chains.append([(k1, *p)])
                new_open.append(len(chains) - 1)
        open_ends = new_open
    return [np.array(c) for c in chains if len(c) > 1]


def smooth_chain(chain: np.ndarray, per_segment: int = 8) -> np.ndarray:
    """A centripetal Catmull-Rom curve through the points of ``chain`` (rows ``rho1, rho2,
    rho3``), ``per_segment`` points between consecutive ones: it passes through every certified
    cusp, with no corner at them (for display; ``cusp_curve.csv`` keeps the cusps themselves).

    >>> c = np.array([[0.0, 0, 0], [1, 1, 0], [2, 0, 0]])
    >>> s = smooth_chain(c, 4)
    >>> len(s), bool(np.allclose(s[[0, 4, 8]], c))
    (9, True)
    """
    c = np.asarray(chain, dtype=float)
    if len(c) < 3:
        return c
    ext = np.vstack([2 * c[0] - c[1], c, 2 * c[-1] - c[-2]])
    out = []
    for i in range(1, len(ext) - 2):
        p0, p1, p2, p3 = ext[i - 1:i + 3]
        t0 = 0.0
        t1 = t0 + max(np.linalg.norm(p1 - p0), 1e-12) ** 0.5
        t2 = t1 + max(np.linalg.norm(p2 - p1), 1e-12) ** 0.5
        t3 = t2 + max(np.linalg.norm(p3 - p2), 1e-12) ** 0.5
        for t in np.linspace(t1, t2, per_segment, endpoint=False):
            a1 = (t1 - t) / (t1 - t0) * p0 + (t - t0) / (t1 - t0) * p1
            a2 = (t2 - t) / (t2 - t1) * p1 + (t - t1) / (t2 - t1) * p2
            a3 = (t3 - t) / (t3 - t2) * p2 + (t - t2) / (t3 - t2) * p3
            b1 = (t2 - t) / (t2 - t0) * a1 + (t - t0) / (t2 - t0) * a2
            b2 = (t3 - t) / (t3 - t1) * a2 + (t - t1) / (t3 - t1) * a3
            out.append((t2 - t) / (t2 - t1) * b1 + (t - t1) / (t2 - t1) * b2)
    out.append(c[-1])
    return np.array(out)


def render(verts, faces, chains, stem) -> list:
    # matplotlib's 3-d projection, registered on first use (the module mostly computes)
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: F401
    plt = mpl()
    fig = plt.figure(figsize=(10, 4.6))
    for k, (elev, azim) in enumerate(((25, -60), (20, 30))):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        if len(faces):
            ax.plot_trisurf(verts[:, 1], verts[:, 2], verts[:, 0], triangles=np.array(faces),
                            color="#9fb7d6", alpha=0.25, linewidth=0, antialiased=False)
        for c in chains:       # a smooth curve through the certified cusps of the sweep
            sm = smooth_chain(c)
            ax.plot(sm[:, 1], sm[:, 2], sm[:, 0], color=CURVE_COLOUR, lw=1.6, zorder=10,
                    solid_capstyle="round", solid_joinstyle="round")
        ax.set_xlabel(r"$\rho_2$")
        ax.set_ylabel(r"$\rho_3$")
        ax.set_zlabel(r"$\rho_1$")
        ax.view_init(elev=elev, azim=azim)
    fig.suptitle("Joint-space singularity surface (blue) and the curve of cusps (red)")
    return save(fig, stem, ("png",))   # an SVG of ~30k triangles would be ~10 MB


def run(F1: str, cusps: str, geometry: Geometry, rho1_range: tuple[Fraction, ...], ply: str,
        cusp_curve: str, png: str, sidecar: str) -> dict:
    """The stage: the singularity surface over ``range`` (``from:to:step``) as a mesh, the
    curve of the cusps of the sweep, a rendered view."""
    g, F1_path, sweep_cusps_path, out_ply, cusp_csv = geometry, F1, cusps, ply, cusp_curve
    lo, hi, step = rho1_range
    F1 = read_poly(F1_path, SLICE)
    n = int((hi - lo) / step)
    rho1s = [lo + k * step for k in range(n + 1)]
    verts, faces = build_mesh(F1, g, rho1s)
    write_ply(out_ply, verts, faces)
    chains = cusp_polylines(pd.read_csv(sweep_cusps_path, dtype=str))
    rows = [{"chain": i + 1, "rho1": p[0], "rho2": p[1], "rho3": p[2]}
            for i, c in enumerate(chains) for p in c]
    write_table(cusp_csv, pd.DataFrame(rows, columns=["chain", "rho1", "rho2", "rho3"]))
    paths = render(verts, faces, chains, Path(png).with_suffix(""))
    write_sidecar(sidecar, "surface",
                  {"from": str(lo), "to": str(hi), "step": str(step)},
                  inputs=[F1_path, sweep_cusps_path], outputs=[out_ply, cusp_csv] + paths,
                  summary={"vertices": len(verts), "triangles": len(faces),
                           "cusp_chains": len(chains)})
    return {"vertices": len(verts), "triangles": len(faces)}
