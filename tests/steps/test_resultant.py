"""Step 4: the resultant eliminating tan(alpha/2)."""
from fractions import Fraction

import flint
import pytest

from rpr3alg.core.errors import DegenerateError
from rpr3alg.core.polys import SLICE, degrees
from rpr3alg.steps.resultant import at_slice, resultant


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


def _random_geometry(seed: int):
    import random

    from rpr3alg.core.geometry import Geometry
    rng = random.Random(seed)
    while True:
        vals = {"A2x": str(rng.randint(5, 200) / 10), "A3x": str(rng.randint(-100, 100) / 10),
                "A3y": str(rng.randint(5, 200) / 10), "d1": str(rng.randint(5, 200) / 10),
                "d2": str(rng.randint(5, 200) / 10), "d3": str(rng.randint(5, 200) / 10)}
        try:
            return Geometry.from_text(f"random{seed}", vals)
        except Exception:
            continue


@pytest.mark.parametrize("route,which,rho1", [
    ("paper", "paper", "14.98"), ("paper", "random", "7.5"), ("kernel", "paper", "14.98"),
    ("kernel", "second", "5"), ("kernel", "random", "7.5")])
def test_interpolated_resultant_is_identical_to_direct(paper, second, route, which, rho1):
    """The fast elimination (evaluation in h, interpolation) gives exactly flint's direct
    multivariate resultant."""
    from rpr3alg.steps.pipeline import derived
    from rpr3alg.steps.resultant import ROUTES
    g = {"paper": paper, "second": second, "random": _random_geometry(1)}[which]
    d = derived(g)
    f, k = (getattr(d, n) for n in ROUTES[route])
    assert resultant(f, k, Fraction(rho1), "interpolate") == resultant(f, k, Fraction(rho1), "direct")


@pytest.mark.parametrize("seed", range(2, 8))
def test_interpolation_on_random_geometries_kernel_route(seed):
    from rpr3alg.steps.pipeline import derived
    g = _random_geometry(seed)
    d = derived(g)
    rho1 = Fraction(seed * 3 + 1, 2)
    assert resultant(d.J, d.K, rho1, "interpolate") == resultant(d.J, d.K, rho1, "direct")
