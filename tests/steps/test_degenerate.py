"""Degenerate and special geometries: a correct result or a clear, specific message."""
from fractions import Fraction

import flint
import pytest

from rpr3alg.core.errors import DegenerateError
from rpr3alg.core.geometry import Geometry
from rpr3alg.steps.pipeline import analyse_slice

SIMILAR = {"A2x": "4", "A3x": "0", "A3y": "3", "d1": "2", "d2": "2.5", "d3": "1.5"}
CONGRUENT = {"A2x": "4", "A3x": "0", "A3y": "3", "d1": "4", "d2": "5", "d3": "3"}
MIRRORED = {"A2x": "4", "A3x": "0", "A3y": "-3", "d1": "2", "d2": "2.5", "d3": "1.5"}


@pytest.mark.parametrize("method", ["paper", "kernel"])
def test_similar_base_and_platform_is_reported(method):
    g = Geometry.from_text("g", SIMILAR)
    with pytest.raises(DegenerateError, match="singular curve splits.*similar base and platform"):
        analyse_slice(g, Fraction(1), method, 40)


def _numeric_multiplicity(g, rho1: Fraction, check) -> int:
    """Roots of the remaining quartic (the deflated sextic over 1 + a^2) at the joint point of
    a couple that lie close to its ``a``, by numpy (an independent count of the multiplicity)."""
    import numpy as np

    from rpr3alg.steps.derive import derived
    R = {"R1": rho1 ** 2, "R2": Fraction(check.rho2.mid().str(40, radius=False)) ** 2,
         "R3": Fraction(check.rho3.mid().str(40, radius=False)) ** 2}
    P = derived(g).DK.subs({k: flint.fmpq(v.numerator, v.denominator) for k, v in R.items()})
    c = [0.0] * 7
    for e, x in P.terms():
        c[int(e[0])] += float(x)
    quartic = np.polydiv(c[::-1], [1.0, 0.0, 1.0])[0]
    a = float(check.a.mid())
    return int(sum(abs(z - a) < 1e-4 * max(1.0, abs(a)) for z in np.roots(quartic)))


@pytest.mark.parametrize("method", ["paper", "kernel"])
@pytest.mark.parametrize("rho1", ["2", "7"])
def test_congruent_base_and_platform_is_analysed(method, rho1):
    """Congruent base and platform: analysed on the remaining factor of the direct kinematics,
    said to be degenerate. Its couples (kernel tangent to the reduced curve) are double roots of
    the remaining quartic (Pellet's count and numpy's roots agree), none is triple: no cusp, as
    the quartic is even in a (its modes pair up +-alpha)."""
    g = Geometry.from_text("g", CONGRUENT)
    res = analyse_slice(g, Fraction(rho1), method, 40)
    assert "congruent" in res.degenerate
    assert res.backsub.couples and len(res.checks) == len(res.backsub.couples)
    for c in res.checks:
        assert c.multiplicity == _numeric_multiplicity(g, Fraction(rho1), c) == 2
    assert res.cusps == []


def test_mirrored_platform_is_a_generic_manipulator():
    """The same triangle with the opposite orientation is not similar to the base as placed: a
    generic manipulator, whose routes agree."""
    g = Geometry.from_text("g", MIRRORED)
    paper = analyse_slice(g, Fraction(1), "paper", 40)
    kernel = analyse_slice(g, Fraction(1), "kernel", 40)
    assert paper.Q == kernel.Q
    assert len(paper.cusps) == len(kernel.cusps) > 0
