"""Stage ``figures``: the slice as the paper draws it (Figs. 3 and 4), PNG and SVG.

``joint``: the singular curves in ``(rho2, rho3)``, regions filled by the number of assembly modes
(0 white, 2 light grey, 4 dark grey, 6 black, as in the paper), cusps circled and labelled as in
``cusps.csv``, and a zoomed inset around a cusp whose neighbourhood is too crowded to read at full
scale (cusp A of ``rho1 = 14.98``, as in Fig. 4). ``config``: the curves in the configuration
space ``(alpha, theta1)`` with the number of assembly modes written in each region (Fig. 3).

The joint axes follow the box of ``modes.csv`` (it follows the slice by default); a box that no
branch of the singular curve enters gives a figure of one shade, titled so.
"""
from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.patches import Patch, Rectangle

from ..core.artifacts import read_poly, write_sidecar
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from ..core.polys import DK as DK_RING
from ..core.scale import joint_origin
from ..plot import (CUSP_COLOUR, GREYS, SPECK_PIXELS, circle_cusps, mpl, occupied, place_labels,
                    plot_cspace_curves, plot_joint_curves, refine_modes, save, show_modes,
                    stem_of)
from .curves import cusp_clearance, joint_coordinates, joint_offsets
from .modes import count_modes_float


#: How much finer than the stage's raster the region edges of a figure are drawn.
REFINE = 3


def crowded_cusps(cusps, curves, span: float) -> list[int]:
    """Cusps too crowded to read at full scale: another piece of the curve passes within 1% of
    the span (a cusp like A of rho1 = 14.98, which McAree's study missed)."""
    return [k for k, c in enumerate(cusps.itertuples())
            if cusp_clearance(c, curves, 0.06 * span) < 0.01 * span]


def _box_of(modes) -> tuple[np.ndarray, np.ndarray, tuple[float, float, float, float]]:
    """The raster's grid and its box ``(rho2_min, rho2_max, rho3_min, rho3_max)``."""
    r2 = np.sort(modes["rho2"].unique())
    r3 = np.sort(modes["rho3"].unique())
    return r2, r3, (float(r2[0]), float(r2[-1]), float(r3[0]), float(r3[-1]))


def _box_label(box) -> str:
    return "[" + ", ".join(f"{x:.6g}" for x in box) + "]"


def _in_box(frame, box) -> np.ndarray:
    lo2, hi2, lo3, hi3 = box
    x = frame["rho2"].to_numpy(dtype=float)
    y = frame["rho3"].to_numpy(dtype=float)
    return (x >= lo2) & (x <= hi2) & (y >= lo3) & (y <= hi3)


def joint_figure(g, rho1: Fraction, modes, curves, cusps, DKpoly, stem: Path) -> list[Path]:
    """The paper's Fig. 4 (:func:`draw_joint`) as ``stem.png``, ``.svg`` and ``.pdf``."""
    return save(draw_joint(g, rho1, modes, curves, cusps, DKpoly), stem)


def in_offsets(g, rho1: Fraction, modes, curves, cusps):
    """The frames of a slice far from 0 (``modes.csv`` with offset columns,
    :func:`rpr3alg.maps.modes.far_box`) with their ``rho2, rho3`` replaced by the offsets from
    :func:`rpr3alg.core.scale.joint_origin` (the curve and the cusps placed by their angles,
    :func:`rpr3alg.maps.curves.joint_offsets`), and that origin; the frames as they are, and
    None, for any other slice."""
    if "rho2_offset" not in modes.columns:
        return modes, curves, cusps, None
    origin = joint_origin(g, Fraction(rho1))
    modes = modes.assign(rho2=modes["rho2_offset"], rho3=modes["rho3_offset"])
    out = []
    for frame in (curves, cusps):
        a, t = (np.radians(frame[c].to_numpy(dtype=float)) for c in ("alpha_deg", "theta1_deg"))
        x2, x3 = joint_offsets(g, rho1, a, t, origin)
        out.append(frame.assign(rho2=x2, rho3=x3))
    return modes, out[0], out[1], origin


def _offset_label(name: str, o) -> str:
    return f"$\\{name}$ (length units)" if o is None else \
        f"$\\{name} - {canonical_decimal(o)}$ (length units)"


