"""The derived equations against the paper's printed ones, and the degrees of F1 and E1."""
from fractions import Fraction

import flint
import pytest
import sympy as sp

from rpr3alg.steps import derive as D
from rpr3alg.core.geometry import Geometry
from rpr3alg.core.polys import SLICE, degree, degrees, fmpq, normalize, strip_factor

r1, r2, r3 = D.rho
t1, t2, t3 = D.theta
A2x, A3x, A3y = D.A2x, D.A3x, D.A3y


def s(i):
    return sp.sin(D.theta[i - 1])


def c(i):
    return sp.cos(D.theta[i - 1])


def s_(i, j):
    return sp.sin(D.theta[i - 1] - D.theta[j - 1])


def c_(i, j):
    return sp.cos(D.theta[i - 1] - D.theta[j - 1])


def same(e1, e2) -> bool:
    return sp.expand(sp.expand_trig(e1 - e2)) == 0


# The paper's printed formulas, transcribed only here, to check the derivation.
PRINTED_JACOBIAN = 2 * sp.Matrix([
    [r1 * (A2x * s(1) + r2 * s_(1, 2)), r2 * (r1 * s_(2, 1) - A2x * s(2)), 0],
    [0, -r2 * ((A2x - A3x) * s(2) - r3 * s_(2, 3) + A3y * c(2)),
     r3 * ((A2x - A3x) * s(3) - r2 * s_(2, 3) + A3y * c(3))],
    [r1 * (A3x * s(1) - r3 * s_(3, 1) - A3y * c(1)), 0,
     -r3 * (A3x * s(3) - r1 * s_(3, 1) - A3y * c(3))],
])

k1 = 2 * r2 * ((A3x - A2x) * s(2) + r3 * s_(2, 3) - A3y * c(2))
k2 = -2 * r3 * (r1 * s_(1, 3) + A3x * s(3) - A3y * c(3))
k3 = -2 * r3 * ((A3x - A2x) * s(3) + r2 * s_(2, 3) - A3y * c(3))
k4 = 2 * r1 * (r3 * s_(1, 3) + A3x * s(1) - A3y * c(1))
k5 = -2 * r2 * (r1 * s_(1, 2) + A2x * s(2))
k6 = 2 * r1 * (r2 * s_(1, 2) + A2x * s(1))
PRINTED_ADJUGATE = sp.Matrix([[k1 * k2, -k2 * k5, k3 * k5],
                              [k3 * k4, k2 * k6, k3 * k6],
                              [-k1 * k4, k4 * k5, k1 * k6]])

PRINTED_HESSIANS = [
    2 * sp.Matrix([[r1 * (A2x * c(1) + r2 * c_(2, 1)), -r1 * r2 * c_(2, 1), 0],
                   [-r1 * r2 * c_(2, 1), -r2 * (A2x * c(2) - r1 * c_(2, 1)), 0],
                   [0, 0, 0]]),
    2 * sp.Matrix([[0, 0, 0],
                   [0, -r2 * ((A2x - A3x) * c(2) - r3 * c_(2, 3) - A3y * s(2)), -r2 * r3 * c_(2, 3)],
                   [0, -r2 * r3 * c_(2, 3), r3 * ((A2x - A3x) * c(3) + r2 * c_(2, 3) - A3y * s(3))]]),
    2 * sp.Matrix([[r1 * (A3x * c(1) + r3 * c_(3, 1) + A3y * s(1)), 0, -r1 * r3 * c_(3, 1)],
                   [0, 0, 0],
                   [-r1 * r3 * c_(3, 1), 0, r3 * (r1 * c_(3, 1) - A3x * c(3) - A3y * s(3))]]),
]

PRINTED_SINGULARITY = A2x * s(2) * s_(3, 1) + (A3x * s(3) - A3y * c(3)) * s_(1, 2)  # (7)


@pytest.mark.parametrize("i,j", [(i, j) for i in range(3) for j in range(3)])
def test_jacobian_matches_printed_5(i, j):
    assert same(D.jacobian()[i, j], PRINTED_JACOBIAN[i, j])


