"""Figures: files written, readable, deterministic; the zoom on cusp A of rho1 = 14.98."""
from fractions import Fraction

import pandas as pd

from rpr3alg.steps import cusps as cusps_stage
from rpr3alg.core.artifacts import write_poly, write_table
from rpr3alg.maps.figures import crowded_cusps
from rpr3alg.maps.modes import run as modes_run

from ..helpers import stage_outputs


def _slice_files(tmp_path, paper, paper_derived, analysed, traced, rho1):
    d = tmp_path / rho1
    d.mkdir()
    write_table(d / "curves.csv", traced(paper, rho1))
    write_poly(d / "DK.poly", "DK", paper_derived.DK, "direct kinematics")
    modes_run(DK=str(d / "DK.poly"), curves=str(d / "curves.csv"), geometry=paper,
              rho1=Fraction(rho1), raster={"box": (0, 50, 0, 50), "resolution": 101,
                                           "config_resolution": 91},
              **stage_outputs("modes", d))
    rows = [{"cusp": cusps_stage.cusp_label(i), "alpha_deg": float(c.alpha_deg.mid()),
             "theta1_deg": float(c.theta1_deg.mid()), "rho2": float(c.rho2.mid()),
             "rho3": float(c.rho3.mid())} for i, c in enumerate(analysed(paper, rho1).cusps)]
    pd.DataFrame(rows).to_csv(d / "cusps.csv", index=False)
    return d


def test_figures_written_and_deterministic(tmp_path, paper, paper_derived, analysed, traced):
    import matplotlib.image as mpimg

    from rpr3alg.maps.figures import run
    d = _slice_files(tmp_path, paper, paper_derived, analysed, traced, "14.98")
    args = dict(geometry=paper, rho1=Fraction("14.98"), modes=str(d / "modes.csv"),
                config_regions=str(d / "config_regions.csv"),
                config_modes=str(d / "config_modes.csv"), curves=str(d / "curves.csv"),
                cusps=str(d / "cusps.csv"), DK=str(d / "DK.poly"), **stage_outputs("figures", d))
    run(**args)
    files = lambda: {p.name: p.read_bytes() for ext in ("png", "svg", "pdf")  # noqa: E731
                     for p in d.glob(f"*.{ext}")}
    first = files()
    assert set(first) == {f"{k}.{ext}" for k in ("joint", "config")
                          for ext in ("png", "svg", "pdf")}
    assert mpimg.imread(d / "joint.png").shape[0] > 500
    # text as text (the zoom's title is searchable), regions as vectors: no embedded raster
    assert b"<svg" in first["config.svg"] and "cusp A (zoom)" in first["joint.svg"].decode()
    assert all(b"<image" not in first[f"{k}.svg"] for k in ("joint", "config"))
    assert all(first[f"{k}.pdf"].startswith(b"%PDF") for k in ("joint", "config"))
    run(**args)
    assert files() == first


def test_labels_of_the_figures_do_not_collide(paper, paper_derived, analysed, traced, tmp_path):
    """Every text of the joint figure (with its zoom on A) and of the configuration figure of
    rho1 = 14.98 and 17, as the Agg canvas draws it: no two boxes overlap, none leaves the
    figure, and each cusp is labelled once."""
    from rpr3alg.maps.figures import draw_cspace, draw_joint
    from rpr3alg.plot import mpl, text_boxes, text_collisions
    plt = mpl()
    for rho1 in ("14.98", "17"):
        d = _slice_files(tmp_path, paper, paper_derived, analysed, traced, rho1)
        modes, curves, cusps, regions, cmodes = (pd.read_csv(d / f) for f in (
            "modes.csv", "curves.csv", "cusps.csv", "config_regions.csv", "config_modes.csv"))
        figs = [draw_joint(paper, Fraction(rho1), modes, curves, cusps, paper_derived.DK),
                draw_cspace(Fraction(rho1), curves, cmodes, regions, cusps, paper,
                            paper_derived.DK)]
        for fig in figs:
            assert text_collisions(fig) == [], rho1
            texts = [t for t, _ in text_boxes(fig)]
            for c in cusps["cusp"]:
                assert texts.count(c) == 1, (rho1, c)
            plt.close(fig)


def test_zoom_only_where_the_cusp_is_crowded(paper, analysed, traced):
    tab = traced(paper, "14.98")
    rows = pd.DataFrame([{"cusp": cusps_stage.cusp_label(i), "rho2": float(c.rho2.mid()),
                          "rho3": float(c.rho3.mid())}
                         for i, c in enumerate(analysed(paper, "14.98").cusps)])
    zoomed = [rows.iloc[k]["cusp"] for k in crowded_cusps(rows, tab, 50.0)]
    # cusp A of Table 1 (0.84, 3.77) is the first by theta1; the others are readable
    assert zoomed == ["A"]


