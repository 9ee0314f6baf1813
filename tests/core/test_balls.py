"""Ball arithmetic: every function checked against an independent value. The text form reads
back to a ball containing the one written (arb and acb, several precisions); midpoints and
exact rationals against Fractions; the Newton refinement against mpmath and the exact square;
evaluation and specialisation against flint's exact substitution; the charts of a tan-half
parameter against the angles they stand for (math.atan, math.tan)."""
import math
from fractions import Fraction

import flint
import mpmath
import pytest

from rpr3alg.core.balls import (BivariateBalls, arb_q, ball_from_text, ball_text, bits_for_digits,
                                chart_angle, choose_chart, display, evaluate, exact_point,
                                h_ball, half_angle_to_degrees, is_real_root, padded, radius,
                                refine_real_root, reversed_poly, rotated_poly, specialize,
                                squarefree_part, to_degrees, working_digits)
from rpr3alg.core.polys import SLICE


def _q(x) -> flint.fmpq:
    x = Fraction(x)
    return flint.fmpq(x.numerator, x.denominator)


def _fraction(q) -> Fraction:
    """An int, Fraction or fmpq as a Fraction."""
    if isinstance(q, flint.fmpq):
        return Fraction(int(q.p), int(q.q))
    return Fraction(q)


def _ends(x: flint.arb) -> tuple[Fraction, Fraction]:
    """The exact end points of a ball, as Fractions."""
    return exact_point(x.lower()), exact_point(x.upper())


def _angle_close(x: float, y: float, tol: float = 1e-6) -> bool:
    """Two angles in degrees equal modulo 360."""
    d = (x - y) % 360
    return min(d, 360 - d) < tol


def _complex_eval(p, values) -> tuple[Fraction, Fraction]:
    """``p`` at Gaussian rationals ``values`` (pairs of Fractions), exactly, term by term."""
    def mul(u, v):
        return u[0] * v[0] - u[1] * v[1], u[0] * v[1] + u[1] * v[0]
    total = (Fraction(0), Fraction(0))
    for exps, c in p.terms():
        term = (Fraction(int(c.p), int(c.q)), Fraction(0))
        for v, e in zip(values, exps):
            for _ in range(int(e)):
                term = mul(term, v)
        total = (total[0] + term[0], total[1] + term[1])
    return total


# --- precision and the text form -----------------------------------------------------------------

@pytest.mark.parametrize("digits", [20, 90, 500])
def test_working_digits_sets_and_restores_the_precision(digits):
    old = flint.ctx.prec
    with working_digits(digits) as prec:
        assert flint.ctx.prec == prec == bits_for_digits(digits)
        assert prec >= digits * math.log2(10)
        # the working precision resolves the requested digits: 1 + 10^-digits is not 1
        assert flint.arb(1) + flint.arb(10) ** (-digits) != flint.arb(1)
    assert flint.ctx.prec == old


def test_working_digits_restores_the_precision_after_an_error():
    old = flint.ctx.prec
    with pytest.raises(RuntimeError):
        with working_digits(300):
            raise RuntimeError("inside")
    assert flint.ctx.prec == old


def _samples():
    return [flint.arb(2).sqrt(), -flint.arb.pi() / 7, flint.arb(1).exp() * flint.arb(10) ** 300,
            flint.arb(10) ** -300 / 3, flint.arb(3) / 8, flint.arb(0)]


@pytest.mark.parametrize("digits", [20, 90, 500])
def test_real_ball_text_reads_back_to_a_ball_containing_it(digits):
    with working_digits(digits):
        for x in _samples():
            text = ball_text(x)
            y = ball_from_text(text)
            assert isinstance(y, flint.arb) and "|" not in text
            assert y.contains(x), text
            # the text keeps the precision asked for
            assert y.rad() <= abs(x).upper() * flint.arb(10) ** (-digits)


@pytest.mark.parametrize("digits", [20, 90, 500])
def test_complex_ball_text_reads_back_to_a_ball_containing_it(digits):
    with working_digits(digits):
        for z in (flint.acb(1, 2).sqrt(), flint.acb(flint.arb(1) / 3, 0),
                  flint.acb(0, -flint.arb.pi())):
            text = ball_text(z)
            assert text.count("|") == 1
            w = ball_from_text(text)
            assert isinstance(w, flint.acb) and w.contains(z), text
            assert radius(w) <= float(abs(z).upper()) * 10.0 ** (-min(digits, 300))


def test_text_read_at_a_lower_precision_still_contains_the_ball():
    with working_digits(500):
        x = flint.arb(2).sqrt()
        text = ball_text(x)
    y = ball_from_text(text)                      # at the default 53 bits
    assert y.contains(x) and (y * y).contains(2)


