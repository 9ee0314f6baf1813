"""The planner: for a joint point, which assembly modes are joined without a singularity (within
leg strokes), with every motion re-verified from its table alone and every 'no' checked against
an independent flood fill of the torus."""
from __future__ import annotations

import json
import math
import random
from fractions import Fraction

import numpy as np
import pandas as pd
import pytest

from rpr3alg.core.checks import Limits
from rpr3alg.core.errors import CertificationError, ConfigError
from rpr3alg.maps import connect as connect_stage
from rpr3alg.maps.connect import connectivity, motion_table
from rpr3alg.maps.trajectory import change_mode_around
from rpr3alg.steps.direct_kinematics import count_assembly_modes
from rpr3alg.studies.sampling import random_case

from ..helpers import flood_fill_labels, flood_label_of, verify_motion_table

STROKES = Limits(Fraction(10), Fraction(30))


def check(g, c, joint=False):
    """Every pair: opposite signs are 'no'; each 'yes' re-verified from its table; each 'no' of
    one sign consistent with the flood fill (slices)."""
    flood = None if joint else flood_fill_labels(g, c.rho[0], c.limits)
    signs = {m.number: m.sign for m in c.modes}
    conf = {m.number: (float(m.pose.alpha.mid()), float(m.pose.theta1.mid())) for m in c.modes}
    for p in c.pairs:
        if signs[p.i] != signs[p.j]:
            assert p.connected == "no"
            continue
        if p.connected == "yes":
            tab = motion_table(g, p)
            low = verify_motion_table(g, tab, c.rho, c.limits, signs[p.i], joint)
            assert low > 0 and p.min_abs_det > 0
            assert p.aspect_i == p.aspect_j
        elif p.connected == "no" and flood is not None:
            li = flood_label_of(*flood, *conf[p.i], signs[p.i])
            lj = flood_label_of(*flood, *conf[p.j], signs[p.j])
            assert li != lj, (p.i, p.j, "proved apart, joined by the flood fill")
    return {v: sum(p.connected == v for p in c.pairs) for v in ("yes", "no", "undecided")}


@pytest.mark.parametrize("rho1", ["14.98", "17"])
def test_paper_point_without_limits_joins_every_pair_of_one_sign(paper, rho1):
    c = connectivity(paper, rho1, "20", "20")
    n = len(c.modes)
    plus = sum(m.sign > 0 for m in c.modes)
    counts = check(paper, c)
    # two aspects: every pair of one sign is joined, no other
    assert counts["yes"] == plus * (plus - 1) // 2 + (n - plus) * (n - plus - 1) // 2
    assert counts["undecided"] == 0


@pytest.mark.parametrize("rho1", ["14.98", "17"])
def test_paper_point_within_strokes(paper, rho1):
    c = connectivity(paper, rho1, "20", "20", ["10", "30"])
    counts = check(paper, c)
    assert counts["undecided"] == 0
    assert counts["no"] > 0
    # the strokes separate some pair of one sign that the free slice joins
    free = {(p.i, p.j): p.connected for p in connectivity(paper, rho1, "20", "20").pairs}
    assert any(free[(p.i, p.j)] == "yes" and p.connected == "no" for p in c.pairs)


def _point_with_modes(g, rho1, rng, tries=60):
    """The joint point, among the leg lengths of ``tries`` random configurations (rounded to
    three decimals), with the most assembly modes (at least two: it is reached)."""
    from rpr3alg.maps.cells import ConfigurationMap
    cm = ConfigurationMap(g)
    best = (0, None)
    for _ in range(tries):
        a, t = rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi, math.pi)
        _, R2, R3 = cm.floats(float(rho1), a, t)
        r2, r3 = Fraction(f"{math.sqrt(R2):.3f}"), Fraction(f"{math.sqrt(R3):.3f}")
        try:
            n = count_assembly_modes(g, rho1, r2, r3)
        except CertificationError:
            continue
        best = max(best, (n, (r2, r3)), key=lambda x: x[0])
    assert best[0] >= 2
    return best[1]


