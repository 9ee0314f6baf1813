"""The configuration space cut into cells: which regions are free of singularity, proved.

A configuration of the manipulator is ``(rho1, alpha, theta1)``: ``B1 = rho1 (cos theta1,
sin theta1)`` and the platform at angle ``alpha`` (equation (9)). In these coordinates the
inverse kinematics is ``(rho1, alpha, theta1) -> (rho1, rho2, rho3)``, so its Jacobian
determinant is that of the slice, ``det d(rho2, rho3)/d(alpha, theta1)``. The change to the
platform's ``(x, y, alpha)`` has determinant ``-rho1 < 0`` (``(rho1, theta1)`` are polar
coordinates of ``B1``, taken in the order ``(rho1, alpha, theta1)``), so the manipulator's
Jacobian in ``(x, y, alpha)`` has the *opposite* sign, the same for every configuration: the
sign classes, and so the aspects, are the same. Zero exactly on the singular curve ``F1 = 0``
of a slice and on the singular surface of the joint space. ``det_sign`` in the tables is the
sign of ``det d(rho2, rho3)/d(alpha, theta1)``.

With ``f_i = |B_i - A_i|^2`` the determinant of ``d(f2/2, f3/2)/d(alpha, theta1)`` is

    Delta = (L2 . dL2/dalpha)(L3 . dL3/dtheta1) - (L2 . dL2/dtheta1)(L3 . dL3/dalpha),

and ``det d(rho2, rho3)/d(alpha, theta1) = Delta / (rho2 rho3)``: the same sign wherever both
legs have positive length, and ``Delta`` is a trigonometric polynomial (no square root), so it
is what the cells are evaluated on. :class:`ConfigurationMap` evaluates it, with ``rho2^2`` and
``rho3^2``, in floats on a grid (numpy) and in balls on a box (python-flint ``arb``), by the
same formulas.

A *free* point of sign ``s`` has ``s Delta > 0`` and every leg inside the stroke limits
``[lo, hi]`` (when given). An *aspect* (Wenger and Chablat) is a connected component of the free
points of one sign. Cells of a uniform grid are classified from float samples (a guess), and
only balls prove anything:

- a path of the planner is certified segment by segment: the box of each segment is free;
- the aspects themselves, and the walls between them, are proved on an adaptive subdivision
  (:mod:`rpr3alg.maps.subdivision`); the uniform grid of float samples here only guesses
  paths for the planner (:class:`CellGrid`), every one proved before it is used.
"""
from __future__ import annotations

import math
from fractions import Fraction
from typing import Sequence

import flint
import numpy as np

from ..core.balls import arb_q, exact_point, h_ball, working_digits
from ..core.checks import Limits
from ..core.geometry import Geometry

BOX_DIGITS = 20          # precision of the cell and segment balls (the boxes are wide anyway)
MAX_SPLITS = 10          # bisections of a segment or cell before it counts as not proved


