"""The conjecture study: every factor of the degree-96 resultant through steps 5, 6 and 7."""
from __future__ import annotations

from fractions import Fraction

import pandas as pd
import pytest

from rpr3alg.core.balls import working_digits
from rpr3alg.studies.conjecture import (COLUMNS, batch_pairs, examine_pair, exception_rows,
                                        study_cases, study_verdict)
from rpr3alg.steps.pipeline import analyse_slice

from ..helpers import DATA


def test_study_cases_are_seeded_and_reproducible():
    a, b = study_cases(5, 3, 4), study_cases(5, 3, 4)
    assert [(p, g.as_text(), r) for p, g, r in a] == [(p, g.as_text(), r) for p, g, r in b]
    assert [p for p, _, _ in a] == list(range(12))
    assert len({g.name for _, g, _ in a}) == 3
    assert study_cases(6, 3, 4)[0][1].as_text() != a[0][1].as_text()
    # the batches partition the pairs, in order
    parts = [batch_pairs(a, k, 5) for k in range(5)]
    assert [c[0] for part in parts for c in part] == list(range(12))


@pytest.fixture(scope="module")
def paper_rows(paper):
    return examine_pair(paper, Fraction("14.98"), 30)


def test_every_factor_of_table_1_slice(paper, paper_rows):
    rows = pd.DataFrame(paper_rows)
    # the factorisation (18): degrees times multiplicities add up to 96
    assert (rows["degree_t"] * rows["multiplicity"]).sum() == 96
    q = rows[rows["is_Q"]].iloc[0]
    assert (q["degree_t"], q["real_roots"], q["cusps"], q["not_cusps"]) == (24, 6, 6, 0)
    table = pd.read_csv(DATA / "paper_table1.csv")
    thetas = sorted(float(x) for x in q["cusp_theta1_deg"].split())
    assert all(min(abs(t - x) for t in thetas) < 0.01 for x in table["theta1_deg"])
    # second route: the pipeline's cusps of the same slice
    pipe = analyse_slice(paper, Fraction("14.98"), "kernel", 30).cusps
    assert [round(float(c.theta1_deg.mid()), 8) for c in pipe] == [round(t, 8) for t in thetas]
    other = rows[~rows["is_Q"]]
    assert other["cusps"].sum() == 0 and other["undecided"].sum() == 0
    # every candidate of the other factors was decided one way or another
    decided = other["zero_leg"] + other["not_cusps"] + other["cusps"]
    assert (decided <= other["candidates"]).all()


def _roots_near(g, rho1, c, t, dk) -> int:
    """Independent count (mpmath) of the direct-kinematic solutions within 1e-6 of a."""
    import mpmath

    from rpr3alg.core.balls import arb_q, chart_angle, h_ball
    from rpr3alg.steps.direct_kinematics import leg_lengths, sextic_at
    mpmath.mp.dps = 40
    alpha = chart_angle(c.a.real, c.chart)
    r2, r3 = leg_lengths(g, rho1, alpha, 2 * t.atan())
    f = sextic_at(g, h_ball(g.h2), arb_q(rho1) ** 2, r2 * r2, r3 * r3, dk)
    coeffs = [mpmath.mpf(x.real.mid().str(45, radius=False)) for x in f.coeffs()]
    roots = mpmath.polyroots(list(reversed(coeffs)), maxsteps=300, extraprec=300)
    a = mpmath.mpf(c.a.real.mid().str(45, radius=False))
    return sum(1 for z in roots if abs(z - a) < mpmath.mpf(10) ** -6)


