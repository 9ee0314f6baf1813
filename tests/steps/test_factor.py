"""The factorisation (18) and the degree-24 factor Q; the kernel route gives the same Q."""
import pytest

from rpr3alg.core.errors import DegenerateError
from rpr3alg.steps.factor import Factor, factorisation, find_Q
from rpr3alg.core.polys import SLICE, degrees


def test_paper_form_18(analysed, paper):
    res = analysed(paper, "14.98")
    assert degrees(res.Q)["t"] == 24 and degrees(res.Q)["h"] == 8
    # the product of the factors is the resultant, degree by degree
    assert sum(f.degree_t * f.multiplicity for f in res.factors) == 96
    others = [f for f in res.factors if f.poly != res.Q]
    # ALGORITHM.md: the P_i have degree 1, 2 or 4 with multiplicities 2 to 18 (plus factors
    # free of t, such as h^4)
    assert {f.degree_t for f in others} <= {0, 1, 2, 4}
    assert all(2 <= f.multiplicity <= 18 for f in others if f.degree_t > 0)


@pytest.mark.parametrize("rho1", ["14.98", "17", "27"])
def test_kernel_route_gives_the_same_Q(analysed, paper, rho1):
    """The kernel-tangency condition eliminated the same way yields a degree-24 factor equal to
    the paper's Q up to a constant (both are normalised, so: equal)."""
    assert analysed(paper, rho1, "kernel").Q == analysed(paper, rho1, "paper").Q


def test_product_of_factors_is_the_resultant(analysed, paper):
    res = analysed(paper, "14.98", "kernel")
    c, factors = factorisation(res.resultant)
    prod = SLICE.constant(1)
    for f in factors:
        prod *= f.poly ** f.multiplicity
    assert prod * c == res.resultant


def test_missing_Q_is_said_plainly():
    a, t, h, r = SLICE.gens()
    fs = [Factor(t**2 + 1, 3), Factor(t**12 + h, 2)]
    with pytest.raises(DegenerateError, match="no single simple factor of degree 24"):
        find_Q(fs)
    with pytest.raises(DegenerateError):
        find_Q([Factor(t**24 + h, 2)])  # a squared Q is not the paper's form
