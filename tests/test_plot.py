"""The plotting library: a figure's two declared files give its stem (anything else refused),
save() writes the same bytes every time and in any process, with no date or software version
in the files, and closes the figure; mode counts are shaded with the paper's greys (checked on
the rendered pixels, rows on the vertical axis); curves are cut where they wrap around 180
degrees; matplotlib is not imported with the module."""
import os
import re
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from matplotlib.colors import to_hex, to_rgba

from rpr3alg.plot import (CURVE_COLOUR, CUSP_COLOUR, GREYS, circle_cusps, despeckle, mode_image,
                          mpl, place_labels, plot_cspace_curves, plot_joint_curves, refine_modes,
                          save, show_modes, stem_of, text_collisions)

# the same figure in this process and in another one (with another hash seed)
FIGURE = """
import numpy as np, pandas as pd
from rpr3alg.plot import mpl, show_modes, plot_joint_curves, circle_cusps
def figure():
    plt = mpl()
    fig, ax = plt.subplots(figsize=(2, 1.5))
    show_modes(ax, np.array([[0, 2, 2], [4, 6, 4], [2, 2, 0]]), (10, 30, 10, 30))
    s = np.linspace(0, 6.2, 40)
    plot_joint_curves(ax, pd.DataFrame({"branch": [0] * 40 + [1] * 40,
                                        "rho2": list(20 + 5 * np.cos(s)) + list(15 + s),
                                        "rho3": list(20 + 5 * np.sin(s)) + list(12 + s)}))
    circle_cusps(ax, [20, 25], [25, 20])
    ax.set_title("rho1 = 14.98")
    return fig
"""


def _figure():
    space: dict = {}
    exec(FIGURE, space)
    return space["figure"]()


def _png_chunks(data: bytes) -> list[bytes]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    chunks, i = [], 8
    while i < len(data):
        n, = struct.unpack(">I", data[i:i + 4])
        chunks.append(data[i + 4:i + 8])
        i += 12 + n
    return chunks


# --- stems -----------------------------------------------------------------------------------------------

def test_stem_of_a_figure_declared_as_two_files():
    assert stem_of("results/g/rho1_28.1/joint.png", "results/g/rho1_28.1/joint.svg") == \
        Path("results/g/rho1_28.1/joint")
    assert stem_of(Path("out/rho1_28.1.png"), "out/rho1_28.1.svg") == Path("out/rho1_28.1")
    assert stem_of("a/joint.png", "a/joint.svg", "a/joint.pdf") == Path("a/joint")
    with pytest.raises(ValueError, match="is not the .pdf of the figure"):
        stem_of("a/joint.png", "a/joint.svg", "a/config.pdf")


@pytest.mark.parametrize("png,svg", [("a/joint.png", "a/config.svg"),    # two figures
                                     ("a/joint.svg", "a/joint.png"),     # swapped
                                     ("a/joint.png", "a/joint.png"),
                                     ("a/joint.jpg", "a/joint.svg"),
                                     ("a/joint.png", "b/joint.svg"),     # two folders
                                     ("a/joint", "a/joint.svg")])
def test_stem_of_refuses_files_of_different_figures(png, svg):
    with pytest.raises(ValueError, match="are not the .png and .svg of one figure"):
        stem_of(png, svg)


# --- saving ----------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    """The figure saved twice, each built anew: ``(folder, paths of a, paths of b)``; the stem
    holds a dot, as a slice's folder does (``rho1_28.1``)."""
    folder = tmp_path_factory.mktemp("figures")
    return folder, save(_figure(), folder / "rho1_28.1"), save(_figure(), folder / "again")


def test_save_writes_the_declared_files(saved):
    folder, paths, _ = saved
    assert paths == [folder / "rho1_28.1.png", folder / "rho1_28.1.svg", folder / "rho1_28.1.pdf"]
    # written atomically: nothing else left in the folder
    assert sorted(p.name for p in folder.iterdir()) == sorted(
        f"{stem}.{ext}" for stem in ("again", "rho1_28.1") for ext in ("png", "svg", "pdf"))


def test_save_closes_the_figure_and_writes_only_the_extensions_asked(tmp_path):
    plt = mpl()
    fig = plt.figure(figsize=(1, 1))
    assert save(fig, tmp_path / "only", ("png",)) == [tmp_path / "only.png"]
    assert not plt.fignum_exists(fig.number)
    assert [p.name for p in tmp_path.iterdir()] == ["only.png"]


def test_save_twice_writes_the_same_bytes(saved):
    _, first, second = saved
    for x, y in zip(first, second):
        assert x.read_bytes() == y.read_bytes(), x.name
        assert len(x.read_bytes()) > 1000


