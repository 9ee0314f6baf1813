"""Completeness of a slice's cusps: every real point of the slice where three assembly modes can
meet is decided, not only the roots of ``Q``.

The paper conjectures that all cusps come from ``Q``. This module proves it slice by slice (or
finds the exceptions). Write ``f2 = rho2^2``, ``f3 = rho3^2`` on the configuration torus
``(alpha, theta1)``, ``J`` the determinant of their Jacobian, ``K`` and ``K2`` the derivative of
``J`` along the vector orthogonal to the first row, resp. the second row, of that Jacobian
(:func:`rpr3alg.steps.derive.kernel_condition`). Let ``mu(p)`` be the multiplicity of ``p`` as a
direct-kinematic solution of its own joint point (three for a cusp, the root multiplicity of the
sextic of step 7). Then, at a point with ``J = 0``:

- if the first row does not vanish, the rank is 1, the row's orthogonal vector spans the kernel,
  and ``K = 0`` says that the kernel is tangent to the singular curve, i.e. ``mu >= 3``;
- likewise with the second row and ``K2``; a vanishing row makes its condition vanish.

Hence ``{J = K = K2 = 0} = {mu >= 3} U {rank 0}``: exactly the points where three or more
solutions meet. Every cusp ``(a, t)`` of the affine chart is then a common root of
``R1 = Res_a(J, K)`` and ``R2 = Res_a(J, K2)``. ``Q`` divides both. The proof, all exact
(``h = sqrt(h^2)`` handled in ``Q(h)``, no floating point):

1. For each other irreducible factor ``G`` of ``R1``: ``G`` has no real root at the real ``h``
   (the real roots of its norm), or ``Res_t(G, R2 / Q^m)`` does not vanish at ``h``: then no
   point over a root of ``G`` that is not a root of ``Q`` has ``mu >= 3``. Otherwise each real
   point of ``J = 0`` over each real root of ``G`` is decided by the triple-solution test.
2. Over each real root ``t_i`` of ``Q``, the first subresultant of ``J`` and ``K`` has a leading
   coefficient that excludes 0: ``J = K = 0`` has exactly one point over ``t_i``, and it is the
   one the cusps stage decides (it checks that its couple is that point, or decides the point).
3. The circles ``theta1 = 180`` and ``alpha = 180`` degrees (tan-half parameter infinite): the
   restrictions of ``J``, ``K``, ``K2`` (their top coefficients at their formal degrees) have no
   common real root, by the same exact tests, or each common real root is decided by the
   triple-solution test; the corner ``(180, 180)`` is decided by ``J`` there, or by the test.

A step that cannot conclude leaves its candidates undecided and the slice ``not proved``, with
the reason; nothing is claimed that was not checked.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction

import flint

from ..algebra.norms import norm_at_h, rational_sqrt, split_in_root
from ..algebra.resultants import cheapest_parameter, first_subresultant, resultant_interpolated
from ..core.balls import (BivariateBalls, arb_q, chart_angle, choose_chart, h_ball, is_real_root,
                          reversed_poly, rotated_poly, to_degrees, working_digits)
from ..core.errors import CertificationError
from ..core.geometry import Geometry
from ..core.polys import (KERNEL_FORMAL_DEGREES, degree, fmpq, normalize, strip_factor,
                          univariate)
from .direct_kinematics import CuspCheck, leg_vectors, triple_solution_check


@dataclass
class Candidate:
    """A place where a cusp outside ``Q`` could lie, and how it was decided."""

    where: str                   # "factor t^2 + 1 of Res_a(J, K)", "circle theta1 = 180", ...
    verdict: str                 # how it was decided, or why it could not be
    decided: bool
    cusps: list[CuspCheck] = field(default_factory=list)   # cusps found there (outside Q)


@dataclass
class QPoint:
    """The single point of ``J = K = 0`` over a real root of ``Q`` (None: not proved single)."""

    root: int                    # index of the root in roots.csv, from 1
    a: flint.arb | None
    reason: str = ""


@dataclass
class Completeness:
    candidates: list[Candidate]
    q_points: list[QPoint]

    @property
    def undecided(self) -> list[str]:
        out = [f"{c.where}: {c.verdict}" for c in self.candidates if not c.decided]
        out += [f"root {q.root} of Q: {q.reason}" for q in self.q_points if q.a is None]
        return out

    @property
    def proved(self) -> bool:
        return not self.undecided

    @property
    def outside_Q(self) -> list[tuple[str, CuspCheck]]:
        return [(c.where, k) for c in self.candidates for k in c.cusps]


# --- exact arithmetic at the real h ---------------------------------------------------------------

def vanishes_at_h(p: flint.fmpq_mpoly, h2: Fraction) -> bool:
    """Whether ``p`` (a polynomial in ``h`` only) vanishes at ``h = sqrt(h2)``, exactly.

    >>> from rpr3alg.core.polys import SLICE
    >>> h = SLICE.gens()[2]
    >>> vanishes_at_h(h**2 - 2, Fraction(2)), vanishes_at_h(h - 1, Fraction(2))
    (True, False)
    """
    if p.is_zero():
        return True
    e, o = split_in_root(p, Fraction(h2), keep=())
    e, o = e.get((), 0), o.get((), 0)
    root = rational_sqrt(Fraction(h2))
    if root is None:
        return e == 0 and o == 0
    return e + o * root == 0


def has_real_root(G: flint.fmpq_mpoly, var: str, h2: Fraction) -> bool:
    """Whether ``G(var, h)`` (no other variable) may have a real root at ``h = sqrt(h2)``: False is
    a proof (:func:`rpr3alg.algebra.norms.norm_at_h`, whose roots include those of ``G``, has
    none)."""
    N = norm_at_h(G, h2, var)
    if N is None:
        return True                  # G vanishes for every value of var
    if N.degree() < 1:
        return False
    return any(z.imag.is_zero() for z, _m in N.complex_roots())


def _univariate_ball(p: flint.fmpq_mpoly, var: str, values: dict) -> flint.acb_poly:
    """``p`` as a ball polynomial in ``var``, the other variables at ``values``."""
    other = "t" if var == "a" else "a"
    return BivariateBalls(p, var, other, values).at(0)


def isolated_real_roots(f: flint.acb_poly, digits: int) -> list[flint.arb] | None:
    """The certified real roots of a ball polynomial, or None when they cannot be isolated
    (a multiple root, or a leading coefficient whose ball contains 0)."""
    if f.degree() < 1:
        return []
    if f.coeffs()[-1].contains(0):
        return None
    try:
        zs = f.roots(tol=flint.arb(10) ** (-digits), maxprec=flint.ctx.prec * 4)
    except ValueError:
        return None
    real = [is_real_root(z, zs) for z in zs]
    if any(z.imag.contains(0) and not ok for z, ok in zip(zs, real)):
        return None                  # a root neither proved real nor proved not real
    return [z.real for z, ok in zip(zs, real) if ok]


# --- the proof ---------------------------------------------------------------------------------

class _Slice:
    """The slice's data for the proof: kernel polynomials at ``rho1``, ``h`` symbolic."""

    def __init__(self, g: Geometry, rho1: Fraction, J, K, K2, DK, digits: int):
        r = fmpq(rho1)
        self.g, self.rho1, self.digits, self.DK = g, Fraction(rho1), digits, DK
        self.J, self.K, self.K2 = (p.subs({"r": r}) for p in (J, K, K2))
        self.h = h_ball(g.h2)
        self.values = {"h": self.h, "r": arb_q(rho1)}
        self.tabs, self.tops = line_tables(self.J, self.K, self.K2, self.values)

    def line(self, t: flint.arb | None) -> LineVerdict:
        """:func:`decide_line` on the line ``t`` of this slice."""
        return decide_line(self.g, self.rho1, t, *line_polys(self.tabs, t, self.tops),
                           self.digits, self.DK)


