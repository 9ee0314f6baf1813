"""The derived equations against the paper's printed ones, and the degrees of F1 and E1."""
from fractions import Fraction

import flint
import pytest
import sympy as sp

from rpr3alg.steps import derive as D
from rpr3alg.core.polys import SLICE, degrees, fmpq, normalize, strip_factor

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
