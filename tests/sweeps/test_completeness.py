"""The completeness proof over a range of rho1 (rho1 symbolic), and its agreement with the
per-slice proofs."""
from __future__ import annotations

import random
from fractions import Fraction

import flint
import pandas as pd
import pytest

from rpr3alg.core.balls import working_digits
from rpr3alg.algebra.resultants import resultant_interpolated
from rpr3alg.core.polys import SLICE, degree
from rpr3alg.core.polys import KERNEL_FORMAL_DEGREES
from rpr3alg.steps.derive import derived
from rpr3alg.steps.pipeline import analyse_slice
from rpr3alg.sweeps.completeness import (completeness_table, decide_all, prove_range,
                                         range_verdict, rotated, turned_in_t,
                                         turned_resultant)
from rpr3alg.sweeps.sweep import symbolic_factors

a, t, h, r = SLICE.gens()


def _range(g, lo: str, hi: str):
    d = derived(g)
    Q, cofactors = symbolic_factors(g)
    with working_digits(30):
        found, unproved = prove_range(g, Fraction(lo), Fraction(hi), Q, list(cofactors),
                                      d.J, d.K, d.K2)
        decide_all(g, found, d.J, d.K, d.K2, d.DK, 30, Q)
    return found, unproved


def verdict_of(found, unproved) -> str:
    return range_verdict(completeness_table(found, unproved, 30))


def test_the_turned_chart_is_the_same_function(paper):
    """``rotated`` at (a', t') equals the original at a = (1+a')/(1-a'), t = (1+t')/(1-t'),
    times (1-a')^da (1-t')^dt: checked on J at a random rational point."""
    J = derived(paper).J.subs({"r": flint.fmpq(749, 50), "h": flint.fmpq(3)})
    Jt = rotated(J, {"a": KERNEL_FORMAL_DEGREES["J"], "t": KERNEL_FORMAL_DEGREES["J"]})
    u, v = flint.fmpq(2, 7), flint.fmpq(-3, 5)
    lhs = Jt.subs({"a": u, "t": v})
    rhs = (J.subs({"a": (1 + u) / (1 - u), "t": (1 + v) / (1 - v)})
           * (1 - u) ** KERNEL_FORMAL_DEGREES["J"] * (1 - v) ** KERNEL_FORMAL_DEGREES["J"])
    assert lhs == rhs


def _random_poly(rng: random.Random, da: int, dt: int) -> flint.fmpq_mpoly:
    """A random polynomial of degree ``da`` in ``a`` (attained), ``dt`` in ``t``, 1 in h, r."""
    terms = {(i, j, k, m): flint.fmpq(rng.randint(-9, 9), rng.randint(1, 4))
             for i in range(da + 1) for j in range(dt + 1) for k in range(2) for m in range(2)
             if rng.random() < 0.6}
    terms[(da, rng.randint(0, dt), 0, 0)] = flint.fmpq(rng.randint(1, 9))
    return SLICE.from_dict(terms)


@pytest.mark.parametrize("seed", range(4))
def test_turned_resultant_is_the_resultant_of_the_turned_pair(seed):
    """The resultant of the turned chart from the first chart's (the covariance of resultants
    under the turn) equals the elimination done again on the turned polynomials, exactly."""
    rng = random.Random(seed)
    m, n = 2, 3
    f, g = _random_poly(rng, m, rng.randint(0, m)), _random_poly(rng, n, rng.randint(0, n))
    ft, gt = rotated(f, {"a": m, "t": m}), rotated(g, {"a": n, "t": n})
    R = f.resultant(g, "a")
    assert turned_resultant(R, f, g, ft, gt, m, n) == ft.resultant(gt, "a")
    assert turned_in_t(R, degree(R, "t")) == rotated(R, {"t": degree(R, "t")})


def test_turned_resultant_on_the_kernel_pair(second):
    """The same on the kernel pair ``J, K2`` of a geometry, against the interpolated
    resultant of the turned pair."""
    d = derived(second)
    fd = KERNEL_FORMAL_DEGREES
    Jt = rotated(d.J, {"a": fd["J"], "t": fd["J"]})
    K2t = rotated(d.K2, {"a": fd["K2"], "t": fd["K2"]})
    R = resultant_interpolated(d.J, d.K2, param=("r", "h"))
    assert (turned_resultant(R, d.J, d.K2, Jt, K2t, fd["J"], fd["K2"])
            == resultant_interpolated(Jt, K2t, param=("r", "h")))


def test_paper_is_complete_for_every_rho1_of_section_5(paper):
    found, unproved = _range(paper, "0.05", "50")
    assert unproved == []
    assert verdict_of(found, unproved) == "proved for every rho1 of the range"
    # the exceptional values: two points where a leg has length 0 (or grad rho2^2 = 0) on the
    # same line theta1 = const; each decided by the triple-solution test at that rho1
    values = sorted({round(float(e.rho1.mid()), 6) for e in found})
    assert values and all(e.decided and not e.cusps for e in found)
    assert 18.284026 in values


def test_exceptional_values_agree_with_the_slices_around_them(paper):
    """The per-slice proof of rational slices just around each exceptional value is proved
    too (the exact tests fail only at the value itself)."""
    found, _ = _range(paper, "0.05", "50")
    for x in sorted({Fraction(str(round(float(e.rho1.mid()), 4))) for e in found})[:3]:
        for s in (x - Fraction(1, 1000), x + Fraction(1, 1000)):
            assert analyse_slice(paper, s, "kernel", 30).completeness().proved


