"""The one plotting library: colours, the matplotlib set-up, the drawing helpers every figure
shares (mode shading as vector polygons, singular curves, cusp circles, labels placed clear of
each other) and deterministic saving (PNG, SVG with its text as text, PDF).

matplotlib is imported on the first drawing, not with this module: the modules that mostly
compute (the sweep, the surface, the trajectory, the studies) import it at their top.
"""
from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from .core.artifacts import write_atomic

#: Shades of the number of assembly modes (0 white, 2 light grey, 4 dark grey, 6 black, as in
#: the paper).
GREYS = {0: "#ffffff", 2: "#d0d0d0", 4: "#7a7a7a", 6: "#101010"}
CURVE_COLOUR = "#c0392b"
CUSP_COLOUR = "#1f4e9c"
#: The files of a figure: a raster for screens, vectors for papers.
FIGURE_EXTS = ("png", "svg", "pdf")
#: Regions of the mode raster smaller than this many pixels are specks (a root miscounted beside
#: the curve), not regions: they take the count of their surroundings.
SPECK_PIXELS = 4


def mpl():
    """``matplotlib.pyplot`` on the Agg backend, with the settings that make files
    deterministic (the backend is chosen before pyplot is first imported)."""
    import os

    import matplotlib
    if not os.environ.get("MPLBACKEND", "").endswith("backend_inline"):
        matplotlib.use("Agg")       # in a Jupyter kernel the inline backend (Agg too) stays
    import matplotlib.pyplot as plt
    # svg.fonttype none: text stays text (searchable, editable); pdf.fonttype 42: TrueType
    matplotlib.rcParams.update({"svg.hashsalt": "rpr3alg", "svg.fonttype": "none",
                                "pdf.fonttype": 42, "font.size": 10, "savefig.dpi": 150})
    return plt


