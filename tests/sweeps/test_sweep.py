"""Sweeps: Q with rho1 symbolic, certified slices in milliseconds, the same counts as the full
pipeline."""
from fractions import Fraction

import pytest

from rpr3alg.core.polys import degrees, fmpq, normalize
from rpr3alg.sweeps.sweep import Sweeper, sweep_counts, symbolic_Q


def test_symbolic_Q_degrees(paper):
    Q = symbolic_Q(paper)
    assert [degrees(Q)[v] for v in "thr"] == [24, 8, 10]  # ALGORITHM.md


@pytest.mark.parametrize("rho1", ["2", "14.98", "27"])
def test_symbolic_Q_specialises_to_the_slice_Q(analysed, paper, rho1):
    """Second route: Q(t, h, rho1) at the slice equals the slice's own Q (up to a constant)."""
    Q = symbolic_Q(paper).subs({"r": fmpq(Fraction(rho1))})
    assert normalize(Q) == analysed(paper, rho1, "kernel").Q


def test_sweep_counts_agree_with_the_pipeline(analysed, paper):
    rho1s = ["0.05", "2", "2.8", "6", "17", "27", "31", "4.2"]
    counts = sweep_counts(paper, [Fraction(r) for r in rho1s], digits=30, workers=2)
    for (_, n, route), text in zip(counts, rho1s):
        assert n == len(analysed(paper, text, "kernel", 30).cusps), text
        assert route == "symbolic Q"


def test_sweep_cusps_are_the_pipeline_cusps(analysed, paper):
    s = Sweeper(paper, 30)
    fast = s.slice(Fraction("14.98"))
    full = analysed(paper, "14.98")
    assert [round(float(c.theta1_deg.mid()), 10) for c in fast.cusps] == \
        [round(float(c.theta1_deg.mid()), 10) for c in full.cusps]


def test_ten_cusps_at_rho1_28_1(analysed, paper):
    """Beyond the paper ("no manipulators were found with more than eight cusp points"): the
    paper's own manipulator has ten certified cusps in the slice rho1 = 28.1, by both routes and
    by the sweep; each is checked as a triple root by mpmath in test_cusps."""
    assert len(analysed(paper, "28.1", "paper").cusps) == 10
    assert len(analysed(paper, "28.1", "kernel").cusps) == 10
    assert sweep_counts(paper, [Fraction("28.1")], 30)[0][1] == 10


def test_an_undecided_slice_is_retried_at_more_digits():
    """Geometry 500 of the seeded study (seed 1) has, at this gap sample of its critical
    values, a couple whose triple-solution check stays undecided at the study's 30 digits (a
    fourth direct-kinematic solution within 1e-6). The sweep retries it at 60 digits instead of
    stopping the study, and the count is the exact pipeline's at 60 digits by the paper route
    (resultant of F1 and E1, not the kernel's)."""
    from rpr3alg.core.errors import CertificationError
    from rpr3alg.steps.pipeline import analyse_slice
    from rpr3alg.studies.max_cusps import study_geometries
    g = study_geometries(1, 501, [])[500]
    rho1 = Fraction(2573766941267917, 333363893275731)
    with pytest.raises(CertificationError, match="raise precision_digits"):
        analyse_slice(g, rho1, "kernel", 30)
    s = Sweeper(g, 30).slice(rho1)
    assert s.technique == "exact pipeline, 60 digits"
    paper_route = analyse_slice(g, rho1, "paper", 60).cusps
    assert len(s.cusps) == len(paper_route) == 8
    for a, b in zip(s.cusps, paper_route):
        assert a.rho2.overlaps(b.rho2) and a.rho3.overlaps(b.rho3)
