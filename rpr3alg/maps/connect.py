"""Stage ``connect``: which assembly modes of a joint point reach each other without a
singularity, within leg strokes, and by what motion.

For a joint point ``(rho1, rho2, rho3)`` the assembly modes are certified (direct kinematics)
and located on the aspects (:mod:`rpr3alg.maps.aspects`): of the slice (``motion: slice``,
``rho1`` fixed, the configuration torus ``(alpha, theta1)``) or of the joint space within the
limits (``motion: joint``, all three legs move: ``(rho1, alpha, theta1)`` with ``rho1`` in the
stroke). For every pair of modes:

- **no**, proved: the signs of the determinant differ (a motion joining them crosses
  ``det = 0``), or the modes lie in different regions of the proved subdivision
  (:mod:`rpr3alg.maps.subdivision`), separated by a wall of boxes each proved to hold no free
  point of the sign;
- **yes**, with a motion: a chain of free boxes joins the two modes (refined along thin
  passages until it does); its polygon of exact points is proved free segment by segment (each segment's box has ``s det > 0`` and every leg
  inside the strokes, in balls), and it starts at mode ``i`` and ends at mode ``j`` (the balls
  of the certified modes are the end points of the proof). Along it the joint values move; at
  both ends they are the point's;
- **undecided**: only when the subdivision's budget runs out, with what was left unsettled
  (reported, never guessed).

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
from ..core.errors import CertificationError
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from ..plot import mpl, plot_cspace_curves, plot_joint_curves, save, stem_of
from .aspects import (MODE_DIGITS, TABLE_COLUMNS, AspectMap, LocatedMode, anchor_leaf,
                      aspect_map, aspects_table, draw_aspects, located_modes, mode_anchors,
                      unwrap_near)
from .cells import (BOX_DIGITS, CellGrid, ConfigurationMap, bfs_path, box_free, certify_path,
                    components, exact, exact_coordinate, segment_box)
from .subdivision import FREE, Analysis, Subdivision, describe_leaf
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
    amap: AspectMap | None              # None: the point is outside the workspace (no mode)

    @property
    def outside(self) -> bool:
        """The joint point has no assembly mode: it lies outside the workspace."""
        return not self.modes


def _shifted(end: tuple, near: tuple) -> tuple:
    """The ball ``end`` with its angles moved by whole turns next to the point ``near``."""
    out = [end[0]]
    with working_digits(MODE_DIGITS):                  # keep the mode's own width
        pi2 = 2 * flint.arb.pi()
        for x, y in zip(end[1:], near[1:]):
            k = round((float(y) - float(x.mid())) / (2 * math.pi))
            out.append(x if k == 0 else x + k * pi2)
    return tuple(out)


def chain_points(sub: Subdivision, chain: list, start: tuple) -> list:
    """Exact points through a chain of face-adjacent free leaves: each leaf's centre and the
    middle of each shared face (so that every segment lies in one leaf), the angles continued
    across the torus's seam from ``start``."""
    raw = [sub.centre(chain[0])]
    for x, y in zip(chain[:-1], chain[1:]):
        raw += [sub.face_point(x, y), sub.centre(y)]
    pts, prev = [], [float(v.mid()) if hasattr(v, "mid") else float(v) for v in start]
    for p in raw:
        q = unwrap_near(p, prev)
        prev = [float(v) for v in q]
        pts.append(q)
    return pts


