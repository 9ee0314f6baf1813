"""Stage ``aspects``: the aspects of a slice, within leg strokes or without.

An aspect (Wenger and Chablat) is a connected component of the configuration torus
``(alpha, theta1)`` minus the singular curve ``F1 = 0`` (and minus the configurations with a leg
outside its stroke, when limits are given): the largest regions a slice's configurations fill
without meeting a singularity. On one aspect ``det d(rho2, rho3)/d(alpha, theta1)`` has one sign.

The torus is cut into cells (:mod:`rpr3alg.maps.cells`); the cells that float samples show to
hold free points of a sign form *open* components, each enclosed by a wall of cells proved in
balls to hold none. So distinct open components are distinct aspects (proved), and each is given
a certified interior point (a ball proves ``s Delta > 0`` and the legs inside their strokes
there). An open component in which the fully free cells form several pieces may hold several
aspects joined or not through a narrow passage; ``pieces`` says how many, and the resolution
doubles (up to a cap) until every open component has one piece or the cap is reached.

Outputs: ``aspects.csv`` (one row per aspect and limit set), ``aspects_regions.csv`` (each
region of the joint slice, from the modes stage: its modes' aspects) and ``aspects.png/svg``.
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
from ..plot import mpl, plot_cspace_curves, plot_joint_curves, save, stem_of
from ..steps.direct_kinematics import Pose, assembly_modes
from .cells import BOX_DIGITS, CellGrid, ConfigurationMap, box_free, components, dilate

SLICE_RESOLUTIONS = (128, 256, 512)              # cells per side of the torus, tried in turn
JOINT_RESOLUTIONS = ((12, 96), (24, 160), (40, 224))   # (rho1 layers, cells per side)
MODE_DIGITS = 30


@dataclass
class Aspect:
    """One aspect: a proved-separate open component of one sign."""

    number: int
    sign: int
    label: int                          # its label among the open components of its sign
    cells: int                          # open cells
    interior_cells: int                 # fully free cells
    pieces: int                         # pieces of fully free cells (1: resolved)
    separated: bool                     # its wall is proved
    point: tuple                        # certified interior point (rho1, alpha, theta1), exact
    point_margin: float                 # proved lower bound of |det| there (display)

    def as_row(self, g: Geometry, cell_volume: float) -> dict:
        r, a, t = (float(x) for x in self.point)
        _, R2, R3 = ConfigurationMap(g).floats(r, a, t)
        return {"aspect": self.number, "det_sign": "+" if self.sign > 0 else "-",
                "cells": self.cells, "interior_cells": self.interior_cells,
                "size_estimate": round(self.interior_cells * cell_volume, 6),
                "size_upper": round(self.cells * cell_volume, 6),
                "pieces": self.pieces, "separated": "proved" if self.separated else "not proved",
                "rho1": str(self.point[0]),
                "alpha": str(self.point[1]), "theta1": str(self.point[2]),
                "alpha_deg": round(math.degrees(a), 9), "theta1_deg": round(math.degrees(t), 9),
                "rho2": round(math.sqrt(R2), 9), "rho3": round(math.sqrt(R3), 9),
                "det_bound": self.point_margin}


@dataclass
class AspectMap:
    """The aspects of a slice (or of the joint space within limits) on a cell grid."""

    grid: CellGrid
    labels: dict                        # sign -> open-component labels of the cells
    proved: dict                        # sign -> {label: wall proved}
    aspects: list[Aspect]
    by_label: dict = field(default_factory=dict)   # (sign, label) -> Aspect

    def aspect_of(self, cells, sign: int) -> Aspect | None:
        labs = {int(self.labels[sign][c]) for c in cells} - {-1}
        if len(labs) != 1:
            return None
        return self.by_label.get((sign, labs.pop()))

    @property
    def complete(self) -> bool:
        """Every aspect proved separate from the others."""
        return all(a.separated for a in self.aspects)


def _deepest(mask: np.ndarray, periodic) -> tuple:
    """A cell of ``mask`` farthest (in face steps) from its outside: erosion until it vanishes."""
    cur = mask
    for _ in range(max(mask.shape)):
        nxt = ~dilate(~cur, periodic)
        if not nxt.any():
            break
        cur = nxt
    return tuple(int(x) for x in np.argwhere(cur)[len(np.argwhere(cur)) // 2])


def aspect_map(g: Geometry, rho1, limits: Limits | None, n: int, layers: int = 1,
               seeds_of=None) -> AspectMap:
    """The aspects on one grid: every open component holding fully free cells (or a seed cell,
    ``seeds[sign]``: e.g. the cells of assembly modes), its wall proved, an interior point
    certified."""
    grid = CellGrid(g, rho1, limits, n, layers)
    seeds = seeds_of(grid) if seeds_of is not None else {}
    labels, proved, aspects, by_label = {}, {}, [], {}
    number = 0
    for s in (1, -1):
        inter = components(grid.interior[s], grid.periodic)
        first = [tuple(int(x) for x in np.argwhere(inter == k)[0])
                 for k in range(int(inter.max()) + 1)]
        lab, ok = grid.enclose(s, first + list(seeds.get(s, [])))
        inter = components(grid.interior[s], grid.periodic)
        labels[s], proved[s] = lab, ok
        for L in sorted(ok):
            comp = lab == L
            pieces_lab = np.unique(inter[comp & (inter >= 0)])
            pieces = len(pieces_lab)
            interior = comp & grid.interior[s]
            point, margin = _interior_point(grid, interior, s)
            if point is None:
                continue
            number += 1
            a = Aspect(number, s, L, int(comp.sum()), int(interior.sum()), pieces, ok[L],
                       point, margin)
            aspects.append(a)
            by_label[(s, L)] = a
    return AspectMap(grid, labels, proved, aspects, by_label)


def _interior_point(grid: CellGrid, interior: np.ndarray, sign: int):
    """A certified free point: the centre of a deepest fully free cell, proved in balls."""
    if not interior.any():
        return None, 0.0
    cell = _deepest(interior, grid.periodic)
    p = grid.center(cell)
    with working_digits(BOX_DIGITS):
        bound = box_free(grid.cm, tuple(arb_q(x) for x in p), sign, grid.limits)
    if bound is None:
        return None, 0.0
    return p, float(bound.lower())


def aspects(g: Geometry, rho1, limits: Limits | None = None, seeds_of=None,
            resolutions=None) -> AspectMap:
    """The aspects of the slice ``rho1`` (a leg length) or, with ``rho1 = (lo, hi)``, of the
    joint space with ``rho1`` in the stroke: the grid is refined until every aspect is
    separated and in one piece, or the last resolution is reached.

    ``seeds_of(grid)`` gives the seed cells per sign (assembly modes to locate).

    >>> g = Geometry.from_text("paper", {"A2x": "15.91", "A3x": "0", "A3y": "10",
    ...                        "d1": "17.04", "d2": "16.54", "d3": "20.84"})
    >>> [a.sign for a in aspects(g, "14.98").aspects]     # two, one per sign of det
    [1, -1]
    """
    limits = stroke_limits(limits)
    joint = isinstance(rho1, tuple)
    if joint:
        if limits is None or limits.lo <= 0:
            raise ConfigError("limits", None if limits is None else limits.text(),
                              "must be given, with rho_min > 0, for the joint space "
                              "(rho1 is a coordinate there)")
        rho1 = (limits.lo, limits.hi)
        res = resolutions or JOINT_RESOLUTIONS
    else:
        rho1 = leg_length(rho1, "rho1")
        if limits is not None and not limits.lo <= rho1 <= limits.hi:
            raise ConfigError("limits", limits.text(), f"excludes the slice's rho1 = "
                              f"{canonical_decimal(rho1)}: no configuration of the slice is "
                              "within the strokes")
        res = resolutions or tuple((1, n) for n in SLICE_RESOLUTIONS)
    amap = None
    for layers, n in res:
        amap = aspect_map(g, rho1, limits, n, layers, seeds_of)
        if amap.complete:
            break
    return amap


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


def mode_seeds(modes: list[LocatedMode], rho1: Fraction):
    def seeds_of(grid: CellGrid) -> dict:
        out = {1: [], -1: []}
        for m in modes:
            out[m.sign] += grid.cells_of(m.point(rho1))
        return out
    return seeds_of


# --- the stage -----------------------------------------------------------------------------------

def aspects_table(g: Geometry, amap: AspectMap, limits: Limits | None) -> pd.DataFrame:
    grid = amap.grid
    vol = grid.cell_area * (1 if grid.layers == 1 else
                            float(grid.r_hi - grid.r_lo) / grid.layers)
    rows = []
    for a in amap.aspects:
        rows.append({"limits": "none" if limits is None else limits.text(),
                     **a.as_row(g, vol * (180 / math.pi) ** 2),
                     "resolution": grid.n, "layers": grid.layers})
    return pd.DataFrame(rows)


def regions_table(g: Geometry, rho1: Fraction, amap: AspectMap, regions: pd.DataFrame,
                  limits: Limits | None) -> pd.DataFrame:
    """Each region of the joint slice (its certified sample point): which aspects its assembly
    modes belong to."""
    rows = []
    for _, r in regions.iterrows():
        r2, r3 = Fraction(str(r.sample_rho2)), Fraction(str(r.sample_rho3))
        inside = limits is None or (limits.lo <= r2 <= limits.hi and limits.lo <= r3 <= limits.hi)
        names = []
        if inside:
            try:
                modes = located_modes(g, rho1, r2, r3)
            except CertificationError:
                modes = []
            for m in modes:
                a = amap.aspect_of(amap.grid.cells_of(m.point(rho1)), m.sign)
                names.append("?" if a is None else str(a.number))
        rows.append({"limits": "none" if limits is None else limits.text(),
                     "region": int(r.region), "rho2": str(r2), "rho3": str(r3),
                     "rho2_display": float(r2), "rho3_display": float(r3),
                     "modes": int(r.modes), "within_limits": inside,
                     "aspects": " ".join(sorted(names, key=lambda x: (len(x), x)))})
    return pd.DataFrame(rows)


def aspect_image(amap: AspectMap) -> np.ndarray:
    """Labels of the torus cells (of a slice) by aspect number (0: none), for a figure."""
    grid = amap.grid
    img = np.zeros(grid.shape[1:], dtype=int)
    for a in amap.aspects:
        img[(amap.labels[a.sign][0] == a.label) & grid.interior[a.sign][0]] = a.number
    return img


def aspect_colours(amap: AspectMap, cmap) -> np.ndarray:
    """The torus as an RGB image, each aspect in its colour of ``cmap`` (white: none), ready
    for ``imshow`` with ``alpha`` on the horizontal axis."""
    img = aspect_image(amap)
    rgb = np.ones(img.shape + (3,))
    for a in amap.aspects:
        rgb[img == a.number] = cmap((a.number - 1) % 20)[:3]
    return np.transpose(rgb, (1, 0, 2))


def figure(g: Geometry, rho1: Fraction, maps: list, curves: pd.DataFrame,
           regions: list[pd.DataFrame], stem) -> list:
    """Per limit set: the torus coloured by aspect with the singular curves, and the joint slice
    with the image of each aspect and, per region, its modes' aspects."""
    plt = mpl()
    rows = len(maps)
    fig, axes = plt.subplots(rows, 2, figsize=(11, 4.8 * rows), squeeze=False)
    cmap = plt.get_cmap("tab20")
    for (limits, amap), reg, (ax0, ax1) in zip(maps, regions, axes):
        img = aspect_image(amap)
        ax0.imshow(aspect_colours(amap, cmap), origin="lower", extent=(-180, 180, -180, 180),
                   interpolation="nearest")
        plot_cspace_curves(ax0, curves, lw=0.8)
        for a in amap.aspects:
            ax0.annotate(f"{a.number}{'+' if a.sign > 0 else '-'}",
                         (math.degrees(a.point[1]), math.degrees(a.point[2])), ha="center",
                         va="center", fontsize=8, fontweight="bold")
        lim = "no stroke limits" if limits is None else f"strokes [{limits.text()}]"
        ax0.set_title(f"Aspects, $\\rho_1 = {float(rho1):g}$, {lim}: {len(amap.aspects)}",
                      fontsize=10)
        ax0.set_xlabel(r"$\alpha$ (degrees)")
        ax0.set_ylabel(r"$\theta_1$ (degrees)")
        grid = amap.grid
        ac = grid.angle(np.arange(grid.n) + 0.5)
        A, T = np.meshgrid(ac, ac, indexing="ij")
        _, R2, R3 = grid.cm.floats(float(rho1), A, T)
        step = max(1, grid.n // 128)
        for a in amap.aspects:
            sel = (img == a.number)[::step, ::step]
            ax1.scatter(np.sqrt(R2[::step, ::step][sel]), np.sqrt(R3[::step, ::step][sel]), s=1,
                        color=cmap((a.number - 1) % 20), alpha=0.25, linewidths=0,
                        rasterized=True)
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
        table: str, region_aspects: str, png: str, svg: str, sidecar: str) -> dict:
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
        amap = aspects(g, rho1, lim)
        maps.append((lim, amap))
        tables.append(aspects_table(g, amap, lim))
        regs.append(regions_table(g, rho1, amap, rg, lim))
        summary["none" if lim is None else lim.text()] = {
            "aspects": len(amap.aspects), "resolution": amap.grid.n,
            "all_separated": all(a.separated for a in amap.aspects),
            "all_one_piece": all(a.pieces == 1 for a in amap.aspects)}
        print(f"aspects: limits {'none' if lim is None else lim.text()}: "
              f"{len(amap.aspects)} aspects at {amap.grid.n} cells per side", flush=True)
    write_table(table, pd.concat(tables, ignore_index=True))
    write_table(region_aspects, pd.concat(regs, ignore_index=True))
    outs = figure(g, rho1, maps, cv, regs, stem_of(png, svg))
    write_sidecar(sidecar, "aspects", {"rho1": canonical_decimal(rho1),
                                       "limits": [s.text() if s else "none" for s in sets]},
                  inputs=[curves, regions], outputs=[table, region_aspects, *outs],
                  summary=summary)
    return summary
