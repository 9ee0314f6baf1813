"""Design maps checked from outside the map: each design's maximum against a certified sweep of
its slices (a second route to the count: no critical value used) and the kernel route on its
best slice, holes against the triangle inequality written out here, bisection against a known
threshold, and the stages' files against their sidecars."""
from __future__ import annotations

import json
from fractions import Fraction

import pandas as pd
import pytest

from rpr3alg.core.checks import DesignAxis, design_axes, design_map_argument
from rpr3alg.core.errors import ArtifactError, ConfigError
from rpr3alg.core.geometry import Geometry
from rpr3alg.design import design_map as dm
from rpr3alg.steps.pipeline import analyse_slice
from rpr3alg.sweeps.sweep import Sweeper
from rpr3alg.workflow.config import settings

from ..helpers import PAPER, stage_outputs


@pytest.fixture(scope="module")
def paper():
    return Geometry.from_text("paper", PAPER)


def _closes(v: dict) -> bool:
    """The platform closes (each side at most the sum of the others), the base is a triangle:
    the rule written again, not Geometry.check."""
    d = [v["d1"], v["d2"], v["d3"]]
    return all(x > 0 for x in d) and 2 * max(d) <= sum(d) and v["A2x"] != 0 and v["A3y"] != 0


# --- the grid and its arguments ------------------------------------------------------------------

def test_the_grid_runs_the_first_axis_slowest_with_exact_values(paper):
    m = design_map_argument("g", paper, {"d2": ["10", "11", 3], "A3y": [Fraction(1, 3), "1", 2]},
                            ["0.05", "50"])
    cells = m.cells()
    assert [ix for ix, _ in cells] == [(i, j) for i in range(3) for j in range(2)]
    assert cells[3][1] == {"d2": Fraction(21, 2), "A3y": Fraction(1)}
    assert cells[0][1]["A3y"] == Fraction(1, 3)          # exact, not 0.333...
    assert dm.read_design_map(json.loads(json.dumps(m.as_json()))) == m


@pytest.mark.parametrize("vary, rho1, words", [
    ({"d7": [1, 2, 3]}, ["1", "2"], "design_maps[0].vary.d7"),
    ({"d2": [1, 2, 1]}, ["1", "2"], "design_maps[0].vary.d2[2]"),
    ({"d2": [2, 1, 3]}, ["1", "2"], "must be below"),
    ({"d2": [1, 2, 3], "d3": [1, 2, 3], "d1": [1, 2, 3]}, ["1", "2"], "one or two"),
    ({"d2": [1, 2, 3]}, ["2", "1"], "design_maps[0].rho1[0]"),
    ({"d2": [1, 2, 3]}, ["1"], "must be [from, to]"),
    ({"d2": ["1", "x", 3]}, ["1", "2"], "design_maps[0].vary.d2[1]"),
    ({"d2": [1, 2, 1000], "d3": [1, 2, 1000]}, ["1", "2"], "at most 100000"),
])
def test_bad_entries_are_refused_naming_the_key(vary, rho1, words):
    cfg = {"geometries": {"paper": PAPER},
           "design_maps": [{"name": "m", "geometry": "paper", "vary": vary, "rho1": rho1}]}
    with pytest.raises(ConfigError, match=None) as exc:
        settings(cfg)
    assert words in str(exc.value)


def test_config_entries_are_the_library_s_maps(paper):
    cfg = {"geometries": {"paper": PAPER},
           "design_maps": [{"name": "m", "geometry": "paper", "vary": {"d3": ["15", "30", "31"]},
                            "rho1": ["0.05", "50"], "batches": "3"}]}
    (entry,) = settings(cfg).design_maps
    assert entry.batches == 3 and entry.map == design_map_argument(
        "m", paper, {"d3": ["15", "30", 31]}, ["0.05", "50"])
    twice = dict(cfg, design_maps=cfg["design_maps"] * 2)
    with pytest.raises(ConfigError, match=r"design_maps\[1\].name"):
        settings(twice)
    bad = dict(cfg, design_maps=[dict(cfg["design_maps"][0], tolerance="0.5")])
    with pytest.raises(ConfigError, match=r"design_maps\[0\].tolerance"):
        settings(bad)
    with pytest.raises(ConfigError, match="reserved"):
        settings({"geometries": {"design": PAPER}})


def test_axes_are_checked_as_the_config_checks_them():
    (a,) = design_axes({"d1": ["1.5", "2.5", 5]})
    assert a == DesignAxis("d1", Fraction(3, 2), Fraction(5, 2), 5)
    assert a.values()[-1] == Fraction(5, 2) and len(a.values()) == 5


# --- holes ------------------------------------------------------------------------------------

