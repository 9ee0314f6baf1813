"""The aspects of a slice: two without stroke limits (one per sign of the determinant) on the
paper's slices, more within strokes; every aspect separated by a proved wall, with a certified
interior point, and consistent with an independent flood fill of the torus."""
from __future__ import annotations

import json
import math
from fractions import Fraction

import pandas as pd
import pytest

from rpr3alg.core.balls import arb_q, working_digits
from rpr3alg.core.checks import Limits
from rpr3alg.core.errors import ConfigError
from rpr3alg.maps import aspects as aspects_stage
from rpr3alg.maps.aspects import aspects, located_modes
from rpr3alg.studies.sampling import random_case

from ..helpers import flood_fill_labels, flood_label_of, pose_determinant_balls

STROKES = Limits(Fraction(10), Fraction(30))


def _point_is_free(g, a, limits):
    """The aspect's point re-checked with the pose-built determinant."""
    with working_digits(30):
        det, _, R2, R3 = pose_determinant_balls(g, *(arb_q(x) for x in a.point))
        ok = det * a.sign > 0
        if limits is not None:
            lo2, hi2 = arb_q(limits.lo) ** 2, arb_q(limits.hi) ** 2
            ok = ok and all(R >= lo2 and R <= hi2 for R in (R2, R3))
    return ok


@pytest.mark.parametrize("rho1", ["14.98", "17"])
def test_the_paper_slices_have_two_aspects_without_limits(paper, rho1):
    amap = aspects(paper, rho1)
    assert sorted(a.sign for a in amap.aspects) == [-1, 1]
    assert all(a.separated and _point_is_free(paper, a, None) for a in amap.aspects)


@pytest.mark.parametrize("rho1", ["14.98", "17"])
def test_strokes_cut_the_slice_into_more_aspects_each_proved(paper, rho1):
    amap = aspects(paper, rho1, STROKES)
    assert len(amap.aspects) >= 4
    assert {a.sign for a in amap.aspects} == {1, -1}
    labels, sign, ang = flood_fill_labels(paper, rho1, STROKES)
    seen = {}
    for a in amap.aspects:
        assert a.separated and _point_is_free(paper, a, STROKES)
        lab = flood_label_of(labels, sign, ang, float(a.point[1]), float(a.point[2]), a.sign)
        assert lab >= 0
        # two proved-separate aspects never share a flood-fill component
        assert lab not in seen, (a.number, seen.get(lab))
        seen[lab] = a.number
    # and every large flood-fill component holds an aspect's point (none is missed)
    sizes = pd.Series(labels[labels >= 0]).value_counts()
    big = set(sizes[sizes > 0.002 * labels.size].index)
    assert big <= set(seen), (big - set(seen))


def test_the_second_manipulator_and_random_geometries(second):
    cases = [(second, Fraction(5))] + [random_case(seed) for seed in (2, 5)]
    for g, rho1 in cases:
        amap = aspects(g, rho1)
        assert amap.aspects and all(a.separated for a in amap.aspects)
        assert {a.sign for a in amap.aspects} == {1, -1}
        assert all(_point_is_free(g, a, None) for a in amap.aspects)
        # strokes that follow the geometry's size
        scale = float(g.d1 + g.A2x + g.A3y)
        lim = Limits(Fraction(rho1) / 2, Fraction(rho1) / 2 + Fraction(scale).limit_denominator(100))
        amap = aspects(g, rho1, lim)
        assert all(a.separated and _point_is_free(g, a, lim) for a in amap.aspects)


def test_modes_of_a_region_belong_to_aspects_of_their_sign(paper):
    amap = aspects(paper, "14.98", STROKES)
    modes = located_modes(paper, Fraction("14.98"), Fraction(20), Fraction(20))
    assert len(modes) == 6 and sorted(m.sign for m in modes) == [-1] * 3 + [1] * 3
    for m in modes:
        a = amap.aspect_of(amap.grid.cells_of(m.point(Fraction("14.98"))), m.sign)
        assert a is not None and a.sign == m.sign


def test_bad_arguments_are_refused_like_the_config(paper):
    with pytest.raises(ConfigError, match="excludes the slice's rho1"):
        aspects(paper, "14.98", Limits(Fraction(20), Fraction(30)))
    with pytest.raises(ConfigError, match="rho1"):
        aspects(paper, "-1")
    with pytest.raises(ConfigError, match="rho_min > 0"):
        aspects(paper, (1, 2), Limits(Fraction(0), Fraction(30)))


def test_the_stage_writes_tables_and_figure(paper, traced, tmp_path):
    curves = tmp_path / "curves.csv"
    traced(paper, "14.98").to_csv(curves, index=False)
    regions = tmp_path / "regions.csv"
    pd.DataFrame([{"region": 1, "modes": 6, "sample_rho2": "20", "sample_rho3": "20"},
                  {"region": 2, "modes": 2, "sample_rho2": "35", "sample_rho3": "35"}]
                 ).to_csv(regions, index=False)
    out = {k: str(tmp_path / f) for k, f in
           (("table", "aspects.csv"), ("region_aspects", "aspects_regions.csv"),
            ("png", "aspects.png"), ("svg", "aspects.svg"), ("sidecar", "aspects.json"))}
    summary = aspects_stage.run(str(curves), str(regions), paper, Fraction("14.98"),
                                [["10", "30"]], **out)
    tab = pd.read_csv(out["table"])
    assert set(tab["limits"]) == {"none", "10..30"}
    assert (tab[tab.limits == "none"]["det_sign"].tolist()) == ["+", "-"]
    assert summary["10..30"]["all_separated"]
    reg = pd.read_csv(out["region_aspects"], dtype=str)
    six = reg[(reg.region == "1") & (reg.limits == "10..30")].iloc[0]
    assert len(six.aspects.split()) == 6           # each of the six modes has its aspect
    outside = reg[(reg.region == "2") & (reg.limits == "10..30")].iloc[0]
    assert outside.within_limits == "False"
    side = json.loads((tmp_path / "aspects.json").read_text())
    assert side["stage"] == "aspects" and side["parameters"]["limits"] == ["none", "10..30"]
    assert math.isfinite(tab["det_bound"].min()) and tab["det_bound"].min() > 0