def mode_image(modes: np.ndarray):
    """Mode counts as indices into the colour map of :data:`GREYS`, and that colour map."""
    from matplotlib.colors import ListedColormap
    cmap = ListedColormap([GREYS[k] for k in (0, 2, 4, 6)])
    return np.clip(modes // 2, 0, 3), cmap


def despeckle(modes: np.ndarray, pixels: int = SPECK_PIXELS) -> np.ndarray:
    """``modes`` with every face-connected region of fewer than ``pixels`` pixels given the most
    common count of the pixels around it (repeated until none is left)."""
    from .maps.cells import components, dilate
    out = np.array(modes, dtype=int, copy=True)
    for _ in range(8):
        changed = False
        for value in np.unique(out):
            labels = components(out == value, (False, False))
            sizes = np.bincount(labels[labels >= 0])
            for k in np.flatnonzero(sizes < pixels):
                region = labels == k
                ring = dilate(region, (False, False)) & ~region
                if ring.any():
                    vals, counts = np.unique(out[ring], return_counts=True)
                    out[region] = vals[np.argmax(counts)]
                    changed = True
        if not changed:
            break
    return out


def refine_modes(modes: np.ndarray, x: np.ndarray, y: np.ndarray, count, factor: int = 3):
    """A raster ``factor`` times finer than ``modes`` (counts at the nodes ``x`` by ``y``, rows
    on ``y``) where the count changes: ``count(X, Y)`` (arrays of points) is evaluated only at
    the fine nodes within a coarse pixel of a change, the others keep their coarse node's
    count. Returns the fine grid and its nodes; the region edges then follow the curve within a
    third of a pixel, at a fraction of the cost of a whole fine raster."""
    modes = np.asarray(modes, dtype=int)
    ny, nx = modes.shape
    fx = np.linspace(x[0], x[-1], factor * (nx - 1) + 1)
    fy = np.linspace(y[0], y[-1], factor * (ny - 1) + 1)
    near_x = np.rint(np.arange(fx.size) / factor).astype(int)
    near_y = np.rint(np.arange(fy.size) / factor).astype(int)
    fine = modes[np.ix_(near_y, near_x)]
    change = np.zeros_like(modes, dtype=bool)      # coarse nodes with another count beside
    for axis in (0, 1):
        d = np.diff(modes, axis=axis) != 0
        lo = [slice(None)] * 2
        hi = [slice(None)] * 2
        lo[axis], hi[axis] = slice(None, -1), slice(1, None)
        change[tuple(lo)] |= d
        change[tuple(hi)] |= d
    grown = change.copy()
    grown[1:, :] |= change[:-1, :]
    grown[:-1, :] |= change[1:, :]
    grown[:, 1:] |= change[:, :-1]
    grown[:, :-1] |= change[:, 1:]
    todo = grown[np.ix_(near_y, near_x)]
    if todo.any():
        FX, FY = np.meshgrid(fx, fy)
        fine[todo] = np.asarray(count(FX[todo], FY[todo]), dtype=int)
    return fine, fx, fy


def _blend(colour: str, alpha: float) -> str:
    from matplotlib.colors import to_hex, to_rgb
    return to_hex([alpha * c + (1 - alpha) for c in to_rgb(colour)])


def show_modes(ax, modes: np.ndarray, extent, nodes: bool = False, alpha: float = 1.0,
               speck: int = SPECK_PIXELS, **kwargs):
    """The mode counts ``modes`` (rows: the vertical axis) shaded over ``extent`` as filled
    polygons (``contourf``: vectors in SVG and PDF, no image), specks of fewer than ``speck``
    pixels (and of less than a thousandth of the raster) removed (:func:`despeckle`); returns
    the colour map. ``extent`` is ``(x0, x1, y0, y1)``: the outer edges of the pixels, or with
    ``nodes`` the first and last sample points. ``alpha`` lightens the greys towards white
    (opaque: no seams where polygons meet)."""
    from matplotlib.colors import ListedColormap
    modes = np.asarray(modes)
    # a speck is small beside the raster: a raster of a few pixels has none
    img, cmap = mode_image(despeckle(modes, min(speck, modes.size // 1000)))
    if alpha != 1.0:
        cmap = ListedColormap([_blend(c, alpha) for c in cmap.colors])
    ny, nx = img.shape
    x0, x1, y0, y1 = (float(v) for v in extent)

    def axis(lo, hi, n):       # sample points, and whether the row of pixels is repeated
        if nodes and n > 1:
            return np.linspace(lo, hi, n), 0
        centres = lo + (np.arange(n) + 0.5) * (hi - lo) / n
        return np.concatenate([[lo], centres, [hi]]), 1   # edge pixels reach the edges
    (xs, px), (ys, py) = axis(x0, x1, nx), axis(y0, y1, ny)
    grid = np.pad(img, ((py, py), (px, px)), mode="edge")
    # a band between levels k - 1/2 and k + 1/2 for each grey; edges in the face colour so that
    # no hairline of the background shows between neighbouring polygons
    cs = ax.contourf(xs, ys, grid, levels=[-0.5, 0.5, 1.5, 2.5, 3.5], cmap=cmap, vmin=0,
                     vmax=3, **kwargs)
    cs.set_edgecolor("face")
    cs.set_linewidth(0.3)
    return cmap


def plot_joint_curves(ax, curves, lw=0.7):
    """The traced curves in the joint slice ``(rho2, rho3)``, one line per branch."""
    for _, grp in curves.groupby("branch"):
        ax.plot(grp["rho2"], grp["rho3"], color=CURVE_COLOUR, lw=lw)


def plot_cspace_curves(ax, curves, lw=0.8):
    """The traced curves in (alpha, theta1), cut where a branch wraps around +-180 degrees."""
    for _, grp in curves.groupby("branch"):
        a = grp["alpha_deg"].to_numpy()
        t = grp["theta1_deg"].to_numpy()
        cut = np.where((np.abs(np.diff(a)) > 180) | (np.abs(np.diff(t)) > 180))[0] + 1
        for sa, st in zip(np.split(a, cut), np.split(t, cut)):
            ax.plot(sa, st, color=CURVE_COLOUR, lw=lw)


def circle_cusps(ax, x, y, s=90, linewidths=1.5):
    """Cusps as open circles above the curves."""
    ax.scatter(x, y, s=s, facecolors="none", edgecolors=CUSP_COLOUR, linewidths=linewidths,
               zorder=5)


def stem_of(png: str | Path, svg: str | Path, pdf: str | Path | None = None) -> Path:
    """The stem of a figure declared as its files (``joint.png``, ``joint.svg``, and
    ``joint.pdf`` when given): what :func:`save` writes, so that a stage writes exactly the
    files its rule declares.

    >>> stem_of("results/g/rho1_28.1/joint.png", "results/g/rho1_28.1/joint.svg").name
    'joint'
    """
    png, svg = Path(png), Path(svg)
    if (png.suffix, svg.suffix) != (".png", ".svg") or png.with_suffix("") != svg.with_suffix(""):
        raise ValueError(f"{png} and {svg} are not the .png and .svg of one figure")
    if pdf is not None and (Path(pdf).suffix != ".pdf"
                            or Path(pdf).with_suffix("") != png.with_suffix("")):
        raise ValueError(f"{pdf} is not the .pdf of the figure {png}")
    return png.with_suffix("")


#: What each format may not record: no date, no software version (byte-identical files).
_METADATA = {"png": {"Software": None}, "svg": {"Date": None},
             "pdf": {"Creator": "rpr3alg", "Producer": None, "CreationDate": None}}


def save(fig, stem: Path, exts: tuple[str, ...] = FIGURE_EXTS) -> list[Path]:
    """``fig`` as ``stem.png``, ``stem.svg`` and ``stem.pdf`` (or ``exts``), without dates or
    software versions in the files, written atomically; then the figure is closed."""
    import matplotlib.pyplot as plt   # loaded already: the figure was made by it
    paths = []
    for ext in exts:
        buf = io.BytesIO()
        fig.savefig(buf, format=ext, bbox_inches="tight", metadata=_METADATA[ext])
        path = stem.parent / f"{stem.name}.{ext}"  # a stem may hold a dot (rho1_28.1)
        write_atomic(path, buf.getvalue())
        paths.append(path)
    plt.close(fig)
    return paths


# --- labels clear of each other ----------------------------------------------------------------

def _renderer(fig):
    return fig.canvas.get_renderer()


def text_boxes(fig) -> list[tuple[str, object]]:
    """Every visible, non-empty text of ``fig`` as drawn (titles, labels, tick labels of the
    ticks shown, annotations, legend entries): ``(text, window extent)`` pairs."""
    from matplotlib.text import Text
    fig.canvas.draw()
    renderer = _renderer(fig)
    out, seen = [], set()
    for ax in fig.axes:              # tick labels: only of the ticks the axis draws
        for axis in ax._axis_map.values():
            for tick in axis._update_ticks():
                for t in (tick.label1, tick.label2):
                    seen.add(id(t))
                    if t.get_visible() and t.get_text().strip():
                        out.append((t.get_text(), t.get_window_extent(renderer)))
            for t in axis.get_majorticklabels() + axis.get_minorticklabels():
                seen.add(id(t))
    for t in fig.findobj(Text):
        if id(t) in seen or not t.get_visible() or not t.get_text().strip():
            continue
        if t.axes is not None and not t.axes.get_visible():
            continue
        out.append((t.get_text(), t.get_window_extent(renderer)))
    return out


def text_collisions(fig, pad: float = 0.5) -> list[str]:
    """What is wrong with the texts of ``fig``: each pair whose boxes overlap (by more than
    ``pad`` pixels) and each text that leaves the figure; empty when all is clear."""
    boxes = text_boxes(fig)
    W, H = fig.canvas.get_width_height()
    problems = []
    for i, (s, b) in enumerate(boxes):
        if b.x0 < -pad or b.y0 < -pad or b.x1 > W + pad or b.y1 > H + pad:
            problems.append(f"{s!r} leaves the figure ({b.bounds})")
        for s2, b2 in boxes[i + 1:]:
            if min(b.x1, b2.x1) - max(b.x0, b2.x0) > pad and \
                    min(b.y1, b2.y1) - max(b.y0, b2.y0) > pad:
                problems.append(f"{s!r} overlaps {s2!r}")
    return problems


def occupied(fig, *artists) -> list:
    """Window extents taken already: every text of ``fig`` and the given artists (legends,
    insets with their tick labels)."""
    fig.canvas.draw()
    renderer = _renderer(fig)
    boxes = [b for _, b in text_boxes(fig)]
    for a in artists:
        boxes.append(a.get_tightbbox(renderer) if hasattr(a, "get_tightbbox")
                     else a.get_window_extent(renderer))
    return boxes


def _clear(b, boxes, frame) -> bool:
    if b.x0 < frame.x0 or b.y0 < frame.y0 or b.x1 > frame.x1 or b.y1 > frame.y1:
        return False
    return not any(min(b.x1, o.x1) > max(b.x0, o.x0) and min(b.y1, o.y1) > max(b.y0, o.y0)
                   for o in boxes)


def place_labels(ax, points, texts, taken: list, radius: float = 5.0, **kwargs) -> list:
    """Annotate each ``(x, y)`` of ``points`` with its text, at the first of several positions
    around it (nearest first) whose box overlaps nothing in ``taken`` (window extents) and stays
    inside the axes; the boxes placed are added to ``taken``. A label with no clear position is
    put at the least crowded one. ``radius``: the marker's radius in points. Points outside the
    axes' view get no label (None in the list returned)."""
    fig = ax.figure
    renderer = _renderer(fig)
    frame = ax.get_window_extent(renderer)
    (xlo, xhi), (ylo, yhi) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
    out = []
    dirs = [(1, 1), (-1, 1), (1, -1), (-1, -1), (1, 0), (-1, 0), (0, 1), (0, -1)]
    for (x, y), s in zip(points, texts):
        if not (xlo <= x <= xhi and ylo <= y <= yhi):
            out.append(None)
            continue
        best = None
        for r in (radius + 1, radius + 6, radius + 14, radius + 26):
            for dx, dy in dirs:
                t = ax.annotate(s, (x, y), xytext=(dx * r, dy * r), textcoords="offset points",
                                ha={1: "left", -1: "right", 0: "center"}[dx],
                                va={1: "bottom", -1: "top", 0: "center"}[dy],
                                annotation_clip=False, **kwargs)
                b = t.get_window_extent(renderer)
                inside = frame.x0 <= b.x0 and b.x1 <= frame.x1 and frame.y0 <= b.y0 \
                    and b.y1 <= frame.y1
                hits = sum(min(b.x1, o.x1) > max(b.x0, o.x0) and
                           min(b.y1, o.y1) > max(b.y0, o.y0) for o in taken) + 100 * (not inside)
                if best is None or hits < best[0]:
                    if best is not None:
                        best[1].remove()
                    best = (hits, t, b)
                else:
                    t.remove()
                if best[0] == 0:
                    break
            if best[0] == 0:
                break
        taken.append(best[2])
        out.append(best[1])
    return out
