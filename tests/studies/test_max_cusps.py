"""The maximum-cusp study: every count interval of rho1 visited once, the maximum proved."""
from __future__ import annotations

from fractions import Fraction

import pandas as pd
import pytest

from rpr3alg.studies.max_cusps import run, run_max_cusps_batch, study_geometries
from rpr3alg.sweeps.sweep import Sweeper, sweep_values

LO, HI = Fraction("27.9"), Fraction("28.3")


@pytest.fixture(scope="module")
def batch(paper, tmp_path_factory):
    """One batch: the paper's manipulator, then one seeded random geometry, on [27.9, 28.3]."""
    out = tmp_path_factory.mktemp("max_cusps") / "batch_0.csv"
    run_max_cusps_batch(seed=2, geometries=1, include=[paper], rho1_range=(LO, HI), batch=0,
                        batches=1, digits=30, table=str(out), sidecar=str(out.with_suffix(".json")))
    return out


def test_ten_cusps_is_the_maximum_near_28_for_the_paper(paper, batch):
    rows = pd.read_csv(batch, dtype=str)
    assert list(rows["geometry"]) == ["paper", "m2_0"]
    m = rows.iloc[0]
    assert int(m["max_cusps"]) == 10 and m["counts_seen"] == "6 8 10"
    lo, hi, best = (Fraction(m[k]) for k in ("best_rho1_lo", "best_rho1_hi", "best_rho1"))
    assert Fraction("28.0948") < lo < best < hi < Fraction("28.1075")
    # second route: a sweep of step 0.002 never sees more than the maximum, and sees it
    sw = Sweeper(paper, 30)
    counts = [len(sw.slice(r).cusps) for r in sweep_values(LO, HI, Fraction(1, 500))]
    assert max(counts) == 10
    # and every count the sweep sees was visited by the study
    assert set(counts) == {int(c) for c in m["counts_seen"].split()}


def test_study_geometries_named_first_then_seeded(paper, second):
    a = study_geometries(4, 3, [paper, second])
    assert [g.name for g in a[:2]] == ["paper", "second"]
    assert [g.as_text() for g in a] == [g.as_text() for g in study_geometries(4, 3,
                                                                               [paper, second])]
    assert len({tuple(g.as_text().values()) for g in a}) == 5


def test_merge_proves_and_draws_the_maximum(paper, batch, tmp_path):
    line = run(batches=[str(batch)], include=[paper], digits=40, table=str(tmp_path / "max.csv"),
               cusps=str(tmp_path / "cusps.csv"), verdict=str(tmp_path / "verdict.txt"),
               sidecar=str(tmp_path / "max.json"), figures=str(tmp_path / "figures"))
    assert "maximum 10 cusps" in line and "MORE THAN EIGHT CUSPS FOUND AND PROVED" in line
    assert "WARNING" not in line
    cusps = pd.read_csv(tmp_path / "cusps.csv")
    assert len(cusps) == 10 and set(cusps["multiplicity"]) == {3}
    assert (tmp_path / "verdict.txt").read_text().strip() == line
    assert (tmp_path / "figures" / "paper_rho1_28.1.png").stat().st_size > 10_000


# --- a study never loses its verdict for one design ------------------------------------

def _merge(tmp_path, batches, include, digits=30):
    from rpr3alg.studies.max_cusps import run as merge
    return merge(batches=[str(b) for b in batches], include=include, digits=digits,
                 table=str(tmp_path / "max.csv"), cusps=str(tmp_path / "cusps.csv"),
                 verdict=str(tmp_path / "verdict.txt"), sidecar=str(tmp_path / "max.json"),
                 figures=str(tmp_path / "figures"))


def test_the_best_design_of_seed_7_is_proved_and_drawn(tmp_path):
    """The study of seed 7 (geometries: 20) failed whole on the figure of its best
    design m7_19 at rho1 = 7.4113, whose singular curve stopped at the tracer's step cap
    (144,376 steps). The merge now proves its 10 cusps, each a triple root of the sextic by
    mpmath, and draws it."""
    import json
    from rpr3alg.core.geometry import Geometry
    from rpr3alg.studies.max_cusps import COLUMNS
    from ..helpers import sextic_roots_near
    design = {"A2x": "19.43", "A3x": "9.49", "A3y": "10.77", "d1": "23.37", "d2": "11.13",
              "d3": "21.86"}
    g = Geometry.from_text("m7_19", design)
    assert [x.as_text() for x in study_geometries(7, 20, [])[19:]] == [g.as_text()]
    row = {"geometry": "m7_19", **design, "rho1_from": "0.05", "rho1_to": "50",
           "intervals": "1", "critical_values": "0", "primes": "0", "max_cusps": "10",
           "best_rho1_lo": "7.4", "best_rho1_hi": "7.42", "best_rho1": "7.4113",
           "counts_seen": "10", "complete": "proved for every rho1 of the range"}
    pd.DataFrame([row], columns=COLUMNS).to_csv(tmp_path / "batch_0.csv", index=False)
    line = _merge(tmp_path, [tmp_path / "batch_0.csv"], [])
    assert "m7_19: 10 certified cusps at rho1 = 7.4113" in line
    assert "WARNING" not in line and "FAILED" not in line
    assert json.loads((tmp_path / "max.json").read_text())["summary"]["failed"] == {}
    assert (tmp_path / "figures" / "m7_19_rho1_7.4113.png").stat().st_size > 10_000
    cusps = pd.read_csv(tmp_path / "cusps.csv")
    assert len(cusps) == 10
    for c in cusps.itertuples():
        assert sextic_roots_near(g, "7.4113", c.alpha_deg, c.rho2_ball, c.rho3_ball,
                                 radius=1e-3) == 3


