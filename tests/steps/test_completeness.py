"""The completeness proof of a slice: no cusp outside ``Q`` (or what could not be decided).

Checked on the paper's two manipulators, on random geometries, on designs where it must not
succeed, and against a dense search of the traced singular curve by another method."""
from __future__ import annotations

import random
from fractions import Fraction

import flint
import numpy as np
import pytest

from rpr3alg.core.geometry import Geometry
from rpr3alg.core.polys import SLICE
from rpr3alg.maps.curves import curves_table, default_tolerance, trace_singular_curve
from rpr3alg.steps.completeness import has_real_root, prove_slice, same_point, vanishes_at_h
from rpr3alg.steps.derive import derived
from rpr3alg.steps.factor import factorisation, find_Q
from rpr3alg.steps.pipeline import analyse_slice
from rpr3alg.steps.resultant import resultant
from rpr3alg.steps.roots import real_roots_of_Q
from rpr3alg.studies.sampling import random_case

a, t, h, r = SLICE.gens()


def test_exact_tests_at_the_real_h():
    assert vanishes_at_h(h**2 - 2, Fraction(2)) and not vanishes_at_h(h - 1, Fraction(2))
    assert vanishes_at_h(2 * h - 3, Fraction(9, 4)) and not vanishes_at_h(2 * h + 3, Fraction(9, 4))
    assert vanishes_at_h(h * 5, Fraction(0))                     # the flat platform, h = 0
    assert not has_real_root(t**2 + 1, "t", Fraction(2))
    assert has_real_root(t**2 - h, "t", Fraction(2))             # t^2 = sqrt(2)
    assert not has_real_root(t**2 + h, "t", Fraction(4))         # t^2 = -2 at h = 2
    assert has_real_root(t**2 + h - 3, "t", Fraction(4))          # t^2 = 1


@pytest.mark.parametrize("rho1", ["14.98", "17", "27", "0.05", "2.8"])
def test_paper_slices_are_complete(analysed, paper, rho1):
    res = analysed(paper, rho1, "kernel", 40)
    comp = res.completeness()
    assert comp.proved, comp.undecided
    assert comp.outside_Q == []
    # one point of J = K = 0 over each real root of Q, and each cusp is one of them
    finite = [x for x in res.roots if x.t is not None]
    assert len(comp.q_points) == len(finite)
    for c in res.cusps:
        assert sum(same_point(c.alpha_deg, q.a) for q in comp.q_points) == 1


def test_the_second_row_decides_where_the_first_vanishes(analysed, paper):
    """theta1 = 0 carries two points where grad rho2^2 = 0 (the first row of the Jacobian), so
    K vanishes there whatever the kernel: the factor t of Res_a(J, K) is decided by K2."""
    comp = analysed(paper, "14.98", "kernel", 40).completeness()
    verdicts = {c.where: c.verdict for c in comp.candidates}
    assert "Res_a(J, K2)" in verdicts["factor t of Res_a(J, K)"]
    assert "no real root" in verdicts["factor t^2 + 1 of Res_a(J, K)"]
    # the leg of length 0 (B2 = A2): the quadratic factor, also decided by the second row
    quad = [w for w in verdicts if w.startswith("factor") and "*t^2" in w]
    assert len(quad) == 1 and "Res_a(J, K2)" in verdicts[quad[0]]


@pytest.mark.parametrize("rho1", ["5", "1", "2.5"])
def test_flat_platform_is_complete(analysed, second, rho1):
    res = analysed(second, rho1, "kernel", 40)
    comp = res.completeness()
    assert comp.proved, comp.undecided
    assert comp.outside_Q == [] and len(comp.q_points) == len(res.roots)


def _Q_of(g: Geometry, rho1: Fraction):
    R = resultant(derived(g).J, derived(g).K, rho1)
    _c, fs = factorisation(R)
    Q = fs[find_Q(fs, bool(derived(g).degenerate))].poly
    return Q, [x.t for x in real_roots_of_Q(Q, g.h2, 40)]


@pytest.mark.parametrize("values", [
    {"A2x": "4", "A3x": "0", "A3y": "3", "d1": "2", "d2": "2.5", "d3": "1.5"},   # similar
    {"A2x": "4", "A3x": "0", "A3y": "3", "d1": "4", "d2": "5", "d3": "3"},       # congruent
])
def test_similar_base_and_platform_are_not_proved(values):
    g = Geometry.from_text("similar", values)
    d = derived(g)
    Q, roots = _Q_of(g, Fraction(2))
    comp = prove_slice(g, Fraction(2), d.J, d.K, d.K2, d.DK, Q, roots, 40)
    assert not comp.proved and comp.undecided


def test_a_nearly_similar_design_is_proved():
    g = Geometry.from_text("near", {"A2x": "4", "A3x": "0", "A3y": "3", "d1": "2", "d2": "2.5",
                                    "d3": "1.51"})
    res = analyse_slice(g, Fraction(2), "kernel", 40)
    assert res.completeness().proved and len(res.cusps) == 4


def test_a_Q_that_is_not_the_factor_is_not_proved(paper):
    d = derived(paper)
    comp = prove_slice(paper, Fraction("14.98"), d.J, d.K, d.K2, d.DK, t - 5, [], 40)
    assert not comp.proved
    assert "not a factor" in comp.undecided[0]


