"""Direct kinematics: round trips and the change of mode count across the singular curve."""
import random
from fractions import Fraction

import flint
import pytest

from rpr3alg.core.balls import arb_q, h_ball, specialize, working_digits
from rpr3alg.steps.direct_kinematics import assembly_modes, count_assembly_modes, leg_lengths


def _rational(x: flint.arb, digits=40) -> Fraction:
    return Fraction(x.mid().str(digits, radius=False))


@pytest.mark.parametrize("seed", range(3))
def test_round_trip_from_random_configurations(paper, second, seed):
    rng = random.Random(seed)
    for g in (paper, second):
        for _ in range(10):
            alpha = Fraction(rng.randint(-3141, 3141), 1000)
            theta1 = Fraction(rng.randint(-3141, 3141), 1000)
            rho1 = Fraction(rng.randint(1, 400), 10) * (g.d1 / 10)
            with working_digits(50):
                r2, r3 = leg_lengths(g, rho1, arb_q(alpha), arb_q(theta1))
            modes = assembly_modes(g, rho1, _rational(r2), _rational(r3), 30)
            assert len(modes) % 2 == 0
            assert any(abs(float(m.alpha.mid()) - float(alpha)) < 1e-9
                       and abs(float(m.theta1.mid()) - float(theta1)) < 1e-9 for m in modes)


def test_crossing_the_singular_curve_changes_modes_by_two(paper, paper_derived):
    """At fold points of the singular curve, joint points just on either side of its image have
    assembly-mode counts differing by exactly 2."""
    rho1 = Fraction("14.98")
    checked = 0
    for tq in (Fraction(-2, 3), Fraction(1, 5), Fraction(2, 1), Fraction(-1, 7)):
        with working_digits(40):
            h = h_ball(paper.h2)
            pts = []
            for dt in (0, Fraction(1, 10**6)):
                t = arb_q(tq + dt)
                f = specialize(paper_derived.F1, "a", {"t": t, "h": h, "r": arb_q(rho1)})
                zs = sorted((z.real for z in f.roots(tol=flint.arb(10) ** -30)
                             if abs(z.imag) < 1e-20), key=lambda x: float(x.mid()))
                pts.append([(leg_lengths(paper, rho1, 2 * z.atan(), 2 * t.atan())) for z in zs])
        for (p2, p3), (q2, q3) in zip(pts[0], pts[1]):
            x0, y0 = float(p2.mid()), float(p3.mid())
            dx, dy = float(q2.mid()) - x0, float(q3.mid()) - y0
            norm = (dx * dx + dy * dy) ** 0.5
            if norm == 0:
                continue
            nx, ny = -dy / norm, dx / norm
            eps = 1e-4
            counts = [count_assembly_modes(paper, rho1, Fraction(x0 + s * eps * nx),
                                           Fraction(y0 + s * eps * ny)) for s in (1, -1)]
            assert abs(counts[0] - counts[1]) == 2, (x0, y0, counts)
            checked += 1
    assert checked >= 6


def test_modes_counts_are_even_and_bounded(paper):
    rng = random.Random(3)
    for _ in range(30):
        n = count_assembly_modes(paper, Fraction(15), Fraction(rng.randint(0, 500), 10),
                                 Fraction(rng.randint(0, 500), 10))
        assert n in (0, 2, 4, 6)


def test_linear_system_in_flint_is_the_symbolic_one(paper, second):
    """``_cramer`` forms the system for ``B1`` in flint (no sympy in the stages that only solve
    the direct kinematics): the same polynomials as the symbolic derivation, for the paper's
    geometries (the second one flat) and a non-symmetric one."""
    import sympy as sp

    from rpr3alg.core.geometry import Geometry
    from rpr3alg.steps import derive
    from rpr3alg.steps.direct_kinematics import LINEAR, _cramer
    skew = Geometry.from_text("skew", {"A2x": "20.5", "A3x": "-3.25", "A3y": "11", "d1": "9",
                                       "d2": "7.5", "d3": "4.2"})
    gens = (derive.ca, derive.sa, derive.h, *sp.symbols("R1 R2 R3", positive=True))
    for g in (paper, second, skew):
        subs = derive.geometry_subs(g)
        symbolic = tuple(derive.to_flint(sp.expand(e.xreplace(subs)), gens, LINEAR)
                         for e in derive.direct_kinematics_symbolic())
        assert _cramer(g) == symbolic, g.name


def test_assembly_modes_from_the_derive_artifact_sextic(paper, paper_derived):
    """Given the sextic (the derive artifact ``DK``), the same certified poses as deriving it."""
    rho = (Fraction("14.98"), Fraction(18), Fraction(20))
    given = assembly_modes(paper, *rho, sextic=paper_derived.DK)
    derived_here = assembly_modes(paper, *rho)
    assert len(given) == len(derived_here) > 0
    for p, q in zip(given, derived_here):
        assert (p.alpha.mid(), p.alpha.rad(), p.theta1.mid(), p.theta1.rad()) == \
            (q.alpha.mid(), q.alpha.rad(), q.theta1.mid(), q.theta1.rad())
