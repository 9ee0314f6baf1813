"""The record search: a climb in the scale-free design parameters, judged by certified slices."""
from __future__ import annotations

import cmath
import json
from fractions import Fraction

import pandas as pd
import pytest

from rpr3alg.core.errors import ConfigError
from rpr3alg.core.geometry import Geometry
from rpr3alg.studies.max_cusps import prove_maximum
from rpr3alg.studies.record import (COLUMNS, Q_DEGREE, complex_gap, run, run_record_batch,
                                    scale_free, scaled_design, search, surrogate)
from rpr3alg.workflow.config import settings

from ..helpers import PAPER

LO, HI = Fraction("27.9"), Fraction("28.3")


@pytest.fixture(scope="module")
def batch(paper, tmp_path_factory):
    """The paper's manipulator as the only start, on 2 slices of [27.9, 28.3], then one
    design of the climb."""
    out = tmp_path_factory.mktemp("record") / "batch_0.csv"
    run_record_batch(seed=5, starts=0, include=[paper], rho1_range=(LO, HI), designs=2,
                     minutes=30, slices=2, step=Fraction("0.01"), batch=0, batches=1,
                     digits=30, table=str(out), sidecar=str(out.with_suffix(".json")))
    return out


def test_the_search_never_reports_more_than_the_exact_pipeline_proves(batch):
    rows = pd.read_csv(batch, dtype=str, keep_default_na=False)
    assert list(rows.columns) == COLUMNS and len(rows) == 2
    assert list(rows["phase"]) == ["start", "climb"] and rows["design"].iloc[0] == "paper"
    for r in rows[rows["cusps"] != ""].itertuples():
        g = Geometry.from_text(r.design, {k: getattr(r, k) for k in
                                          ("A2x", "A3x", "A3y", "d1", "d2", "d3")})
        # second route: the paper's route (McAree's condition), not the climb's kernel route
        cusps = prove_maximum(g, Fraction(r.rho1), 40)
        assert len(cusps) == int(r.cusps)
        assert {c.multiplicity for c in cusps} <= {3}
        assert int(r.cusps) <= float(r.surrogate) < int(r.cusps) + 1


def test_the_search_is_deterministic_and_keeps_its_budget():
    """A seeded random start on one slice, then one design of the climb, twice."""
    a = search(3, 1, [], (Fraction(5), Fraction(10)), 2, 30, 1, Fraction("0.01"), 0, 1, 30)
    b = search(3, 1, [], (Fraction(5), Fraction(10)), 2, 30, 1, Fraction("0.01"), 0, 1, 30)
    assert a == b and len(a[0]) == 2 and a[1] == "designs"
    # the climb keeps d1: the search is in the scale-free parameters
    assert len({r["d1"] for r in a[0]}) == 1 and a[0][1]["parent"] == a[0][0]["design"]


def test_complex_gap_is_the_distance_of_theta1_from_the_real_circle():
    # (t - 1)(t + 2)((t - 1/2)^2 + e^2): one complex pair at 1/2 +- i e
    def poly(e):
        quad = [Fraction(1, 4) + e * e, -1, 1]
        lin = [-2, 1, 1]          # (t - 1)(t + 2)
        out = [Fraction(0)] * 5
        for i, a in enumerate(quad):
            for j, b in enumerate(lin):
                out[i + j] += a * b
        return out
    gaps = []
    for e in (Fraction(1), Fraction(1, 10), Fraction(1, 100), Fraction(1, 1000)):
        g = complex_gap(poly(e))
        expected = abs((2 * cmath.atan(complex(0.5, float(e)))).imag)   # independent formula
        assert g == pytest.approx(expected, rel=1e-9)
        gaps.append(g)
    assert gaps == sorted(gaps, reverse=True)           # the pair nears the real circle
    values = [surrogate(2, g) for g in gaps]
    assert values == sorted(values) and all(2 < v < 3 for v in values)
    # two more real roots (the pair reached the circle) beat every closeness
    assert surrogate(4, complex_gap([-2, 1, 1])) > max(values)
    assert complex_gap([-2, 1, 1]) == float("inf") and surrogate(4, float("inf")) == 4


def test_scale_free_parameters_round_trip(paper):
    x = scale_free(paper)
    g = scaled_design("again", paper.values()["d1"], x)
    assert g is not None
    assert all(abs(g.values()[k] - paper.values()[k]) <= Fraction(1, 1000) for k in x)
    # a triangle that does not close is no manipulator
    assert scaled_design("open", paper.values()["d1"], {**x, "d2": 0.01, "d3": 0.01}) is None


def test_the_merge_proves_and_draws_the_best_slice(batch, tmp_path):
    line = run(batches=[str(batch)], rho1_range=(LO, HI), digits=30,
               table=str(tmp_path / "designs.csv"), cusps=str(tmp_path / "cusps.csv"),
               verdict=str(tmp_path / "verdict.txt"), png=str(tmp_path / "best_slice.png"),
               svg=str(tmp_path / "best_slice.svg"), pdf=str(tmp_path / "best_slice.pdf"),
               sidecar=str(tmp_path / "record.json"))
    assert "WARNING" not in line and f"at most {Q_DEGREE} cusps in a slice" in line
    assert "2 designs tried" in line
    cusps = pd.read_csv(tmp_path / "cusps.csv")
    summary = json.loads((tmp_path / "record.json").read_text())["summary"]
    assert len(cusps) == summary["cusps"] >= summary["design_maximum"]
    assert set(cusps["multiplicity"]) == {3}
    assert (tmp_path / "verdict.txt").read_text().strip() == line
    assert (tmp_path / "best_slice.png").stat().st_size > 10_000


GEOS = {"paper": PAPER}


@pytest.mark.parametrize("record, key", [
    ({"desings": 4}, "record.desings"),
    ({"starts": 4, "designs": 3}, "record.designs"),
    ({"starts": 0}, "record.starts"),
    ({"starts": 2, "batches": 3}, "record.batches"),
    ({"include": ["nowhere"]}, "record.include"),
    ({"minutes": 500}, "record.minutes"),
    ({"step": "0.5"}, "record.step"),
    ({"from": "30", "to": "20"}, "record.from"),
])
def test_bad_record_keys_are_named(record, key):
    with pytest.raises(ConfigError) as e:
        settings({"geometries": GEOS, "record": record})
    assert e.value.key.startswith(key)


def test_the_record_section_reads_exactly():
    s = settings({"geometries": GEOS, "record": {"include": ["paper"], "starts": "2",
                                                 "designs": "5", "from": "1.5", "to": "40"}})
    assert s.record.include == ("paper",) and s.record.designs == 5
    assert (s.record.start, s.record.stop) == (Fraction(3, 2), Fraction(40))
    assert settings({"geometries": GEOS}).record is None