def test_shortened_text_stays_rigorous():
    with working_digits(90):
        x = flint.arb.pi()
        y = ball_from_text(ball_text(x, 10))
        assert y.contains(x) and y.rad() < flint.arb(10) ** -8


def test_wide_ball_text_contains_it():
    x = flint.arb(1, 0.5)
    assert ball_from_text(ball_text(x)).contains(x)
    assert ball_from_text(ball_text(flint.arb(0, 1))).contains(flint.arb(0, 1))


def test_display_is_the_midpoint_without_radius():
    x = flint.arb(1) / 3
    text = display(x)
    assert "+/-" not in text and "[" not in text
    assert float(text) == float(x.mid())          # 17 digits round-trip a double
    assert display(flint.arb(3) / 8).startswith("0.375")


def test_radius_is_an_upper_bound_of_the_radius():
    x = flint.arb(2, 0.25)
    assert radius(x) >= 0.25 and radius(x) < 0.2501
    z = flint.acb(flint.arb(0, 0.125), flint.arb(1, 0.5))
    assert 0.5 <= radius(z) < 0.5001
    assert radius(flint.arb(3) / 8) == 0.0


# --- exact points and exact rationals --------------------------------------------------------------

@pytest.mark.parametrize("x,value", [(flint.arb(3) / 8, Fraction(3, 8)),
                                     (flint.arb(-5) / 4, Fraction(-5, 4)),
                                     (flint.arb(2) ** 200, Fraction(2 ** 200)),
                                     (flint.arb(2) ** -200, Fraction(1, 2 ** 200)),
                                     (flint.arb(0), Fraction(0)), (flint.arb(7), Fraction(7))])
def test_exact_point_of_a_dyadic_ball_is_its_value(x, value):
    assert exact_point(x) == value


def test_exact_point_is_the_midpoint_and_the_ends_enclose_the_value():
    x = flint.arb(1) / 3                           # 53 bits: the midpoint is a double
    m = exact_point(x)
    assert m == Fraction(float(x.mid()))
    assert m.denominator & (m.denominator - 1) == 0       # a power of two
    lo, hi = _ends(x)
    assert lo < Fraction(1, 3) < hi and lo <= m <= hi
    assert exact_point((flint.arb(1) / 4).upper()) == Fraction(1, 4)


@pytest.mark.parametrize("q", [Fraction(3, 8), Fraction(-7, 1024), 5, Fraction(2 ** 40 + 1, 2 ** 3),
                               flint.fmpq(13, 16)])
def test_arb_q_is_exact_for_dyadic_rationals(q):
    x = arb_q(q)
    assert x.rad() == 0 and x.is_exact()
    assert exact_point(x) == _fraction(q)


def test_arb_q_encloses_a_dyadic_wider_than_the_precision():
    q = Fraction(2 ** 70 + 1, 2 ** 3)              # 71 bits, beyond the default 53
    lo, hi = _ends(arb_q(q))
    assert lo <= q <= hi and hi - lo <= q * Fraction(2) ** -50


def test_arb_q_is_exact_for_a_dyadic_within_the_precision_and_encloses_a_wider_one():
    narrow, wide = Fraction(2 ** 40 + 1, 2 ** 3), Fraction(2 ** 400 + 1, 2 ** 3)
    assert arb_q(narrow).is_exact() and exact_point(arb_q(narrow)) == narrow
    with working_digits(15):                    # ~50-100 bits: the numerator of ``wide`` has 401
        x = arb_q(wide)
        lo, hi = _ends(x)
        assert not x.is_exact() and lo <= wide <= hi


@pytest.mark.parametrize("q", [Fraction(1, 3), Fraction(-749, 50), Fraction(1, 10), flint.fmpq(2, 7)])
@pytest.mark.parametrize("digits", [20, 200])
def test_arb_q_encloses_non_dyadic_rationals_tightly(q, digits):
    exact = _fraction(q)
    with working_digits(digits) as prec:
        x = arb_q(q)
        lo, hi = _ends(x)
        assert lo < exact < hi
        assert hi - lo <= abs(exact) * Fraction(2) ** (2 - prec)


def test_arb_q_returns_a_ball_as_it_is():
    b = flint.arb(2).sqrt()
    assert arb_q(b) is b


@pytest.mark.parametrize("h2,h", [(Fraction(9, 4), Fraction(3, 2)), (Fraction(0), Fraction(0)),
                                  (Fraction(49), Fraction(7))])
def test_h_ball_of_a_square_is_exact(h2, h):
    assert exact_point(h_ball(h2)) == h and h_ball(h2).rad() == 0