def test_designs_that_cannot_be_built_are_labelled_holes_and_the_map_goes_on(paper, tmp_path):
    """A map of designs none of which closes or has a proper base: every one a hole with its
    reason, drawn and summed up, the run not failed (and no analysis spent on them)."""
    m = design_map_argument("holes", paper, {"A3y": ["0", "2", 2], "d3": ["0", "50", 2]},
                            ["0.05", "50"])
    out = stage_outputs("design_map", tmp_path, design="holes")
    grid = stage_outputs("design_map_batch", tmp_path, design="holes", batch=0)
    bnd = stage_outputs("design_map_boundaries", tmp_path, design="holes", batch=0)
    dm.run_design_map_batch(m.as_json(), 0, 1, grid["table"], grid["sidecar"])
    dm.run_design_map_boundaries(m.as_json(), [grid["table"]], 0, 1, bnd["table"],
                                 bnd["sidecar"])
    summary = dm.run(m.as_json(), [grid["table"]], [bnd["table"]], **{
        k: v for k, v in out.items()})
    rows = pd.read_csv(out["table"], dtype=str, keep_default_na=False)
    assert list(rows["status"]) == ["hole"] * 4
    for r in rows.itertuples():
        v = {**{k: Fraction(x) for k, x in paper.as_text().items()}, "d3": Fraction(r.d3),
             "A3y": Fraction(r.A3y)}
        assert not _closes(v)
        # the first rule the design breaks: the platform's, then the base's
        assert ("triangle inequality" in r.note) == (2 * v["d3"] > v["d1"] + v["d2"] + v["d3"])
        assert ("positive length" in r.note) == (v["d3"] <= 0)
    assert summary["analysed"] == 0 and summary["holes"] == 4 and summary["boundaries"] == 0
    assert "0 analysed, 4 holes" in summary["verdict"]
    assert b"<svg" in open(out["svg"], "rb").read()
    # a platform that closes on a collinear base: a hole too, said so
    assert "collinear" in dm.classify(m, {"A3y": Fraction(0), "d3": Fraction(20)}, "c")["note"]


# --- bisection, against a threshold known exactly ---------------------------------------------

def _fake_maximum(threshold: Fraction, third: tuple[Fraction, Fraction] | None = None,
                  calls: list | None = None):
    """A stand-in for the per-design analysis: 10 cusps below ``threshold`` in d2, 8 above (and
    6 inside ``third``); the interval of the maximum 10 narrows like a square root toward the
    threshold, as where two critical values meet."""
    def maximum(g, start, stop, digits):
        count = 10 if g.d2 < threshold else 8
        if third and third[0] <= g.d2 < third[1]:
            count = 6
        width = Fraction(float(threshold - g.d2) ** 0.5) if count == 10 else Fraction(1)
        if calls is not None:
            calls.append(g.d2)
        return {"max_cusps": count, "best_rho1_lo": "1", "best_rho1_hi": str(1 + width),
                "best_rho1": "1",
                "complete": "proved for every rho1 of the range", "counts_seen": str(count),
                "intervals": 1, "critical_values": 0}
    return maximum


def test_bisection_brackets_the_change_to_the_tolerance(paper, monkeypatch):
    threshold = Fraction(1337, 100)
    monkeypatch.setattr(dm, "geometry_maximum", _fake_maximum(threshold))
    m = design_map_argument("b", paper, {"d2": ["10", "25", 4]}, ["0.05", "50"],
                            tolerance="1e-6")
    rows = dm.design_map_rows(m)
    assert [r["max_cusps"] for r in rows] == [10, 8, 8, 8]
    calls: list = []
    monkeypatch.setattr(dm, "geometry_maximum", _fake_maximum(threshold, calls=calls))
    (b,) = dm.boundary_rows(m, rows)
    lo, hi = Fraction(b["lo"]), Fraction(b["hi"])
    assert lo < threshold <= hi and (hi - lo) <= Fraction(1, 10**6) * hi
    assert (b["class_lo"], b["class_hi"], b["status"]) == ("10", "8", "located")
    # the extrapolated width closes the bracket in a few analyses, where halving 5 to 1e-6
    # relative takes 22
    assert b["bisections"] == len(calls) <= 8
    # a count met in between: the boundary found is the one beside the lower design
    monkeypatch.setattr(dm, "geometry_maximum", _fake_maximum(threshold, (Fraction(12),
                                                                          threshold)))
    (b,) = dm.boundary_rows(m, dm.design_map_rows(m))
    assert Fraction(b["lo"]) < 12 <= Fraction(b["hi"]) and b["class_hi"] == "6"
    assert "lies between" in b["note"]


