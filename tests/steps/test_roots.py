"""Certified real roots of Q at the exact altitude h."""
from fractions import Fraction

import flint
import mpmath
import pytest

from rpr3alg.core.polys import SLICE
from rpr3alg.steps.roots import real_roots_of_Q, split_in_h


def _mpmath_real_roots(Q, h2, dps=60):
    """Second route: mpmath's polyroots of Q(t, sqrt(h2)) at high precision."""
    mpmath.mp.dps = dps
    h = mpmath.sqrt(mpmath.mpf(h2.numerator) / h2.denominator)
    n = Q.degrees()[1]
    coeffs = [mpmath.mpf(0)] * (n + 1)
    for exps, c in Q.terms():
        ea, et, eh, er = (int(e) for e in exps)
        coeffs[et] += mpmath.mpf(int(c.p)) / int(c.q) * h ** eh
    roots = mpmath.polyroots(list(reversed(coeffs)), maxsteps=500, extraprec=400)
    return sorted(float(z.real) for z in roots if abs(z.imag) < mpmath.mpf(10) ** (-30))


@pytest.mark.parametrize("rho1,count", [("0.05", 0), ("2", 2), ("2.8", 4), ("14.98", 6),
                                        ("27", 8), ("31", 4)])
def test_real_root_counts_and_values(analysed, paper, rho1, count):
    res = analysed(paper, rho1, "kernel")
    roots = res.roots
    assert len(roots) == count
    ours = sorted(float(r.t.mid()) for r in roots)
    theirs = _mpmath_real_roots(res.Q, paper.h2)
    assert len(theirs) == count
    assert all(abs(x - y) < 1e-20 * max(1, abs(y)) for x, y in zip(ours, theirs))


def test_roots_are_refined_to_the_precision(analysed, paper):
    for r in analysed(paper, "14.98").roots:
        assert r.t.rad() < flint.arb(10) ** -90


def test_split_in_h_is_exact():
    a, t, h, r = SLICE.gens()
    Q = t**2 * h**3 + 2 * t * h**2 - h + 5
    e, o = split_in_h(Q, Fraction(4))
    # h = 2: Q = 8 t^2 + 8 t + 3; e = 2*4 t + 5, o = 4 t^2 - 1
    assert e == flint.fmpq_poly([5, 8]) and o == flint.fmpq_poly([-1, 0, 4])


def test_rational_h_and_root_at_infinity():
    """h rational (h2 a square) is handled exactly; a degree drop at the given h is a root at
    t = infinity (theta1 = 180 degrees)."""
    a, t, h, r = SLICE.gens()
    Q = (h - 3) * t**3 + (t - 1) * (t + 2)  # at h = 3 the degree drops from 3 to 2
    roots = real_roots_of_Q(Q, Fraction(9), 30)
    assert [r.t is None for r in roots].count(True) == 1
    finite = sorted(float(r.t.mid()) for r in roots if r.t is not None)
    assert finite == [-2.0, 1.0]
    assert float(roots[-1].theta1_deg.mid()) == 180.0


def test_roots_for_both_signs_of_h():
    """Roots common to Qe and Qo are roots for +h and -h alike; other roots of the norm belong
    to one sign only."""
    a, t, h, r = SLICE.gens()
    Q = (t - 1) * (t + h)            # h = sqrt(2): roots 1 and -sqrt(2)
    roots = real_roots_of_Q(Q, Fraction(2), 40)
    vals = sorted(float(x.t.mid()) for x in roots)
    assert vals == pytest.approx([-2 ** 0.5, 1.0], abs=1e-15)
