"""Steps 5'-6': back-substitution for alpha and the E1 test."""
import random

import flint
import pytest
import sympy as sp

from rpr3alg.steps.backsub import backsubstitute, first_subresultant
from rpr3alg.core.balls import evaluate, working_digits
from rpr3alg.core.errors import CertificationError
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


# --- roots the balls cannot decide at any precision ----------------------------

def _exact(Q, h2, rho1=1):
    from fractions import Fraction
    from rpr3alg.steps.backsub import ExactSlice
    return ExactSlice(Q, Fraction(h2), Fraction(rho1))


def test_two_common_roots_over_a_quadratic_theta1_are_decided_exactly():
    """E1 vanishes at two roots of F1 over t = sqrt(2) (a root of Q = t^2 - 2): no precision
    isolates one; the gcd over Q(sqrt 2) has degree 2 and both are couples."""
    import math
    a, t, h, r = SLICE.gens()
    F = (a - t) * (a + 1) * (a - 5)
    E = (a - t) * (a + 1) * (a + 7) + (t**2 - 2) * a
    with working_digits(40):
        rt = flint.arb(2).sqrt()
        with pytest.raises(CertificationError, match="2 roots of F1"):
            backsubstitute(F, E, [rt], flint.arb(1), flint.arb(1), 40)
        res = backsubstitute(F, E, [rt], flint.arb(1), flint.arb(1), 40, _exact(t**2 - 2, 1))
    assert sorted(float(c.a.real.mid()) for c in res.couples) == pytest.approx([-1, math.sqrt(2)])
    assert {c.technique for c in res.candidates} == {"exact gcd"}
    (other,) = [c for c in res.candidates if c.verdict != "couple"]
    assert abs(float(other.a.real.mid()) - 5) < 1e-30


def test_the_exact_test_places_an_irrational_h_in_the_field_of_theta1():
    """h = sqrt(2) irrational, Q = t - h: theta1's field Q[t]/(t^2 - 2) (the norm) holds h as
    t; F1 and E1 then share the roots a = h and a = 3 over it, a = -7 of E1 alone is no root
    of F1, and a = 1 of F1 no root of E1 (the exact gcd excludes it)."""
    a, t, h, r = SLICE.gens()
    F = (a - h) * (a - 3) * (a - 1)
    E = (a - t) * (a - 3) * (a + 7)
    with working_digits(40):
        res = backsubstitute(F, E, [flint.arb(2).sqrt()], flint.arb(2).sqrt(), flint.arb(1), 40,
                             _exact(t - h, 2))
    assert sorted(float(c.a.real.mid()) for c in res.couples) == pytest.approx([2 ** 0.5, 3])


def test_paper_route_at_a_critical_point_of_rho3_squared(tmp_path):
    """At rho1 = 609 of this design, E1 vanishes over the root theta1 = 53.13 degrees
    of Q at alpha = 0 (the cusp) and at alpha = 180 degrees (a critical point of rho3^2, no
    cusp): "2 roots of F1 have an E1 enclosure containing 0" at 90, 300 and 1000 digits. The
    root is decided exactly (couples.csv: method "exact gcd"), step 7 rejects the second
    couple (a double direct-kinematic solution), and the six cusps are the kernel route's,
    each a triple root of the sextic by mpmath."""
    import json
    import pandas as pd
    from rpr3alg.core.geometry import Geometry
    from rpr3alg.steps.pipeline import analyse_slice
    from ..helpers import CRITICAL_RHO3, sextic_roots_near, slice_stages
    g = Geometry.from_text("critical_rho3", CRITICAL_RHO3)
    out = slice_stages(tmp_path, g, "609", "paper")
    couples = pd.read_csv(out["sidecar"].parent / "couples.csv")
    exact = couples[couples["method"] == "exact gcd"]
    assert len(exact) == 4 and (exact["verdict"] == "couple").sum() == 2
    assert json.loads((out["sidecar"].parent / "couples.json").read_text()
                      )["summary"]["decided_exactly"] == [int(exact["root"].iloc[0])]
    rejected = pd.read_csv(out["rejected"])
    assert ((rejected["stage"] == "cusps")
            & rejected["reason"].str.startswith("2 direct-kinematic")).sum() == 1
    cusps = pd.read_csv(out["cusps"])
    kernel = analyse_slice(g, "609", "kernel", 90).cusps
    assert len(cusps) == len(kernel) == 6
    with working_digits(30):
        for c, k in zip(cusps.itertuples(), kernel):
            assert flint.arb(c.rho2_ball).overlaps(k.rho2)
            assert flint.arb(c.rho3_ball).overlaps(k.rho3)
            assert sextic_roots_near(g, "609", c.alpha_ball, c.rho2_ball, c.rho3_ball) == 3


def test_kernel_route_at_a_cusp_at_theta1_alpha_0():
    """At rho1 = 77 of this design a cusp sits exactly at (theta1, alpha) = (0, 0),
    and J = K = 0 has a second point over theta1 = 0 (alpha = 180 degrees): the kernel route
    was "undecided up to 240 digits". Decided exactly, it gives the paper route's six cusps,
    one at (0, 0), each a triple root of the sextic by mpmath."""
    from rpr3alg.core.geometry import Geometry
    from rpr3alg.steps.pipeline import analyse_slice
    from ..helpers import CUSP_AT_ORIGIN, sextic_roots_near
    g = Geometry.from_text("cusp_at_origin", CUSP_AT_ORIGIN)
    kernel = analyse_slice(g, "77", "kernel", 30)
    paper = analyse_slice(g, "77", "paper", 30).cusps
    assert "exact gcd" in {c.technique for c in kernel.backsub.candidates}
    assert len(kernel.cusps) == len(paper) == 6
    with working_digits(30):
        assert sum(1 for c in kernel.cusps if c.alpha_deg.contains(0)
                   and c.theta1_deg.contains(0)) == 1
        for c, p in zip(kernel.cusps, paper):
            assert c.rho2.overlaps(p.rho2) and c.rho3.overlaps(p.rho3)
            assert sextic_roots_near(g, "77", c.alpha_deg.str(30), c.rho2.str(30),
                                     c.rho3.str(30)) == 3


def test_backsub_raises_its_precision_by_itself(tmp_path, paper):
    """At rho1 = 23.596634930375, two roots alpha of J over one root of Q lie too
    close to separate at 90 digits and the first subresultant does not decide either; the
    backsub stage tries 300 digits by itself (the roots of Q computed again) and records it."""
    import json
    import pandas as pd
    from ..helpers import sextic_roots_near, slice_stages
    out = slice_stages(tmp_path, paper, "23.596634930375", "kernel")
    side = json.loads((out["sidecar"].parent / "couples.json").read_text())
    assert side["summary"]["digits_tried"] == [90, 300] and side["summary"]["couples"] == 6
    cusps = pd.read_csv(out["cusps"])
    assert len(cusps) == 6
    for c in cusps.itertuples():
        assert sextic_roots_near(paper, "23.596634930375", c.alpha_ball, c.rho2_ball,
                                 c.rho3_ball) == 3