def test_second_manipulator_and_random_geometries(second):
    rng = random.Random(14)
    for g, rho1 in [(second, Fraction(5))] + [random_case(s) for s in (3, 8)]:
        r2, r3 = _point_with_modes(g, rho1, rng)
        c = connectivity(g, rho1, r2, r3)
        counts = check(g, c)
        assert counts["undecided"] == 0 and counts["yes"] >= 1
        lo = min(rho1, r2, r3) * Fraction(3, 4)
        hi = max(rho1, r2, r3) * Fraction(5, 4)
        c = connectivity(g, rho1, r2, r3, [lo, hi])
        counts = check(g, c)
        assert counts["undecided"] == 0


def test_the_cusp_loop_is_one_case_of_the_planner(paper, traced, analysed):
    """The trajectory stage's loop around cusp B: its two end configurations are modes of its
    start point, and the planner joins them."""
    rho1 = Fraction("14.98")
    b = analysed(paper, "14.98", "kernel", 30).cusps[1]           # cusp B (labels A, B, ...)
    res = change_mode_around(paper, rho1, traced(paper, "14.98"),
                             (float(b.rho2.mid()), float(b.rho3.mid())),
                             (math.radians(float(b.alpha_deg.mid())),
                              math.radians(float(b.theta1_deg.mid()))), 0.5)
    r2, r3 = (Fraction(f"{x:.15f}") for x in res.path.joint[0])
    c = connectivity(paper, rho1, r2, r3)

    def nearest(conf):
        return min(c.modes, key=lambda m: math.hypot(
            math.remainder(float(m.pose.alpha.mid()) - conf[0], 2 * math.pi),
            math.remainder(float(m.pose.theta1.mid()) - conf[1], 2 * math.pi))).number
    i, j = sorted((nearest(res.start), nearest(res.end)))
    assert i != j
    pair = next(p for p in c.pairs if (p.i, p.j) == (i, j))
    assert pair.connected == "yes"
    check(paper, c)


def test_joint_motion_within_strokes(paper):
    """All three legs move: within [10, 30] every pair of one sign is joined (proved motions
    with rho1 moving along them); the aspects found, one per sign, are a proved lower bound of
    the count where the budget does not prove it."""
    c = connectivity(paper, "14.98", "20", "20", ["10", "30"], "joint")
    counts = check(paper, c, joint=True)
    assert counts["undecided"] == 0
    assert sorted(a.sign for a in c.amap.aspects) == [-1, 1]
    assert c.amap.count_proved or c.amap.count_text().startswith("at least 2 aspects")
    assert counts["yes"] == 6
    moved = [p for p in c.pairs if p.connected == "yes"
             and motion_table(paper, p)["rho1"].nunique() > 1]
    assert moved, "rho1 never moves"


def test_a_thin_wall_between_two_components_is_a_proved_no(paper):
    """Paper, rho1 = 27, strokes [15, 35], point (16, 19.6): modes 1 and 3 lie in different
    components of one band (about 625 and 6400 square degrees), each enclosed by a proved wall;
    the flood fill agrees."""
    c = connectivity(paper, "27", "16", "19.6", ["15", "35"])
    counts = check(paper, c)
    assert counts["undecided"] == 0
    pair = next(p for p in c.pairs if (p.i, p.j) == (1, 3))
    assert c.modes[0].sign == c.modes[2].sign
    assert pair.connected == "no" and "wall of" in pair.reason
    assert c.amap.count_proved and c.amap.count == 6


def test_a_passage_one_and_a_half_degrees_wide_is_a_proved_yes():
    """A design whose modes 1 and 4 are joined only through a passage about 1.5 degrees wide:
    a proved motion, re-verified from its table alone."""
    from rpr3alg.core.geometry import Geometry
    g = Geometry.from_text("narrow", {"A2x": "14.11", "A3x": "3.03", "A3y": "5.95",
                                      "d1": "19.99", "d2": "13.35", "d3": "8.4"})
    c = connectivity(g, "16", "18", "15", ["8", "26"])
    counts = check(g, c)
    assert counts["undecided"] == 0
    pair = next(p for p in c.pairs if (p.i, p.j) == (1, 4))
    assert pair.connected == "yes" and pair.min_abs_det > 0