def draw_joint(g, rho1: Fraction, modes, curves, cusps, DKpoly):
    """The joint slice: regions shaded by their number of assembly modes, the singular curves,
    the cusps circled and labelled, a zoom on a cusp too crowded to read; the figure. A slice
    far from 0 is drawn in offsets from its origin (:func:`in_offsets`), its axes say so."""
    plt = mpl()
    modes, curves, cusps, origin = in_offsets(g, rho1, modes, curves, cusps)
    r2, r3, box = _box_of(modes)
    grid = modes.pivot(index="rho3", columns="rho2", values="modes").to_numpy()
    span = r2[-1] - r2[0]
    curve_inside = bool(_in_box(curves, box).any())
    cusps_inside = cusps[_in_box(cusps, box)].reset_index(drop=True)
    zoom = crowded_cusps(cusps_inside, curves, span)[:2] if curve_inside else []
    fig = plt.figure(figsize=(6.4 + 3.2 * bool(zoom), 6.0))
    ax = fig.add_axes([0.08, 0.1, 0.8 / (1.5 if zoom else 1.0), 0.8])
    speck = SPECK_PIXELS
    if curve_inside:       # the region edges refined where they are (within 1/3 pixel)
        grid, r2, r3 = refine_modes(grid, r2, r3, lambda x, y: count_modes_float(
            DKpoly, g, rho1, x, y, origin=origin), REFINE)
        speck *= REFINE ** 2
    show_modes(ax, grid, (r2[0], r2[-1], r3[0], r3[-1]), nodes=True, speck=speck)
    plot_joint_curves(ax, curves)
    circle_cusps(ax, cusps["rho2"], cusps["rho3"])
    ax.set_xlim(r2[0], r2[-1])
    ax.set_ylim(r3[0], r3[-1])
    ax.set_xlabel(_offset_label("rho_2", None if origin is None else origin[0]))
    ax.set_ylabel(_offset_label("rho_3", None if origin is None else origin[1]))
    if curve_inside:
        ax.set_title(f"Singular curves and cusps, $\\rho_1 = {float(rho1):g}$ "
                     f"({len(cusps)} cusps)")
    else:
        ax.set_title(f"$\\rho_1 = {float(rho1):g}$: no singular curve in the box "
                     f"{_box_label(box)}\n({len(cusps)} cusps, all outside)", fontsize=9)
    legend = ax.legend(handles=[Patch(facecolor=GREYS[k], edgecolor="k", label=f"{k} modes")
                                for k in (0, 2, 4, 6)], loc="upper left", fontsize=8,
                       framealpha=0.9)
    insets, frames = [], []
    for n, k in enumerate(zoom):
        c = cusps_inside.iloc[k]
        w = 0.012 * span
        # beside the main axes, one above the other with room for the upper one's tick labels
        # and the lower one's title between them
        ins = ax.inset_axes([1.1, 0.56 - 0.56 * n, 0.42, 0.40])
        lr2 = np.linspace(c.rho2 - w, c.rho2 + w, 161)
        lr3 = np.linspace(c.rho3 - w, c.rho3 + w, 161)
        L2, L3 = np.meshgrid(lr2, lr3)
        show_modes(ins, count_modes_float(DKpoly, g, rho1, L2, L3, origin=origin),
                   (lr2[0], lr2[-1], lr3[0], lr3[-1]), nodes=True)
        plot_joint_curves(ins, curves, lw=1.0)
        circle_cusps(ins, [c.rho2], [c.rho3], s=120, linewidths=2)
        ins.set_xlim(lr2[0], lr2[-1])
        ins.set_ylim(lr3[0], lr3[-1])
        ins.set_title(f"cusp {c.cusp} (zoom)", fontsize=8)
        ins.tick_params(labelsize=6)
        ins.locator_params(nbins=4)
        ax.add_patch(Rectangle((lr2[0], lr3[0]), 2 * w, 2 * w, fill=False,
                               edgecolor=CUSP_COLOUR, lw=1.0, zorder=6))
        insets.append(ins)
        frames.append((c.cusp, lr2[-1], lr3[-1]))
    # the labels last, each clear of every text drawn and of the legend
    taken = occupied(fig, legend)
    place_labels(ax, list(zip(cusps["rho2"], cusps["rho3"])), list(cusps["cusp"]), taken,
                 color=CUSP_COLOUR, fontweight="bold")
    place_labels(ax, [(x, y) for _, x, y in frames], [f"zoom on {c}" for c, _, _ in frames],
                 taken, radius=1.0, fontsize=7, color=CUSP_COLOUR)
    return fig