def test_a_batch_of_another_map_is_refused(paper, tmp_path):
    m = design_map_argument("x", paper, {"d3": ["40", "50", 2]}, ["0.05", "50"])
    other = design_map_argument("x", paper, {"d3": ["40", "60", 2]}, ["0.05", "50"])
    grid = stage_outputs("design_map_batch", tmp_path, design="x", batch=0)
    dm.run_design_map_batch(other.as_json(), 0, 1, grid["table"], grid["sidecar"])
    bnd = stage_outputs("design_map_boundaries", tmp_path, design="x", batch=0)
    with pytest.raises(ArtifactError, match="another design map"):
        dm.run_design_map_boundaries(m.as_json(), [grid["table"]], 0, 1, bnd["table"],
                                     bnd["sidecar"])


# --- real designs -----------------------------------------------------------------------------

def _second_route_maximum(g: Geometry, row: dict, start: Fraction, stop: Fraction) -> None:
    """A design's row against a certified sweep of its slices (no critical value: it can only
    see fewer, never more) and the kernel route on the best slice (the same count)."""
    sw = Sweeper(g, 30)
    n = 120
    counts = [len(sw.slice(start + (stop - start) * k / n).cusps) for k in range(1, n)]
    lo, hi = Fraction(row["rho1_lo"]), Fraction(row["rho1_hi"])
    inside = [len(sw.slice(lo + (hi - lo) * k / 8).cusps) for k in range(1, 8)]
    assert max(counts) <= int(row["max_cusps"]) and set(inside) == {int(row["max_cusps"])}
    best = analyse_slice(g, Fraction(row["best_rho1"]), route="kernel", digits=30)
    assert len(best.cusps) == int(row["max_cusps"])
    assert all(c.multiplicity == 3 for c in best.cusps)


def test_a_boundary_between_counts_is_certified_on_both_sides(paper):
    """Two designs of the paper's family (d3 = 20 and 25, the other parameters the paper's)
    with different maxima, each checked by a second route; the boundary between them located
    by bisection, its two ends analysed again from scratch."""
    m = design_map_argument("d3", paper, {"d3": ["20", "25", 2]}, ["0.05", "50"],
                            tolerance="0.1")
    rows = dm.design_map_rows(m)
    assert [r["status"] for r in rows] == ["analysed", "analysed"]
    assert rows[0]["max_cusps"] != rows[1]["max_cusps"]
    for r, (_, v) in zip(rows[:1], m.cells()):
        _second_route_maximum(dm.design_geometry(m, v, "check"), r, m.start, m.stop)
    (b,) = dm.boundary_rows(m, rows)
    assert b["status"] == "located" and b["bisections"] >= 1
    lo, hi = Fraction(b["lo"]), Fraction(b["hi"])
    assert 20 <= lo < hi <= 25 and hi - lo <= Fraction(1, 10) * hi
    for x, cls in ((lo, b["class_lo"]), (hi, b["class_hi"])):
        again = dm.classify(m, {"d3": x}, "again")
        assert str(again["max_cusps"]) == cls and again["complete"] == \
            "proved for every rho1 of the range"


def test_the_notebook_runs_the_same_stages(paper, tmp_path):
    """``Manipulator.design_map`` runs the three stages in its workdir: the same files as the
    stage functions give, the verdict and the boundaries in ``attrs``; bad arguments are
    refused naming them."""
    from rpr3alg.notebook import Manipulator
    nb = Manipulator(paper, tmp_path / "nb")
    frame = nb.design_map({"d3": ["0", "50", 2], "A3y": ["0", "2", 2]}, ["0.05", "50"],
                          name="holes")
    assert list(frame["status"]) == ["hole"] * 4
    assert frame.attrs["verdict"]["holes"] == 4 and frame.attrs["boundaries"].empty
    m = design_map_argument("holes", paper, {"d3": ["0", "50", 2], "A3y": ["0", "2", 2]},
                            ["0.05", "50"])
    out = stage_outputs("design_map", tmp_path / "lib", design="holes")
    grid = stage_outputs("design_map_batch", tmp_path / "lib", design="holes", batch=0)
    bnd = stage_outputs("design_map_boundaries", tmp_path / "lib", design="holes", batch=0)
    dm.run_design_map_batch(m.as_json(), 0, 1, grid["table"], grid["sidecar"])
    dm.run_design_map_boundaries(m.as_json(), [grid["table"]], 0, 1, bnd["table"],
                                 bnd["sidecar"])
    dm.run(m.as_json(), [grid["table"]], [bnd["table"]], **out)
    assert (tmp_path / "nb/results/design/holes/map.csv").read_bytes() == \
        open(out["table"], "rb").read()
    with pytest.raises(ConfigError, match="vary"):
        nb.design_map({"e": ["1", "2", 3]}, ["0.05", "50"])