class ConfigurationMap:
    """``(rho1, alpha, theta1) -> (Delta, rho2^2, rho3^2)`` of a geometry, in floats and balls.

    With ``phi = theta1 - alpha``, ``u = B2 - A2``, ``v = B3 - A3``, ``e = dB1/dtheta1``:
    ``u . du/dalpha = d1 (rho1 sin phi + A2x sin alpha)``,
    ``v . e = rho1 (-p sin phi + h cos phi + A3x sin theta1 - A3y cos theta1)``,
    ``u . e = rho1 (-d1 sin phi + A2x sin theta1)``,
    ``v . dv/dalpha = rho1 (p sin phi - h cos phi) + A3x (p sin alpha + h cos alpha)
    - A3y (p cos alpha - h sin alpha)``.
    """

    def __init__(self, g: Geometry):
        self.g = g
        self.f = {k: float(getattr(g, k)) for k in ("A2x", "A3x", "A3y", "d1")}
        self.f["p"], self.f["h"] = float(g.p), math.sqrt(float(g.h2))
        self._balls: dict = {}
        self._limits: dict = {}

    # floats: grids of guesses and display columns
    def floats(self, r, a, t):
        f = self.f
        d1, a2x, a3x, a3y, p, h = f["d1"], f["A2x"], f["A3x"], f["A3y"], f["p"], f["h"]
        ca, sa, c1, s1 = np.cos(a), np.sin(a), np.cos(t), np.sin(t)
        cp, sp = np.cos(t - a), np.sin(t - a)
        Au = d1 * (r * sp + a2x * sa)
        Bv = r * (-p * sp + h * cp + a3x * s1 - a3y * c1)
        Cu = r * (-d1 * sp + a2x * s1)
        Dv = r * (p * sp - h * cp) + a3x * (p * sa + h * ca) - a3y * (p * ca - h * sa)
        R2 = r * r + d1 * d1 + a2x * a2x + 2 * r * d1 * cp - 2 * a2x * r * c1 - 2 * a2x * d1 * ca
        R3 = (r * r + p * p + h * h + a3x * a3x + a3y * a3y + 2 * r * (p * cp + h * sp)
              - 2 * r * (a3x * c1 + a3y * s1)
              - 2 * (a3x * (p * ca - h * sa) + a3y * (p * sa + h * ca)))
        return Au * Bv - Cu * Dv, R2, R3

    def pose(self, r, a, t):
        """Platform vertices ``B1, B2, B3`` (floats, for tables and drawings)."""
        f = self.f
        B1 = np.array([r * math.cos(t), r * math.sin(t)])
        B2 = B1 + f["d1"] * np.array([math.cos(a), math.sin(a)])
        B3 = B1 + np.array([f["p"] * math.cos(a) - f["h"] * math.sin(a),
                            f["p"] * math.sin(a) + f["h"] * math.cos(a)])
        return B1, B2, B3

    # balls: the proofs
    def _consts(self):
        """The geometry as balls at the working precision (made once per precision)."""
        prec = flint.ctx.prec
        if self._balls.get("prec") != prec:
            g = self.g
            p, h = arb_q(g.p), h_ball(g.h2)
            self._balls = {"prec": prec, "c": (arb_q(g.d1), arb_q(g.A2x), arb_q(g.A3x),
                                               arb_q(g.A3y), p, h),
                           "R3": p * p + h * h + arb_q(g.A3x ** 2 + g.A3y ** 2),
                           "R2": arb_q(g.d1 ** 2 + g.A2x ** 2)}
        return self._balls["c"]

    def squared_limits(self, limits: "Limits"):
        """``(lo^2, hi^2)`` as balls at the working precision."""
        key = (flint.ctx.prec, limits)
        if key not in self._limits:
            self._limits[key] = (arb_q(limits.lo ** 2), arb_q(limits.hi ** 2))
        return self._limits[key]

    @staticmethod
    def trig(a, t) -> tuple:
        """``cos, sin`` of ``alpha``, ``theta1`` and ``phi = theta1 - alpha`` (what the formulas
        use; a subdivision caches them per row of boxes)."""
        ph = t - a
        return a.cos(), a.sin(), t.cos(), t.sin(), ph.cos(), ph.sin()

    def balls(self, r: flint.arb, a: flint.arb, t: flint.arb, trig: tuple | None = None):
        """``(Delta, rho2^2, rho3^2)`` over the box ``r x a x t`` (balls); ``trig``: the
        box's :meth:`trig`, when known."""
        d1, a2x, a3x, a3y, p, h = self._consts()
        ca, sa, c1, s1, cp, sp = trig or self.trig(a, t)
        Au = d1 * (r * sp + a2x * sa)
        Bv = r * (-p * sp + h * cp + a3x * s1 - a3y * c1)
        Cu = r * (-d1 * sp + a2x * s1)
        Dv = r * (p * sp - h * cp) + a3x * (p * sa + h * ca) - a3y * (p * ca - h * sa)
        R2 = r * r + self._balls["R2"] + 2 * r * (d1 * cp - a2x * c1) - 2 * a2x * d1 * ca
        R3 = (r * r + self._balls["R3"] + 2 * r * (p * cp + h * sp - a3x * c1 - a3y * s1)
              - 2 * (a3x * (p * ca - h * sa) + a3y * (p * sa + h * ca)))
        return Au * Bv - Cu * Dv, R2, R3


    def gradients(self, r: flint.arb, a: flint.arb, t: flint.arb, wrt_rho1: bool,
                  trig: tuple | None = None):
        """``(Delta, rho2^2, rho3^2)`` over the box and their gradients in ``(alpha, theta1)``
        (``(rho1, alpha, theta1)`` with ``wrt_rho1``): the formulas of :meth:`balls`
        differentiated by hand (tests compare them with forward differentiation)."""
        d1, a2x, a3x, a3y, p, h = self._consts()
        ca, sa, c1, s1, cp, sp = trig or self.trig(a, t)
        Au = d1 * (r * sp + a2x * sa)
        Wb = -p * sp + h * cp + a3x * s1 - a3y * c1
        Bv = r * Wb
        Wc = -d1 * sp + a2x * s1
        Cu = r * Wc
        pc_hs, ps_hc = p * cp + h * sp, p * sp - h * cp
        Dv = r * ps_hc + a3x * (p * sa + h * ca) - a3y * (p * ca - h * sa)
        # d/dalpha and d/dtheta1 (d phi/d alpha = -1, d phi/d theta1 = 1)
        Au_a, Au_t = d1 * (a2x * ca - r * cp), d1 * r * cp
        Bv_a, Bv_t = r * pc_hs, r * (a3x * c1 + a3y * s1 - pc_hs)
        Cu_a, Cu_t = r * d1 * cp, r * (a2x * c1 - d1 * cp)
        Dv_a = -r * pc_hs + a3x * (p * ca - h * sa) + a3y * (p * sa + h * ca)
        Dv_t = r * pc_hs
        D = Au * Bv - Cu * Dv
        gD = [Au_a * Bv + Au * Bv_a - Cu_a * Dv - Cu * Dv_a,
              Au_t * Bv + Au * Bv_t - Cu_t * Dv - Cu * Dv_t]
        L2 = d1 * cp - a2x * c1
        L3 = pc_hs - a3x * c1 - a3y * s1
        R2 = r * r + self._balls["R2"] + 2 * r * L2 - 2 * a2x * d1 * ca
        R3 = (r * r + self._balls["R3"] + 2 * r * L3
              - 2 * (a3x * (p * ca - h * sa) + a3y * (p * sa + h * ca)))
        gR2 = [2 * (r * d1 * sp + a2x * d1 * sa), 2 * r * (a2x * s1 - d1 * sp)]
        gR3 = [2 * r * ps_hc + 2 * (a3x * (p * sa + h * ca) - a3y * (p * ca - h * sa)),
               2 * r * Wb]
        if wrt_rho1:
            Dr = d1 * sp * Bv + Au * Wb - Wc * Dv - Cu * ps_hc
            gD.insert(0, Dr)
            gR2.insert(0, 2 * r + 2 * L2)
            gR3.insert(0, 2 * r + 2 * L3)
        return (D, R2, R3), (gD, gR2, gR3)