def test_h_ball_is_the_positive_square_root():
    h2 = Fraction(1863, 7)
    with working_digits(60):
        h = h_ball(h2)
        assert (h * h).contains(arb_q(h2)) and h > 0
        with mpmath.workdps(80):
            ref = mpmath.sqrt(mpmath.mpf(1863) / 7)
            assert abs(mpmath.mpf(exact_point(h).numerator) / exact_point(h).denominator - ref) \
                < mpmath.mpf(10) ** -55


# --- refining roots ------------------------------------------------------------------------------------

def test_refine_sqrt2_to_100_digits():
    p = flint.fmpq_poly([-2, 0, 1])
    with working_digits(100):
        x = refine_real_root(p, flint.arb(1.4, 0.1), 100)
        assert x.rad() < flint.arb(10) ** -100
    lo, hi = _ends(x)
    assert lo > 0 and lo * lo < 2 < hi * hi             # the exact square brackets 2
    with mpmath.workdps(130):
        ref = mpmath.sqrt(2)
        assert mpmath.mpf(lo.numerator) / lo.denominator <= ref \
            <= mpmath.mpf(hi.numerator) / hi.denominator


def test_refine_a_cubic_root_to_its_rational_value():
    p = flint.fmpq_poly([-1, 3]) * flint.fmpq_poly([1, 0, 1])     # root 1/3, and +-i
    with working_digits(50):
        x = refine_real_root(p, flint.arb("[0.3 +/- 0.1]"), 50)
        assert x.contains(flint.fmpq(1, 3)) and x.rad() < flint.arb(10) ** -50


def test_refine_keeps_the_root_at_too_low_a_precision():
    """At 53 bits 100 digits cannot be reached: the ball still holds the root."""
    x = refine_real_root(flint.fmpq_poly([-2, 0, 1]), flint.arb(1.4, 0.1), 100)
    lo, hi = _ends(x)
    assert lo * lo < 2 < hi * hi and x.rad() < 1e-12


def test_refine_refuses_a_multiple_root():
    p = flint.fmpq_poly([-2, 0, 1]) ** 2
    with pytest.raises(ValueError, match="not simple"):
        refine_real_root(p, flint.arb(1.4, 0.1), 30)


def test_refine_refuses_a_ball_without_root():
    with pytest.raises(ValueError, match="no root inside"):
        refine_real_root(flint.fmpq_poly([-2, 0, 1]), flint.arb(5, 0.1), 30)


@pytest.mark.parametrize("factors", [
    [([-1, 1], 2), ([2, 1], 3), ([1, 0, 1], 1)],
    [([-2, 0, 1], 4)],
    [([0, 1], 1), ([5, 0, 0, 1], 2), ([-3, 7], 1)],
])
def test_squarefree_part_has_each_root_once(factors):
    p = flint.fmpq_poly([1])
    expected = flint.fmpq_poly([1])
    for f, k in factors:
        p *= flint.fmpq_poly(f) ** k
        expected *= flint.fmpq_poly(f)
    s = squarefree_part(p)
    # the product of the distinct factors, up to a constant
    assert s.degree() == expected.degree() and (s / s.coeffs()[-1]) == expected / expected.coeffs()[-1]
    assert s.gcd(s.derivative()).degree() == 0
    assert p % s == 0


def test_squarefree_part_of_a_squarefree_polynomial_is_itself():
    p = flint.fmpq_poly([-6, 1, 1])
    assert squarefree_part(p) == p


# --- angles -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("u", ["0", "0.5", "-0.5", "1", "-3.7", "1000", "1e-9"])
def test_half_angle_to_degrees(u):
    with working_digits(30):
        got = half_angle_to_degrees(flint.arb(u))
        assert abs(float(got.mid()) - math.degrees(2 * math.atan(float(u)))) < 1e-12
        assert got.rad() < 1e-25


def test_to_degrees_of_pi_is_180():
    with working_digits(40):
        assert to_degrees(flint.arb.pi()).contains(180)
        assert to_degrees(flint.arb(0)) == 0


@pytest.mark.parametrize("x", [37.0, -120.0, 170.0, -5.5, 95.0, 269.0])
@pytest.mark.parametrize("var", ["a", "t"])
def test_chart_angle_inverts_each_chart(x, var):
    rad = math.radians(x)
    charts = {var: math.tan(rad / 2), f"1/{var}": 1 / math.tan(rad / 2),
              f"{var}+90": math.tan((rad - math.pi / 2) / 2)}
    for chart, u in charts.items():
        got = float(chart_angle(flint.arb(u), chart).mid())
        assert _angle_close(math.degrees(got), x), chart