def first_row_nonzero(g: Geometry, rho1, alpha: flint.arb, theta1: flint.arb) -> bool:
    """Whether ``grad rho2^2`` (the first row of the Jacobian) provably does not vanish:
    ``d/dalpha = 2 L2 . d1 (-sin alpha, cos alpha)``, ``d/dtheta1 = 2 L2 . rho1 (-sin theta1,
    cos theta1)`` with ``L2 = B2 - A2``."""
    (x2, y2), _leg3 = leg_vectors(g, rho1, alpha, theta1)
    d_alpha = 2 * arb_q(g.d1) * (y2 * alpha.cos() - x2 * alpha.sin())
    d_theta = 2 * arb_q(rho1) * (y2 * theta1.cos() - x2 * theta1.sin())
    return not (d_alpha.contains(0) and d_theta.contains(0))


@dataclass
class LineVerdict:
    """Every real point of ``J = 0`` on one line ``theta1 = const``, decided or not."""

    points: int = 0
    cusps: list[CuspCheck] = field(default_factory=list)
    undecided: list[str] = field(default_factory=list)
    maybe: list[str] = field(default_factory=list)    # three in the disk, three at the point
                                                      # not proved: a cusp, or a fold near one


MULTIPLE_ROOT = "J has a multiple root on the line: its points cannot be isolated"


