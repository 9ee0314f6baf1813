"""Joint limits without singularity: the largest singularity-free cube, box and common
stroke of the joint space ``(rho1, rho2, rho3)``, proved from both sides.

**The surface.** A configuration is ``x = (rho1, alpha, theta1)`` (:mod:`rpr3alg.maps.cells`),
the inverse kinematics ``x -> rho(x) = (rho1, rho2, rho3)``, and ``Delta`` has the sign of
``det d(rho2, rho3)/d(alpha, theta1) = Delta / (rho2 rho3)``. The singularity surface ``S`` is
the image of the singular configurations: ``Delta = 0`` with every leg of positive length.
``Delta`` also vanishes where a leg has length 0 (``B_i = A_i``; ``Delta`` has the factors
``|B2 - A2|`` and ``|B3 - A3|`` in effect, and ``rho1`` exactly, the polar coordinates of
``B1``), but there ``rho_i`` is not differentiable and the point maps to the plane
``rho_i = 0``: such points are no singularities of the manipulator in this sense, and they
never matter here because every box is kept inside ``rho_i > 0`` (its closure too). A box of
the joint space is *free* when no point of ``S`` lies in the closed box.

**Gauges.** Every question here is a minimum over the singular configurations: the cube
centred at ``c`` is free exactly for half-widths below ``r* = min { max_k |rho_k(x) - c_k| :
x singular }`` (the L-infinity distance from ``c`` to ``S``), and a box grown face by face is
free until the smallest *excess* of a singular point over its moving faces. So one engine,
:class:`_Search`, minimises ``m(x) = max_i p_i(rho(x))`` (``p_i`` affine: the pieces) over the
singular ``x`` that satisfy affine constraints ``g_j(rho(x)) >= 0`` (the frozen faces):

- **upper bound**: a *witness*, a certified singular point. ``Delta`` takes proved opposite
  signs at the two exact ends of a short segment of configurations, so it vanishes between
  (it is continuous); the segment's box encloses the point's joint values, every leg of
  positive length there, and ``m`` is at most the box's upper bound of ``max_i p_i``;
- **lower bound**: an adaptive subdivision of ``[rho1_lo, rho1_hi] x torus`` (the rest of the
  configuration space has ``m`` above the upper bound already: ``|rho1 - c1|`` is one of the
  pieces), every box of it, in balls, either has ``Delta`` of one sign (no singular point),
  breaks a constraint everywhere, or has a proved lower bound ``lb`` of ``m`` over its singular
  points; the smallest ``lb`` bounds ``r*`` below. The bound ``lb`` is the better of the plain
  enclosure of ``max_i p_i`` and a *Lagrangian* one: on the box's singular points,
  ``m >= sum_i w_i p_i + sum_j mu_j g_j + lambda Delta`` for any ``w >= 0`` with ``sum w = 1``,
  ``mu >= 0`` and any ``lambda`` (there ``Delta = 0`` and ``g_j >= 0``), and with the multipliers
  chosen at the box's centre to make this combination stationary (the KKT conditions of the
  minimum) its mean-value enclosure is tight to second order in the box's width. Boxes near a
  minimum then need widths of about ``sqrt(tol)`` only, not ``tol``;
- boxes are split in two along the axis that contributes most to their enclosures' widths,
  the box of smallest ``lb`` first (best-first branch and bound), until the bounds meet the
  tolerance. The work is counted in box evaluations (a budget), never in seconds: the same
  input gives the same boxes and the same bounds.

The subdivision *is* the bisection on ``r`` of the brief, done on all boxes at once: its last
state proves that the cube of half-width ``r_lo`` is free (every box has ``Delta`` of one sign
or its singular points map outside that cube), and the witness that the cube of half-width
``r_hi`` is not.

**Scale.** The problem is homogeneous in lengths. Everything is computed on the geometry
divided by its length scale (an exact power of ten, :func:`rpr3alg.core.scale.length_scale`),
so a geometry scaled by ``10^k`` gives bit-identical work and the same answer times ``10^k``.

**Modes.** The workspace ``W`` (the joint points with an assembly mode) is closed, and its
boundary in ``rho > 0`` lies in ``S``: at a regular configuration the inverse kinematics is a
local diffeomorphism, so its image covers a neighbourhood. Hence a free box (connected) that
holds one point of ``W`` lies inside ``W``, and the number of assembly modes is constant over it
(the inverse kinematics is a proper local diffeomorphism over it, a covering): it is counted
once, at the box's centre, by the certified direct kinematics
(:func:`rpr3alg.steps.direct_kinematics.count_assembly_modes`). A box without modes is free but
useless (no configuration reaches it).
"""
from __future__ import annotations

import bisect
import heapq
import math
import sys
import time
from dataclasses import dataclass
from fractions import Fraction

import flint
import numpy as np

from ..core.balls import arb_q, exact_point, working_digits
from ..core.checks import (TOLERANCE_RANGE, geometry_argument, leg_length, tolerance_argument,
                           whole_number)
from ..core.errors import CertificationError, ConfigError, LimitError
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from ..core.scale import length_scale, sqrt_bounds
from ..maps.cells import BOX_DIGITS, ConfigurationMap
from .report import CSV_COLUMNS, NAMES, csv_rows, json_dict

WITNESS_DIGITS = 30               # precision of the witnesses' balls
DEFAULT_TOLERANCE = "1e-6"        # r_hi / r_lo at most 1 + tolerance
MAX_BOXES = 200_000               # box evaluations allowed per search (the budget)
MAX_WITNESSES = 40_000            # the common stroke's witnesses (cones), at most
BASE_CELLS = 4                    # cells per side of the torus at the start
LATTICE_BITS = 96                 # the boxes' corners: multiples of 2^-96 (lengths, turns)
# the probes of a box for witnesses: its corners (indices 0-7) and its centre (8); segments
# along the 12 edges and from the centre to each corner
_CORNERS = [(i, j, k) for i in (0, 1) for j in (0, 1) for k in (0, 1)]
_SEGMENTS = ([(u, v) for u in range(8) for v in range(u + 1, 8)
              if sum(x != y for x, y in zip(_CORNERS[u], _CORNERS[v])) == 1]
             + [(8, u) for u in range(8)])
STROKE_SLICES = 96                # float slices of the first cones of the common stroke
STROKE_GRID = 128                 # ... n x n on the torus
SEARCH_REACH = 1000.0             # normalised lengths: beyond, a face moves without end
MV_CELLS = 32                     # boxes wider than 1/16 turn skip the mean-value forms
POLISH_WIDTH = 0.05                # boxes at most this wide (radians, normalised lengths)
                                  # start Newton's method on their KKT system
RESULT_DIGITS = 15                # significant digits of the reported exact bounds

Point = tuple[Fraction, Fraction, Fraction]          # (rho1, alpha, theta1), exact


# --- results ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class Witness:
    """Why a box cannot be larger. ``kind = "singular"``: a certified singular point, the zero
    of ``Delta`` on the segment between the exact configurations ``ends`` (``(rho1, alpha,
    theta1)``, angles in radians; ``Delta`` has the proved signs ``signs`` there), with joint
    values in the balls ``rho``; ``kind = "boundary"``: the plane ``rho_k = 0`` (the box must
    stay in ``rho > 0``). ``face`` names the face it limits (``rho2+``: the upper face of
    ``rho2``), ``bound`` is a proved upper bound of its gauge (for a cube: its L-infinity
    distance from the centre)."""

    kind: str
    face: str
    bound: Fraction
    ends: tuple[Point, Point] | None = None
    rho: tuple[flint.arb, flint.arb, flint.arb] | None = None
    signs: tuple[int, int] | None = None

    def as_dict(self) -> dict:
        """A JSON-ready form (exact rationals as ``p/q`` text, balls as arb's text)."""
        out = {"kind": self.kind, "face": self.face, "bound": _text(self.bound),
               "bound_float": float(self.bound)}
        if self.ends is not None:
            out["ends"] = [[_text(x) for x in e] for e in self.ends]
            out["rho"] = [x.str(20, radius=True) for x in self.rho]
            out["rho_float"] = [float(x.mid()) for x in self.rho]
            out["delta_signs"] = list(self.signs)
        return out


@dataclass
class JointLimits:
    """A proved singularity-free box of the joint space: ``rho_k`` in ``[lower_k, upper_k]``
    (exact rationals; the closed box holds no point of the singularity surface).

    ``r_lo, r_hi``: the two-sided bound of the searched quantity (the cube's half-width, the
    stroke's half-width; for a box, of the last face's push): the answer ``r_lo`` is proved,
    and ``r_hi`` is reached by a witness. ``modes``: the number of assembly modes, the same at
    every point of the box (certified at ``centre``), 0 when the box lies outside the
    workspace. ``optimum``: ``"global"`` when no larger answer exists (within the tolerance),
    ``"local"`` otherwise (the box: no face can be pushed out, but another box may be larger).
    ``proof``: what the subdivisions did (boxes evaluated, the budget, their outcome)."""

    shape: str
    lower: tuple[Fraction, Fraction, Fraction]
    upper: tuple[Fraction, Fraction, Fraction]
    r_lo: Fraction
    r_hi: Fraction
    modes: int
    centre: tuple[Fraction, Fraction, Fraction]
    witnesses: list[Witness]
    proof: dict
    seconds: float
    optimum: str
    note: str = ""

    @property
    def volume(self) -> Fraction:
        v = Fraction(1)
        for lo, hi in zip(self.lower, self.upper):
            v *= hi - lo
        return v

    def as_dict(self) -> dict:
        return {"shape": self.shape, "optimum": self.optimum, "note": self.note,
                "box": {n: [_text(lo), _text(hi)] for n, lo, hi in
                        zip(NAMES, self.lower, self.upper)},
                "box_float": {n: [float(lo), float(hi)] for n, lo, hi in
                              zip(NAMES, self.lower, self.upper)},
                "r_lo": _text(self.r_lo), "r_hi": _text(self.r_hi),
                "modes": self.modes, "centre": [_text(x) for x in self.centre],
                "witnesses": [w.as_dict() for w in self.witnesses],
                "proof": self.proof, "seconds": self.seconds}


def _text(x: Fraction) -> str:
    try:
        return canonical_decimal(x)
    except ValueError:
        return f"{x.numerator}/{x.denominator}"


# --- small exact helpers -----------------------------------------------------------------------

def _down(x: flint.arb) -> float:
    """A float at most every point of the ball."""
    return math.nextafter(float(x.lower()), -math.inf)


def _up(x: flint.arb) -> float:
    return math.nextafter(float(x.upper()), math.inf)


def _round(x: Fraction, up: bool, digits: int = RESULT_DIGITS) -> Fraction:
    """``x`` rounded outward to ``digits`` significant decimals (a short exact decimal)."""
    if x == 0:
        return x
    k = digits - 1 - math.floor(math.log10(abs(float(x))))
    q = x * Fraction(10) ** k
    n = math.ceil(q) if up else math.floor(q)
    return Fraction(n) / Fraction(10) ** k


def _sqrt_ball(R: flint.arb) -> flint.arb:
    """``sqrt`` of a ball around a square (a ball reaching below 0 gives ``[0, sqrt(hi)]``)."""
    if R > 0:
        return R.sqrt()
    hi = R.upper()
    return flint.arb(0).union(hi.sqrt()) if hi > 0 else flint.arb(0)


def _normalised(g: Geometry) -> tuple[Geometry, Fraction]:
    """``g`` divided by its length scale ``L`` (a power of ten), and ``L``."""
    L = length_scale(g, Fraction(0))
    return Geometry(name=g.name, **{k: v / L for k, v in g.values().items()}), L


# --- the engine ------------------------------------------------------------------------------

@dataclass(frozen=True)
class _Affine:
    """``sigma * rho_k + offset`` (``k`` 0, 1, 2 for ``rho1, rho2, rho3``), in normalised units;
    ``face`` names the face it measures."""

    k: int
    sigma: int
    offset: Fraction
    face: str


@dataclass
class _Outcome:
    kind: str                   # "regular", "infeasible", "far", "live"
    lb: float = math.inf
    axis: int = 0
    active: tuple | None = None         # the Lagrangian bound's active set and multipliers


