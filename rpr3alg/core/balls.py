"""Ball arithmetic (python-flint ``arb``/``acb``): precision, evaluation, text round trip.

Every reported number is a ball that provably contains the true value; its text form
``[mid +/- rad]`` (arb's own, rigorous) is what artifacts store and read back.

>>> with working_digits(30):
...     x = ball_from_text(ball_text(flint.arb(2).sqrt()))
...     x.contains(flint.arb(2).sqrt())
True
"""
from __future__ import annotations

import math
import sys
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from fractions import Fraction
from typing import TypeVar

import flint

from .checks import PRECISION_RANGE
from .errors import CertificationError

GUARD_BITS = 64
T = TypeVar("T")


def bits_for_digits(digits: int) -> int:
    """Working precision in bits for ``digits`` decimal digits plus guard bits."""
    return int(math.ceil(digits * math.log2(10))) + GUARD_BITS


@contextmanager
def working_digits(digits: int) -> Iterator[int]:
    """Set flint's working precision for the block (restored afterwards)."""
    old = flint.ctx.prec
    flint.ctx.prec = bits_for_digits(digits)
    try:
        yield flint.ctx.prec
    finally:
        flint.ctx.prec = old


def precision_ladder(digits: int) -> tuple[int, ...]:
    """The precisions a certified stage tries, in order: the configured ``digits``, then ten
    thirds of the one before, up to the cap of ``precision_digits`` (the contract's range).

    >>> precision_ladder(90), precision_ladder(2000)
    ((90, 300, 1000, 2000), (2000,))
    """
    out = [int(digits)]
    while out[-1] < PRECISION_RANGE[1]:
        out.append(min(PRECISION_RANGE[1], -(-out[-1] * 10 // 3)))
    return tuple(out)


def _no_advice(reason: object) -> str:
    """A certification message without its advice to raise the precision (already done)."""
    text = str(reason)
    for advice in ("; raise precision_digits", ", raise precision_digits"):
        text = text.replace(advice, "")
    return text


def _stderr(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


def escalated(attempt: Callable[[int], T], digits: int, what: str,
              log: Callable[[str], None] = _stderr,
              unsettled: Callable[[T], str | None] | None = None
              ) -> tuple[T, int, tuple[int, ...]]:
    """``attempt(d)`` at each precision of :func:`precision_ladder` until one certifies (raises
    no :class:`CertificationError`): ``(result, digits used, digits tried)``. A valid input
    thus gets its answer at the precision it needs; past the cap, the error says what was
    tried. ``unsettled(result)``: why a result that certifies is still not the whole answer
    (a completeness proof left open), or None; such a result is tried again at more digits
    and returned as it is from the cap. ``log`` gets a line at each raise (standard error: a
    stage's log)."""
    ladder = precision_ladder(digits)
    kept: tuple[T, int, tuple[int, ...]] | None = None     # the last unsettled result
    for k, d in enumerate(ladder):
        try:
            result = attempt(d)
        except CertificationError as exc:
            last, why = exc, _no_advice(exc)
        else:
            why = unsettled(result) if unsettled is not None else None
            if why is None or k + 1 == len(ladder):
                return result, d, ladder[:k + 1]
            kept = (result, d, ladder[:k + 1])
        if k + 1 < len(ladder):
            log(f"{what}: undecided at {d} digits ({why}); trying {ladder[k + 1]} digits")
    if kept is not None:
        return kept
    tried = ", ".join(str(d) for d in ladder)
    raise CertificationError(
        f"{what}: undecided at every precision tried ({tried} digits; precision_digits is "
        f"raised by itself up to {PRECISION_RANGE[1]}, the cap of the config contract): "
        f"{_no_advice(last)}") from last


def arb_q(x: Fraction | int | flint.fmpq | flint.arb) -> flint.arb:
    """An exact rational as a ball: exact when it is dyadic with a numerator of at most the
    working precision's bits, else a tight enclosure; a ball (e.g. an algebraic ``rho1``
    enclosed) is returned as it is."""
    if isinstance(x, flint.arb):
        return x
    if not isinstance(x, flint.fmpq):
        x = Fraction(x)
        x = flint.fmpq(x.numerator, x.denominator)
    return flint.arb(x)


def exact_point(x: flint.arb) -> Fraction:
    """The exact rational of a ball's midpoint, or of ``x.lower()``/``x.upper()`` (an end point
    given as a ball of radius 0): a dyadic number.

    >>> exact_point(flint.arb(3) / 8), exact_point((flint.arb(1) / 4).upper())
    (Fraction(3, 8), Fraction(1, 4))
    """
    m, e = x.mid().man_exp()
    return Fraction(int(m)) * Fraction(2) ** int(e)


def h_ball(h2: Fraction) -> flint.arb:
    """The altitude ``h = +sqrt(h2) >= 0`` as a ball."""
    return arb_q(h2).sqrt() if h2 != 0 else flint.arb(0)


def ball_text(x: flint.arb | flint.acb, digits: int | None = None) -> str:
    """Rigorous text form of a ball; for a complex ball, ``re|im``."""
    n = digits or max(20, int(flint.ctx.prec / math.log2(10)))
    if isinstance(x, flint.acb):
        return ball_text(x.real, n) + "|" + ball_text(x.imag, n)
    return x.str(n, radius=True)


def ball_from_text(s: str) -> flint.arb | flint.acb:
    """Inverse of :func:`ball_text`."""
    if "|" in s:
        re, im = s.split("|")
        return flint.acb(flint.arb(re), flint.arb(im))
    return flint.arb(s)


def display(x: flint.arb, digits: int = 17) -> str:
    """Midpoint as decimal text for display columns."""
    return x.mid().str(digits, radius=False)


def radius(x: flint.arb | flint.acb) -> float:
    """Upper bound of a ball's radius (a display figure)."""
    if isinstance(x, flint.acb):
        return max(float(x.real.rad()), float(x.imag.rad()))
    return float(x.rad())


def _powers(v: flint.acb, n: int) -> list[flint.acb]:
    """``1, v, v^2, ..., v^n``."""
    pw = [flint.acb(1)]
    for _ in range(n):
        pw.append(pw[-1] * v)
    return pw


def evaluate(p: flint.fmpq_mpoly, values: Sequence) -> flint.acb:
    """Evaluate a polynomial at ball values (one per variable of its ring)."""
    degs = p.degrees()
    powers = [_powers(flint.acb(v), int(d)) for v, d in zip(values, degs)]
    total = flint.acb(0)
    for exps, c in p.terms():
        term = flint.acb(c)
        for pw, e in zip(powers, exps):
            if e:
                term *= pw[e]
        total += term
    return total


def specialize(p: flint.fmpq_mpoly, var: str, values: dict[str, object]) -> flint.acb_poly:
    """``p`` as a univariate ball polynomial in ``var``, the other variables set to balls."""
    ctx = p.context()
    names = ctx.names()
    iv = ctx.variable_to_index(var)
    degs = p.degrees()
    powers = []
    for i, name in enumerate(names):
        if i == iv:
            powers.append(None)
            continue
        powers.append(_powers(flint.acb(values.get(name, 0)), int(degs[i])))
    coeffs = [flint.acb(0) for _ in range(int(degs[iv]) + 1)]
    for exps, c in p.terms():
        term = flint.acb(c)
        for i, e in enumerate(exps):
            if i != iv and e:
                term *= powers[i][e]
        coeffs[exps[iv]] += term
    return flint.acb_poly(coeffs)


def is_real_root(z: flint.acb, others: Sequence[flint.acb]) -> bool:
    """For an isolated root ``z`` of a real polynomial: its conjugate is a root too, so if the
    conjugate ball meets ``z``'s ball and no other, the root is real."""
    zc = z.conjugate()
    if not zc.overlaps(z):
        return False
    return not any(zc.overlaps(w) for w in others if w is not z)


def refine_real_root(p: flint.fmpq_poly, x: flint.arb, digits: int) -> flint.arb:
    """Refine a ball ``x`` around a simple real root of the exact polynomial ``p`` by interval
    Newton steps ``N(X) = m - p(m) / p'(X)``, intersected with ``X`` (rigorous: the root stays
    inside), until the radius is below ``10^-digits``."""
    P = flint.arb_poly([arb_q(c) for c in p.coeffs()])
    dP = P.derivative()
    target = flint.arb(10) ** (-digits)
    for _ in range(200):
        if x.rad() < target:
            return x
        d = dP(x)
        if d.contains(0):
            raise ValueError("root is not simple on this ball (p' contains 0)")
        m = flint.arb(x.mid())
        nx = m - P(m) / d
        if not nx.overlaps(x):
            raise ValueError("interval Newton step left the ball: no root inside")
        new = nx.intersection(x)
        if new.rad() >= x.rad():  # no progress at this precision
            return new
        x = new
    return x


def squarefree_part(p: flint.fmpq_poly) -> flint.fmpq_poly:
    """``p / gcd(p, p')``: the same roots, each simple."""
    g = p.gcd(p.derivative())
    return p / g if g.degree() > 0 else p


def to_degrees(x: flint.arb) -> flint.arb:
    """Radians to degrees at the current working precision."""
    return x * 180 / flint.arb.pi()


def half_angle_to_degrees(u: flint.arb) -> flint.arb:
    """The angle ``2 atan(u)`` in degrees, for a tan-half parameter ``u``."""
    return to_degrees(2 * u.atan())


class BivariateBalls:
    """A polynomial of the slice ring with all variables but two set to balls, stored as the
    table of its coefficients in ``outer^k inner^j``: specialising ``inner`` then costs a few
    ball-polynomial evaluations instead of a pass over all terms.

    >>> import flint
    >>> from rpr3alg.core.polys import SLICE
    >>> a, t, h, r = SLICE.gens()
    >>> B = BivariateBalls(a**2 * t + h * a - r, "a", "t", {"h": 2, "r": 3})
    >>> B.at(flint.arb(5)).coeffs()
    [-3.00000000000000, 2.00000000000000, 5.00000000000000]
    """

    def __init__(self, p: flint.fmpq_mpoly, outer: str, inner: str, values: dict):
        ctx = p.context()
        io, ii = ctx.variable_to_index(outer), ctx.variable_to_index(inner)
        degs = p.degrees()
        others = {}
        for i, name in enumerate(ctx.names()):
            if i in (io, ii):
                continue
            others[i] = _powers(flint.acb(values.get(name, 0)), int(degs[i]))
        table = [[flint.acb(0)] * (int(degs[ii]) + 1) for _ in range(int(degs[io]) + 1)]
        for exps, c in p.terms():
            term = flint.acb(c)
            for i, pw in others.items():
                if exps[i]:
                    term *= pw[exps[i]]
            table[exps[io]][exps[ii]] += term
        self.rows = [flint.acb_poly(row) for row in table]

    def at(self, x) -> flint.acb_poly:
        """The polynomial in ``outer`` at ``inner = x``."""
        x = flint.acb(x)
        return flint.acb_poly([row(x) for row in self.rows])

    def over(self, lo, hi) -> flint.acb_poly:
        """The family for ``inner`` in the real interval ``[lo, hi]``, in centred (Taylor) form:
        each coefficient is ``c(m)`` widened by ``sum_k |c^(k)(m)/k!| delta^k``, far tighter than
        evaluating at a wide ball when the coefficients cancel."""
        lo, hi = arb_q(lo), arb_q(hi)
        m = (lo + hi) / 2
        delta = ((hi - lo) / 2).abs_upper() + (hi - lo).rad() + m.rad()
        m = flint.arb(m.mid())
        shift = flint.acb_poly([flint.acb(m), flint.acb(1)])
        out = []
        for row in self.rows:
            b = row(shift).coeffs() if row.degree() > 0 else row.coeffs()
            if not b:
                out.append(flint.acb(0))
                continue
            err = flint.arb(0)
            dk = flint.arb(1)
            for bk in b[1:]:
                dk = dk * delta
                err += abs(bk).upper() * dk
            e = err.upper()
            wide = flint.arb(-e).union(flint.arb(e))
            out.append(b[0] + flint.acb(wide, wide))
        return flint.acb_poly(out)


def reversed_poly(f: flint.acb_poly, formal_degree: int) -> flint.acb_poly:
    """``x^n f(1/x)`` for the formal degree ``n`` of ``f`` (its chart at infinity)."""
    c = list(f.coeffs()) + [flint.acb(0)] * (formal_degree + 1 - len(f.coeffs()))
    return flint.acb_poly(list(reversed(c[:formal_degree + 1])))


def padded(f: flint.acb_poly, formal_degree: int) -> list[flint.acb]:
    """Coefficients of ``f`` up to its formal degree (exact zeros kept)."""
    c = list(f.coeffs())
    return c + [flint.acb(0)] * (formal_degree + 1 - len(c))


def chart_angle(u: flint.arb, chart: str) -> flint.arb:
    """The angle (radians) of a tan-half parameter: ``2 atan(u)`` in the chart ``"a"`` (or
    ``"t"``), ``pi - 2 atan(u)`` in the chart at infinity ``"1/a"`` (``u = cot(x/2)``),
    ``pi/2 + 2 atan(u)`` in the rotated chart ``"a+90"`` (``u = tan((x - 90 deg)/2)``)."""
    if chart.startswith("1/"):
        return flint.arb.pi() - 2 * u.atan()
    if chart.endswith("+90"):
        return flint.arb.pi() / 2 + 2 * u.atan()
    return 2 * u.atan()


def rotated_poly(f: flint.acb_poly, formal_degree: int) -> flint.acb_poly:
    """``(1 - u)^n f((1 + u) / (1 - u))``: ``f`` in the chart ``"a+90"``, where
    ``a = tan(x/2) = (1 + u) / (1 - u)`` for ``u = tan((x - 90 deg)/2)``; for a polynomial
    with roots at both ``a = 0`` and ``a = infinity`` (neither other chart isolates them).

    >>> rotated_poly(flint.acb_poly([0, 1]), 1)   # a -> (1 + u)
    1.00000000000000*x + 1.00000000000000
    """
    c = padded(f, formal_degree)
    plus, minus = flint.acb_poly([1, 1]), flint.acb_poly([1, -1])
    out = flint.acb_poly([])
    for k, ck in enumerate(c):
        out += ck * plus ** k * minus ** (formal_degree - k)
    return out


def choose_chart(f: flint.acb_poly, g: flint.acb_poly, m: int, n: int
                 ) -> tuple[flint.acb_poly, flint.acb_poly, str] | None:
    """``f`` (formal degree ``m``) and ``g`` (``n``) in the first chart where ``f`` keeps its
    degree: ``"a"``, else at infinity ``"1/a"``, else rotated ``"a+90"``; None if none."""
    fc = padded(f, m)
    if not fc[m].contains(0):
        return f, g, "a"
    if not fc[0].contains(0):
        return reversed_poly(f, m), reversed_poly(g, n), "1/a"
    fr = rotated_poly(f, m)
    if not padded(fr, m)[m].contains(0):
        return fr, rotated_poly(g, n), "a+90"
    return None
