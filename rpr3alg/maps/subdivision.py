"""The aspects by proof: an adaptive subdivision of the configuration space, every box decided in
balls, and the theorem that turns the boxes into a count.

The domain is the torus ``(alpha, theta1)`` of a slice (``rho1`` fixed) or, for the joint space,
``[lo, hi] x torus`` in ``(rho1, alpha, theta1)``. For a sign ``s`` the *free set* is

    F = { x : g_j(x) > 0 for every j },

``g_0 = s Delta`` (:mod:`rpr3alg.maps.cells`: ``Delta`` has the sign of ``det d(rho2, rho3)/
d(alpha, theta1)``) and, with strokes ``[lo, hi]``, ``rho_i^2 - lo^2`` (when ``lo > 0``) and
``hi^2 - rho_i^2`` for the moving legs, and ``rho1 - lo``, ``hi - rho1`` when ``rho1`` moves. An
*aspect* is a connected component of ``F`` (open: legs strictly inside their strokes).

**Why every aspect is seen.** ``F`` is open and its closure compact, and ``phi = prod_j g_j`` is
positive on ``F`` and zero on its boundary. So ``phi`` reaches its maximum over the closure of an
aspect ``C`` inside ``C``, at a point where ``grad log phi = sum_j grad g_j / g_j = 0``.

Each box of the subdivision (a leaf) is, for each sign, proved to be one of

- ``FREE``: every ``g_j > 0`` on the closed box; the box (convex) lies in one aspect;
- ``BLOCKED``: some ``g_j <= 0`` on the whole box: no point of ``F``;
- ``REGULAR``: a direction ``v`` with ``sum_j (grad g_j . v) / g_j > 0`` at every point of the
  box in ``F`` (each ``g_j`` not proved positive has ``grad g_j . v > 0`` on the box, and the sum of
  the lower bounds is positive): no maximum of ``phi`` there;
- ``UNRESOLVED``: none of these, at the finest level allowed.

A *region* is a component of the non-``BLOCKED`` leaves under face adjacency (two boxes sharing a
piece of face of positive measure). Then:

1. two face-adjacent ``FREE`` leaves lie in one aspect (their union is connected and free);
2. an aspect lies in one region: a path in ``F`` meets only non-``BLOCKED`` leaves, and the leaves
   holding a point are face-connected round it (a small sphere about the point, less finitely many
   points, is connected); so two regions are separated by a wall of ``BLOCKED`` leaves;
3. if no leaf is ``UNRESOLVED``, every aspect holds a ``FREE`` leaf (the leaf of its maximum is
   neither ``BLOCKED`` nor ``REGULAR``).

Hence when no leaf is ``UNRESOLVED`` and the ``FREE`` leaves of every region form at most one
face-connected piece, **the aspects are exactly the regions that hold a FREE leaf**: the count is
a theorem, each aspect proved connected (a chain of free boxes through its maximum... and every
other free point, by 3) and separated (by 2). Where a region holds several pieces the subdivision
is refined there (a thin passage becomes a chain of free boxes, a thin wall a band of blocked
ones), and where the budget runs out the count is reported as not proved, with what was left.

Boxes are indexed on a dyadic lattice: a leaf ``(k, i, j)`` (``(k, l, i, j)`` in the joint space)
is cell ``(i, j)`` of the grid with ``base * 2^k`` cells per axis; a split halves every axis. The
refinement is driven by a count of box evaluations, never by the clock: the same input gives the
same boxes.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from itertools import product
from typing import Iterable, Sequence

import flint

from ..core.balls import arb_q, working_digits
from ..core.checks import Limits
from ..core.geometry import Geometry
from ..core.graphs import path_to, union_root
from .cells import BOX_DIGITS, ConfigurationMap, exact

# a leaf's status for one sign (small integers: the tables hold one per box and sign)
BLOCKED, UNRESOLVED, REGULAR, FREE = 0, 1, 2, 3
STATUS_NAMES = {BLOCKED: "blocked", UNRESOLVED: "unresolved", REGULAR: "regular", FREE: "free"}

BASE_CELLS = 16                 # cells per side of the torus at the start
MAX_LEVEL = 16                  # halvings per axis: the finest boxes 360 / 2^20, 0.00034 degrees
FRONT_DEPTH = 2                 # a box marked for a pair is split this many times over in a round
MAX_BOXES = {2: 200_000, 3: 30_000}     # box evaluations allowed (the budget), per dimension


@dataclass(frozen=True)
class Constraint:
    """``g = sign * q + offset``: ``q`` one of the configuration map's quantities (``D`` for
    ``Delta``, ``R2``, ``R3`` the squared legs, ``r`` the coordinate ``rho1``)."""

    q: str
    sign: int
    offset: Fraction


def constraints(s: int, limits: Limits | None, joint: bool) -> list[Constraint]:
    """The functions whose positivity defines the free set of sign ``s`` (module docstring).

    >>> [c.q for c in constraints(1, Limits(Fraction(0), Fraction(3)), False)]
    ['D', 'R2', 'R3']
    """
    out = [Constraint("D", s, Fraction(0))]
    if limits is not None:
        for q in ("R2", "R3"):
            if limits.lo > 0:            # with lo = 0, rho_i > 0 follows from Delta != 0
                out.append(Constraint(q, 1, -limits.lo ** 2))
            out.append(Constraint(q, -1, limits.hi ** 2))
    if joint:
        out += [Constraint("r", 1, -limits.lo), Constraint("r", -1, limits.hi)]
    return out


@dataclass
class Region:
    """A component of the non-blocked leaves of one sign and the pieces of its free leaves."""

    sign: int
    leaves: list                        # keys, sorted
    pieces: dict                        # piece root -> its free leaves (sorted)
    unresolved: int                     # leaves of the region not decided

    @property
    def free(self) -> list:
        return [k for p in self.pieces.values() for k in p]


@dataclass
class Analysis:
    """The regions of both signs at the current subdivision."""

    regions: dict                       # sign -> list[Region], in a canonical order
    region_of: dict                     # sign -> {leaf: index in regions[sign]}
    piece_of: dict                      # sign -> {free leaf: piece root}
    unresolved: dict                    # sign -> number of unresolved leaves

    def count_proved(self) -> bool:
        return (not any(self.unresolved.values())
                and all(len(r.pieces) <= 1 for rs in self.regions.values() for r in rs))


class Subdivision:
    """The subdivision of ``space``: a slice's torus (``space`` its ``rho1``) or the joint
    space (``space = (lo, hi)``, the stroke of ``rho1``) into boxes on a dyadic lattice, every leaf classified for
    both signs. A leaf is split in two along one axis: the one that contributes most to the
    width of its undecided enclosures (else the widest, angles in radians and ``rho1`` relative
    to its size). A leaf's key is ``(lo_0, .., lo_{d-1}, hi_0, .., hi_{d-1})`` on the finest
    lattice (``base`` cells per axis times ``2^max_level``); the axes are ``(alpha, theta1)``
    or ``(rho1, alpha, theta1)``."""

    def __init__(self, g: Geometry, space, limits: Limits | None, base: int = BASE_CELLS,
                 max_level: int = MAX_LEVEL, max_boxes: int | None = None):
        self.g, self.limits = g, limits
        self.cm = ConfigurationMap(g)
        self.joint = isinstance(space, tuple)
        if self.joint:
            self.r_lo, self.r_hi = (Fraction(x) for x in space)
            mid = (self.r_lo + self.r_hi) / 2
            # rho1 cells about as fine, relative to rho1, as the angle cells are in radians
            layers = max(1, math.ceil(float((self.r_hi - self.r_lo) / mid) * base / (2 * math.pi)))
            self.base = (layers, base, base)
            self.periodic = (False, True, True)
            self._scale = (float(1 / mid), 1.0, 1.0)
        else:
            self.r_lo = self.r_hi = Fraction(space)
            self.base = (base, base)
            self.periodic = (True, True)
            self._scale = (1.0, 1.0)
        self.dim = len(self.base)
        self.max_level = max_level
        self.cell = 1 << max_level                   # a base cell on the finest lattice
        self.M = tuple(n << max_level for n in self.base)
        self.max_boxes = MAX_BOXES[self.dim] if max_boxes is None else max_boxes
        self.cons = {s: constraints(s, limits, self.joint) for s in (1, -1)}
        self._cons: dict = {}                # sign -> [(q, sign, offset ball)] at BOX_DIGITS
        self.evaluations = 0
        self.status: dict[tuple, tuple[int, int]] = {}      # leaf -> (status +1, status -1)
        self.inner: dict[tuple, tuple[int, int]] = {}       # split box -> (axis, middle)
        self._weights: dict[tuple, tuple] = {}               # leaf -> per-axis uncertainty
        self.split_count = 0
        self._adj: dict[tuple, list] = {}
        with working_digits(BOX_DIGITS):
            self._setup_balls()
            c = self.cell
            for idx in product(*(range(n) for n in self.base)):
                key = (*(i * c for i in idx), *((i + 1) * c for i in idx))
                self.status[key] = self._classify(key)

    # --- geometry of the leaves ------------------------------------------------------------

    def _setup_balls(self):
        if getattr(self, "_prec", None) == flint.ctx.prec:
            return
        self._prec = flint.ctx.prec
        self._trig: dict = {}            # lattice interval of an angle (or of phi) -> (cos, sin)
        self._pi = flint.arb.pi()
        self._cons = {s: [(c.q, c.sign, arb_q(c.offset), c) for c in cs]
                      for s, cs in self.cons.items()}
        self._rho1 = arb_q(self.r_lo)

    def _angle(self, u: int, m: int) -> flint.arb:
        return self._pi * (2 * u - m) / m            # -pi + 2 pi u / m

    def _rho(self, u: int) -> Fraction:
        return self.r_lo + (self.r_hi - self.r_lo) * Fraction(u, self.M[0])

    def box(self, key) -> tuple:
        """``(rho1, alpha, theta1)`` balls of a closed leaf (at the working precision)."""
        return self._balls(key, centre=False)

    def box_centre(self, key) -> tuple:
        """The leaf's exact centre as balls ``(rho1, alpha, theta1)``."""
        return self._balls(key, centre=True)

    def _balls(self, key, centre: bool) -> tuple:
        d = self.dim
        out = []
        for ax in range(d):
            lo, hi = key[ax], key[d + ax]
            if self.joint and ax == 0:
                out.append(arb_q((self._rho(lo) + self._rho(hi)) / 2) if centre else
                           arb_q(self._rho(lo)).union(arb_q(self._rho(hi))))
            else:
                m = self.M[ax]
                out.append(self._pi * (lo + hi - m) / m if centre else
                           self._angle(lo, m).union(self._angle(hi, m)))
        if not self.joint:
            out.insert(0, self._rho1)
        return tuple(out)

    def box_trig(self, key, centre: bool = False) -> tuple:
        """:meth:`ConfigurationMap.trig` of the leaf (or of its centre), from a cache: the
        angle intervals repeat along rows and columns of leaves, and ``phi = theta1 - alpha``
        ranges over ``[t_lo - a_hi, t_hi - a_lo]``."""
        d = self.dim
        a0, a1, t0, t1 = key[d - 2], key[2 * d - 2], key[d - 1], key[2 * d - 1]
        m = self.M[-1]
        tc = self._trig
        out = []
        for name, lo, hi in ((0, a0, a1), (0, t0, t1), (1, t0 - a1, t1 - a0)):
            ck = (name, lo, hi, centre)
            got = tc.get(ck)
            if got is None:
                if name:                         # phi: a difference of angles
                    x = (self._pi * (lo + hi) / m if centre else
                         (self._pi * 2 * lo / m).union(self._pi * 2 * hi / m))
                else:
                    x = (self._pi * (lo + hi - m) / m if centre else
                         self._angle(lo, m).union(self._angle(hi, m)))
                got = tc[ck] = (x.cos(), x.sin())
            out.append(got)
        (ca, sa), (c1, s1), (cp, sp) = out
        return ca, sa, c1, s1, cp, sp

    def float_box(self, key) -> list[tuple[float, float]]:
        """The leaf's ``[lo, hi]`` per axis in floats (``rho1`` first in the joint space)."""
        d = self.dim
        out = []
        for ax in range(d):
            lo, hi = key[ax], key[d + ax]
            m = self.M[ax]
            if self.joint and ax == 0:
                r0, w = float(self.r_lo), float(self.r_hi - self.r_lo)
                out.append((r0 + w * lo / m, r0 + w * hi / m))
            else:
                out.append((-math.pi + 2 * math.pi * lo / m, -math.pi + 2 * math.pi * hi / m))
        return out

    def volume(self, key) -> float:
        """The leaf's measure: square degrees (times the rho1 width in the joint space)."""
        v = 1.0
        for ax, (lo, hi) in enumerate(self.float_box(key)):
            v *= (hi - lo) if (self.joint and ax == 0) else math.degrees(hi - lo)
        return v

    def width_deg(self, key) -> float:
        """The leaf's smallest angle side, in degrees."""
        d = self.dim
        return min(360 * (key[d + ax] - key[ax]) / self.M[ax]
                   for ax in range(d) if not (self.joint and ax == 0))

    def centre(self, key) -> tuple[Fraction, Fraction, Fraction]:
        """The leaf's centre as an exact short decimal point ``(rho1, alpha, theta1)``."""
        d = self.dim
        pts = []
        for ax in range(d):
            lo, hi = key[ax], key[d + ax]
            if self.joint and ax == 0:
                pts.append((self._rho(lo) + self._rho(hi)) / 2)
            else:
                pts.append(exact(-math.pi + math.pi * (lo + hi) / self.M[ax]))
        if not self.joint:
            pts.insert(0, self.r_lo)
        return tuple(pts)

    def position(self, key) -> tuple:
        """The leaf's lower corner on the finest lattice (a canonical order of leaves)."""
        return key[:self.dim]

    def _base_key(self, idx) -> tuple:
        c = self.cell
        return (*(i * c for i in idx), *((i + 1) * c for i in idx))

    def _child(self, key, ax: int, mid: int, upper: bool) -> tuple:
        d = self.dim
        k = list(key)
        if upper:
            k[ax] = mid
        else:
            k[d + ax] = mid
        return tuple(k)

    def leaf_at(self, point) -> tuple | None:
        """The leaf holding the float point ``(rho1, alpha, theta1)`` (angles on the torus)."""
        coords = [float(x) for x in point]
        if not self.joint:
            coords = coords[1:]
        u = []
        for ax, x in enumerate(coords):
            if self.joint and ax == 0:
                f = (x - float(self.r_lo)) / float(self.r_hi - self.r_lo)
                if not 0 <= f <= 1:
                    return None
            else:
                f = ((x + math.pi) / (2 * math.pi)) % 1.0
            u.append(min(int(f * self.M[ax]), self.M[ax] - 1))
        key = self._base_key([x // self.cell for x in u])
        while key not in self.status:
            ax, mid = self.inner[key]
            key = self._child(key, ax, mid, u[ax] >= mid)
        return key

    def _quantities(self, box, trig):
        D, R2, R3 = self.cm.balls(*box, trig=trig)
        return {"D": D, "R2": R2, "R3": R3, "r": box[0]}

    def _gradients(self, key, box, trig, ctrig):
        """The quantities' values (mean-value form, intersected with the plain enclosure) and
        gradients over the box."""
        (D, R2, R3), (gD, gR2, gR3) = self.cm.gradients(*box, self.joint, trig=trig)
        grads = {"D": gD, "R2": gR2, "R3": gR3,
                 "r": [flint.arb(1 if k == 0 else 0) for k in range(self.dim)] if self.joint
                 else None}
        ctr = self.box_centre(key)
        devs = [x - c for x, c in zip(box, ctr)][(0 if self.joint else 1):]     # B - c
        cD, cR2, cR3 = self.cm.balls(*ctr, trig=ctrig)
        vals = {}
        for q, plain, c in (("D", D, cD), ("R2", R2, cR2), ("R3", R3, cR3)):
            mv = c
            for gk, dk in zip(grads[q], devs):
                mv += gk * dk
            vals[q] = plain.intersection(mv) if plain.overlaps(mv) else plain
        vals["r"] = box[0]
        cvals = {"D": cD, "R2": cR2, "R3": cR3, "r": ctr[0]}
        return vals, grads, cvals, devs

    def _values(self, s: int, vals) -> list:
        """``[(constraint, its ball over the box)]`` for sign ``s``."""
        return [(c, vals[q] + off if sg > 0 else off - vals[q]) for q, sg, off, c in self._cons[s]]

    def _sure(self, s: int, vals) -> int | None:
        gs = self._values(s, vals)
        if all(x > 0 for _, x in gs):
            return FREE
        if any(x <= 0 for _, x in gs):
            return BLOCKED
        return None

    def _regular(self, s: int, vals, grads) -> bool:
        """A direction ``v`` with ``sum_j grad g_j . v / g_j > 0`` on the box's free points:
        the axes first (a partial derivative of one sign), then the undecided constraints'
        ascent direction at the centre."""
        pos, und = [], []
        for c, x in self._values(s, vals):
            (pos if x > 0 else und).append((c.sign, grads[c.q], x))
        zero = flint.arb(0)
        for ax in range(self.dim):
            for sg in (1, -1):
                total, ok = zero, True
                for cs, g, x in und:
                    dv = g[ax] * (cs * sg)
                    if not dv > 0:
                        ok = False
                        break
                    total += flint.arb(dv.lower()) / flint.arb(x.upper())
                if not ok:
                    continue
                for cs, g, x in pos:
                    total += g[ax] * (cs * sg) / x
                if total > 0:
                    return True
        v = [0.0] * self.dim
        for cs, g, _ in und:
            gm = [cs * float(flint.arb(gk).mid()) for gk in g]
            nrm = math.sqrt(sum(x * x for x in gm)) or 1.0
            v = [a + b / nrm for a, b in zip(v, gm)]
        if not any(v):
            return False
        vb = [flint.arb(x) for x in v]

        def dot(cs, g):
            out = zero
            for gk, vk in zip(g, vb):
                out += gk * vk
            return out * cs

        total = zero
        for cs, g, x in und:
            dv = dot(cs, g)
            if not dv > 0:
                return False
            total += flint.arb(dv.lower()) / flint.arb(x.upper())
        for cs, g, x in pos:
            total += dot(cs, g) / x
        return total > 0

    def _classify(self, key, pending: bool = False) -> tuple[int, int]:
        """The leaf's status for both signs. ``pending``: its parent was neither free nor
        blocked for either sign, so the plain enclosure is skipped (the mean-value form,
        intersected with it, comes with the gradients)."""
        self.evaluations += 1
        box = self.box(key)
        trig = self.box_trig(key)
        if pending:
            out = {1: None, -1: None}
        else:
            vals = self._quantities(box, trig)
            out = {s: self._sure(s, vals) for s in (1, -1)}
        if None in out.values():
            vals, grads, cvals, devs = self._gradients(key, box, trig,
                                                       self.box_trig(key, centre=True))
            for s in (1, -1):
                if out[s] is None:
                    out[s] = self._sure(s, vals)
                    if out[s] is None and self._jointly_blocked(s, vals, grads, cvals, devs):
                        out[s] = BLOCKED
                    if out[s] is None:
                        out[s] = REGULAR if self._regular(s, vals, grads) else UNRESOLVED
            if FREE not in out.values() or UNRESOLVED in out.values():
                self._weights[key] = self._uncertainty(key, grads)
        return out[1], out[-1]

    def _jointly_blocked(self, s: int, vals, grads, cvals, devs) -> bool:
        """No free point although no single constraint is negative on the whole box: two
        undecided constraints with nearly opposite gradients (a thin wedge of the free set
        passing by) whose combination ``g_i + lambda g_j`` (``lambda > 0``, the ratio of their
        gradients' sizes) is proved ``<= 0`` on the box, by the mean-value form."""
        und = [(c, x) for c, x in self._values(s, vals) if not x > 0]
        if len(und) < 2:
            return False
        zero = flint.arb(0)
        for i in range(len(und)):
            for j in range(i + 1, len(und)):
                ci, cj = und[i][0], und[j][0]
                gi = [ci.sign * gk for gk in grads[ci.q]]
                gj = [cj.sign * gk for gk in grads[cj.q]]
                fi = [float(flint.arb(x).mid()) for x in gi]
                fj = [float(flint.arb(x).mid()) for x in gj]
                ni = math.sqrt(sum(x * x for x in fi))
                nj = math.sqrt(sum(x * x for x in fj))
                if not ni or not nj or sum(a * b for a, b in zip(fi, fj)) > -0.5 * ni * nj:
                    continue
                lam = flint.arb(ni / nj)
                centre = (ci.sign * cvals[ci.q] + self._offset(ci)
                          + lam * (cj.sign * cvals[cj.q] + self._offset(cj)))
                h = centre
                for a, b, dk in zip(gi, gj, devs):
                    h += (a + lam * b) * dk
                if h <= zero:
                    return True
        return False

    def _offset(self, c: Constraint) -> flint.arb:
        for q, sg, off, cc in self._cons[1] + self._cons[-1]:
            if cc is c:
                return off
        return arb_q(c.offset)

    def _uncertainty(self, key, grads) -> tuple:
        """Per axis: how much the box's width on it widens the enclosures (gradient bound
        times width), summed over the quantities scaled by their size."""
        d = self.dim
        w = [(key[d + ax] - key[ax]) / self.M[ax] for ax in range(d)]
        out = [0.0] * d
        for q in ("D", "R2", "R3"):
            g = grads[q]
            mags = [float(abs(flint.arb(gk)).upper()) for gk in g]
            tot = sum(m * x for m, x in zip(mags, w)) or 1.0
            for ax in range(d):
                out[ax] += mags[ax] * w[ax] / tot
        return tuple(out)

    # --- refinement ------------------------------------------------------------------------

    def split_axis(self, key) -> int | None:
        """The axis to halve (None: the leaf is at the finest lattice on every axis)."""
        d = self.dim
        widths = [key[d + ax] - key[ax] for ax in range(d)]
        ok = [ax for ax in range(d) if widths[ax] > 1]
        if not ok:
            return None
        wt = self._weights.get(key)
        if wt is not None:
            return max(ok, key=lambda ax: (wt[ax], -ax))
        return max(ok, key=lambda ax: (widths[ax] / self.M[ax] * self._scale[ax]
                                       * (1 if self.joint and ax == 0 else 2 * math.pi), -ax))

    def children(self, key) -> list[tuple]:
        ax = self.split_axis(key)
        d = self.dim
        mid = (key[ax] + key[d + ax]) // 2
        return [self._child(key, ax, mid, False), self._child(key, ax, mid, True)]

    def can_split(self, key) -> bool:
        return self.split_axis(key) is not None

    def split(self, keys: Iterable, eager: bool = True, depth: int = 1) -> int:
        """Split the leaves (those at the finest lattice stay) ``depth`` times over (the
        children that are undecided for a sign, neither free nor blocked, again), and at once
        (``eager``) the children left unresolved (they need no new analysis); returns how many
        were split. Stops before the budget of box evaluations is exceeded."""
        n = 0
        d = self.dim
        work = [(k, depth) for k in sorted(set(keys), reverse=True)]
        with working_digits(BOX_DIGITS):
            self._setup_balls()
            while work:
                key, left = work.pop()
                if key not in self.status:
                    continue
                ax = self.split_axis(key)
                if ax is None:
                    continue
                if self.evaluations + 2 > self.max_boxes:
                    break
                pending = self.status.pop(key)
                pending = BLOCKED not in pending and FREE not in pending
                self._weights.pop(key, None)
                mid = (key[ax] + key[d + ax]) // 2
                self.inner[key] = (ax, mid)
                kids = [self._child(key, ax, mid, False), self._child(key, ax, mid, True)]
                self._update_neighbours(key, kids)
                for ch in kids:
                    self.status[ch] = self._classify(ch, pending)
                for ch in reversed(kids):
                    st = self.status[ch]
                    if eager and UNRESOLVED in st:
                        work.append((ch, 1))
                    elif left > 1 and any(x in (REGULAR, UNRESOLVED) for x in st):
                        work.append((ch, left - 1))
                n += 1
        self.split_count += n
        return n

    @property
    def exhausted(self) -> bool:
        return self.evaluations + 2 > self.max_boxes

    # --- adjacency and regions -------------------------------------------------------------

    def _neighbours(self, key, ax: int, step: int) -> list[tuple]:
        """The leaves across the leaf's face on the ``step`` (+1 or -1) side of axis ``ax``:
        those holding the lattice layer just beyond the face and overlapping the leaf's other
        sides (a descent of the split tree from the base cells)."""
        d, M = self.dim, self.M[ax]
        u = key[d + ax] if step > 0 else key[ax] - 1          # the layer beyond the face
        if not 0 <= u < M:
            if not self.periodic[ax]:
                return []
            u %= M
        c = self.cell
        ranges = []
        for b in range(d):
            if b == ax:
                ranges.append((u // c,))
            else:
                ranges.append(range(key[b] // c, (key[d + b] - 1) // c + 1))
        out, stack = [], [self._base_key(idx) for idx in product(*ranges)]
        while stack:
            node = stack.pop()
            if node in self.status:
                if node != key:
                    out.append(node)
                continue
            bx, mid = self.inner[node]
            for upper in (False, True):
                ch = self._child(node, bx, mid, upper)
                lo, hi = ch[bx], ch[d + bx]
                if bx == ax:
                    if lo <= u < hi:
                        stack.append(ch)
                elif lo < key[d + bx] and hi > key[bx]:
                    stack.append(ch)
        return out

    def neighbours(self, key) -> list[tuple]:
        """Every face neighbour of a leaf (kept up to date by :meth:`split`)."""
        got = self._adj.get(key)
        if got is None:
            got = []
            for ax in range(self.dim):
                for step in (1, -1):
                    for nb in self._neighbours(key, ax, step):
                        if nb not in got:
                            got.append(nb)
            self._adj[key] = got
        return got

    def touch(self, a, b) -> bool:
        """The boxes share a piece of face of positive measure (the seams wrapped)."""
        d = self.dim
        touching = 0
        for ax in range(d):
            lo1, hi1, lo2, hi2 = a[ax], a[d + ax], b[ax], b[d + ax]
            if hi1 > lo2 and hi2 > lo1:
                continue                                  # overlap on this axis
            M = self.M[ax]
            if self.periodic[ax] and (hi1 > lo2 - M and hi2 - M > lo1
                                      or hi1 > lo2 + M and hi2 + M > lo1):
                continue
            if hi1 == lo2 or lo1 == hi2 or (self.periodic[ax] and
                                              (hi1 == lo2 + M or lo1 == hi2 - M
                                               or hi1 == lo2 - M or lo1 == hi2 + M)):
                touching += 1
                if touching > 1:
                    return False
                continue
            return False
        return touching == 1

    def _update_neighbours(self, key, kids):
        """The adjacency after ``key`` is split into ``kids``: only its own neighbours change
        (each child touches its sibling and those of them it faces)."""
        old = self.neighbours(key)
        del self._adj[key]
        for ch in kids:
            self._adj[ch] = [k for k in kids if k != ch] + [n for n in old if self.touch(ch, n)]
        for n in old:
            lst = self._adj.get(n)
            if lst is None:
                continue
            lst.remove(key)
            lst += [ch for ch in kids if self.touch(ch, n)]

    def edges(self) -> list[tuple]:
        return [(a, b) for a in self.status for b in self.neighbours(a) if a < b]

    @property
    def adjacency(self) -> dict:
        for k in self.status:
            self.neighbours(k)
        return self._adj

    def analyse(self) -> Analysis:
        keys = list(self.status)
        index = {k: n for n, k in enumerate(keys)}
        edges = [(index[a], index[b]) for a in keys for b in self.neighbours(a) if a < b]
        sts = [self.status[k] for k in keys]
        regions, region_of, piece_of, unresolved = {}, {}, {}, {}
        for n, s in enumerate((1, -1)):
            col = [st[n] for st in sts]
            reg, piece = list(range(len(keys))), list(range(len(keys)))

            for a, b in edges:
                ca, cb = col[a], col[b]
                if ca and cb:                             # neither blocked
                    ra, rb = union_root(reg, a), union_root(reg, b)
                    if ra != rb:
                        reg[max(ra, rb)] = min(ra, rb)
                    if ca == FREE and cb == FREE:
                        ra, rb = union_root(piece, a), union_root(piece, b)
                        if ra != rb:
                            piece[max(ra, rb)] = min(ra, rb)
            groups: dict = {}
            for i, c in enumerate(col):
                if c:
                    groups.setdefault(union_root(reg, i), []).append(i)
            rs = []
            pof = {}
            for members in groups.values():
                pieces: dict = {}
                und = 0
                for i in members:
                    if col[i] == FREE:
                        root = keys[union_root(piece, i)]
                        pieces.setdefault(root, []).append(keys[i])
                        pof[keys[i]] = root
                    elif col[i] == UNRESOLVED:
                        und += 1
                rs.append(Region(s, [keys[i] for i in members], pieces, und))
            # canonical order: regions with free leaves first, by their first free leaf
            rs.sort(key=lambda r: (0, min(map(self.position, r.free))) if r.pieces
                    else (1, min(map(self.position, r.leaves))))
            regions[s] = rs
            region_of[s] = {k: i for i, r in enumerate(rs) for k in r.leaves}
            piece_of[s] = pof
            unresolved[s] = sum(r.unresolved for r in rs)
        return Analysis(regions, region_of, piece_of, unresolved)

    def count_marks(self, an: Analysis) -> set:
        """The leaves to split for the count to become a theorem: the unresolved ones, and,
        in every region whose free leaves form several pieces, the undecided leaves where the
        pieces' neighbourhoods meet (a thin passage or a thin wall lies there)."""
        marks = set()
        for n, s in enumerate((1, -1)):
            for r in an.regions[s]:
                if r.unresolved:
                    marks.update(k for k in r.leaves if self.status[k][n] == UNRESOLVED)
                if len(r.pieces) > 1:
                    marks |= self.meeting_front(an, r)
        return {k for k in marks if self.can_split(k)}

    def meeting_front(self, an: Analysis, region: Region, pieces: Sequence | None = None) -> set:
        """The undecided leaves of ``region`` next to where the neighbourhoods of its free
        pieces meet (a breadth-first search from every piece at once through the region)."""
        n = 0 if region.sign == 1 else 1
        label, front = {}, []
        roots = list(region.pieces) if pieces is None else list(pieces)
        for p in roots:
            for k in region.pieces[p]:
                label[k] = p
                front.append(k)
        members = an.region_of[region.sign]
        idx = members[region.leaves[0]]
        adj = self.adjacency
        while front:
            nxt = []
            for k in front:
                for nb in adj.get(k, ()):
                    if nb not in label and members.get(nb) == idx:
                        label[nb] = label[k]
                        nxt.append(nb)
            front = nxt
        marks = set()
        for k, lab in label.items():
            for nb in adj.get(k, ()):
                if label.get(nb, lab) != lab:
                    for x in (k, nb):
                        if self.status[x][n] != FREE:
                            marks.add(x)
                            marks.update(y for y in adj.get(x, ())
                                         if members.get(y) == idx and self.status[y][n] != FREE)
        return marks

    def _centre_float(self, key) -> list[float]:
        d = self.dim
        return [self._scale[ax] * (2 * math.pi if not (self.joint and ax == 0) else
                                   float(self.r_hi - self.r_lo))
                * (key[ax] + key[d + ax]) / (2 * self.M[ax]) for ax in range(d)]

    def _distance(self, a, b) -> float:
        """The distance of two leaves' centres (angles in radians round the torus, ``rho1``
        relative to its size)."""
        ca, cb = self._centre_float(a), self._centre_float(b)
        out = 0.0
        for ax, (x, y) in enumerate(zip(ca, cb)):
            dx = abs(x - y)
            if self.periodic[ax]:
                dx = min(dx, 2 * math.pi - dx)
            out += dx * dx
        return math.sqrt(out)

    def cheapest_path(self, an: Analysis, sign: int, start, goal,
                      penalty: float = 4.0) -> list | None:
        """The cheapest chain of face-adjacent leaves of one region from ``start`` to ``goal``
        (Dijkstra: centre-to-centre lengths, the undecided leaves ``penalty`` times dearer):
        where a motion most likely passes, so where to refine for it."""
        import heapq
        n = 0 if sign == 1 else 1
        reg = an.region_of[sign].get(start)
        if reg is None or an.region_of[sign].get(goal) != reg:
            return None
        members = an.region_of[sign]
        dist, prev = {start: 0.0}, {start: None}
        heap = [(0.0, start)]
        while heap:
            d, k = heapq.heappop(heap)
            if k == goal:
                break
            if d > dist[k]:
                continue
            for nb in self.neighbours(k):
                if members.get(nb) != reg:
                    continue
                w = self._distance(k, nb) * (1.0 if self.status[nb][n] == FREE else penalty)
                nd = d + w
                if nd < dist.get(nb, math.inf):
                    dist[nb], prev[nb] = nd, k
                    heapq.heappush(heap, (nd, nb))
        return path_to(prev, goal)

    def free_path(self, an: Analysis, sign: int, start, goal) -> list | None:
        """A shortest chain of face-adjacent free leaves from ``start`` to ``goal``."""
        n = 0 if sign == 1 else 1
        if an.piece_of[sign].get(start) is None or \
                an.piece_of[sign].get(start) != an.piece_of[sign].get(goal):
            return None
        adj = self.adjacency
        prev, front = {start: None}, [start]
        while front and goal not in prev:
            nxt = []
            for k in front:
                for nb in sorted(adj.get(k, ()), key=self.position):
                    if nb not in prev and self.status[nb][n] == FREE:
                        prev[nb] = k
                        nxt.append(nb)
            front = nxt
        return path_to(prev, goal)

    def face_point(self, a, b) -> tuple:
        """An exact point on the face shared by the adjacent leaves ``a`` and ``b``: the middle
        of the shared piece, ``(rho1, alpha, theta1)``, its angles next to ``a``'s."""
        d = self.dim
        out = []
        for ax in range(d):
            lo1, hi1, lo2, hi2 = a[ax], a[d + ax], b[ax], b[d + ax]
            M = self.M[ax]
            if self.periodic[ax]:                     # bring b's interval next to a's
                shift = M * round(((lo1 + hi1) - (lo2 + hi2)) / (2 * M))
                lo2, hi2 = lo2 + shift, hi2 + shift
            u2 = max(lo1, lo2) + min(hi1, hi2)        # twice the middle of the overlap
            if self.joint and ax == 0:
                out.append((self._rho(0) + (self.r_hi - self.r_lo) * Fraction(u2, 2 * M)))
            else:
                out.append(exact(-math.pi + math.pi * u2 / M))
        if not self.joint:
            out.insert(0, self.r_lo)
        return tuple(out)


def describe_leaf(sub: Subdivision, key) -> str:
    """A leaf for a message: its centre in degrees and its width."""
    fb = sub.float_box(key)
    parts = []
    names = ("rho1", "alpha", "theta1") if sub.joint else ("alpha", "theta1")
    for name, (lo, hi), ax in zip(names, fb, range(sub.dim)):
        if sub.joint and ax == 0:
            parts.append(f"{name} = {(lo + hi) / 2:.6g}")
        else:
            parts.append(f"{name} = {math.degrees((lo + hi) / 2):.4f}")
    return f"({', '.join(parts)} degrees; box {sub.width_deg(key):.3g} degrees wide)"


def refine(sub: Subdivision, wanted=None, log=None, prepare=None) -> Analysis:
    """Split the subdivision until ``wanted(analysis)`` (the leaves another question needs
    split: the planner's pairs, the anchors) is empty and the count of aspects is a theorem,
    or the budget ends; ``wanted`` goes first (a pair is settled before the count is proved).
    ``prepare()`` runs before each analysis (it may split leaves: the anchors' own).
    Returns the last analysis; ``log`` receives a line per round (progress)."""
    rounds = 0
    while True:
        if prepare is not None:
            prepare()
        an = sub.analyse()
        marks = set() if wanted is None else {k for k in wanted(an) if sub.can_split(k)}
        what = "pairs"
        if not marks:
            marks, what = sub.count_marks(an), "count"
        if not marks or sub.exhausted:
            return an
        rounds += 1
        if log is not None:
            log(f"subdivision round {rounds} ({what}): {len(sub.status)} boxes, "
                f"{sub.evaluations} evaluated, splitting {len(marks)}")
        if sub.split(marks, eager=what == "count", depth=FRONT_DEPTH if what == "pairs" else 1) == 0:
            return an


def unsettled(sub: Subdivision, an: Analysis) -> str:
    """What keeps the count from being a theorem ('' when it is one)."""
    parts = []
    for n, s in enumerate((1, -1)):
        sg = "+" if s > 0 else "-"
        und = [k for r in an.regions[s] for k in r.leaves if sub.status[k][n] == UNRESOLVED]
        if und:
            parts.append(f"{len(und)} box(es) of sign {sg} undecided, e.g. at "
                         f"{describe_leaf(sub, min(und, key=sub.position))}")
        for r in an.regions[s]:
            if len(r.pieces) > 1:
                front = sub.meeting_front(an, r)
                where = (f" near {describe_leaf(sub, min(front, key=sub.position))}"
                         if front else "")
                parts.append(f"a region of sign {sg} whose free boxes form {len(r.pieces)} "
                             f"pieces: the passage or wall between them{where} was not settled")
    if not parts:
        return ""
    why = ("the budget of box evaluations ran out" if sub.exhausted
           else "the finest boxes were reached")
    return f"{why} ({sub.evaluations} evaluated): " + "; ".join(parts)
