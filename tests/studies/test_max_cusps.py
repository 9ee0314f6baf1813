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
