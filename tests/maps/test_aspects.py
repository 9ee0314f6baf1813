"""The aspects of a slice, counted by proof: two without stroke limits (one per sign of the
determinant), more within strokes, every count checked against an independent periodic flood
fill of the torus at two resolutions (a bijection between the proved aspects and the flood
fill's components, the areas within the proved bounds), with certified interior points."""
from __future__ import annotations

import json
import math
from fractions import Fraction

import numpy as np
import pandas as pd
import pytest

from rpr3alg.core.balls import arb_q, working_digits
from rpr3alg.core.checks import Limits
from rpr3alg.core.errors import ConfigError
from rpr3alg.maps import aspects as aspects_stage
from rpr3alg.maps.aspects import aspects, located_modes
from rpr3alg.maps.subdivision import FREE
from rpr3alg.studies.sampling import random_case

from ..helpers import flood_fill_labels, pose_determinant_balls

STROKES = Limits(Fraction(10), Fraction(30))
MIN_AREA = 5.0            # square degrees: flood-fill components smaller are pixel noise


def _point_is_free(g, a, limits):
    """The aspect's point re-checked with the pose-built determinant."""
    with working_digits(30):
        det, _, R2, R3 = pose_determinant_balls(g, *(arb_q(x) for x in a.point))
        ok = det * a.sign > 0
        if limits is not None:
            lo2, hi2 = arb_q(limits.lo) ** 2, arb_q(limits.hi) ** 2
            ok = ok and all(R > lo2 and R < hi2 for R in (R2, R3))
    return ok


