"""Step 4: the resultant eliminating tan(alpha/2)."""
from fractions import Fraction

import flint
import pytest

from rpr3alg.errors import DegenerateError
from rpr3alg.polys import SLICE, degrees
from rpr3alg.resultant import at_slice, resultant


def test_paper_resultant_degrees(analysed, paper):
    R = analysed(paper, "14.98").resultant
    assert degrees(R)["t"] == 96      # the paper's "polynomial of degree 96"
    assert degrees(R)["h"] == 36      # ALGORITHM.md (verified figure)
    assert degrees(R)["a"] == 0


def test_kernel_resultant_degree(analysed, paper):
    assert degrees(analysed(paper, "14.98", "kernel").resultant)["t"] == 46


def test_resultant_vanishes_at_common_roots(paper_derived):
    """Res_a(F1, E1)(t) = 0 wherever F1 and E1 share a root a: checked through the Sylvester
    property at a sampled t, a second route (sympy's resultant of the specialised univariate
    polynomials)."""
    import sympy as sp
    rho1 = Fraction("14.98")
    f = at_slice(paper_derived.F1, rho1)
    g = at_slice(paper_derived.J, rho1)
    k = at_slice(paper_derived.K, rho1)
    R = resultant(g, k, rho1)
    t0, h0 = flint.fmpq(3, 7), flint.fmpq(5, 2)
    a = sp.Symbol("a")

    def uni(p):
        q = p.subs({"t": t0, "h": h0})
        return sp.Poly(sum(sp.Rational(int(c.p), int(c.q)) * a ** int(e[0]) for e, c in q.terms()), a)

    expected = sp.resultant(uni(g), uni(k), a)
    got = R.subs({"t": t0, "h": h0})
    assert got.is_constant()
    assert sp.Rational(str(got.coeffs()[0])) == expected


def test_identically_vanishing_resultant_is_reported():
    a, t, h, r = SLICE.gens()
    f = (a - t) * (a + h)
    with pytest.raises(DegenerateError, match="vanishes identically"):
        resultant(f, f * (a + 1), Fraction(1))