def test_a_point_outside_the_workspace_is_an_answer(paper, traced, tmp_path):
    """No assembly mode: no pair, tables with their header and no row, the summary says so."""
    c = connectivity(paper, "14.98", "200", "200")
    assert c.outside and c.modes == [] and c.pairs == []
    curves = tmp_path / "curves.csv"
    traced(paper, "14.98").to_csv(curves, index=False)
    out = {k: str(tmp_path / f) for k, f in
           (("modes", "connect_modes.csv"), ("pairs", "connectivity.csv"),
            ("joint_aspects", "aspects_joint.csv"), ("motions", "connect"),
            ("png", "connect.png"), ("svg", "connect.svg"), ("pdf", "connect.pdf"), ("gif", "connect.gif"),
            ("sidecar", "connect.json"))}
    summary = connect_stage.run(str(curves), paper, Fraction("14.98"),
                                [{"rho2": "200", "rho3": "200"}], **out)
    assert summary["points"][0]["outside_workspace"] is True
    for name in ("modes", "pairs"):
        tab = pd.read_csv(out[name])
        assert len(tab) == 0 and "point" in tab.columns
    side = json.loads((tmp_path / "connect.json").read_text())
    assert side["summary"]["points"][0]["modes"] == 0


def test_arguments_are_refused_like_the_config(paper):
    with pytest.raises(ConfigError, match="connect.rho3"):
        connectivity(paper, "14.98", "20", "35", ["10", "30"])
    with pytest.raises(ConfigError, match="motion: joint"):
        connectivity(paper, "14.98", "20", "20", None, "joint")
    with pytest.raises(ConfigError, match="connect.motion"):
        connectivity(paper, "14.98", "20", "20", None, "fly")
    with pytest.raises(ConfigError, match="rho_min < rho_max"):
        connectivity(paper, "14.98", "20", "20", ["30", "10"])


def test_the_stage_writes_what_it_declares(paper, traced, tmp_path):
    curves = tmp_path / "curves.csv"
    traced(paper, "14.98").to_csv(curves, index=False)
    out = {k: str(tmp_path / f) for k, f in
           (("modes", "connect_modes.csv"), ("pairs", "connectivity.csv"),
            ("joint_aspects", "aspects_joint.csv"), ("motions", "connect"),
            ("png", "connect.png"), ("svg", "connect.svg"), ("pdf", "connect.pdf"), ("gif", "connect.gif"),
            ("sidecar", "connect.json"))}
    points = [{"rho2": "20", "rho3": "20", "limits": ["10", "30"], "motion": "slice"}]
    connect_stage.run(str(curves), paper, Fraction("14.98"), points, **out)
    pairs = pd.read_csv(out["pairs"])
    modes = pd.read_csv(out["modes"])
    assert list(pairs.columns[:8]) == ["point", "motion", "mode_i", "mode_j", "connected",
                                       "aspect_i", "aspect_j", "min_abs_det"]
    assert len(modes) == 6 and set(modes.det_sign) == {"+", "-"}
    for _, row in pairs[pairs.connected == "yes"].iterrows():
        tab = pd.read_csv(tmp_path / row.path, dtype={c: str for c in
                                                       ("rho1_exact", "alpha_exact",
                                                        "theta1_exact")})
        sign = 1 if modes[modes["mode"] == row.mode_i].det_sign.iloc[0] == "+" else -1
        low = verify_motion_table(paper, tab, (Fraction("14.98"), Fraction(20), Fraction(20)),
                                  STROKES, sign, False)
        assert low > 0
        # the proved bound lies below |det| at every vertex of the motion
        assert tab["det"].abs().min() >= row.min_abs_det * (1 - 1e-9) > 0
        assert np.isclose(tab.rho2.iloc[0], 20) and np.isclose(tab.rho3.iloc[-1], 20)
    side = json.loads((tmp_path / "connect.json").read_text())
    assert all(k in side["outputs"] for k in (out["pairs"], out["gif"]))
    assert (tmp_path / "connect.gif").stat().st_size > 1000
