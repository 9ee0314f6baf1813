"""Exact polynomials: the normal form is the unique primitive associate, factors are stripped
as often as they divide, degrees and coefficients in a variable agree with the terms, the text
form reads back to the same polynomial, and the chart at infinity is ``var^d p(1/var)`` (checked
by exact evaluation at rationals)."""
import math
from fractions import Fraction

import flint
import pytest

from rpr3alg.core.polys import (DK, KERNEL_FORMAL_DEGREES, KERNEL_TRIG_DEGREES, SLICE,
                                VARIABLE_MEANING, degree, degrees, fmpq, from_text, normalize,
                                reverse_in, strip_factor, to_text, univariate)

a, t, h, r = SLICE.gens()
Q = flint.fmpq


def _samples():
    """Polynomials of the slice ring: signs, rational and unit coefficients, a constant."""
    return [
        -6 * a * t + 4 * h,
        Q(3, 4) * a ** 2 * t - h + 5,
        -a,
        a ** 5 * t ** 3 * h * r ** 2 - Q(7, 3) * t ** 8 + Q(-1, 9),
        (1 + a ** 2) ** 3 * (t - 1) * (2 * r - Q(1, 2)),
        SLICE.from_dict({(0, 0, 0, 0): Q(-5, 2)}),
        Q(10 ** 40 + 1, 3) * h ** 2 * r - Q(1, 10 ** 30) * a,
    ]


def _point(*xs) -> list:
    return [Q(x.numerator, x.denominator) for x in map(Fraction, xs)]


def test_fmpq_is_exact():
    assert fmpq(Fraction(-749, 50)) == Q(-749, 50)
    assert fmpq(17) == Q(17) and fmpq(Fraction(10 ** 40 + 1, 3)) == Q(10 ** 40 + 1, 3)


def test_variable_meanings_cover_both_rings():
    assert SLICE.names() == ("a", "t", "h", "r") and DK.names() == ("a", "h", "R1", "R2", "R3")
    assert set(VARIABLE_MEANING) == set(SLICE.names()) | set(DK.names())


# --- normal form ----------------------------------------------------------------------------------

@pytest.mark.parametrize("p", _samples())
def test_normalize_is_the_primitive_associate_with_positive_leading_term(p):
    n = normalize(p)
    coeffs = n.coeffs()
    assert all(c.q == 1 for c in coeffs)                      # integer coefficients
    assert math.gcd(*(int(c.p) for c in coeffs)) == 1         # coprime
    assert coeffs[0] > 0                                      # leading term positive
    ratio = n.coeffs()[0] / p.coeffs()[0]
    assert n == p * ratio                                     # an associate of p


@pytest.mark.parametrize("p", _samples())
@pytest.mark.parametrize("c", [Q(-1), Q(3, 7), Q(-10 ** 20, 3)])
def test_normalize_is_unique_among_associates(p, c):
    assert normalize(p * c) == normalize(p) == normalize(normalize(p))


def test_normalize_of_zero():
    assert normalize(SLICE.from_dict({})).is_zero()


def test_normalize_docstring_example():
    assert normalize(-6 * a * t + 4 * h) == 3 * a * t - 2 * h


# --- factors -------------------------------------------------------------------------------------------

@pytest.mark.parametrize("k", [0, 1, 2, 5])
def test_strip_factor_counts_the_multiplicity(k):
    f = 1 + a ** 2
    rest = (t - 1) * (a + 3 * h)
    q, n = strip_factor(f ** k * rest, f)
    assert (q, n) == (rest, k)
    assert q * f ** n == f ** k * rest


def test_strip_factor_keeps_what_it_does_not_divide():
    p = a ** 2 + 2 * t
    assert strip_factor(p, 1 + t ** 2) == (p, 0)
    zero = SLICE.from_dict({})
    q, n = strip_factor(zero, a)
    assert q.is_zero() and n == 0


def test_strip_factor_of_a_power_of_f_leaves_a_constant():
    q, n = strip_factor(3 * (t - h) ** 4, t - h)
    assert (q, n) == (SLICE.from_dict({(0, 0, 0, 0): 3}), 4)


# --- degrees and coefficients ---------------------------------------------------------------------

@pytest.mark.parametrize("p", _samples())
def test_degrees_are_the_largest_exponents_of_the_terms(p):
    names = SLICE.names()
    expected = {n: max(int(e[i]) for e, _ in p.terms()) for i, n in enumerate(names)}
    assert degrees(p) == expected
    assert all(degree(p, n) == expected[n] for n in names)