def decide_line(g: Geometry, rho1, t: flint.arb | None, fJ: flint.acb_poly, fK: flint.acb_poly,
                fK2: flint.acb_poly, digits: int, DK) -> LineVerdict:
    """Every real point of ``J = 0`` on the line ``theta1 = 2 atan(t)`` (``t`` None: 180
    degrees); ``fJ``, ``fK``, ``fK2``: ``J``, ``K``, ``K2`` on the line, ball polynomials in
    ``a`` at their formal degrees; ``rho1`` exact or a ball.

    A point where ``K`` or ``K2`` is provably nonzero has at most two solutions (a fold). At the
    others, Pellet's test counts the solutions in a small disk; fewer than three is proved, and
    three (at most three) is a cusp only where three or more are proved too: the point is the
    single common root of ``J`` and ``K`` on the line (first subresultant) and the first row of
    the Jacobian does not vanish there; else it is a ``maybe``. Anything else is undecided,
    never guessed."""
    out = LineVerdict()
    dJ, dK = KERNEL_FORMAL_DEGREES["J"], KERNEL_FORMAL_DEGREES["K"]
    charted = choose_chart(fJ, fK, dJ, dK)
    if charted is None:
        out.undecided.append("J loses its degree in every chart of alpha on the line")
        return out
    fj, fk, chart = charted
    fk2 = {"a": fK2, "1/a": reversed_poly(fK2, dK), "a+90": rotated_poly(fK2, dK)}[chart]
    try:
        zs = fj.roots(tol=flint.arb(10) ** (-digits), maxprec=flint.ctx.prec * 4)
    except ValueError:
        out.undecided.append(MULTIPLE_ROOT)
        return out
    s11, s10 = first_subresultant(fj, fk)
    star = None if s11.contains(0) else -s10 / s11
    theta1 = flint.arb.pi() if t is None else 2 * t.atan()
    for z in zs:
        if not is_real_root(z, zs):
            if z.imag.contains(0):
                out.undecided.append("a root of J on the line is neither proved real nor not")
            continue
        out.points += 1
        if not fk(z).contains(0) or not fk2(z).contains(0):
            continue                               # K or K2 nonzero: a fold, two solutions
        where = (f"alpha = {float(to_degrees(chart_angle(z.real, chart)).mid()):.6f} deg, "
                 f"theta1 = {float(to_degrees(theta1).mid()):.6f} deg")
        try:
            chk = triple_solution_check(g, rho1, z.real, t, digits, DK, chart)
        except CertificationError as exc:
            out.undecided.append(str(exc))
            continue
        if chk.multiplicity < 3:
            continue
        single = (star is not None and star.overlaps(z)
                  and not any(star.overlaps(w) for w in zs if w is not z))
        if single and first_row_nonzero(g, rho1, chart_angle(z.real, chart), theta1):
            out.cusps.append(chk)
        else:
            out.maybe.append(f"three solutions within the disk at {where}, but three at the "
                             "point itself are not proved (a fold close to a cusp?)")
    return out