def test_save_writes_the_same_bytes_in_another_process(saved, tmp_path):
    _, here, _ = saved
    code = FIGURE + f"\nfrom pathlib import Path\nfrom rpr3alg.plot import save\n" \
                    f"save(figure(), Path({str(tmp_path / 'there')!r}))\n"
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                   env={**os.environ, "PYTHONHASHSEED": "4242"})
    for path in here:
        assert path.read_bytes() == (tmp_path / f"there{path.suffix}").read_bytes(), path.name


def test_png_holds_no_date_and_no_software(saved):
    png = saved[1][0]
    chunks = _png_chunks(png.read_bytes())
    assert b"IDAT" in chunks
    assert not {b"tEXt", b"iTXt", b"zTXt", b"tIME"} & set(chunks), chunks


def test_svg_holds_no_date(saved):
    text = saved[1][1].read_text()
    assert "<svg" in text and "<dc:date>" not in text
    assert not re.search(r"\b(19|20)\d\d-\d\d-\d\d", text)


def test_svg_keeps_text_as_text_and_regions_as_vectors(saved):
    text = saved[1][1].read_text()
    assert re.search(r"<text[^>]*>[^<]*rho1 = 14\.98", text)     # the title, as text
    assert "<image" not in text                                   # no raster embedded


def test_pdf_holds_no_date_and_no_software_version(saved):
    import matplotlib
    data = saved[1][2].read_bytes()
    assert data.startswith(b"%PDF") and b"/CreationDate" not in data
    assert matplotlib.__version__.encode() not in data and b"/Creator (rpr3alg)" in data


# --- shading the modes ------------------------------------------------------------------------------

def test_mode_image_maps_counts_to_the_greys():
    counts = np.array([[0, 2, 4, 6], [6, 4, 2, 0]])
    img, cmap = mode_image(counts)
    assert img.tolist() == [[0, 1, 2, 3], [3, 2, 1, 0]]
    assert [to_hex(c) for c in cmap.colors] == [GREYS[k] for k in (0, 2, 4, 6)]
    # index k of the colour map (vmin 0, vmax 3 as show_modes draws it) is the grey of 2k modes
    for k in range(4):
        assert to_hex(cmap(k)) == GREYS[2 * k]


def test_mode_image_clips_counts_beyond_the_greys():
    img, _ = mode_image(np.array([-2, 8, 10]))
    assert img.tolist() == [0, 3, 3]


def test_show_modes_shades_each_region_with_its_grey_rows_upwards():
    plt = mpl()
    modes = np.array([[0, 2], [4, 6]])            # row 0 is the bottom row
    fig = plt.figure(figsize=(2, 2), dpi=100)
    ax = fig.add_axes([0, 0, 1, 1])
    ax.set_axis_off()
    cmap = show_modes(ax, modes, (0, 2, 0, 2))
    fig.canvas.draw()
    rgba = np.asarray(fig.canvas.buffer_rgba())
    height = rgba.shape[0]
    try:
        for (row, col), count in np.ndenumerate(modes):
            x, y = ax.transData.transform((col + 0.5, row + 0.5))
            pixel = rgba[int(height - y), int(x)] / 255
            assert np.allclose(pixel, to_rgba(GREYS[count]), atol=2 / 255), (row, col, count)
        assert to_hex(cmap(3)) == GREYS[6]
    finally:
        plt.close(fig)


def test_despeckle_fills_small_regions_and_keeps_large_ones():
    grid = np.full((20, 20), 2)
    grid[:, 10:] = 4                 # two large regions
    grid[5, 3] = 0                   # a one-pixel speck in the first
    grid[12:14, 14] = 6              # a two-pixel speck in the second
    out = despeckle(grid, 4)
    assert out[5, 3] == 2 and (out[12:14, 14] == 4).all()
    expected = np.full((20, 20), 2)
    expected[:, 10:] = 4
    assert (out == expected).all()
    assert (despeckle(grid, 1) == grid).all()      # nothing is smaller than one pixel


def test_refined_modes_agree_with_a_whole_fine_raster():
    """Counts of a disc (4 inside, 2 outside): refining the coarse raster where the count
    changes gives the raster computed at every fine node."""
    def count(x, y):
        return np.where(np.hypot(np.asarray(x) - 0.3, np.asarray(y) + 0.1) < 0.55, 4, 2)
    x = np.linspace(-1, 1, 21)
    y = np.linspace(-1, 1, 17)
    X, Y = np.meshgrid(x, y)
    fine, fx, fy = refine_modes(count(X, Y), x, y, count, 3)
    assert fine.shape == (3 * 16 + 1, 3 * 20 + 1) and fx.size == 61 and fy.size == 49
    FX, FY = np.meshgrid(fx, fy)
    assert (fine == count(FX, FY)).all()


def test_show_modes_draws_polygons_not_an_image():
    plt = mpl()
    fig, ax = plt.subplots()
    show_modes(ax, np.array([[0, 2, 2], [4, 6, 4], [2, 2, 0]]), (10, 30, 10, 30), nodes=True)
    assert not ax.images and ax.collections
    plt.close(fig)