class FloatGuess:
    """Candidate motions from float samples on uniform grids of the configuration space
    (:class:`rpr3alg.maps.cells.CellGrid`): a breadth-first path of cells whose samples are all
    free, through their centres. A guess that costs little and finds thin passages; nothing
    is used before :func:`certify_path` proves it."""

    SLICE = ((1, 256), (1, 512), (1, 1024))        # (rho1 layers, cells per side) tried in turn
    JOINT = ((12, 96), (24, 160), (40, 224))

    def __init__(self, g: Geometry, space, limits: Limits | None):
        self.g, self.space, self.limits = g, space, limits
        self.joint = isinstance(space, tuple)
        self.grids: dict = {}
        self.labels: dict = {}

    def grid(self, layers: int, n: int) -> CellGrid:
        if (layers, n) not in self.grids:
            self.grids[(layers, n)] = CellGrid(self.g, self.space, self.limits, n, layers)
        return self.grids[(layers, n)]

    def motion(self, a: tuple, b: tuple, sign: int, level: int | None = None):
        """A proved motion from the mode ball ``a`` to ``b`` along a float-guessed path, or
        None (no guess, or a guess that could not be proved) on the grid ``level`` of
        :attr:`SLICE` or :attr:`JOINT` (every grid, coarse to fine, when None)."""
        res = self.JOINT if self.joint else self.SLICE
        for layers, n in (res if level is None else res[level:level + 1]):
            grid = self.grid(layers, n)
            ca, cb = _grid_anchor(grid, a, sign), _grid_anchor(grid, b, sign)
            if ca is None or cb is None:
                continue
            key = (layers, n, sign)
            if key not in self.labels:            # one flood fill per grid and sign
                self.labels[key] = components(grid.interior[sign], grid.periodic)
            if self.labels[key][ca] != self.labels[key][cb]:
                continue
            chain = bfs_path(grid.interior[sign], ca, cb, grid.periodic)
            if chain is None:
                continue
            mids = _unwrapped(grid, chain, a)
            pts = shortcut(grid.cm, [a] + mids + [_shifted(b, mids[-1])], sign, self.limits)
            proof = certify_path(grid.cm, pts, sign, self.limits)
            if proof is not None:
                return proof
        return None

    @property
    def levels(self) -> int:
        return len(self.JOINT if self.joint else self.SLICE)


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


def _grid_anchor(grid: CellGrid, mode_point: tuple, sign: int):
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


def _motion(amap: AspectMap, a: tuple, b: tuple, ka, kb, sign: int):
    """A proved motion from the mode ball ``a`` (in the free leaf ``ka``) to ``b`` (in ``kb``):
    a chain of free leaves, its polygon shortened and proved segment by segment."""
    sub = amap.sub
    chain = sub.free_path(amap.analysis, sign, ka, kb)
    if chain is None:
        return None
    mids = chain_points(sub, chain, a)
    pts = [a] + mids + [_shifted(b, mids[-1])]
    pts = shortcut(sub.cm, pts, sign, sub.limits)
    return certify_path(sub.cm, pts, sign, sub.limits)


def wall_size(amap: AspectMap, sign: int, region: int) -> int:
    """The blocked leaves round a region: its wall."""
    sub, an = amap.sub, amap.analysis
    n = 0 if sign > 0 else 1
    wall = set()
    for k in an.regions[sign][region].leaves:
        wall.update(nb for nb in sub.neighbours(k) if sub.status[nb][n] != FREE
                    and an.region_of[sign].get(nb) is None)
    return len(wall)


def _pair_state(amap: AspectMap, anchors: list, mi: LocatedMode, mj: LocatedMode):
    """``(answer, detail)`` of one pair at the current subdivision: ``no`` (apart), ``same``
    (one piece of free leaves: a motion to build), ``open`` (one region, several pieces) or
    ``unanchored`` (a mode's leaf is not free yet)."""
    if mi.sign != mj.sign:
        return "signs", None
    ka, kb = anchors[mi.number - 1], anchors[mj.number - 1]
    if ka is None or kb is None:
        return "unanchored", (mi.number if ka is None else mj.number)
    an = amap.analysis
    ri, rj = an.region_of[mi.sign][ka], an.region_of[mi.sign][kb]
    if ri != rj:
        return "no", (ri, rj)
    if an.piece_of[mi.sign][ka] == an.piece_of[mi.sign][kb]:
        return "same", (ka, kb)
    return "open", (ri, an.piece_of[mi.sign][ka], an.piece_of[mi.sign][kb])