# The printed (11) has the sign of its entry (2, 3) wrong: adj[2,3] = -J[1,1] J[2,3] = -k6 k3 by
# the cofactor rule (J[1,3] = 0). Equation (13) uses only the first row and column, which match.
PRINTED_SIGN_ERRATA = {(1, 2): -1}


@pytest.mark.parametrize("i,j", [(i, j) for i in range(3) for j in range(3)])
def test_adjugate_matches_printed_11_12(i, j):
    sign = PRINTED_SIGN_ERRATA.get((i, j), 1)
    assert same(D.adjugate()[i, j], sign * PRINTED_ADJUGATE[i, j])


def test_adjugate_is_the_adjugate():
    """adj(J) J = det(J) I: the derivation's adjugate is the true one (so the erratum above is
    the paper's)."""
    Jm = D.jacobian()
    prod = D.adjugate() * Jm
    det = Jm.det()
    for i in range(3):
        for j in range(3):
            assert sp.expand(prod[i, j] - (det if i == j else 0)) == 0


@pytest.mark.parametrize("k", range(3))
def test_hessians_match_printed_14(k):
    H = D.hessians()[k]
    for i in range(3):
        for j in range(3):
            assert same(H[i, j], PRINTED_HESSIANS[k][i, j]), (k, i, j)


def test_singularity_equation_matches_printed_7():
    assert same(D.singularity_equation(), -PRINTED_SINGULARITY)


def test_leg_coordinates_are_polynomial():
    e = D.to_leg_coordinates(D.jacobian()[0, 0])
    assert not e.free_symbols & set(D.rho)
    with pytest.raises(ValueError):
        D.to_leg_coordinates(D.rho[0])


def test_F1_and_E1_degrees(paper_derived):
    # ALGORITHM.md: F1 of degree (4, 4, 1), E1 of degree (12, 12, 6) in (a, t, h) at fixed rho1
    F1 = paper_derived.F1.subs({"r": fmpq(Fraction("14.98"))})
    E1 = paper_derived.E1.subs({"r": fmpq(Fraction("14.98"))})
    assert [degrees(F1)[v] for v in "ath"] == [4, 4, 1]
    assert [degrees(E1)[v] for v in "ath"] == [12, 12, 6]
    assert len(E1) > 1000  # thousands of terms: expanded by flint


def test_jacobian_determinant_is_h_times_F1(paper, paper_derived):
    """A second route to the singular curve: det (5) in the slice = const * rho1 * h * F1 *
    (1+a^2)^k (1+t^2)^l, with F1 derived from the concurrency of the axes (7)."""
    det = D.jacobian_determinant(paper)
    a, t, h, r = SLICE.gens()
    rest, ka = strip_factor(det, 1 + a**2)
    rest, kt = strip_factor(rest, 1 + t**2)
    rest, kh = strip_factor(rest, h)
    rest, kr = strip_factor(rest, r)
    assert kh == 1 and kr == 1 and ka >= 2
    assert normalize(rest) == paper_derived.F1


def test_kernel_route_singular_curve_is_F1(paper_derived):
    """J of the kernel route (a third derivation of the singular curve) equals F1."""
    assert paper_derived.J == paper_derived.F1


def test_direct_kinematics_has_degree_six(paper_derived, second):
    assert degrees(paper_derived.DK)["a"] == 6
    assert degrees(D.direct_kinematics(second))["a"] == 6


def test_tan_half_block_degree_is_checked():
    with pytest.raises(ValueError):
        D.tan_half(D.c1 ** 3, 2, 2)


def test_equations_text_lists_the_stages(paper):
    text = D.equations_text(paper)
    for tag in ("(1)", "(5)", "(7)", "(11)-(12)", "(14)", "(13)"):
        assert tag in text


def test_flat_platform_F1_survives(second):
    """For h = 0 (flat platform) F1 is not identically zero once h is kept symbolic."""
    F1, stripped = D.singular_curve(second)
    assert not F1.subs({"h": flint.fmpq(0)}).is_zero()


