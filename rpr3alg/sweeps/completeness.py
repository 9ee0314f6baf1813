"""Stage ``completeness``: no cusp outside ``Q`` for every ``rho1`` of a range, by proof.

The per-slice proof (:mod:`rpr3alg.steps.completeness`) decides a slice by exact tests at one
``rho1``. Here ``rho1`` stays symbolic. Its tests fail only where a polynomial in ``rho1``
vanishes, so the ``rho1`` where a cusp outside ``Q`` is possible at all are the real roots in the
range of finitely many exact polynomials (at the real ``h``, through their norms
``e^2 - h^2 o^2``), for each factor ``G`` of ``Res_a(J, K)`` other than ``Q``:

- ``Res_t(G, F)`` for each factor ``F`` of ``Res_a(J, K2) / Q^m`` (a point with
  ``J = K = K2 = 0`` over a root of ``G`` needs a common root);
- ``Res_t(G, Q)`` (a root of ``Q`` on a line of ``G``: there the single point of ``J = K = 0``
  over the root of ``Q`` can fail);
- a ``G`` or ``F`` free of ``t`` (a resultant vanishing for every ``theta1``).

This in two charts of the torus: the tan-half chart misses the circles ``alpha = 180`` and
``theta1 = 180`` degrees, the chart with both angles turned by 90 degrees holds them (its own
``Q`` is ``Q`` turned) and misses two points, checked apart. A pair that vanishes for every
``rho1`` is excluded only when the factor has no real root at all (``t^2 + 1``); otherwise the
range is not proved.

Each exceptional value (a certified ball) is then decided at that ``rho1``
(:func:`decide`): every real point of ``J = 0`` on the lines ``theta1 = const`` of the factor,
by the triple-solution test with ``rho1`` a ball. With the critical values
(``critical_rho1.csv``) this proves the cusp-count table of the range.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

import flint
import pandas as pd

from ..algebra.norms import norm_at_h, rational_sqrt, split_in_root
from ..algebra.number_field import field_inverse, field_value
from ..algebra.resultants import cached_resultant, resultant_interpolated
from ..core.artifacts import read_poly, read_polys, write_sidecar, write_table
from ..core.balls import (BivariateBalls, arb_q, ball_text, display, evaluate, h_ball,
                          refine_real_root, working_digits)
from ..core.checks import SWEEP_DIGITS, digits_setting, geometry_argument, rho1_interval
from ..core.errors import CertificationError
from ..core.exact import canonical_decimal
from ..core.geometry import Geometry
from ..core.polys import DK as DK_RING
from ..core.polys import KERNEL_FORMAL_DEGREES, SLICE, degree, normalize, strip_factor
from ..core.verdicts import RangeCompleteness
from ..steps.completeness import (MULTIPLE_ROOT, LineVerdict, decide_line, has_real_root,
                                  isolated_real_roots, line_polys, line_tables, top_coefficient)
from ..steps.derive import derived

COLUMNS = ["rho1", "rho1_ball", "where", "condition", "decided", "cusps_outside_Q", "verdict"]


def roots_in(N: flint.fmpz_poly, lo: Fraction, hi: Fraction) -> list[flint.arb]:
    """Certified real roots of ``N`` that are not provably outside ``[lo, hi]``, refined to
    the working precision."""
    if N.degree() < 1:
        return []
    out = []
    for f, _m in N.factor()[1]:
        if f.degree() < 1:
            continue
        digits = _digits()
        # the norms have large coefficients: refine with their size in guard digits
        guard = max(len(str(abs(c))) for c in f.coeffs())
        for z, _k in f.complex_roots():
            if z.imag.is_zero() and not (z.real < arb_q(lo) or z.real > arb_q(hi)):
                with working_digits(digits + guard):
                    x = refine_real_root(flint.fmpq_poly(f), z.real, digits)
                out.append(x)
    return sorted(out, key=lambda x: float(x.mid()))


def _digits() -> int:
    return max(int(flint.ctx.prec * 0.30103) - 10, 15)


def _common(ps: list[flint.fmpz_poly | None]) -> flint.fmpz_poly | None:
    """The gcd of the norms that do not vanish identically (None: all do)."""
    live = [p for p in ps if p is not None]
    if not live:
        return None
    g = live[0]
    for p in live[1:]:
        g = g.gcd(p)
    return g


@dataclass
class ExceptionalValue:
    """A value of ``rho1`` where the exact tests cannot exclude a cusp outside ``Q``."""

    rho1: flint.arb
    where: str           # the chart and the factor (or point)
    condition: str       # which exact test fails there
    line: tuple | None   # (chart, factor G): the vertical lines to decide, None for a point
    verdict: str = ""    # the decision at that rho1 (balls), or why there is none
    decided: bool = False
    cusps: list = field(default_factory=list)
    witness: flint.fmpq_mpoly | None = None   # the polynomial in (h, rho1) behind the value


class _Range:
    def __init__(self, g: Geometry, lo: Fraction, hi: Fraction):
        self.g, self.lo, self.hi = g, lo, hi
        self.found: list[ExceptionalValue] = []
        self.unproved: list[str] = []
        self.chart = "first chart"

    def add(self, N: flint.fmpz_poly | None, where: str, condition: str,
            line: flint.fmpq_mpoly | None = None, witness: flint.fmpq_mpoly | None = None
            ) -> None:
        """The roots of ``N`` in the range as candidates; ``N`` None: every rho1 is one.
        ``witness``: the polynomial in ``(h, rho1)`` whose norm ``N`` is (its value at the real
        ``h`` tells a root of it from one of its conjugate)."""
        where = f"{self.chart}: {where}"
        if N is None:
            self.unproved.append(f"{where}: {condition} for every rho1")
            return
        self.found += [ExceptionalValue(x, where, condition,
                                  None if line is None else (self.chart, line), witness=witness)
                       for x in roots_in(N, self.lo, self.hi)]


def _name(p: flint.fmpq_mpoly) -> str:
    s = str(p)
    return s if len(s) <= 60 else f"(degree {degree(p, 't')} in t, {len(p)} terms)"


def affine(rg: _Range, Q: flint.fmpq_mpoly, cofactors: list[flint.fmpq_mpoly],
           R2: flint.fmpq_mpoly) -> None:
    """The other factors of ``Res_a(J, K)`` against those of ``Res_a(J, K2) / Q^m``."""
    h2 = rg.g.h2
    R2p, m = strip_factor(R2, normalize(Q))
    if m == 0:
        rg.unproved.append("Q does not divide Res_a(J, K2)")
        return
    F = [normalize(f) for f, _k in R2p.factor()[1]]
    for G in cofactors:
        G = normalize(G)
        where = f"factor {_name(G)} of Res_a(J, K)"
        if degree(G, "t") < 1:
            rg.add(norm_at_h(G, h2, "r"), where, "Res_a(J, K) vanishes for every theta1")
            continue
        if degree(G, "r") < 1 and not has_real_root(G, "t", h2):
            continue        # no real root at any rho1 (t^2 + 1)
        # a root of Q on the factor's line: the single point over that root of Q can fail
        R = G.resultant(normalize(Q), "t")
        rg.add(None if R.is_zero() else norm_at_h(R, h2, "r"), where,
               "a common root with Q (a cusp of Q on the factor's line)", line=G, witness=R)
        for Fj in F:
            if degree(Fj, "t") < 1:
                continue    # below
            R = G.resultant(Fj, "t")
            cond = f"a common root with the factor {_name(Fj)} of Res_a(J, K2) / Q"
            rg.add(None if R.is_zero() else norm_at_h(R, h2, "r"), where, cond, line=G, witness=R)
    for Fj in F:
        if degree(Fj, "t") < 1:
            rg.add(norm_at_h(Fj, h2, "r"), f"factor {_name(Fj)} of Res_a(J, K2) / Q",
                   "Res_a(J, K2) vanishes for every theta1")


def rotated(p: flint.fmpq_mpoly, formal: dict[str, int]) -> flint.fmpq_mpoly:
    """``p`` in the chart turned by 90 degrees in ``alpha`` and ``theta1``: ``a = (1 + a')/(1 - a')``
    (``a' = tan((alpha - 90 deg)/2)``), the same in ``t``, denominators cleared at the formal
    degrees ``formal`` (``{"a": da, "t": dt}``; a variable not in it is left alone). The circles
    ``alpha, theta1 = 180`` of the first chart are at ``a' = 1``, ``t' = 1`` here.

    >>> a, t, h, r = SLICE.gens()
    >>> rotated(a, {"a": 1})
    a + 1
    """
    ctx = p.context()
    gens = dict(zip(ctx.names(), ctx.gens()))
    pw = {}
    for v, d in formal.items():
        if degree(p, v) > d:
            raise ValueError(f"degree {degree(p, v)} in {v} above the formal degree {d}")
        u = gens[v]
        # (1 + u)^k (1 - u)^(d - k), k <= d
        pw[ctx.variable_to_index(v)] = [(1 + u) ** k * (1 - u) ** (d - k) for k in range(d + 1)]
    # the terms grouped by their exponents in the turned variables: one product per group
    # (J has some 50 of them), not per term
    groups: dict[tuple[int, ...], dict] = {}
    for exps, c in p.terms():
        key = tuple(int(exps[i]) for i in pw)
        rest = tuple(0 if i in pw else int(e) for i, e in enumerate(exps))
        groups.setdefault(key, {})[rest] = c
    out = ctx.constant(0)
    for key, terms in groups.items():
        term = ctx.from_dict(terms)
        for powers, k in zip(pw.values(), key):
            term = term * powers[k]
        out += term
    return out


def _chart(rg: _Range, Q, cofactors, J, K, K2, R2=None) -> flint.fmpq_mpoly:
    """The affine part of a chart: its cusp factor ``Q`` and the other factors (``R2``:
    ``Res_a(J, K2)`` if at hand); returns ``Res_a(J, K2)``."""
    if R2 is None:
        R2 = cached_resultant(J, K2, param=("r", "h"))
    affine(rg, Q, cofactors, R2)
    return R2


def turned_resultant(R: flint.fmpq_mpoly, f: flint.fmpq_mpoly, g: flint.fmpq_mpoly,
                     f_turned: flint.fmpq_mpoly, g_turned: flint.fmpq_mpoly, formal_f: int,
                     formal_g: int) -> flint.fmpq_mpoly:
    """``Res_a(f', g')`` of the polynomials turned by :func:`rotated` (both angles, at the
    formal degrees ``formal_f``, ``formal_g``) from ``R = Res_a(f, g)``, without a second
    elimination; by interpolation where the degrees in ``a`` do not allow it.

    The turn is the linear substitution ``(a, 1) -> (1 + a', 1 - a')`` of determinant 2 on the
    binary forms of ``f`` and ``g``: where ``f`` and ``f'`` have degree ``m = formal_f`` in
    ``a`` (``g``, ``g'``: ``n = formal_g``), ``Res(f o T, g o T) = 2^(m n) Res(f, g)``; the
    turn in ``t`` acts on the coefficients, and its denominators ``(1 - t')^formal`` come out
    of the rows of the Sylvester matrix: ``Res_a(f', g') = 2^(m n) (1 - t')^(formal_f n +
    formal_g m - D) R~`` with ``R~`` the turned ``R`` at its own degree ``D`` in ``t``."""
    ctx = f.context()
    ia = ctx.variable_to_index("a")
    m, n = formal_f, formal_g
    if (f.degrees()[ia] != m or f_turned.degrees()[ia] != m or g.degrees()[ia] != n
            or g_turned.degrees()[ia] != n or degree(f, "t") > m or degree(g, "t") > n):
        return resultant_interpolated(f_turned, g_turned, param=("r", "h"))
    if R.is_zero():
        return R
    D = degree(R, "t")
    t = ctx.gens()[ctx.variable_to_index("t")]
    return 2 ** (m * n) * (1 - t) ** (m * n + n * m - D) * turned_in_t(R, D)


def turned_in_t(p: flint.fmpq_mpoly, d: int) -> flint.fmpq_mpoly:
    """``rotated(p, {"t": d})``, by univariate compositions in C: for each monomial of the other
    variables, its polynomial ``P`` in ``t`` becomes ``(1 - t)^d P((1 + t)/(1 - t))`` through
    ``(1 + t)/(1 - t) = -1 + 2/(1 - t)``: a shift by ``-1``, ``t -> 2 t``, the reversal at
    degree ``d``, then ``t -> 1 - t`` (the products of :func:`rotated` on a large resultant
    cost seconds)."""
    ctx = p.context()
    it = ctx.variable_to_index("t")
    groups: dict[tuple[int, ...], dict[int, flint.fmpq]] = {}
    for exps, c in p.terms():
        key = tuple(0 if i == it else int(e) for i, e in enumerate(exps))
        groups.setdefault(key, {})[int(exps[it])] = c
    x = flint.fmpq_poly([0, 1])
    out = {}
    for key, coeffs in groups.items():
        P = flint.fmpq_poly([coeffs.get(k, 0) for k in range(max(coeffs) + 1)])
        S = P(x - 1).coeffs()
        U = flint.fmpq_poly([S[d - k] * 2 ** (d - k) if d - k < len(S) else 0
                             for k in range(d + 1)])
        for k, c in enumerate(U(1 - x).coeffs()):
            if c != 0:
                e = list(key)
                e[it] = k
                out[tuple(e)] = c
    return ctx.from_dict(out)


def _point(rg: _Range, J, K, K2, top: str, var: str, value: int, where: str) -> None:
    """A point on a circle of the first chart (``top`` infinite, ``var`` at ``value``) that
    the rotated chart misses too: where ``J``, ``K`` and ``K2`` all vanish there."""
    vals = [top_coefficient(p, top, n).subs({var: flint.fmpq(value)})
            for p, n in ((J, "J"), (K, "K"), (K2, "K2"))]
    rg.add(_common([norm_at_h(v, rg.g.h2, "r") for v in vals]), where,
           "J, K and K2 vanish there")


def prove_range(g: Geometry, lo, hi, Q: flint.fmpq_mpoly, cofactors: list[flint.fmpq_mpoly],
                J: flint.fmpq_mpoly, K: flint.fmpq_mpoly, K2: flint.fmpq_mpoly
                ) -> tuple[list[tuple[flint.arb, str, str]], list[str]]:
    """The candidate ``rho1`` of ``[lo, hi]`` where a cusp outside ``Q`` is possible (balls,
    with where and why), and what could not be reduced to finitely many values.

    Two charts cover the torus but for two points: the first (``tan`` of the half angles) misses
    the circles ``alpha = 180`` and ``theta1 = 180``, the second (both angles turned by 90
    degrees) holds them, and misses ``(alpha, theta1) = (180, -90)`` and ``(-90, 180)``."""
    g = geometry_argument(g)
    lo, hi = rho1_interval(lo, hi, keys=("from", "to", ""))     # none or one value: no proof
    rg = _Range(g, lo, hi)
    R2 = _chart(rg, Q, cofactors, J, K, K2)
    rg.chart = "turned chart"
    # the second chart: its own Q (Q turned) among the factors of its resultant; its
    # resultants are the first chart's turned (:func:`turned_resultant`)
    fd = KERNEL_FORMAL_DEGREES
    turned = {n: rotated(p, {"a": fd[n], "t": fd[n]}) for n, p in (("J", J), ("K", K), ("K2", K2))}
    Q1 = normalize(rotated(Q, {"t": degree(Q, "t")}))
    R1 = turned_resultant(cached_resultant(J, K, param=("r", "h")), J, K, turned["J"],
                          turned["K"], fd["J"], fd["K"])
    others = [normalize(f) for f, _m in R1.factor()[1]]
    if Q1 not in others:
        rg.unproved.append("the turned chart: Q turned is not a factor of its Res_a(J, K)")
    else:
        _chart(rg, Q1, [f for f in others if f != Q1], turned["J"], turned["K"], turned["K2"],
               turned_resultant(R2, J, K2, turned["J"], turned["K2"], fd["J"], fd["K2"]))
    rg.chart = "both charts miss"
    _point(rg, J, K, K2, "a", "t", -1, "point alpha = 180, theta1 = -90")
    _point(rg, J, K, K2, "t", "a", -1, "point alpha = -90, theta1 = 180")
    rg.found.sort(key=lambda c: (float(c.rho1.mid()), c.where, c.condition))
    return rg.found, rg.unproved


# --- each exceptional rho1 decided with balls -------------------------------------------------

def _at(p: flint.fmpq_mpoly, h: flint.arb, rho1: flint.arb) -> flint.acb:
    """A polynomial of ``(h, rho1)`` (in the slice ring) at balls."""
    return evaluate(p, [0, 0, h, rho1])


def decide(g: Geometry, e: ExceptionalValue, J: flint.fmpq_mpoly, K: flint.fmpq_mpoly,
           K2: flint.fmpq_mpoly, DK: flint.fmpq_mpoly, digits: int, Q: flint.fmpq_mpoly) -> None:
    """Decide an exception at its ``rho1`` (a ball): every real point of ``J = 0`` on every
    line ``theta1 = const`` where its factor vanishes
    (:func:`rpr3alg.steps.completeness.decide_line`, valid for every ``rho1`` of the ball). A
    cusp found on a line where ``Q`` (first chart) is proved nonzero is outside ``Q``; on the
    line where ``Q`` and the factor share a root exactly it is a cusp of ``Q``; anywhere else it
    leaves the value undecided. Sets ``decided``, ``verdict`` and ``cusps``."""
    if e.line is None:
        e.verdict = ("a factor free of theta1 or a single point: not decided with balls (the "
                     "resultant vanishes for every theta1 there)")
        return
    h = h_ball(g.h2)
    exact_h = rational_sqrt(Fraction(g.h2)) is not None
    if e.witness is not None and not _at(e.witness, h, e.rho1).contains(0):
        e.decided = True
        e.verdict = "a root of the norm for -h only (the conjugate): no exception at the real h"
        return
    chart, G = e.line
    us = isolated_real_roots(BivariateBalls(G, "t", "a", {"h": h, "r": e.rho1}).at(0), digits)
    if us is None:
        e.verdict = f"the roots of {_name(G)} cannot be isolated at this rho1"
        return
    # the lines in the first chart's t (None: theta1 = 180)
    ts = us if chart == "first chart" else [_turned_to_first(u) for u in us]
    if any(t is False for t in ts):
        e.verdict = "a line near theta1 = 180 in the turned chart: not decided with balls"
        return
    values = {"h": h, "r": e.rho1}
    tabs, tops = line_tables(J, K, K2, values)
    Q_t = BivariateBalls(Q, "t", "a", values).at(0)
    Q_top = Q_t.coeffs()[-1] if Q_t.coeffs() else flint.acb(0)
    # the lines where Q may vanish. Where Q and the factor share a root exactly (the witness
    # is Res_t(G, Q), zero at the real h: h rational, or its conjugate proved nonzero) and all
    # the factor's roots are real, the single such line is a root of Q.
    q_on = [bool((Q_t(t) if t is not None else Q_top).contains(0)) for t in ts]
    exact_q_line = (e.condition.startswith("a common root with Q") and sum(q_on) == 1
                    and len(us) == degree(G, "t")
                    and (exact_h or not _at(e.witness, -h, e.rho1).contains(0)))
    points, outside, of_Q, exact = 0, [], 0, []
    for u, t, q_may_vanish in zip(us, ts, q_on):
        v = decide_line(g, e.rho1, t, *line_polys(tabs, t, tops), digits, DK)
        if v.undecided == [MULTIPLE_ROOT]:
            # the balls of the line are too wide: its exact data in the field of rho1
            v, note = exact_line(g, e, u, J, K, K2, DK, digits)
            exact.append(note)
        if v.undecided:
            e.verdict = "undecided: " + v.undecided[0]
            return
        points += v.points
        if q_may_vanish and exact_q_line:
            of_Q += len(v.cusps) + len(v.maybe)    # over a root of Q: not outside it
            continue
        if v.maybe:
            e.verdict = "undecided: " + v.maybe[0]
            return
        if v.cusps and q_may_vanish:
            e.verdict = ("a cusp on a line where Q may vanish too (a cusp of Q, or one outside "
                         "it: not decided with balls)")
            return
        outside += v.cusps
    e.cusps = outside
    e.decided = True
    e.verdict = (f"{points} real point(s) of J = 0 on {len(us)} line(s), decided by the "
                 f"triple-solution test at this rho1 (a ball): "
                 + (f"{len(outside)} cusp(s) outside Q" if outside else "no cusp outside Q")
                 + "".join(f" ({n})" for n in exact)
                 + (f" ({of_Q} point(s) with three solutions in the disk on the line where Q "
                    "and the factor share a root: over a root of Q)" if of_Q else ""))


# --- a line whose balls cannot isolate J's points: its exact data in the field of rho1 ------

EXACT_PRECISION_STEPS = 3        # the digits of the exact line's balls doubled at most this often


def rho1_field(e: ExceptionalValue, h2: Fraction) -> tuple[flint.fmpq_poly, flint.fmpq_poly]:
    """The number field ``Q[r]/(m)`` of the exceptional ``rho1`` and the real ``h`` in it:
    ``(m, h)``. ``m`` is the irreducible factor of the witness's norm (the witness itself for a
    rational ``h``) that vanishes on the ball (distinct irreducible factors share no root: one
    does); for an irrational ``h``, ``h = -E/O`` from the witness ``E + h O``, the sign checked
    at the ball."""
    E, O = (flint.fmpq_poly([part.get((k,), 0) for k in range(max(part, default=(-1,))[0] + 1)])
            for part in split_in_root(e.witness, Fraction(h2), keep=("r",)))
    hq = rational_sqrt(Fraction(h2))
    P = E + O * flint.fmpq(hq.numerator, hq.denominator) if hq is not None else (
        E * E - O * O * flint.fmpq(Fraction(h2).numerator, Fraction(h2).denominator))
    vanishing = [f for f, _k in P.factor()[1] if f.degree() > 0
                 and field_value(flint.fmpq_poly(f), e.rho1).contains(0)]
    if len(vanishing) != 1:
        raise CertificationError(f"{len(vanishing)} factors of the witness's norm vanish on the "
                                 "ball of rho1")
    m = flint.fmpq_poly(vanishing[0])
    if hq is not None:
        return m, flint.fmpq_poly([flint.fmpq(hq.numerator, hq.denominator)])
    if (O % m).is_zero():
        raise CertificationError("the field of rho1 does not hold h (the witness vanishes there "
                                 "at +h and -h)")
    hK = (-E * field_inverse(O % m, m)) % m
    # its sign at rho1 refined to the digits its coefficients cancel by
    prec = 30 + _size(hK) + _size(m) + m.degree() * len(str(int(abs(float(e.rho1.mid()))) + 1))
    with working_digits(prec):
        at = field_value(hK, refine_real_root(m, e.rho1, prec)).real
        h = h_ball(h2)
        if at.overlaps(-h) or not at.overlaps(h):
            raise CertificationError("the witness vanishes there at -h only" if at.overlaps(-h)
                                     else "the sign of h in the field is not told at the ball")
    return m, hK


def _size(p: flint.fmpq_poly) -> int:
    """The decimal digits of the largest numerator and denominator of ``p``."""
    return max((len(str(abs(c.p))) + len(str(c.q)) for c in p.coeffs()), default=0)


def exact_line(g: Geometry, e: ExceptionalValue, u: flint.arb, J: flint.fmpq_mpoly,
               K: flint.fmpq_mpoly, K2: flint.fmpq_mpoly, DK: flint.fmpq_mpoly, digits: int
               ) -> tuple[LineVerdict, str]:
    """The line ``u`` (a root of the factor of ``e``, in its chart) where the balls of the
    sweep's digits cannot isolate the points of ``J = 0``: ``rho1`` is the root of its exact
    minimal polynomial (:func:`rho1_field`), refined to more digits, the line refined as a root
    of the factor there, and :func:`rpr3alg.steps.completeness.decide_line` run on those balls
    (the test's own digits unchanged); the digits doubled until the points are isolated
    (isolated balls of the 4 roots of ``J`` prove that it has no multiple root there). Returns
    the line's verdict and a note on how it was decided."""
    chart, G = e.line
    fail = LineVerdict(undecided=[MULTIPLE_ROOT])
    if e.witness is None:
        return fail, "no exact polynomial behind this rho1"
    try:
        m, _h = rho1_field(e, g.h2)
    except CertificationError as exc:
        fail.undecided[0] += f" (exact: {exc})"
        return fail, str(exc)
    # the digits the coefficients lose at rho1 (they cancel): their size in the factor
    prec = 2 * digits + _size(m)
    for _ in range(EXACT_PRECISION_STEPS):
        with working_digits(prec):
            r0 = refine_real_root(m, e.rho1, prec)
            h = h_ball(g.h2)
            # the line to half the digits: its balls cannot be tighter than rho1's
            ws = isolated_real_roots(BivariateBalls(G, "t", "a", {"h": h, "r": r0}).at(0),
                                     prec // 2)
            ws = [w for w in ws or [] if w.overlaps(u)]
            if len(ws) != 1:
                fail.undecided[0] += f" (the line is not isolated again at {prec} digits)"
                return fail, "the line not isolated again"
            t = ws[0] if chart == "first chart" else _turned_to_first(ws[0])
            if t is None or t is False:
                fail.undecided[0] += " (the line theta1 = 180 of the turned chart)"
                return fail, "the line theta1 = 180"
            tabs, tops = line_tables(J, K, K2, {"h": h, "r": r0})
            v = decide_line(g, r0, t, *line_polys(tabs, t, tops), digits, DK)
        if v.undecided != [MULTIPLE_ROOT]:
            break
        prec *= 2
    note = (f"one line decided with rho1 the root of its minimal polynomial (degree "
            f"{m.degree()}) at {prec} digits: " +
            (f"its {v.points} real point(s) of J = 0 isolated, simple" if not v.undecided else
             "its points of J = 0 still not isolated (a multiple root: an exact gcd over the "
             "field of the line would decide it)"))
    return v, note


def decide_all(g: Geometry, found: list[ExceptionalValue], J: flint.fmpq_mpoly, K: flint.fmpq_mpoly,
               K2: flint.fmpq_mpoly, DK: flint.fmpq_mpoly, digits: int, Q: flint.fmpq_mpoly
               ) -> None:
    """:func:`decide` each exception; a line of the turned chart that is a line of the first
    chart (its factor the turned factor of the first chart's, at the same rho1) takes the first
    chart's decision: the vertical lines ``theta1 = const`` are the same sets in both charts."""
    for e in found:
        if e.line is not None and e.line[0] == "first chart":
            decide(g, e, J, K, K2, DK, digits, Q)
    for e in found:
        if e.line is None or e.line[0] == "first chart":
            if e.line is None:
                decide(g, e, J, K, K2, DK, digits, Q)
            continue
        G1 = normalize(e.line[1])
        same = [f for f in found if f.line is not None and f.line[0] == "first chart"
                and f.decided and f.rho1.contains(e.rho1)
                and normalize(rotated(f.line[1], {"t": degree(f.line[1], "t")})) == G1]
        if same:
            e.decided, e.cusps = True, list(same[0].cusps)
            e.verdict = f"the lines of {same[0].where}, decided there: {same[0].verdict}"
        else:
            decide(g, e, J, K, K2, DK, digits, Q)


def _turned_to_first(u: flint.arb):
    """``t = tan(theta1/2)`` of ``t' = tan((theta1 - 90 deg)/2)``: ``(1 + t')/(1 - t')``; None
    for ``theta1 = 180`` (``t' = 1``), False when the ball cannot tell."""
    d = 1 - u
    if d.is_zero():
        return None
    if d.contains(0):
        return False
    return (1 + u) / d


def completeness_table(found: list[ExceptionalValue], unproved: list[str], digits: int
                       ) -> pd.DataFrame:
    """The rows of ``completeness_rho1.csv``: each exceptional value with its decision, then
    what was not reduced to finitely many values (``rho1 = every``)."""
    rows = [{"rho1": display(e.rho1), "rho1_ball": ball_text(e.rho1, digits), "where": e.where,
             "condition": e.condition, "decided": "yes" if e.decided else "no",
             "cusps_outside_Q": len(e.cusps), "verdict": e.verdict} for e in found]
    rows += [{"rho1": "every", "rho1_ball": "", "where": u, "condition": "", "decided": "no",
              "cusps_outside_Q": 0, "verdict": "not reduced to finitely many rho1"}
             for u in unproved]
    return pd.DataFrame(rows, columns=COLUMNS)


def read_range_verdict(path: str) -> RangeCompleteness:
    """:func:`range_verdict` of a ``completeness_rho1.csv``."""
    return range_verdict(pd.read_csv(path, dtype=str, keep_default_na=False))


def range_verdict(table: pd.DataFrame) -> RangeCompleteness:
    """The range's verdict from its table (``completeness_rho1.csv``): every exceptional
    ``rho1`` decided, and whether a cusp outside ``Q`` was found at one."""
    if (table["rho1"] == "every").any():
        return RangeCompleteness.NOT_PROVED
    if (table["decided"] != "yes").any():
        return RangeCompleteness.UNDECIDED_LISTED
    if table["cusps_outside_Q"].astype(int).gt(0).any():
        return RangeCompleteness.OUTSIDE_Q_LISTED
    return RangeCompleteness.PROVED


def range_completeness(g: Geometry, lo, hi, Q: flint.fmpq_mpoly,
                       cofactors: list[flint.fmpq_mpoly], digits: int = SWEEP_DIGITS
                       ) -> tuple[RangeCompleteness, pd.DataFrame]:
    """The verdict and the table of :func:`prove_range` over ``[lo, hi]``, each exceptional
    value decided (``Q``, ``cofactors``: :func:`rpr3alg.sweeps.sweep.symbolic_factors`).

    >>> from rpr3alg.core.geometry import Geometry
    >>> from rpr3alg.sweeps.sweep import symbolic_factors
    >>> g = Geometry.from_text("second", {"A2x": "3", "A3x": "1.1", "A3y": "2.7", "d1": "1.3",
    ...                                   "d2": "0.9", "d3": "0.4"})
    >>> print(range_completeness(g, "0.05", "5", *symbolic_factors(g))[0])
    proved for every rho1 of the range
    """
    g = geometry_argument(g)
    d = derived(g)
    with working_digits(digits_setting(digits)):
        found, unproved = prove_range(g, lo, hi, Q, list(cofactors), d.J, d.K, d.K2)
        decide_all(g, found, d.J, d.K, d.K2, d.DK, digits, Q)
        frame = completeness_table(found, unproved, digits)
    return range_verdict(frame), frame


def run(Q: str, cofactors: str, J: str, K: str, K2: str, DK: str, geometry: Geometry,
        rho1_range: tuple[Fraction, ...], digits: int, table: str, sidecar: str) -> dict:
    """The stage: ``completeness_rho1.csv`` (the exceptional values, each decided) and the
    verdict in the sidecar ``completeness.json``."""
    lo, hi = rho1_range[:2]
    Jp, Kp, K2p = (read_poly(p, SLICE) for p in (J, K, K2))
    Qp = read_poly(Q, SLICE)
    with working_digits(digits):
        found, unproved = prove_range(geometry, lo, hi, Qp, read_polys(cofactors, SLICE),
                                      Jp, Kp, K2p)
        sextic = read_poly(DK, DK_RING)
        decide_all(geometry, found, Jp, Kp, K2p, sextic, digits, Qp)
        frame = completeness_table(found, unproved, digits)
    write_table(table, frame)
    summary = {"complete": range_verdict(frame), "from": canonical_decimal(lo),
               "to": canonical_decimal(hi), "exceptions": len(found),
               "undecided": sum(1 for e in found if not e.decided),
               "cusps_outside_Q": sum(len(e.cusps) for e in found), "unproved": unproved,
               "with": "critical_rho1.csv: at every rho1 of the range that is not a critical "
                       "candidate, each real root of Q carries exactly one cusp, and no other "
                       "cusp exists"}
    write_sidecar(sidecar, "completeness",
                  {"geometry": geometry.as_text(), "from": str(lo), "to": str(hi),
                   "digits": digits}, inputs=[Q, cofactors, J, K, K2, DK], outputs=[table],
                  summary=summary)
    return summary
