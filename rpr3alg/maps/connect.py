"""Stage ``connect``: which assembly modes of a joint point reach each other without a
singularity, within leg strokes, and by what motion.

For a joint point ``(rho1, rho2, rho3)`` the assembly modes are certified (direct kinematics)
and located on the aspects (:mod:`rpr3alg.maps.aspects`): of the slice (``motion: slice``,
``rho1`` fixed, the configuration torus ``(alpha, theta1)``) or of the joint space within the
limits (``motion: joint``, all three legs move: ``(rho1, alpha, theta1)`` with ``rho1`` in the
stroke). For every pair of modes:

- **no**, proved: the signs of the determinant differ (a motion joining them crosses
  ``det = 0``), or the modes lie in aspects separated by a proved wall;
- **yes**, with a motion: a path of fully free cells joins the two modes; its polygon of exact
  points is proved free segment by segment (each segment's box has ``s det > 0`` and every leg
  inside the strokes, in balls), and it starts at mode ``i`` and ends at mode ``j`` (the balls
  of the certified modes are the end points of the proof). Along it the joint values move; at
  both ends they are the point's;
- **undecided**: neither at the finest grid (reported, never guessed).

The loop around a cusp of the ``trajectory`` stage is one such motion: its two end
configurations are two modes of its start point, and the planner finds them connected.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

import flint
import numpy as np
import pandas as pd

from ..core.artifacts import write_atomic, write_sidecar, write_table
from ..core.balls import working_digits
from ..core.checks import Limits, joint_point, leg_length, stroke_limits
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from ..plot import mpl, plot_cspace_curves, plot_joint_curves, save, stem_of
from .aspects import (JOINT_RESOLUTIONS, MODE_DIGITS, SLICE_RESOLUTIONS, AspectMap, LocatedMode,
                      aspect_colours, aspect_map, aspects_table, located_modes, mode_seeds)
from .cells import (BOX_DIGITS, CellGrid, ConfigurationMap, box_free, bfs_path, certify_path,
                    components, exact, exact_coordinate, segment_box)
from .trajectory import animation

# the trajectory's columns, then the exact vertex (radians) and the proof's bound per segment
MOTION_COLUMNS = ["step", "rho1", "rho2", "rho3", "alpha_deg", "theta1_deg", "B1x", "B1y",
                  "B2x", "B2y", "B3x", "B3y", "det", "rho1_exact", "alpha_exact", "theta1_exact",
                  "det_bound"]
EXACT_COLUMNS = ("rho1_exact", "alpha_exact", "theta1_exact")


@dataclass
class Pair:
    """The answer for two modes ``i < j`` of a point."""

    i: int
    j: int
    connected: str                     # yes | no | undecided
    reason: str
    aspect_i: int | None
    aspect_j: int | None
    points: list = field(default_factory=list)     # the proved polygon (yes)
    bounds: list = field(default_factory=list)     # per segment: proved lower bound of s det

    @property
    def min_abs_det(self) -> float | None:
        return min(self.bounds) if self.bounds else None


@dataclass
class Connectivity:
    """The modes of a joint point and the answer for each pair."""

    rho: tuple[Fraction, Fraction, Fraction]
    limits: Limits | None
    motion: str
    modes: list[LocatedMode]
    pairs: list[Pair]
    amap: AspectMap


def _unwrapped(grid: CellGrid, cells: list, start: tuple) -> list:
    """Exact centres of a chain of cells, the angles continued across the torus's seam."""
    pts, prev = [], (float(start[1].mid()), float(start[2].mid()))
    for c in cells:
        r, a, t = grid.center(c)
        a2 = float(a) + 2 * math.pi * round((prev[0] - float(a)) / (2 * math.pi))
        t2 = float(t) + 2 * math.pi * round((prev[1] - float(t)) / (2 * math.pi))
        prev = (a2, t2)
        pts.append((r, exact(a2), exact(t2)))
    return pts