def line_tables(J: flint.fmpq_mpoly, K: flint.fmpq_mpoly, K2: flint.fmpq_mpoly, values: dict
                ) -> tuple[list[BivariateBalls], list[flint.acb_poly]]:
    """``J``, ``K``, ``K2`` as ball tables in ``a`` over the lines ``theta1 = const``, and as
    ball polynomials in ``a`` on the line ``theta1 = 180`` (their top coefficients in ``t``);
    ``values``: the balls of ``h`` and ``r``. For :func:`line_polys`."""
    named = (("J", J), ("K", K), ("K2", K2))
    tabs = [BivariateBalls(p, "a", "t", values) for _n, p in named]
    tops = [_univariate_ball(top_coefficient(p, "t", n), "a", values) for n, p in named]
    return tabs, tops


def line_polys(tabs, t: flint.arb | None, tops) -> list[flint.acb_poly]:
    """``J``, ``K``, ``K2`` on the line ``t`` (``tabs``: their ball tables in ``a``; ``tops``:
    their ball polynomials on ``theta1 = 180``)."""
    return [tab.at(t) for tab in tabs] if t is not None else list(tops)


def _candidate(where: str, lines: list[LineVerdict]) -> Candidate:
    points = sum(v.points for v in lines)
    cusps = [c for v in lines for c in v.cusps]
    undecided = [u for v in lines for u in v.undecided + v.maybe]
    if undecided:
        return Candidate(where, "undecided: " + undecided[0], False, cusps)
    return Candidate(where, f"{points} real point(s) of J = 0 on {len(lines)} line(s) decided "
                     f"by the triple-solution test, {len(cusps)} cusp(s)", True, cusps)


def _exclude(G: flint.fmpq_mpoly, var: str, others: list[flint.fmpq_mpoly], h2: Fraction
             ) -> str | None:
    """An exact reason why no common root of ``G`` with all ``others`` is real, or None."""
    if not has_real_root(G, var, h2):
        return "no real root at the real h (its norm has none)"
    for name, P in others:
        if P.is_zero():
            continue
        if degree(P, var) < 1:
            if not vanishes_at_h(P, h2):
                return f"{name} is a nonzero constant there"
            continue
        if not vanishes_at_h(G.resultant(P, var), h2):
            return f"no common root with {name} (their resultant in {var} is not 0 at the real h)"
    return None


def _factor_name(G: flint.fmpq_mpoly, var: str = "t") -> str:
    text = str(G)
    return text if len(text) <= 60 else f"(degree {degree(G, var)} in {var}, {len(G)} terms)"


def affine_factors(s: _Slice, Q: flint.fmpq_mpoly) -> tuple[list[Candidate], str | None]:
    """Step 1: the factors of ``Res_a(J, K)`` other than ``Q``; and a reason when the proof
    cannot start (a resultant vanishing identically, ``Q`` not a factor)."""
    # by evaluation and interpolation: the same polynomials as flint's, 3 to 5 times faster
    R1, R2 = (resultant_interpolated(s.J, P, cheapest_parameter(s.J, P, ("t", "h")), "a")
              for P in (s.K, s.K2))
    if R1.is_zero() or R2.is_zero():
        which = "Res_a(J, K)" if R1.is_zero() else "Res_a(J, K2)"
        return [], (f"{which} vanishes identically: the singular curve and the cusp condition "
                    "share a whole curve (a degenerate slice)")
    Qn = normalize(Q)
    R2p, m2 = strip_factor(R2, Qn)
    _c, fs = R1.factor()
    factors = sorted((normalize(f) for f, _m in fs), key=lambda f: (degree(f, "t"), str(f)))
    if Qn not in factors or m2 == 0:
        return [], "Q of the route is not a factor of both Res_a(J, K) and Res_a(J, K2)"
    out = []
    h2 = s.g.h2
    for G in factors:
        if G == Qn:
            continue
        where = f"factor {_factor_name(G)} of Res_a(J, K)"
        if degree(G, "t") < 1:
            if vanishes_at_h(G, h2):
                return [], f"{where} vanishes at the real h: Res_a(J, K) is 0 for every theta1"
            continue
        reason = _exclude(G, "t", [("Res_a(J, K2) / Q", R2p)], h2)
        if reason is not None:
            out.append(Candidate(where, reason, True))
            continue
        out.append(_decide_lines(s, where, G))
    return out, None


