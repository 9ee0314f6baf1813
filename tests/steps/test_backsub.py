"""Steps 5'-6': back-substitution for alpha and the E1 test."""
import random

import flint
import sympy as sp

from rpr3alg.steps.backsub import backsubstitute, first_subresultant
from rpr3alg.core.balls import evaluate, working_digits
from rpr3alg.core.polys import SLICE


def test_one_couple_per_root_of_Q(analysed, paper):
    """ALGORITHM.md: at rho1 = 14.98, for each of the 6 real roots of Q exactly one real root
    alpha of F1 also satisfies E1."""
    res = analysed(paper, "14.98")
    couples = res.backsub.couples
    assert sorted(c.root for c in couples) == list(range(6))
    assert len(res.backsub.candidates) == 24  # four roots of the quartic F1 per root of Q


def test_couples_are_common_real_roots(analysed, paper, paper_derived):
    res = analysed(paper, "14.98")
    with working_digits(90):
        h = flint.arb(flint.fmpq(paper.h2.numerator, paper.h2.denominator)).sqrt()
        r = flint.arb(flint.fmpq(749, 50))
        for c in res.backsub.couples:
            t = res.roots[c.root].t
            assert c.real
            F1 = evaluate(paper_derived.F1, [c.a, t, h, r])
            assert F1.contains(0) and abs(F1) < flint.arb(10) ** -60
            assert c.E1.contains(0)
        for c in res.backsub.candidates:
            if c.verdict != "couple":
                assert not c.E1.contains(0) or not c.real


def test_first_subresultant_matches_sympy():
    """Second route: sympy's subresultant PRS on random integer polynomials."""
    rng = random.Random(7)
    a = sp.Symbol("a")
    for _ in range(5):
        f = [rng.randint(-9, 9) for _ in range(5)] + [rng.randint(1, 9)]
        g = [rng.randint(-9, 9) for _ in range(7)] + [rng.randint(1, 9)]
        fs = sp.Poly(list(reversed(f)), a)
        gs = sp.Poly(list(reversed(g)), a)
        s11, s10 = first_subresultant(flint.acb_poly(f), flint.acb_poly(g))
        S1 = [p for p in sp.subresultants(gs, fs, a) if sp.degree(p, a) == 1]
        if not S1:
            continue
        # subresultants are defined up to sign conventions: compare the root of S1
        lin = sp.Poly(S1[0], a)
        root = -lin.coeffs()[1] / lin.coeffs()[0]
        assert abs(complex(-s10 / s11).real - float(root)) < 1e-9


def test_squareful_quartic_uses_the_subresultant():
    """F1(., t_i) with a double root cannot have its roots isolated: the common root comes from
    the first subresultant (the pitfall seen at rho1 = 27 and 29)."""
    a, t, h, r = SLICE.gens()
    F = (a - 1) ** 2 * (a - 3 - t) * (a + 2)
    E = (a - 3) * (a + 5) + t * a
    with working_digits(40):
        res = backsubstitute(F, E, [flint.arb(0)], flint.arb(1), flint.arb(1), 40)
    assert len(res.couples) == 1
    c = res.couples[0]
    assert c.technique == "first subresultant"
    assert abs(float(c.a.real.mid()) - 3.0) < 1e-30


def test_double_common_root_also_found():
    a, t, h, r = SLICE.gens()
    F = (a - 1) ** 2 * (a - 3) * (a - 4 - t)
    E = (a - 1) * (a + 5) + t
    with working_digits(40):
        res = backsubstitute(F, E, [flint.arb(0)], flint.arb(1), flint.arb(1), 40)
    assert abs(float(res.couples[0].a.real.mid()) - 1.0) < 1e-30


def test_couple_at_alpha_180_is_found_in_the_chart_at_infinity():
    """The leading coefficient of F1 in a vanishes at t_i: the common root a = infinity
    (alpha = 180 degrees) is found in the chart 1/a, not lost."""
    import math
    a, t, h, r = SLICE.gens()
    F = t * a**2 + (a - 2)          # at t = 0: roots a = 2 and a = infinity
    E = t * a**2 + 5 * a + 1        # at t = 0: roots a = -1/5 and a = infinity
    with working_digits(40):
        res = backsubstitute(F, E, [flint.arb(0)], flint.arb(1), flint.arb(1), 40)
    (c,) = res.couples
    assert c.chart == "1/a"
    assert abs(float(c.alpha.mid()) - math.pi) < 1e-30


def test_roots_at_alpha_0_and_180_together_use_the_rotated_chart():
    """F1(., t_i) with both a root a = 0 and a root a = infinity (its leading and constant
    coefficients vanish): neither chart a nor 1/a keeps its degree; the chart rotated by 90
    degrees does, and the common root a = 3 (alpha = 2 atan 3) is found there."""
    import math
    a, t, h, r = SLICE.gens()
    F = t * a**3 + a * (a - 3) + t       # at t = 0: roots 0, 3 and infinity
    E = a**2 + a - 12 + t                 # at t = 0: roots 3 and -4
    with working_digits(40):
        res = backsubstitute(F, E, [flint.arb(0)], flint.arb(1), flint.arb(1), 40)
    (c,) = res.couples
    assert c.chart == "a+90"
    assert abs(float(c.alpha.mid()) - 2 * math.atan(3)) < 1e-12
    assert sum(1 for x in res.candidates if x.verdict == "E1 != 0") == 2


def test_couple_at_theta1_180_uses_the_chart_1_over_t():
    a, t, h, r = SLICE.gens()
    F = (a - 1) * t + (a - 3)
    E = (a - 1) * t**2 + a + 7
    with working_digits(40):
        res = backsubstitute(F, E, [None], flint.arb(1), flint.arb(1), 40)
    (c,) = res.couples
    assert abs(float(c.a.real.mid()) - 1.0) < 1e-30 and c.chart == "a"
