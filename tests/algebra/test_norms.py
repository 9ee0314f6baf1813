"""Polynomials over ``Q(h)``, ``h^2 = h2``: the split ``p = e + h o``, the norm whose real
roots include those of ``p`` at the real ``h``, and the certified real roots of a norm,
checked against roots known by construction."""
from fractions import Fraction
import math

import flint
import pytest

from rpr3alg.algebra.norms import (int_poly, leading_coefficient, norm_at_h, norm_real_roots,
                                   rational_sqrt, split_in_root)

CTX = flint.fmpq_mpoly_ctx.get(("h", "r"), "lex")
H, R = CTX.gens()


@pytest.mark.parametrize("x, root", [(Fraction(9, 4), Fraction(3, 2)), (Fraction(0), Fraction(0)),
                                     (Fraction(2), None), (Fraction(8, 9), None),
                                     (Fraction(10**40 + 2 * 10**20 + 1), Fraction(10**20 + 1))])
def test_rational_sqrt(x, root):
    assert rational_sqrt(x) == root


def test_split_in_root_reduces_h_squared():
    # p = 3 h^3 r + h^2 + r/2 = (h2 + r/2) + h (3 h2 r), scaled to integers
    p = 3 * H**3 * R + H**2 + R / 2
    e, o = split_in_root(p, Fraction(5, 3), keep=("r",))
    # e = 5/3 + r/2, o = 5 r: common denominator 6
    assert e == {(0,): 10, (1,): 3} and o == {(1,): 30}


@pytest.mark.parametrize("h2", [Fraction(2), Fraction(7, 3), Fraction(1, 5)])
def test_the_norm_vanishes_at_every_real_root_of_p(h2):
    """``p(r) = (r - 1)(r^2 - h)`` at ``h = sqrt(h2)``: its real roots 1 and ``+-h^(1/2)`` are
    roots of the norm; so are those of the conjugate (``r^2 = -h`` has none)."""
    p = (R - 1) * (R**2 - H)
    N = norm_at_h(p, h2, "r")
    hf = math.sqrt(h2)
    for root in (1.0, hf ** 0.5, -hf ** 0.5):
        value = sum(float(c) * root ** k for k, c in enumerate(N.coeffs()))
        scale = sum(abs(float(c)) * abs(root) ** k for k, c in enumerate(N.coeffs()))
        assert abs(value) <= 1e-12 * scale
    assert N.degree() == 6


def test_the_norm_at_a_rational_h_is_p_itself():
    assert norm_at_h(R**2 - H, Fraction(9), "r") == flint.fmpz_poly([-3, 0, 1])
    assert norm_at_h(R * H - 2 * R, Fraction(4), "r") is None      # p = 0 at h = 2


def test_leading_coefficient_and_int_poly():
    p = 3 * H * R**2 + R**2 - H * R + 7
    assert leading_coefficient(p, "r") == 3 * H * R**2 + R**2
    assert int_poly({0: 1, 3: -2}) == flint.fmpz_poly([1, 0, 0, -2])


def test_norm_real_roots_with_and_without_the_conjugate():
    """``A + h B = r - h`` with ``h = sqrt 2``: the norm ``r^2 - 2`` has the roots ``+-sqrt 2``;
    only ``+sqrt 2`` is a root of ``r - h`` at the positive ``h``."""
    A, B = flint.fmpz_poly([0, 1]), flint.fmpz_poly([-1])
    both = norm_real_roots(A, B, Fraction(2), Fraction(-5), Fraction(5))
    assert len(both) == 2 and both[0].overlaps(-flint.arb(2).sqrt()) \
        and both[1].overlaps(flint.arb(2).sqrt())
    plus = norm_real_roots(A, B, Fraction(2), Fraction(-5), Fraction(5), conjugate=False)
    assert len(plus) == 1 and plus[0].overlaps(flint.arb(2).sqrt())
    assert norm_real_roots(A, B, Fraction(2), Fraction(2), Fraction(5)) == []
