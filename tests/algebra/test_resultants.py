"""Resultants by evaluation and interpolation: Lagrange's matrix form is Newton's divided
differences, nested evaluations give the resultant interpolated in one parameter, and the
first subresultant of two ball polynomials encloses their common root."""
from fractions import Fraction

import flint
import pytest

from rpr3alg.core.polys import SLICE
from rpr3alg.steps.resultant import at_slice, resultant

from ..steps.test_resultant import _random_geometry


@pytest.mark.parametrize("seed,pair", [(2, ("J", "K")), (5, ("J", "K2"))])
def test_nested_interpolation_is_identical_with_rho1_symbolic(paper, seed, pair):
    """With ``rho1`` symbolic (the sweeps' and the completeness proof's resultants), nesting
    the evaluations in ``rho1`` and ``h`` gives exactly the resultant interpolated in ``rho1``
    alone (each point a trivariate resultant), and its specialisation at a slice is the slice's
    direct resultant."""
    from rpr3alg.algebra.resultants import resultant_interpolated
    from rpr3alg.steps.pipeline import derived
    for g in (paper, _random_geometry(seed)):
        d = derived(g)
        f, k = (getattr(d, n) for n in pair)
        nested = resultant_interpolated(f, k, ("r", "h"))
        assert nested == resultant_interpolated(f, k, "r")
        rho1 = Fraction(29, 3)
        assert at_slice(nested, rho1) == resultant(f, k, rho1, "direct")


@pytest.mark.parametrize("seed", range(6))
def test_lagrange_interpolation_is_newtons(seed):
    """The matrix form of Lagrange's interpolation (what the resultants use) gives the same
    polynomial as Newton's divided differences, on random values with rational coefficients
    (zero values and gaps in the points too), and it takes the values at the points."""
    import random
    from rpr3alg.algebra.resultants import lagrange_interpolation, newton_interpolation
    rng = random.Random(seed)
    a, t, h, r = SLICE.gens()
    points = rng.sample(range(-40, 41), rng.randint(1, 30))
    values = []
    for _ in points:
        v = SLICE.from_dict({(rng.randint(0, 3), 0, rng.randint(0, 5), rng.randint(0, 2)):
                             flint.fmpq(rng.randint(-10**30, 10**30), rng.randint(1, 10**12))
                             for _ in range(rng.randint(0, 6))})
        values.append(v)
    P = lagrange_interpolation(points, values, t)
    assert P == newton_interpolation(points, values, t)
    assert all(P.subs({"t": flint.fmpq(p)}) == v for p, v in zip(points, values))


@pytest.mark.parametrize("seed", range(5))
def test_first_subresultant_encloses_the_common_root(seed):
    """Two ball polynomials with exactly one common root ``r``: their first subresultant
    ``s11 x + s10`` vanishes at ``r`` (a second route: the root is known by construction)."""
    import random
    rng = random.Random(seed)
    r = Fraction(rng.randint(-50, 50), rng.randint(1, 9))
    others_f = [Fraction(rng.randint(-50, 50), 7) + k for k in range(rng.randint(1, 4))]
    others_g = [Fraction(rng.randint(-50, 50), 11) + k for k in range(rng.randint(1, 4))]

    def ball_poly(roots):
        p = flint.fmpq_poly([1])
        for z in roots:
            p *= flint.fmpq_poly([-z.numerator, z.denominator])
        return flint.acb_poly([flint.acb(flint.arb(flint.fmpq(int(c.p), int(c.q))))
                               for c in p.coeffs()])

    from rpr3alg.algebra.resultants import first_subresultant
    s11, s10 = first_subresultant(ball_poly([r, *others_f]), ball_poly([r, *others_g]))
    assert not s11.contains(0)
    root = -s10 / s11
    assert root.real.contains(flint.arb(flint.fmpq(r.numerator, r.denominator)))
    assert root.real.rad() < 1e-6 and root.imag.contains(0)


def test_cached_resultant_is_the_resultant_and_remembers_exactly():
    """A remembered resultant is the same polynomial as a fresh elimination, and is returned
    only for the same pair (compared exactly), not for an equal-looking different one."""
    from rpr3alg.algebra.resultants import cached_resultant, resultant_interpolated
    a, t, h, r = SLICE.gens()
    f, g = a**2 * r + t * h - 1, a * h + r * t + 2
    R = cached_resultant(f, g, ("r", "h"))
    assert R == resultant_interpolated(f, g, ("r", "h")) == f.resultant(g, "a")
    assert cached_resultant(f, g, ("r", "h")) is R
    g2 = g + a
    assert cached_resultant(f, g2, ("r", "h")) == f.resultant(g2, "a")