def _shifted(end: tuple, near: tuple) -> tuple:
    """The ball ``end`` with its angles moved by whole turns next to the point ``near``."""
    out = [end[0]]
    with working_digits(MODE_DIGITS):                  # keep the mode's own width
        pi2 = 2 * flint.arb.pi()
        for x, y in zip(end[1:], near[1:]):
            k = round((float(y) - float(x.mid())) / (2 * math.pi))
            out.append(x if k == 0 else x + k * pi2)
    return tuple(out)


def _anchor(grid: CellGrid, amap: AspectMap, mode_point: tuple, sign: int):
    """A fully free cell next to a mode whose centre the mode reaches by a proved segment."""
    cells = grid.cells_of(mode_point)
    l0, i0, j0 = cells[0]
    cand = []
    for dl in ((0,) if grid.layers == 1 else (-1, 0, 1)):
        for di in range(-2, 3):
            for dj in range(-2, 3):
                c = (l0 + dl, (i0 + di) % grid.n, (j0 + dj) % grid.n)
                if 0 <= c[0] < grid.layers and grid.interior[sign][c]:
                    cand.append((abs(dl) + abs(di) + abs(dj), dl, di, dj, c))
    for *_, c in sorted(cand):
        ctr = _unwrapped(grid, [c], mode_point)[0]
        if certify_path(grid.cm, [mode_point, ctr], sign, grid.limits, 4) is not None:
            return c
    return None


def shortcut(cm, points: list, sign: int, limits) -> list:
    """Fewer vertices: from each kept vertex, the farthest of the next 2, 4, 8, ... vertices a
    single proved box reaches (the ends stay)."""
    out, i, last = [points[0]], 0, len(points) - 1
    with working_digits(BOX_DIGITS):
        while i < last:
            best, step = i + 1, 2
            while i + step <= last:
                if box_free(cm, segment_box(points[i], points[i + step]), sign, limits) is None:
                    break
                best, step = i + step, step * 2
            out.append(points[best])
            i = best
    return out


def _motion(grid: CellGrid, amap: AspectMap, a: tuple, b: tuple, sign: int):
    """A proved motion from the mode ball ``a`` to the mode ball ``b`` (same sign), or the
    reason there is none at this grid."""
    ca, cb = _anchor(grid, amap, a, sign), _anchor(grid, amap, b, sign)
    if ca is None or cb is None:
        return None, "a mode reaches no fully free cell by a proved segment at this grid"
    pieces = components(grid.interior[sign], grid.periodic)
    if pieces[ca] != pieces[cb]:
        return None, ("the modes' fully free cells are in different pieces of one aspect at "
                      "this grid")
    chain = bfs_path(grid.interior[sign], ca, cb, grid.periodic)
    mids = _unwrapped(grid, chain, a)
    pts = [a] + mids + [_shifted(b, mids[-1])]
    pts = shortcut(grid.cm, pts, sign, grid.limits)
    proof = certify_path(grid.cm, pts, sign, grid.limits)
    if proof is None:
        return None, "a segment of the path could not be proved free"
    return proof, "a proved motion"


def decide(amap: AspectMap, modes: list[LocatedMode], rho1: Fraction) -> list[Pair]:
    """Every pair of modes on one grid."""
    grid = amap.grid
    pairs = []
    located = [amap.aspect_of(grid.cells_of(m.point(rho1)), m.sign) for m in modes]
    labels = [{int(amap.labels[m.sign][c]) for c in grid.cells_of(m.point(rho1))} for m in modes]
    for x in range(len(modes)):
        for y in range(x + 1, len(modes)):
            mi, mj = modes[x], modes[y]
            ni, nj = (None if a is None else a.number for a in (located[x], located[y]))
            if mi.sign != mj.sign:
                pairs.append(Pair(mi.number, mj.number, "no", "the determinant's signs differ",
                                  ni, nj))
                continue
            # apart when the open cells of the two modes carry different labels and either
            # label's component has its wall proved (a mode's cells are open and touch: one
            # label each)
            proved = amap.proved[mi.sign]
            if (len(labels[x]) == len(labels[y]) == 1 and labels[x] != labels[y]
                    and any(proved.get(L, False) for L in labels[x] | labels[y])):
                pairs.append(Pair(mi.number, mj.number, "no",
                                  "different aspects: a proved wall encloses one of them", ni, nj))
                continue
            proof, why = _motion(grid, amap, mi.point(rho1), mj.point(rho1), mi.sign)
            if proof is not None:
                pairs.append(Pair(mi.number, mj.number, "yes", why, ni, nj, *proof))
            else:
                pairs.append(Pair(mi.number, mj.number, "undecided", why, ni, nj))
    return pairs