def _decide_lines(s: _Slice, where: str, G: flint.fmpq_mpoly) -> Candidate:
    """Every real point of ``J = 0`` over every real root of ``G``, by :func:`decide_line`."""
    ts = isolated_real_roots(_univariate_ball(G, "t", {"h": s.h}), s.digits)
    if ts is None:
        return Candidate(where, "its real roots cannot be isolated at this precision", False)
    return _candidate(where, [s.line(t) for t in ts])


def top_coefficient(p: flint.fmpq_mpoly, var: str, name: str) -> flint.fmpq_mpoly:
    """The coefficient of ``var^d`` (``d`` the formal degree): ``p`` on the circle where the
    tan-half parameter ``var`` is infinite."""
    d = KERNEL_FORMAL_DEGREES[name]
    if degree(p, var) > d:
        raise ValueError(f"{name} has degree {degree(p, var)} in {var}, above its formal {d}")
    cs = univariate(p, var)
    return cs[d] if len(cs) > d else p.context().constant(0)


def circle(s: _Slice, var: str) -> Candidate:
    """Step 3 on the circle where ``var`` (``t`` or ``a``) is infinite."""
    angle = "theta1" if var == "t" else "alpha"
    other = "a" if var == "t" else "t"
    where = f"circle {angle} = 180"
    j, k, k2 = (top_coefficient(p, var, n) for p, n in ((s.J, "J"), (s.K, "K"), (s.K2, "K2")))
    h2 = s.g.h2
    if degree(j, other) < 1:
        if vanishes_at_h(j, h2):
            return Candidate(where, "J vanishes on the whole circle", False)
        return Candidate(where, "J is not 0 on the circle (no singular point)", True)
    _c, fs = j.factor()
    verdicts, lines = [], []
    for G, _m in fs:
        if degree(G, other) < 1:
            if vanishes_at_h(G, h2):
                return Candidate(where, "J vanishes on the whole circle", False)
            continue
        reason = _exclude(G, other, [("K there", k), ("K2 there", k2)], h2)
        if reason is not None:
            verdicts.append(f"{_factor_name(G, other)}: {reason}")
            continue
        roots = isolated_real_roots(_univariate_ball(G, other, {"h": s.h}), s.digits)
        if roots is None:
            return Candidate(where, f"the real roots of {_factor_name(G, other)} cannot be isolated",
                             False)
        # the whole line theta1 = 180, or each line theta1 = const through a point alpha = 180
        lines += [s.line(None)] if var == "t" else [s.line(u) for u in roots]
    if lines:
        return _candidate(where, lines[:1] if var == "t" else lines)
    return Candidate(where, "J, K and K2 have no common real point there; factors of J: "
                     + "; ".join(verdicts), True)


def corner(s: _Slice) -> Candidate:
    """Step 3 at ``alpha = theta1 = 180`` degrees."""
    where = "corner alpha = theta1 = 180"
    j = top_coefficient(top_coefficient(s.J, "t", "J"), "a", "J")
    if not vanishes_at_h(j, s.g.h2):
        return Candidate(where, "J is not 0 there (not singular)", True)
    return _candidate(where, [s.line(None)])


def q_points(s: _Slice, roots: list) -> list[QPoint]:
    """Step 2: the single point of ``J = K = 0`` over each finite real root of ``Q``."""
    J_tab = BivariateBalls(s.J, "a", "t", s.values)
    K_tab = BivariateBalls(s.K, "a", "t", s.values)
    out = []
    for i, t in enumerate(roots, 1):
        if t is None:
            continue  # theta1 = 180: the circle decides
        s11, s10 = first_subresultant(J_tab.at(t), K_tab.at(t))
        if s11.contains(0):
            out.append(QPoint(i, None, "the first subresultant of J and K does not exclude 0 "
                              "there: J = K = 0 may have two points over this root"))
            continue
        a = -s10 / s11
        out.append(QPoint(i, a.real))
    return out


