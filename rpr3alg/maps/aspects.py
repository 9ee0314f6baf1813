"""Stage ``aspects``: the aspects of a slice, within leg strokes or without, counted by proof.

An aspect (Wenger and Chablat) is a connected component of the configuration torus
``(alpha, theta1)`` minus the singular curve ``F1 = 0`` (and minus the configurations with a leg
outside its stroke, when limits are given): the largest regions a slice's configurations fill
without meeting a singularity. On one aspect ``det d(rho2, rho3)/d(alpha, theta1)`` has one sign.

The torus is subdivided adaptively (:mod:`rpr3alg.maps.subdivision`), every box proved free,
blocked or regular in balls, and refined where thin passages or thin walls leave the count open,
until the count is a theorem: each aspect proved connected (one piece of free boxes, which every
free point of its region reaches) and separated from every other (a wall of blocked boxes).
Where the budget runs out the count is reported as not proved (a lower bound), with what was
left unsettled; it is never printed as the number of aspects.

Outputs: ``aspects.csv`` (one row per aspect and limit set), ``aspects_regions.csv`` (each
region of the joint slice, from the modes stage: its modes' aspects), ``aspects.png/svg`` and
the sidecar ``aspects.json`` (``count``, ``count_proved`` per limit set).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np
import pandas as pd

from ..core.artifacts import write_sidecar, write_table
from ..core.balls import arb_q, working_digits
from ..core.errors import CertificationError, ConfigError
from ..core.checks import Limits, leg_length, stroke_limits
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from ..plot import despeckle, mpl, plot_cspace_curves, plot_joint_curves, save, stem_of
from ..steps.direct_kinematics import Pose, assembly_modes
from .cells import BOX_DIGITS, ConfigurationMap, box_free, certify_path
from .subdivision import FREE, Analysis, Subdivision, refine, unsettled

MODE_DIGITS = 30


@dataclass
class Aspect:
    """One aspect: a region of the subdivision holding free boxes (module docstring)."""

    number: int
    sign: int
    region: int                         # its index among the regions of its sign
    boxes: int                          # the region's boxes (all not blocked)
    free_boxes: int                     # its free boxes
    pieces: int                         # pieces of free boxes (1: proved connected)
    size_lower: float                   # proved: the free boxes' measure (square degrees)
    size_upper: float                   # proved when the count is: the region's measure
    finest: float                       # the region's smallest box (degrees)
    point: tuple                        # certified interior point (rho1, alpha, theta1), exact
    point_margin: float                 # proved lower bound of |det| there (display)

    def as_row(self, g: Geometry, count_proved: bool) -> dict:
        r, a, t = (float(x) for x in self.point)
        _, R2, R3 = ConfigurationMap(g).floats(r, a, t)
        return {"aspect": self.number, "det_sign": "+" if self.sign > 0 else "-",
                "boxes": self.boxes, "free_boxes": self.free_boxes,
                "size_lower": round(self.size_lower, 6), "size_upper": round(self.size_upper, 6),
                "pieces": self.pieces,
                "connected": "proved" if self.pieces == 1 and count_proved else "not proved",
                "separated": "proved", "rho1": str(self.point[0]),
                "alpha": str(self.point[1]), "theta1": str(self.point[2]),
                "alpha_deg": round(math.degrees(a), 9), "theta1_deg": round(math.degrees(t), 9),
                "rho2": round(math.sqrt(R2), 9), "rho3": round(math.sqrt(R3), 9),
                "det_bound": self.point_margin, "finest_box_deg": round(self.finest, 9)}


@dataclass
class AspectMap:
    """The aspects of a slice (or of the joint space within limits) on a proved subdivision."""

    sub: Subdivision
    analysis: Analysis
    aspects: list[Aspect]
    by_region: dict = field(default_factory=dict)   # (sign, region index) -> Aspect
    note: str = ""                                  # what is unsettled ('' when proved)

    @property
    def count(self) -> int:
        """The number of aspects found: the count when :attr:`count_proved`, else a proved
        lower bound (distinct regions are distinct aspects)."""
        return len(self.aspects)

    @property
    def count_proved(self) -> bool:
        return self.analysis.count_proved()

    @property
    def count_upper(self) -> int | None:
        """A proved upper bound of the count (None while a box is undecided)."""
        if any(self.analysis.unresolved.values()):
            return None
        return sum(len(r.pieces) for rs in self.analysis.regions.values() for r in rs)

    @property
    def complete(self) -> bool:
        return self.count_proved

    def count_text(self) -> str:
        """The count as a person reads it: a number only when it is proved."""
        if self.count_proved:
            return f"{self.count} aspects (count proved)"
        up = self.count_upper
        return (f"at least {self.count} aspects (count not proved"
                + (f"; at most {up}" if up is not None else "") + ")")

    def aspect_at(self, key, sign: int) -> Aspect | None:
        """The aspect of the region holding the leaf ``key`` for the sign (None: no aspect)."""
        reg = self.analysis.region_of[sign].get(key)
        return None if reg is None else self.by_region.get((sign, reg))

    def anchor(self, point, sign: int):
        """A free leaf that the certified free point (or mode ball) ``point`` reaches by a
        proved segment, or None (the point's leaf is not free yet)."""
        return anchor_leaf(self.sub, point, sign)

    def aspect_of(self, point, sign: int) -> Aspect | None:
        """The aspect of a certified free point (None: not located at this subdivision)."""
        key = self.anchor(point, sign)
        return None if key is None else self.aspect_at(key, sign)


def anchor_leaf(sub: Subdivision, point, sign: int):
    """The leaf holding ``point`` (exact or balls, ``(rho1, alpha, theta1)``) when it is free of
    the sign and the segment from the point to its centre is proved free; else None."""
    mid = [float(x.mid()) if hasattr(x, "mid") else float(x) for x in point]
    key = sub.leaf_at(mid)
    if key is None or sub.status[key][0 if sign > 0 else 1] != FREE:
        return None
    c = unwrap_near(sub.centre(key), mid)
    if certify_path(sub.cm, [point, c], sign, sub.limits, 4) is None:
        return None
    return key


def unwrap_near(p: tuple, near) -> tuple:
    """The exact point ``p`` with its angles moved by whole turns next to the floats ``near``."""
    from .cells import exact
    out = [p[0]]
    for x, y in zip(p[1:], near[1:]):
        k = round((float(y) - float(x)) / (2 * math.pi))
        out.append(x if k == 0 else exact(float(x) + 2 * math.pi * k))
    return tuple(out)


def aspect_map(g: Geometry, space, limits: Limits | None, anchors=(), wanted=None, log=None,
               max_boxes: int | None = None) -> AspectMap:
    """The aspects of ``space`` (a slice's ``rho1``, or ``(lo, hi)``: the joint space with
    ``rho1`` in that stroke) on a subdivision refined until their count is a theorem (or the
    budget ends), every point of ``anchors`` (``(point, sign)``: certified free points, e.g.
    assembly modes) in a free leaf; ``wanted(analysis)`` adds leaves to split (the planner's
    pairs)."""
    sub = Subdivision(g, space, limits, max_boxes=max_boxes)
    anchors = list(anchors)

    def anchor_all():
        """Split each anchor's leaf until it is free (a certified free point has a free
        neighbourhood) and the point reaches its centre by a proved segment."""
        for point, sign in anchors:
            mid = [float(x.mid()) if hasattr(x, "mid") else float(x) for x in point]
            while anchor_leaf(sub, point, sign) is None:
                key = sub.leaf_at(mid)
                if key is None or not sub.split([key], eager=False):
                    break

    an = refine(sub, None if wanted is None else (lambda an: wanted(sub, an)), log, anchor_all)
    return _aspects_of(sub, an)


def _aspects_of(sub: Subdivision, an: Analysis) -> AspectMap:
    aspects, by_region = [], {}
    number = 0
    for s in (1, -1):
        for i, reg in enumerate(an.regions[s]):
            if not reg.pieces:
                continue
            free = reg.free
            best = min(free, key=lambda k: (-sub.volume(k), sub.position(k)))  # a largest box
            point = sub.centre(best)
            with working_digits(BOX_DIGITS):
                bound = box_free(sub.cm, tuple(arb_q(x) for x in point), s, sub.limits)
            if bound is None:                      # the centre of a free box is free
                raise CertificationError("the centre of a proved free box was not proved free")
            number += 1
            finest = min(sub.width_deg(k) for k in reg.leaves)
            a = Aspect(number, s, i, len(reg.leaves), len(free), len(reg.pieces),
                       sum(sub.volume(k) for k in free), sum(sub.volume(k) for k in reg.leaves),
                       finest, point, float(bound.lower()))
            aspects.append(a)
            by_region[(s, i)] = a
    return AspectMap(sub, an, aspects, by_region, unsettled(sub, an))


def aspects(g: Geometry, rho1, limits: Limits | None = None, anchors=(), log=None,
            max_boxes: int | None = None) -> AspectMap:
    """The aspects of the slice ``rho1`` (a leg length) or, with ``rho1 = (lo, hi)``, of the
    joint space with ``rho1`` in the stroke, counted by proof (:func:`aspect_map`).

    >>> g = Geometry.from_text("paper", {"A2x": "15.91", "A3x": "0", "A3y": "10",
    ...                        "d1": "17.04", "d2": "16.54", "d3": "20.84"})
    >>> m = aspects(g, "14.98")
    >>> [a.sign for a in m.aspects], m.count_proved     # two, one per sign of det
    ([1, -1], True)
    """
    limits = stroke_limits(limits)
    if isinstance(rho1, tuple):
        if limits is None or limits.lo <= 0:
            raise ConfigError("limits", None if limits is None else limits.text(),
                              "must be given, with rho_min > 0, for the joint space "
                              "(rho1 is a coordinate there)")
        rho1 = (limits.lo, limits.hi)
    else:
        rho1 = leg_length(rho1, "rho1")
        if limits is not None and not limits.lo <= rho1 <= limits.hi:
            raise ConfigError("limits", limits.text(), f"excludes the slice's rho1 = "
                              f"{canonical_decimal(rho1)}: no configuration of the slice is "
                              "within the strokes")
    return aspect_map(g, rho1, limits, anchors, log=log, max_boxes=max_boxes)


# --- assembly modes on the map -------------------------------------------------------------------

@dataclass
class LocatedMode:
    number: int
    pose: Pose
    sign: int
    margin: float                       # proved lower bound of |Delta| at the mode (display)
    aspect: Aspect | None = None

    def point(self, rho1: Fraction) -> tuple:
        """``(rho1, alpha, theta1)``: the exact leg length and the mode's balls."""
        return (Fraction(rho1), self.pose.alpha, self.pose.theta1)


def located_modes(g: Geometry, rho1: Fraction, rho2: Fraction, rho3: Fraction
                  ) -> list[LocatedMode]:
    """The certified assembly modes of a joint point with the sign of ``Delta`` at each (a ball
    that excludes 0; at a singular point the modes are refused)."""
    cm = ConfigurationMap(g)
    poses = assembly_modes(g, rho1, rho2, rho3, MODE_DIGITS)
    out = []
    with working_digits(MODE_DIGITS):
        for k, p in enumerate(poses, 1):
            D, _, _ = cm.balls(arb_q(rho1), p.alpha, p.theta1)
            if D.contains(0):
                raise CertificationError(
                    f"the joint point (rho1, rho2, rho3) = ({canonical_decimal(rho1)}, "
                    f"{canonical_decimal(rho2)}, {canonical_decimal(rho3)}) has a mode on the "
                    "singular curve: move the point off it")
            out.append(LocatedMode(k, p, 1 if D > 0 else -1, float(abs(D).lower())))
    return out


def mode_anchors(modes: list[LocatedMode], rho1: Fraction) -> list:
    """The modes as anchors of a subdivision: ``(point, sign)``."""
    return [(m.point(rho1), m.sign) for m in modes]


# --- the stage -----------------------------------------------------------------------------------

def aspects_table(g: Geometry, amap: AspectMap, limits: Limits | None) -> pd.DataFrame:
    rows = []
    for a in amap.aspects:
        rows.append({"limits": "none" if limits is None else limits.text(),
                     **a.as_row(g, amap.count_proved),
                     "count": amap.count, "count_proved": amap.count_proved,
                     "layers": amap.sub.base[0] if amap.sub.joint else 1})
    return pd.DataFrame(rows, columns=TABLE_COLUMNS)


TABLE_COLUMNS = ["limits", "aspect", "det_sign", "boxes", "free_boxes", "size_lower",
                 "size_upper", "pieces", "connected", "separated", "rho1", "alpha", "theta1",
                 "alpha_deg", "theta1_deg", "rho2", "rho3", "det_bound", "finest_box_deg",
                 "count", "count_proved", "layers"]


def region_modes(g: Geometry, rho1: Fraction, regions: pd.DataFrame, limits: Limits | None):
    """The certified modes of each region's sample point (none outside the strokes)."""
    out = []
    for _, r in regions.iterrows():
        r2, r3 = Fraction(str(r.sample_rho2)), Fraction(str(r.sample_rho3))
        inside = limits is None or (limits.contains(r2) and limits.contains(r3))
        modes = []
        if inside:
            try:
                modes = located_modes(g, rho1, r2, r3)
            except CertificationError:
                modes = []
        out.append((r, r2, r3, inside, modes))
    return out


def regions_table(rho1: Fraction, amap: AspectMap, located: list,
                  limits: Limits | None) -> pd.DataFrame:
    """Each region of the joint slice (its certified sample point): which aspects its assembly
    modes belong to (``?``: a mode not located at the finest subdivision)."""
    rows = []
    for r, r2, r3, inside, modes in located:
        names = []
        for m in modes:
            a = amap.aspect_of(m.point(rho1), m.sign)
            names.append("?" if a is None else str(a.number))
        rows.append({"limits": "none" if limits is None else limits.text(),
                     "region": int(r.region), "rho2": str(r2), "rho3": str(r3),
                     "rho2_display": float(r2), "rho3_display": float(r3),
                     "modes": int(r.modes), "within_limits": inside,
                     "aspects": " ".join(sorted(names, key=lambda x: (len(x), x)))})
    return pd.DataFrame(rows)


def colour_of(a: Aspect, cmap):
    return cmap((a.number - 1) % 20)


def draw_aspects(ax, amap: AspectMap, cmap, alpha: float = 1.0, refined: bool = True):
    """The slice's torus in degrees as vector boxes: each aspect's free boxes in its colour, the
    undecided boxes along its boundary lighter, and (``refined``) the outlines of the boxes the
    subdivision refined (thin passages, walls, the curves). One compound path per colour (an
    SVG of a few paths, not one element per box)."""
    import numpy as np
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MPath
    sub = amap.sub
    refined_below = 360 / sub.base[-1] / 4          # boxes split at least twice per side
    groups: dict = {}                               # colour -> rectangles
    edges = []
    for key, st in sub.status.items():
        (a0, a1), (t0, t1) = (tuple(math.degrees(x) for x in side) for side in sub.float_box(key))
        rect = ((a0, t0), (a1, t0), (a1, t1), (a0, t1), (a0, t0))
        col = None
        for n, s in enumerate((1, -1)):
            asp = amap.aspect_at(key, s)
            if asp is None:
                continue
            c = tuple(colour_of(asp, cmap)[:3])
            col = c if st[n] == FREE else tuple(0.5 + x / 2 for x in c)
            if st[n] == FREE:
                break
        if col is not None:
            groups.setdefault(col, []).append(rect)
        if refined and sub.width_deg(key) <= refined_below:
            edges.append(rect)

    def compound(rects):
        verts = np.array(rects, float).reshape(-1, 2)
        codes = np.tile([MPath.MOVETO] + [MPath.LINETO] * 3 + [MPath.CLOSEPOLY], len(rects))
        return MPath(verts, codes)

    # add_artist: the limits are set below (add_patch would walk every box for them)
    for col in sorted(groups):
        ax.add_artist(PathPatch(compound(groups[col]), facecolor=col, edgecolor="none",
                                alpha=alpha, lw=0))
    if edges:
        ax.add_artist(PathPatch(compound(edges), facecolor="none", edgecolor="0.25", lw=0.1))
    ax.set_xlim(-180, 180)
    ax.set_ylim(-180, 180)


def aspect_samples(amap: AspectMap, rho1: Fraction, n: int = 128):
    """``(rho2, rho3, aspect)`` of a grid of configurations lying in free boxes (display)."""
    sub = amap.sub
    ang = -math.pi + (np.arange(n) + 0.5) * 2 * math.pi / n
    A, T = np.meshgrid(ang, ang, indexing="ij")
    _, R2, R3 = sub.cm.floats(float(rho1), A, T)
    out = {}
    for i in range(n):
        for j in range(n):
            key = sub.leaf_at((rho1, ang[i], ang[j]))
            if key is None:
                continue
            for k, s in enumerate((1, -1)):
                if sub.status[key][k] == FREE:
                    a = amap.aspect_at(key, s)
                    if a is not None:
                        out.setdefault(a.number, []).append((math.sqrt(R2[i, j]),
                                                             math.sqrt(R3[i, j])))
    return out


def figure(g: Geometry, rho1: Fraction, maps: list, curves: pd.DataFrame,
           regions: list[pd.DataFrame], stem) -> list:
    """Per limit set: the torus coloured by aspect with the singular curves (the refined boxes
    outlined), and the joint slice with the image of each aspect and, per region, its modes'
    aspects."""
    plt = mpl()
    rows = len(maps)
    fig, axes = plt.subplots(rows, 2, figsize=(11, 4.8 * rows), squeeze=False)
    cmap = plt.get_cmap("tab20")
    for (limits, amap), reg, (ax0, ax1) in zip(maps, regions, axes):
        draw_aspects(ax0, amap, cmap)
        plot_cspace_curves(ax0, curves, lw=0.8)
        for a in amap.aspects:
            ax0.annotate(f"{a.number}{'+' if a.sign > 0 else '-'}",
                         (math.degrees(a.point[1]), math.degrees(a.point[2])), ha="center",
                         va="center", fontsize=8, fontweight="bold")
        lim = "no stroke limits" if limits is None else f"strokes [{limits.text()}]"
        ax0.set_title(f"$\\rho_1 = {float(rho1):g}$, {lim}: {amap.count_text()}",
                      fontsize=10)
        ax0.set_xlabel(r"$\alpha$ (degrees)")
        ax0.set_ylabel(r"$\theta_1$ (degrees)")
        samples = sorted(aspect_samples(amap, rho1).items())
        if samples:
            allxy = np.concatenate([np.array(pts) for _, pts in samples])
            lo, hi = allxy.min(axis=0), allxy.max(axis=0)
            bins = 90   # each aspect's image as the polygons of its occupied cells (vectors)
            xe, ye = (np.linspace(lo[k], hi[k] + 1e-9 * (1 + abs(hi[k])), bins + 1)
                      for k in (0, 1))
            xc, yc = (xe[:-1] + xe[1:]) / 2, (ye[:-1] + ye[1:]) / 2
        for number, pts in samples:
            xy = np.array(pts)
            H, _, _ = np.histogram2d(xy[:, 0], xy[:, 1], bins=(xe, ye))
            ax1.contourf(xc, yc, despeckle((H.T > 0).astype(int)), levels=[0.5, 1.5],
                         colors=[cmap((number - 1) % 20)], alpha=0.35)
        plot_joint_curves(ax1, curves, lw=0.8)
        for _, r in reg.iterrows():
            if r.within_limits and r.aspects:
                ax1.annotate(r.aspects, (r.rho2_display, r.rho3_display), ha="center",
                             fontsize=7, color="k",
                             bbox=dict(boxstyle="round,pad=0.15", fc="white", alpha=0.7, lw=0))
        if limits is not None:
            for v in (limits.lo, limits.hi):
                ax1.axvline(float(v), color="0.5", lw=0.6, ls=":")
                ax1.axhline(float(v), color="0.5", lw=0.6, ls=":")
        ax1.set_xlabel(r"$\rho_2$")
        ax1.set_ylabel(r"$\rho_3$")
        ax1.set_title("Images of the aspects; labels: the aspects of a region's modes",
                      fontsize=10)
    fig.tight_layout()
    return save(fig, stem)


def run(curves: str, regions: str, geometry: Geometry, rho1: Fraction, limits: list,
        table: str, region_aspects: str, png: str, svg: str, pdf: str,
        sidecar: str) -> dict:
    """The stage: the aspects of the slice without limits and within each limit set of
    ``limits`` (the slice's ``connect`` entries)."""
    g = geometry
    rho1 = leg_length(rho1, "rho1")
    sets = [None] + [stroke_limits(x) for x in limits]
    sets = list(dict.fromkeys(sets))
    cv = pd.read_csv(curves)
    rg = pd.read_csv(regions, dtype={"sample_rho2": str, "sample_rho3": str})
    maps, tables, regs = [], [], []
    summary = {}
    for lim in sets:
        name = "none" if lim is None else lim.text()
        located = region_modes(g, rho1, rg, lim)
        anchors = [(m.point(rho1), m.sign) for *_, modes in located for m in modes]
        amap = aspect_map(g, rho1, lim, anchors,
                          log=lambda line: print(f"aspects: limits {name}: {line}", flush=True))
        maps.append((lim, amap))
        tables.append(aspects_table(g, amap, lim))
        regs.append(regions_table(rho1, amap, located, lim))
        summary[name] = {
            "count": amap.count, "count_proved": amap.count_proved,
            "count_upper": amap.count_upper, "boxes": len(amap.sub.status),
            "evaluations": amap.sub.evaluations,
            "finest_box_deg": min((a.finest for a in amap.aspects), default=None),
            "all_separated": True, "all_connected": amap.count_proved,
            "unsettled": amap.note}
        print(f"aspects: limits {name}: {amap.count_text()}, {len(amap.sub.status)} boxes"
              + (f"; {amap.note}" if amap.note else ""), flush=True)
    write_table(table, pd.concat(tables, ignore_index=True))
    write_table(region_aspects, pd.concat(regs, ignore_index=True))
    outs = figure(g, rho1, maps, cv, regs, stem_of(png, svg, pdf))
    write_sidecar(sidecar, "aspects", {"rho1": canonical_decimal(rho1),
                                       "limits": [s.text() if s else "none" for s in sets]},
                  inputs=[curves, regions], outputs=[table, region_aspects, *outs],
                  summary=summary)
    return summary
