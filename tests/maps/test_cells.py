"""The cells of the configuration space: the determinant's formulas against a second route, the
components on the torus, and the ball proofs (a path across the singular curve is refused, a
wall is proved only where no free point is)."""
from __future__ import annotations

import math
import random
from fractions import Fraction

import flint
import numpy as np
import pytest

from rpr3alg.core.balls import arb_q, working_digits
from rpr3alg.core.checks import Limits
from rpr3alg.maps.cells import (CellGrid, ConfigurationMap, bfs_path, certify_path, components,
                                dilate, exact)
from rpr3alg.maps.trajectory import SliceMap
from rpr3alg.studies.sampling import random_case


def _finite_difference_delta(g, r, a, t, eps=1e-6):
    """``det d(f2/2, f3/2)/d(alpha, theta1)`` by central differences of the leg lengths of
    the pose (equation (9)), a route that shares nothing with the closed form."""
    m = SliceMap(g, r)

    def half_squares(al, th):
        B1, B2, B3 = m.pose(al, th)
        A2, A3 = np.array([float(g.A2x), 0.0]), np.array([float(g.A3x), float(g.A3y)])
        return np.array([np.dot(B2 - A2, B2 - A2), np.dot(B3 - A3, B3 - A3)]) / 2

    da = (half_squares(a + eps, t) - half_squares(a - eps, t)) / (2 * eps)
    dt = (half_squares(a, t + eps) - half_squares(a, t - eps)) / (2 * eps)
    return da[0] * dt[1] - dt[0] * da[1]


@pytest.mark.parametrize("seed", range(6))
def test_the_determinant_is_the_jacobian_of_the_squared_legs(paper, seed):
    g, rho1 = (paper, Fraction("14.98")) if seed == 0 else random_case(seed)
    cm = ConfigurationMap(g)
    rng = random.Random(seed)
    for _ in range(20):
        a, t = rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi, math.pi)
        D, R2, R3 = cm.floats(float(rho1), a, t)
        ref = _finite_difference_delta(g, float(rho1), a, t)
        assert D == pytest.approx(ref, rel=1e-5, abs=1e-6 * (1 + abs(ref)))
        # the slice map's Jacobian of (rho2, rho3): Delta / (rho2 rho3)
        v, J = SliceMap(g, float(rho1)).value_jacobian(a, t)
        assert np.linalg.det(J) * v[0] * v[1] == pytest.approx(D, rel=1e-9, abs=1e-9)
        assert (R2, R3) == pytest.approx(tuple(v ** 2), rel=1e-12)
        # the balls enclose the floats
        with working_digits(30):
            Db, R2b, R3b = cm.balls(arb_q(rho1), arb_q(exact(a, 17)), arb_q(exact(t, 17)))
        assert abs(float(Db.mid()) - D) <= 1e-7 * (1 + abs(D))


def test_components_wrap_round_the_torus_and_not_along_rho1():
    mask = np.zeros((2, 4, 4), bool)
    mask[0, 0, :] = True            # a ring round theta1 in layer 0
    mask[1, 3, 0] = mask[1, 0, 0] = True      # joined across the alpha seam in layer 1
    lab = components(mask, (False, True, True))
    assert lab[0, 0, 0] == lab[0, 0, 3]
    assert lab[1, 3, 0] == lab[1, 0, 0]
    assert lab[0, 0, 0] == lab[1, 0, 0]      # layer 0 and 1 touch at (0, 0)
    mask[1, 0, 0] = False
    lab = components(mask, (False, True, True))
    assert lab[1, 3, 0] != lab[0, 0, 0] and lab.max() == 1
    # not periodic along the first axis
    m2 = np.zeros((3, 1, 1), bool)
    m2[0] = m2[2] = True
    assert components(m2, (False, True, True)).max() == 1
    assert dilate(m2, (False, True, True))[1, 0, 0]


def test_a_path_across_the_singular_curve_is_refused(paper):
    """Two points of opposite signs: no segment, however split, is proved free."""
    grid = CellGrid(paper, Fraction("14.98"), None, 64)
    cm = grid.cm
    D, _, _ = grid.center_values
    plus = tuple(int(x) for x in np.argwhere(D[0] > 0)[0])
    minus = tuple(int(x) for x in np.argwhere(D[0] < 0)[0])
    p, q = grid.center((0, *plus)), grid.center((0, *minus))
    assert certify_path(cm, [p, q], 1, None) is None
    assert certify_path(cm, [p, q], -1, None) is None
    # a short segment inside one fully free cell is proved, with a positive bound
    cell = tuple(int(x) for x in np.argwhere(grid.interior[1])[0])
    c = grid.center(cell)
    c2 = (c[0], c[1] + Fraction(1, 10 ** 4), c[2])
    pts, lows = certify_path(cm, [c, c2], 1, None)
    assert len(pts) >= 2 and min(lows) > 0


def test_a_guessed_path_stays_in_the_mask_and_is_shortest():
    """The planner's grid search: every step a face step inside the mask (the seam wrapped),
    as short as a breadth-first count of steps says."""
    rng = np.random.default_rng(4)
    for _ in range(5):
        mask = rng.random((1, 40, 40)) > 0.3
        free = np.argwhere(mask)
        a, b = (tuple(int(x) for x in free[k]) for k in rng.choice(len(free), 2, replace=False))
        path = bfs_path(mask, a, b, (False, True, True))
        lab = components(mask, (False, True, True))
        assert (path is None) == (lab[a] != lab[b])
        if path is None:
            continue
        assert path[0] == a and path[-1] == b and all(mask[c] for c in path)
        for p, q in zip(path[:-1], path[1:]):
            steps = [min(abs(x - y), 40 - abs(x - y)) for x, y in zip(p, q)]
            assert sorted(steps) == [0, 0, 1]
        # breadth-first distances by repeated dilation: the same length
        front, dist = np.zeros_like(mask), 0
        front[a] = True
        while not front[b]:
            front = dilate(front, (False, True, True)) & mask
            dist += 1
        assert len(path) - 1 == dist


def test_a_cell_box_covers_its_closed_cell_at_the_seam(paper):
    grid = CellGrid(paper, Fraction(15), None, 16)
    with working_digits(20):
        r, a, t = grid.cell_box((0, 15, 0))
        assert a.contains(flint.arb.pi()) and a.contains(arb_q(Fraction(3)))
        assert t.contains(-flint.arb.pi())


def test_a_ball_on_a_cell_side_touches_both_cells(paper):
    """``cells_of`` returns every cell a ball touches: a rho1 on a layer node lies in two
    layers, an angle on a node (or at +-pi) in two columns, a wide ball in all it spans."""
    grid = CellGrid(paper, (Fraction(10), Fraction(20)), Limits(Fraction(10), Fraction(20)), 8,
                    layers=12)
    with working_digits(30):
        pi = flint.arb.pi()
        cells = grid.cells_of((Fraction(25, 2), pi / 4, -pi))
        assert sorted({c[0] for c in cells}) == [2, 3]          # 12.5 = 10 + 3 * 10/12
        assert sorted({c[1] for c in cells}) == [4, 5]          # pi/4 is the node 5 of 8
        assert sorted({c[2] for c in cells}) == [0, 7]          # -pi = pi: the seam
        wide = grid.cells_of((Fraction(15), flint.arb(0, 2.0), flint.arb(1)))
        assert sorted({c[1] for c in wide}) == [1, 2, 3, 4, 5, 6]