def decide(amap: AspectMap, modes: list[LocatedMode], rho1: Fraction,
           guessed: dict | None = None) -> list[Pair]:
    """Every pair of modes on the final subdivision (``guessed``: motions already proved along
    float-guessed paths, by pair)."""
    guessed = guessed or {}
    sub = amap.sub
    anchors = [amap.anchor(m.point(rho1), m.sign) for m in modes]
    aspects = [None if k is None else amap.aspect_at(k, m.sign) for k, m in zip(anchors, modes)]
    pairs = []
    for x in range(len(modes)):
        for y in range(x + 1, len(modes)):
            mi, mj = modes[x], modes[y]
            ni, nj = (None if a is None else a.number for a in (aspects[x], aspects[y]))
            state, detail = _pair_state(amap, anchors, mi, mj)
            sg = "+" if mi.sign > 0 else "-"
            if state == "signs":
                pairs.append(Pair(mi.number, mj.number, "no", "the determinant's signs differ",
                                  ni, nj))
            elif guessed.get((mi.number, mj.number)) is not None:
                if state == "no":             # a proved motion across a proved wall
                    raise CertificationError(f"modes {mi.number} and {mj.number}: a proved "
                                             "motion joins regions a proved wall separates")
                pairs.append(Pair(mi.number, mj.number, "yes",
                                  "a proved motion (a path guessed on a fine grid of samples, "
                                  "proved segment by segment)", ni, nj,
                                  *guessed[(mi.number, mj.number)]))
            elif state == "no":
                w = wall_size(amap, mi.sign, detail[0])
                pairs.append(Pair(mi.number, mj.number, "no",
                                  f"different aspects: a wall of {w} boxes, each proved to "
                                  f"hold no free point of sign {sg}, encloses mode "
                                  f"{mi.number}'s aspect", ni, nj))
            elif state == "same":
                proof = _motion(amap, mi.point(rho1), mj.point(rho1), *detail, mi.sign)
                if proof is not None:
                    pairs.append(Pair(mi.number, mj.number, "yes",
                                      "a proved motion through the free boxes of one aspect",
                                      ni, nj, *proof))
                else:
                    pairs.append(Pair(mi.number, mj.number, "undecided",
                                      "a segment of the motion through the free boxes could "
                                      "not be proved free", ni, nj))
            elif state == "unanchored":
                pairs.append(Pair(mi.number, mj.number, "undecided",
                                  f"mode {detail} lies in no proved free box at the finest "
                                  f"subdivision ({_budget(sub)})", ni, nj))
            else:
                reg, pa, pb = detail
                region = amap.analysis.regions[mi.sign][reg]
                front = sub.meeting_front(amap.analysis, region, [pa, pb])
                where = (f" near {describe_leaf(sub, min(front, key=sub.position))}"
                         if front else "")
                pairs.append(Pair(mi.number, mj.number, "undecided",
                                  f"the modes lie in one region of sign {sg} whose free boxes "
                                  f"form {len(region.pieces)} pieces; the passage or wall "
                                  f"between them{where} was not settled ({_budget(sub)})",
                                  ni, nj))
    return pairs


def _budget(sub: Subdivision) -> str:
    return ("the budget of box evaluations ran out" if sub.exhausted
            else "the finest boxes were reached") + f", {sub.evaluations} evaluated"