def test_a_design_whose_figure_fails_is_recorded_and_the_study_goes_on(paper, batch, tmp_path,
                                                                        monkeypatch):
    """A figure that cannot be drawn costs that figure only: the verdict, the table and the
    proving cusps are written, and the failure is named in the verdict and the sidecar."""
    import json
    from rpr3alg.core.errors import LimitError
    from rpr3alg.studies import max_cusps

    def broken(g, rho1, cusps, stem):
        raise LimitError("curves: a branch ... step cap (simulated)")
    monkeypatch.setattr(max_cusps, "maximum_figure", broken)
    line = _merge(tmp_path, [batch], [paper])
    assert "maximum 10 cusps" in line and "paper: 10 certified cusps" in line
    assert "FAILED for paper (figure: LimitError: curves: a branch ... step cap" in line
    assert (tmp_path / "verdict.txt").read_text().strip() == line
    assert len(pd.read_csv(tmp_path / "cusps.csv")) == 10
    summary = json.loads((tmp_path / "max.json").read_text())["summary"]
    assert summary["failed"]["paper"].startswith("figure: LimitError")
    assert not list((tmp_path / "figures").glob("paper*"))


def test_a_design_the_batch_cannot_study_is_recorded_and_the_others_go_on(paper, batch,
                                                                           tmp_path, monkeypatch):
    """A geometry whose count intervals cannot be decided is a row saying why; the batch and
    the merge go on with the others."""
    from rpr3alg.core.errors import CertificationError
    from rpr3alg.studies import max_cusps
    done = pd.read_csv(batch, dtype=str, keep_default_na=False)

    def maximum(g, start, stop, digits):
        if g.name == "m2_0":
            raise CertificationError("simulated: undecided at every precision")
        return done[done["geometry"] == g.name].iloc[0].to_dict()
    monkeypatch.setattr(max_cusps, "geometry_maximum", maximum)
    out = tmp_path / "batch_0.csv"
    run_max_cusps_batch(seed=2, geometries=1, include=[paper], rho1_range=(LO, HI), batch=0,
                        batches=1, digits=30, table=str(out), sidecar=str(out.with_suffix(".json")))
    rows = pd.read_csv(out, dtype=str, keep_default_na=False)
    assert list(rows["geometry"]) == ["paper", "m2_0"]
    assert rows["complete"][1].startswith("failed: CertificationError: simulated")
    line = _merge(tmp_path, [out], [paper])
    assert "maximum 10 cusps" in line and "1 geometries" in line
    assert "FAILED for m2_0 (study: CertificationError: simulated" in line


@pytest.mark.parametrize("vals", [
    {"A2x": "10.5", "A3x": "3", "A3y": "4", "d1": "10.5", "d2": "8.5", "d3": "5"},
    {"A2x": "4", "A3x": "0", "A3y": "3", "d1": "4", "d2": "5", "d3": "3"},
], ids=["scalene", "right-angled"])
def test_a_congruent_design_is_analysed_and_said_degenerate(vals):
    """Base and platform congruent: the maximum over [0.05, 50] comes from the reduced
    polynomials, says so, and agrees with the full pipeline on a slice of each count interval
    (the couples found there are double roots of the remaining quartic, no cusp)."""
    from rpr3alg.core.geometry import Geometry
    from rpr3alg.steps.pipeline import analyse_slice
    from rpr3alg.studies.max_cusps import geometry_maximum
    g = Geometry.from_text("congruent", vals)
    row = geometry_maximum(g, Fraction("0.05"), Fraction(50), 30)
    assert "congruent" in row["degenerate"]
    res = analyse_slice(g, Fraction(row["best_rho1"]), "kernel", 30)
    assert row["max_cusps"] == len(res.cusps)
    # below 2 d1 the reduced Q has real roots (couples, checked and rejected as double)
    low = analyse_slice(g, g.d1, "paper", 30)
    assert low.backsub.couples and all(c.multiplicity == 2 for c in low.checks)
    assert row["max_cusps"] >= len(low.cusps)


def test_a_generic_design_is_not_said_degenerate(paper):
    from rpr3alg.studies.max_cusps import geometry_maximum
    assert geometry_maximum(paper, Fraction(28), Fraction("28.05"), 30)["degenerate"] == ""