def cspace_figure(rho1: Fraction, curves, cspace_modes, cspace_regions, cusps,
                  stem: Path, g: Geometry | None = None, DKpoly=None) -> list[Path]:
    """The paper's Fig. 3 (:func:`draw_cspace`) as ``stem.png``, ``.svg`` and ``.pdf``."""
    return save(draw_cspace(rho1, curves, cspace_modes, cspace_regions, cusps, g, DKpoly), stem)


def draw_cspace(rho1: Fraction, curves, cspace_modes, cspace_regions, cusps,
                g: Geometry | None = None, DKpoly=None):
    """The singular curves in ``(alpha, theta1)`` over the mode counts; the figure. With the
    geometry and ``DK`` (a slice near 0: not for one drawn in offsets), the region edges are
    refined (:func:`rpr3alg.plot.refine_modes`)."""
    plt = mpl()
    fig, ax = plt.subplots(figsize=(6.4, 6.0))
    table = cspace_modes.pivot(index="theta1_deg", columns="alpha_deg", values="modes")
    grid = table.to_numpy()
    a, t = table.columns.to_numpy(dtype=float), table.index.to_numpy(dtype=float)
    speck = SPECK_PIXELS
    if g is not None and DKpoly is not None and len(a) > 1 and len(t) > 1:
        def count(x, y):
            return count_modes_float(DKpoly, g, rho1, *joint_coordinates(
                g, rho1, np.radians(x), np.radians(y)))
        grid, a, t = refine_modes(grid, a, t, count, REFINE)
        speck *= REFINE ** 2
        show_modes(ax, grid, (a[0], a[-1], t[0], t[-1]), nodes=True, alpha=0.55, speck=speck)
    else:
        show_modes(ax, grid, (-180, 180, -180, 180), alpha=0.55)
    plot_cspace_curves(ax, curves)
    circle_cusps(ax, cusps["alpha_deg"], cusps["theta1_deg"], s=70)
    ax.set_xlim(-180, 180)
    ax.set_ylim(-180, 180)
    ax.set_xticks(range(-180, 181, 60))
    ax.set_yticks(range(-180, 181, 60))
    ax.set_xlabel(r"$\alpha$ (degrees)")
    ax.set_ylabel(r"$\theta_1$ (degrees)")
    ax.set_title(f"Singular curves (red) in $(\\alpha, \\theta_1)$, $\\rho_1 = {float(rho1):g}$;\n"
                 "shading and numbers: assembly modes of the configuration's leg lengths",
                 fontsize=9)
    # the cusps' labels first (they name what the text refers to), then a region's count where
    # it fits clear of every label
    taken = occupied(fig)
    place_labels(ax, list(zip(cusps["alpha_deg"], cusps["theta1_deg"])), list(cusps["cusp"]),
                 taken, radius=4.5, color=CUSP_COLOUR, fontweight="bold")
    renderer = fig.canvas.get_renderer()
    frame = ax.get_window_extent(renderer)
    for r in sorted(cspace_regions.itertuples(), key=lambda r: -r.pixels):
        if r.pixels < 40:
            continue
        t = ax.text(r.alpha_deg, r.theta1_deg, str(r.modes), ha="center", va="center",
                    fontsize=10, fontweight="bold", color="white" if r.modes == 6 else "black")
        b = t.get_window_extent(renderer)
        if not frame.contains(b.x0, b.y0) or not frame.contains(b.x1, b.y1) or any(
                min(b.x1, o.x1) > max(b.x0, o.x0) and min(b.y1, o.y1) > max(b.y0, o.y0)
                for o in taken):
            t.remove()
        else:
            taken.append(b)
    return fig