def connectivity(g: Geometry, rho1, rho2, rho3, limits=None, motion: str = "slice",
                 resolutions=None) -> Connectivity:
    """The modes of the joint point and, for every pair, ``yes`` (with a proved motion), ``no``
    (proved) or ``undecided``; the grid is refined while a pair is undecided.

    >>> g = Geometry.from_text("paper", {"A2x": "15.91", "A3x": "0", "A3y": "10",
    ...                        "d1": "17.04", "d2": "16.54", "d3": "20.84"})
    >>> c = connectivity(g, "14.98", "20", "20")
    >>> [m.sign for m in c.modes]            # six modes, three of each sign
    [1, -1, -1, 1, 1, -1]
    >>> [p.connected for p in c.pairs].count("yes")   # without limits: one aspect per sign
    6
    """
    limits = stroke_limits(limits)
    rho = joint_point(rho1, rho2, rho3, limits, motion)
    modes = located_modes(g, *rho)
    if motion == "joint":
        space, res = (limits.lo, limits.hi), resolutions or JOINT_RESOLUTIONS
    else:
        space, res = rho[0], resolutions or tuple((1, n) for n in SLICE_RESOLUTIONS)
    pairs, amap = [], None
    for layers, n in res:
        amap = aspect_map(g, space, limits, n, layers, mode_seeds(modes, rho[0]))
        pairs = decide(amap, modes, rho[0])
        if all(p.connected != "undecided" for p in pairs):
            break
    for m in modes:
        m.aspect = amap.aspect_of(amap.grid.cells_of(m.point(rho[0])), m.sign)
    return Connectivity(rho, limits, motion, modes, pairs, amap)


# --- tables --------------------------------------------------------------------------------------

def motion_table(g: Geometry, pair: Pair) -> pd.DataFrame:
    """The proved polygon: each row a vertex (exact in ``rho1_exact``, ``alpha_exact``,
    ``theta1_exact``, radians; the end rows are the modes' ball centres), each pair of
    consecutive rows one proved box (``det_bound``: its lower bound of
    ``|det d(rho2, rho3)/d(alpha, theta1)|``, on the row that starts the segment)."""
    cm = ConfigurationMap(g)
    rows = []
    for k, p in enumerate(pair.points):
        r, a, t = (exact_coordinate(x) for x in p)
        fr, fa, ft = float(r), float(a), float(t)
        D, R2, R3 = cm.floats(fr, fa, ft)
        B1, B2, B3 = cm.pose(fr, fa, ft)
        rows.append({"step": k, "rho1": fr, "rho2": math.sqrt(R2), "rho3": math.sqrt(R3),
                     "rho1_exact": _text(r), "alpha_exact": _text(a), "theta1_exact": _text(t),
                     "alpha_deg": math.degrees(fa), "theta1_deg": math.degrees(ft),
                     "B1x": B1[0], "B1y": B1[1], "B2x": B2[0], "B2y": B2[1], "B3x": B3[0],
                     "B3y": B3[1], "det": D / math.sqrt(R2 * R3),
                     "det_bound": pair.bounds[k] if k < len(pair.bounds) else float("nan")})
    frame = pd.DataFrame(rows, columns=MOTION_COLUMNS)
    num = [c for c in MOTION_COLUMNS if c not in (*EXACT_COLUMNS, "step", "det_bound")]
    frame[num] = frame[num].round(12)
    return frame