def test_degrees_of_zero_are_minus_one():
    zero = DK.from_dict({})
    assert degrees(zero) == {n: -1 for n in DK.names()} and degree(zero, "R2") == -1


@pytest.mark.parametrize("p", _samples())
@pytest.mark.parametrize("var", ["a", "t", "r"])
def test_univariate_coefficients_rebuild_the_polynomial(p, var):
    cs = univariate(p, var)
    x = SLICE.gens()[SLICE.variable_to_index(var)]
    assert len(cs) == degree(p, var) + 1
    assert all(c.is_zero() or degree(c, var) == 0 for c in cs)
    assert cs[-1] != 0
    rebuilt = SLICE.from_dict({})
    for k, c in enumerate(cs):
        rebuilt += c * x ** k
    assert rebuilt == p


def test_univariate_keeps_zero_coefficients_in_place():
    cs = univariate(a ** 3 * h + 2, "a")
    assert [c == 0 for c in cs] == [False, True, True, False]
    assert cs[0] == 2 and cs[3] == h


# --- text form -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("p", _samples())
def test_text_reads_back_to_the_same_polynomial(p):
    text = to_text(p)
    assert from_text(text, SLICE) == p
    lines = text.split("\n")
    assert len(lines) == len(p)                               # one term per line
    for line, (_, c) in zip(lines, p.terms()):                # in flint's term order
        assert line[:2] == ("- " if c < 0 else "+ ") and line[2].isdigit()
        assert Fraction(line[2:].split("*")[0]) == abs(Fraction(int(c.p), int(c.q)))


def test_text_writes_unit_coefficients():
    assert to_text(Q(3, 4) * a ** 2 * t - h + 5) == "+ 3/4*a^2*t\n- 1*h\n+ 5"
    assert to_text(-a) == "- 1*a"


def test_text_of_the_dk_ring_and_of_zero():
    A, H, R1, R2, R3 = DK.gens()
    p = R1 - 2 * R2 * A ** 6 + H * R3
    assert from_text(to_text(p), DK) == p
    assert "+ 1*R1" in to_text(p).split("\n") or "- 1*R1" in to_text(p).split("\n")
    assert to_text(SLICE.from_dict({})) == "0" and from_text("0", SLICE).is_zero()


def test_text_is_the_same_whatever_the_order_the_polynomial_was_built_in():
    p1 = a * t + h ** 2 - 3 * r
    p2 = -3 * r + h ** 2 + t * a
    assert to_text(p1) == to_text(p2)


def test_from_text_skips_comments_and_blank_lines_and_reads_flint_form():
    p = Q(3, 4) * a ** 2 * t - h + 5
    assert from_text("# Q of the slice\n\n" + to_text(p) + "\n", SLICE) == p
    assert from_text(str(p), SLICE) == p


# --- the chart at infinity --------------------------------------------------------------------------

@pytest.mark.parametrize("p", _samples()[:5])
@pytest.mark.parametrize("var,i", [("a", 0), ("t", 1)])
def test_reverse_in_is_var_to_the_degree_times_p_of_one_over_var(p, var, i):
    d = degree(p, var)
    rev = reverse_in(p, var)
    for pt in ([Fraction(2, 3), Fraction(-5, 7), Fraction(3), Fraction(1, 2)],
               [Fraction(-9, 4), Fraction(11, 5), Fraction(-1, 3), Fraction(7)]):
        inv = list(pt)
        inv[i] = 1 / pt[i]
        assert rev(*_point(*pt)) == Q(pt[i].numerator, pt[i].denominator) ** d * p(*_point(*inv))


def test_reverse_in_with_a_formal_degree():
    p = a ** 2 * t + 3 * t ** 2
    assert reverse_in(p, "t") == a ** 2 * t + 3
    assert reverse_in(p, "t", 4) == a ** 2 * t ** 3 + 3 * t ** 2
    # twice: p again when p does not vanish at var = 0 (nor the formal degree exceed it)
    q = 1 + a * t - 2 * t ** 3
    assert reverse_in(reverse_in(q, "t"), "t") == q


def test_kernel_formal_degrees_are_those_of_the_kernel_polynomials(paper):
    """Twice the trigonometric degree, and reached for the paper's geometry (its coefficient,
    the polynomial on the circle at infinity, does not vanish)."""
    from rpr3alg.steps.derive import kernel_condition
    assert KERNEL_FORMAL_DEGREES == {n: 2 * d for n, d in KERNEL_TRIG_DEGREES.items()}
    for name, (p, _) in kernel_condition(paper).items():
        assert degree(p, "a") == degree(p, "t") == KERNEL_FORMAL_DEGREES[name], name
