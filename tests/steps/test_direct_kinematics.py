"""Direct kinematics: round trips and the change of mode count across the singular curve."""
import random
from fractions import Fraction

import flint
import pytest

from rpr3alg.core.balls import arb_q, h_ball, specialize, working_digits
from rpr3alg.steps.derive import congruent_turn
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


# --- a degenerate design: base and platform congruent ------------------------------------------

CONGRUENT = {"A2x": "10.5", "A3x": "3", "A3y": "4", "d1": "10.5", "d2": "8.5", "d3": "5"}
TURNED = {"A2x": "-10.5", "A3x": "-3", "A3y": "-4", "d1": "10.5", "d2": "8.5", "d3": "5"}


def _numeric_modes(g, rho1: float, rho2: float, rho3: float, n: int = 400000) -> int:
    """Assembly modes by another route: for each orientation alpha on a fine grid, B1 on the
    circles of legs 1 and 2 (two branches), and the sign changes of |B3 - A3| - rho3."""
    import numpy as np
    al = (np.arange(n) + 0.5) * 2 * np.pi / n
    p, h, d1 = float(g.p), float(g.h2) ** 0.5, float(g.d1)
    # leg 2: |B1 + R(alpha)(d1, 0) - A2| = rho2, i.e. B1 on the circle about c2 = A2 - R(d1, 0)
    c2 = np.stack([float(g.A2x) - d1 * np.cos(al), -d1 * np.sin(al)])
    o3 = np.stack([p * np.cos(al) - h * np.sin(al) - float(g.A3x),
                   p * np.sin(al) + h * np.cos(al) - float(g.A3y)])
    dist = np.hypot(*c2)
    ok = (dist <= rho1 + rho2) & (dist >= abs(rho1 - rho2)) & (dist > 0)
    x = (rho1**2 - rho2**2 + dist**2) / (2 * np.where(ok, dist, 1))
    y = np.sqrt(np.clip(rho1**2 - x**2, 0, None))
    count = 0
    for s in (1, -1):
        bx = (x * c2[0] - s * y * c2[1]) / np.where(ok, dist, 1)
        by = (x * c2[1] + s * y * c2[0]) / np.where(ok, dist, 1)
        f = np.hypot(bx + o3[0], by + o3[1]) - rho3
        f = np.where(ok, f, np.nan)
        both = ~np.isnan(f) & ~np.isnan(np.roll(f, 1))
        count += int(np.sum(both & (np.sign(f) != np.sign(np.roll(f, 1)))))
    return count


@pytest.mark.parametrize("vals", [CONGRUENT, TURNED], ids=["alpha0=0", "alpha0=180"])
def test_congruent_design_modes_match_an_independent_count(vals):
    """The spurious double root alpha0 of the sextic removed, the four other modes are counted
    right at random joint points (an independent grid count of the closure), and a solution at
    a random configuration is found again."""
    from rpr3alg.core.geometry import Geometry
    g = Geometry.from_text("congruent", vals)
    rng = random.Random(5)
    compared = set()
    for _ in range(12):
        rho1 = Fraction(rng.randint(10, 200), 10)
        alpha = Fraction(rng.randint(-3141, 3141), 1000)
        theta1 = Fraction(rng.randint(-3141, 3141), 1000)
        with working_digits(50):
            r2, r3 = leg_lengths(g, rho1, arb_q(alpha), arb_q(theta1))
        r2, r3 = _rational(r2, 12), _rational(r3, 12)
        modes = assembly_modes(g, rho1, r2, r3, 30)
        assert len(modes) <= 4 and len(modes) % 2 == 0
        assert len(modes) == _numeric_modes(g, float(rho1), float(r2), float(r3))
        compared.add(len(modes))
    assert compared >= {2, 4}


def _across(g, rho1, p, q, eps=1e-4):
    """Certified counts at the joint points either side of the curve through ``p`` (joint
    point, balls) with tangent towards ``q``, each checked by the independent count."""
    x0, y0 = float(p[0].mid()), float(p[1].mid())
    dx, dy = float(q[0].mid()) - x0, float(q[1].mid()) - y0
    norm = (dx * dx + dy * dy) ** 0.5
    out = []
    for s in (1, -1):
        r2, r3 = Fraction(x0 - s * eps * dy / norm), Fraction(y0 + s * eps * dx / norm)
        out.append(count_assembly_modes(g, rho1, r2, r3))
        assert out[-1] == _numeric_modes(g, float(rho1), float(r2), float(r3), 2_000_000)
    return out


@pytest.mark.parametrize("vals", [CONGRUENT, TURNED], ids=["alpha0=0", "alpha0=180"])
def test_congruent_design_modes_come_in_pairs_and_change_by_two_or_four(vals):
    """The deflated sextic of a congruent design is even in a (its modes come in pairs
    +-alpha about alpha0): across the image of the reduced singular curve two folds coincide and
    the count changes by 4 (checked by the independent count), across the image of the line
    alpha0 + 180 deg (legs concurrent at B1/2) by 2. No triple root can occur off alpha0."""
    from rpr3alg.core.geometry import Geometry
    from rpr3alg.core.polys import DK
    from rpr3alg.steps.derive import derived
    g = Geometry.from_text("congruent", vals)
    d, rho1 = derived(g), Fraction(7)
    a = DK.gens()[0]
    assert d.DK.compose(-a, *DK.gens()[1:]) == d.DK
    fold = 0
    for tq in (Fraction(-2, 3), Fraction(1, 5), Fraction(2, 1), Fraction(-1, 7)):
        with working_digits(40):
            pts = []
            for dt in (0, Fraction(1, 10**6)):
                t = arb_q(tq + dt)
                f = specialize(d.F1, "a", {"t": t, "h": h_ball(g.h2), "r": arb_q(rho1)})
                zs = sorted((z.real for z in f.roots(tol=flint.arb(10) ** -30)
                             if abs(z.imag) < 1e-20), key=lambda x: float(x.mid()))
                pts.append([leg_lengths(g, rho1, 2 * z.atan(), 2 * t.atan()) for z in zs])
        for p, q in zip(pts[0], pts[1]):
            counts = _across(g, rho1, p, q)
            assert abs(counts[0] - counts[1]) == 4, counts
            fold += 1
    assert fold >= 2
    turned = flint.arb.pi() * (0 if congruent_turn(g) else 1)   # the line alpha0 + 180 deg
    line = 0
    for tq in (Fraction(-2, 3), Fraction(1, 5), Fraction(2, 1)):
        with working_digits(40):
            p, q = (leg_lengths(g, rho1, turned, 2 * arb_q(tq + dt).atan())
                    for dt in (0, Fraction(1, 10**6)))
        counts = _across(g, rho1, p, q)
        assert abs(counts[0] - counts[1]) == 2, counts
        line += 1
    assert line == 3


def test_mirror_congruent_design_is_refused_with_its_reason():
    from rpr3alg.core.errors import DegenerateError
    from rpr3alg.core.geometry import Geometry
    g = Geometry.from_text("m", {"A2x": "4", "A3x": "0", "A3y": "-3", "d1": "4", "d2": "5",
                                 "d3": "3"})
    with pytest.raises(DegenerateError, match="mirror image of the platform"):
        count_assembly_modes(g, Fraction(2), Fraction(3), Fraction("2.5"))