def free_floats(D, R2, R3, sign: int, limits: Limits | None):
    """Where float samples look free of sign ``sign`` (a guess, never a proof)."""
    ok = sign * D > 0
    if limits is not None:
        lo2, hi2 = float(limits.lo) ** 2, float(limits.hi) ** 2
        ok &= (R2 >= lo2) & (R2 <= hi2) & (R3 >= lo2) & (R3 <= hi2)
    return ok


def box_free(cm: ConfigurationMap, box, sign: int, limits: Limits | None) -> flint.arb | None:
    """A proved lower bound of ``s det d(rho2, rho3)/d(alpha, theta1) = s Delta / (rho2 rho3)``
    over the box if every point of the box is free of sign ``sign``, else None: ``s Delta > 0``
    and the moving legs strictly inside the strokes (with ``rho_min = 0`` a leg's length is
    positive wherever ``Delta != 0``), ``rho1`` within them."""
    D, R2, R3 = cm.balls(*box)
    sD = D * sign
    if not sD > 0:
        return None
    if limits is not None:
        lo2, hi2 = cm.squared_limits(limits)
        R1 = box[0] * box[0]
        legs = (R2, R3) if limits.lo > 0 else ()
        if not (R1 >= lo2 and R1 <= hi2 and all(R > lo2 for R in legs) and R2 < hi2
                and R3 < hi2):
            return None
    return (flint.arb(sD.lower()) / (flint.arb(R2.upper()) * flint.arb(R3.upper())).sqrt())