def connectivity(g: Geometry, rho1, rho2, rho3, limits=None, motion: str = "slice",
                 log=None, max_boxes: int | None = None) -> Connectivity:
    """The modes of the joint point and, for every pair, ``yes`` (with a proved motion), ``no``
    (proved, with its wall) or ``undecided`` (only when the budget runs out); the subdivision
    is refined where a pair, or the count of aspects, is not settled.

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
    if not modes:                       # outside the workspace: no mode, nothing to join
        return Connectivity(rho, limits, motion, [], [], None)
    space = (limits.lo, limits.hi) if motion == "joint" else rho[0]

    guess = FloatGuess(g, space, limits)
    guessed: dict = {}                  # (i, j) -> a motion proved along a guessed path
    tried: dict = {}                    # (i, j) -> the finest guessing grid tried
    rounds = [0]

    def wanted(sub: Subdivision, an: Analysis) -> set:
        amap = AspectMap(sub, an, [])
        anchors = [anchor_leaf(sub, m.point(rho[0]), m.sign) for m in modes]
        marks = set()
        # a finer guessing grid every other round: most pairs are settled by the boxes first
        level = min(guess.levels - 1, rounds[0] // 2)
        rounds[0] += 1
        for x in range(len(modes)):
            for y in range(x + 1, len(modes)):
                mi, mj = modes[x], modes[y]
                pair = (mi.number, mj.number)
                state, detail = _pair_state(amap, anchors, mi, mj)
                if state != "open" or pair in guessed:
                    continue
                # one region, several pieces: a motion guessed on a grid and proved settles
                # it; if none yet, refine where the two pieces meet (a thin passage or wall)
                while tried.get(pair, -1) < level and pair not in guessed:
                    tried[pair] = tried.get(pair, -1) + 1
                    proof = guess.motion(mi.point(rho[0]), mj.point(rho[0]), mi.sign,
                                         tried[pair])
                    if proof is not None:
                        guessed[pair] = proof
                if pair in guessed:
                    continue
                reg, pa, pb = detail
                marks |= sub.meeting_front(an, an.regions[mi.sign][reg], [pa, pb])
        if not marks:                     # nothing left for the boxes: the finest guesses
            for x in range(len(modes)):
                for y in range(x + 1, len(modes)):
                    mi, mj = modes[x], modes[y]
                    pair = (mi.number, mj.number)
                    if pair in guessed or _pair_state(amap, anchors, mi, mj)[0] != "open":
                        continue
                    while tried.get(pair, -1) < guess.levels - 1 and pair not in guessed:
                        tried[pair] = tried.get(pair, -1) + 1
                        proof = guess.motion(mi.point(rho[0]), mj.point(rho[0]), mi.sign,
                                             tried[pair])
                        if proof is not None:
                            guessed[pair] = proof
        return marks

    amap = aspect_map(g, space, limits, mode_anchors(modes, rho[0]), wanted, log, max_boxes)
    pairs = decide(amap, modes, rho[0], guessed)
    for m in modes:
        m.aspect = amap.aspect_of(m.point(rho[0]), m.sign)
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


MODES_COLUMNS = ["point", "motion", "limits", "rho1", "rho2", "rho3", "mode", "alpha", "theta1",
                 "alpha_deg", "theta1_deg", "det_sign", "aspect"]
PAIRS_COLUMNS = ["point", "motion", "mode_i", "mode_j", "connected", "aspect_i", "aspect_j",
                 "min_abs_det", "path", "reason", "boxes", "evaluations"]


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
             "reason": p.reason, "boxes": len(c.amap.sub.status),
             "evaluations": c.amap.sub.evaluations}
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
        joint = c.motion == "joint"
        if not joint and c.amap is not None:
            draw_aspects(ax0, c.amap, cmap, alpha=0.6, refined=False)
        if not joint:                     # the slice's own curves (rho1 moves in a joint motion)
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
        what = ("outside the workspace: no assembly mode" if c.amap is None else
                "aspects of the slice" if not joint else
                f"{c.amap.count_text()} with rho1 free; projection")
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
        pairs: str, joint_aspects: str, motions: str, png: str, svg: str, pdf: str, gif: str,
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
        c = connectivity(g, rho1, e["rho2"], e["rho3"], limits, e.get("motion", "slice"),
                         log=lambda line, k=k: print(f"connect: point {k}: {line}", flush=True))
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
        if c.motion == "joint" and c.amap is not None:
            jt = aspects_table(g, c.amap, limits)
            jt.insert(0, "point", k)
            joint_tables.append(jt)
        counts = {v: sum(p.connected == v for p in c.pairs) for v in ("yes", "no", "undecided")}
        entry = {"point": k, "motion": c.motion, "modes": len(c.modes), **counts}
        if c.outside:
            entry["outside_workspace"] = True
            print(f"connect: point {k} ({c.motion}): the joint point (rho2, rho3) = "
                  f"({canonical_decimal(c.rho[1])}, {canonical_decimal(c.rho[2])}) is outside "
                  "the workspace: no assembly mode, no pair", flush=True)
        else:
            entry.update({"aspects": c.amap.count, "aspects_count_proved": c.amap.count_proved,
                          "boxes": len(c.amap.sub.status)})
            print(f"connect: point {k} ({c.motion}): {len(c.modes)} modes, {counts}; "
                  f"{c.amap.count_text()}", flush=True)
        summary["points"].append(entry)
    write_table(modes, pd.DataFrame(mode_rows, columns=MODES_COLUMNS))
    write_table(pairs, pd.DataFrame(all_pairs, columns=PAIRS_COLUMNS))
    write_table(joint_aspects, pd.concat(joint_tables, ignore_index=True) if joint_tables
                else pd.DataFrame(columns=["point", *TABLE_COLUMNS]))
    outs = figure(g, rho1, results, cv, stem_of(png, svg, pdf))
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