def test_rotated_poly_is_f_in_the_rotated_chart():
    f = flint.acb_poly([3, -1, 0, 2])                 # formal degree 4: a root at infinity
    n = 4
    r = rotated_poly(f, n)
    for u in (flint.acb("0.3"), flint.acb(-2), flint.acb(flint.arb("0.25"), flint.arb("0.5"))):
        direct = (1 - u) ** n * f((1 + u) / (1 - u))
        assert r(u).overlaps(direct) and abs(r(u) - direct).upper() < 1e-12


def test_rotated_and_reversed_roots_give_the_same_angles():
    """f = a (a - 2), formal degree 3: roots alpha = 0, 2 atan(2) and 180 degrees (at infinity).
    Neither the chart "a" (degree drop) nor "1/a" (root at 0) keeps them all; rotated, every root
    is finite and maps back to its angle."""
    f = flint.acb_poly([0, -2, 1])
    expected = sorted([0.0, math.degrees(2 * math.atan(2)), 180.0])
    with working_digits(30):
        r = rotated_poly(f, 3)
        assert not padded(r, 3)[3].contains(0)
        got = sorted(math.degrees(float(chart_angle(z.real, "a+90").mid())) % 360
                     for z in r.roots())
        assert all(_angle_close(g, e) for g, e in zip(got, expected)), got
        # the chart at infinity of g = (a - 1)(a + 3): roots 1 and -1/3 there, same angles
        g = flint.acb_poly([-3, 2, 1])
        rev = reversed_poly(g, 2)
        angles = sorted(math.degrees(float(chart_angle(z.real, "1/a").mid())) % 360
                        for z in rev.roots())
        ref = sorted(math.degrees(2 * math.atan(v)) % 360 for v in (1, -3))
        assert all(_angle_close(x, y) for x, y in zip(angles, ref)), angles


def test_reversed_and_padded_keep_the_formal_degree():
    f = flint.acb_poly([1, 2, 3])
    assert [exact_point(c.real) for c in padded(f, 4)] == [1, 2, 3, 0, 0]
    assert [exact_point(c.real) for c in padded(reversed_poly(f, 4), 4)] == [0, 0, 3, 2, 1]
    assert len(padded(f, 2)) == 3
    u = flint.acb("0.7")
    assert reversed_poly(f, 4)(u).overlaps(u ** 4 * f(1 / u))


@pytest.mark.parametrize("coeffs,m,chart", [([1, 0, 2], 2, "a"), ([1, 2, 0], 2, "1/a"),
                                             ([0, -2, 1, 0], 3, "a+90"), ([0, 1, 1, 0], 3, None)])
def test_choose_chart_keeps_the_degree_of_f(coeffs, m, chart):
    """"a" when the leading coefficient is not 0, "1/a" when the constant one is not, rotated
    when (1-u)^m f((1+u)/(1-u)) keeps degree m (f(-1) != 0, no root at -90 degrees), else None."""
    f, g = flint.acb_poly(coeffs), flint.acb_poly([1, 1])
    got = choose_chart(f, g, m, 1)
    if chart is None:
        assert got is None
        return
    fc, gc, name = got
    assert name == chart and not padded(fc, m)[m].contains(0)
    u = flint.acb("0.3")
    a = {"a": u, "1/a": 1 / u, "a+90": (1 + u) / (1 - u)}[chart]
    scale = {"a": 1, "1/a": u, "a+90": 1 - u}[chart]
    assert fc(u).overlaps(scale ** m * f(a)) and gc(u).overlaps(scale * g(a))


# --- evaluation ---------------------------------------------------------------------------------------

def _poly():
    a, t, h, r = SLICE.gens()
    return 3 * a ** 3 * t - a * h ** 2 * r + flint.fmpq(5, 7) * t ** 2 - r ** 4 - flint.fmpq(1, 3)


def test_evaluate_contains_the_exact_value_at_rationals():
    p = _poly()
    values = [Fraction(1, 3), Fraction(-7, 5), Fraction(1863, 100), Fraction(1498, 100)]
    exact = p(*[_q(v) for v in values])
    with working_digits(40):
        got = evaluate(p, [arb_q(v) for v in values])
        assert got.real.contains(exact) and got.imag.contains(0)
        assert got.rad() < abs(got).upper() * flint.arb(10) ** -35


