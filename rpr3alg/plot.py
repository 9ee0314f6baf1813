"""The one plotting library: colours, the matplotlib set-up, the drawing helpers every figure
shares (mode shading, singular curves, cusp circles) and deterministic saving.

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


def mpl():
    """``matplotlib.pyplot`` on the Agg backend, with the settings that make files
    deterministic (the backend is chosen before pyplot is first imported)."""
    import os

    import matplotlib
    if not os.environ.get("MPLBACKEND", "").endswith("backend_inline"):
        matplotlib.use("Agg")       # in a Jupyter kernel the inline backend (Agg too) stays
    import matplotlib.pyplot as plt
    matplotlib.rcParams.update({"svg.hashsalt": "rpr3alg", "font.size": 10,
                                "savefig.dpi": 150})
    return plt


def mode_image(modes: np.ndarray):
    """Mode counts as indices into the colour map of :data:`GREYS`, and that colour map."""
    from matplotlib.colors import ListedColormap
    cmap = ListedColormap([GREYS[k] for k in (0, 2, 4, 6)])
    return np.clip(modes // 2, 0, 3), cmap


def show_modes(ax, modes: np.ndarray, extent, **kwargs):
    """The mode counts ``modes`` (rows: the vertical axis) shaded over ``extent``; returns the
    colour map."""
    img, cmap = mode_image(modes)
    ax.imshow(img, origin="lower", extent=extent, cmap=cmap, vmin=0, vmax=3,
              interpolation="nearest", **kwargs)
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


def stem_of(png: str | Path, svg: str | Path) -> Path:
    """The stem of a figure declared as its two files (``joint.png``, ``joint.svg``): what
    :func:`save` writes, so that a stage writes exactly the files its rule declares.

    >>> stem_of("results/g/rho1_28.1/joint.png", "results/g/rho1_28.1/joint.svg").name
    'joint'
    """
    png, svg = Path(png), Path(svg)
    if (png.suffix, svg.suffix) != (".png", ".svg") or png.with_suffix("") != svg.with_suffix(""):
        raise ValueError(f"{png} and {svg} are not the .png and .svg of one figure")
    return png.with_suffix("")


def save(fig, stem: Path, exts: tuple[str, ...] = ("png", "svg")) -> list[Path]:
    """``fig`` as ``stem.png`` and ``stem.svg`` (or ``exts``), without dates or software
    versions in the files, written atomically; then the figure is closed."""
    import matplotlib.pyplot as plt   # loaded already: the figure was made by it
    paths = []
    for ext in exts:
        buf = io.BytesIO()
        fig.savefig(buf, format=ext, bbox_inches="tight",
                    metadata={"Date": None} if ext == "svg" else {"Software": None})
        path = stem.parent / f"{stem.name}.{ext}"  # a stem may hold a dot (rho1_28.1)
        write_atomic(path, buf.getvalue())
        paths.append(path)
    plt.close(fig)
    return paths