def test_panel_of_slices(tmp_path, paper, paper_derived, analysed, traced):
    """Fig. 5 as small multiples: one file, one axes per slice, titled with the cusp count."""
    from rpr3alg.maps.figures import run_panel
    dirs = [_slice_files(tmp_path, paper, paper_derived, analysed, traced, r) for r in ("14.98", "27")]
    out = run_panel(modes=[str(d / "modes.csv") for d in dirs],
                    curves=[str(d / "curves.csv") for d in dirs],
                    cusps=[str(d / "cusps.csv") for d in dirs],
                    rho1=[Fraction("14.98"), Fraction(27)], title="test panel",
                    png=str(tmp_path / "panel.png"), svg=str(tmp_path / "panel.svg"),
                    pdf=str(tmp_path / "panel.pdf"), sidecar=str(tmp_path / "panel.json"))
    svg = (tmp_path / "panel.svg").read_text()
    assert len(out["files"]) == 3 and "6 cusps" in svg and "8 cusps" in svg
    assert "<image" not in svg


def _constant_modes(box, n, value):
    import numpy as np
    lo2, hi2, lo3, hi3 = box
    R2, R3 = np.meshgrid(np.linspace(lo2, hi2, n), np.linspace(lo3, hi3, n))
    return pd.DataFrame({"rho2": R2.ravel(), "rho3": R3.ravel(), "modes": value})


CUSP_COLUMNS = ["cusp", "alpha_deg", "theta1_deg", "rho2", "rho3"]


def test_joint_figure_of_a_box_without_curve(tmp_path, paper, paper_derived, traced):
    """rho1 = 100: the singular curve lies beyond the box [0, 50, 0, 50]: one shade, and the
    figure says there is no curve in the box."""
    from rpr3alg.steps.direct_kinematics import count_assembly_modes
    from rpr3alg.maps.figures import joint_figure
    n = count_assembly_modes(paper, Fraction(100), Fraction(25), Fraction(25))
    curves = traced(paper, "100")
    assert curves["rho2"].min() > 50 and curves["rho3"].min() > 50      # the premise
    joint_figure(paper, Fraction(100), _constant_modes((0, 50, 0, 50), 21, n), curves,
                 pd.DataFrame(columns=CUSP_COLUMNS), paper_derived.DK, tmp_path / "joint")
    svg = (tmp_path / "joint.svg").read_text()
    assert "no singular curve in the box [0, 50, 0, 50]" in svg


def test_panel_axes_follow_each_slice_box(tmp_path, paper, traced, monkeypatch):
    """Slices with different boxes: each axes spans its own box and is labelled."""
    from rpr3alg.maps import figures
    seen = []
    real_save = figures.save

    def keep(fig, stem, *a, **k):
        seen.extend((ax.get_xlim(), ax.get_ylim(), ax.get_xlabel(), ax.get_ylabel())
                    for ax in fig.axes if ax.axison)
        return real_save(fig, stem, *a, **k)
    monkeypatch.setattr(figures, "save", keep)
    boxes = [(0, 53, 0, 51), (67, 133, 70, 131)]
    slices = [(Fraction(r), _constant_modes(b, 11, 2), traced(paper, r),
               pd.DataFrame(columns=CUSP_COLUMNS)) for r, b in zip(("17", "100"), boxes)]
    figures.panel_figure(slices, "boxes", tmp_path / "panel")
    assert len(seen) == 2
    for (xl, yl, xlab, ylab), b in zip(seen, boxes):
        assert xl == (b[0], b[1]) and yl == (b[2], b[3])
        assert "rho_2" in xlab and "rho_3" in ylab


def test_figures_of_a_slice_far_from_0(tmp_path, paper):
    """At rho1 = 1e20 the figures job ended in a pandas ValueError (a raster of
    duplicate points). The slice is drawn in offsets from its origin, the axes say from what,
    and the grid is the raster's whole."""
    from rpr3alg.core.exact import canonical_decimal
    from rpr3alg.maps.figures import draw_joint
    from rpr3alg.notebook import run_stage
    from rpr3alg.core.artifacts import read_poly
    from rpr3alg.core.polys import DK
    from ..helpers import slice_stages
    out = slice_stages(tmp_path, paper, "1e20", "kernel")
    values = {"geometry": paper, "rho1": Fraction("1e20"), "tolerance": None,
              "raster": {"box": None, "resolution": 51, "config_resolution": 41}}
    for stage in ("curves", "modes"):
        run_stage(stage, tmp_path, values, geometry="paper", rho1="1e20")
    figs = run_stage("figures", tmp_path, values, geometry="paper", rho1="1e20")
    assert figs["joint_png"].stat().st_size > 10_000 and figs["config_png"].stat().st_size > 10_000
    d = out["cusps"].parent
    modes, curves, cusps = (pd.read_csv(d / f) for f in ("modes.csv", "curves.csv", "cusps.csv"))
    fig = draw_joint(paper, Fraction("1e20"), modes, curves, cusps,
                     read_poly(tmp_path / "results/paper/derive/DK.poly", DK))
    ax = fig.axes[0]
    from rpr3alg.core.scale import joint_origin
    o2, o3 = joint_origin(paper, Fraction("1e20"))
    assert canonical_decimal(o2) in ax.get_xlabel() and canonical_decimal(o3) in ax.get_ylabel()
    assert not ax.images and ax.collections             # regions as polygons, the raster whole
    assert len(modes) == 51 * 51
    lo, hi = ax.get_xlim()
    assert 0 <= lo < hi < 1000           # offsets, not 1e20