def test_flat_platform_is_complete_over_its_range(second):
    found, unproved = _range(second, "0.05", "5")
    assert unproved == [] and verdict_of(found, unproved).startswith("proved")


@pytest.mark.parametrize("seed", [3, 11])
def test_random_geometries_range_and_slices_agree(seed):
    """A random geometry over [1, 30]: the range verdict is proved, and random rational slices
    of the range are each proved by the per-slice proof (two routes to the same statement)."""
    from rpr3alg.studies.sampling import random_case
    g, _ = random_case(seed)
    found, unproved = _range(g, "1", "30")
    assert unproved == []
    assert verdict_of(found, unproved) == "proved for every rho1 of the range"
    rng = random.Random(seed)
    for _ in range(3):
        rho1 = Fraction(rng.randrange(100, 3000), 100)
        assert analyse_slice(g, rho1, "kernel", 30).completeness().proved


def test_range_verdict_reads_the_table():
    def frame(*rows):
        return pd.DataFrame(rows, columns=["rho1", "decided", "cusps_outside_Q", "verdict"])
    assert range_verdict(frame()) == "proved for every rho1 of the range"
    assert range_verdict(frame(("6.1", "yes", "0", "no cusp outside Q"))) == \
        "proved for every rho1 of the range"
    assert range_verdict(frame(("6.1", "no", "0", "undecided"))).startswith("proved except")
    assert range_verdict(frame(("every", "no", "0", "x"))) == "not proved"
    assert "outside Q" in range_verdict(frame(("6.1", "yes", "1", "1 cusp(s) outside Q")))


# --- an exceptional rho1 whose line the sweep's balls cannot resolve -------------------------

def _exception(witness, h2, ball):
    from rpr3alg.sweeps.completeness import ExceptionalValue
    return ExceptionalValue(ball, "first chart: test", "a common root with Q", None,
                            witness=witness)


def test_rho1_field_holds_the_real_h():
    """The witness ``r^2 - h`` (``h^2 = 2``): its norm ``r^4 - 2``; at the real root
    ``r = 2^(1/4)`` the field's ``h`` is ``r^2``, the positive root of 2."""
    from rpr3alg.algebra.number_field import field_value
    from rpr3alg.sweeps.completeness import rho1_field
    with working_digits(40):
        r0 = flint.arb(2) ** flint.arb(0.25)
        m, hK = rho1_field(_exception(r**2 - h, Fraction(2), r0), Fraction(2))
        assert m == flint.fmpq_poly([-2, 0, 0, 0, 1])
        assert (hK * hK) % m == 2
        assert field_value(hK, r0).real.overlaps(flint.arb(2).sqrt())


def test_rho1_field_refuses_a_root_of_the_conjugate_only():
    """``r + h`` (``h^2 = 2``) vanishes at ``r = -sqrt 2`` for the real ``h``: at ``r = sqrt 2``
    only ``-h`` makes it vanish, and the field says so."""
    from rpr3alg.core.errors import CertificationError
    from rpr3alg.sweeps.completeness import rho1_field
    with working_digits(40), pytest.raises(CertificationError, match="-h only"):
        rho1_field(_exception(r + h, Fraction(2), flint.arb(2).sqrt()), Fraction(2))


def _study_geometry(name):
    from rpr3alg.studies.max_cusps import study_geometries
    return {g.name: g for g in study_geometries(1, 1000, [])}[name]


@pytest.mark.slow
@pytest.mark.parametrize("name", ["m1_50", "m1_110"])
def test_a_line_the_sweep_digits_cannot_resolve_is_decided(name):
    """Two designs of the 1000-geometry study whose range proof stopped at one rho1 ("J has a
    multiple root on the line"): decided now from rho1's minimal polynomial. Checked apart:
    the discriminant of ``J`` in ``a`` (an exact polynomial) does not vanish on that line at
    rho1 refined to 300 digits (so ``J`` has no multiple root there: not a tangency), and
    rational slices on both sides of the value are complete by the per-slice proof."""
    from rpr3alg.core.balls import BivariateBalls, evaluate, h_ball, refine_real_root
    from rpr3alg.sweeps.completeness import rho1_field
    g = _study_geometry(name)
    found, unproved = _range(g, "0.05", "50")
    assert unproved == [] and verdict_of(found, unproved) == "proved for every rho1 of the range"
    resolved = [e for e in found if "minimal polynomial" in e.verdict
                and e.line[0] == "first chart"]
    assert resolved
    disc = derived(g).J.discriminant("a")
    for e in resolved:
        m, _hK = rho1_field(e, g.h2)
        with working_digits(320):
            r0 = refine_real_root(m, e.rho1, 300)
            hb = h_ball(g.h2)
            lines = BivariateBalls(e.line[1], "t", "a", {"h": hb, "r": r0}).at(0).roots(
                tol=flint.arb(10) ** -300)
            for w in (w for w in lines if w.imag.contains(0)):
                assert not evaluate(disc, [0, w.real, hb, r0]).contains(0)
        x = Fraction(str(round(float(e.rho1.mid()), 4)))
        for s in (x - Fraction(1, 1000), x + Fraction(1, 1000)):
            assert analyse_slice(g, s, "kernel", 30).completeness().proved