# --- a path of exact points, proved free segment by segment --------------------------------------

Point = tuple[Fraction, Fraction, Fraction]          # (rho1, alpha, theta1), exact


def point_ball(p) -> tuple:
    return tuple(x if isinstance(x, flint.arb) else arb_q(x) for x in p)


def segment_box(p, q) -> tuple:
    return tuple(a.union(b) for a, b in zip(point_ball(p), point_ball(q)))


def certify_path(cm: ConfigurationMap, points: Sequence, sign: int, limits: Limits | None,
                 max_splits: int = MAX_SPLITS):
    """Prove a polygonal path free of sign ``sign``: the box of each segment is free (``s Delta
    > 0`` and every leg inside the limits on the whole box). A segment whose box is not proved is
    halved (exact midpoints), down to ``max_splits`` halvings. Points are exact rationals, or
    balls at the two ends (the certified assembly modes).

    Returns ``(points, lower)``: the refined points (each consecutive pair one proved box) and,
    per segment, a proved lower bound of ``s det d(rho2, rho3)/d(alpha, theta1)`` (rounded down
    to a float); or ``None`` if a segment was not proved.
    """
    out, lows = [points[0]], []
    with working_digits(BOX_DIGITS):
        for p, q in zip(points[:-1], points[1:]):
            stack = [(p, q, 0)]
            while stack:
                a, b, k = stack.pop()
                bound = box_free(cm, segment_box(a, b), sign, limits)
                if bound is not None:
                    out.append(b)
                    lows.append(math.nextafter(float(bound.lower()), 0.0))
                    continue
                if k >= max_splits:
                    return None
                m = tuple((exact_coordinate(x) + exact_coordinate(y)) / 2 for x, y in zip(a, b))
                stack.append((m, b, k + 1))
                stack.append((a, m, k + 1))
    return out, lows


def exact_coordinate(x) -> Fraction:
    """An exact rational at (or at the centre of) a coordinate of a path point."""
    return exact_point(x) if isinstance(x, flint.arb) else Fraction(x)


def exact(x: float, digits: int = 12) -> Fraction:
    """A short exact decimal near a float (path vertices are exact points)."""
    return Fraction(format(x, f".{digits}g"))


# --- the grid ------------------------------------------------------------------------------------

def components(mask: np.ndarray, periodic: Sequence[bool]) -> np.ndarray:
    """Face-connected components of ``mask`` (``periodic[k]``: axis ``k`` wraps round): a label
    per cell, -1 outside the mask, numbered in the raster order of each component's first cell.
    A vectorised union-find (hook each root on the smaller, then compress).

    >>> components(np.array([[1, 0, 1], [1, 0, 1]], bool), (False, True))
    array([[ 0, -1,  0],
           [ 0, -1,  0]])
    >>> components(np.array([[1, 0, 1], [1, 0, 1]], bool), (False, False))
    array([[ 0, -1,  1],
           [ 0, -1,  1]])
    """
    mask = np.asarray(mask, bool)
    n = mask.size
    ids = np.arange(n).reshape(mask.shape)
    us, vs = [], []
    for ax, per in enumerate(periodic):
        if mask.shape[ax] < 2:
            continue
        both = mask & np.roll(mask, -1, axis=ax)
        if not per:
            sl = [slice(None)] * mask.ndim
            sl[ax] = -1
            both[tuple(sl)] = False
        us.append(ids[both])
        vs.append(np.roll(ids, -1, axis=ax)[both])
    parent = np.arange(n)
    if us:
        u, v = np.concatenate(us), np.concatenate(vs)
        while True:
            pu, pv = parent[u], parent[v]
            ne = pu != pv
            if not ne.any():
                break
            np.minimum.at(parent, np.maximum(pu, pv)[ne], np.minimum(pu, pv)[ne])
            while True:
                pp = parent[parent]
                if np.array_equal(pp, parent):
                    break
                parent = pp
    labels = -np.ones(n, dtype=np.int64)
    roots = parent[mask.ravel()]
    _, inv = np.unique(roots, return_inverse=True)
    labels[mask.ravel()] = inv
    return labels.reshape(mask.shape)