# --- labels -------------------------------------------------------------------------------------------

def test_labels_of_crowded_points_are_placed_clear_of_each_other():
    """Five points closer than a label's size: written at the same offset the labels collide
    (the check says so), placed they do not, and each stays inside the axes."""
    plt = mpl()
    pts = [(0.50 + 0.004 * k, 0.50 + 0.003 * k) for k in range(5)]
    names = ["A", "A2", "B", "C", "F"]
    fig, ax = plt.subplots(figsize=(3, 3))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    for (x, y), s in zip(pts, names):
        ax.annotate(s, (x, y), xytext=(5, 5), textcoords="offset points")
    assert any("overlaps" in p for p in text_collisions(fig))
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(3, 3))
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_title("a title")
    placed = place_labels(ax, pts + [(0.99, 0.99), (2.0, 0.5)], names + ["top", "out"], [])
    assert text_collisions(fig) == []
    assert placed[-1] is None                            # outside the view: no label
    frame = ax.get_window_extent(fig.canvas.get_renderer())
    for t in placed[:-1]:
        b = t.get_window_extent(fig.canvas.get_renderer())
        assert frame.x0 <= b.x0 and b.x1 <= frame.x1 and frame.y0 <= b.y0 and b.y1 <= frame.y1
    plt.close(fig)


def test_text_collisions_reports_text_leaving_the_figure():
    plt = mpl()
    fig = plt.figure(figsize=(2, 2))
    fig.text(0.95, 0.5, "far too long a text")
    assert any("leaves the figure" in p for p in text_collisions(fig))
    plt.close(fig)


# --- curves and cusps --------------------------------------------------------------------------------

def test_joint_curves_one_line_per_branch():
    plt = mpl()
    fig, ax = plt.subplots()
    curves = pd.DataFrame({"branch": [1, 1, 1, 0, 0], "rho2": [1.0, 2, 3, 4, 5],
                           "rho3": [5.0, 4, 3, 2, 1]})
    plot_joint_curves(ax, curves)
    lines = ax.get_lines()
    assert len(lines) == 2
    got = sorted((list(ln.get_xdata()), list(ln.get_ydata())) for ln in lines)
    assert got == [([1, 2, 3], [5, 4, 3]), ([4, 5], [2, 1])]
    assert all(to_hex(ln.get_color()) == CURVE_COLOUR for ln in lines)
    plt.close(fig)


def test_cspace_curves_are_cut_where_a_branch_wraps():
    plt = mpl()
    fig, ax = plt.subplots()
    curves = pd.DataFrame({
        "branch": [0] * 5 + [1] * 4,
        "alpha_deg": [160, 175, -178, -170, -160, 10, 20, 30, 40],
        "theta1_deg": [0, 1, 2, 3, 4, 170, 179, -179, -170],
    })
    plot_cspace_curves(ax, curves)
    lines = ax.get_lines()
    assert len(lines) == 4                         # each branch cut once
    for ln in lines:
        for d in (ln.get_xdata(), ln.get_ydata()):
            assert np.all(np.abs(np.diff(d)) <= 180)
    points = sorted((x, y) for ln in lines for x, y in zip(ln.get_xdata(), ln.get_ydata()))
    assert points == sorted(zip(curves["alpha_deg"], curves["theta1_deg"]))   # none lost
    assert all(to_hex(ln.get_color()) == CURVE_COLOUR for ln in lines)
    plt.close(fig)


def test_cusps_are_open_circles_above_the_curves():
    plt = mpl()
    fig, ax = plt.subplots()
    circle_cusps(ax, [1.5, 2.5], [3.0, 4.0])
    (coll,) = ax.collections
    assert coll.get_offsets().tolist() == [[1.5, 3.0], [2.5, 4.0]]
    assert all(to_hex(c) == CUSP_COLOUR for c in coll.get_edgecolors())
    assert len(coll.get_facecolors()) == 0 or all(c[3] == 0 for c in coll.get_facecolors())
    assert coll.get_zorder() > max(ln.get_zorder() for ln in ax.plot([0, 1], [0, 1]))
    plt.close(fig)


# --- matplotlib set-up --------------------------------------------------------------------------------

def test_mpl_sets_the_deterministic_settings():
    import matplotlib
    mpl()
    assert matplotlib.rcParams["svg.hashsalt"] == "rpr3alg"
    assert matplotlib.rcParams["svg.fonttype"] == "none"
    if not os.environ.get("MPLBACKEND", "").endswith("backend_inline"):
        assert matplotlib.get_backend().lower() == "agg"


def test_matplotlib_is_not_imported_with_the_module():
    code = "import sys, rpr3alg.plot; print(sorted(m for m in sys.modules if 'matplotlib' in m))"
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                         text=True).stdout
    assert out.strip() == "[]"