class _Search:
    """Minimise ``max_i p_i(rho(x))`` over the singular configurations ``x`` with
    ``g_j(rho(x)) >= 0`` and ``rho1`` in ``domain`` (module docstring). ``tol``: stop when
    ``ub - lb <= tol * max(lb, base)``. Normalised units throughout."""

    def __init__(self, gn: Geometry, pieces: list[_Affine], cons: list[_Affine],
                 domain: tuple[Fraction, Fraction], tol: float, base: float, max_boxes: int,
                 cm: ConfigurationMap | None = None):
        self.g, self.cm = gn, (cm if cm is not None else ConfigurationMap(gn))
        self.pieces, self.cons = pieces, cons
        self.domain = domain
        self.tol, self.base, self.max_boxes = tol, base, max_boxes
        self.ub = math.inf
        self.witness: Witness | None = None
        self.witnesses: list[Witness] = []
        self.evaluations = 0
        self.outcomes = {"regular": 0, "infeasible": 0, "far": 0, "split": 0}
        self.far_lb = math.inf                # the smallest lb among the boxes set aside
        self._trig: dict = {}
        self._balls: dict = {}
        self._polished: list = []
        self.polishes = 0
        self._mv_width = (1 << LATTICE_BITS) // MV_CELLS
        self._heap: list = []
        self._seq = 0

    # the thresholds
    def _enough(self, lb: float) -> bool:
        """``lb`` is within the tolerance of the upper bound."""
        return self.ub - lb <= self.tol * max(lb, self.base)

    # balls of the lattice: a box is six integers, rho1 in units of 2^-K (normalised lengths)
    # and the angles in turns of 2^-K (the angle pi (2u - 1)); a split point needs no exact
    # middle (the mean-value forms hold about any point of the box)
    def _unit(self) -> flint.arb:
        key = ("unit", flint.ctx.prec)
        got = self._trig.get(key)
        if got is None:
            got = self._trig[key] = flint.arb(2) ** -LATTICE_BITS
        return got

    def _angle(self, u0: int, u1: int | None = None):
        """``(angle, cos, sin)`` of the turns ``[u0, u1]`` (``u1`` None: the point ``u0``),
        cached (intervals repeat along rows of boxes)."""
        key = (u0, u1, flint.ctx.prec)
        got = self._trig.get(key)
        if got is None:
            pi, e = flint.arb.pi(), self._unit()
            x = pi * (2 * e * u0 - 1)
            if u1 is not None:
                x = x.union(pi * (2 * e * u1 - 1))
            got = self._trig[key] = (x, x.cos(), x.sin())
        return got

    def _phi(self, v0: int, v1: int | None = None):
        """``(cos, sin)`` of ``phi = theta1 - alpha`` over ``2 pi [v0, v1]`` turns."""
        key = ("phi", v0, v1, flint.ctx.prec)
        got = self._trig.get(key)
        if got is None:
            pi, e = flint.arb.pi(), self._unit()
            x = 2 * pi * e * v0
            if v1 is not None:
                x = x.union(2 * pi * e * v1)
            got = self._trig[key] = (x.cos(), x.sin())
        return got

    def _rho1(self, n: int) -> flint.arb:
        return flint.arb(n) * self._unit()

    def _box_balls(self, box):
        r0, r1, a0, a1, t0, t1 = box
        r = self._rho1(r0).union(self._rho1(r1))
        a, ca, sa = self._angle(a0, a1)
        t, c1, s1 = self._angle(t0, t1)
        cp, sp = self._phi(t0 - a1, t1 - a0)
        return (r, a, t), (ca, sa, c1, s1, cp, sp)

    def _centre_balls(self, box):
        r0, r1, a0, a1, t0, t1 = box
        rc, ac, tc = (r0 + r1) >> 1, (a0 + a1) >> 1, (t0 + t1) >> 1
        a, ca, sa = self._angle(ac)
        t, c1, s1 = self._angle(tc)
        cp, sp = self._phi(tc - ac)
        return (self._rho1(rc), a, t), (ca, sa, c1, s1, cp, sp)

    def float_box(self, box) -> tuple[float, ...]:
        """``(rho1_lo, rho1_hi, alpha_lo, alpha_hi, theta1_lo, theta1_hi)`` in floats."""
        r0, r1, a0, a1, t0, t1 = box
        e = 2.0 ** -LATTICE_BITS
        return (r0 * e, r1 * e, math.pi * (2 * a0 * e - 1), math.pi * (2 * a1 * e - 1),
                math.pi * (2 * t0 * e - 1), math.pi * (2 * t1 * e - 1))

    # the classifier
    def _values(self, affs: list[_Affine], rho) -> list[flint.arb]:
        key = (id(affs), flint.ctx.prec)
        offs = self._balls.get(key)
        if offs is None:
            offs = self._balls[key] = [(f.k, f.sigma, arb_q(f.offset)) for f in affs]
        return [rho[k] * sg + off for k, sg, off in offs]

    def _ball(self, x: Fraction) -> flint.arb:
        """``arb_q(x)`` at the working precision, cached (offsets, ``rho1`` ends)."""
        key = (x, flint.ctx.prec)
        got = self._balls.get(key)
        if got is None:
            got = self._balls[key] = arb_q(x)
        return got

    def evaluate(self, box) -> _Outcome:
        """The box's outcome: ``regular`` (``Delta`` of one sign), ``infeasible`` (a constraint
        broken on the whole box), ``far`` (``lb`` within the tolerance of the upper bound:
        set aside, ``lb`` kept for the proof) or ``live`` (its ``lb`` and split axis)."""
        self.evaluations += 1
        (r, a, t), trig = self._box_balls(box)
        D, R2, R3 = self.cm.balls(r, a, t, trig)
        if D > 0 or D < 0:
            return _Outcome("regular")
        rho = (r, _sqrt_ball(R2), _sqrt_ball(R3))
        out = self._decide(rho, None)
        if out is not None:
            return out
        if max(box[3] - box[2], box[5] - box[4]) > self._mv_width:
            # too wide for the mean-value forms to decide anything: split on (the widest
            # angle; the other one when the angles are as wide)
            return _Outcome("live", max(_down(x) for x in self._values(self.pieces, rho)),
                            1 if box[3] - box[2] >= box[5] - box[4] else 2)
        # the mean-value forms, with the gradients over the box
        (_, R2g, R3g), (gD, gR2, gR3) = self.cm.gradients(r, a, t, True, trig)
        (rc, ac, tc), ctrig = self._centre_balls(box)
        Dc, R2c, R3c = self.cm.balls(rc, ac, tc, ctrig)
        dev = (r - rc, a - ac, t - tc)
        D = _meanvalue(D, Dc, gD, dev)
        if D > 0 or D < 0:
            return _Outcome("regular")
        R2, R3 = _meanvalue(R2, R2c, gR2, dev), _meanvalue(R3, R3c, gR3, dev)
        rho = (r, _sqrt_ball(R2), _sqrt_ball(R3))
        centre = (rc, _sqrt_ball(R2c), _sqrt_ball(R3c))
        one, zero = flint.arb(1), flint.arb(0)
        grads = [(one, zero, zero)]
        for R, gR in ((rho[1], gR2), (rho[2], gR3)):
            grads.append(tuple(x / (2 * R) for x in gR) if R > 0 else None)
        return self._decide(rho, (centre, grads, D, Dc, gD, dev, box))

    def _decide(self, rho, extra) -> _Outcome | None:
        gv = self._values(self.cons, rho)
        if any(x < 0 for x in gv):
            return _Outcome("infeasible")
        pv = self._values(self.pieces, rho)
        plain = max(_down(x) for x in pv)
        if self._enough(plain):
            return _Outcome("far", plain)
        if extra is None:
            return None
        centre, grads, D, Dc, gD, dev, box = extra
        lb, gpsi, active = self._lagrangian(plain, pv, gv, centre, grads, Dc, gD, dev)
        if self._enough(lb):
            return _Outcome("far", lb)
        if gpsi is None:                # the plain bound: the gradient of its top piece
            top = max(range(len(pv)), key=lambda i: float(pv[i].lower()))
            f = self.pieces[top]
            gr = grads[f.k]
            gpsi = None if gr is None else [x * f.sigma for x in gr]
        return _Outcome("live", lb, self._axis(box, D, Dc, gD, gpsi, lb), active)

    def _lagrangian(self, plain, pv, gv, centre, grads, Dc, gD, dev):
        """The best Lagrangian lower bound (module docstring) over a few active sets: the top
        piece alone, and the pieces that may be the maximum on the box (at most three) with
        the constraints not proved on it (at most two), the set shrunk while a multiplier
        comes out negative; multipliers by least squares at the box's centre, the gradients
        weighted by the box's half-widths. Returns ``(lb, gradient of the bound, active set
        and multipliers)``."""
        h = [float(x.rad()) for x in dev]
        cand = [i for i, x in enumerate(pv) if _up(x) >= plain
                and grads[self.pieces[i].k] is not None]
        cand.sort(key=lambda i: -float(pv[i].mid()))
        cand = cand[:3]
        open_cons = [j for j, x in enumerate(gv) if not x > 0
                     and grads[self.cons[j].k] is not None]
        open_cons.sort(key=lambda j: float(gv[j].mid()))
        open_cons = open_cons[:2]
        if not cand:
            return plain, None, None
        E = [float(x.mid()) * hh for x, hh in zip(gD, h)]
        P = {i: [self.pieces[i].sigma * float(x.mid()) * hh
                 for x, hh in zip(grads[self.pieces[i].k], h)] for i in cand}
        G = {j: [self.cons[j].sigma * float(x.mid()) * hh
                 for x, hh in zip(grads[self.cons[j].k], h)] for j in open_cons}
        best, best_grad, best_set = plain, None, None
        tried = set()
        for S0, C0 in (([cand[0]], []), (cand, open_cons), ([cand[0]], open_cons)):
            S, C = list(S0), list(C0)
            while S and (tuple(S), tuple(C)) not in tried:
                tried.add((tuple(S), tuple(C)))
                mult, worst = _multipliers(P, G, E, S, C)
                if mult is None:
                    if worst is None:
                        break
                    kind, idx = worst           # drop the most negative multiplier, retry
                    if kind == "w":
                        del S[idx]
                    else:
                        del C[idx]
                    continue
                lb, gpsi = self._psi(mult, S, C, centre, grads, Dc, gD, dev)
                if lb > best:
                    best, best_grad, best_set = lb, gpsi, (tuple(S), tuple(C), mult)
                break
        return best, best_grad, best_set

    def _psi(self, mult, S, C, centre, grads, Dc, gD, dev):
        w, mu, lam = mult
        lam = flint.arb(lam)
        total = flint.arb(sum(w))              # exact: a few floats at 130 bits
        value = lam * Dc
        grad = [lam * x for x in gD]
        for wi, i in zip(w, S):
            f = self.pieces[i]
            c = flint.arb(wi) * f.sigma / total
            value += c * centre[f.k] + (flint.arb(wi) / total) * self._ball(f.offset)
            grad = [x + c * y for x, y in zip(grad, grads[f.k])]
        for mj, j in zip(mu, C):
            f = self.cons[j]
            c = flint.arb(mj) * f.sigma
            value += c * centre[f.k] + flint.arb(mj) * self._ball(f.offset)
            grad = [x + c * y for x, y in zip(grad, grads[f.k])]
        psi = value
        for gk, dk in zip(grad, dev):
            psi += gk * dk
        return _down(psi), grad

    def _axis(self, box, D, Dc, gD, gpsi, lb: float) -> int:
        """The axis along which the box's width most blurs what is to be decided: the sign of
        ``Delta`` (its contributions relative to ``|Delta|`` at the centre) and the bound
        (relative to its gap to the upper bound)."""
        r0, r1, a0, a1, t0, t1 = self.float_box(box)
        h = [(r1 - r0) / 2, (a1 - a0) / 2, (t1 - t0) / 2]
        cD = [float(abs(x).upper()) * hh for x, hh in zip(gD, h)]
        sD = abs(float(Dc.mid())) + 1e-300
        score = [x / sD for x in cD]
        if gpsi is not None:
            gap = max(self.ub - lb, 1e-300) if self.ub < math.inf else 1.0
            score = [x + float(abs(y).upper()) * hh / gap for x, y, hh in zip(score, gpsi, h)]
        return max(range(3), key=lambda ax: (score[ax], -ax))

    # witnesses
    def offer(self, w: Witness | None, value: float | None = None) -> None:
        """Take a witness if it improves the upper bound (``value``: its bound as a float)."""
        if w is None:
            return
        v = float(w.bound) if value is None else value
        if v < self.ub:
            self.ub, self.witness = v, w
            self.witnesses.append(w)

    def gauge_floats(self, r, a, t):
        """``(m, feasible margin, Delta)`` in floats at configurations (arrays)."""
        D, R2, R3 = self.cm.floats(r, a, t)
        rho = (r, np.sqrt(np.maximum(R2, 0)), np.sqrt(np.maximum(R3, 0)))
        m = None
        for f in self.pieces:
            v = f.sigma * rho[f.k] + float(f.offset)
            m = v if m is None else np.maximum(m, v)
        margin = np.full_like(m, np.inf)
        for f in self.cons:
            margin = np.minimum(margin, f.sigma * rho[f.k] + float(f.offset))
        return m, margin, D, rho

    def try_witness(self, box) -> None:
        """A float search for a singular point in the box better than the upper bound: sign
        changes of ``Delta`` along the box's edges and from its centre to its corners,
        located and certified in balls."""
        r0, r1, a0, a1, t0, t1 = self.float_box(box)
        pts = np.array([[r0, r1][i] for i, _, _ in _CORNERS] + [(r0 + r1) / 2]), \
            np.array([[a0, a1][j] for _, j, _ in _CORNERS] + [(a0 + a1) / 2]), \
            np.array([[t0, t1][k] for _, _, k in _CORNERS] + [(t0 + t1) / 2])
        m, margin, D, _ = self.gauge_floats(*pts)
        limit = self.ub * (1 - self.tol / 4)
        cands = []
        for u, v in _SEGMENTS:
            if D[u] * D[v] < 0 and margin[u] > 0 and margin[v] > 0:
                mm = max(m[u], m[v])
                if mm < limit:
                    cands.append((mm, u, v))
        if not cands:
            return
        cands.sort()
        P = np.stack(pts, axis=1)
        for _, u, v in cands[:2]:
            self.offer(*self._certify_edge(P[u], P[v], float(D[u]), float(D[v])))

    def _witness_from_grid(self, R, A, T, keep: int = 2) -> None:
        m, margin, D, _ = self.gauge_floats(R, A, T)
        pts = np.stack([R, A, T], axis=-1)
        cands = []
        for ax in range(R.ndim):
            n = R.shape[ax]
            if n < 2:
                continue
            lo = [slice(None)] * R.ndim
            hi = [slice(None)] * R.ndim
            lo[ax], hi[ax] = slice(0, n - 1), slice(1, n)
            lo, hi = tuple(lo), tuple(hi)
            ch = (np.sign(D[lo]) * np.sign(D[hi]) < 0)
            if not ch.any():
                continue
            mm = np.maximum(m[lo], m[hi])[ch]
            ok = np.minimum(margin[lo], margin[hi])[ch] > 0
            p, q = pts[lo][ch], pts[hi][ch]
            dp, dq = D[lo][ch], D[hi][ch]
            for k in np.argsort(np.where(ok, mm, np.inf))[:keep]:
                if not ok[k] or mm[k] >= self.ub * (1 - self.tol / 4):
                    continue
                cands.append((float(mm[k]), p[k], q[k], float(dp[k]), float(dq[k])))
        cands.sort(key=lambda c: c[0])
        for _, p, q, dp, dq in cands[:keep]:
            self.offer(*self._certify_edge(p, q, dp, dq))

    def _certify_edge(self, p, q, dp, dq):
        """Locate the zero of ``Delta`` on the segment ``[p, q]`` (floats, by the Illinois
        false position) and certify a short piece of the segment around it."""
        cm = self.cm
        lo, hi, flo, fhi = 0.0, 1.0, dp, dq
        side = 0
        d = q - p
        for _ in range(40):
            s = (lo * fhi - hi * flo) / (fhi - flo) if fhi != flo else (lo + hi) / 2
            if not lo < s < hi:
                s = (lo + hi) / 2
            fs = float(cm.floats(*(p + s * d))[0])
            if fs == 0 or hi - lo < 1e-15:
                lo = hi = s
                break
            if (fs < 0) == (flo < 0):
                lo, flo = s, fs
                if side == -1:
                    fhi /= 2
                side = -1
            else:
                hi, fhi = s, fs
                if side == 1:
                    flo /= 2
                side = 1
        s = (lo + hi) / 2
        scale = float(np.max(np.abs(d))) or 1.0
        eps = max(1e-13, min(1e-9, 1e-4 * self.tol * max(min(self.ub, 1e3), 1e-6))) / scale
        for _ in range(3):
            w = self.certify_segment(p + max(s - eps, 0.0) * d, p + min(s + eps, 1.0) * d)
            if w is not None:
                return w, float(w.bound)
            eps *= 30
        return None, None

    def certify_segment(self, p, q) -> Witness | None:
        """A witness from two float configurations: exact ends (the floats' exact values),
        ``Delta`` of proved opposite signs there, every leg positive and every constraint met
        on the segment's box; its bound: the box's upper bound of ``max_i p_i``."""
        ends = tuple(tuple(Fraction(float(x)) for x in e) for e in (p, q))
        with working_digits(WITNESS_DIGITS):
            signs = []
            for e in ends:
                D = self.cm.balls(*(arb_q(x) for x in e))[0]
                if not (D > 0 or D < 0):
                    return None
                signs.append(1 if D > 0 else -1)
            if signs[0] == signs[1]:
                return None
            box = tuple(arb_q(x).union(arb_q(y)) for x, y in zip(*ends))
            _, R2, R3 = self.cm.balls(*box)
            rho = (box[0], _sqrt_ball(R2), _sqrt_ball(R3))
            if not all(x > 0 for x in rho):
                return None
            if any(not x >= 0 for x in self._values(self.cons, rho)):
                return None
            pv = self._values(self.pieces, rho)
            top = max(range(len(pv)), key=lambda i: float(pv[i].upper()))
            bound = max(_up(x) for x in pv)
        return Witness("singular", self.pieces[top].face, Fraction(bound), ends, rho,
                       tuple(signs))

    def _states(self, X: np.ndarray):
        """Floats at the configurations ``X`` (rows ``(rho1, alpha, theta1)``): ``Delta``,
        the legs ``rho`` and their gradients by central differences (one vectorised call)."""
        h = 1e-5
        off = np.zeros((7, 3))
        for k in range(3):
            off[1 + 2 * k, k], off[2 + 2 * k, k] = h, -h
        P = X[:, None, :] + off[None, :, :]
        D, R2, R3 = self.cm.floats(P[..., 0], P[..., 1], P[..., 2])
        rho = np.stack([P[..., 0], np.sqrt(np.maximum(R2, 0)), np.sqrt(np.maximum(R3, 0))], -1)
        gD = np.stack([(D[:, 1 + 2 * k] - D[:, 2 + 2 * k]) / (2 * h) for k in range(3)], -1)
        grho = np.stack([(rho[:, 1 + 2 * k, :] - rho[:, 2 + 2 * k, :]) / (2 * h)
                         for k in range(3)], -1)                      # (m, leg, axis)
        return D[:, 0], rho[:, 0, :], gD, grho

    def _kkt(self, D, rho, gD, grho, z, S, C, slack: float) -> np.ndarray:
        """The KKT residual of the minimum with the active pieces ``S`` and constraints ``C``
        (multipliers ``z = (lambda, w..., mu...)``): ``Delta = 0``, the active pieces equal,
        the active constraints at ``slack`` (just inside), stationarity, ``sum w = 1``."""
        lam, w, mu = z[0], z[1:1 + len(S)], z[1 + len(S):]
        pv = [self.pieces[i].sigma * rho[self.pieces[i].k] + float(self.pieces[i].offset)
              for i in S]
        res = [D] + [v - pv[0] for v in pv[1:]]
        res += [self.cons[j].sigma * rho[self.cons[j].k] + float(self.cons[j].offset) - slack
                for j in C]
        grad = lam * gD
        for wi, i in zip(w, S):
            grad = grad + wi * self.pieces[i].sigma * grho[self.pieces[i].k]
        for mj, j in zip(mu, C):
            grad = grad + mj * self.cons[j].sigma * grho[self.cons[j].k]
        return np.concatenate([res, grad, [sum(w) - 1]])

    def polish_point(self, x, S, C, z) -> bool:
        """Newton's method on the KKT system of the active set ``(S, C)`` from ``x`` and the
        multipliers ``z`` (floats), then a witness certified at the point found: the upper
        bound meets the lower one as soon as the active set is right. True if it converged."""
        self.polishes += 1
        x, z = np.array(x, float), np.array(z, float)
        slack = 1e-9 if C else 0.0
        h = 1e-6
        base = np.vstack([x] + [x + h * e for e in np.eye(3)])
        ok = False
        history = []
        for _ in range(10):
            D, rho, gD, grho = self._states(base)
            F = self._kkt(D[0], rho[0], gD[0], grho[0], z, S, C, slack)
            if not np.all(np.isfinite(F)):
                return False
            size = float(np.max(np.abs(F)))
            if size < 1e-12:
                ok = True
                break
            history.append(size)
            if len(history) > 3 and size > 0.5 * history[-4]:
                break                   # not converging: the active set is wrong here
            J = np.zeros((len(F), 3 + len(z)))
            for k in range(3):
                J[:, k] = (self._kkt(D[k + 1], rho[k + 1], gD[k + 1], grho[k + 1], z, S, C,
                                     slack) - F) / h
            for k in range(len(z)):                  # linear in the multipliers
                ze = z.copy()
                ze[k] += 1.0
                J[:, 3 + k] = self._kkt(D[0], rho[0], gD[0], grho[0], ze, S, C, slack) - F
            step = np.linalg.lstsq(J, -F, rcond=None)[0]
            x, z = x + step[:3], z + step[3:]
            if not np.all(np.isfinite(x)) or x[0] <= 0 or abs(x[0]) > 1e6:
                return False
            base = np.vstack([x] + [x + h * e for e in np.eye(3)])
        self._polished.append((tuple(x), (tuple(S), tuple(C))))
        if not ok and abs(F[0]) > 1e-10:
            return False
        g = gD[0]
        nrm = float(np.sqrt(g @ g))
        if nrm == 0:
            return False
        eps = max(1e-14, min(1e-10, 1e-4 * self.tol * max(min(self.ub, 1e3), 1e-6)))
        d = g / nrm * eps
        for _ in range(3):
            wt = self.certify_segment(x - d, x + d)
            if wt is not None:
                self.offer(wt)
                return True
            d = d * 30
        return False

    def polish_witness(self, w: Witness | None) -> None:
        """:meth:`polish_point` from a witness, with the active sets that its leading pieces
        suggest (the top one, two and three, multipliers by least squares there)."""
        if w is None or w.ends is None:
            return
        x = [float((u + v) / 2) for u, v in zip(*w.ends)]
        D, rho, gD, grho = self._states(np.array([x]))
        vals = [f.sigma * rho[0][f.k] + float(f.offset) for f in self.pieces]
        order = sorted(range(len(vals)), key=lambda i: -vals[i])
        E = list(gD[0])
        P = {i: list(self.pieces[i].sigma * grho[0][self.pieces[i].k]) for i in order[:3]}
        for n in (1, 2, 3):
            S = order[:n]
            mult, _ = _multipliers(P, {}, E, S, [])
            if mult is not None:
                wts, _, lam = mult
                self.polish_point(x, S, [], [lam] + list(wts))

    def _small(self, box) -> bool:
        """At most :data:`POLISH_WIDTH` wide on every axis (radians, normalised lengths)."""
        r0, r1, a0, a1, t0, t1 = self.float_box(box)
        return max(r1 - r0, a1 - a0, t1 - t0) <= POLISH_WIDTH

    def polish(self, box, active) -> None:
        """:meth:`polish_point` from the centre of a small box with its bound's active set
        and multipliers; not again near a point polished with the same active set (within
        twice the box's size: the boxes round one minimum share it)."""
        r0, r1, a0, a1, t0, t1 = self.float_box(box)
        if max(r1 - r0, a1 - a0, t1 - t0) > POLISH_WIDTH:
            return
        S, C, (w, mu, lam) = active
        x = [(r0 + r1) / 2, (a0 + a1) / 2, (t0 + t1) / 2]
        h = [r1 - r0, a1 - a0, t1 - t0]
        for y, key in self._polished:
            if key == (S, C) and all(abs(u - v) <= 2 * hh for u, v, hh in zip(x, y, h)):
                return
        self.polish_point(x, S, C, [lam] + list(w) + list(mu))

    # the search
    def start(self) -> None:
        """The first boxes: the domain of ``rho1`` times the torus in ``BASE_CELLS^2`` cells."""
        M = 1 << LATTICE_BITS
        r0 = math.floor(self.domain[0] * M)
        r1 = math.ceil(self.domain[1] * M)
        n = BASE_CELLS
        with working_digits(BOX_DIGITS):
            for i in range(n):
                for j in range(n):
                    self._push((r0, r1, i * M // n, (i + 1) * M // n, j * M // n,
                                (j + 1) * M // n))

    def _push(self, box) -> None:
        out = self.evaluate(box)
        if out.kind == "live":
            heapq.heappush(self._heap, (out.lb, self._seq, box, out.axis, out.active))
            self._seq += 1
        else:
            self.outcomes[out.kind] += 1
            if out.kind == "far":
                self.far_lb = min(self.far_lb, out.lb)

    def lower_bound(self) -> float:
        heap_lb = self._heap[0][0] if self._heap else math.inf
        return min(heap_lb, self.far_lb)

    def run(self, floor: float = 0.0) -> bool:
        """Refine until the bounds meet the tolerance (True), or the upper bound falls to
        ``floor`` (False). Raises :class:`LimitError` when the budget runs out."""
        with working_digits(BOX_DIGITS):
            while self._heap:
                if self.ub <= floor:
                    return False
                lb, _, box, axis, active = self._heap[0]
                if self._enough(lb):
                    break
                heapq.heappop(self._heap)
                if self.evaluations + 2 > self.max_boxes:
                    raise LimitError(
                        f"the subdivision's budget of {self.max_boxes} box evaluations ran out "
                        f"with the bounds {self.lower_bound():.9g} and {self.ub:.9g} apart by "
                        "more than the tolerance: raise max_boxes or the tolerance")
                if self._small(box):
                    self.try_witness(box)
                if active is not None and not self._enough(lb):
                    self.polish(box, active)
                if self._enough(lb):
                    self.far_lb = min(self.far_lb, lb)
                    self.outcomes["far"] += 1
                    continue
                self.outcomes["split"] += 1
                for child in _halves(box, axis):
                    self._push(child)
        # set aside what is left: every live box is within the tolerance now
        for lb, *_ in self._heap:
            self.far_lb = min(self.far_lb, lb)
        self.outcomes["far"] += len(self._heap)
        self._heap = []
        return True

    def summary(self) -> dict:
        return {"boxes_evaluated": self.evaluations, "budget": self.max_boxes,
                "boxes_split": self.outcomes["split"], "newton_starts": self.polishes,
                "regular": self.outcomes["regular"], "infeasible": self.outcomes["infeasible"],
                "bounded": self.outcomes["far"], "rho1_domain": [_text(x) for x in self.domain],
                "lower_bound": self.lower_bound(), "upper_bound": self.ub}


def _halves(box, axis: int):
    lo, hi = box[2 * axis], box[2 * axis + 1]
    mid = (lo + hi) >> 1
    a, b = list(box), list(box)
    a[2 * axis + 1] = mid
    b[2 * axis] = mid
    return tuple(a), tuple(b)


def _meanvalue(plain: flint.arb, centre: flint.arb, grad, dev) -> flint.arb:
    """The mean-value enclosure ``f(c) + grad f(B) . (B - c)``, intersected with ``plain``."""
    mv = centre
    for gk, dk in zip(grad, dev):
        mv += gk * dk
    return plain.intersection(mv) if plain.overlaps(mv) else plain


def _least_squares(b: list[float], cols: list[list[float]]) -> list[float] | None:
    """``z`` minimising ``|b + sum_k z_k cols_k|`` (at most three columns in R^3), by the normal
    equations (pure floats: these systems are tiny and many)."""
    n = len(cols)
    M = [[sum(x * y for x, y in zip(cols[i], cols[j])) for j in range(n)] for i in range(n)]
    v = [-sum(x * y for x, y in zip(cols[i], b)) for i in range(n)]
    scale = max((M[i][i] for i in range(n)), default=0.0)
    if scale <= 0:
        return None
    for i in range(n):                       # a touch of regularisation: never singular
        M[i][i] += 1e-14 * scale
    for i in range(n):                       # Gaussian elimination with partial pivoting
        p = max(range(i, n), key=lambda r: abs(M[r][i]))
        M[i], M[p], v[i], v[p] = M[p], M[i], v[p], v[i]
        if M[i][i] == 0:
            return None
        for r in range(i + 1, n):
            f = M[r][i] / M[i][i]
            for c in range(i, n):
                M[r][c] -= f * M[i][c]
            v[r] -= f * v[i]
    z = [0.0] * n
    for i in reversed(range(n)):
        z[i] = (v[i] - sum(M[i][c] * z[c] for c in range(i + 1, n))) / M[i][i]
    return z


def _multipliers(P: dict, G: dict, E: list[float], S, C):
    """Least-squares multipliers ``(w, mu, lambda)`` making ``sum w_i P_i + sum mu_j G_j +
    lambda E`` small with ``sum w = 1``. Returns ``(multipliers, None)``, or ``(None, worst)``
    when some ``w`` or ``mu`` is negative (``worst``: ``("w", index)`` or ``("mu", index)``
    of the most negative), ``(None, None)`` when the system is degenerate."""
    i0 = S[0]
    p0 = P[i0]
    cols = [[x - y for x, y in zip(P[i], p0)] for i in S[1:]] + [G[j] for j in C] + [E]
    z = _least_squares(p0, cols)
    if z is None:
        return None, None
    k = len(S) - 1
    w_rest, mu, lam = z[:k], z[k:k + len(C)], z[-1]
    w = [1 - sum(w_rest)] + w_rest
    neg = [(x, "w", i) for i, x in enumerate(w) if x < -1e-12] + \
        [(x, "mu", j) for j, x in enumerate(mu) if x < -1e-12]
    if neg:
        _, kind, idx = min(neg)
        return None, (kind, idx)
    w = [max(x, 0.0) for x in w]
    if sum(w) <= 0:
        return None, None
    return (w, [max(x, 0.0) for x in mu], lam), None


# --- arguments -------------------------------------------------------------------------------

def joint_point_argument(point: object, key: str = "point") -> tuple[Fraction, Fraction, Fraction]:
    """Three positive leg lengths ``(rho1, rho2, rho3)``, exact (as :func:`leg_length`)."""
    if not isinstance(point, (list, tuple)) or len(point) != 3:
        raise ConfigError(key, point, "must be three leg lengths (rho1, rho2, rho3)")
    return tuple(leg_length(x, f"{key}.{k}") for x, k in zip(point, NAMES))


def _budget(value: object) -> int:
    return whole_number(value, "max_boxes", 100, 100_000_000)


# --- the cube ----------------------------------------------------------------------------------

def _cube_pieces(c) -> list[_Affine]:
    return [_Affine(k, s, -s * c[k], f"{NAMES[k]}{'+' if s > 0 else '-'}")
            for k in range(3) for s in (1, -1)]


def _seed_witness(s: _Search, rho1s, n: int) -> None:
    """Float grids of the slices ``rho1s`` (``n x n`` on the torus, the seam repeated so that
    every edge is seen): the best sign changes of ``Delta``, certified (first upper bounds)."""
    ang = -math.pi + np.arange(n + 1) * (2 * math.pi / n)
    R, A, T = np.meshgrid(np.asarray(rho1s, float), ang, ang, indexing="ij")
    s._witness_from_grid(R, A, T, keep=4)


def _finish_bounds(lb: Fraction, ub: Fraction) -> tuple[Fraction, Fraction]:
    """Short exact decimals ``r_lo < lb`` (strictly: the closed box is free) and
    ``r_hi >= ub``."""
    r_lo = _round(lb, up=False) if lb > 0 else Fraction(0)
    if r_lo >= lb and r_lo > 0:
        r_lo -= r_lo / 10 ** RESULT_DIGITS
    return max(r_lo, Fraction(0)), _round(ub, up=True)


def _modes(g: Geometry, point, sextic) -> int:
    from ..steps.direct_kinematics import assembly_modes
    return len(assembly_modes(g, *point, sextic=sextic))


def _excess_pieces(lo, hi, frozen) -> tuple[list[_Affine], list[_Affine]]:
    """The box ``[lo, hi]`` grown by ``s`` on its faces not ``frozen`` holds the singular
    point ``x`` iff every piece ``excess_f(x) = rho_k - hi_k`` (upper face) or ``lo_k - rho_k``
    (lower face) is at most ``s`` and every frozen face's constraint holds."""
    pieces, cons = [], []
    for k in range(3):
        for sg in (1, -1):
            face = f"{NAMES[k]}{'+' if sg > 0 else '-'}"
            edge = hi[k] if sg > 0 else lo[k]
            if face in frozen:
                cons.append(_Affine(k, -sg, sg * edge, face))
            else:
                pieces.append(_Affine(k, sg, -sg * edge, face))
    return pieces, cons


def _grow(gn: Geometry, lo, hi, frozen, tol: Fraction, base: float, max_boxes: int,
          floor: float) -> tuple[_Search, Fraction | None, bool]:
    """The search for the largest ``s`` such that the box ``[lo, hi]`` (normalised) grown by
    ``s`` on its faces not ``frozen`` stays free, and the domain bound ``R0`` (None: no
    singular point was found at all: the faces may move without end). Returns the search
    (run), ``R0`` and whether it met the tolerance (False: the upper bound fell to ``floor``)."""
    pieces, cons = _excess_pieces(lo, hi, frozen)
    t = float(tol) * (1 - 1e-9) - 1e-15
    lower = [lo[k] for k in range(3) if f"{NAMES[k]}-" not in frozen]
    cap = min(lower) if lower else None        # the box stays in rho > 0
    free_lo, free_hi = "rho1-" not in frozen, "rho1+" not in frozen
    probe = _Search(gn, pieces, cons, (lo[0], hi[0]), t, base, max_boxes)

    def seed(S: float, n_slices: int, n: int) -> None:
        r0 = max(float(lo[0]) - S, 0.0) if free_lo else float(lo[0])
        r1 = float(hi[0]) + S if free_hi else float(hi[0])
        rs = np.linspace(r0, r1, n_slices) if r1 > r0 else np.array([r0])
        _seed_witness(probe, rs[rs > 0], n)

    # first upper bounds: float grids of slices about the box, wider until one is found (a
    # slice rho1 = c1 always holds singular points: rho2^2 has a maximum on the torus)
    seed(0.0, 1, 128)
    S = max(float(h - l) for l, h in zip(lo, hi)) or 0.1
    while probe.ub == math.inf and S < SEARCH_REACH:
        seed(S, 17, 96)
        S *= 4
    R0 = min(probe.ub, float(cap)) if cap is not None else probe.ub
    for _ in range(2):
        if not 0 < R0 < math.inf:
            break
        seed(R0, 17, 96)
        R0 = min(probe.ub, float(cap)) if cap is not None else probe.ub
    with working_digits(BOX_DIGITS):
        for w in sorted(probe.witnesses, key=lambda w: w.bound)[:3]:
            probe.polish_witness(w)
    R0 = min(probe.ub, float(cap)) if cap is not None else probe.ub
    if R0 == math.inf:
        return probe, None, True
    R0q = Fraction(R0)
    if cap is not None and R0q > cap:
        R0q = cap                  # exact: float(cap) may round above it (rho > 0 kept)
    domain = (max(lo[0] - R0q, Fraction(0)) if free_lo else lo[0],
              hi[0] + R0q if free_hi else hi[0])
    s = _Search(gn, pieces, cons, domain, t, base, max_boxes)
    s.evaluations, s.polishes = probe.evaluations, probe.polishes
    for w in probe.witnesses:
        s.offer(w)
    if cap is not None and cap <= s.ub:
        k = min((k for k in range(3) if f"{NAMES[k]}-" not in frozen), key=lambda i: lo[i])
        s.offer(Witness("boundary", f"{NAMES[k]}-", cap), float(cap))
    s.start()
    converged = s.run(floor)
    return s, R0q, converged


def _cube_search(gn: Geometry, cn, tol: Fraction, max_boxes: int
                 ) -> tuple[_Search, Fraction | None, bool]:
    """The search for the cube centred at ``cn`` (normalised): a box of size 0 grown."""
    return _grow(gn, cn, cn, frozen=(), tol=tol, base=0.0, max_boxes=max_boxes,
                 floor=float(tol) * 1e-3)


def _proof(s: _Search, L: Fraction, tol: Fraction) -> dict:
    out = s.summary()
    out["tolerance"] = _text(tol)
    out["rho1_domain"] = [_text(x * L) for x in s.domain]
    out["lower_bound"], out["upper_bound"] = s.lower_bound() * float(L), s.ub * float(L)
    return out


ON_SURFACE = ("the centre lies on the singularity surface (a singular point closer than "
              "1e-3 tolerance x the length scale): half-width 0, no free cube and no assembly "
              "mode")
OUTSIDE = ("the {shape} lies outside the workspace: free of singularities, but no "
           "configuration reaches it (no assembly mode)")


def _first_cube(g, point, key: str, tolerance, max_boxes):
    """The arguments checked and the search of the largest cube centred at ``point``, on the
    geometry divided by its length scale ``L``: ``(g, c, tol, budget, gn, L, (search, R0,
    converged))``."""
    g = geometry_argument(g)
    c = joint_point_argument(point, key)
    tol = tolerance_argument(tolerance)
    budget = _budget(max_boxes)
    gn, L = _normalised(g)
    return g, c, tol, budget, gn, L, _cube_search(gn, tuple(x / L for x in c), tol, budget)


def singularity_free_cube(g: Geometry, centre, tolerance: object = DEFAULT_TOLERANCE,
                          max_boxes: object = MAX_BOXES, sextic=None) -> JointLimits:
    """The largest cube ``[c - r, c + r]^3`` of the joint space centred at ``centre = (rho1,
    rho2, rho3)`` that holds no point of the singularity surface, with ``r_lo <= r <= r_hi``,
    ``r_hi <= (1 + tolerance) r_lo``: the closed cube of half-width ``r_lo`` is proved free, a
    singular point (the witness) lies at L-infinity distance at most ``r_hi`` from the centre.
    The cube stays in ``rho > 0`` (a witness ``boundary`` when that is what stops it).
    ``max_boxes``: the budget of box evaluations; ``sextic``: the direct-kinematics polynomial
    of ``g`` if at hand (else derived).

    A centre on the singularity surface (nearer than ``1e-3 * tolerance`` times the length
    scale) gets ``r_lo = 0`` and no modes; a centre outside the workspace gets its free cube
    with ``modes = 0`` (no configuration reaches it)."""
    started = time.perf_counter()
    g, c, tol, budget, gn, L, (s, R0, converged) = _first_cube(g, centre, "centre", tolerance,
                                                              max_boxes)
    proof = _proof(s, L, tol)
    w = [_scaled_witness(s.witness, L)]
    if not converged:
        return JointLimits("cube", c, c, Fraction(0), _round(s.witness.bound, True) * L, 0,
                           c, w, proof, time.perf_counter() - started, "global", ON_SURFACE)
    r_lo, r_hi = _finish_bounds(min(Fraction(s.lower_bound()), R0), s.witness.bound)
    r_lo, r_hi = r_lo * L, r_hi * L
    modes = _modes(g, c, sextic)
    note = "" if modes else OUTSIDE.format(shape="cube")
    return JointLimits("cube", tuple(x - r_lo for x in c), tuple(x + r_lo for x in c), r_lo,
                       r_hi, modes, c, w, proof, time.perf_counter() - started, "global", note)


def _scaled_witness(w: Witness | None, L: Fraction) -> Witness | None:
    """A witness of the normalised problem in the geometry's own units."""
    if w is None:
        return None
    if w.ends is None:
        return Witness(w.kind, w.face, w.bound * L)
    ends = tuple((e[0] * L, e[1], e[2]) for e in w.ends)
    with working_digits(WITNESS_DIGITS):
        rho = tuple(x * arb_q(L) for x in w.rho)
    return Witness(w.kind, w.face, w.bound * L, ends, rho, w.signs)


# --- the box -----------------------------------------------------------------------------------

def _touching(w: Witness, lo, hi, frozen, s_hi: Fraction, margin: float) -> list[str]:
    """The faces not ``frozen`` that the witness lies on, within ``margin`` (its excess over
    them at least ``s_hi - margin``; at least its own face)."""
    out = [w.face]
    if w.rho is None:
        return out
    for k in range(3):
        for sg, edge in ((1, hi[k]), (-1, lo[k])):
            face = f"{NAMES[k]}{'+' if sg > 0 else '-'}"
            if face in frozen or face in out:
                continue
            excess = float((w.rho[k] - arb_q(edge)).mid()) * sg
            if excess >= float(s_hi) - margin:
                out.append(face)
    return out


def singularity_free_box(g: Geometry, point, tolerance: object = DEFAULT_TOLERANCE,
                         max_boxes: object = MAX_BOXES, sextic=None) -> JointLimits:
    """A singularity-free box ``prod [lower_k, upper_k]`` of the joint space holding ``point``,
    as large as face pushing makes it: from the largest cube centred at the point
    (:func:`singularity_free_cube`), every face not yet touching the surface is pushed out by
    the same amount ``s``, as far as the box stays free (proved: ``s_lo``; a witness at
    ``s_hi <= s_lo + tolerance * max(r, s_hi)``, ``r`` the cube's half-width), and the faces
    the witness touches stop there; again until every face touches the surface. Each face then
    has a witness: a singular point within that gap of it (``proof["faces"]``: the face, its
    witness, the gap and the run that stopped it, ``proof["runs"]``). The box is *maximal*
    (no face can be pushed out) but its volume is a **local** optimum: another box holding the
    point may be larger (``optimum =
    "local"``). ``r_lo, r_hi``: those of the cube it grew from.

    A point on the singularity surface gets the empty box (half-width 0, no modes); a point
    outside the workspace gets its cube, not grown (no assembly mode: useless for design)."""
    started = time.perf_counter()
    g, c, tol, budget, gn, L, (s, R0, converged) = _first_cube(g, point, "point", tolerance,
                                                              max_boxes)
    cube_proof = _proof(s, L, tol)
    if not converged:
        return JointLimits("box", c, c, Fraction(0), _round(s.witness.bound, True) * L, 0, c,
                           [_scaled_witness(s.witness, L)], {"cube": cube_proof},
                           time.perf_counter() - started, "local", ON_SURFACE)
    r_lo, r_hi = _finish_bounds(min(Fraction(s.lower_bound()), R0), s.witness.bound)
    modes = _modes(g, c, sextic)
    cn = tuple(x / L for x in c)
    lo, hi = [x - r_lo for x in cn], [x + r_lo for x in cn]
    faces: dict[str, dict] = {}
    margin = 2 * float(tol) * float(r_lo)
    for f in _touching(s.witness, lo, hi, (), r_hi - r_lo, margin):
        faces[f] = {"witness": s.witness, "gap": r_hi - r_lo, "run": 0}
    proofs = [cube_proof]
    if not modes:
        faces = {}
    run = 0
    while modes and len(faces) < 6:
        run += 1
        frozen = tuple(faces)
        base = float(r_lo)
        sr, R0r, conv = _grow(gn, lo, hi, frozen, tol, base, budget, floor=float(tol) * base)
        proofs.append(_proof(sr, L, tol) | {"frozen": list(frozen)})
        if R0r is None:                   # no singular point beyond the moving faces at all
            for k in range(3):
                for f in (f"{NAMES[k]}+", f"{NAMES[k]}-"):
                    faces.setdefault(f, {"witness": None, "gap": None, "run": run})
            break
        s_hi = sr.witness.bound
        s_lo = Fraction(0) if not conv else _finish_bounds(
            min(Fraction(sr.lower_bound()), R0r), s_hi)[0]
        for k in range(3):
            if f"{NAMES[k]}+" not in frozen:
                hi[k] += s_lo
            if f"{NAMES[k]}-" not in frozen:
                lo[k] -= s_lo
        for f in _touching(sr.witness, lo, hi, frozen, s_hi - s_lo, margin):
            faces[f] = {"witness": sr.witness, "gap": s_hi - s_lo, "run": run}
    order = [f"{n}{sg}" for n in NAMES for sg in "-+"]
    face_list = [{"face": f, "gap": None if faces[f]["gap"] is None else
                  _text(faces[f]["gap"] * L), "run": faces[f]["run"],
                  "witness": None if faces[f]["witness"] is None else
                  _scaled_witness(faces[f]["witness"], L).as_dict()}
                 for f in order if f in faces]
    witnesses = []
    for f in order:
        w = faces.get(f, {}).get("witness")
        if w is not None and all(w is not x for x in witnesses):
            witnesses.append(w)
    note = "" if modes else OUTSIDE.format(shape="box") + "; the cube is not grown"
    unbounded = [f for f in order if f in faces and faces[f]["witness"] is None]
    if unbounded:
        note = (f"no singular point stops the faces {', '.join(unbounded)} (searched to "
                f"{SEARCH_REACH:g} times the length scale)")
    proof = {"runs": proofs, "faces": face_list,
             "boxes_evaluated": sum(p["boxes_evaluated"] for p in proofs),
             "budget_per_run": budget}
    return JointLimits("box", tuple(x * L for x in lo), tuple(x * L for x in hi), r_lo * L,
                       r_hi * L, modes, c, [_scaled_witness(w, L) for w in witnesses], proof,
                       time.perf_counter() - started, "local", note)


# --- the common stroke -------------------------------------------------------------------------

@dataclass
class _Cone:
    """A witness seen from the diagonal: the cube centred at ``(t, t, t)`` holds it as soon as
    its half-width reaches ``max(v - t, t - u)``, ``u`` and ``v`` the lower and upper bounds of
    the smallest and largest of its joint values (exact)."""

    u: Fraction
    v: Fraction
    w: Witness
    x: tuple[float, float, float]           # its configuration (the segment's middle)
    active: tuple | None                    # its active pieces (k, sign), when polished


def _cone(w: Witness, active=None) -> _Cone:
    u = min(exact_point(x.lower()) for x in w.rho)
    v = max(exact_point(x.upper()) for x in w.rho)
    x = tuple(float((p + q) / 2) for p, q in zip(*w.ends))
    return _Cone(u, v, w, x, active)


def default_stroke_range(g: Geometry) -> tuple[Fraction, Fraction]:
    """``(0, rho_max)`` with ``rho_max`` twice the longest side of the base and the platform
    (``|A1A2|, |A1A3|, |A2A3|, d1, d2, d3``), rounded up to two significant digits: the legs'
    lengths where the joint space's structure lies (the paper's manipulator: 42)."""
    sides = [abs(g.A2x), sqrt_bounds(g.A3x ** 2 + g.A3y ** 2)[1],
             sqrt_bounds((g.A3x - g.A2x) ** 2 + g.A3y ** 2)[1], g.d1, g.d2, g.d3]
    return Fraction(0), _round(2 * max(sides), up=True, digits=2)


def _visible_cones(arr: np.ndarray) -> np.ndarray:
    """The rows of ``arr`` (cones ``(apex m, height h, ...)`` sorted by ``m``) that show in the
    lower envelope ``min_k h_k + |t - m_k|``: a cone hidden by one to its left or right goes."""
    m, h = arr[:, 0], arr[:, 1]
    left = np.minimum.accumulate(h - m)
    keep = np.ones(len(m), bool)
    keep[1:] = left[:-1] + m[1:] > h[1:]
    arr = arr[keep]
    m, h = arr[:, 0], arr[:, 1]
    right = np.minimum.accumulate((h + m)[::-1])[::-1]
    keep = np.ones(len(m), bool)
    keep[:-1] = right[1:] - m[:-1] > h[:-1]
    return arr[keep]


class _Envelope:
    """The bounds over the centres ``t`` of ``[a, b]`` (floats, the loop's guide; the last
    check is exact): the upper envelope ``U(t) = min(t - a, b - t, min over cones of
    max(v - t, t - u))`` (no free stroke centred at ``t`` is wider than ``2 U(t)``), the
    centres excluded (free diagonal segments without assembly mode), the best lower bound."""

    def __init__(self, a: Fraction, b: Fraction):
        self.a, self.b = a, b
        self.cones: list[_Cone] = []
        self.cubes: list[dict] = []
        self._farr = np.zeros((0, 5))
        self._vis = None

    # the centres without modes: the union of the cubes' open diagonal intervals, component
    # by component (a free connected set has one mode count)
    def components(self) -> list[tuple[Fraction, Fraction, int]]:
        iv = sorted((c["t"] - c["r_lo"], c["t"] + c["r_lo"], c["modes"])
                    for c in self.cubes if c["r_lo"] > 0)
        out: list[list] = []
        for lo, hi, m in iv:
            if out and lo < out[-1][1]:
                if out[-1][2] != m:
                    raise CertificationError(
                        "two overlapping free cubes on the diagonal report different numbers of "
                        f"assembly modes ({out[-1][2]} and {m}): the certified counts disagree")
                out[-1][1] = max(out[-1][1], hi)
            else:
                out.append([lo, hi, m])
        return [tuple(x) for x in out]

    def _floats(self) -> np.ndarray:
        """``m, h, u, v`` of every cone in floats and its index (rows; cached: cones are only
        appended)."""
        n = len(self.cones)
        if self._farr.shape[0] < n:
            k0 = self._farr.shape[0]
            new = np.array([[float(c.u + c.v) / 2, float(c.v - c.u) / 2, float(c.u),
                             float(c.v), k0 + i] for i, c in enumerate(self.cones[k0:])])
            self._farr = np.vstack([self._farr, new])
        return self._farr

    def _visible(self, exact: bool):
        """The cones on the lower envelope ``min(h + |t - m|)``, sorted by ``m``: arrays of
        ``m, h, u, v`` (floats) or lists of Fractions (``exact``)."""
        if exact:
            # the cones visible in floats only: the envelope of a subset of the cones is
            # still an upper bound (exact from here)
            sub = [self.cones[int(k)] for k in self._visible(False)[:, 4]]
            cs = sorted(((c.u + c.v) / 2, (c.v - c.u) / 2, c.u, c.v) for c in sub)
            out, best = [], None
            for m, h, u, v in cs:                   # dominated from the left
                if best is not None and best + m <= h:
                    continue
                out.append((m, h, u, v))
                best = h - m if best is None else min(best, h - m)
            res, best = [], None
            for m, h, u, v in reversed(out):        # ... and from the right
                if best is not None and best - m <= h:
                    continue
                res.append((m, h, u, v))
                best = h + m if best is None else min(best, h + m)
            return res[::-1]
        if self._vis is not None and self._vis[0] == len(self.cones):
            return self._vis[1]
        if not self.cones:
            return np.zeros((0, 5))
        arr = self._floats()
        arr = _visible_cones(arr[np.lexsort((arr[:, 1], arr[:, 0]))])
        self._vis = (len(self.cones), arr)
        return arr

    def upper(self, exact: bool = False):
        """``(max U over the centres not excluded, where)``: a piecewise linear function,
        its maximum at a break point or an end of the allowed centres."""
        a, b = self.a, self.b
        comps = [(lo, hi) for lo, hi, m in self.components() if m == 0]
        cones = self._visible(exact)
        if exact:
            cand = [(a + b) / 2, a, b]
            for lo, hi in comps:
                cand += [lo, hi]
            for (m1, h1, u1, v1), (m2, h2, u2, v2) in zip(cones[:-1], cones[1:]):
                cand.append((m1 + m2 + h2 - h1) / 2)
            for m, h, u, v in cones:
                cand += [(b + u) / 2, (a + v) / 2]
            ms = [c[0] for c in cones]
            best, where = None, None
            for t in cand:
                if not a <= t <= b or any(lo < t < hi for lo, hi in comps):
                    continue
                # every visible cone is the lowest at its apex, so the lowest at t is one
                # of the two whose apexes are about t
                j = bisect.bisect_left(ms, t)
                near = [cones[k] for k in (j - 1, j) if 0 <= k < len(cones)]
                val = min([t - a, b - t] + [h + abs(t - m) for m, h, _, _ in near])
                if best is None or val > best:
                    best, where = val, t
            return (best if best is not None else Fraction(0)), where
        A, B = float(a), float(b)
        cand = [np.array([(A + B) / 2, A, B] + [float(x) for c in comps for x in c])]
        if len(cones):
            m, h, u, v = cones[:, :4].T
            cand += [(m[:-1] + m[1:] + h[1:] - h[:-1]) / 2, (B + u) / 2, (A + v) / 2]
        t = np.concatenate(cand)
        ok = (t >= A) & (t <= B)
        for lo, hi in comps:
            ok &= ~((t > float(lo)) & (t < float(hi)))
        t = t[ok]
        if not len(t):
            return 0.0, None
        val = np.minimum(t - A, B - t)
        if len(cones):
            val = np.minimum(val, self._cone_min(t, cones))
        i = int(np.argmax(val))
        return float(val[i]), float(t[i])

    @staticmethod
    def _cone_min(t: np.ndarray, cones: np.ndarray) -> np.ndarray:
        """``min over cones of h + |t - m|`` at the points ``t`` (the cones sorted by ``m``:
        the minimum is at one of the two cones about ``t``)."""
        m, h = cones[:, 0], cones[:, 1]
        j = np.searchsorted(m, t)
        out = np.full(t.shape, np.inf)
        for k in (j - 1, j):
            kk = np.clip(k, 0, len(m) - 1)
            out = np.minimum(out, h[kk] + np.abs(t - m[kk]))
        return out

    def best_apex(self):
        """``(estimate, t)``: the apex ``t`` (a short exact decimal) of the polished visible
        cones (their active pieces known) with the largest ``min(h, t - a, b - t)``, not in
        an excluded component; None if there is none."""
        F = self._visible(False)          # a cone above the envelope at its apex is no
        if not len(F):                   # nearest point there
            return None
        act = np.array([self.cones[int(k)].active is not None for k in F[:, 4]], bool)
        if not act.any():
            return None
        m, hh = F[:, 0], F[:, 1]
        est = np.minimum(hh, np.minimum(m - float(self.a), float(self.b) - m))
        est[~act] = -np.inf
        for lo, hi, k in self.components():
            if k == 0:
                est[(m > float(lo)) & (m < float(hi))] = -np.inf
        i = int(np.argmax(est))
        if not np.isfinite(est[i]) or est[i] <= 0:
            return None
        return float(est[i]), _round(Fraction(float(m[i])), up=False, digits=12)

    def value_at(self, t: float) -> float:
        cones = self._visible(False)
        val = min(t - float(self.a), float(self.b) - t)
        if len(cones):
            val = min(val, float(self._cone_min(np.array([t]), cones)[0]))
        return val

    def lower(self):
        """The widest proved stroke: ``(half-width, centre, cube)`` (exact), from a free cube
        with modes: its sub-cubes on the diagonal within ``[a, b]``."""
        a, b = self.a, self.b
        best = (Fraction(0), None, None)
        for c in self.cubes:
            if c["modes"] < 2 or c["r_lo"] <= 0:
                continue
            r, t = c["r_lo"], c["t"]
            half = min(r, (r + t - a) / 2, (r + b - t) / 2, (b - a) / 2)
            # the centre: as near t as the stroke's ends allow
            centre = min(max(t, a + half), b - half)
            if half > best[0]:
                best = (half, centre, c)
        return best


def _stroke_cube(env: _Envelope, gn, t: Fraction, tol: Fraction, budget: int, g, L, sextic,
                 log) -> dict:
    s, R0, converged = _cube_search(gn, (t, t, t), tol, budget)
    if converged:
        r_lo, _ = _finish_bounds(min(Fraction(s.lower_bound()), R0), s.witness.bound)
        modes = _modes(g, (t * L,) * 3, sextic) if r_lo > 0 else 0
    else:
        r_lo, modes = Fraction(0), 0
    cube = {"t": t, "r_lo": r_lo, "r_hi": s.witness.bound, "modes": modes, "tol": tol,
            "boxes": s.evaluations, "proof": _proof(s, L, tol)}
    env.cubes.append(cube)
    for w in s.witnesses:
        if w.ends is not None:
            env.cones.append(_cone(w))
    if log is not None:
        log(f"common stroke: cube at rho = {float(t * L):.9g}: half-width >= "
            f"{float(r_lo * L):.9g}, {modes} modes, {s.evaluations} boxes")
    return cube


def _continue(env: _Envelope, gn, cm, t: float, tol: float, target: float,
              tries: int = 3) -> bool:
    """Witnesses for the cube centred at ``(t, t, t)`` by Newton's method from the cones that
    bound ``U(t)`` (a continuation along the diagonal of their families of minima), with their
    active pieces or the top ones at their configurations. True if ``U(t)`` came down by a
    quarter of its excess over ``target`` at least."""
    if not env.cones:
        return False
    before = env.value_at(t)
    # progress: a quarter of the tolerance (U(t) is refined as far as Newton's method takes
    # it before a proved cube is paid for; ``target`` is kept for the callers)
    need = 0.25 * tol * before
    tq = Fraction(t)
    ps = _Search(gn, _cube_pieces((tq, tq, tq)), [], (tq, tq), tol, 0.0, 1, cm=cm)
    F = env._floats()
    gauge = np.maximum(F[:, 3] - t, t - F[:, 2])
    nearest = [env.cones[i] for i in np.argsort(gauge, kind="stable")[:8 * tries]]
    seen: list = []
    for near in nearest:
        if len(seen) >= tries:
            break
        if any(max(abs(u - v) for u, v in zip(near.x, y)) < 1e-6 for y in seen):
            continue
        seen.append(near.x)
        x = np.array(near.x)
        D, rho, gD, grho = ps._states(np.array([near.x]))
        vals = [f.sigma * rho[0][f.k] + float(f.offset) for f in ps.pieces]
        order = sorted(range(6), key=lambda i: -vals[i])
        sets = []
        if near.active is not None:
            sets.append([2 * k + (0 if sg > 0 else 1) for k, sg in near.active])
        sets += [order[:n] for n in (1, 2, 3) if order[:n] not in sets]
        E = list(gD[0])
        P = {i: list(ps.pieces[i].sigma * grho[0][ps.pieces[i].k]) for i in range(6)}
        with working_digits(BOX_DIGITS):
            for S in sets:
                mult, _ = _multipliers(P, {}, E, S, [])
                if mult is None:
                    continue
                wts, _, lam = mult
                n0 = len(ps.witnesses)
                ps.polish_point(x, S, [], [lam] + list(wts))
                if len(ps.witnesses) > n0:
                    act = tuple((ps.pieces[i].k, ps.pieces[i].sigma) for i in S)
                    env.cones.append(_cone(ps.witnesses[-1], act))
                    if env.value_at(t) <= before - need:
                        return True
                    break
    return env.value_at(t) <= before - need


def _newton_batch(ps: "_Search", X: np.ndarray, T: np.ndarray, S, iters: int = 8):
    """Newton's method on the KKT systems of the cubes centred at ``(T_i, T_i, T_i)`` from the
    configurations ``X`` (rows), all with the active pieces ``S`` (pairs ``(k, sigma)``):
    ``Delta = 0``, the active pieces equal, ``lambda grad Delta + sum w_j sigma_j grad rho_kj
    = 0``, ``sum w = 1``. Vectorised over the rows (the continuation of many minima at once);
    floats only, the points found are certified by the caller. Returns ``X`` and a mask of
    the rows that converged."""
    n = len(S)
    ks = [k for k, _ in S]
    sg = [float(x) for _, x in S]
    h = 1e-6
    K = len(X)

    def parts(Y):
        D, rho, gD, grho = ps._states(Y)
        return D, rho, gD, grho

    def resid(D, rho, gD, grho, z):
        lam, w = z[:, 0], z[:, 1:]
        pv = np.stack([sg[j] * (rho[:, ks[j]] - T) for j in range(n)], 1)
        grad = lam[:, None] * gD
        for j in range(n):
            grad = grad + w[:, j:j + 1] * sg[j] * grho[:, ks[j], :]
        return np.concatenate([D[:, None], pv[:, 1:] - pv[:, :1], grad,
                               (w.sum(1) - 1)[:, None]], 1)

    D, rho, gD, grho = parts(X)
    # first multipliers: least squares on the stationarity with sum w = 1
    A = np.zeros((K, 4, 1 + n))
    A[:, :3, 0] = gD
    for j in range(n):
        A[:, :3, 1 + j] = sg[j] * grho[:, ks[j], :]
        A[:, 3, 1 + j] = 1.0
    rhs = np.zeros((K, 4, 1))
    rhs[:, 3, 0] = 1.0
    z = (np.linalg.pinv(A) @ rhs)[:, :, 0]
    ok = np.zeros(K, bool)
    with np.errstate(all="ignore"):
        for _ in range(iters):
            F = resid(D, rho, gD, grho, z)
            size = np.max(np.abs(F), axis=1)
            ok = np.isfinite(size) & (size < 1e-12)
            if ok.all():
                break
            J = np.zeros((K, n + 4, n + 4))
            shifted = np.concatenate([X + h * e for e in np.eye(3)])
            Ds, rs, gDs, grs = parts(shifted)
            for k in range(3):
                sl = slice(k * K, (k + 1) * K)
                J[:, :, k] = (resid(Ds[sl], rs[sl], gDs[sl], grs[sl], z) - F) / h
            J[:, 1 + (n - 1):4 + (n - 1), 3] = gD                     # d/d lambda
            for j in range(n):
                J[:, 1 + (n - 1):4 + (n - 1), 4 + j] = sg[j] * grho[:, ks[j], :]
                J[:, n + 3, 4 + j] = 1.0
            step = -(np.linalg.pinv(J) @ F[:, :, None])[:, :, 0]
            step[ok] = 0.0
            X = X + step[:, :3]
            z = z + step[:, 3:]
            bad = ~np.all(np.isfinite(X), axis=1) | (X[:, 0] <= 0)
            X[bad] = 1.0                              # parked; never reported
            D, rho, gD, grho = parts(X)
            ok &= ~bad
        F = resid(D, rho, gD, grho, z)
        size = np.max(np.abs(F), axis=1)
        ok = np.isfinite(size) & (size < 1e-10) & (X[:, 0] > 0)
    return X, ok, gD


def _cover(env: _Envelope, gn, cm, F: float, tol: float, most: int = 2048) -> bool:
    """One round of witnesses, found together, that push the envelope ``U`` below ``F``: at
    each peak of ``U`` above ``F`` (a crossing of adjacent visible cones, within ``[a, b]``
    and its end cones, not excluded) where a cone about it is below ``F`` (else the surface
    may well be farther than ``F`` there: a better lower bound is needed first), the minimum
    of the cube centred there from both cones' configurations (:func:`_newton_batch`, with
    their active pieces or the top three, two or one pieces), certified. Each round halves
    the gaps between the cones. True if a peak came down by a quarter of the tolerance."""
    cones = env._visible(False)
    if len(cones) < 2 or F <= 0:
        return False
    a, b = float(env.a), float(env.b)
    m, hh = cones[:, 0], cones[:, 1]
    tc = (m[:-1] + m[1:] + hh[1:] - hh[:-1]) / 2
    val = np.minimum(hh[:-1] + tc - m[:-1], np.minimum(tc - a, b - tc))
    keep = (val > F) & (np.minimum(hh[:-1], hh[1:]) < F) & (tc >= a) & (tc <= b)
    for lo, hi, k in env.components():
        if k == 0:
            keep &= ~((tc > float(lo)) & (tc < float(hi)))
    idx = np.nonzero(keep)[0]
    if not len(idx):
        return False
    idx = idx[np.argsort(-val[idx], kind="stable")][:most]
    starts: dict = {}
    for i in idx:
        t = float(tc[i])
        for j in (i, i + 1):
            c = env.cones[int(cones[j, 4])]
            if c.active is not None:
                sets = [tuple(c.active)]
            else:
                r1, a_, t_ = c.x
                _, R2, R3 = cm.floats(r1, a_, t_)
                rho = (r1, math.sqrt(max(R2, 0)), math.sqrt(max(R3, 0)))
                pv = sorted(((sg * (rho[q] - t), (q, sg)) for q in range(3)
                             for sg in (1, -1)), reverse=True)
                sets = [tuple(q for _, q in pv[:n]) for n in (3, 2, 1)]
            for S in sets:
                starts.setdefault(S, []).append((c.x, t))
    tq = Fraction(0)
    ps = _Search(gn, _cube_pieces((tq, tq, tq)), [], (tq, tq), tol, 0.0, 1, cm=cm)
    ps.ub = F
    eps = max(1e-14, min(1e-10, 1e-4 * tol * max(min(F, 1e3), 1e-6)))
    with working_digits(BOX_DIGITS):
        for S, rows in starts.items():
            X = np.array([r[0] for r in rows], float)
            T = np.array([r[1] for r in rows], float)
            Xn, ok, gD = _newton_batch(ps, X, T, list(S))
            seen = set()
            for x, good, g in zip(Xn, ok, gD):
                nrm = float(np.sqrt(g @ g))
                key = tuple(np.round(x, 12))
                if not good or nrm == 0 or key in seen:
                    continue
                seen.add(key)
                d = g / nrm * eps
                for _ in range(3):
                    w = ps.certify_segment(x - d, x + d)
                    if w is not None:
                        env.cones.append(_cone(w, S))
                        break
                    d = d * 30
    after = np.minimum(env._cone_min(tc[idx], env._visible(False)), val[idx])
    return bool(np.any(after <= val[idx] - tol / 4 * F))


def _polish_at(env: _Envelope, gn, cm, ts: np.ndarray, tol: float) -> np.ndarray:
    """The minima of the cubes centred at the points ``ts`` (floats), together: Newton's
    method from the visible polished cones about each point (:func:`_newton_batch`), the
    points found certified and added as cones. Returns the estimates ``h`` at the points
    (``inf`` where Newton's method failed)."""
    cones = env._visible(False)
    act = [k for k in range(len(cones)) if env.cones[int(cones[k, 4])].active is not None]
    out = np.full(len(ts), np.inf)
    if not act:
        return out
    ms = cones[act, 0]
    starts: dict = {}
    for n, t in enumerate(ts):
        j = int(np.searchsorted(ms, t))
        for q in {max(j - 1, 0), min(j, len(act) - 1)}:
            c = env.cones[int(cones[act[q], 4])]
            starts.setdefault(tuple(c.active), []).append((c.x, t, n))
    tq = Fraction(0)
    ps = _Search(gn, _cube_pieces((tq, tq, tq)), [], (tq, tq), tol, 0.0, 1, cm=cm)
    ps.ub = float(np.max(cones[:, 1]))
    eps = max(1e-14, min(1e-10, 1e-4 * tol * max(min(ps.ub, 1e3), 1e-6)))
    with working_digits(BOX_DIGITS):
        for S, rows in starts.items():
            X = np.array([r[0] for r in rows], float)
            T = np.array([r[1] for r in rows], float)
            Xn, ok, gD = _newton_batch(ps, X, T, list(S))
            for (_, t, n), x, good, g in zip(rows, Xn, ok, gD):
                nrm = float(np.sqrt(g @ g))
                if not good or nrm == 0:
                    continue
                d = g / nrm * eps
                for _ in range(3):
                    w = ps.certify_segment(x - d, x + d)
                    if w is not None:
                        c = _cone(w, S)
                        env.cones.append(c)
                        out[n] = min(out[n], float(max(c.v - Fraction(t), Fraction(t) - c.u)))
                        break
                    d = d * 30
    return out


def _refine_apex(env: _Envelope, gn, cm, t0: float, width: float, tol: float,
                 points: int = 17, rounds: int = 5) -> tuple[float, float]:
    """The centre of ``[t0 - width, t0 + width]`` where ``min(R(t), t - a, b - t)`` seems
    largest: ``U(t)`` at the points of a grid where :func:`_polish_at` found the minimum of
    the cube (so that ``U`` is tight there), the grid narrowed about the best point each
    round: ``(estimate, t)``. The witnesses found stay (they also lower ``U``)."""
    a, b = float(env.a), float(env.b)
    best = (-math.inf, t0)
    for _ in range(rounds):
        ts = np.clip(np.linspace(best[1] - width, best[1] + width, points), a, b)
        R = _polish_at(env, gn, cm, ts, tol)
        # U itself where a minimum was found: the cone of the new witness makes it tight
        # there, and the other cones see the other families of singular points
        f = np.minimum(env._cone_min(ts, env._visible(False)), np.minimum(ts - a, b - ts))
        f[~np.isfinite(R)] = -math.inf
        i = int(np.argmax(f))
        if f[i] > best[0]:
            best = (float(f[i]), float(ts[i]))
        width *= 4 / (points - 1)
    return best


def _float_cones(env: _Envelope, gn: Geometry, cm: ConfigurationMap, tol: float,
                 slices: int = STROKE_SLICES, n: int = STROKE_GRID) -> None:
    """First cones from float grids: the sign changes of ``Delta`` on ``slices`` slices
    ``rho1`` up to ``1.05 rho_max`` (``n x n`` on the torus); the crossings on the lower
    envelope of their cones are located and certified (the witnesses the loop starts from)."""
    b = float(env.b) * 1.05
    ang = -math.pi + np.arange(n + 1) * (2 * math.pi / n)
    A, T = np.meshgrid(ang, ang, indexing="ij")
    found = []                                   # (m, h, rho1, alpha0, theta0, alpha1, theta1)
    for r in np.linspace(b / slices, b, slices):
        D, R2, R3 = cm.floats(np.full_like(A, r), A, T)
        rho2, rho3 = np.sqrt(np.maximum(R2, 0)), np.sqrt(np.maximum(R3, 0))
        for ax in (0, 1):
            lo = (slice(0, n), slice(None)) if ax == 0 else (slice(None), slice(0, n))
            hi = (slice(1, n + 1), slice(None)) if ax == 0 else (slice(None), slice(1, n + 1))
            ch = np.sign(D[lo]) * np.sign(D[hi]) < 0
            if not ch.any():
                continue
            f = (D[lo] / (D[lo] - D[hi]))[ch]
            r2 = rho2[lo][ch] * (1 - f) + rho2[hi][ch] * f
            r3 = rho3[lo][ch] * (1 - f) + rho3[hi][ch] * f
            u = np.minimum(np.minimum(r2, r3), r)
            v = np.maximum(np.maximum(r2, r3), r)
            keep = (u > 0)
            m, h = ((u + v) / 2)[keep], ((v - u) / 2)[keep]
            pa, pt = A[lo][ch][keep], T[lo][ch][keep]
            qa, qt = A[hi][ch][keep], T[hi][ch][keep]
            found.append(np.stack([m, h, np.full_like(m, r), pa, pt, qa, qt], axis=1))
    if not found:
        return
    F = np.concatenate(found)
    F = _visible_cones(F[np.argsort(F[:, 0], kind="stable")])
    tq = Fraction(0)
    ps = _Search(gn, _cube_pieces((tq, tq, tq)), [], (tq, tq), tol, 0.0, 1, cm=cm)
    with working_digits(BOX_DIGITS):
        for row in F:
            r, pa, pt, qa, qt = row[2:]
            p, q = np.array([r, pa, pt]), np.array([r, qa, qt])
            dp = float(cm.floats(*p)[0])
            dq = float(cm.floats(*q)[0])
            ps.ub = math.inf
            w, _ = ps._certify_edge(p, q, dp, dq)
            if w is not None:
                env.cones.append(_cone(w))


def common_stroke(g: Geometry, rho_min: object = None, rho_max: object = None,
                  tolerance: object = DEFAULT_TOLERANCE, max_boxes: object = MAX_BOXES,
                  sextic=None, max_cubes: object = 200, log=None) -> JointLimits:
    """The widest common stroke ``[lo, hi]`` of the three legs, ``rho_min <= lo < hi <=
    rho_max``, with ``[lo, hi]^3`` free of the singularity surface and inside the workspace
    (the same number of assembly modes, two or more, at every point of it), proved from both
    sides: the stroke of half-width ``r_lo = (hi - lo)/2`` is a sub-cube of a proved free cube
    with modes (:func:`singularity_free_cube`), and no stroke within the range is wider than
    ``2 r_hi``, ``r_hi <= (1 + tolerance) r_lo``.

    A stroke's cube is centred on the diagonal at ``t = (lo + hi)/2``, so the widest one is
    ``2 max_t min(R(t), t - rho_min, rho_max - t)`` over the centres ``t`` inside the
    workspace, ``R(t)`` the L-infinity distance from ``(t, t, t)`` to the surface. Upper
    bounds: every certified singular point ``s`` bounds ``R(t) <= max(max(s) - t, t -
    min(s))`` for *every* ``t`` (a cone), so the witnesses give an upper envelope ``U(t)``.
    Centres without assembly mode are excluded when a free cube proves a whole diagonal segment
    free and counts no mode there (one count per connected free set). Lower bounds: the
    sub-strokes of proved free cubes with modes.

    ``R`` is Lipschitz-1 and a witness's cone has slopes +-1, so where ``R`` is flat the cones
    must be dense (about ``1 / (slope of R)`` of them per ``tolerance * R`` of centres near the
    optimum): they come by batches of Newton's method on the KKT systems of the cubes
    (:func:`_newton_batch`, a family of minima followed along the diagonal), certified one by
    one, which is cheap; proved cubes (the expensive part) are few. Coarse to fine (tolerances
    1e-2, 1e-4, then ``tolerance``), each stage loops over: (1) a proved cube at the best
    apex, the centre where ``U`` is tight and largest (found on grids of Newton minima), when
    it promises a better lower bound; (2) after each new lower bound ``lb``, the cover: ``U``
    pushed below ``(1 + tolerance/2) lb`` wherever the cones about a gap say the surface is
    farther (the peaks of ``U`` halved by batches); (3) Newton's method at the top of ``U``;
    (4) a proved cube at the top (which also excludes centres without modes). It ends when the
    float bounds meet, confirmed by the exact envelope of the visible cones (a subset of the
    cones: still an upper bound).

    ``rho_min, rho_max`` (default :func:`default_stroke_range`): the leg lengths allowed.
    They matter: the widest stroke may end at ``rho_max`` (the paper's manipulator: ``R(t)``
    grows slowly up to about 40, and the stroke ends within ``1e-5`` of 42; ``note`` says so
    when a stroke ends within a thousandth of its width of an end of the range). No centre with
    modes in the range (or no stroke wider than ``1e-3 * tolerance`` times the range): half-width
    0, no mode, ``r_hi`` an upper bound. ``max_cubes``: the proved cubes allowed (a budget, like
    ``max_boxes`` for each of them). ``log``: a function called with progress lines."""
    started = time.perf_counter()
    g = geometry_argument(g)
    tol = tolerance_argument(tolerance)
    budget = _budget(max_boxes)
    cubes_allowed = whole_number(max_cubes, "max_cubes", 1, 100_000)
    a0, b0 = default_stroke_range(g)
    a = a0 if rho_min is None else leg_length(rho_min, "rho_min", allow_zero=True)
    b = b0 if rho_max is None else leg_length(rho_max, "rho_max")
    if not a < b:
        raise ConfigError("rho_min", _text(a), f"must be below rho_max ({_text(b)})")
    gn, L = _normalised(g)
    env = _Envelope(a / L, b / L)
    cm = ConfigurationMap(gn)
    tf = float(tol)
    polishes = covers = run = 0
    target = None
    _float_cones(env, gn, cm, tf)
    if log is not None:
        log(f"common stroke: {len(env.cones)} witnesses from float grids of the slices")
    # coarse to fine: each stage's lower bound is within its tolerance of the optimum, so the
    # next stage covers (pushes U below the bound) where the surface is far, and refines the
    # narrow zone near the optimum only
    stages = [x for x in (Fraction(1, 100), Fraction(1, 10 ** 4)) if x > 10 * tol] + [tol]
    slack, target = 1.0, None
    # strokes narrower than this are no answer (as a centre on the surface for the cube)
    tiny = 1e-3 * tf * float(env.b - env.a)
    cube_tol = max(_round(tol / 4, up=False, digits=2), TOLERANCE_RANGE[0])

    def check_witnesses() -> None:
        if len(env.cones) > MAX_WITNESSES:
            raise LimitError(
                f"common stroke: more than {MAX_WITNESSES} witnesses with the bounds "
                f"{float(lb * L):.9g} and {ub * float(L):.9g} still apart by more than the "
                "tolerance: most likely the distance to the surface is nearly constant along "
                "the diagonal near the optimum (the surface runs along (1, 1, 1) there), so the "
                "cones must be very dense; raise the tolerance (e.g. 1e-4)")

    def prove(t: Fraction, tol_run: Fraction) -> None:
        if len(env.cubes) >= cubes_allowed:
            raise LimitError(f"common stroke: the budget of {cubes_allowed} proved cubes ran "
                             f"out with the bounds {float(lb * L):.9g} and {ub * float(L):.9g}"
                             " apart by more than the tolerance: raise max_cubes or the "
                             "tolerance")
        _stroke_cube(env, gn, t, tol_run, budget, g, L, sextic, log)

    for st in stages:
        sf = float(st)
        fresh, apex_due, run = True, True, 0
        distrust = None
        while True:
            ub, t_u = env.upper()
            lb, centre, cube = env.lower()
            if ub <= tiny:
                break                   # no centre left (or none worth it): no stroke
            if lb > 0 and ub <= (1 + sf) * float(lb) * (1 - 1e-12) * slack:
                if st != tol:
                    break
                ubq, _ = env.upper(exact=True)
                if ubq <= (1 + tol) * lb:
                    target = ubq
                    break
                slack *= 1 - sf / 4             # floats too hopeful: ask for a bit more
            goal = (1 + sf) * float(lb) if lb > 0 else 0.0
            # 1. the best apex: a polished visible cone is the nearest singular point to its
            # apex, so its height estimates R there; refined on grids about it, a proved
            # cube at the best centre raises the lower bound most
            if apex_due and lb > 0:
                apex_due = False
                t_b = env.best_apex()
                if t_b is not None:
                    est, tb = _refine_apex(env, gn, cm, float(t_b[1]),
                                           2 * max(ub - t_b[0], sf * t_b[0]), sf)
                    if est > t_b[0]:
                        t_b = (est, _round(Fraction(tb), up=False, digits=12))
                    near = any(abs(c["t"] - t_b[1]) <= Fraction(sf) * t_b[0] / 8
                               for c in env.cubes)
                    if not near and t_b[0] > float(lb) * (1 + sf / 4) and lb != distrust:
                        prove(t_b[1], cube_tol)
                        gained = env.lower()[0]
                        if float(gained - lb) < (t_b[0] - float(lb)) / 2:
                            distrust = gained      # the apex promised too much: until the
                        fresh, apex_due, run = True, True, 0        # bound moves, steps 2-4
                        continue
            # 2. where the surface is farther than the lower bound allows, push U below it
            if fresh and lb > 0:
                rounds = 0
                while rounds < 40 and _cover(env, gn, cm, (1 + sf / 2) * float(lb), sf):
                    rounds += 1
                    check_witnesses()
                covers += rounds
                fresh, apex_due = False, rounds > 0
                continue
            # 3. the top of U by Newton's method from the cones about it
            if run < 30 and _continue(env, gn, cm, t_u, sf, goal):
                polishes += 1
                run += 1
                check_witnesses()
                continue
            # 4. a proved cube at the top, at the stage's tolerance (it excludes centres
            # without modes and gives a first lower bound; the final ones come from step 1)
            tq = _round(Fraction(t_u), up=False, digits=12)
            done = [c for c in env.cubes if c["t"] == tq]
            t_run = max(_round(st / 4, up=False, digits=2), TOLERANCE_RANGE[0])
            if done:
                t_run = max(_round(min(c["tol"] for c in done) / 10, up=False, digits=2),
                            TOLERANCE_RANGE[0])
            prove(tq, t_run)
            fresh, apex_due, run = True, True, 0
        if ub <= tiny:
            break
    lb, centre, cube = env.lower()
    comps = [(float(lo * L), float(hi * L)) for lo, hi, m in env.components() if m == 0]
    proof = {"rho_range": [_text(a), _text(b)], "tolerance": _text(tol),
             "cubes": len(env.cubes), "newton_continuations": polishes,
             "cover_rounds": covers,
             "witnesses": len(env.cones),
             "boxes_evaluated": sum(c["boxes"] for c in env.cubes),
             "budget_per_cube": budget,
             "excluded_centres": comps,
             "cube": None if cube is None else cube["proof"] | {"centre": _text(cube["t"] * L)}}
    seconds = time.perf_counter() - started
    if cube is None or target is None:
        cap = _round(Fraction(max(ub, 0.0)), up=True) * L
        return JointLimits("stroke", (a,) * 3, (a,) * 3, Fraction(0), cap, 0, (a,) * 3,
                           [], proof, seconds, "global",
                           "no centre of the diagonal within the range has an assembly mode "
                           "and a free cube: no common stroke (none wider than 2 r_hi)")
    lo, hi = (centre - lb) * L, (centre + lb) * L
    r_lo, r_hi = lb * L, _round(target, up=True) * L
    # the cones that pin the upper bound: those nearest the optimum
    Fc = env._floats()
    near = np.argsort(np.maximum(Fc[:, 3] - float(centre), float(centre) - Fc[:, 2]),
                      kind="stable")[:2]
    pins = [env.cones[int(k)] for k in near]
    notes = []
    # a stroke that ends near an end of the range may be limited by the range rather than by
    # a singularity (said plainly, not proved: a larger range is a new question)
    if b - hi <= (hi - lo) / 1000:
        notes.append(f"the stroke ends {float(b - hi):.3g} short of rho_max = {_text(b)}: the "
                     "leg lengths allowed may limit it (a larger rho_max may give a wider "
                     "stroke)")
    if a > 0 and lo - a <= (hi - lo) / 1000:
        notes.append(f"the stroke starts {float(lo - a):.3g} above rho_min = {_text(a)}: the "
                     "leg lengths allowed may limit it")
    return JointLimits("stroke", (lo,) * 3, (hi,) * 3, r_lo, r_hi, cube["modes"],
                       (centre * L,) * 3, [_scaled_witness(c.w, L) for c in pins], proof,
                       seconds, "global", "; ".join(notes))


# --- the stage: the config's entries of a geometry, its table, sidecar and figure -------------

def answer(g: Geometry, entry: dict, sextic=None, log=None) -> JointLimits:
    """One ``joint_limits`` entry answered (``entry``: ``{shape, point, from, to, tolerance}``
    as the config's :class:`rpr3alg.workflow.config.JointLimitsEntry` writes it): the cube or
    the box about ``point``, or the common stroke within ``[from, to]``."""
    shape, tol = entry.get("shape"), entry.get("tolerance", DEFAULT_TOLERANCE)
    if shape == "common":
        return common_stroke(g, entry.get("from"), entry.get("to"), tol, sextic=sextic, log=log)
    if shape not in ("cube", "box"):
        raise ConfigError("shape", shape, "must be cube, box or common")
    point = joint_point_argument(entry.get("point"), "point")
    search = singularity_free_box if shape == "box" else singularity_free_cube
    return search(g, point, tol, sextic=sextic)


def surface_points(g: Geometry, window, slices: int = 81, coarse: int = 180, fine: int = 12,
                   through: Fraction | None = None) -> np.ndarray:
    """Points ``(rho1, rho2, rho3)`` of the singularity surface in the joint-space box
    ``window`` (three ``(lo, hi)``), floats for the figure: on each slice ``rho1`` of a grid
    (with ``rho1 = through``), the cells of a coarse grid of ``(alpha, theta1)`` where
    ``Delta`` changes sign and the legs reach the window are sampled ``fine`` times finer, and
    each sign change there is placed by linear interpolation."""
    cm = ConfigurationMap(g)
    (l1, h1), (l2, h2), (l3, h3) = [(float(a), float(b)) for a, b in window]
    rho1s = np.linspace(max(l1, 0.0), h1, slices)
    if through is not None:
        rho1s = np.unique(np.append(rho1s, float(through)))
    step = 2 * math.pi / coarse
    a = -math.pi + step * np.arange(coarse + 1)
    A, T = np.meshgrid(a, a, indexing="ij")
    sub = np.arange(fine + 1) / fine * step
    out = []
    for r in rho1s:
        D, R2, R3 = cm.floats(r, A, T)
        corners = [(slice(None, -1), slice(None, -1)), (slice(1, None), slice(None, -1)),
                   (slice(None, -1), slice(1, None)), (slice(1, None), slice(1, None))]
        sD = np.stack([np.sign(D[c]) for c in corners])
        r2 = np.sqrt(np.maximum(np.stack([R2[c] for c in corners]), 0))
        r3 = np.sqrt(np.maximum(np.stack([R3[c] for c in corners]), 0))
        pad2, pad3 = (h2 - l2) / 8, (h3 - l3) / 8
        hit = ((sD.min(0) < 0) & (sD.max(0) > 0) & (r2.max(0) >= l2 - pad2)
               & (r2.min(0) <= h2 + pad2) & (r3.max(0) >= l3 - pad3) & (r3.min(0) <= h3 + pad3))
        ci, cj = np.nonzero(hit)
        if not len(ci):
            continue
        fa = a[ci][:, None, None] + sub[None, :, None]
        ft = a[cj][:, None, None] + sub[None, None, :]
        fa, ft = np.broadcast_arrays(fa, ft)
        fD, fR2, fR3 = cm.floats(r, fa, ft)
        d0, d1 = fD[:, :, :-1], fD[:, :, 1:]
        k, u, v = np.nonzero(np.sign(d0) * np.sign(d1) < 0)
        w = d0[k, u, v] / (d0[k, u, v] - d1[k, u, v])
        q2 = np.sqrt(np.maximum(fR2[k, u, v] + w * (fR2[k, u, v + 1] - fR2[k, u, v]), 0))
        q3 = np.sqrt(np.maximum(fR3[k, u, v] + w * (fR3[k, u, v + 1] - fR3[k, u, v]), 0))
        keep = (q2 >= l2) & (q2 <= h2) & (q3 >= l3) & (q3 <= h3)
        out.append(np.column_stack([np.full(keep.sum(), r), q2[keep], q3[keep]]))
    return np.concatenate(out) if out else np.zeros((0, 3))


def _window(res: JointLimits) -> list[tuple[float, float]]:
    """The joint-space box the figure shows about an answer: the box and as much again."""
    lo, hi = [float(x) for x in res.lower], [float(x) for x in res.upper]
    pad = max(max(h - l for l, h in zip(lo, hi)), 1e-3 * max(1.0, *map(abs, hi)))
    return [(max(l - pad, 0.0), h + pad) for l, h in zip(lo, hi)]


def draw(g: Geometry, results: list[JointLimits], stem) -> list:
    """The figure: for each answer, its box inside the singularity surface (the paper's Fig. 6
    view) and the box's three mid-slices with the surface's sections."""
    from ..plot import mpl, save
    plt = mpl()
    n = max(len(results), 1)
    fig = plt.figure(figsize=(15, 3.9 * n))
    for k, res in enumerate(results):
        win = _window(res)
        mid = [(float(lo) + float(hi)) / 2 for lo, hi in zip(res.lower, res.upper)]
        pts = surface_points(g, win, through=Fraction(res.lower[0] + res.upper[0], 2))
        ax = fig.add_subplot(n, 4, 4 * k + 1, projection="3d")
        if len(pts):
            step = max(1, len(pts) // 15000)
            ax.scatter(*pts[::step].T, s=0.3, c="0.55", alpha=0.35, depthshade=False,
                       rasterized=True)
        lo, hi = [float(x) for x in res.lower], [float(x) for x in res.upper]
        for c in range(8):
            p = [hi[i] if c >> i & 1 else lo[i] for i in range(3)]
            for i in range(3):
                if not c >> i & 1:
                    q = list(p)
                    q[i] = hi[i]
                    ax.plot(*zip(p, q), color="tab:blue", lw=1.4)
        ax.set_xlabel(r"$\rho_1$"), ax.set_ylabel(r"$\rho_2$"), ax.set_zlabel(r"$\rho_3$")
        ax.set_title(f"{k + 1}: {res.shape}, r = {float(res.r_lo):.6g}, {res.modes} modes",
                     fontsize=9)
        for j, (fixed, (u, v)) in enumerate(((0, (1, 2)), (1, (0, 2)), (2, (0, 1)))):
            ax2 = fig.add_subplot(n, 4, 4 * k + 2 + j)
            slab = (win[fixed][1] - win[fixed][0]) / 80
            near = pts[np.abs(pts[:, fixed] - mid[fixed]) <= (0 if fixed == 0 else slab)] \
                if len(pts) else pts
            if len(near):
                ax2.scatter(near[:, u], near[:, v], s=0.6, c="tab:red", rasterized=True)
            ax2.add_patch(plt.Rectangle((lo[u], lo[v]), hi[u] - lo[u], hi[v] - lo[v],
                                        fill=False, ec="tab:blue", lw=1.4))
            ax2.plot([float(res.centre[u])], [float(res.centre[v])], "+", color="tab:blue")
            ax2.set_xlim(*win[u]), ax2.set_ylim(*win[v])
            ax2.set_xlabel(rf"$\rho_{u + 1}$"), ax2.set_ylabel(rf"$\rho_{v + 1}$")
            ax2.set_title(rf"$\rho_{fixed + 1}$ = {mid[fixed]:.6g}"
                          + ("" if fixed == 0 else " (a slab)"), fontsize=9)
            ax2.set_aspect("equal", adjustable="box")
    fig.suptitle(f"Singularity-free joint limits of {g.name}: the boxes (blue), the singularity "
                 "surface (grey; its sections red)", fontsize=10)
    fig.tight_layout()
    return save(fig, stem)


def run(DK: str, geometry: Geometry, entries: list, table: str, png: str, svg: str, pdf: str,
        sidecar: str) -> list[str]:
    """The stage ``joint_limits``: every ``joint_limits`` entry of a geometry answered with its
    two-sided proof, ``joint_limits.csv`` (a row an entry), the answers in full in the sidecar
    ``joint_limits.json`` (witnesses, proof summaries) and the figure; returns a line an
    answer."""
    from ..core.artifacts import read_poly, write_sidecar, write_table
    from ..core.polys import DK as DK_RING
    from ..plot import stem_of
    g = geometry_argument(geometry)
    if not isinstance(entries, list) or not entries:
        raise ConfigError("joint_limits", entries, "must be a non-empty list of entries")
    sextic = read_poly(DK, DK_RING)
    results = []
    for k, e in enumerate(entries, 1):
        started = time.perf_counter()
        # progress on standard error: the job's log
        res = answer(g, e, sextic, log=lambda line, k=k: print(
            f"joint limits: entry {k}: {line}", file=sys.stderr, flush=True))
        print(f"joint limits: entry {k} ({res.shape}): half-width in [{float(res.r_lo):.9g}, "
              f"{float(res.r_hi):.9g}], {res.modes} assembly modes, {res.optimum} optimum, "
              f"{time.perf_counter() - started:.1f} s", file=sys.stderr, flush=True)
        results.append(res)
    numbered = [(str(k), r) for k, r in enumerate(results, 1)]
    write_table(table, csv_rows(numbered), CSV_COLUMNS)
    paths = draw(g, results, stem_of(png, svg, pdf))
    write_sidecar(sidecar, "joint_limits", {"geometry": g.as_text(), "entries": entries},
                  inputs=[DK], outputs=[table, *paths],
                  summary=json_dict(numbered, g.name))
    return [f"{r.shape} [{float(lo):.9g}, {float(hi):.9g}]^3 ({r.modes} modes)" if r.shape ==
            "stroke" else f"{r.shape}: half-width {float(r.r_lo):.9g} ({r.modes} modes)"
            for r in results for lo, hi in [(r.lower[0], r.upper[0])]]