def test_E1_made_on_first_use_is_the_cusp_condition(second):
    """``E1`` of a derivation, made lazily, is McAree's condition computed apart, and the
    stripped factors are listed in the same order as before."""
    from rpr3alg.steps.derive import cusp_condition, derive
    d = derive(second)
    assert d._E1 is None                      # not made by the kernel route
    E1, strip = cusp_condition(second)
    assert d.E1 == E1
    assert list(d.stripped) == ["F1", "E1", "J", "K", "K2"] and d.stripped["E1"] == strip


def _configuration_lengths(g, rho1: Fraction, a: Fraction, t: Fraction):
    """Exact squared leg lengths of the configuration ``(tan(alpha/2), tan(theta1/2)) = (a, t)``
    of a design with rational ``h`` (inverse kinematics (9), in rationals)."""
    h = Fraction(abs(g.A3y))
    ca, sa = (1 - a * a) / (1 + a * a), 2 * a / (1 + a * a)
    c1, s1 = (1 - t * t) / (1 + t * t), 2 * t / (1 + t * t)
    x, y = rho1 * c1, rho1 * s1
    R2 = (x + g.d1 * ca - g.A2x) ** 2 + (y + g.d1 * sa) ** 2
    R3 = (x + g.p * ca - h * sa - g.A3x) ** 2 + (y + g.p * sa + h * ca - g.A3y) ** 2
    return rho1 ** 2, R2, R3


@pytest.mark.parametrize("vals", [
    {"A2x": "10.5", "A3x": "3", "A3y": "4", "d1": "10.5", "d2": "8.5", "d3": "5"},
    {"A2x": "-10.5", "A3x": "-3", "A3y": "-4", "d1": "10.5", "d2": "8.5", "d3": "5"},
    {"A2x": "4", "A3x": "0", "A3y": "3", "d1": "4", "d2": "5", "d3": "3"},
], ids=["alpha0=0", "alpha0=180", "right-angled"])
def test_congruent_design_is_reduced_exactly(vals):
    """A congruent design: the deflated sextic vanishes exactly at every configuration (rational
    points, inverse kinematics in rationals) but not at alpha0 unless rho1 = rho2 = rho3; it keeps
    degree 6 with the two roots +-i in place of the spurious double root; the reduced curve is
    irreducible and free of h, and the design says it is degenerate."""
    import random

    from rpr3alg.core.polys import DK
    from rpr3alg.steps.derive import congruent_turn, degenerate_design, derived
    g = Geometry.from_text("congruent", vals)
    d = derived(g)
    turn = congruent_turn(g)
    assert turn in (0, 180) and "congruent" in d.degenerate and d.degenerate == \
        degenerate_design(g)
    assert degree(d.DK, "a") == 6 and degree(d.DK, "h") <= 0
    rng = random.Random(1)
    q = lambda x: fmpq(Fraction(x))                                     # noqa: E731
    for _ in range(10):
        a, t = Fraction(rng.randint(-50, 50), 7), Fraction(rng.randint(-50, 50), 9)
        R = _configuration_lengths(g, Fraction(rng.randint(1, 300), 10), a, t)
        at = {"R1": q(R[0]), "R2": q(R[1]), "R3": q(R[2])}
        assert d.DK.subs({"a": q(a), **at}) == 0
        # alpha0 (a = 0, or a drop of degree at 180 deg) is no root of the deflated sextic
        P = d.DK.subs(at)
        lead = sum((c for e, c in P.terms() if e[0] == (0 if turn == 0 else 6)), flint.fmpq(0))
        assert (lead == 0) == (R[0] == R[1] == R[2])
    F1 = d.F1.subs({"r": fmpq(Fraction(7))})
    assert len([f for f, _m in F1.factor()[1] if degree(f, "a") > 0]) == 1
    assert degree(d.F1, "h") <= 0 and DK.gens()[0] not in [f for f, _ in d.F1.factor()[1]]


def test_generic_design_is_not_degenerate(paper, paper_derived):
    from rpr3alg.steps.derive import congruent_turn
    assert congruent_turn(paper) is None and paper_derived.degenerate == ""