def _text(x: Fraction) -> str:
    """A path vertex as exact text: its decimal when short, else ``p/q``."""
    try:
        s = canonical_decimal(x)
        if len(s) <= 40:
            return s
    except ValueError:
        pass
    return f"{x.numerator}/{x.denominator}"


def modes_rows(point: int, c: Connectivity) -> list[dict]:
    rows = []
    for m in c.modes:
        rows.append({"point": point, "motion": c.motion,
                     "limits": "none" if c.limits is None else c.limits.text(),
                     "rho1": canonical_decimal(c.rho[0]), "rho2": canonical_decimal(c.rho[1]),
                     "rho3": canonical_decimal(c.rho[2]), "mode": m.number,
                     "alpha": m.pose.alpha.str(20), "theta1": m.pose.theta1.str(20),
                     "alpha_deg": round(math.degrees(float(m.pose.alpha.mid())), 9),
                     "theta1_deg": round(math.degrees(float(m.pose.theta1.mid())), 9),
                     "det_sign": "+" if m.sign > 0 else "-",
                     "aspect": None if m.aspect is None else m.aspect.number})
    return rows


def pair_rows(point: int, c: Connectivity, paths: dict) -> list[dict]:
    return [{"point": point, "motion": c.motion, "mode_i": p.i, "mode_j": p.j,
             "connected": p.connected, "aspect_i": p.aspect_i, "aspect_j": p.aspect_j,
             "min_abs_det": p.min_abs_det, "path": paths.get((p.i, p.j), ""),
             "reason": p.reason, "resolution": c.amap.grid.n, "layers": c.amap.grid.layers}
            for p in c.pairs]


# --- figures -------------------------------------------------------------------------------------

def figure(g: Geometry, rho1: Fraction, results: list, curves: pd.DataFrame, stem) -> list:
    """Per point: the motions over the aspects of ``(alpha, theta1)`` (the slice's curves) and
    in the joint plane ``(rho2, rho3)``."""
    plt = mpl()
    n = max(1, len(results))
    fig, axes = plt.subplots(n, 2, figsize=(11, 4.8 * n), squeeze=False)
    cmap = plt.get_cmap("tab20")
    for (k, c, tables), (ax0, ax1) in zip(results, axes):
        grid = c.amap.grid
        if grid.layers == 1:
            ax0.imshow(aspect_colours(c.amap, cmap), origin="lower",
                       extent=(-180, 180, -180, 180), interpolation="nearest", alpha=0.6)
        if grid.layers == 1:              # the slice's own curves (rho1 moves in a joint motion)
            plot_cspace_curves(ax0, curves, lw=0.6)
        for m in c.modes:
            a, t = (math.degrees(float(x.mid())) for x in (m.pose.alpha, m.pose.theta1))
            ax0.plot(a, t, "ko", ms=4)
            ax0.annotate(str(m.number), (a, t), xytext=(4, 4), textcoords="offset points",
                         fontsize=8)
        for (i, j), tab in tables.items():
            wa = (tab["alpha_deg"] + 180) % 360 - 180
            wt = (tab["theta1_deg"] + 180) % 360 - 180
            cut = np.where((np.abs(np.diff(wa)) > 180) | (np.abs(np.diff(wt)) > 180))[0] + 1
            for sa, st in zip(np.split(wa.to_numpy(), cut), np.split(wt.to_numpy(), cut)):
                ax0.plot(sa, st, lw=1.5, color="#e67e22")
            ax1.plot(tab["rho2"], tab["rho3"], lw=1.2, label=f"{i} -> {j}")
        ax0.set_xlim(-180, 180)
        ax0.set_ylim(-180, 180)
        ax0.set_xlabel(r"$\alpha$ (degrees)")
        ax0.set_ylabel(r"$\theta_1$ (degrees)")
        lim = "no limits" if c.limits is None else f"strokes [{c.limits.text()}]"
        yes = sum(p.connected == "yes" for p in c.pairs)
        what = "aspects of the slice" if grid.layers == 1 else \
            f"{len(c.amap.aspects)} aspects with rho1 free; projection"
        ax0.set_title(f"Point {k} ({c.motion}, {lim}): {len(c.modes)} modes, {yes} pairs "
                      f"joined\n({what})", fontsize=10)
        plot_joint_curves(ax1, curves, lw=0.6)
        ax1.plot(float(c.rho[1]), float(c.rho[2]), "k*", ms=10)
        if c.limits is not None:
            for v in (c.limits.lo, c.limits.hi):
                ax1.axvline(float(v), color="0.5", lw=0.6, ls=":")
                ax1.axhline(float(v), color="0.5", lw=0.6, ls=":")
        ax1.set_xlabel(r"$\rho_2$")
        ax1.set_ylabel(r"$\rho_3$")
        ax1.set_title("Joint values along the motions (start and end: the star)", fontsize=10)
        if tables:
            ax1.legend(fontsize=7)
    fig.tight_layout()
    return save(fig, stem)