def test_proved_non_cusps_are_double_roots_by_a_second_route(paper):
    """The 'not a cusp' verdicts of the other factors, re-checked with mpmath: the candidates
    lie on the singular curve, so the sextic has a double root there, not a triple one."""
    from rpr3alg.steps.backsub import candidates_at, slice_tables
    from rpr3alg.core.balls import arb_q, chart_angle, h_ball
    from rpr3alg.steps.direct_kinematics import squared_leg_lengths
    from rpr3alg.steps.factor import factorisation
    from rpr3alg.steps.pipeline import derived
    from rpr3alg.steps.resultant import resultant
    from rpr3alg.steps.roots import real_roots_of_Q
    rho1 = Fraction("14.98")
    d = derived(paper)
    _, factors = factorisation(resultant(d.F1, d.E1, rho1))
    seen = 0
    with working_digits(30):
        tabs = slice_tables(d.F1, d.E1, h_ball(paper.h2), arb_q(rho1))
        for f in factors[1:]:
            if f.degree_t == 0:
                continue
            for i, rt in enumerate(real_roots_of_Q(f.poly, paper.h2, 30)):
                for c in candidates_at(*tabs, i, rt.t, 4, 12, 30) or []:
                    if c.verdict != "?" or not c.real or c.chart != "a":
                        continue
                    legs = squared_leg_lengths(paper, rho1, chart_angle(c.a.real, c.chart),
                                               2 * rt.t.atan())
                    if any(x.contains(0) for x in legs):
                        continue
                    assert _roots_near(paper, rho1, c, rt.t, d.DK) == 2
                    seen += 1
    frame = pd.DataFrame(examine_pair(paper, rho1, 30))
    assert seen == int(frame[~frame["is_Q"]]["not_cusps"].sum()) > 0


def test_verdict_reports_counterexamples():
    base = {c: 0 for c in COLUMNS}
    base.update(geometry="g", rho1="1", cusp_theta1_deg="", note="", is_Q=False,
                complete="proved")
    good = pd.DataFrame([{**base, "pair": 0, "factor": 1, "is_Q": True, "real_roots": 2,
                          "cusps": 2},
                         {**base, "pair": 0, "factor": 2, "real_roots": 2, "not_cusps": 2}])
    assert len(exception_rows(good)) == 0
    assert "the conjecture holds" in study_verdict(good, 1)
    bad = pd.concat([good, pd.DataFrame([{**base, "pair": 1, "factor": 2, "real_roots": 1,
                                          "cusps": 1}])])
    assert len(exception_rows(bad)) == 1 and "1 counterexample" in study_verdict(bad, 1)
    false_q = pd.DataFrame([{**base, "pair": 0, "factor": 1, "is_Q": True, "real_roots": 2,
                             "cusps": 1, "not_cusps": 1}])
    assert len(exception_rows(false_q)) == 1
    shared = pd.DataFrame([{**base, "pair": 0, "factor": 2, "real_roots": 1, "cusps": 1,
                            "shared_with_Q": 1}])
    assert len(exception_rows(shared)) == 0


def test_small_random_study_holds_and_is_consistent():
    rows = []
    for pair, g, r in study_cases(11, 2, 2):
        for x in examine_pair(g, r, 30):
            rows.append({"pair": pair, **x})
        # the Q row agrees with the pipeline on the number of cusps (second route: kernel)
        q = [x for x in rows if x["pair"] == pair and x["is_Q"]][0]
        assert q["cusps"] == len(analyse_slice(g, r, "kernel", 30).cusps)
    frame = pd.DataFrame(rows)
    assert len(exception_rows(frame)) == 0
    assert frame["undecided"].sum() == 0
    # every pair proved complete (the conjecture as a theorem), and the verdict says so
    assert set(frame["complete"]) == {"proved"}
    assert "completeness (no cusp outside Q) proved on 4 of 4 pairs" in study_verdict(frame, 11)


def test_verdict_names_the_pairs_not_proved():
    base = {c: 0 for c in COLUMNS}
    base.update(geometry="g", rho1="1", cusp_theta1_deg="", note="", is_Q=True, real_roots=2,
                cusps=2, factor=1)
    frame = pd.DataFrame([{**base, "pair": 0, "complete": "proved"},
                          {**base, "pair": 1, "complete": "not proved"}])
    assert "proved on 1 of 2 pairs, not proved on pairs 1" in study_verdict(frame, 1)
