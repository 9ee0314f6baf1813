"""The proved subdivision of the configuration space: the hand-derived gradients against forward
differentiation, every box's status against float samples, face adjacency across boxes of
different sizes against a brute-force search, and a budget that runs out saying so."""
from __future__ import annotations

import itertools
import math
import random
from fractions import Fraction

import flint
import numpy as np
import pytest

from rpr3alg.core.balls import arb_q, working_digits
from rpr3alg.core.checks import Limits
from rpr3alg.maps.cells import ConfigurationMap
from rpr3alg.maps.subdivision import (BLOCKED, FREE, REGULAR, UNRESOLVED, Subdivision,
                                      constraints, refine, unsettled)
from rpr3alg.studies.sampling import random_case

from ..helpers import Dual

STROKES = Limits(Fraction(10), Fraction(30))


@pytest.mark.parametrize("seed", range(4))
def test_the_gradients_are_those_of_forward_differentiation(paper, seed):
    g, rho1 = (paper, Fraction("14.98")) if seed == 0 else random_case(seed)
    cm = ConfigurationMap(g)
    rng = random.Random(seed)
    with working_digits(40):
        for _ in range(10):
            r = arb_q(Fraction(rho1) * Fraction(rng.randint(50, 150), 100))
            a, t = (flint.arb(rng.uniform(-math.pi, math.pi)) for _ in range(2))
            for joint in (False, True):
                vals, grads = cm.gradients(r, a, t, joint)
                args = ([Dual(r, [1, 0, 0]), Dual(a, [0, 1, 0]), Dual(t, [0, 0, 1])] if joint
                        else [r, Dual(a, [1, 0]), Dual(t, [0, 1])])
                ref = cm.balls(*args)
                for v, gr, d in zip(vals, grads, ref):
                    assert abs(float((v - d.v).mid())) <= 1e-25 * (1 + abs(float(v.mid())))
                    assert len(gr) == (3 if joint else 2)
                    for x, y in zip(gr, d.d):
                        assert abs(float((x - y).mid())) <= 1e-25 * (1 + abs(float(x.mid())))


def _samples(sub: Subdivision, key, k: int = 5):
    """A grid of float points of the closed leaf, and whether each is free of each sign
    (``s Delta > 0``, the moving legs strictly inside the strokes), by the floats."""
    sides = [np.linspace(lo, hi, k) for lo, hi in sub.float_box(key)]
    pts = np.array(list(itertools.product(*sides)))
    if sub.joint:
        r, a, t = pts.T
    else:
        a, t = pts.T
        r = np.full_like(a, float(sub.r_lo))
    D, R2, R3 = sub.cm.floats(r, a, t)
    out = {}
    for s in (1, -1):
        ok = s * D > 0
        if sub.limits is not None:
            lo2, hi2 = float(sub.limits.lo) ** 2, float(sub.limits.hi) ** 2
            for R in (R2, R3):
                ok &= (R > lo2) & (R < hi2)
            if sub.joint:
                ok &= (r > float(sub.limits.lo)) & (r < float(sub.limits.hi))
        out[s] = ok
    return out


@pytest.mark.parametrize("joint", [False, True])
def test_a_box_is_free_or_blocked_only_where_the_samples_say_so(paper, joint):
    space = (STROKES.lo, STROKES.hi) if joint else Fraction("14.98")
    sub = Subdivision(paper, space, STROKES, max_boxes=1500 if joint else 3000)
    refine(sub)
    seen = {FREE: 0, BLOCKED: 0, REGULAR: 0}
    for key, st in sub.status.items():
        samples = _samples(sub, key, 3 if joint else 5)
        for n, s in enumerate((1, -1)):
            if st[n] == FREE:
                # the floats may round a point on the boundary; interior samples must agree
                assert samples[s].mean() > 0.9, (key, s)
            elif st[n] == BLOCKED:
                assert samples[s].mean() < 0.1, (key, s)
            if st[n] in seen:
                seen[st[n]] += 1
    assert all(seen.values()), seen          # every kind of box occurs


def _brute_neighbours(sub: Subdivision, key) -> set:
    """Leaves sharing a piece of face of positive measure with ``key``, by comparing every
    pair of lattice boxes (the torus's seam by shifting a whole turn)."""
    d = sub.dim
    out = set()
    for other in sub.status:
        if other == key:
            continue
        touching = 0
        overlapping = 0
        for ax in range(d):
            lo1, hi1, lo2, hi2 = key[ax], key[d + ax], other[ax], other[d + ax]
            shifts = (0, sub.M[ax], -sub.M[ax]) if sub.periodic[ax] else (0,)
            touch = any(hi1 == lo2 + sh or lo1 == hi2 + sh for sh in shifts)
            over = any(min(hi1, hi2 + sh) > max(lo1, lo2 + sh) for sh in shifts)
            touching += touch and not over
            overlapping += over
        if touching == 1 and overlapping == d - 1:
            out.add(other)
    return out


@pytest.mark.parametrize("joint", [False, True])
def test_neighbours_are_the_boxes_that_share_a_face(paper, joint):
    space = (STROKES.lo, STROKES.hi) if joint else Fraction(17)
    sub = Subdivision(paper, space, STROKES, base=4, max_boxes=10 ** 6)
    rng = random.Random(7)
    for _ in range(40):                          # splits of many sizes and axes
        sub.split([rng.choice(sorted(sub.status))], eager=False)
    assert len(sub.status) == len(list(itertools.product(*map(range, sub.base)))) + 40
    for key in sorted(sub.status):
        assert set(sub.neighbours(key)) == _brute_neighbours(sub, key), key
        # every leaf holds its own points
        fb = sub.float_box(key)
        centre = [(lo + hi) / 2 for lo, hi in fb]
        point = centre if joint else [float(sub.r_lo)] + centre
        assert sub.leaf_at(point) == key


def test_the_constraints_follow_the_strokes():
    assert [c.q for c in constraints(1, None, False)] == ["D"]
    assert [(c.q, c.sign) for c in constraints(-1, STROKES, True)] == [
        ("D", -1), ("R2", 1), ("R2", -1), ("R3", 1), ("R3", -1), ("r", 1), ("r", -1)]


def test_a_budget_that_runs_out_says_so(paper):
    """Too few evaluations: the count is not a theorem, the aspects found are a lower bound
    (distinct regions are distinct aspects), and the note says what was left."""
    from rpr3alg.maps.aspects import aspects
    small = aspects(paper, "27", STROKES, max_boxes=400)
    assert not small.count_proved
    assert "budget" in small.note and "not proved" in small.count_text()
    full = aspects(paper, "27", STROKES)
    assert full.count_proved and small.count <= full.count
    assert full.note == "" and full.count_text() == f"{full.count} aspects (count proved)"
    # the budget is counted in evaluations: the same subdivision every time
    again = aspects(paper, "27", STROKES, max_boxes=400)
    assert sorted(again.sub.status) == sorted(small.sub.status)
    assert unsettled(again.sub, again.analysis) == small.note