def run(modes: str, config_regions: str, config_modes: str, curves: str, cusps: str, DK: str,
        geometry: Geometry, rho1: Fraction, joint_png: str, joint_svg: str, joint_pdf: str,
        config_png: str, config_svg: str, config_pdf: str, sidecar: str) -> dict:
    """The stage: the joint figure (Fig. 4) and the configuration-space figure (Fig. 3)."""
    g = geometry
    modes_path, config_path, config_modes_path = modes, config_regions, config_modes
    curves_path, cusps_path, dk_path = curves, cusps, DK
    modes = pd.read_csv(modes_path)
    curves = pd.read_csv(curves_path)
    cusps = pd.read_csv(cusps_path)
    cspace_regions = pd.read_csv(config_path)
    cspace_modes = pd.read_csv(config_modes_path)
    DKpoly = read_poly(dk_path, DK_RING)
    paths = joint_figure(g, rho1, modes, curves, cusps, DKpoly,
                         stem_of(joint_png, joint_svg, joint_pdf))
    paths += cspace_figure(rho1, curves, cspace_modes, cspace_regions, cusps,
                           stem_of(config_png, config_svg, config_pdf),
                           None if "rho2_offset" in modes.columns else g, DKpoly)
    write_sidecar(sidecar, "figures", {"rho1": canonical_decimal(rho1)},
                  inputs=[modes_path, config_path, config_modes_path, curves_path, cusps_path,
                          dk_path],
                  outputs=paths, summary={"files": [p.name for p in paths]})
    return {"files": [str(p) for p in paths]}


def panel_figure(slices: list[tuple[Fraction, object, object, object]], title: str,
                 stem: Path) -> list[Path]:
    """Small multiples of the joint slice (the paper's Fig. 5): for each ``(rho1, modes,
    curves, cusps)``, regions shaded by mode count, curves, cusps circled."""
    plt = mpl()
    n = len(slices)
    cols = min(4, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(2.9 * cols, 2.9 * rows), squeeze=False)
    for ax in axes.ravel()[n:]:
        ax.axis("off")
    for ax, (rho1, modes, curves, cusps) in zip(axes.ravel(), slices):
        far = "rho2_offset" in modes.columns     # offsets from the origin: no geometry here to
        if far:                                  # place the curve by, the shading alone
            modes = modes.assign(rho2=modes["rho2_offset"], rho3=modes["rho3_offset"])
        r2, r3, box = _box_of(modes)   # each slice has its own box: each axes is labelled
        grid = modes.pivot(index="rho3", columns="rho2", values="modes").to_numpy()
        show_modes(ax, grid, (r2[0], r2[-1], r3[0], r3[-1]), nodes=True)
        if not far:
            plot_joint_curves(ax, curves, lw=0.5)
            circle_cusps(ax, cusps["rho2"], cusps["rho3"], s=30, linewidths=1.0)
        ax.set_xlim(r2[0], r2[-1])
        ax.set_ylim(r3[0], r3[-1])
        empty = ("\noffsets from the box (far from 0)" if far else
                 "" if _in_box(curves, box).any() else "\nno singular curve in the box")
        ax.set_title(f"$\\rho_1 = {float(rho1):g}$: {len(cusps)} cusps{empty}", fontsize=9)
        ax.tick_params(labelsize=6)
        ax.set_xlabel(r"$\rho_2$", fontsize=8)
        ax.set_ylabel(r"$\rho_3$", fontsize=8)
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    return save(fig, stem)


def run_panel(modes: list[str], curves: list[str], cusps: list[str], rho1: list[Fraction],
              title: str, png: str, svg: str, pdf: str, sidecar: str) -> dict:
    """The stage ``panel``: small multiples of the slices ``rho1`` of a geometry."""
    rho1s, modes_paths, curves_paths, cusps_paths = rho1, modes, curves, cusps
    slices = [(r, pd.read_csv(m), pd.read_csv(c), pd.read_csv(k))
              for r, m, c, k in zip(rho1s, modes_paths, curves_paths, cusps_paths)]
    paths = panel_figure(slices, title, stem_of(png, svg, pdf))
    write_sidecar(sidecar, "panel", {"rho1": [str(r) for r in rho1s]},
                  inputs=modes_paths + curves_paths + cusps_paths, outputs=paths,
                  summary={"slices": len(slices)})
    return {"files": [str(p) for p in paths]}