def dilate(mask: np.ndarray, periodic: Sequence[bool]) -> np.ndarray:
    """The mask and its face neighbours."""
    out = mask.copy()
    for ax, per in enumerate(periodic):
        if mask.shape[ax] < 2:
            continue
        for step in (1, -1):
            sh = np.roll(mask, step, axis=ax)
            if not per:
                sl = [slice(None)] * mask.ndim
                sl[ax] = 0 if step == 1 else -1
                sh[tuple(sl)] = False
            out |= sh
    return out


class CellGrid:
    """The configuration space of a slice (``rho1`` fixed: one layer) or of the joint space
    within the limits (``rho1`` in ``[lo, hi]``: ``layers`` cells), times the torus
    ``(alpha, theta1)`` in ``n x n`` cells, classified for both signs from float samples at the
    cells' corners and centres."""

    def __init__(self, g: Geometry, rho1, limits: Limits | None, n: int, layers: int = 1):
        self.cm = ConfigurationMap(g)
        self.limits, self.n = limits, n
        if isinstance(rho1, tuple):                       # the joint space: [lo, hi]
            self.r_lo, self.r_hi = rho1
            self.layers = layers
        else:
            self.r_lo = self.r_hi = Fraction(rho1)
            self.layers = 1
        self.periodic = (False, True, True)
        self.shape = (self.layers, n, n)
        self.cell_area = (2 * math.pi / n) ** 2           # radians^2 per cell of a layer
        self._nodes: dict = {}
        self._classify()

    # coordinates
    def r_nodes(self) -> np.ndarray:
        if self.r_lo == self.r_hi:
            return np.array([float(self.r_lo)])
        return np.array([float(self.r_lo + (self.r_hi - self.r_lo) * k / self.layers)
                         for k in range(self.layers + 1)])

    def angle(self, k) -> np.ndarray:
        return -math.pi + np.asarray(k, float) * (2 * math.pi / self.n)

    def _classify(self):
        n = self.n
        rn = self.r_nodes()
        an = self.angle(np.arange(n + 1))
        R, A, T = np.meshgrid(rn, an, an, indexing="ij")
        Dn, R2n, R3n = self.cm.floats(R, A, T)
        rc = rn if len(rn) == 1 else (rn[:-1] + rn[1:]) / 2
        ac = self.angle(np.arange(n) + 0.5)
        R, A, T = np.meshgrid(rc, ac, ac, indexing="ij")
        self.center_values = self.cm.floats(R, A, T)
        Dc, R2c, R3c = self.center_values
        self.interior, self.open = {}, {}
        for s in (1, -1):
            fn = free_floats(Dn, R2n, R3n, s, self.limits)
            fc = free_floats(Dc, R2c, R3c, s, self.limits)
            corners = []
            rl = [slice(0, 1)] if len(rn) == 1 else [slice(0, -1), slice(1, None)]
            for a in rl:
                for b in (slice(0, -1), slice(1, None)):
                    for c in (slice(0, -1), slice(1, None)):
                        corners.append(fn[a, b, c])
            allc = np.logical_and.reduce(corners) & fc
            anyc = np.logical_or.reduce(corners) | fc
            self.interior[s] = allc           # every sample free: the planner's cells
            self.open[s] = anyc               # some sample free: not walled off (a guess)

    def cell_box(self, cell) -> tuple:
        """The closed cell as a box of balls (at the working precision)."""
        prec = flint.ctx.prec
        if self._nodes.get("prec") != prec:
            pi = flint.arb.pi()
            ang = [-pi + 2 * pi * k / self.n for k in range(self.n + 1)]
            if self.r_lo == self.r_hi:
                rs = [arb_q(self.r_lo)] * 2
            else:
                w = (self.r_hi - self.r_lo) / self.layers
                rs = [arb_q(self.r_lo + k * w) for k in range(self.layers + 1)]
            self._nodes = {"prec": prec, "a": ang, "r": rs}
        l, i, j = cell
        ang, rs = self._nodes["a"], self._nodes["r"]
        r = rs[0] if self.r_lo == self.r_hi else rs[l].union(rs[l + 1])
        return r, ang[i].union(ang[i + 1]), ang[j].union(ang[j + 1])

    def center(self, cell) -> Point:
        """The centre of a cell as an exact short decimal point (for paths)."""
        l, i, j = cell
        if self.r_lo == self.r_hi:
            r = self.r_lo
        else:
            r = self.r_lo + (self.r_hi - self.r_lo) * Fraction(2 * l + 1, 2 * self.layers)
        return (r, exact(float(self.angle(i + 0.5))), exact(float(self.angle(j + 0.5))))

    def cells_of(self, point) -> list:
        """The cells a ball ``(rho1, alpha, theta1)`` touches (angles reduced to the torus; a
        point on a cell's side touches both cells)."""
        r, a, t = point_ball(point)
        h = 2 * math.pi / self.n

        def span(lo: float, hi: float, count: int, wrap: bool) -> list[int]:
            first, last = int(math.floor(lo - 1e-9)), int(math.floor(hi + 1e-9))
            ks = range(first, last + 1)
            if wrap:
                return sorted({k % count for k in ks})
            return sorted({min(max(k, 0), count - 1) for k in ks})

        if self.r_lo == self.r_hi:
            ls = [0]
        else:
            w = float(self.r_hi - self.r_lo) / self.layers
            ls = span((float(r.lower()) - float(self.r_lo)) / w,
                      (float(r.upper()) - float(self.r_lo)) / w, self.layers, False)
        ia = span((float(a.lower()) + math.pi) / h, (float(a.upper()) + math.pi) / h, self.n, True)
        it = span((float(t.lower()) + math.pi) / h, (float(t.upper()) + math.pi) / h, self.n, True)
        return [(l, i, j) for l in ls for i in ia for j in it]


