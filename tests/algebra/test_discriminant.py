"""The multi-modular discriminant over ``Q(h)``: exact (a second route, python-flint's own
resultant reduced modulo ``h^2 = h2``), within its bounds, the same by the Fourier and the
bivariate routes, and in ``rho1^2`` the resultant divided by the leading coefficient."""
from fractions import Fraction

import pytest


def test_multimodular_discriminant_is_exact_and_within_its_bound():
    """On a small Q(t, h, rho1) with h^2 = 7/4: the multi-modular A + h B against the exact
    resultant Res_t(Q, dQ/dt) by python-flint, reduced modulo h^2 = h2 (a second route); the
    Hadamard bound holds for the exact coefficients."""

    from rpr3alg.algebra.discriminant import discriminant_parts, resultant_bound
    from rpr3alg.algebra.norms import split_in_root as _split_in_h
    from rpr3alg.core.polys import SLICE
    a, t, h, r = SLICE.gens()
    Q = (3 * t**4 * h - 5 * t**3 * r**2 + t**2 * (h * r - 7) + 11 * t * h**2 * r
         - 2 * r**3 + h + 13)
    h2 = Fraction(7, 4)
    A, B, primes = discriminant_parts(Q, h2)
    e, o = _split_in_h(Q, h2, ("t", "r"))
    P = SLICE.from_dict({(0, kt, 0, kr): c for (kt, kr), c in e.items()}) + h * SLICE.from_dict(
        {(0, kt, 0, kr): c for (kt, kr), c in o.items()})
    R = P.resultant(P.derivative("t"), "t")
    assert max(abs(int(c)) for c in R.coeffs()) <= resultant_bound(e, o)
    K = (2 * 4 - 1) // 2
    exact_a = {}
    exact_b = {}
    for (_, _, kh, kr), c in ((tuple(int(x) for x in ex), c) for ex, c in R.terms()):
        tgt = exact_a if kh % 2 == 0 else exact_b
        tgt[kr] = tgt.get(kr, 0) + Fraction(int(c.p), int(c.q)) * h2 ** (kh // 2) * 4 ** K
    assert [exact_a.get(k, 0) for k in range(A.degree() + 1)] == [int(c) for c in A.coeffs()]
    assert [exact_b.get(k, 0) for k in range(B.degree() + 1)] == [int(c) for c in B.coeffs()]
    assert primes >= 1


# the paper's (2 minutes) and the random designs of the larger degrees with -m slow
@pytest.mark.parametrize("case", [pytest.param("paper", marks=pytest.mark.slow), "flat",
                                  "rational h", pytest.param(4, marks=pytest.mark.slow),
                                  pytest.param(11, marks=pytest.mark.slow)])
def test_fourier_discriminant_equals_the_bivariate_route(paper, second, case):
    """The discriminant by univariate resultants at roots of unity (and one inverse
    Fourier transform per prime) gives exactly the polynomials of the bivariate route, on the
    paper's Q(t, h, rho1), the flat second manipulator (h = 0), a rational altitude and random
    geometries."""
    from rpr3alg.algebra.discriminant import discriminant_parts, discriminant_parts_bivariate
    from rpr3alg.core.geometry import Geometry
    from rpr3alg.studies.sampling import random_case
    from rpr3alg.sweeps.sweep import symbolic_factors
    if case == "paper":
        g = paper
    elif case == "flat":
        g = second
    elif case == "rational h":          # a 3-4-5 platform: h = 12/5
        g = Geometry.from_text("right", {"A2x": "7", "A3x": "1", "A3y": "6", "d1": "5",
                                         "d2": "4", "d3": "3"})
        assert g.h2 == Fraction(144, 25)
    else:
        g = random_case(case)[0]
    Q = symbolic_factors(g)[0]
    new, old = discriminant_parts(Q, g.h2), discriminant_parts_bivariate(Q, g.h2)
    assert new[0] == old[0] and new[1] == old[1]
    assert new[0].degree() > 0


def test_fourier_discriminant_skips_a_prime_where_the_leading_coefficient_vanishes():
    """A leading coefficient in t that vanishes at a root of unity modulo some prime: those
    primes are skipped, the result is still the reference's."""
    from rpr3alg.algebra.discriminant import discriminant_parts, discriminant_parts_bivariate
    from rpr3alg.core.polys import SLICE
    a, t, h, r = SLICE.gens()
    Q = (r - 1) * t**3 + h * r * t**2 - 3 * t + r**2 + 2 * h     # lc(1) = 0 at every prime
    h2 = Fraction(2)
    assert discriminant_parts(Q, h2)[:2] == discriminant_parts_bivariate(Q, h2)[:2]


def _in_square(F):
    """``F(x^2)`` for an integer polynomial ``F``."""
    import flint
    out = [0] * (2 * len(F.coeffs()))
    out[::2] = F.coeffs()
    return flint.fmpz_poly(out)


# the paper's (its critical values, tests/sweeps/test_critical.py, take this route by default)
# and the larger designs with -m slow
@pytest.mark.parametrize("case", [pytest.param("paper", marks=pytest.mark.slow),
                                  pytest.param("flat", marks=pytest.mark.slow),
                                  "rational h", pytest.param(4, marks=pytest.mark.slow)])
def test_discriminant_in_rho1_squared_times_the_leading_coefficient_is_the_resultant(
        paper, second, case):
    """The discriminant of Q in t is even in rho1 (Q is symmetric under t -> -1/t,
    rho1 -> -rho1): the half-size route's ``lc (A(rho1^2) + h B(rho1^2))`` is, up to a positive
    rational, exactly the resultant Res_t(Q, dQ/dt) of the bivariate reference route, modulo
    h^2 = h2, on the paper's manipulator, the flat one, a rational altitude and a random one."""
    import flint
    from rpr3alg.algebra.discriminant import discriminant_in_square, discriminant_parts_bivariate
    from rpr3alg.algebra.norms import int_poly, leading_coefficient, split_in_root
    from rpr3alg.core.geometry import Geometry
    from rpr3alg.studies.sampling import random_case
    from rpr3alg.sweeps.sweep import symbolic_factors
    g = {"paper": paper, "flat": second,
         "rational h": Geometry.from_text("right", {"A2x": "7", "A3x": "1", "A3y": "6",
                                                    "d1": "5", "d2": "4", "d3": "3"})
         }.get(case) or random_case(case)[0]
    Q = symbolic_factors(g)[0]
    A, B, _ = discriminant_parts_bivariate(Q, g.h2)
    A0, B0, primes = discriminant_in_square(Q, g.h2)
    assert primes >= 1 and A0.degree() > 0
    le, lo = (int_poly({k[0]: v for k, v in part.items()})
              for part in split_in_root(leading_coefficient(Q, "t"), g.h2, ("r",)))
    h2 = flint.fmpq(g.h2.numerator, g.h2.denominator)
    qa, qb = (flint.fmpq_poly(_in_square(F)) for F in (A0, B0))
    PA = flint.fmpq_poly(le) * qa + h2 * flint.fmpq_poly(lo) * qb
    PB = flint.fmpq_poly(le) * qb + flint.fmpq_poly(lo) * qa
    ratio = flint.fmpq(A.coeffs()[-1]) / PA.coeffs()[-1]
    assert ratio > 0
    assert PA * ratio == flint.fmpq_poly(A)
    if g.h2:                             # at h = 0 both routes set B = 0
        assert PB * ratio == flint.fmpq_poly(B)


def test_discriminant_quotient_bound_and_the_symmetry_check():
    """A small symmetric polynomial (t^n P(-1/t, -x) = P): the quotient Res / lc by the half-size
    route against python-flint's exact resultant divided by the leading coefficient, within
    its Hadamard bound; an asymmetric one is refused (None), not computed wrong."""
    from rpr3alg.algebra.discriminant import (discriminant_in_square, quotient_bound,
                                              reversal_symmetric)
    from rpr3alg.algebra.norms import split_in_root
    from rpr3alg.core.polys import SLICE
    a, t, h, r = SLICE.gens()
    # degree 4 in t; coefficient c_{k,j} = (-1)^(k+j) c_{4-k,j}
    Q = (3 * t**4 + (2 * h + r) * t**3 + 5 * r**2 * t**2 + (r - 2 * h) * t + 3
         + (h * r + 7 * r**3) * (t**4 - 1))
    e, o = split_in_root(Q, Fraction(5, 9), ("t", "r"))
    assert reversal_symmetric(e, o, 4)
    A0, B0, _ = discriminant_in_square(Q, Fraction(5, 9))
    R = Q.resultant(Q.derivative("t"), "t")
    quotient, rem = divmod(R, 3 + h * r + 7 * r**3)
    assert rem == 0
    # reduce modulo h^2 = 5/9: A0(r^2) + h B0(r^2) proportional to it
    ev, od = {}, {}
    for ex, c in quotient.terms():
        kh, kr = int(ex[2]), int(ex[3])
        tgt = ev if kh % 2 == 0 else od
        tgt[kr] = tgt.get(kr, 0) + Fraction(int(c.p), int(c.q)) * Fraction(5, 9) ** (kh // 2)
    assert all(k % 2 == 0 for k in list(ev) + list(od))       # even in r
    top = max(ev)
    ratio = Fraction(int(A0.coeffs()[-1])) / ev[top]
    assert ratio > 0 and A0.degree() == top // 2
    assert [ev.get(2 * k, 0) * ratio for k in range(A0.degree() + 1)] == \
        [int(c) for c in A0.coeffs()]
    assert [od.get(2 * k, 0) * ratio for k in range(B0.degree() + 1)] == \
        [int(c) for c in B0.coeffs()]
    # the bound holds for the quotient of c P (e + h o, integers) before h is reduced
    P = SLICE.from_dict({(0, kt, 0, kr): c for (kt, kr), c in e.items()}) + h * SLICE.from_dict(
        {(0, kt, 0, kr): c for (kt, kr), c in o.items()})
    lc = SLICE.from_dict({(0, 0, int(ex[2]), int(ex[3])): c for ex, c in P.terms()
                          if int(ex[1]) == 4})
    q, rem = divmod(P.resultant(P.derivative("t"), "t"), lc)
    assert rem == 0 and max(abs(int(c)) for c in q.coeffs()) <= quotient_bound(e, o)
    assert discriminant_in_square(Q + t, Fraction(5, 9)) is None