def test_cusps_outside_the_given_factor_are_found_not_dropped(analysed, paper):
    """Told that the cusp factor is t^2 + 1 (a factor of both resultants, with no real root),
    the proof meets the real Q among the other factors, cannot exclude it, decides every point
    of J = 0 over its real roots and finds the six cusps of Table 1 there."""
    d = derived(paper)
    comp = prove_slice(paper, Fraction("14.98"), d.J, d.K, d.K2, d.DK, t**2 + 1, [], 40)
    assert comp.proved
    found = [c for _where, c in comp.outside_Q]
    table = analysed(paper, "14.98", "kernel", 40).cusps
    assert len(found) == len(table) == 6
    for c in table:
        assert sum(bool(c.alpha_deg.overlaps(f.alpha_deg) and c.theta1_deg.overlaps(f.theta1_deg))
                   for f in found) == 1
    assert all(c.multiplicity == 3 for c in found)


def _random_slices(n: int, seed: int):
    rng = random.Random(seed)
    return [random_case(rng.randrange(10**9)) for _ in range(n)]


# the first 12 by default, the other 188 with -m slow (about 7 CPU minutes)
@pytest.mark.parametrize("first, last", [(0, 12)] + [pytest.param(a, b, marks=pytest.mark.slow)
                                                    for a, b in ((12, 50), (50, 100), (100, 150),
                                                                 (150, 200))])
def test_200_random_geometries_are_complete(first, last):
    """Every slice of 200 random geometries: proved, no cusp outside Q."""
    for g, rho1 in _random_slices(200, 2026)[first:last]:
        res = analyse_slice(g, rho1, "kernel", 30)
        comp = res.completeness()
        assert comp.proved, (g.as_text(), str(rho1), comp.undecided)
        assert comp.outside_Q == []


@pytest.mark.parametrize("k", range(10))
def test_a_dense_search_finds_no_cusp_the_proof_excludes(k):
    """Another method: trace the singular curve in floating point (not Q, K or K2) and find
    where its image in (rho2^2, rho3^2) turns back (its velocity vanishes: a cusp of the map).
    Every turning point it finds is a certified cusp of Q."""
    g, rho1 = _random_slices(10, 7)[k]
    res = analyse_slice(g, rho1, "kernel", 30)
    assert res.completeness().proved
    cusps = np.array([[float(c.rho2.mid()) ** 2, float(c.rho3.mid()) ** 2] for c in res.cusps])
    tab = curves_table(trace_singular_curve(derived(g).F1, g, rho1, default_tolerance(g, rho1)),
                       g, rho1)
    scale = float(max(abs(g.A2x), abs(g.A3y), g.d1, g.d3, rho1)) ** 2
    turns = 0
    for _b, grp in tab.groupby("branch"):
        xy = grp[["rho2", "rho3"]].to_numpy() ** 2
        u = np.diff(xy, axis=0)
        n = np.linalg.norm(u, axis=1)
        keep = n > 0
        u, at = u[keep] / n[keep][:, None], xy[1:][keep]
        for i in np.where((u[:-1] * u[1:]).sum(1) < -0.5)[0]:
            turns += 1
            assert len(cusps), "a turning point where the proof says there is no cusp"
            assert np.hypot(*(cusps - at[i]).T).min() < 0.01 * scale, at[i]
    assert turns >= len(cusps) - 2   # the search is dense: it misses at most a close pair


def test_a_fold_close_to_a_cusp_is_not_taken_for_one(paper):
    """On the line theta1 = theta1(A) + 1e-5 rad (tan-half), the point of J = 0 near cusp A is a
    fold: Pellet's disk there holds three solutions (the cusp is that close), so a count alone
    would call it a cusp. K is nonzero there, so the line decision proves it a fold."""
    from rpr3alg.core.balls import BivariateBalls, h_ball, working_digits
    from rpr3alg.steps.completeness import decide_line
    d = derived(paper)
    rho1 = Fraction("14.98")
    with working_digits(30):
        h = h_ball(paper.h2)
        vals = {"h": h, "r": flint.arb(flint.fmpq(749, 50))}
        tabs = [BivariateBalls(p, "a", "t", vals) for p in (d.J, d.K, d.K2)]
        cusp = analyse_slice(paper, rho1, "kernel", 30).cusps[0]
        t = flint.arb((cusp.t.mid())) + flint.arb("1e-5")
        v = decide_line(paper, rho1, t, *(tab.at(t) for tab in tabs), 30, d.DK)
    assert v.points >= 1 and v.cusps == [] and v.undecided == [] and v.maybe == []


@pytest.mark.parametrize("case", ["paper", 3, 8, 21])
def test_the_proofs_resultants_by_interpolation_are_flints(paper, case):
    """Step 1 takes ``Res_a(J, K)`` and ``Res_a(J, K2)`` at the slice by evaluation and
    interpolation (``resultant_interpolated``): the very polynomials of flint's own resultant."""
    from rpr3alg.algebra.resultants import cheapest_parameter, resultant_interpolated
    g, rho1 = (paper, Fraction(1498, 100)) if case == "paper" else random_case(case)
    d = derived(g)
    J, K, K2 = (p.subs({"r": flint.fmpq(rho1.numerator, rho1.denominator)})
                for p in (d.J, d.K, d.K2))
    for P in (K, K2):
        R = resultant_interpolated(J, P, cheapest_parameter(J, P, ("t", "h")), "a")
        assert not R.is_zero() and R == J.resultant(P, "a")