def bfs_path(mask: np.ndarray, start, goal, periodic) -> list | None:
    """A shortest face-connected path of cells from ``start`` to ``goal`` inside ``mask``: an
    A* search over the flattened grid, guided by the face-step distance to the goal (seams
    wrapped); ties broken by the cell's index, so the path is reproducible.

    >>> m = np.ones((1, 4, 4), bool); m[0, 1, :3] = False
    >>> bfs_path(m, (0, 0, 0), (0, 2, 0), (False, True, True))
    [(0, 0, 0), (0, 3, 0), (0, 2, 0)]
    """
    import heapq
    if not (mask[start] and mask[goal]):
        return None
    shape = mask.shape
    flat = mask.ravel()
    strides = [int(np.prod(shape[ax + 1:])) for ax in range(len(shape))]
    s0 = sum(i * st for i, st in zip(start, strides))
    g0 = sum(i * st for i, st in zip(goal, strides))
    moves = [(ax, step) for ax in range(len(shape)) if shape[ax] > 1 for step in (-1, 1)]

    def h(coords) -> int:
        out = 0
        for c, gc, n, per in zip(coords, goal, shape, periodic):
            dc = abs(c - gc)
            out += min(dc, n - dc) if per else dc
        return out

    dist = {s0: 0}
    prev = {s0: -1}
    heap = [(h(start), s0)]
    while heap:
        f, cur = heapq.heappop(heap)
        if cur == g0:
            break
        coords = [(cur // st) % n for st, n in zip(strides, shape)]
        d = dist[cur]
        if f - h(coords) > d:                    # a stale entry
            continue
        for ax, step in moves:
            c = coords[ax] + step
            if not 0 <= c < shape[ax]:
                if not periodic[ax]:
                    continue
                c %= shape[ax]
            nxt = cur + (c - coords[ax]) * strides[ax]
            if flat[nxt] and d + 1 < dist.get(nxt, 1 << 62):
                dist[nxt] = d + 1
                prev[nxt] = cur
                nc = list(coords)
                nc[ax] = c
                heapq.heappush(heap, (d + 1 + h(nc), nxt))
    if g0 not in prev:
        return None
    path, cur = [], g0
    while cur != -1:
        path.append(tuple(int((cur // st) % n) for st, n in zip(strides, shape)))
        cur = prev[cur]
    return path[::-1]