def check_against_flood_fill(g, rho1, limits, amap, n: int):
    """The proved aspects and the flood fill's components at ``n x n`` pixels (those of at
    least MIN_AREA): a bijection (each component's pixels in free boxes belong to one aspect, of
    its sign, and different components to different aspects), each component's area within its
    aspect's proved bounds (up to the pixels along its boundary)."""
    labels, sign, ang = flood_fill_labels(g, rho1, limits, n)
    pixel = (360 / n) ** 2
    sub = amap.sub
    seen = {}
    for lab in np.unique(labels[labels >= 0]):
        idx = np.argwhere(labels == lab)
        area = len(idx) * pixel
        if area < MIN_AREA:
            continue
        s = int(sign[tuple(idx[0])])
        hits = set()
        for i, j in idx[:: max(1, len(idx) // 400)]:
            key = sub.leaf_at((rho1, ang[i], ang[j]))
            if sub.status[key][0 if s > 0 else 1] == FREE:
                hits.add(amap.aspect_at(key, s).number)
        assert len(hits) == 1, (lab, area, hits)          # one component, one aspect
        number = hits.pop()
        assert number not in seen, (number, lab, seen[number])   # and never two components
        a = amap.aspects[number - 1]
        assert a.sign == s
        edge = 4 * math.sqrt(area / pixel) * pixel * 4     # pixels along a boundary
        assert a.size_lower - edge <= area <= a.size_upper + edge, (number, area, a)
        seen[number] = lab
    big = {a.number for a in amap.aspects if a.size_lower >= MIN_AREA * 2}
    assert big <= set(seen), big - set(seen)               # no aspect missed by the fill
    return len(seen)


@pytest.mark.parametrize("rho1", ["14.98", "17"])
def test_the_paper_slices_have_two_aspects_without_limits(paper, rho1):
    amap = aspects(paper, rho1)
    assert amap.count_proved and sorted(a.sign for a in amap.aspects) == [-1, 1]
    assert all(a.pieces == 1 and _point_is_free(paper, a, None) for a in amap.aspects)
    assert check_against_flood_fill(paper, Fraction(rho1), None, amap, 400) == 2


@pytest.mark.parametrize("rho1, limits, count", [
    ("14.98", STROKES, None), ("17", STROKES, None),
    # the thin components of the issue: about 625 and 360 square degrees, in one band the
    # singular curve crosses twice, beside four large ones
    ("27", Limits(Fraction(15), Fraction(35)), 6),
    # slices and strokes no other test uses
    ("23", Limits(Fraction(12), Fraction(33)), None),
    ("9", Limits(Fraction(4), Fraction(26)), None)])
def test_within_strokes_the_count_is_a_theorem_that_the_flood_fill_confirms(paper, rho1, limits,
                                                                          count):
    amap = aspects(paper, rho1, limits)
    assert amap.count_proved, amap.note
    assert {a.sign for a in amap.aspects} == {1, -1}
    assert all(a.pieces == 1 and _point_is_free(paper, a, limits) for a in amap.aspects)
    coarse = check_against_flood_fill(paper, Fraction(rho1), limits, amap, 500)
    fine = check_against_flood_fill(paper, Fraction(rho1), limits, amap, 1000)
    assert fine == amap.count and coarse <= fine
    if count is not None:
        assert amap.count == count


def test_a_sliver_that_a_fine_grid_misses_is_counted_and_confirmed_up_close():
    """A design with two slivers of about one square degree (each thinner than a pixel of
    the 512- and 1024-pixel flood fills, which see only scattered pixels there): the count
    proves 4 aspects, and a flood fill of a window round each sliver finds one component, off
    the window's edge (so it is a component of the torus), within the proved area bounds."""
    from rpr3alg.core.geometry import Geometry
    g = Geometry.from_text("sliver", {"A2x": "12.5", "A3x": "7.21", "A3y": "16.88",
                                      "d1": "23.68", "d2": "16.19", "d3": "20.48"})
    rho1 = Fraction(721, 25)
    lim = Limits(Fraction(1367, 79), Fraction(586070, 6399))
    amap = aspects(g, rho1, lim)
    assert amap.count_proved and amap.count == 4
    slivers = [a for a in amap.aspects if a.size_upper < 5]
    assert len(slivers) == 2 and {a.sign for a in slivers} == {1, -1}
    for n in (512, 1024):                       # the whole-torus fills miss them
        labels, _, _ = flood_fill_labels(g, rho1, lim, n)
        sizes = np.bincount(labels[labels >= 0]) * (360 / n) ** 2
        assert (sizes >= MIN_AREA).sum() == 2 and (sizes[sizes < MIN_AREA] < 0.6).all()
    sub = amap.sub
    for a in slivers:
        centre = [float(a.point[1]), float(a.point[2])]
        sides = [[], []]                        # the region's boxes next to the point
        for k in amap.analysis.regions[a.sign][a.region].leaves:
            for ax, (lo, hi) in enumerate(sub.float_box(k)):
                shift = 2 * math.pi * round((centre[ax] - (lo + hi) / 2) / (2 * math.pi))
                sides[ax].append((lo + shift, hi + shift))
        (a0, a1), (t0, t1) = ((min(x[0] for x in sd), max(x[1] for x in sd)) for sd in sides)
        pad_a, pad_t = (a1 - a0) / 4, (t1 - t0) / 4
        window = ((a0 - pad_a, a1 + pad_a), (t0 - pad_t, t1 + pad_t))
        n = 800
        labels, sign, (ia, it) = flood_fill_labels(g, rho1, lim, n, window)
        i = int(np.argmin(abs(ia - float(a.point[1]))))
        j = int(np.argmin(abs(it - float(a.point[2]))))
        lab = labels[i, j]
        assert lab >= 0 and sign[i, j] == a.sign
        comp = labels == lab
        assert not (comp[0].any() or comp[-1].any() or comp[:, 0].any() or comp[:, -1].any())
        pixel = math.degrees(ia[1] - ia[0]) * math.degrees(it[1] - it[0])
        assert a.size_lower <= comp.sum() * pixel <= a.size_upper
        # and no other component of that sign in the window (the sliver is one aspect)
        others = np.unique(labels[(sign == a.sign) & ~comp])
        assert all((labels == k).sum() * pixel < 0.01 or (labels == k)[[0, -1]].any()
                   or (labels == k)[:, [0, -1]].any() for k in others)


def test_the_second_manipulator_and_random_geometries(second):
    cases = [(second, Fraction(5))] + [random_case(seed) for seed in (2, 5, 11)]
    for g, rho1 in cases:
        amap = aspects(g, rho1)
        assert amap.count_proved and {a.sign for a in amap.aspects} == {1, -1}
        assert all(_point_is_free(g, a, None) for a in amap.aspects)
        # strokes that follow the geometry's size
        scale = float(g.d1 + g.A2x + g.A3y)
        lim = Limits(Fraction(rho1) / 2, Fraction(rho1) / 2 + Fraction(scale).limit_denominator(100))
        amap = aspects(g, rho1, lim)
        assert amap.count_proved, amap.note
        assert all(_point_is_free(g, a, lim) for a in amap.aspects)
        assert check_against_flood_fill(g, Fraction(rho1), lim, amap, 600) == amap.count


def test_modes_of_a_region_belong_to_aspects_of_their_sign(paper):
    rho1 = Fraction("14.98")
    modes = located_modes(paper, rho1, Fraction(20), Fraction(20))
    amap = aspects(paper, "14.98", STROKES, anchors=[(m.point(rho1), m.sign) for m in modes])
    assert len(modes) == 6 and sorted(m.sign for m in modes) == [-1] * 3 + [1] * 3
    for m in modes:
        a = amap.aspect_of(m.point(rho1), m.sign)
        assert a is not None and a.sign == m.sign


def test_bad_arguments_are_refused_like_the_config(paper):
    with pytest.raises(ConfigError, match="excludes the slice's rho1"):
        aspects(paper, "14.98", Limits(Fraction(20), Fraction(30)))
    with pytest.raises(ConfigError, match="rho1"):
        aspects(paper, "-1")
    with pytest.raises(ConfigError, match="rho_min > 0"):
        aspects(paper, (1, 2), Limits(Fraction(0), Fraction(30)))


def test_the_stage_writes_tables_figure_and_the_proved_count(paper, traced, tmp_path):
    curves = tmp_path / "curves.csv"
    traced(paper, "14.98").to_csv(curves, index=False)
    regions = tmp_path / "regions.csv"
    pd.DataFrame([{"region": 1, "modes": 6, "sample_rho2": "20", "sample_rho3": "20"},
                  {"region": 2, "modes": 2, "sample_rho2": "35", "sample_rho3": "35"}]
                 ).to_csv(regions, index=False)
    out = {k: str(tmp_path / f) for k, f in
           (("table", "aspects.csv"), ("region_aspects", "aspects_regions.csv"),
            ("png", "aspects.png"), ("svg", "aspects.svg"), ("pdf", "aspects.pdf"),
            ("sidecar", "aspects.json"))}
    summary = aspects_stage.run(str(curves), str(regions), paper, Fraction("14.98"),
                                [["10", "30"]], **out)
    tab = pd.read_csv(out["table"])
    assert set(tab["limits"]) == {"none", "10..30"}
    assert (tab[tab.limits == "none"]["det_sign"].tolist()) == ["+", "-"]
    assert tab["count_proved"].all() and (tab["connected"] == "proved").all()
    assert (tab["size_lower"] <= tab["size_upper"]).all()
    reg = pd.read_csv(out["region_aspects"], dtype=str)
    six = reg[(reg.region == "1") & (reg.limits == "10..30")].iloc[0]
    assert len(six.aspects.split()) == 6 and "?" not in six.aspects   # every mode located
    outside = reg[(reg.region == "2") & (reg.limits == "10..30")].iloc[0]
    assert outside.within_limits == "False"
    side = json.loads((tmp_path / "aspects.json").read_text())
    assert side["stage"] == "aspects" and side["parameters"]["limits"] == ["none", "10..30"]
    for lim in ("none", "10..30"):
        got = side["summary"][lim]
        assert got["count_proved"] is True
        assert got["count"] == len(tab[tab.limits == lim]) == summary[lim]["count"]
    assert math.isfinite(tab["det_bound"].min()) and tab["det_bound"].min() > 0