def test_evaluate_at_complex_balls_against_gaussian_rationals():
    p = _poly()
    values = [(Fraction(1, 2), Fraction(3, 4)), (Fraction(-1), Fraction(1, 8)),
              (Fraction(2), Fraction(0)), (Fraction(0), Fraction(-5, 16))]
    re, im = _complex_eval(p, values)
    got = evaluate(p, [flint.acb(arb_q(x), arb_q(y)) for x, y in values])
    assert got.real.contains(_q(re)) and got.imag.contains(_q(im))


def test_evaluate_the_zero_polynomial():
    assert evaluate(SLICE.from_dict({}), [1, 2, 3, 4]) == 0


def test_specialize_against_flint_substitution():
    p = _poly()
    vals = {"t": Fraction(-7, 5), "h": Fraction(1863, 100), "r": Fraction(1498, 100)}
    exact = p.subs({k: _q(v) for k, v in vals.items()})
    with working_digits(40):
        f = specialize(p, "a", {k: arb_q(v) for k, v in vals.items()})
        assert f.degree() == 3
        for k, c in enumerate(f.coeffs()):
            assert c.real.contains(_coeff_in(exact, 0, k)) and c.imag.contains(0), k


def _coeff_in(p, i: int, k: int) -> flint.fmpq:
    """The rational coefficient of ``var_i^k`` of a polynomial in that variable alone."""
    total = flint.fmpq(0)
    for exps, c in p.terms():
        if exps[i] == k:
            total += c
    return total


def test_specialize_sets_missing_variables_to_zero():
    p = _poly()
    f = specialize(p, "t", {"a": 2})
    exact = p.subs({"a": _q(2), "h": _q(0), "r": _q(0)})
    assert f.degree() == 2
    assert all(c.real.contains(_coeff_in(exact, 1, k)) for k, c in enumerate(f.coeffs()))
    assert f.coeffs()[1] == 24                     # 3 a^3 t at a = 2, exactly


def test_bivariate_balls_at_matches_the_exact_substitution():
    p = _poly()
    vals = {"h": Fraction(3, 2), "r": Fraction(-1, 3)}
    B = BivariateBalls(p, "a", "t", {k: arb_q(v) for k, v in vals.items()})
    for x in (Fraction(0), Fraction(2, 3), Fraction(-9, 4)):
        exact = p.subs({"t": _q(x), **{k: _q(v) for k, v in vals.items()}})
        got = padded(B.at(arb_q(x)), 3)
        for k in range(4):
            assert got[k].real.contains(_coeff_in(exact, 0, k)), (x, k)


def test_bivariate_balls_over_encloses_every_member_of_the_family():
    a, t, h, r = SLICE.gens()
    # coefficients that cancel near t = 1: (t - 1)^4 in every power of a
    p = (t - 1) ** 4 * (a ** 2 + h * a + r)
    vals = {"h": Fraction(3, 2), "r": Fraction(5)}
    B = BivariateBalls(p, "a", "t", {k: arb_q(v) for k, v in vals.items()})
    lo, hi = Fraction(99, 100), Fraction(103, 100)
    fam = B.over(lo, hi)
    for j in range(9):
        x = lo + (hi - lo) * Fraction(j, 8)
        exact = p.subs({"t": _q(x), **{k: _q(v) for k, v in vals.items()}})
        for k, c in enumerate(fam.coeffs()):
            assert c.real.contains(_coeff_in(exact, 0, k)) and c.imag.contains(0), (x, k)
    # tighter than evaluating at the wide ball [lo, hi]
    wide = B.at(arb_q(lo).union(arb_q(hi)))
    assert all(radius(c) <= radius(w) for c, w in zip(fam.coeffs(), wide.coeffs()))


# --- real roots among the roots of a real polynomial ------------------------------------------------

def test_is_real_root_separates_real_and_complex_roots():
    p = flint.acb_poly([-2, 0, 1]) * flint.acb_poly([5, 2, 1])       # +-sqrt(2), -1 +- 2i
    with working_digits(30):
        zs = p.roots()
        real = sorted(float(z.real.mid()) for z in zs if is_real_root(z, zs))
    assert len(real) == 2 and abs(real[0] + math.sqrt(2)) < 1e-8 and abs(real[1] - math.sqrt(2)) < 1e-8
    assert sum(not is_real_root(z, zs) for z in zs) == 2


def test_is_real_root_refuses_when_the_conjugate_meets_another_root():
    z = flint.acb(flint.arb(1, 0.1), flint.arb(0, 0.1))
    w = flint.acb(flint.arb("1.05", 0.1), flint.arb("0.05", 0.01))
    assert is_real_root(z, [z])                      # z itself among the others is skipped
    assert not is_real_root(z, [z, w])
    assert not is_real_root(flint.acb(1, 1), [flint.acb(1, 1), flint.acb(1, -1)])