# --- the stage -----------------------------------------------------------------------------------

def run(curves: str, geometry: Geometry, rho1: Fraction, points: list, modes: str,
        pairs: str, joint_aspects: str, motions: str, png: str, svg: str, gif: str,
        sidecar: str) -> dict:
    """The stage: ``points`` are the slice's ``connect`` entries (``{rho2, rho3, limits,
    motion}``); the motions go to the folder ``motions`` as ``connect_{k}_{i}_{j}.csv``."""
    g = geometry
    rho1 = leg_length(rho1, "rho1")
    cv = pd.read_csv(curves)
    Path(motions).mkdir(parents=True, exist_ok=True)
    mode_rows, all_pairs, results, files, joint_tables = [], [], [], [], []
    summary = {"points": []}
    for k, e in enumerate(points, 1):
        limits = stroke_limits(e.get("limits"), f"connect point {k} limits")
        c = connectivity(g, rho1, e["rho2"], e["rho3"], limits, e.get("motion", "slice"))
        tables, paths = {}, {}
        for p in c.pairs:
            if p.connected == "yes":
                name = f"connect_{k}_{p.i}_{p.j}.csv"
                tab = motion_table(g, p)
                write_table(Path(motions) / name, tab)
                files.append(Path(motions) / name)
                tables[(p.i, p.j)] = tab
                paths[(p.i, p.j)] = f"{Path(motions).name}/{name}"
        mode_rows += modes_rows(k, c)
        all_pairs += pair_rows(k, c, paths)
        results.append((k, c, tables))
        if c.motion == "joint":
            jt = aspects_table(g, c.amap, limits)
            jt.insert(0, "point", k)
            joint_tables.append(jt)
        counts = {v: sum(p.connected == v for p in c.pairs) for v in ("yes", "no", "undecided")}
        summary["points"].append({"point": k, "motion": c.motion, "modes": len(c.modes),
                                  "aspects": len(c.amap.aspects), **counts})
        print(f"connect: point {k} ({c.motion}): {len(c.modes)} modes, {counts}", flush=True)
    write_table(modes, pd.DataFrame(mode_rows))
    write_table(pairs, pd.DataFrame(all_pairs))
    write_table(joint_aspects, pd.concat(joint_tables, ignore_index=True) if joint_tables
                else pd.DataFrame(columns=["point", "limits", "aspect", "det_sign"]))
    outs = figure(g, rho1, results, cv, stem_of(png, svg))
    first = next(((c, t) for _, c, tabs in results for t in tabs.values()), None)
    if first is None:
        write_atomic(gif, b"")
        summary["animation"] = "none: no pair of modes is joined"
    else:
        animation(g, first[1], Path(gif))
        summary["animation"] = "the first joined pair of the first point that has one"
    write_sidecar(sidecar, "connect", {"rho1": canonical_decimal(rho1), "points": points},
                  inputs=[curves], outputs=[modes, pairs, joint_aspects, *files, *outs, gif],
                  summary=summary)
    return summary