def prove_slice(g: Geometry, rho1: Fraction, J: flint.fmpq_mpoly, K: flint.fmpq_mpoly,
                K2: flint.fmpq_mpoly, DK: flint.fmpq_mpoly, Q: flint.fmpq_mpoly, roots: list,
                digits: int) -> Completeness:
    """Steps 1-3 for the slice ``rho1``: the candidates outside ``Q`` and the points over its
    real roots (``roots``: balls, None for ``theta1 = 180``)."""
    with working_digits(digits):
        s = _Slice(g, rho1, J, K, K2, DK, digits)
        cands, reason = affine_factors(s, Q)
        if reason is not None:
            return Completeness([Candidate("Res_a(J, K)", reason, False)], [])
        cands += [circle(s, "t"), circle(s, "a"), corner(s)]
        return Completeness(cands, q_points(s, roots))


def same_point(alpha_deg: flint.arb, a: flint.arb) -> bool:
    """Whether a couple's ``alpha`` (degrees) can be the point ``a = tan(alpha/2)``."""
    return bool(to_degrees(2 * a.atan()).overlaps(alpha_deg)
                or to_degrees(2 * a.atan()).overlaps(alpha_deg - 360)
                or to_degrees(2 * a.atan()).overlaps(alpha_deg + 360))


def _same_cusp(x: CuspCheck, y: CuspCheck) -> bool:
    """Two certified triple solutions at overlapping balls: the same point of the torus."""
    return bool(x.theta1_deg.overlaps(y.theta1_deg) and x.alpha_deg.overlaps(y.alpha_deg))


def complete_cusps(g: Geometry, rho1: Fraction, found: list[tuple[int, CuspCheck]], roots: list,
                   digits: int, sextic, comp) -> tuple[list[tuple[str, CuspCheck]], list[dict]]:
    """Join the cusps of ``Q`` (``(root index, check)`` pairs) with the completeness proof
    ``comp`` (:func:`rpr3alg.steps.completeness.prove_slice`): the single point of ``J = K = 0``
    over each root of ``Q`` must be a found cusp, or it is decided here; a cusp found outside
    ``Q`` is added with the place it came from. Returns ``(factor, cusp)`` pairs and the rows of
    ``completeness.csv``."""
    out = [("Q", c) for _i, c in found]
    rows = []
    for q in comp.q_points:
        where = f"root {q.root} of Q"
        if q.a is None:
            rows.append({"where": where, "decided": "no", "cusps": 0, "verdict": q.reason})
            continue
        mine = [c for i, c in found if i == q.root]
        if any(same_point(c.alpha_deg, q.a) for c in mine):
            rows.append({"where": where, "decided": "yes", "cusps": 1,
                         "verdict": "the single point of J = K = 0 over it is its cusp"})
            continue
        try:
            chk = triple_solution_check(g, rho1, q.a, roots[q.root - 1], digits, sextic)
        except CertificationError as exc:
            rows.append({"where": where, "decided": "no", "cusps": 0, "verdict": str(exc)})
            continue
        if chk.is_cusp:
            out.append(("Q (the point of J = K = 0 over its root)", chk))
        rows.append({"where": where, "decided": "yes" if not mine else "no",
                     "cusps": int(chk.is_cusp),
                     "verdict": (f"the single point of J = K = 0 over it: {chk.multiplicity} "
                                 "direct-kinematic solution(s) there" if not mine else
                                 "its cusp is not the single point of J = K = 0 over it")})
    for cand in comp.candidates:
        new = [c for c in cand.cusps if not any(_same_cusp(c, d) for _f, d in out)]
        out += [(cand.where, c) for c in new]
        rows.append({"where": cand.where, "decided": "yes" if cand.decided else "no",
                     "cusps": len(cand.cusps), "verdict": cand.verdict})
    for k, r in enumerate(rows, 1):
        r["candidate"] = k
    return out, rows
